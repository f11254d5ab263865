//! The kinematics: the state derivative from the velocities and the solved accelerations.
//!
//! X' = u cos(theta) - v sin(theta), Z' = u sin(theta) + v cos(theta) (body velocities
//! rotated to the Earth frame), theta' = theta', and each coordinate's rate is its velocity.

use super::cross_plane::{body_rolled, euler_rates};
use crate::flight::{AccelerationLayout, RigidState, StateLayout, MAX_DOF};

/// Writes the kinematic and acceleration parts of the state derivative `dx` of state `x`
/// (the controller's part is the autopilot's).
#[inline(always)]
pub fn state_derivative(
    lay: &StateLayout,
    rigid: &RigidState,
    (sth, cth): (f64, f64),
    x: &[f64],
    accel: &[f64; MAX_DOF],
    dx: &mut [f64],
) {
    let (u, vv) = (rigid.u, rigid.v);
    let acc = lay.accelerations();
    dx[StateLayout::X] = u * cth - vv * sth;
    dx[StateLayout::Z] = u * sth + vv * cth;
    dx[StateLayout::U] = accel[AccelerationLayout::U];
    dx[StateLayout::V] = accel[AccelerationLayout::V];
    dx[StateLayout::THETA] = rigid.theta_dot;
    dx[StateLayout::THETA_DOT] = accel[AccelerationLayout::THETA];
    for i in 0..lay.modes {
        dx[lay.q(i)] = x[lay.q_dot(i)];
        dx[lay.q_dot(i)] = accel[acc.q(i)];
    }
    for k in 0..lay.slosh {
        dx[lay.xi(k)] = x[lay.xi_dot(k)];
        dx[lay.xi_dot(k)] = accel[acc.xi(k)];
    }
}

/// [`state_derivative`] of a flight in both planes: the body velocities (u, v, w) rotated
/// to the Earth frame through theta, psi and the body's roll phi ((v, w) rolled back to the
/// Euler frame's (n_p, n_y), then x_b = cos(psi) e_theta - sin(psi) Y,
/// n_y = -sin(psi) e_theta - cos(psi) Y, e_theta = (cos theta, 0, sin theta)):
///
///   X' = u cos(psi) cos(theta) - v_e sin(theta) - w_e sin(psi) cos(theta),
///   Y' = -u sin(psi) - w_e cos(psi),
///   Z' = u cos(psi) sin(theta) + v_e cos(theta) - w_e sin(psi) sin(theta),
///
/// the Euler angles' rates of the body rates (Omega_p, Omega_y) ([`euler_rates`]: theta'
/// cos(psi) and psi' the body rates rolled back, phi' = -theta' sin(psi)), and the yaw
/// plane's coordinates' rates from `accel_yaw` (laid out as `accel`).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn state_derivative_two_plane(
    lay: &StateLayout,
    rigid: &RigidState,
    yaw: &RigidState,
    (sth, cth): (f64, f64),
    (sps, cps): (f64, f64),
    sc_phi: (f64, f64),
    x: &[f64],
    (accel, accel_yaw): (&[f64; MAX_DOF], &[f64; MAX_DOF]),
    dx: &mut [f64],
) {
    state_derivative(lay, rigid, (sth, cth), x, accel, dx);
    let u = rigid.u;
    let (vv, w) = body_rolled((rigid.v, yaw.v), (-sc_phi.0, sc_phi.1));
    let (uc, ws) = (u * cps, w * sps);
    dx[StateLayout::X] = uc * cth - vv * sth - ws * cth;
    dx[StateLayout::Z] = uc * sth + vv * cth - ws * sth;
    dx[lay.crossrange()] = -(u * sps) - w * cps;
    let (theta_dot, psi_dot, phi_dot) =
        euler_rates((rigid.theta_dot, yaw.theta_dot), (sps, cps), sc_phi);
    dx[StateLayout::THETA] = theta_dot;
    dx[lay.roll()] = phi_dot;
    let acc = lay.accelerations();
    dx[lay.w()] = accel_yaw[AccelerationLayout::V];
    dx[lay.psi()] = psi_dot;
    dx[lay.psi_dot()] = accel_yaw[AccelerationLayout::THETA];
    for i in 0..lay.modes {
        dx[lay.r(i)] = x[lay.r_dot(i)];
        dx[lay.r_dot(i)] = accel_yaw[acc.q(i)];
    }
    for k in 0..lay.slosh {
        dx[lay.eta(k)] = x[lay.eta_dot(k)];
        dx[lay.eta_dot(k)] = accel_yaw[acc.xi(k)];
    }
}
