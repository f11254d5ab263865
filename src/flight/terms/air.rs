//! The air at the vehicle: the atmosphere and the wind at the reference point's altitude,
//! the air-relative velocity, airspeed, Mach number, dynamic pressure and the angles of
//! attack.
//!
//! With the in-plane wind W (tailwind positive, along +X) and the body axes at attitude
//! theta: u_a = u - W cos(theta), v_a = v + W sin(theta), V_a = |(u_a, v_a)|,
//! q = rho V_a^2 / 2, M = V_a / a, alpha_t = atan2(-v_a, u_a), alpha = atan2(-v, u)
//! ([`rigid_angle_of_attack`]).

use crate::environment::atmosphere;
use crate::flight::ModelOptions;
use crate::flight::StateLayout;

/// The air data at one evaluation.
#[derive(Debug, Clone, Copy)]
pub struct AirData {
    /// Altitude h (m).
    pub altitude_m: f64,
    /// Gravity g at the altitude (m/s^2).
    pub gravity_m_s2: f64,
    /// Ambient pressure p (Pa).
    pub pressure_pa: f64,
    /// Density rho (kg/m^3).
    pub density_kg_m3: f64,
    /// In-plane wind W (m/s, tailwind positive).
    pub wind_m_s: f64,
    /// Air-relative velocity in body axes (u_a, v_a) (m/s).
    pub air_velocity_m_s: [f64; 2],
    /// Airspeed V_a (m/s).
    pub airspeed_m_s: f64,
    /// Mach number M.
    pub mach: f64,
    /// Dynamic pressure q (Pa).
    pub dynamic_pressure_pa: f64,
    /// Total angle of attack alpha_t (rad).
    pub alpha_total_rad: f64,
}

/// The rigid angle of attack alpha = atan2(-v, u) (rad) of the body velocity (u, v) (m/s):
/// the angle without the wind (zero at rest). Only the outputs read it.
pub fn rigid_angle_of_attack(u: f64, v: f64) -> f64 {
    // |(u, v)| > 1e-9 m/s, without the square root
    if u * u + v * v > 1e-18 {
        (-v).atan2(u)
    } else {
        0.0
    }
}

/// The air data at state `x` of a flight with `options` through `profile` (None: calm air),
/// with sin/cos of the attitude `(sin, cos)`; `wind` gives the in-plane wind W (m/s) at an
/// altitude (the profile's, reduced by the wind mode and scale, plus any offset).
pub fn air_data(
    options: &ModelOptions,
    profile: Option<&crate::wind::WindProfile>,
    wind: impl Fn(f64) -> f64,
    x: &[f64],
    (sth, cth): (f64, f64),
) -> AirData {
    let (u, vv) = (x[StateLayout::U], x[StateLayout::V]);
    let h = x[StateLayout::Z];
    // a NaN altitude (a diverged state) is evaluated at the pad: the derivative comes out
    // NaN and the integrator stops the flight naming the freedom (no panic)
    let h_atm = if h.is_nan() { 0.0 } else { h };
    let mut atm = atmosphere::state(h_atm.clamp(0.0, atmosphere::TOP_GEOMETRIC_M))
        .unwrap_or_else(|_| atmosphere::state(0.0).expect("sea level is in the table"));
    if let Some(air) = crate::wind::measured(options.atmosphere, profile) {
        atm = air.state(h_atm);
    }
    if options.vacuum {
        atm.pressure_pa = 0.0;
        atm.density_kg_m3 = 0.0;
    }
    let g = options.gravity.at(h);
    let w = wind(h);
    let ua = u - w * cth;
    let va = vv + w * sth;
    let vair = ua.hypot(va);
    AirData {
        altitude_m: h,
        gravity_m_s2: g,
        pressure_pa: atm.pressure_pa,
        density_kg_m3: atm.density_kg_m3,
        wind_m_s: w,
        air_velocity_m_s: [ua, va],
        airspeed_m_s: vair,
        mach: vair / atm.speed_of_sound_m_s,
        dynamic_pressure_pa: 0.5 * atm.density_kg_m3 * vair * vair,
        alpha_total_rad: if vair > 1e-9 { (-va).atan2(ua) } else { 0.0 },
    }
}
