//! The sounding's own atmosphere: pressure, temperature and humidity measured at the
//! levels of a sounding, turned into the density and speed of sound the flight needs, and
//! blended into the US Standard Atmosphere 1976 above the sounding's top.
//!
//! Between measured levels the temperature T is interpolated linearly in altitude and the
//! pressure p log-linearly (ln p linear: exact for an isothermal layer, and within 0.01 %
//! of the hydrostatic value over the 5 to 1,200 m spacing of real soundings); the vapour
//! pressure e linearly. The density is the ideal gas law with the virtual temperature:
//!
//! ```text
//! e   = 611.2 Pa * exp(17.67 Td / (Td + 243.5))     (Bolton 1980, Td the dew point in C)
//! T_v = T / (1 - (e / p)(1 - epsilon)),   epsilon = R_d / R_v = 0.62198
//! rho = p / (R_d T_v)
//! a   = sqrt(gamma R_d T)                           (dry air, from the temperature)
//! ```
//!
//! with R_d = 287.053 J/(kg K) and gamma = 1.4, the constants of [`crate::environment::atmosphere`].
//! Moisture raises a by 0.5 (T_v / T - 1), under 0.3 % even in saturated tropical air at
//! the ground and under 0.01 % above 5 km; it is neglected. A level without a dew point
//! is taken as dry.
//!
//! Below the lowest measured level (when it is above the pad) the air is isothermal at the
//! lowest level's temperature and hydrostatic. Above the top level z_top the US76 values at
//! the same height above mean sea level (pad elevation + h) are used with the measured
//! offset at the top faded out linearly over [`BLEND_DEPTH_M`]:
//!
//! ```text
//! s = min((h - z_top) / D, 1)
//! T = T76(z) + (T_top - T76(z_top)) (1 - s)
//! p = p76(z) * (1 + (p_top / p76(z_top) - 1)(1 - s))
//! ```
//!
//! so T and p are continuous at the top and are the standard's from D above it on (dry).

use crate::environment::atmosphere::{self, AtmosphereState, GAMMA, GAS_CONSTANT_AIR};
use serde::Serialize;

/// Depth D over which the measured offset from US76 at the top of a sounding is faded
/// out (m).
pub const BLEND_DEPTH_M: f64 = 2_000.0;
/// epsilon = R_d / R_v = M_w / M_d, the ratio of the molecular weights of water vapour
/// (18.01528 kg/kmol) and dry air (28.9644 kg/kmol).
pub const EPSILON: f64 = 18.01528 / 28.9644;

/// Which atmosphere a flight flies through.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum AtmosphereModel {
    /// The US Standard Atmosphere 1976 with the pad at sea level.
    #[default]
    Standard,
    /// The sounding's measured pressure and temperature (and humidity), blended into US76
    /// above its top; needs a profile that has them.
    Sounding,
}

/// Saturation vapour pressure over water at temperature `t_c` (C), e_s (Pa): Bolton (1980)
/// eq. 10; at the dew point it is the actual vapour pressure e.
pub fn vapour_pressure_pa(dewpoint_c: f64) -> f64 {
    611.2 * (17.67 * dewpoint_c / (dewpoint_c + 243.5)).exp()
}

/// Virtual temperature T_v (K) of air at temperature `t_k` (K), pressure `p_pa` (Pa) and
/// vapour pressure `e_pa` (Pa).
pub fn virtual_temperature_k(t_k: f64, p_pa: f64, e_pa: f64) -> f64 {
    t_k / (1.0 - (e_pa / p_pa) * (1.0 - EPSILON))
}

/// The measured air a profile carries: the atmosphere and the per-point measurements
/// (p Pa, T K, Td K) as read, one per point of the profile.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileAir {
    /// The atmosphere built from the levels with p and T.
    pub atmosphere: MeasuredAtmosphere,
    /// (p, T, Td) of each point of the profile.
    pub levels: Vec<(Option<f64>, Option<f64>, Option<f64>)>,
}

