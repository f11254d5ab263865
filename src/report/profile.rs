//! The analysis of wind profiles as `lvwind profile` prints it: extent, peak wind, the maximum shear by layer thickness, the RMS differences between profiles.

use crate::units::{Quantity, UnitSystem, FT};
use crate::wind::{self, PeakWind, ShearLayer};
use crate::wind::{ProfileMetadata, WindProfile};
use serde::Serialize;
use std::fmt::Write as _;

use crate::units::grouped;

/// The analysis of one wind profile.
#[derive(Debug, Clone, Serialize)]
pub struct ProfileSummary {
    /// The file it came from.
    pub path: String,
    /// Its metadata.
    pub metadata: ProfileMetadata,
    /// Number of points.
    pub points: usize,
    /// Lowest measured altitude (m).
    pub bottom_m: f64,
    /// Highest measured altitude (m).
    pub top_m: f64,
    /// Median spacing of the points (m).
    pub resolution_m: f64,
    /// Peak wind.
    pub peak: PeakWind,
    /// The strongest layer at each thickness asked for (`None`: the profile is thinner).
    pub max_shear: Vec<MaxShearEntry>,
}

/// The strongest layer at one thickness.
#[derive(Debug, Clone, Serialize)]
pub struct MaxShearEntry {
    /// Layer thickness dh (m).
    pub thickness_m: f64,
    /// The layer, if the profile spans at least one thickness.
    pub layer: Option<ShearLayer>,
}

/// Analyses a profile: extent, resolution, peak wind, and the maximum shear at each of
/// the layer thicknesses `layers_m` (m).
pub fn summarize_profile(path: &str, p: &WindProfile, layers_m: &[f64]) -> ProfileSummary {
    let mut gaps: Vec<f64> = p.altitudes_m().windows(2).map(|w| w[1] - w[0]).collect();
    gaps.sort_by(f64::total_cmp);
    ProfileSummary {
        path: path.to_string(),
        metadata: p.metadata.clone(),
        points: p.len(),
        bottom_m: p.bottom_m(),
        top_m: p.top_m(),
        resolution_m: gaps[gaps.len() / 2],
        peak: wind::peak_wind(p),
        max_shear: layers_m
            .iter()
            .map(|&t| MaxShearEntry {
                thickness_m: t,
                layer: wind::max_shear(p, t),
            })
            .collect(),
    }
}

/// The profile summary as text, in `units`.
pub fn format_profile_summary(s: &ProfileSummary, units: UnitSystem) -> String {
    let l = |x: f64| grouped(units.from_si(Quantity::Length, x), 0);
    let lu = units.label(Quantity::Length);
    let su = units.label(Quantity::Speed);
    let v = |x: f64| units.from_si(Quantity::Speed, x);
    let mut o = String::new();
    let _ = writeln!(o, "{} ({})", s.metadata.name, s.path);
    if let Some(site) = &s.metadata.site {
        let _ = writeln!(o, "  site:       {site}");
    }
    if let Some(date) = &s.metadata.date {
        let _ = writeln!(o, "  date:       {date}");
    }
    if let Some(m) = &s.metadata.method {
        let _ = writeln!(o, "  method:     {m}");
    }
    let _ = writeln!(
        o,
        "  data:       {} points from {} to {} {lu}, resolution {} {lu}",
        s.points,
        l(s.bottom_m),
        l(s.top_m),
        grouped(units.from_si(Quantity::Length, s.resolution_m), 1)
    );
    let _ = writeln!(
        o,
        "  peak wind:  {:.1} {su} at {} {lu}",
        v(s.peak.speed_m_s),
        l(s.peak.altitude_m)
    );
    let _ = writeln!(o, "  maximum shear by layer thickness:");
    let _ = writeln!(
        o,
        "    {:>10}  {:>10}  {:>26}  {:>14}",
        format!("layer, {lu}"),
        "shear, 1/s",
        format!("altitudes, {lu}"),
        format!("change, {su}")
    );
    for e in &s.max_shear {
        match &e.layer {
            Some(x) => {
                let _ = writeln!(
                    o,
                    "    {:>10}  {:>10.4}  {:>26}  {:>+14.1}",
                    l(e.thickness_m),
                    x.shear_per_s,
                    format!("{} to {}", l(x.bottom_m), l(x.top_m)),
                    v(x.speed_change_m_s)
                );
            }
            None => {
                let _ = writeln!(
                    o,
                    "    {:>10}  {:>10}  (the profile is thinner than the layer)",
                    l(e.thickness_m),
                    "--"
                );
            }
        }
    }
    o
}

