//! Gravity: the flight's model of the gravitational acceleration against altitude, and the
//! one Earth radius of lvwind.
//!
//! The vehicle flies over a flat Earth (pitch plane, no rotation); only the magnitude of
//! gravity falls with altitude, as the inverse square of the distance from the Earth's
//! centre. The US Standard Atmosphere's geopotential conversion uses its own reference
//! radius r0, a parameter of that standard ([`crate::environment::atmosphere::GEOPOTENTIAL_R0_M`]), not a
//! second Earth radius.

use crate::units::G0;

/// The Earth radius Re (m): the IUGG mean radius R1 = (2a + b) / 3 = 6,371,008.8 m of the
/// WGS 84 ellipsoid. The flights are over a flat Earth at no particular latitude, so the
/// radius of the sphere of the Earth's volume-average is the one that fits; g0 = 9.80665
/// m/s^2 at h = 0 is the standard gravity, not a latitude's.
pub const EARTH_RADIUS_M: f64 = 6_371_008.8;

/// The gravity model.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Gravity {
    /// g = g0 (Re / (Re + h))^2, Re = [`EARTH_RADIUS_M`].
    InverseSquare,
    /// g = g0 = 9.80665 m/s^2.
    Constant,
    /// No gravity (for verification).
    Off,
}

impl Gravity {
    /// The gravitational acceleration g (m/s^2) at altitude `h` (m).
    pub fn at(self, h: f64) -> f64 {
        match self {
            Gravity::InverseSquare => {
                let r = EARTH_RADIUS_M / (EARTH_RADIUS_M + h.max(0.0));
                G0 * r * r
            }
            Gravity::Constant => G0,
            Gravity::Off => 0.0,
        }
    }
}