/// The measured air of a sounding, against geometric altitude above the pad.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeasuredAtmosphere {
    /// Geometric altitude above the pad of each level, h (m), strictly increasing.
    altitude_m: Vec<f64>,
    /// Temperature T (K).
    temperature_k: Vec<f64>,
    /// ln of the pressure p (Pa).
    ln_pressure: Vec<f64>,
    /// Vapour pressure e (Pa), 0 where no dew point was measured.
    vapour_pressure_pa: Vec<f64>,
    /// Elevation of the pad above mean sea level (m): where US76 is entered above the top.
    pub site_elevation_m: f64,
    /// Levels that carried a dew point.
    pub humidity_levels: usize,
}

impl MeasuredAtmosphere {
    /// The atmosphere of levels (h above the pad m, p Pa, T K, optional dew point K),
    /// h strictly increasing; at least two levels, p and T positive and finite. Returns
    /// `None` otherwise.
    pub fn new(
        levels: &[(f64, f64, f64, Option<f64>)],
        site_elevation_m: f64,
    ) -> Option<MeasuredAtmosphere> {
        if levels.len() < 2 || !site_elevation_m.is_finite() {
            return None;
        }
        let mut a = MeasuredAtmosphere {
            altitude_m: Vec::with_capacity(levels.len()),
            temperature_k: Vec::with_capacity(levels.len()),
            ln_pressure: Vec::with_capacity(levels.len()),
            vapour_pressure_pa: Vec::with_capacity(levels.len()),
            site_elevation_m,
            humidity_levels: 0,
        };
        for &(h, p, t, td) in levels {
            if !(h.is_finite() && p > 0.0 && p.is_finite() && t > 0.0 && t.is_finite()) {
                return None;
            }
            if a.altitude_m.last().is_some_and(|&last| h <= last) {
                return None;
            }
            let e = match td {
                Some(td) if td.is_finite() && td > 0.0 => {
                    a.humidity_levels += 1;
                    // the vapour pressure cannot exceed the total pressure
                    vapour_pressure_pa(td - 273.15).min(0.5 * p)
                }
                _ => 0.0,
            };
            a.altitude_m.push(h);
            a.temperature_k.push(t);
            a.ln_pressure.push(p.ln());
            a.vapour_pressure_pa.push(e);
        }
        Some(a)
    }

    /// Number of levels.
    pub fn len(&self) -> usize {
        self.altitude_m.len()
    }

    /// Always false (at least two levels).
    pub fn is_empty(&self) -> bool {
        self.altitude_m.is_empty()
    }

    /// Lowest measured level, h (m above the pad).
    pub fn bottom_m(&self) -> f64 {
        self.altitude_m[0]
    }

    /// Highest measured level, h (m above the pad).
    pub fn top_m(&self) -> f64 {
        *self.altitude_m.last().expect("at least two levels")
    }

    /// Temperature T (K), pressure p (Pa) and vapour pressure e (Pa) at `h` (m above the
    /// pad): the measured values, interpolated, extended or blended as the module says.
    pub fn thermodynamic_state(&self, h: f64) -> (f64, f64, f64) {
        let hs = &self.altitude_m;
        let n = hs.len();
        if h <= hs[0] {
            let t = self.temperature_k[0];
            let k = crate::units::G0 / (GAS_CONSTANT_AIR * t);
            let p = (self.ln_pressure[0] + k * (hs[0] - h)).exp();
            return (t, p, self.vapour_pressure_pa[0]);
        }
        if h >= hs[n - 1] {
            let (t_top, p_top) = (self.temperature_k[n - 1], self.ln_pressure[n - 1].exp());
            let z_top = (hs[n - 1] + self.site_elevation_m).clamp(0.0, atmosphere::TOP_GEOMETRIC_M);
            let z = (h + self.site_elevation_m).clamp(0.0, atmosphere::TOP_GEOMETRIC_M);
            let top = atmosphere::state(z_top).expect("clamped");
            let here = atmosphere::state(z).expect("clamped");
            let keep = 1.0 - ((h - hs[n - 1]) / BLEND_DEPTH_M).min(1.0);
            let t = here.temperature_k + (t_top - top.temperature_k) * keep;
            let p = here.pressure_pa * (1.0 + (p_top / top.pressure_pa - 1.0) * keep);
            return (t, p, self.vapour_pressure_pa[n - 1] * keep);
        }
        let j = hs.partition_point(|&x| x <= h);
        let (i0, i1) = (j - 1, j);
        let f = (h - hs[i0]) / (hs[i1] - hs[i0]);
        let lerp = |a: &[f64]| a[i0] + f * (a[i1] - a[i0]);
        (
            lerp(&self.temperature_k),
            lerp(&self.ln_pressure).exp(),
            lerp(&self.vapour_pressure_pa),
        )
    }

