//! Propellant slosh: the spring-mass analog of the first sloshing mode of a liquid in an
//! upright circular cylindrical tank with a flat bottom (Abramson, NASA SP-106, 1966;
//! Dodge, 2000).
//!
//! For a tank of radius R with liquid depth h, xi1 = 1.841184 (the first root of J1'):
//! - slosh frequency: w^2 = (xi1 a_x / R) tanh(xi1 h / R), with a_x the axial specific
//!   force (thrust - drag)/m along the body, not g0;
//! - slosh mass: m_1 / m_liquid = 2 tanh(xi1 h/R) / (xi1 (xi1^2 - 1) h/R);
//! - height of the slosh mass above the tank bottom: h - (2R/xi1) tanh(xi1 h / (2R)).
//!
//! Validity: linear sloshing (small amplitudes), flat bottom, no baffles (damping is an
//! input), h/R above about 0.1 (shallower liquids are not a first-stage flight condition).

/// First root of the derivative of the Bessel function J1, xi1.
pub const XI1: f64 = 1.841_184;

/// The spring-mass analog of one tank's fundamental slosh mode at one fill level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SloshAnalog {
    /// Slosh mass m_k (kg).
    pub slosh_mass_kg: f64,
    /// Non-sloshing (fixed) liquid mass m_liquid - m_k (kg).
    pub fixed_mass_kg: f64,
    /// Height of the slosh mass above the tank bottom (m).
    pub slosh_height_m: f64,
    /// w_k^2 / a_x = (xi1 / R) tanh(xi1 h / R) (1/m): multiply by the axial specific force
    /// a_x (m/s^2) to get the squared slosh frequency (rad^2/s^2).
    pub frequency_squared_per_accel: f64,
}

impl SloshAnalog {
    /// The slosh frequency w_k (rad/s) under the axial specific force `axial_accel` (m/s^2).
    /// Zero (no restoring force) when the axial specific force is not positive.
    pub fn frequency_rad_s(&self, axial_accel: f64) -> f64 {
        (self.frequency_squared_per_accel * axial_accel.max(0.0)).sqrt()
    }
}

/// The spring-mass analog of `liquid_mass_kg` (kg) of liquid filling a cylinder of radius
/// `radius_m` (m) to depth `depth_m` (m). A tank with no liquid has no slosh mass.
pub fn cylinder_analog(radius_m: f64, depth_m: f64, liquid_mass_kg: f64) -> SloshAnalog {
    if depth_m <= 0.0 || liquid_mass_kg <= 0.0 {
        return SloshAnalog {
            slosh_mass_kg: 0.0,
            fixed_mass_kg: 0.0,
            slosh_height_m: 0.0,
            frequency_squared_per_accel: XI1 / radius_m,
        };
    }
    let hr = depth_m / radius_m;
    let t = (XI1 * hr).tanh();
    let fraction = 2.0 * t / (XI1 * (XI1 * XI1 - 1.0) * hr);
    let slosh = liquid_mass_kg * fraction.min(1.0);
    SloshAnalog {
        slosh_mass_kg: slosh,
        fixed_mass_kg: liquid_mass_kg - slosh,
        slosh_height_m: depth_m - (2.0 * radius_m / XI1) * (XI1 * hr / 2.0).tanh(),
        frequency_squared_per_accel: XI1 / radius_m * t,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::G0;

    #[test]
    fn matches_abramsons_oracles() {
        // MODEL.md / SP-106: h/R = 1: w^2 R/g = 1.7508, m_k/m = 0.4322 (0.6595 Hz for R = 1 m);
        // h/R = 2: 1.8389 and 0.2270.
        let a = cylinder_analog(1.0, 1.0, 1.0);
        assert!((a.frequency_squared_per_accel * 1.0 - 1.7508).abs() < 1e-4);
        assert!((a.slosh_mass_kg - 0.4322).abs() < 1e-4);
        let f_hz = a.frequency_rad_s(G0) / (2.0 * std::f64::consts::PI);
        assert!((f_hz - 0.6595).abs() < 1e-4, "{f_hz}");
        let b = cylinder_analog(1.0, 2.0, 1.0);
        assert!((b.frequency_squared_per_accel - 1.8389).abs() < 1e-4);
        assert!((b.slosh_mass_kg - 0.2270).abs() < 1e-4);
        // scaling: the same h/R in a tank twice as wide: w^2 R/g unchanged, mass fraction too
        let c = cylinder_analog(2.0, 4.0, 8.0);
        assert!((c.frequency_squared_per_accel * 2.0 - 1.8389).abs() < 1e-4);
        assert!((c.slosh_mass_kg / 8.0 - 0.2270).abs() < 1e-4);
    }

    #[test]
    fn slosh_mass_sits_near_the_surface_of_a_deep_tank() {
        // deep liquid: the slosh mass is 2R/xi1 = 1.086 R below the surface
        let a = cylinder_analog(1.0, 10.0, 1.0);
        assert!((a.slosh_height_m - (10.0 - 2.0 / XI1)).abs() < 1e-6);
        // deep-tank limit of the mass fraction (tanh -> 1): 2 R / (xi1 (xi1^2 - 1) h)
        let deep = 2.0 / (XI1 * (XI1 * XI1 - 1.0) * 10.0);
        assert!(
            (a.slosh_mass_kg - deep).abs() < 1e-12,
            "{} vs {deep}",
            a.slosh_mass_kg
        );
        assert!((a.fixed_mass_kg - (1.0 - deep)).abs() < 1e-12);
        assert_eq!(cylinder_analog(1.0, 0.0, 0.0).slosh_mass_kg, 0.0);
        assert_eq!(a.frequency_rad_s(-1.0), 0.0);
    }
}
