//! The thrust and the gimbal.
//!
//! The thrust T(p) acts at the gimbal (station 0) along the engine, at the angle
//! psi = delta - sigma_g below the body axis: the gimbal angle less the structure's slope at
//! the gimbal. Lateral thrust F_T = -T sin(psi); its moment about the CG, with the axial
//! thrust acting at the gimbal's elastic deflection u_g: M_T = x_cg T sin(psi) - u_g T cos(psi).
//! The generalized force of the lateral thrust on mode i is F_T phi_i(0) (in `bending`).

use crate::flight::ElasticState;
use crate::vehicle::VehicleAt;

/// The thrust at one evaluation.
#[derive(Debug, Clone, Copy)]
pub struct ThrustAt {
    /// Thrust T (N).
    pub thrust_n: f64,
    /// Thrust direction below the body axis psi = delta - sigma_g (rad).
    pub angle_rad: f64,
    /// cos(psi).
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
    let (sps, cps) = psi.sin_cos();
    ThrustAt {
        thrust_n: thrust,
        angle_rad: psi,
        cos_angle: cps,
        lateral_n: -thrust * sps,
        moment_n_m: at.cg_m * thrust * sps - el.gimbal_deflection_m * thrust * cps,
    }
}
