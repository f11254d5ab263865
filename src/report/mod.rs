//! Reports: the tables and JSON documents the commands print.
//!
//! Each report is a plain serializable structure built by a pure function (so a test or
//! another program can use it) and a text formatter in the chosen [`UnitSystem`].

mod stability;

pub use stability::{format_report, format_shortfall_groups};

use crate::environment::atmosphere::{self, AtmosphereState};
use crate::units::{Quantity, UnitSystem, FT};
use crate::wind::{self, PeakWind, ShearLayer};
use crate::wind::{ProfileMetadata, WindProfile};
use serde::Serialize;
use std::fmt::Write as _;

use crate::study::TableRow;
pub use crate::units::grouped;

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

/// The standard-atmosphere table as text.
pub fn format_atmosphere(rows: &[AtmosphereState], units: UnitSystem) -> String {
    let mut o = String::new();
    let q = |k, x| units.from_si(k, x);
    let _ = writeln!(
        o,
        "US Standard Atmosphere 1976 (geometric altitude)\n{:>12} {:>10} {:>14} {:>14} {:>12}",
        format!("alt, {}", units.label(Quantity::Length)),
        format!("T, {}", units.label(Quantity::Temperature)),
        format!("p, {}", if units == UnitSystem::Si { "Pa" } else { "psf" }),
        format!("rho, {}", units.label(Quantity::Density)),
        format!("a, {}", units.label(Quantity::Speed)),
    );
    for s in rows {
        let _ = writeln!(
            o,
            "{:>12} {:>10.2} {:>14.6e} {:>14.6e} {:>12.2}",
            grouped(q(Quantity::Length, s.altitude_m), 0),
            q(Quantity::Temperature, s.temperature_k),
            q(Quantity::Pressure, s.pressure_pa),
            q(Quantity::Density, s.density_kg_m3),
            q(Quantity::Speed, s.speed_of_sound_m_s),
        );
    }
    o
}

/// The atmosphere table from 0 to `top_m` every `step_m` (both m).
pub fn atmosphere_table(step_m: f64, top_m: f64) -> crate::Result<Vec<AtmosphereState>> {
    atmosphere::table(step_m, top_m)
        .map_err(|e| crate::Error::Input(format!("atmosphere table: {e}")))
}

/// The default layer thicknesses of `lvwind profile`: 1,000, 3,000 and 5,000 ft (m).
pub fn default_layers_m() -> Vec<f64> {
    vec![1000.0 * FT, 3000.0 * FT, 5000.0 * FT]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn groups_thousands() {
        assert_eq!(grouped(1234567.891, 1), "1,234,567.9");
        assert_eq!(grouped(-999.0, 0), "-999");
        assert_eq!(grouped(-1000.0, 0), "-1,000");
        assert_eq!(grouped(0.0, 2), "0.00");
        assert_eq!(grouped(-0.001, 1), "0.0");
    }
}

/// One row of the vehicle table: properties at one time.
#[derive(Debug, Clone, Serialize)]
pub struct VehicleRow {
    /// Time (s).
    pub time_s: f64,
    /// Mass (kg).
    pub mass_kg: f64,
    /// CG station (m from the gimbal).
    pub cg_station_m: f64,
    /// Pitch inertia about the CG (kg m^2).
    pub pitch_inertia_kg_m2: f64,
    /// Bending frequencies (Hz).
    pub bending_frequency_hz: Vec<f64>,
    /// Generalized masses (kg).
    pub generalized_mass_kg: Vec<f64>,
    /// Slosh masses (kg), one per tank.
    pub slosh_mass_kg: Vec<f64>,
    /// Slosh frequencies (Hz) at the axial specific force of this time in a vacuum-free,
    /// drag-free estimate T_sl/m (or the one asked for).
    pub slosh_frequency_hz: Vec<f64>,
    /// Axial specific force used for the slosh frequencies (m/s^2).
    pub axial_accel_m_s2: f64,
    /// Centre of pressure at Mach 0 (m from the gimbal).
    pub cp_station_m: f64,
    /// Static margin (x_cg - x_cp)/D in calibers: negative when the CP is ahead of the CG
    /// (aerodynamically unstable, as launch vehicles are).
    pub static_margin_calibers: f64,
}

