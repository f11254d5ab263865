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
pub use pair::{Lane, Pair};
pub use signal::{first_time_reaching, next_after, oscillatory_part, Line};
