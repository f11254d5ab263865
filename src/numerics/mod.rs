//! Numerical tools with no physics in them: the adaptive Runge-Kutta integrator, event
//! location, interpolation, the signal helpers, zero-phase band filtering and the sine and
//! cosine of degrees.

mod angle;
mod events;
mod filter;
mod integrate;
mod interpolation;
mod norm;
mod pair;
mod signal;

pub use angle::sin_cos_deg;
pub use events::crossing;
pub use filter::{band_split, butterworth_lowpass, filtfilt, Biquad, BUTTERWORTH_ORDER};
pub use integrate::{IntegrationError, IntegrationStats, Integrator, OdeSystem, Tolerances};
pub use interpolation::{
    count_below, interval_index, interval_index_near, lerp, linear_moments, mean_step, Located,
    Table,
};
pub use norm::norm2;
pub(crate) use norm::norm2_both_branches;
pub use pair::{Lane, Pair};
pub use signal::{first_time_reaching, next_after, oscillatory_part, Line};

/// `$call` with the constant `$c` equal to `$value` where that is one of the literals in
/// the brackets, else to `$max`: a count known at run time made a constant, so that the
/// loops over it unroll (the mode counts of the sums and the loads, the mass matrix's block
/// sizes).
macro_rules! with_const {
    ($value:expr, $c:ident in [$($n:literal)*] else $max:expr => $call:expr) => {
        match $value {
            $($n => {
                const $c: usize = $n;
                $call
            })*
            _ => {
                const $c: usize = $max;
                $call
            }
        }
    };
}
pub(crate) use with_const;

/// A uniform number in [-0.5, 0.5) from a 64-bit linear congruential generator (Knuth's
/// MMIX constants) advanced in `seed`: the unit tests' reproducible random inputs.
#[cfg(test)]
pub(crate) fn test_uniform(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
}