    /// The state of the measured air at `h` (m above the pad), in the standard
    /// atmosphere's terms: T, p, rho = p / (R_d T_v), a = sqrt(gamma R_d T).
    pub fn state(&self, h: f64) -> AtmosphereState {
        let h = h.max(0.0);
        let (t, p, e) = self.thermodynamic_state(h);
        let tv = virtual_temperature_k(t, p, e);
        AtmosphereState {
            altitude_m: h,
            geopotential_altitude_m: atmosphere::geopotential_altitude(h),
            temperature_k: t,
            pressure_pa: p,
            density_kg_m3: p / (GAS_CONSTANT_AIR * tv),
            speed_of_sound_m_s: (GAMMA * GAS_CONSTANT_AIR * t).sqrt(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_isothermal_dry_layer_is_exact_and_joins_us76() {
        // two levels of a dry isothermal atmosphere, hydrostatic: p = p0 exp(-g h / (R T))
        let t = 250.0;
        let k = crate::units::G0 / (GAS_CONSTANT_AIR * t);
        let a = MeasuredAtmosphere::new(
            &[
                (0.0, 90_000.0, t, None),
                (1000.0, 90_000.0 * (-k * 1000.0).exp(), t, None),
            ],
            0.0,
        )
        .unwrap();
        let s = a.state(400.0);
        let p = 90_000.0 * (-k * 400.0).exp();
        assert!((s.pressure_pa / p - 1.0).abs() < 1e-12);
        assert!((s.density_kg_m3 - p / (GAS_CONSTANT_AIR * t)).abs() < 1e-12);
        assert!((s.speed_of_sound_m_s - (1.4 * GAS_CONSTANT_AIR * t).sqrt()).abs() < 1e-9);
        // continuous at the top, the standard's from D above it
        let below = a.state(1000.0 - 1e-6);
        let above = a.state(1000.0 + 1e-6);
        assert!((below.pressure_pa / above.pressure_pa - 1.0).abs() < 1e-8);
        let far = a.state(1000.0 + BLEND_DEPTH_M + 10.0);
        let std = atmosphere::state(1000.0 + BLEND_DEPTH_M + 10.0).unwrap();
        assert!((far.pressure_pa / std.pressure_pa - 1.0).abs() < 1e-12);
        assert!((far.temperature_k - std.temperature_k).abs() < 1e-9);
    }

    #[test]
    fn humidity_lowers_the_density_by_the_virtual_temperature() {
        // 30 C dew point at 1000 hPa: e = 4,243 Pa (Bolton), T_v - T = 7.6 K at 30 C
        let e = vapour_pressure_pa(30.0);
        assert!((e - 4243.0).abs() < 5.0, "{e}");
        let tv = virtual_temperature_k(303.15, 100_000.0, e);
        assert!((tv - 303.15 - 303.15 * e / 100_000.0 * (1.0 - EPSILON)).abs() < 0.1);
        assert!(MeasuredAtmosphere::new(&[(0.0, 1.0, 1.0, None)], 0.0).is_none());
    }
}
