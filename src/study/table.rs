//! The seed paper's Table I: trails C to G flown as studies (with their references) and
//! set beside the paper's peak bending moments, times and shear layers.

use super::{study, Role, StudyError, StudyOptions};
use crate::analysis::summary::Peak;
use crate::flight::{FlightOptions, Sample};
use crate::report::{self, TableRow};
use crate::units::{FT, FT_LBF};
use crate::vehicle::Vehicle;
use crate::wind;
use crate::{Error, Result};
use std::path::{Path, PathBuf};

/// The peak of the bending moment at the load station of one sign (`sign` 1 or -1): the
/// sample where `sign` x M is largest (zero at lift-off if M never has that sign).
fn signed_peak(samples: &[Sample], sign: f64) -> Peak {
    // the magnitude fold over the moment's part of that sign, then the sign back
    let p = crate::analysis::peak::peak_by(samples, |x| (x.bending_moment_n_m * sign).max(0.0));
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
/// Table I beside the program's values.
pub fn table_rows(vehicle: &Vehicle, dir: Option<&Path>) -> Result<Vec<TableRow>> {
    let mut rows = Vec::new();
    for (letter, t, layer, shear, bm) in report::TABLE_I {
        let (p, path) = trail_profile(letter, dir)?;
        let o = StudyOptions::new(FlightOptions::default(), true);
        let st = study(vehicle, Some(&p), &o).map_err(|e| trail_error(letter, e))?;
        let (flex, s) = (&st.flight, &st.summary);
        let d = flex
            .decomposition
            .as_ref()
            .ok_or_else(|| Error::Run(format!("trail {letter}: no decomposition")))?;
        let paper = report::PAPER_ELASTIC_FIGURES
            .iter()
            .find(|x| x.0 == letter)
            .copied()
            .unwrap_or((letter, None, "-"));
        // the paper lists the peak of one sign (F and G: "about +-300,000 / +-500,000"):
        // compare the peak of the paper's sign, and show the other
        let same_sign = signed_peak(&flex.samples, bm.signum());
        let opposite = signed_peak(&flex.samples, -bm.signum());
        let l = wind::analysis::max_shear(&p, (layer.1 - layer.0) * FT).ok_or_else(|| {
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
            dynamic_amplification: s.dynamic_amplification.unwrap_or(0.0),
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
