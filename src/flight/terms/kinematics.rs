//! The kinematics: the state derivative from the velocities and the solved accelerations.
//!
//! X' = u cos(theta) - v sin(theta), Z' = u sin(theta) + v cos(theta) (body velocities
//! rotated to the Earth frame), theta' = theta', and each coordinate's rate is its velocity.

use crate::flight::{AccelerationLayout, RigidState, StateLayout, MAX_DOF};

/// Writes the kinematic and acceleration parts of the state derivative `dx` of state `x`
/// (the controller's part is the autopilot's).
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
