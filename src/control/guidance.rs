//! Guidance: the zero-lift (gravity-turn) pitch program, generated before the flight.
//!
//! Vertical until t_v, a linear kick of theta_k over t_k, then the attitude command follows
//! the flight-path angle gamma = atan2(z', x') of a point mass flown at zero angle of attack
//! (never above 90 deg - theta_k): x'' = (T cos(theta) - D x'/V) / m,
//! z'' = (T sin(theta) - D z'/V) / m - g(z), with the vehicle's thrust T = T_vac - p A_e,
//! mass m = m0 - mdot t and drag D = q S C_A(M) through the standard atmosphere without wind,
//! under the flight's own gravity ([`Gravity::InverseSquare`]) and integrated by the
//! flight's own integrator (Dormand-Prince, [`crate::numerics::integrate`]). Tabulated every 0.5 s
//! to burnout, with the end of the vertical rise as a point of its own.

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

/// Interval of the tabulated program (s).
const PROGRAM_INTERVAL_S: f64 = 0.5;

impl PitchProgramInput<'_> {
    /// The attitude command theta (rad from the horizontal) at time `t` (s) with the
    /// velocity (`vx`, `vz`) (m/s).
    fn attitude(&self, t: f64, vx: f64, vz: f64) -> f64 {
        let (tv, half_pi) = (self.vertical_until_s, std::f64::consts::FRAC_PI_2);
        if t < tv {
            half_pi
        } else if t < tv + self.kick_duration_s {
            half_pi - self.kick_rad * (t - tv) / self.kick_duration_s
        } else {
            vz.atan2(vx).min(half_pi - self.kick_rad)
        }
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
    // the kinks of the command (end of the rise, end of the kick) are step boundaries
    let kinks = [tv, tv + input.kick_duration_s];
    let samples = (1..)
        .map(|i| i as f64 * PROGRAM_INTERVAL_S)
        .take_while(|&t| t < end - 1e-9)
        .chain([end]);
    let mut stops: Vec<(f64, bool)> = samples.map(|t| (t, true)).collect();
    stops.extend(
        kinks
            .iter()
            .filter(|&&k| k > 0.0 && k < end)
            .map(|&k| (k, false)),
    );
    stops.sort_by(|a, b| a.0.total_cmp(&b.0));
    let half_pi = std::f64::consts::FRAC_PI_2;
    let (mut t, mut s) = (0.0, [0.0; 4]);
    let (mut ts, mut ths) = (vec![0.0], vec![half_pi]);
    for (stop, tabulated) in stops {
        if stop > t {
            integ.advance_to(&ascent, &mut t, &mut s, stop)?;
            integ.reset();
        }
        if tabulated {
            ts.push(t);
            ths.push(input.attitude(t, s[2], s[3]));
        }
    }
    if tv > 0.0 && !ts.iter().any(|&x| (x - tv).abs() < 1e-9) {
        let i = ts.partition_point(|&x| x < tv);
        ts.insert(i, tv);
        ths.insert(i, half_pi);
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
}
