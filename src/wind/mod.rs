//! Wind profiles: horizontal wind against altitude, their file format, their analysis
//! (peak, shear, RMS vector differences) and 1-cosine gusts.
//!
//! A [`WindProfile`] holds the measured points in SI: geometric altitude (m), the east
//! and north components of the wind vector (m/s, the direction the air moves *toward*)
//! and the speed (m/s). Between points it is interpolated linearly; below the lowest
//! point it is extended linearly to zero at the surface, as the seed paper did; above
//! the top point the last value holds, and [`WindProfile::top_m`] tells the flight where
//! the measured data end.

mod analysis;
mod date;
mod gust;
pub mod io;
mod profile;
mod shipped;
pub mod synth;

pub use analysis::{max_shear, peak_wind, rms_vector_difference, PeakWind, ShearLayer};
pub use date::ReleaseTime;
pub use gust::{check_gust, check_gust_amplitude, superpose, GustError, OneMinusCosineGust};
pub use io::{load_profile_or_default, shipped_profile};
pub use profile::{
    components_from_direction, direction_from_components, measured, InPlaneCursor, PointsError,
    ProfileMetadata, VectorCursor, WindAxes, WindMode, WindProfile, WindSample,
};
pub use shipped::{DEFAULT_PROFILE, SHIPPED_PROFILES};

pub use io::csv::{parse_profile, ProfileError};
pub use io::load_profile;
