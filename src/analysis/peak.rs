//! The peak of a quantity over a flight's samples: the one fold every summary uses.

use crate::flight::Sample;
use serde::Serialize;

/// A peak of one quantity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Peak {
    /// The signed value at the peak of its magnitude.
    pub value: f64,
    /// Time (s).
    pub time_s: f64,
    /// Altitude (m).
    pub altitude_m: f64,
}

/// The sample of `samples` where |`f`| is largest (the first of equal ones), with the value
/// of `f` there; zero at t = 0 for no samples or a quantity that is zero throughout.
pub fn peak_by(samples: &[Sample], f: impl Fn(&Sample) -> f64) -> Peak {
    peak_of(samples.iter().map(|s| (f(s), s.time_s, s.altitude_m)))
}

/// The peak of |value| over `(value, time s, altitude m)` triples (the first of equal ones);
/// zero at t = 0 for none or all zero.
pub fn peak_of(values: impl IntoIterator<Item = (f64, f64, f64)>) -> Peak {
    let mut best = Peak {
        value: 0.0,
        time_s: 0.0,
        altitude_m: 0.0,
    };
    for (value, time_s, altitude_m) in values {
        if value.abs() > best.value.abs() {
            best = Peak {
                value,
                time_s,
                altitude_m,
            };
        }
    }
    best
}
