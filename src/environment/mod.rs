//! The environment the vehicle flies in, the wind apart: the US Standard Atmosphere 1976,
//! a sounding's measured air, and gravity.

pub mod atmosphere;
pub mod gravity;
pub mod sounding_air;
