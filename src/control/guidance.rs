//! Guidance: the zero-lift (gravity-turn) pitch program, generated before the flight.
//!
//! Vertical until t_v, a kick of theta_k over t_k, then the attitude command follows the
//! flight-path angle gamma = atan2(z', x') of a point mass flown at zero angle of attack,
//! never above 90 deg - theta_k. Every corner of that program is rounded, so that the
//! commanded rate and acceleration are continuous and the command does not ring the bending
//! modes (a rate step of 0.55 deg/s rang mode 1 to 11 kN m at the load station in calm air):
//!
//! - the kick's rate rises and falls along half cosines over the first and last
//!   [`KICK_RAMP_FRACTION`] of t_k and is constant between ([`kick_shape`]): zero rate and
//!   acceleration at both ends, the same attitude at its end and the same mean attitude over
//!   it as a linear kick, and a peak rate 1 / (1 - 0.4) = 1.67 times the linear kick's;
//! - the hold at 90 deg - theta_k joins the gravity turn through a smooth minimum
//!   smin(gamma, 90 deg - theta_k) of width [`TURN_BLEND_RAD`] ([`smooth_minimum`]), whose
//!   first and second derivatives are continuous: the join takes about 2 k / |gamma'|, 2 s
//!   for the shipped booster, and the attitude is at most k / 6 below the hold there.
//!
//! The point mass: x'' = (T cos(theta) - D x'/V) / m,
//! z'' = (T sin(theta) - D z'/V) / m - g(z), with the vehicle's thrust T = T_vac - p A_e,
//! mass m = m0 - mdot t and drag D = q S C_A(M) through the standard atmosphere without wind,
//! under the flight's own gravity ([`Gravity::InverseSquare`]) and integrated by the
//! flight's own integrator (Dormand-Prince, [`crate::numerics::integrate`]). Tabulated every
//! [`FINE_INTERVAL_S`] from the end of the vertical rise until the join to the gravity turn is
//! over (the table is interpolated linearly: its rate is a staircase whose steps there stay
//! below 0.075 deg/s), every [`PROGRAM_INTERVAL_S`] elsewhere, to burnout.

use crate::environment::atmosphere;
use crate::environment::Gravity;
use crate::numerics::Table;
use crate::numerics::{IntegrationError, Integrator, OdeSystem, Tolerances};

/// What the pitch program needs to know of the vehicle, SI.
#[derive(Debug, Clone, Copy)]
pub struct PitchProgramInput<'a> {
    /// End of the vertical rise t_v (s).
    pub vertical_until_s: f64,
    /// Pitch-over kick theta_k (rad).
    pub kick_rad: f64,
    /// Duration of the kick t_k (s).
    pub kick_duration_s: f64,
    /// Burn time: the end of the program (s).
    pub burn_time_s: f64,
    /// Lift-off mass m0 (kg).
    pub liftoff_mass_kg: f64,
    /// Propellant mass flow mdot (kg/s).
    pub mass_flow_kg_s: f64,
    /// Vacuum thrust T_vac (N).
    pub vacuum_thrust_n: f64,
    /// Nozzle exit area A_e (m^2).
    pub nozzle_exit_area_m2: f64,
    /// Aerodynamic reference area S (m^2).
    pub reference_area_m2: f64,
    /// Axial-force coefficient C_A against Mach number.
    pub axial_force_coefficient: &'a Table,
}

/// Interval of the tabulated program outside the kick and the join (s).
pub const PROGRAM_INTERVAL_S: f64 = 0.5;
/// Interval of the tabulated program from the kick's start to the end of the join (s).
pub const FINE_INTERVAL_S: f64 = 0.1;
/// Width k of the smooth minimum that joins the hold to the gravity turn (rad): 0.4 deg.
pub const TURN_BLEND_RAD: f64 = 0.4 * std::f64::consts::PI / 180.0;

/// Fraction epsilon of the kick's duration over which its rate rises (and, at the end, falls).
pub const KICK_RAMP_FRACTION: f64 = 0.4;

