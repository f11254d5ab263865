//! The seed paper's Table I: trails C to G flown as studies (with their references) and
//! set beside the paper's peak bending moments, times and shear layers.

use super::{study, Role, StudyError, StudyOptions};
use crate::analysis::Peak;
use crate::flight::{FlightOptions, Sample};
use crate::units::{FT, FT_LBF};
use crate::vehicle::Vehicle;
use crate::wind;
use crate::{Error, Result};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// The peak of the bending moment at the load station of one sign (`sign` 1 or -1): the
/// sample where `sign` x M is largest (zero at lift-off if M never has that sign).
fn signed_peak(samples: &[Sample], sign: f64) -> Peak {
    // the magnitude fold over the moment's part of that sign, then the sign back
    let p = crate::analysis::peak_by(samples, |x| (x.bending_moment_n_m * sign).max(0.0));
    Peak {
        value: p.value * sign,
        ..p
    }
}

/// The trail's profile: `dir/trail-x.csv`, or without a directory the embedded copy of
/// `profiles/trail-x.csv`; with the path that names it.
fn trail_profile(letter: &str, dir: Option<&Path>) -> Result<(wind::WindProfile, PathBuf)> {
    let name = format!("trail-{}.csv", letter.to_ascii_lowercase());
    let path = dir.map_or_else(|| PathBuf::from("profiles").join(&name), |d| d.join(&name));
    let p = match dir {
        Some(_) => wind::load_profile(&path)?,
        None => wind::shipped_profile(&name).expect("shipped")?,
    };
    Ok((p, path))
}

/// The error of trail `letter`'s study.
fn trail_error(letter: &str, e: StudyError) -> Error {
    match e {
        StudyError::Flight {
            role: Role::StaticElastic,
            error,
        } => Error::Run(format!("trail {letter}: static-elastic: {error}")),
        e => Error::Run(format!("trail {letter}: {e}")),
    }
}

/// Flies trails C to G from `dir` (default: the shipped profiles, embedded in the program)
/// with `vehicle`, each with its references, and returns the rows of the seed paper's
/// Table I beside the program's values. The flights keep the paper's assumption: every
/// segment takes the wind at the reference point's altitude (gust penetration off,
/// [`crate::flight::ModelOptions::gust_penetration`]).
pub fn table_rows(vehicle: &Vehicle, dir: Option<&Path>) -> Result<Vec<TableRow>> {
    let mut rows = Vec::new();
    for (letter, t, layer, shear, bm) in TABLE_I {
        let (p, path) = trail_profile(letter, dir)?;
        let mut flight = FlightOptions::default();
        flight.model.gust_penetration = false;
        let o = StudyOptions::new(flight, true);
        let st = study(vehicle, Some(&p), &o).map_err(|e| trail_error(letter, e))?;
        let (flex, s) = (&st.flight, &st.summary);
        let d = st
            .decomposition()
            .ok_or_else(|| Error::Run(format!("trail {letter}: no decomposition")))?;
        let paper = PAPER_ELASTIC_FIGURES
            .iter()
            .find(|x| x.0 == letter)
            .copied()
            .unwrap_or((letter, None, "-"));
        // the paper lists the peak of one sign (F and G: "about +-300,000 / +-500,000"):
        // compare the peak of the paper's sign, and show the other
        let same_sign = signed_peak(&flex.samples, bm.signum());
        let opposite = signed_peak(&flex.samples, -bm.signum());
        let l = wind::max_shear(&p, (layer.1 - layer.0) * FT).ok_or_else(|| {
            Error::Input(format!(
                "{}: thinner than the paper's layer",
                path.display()
            ))
        })?;
        rows.push(TableRow {
            trail: letter.into(),
            paper_time_s: t,
            paper_layer_ft: layer,
            paper_shear_per_s: shear,
            paper_bending_moment_ft_lb: bm,
            time_s: same_sign.time_s,
            altitude_ft: same_sign.altitude_m / FT,
            layer_ft: (l.bottom_m / FT, l.top_m / FT),
            shear_per_s: l.shear_per_s,
            bending_moment_ft_lb: same_sign.value / FT_LBF,
            opposite_bending_moment_ft_lb: opposite.value / FT_LBF,
            rigid_bending_moment_ft_lb: s
                .rigid_peak_bending_moment_n_m
                .map(|r| r.value / FT_LBF)
                .unwrap_or(0.0),
            elastic_increment_fraction: s.elastic_increment_fraction.unwrap_or(0.0),
            static_aeroelastic_factor: d.static_aeroelastic_factor,
            dynamic_amplification_factor: d.dynamic_amplification,
            dynamic_fraction_at_peak: if d.peak.parts.flexible_n_m != 0.0 {
                d.peak.parts.dynamic_increment_n_m / d.peak.parts.flexible_n_m
            } else {
                0.0
            },
            local_dynamic_amplification: paper
                .1
                .and_then(|t| d.local_dynamic_amplification(t, 1.0)),
            paper_elastic_figure: paper.2.into(),
        });
    }
    Ok(rows)
}

