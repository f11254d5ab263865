//! The autopilot law and its sensors (figure 9 of the seed paper).
//!
//! - Sensed attitude theta_f = theta + sum phi_i'(x_theta) q_i; sensed rate
//!   theta_dot_f = theta_dot + sum phi_i'(x_rate) q_i_dot: the gyros see the local slope.
//! - Command beta_c = a0 (theta_c - theta_f) - a1 theta_dot_f, with theta_c(t) the pitch
//!   program (zero with the autopilot off).
//!
//! The shaping network and the gimbal actuator that turn beta_c into the gimbal angle are
//! [`crate::control::actuator_derivatives`].

use crate::control::{self, ControlOutput, CONTROL_STATES};
use crate::flight::{ElasticState, RigidState};
use crate::vehicle::VehicleAt;

/// The autopilot of one plane with the attitude command `attitude_command_rad` (the pitch
/// program's theta_c(t) in pitch, zero in yaw) and its controller states from index
/// `control_index` of `x`: the sensed attitude and rate, the command, and the
/// shaping-network and actuator derivatives written into `dx`. The yaw plane's autopilot is
/// the pitch plane's law, sensors, filter and actuator on its own gimbal axis (so each axis
/// has its own deflection and rate limits: a square envelope, as two actuators at right
/// angles give). `actuator_input_rad`, when
/// set, drives the network instead of the command (the loop opened for the linear
/// analysis); `control_on` false makes the command zero.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn autopilot(
    at: &VehicleAt,
    attitude_command_rad: f64,
    rigid: &RigidState,
    el: &ElasticState,
    control_index: usize,
    x: &[f64],
    dx: &mut [f64],
    (control_on, actuator_input_rad): (bool, Option<f64>),
) -> ControlOutput {
    let v = at.vehicle;
    let c0 = control_index;
    let theta_c = attitude_command_rad;
    let mut theta_f = rigid.theta;
    let mut rate_f = rigid.theta_dot;
    for i in 0..el.modes {
        theta_f += at.slope_att[i] * el.q[i];
        rate_f += at.slope_rate[i] * el.q_dot[i];
    }
    let cp = &v.control;
    let beta_c = if control_on {
        cp.attitude_gain * (theta_c - theta_f) - cp.rate_gain_s * rate_f
    } else {
        0.0
    };
    let delta = control::actuator_derivatives(
        cp,
        &x[c0..c0 + CONTROL_STATES],
        actuator_input_rad.unwrap_or(beta_c),
        &mut dx[c0..c0 + CONTROL_STATES],
    );
    ControlOutput {
        attitude_command_rad: theta_c,
        sensed_attitude_rad: theta_f,
        sensed_rate_rad_s: rate_f,
        gimbal_command_rad: beta_c,
        gimbal_rad: delta,
    }
}
