//! The launch verdict: a measured wind flown and its loads judged against the vehicle's
//! allowables, with an increment for the wind changing between the balloon and the launch.
//!
//! The flight through the sounding is flown as `lvwind run` flies it ([`super::study`],
//! without references), its loads are raised by the persistence increment and their margins
//! of safety computed ([`crate::analysis::structural_margins`]). With an earlier sounding of
//! the same day the increment is the load change between the two flights, station by
//! station ([`crate::analysis::persistence_increment`]): the wind is taken to change by as
//! much again before the launch. Without one it is a fraction of each load
//! ([`crate::analysis::statistical_increment`]). The verdict is GO when every margin of
//! safety is at least zero and the model trusts the flight, NO-GO when a margin is negative;
//! a flight the model cannot trust gets no verdict (an error).

use super::{study, Study, StudyError, StudyOptions};
use crate::analysis::{FlightMargins, MarginPoint};
use crate::vehicle::Vehicle;
use crate::wind::WindProfile;
use serde::Serialize;

/// How the verdict protects against the wind changing before the launch.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Persistence {
    /// The load change from an earlier sounding (named), added again.
    Measured {
        /// The earlier sounding, as named.
        earlier: String,
        /// Hours between the two soundings' releases, when both carry a date.
        hours_before: Option<f64>,
    },
    /// A fraction of each load.
    Statistical {
        /// The fraction of each load's envelope added.
        fraction: f64,
    },
}

/// What the verdict flies with.
#[derive(Debug, Clone)]
pub struct VerdictOptions {
    /// The study of each flight (the later one and, when given, the earlier one).
    pub study: StudyOptions,
    /// The statistical increment's fraction, used without an earlier sounding.
    pub persistence_fraction: f64,
}

/// The launch verdict.
#[derive(Debug, Clone, Serialize)]
pub struct Verdict {
    /// GO: every margin of safety, the increment included, is at least zero.
    pub go: bool,
    /// The limiting margin (the smallest), the increment included.
    pub limiting: MarginPoint,
    /// The margins with the increment: by indicator and by section.
    pub margins: FlightMargins,
    /// The smallest margin without the increment (the sounding's own loads).
    pub without_increment: Option<MarginPoint>,
    /// How the increment was found.
    pub persistence: Persistence,
    /// The flight's trust warnings (none untrusted: an untrusted flight has no verdict).
    pub warnings: Vec<crate::analysis::FlightWarning>,
}

/// Why there is no verdict.
#[derive(Debug)]
pub enum VerdictError {
    /// The vehicle file has no `[allowables]`.
    NoAllowables(String),
    /// A flight failed.
    Flight(StudyError),
    /// No judged load is positive (nothing to judge).
    NothingLoaded,
    /// The model cannot trust the flight (the first untrusted warning's message, and which
    /// flight: "the flight" or "the earlier flight").
    Untrusted(String),
}

impl std::fmt::Display for VerdictError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            VerdictError::NoAllowables(v) => write!(
                f,
                "vehicle '{v}' has no [allowables] section: a verdict needs its structural capability (see assets/booster.toml)"
            ),
            VerdictError::Flight(e) => write!(f, "{e}"),
            VerdictError::NothingLoaded => write!(f, "no load with an allowable is positive in the flight: nothing to judge"),
            VerdictError::Untrusted(m) => write!(f, "no verdict: the model cannot trust {m}"),
        }
    }
}

fn untrusted(s: &Study, which: &str) -> Result<(), VerdictError> {
    match s.summary.warnings.iter().find(|w| w.untrusted) {
        Some(w) => Err(VerdictError::Untrusted(format!("{which}: {}", w.message))),
        None => Ok(()),
    }
}

/// The verdict on `vehicle` flying `profile`, with `earlier` (an earlier sounding of the
/// same day, and how it is named) for the persistence increment; `hours_before` the time
/// between the two releases when known.
pub fn launch_verdict(
    vehicle: &Vehicle,
    profile: &WindProfile,
    earlier: Option<(&WindProfile, String, Option<f64>)>,
    o: &VerdictOptions,
) -> Result<(Verdict, Study), VerdictError> {
    if vehicle.allowables.is_none() {
        return Err(VerdictError::NoAllowables(vehicle.name.clone()));
    }
    let (later, before) = rayon::join(
        || study(vehicle, Some(profile), &o.study),
        || {
            earlier
                .as_ref()
                .map(|(p, _, _)| study(vehicle, Some(p), &o.study))
        },
    );
    let later = later.map_err(VerdictError::Flight)?;
    untrusted(&later, "the flight")?;
    let (increment, persistence) = match (before, earlier) {
        (Some(b), Some((_, name, hours))) => {
            let b = b.map_err(VerdictError::Flight)?;
            untrusted(&b, "the earlier flight")?;
            let source = format!("the load change from the earlier sounding {name}");
            (
                crate::analysis::persistence_increment(vehicle, &later.flight, &b.flight, source),
                Persistence::Measured {
                    earlier: name,
                    hours_before: hours,
                },
            )
        }
        _ => {
            let f = o.persistence_fraction;
            let source = format!(
                "{:.0} % of the bending part of each load (statistical)",
                100.0 * f
            );
            (
                crate::analysis::statistical_increment(vehicle, &later.flight, f, source),
                Persistence::Statistical { fraction: f },
            )
        }
    };
    let margins = crate::analysis::structural_margins(vehicle, &later.flight, Some(&increment))
        .expect("the vehicle has allowables");
    let limiting = margins.minimum.clone().ok_or(VerdictError::NothingLoaded)?;
    let without_increment = later
        .summary
        .structural_margins
        .as_ref()
        .and_then(|m| m.minimum.clone());
    let verdict = Verdict {
        go: limiting.margin_of_safety >= 0.0,
        limiting,
        margins,
        without_increment,
        persistence,
        warnings: later.summary.warnings.clone(),
    };
    Ok((verdict, later))
}
