//! The thrust and the gimbal.
//!
//! The thrust T(p) acts at the gimbal (station 0) along the engine, at the angle
//! psi = delta - sigma_g below the body axis: the gimbal angle less the structure's slope at
//! the gimbal. Lateral thrust F_T = -T sin(psi); its moment about the CG, with the axial
//! thrust acting at the gimbal's elastic deflection u_g: M_T = x_cg T sin(psi) - u_g T cos(psi).
//! The generalized force of the lateral thrust on mode i is F_T phi_i(0) (in `bending`).
//!
//! Flown in both planes, the engine turns on two axes, psi_p = delta_p - sigma_g in pitch
//! and psi_y = delta_y - sigma_gy in yaw ([`thrust_on_two_axes`]); the thrust turns through
//! the angle psi = |(psi_p, psi_y)| in the plane of that vector: the axial thrust is
//! T cos(psi), the lateral thrust of each plane -T sin(psi) psi_p / psi (and psi_y / psi),
//! each plane's moment x_cg T sin(psi) psi_p / psi - u_g T cos(psi) with its own gimbal
//! deflection u_g. Either angle alone gives the one-plane thrust to the bit.

use crate::flight::ElasticState;
use crate::vehicle::VehicleAt;

/// The thrust at one evaluation.
#[derive(Debug, Clone, Copy)]
pub struct ThrustAt {
    /// Thrust T (N).
    pub thrust_n: f64,
    /// Thrust direction below the body axis psi = delta - sigma_g (rad).
    pub angle_rad: f64,
    /// The axial thrust's share T_x / T: cos(psi) (times cos of the other plane's angle
    /// flown in both planes).
    pub cos_angle: f64,
    /// Lateral thrust -T sin(psi) (N, along +y).
    pub lateral_n: f64,
    /// Pitching moment about the CG x_cg T sin(psi) - u_g T cos(psi) (N m).
    pub moment_n_m: f64,
}

/// The thrust at time `t` (s) at ambient pressure `pressure_pa` with the gimbal at
/// `gimbal_rad`; zero after burnout or with the thrust off (`thrust_on`).
pub fn thrust_and_gimbal(
    at: &VehicleAt,
    t: f64,
    pressure_pa: f64,
    gimbal_rad: f64,
    el: &ElasticState,
    thrust_on: bool,
) -> ThrustAt {
    let v = at.vehicle;
    let thrust = if thrust_on && t <= v.burn_time_s {
        v.propulsion.thrust(pressure_pa)
    } else {
        0.0
    };
    let psi = gimbal_rad - el.gimbal_slope_rad;
    in_plane(at, thrust, psi, psi.sin_cos(), el)
}

/// The thrust T (N) in one plane at the angle `psi` (rad) with `(sps, cps)` the sine of
/// the plane's share of the deflection and the cosine of the whole deflection (sin and cos
/// of `psi` flown in one plane), the plane's elastic state `el`.
fn in_plane(
    at: &VehicleAt,
    thrust: f64,
    psi: f64,
    (sps, cps): (f64, f64),
    el: &ElasticState,
) -> ThrustAt {
    ThrustAt {
        thrust_n: thrust,
        angle_rad: psi,
        cos_angle: cps,
        lateral_n: -thrust * sps,
        moment_n_m: at.cg_m * thrust * sps - el.gimbal_deflection_m * thrust * cps,
    }
}

/// The thrust of a flight in both planes: [`thrust_and_gimbal`] with the gimbal at
/// `(delta_p, delta_y)` (rad) in pitch and yaw and the planes' elastic states `(el, el_y)`;
/// the pitch plane's and the yaw plane's [`ThrustAt`].
#[inline(always)]
pub fn thrust_on_two_axes(
    at: &VehicleAt,
    t: f64,
    pressure_pa: f64,
    (pitch_gimbal_rad, yaw_gimbal_rad): (f64, f64),
    (el, el_y): (&ElasticState, &ElasticState),
    thrust_on: bool,
) -> (ThrustAt, ThrustAt) {
    let v = at.vehicle;
    let thrust = if thrust_on && t <= v.burn_time_s {
        v.propulsion.thrust(pressure_pa)
    } else {
        0.0
    };
    let psi_p = pitch_gimbal_rad - el.gimbal_slope_rad;
    let psi_y = yaw_gimbal_rad - el_y.gimbal_slope_rad;
    // the whole deflection; in one plane alone its sine and cosine are that plane's
    // (sin is odd, cos even: sin|psi_p| psi_p / |psi_p| = sin psi_p to the bit)
    let (sp, cp, sy) = if psi_y == 0.0 {
        let (s, c) = psi_p.sin_cos();
        (s, c, 0.0)
    } else if psi_p == 0.0 {
        let (s, c) = psi_y.sin_cos();
        (0.0, c, s)
    } else {
        let whole = crate::numerics::norm2(psi_p, psi_y);
        let (s, c) = whole.sin_cos();
        (s * (psi_p / whole), c, s * (psi_y / whole))
    };
    (
        in_plane(at, thrust, psi_p, (sp, cp), el),
        in_plane(at, thrust, psi_y, (sy, cp), el_y),
    )
}