/// The vehicle's properties at `times` (s). The slosh frequencies use `axial_accel` (m/s^2)
/// if given, else the lift-off axial specific force T_sl / m0 at every time.
pub fn vehicle_rows(
    v: &crate::vehicle::Vehicle,
    times: &[f64],
    axial_accel: Option<f64>,
) -> Vec<VehicleRow> {
    let a_lift = v.propulsion.sea_level_thrust_n / v.mass_properties(0.0).mass_kg;
    let ax = axial_accel.unwrap_or(a_lift);
    times
        .iter()
        .map(|&t| {
            let t = t.clamp(0.0, v.burn_time_s);
            let s = crate::vehicle::Snapshot::compute(v, t)
                .expect("the vehicle was prepared, so its modes exist");
            let cp = v.aero.centre_of_pressure(0.0);
            VehicleRow {
                time_s: t,
                mass_kg: s.mass.mass_kg,
                cg_station_m: s.mass.cg_station_m,
                pitch_inertia_kg_m2: s.mass.pitch_inertia_kg_m2,
                bending_frequency_hz: (0..s.modes).map(|i| s.frequency_hz(i)).collect(),
                generalized_mass_kg: s.generalized_mass_kg.clone(),
                slosh_mass_kg: s.slosh.iter().map(|k| k.mass_kg).collect(),
                slosh_frequency_hz: s
                    .slosh
                    .iter()
                    .map(|k| {
                        (k.frequency_squared_per_accel * ax).sqrt() / (2.0 * std::f64::consts::PI)
                    })
                    .collect(),
                axial_accel_m_s2: ax,
                cp_station_m: cp,
                static_margin_calibers: (s.mass.cg_station_m - cp) / v.diameter_m,
            }
        })
        .collect()
}

/// The vehicle table as text.
pub fn format_vehicle(
    v: &crate::vehicle::Vehicle,
    rows: &[VehicleRow],
    units: UnitSystem,
) -> String {
    let mut o = String::new();
    let l = |x: f64| units.from_si(Quantity::Length, x);
    let _ = writeln!(o, "{}", v.name);
    let _ = writeln!(
        o,
        "  length {:.2} {lu}, diameter {:.3} {lu} ({:.1} % of L), nose cone {:.2} {lu} ({:.1} % of L)",
        l(v.length_m),
        l(v.diameter_m),
        100.0 * v.diameter_m / v.length_m,
        l(v.nose_cone_length_m),
        100.0 * v.nose_cone_length_m / v.length_m,
        lu = units.label(Quantity::Length)
    );
    let _ = writeln!(
        o,
        "  lift-off thrust-to-weight {:.3}; sea-level thrust {:.4e} {}; mass flow {:.1} {}/s; burn time {:.1} s",
        v.liftoff_thrust_to_weight(),
        units.from_si(Quantity::Force, v.propulsion.sea_level_thrust_n),
        units.label(Quantity::Force),
        units.from_si(Quantity::Mass, v.propulsion.mass_flow_kg_s),
        units.label(Quantity::Mass),
        v.burn_time_s
    );
    let _ = writeln!(
        o,
        "  bending-moment station {:.2} {} ({:.0} % of L forward of the gimbal); slosh frequencies at a_x = {:.2} {}",
        l(v.load_station_m),
        units.label(Quantity::Length),
        100.0 * v.load_station_m / v.length_m,
        rows.first().map(|r| units.from_si(Quantity::Acceleration, r.axial_accel_m_s2)).unwrap_or(0.0),
        units.label(Quantity::Acceleration)
    );
    let nm = rows
        .first()
        .map(|r| r.bending_frequency_hz.len())
        .unwrap_or(0);
    let nk = rows.first().map(|r| r.slosh_mass_kg.len()).unwrap_or(0);
    let _ = write!(
        o,
        "{:>7} {:>12} {:>9} {:>12}",
        "t, s",
        format!("mass, {}", units.label(Quantity::Mass)),
        format!("cg, {}", units.label(Quantity::Length)),
        format!("I, {}", units.label(Quantity::Inertia))
    );
    for i in 0..nm {
        let _ = write!(o, " {:>8}", format!("f{}, Hz", i + 1));
    }
    for k in 0..nk {
        let _ = write!(
            o,
            " {:>11} {:>9}",
            format!("slosh{} m", k + 1),
            format!("fs{}, Hz", k + 1)
        );
    }
    let _ = writeln!(
        o,
        " {:>9} {:>8}",
        format!("cp, {}", units.label(Quantity::Length)),
        "margin"
    );
    for r in rows {
        let _ = write!(
            o,
            "{:>7.1} {:>12.1} {:>9.3} {:>12.4e}",
            r.time_s,
            units.from_si(Quantity::Mass, r.mass_kg),
            l(r.cg_station_m),
            units.from_si(Quantity::Inertia, r.pitch_inertia_kg_m2)
        );
        for f in &r.bending_frequency_hz {
            let _ = write!(o, " {:>8.3}", f);
        }
        for (m, f) in r.slosh_mass_kg.iter().zip(&r.slosh_frequency_hz) {
            let _ = write!(o, " {:>11.1} {:>9.3}", units.from_si(Quantity::Mass, *m), f);
        }
        let _ = writeln!(
            o,
            " {:>9.3} {:>8.2}",
            l(r.cp_station_m),
            r.static_margin_calibers
        );
    }
    o
}

