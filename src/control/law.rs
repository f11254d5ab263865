//! Control: the attitude-and-rate autopilot with its shaping network and third-order gimbal
//! actuator (figure 9 of the seed paper). The pitch program is generated in
//! [`crate::control::zero_lift_pitch_program`].
//!
//! - Sensed attitude theta_f = theta + sum phi_i'(x_theta) q_i; sensed rate
//!   theta_dot_f = theta_dot + sum phi_i'(x_rate) q_i_dot (the gyros see the local slope).
//! - Command beta_c = a0 (theta_c - theta_f) - a1 theta_dot_f.
//! - Shaping network: a second-order low-pass, b'' = w_f^2 (beta_c - b) - 2 z_f w_f b',
//!   which attenuates the bending modes in the loop.
//! - Actuator: delta/b = w_a^2 p / ((s + p)(s^2 + 2 z_a w_a s + w_a^2)): a real pole,
//!   e' = p (b - e), then delta'' = w_a^2 (sat(e) - delta) - 2 z_a w_a delta'; the deflection
//!   limit saturates the command and the hard stop, the rate limit holds delta' at its bound.

/// The autopilot, shaping network and actuator, SI (radians, rad/s).
#[derive(Debug, Clone, PartialEq)]
pub struct ControlParams {
    /// Attitude gain a0 (rad/rad).
    pub attitude_gain: f64,
    /// Rate gain a1 (s).
    pub rate_gain_s: f64,
    /// Attitude gyro station x_theta (m).
    pub attitude_sensor_station_m: f64,
    /// Rate gyro station x_rate (m).
    pub rate_sensor_station_m: f64,
    /// Shaping filter natural frequency w_f (rad/s).
    pub filter_frequency_rad_s: f64,
    /// Shaping filter damping ratio z_f.
    pub filter_damping_ratio: f64,
    /// Actuator real pole p (rad/s).
    pub actuator_pole_rad_s: f64,
    /// Actuator natural frequency w_a (rad/s).
    pub actuator_frequency_rad_s: f64,
    /// Actuator damping ratio z_a.
    pub actuator_damping_ratio: f64,
    /// Gimbal deflection limit (rad).
    pub max_gimbal_rad: f64,
    /// Gimbal rate limit (rad/s).
    pub max_gimbal_rate_rad_s: f64,
    /// End of the vertical rise (s).
    pub vertical_until_s: f64,
    /// Pitch-over kick (rad) and its duration (s), when the program is generated.
    pub kick: Option<(f64, f64)>,
}

/// Number of controller states: filter output and rate, actuator lag, gimbal angle and rate.
pub const CONTROL_STATES: usize = 5;

/// Controller outputs at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControlOutput {
    /// Attitude command theta_c (rad).
    pub attitude_command_rad: f64,
    /// Sensed attitude theta_f (rad).
    pub sensed_attitude_rad: f64,
    /// Sensed rate theta_dot_f (rad/s).
    pub sensed_rate_rad_s: f64,
    /// Autopilot command beta_c (rad).
    pub gimbal_command_rad: f64,
    /// Gimbal angle delta actually deflecting the thrust, within the limit (rad).
    pub gimbal_rad: f64,
}

