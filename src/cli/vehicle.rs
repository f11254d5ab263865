//! `lvwind vehicle`: a vehicle's mass properties, bending modes, slosh and aerodynamics
//! against time, its mode shapes, or its attitude program.

use clap::Args;
use lvwind::report;
use lvwind::units::{Quantity, UnitSystem};
use lvwind::vehicle::Vehicle;
use lvwind::{Error, Result};
use std::path::PathBuf;

/// Options of `lvwind vehicle`.
#[derive(Debug, Args)]
pub struct VehicleArgs {
    /// The vehicle file (default: the embedded assets/booster.toml).
    pub file: Option<PathBuf>,
    /// Times (s), comma-separated [default: 0, 30, 60 and 90 s, those inside the vehicle's
    /// burn, and burnout when the burn ends before 90 s].
    #[arg(long, value_delimiter = ',')]
    pub at: Vec<f64>,
    /// Axial specific force for the slosh frequencies (m/s^2, or ft/s^2 with --units us),
    /// positive; default the lift-off value T_sl / m0.
    #[arg(long)]
    pub axial_accel: Option<f64>,
    /// Print the mode shapes at the stations at the first --at time instead.
    #[arg(long)]
    pub modes: bool,
    /// Print the attitude program instead.
    #[arg(long)]
    pub pitch_program: bool,
    /// Unit system.
    #[arg(long, value_parser = super::values::units(), default_value = "si")]
    pub units: UnitSystem,
    /// JSON output.
    #[arg(long)]
    pub json: bool,
}

/// The default `--at` times of a vehicle that burns for `burn_s` (s): 0, 30, 60 and 90 s
/// where inside the burn, and the burnout when it comes before 90 s.
fn default_times(burn_s: f64) -> Vec<f64> {
    let mut t: Vec<f64> = [0.0, 30.0, 60.0, 90.0]
        .into_iter()
        .filter(|t| *t <= burn_s)
        .collect();
    if burn_s < 90.0 && t.last() != Some(&burn_s) {
        t.push(burn_s);
    }
    t
}

fn json_text(v: &serde_json::Value) -> String {
    serde_json::to_string_pretty(v).expect("serializable")
}

/// Prints what `a` asks for of the vehicle: the properties at the --at times (default),
/// the mode shapes or the attitude program.
pub fn vehicle(a: VehicleArgs) -> Result<()> {
    let v = lvwind::vehicle::load_or_default(a.file.as_deref())?;
    let a = VehicleArgs {
        at: if a.at.is_empty() {
            default_times(v.burn_time_s)
        } else {
            a.at
        },
        ..a
    };
    let file = a
        .file
        .as_ref()
        .map_or("the embedded booster".to_string(), |f| {
            f.display().to_string()
        });
    for &t in &a.at {
        if !(t.is_finite() && t >= 0.0 && t <= v.burn_time_s) {
            return Err(Error::Input(format!(
                "--at: {t} s is outside the burn of {file}, 0 to {:.1} s",
                v.burn_time_s
            )));
        }
    }
    if a.pitch_program {
        print_pitch_program(&v, a.json);
        return Ok(());
    }
    if a.modes {
        return print_modes(&v, a.at.first().copied().unwrap_or(0.0), &a);
    }
    let ax = a
        .axial_accel
        .map(|x| a.units.to_si(Quantity::Acceleration, x));
    lvwind::io::check_axial_accel(ax)?;
    let rows = report::vehicle_rows(&v, &a.at, ax);
    if a.json {
        println!(
            "{}",
            json_text(
                &serde_json::json!({"name": v.name, "liftoff_thrust_to_weight": v.liftoff_thrust_to_weight(), "burn_time_s": v.burn_time_s, "rows": rows})
            )
        );
    } else {
        print!("{}", report::format_vehicle(&v, &rows, a.units));
    }
    Ok(())
}

/// The attitude command against time.
fn print_pitch_program(v: &Vehicle, json: bool) {
    let p = &v.pitch_program;
    if json {
        let rows: Vec<_> = p
            .xs()
            .iter()
            .zip(p.ys())
            .map(|(t, th)| serde_json::json!({"time_s": t, "attitude_deg": th.to_degrees()}))
            .collect();
        println!("{}", json_text(&serde_json::json!(rows)));
        return;
    }
    println!(
        "attitude command theta_c against time (zero-lift program of {}; the rate between rows)",
        v.name
    );
    println!("{:>8} {:>13} {:>15}", "t, s", "theta_c, deg", "rate, deg/s");
    let (ts, ths) = (p.xs(), p.ys());
    for (i, (t, th)) in ts.iter().zip(ths).enumerate() {
        let rate = match (ts.get(i + 1), ths.get(i + 1)) {
            (Some(t1), Some(th1)) if t1 > t => {
                format!("{:+.4}", (th1 - th).to_degrees() / (t1 - t))
            }
            _ => "-".to_string(),
        };
        println!("{t:>8.2} {:>13.4} {rate:>15}", th.to_degrees());
    }
}

/// The free-free mode shapes at the stations at time `t`, as the flight sees them: the
/// snapshots' modes interpolated to `t` ([`Vehicle::at`]; no eigenproblem is solved).
fn print_modes(v: &Vehicle, t: f64, a: &VehicleArgs) -> Result<()> {
    let at = v.at(t);
    let modes = ModesAt(at);
    let hz = |i: usize| modes.frequency_rad_s(i) / (2.0 * std::f64::consts::PI);
    if a.json {
        let st: Vec<_> = v
            .grid
            .edges
            .iter()
            .map(|&x| {
                serde_json::json!({
                    "station_m": x,
                    "shape": (0..modes.len()).map(|i| modes.shape(i, x)).collect::<Vec<_>>(),
                    "slope_per_m": (0..modes.len()).map(|i| modes.slope(i, x)).collect::<Vec<_>>(),
                })
            })
            .collect();
        println!(
            "{}",
            json_text(
                &serde_json::json!({"time_s": t, "frequency_hz": (0..modes.len()).map(hz).collect::<Vec<_>>(), "generalized_mass_kg": (0..modes.len()).map(|i| modes.generalized_mass(i)).collect::<Vec<_>>(), "stations": st})
            )
        );
        return Ok(());
    }
    println!("free-free bending modes at t = {t:.1} s (normalized to 1 at the nose)");
    print!("{:>10}", format!("s, {}", a.units.label(Quantity::Length)));
    for i in 0..modes.len() {
        print!("  {:>9}", format!("phi{} ({:.2} Hz)", i + 1, hz(i)));
    }
    println!();
    for &x in v.grid.edges.iter().step_by(2) {
        print!("{:>10.2}", a.units.from_si(Quantity::Length, x));
        for i in 0..modes.len() {
            print!("  {:>16.4}", modes.shape(i, x));
        }
        println!();
    }
    Ok(())
}

/// The modes of a [`lvwind::vehicle::VehicleAt`] under the names the listing uses.
struct ModesAt<'v>(lvwind::vehicle::VehicleAt<'v>);

impl ModesAt<'_> {
    fn len(&self) -> usize {
        self.0.modes
    }
    fn frequency_rad_s(&self, i: usize) -> f64 {
        self.0.omega[i]
    }
    fn generalized_mass(&self, i: usize) -> f64 {
        self.0.gen_mass[i]
    }
    fn shape(&self, i: usize, s: f64) -> f64 {
        self.0.shape(i, s)
    }
    fn slope(&self, i: usize, s: f64) -> f64 {
        self.0.slope(i, s)
    }
}