/// The kick's share S(tau) of theta_k reached at the fraction `tau` (0 to 1) of its duration:
/// the integral of a rate that rises along a half cosine over [0, epsilon], is constant to
/// 1 - epsilon and falls back symmetrically, normalized to S(1) = 1 (epsilon =
/// [`KICK_RAMP_FRACTION`]): S = (tau / 2 - epsilon sin(pi tau / epsilon) / (2 pi)) / (1 - epsilon)
/// on the rise, (tau - epsilon / 2) / (1 - epsilon) between, 1 - S(1 - tau) on the fall. Its
/// first and second derivatives vanish at both ends, and S(tau) + S(1 - tau) = 1.
pub fn kick_shape(tau: f64) -> f64 {
    let (tau, e) = (tau.clamp(0.0, 1.0), KICK_RAMP_FRACTION);
    let rise = |tau: f64| {
        (0.5 * tau - e * (std::f64::consts::PI * tau / e).sin() / std::f64::consts::TAU) / (1.0 - e)
    };
    if tau <= e {
        rise(tau)
    } else if tau < 1.0 - e {
        (tau - 0.5 * e) / (1.0 - e)
    } else {
        1.0 - rise(1.0 - tau)
    }
}

/// The smooth minimum of `a` and `b` with width `k` > 0: min(a, b) - k h^3 / 6 with
/// h = max(k - |a - b|, 0) / k. Equal to min(a, b) where they differ by k or more, with
/// continuous first and second derivatives everywhere, and never above min(a, b).
pub fn smooth_minimum(a: f64, b: f64, k: f64) -> f64 {
    let h = (k - (a - b).abs()).max(0.0) / k;
    a.min(b) - k * h * h * h / 6.0
}

impl PitchProgramInput<'_> {
    /// The attitude command theta (rad from the horizontal) at time `t` (s) with the
    /// velocity (`vx`, `vz`) (m/s).
    fn attitude(&self, t: f64, vx: f64, vz: f64) -> f64 {
        let (tv, half_pi) = (self.vertical_until_s, std::f64::consts::FRAC_PI_2);
        if t < tv {
            half_pi
        } else if t < tv + self.kick_duration_s {
            half_pi - self.kick_rad * kick_shape((t - tv) / self.kick_duration_s)
        } else if self.kick_rad > 0.0 {
            smooth_minimum(vz.atan2(vx), half_pi - self.kick_rad, TURN_BLEND_RAD)
        } else {
            vz.atan2(vx).min(half_pi)
        }
    }

    /// Whether the join of the hold to the gravity turn is over at time `t` with the velocity
    /// (`vx`, `vz`): after the kick, the flight-path angle a width [`TURN_BLEND_RAD`] or more
    /// below the hold.
    fn joined(&self, t: f64, vx: f64, vz: f64) -> bool {
        let hold = std::f64::consts::FRAC_PI_2 - self.kick_rad;
        t >= self.vertical_until_s + self.kick_duration_s && vz.atan2(vx) <= hold - TURN_BLEND_RAD
    }
}

/// The point-mass ascent: state [x, z, x', z'] (m, m/s).
struct Ascent<'a> {
    input: &'a PitchProgramInput<'a>,
    gravity: Gravity,
}

impl OdeSystem for Ascent<'_> {
    fn dimension(&self) -> usize {
        4
    }

    fn derivative(&self, t: f64, s: &[f64], ds: &mut [f64]) {
        let p = self.input;
        // NaN (a vehicle file that cannot fly) is evaluated at the pad, not a panic
        let z = if s[1].is_nan() { 0.0 } else { s[1] }.clamp(0.0, atmosphere::TOP_GEOMETRIC_M);
        let atm = atmosphere::state(z).expect("clamped");
        let (vx, vz) = (s[2], s[3]);
        let speed = vx.hypot(vz);
        let th = p.attitude(t, vx, vz);
        let mach = speed / atm.speed_of_sound_m_s;
        let q = 0.5 * atm.density_kg_m3 * speed * speed;
        let drag = q * p.reference_area_m2 * p.axial_force_coefficient.eval(mach);
        let m = p.liftoff_mass_kg - p.mass_flow_kg_s * t;
        let thrust = p.vacuum_thrust_n - atm.pressure_pa * p.nozzle_exit_area_m2;
        let (dx, dz) = if speed > 1e-6 {
            (vx / speed, vz / speed)
        } else {
            (0.0, 1.0)
        };
        ds[0] = vx;
        ds[1] = vz;
        ds[2] = (thrust * th.cos() - drag * dx) / m;
        ds[3] = (thrust * th.sin() - drag * dz) / m - self.gravity.at(z);
    }
}

