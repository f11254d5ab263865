//! The peak of a quantity over a flight's samples: the one fold every summary uses.

use super::Sample;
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
    let mut best = Peak {
        value: 0.0,
        time_s: 0.0,
        altitude_m: 0.0,
    };
    for s in samples {
        let v = f(s);
        if v.abs() > best.value.abs() {
            best = Peak {
                value: v,
                time_s: s.time_s,
                altitude_m: s.altitude_m,
            };
        }
    }
    best
}
