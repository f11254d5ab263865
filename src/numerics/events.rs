//! Stops as events: the time inside an integration step at which a state component
//! crosses a level, found on the step's dense output, so that a stop does not depend on
//! the output sample rate.

use crate::numerics::Integrator;

/// The time in (t0, t1] of the last accepted step of `integ` at which component `i`
/// reaches `level` from below, when its end value `x1` is at or above it (None otherwise,
/// or when it was already above it at t0). Bisection on the fourth-order continuous
/// extension to 1e-9 s or 60 halvings.
pub fn crossing(
    integ: &Integrator,
    (t0, t1): (f64, f64),
    x1: f64,
    i: usize,
    level: f64,
) -> Option<f64> {
    if !(x1 >= level) || !(t1 > t0) {
        return None;
    }
    let mut buf = vec![0.0; integ.dimension()];
    let mut at = |t: f64| {
        integ.interpolate(t, &mut buf);
        buf[i]
    };
    if at(t0) >= level {
        return None;
    }
    let (mut lo, mut hi) = (t0, t1);
    for _ in 0..60 {
        if hi - lo <= 1e-9 {
            break;
        }
        let mid = 0.5 * (lo + hi);
        if at(mid) >= level {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(hi)
}