/// Writes the line of the peak angle `name` (rad, written in degrees) with its time.
fn write_peak_angle(o: &mut String, name: &str, peak: &crate::analysis::Peak) {
    let _ = writeln!(
        o,
        "  {name}: {:+.2} deg at {:.1} s",
        peak.value.to_degrees(),
        peak.time_s
    );
}

/// The flight summary as text.
pub fn format_summary(s: &crate::analysis::FlightSummary, units: UnitSystem) -> String {
    let mut o = String::new();
    let l = |x: f64| grouped(units.from_si(Quantity::Length, x), 0);
    let lu = units.label(Quantity::Length);
    let mo = |x: f64| grouped(units.from_si(Quantity::Moment, x), 0);
    let mu = units.label(Quantity::Moment);
    let pu = units.label(Quantity::Pressure);
    let _ = writeln!(
        o,
        "{} through {}",
        s.vehicle,
        s.profile.as_deref().unwrap_or("calm air")
    );
    let _ = writeln!(
        o,
        "  ended: {:?} at {:.2} s, {} {lu}",
        s.stop,
        s.final_time_s,
        l(s.final_altitude_m)
    );
    if let Some(a) = s.altitude_at_15_s_m {
        let _ = writeln!(o, "  altitude at 15 s: {} {lu}", l(a));
    }
    if let Some(t) = s.mach_one_time_s {
        let _ = writeln!(o, "  Mach 1 at {t:.1} s");
    }
    let q = s.peak_dynamic_pressure_pa;
    let _ = writeln!(
        o,
        "  peak dynamic pressure: {:.0} {pu} at {:.1} s, {} {lu}",
        units.from_si(Quantity::Pressure, q.value),
        q.time_s,
        l(q.altitude_m)
    );
    if let Some(a) = s.altitude_at_85_s_m {
        let _ = writeln!(o, "  altitude at 85 s: {} {lu}", l(a));
    }
    write_peak_angle(
        &mut o,
        "peak total angle of attack",
        &s.peak_alpha_total_rad,
    );
    let qa = s.peak_q_alpha_pa_rad;
    let _ = writeln!(
        o,
        "  peak q-alpha: {:+.0} {pu} deg at {:.1} s",
        units.from_si(Quantity::Pressure, qa.value) * 180.0 / std::f64::consts::PI,
        qa.time_s
    );
    write_peak_angle(&mut o, "peak gimbal angle", &s.peak_gimbal_rad);
    let b = s.peak_bending_moment_n_m;
    let _ = writeln!(
        o,
        "  peak bending moment at {} {lu}: {} {mu} at {:.1} s, {} {lu}",
        l(s.load_station_m),
        mo(b.value),
        b.time_s,
        l(b.altitude_m)
    );
    let _ = writeln!(
        o,
        "  mode-displacement check: largest difference {:.1} % of the peak",
        100.0 * s.mode_displacement_difference_fraction
    );
    let _ = writeln!(
        o,
        "  envelope peak: {} {mu} at station {} {lu}",
        mo(s.envelope_peak_n_m.0),
        l(s.envelope_peak_n_m.1)
    );
    if let (Some(r), Some(amp)) = (s.rigid_peak_bending_moment_n_m, s.dynamic_amplification) {
        let _ = writeln!(
            o,
            "  rigid vehicle: {} {mu} at {:.1} s; flexible/rigid {:+.1} % (static and dynamic)",
            mo(r.value),
            r.time_s,
            100.0 * amp
        );
    }
    if let Some(d) = &s.decomposition {
        let p = &d.peak;
        let _ = writeln!(
            o,
            "  static-aeroelastic reference: {} {mu} at {:.1} s; static aeroelastic factor {:.4}, dynamic amplification {:.4}",
            mo(d.peak_static_elastic_n_m.value),
            d.peak_static_elastic_n_m.time_s,
            d.static_aeroelastic_factor,
            d.dynamic_amplification
        );
        let _ = writeln!(
            o,
            "  the peak at {:.1} s: rigid {} ({:.1} %) + static aeroelastic {} ({:+.1} %) + dynamic (modal) {} ({:+.1} %) + slosh {} ({:+.1} %) {mu}",
            p.parts.time_s,
            mo(p.parts.rigid_n_m),
            100.0 * p.rigid_fraction,
            mo(p.parts.static_aeroelastic_increment_n_m),
            100.0 * p.static_aeroelastic_fraction,
            mo(p.parts.dynamic_modal_increment_n_m),
            100.0 * p.dynamic_modal_fraction,
            mo(p.parts.slosh_n_m),
            100.0 * p.slosh_fraction
        );
        let _ = writeln!(
            o,
            "  dynamic increment (flexible - static-elastic): peak {} {mu} at {:.1} s ({:.1} % of the peak)",
            mo(d.peak_dynamic_increment_n_m.value),
            d.peak_dynamic_increment_n_m.time_s,
            100.0 * d.peak_dynamic_increment_fraction
        );
    }
    if !s.peak_modal_m.is_empty() {
        let _ = writeln!(
            o,
            "  peak modal deflections (nose, {lu}): {}",
            s.peak_modal_m
                .iter()
                .map(|x| format!("{:.4}", units.from_si(Quantity::Length, *x)))
                .collect::<Vec<_>>()
                .join(", ")
        );
        let _ = writeln!(
            o,
            "  peak slosh displacements ({lu}): {}",
            s.peak_slosh_m
                .iter()
                .map(|x| format!("{:.4}", units.from_si(Quantity::Length, *x)))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let _ = writeln!(
        o,
        "  integration: {} steps, {} evaluations",
        s.integration_steps, s.derivative_evaluations
    );
    o
}

/// The table as text, in the paper's units.
pub fn format_table(rows: &[TableRow]) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "Table I: maximum wind shear and bending moment at 0.3 L forward of the gimbal (paper | lvwind)");
    let _ = writeln!(
        o,
        "{:<6} {:>13} {:>23} {:>15} {:>25} {:>10} {:>8} {:>12}",
        "trail",
        "time, s",
        "altitude range, kft",
        "shear, 1/s",
        "bending moment, ft-lb",
        "ratio",
        "flex/rig",
        "other sign"
    );
    for r in rows {
        let _ = writeln!(
            o,
            "{:<6} {:>5.0} | {:>5.1} {:>9} | {:>9} {:>6.3} | {:>6.4} {:>11.2e} | {:>11.2e} {:>10.2} {:>7.1}% {:>12.2e}",
            r.trail,
            r.paper_time_s,
            r.time_s,
            format!("{:.0}-{:.0}", r.paper_layer_ft.0 / 1000.0, r.paper_layer_ft.1 / 1000.0),
            format!("{:.1}-{:.1}", r.layer_ft.0 / 1000.0, r.layer_ft.1 / 1000.0),
            r.paper_shear_per_s,
            r.shear_per_s,
            r.paper_bending_moment_ft_lb,
            r.bending_moment_ft_lb,
            r.bending_moment_ft_lb / r.paper_bending_moment_ft_lb,
            100.0 * r.dynamic_amplification,
            r.opposite_bending_moment_ft_lb
        );
    }
    let _ = writeln!(
        o,
        "\nWhere the load comes from (flexible/rigid = static aeroelastic factor x dynamic amplification)"
    );
    let _ = writeln!(
        o,
        "{:<6} {:>13} {:>13} {:>13} {:>15} {:>14}   paper",
        "trail", "flex/rigid", "static fact.", "dyn. amplif.", "dyn. at peak", "dyn. local"
    );
    for r in rows {
        let _ = writeln!(
            o,
            "{:<6} {:>13.4} {:>13.4} {:>13.4} {:>14.1}% {:>14}   {}",
            r.trail,
            1.0 + r.dynamic_amplification,
            r.static_aeroelastic_factor,
            r.dynamic_amplification_factor,
            100.0 * r.dynamic_fraction_at_peak,
            r.local_dynamic_amplification
                .map_or("-".into(), |x| format!("{x:.4}")),
            r.paper_elastic_figure
        );
    }
    o
}
