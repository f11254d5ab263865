//! The air at the vehicle: the atmosphere and the wind at the reference point's altitude,
//! the air-relative velocity, airspeed, Mach number, dynamic pressure and the angles of
//! attack.
//!
//! With the in-plane wind W (tailwind positive, along +X) and the body axes at attitude
//! theta: u_a = u - W cos(theta), v_a = v + W sin(theta), V_a = |(u_a, v_a)|,
//! q = rho V_a^2 / 2, M = V_a / a, alpha_t = atan2(-v_a, u_a), alpha = atan2(-v, u)
//! ([`rigid_angle_of_attack`]).
//!
//! Flown in both planes (the vector wind), with the crosswind W_c (along +Y, the left of
//! the flight azimuth), the yaw attitude psi and the yaw-normal body velocity w
//! (docs/equations.md, "The yaw plane"):
//!
//!   u_a = u - W cos(theta) cos(psi) + W_c sin(psi),
//!   (v_a, w_a) = (v, w) + (W sin(theta), W cos(theta) sin(psi) + W_c cos(psi)) rolled
//!   through phi (the body frame's roll from the Euler frame: cos(phi) a + sin(phi) b,
//!   cos(phi) b - sin(phi) a),
//!
//! V_a = |(u_a, v_a, w_a)|, the total angle of attack alpha_T = atan2(|(v_a, w_a)|, u_a),
//! and its two plane components alpha = -alpha_T v_a / |(v_a, w_a)| (pitch) and
//! beta = -alpha_T w_a / |(v_a, w_a)| (yaw): the normal force lies in the plane of the
//! crossflow. With no crosswind and psi = w = 0 every one of these is the pitch plane's to
//! the bit.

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
    /// Total angle of attack alpha_t (rad): the pitch plane's (in-plane) angle of the air.
    pub alpha_total_rad: f64,
    /// Crosswind W_c at the vehicle (m/s, along +Y; zero flown in the pitch plane alone).
    pub crosswind_m_s: f64,
    /// Air-relative velocity along the yaw-normal body axis w_a (m/s).
    pub air_velocity_yaw_m_s: f64,
    /// The yaw plane's angle of the air beta (rad), the sideslip: the yaw plane's
    /// counterpart of `alpha_total_rad`.
    pub sideslip_rad: f64,
    /// The total angle of attack of both planes alpha_T = atan2(|(v_a, w_a)|, u_a) (rad,
    /// never negative).
    pub total_angle_of_attack_rad: f64,
}

impl AirData {
    /// The air as the yaw plane's terms see it: the pitch plane's fields holding the yaw
    /// plane's values (the sideslip in `alpha_total_rad`, the crosswind in `wind_m_s`,
    /// (u_a, w_a) as the air velocity), so that the same aerodynamics serve both planes.
    pub fn yaw_view(&self) -> AirData {
        AirData {
            wind_m_s: self.crosswind_m_s,
            air_velocity_m_s: [self.air_velocity_m_s[0], self.air_velocity_yaw_m_s],
            alpha_total_rad: self.sideslip_rad,
            ..*self
        }
    }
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
    air_data_in_planes(
        options,
        profile,
        (wind, None::<fn(f64) -> f64>),
        x,
        (sth, cth),
        None,
    )
}

/// The yaw plane's share of the air data's inputs: its normal body velocity w (m/s), (sin,
/// cos) of psi and of the body's roll phi from the Euler frame.
pub type YawAttitude = (f64, (f64, f64), (f64, f64));

/// [`air_data`] flown in both planes when `yaw` gives the yaw plane's w, (sin, cos) of psi
/// and of the body's roll phi from the Euler frame: `winds` gives the in-plane wind W and
/// (with yaw) the crosswind W_c at an altitude.
#[inline(always)]
pub fn air_data_in_planes(
    options: &ModelOptions,
    profile: Option<&crate::wind::WindProfile>,
    (wind, crosswind): (impl Fn(f64) -> f64, Option<impl Fn(f64) -> f64>),
    x: &[f64],
    (sth, cth): (f64, f64),
    yaw: Option<YawAttitude>,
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
    let mut air = AirData {
        altitude_m: h,
        gravity_m_s2: g,
        pressure_pa: atm.pressure_pa,
        density_kg_m3: atm.density_kg_m3,
        wind_m_s: w,
        air_velocity_m_s: [0.0; 2],
        airspeed_m_s: 0.0,
        mach: 0.0,
        dynamic_pressure_pa: 0.0,
        alpha_total_rad: 0.0,
        crosswind_m_s: 0.0,
        air_velocity_yaw_m_s: 0.0,
        sideslip_rad: 0.0,
        total_angle_of_attack_rad: 0.0,
    };
    let (ua, va, vair) = match (yaw, crosswind) {
        (Some((ww, (sps, cps), sc_phi)), Some(crosswind)) => {
            let wc = crosswind(h);
            let ua = u - w * cth * cps + wc * sps;
            let across = (w * sth, w * cth * sps + wc * cps);
            let (dv, dw) = super::cross_plane::body_rolled(across, sc_phi);
            let (va, wa) = (vv + dv, ww + dw);
            let norm2 = crate::numerics::norm2;
            // (with w_a = 0 the pitch plane's ua.hypot(va) to the bit)
            let vair = if wa == 0.0 {
                ua.hypot(va)
            } else {
                norm2(norm2(ua, va), wa)
            };
            let across = norm2(va, wa);
            if vair > 1e-9 && across > 0.0 {
                let total = across.atan2(ua);
                air.alpha_total_rad = total * (-va / across);
                air.sideslip_rad = total * (-wa / across);
                air.total_angle_of_attack_rad = total;
            }
            air.crosswind_m_s = wc;
            air.air_velocity_yaw_m_s = wa;
            (ua, va, vair)
        }
        _ => {
            let ua = u - w * cth;
            let va = vv + w * sth;
            let vair = ua.hypot(va);
            if vair > 1e-9 {
                air.alpha_total_rad = (-va).atan2(ua);
                air.total_angle_of_attack_rad = air.alpha_total_rad.abs();
            }
            (ua, va, vair)
        }
    };
    air.air_velocity_m_s = [ua, va];
    air.airspeed_m_s = vair;
    air.mach = vair / atm.speed_of_sound_m_s;
    air.dynamic_pressure_pa = 0.5 * atm.density_kg_m3 * vair * vair;
    air
}
