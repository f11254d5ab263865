//! The environment the vehicle flies in, the wind apart: the US Standard Atmosphere 1976,
//! a sounding's measured air, and gravity.

pub mod atmosphere;
mod gravity;
mod sounding_air;

pub use gravity::{Gravity, EARTH_RADIUS_M};
pub use sounding_air::{
    vapour_pressure_pa, virtual_temperature_k, AtmosphereModel, MeasuredAtmosphere, ProfileAir,
    BLEND_DEPTH_M, EPSILON,
};