/// The RMS vector wind difference table of several profiles by altitude band.
#[derive(Debug, Clone, Serialize)]
pub struct RmsComparison {
    /// The band edges (m), ascending: band i is `[edges[i], edges[i+1]]`.
    pub band_edges_m: Vec<f64>,
    /// One row per pair of profiles.
    pub rows: Vec<RmsRow>,
}

/// One pair's RMS differences.
#[derive(Debug, Clone, Serialize)]
pub struct RmsRow {
    /// Name of the first profile.
    pub a: String,
    /// Name of the second profile.
    pub b: String,
    /// RMS vector difference in each band (m/s); `None` where they share less than half the band.
    pub rms_m_s: Vec<Option<f64>>,
}

/// The RMS vector difference of every pair of `profiles` (named by their metadata) in the
/// bands between consecutive `band_edges_m` (m). Pairs come as in the seed paper's table:
/// neighbours first (A-B, B-C), then wider pairs (A-C).
pub fn compare_profiles(profiles: &[WindProfile], band_edges_m: &[f64]) -> RmsComparison {
    let n = profiles.len();
    let mut rows = Vec::new();
    for gap in 1..n {
        for i in 0..n - gap {
            let (a, b) = (&profiles[i], &profiles[i + gap]);
            rows.push(RmsRow {
                a: a.metadata.name.clone(),
                b: b.metadata.name.clone(),
                rms_m_s: band_edges_m
                    .windows(2)
                    .map(|w| wind::rms_vector_difference(a, b, w[0], w[1], 1.0))
                    .collect(),
            });
        }
    }
    RmsComparison {
        band_edges_m: band_edges_m.to_vec(),
        rows,
    }
}

/// The comparison as a table in the seed paper's layout.
pub fn format_comparison(c: &RmsComparison, units: UnitSystem) -> String {
    let l = |x: f64| grouped(units.from_si(Quantity::Length, x), 0);
    let mut o = String::new();
    let _ = writeln!(
        o,
        "RMS vector wind-velocity difference ({}) by altitude interval ({})",
        units.label(Quantity::Speed),
        units.label(Quantity::Length)
    );
    let name_w = c
        .rows
        .iter()
        .map(|r| r.a.len() + r.b.len() + 1)
        .max()
        .unwrap_or(6)
        .max(6);
    let _ = write!(o, "{:<name_w$}", "trails");
    for w in c.band_edges_m.windows(2) {
        let _ = write!(o, "  {:>16}", format!("{}-{}", l(w[0]), l(w[1])));
    }
    o.push('\n');
    for r in &c.rows {
        let _ = write!(o, "{:<name_w$}", format!("{}-{}", r.a, r.b));
        for x in &r.rms_m_s {
            match x {
                Some(x) => {
                    let _ = write!(o, "  {:>16.2}", units.from_si(Quantity::Speed, *x));
                }
                None => {
                    let _ = write!(o, "  {:>16}", "--");
                }
            }
        }
        o.push('\n');
    }
    o
}

/// The default layer thicknesses of `lvwind profile`: 1,000, 3,000 and 5,000 ft (m).
pub fn default_layers_m() -> Vec<f64> {
    vec![1000.0 * FT, 3000.0 * FT, 5000.0 * FT]
}