/// The controller's state derivatives. `c` are the states [b, b', e, delta, delta'];
/// `beta_c` is the autopilot command (rad). Returns the derivatives and the effective gimbal.
#[inline(always)]
pub fn actuator_derivatives(p: &ControlParams, c: &[f64], beta_c: f64, dc: &mut [f64]) -> f64 {
    let (wf, zf) = (p.filter_frequency_rad_s, p.filter_damping_ratio);
    let (b, bd, e, d, dd) = (c[0], c[1], c[2], c[3], c[4]);
    dc[0] = bd;
    dc[1] = wf * wf * (beta_c - b) - 2.0 * zf * wf * bd;
    dc[2] = p.actuator_pole_rad_s * (b - e);
    let lim = p.max_gimbal_rad;
    let rate = p.max_gimbal_rate_rad_s;
    let wa = p.actuator_frequency_rad_s;
    let mut ddd = wa * wa * (e.clamp(-lim, lim) - d) - 2.0 * p.actuator_damping_ratio * wa * dd;
    if dd.abs() >= rate && ddd * dd > 0.0 {
        ddd = 0.0;
    }
    // the hard stop: no further travel outward
    let mut rate_out = dd.clamp(-rate, rate);
    if d.abs() >= lim && rate_out * d > 0.0 {
        rate_out = 0.0;
        if ddd * d > 0.0 {
            ddd = 0.0;
        }
    }
    dc[3] = rate_out;
    dc[4] = ddd;
    d.clamp(-lim, lim)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> ControlParams {
        ControlParams {
            attitude_gain: 1.0,
            rate_gain_s: 0.5,
            attitude_sensor_station_m: 0.0,
            rate_sensor_station_m: 0.0,
            filter_frequency_rad_s: 20.0,
            filter_damping_ratio: 0.7,
            actuator_pole_rad_s: 30.0,
            actuator_frequency_rad_s: 60.0,
            actuator_damping_ratio: 0.7,
            max_gimbal_rad: 0.1,
            max_gimbal_rate_rad_s: 0.5,
            vertical_until_s: 15.0,
            kick: None,
        }
    }

    /// Integrates the controller alone with forward Euler under a constant command.
    fn settle(p: &ControlParams, beta: f64, t_end: f64) -> (Vec<f64>, f64) {
        let mut c = vec![0.0; CONTROL_STATES];
        let mut dc = vec![0.0; CONTROL_STATES];
        let dt = 1e-5;
        let mut max_rate: f64 = 0.0;
        let mut t = 0.0;
        while t < t_end {
            actuator_derivatives(p, &c, beta, &mut dc);
            max_rate = max_rate.max(dc[3].abs());
            for i in 0..CONTROL_STATES {
                c[i] += dt * dc[i];
            }
            t += dt;
        }
        (c, max_rate)
    }

    #[test]
    fn filter_step_is_the_second_order_response_and_the_gain_is_one() {
        // the shaping filter's unit step, analytically:
        // 1 - exp(-z w t) (cos(wd t) + z / sqrt(1 - z^2) sin(wd t)), wd = w sqrt(1 - z^2)
        let p = params();
        let (w, z) = (p.filter_frequency_rad_s, p.filter_damping_ratio);
        let wd = w * (1.0 - z * z).sqrt();
        let step = 0.01;
        let mut c = [0.0; CONTROL_STATES];
        let dt = 1e-4;
        let f = |c: &[f64; CONTROL_STATES]| {
            let mut d = [0.0; CONTROL_STATES];
            actuator_derivatives(&p, c, step, &mut d);
            d
        };
        let mut worst: f64 = 0.0;
        for k in 1..=20_000 {
            let k1 = f(&c);
            let add = |a: &[f64; CONTROL_STATES],
                       b: &[f64; CONTROL_STATES],
                       h: f64|
             -> [f64; CONTROL_STATES] {
                std::array::from_fn(|i| a[i] + h * b[i])
            };
            let k2 = f(&add(&c, &k1, 0.5 * dt));
            let k3 = f(&add(&c, &k2, 0.5 * dt));
            let k4 = f(&add(&c, &k3, dt));
            for i in 0..CONTROL_STATES {
                c[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            let t = k as f64 * dt;
            let want = 1.0
                - (-z * w * t).exp() * ((wd * t).cos() + z / (1.0 - z * z).sqrt() * (wd * t).sin());
            worst = worst.max((c[0] / step - want).abs());
        }
        assert!(worst < 1e-8, "filter step off by {worst:e}");
        // after 2 s the gimbal has settled on the command: unit static gain
        assert!((c[3] / step - 1.0).abs() < 1e-6, "{}", c[3] / step);
    }

    #[test]
    fn deflection_and_rate_limits_hold() {
        let p = params();
        let (c, max_rate) = settle(&p, 1.0, 3.0);
        assert!(c[3] <= p.max_gimbal_rad + 1e-9, "{}", c[3]);
        assert!((c[3] - p.max_gimbal_rad).abs() < 1e-3);
        assert!(max_rate <= p.max_gimbal_rate_rad_s + 1e-12);
    }
}