/// One row of the seed paper's Table I: trail, time (s), altitude range (ft), shear (1/s),
/// bending moment (ft-lb).
pub type TableIEntry = (&'static str, f64, (f64, f64), f64, f64);

/// The seed paper's Table I: trail, time (s), altitude range (ft), shear (1/s), bending
/// moment (ft-lb).
pub const TABLE_I: [TableIEntry; 5] = [
    ("C", 64.0, (22_000.0, 27_000.0), 0.021, -0.55e6),
    ("D", 76.0, (37_000.0, 40_000.0), 0.013, -0.30e6),
    ("E", 58.0, (19_000.0, 20_000.0), 0.020, -0.48e6),
    ("F", 75.0, (37_000.0, 39_000.0), 0.027, 0.31e6),
    ("G", 78.0, (32_000.0, 35_000.0), 0.017, 0.53e6),
];

/// One row of `lvwind table`: the paper's values beside the program's.
#[derive(Debug, Clone, Serialize)]
pub struct TableRow {
    /// Trail letter.
    pub trail: String,
    /// Paper: time of the peak (s).
    pub paper_time_s: f64,
    /// Paper: altitude range of the shear layer (ft).
    pub paper_layer_ft: (f64, f64),
    /// Paper: shear (1/s).
    pub paper_shear_per_s: f64,
    /// Paper: bending moment (ft-lb).
    pub paper_bending_moment_ft_lb: f64,
    /// Program: time of the peak bending moment (s).
    pub time_s: f64,
    /// Program: altitude of the peak (ft).
    pub altitude_ft: f64,
    /// Program: the profile's strongest layer at the paper's thickness (ft).
    pub layer_ft: (f64, f64),
    /// Program: its shear (1/s).
    pub shear_per_s: f64,
    /// Program: peak bending moment at the station of the paper's sign (ft-lb).
    pub bending_moment_ft_lb: f64,
    /// Program: peak of the other sign (ft-lb).
    pub opposite_bending_moment_ft_lb: f64,
    /// Program: the rigid vehicle's peak (ft-lb).
    pub rigid_bending_moment_ft_lb: f64,
    /// Program: the elastic increment as a fraction of the rigid peak, peak|M_flex| /
    /// peak|M_rigid| - 1 (the whole elastic increment, static and dynamic).
    pub elastic_increment_fraction: f64,
    /// Program: static aeroelastic factor peak|M_static-elastic| / peak|M_rigid|.
    pub static_aeroelastic_factor: f64,
    /// Program: dynamic amplification peak|M_flex| / peak|M_static-elastic|.
    pub dynamic_amplification_factor: f64,
    /// Program: the dynamic increment M_flex - M_static-elastic at the flexible peak, as a
    /// fraction of the peak.
    pub dynamic_fraction_at_peak: f64,
    /// Program: the local dynamic amplification max|M_flex| / max|M_static-elastic| within
    /// 1 s of the time the paper quotes a figure for (D 82 s, E 80 s), if it does.
    pub local_dynamic_amplification: Option<f64>,
    /// The paper's figure of the elastic response for this trail, in its words.
    pub paper_elastic_figure: String,
}

/// The seed paper's statements on the elastic response per trail: (trail, time the
/// statement refers to (s), what it says).
pub const PAPER_ELASTIC_FIGURES: [(&str, Option<f64>, &str); 5] = [
    ("C", None, "-"),
    ("D", Some(82.0), "8-10 % amplif., after max load"),
    ("E", Some(80.0), "about 30 % locally at 80 s"),
    ("F", None, "-"),
    ("G", None, "elastic modes about 3 % of peak"),
];