/// Generates the zero-lift pitch program theta_c(t) (rad) of `input` (see the module
/// documentation). Fails only if the ascent cannot be integrated (a vehicle that cannot fly).
pub fn zero_lift_pitch_program(input: &PitchProgramInput) -> Result<Table, IntegrationError> {
    program_under(input, Gravity::InverseSquare)
}

/// The program of `input` under `gravity`.
fn program_under(input: &PitchProgramInput, gravity: Gravity) -> Result<Table, IntegrationError> {
    let ascent = Ascent { input, gravity };
    let tol = Tolerances {
        relative: 1e-10,
        absolute: vec![1e-6, 1e-6, 1e-8, 1e-8],
        min_step_s: 1e-9,
        max_step_s: PROGRAM_INTERVAL_S,
    };
    let mut integ = Integrator::new(4, tol, 1e-3);
    let (tv, end) = (input.vertical_until_s, input.burn_time_s);
    let kick_end = tv + input.kick_duration_s;
    let half_pi = std::f64::consts::FRAC_PI_2;
    let (mut t, mut s) = (0.0, [0.0; 4]);
    let (mut ts, mut ths) = (vec![0.0], vec![half_pi]);
    // fine rows from the kick's start until the join is over, coarse ones (on multiples of
    // the coarse interval) before and after; the end of the rise and of the kick are rows
    let mut joined = false;
    while t < end - 1e-9 {
        let fine = t >= tv - 1e-9 && !joined;
        let next = if fine {
            tv + (((t - tv) / FINE_INTERVAL_S + 1e-6).floor() + 1.0) * FINE_INTERVAL_S
        } else {
            ((t / PROGRAM_INTERVAL_S + 1e-9).floor() + 1.0) * PROGRAM_INTERVAL_S
        };
        let mut stop = next.min(end);
        for corner in [tv, kick_end] {
            if corner > t + 1e-9 && corner < stop - 1e-9 {
                stop = corner;
            }
        }
        integ.advance_to(&ascent, &mut t, &mut s, stop)?;
        t = stop;
        if stop == tv || stop == kick_end {
            // the third derivative of the command jumps at the kick's ends
            integ.reset();
        }
        ts.push(t);
        ths.push(input.attitude(t, s[2], s[3]));
        joined = joined || input.joined(t, s[2], s[3]);
    }
    Ok(Table::new(ts, ths).expect("increasing times"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::Vehicle;

    /// The same ascent by classical fixed-step RK4 (h = 2 ms), sampled at the times `at`.
    fn rk4_attitudes(input: &PitchProgramInput, gravity: Gravity, at: &[f64]) -> Vec<f64> {
        let ascent = Ascent { input, gravity };
        let f = |t: f64, s: &[f64; 4]| {
            let mut d = [0.0; 4];
            ascent.derivative(t, s, &mut d);
            d
        };
        let (mut t, mut s, h) = (0.0, [0.0; 4], 0.002_f64);
        let mut out = Vec::new();
        for &target in at {
            while t < target - 1e-12 {
                let h = h.min(target - t);
                let add = |k: &[f64; 4], f: f64| std::array::from_fn(|i| s[i] + f * k[i]);
                let k1 = f(t, &s);
                let k2 = f(t + 0.5 * h, &add(&k1, 0.5 * h));
                let k3 = f(t + 0.5 * h, &add(&k2, 0.5 * h));
                let k4 = f(t + h, &add(&k3, h));
                s = std::array::from_fn(|i| {
                    s[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
                });
                t += h;
            }
            out.push(input.attitude(t, s[2], s[3]));
        }
        out
    }

    #[test]
    fn the_program_agrees_with_a_fine_fixed_step_ascent() {
        let v = Vehicle::default_booster();
        let input = v.pitch_program_input().expect("a generated program");
        for gravity in [Gravity::InverseSquare, Gravity::Constant] {
            let program = program_under(&input, gravity).unwrap();
            let rk4 = rk4_attitudes(&input, gravity, program.xs());
            let worst = program
                .ys()
                .iter()
                .zip(&rk4)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            println!("{gravity:?}: largest difference to RK4 at 2 ms: {worst:.2e} rad");
            // RK4 steps across the kink where the command leaves the 90 deg - kick clamp
            // carry an error of order h^2 there: some 1e-7 rad
            assert!(worst < 1e-6, "{gravity:?}: {worst:e} rad");
        }
        // what the inverse-square gravity changes: weaker gravity aloft turns the path less
        let (inv, cst) = (
            program_under(&input, Gravity::InverseSquare).unwrap(),
            program_under(&input, Gravity::Constant).unwrap(),
        );
        let end = |p: &Table| p.ys().last().copied().unwrap().to_degrees();
        println!(
            "attitude at burnout: {:.4} deg inverse-square, {:.4} deg constant g",
            end(&inv),
            end(&cst)
        );
        assert!(end(&inv) > end(&cst));
        assert_eq!(v.pitch_program.ys(), inv.ys());
    }

    #[test]
    fn the_kick_and_the_join_have_continuous_rate_and_acceleration() {
        // the kick shape: S(0) = 0, S(1) = 1, S(tau) + S(1 - tau) = 1, and its first and second
        // derivatives (central differences) continuous and zero at both ends
        let d = |f: &dyn Fn(f64) -> f64, x: f64, h: f64| (f(x + h) - f(x - h)) / (2.0 * h);
        assert_eq!(kick_shape(0.0), 0.0);
        assert!((kick_shape(1.0) - 1.0).abs() < 1e-15);
        for i in 0..=100 {
            let tau = i as f64 / 100.0;
            assert!((kick_shape(tau) + kick_shape(1.0 - tau) - 1.0).abs() < 1e-14);
        }
        let rate = |tau: f64| d(&kick_shape, tau, 1e-6);
        for end in [0.0, 1.0] {
            assert!(rate(end).abs() < 1e-5, "{end}");
            assert!(d(&rate, end, 1e-4).abs() < 1e-2, "{end}");
        }
        // the rate is continuous and its mean over the kick is the linear kick's, 1
        let (mut worst, mut mean) = (0.0f64, 0.0);
        for i in 1..10_000 {
            let (a, b) = ((i - 1) as f64 / 1e4, i as f64 / 1e4);
            worst = worst.max((rate(b) - rate(a)).abs());
            mean += rate(b) / 1e4;
        }
        assert!(worst < 2e-3, "{worst}");
        assert!((mean - 1.0).abs() < 1e-3, "{mean}");
        assert!((rate(0.5) - 1.0 / (1.0 - KICK_RAMP_FRACTION)).abs() < 1e-6);
        // the smooth minimum: min(a, b) away from the join, below it within, its slope
        // in a continuous across a = b and a = b +- k
        let k = TURN_BLEND_RAD;
        assert_eq!(smooth_minimum(1.0, 1.0 + 2.0 * k, k), 1.0);
        assert_eq!(smooth_minimum(1.0 + 2.0 * k, 1.0, k), 1.0);
        assert!((smooth_minimum(1.0, 1.0, k) - (1.0 - k / 6.0)).abs() < 1e-15);
        let slope = |a: f64| d(&|a| smooth_minimum(a, 1.0, k), a, 1e-9);
        for at in [1.0 - k, 1.0, 1.0 + k] {
            let jump = (slope(at + 1e-6) - slope(at - 1e-6)).abs();
            assert!(jump < 1e-3, "slope jump {jump} at {at}");
        }
    }

    #[test]
    fn the_program_rate_has_no_steps() {
        // the tabulated command's rate (between rows) changes by less than 0.075 deg/s from
        // one row to the next anywhere (the old program's steps were 0.55 deg/s), and its
        // attitude at the end of the kick is 90 deg - theta_k
        let v = Vehicle::default_booster();
        let p = &v.pitch_program;
        let (ts, ths) = (p.xs(), p.ys());
        let rates: Vec<f64> = (1..ts.len())
            .map(|i| (ths[i] - ths[i - 1]) / (ts[i] - ts[i - 1]))
            .collect();
        let worst = rates
            .windows(2)
            .map(|w| (w[1] - w[0]).abs().to_degrees())
            .fold(0.0, f64::max);
        println!("largest change of the rate between rows: {worst:.4} deg/s");
        assert!(worst < 0.075, "{worst} deg/s");
        let input = v.pitch_program_input().unwrap();
        let end = input.vertical_until_s + input.kick_duration_s;
        let th = p.eval(end);
        assert!((th - (std::f64::consts::FRAC_PI_2 - input.kick_rad)).abs() < 1e-12);
    }
}
