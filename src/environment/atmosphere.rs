//! US Standard Atmosphere 1976, 0 to 86 km geometric altitude.
//!
//! The seven geopotential layers up to 84.852 km geopotential (86 km geometric), with
//! their base temperatures and lapse rates; hydrostatic pressure in each layer; the ideal
//! gas law for density; a = sqrt(gamma R T) for the speed of sound. Geometric altitude z
//! is converted to geopotential altitude H = r0 z / (r0 + z) with r0 = 6356.766 km.
//! Below 86 km the molecular weight is constant (M0 = 28.9644 kg/kmol), so the kinetic
//! and molecular temperatures agree. Identical to the 1962 standard below 51 km.
//!
//! Validity: 0 <= z <= 86,000 m. Outside that range [`state`] returns an error instead
//! of extrapolating.

use thiserror::Error;

/// The standard's reference radius r0 for the geopotential conversion (m): 6,356.766 km,
/// a parameter of US76 by definition (the standard's effective Earth radius at 45.5425 deg
/// latitude, where the sea-level gravity is g0), not the Earth radius of the flight's gravity ([`crate::environment::EARTH_RADIUS_M`]).
pub const GEOPOTENTIAL_R0_M: f64 = 6_356_766.0;
/// Sea-level standard gravity, g0 (m/s^2).
pub const G0: f64 = crate::units::G0;
/// Universal gas constant as used by the 1976 standard, R* (J/(kmol K)).
pub const UNIVERSAL_GAS_CONSTANT: f64 = 8_314.32;
/// Mean molecular weight of sea-level air, M0 (kg/kmol).
pub const MOLECULAR_WEIGHT: f64 = 28.9644;
/// Specific gas constant of air, R = R*/M0 (J/(kg K)).
pub const GAS_CONSTANT_AIR: f64 = UNIVERSAL_GAS_CONSTANT / MOLECULAR_WEIGHT;
/// Ratio of specific heats of air, gamma.
pub const GAMMA: f64 = 1.4;
/// Highest geometric altitude covered, m.
pub const TOP_GEOMETRIC_M: f64 = 86_000.0;

/// Layer bases: geopotential altitude (m'), and lapse rate (K/m') above it.
const LAYERS: [(f64, f64); 7] = [
    (0.0, -0.0065),
    (11_000.0, 0.0),
    (20_000.0, 0.001),
    (32_000.0, 0.0028),
    (47_000.0, 0.0),
    (51_000.0, -0.0028),
    (71_000.0, -0.002),
];
const SEA_LEVEL_TEMPERATURE: f64 = 288.15;
const SEA_LEVEL_PRESSURE: f64 = 101_325.0;

/// The state of the standard atmosphere at one altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AtmosphereState {
    /// Geometric altitude z (m).
    pub altitude_m: f64,
    /// Geopotential altitude H (m').
    pub geopotential_altitude_m: f64,
    /// Temperature T (K).
    pub temperature_k: f64,
    /// Static pressure p (Pa).
    pub pressure_pa: f64,
    /// Density rho (kg/m^3).
    pub density_kg_m3: f64,
    /// Speed of sound a (m/s).
    pub speed_of_sound_m_s: f64,
}

/// An altitude outside the range of the standard.
#[derive(Debug, Clone, Error, PartialEq)]
#[error("altitude {altitude_m:.1} m is outside the US Standard Atmosphere 1976 range 0 to 86,000 m (geometric)")]
pub struct OutOfRange {
    /// The altitude asked for (m).
    pub altitude_m: f64,
}

/// Geopotential altitude H (m') of the geometric altitude `z_m` (m).
pub fn geopotential_altitude(z_m: f64) -> f64 {
    GEOPOTENTIAL_R0_M * z_m / (GEOPOTENTIAL_R0_M + z_m)
}

/// Base temperature and pressure of each layer, computed once from the sea-level values.
fn layer_bases() -> &'static [(f64, f64); 7] {
    use std::sync::OnceLock;
    static BASES: OnceLock<[(f64, f64); 7]> = OnceLock::new();
    BASES.get_or_init(|| {
        let mut out = [(0.0, 0.0); 7];
        let (mut t, mut p) = (SEA_LEVEL_TEMPERATURE, SEA_LEVEL_PRESSURE);
        for i in 0..7 {
            out[i] = (t, p);
            if i + 1 < 7 {
                let dh = LAYERS[i + 1].0 - LAYERS[i].0;
                let (tn, pn) = layer_step(t, p, LAYERS[i].1, dh);
                t = tn;
                p = pn;
            }
        }
        out
    })
}

/// Temperature and pressure a height `dh` (m') above a layer base at (t, p) with lapse rate `lapse`.
fn layer_step(t: f64, p: f64, lapse: f64, dh: f64) -> (f64, f64) {
    let k = G0 / GAS_CONSTANT_AIR;
    if lapse == 0.0 {
        (t, p * (-k * dh / t).exp())
    } else {
        let tn = t + lapse * dh;
        (tn, p * (t / tn).powf(k / lapse))
    }
}

/// The standard atmosphere at geometric altitude `altitude_m` (m).
///
/// Returns [`OutOfRange`] below 0 m or above 86,000 m (or for a non-finite altitude).
pub fn state(altitude_m: f64) -> Result<AtmosphereState, OutOfRange> {
    if !(0.0..=TOP_GEOMETRIC_M).contains(&altitude_m) {
        return Err(OutOfRange { altitude_m });
    }
    let h = geopotential_altitude(altitude_m);
    let i = LAYERS.iter().rposition(|(base, _)| h >= *base).unwrap_or(0);
    let (tb, pb) = layer_bases()[i];
    let (t, p) = layer_step(tb, pb, LAYERS[i].1, h - LAYERS[i].0);
    Ok(AtmosphereState {
        altitude_m,
        geopotential_altitude_m: h,
        temperature_k: t,
        pressure_pa: p,
        density_kg_m3: p / (GAS_CONSTANT_AIR * t),
        speed_of_sound_m_s: (GAMMA * GAS_CONSTANT_AIR * t).sqrt(),
    })
}

/// A table of states from 0 to `top_m` (inclusive where it falls on the grid) every `step_m`.
///
/// Errors when the step is not positive or the top is outside the standard's range.
pub fn table(step_m: f64, top_m: f64) -> Result<Vec<AtmosphereState>, OutOfRange> {
    if !(step_m > 0.0 && step_m.is_finite()) {
        return Err(OutOfRange { altitude_m: step_m });
    }
    state(top_m)?;
    let n = (top_m / step_m + 1e-9).floor() as usize;
    (0..=n).map(|i| state(i as f64 * step_m)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    /// MODEL.md's oracles: geometric km, T K, p Pa, rho kg/m^3, a m/s (US Standard Atmosphere 1976 tables).
    const ORACLES: [(f64, f64, f64, f64, f64); 3] = [
        (0.0, 288.15, 101_325.0, 1.22500, 340.29),
        (10.0, 223.25, 26_500.0, 0.41351, 299.53),
        (20.0, 216.65, 5_529.3, 0.088910, 295.07),
    ];

    #[test]
    fn matches_the_published_table_within_0_01_percent() {
        for (km, t, p, rho, a) in ORACLES {
            let s = state(km * 1000.0).unwrap();
            assert!(
                rel(s.temperature_k, t) < 1e-4,
                "T at {km} km: {}",
                s.temperature_k
            );
            assert!(
                rel(s.pressure_pa, p) < 1e-4,
                "p at {km} km: {}",
                s.pressure_pa
            );
            assert!(
                rel(s.density_kg_m3, rho) < 1e-4,
                "rho at {km} km: {}",
                s.density_kg_m3
            );
            assert!(
                rel(s.speed_of_sound_m_s, a) < 1e-4,
                "a at {km} km: {}",
                s.speed_of_sound_m_s
            );
        }
    }

    #[test]
    fn upper_layers_match_the_published_table() {
        // US Standard Atmosphere 1976, table I: 50 km: 270.65 K, 79.779 Pa; 80 km: 198.64 K, 1.0524 Pa.
        let s = state(50_000.0).unwrap();
        assert!(rel(s.temperature_k, 270.65) < 1e-4);
        assert!(rel(s.pressure_pa, 79.779) < 1e-3);
        let s = state(80_000.0).unwrap();
        assert!(rel(s.temperature_k, 198.64) < 1e-4);
        assert!(rel(s.pressure_pa, 1.0524) < 1e-3);
    }

    #[test]
    fn pressure_is_continuous_at_layer_bases() {
        for (base, _) in LAYERS.iter().skip(1) {
            // geometric altitude of the geopotential base
            let z = GEOPOTENTIAL_R0_M * base / (GEOPOTENTIAL_R0_M - base);
            let below = state(z - 1e-3).unwrap();
            let above = state(z + 1e-3).unwrap();
            assert!(rel(below.pressure_pa, above.pressure_pa) < 1e-6);
            assert!((below.temperature_k - above.temperature_k).abs() < 1e-4);
        }
    }

    #[test]
    fn refuses_to_extrapolate() {
        assert!(state(-1.0).is_err());
        assert!(state(86_000.1).is_err());
        assert!(state(f64::NAN).is_err());
        assert!(state(86_000.0).is_ok());
        let e = state(90_000.0).unwrap_err().to_string();
        assert!(e.contains("outside"), "{e}");
    }

    #[test]
    fn table_covers_the_range() {
        let t = table(1000.0, 86_000.0).unwrap();
        assert_eq!(t.len(), 87);
        assert!(table(0.0, 1000.0).is_err());
        assert!(table(1000.0, 90_000.0).is_err());
    }
}
