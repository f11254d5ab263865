//! The vehicle: geometry, mass and its distribution against time, free-free bending modes,
//! propellant slosh, aerodynamics, propulsion and the control parameters, loaded from a
//! definition file (see [`definition`]) and prepared for flight as interpolated snapshots.
//!
//! Stations s are measured along the undeformed centreline from the gimbal (s = 0) to the
//! nose tip (s = L). Mass properties and modes are computed at snapshot times (every
//! `structure.snapshot_interval_s` of the burn) and interpolated linearly in between; the
//! rate of change of mode shapes is neglected, as in the seed paper.

pub mod aero;
pub mod at;
pub mod definition;
pub mod mass;
pub mod slosh;
pub mod structure;

use crate::atmosphere;
use crate::table::Table;
use crate::units::G0;
use definition::{PropellantRole, VehicleFile};
use std::fmt;
use std::path::Path;

/// Most bending modes a vehicle may keep.
pub const MAX_MODES: usize = 5;
/// Lowest first bending frequency a vehicle may have (Hz): below it the structure is too
/// weak for the quasi-static aerodynamics and the small-deflection model.
pub const MIN_FIRST_BENDING_HZ: f64 = 0.1;
/// Most tanks (slosh modes) a vehicle may have.
pub const MAX_TANKS: usize = 4;

/// A problem with a vehicle file: the file, the key (or line) and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleError {
    /// The file, as given.
    pub path: String,
    /// The key (`structure.bending_stiffness_n_m2[3]`) or `line N` of a syntax error.
    pub key: String,
    /// What is wrong and the allowed range.
    pub message: String,
}

impl fmt::Display for VehicleError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}: {}", self.path, self.key, self.message)
    }
}

impl std::error::Error for VehicleError {}

/// A point mass, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct PointMass {
    /// What it is.
    pub name: String,
    /// Station s (m).
    pub station_m: f64,
    /// Mass (kg).
    pub mass_kg: f64,
    /// Own pitch inertia about its centre (kg m^2).
    pub pitch_inertia_kg_m2: f64,
}

/// A propellant tank, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Tank {
    /// What it is.
    pub name: String,
    /// Oxidizer or fuel.
    pub role: PropellantRole,
    /// Station of the bottom (m).
    pub bottom_station_m: f64,
    /// Station of the top (m).
    pub top_station_m: f64,
    /// Inner radius R (m).
    pub radius_m: f64,
    /// Propellant density rho (kg/m^3).
    pub density_kg_m3: f64,
    /// Propellant at lift-off (kg).
    pub initial_mass_kg: f64,
    /// Outflow (kg/s): its share of the engine flow.
    pub flow_kg_s: f64,
    /// Slosh damping ratio.
    pub slosh_damping_ratio: f64,
}

impl Tank {
    /// Cross-section area pi R^2 (m^2).
    pub fn area_m2(&self) -> f64 {
        std::f64::consts::PI * self.radius_m * self.radius_m
    }
    /// Propellant mass at time t (kg), draining at the constant flow, never negative.
    pub fn propellant_mass(&self, t: f64) -> f64 {
        (self.initial_mass_kg - self.flow_kg_s * t.max(0.0)).max(0.0)
    }
    /// Liquid depth h at time t (m): the propellant drains from the top.
    pub fn depth(&self, t: f64) -> f64 {
        self.propellant_mass(t) / (self.density_kg_m3 * self.area_m2())
    }
}

/// Engines, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Propulsion {
    /// Sea-level thrust T_sl (N).
    pub sea_level_thrust_n: f64,
    /// Vacuum thrust T_vac = T_sl + p0 A_e (N).
    pub vacuum_thrust_n: f64,
    /// Nozzle exit area A_e (m^2).
    pub nozzle_exit_area_m2: f64,
    /// Vacuum specific impulse (s).
    pub vacuum_specific_impulse_s: f64,
    /// Total propellant mass flow mdot = T_vac / (Isp_vac g0) (kg/s).
    pub mass_flow_kg_s: f64,
    /// Oxidizer-to-fuel mixture ratio.
    pub mixture_ratio: f64,
}

impl Propulsion {
    /// Thrust T (N) at ambient pressure `pressure_pa`: T = T_vac - p A_e.
    pub fn thrust(&self, pressure_pa: f64) -> f64 {
        self.vacuum_thrust_n - pressure_pa * self.nozzle_exit_area_m2
    }
}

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

/// The vehicle, validated and prepared for flight.
#[derive(Debug, Clone)]
pub struct Vehicle {
    /// Name from the file.
    pub name: String,
    /// Description from the file.
    pub description: Option<String>,
    /// Length L (m).
    pub length_m: f64,
    /// Diameter D (m).
    pub diameter_m: f64,
    /// Nose cone length (m).
    pub nose_cone_length_m: f64,
    /// Dry structural mass per length m_s(s) (kg/m).
    pub structure_mass: Table,
    /// Bending stiffness EI(s) (N m^2).
    pub bending_stiffness: Table,
    /// Damping ratio of each kept mode.
    pub modal_damping: Vec<f64>,
    /// Number of beam elements.
    pub elements: usize,
    /// Point masses.
    pub point_masses: Vec<PointMass>,
    /// Tanks.
    pub tanks: Vec<Tank>,
    /// Engines.
    pub propulsion: Propulsion,
    /// Aerodynamics.
    pub aero: aero::Aerodynamics,
    /// Control parameters.
    pub control: ControlParams,
    /// Attitude command theta_c(t) (rad from the horizontal); set by [`Vehicle::prepare`].
    pub pitch_program: Table,
    /// Burn time t_b: the first tank to run dry (s).
    pub burn_time_s: f64,
    /// The station of the seed paper's bending-moment output (m).
    pub load_station_m: f64,
    /// Snapshot interval (s).
    pub snapshot_interval_s: f64,
    /// The segments along the body used for aerodynamics, loads and the beam elements.
    pub grid: mass::Grid,
    /// Mass properties and modes at the snapshot times.
    pub snapshots: Vec<mass::Snapshot>,
}

/// The definition of the default vehicle, `assets/booster.toml`, as embedded in the program.
pub const DEFAULT_BOOSTER_TOML: &str = include_str!("../../assets/booster.toml");

/// Loads and prepares the vehicle defined in the file at `path`, or without one the
/// embedded default ([`DEFAULT_BOOSTER_TOML`]); a bad file is an input error.
pub fn load_or_default(path: Option<&Path>) -> crate::Result<Vehicle> {
    match path {
        Some(p) => Vehicle::load(p).map_err(|e| crate::Error::Input(e.to_string())),
        None => Ok(Vehicle::default_booster()),
    }
}

fn verr(path: &str, key: impl Into<String>, message: impl Into<String>) -> VehicleError {
    VehicleError {
        path: path.to_string(),
        key: key.into(),
        message: message.into(),
    }
}

/// Checks that `v` is finite and within [lo, hi] (inclusive), naming `key`.
fn check_range(
    path: &str,
    key: &str,
    v: f64,
    lo: f64,
    hi: f64,
    unit: &str,
) -> Result<(), VehicleError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(verr(
            path,
            key,
            format!("{v} is outside the allowed range {lo} to {hi} {unit}"),
        ))
    }
}

/// Checks that `v` is finite and > lo (and <= hi), naming `key`.
fn check_above(
    path: &str,
    key: &str,
    v: f64,
    lo: f64,
    hi: f64,
    unit: &str,
) -> Result<(), VehicleError> {
    if v.is_finite() && v > lo && v <= hi {
        Ok(())
    } else {
        Err(verr(
            path,
            key,
            format!("{v} must be greater than {lo} and at most {hi} {unit}"),
        ))
    }
}

fn table(path: &str, xkey: &str, x: &[f64], ykey: &str, y: &[f64]) -> Result<Table, VehicleError> {
    if x.len() < 2 {
        return Err(verr(
            path,
            xkey,
            format!("needs at least 2 entries, has {}", x.len()),
        ));
    }
    if y.len() != x.len() {
        return Err(verr(
            path,
            ykey,
            format!("has {} entries but {xkey} has {}", y.len(), x.len()),
        ));
    }
    for (i, w) in x.windows(2).enumerate() {
        if !(w[1] > w[0]) {
            return Err(verr(path, format!("{xkey}[{}]", i + 1), format!("{} must be greater than the entry before it ({}): the table must be strictly increasing", w[1], w[0])));
        }
    }
    for (i, v) in x.iter().chain(y).enumerate() {
        if !v.is_finite() {
            let (k, j) = if i < x.len() {
                (xkey, i)
            } else {
                (ykey, i - x.len())
            };
            return Err(verr(path, format!("{k}[{j}]"), "is not a finite number"));
        }
    }
    Ok(Table::new(x.to_vec(), y.to_vec()).expect("checked"))
}

impl Vehicle {
    /// Loads and prepares the vehicle defined in the TOML file at `path`.
    pub fn load(path: &Path) -> Result<Vehicle, VehicleError> {
        let shown = path.display().to_string();
        let text = crate::input::read_text(path).map_err(|e| {
            verr(
                &shown,
                e.line.map_or("file".into(), |l| format!("line {l}")),
                format!("cannot read the vehicle file: {}", e.message),
            )
        })?;
        Vehicle::from_toml(&text, &shown)
    }

    /// The default vehicle, `assets/booster.toml`, embedded in the program.
    pub fn default_booster() -> Vehicle {
        Vehicle::from_toml(DEFAULT_BOOSTER_TOML, "assets/booster.toml")
            .expect("the embedded default vehicle is valid")
    }

    /// Parses, validates and prepares a vehicle from TOML text; `path` names it in errors.
    pub fn from_toml(text: &str, path: &str) -> Result<Vehicle, VehicleError> {
        let def: VehicleFile = toml::from_str(text).map_err(|e| {
            let line = e
                .span()
                .map(|s| {
                    1 + text.as_bytes()[..s.start.min(text.len())]
                        .iter()
                        .filter(|b| **b == b'\n')
                        .count()
                })
                .map(|l| format!("line {l}"))
                .unwrap_or_else(|| "file".into());
            verr(path, line, e.message().replace('\n', " "))
        })?;
        let mut v = Vehicle::from_definition(&def, path)?;
        v.prepare(path)?;
        Ok(v)
    }

    /// Validates a parsed definition and converts it to SI (without the flight preparation).
    pub fn from_definition(d: &VehicleFile, path: &str) -> Result<Vehicle, VehicleError> {
        let g = &d.geometry;
        check_above(path, "geometry.length_m", g.length_m, 0.0, 500.0, "m")?;
        check_above(
            path,
            "geometry.diameter_m",
            g.diameter_m,
            0.0,
            0.5 * g.length_m,
            "m (half the length)",
        )?;
        check_range(
            path,
            "geometry.nose_cone_length_m",
            g.nose_cone_length_m,
            0.0,
            0.9 * g.length_m,
            "m (0.9 of the length)",
        )?;
        let len = g.length_m;

        let s = &d.structure;
        let ms = table(
            path,
            "structure.station_m",
            &s.station_m,
            "structure.mass_per_length_kg_m",
            &s.mass_per_length_kg_m,
        )?;
        let ei = table(
            path,
            "structure.station_m",
            &s.station_m,
            "structure.bending_stiffness_n_m2",
            &s.bending_stiffness_n_m2,
        )?;
        if s.station_m[0] != 0.0 {
            return Err(verr(
                path,
                "structure.station_m[0]",
                format!("{} must be 0 (the gimbal)", s.station_m[0]),
            ));
        }
        let last = *s.station_m.last().unwrap();
        if (last - len).abs() > 1e-9 * len {
            return Err(verr(
                path,
                format!("structure.station_m[{}]", s.station_m.len() - 1),
                format!("{last} must equal geometry.length_m = {len}"),
            ));
        }
        for (i, &m) in s.mass_per_length_kg_m.iter().enumerate() {
            check_above(
                path,
                &format!("structure.mass_per_length_kg_m[{i}]"),
                m,
                0.0,
                1e6,
                "kg/m",
            )?;
        }
        for (i, &e) in s.bending_stiffness_n_m2.iter().enumerate() {
            check_above(
                path,
                &format!("structure.bending_stiffness_n_m2[{i}]"),
                e,
                0.0,
                1e15,
                "N m^2",
            )?;
        }
        if !(1..=MAX_MODES).contains(&s.modes) {
            return Err(verr(
                path,
                "structure.modes",
                format!("{} is outside the allowed range 1 to {MAX_MODES}", s.modes),
            ));
        }
        if s.damping_ratio.len() != s.modes {
            return Err(verr(
                path,
                "structure.damping_ratio",
                format!(
                    "has {} entries; give one per mode ({})",
                    s.damping_ratio.len(),
                    s.modes
                ),
            ));
        }
        for (i, &z) in s.damping_ratio.iter().enumerate() {
            check_range(
                path,
                &format!("structure.damping_ratio[{i}]"),
                z,
                0.0,
                0.5,
                "",
            )?;
        }
        if !(40..=300).contains(&s.elements) {
            return Err(verr(
                path,
                "structure.elements",
                format!("{} is outside the allowed range 40 to 300", s.elements),
            ));
        }
        check_range(
            path,
            "structure.snapshot_interval_s",
            s.snapshot_interval_s,
            0.5,
            20.0,
            "s",
        )?;
        check_above(
            path,
            "structure.load_station_fraction",
            s.load_station_fraction,
            0.0,
            0.999,
            "",
        )?;

        let mut point_masses = Vec::new();
        for (i, p) in d.point_masses.iter().enumerate() {
            let k = |f: &str| format!("point_mass[{i}] ({}).{f}", p.name);
            check_range(
                path,
                &k("station_m"),
                p.station_m,
                0.0,
                len,
                "m (on the body)",
            )?;
            check_above(path, &k("mass_kg"), p.mass_kg, 0.0, 1e8, "kg")?;
            check_range(
                path,
                &k("pitch_inertia_kg_m2"),
                p.pitch_inertia_kg_m2,
                0.0,
                1e10,
                "kg m^2",
            )?;
            point_masses.push(PointMass {
                name: p.name.clone(),
                station_m: p.station_m,
                mass_kg: p.mass_kg,
                pitch_inertia_kg_m2: p.pitch_inertia_kg_m2,
            });
        }

        let pr = &d.propulsion;
        check_above(
            path,
            "propulsion.sea_level_thrust_n",
            pr.sea_level_thrust_n,
            0.0,
            1e9,
            "N",
        )?;
        check_above(
            path,
            "propulsion.vacuum_specific_impulse_s",
            pr.vacuum_specific_impulse_s,
            50.0,
            1000.0,
            "s",
        )?;
        check_range(
            path,
            "propulsion.nozzle_exit_area_m2",
            pr.nozzle_exit_area_m2,
            0.0,
            0.8 * std::f64::consts::PI * g.diameter_m * g.diameter_m,
            "m^2 (the base area, 0.8 pi D^2)",
        )?;
        check_above(
            path,
            "propulsion.mixture_ratio",
            pr.mixture_ratio,
            0.0,
            20.0,
            "",
        )?;
        let vacuum_thrust = pr.sea_level_thrust_n
            + atmosphere::state(0.0).expect("sea level").pressure_pa * pr.nozzle_exit_area_m2;
        let mdot = vacuum_thrust / (pr.vacuum_specific_impulse_s * G0);
        let propulsion = Propulsion {
            sea_level_thrust_n: pr.sea_level_thrust_n,
            vacuum_thrust_n: vacuum_thrust,
            nozzle_exit_area_m2: pr.nozzle_exit_area_m2,
            vacuum_specific_impulse_s: pr.vacuum_specific_impulse_s,
            mass_flow_kg_s: mdot,
            mixture_ratio: pr.mixture_ratio,
        };

        if d.tanks.is_empty() || d.tanks.len() > MAX_TANKS {
            return Err(verr(
                path,
                "tank",
                format!("{} tanks; give 1 to {MAX_TANKS}", d.tanks.len()),
            ));
        }
        let role_total = |r: PropellantRole| {
            d.tanks
                .iter()
                .filter(|t| t.role == r)
                .map(|t| t.propellant_mass_kg)
                .sum::<f64>()
        };
        let (ox_total, fu_total) = (
            role_total(PropellantRole::Oxidizer),
            role_total(PropellantRole::Fuel),
        );
        let ratio = pr.mixture_ratio;
        let (ox_flow, fu_flow) = (mdot * ratio / (1.0 + ratio), mdot / (1.0 + ratio));
        let mut tanks = Vec::new();
        for (i, t) in d.tanks.iter().enumerate() {
            let k = |f: &str| format!("tank[{i}] ({}).{f}", t.name);
            check_range(
                path,
                &k("bottom_station_m"),
                t.bottom_station_m,
                0.0,
                len,
                "m (on the body)",
            )?;
            check_range(
                path,
                &k("top_station_m"),
                t.top_station_m,
                t.bottom_station_m,
                len,
                "m (above the bottom, on the body)",
            )?;
            if t.top_station_m <= t.bottom_station_m {
                return Err(verr(
                    path,
                    k("top_station_m"),
                    "must be above bottom_station_m",
                ));
            }
            check_above(
                path,
                &k("radius_m"),
                t.radius_m,
                0.0,
                0.5 * g.diameter_m,
                "m (inside the body)",
            )?;
            check_above(
                path,
                &k("density_kg_m3"),
                t.density_kg_m3,
                0.0,
                25_000.0,
                "kg/m^3",
            )?;
            let capacity = t.density_kg_m3
                * std::f64::consts::PI
                * t.radius_m
                * t.radius_m
                * (t.top_station_m - t.bottom_station_m);
            check_above(
                path,
                &k("propellant_mass_kg"),
                t.propellant_mass_kg,
                0.0,
                capacity,
                "kg (the tank's capacity)",
            )?;
            check_range(
                path,
                &k("slosh_damping_ratio"),
                t.slosh_damping_ratio,
                0.0,
                0.5,
                "",
            )?;
            for (j, o) in d.tanks.iter().enumerate().take(i) {
                if t.bottom_station_m < o.top_station_m && o.bottom_station_m < t.top_station_m {
                    return Err(verr(
                        path,
                        k("bottom_station_m"),
                        format!("tank overlaps tank[{j}] ({})", o.name),
                    ));
                }
            }
            let (share_total, flow) = match t.role {
                PropellantRole::Oxidizer => (ox_total, ox_flow),
                PropellantRole::Fuel => (fu_total, fu_flow),
            };
            tanks.push(Tank {
                name: t.name.clone(),
                role: t.role,
                bottom_station_m: t.bottom_station_m,
                top_station_m: t.top_station_m,
                radius_m: t.radius_m,
                density_kg_m3: t.density_kg_m3,
                initial_mass_kg: t.propellant_mass_kg,
                flow_kg_s: flow * t.propellant_mass_kg / share_total,
                slosh_damping_ratio: t.slosh_damping_ratio,
            });
        }
        if ox_total == 0.0 || fu_total == 0.0 {
            return Err(verr(
                path,
                "tank",
                "needs at least one oxidizer and one fuel tank",
            ));
        }
        let load_ratio = ox_total / fu_total;
        if (load_ratio / ratio - 1.0).abs() > 0.1 {
            return Err(verr(path, "propulsion.mixture_ratio", format!("{ratio} differs by more than 10 % from the loaded oxidizer/fuel ratio {load_ratio:.3}: one propellant would be left unburned")));
        }
        let burn_time = tanks
            .iter()
            .map(|t| t.initial_mass_kg / t.flow_kg_s)
            .fold(f64::INFINITY, f64::min);

        let a = &d.aerodynamics;
        let aero = aero::Aerodynamics::new(path, a, len, g.diameter_m, g.nose_cone_length_m)?;

        let c = &d.control;
        let ck = |f: &str| format!("control.{f}");
        check_range(
            path,
            &ck("attitude_gain"),
            c.attitude_gain,
            0.0,
            50.0,
            "rad/rad",
        )?;
        check_range(path, &ck("rate_gain_s"), c.rate_gain_s, 0.0, 50.0, "s")?;
        check_range(
            path,
            &ck("attitude_sensor_station_m"),
            c.attitude_sensor_station_m,
            0.0,
            len,
            "m (on the body)",
        )?;
        check_range(
            path,
            &ck("rate_sensor_station_m"),
            c.rate_sensor_station_m,
            0.0,
            len,
            "m (on the body)",
        )?;
        check_above(
            path,
            &ck("filter_frequency_hz"),
            c.filter_frequency_hz,
            0.0,
            100.0,
            "Hz",
        )?;
        check_above(
            path,
            &ck("filter_damping_ratio"),
            c.filter_damping_ratio,
            0.0,
            5.0,
            "",
        )?;
        check_above(
            path,
            &ck("actuator_pole_rad_s"),
            c.actuator_pole_rad_s,
            0.0,
            1000.0,
            "rad/s",
        )?;
        check_above(
            path,
            &ck("actuator_frequency_hz"),
            c.actuator_frequency_hz,
            0.0,
            200.0,
            "Hz",
        )?;
        check_above(
            path,
            &ck("actuator_damping_ratio"),
            c.actuator_damping_ratio,
            0.0,
            5.0,
            "",
        )?;
        check_above(
            path,
            &ck("max_gimbal_deg"),
            c.max_gimbal_deg,
            0.0,
            30.0,
            "deg",
        )?;
        check_above(
            path,
            &ck("max_gimbal_rate_deg_s"),
            c.max_gimbal_rate_deg_s,
            0.0,
            200.0,
            "deg/s",
        )?;
        let pp = &c.pitch_program;
        check_range(
            path,
            "control.pitch_program.vertical_until_s",
            pp.vertical_until_s,
            0.0,
            burn_time,
            "s (the burn time)",
        )?;
        let (kick, pitch_program) = match (
            &pp.time_s,
            &pp.attitude_deg,
            pp.kick_deg,
            pp.kick_duration_s,
        ) {
            (Some(t), Some(th), None, None) => {
                let rad: Vec<f64> = th.iter().map(|d| d.to_radians()).collect();
                for (i, d) in th.iter().enumerate() {
                    check_range(
                        path,
                        &format!("control.pitch_program.attitude_deg[{i}]"),
                        *d,
                        0.0,
                        90.0,
                        "deg",
                    )?;
                }
                (
                    None,
                    table(
                        path,
                        "control.pitch_program.time_s",
                        t,
                        "control.pitch_program.attitude_deg",
                        &rad,
                    )?,
                )
            }
            (None, None, Some(k), Some(dur)) => {
                check_range(path, "control.pitch_program.kick_deg", k, 0.0, 30.0, "deg")?;
                check_above(
                    path,
                    "control.pitch_program.kick_duration_s",
                    dur,
                    0.0,
                    60.0,
                    "s",
                )?;
                let vertical =
                    Table::new(vec![0.0], vec![std::f64::consts::FRAC_PI_2]).expect("one point");
                (Some((k.to_radians(), dur)), vertical)
            }
            _ => {
                return Err(verr(path, "control.pitch_program", "give either time_s and attitude_deg (a table) or kick_deg and kick_duration_s (a generated zero-lift program), not both or parts"));
            }
        };
        let control = ControlParams {
            attitude_gain: c.attitude_gain,
            rate_gain_s: c.rate_gain_s,
            attitude_sensor_station_m: c.attitude_sensor_station_m,
            rate_sensor_station_m: c.rate_sensor_station_m,
            filter_frequency_rad_s: 2.0 * std::f64::consts::PI * c.filter_frequency_hz,
            filter_damping_ratio: c.filter_damping_ratio,
            actuator_pole_rad_s: c.actuator_pole_rad_s,
            actuator_frequency_rad_s: 2.0 * std::f64::consts::PI * c.actuator_frequency_hz,
            actuator_damping_ratio: c.actuator_damping_ratio,
            max_gimbal_rad: c.max_gimbal_deg.to_radians(),
            max_gimbal_rate_rad_s: c.max_gimbal_rate_deg_s.to_radians(),
            vertical_until_s: pp.vertical_until_s,
            kick,
        };

        let v = Vehicle {
            name: d.name.clone(),
            description: d.description.clone(),
            length_m: len,
            diameter_m: g.diameter_m,
            nose_cone_length_m: g.nose_cone_length_m,
            structure_mass: ms,
            bending_stiffness: ei,
            modal_damping: s.damping_ratio.clone(),
            elements: s.elements,
            point_masses,
            tanks,
            propulsion,
            aero: aero.clone(),
            control,
            pitch_program,
            burn_time_s: burn_time,
            load_station_m: s.load_station_fraction * len,
            snapshot_interval_s: s.snapshot_interval_s,
            grid: mass::Grid::new(len, s.elements, &aero),
            snapshots: Vec::new(),
        };
        let tw = v.liftoff_thrust_to_weight();
        if tw <= 1.0 {
            return Err(verr(path, "propulsion.sea_level_thrust_n", format!("lift-off thrust-to-weight ratio is {tw:.3}: it must exceed 1 for the vehicle to rise")));
        }
        Ok(v)
    }

    /// Computes the snapshots (mass properties and modes) and, for a generated program, the
    /// zero-lift pitch program. Called by the loaders; call again after changing the vehicle.
    pub fn prepare(&mut self, path: &str) -> Result<(), VehicleError> {
        let n = (self.burn_time_s / self.snapshot_interval_s).ceil() as usize;
        let mut snaps = Vec::with_capacity(n + 1);
        for i in 0..=n {
            let t = (i as f64 * self.snapshot_interval_s).min(self.burn_time_s);
            let s = mass::Snapshot::compute(self, t).map_err(|e| {
                verr(path, "structure.bending_stiffness_n_m2", format!("the free-free modes at t = {t:.1} s cannot be computed: {e} (a structure too weak or too inconsistent to have positive bending frequencies)"))
            })?;
            let f1 = s.frequency_hz(0);
            if !(f1 >= MIN_FIRST_BENDING_HZ) {
                return Err(verr(path, "structure.bending_stiffness_n_m2", format!("the first bending frequency at t = {t:.1} s is {f1:.3e} Hz: a structure this weak cannot be flown (the allowed minimum is {MIN_FIRST_BENDING_HZ} Hz)")));
            }
            snaps.push(s);
        }
        self.snapshots = snaps;
        if let Some((kick, duration)) = self.control.kick {
            self.pitch_program = crate::control::zero_lift_pitch_program(self, kick, duration);
        }
        Ok(())
    }

    /// Lift-off thrust-to-weight ratio T_sl / (m0 g0).
    pub fn liftoff_thrust_to_weight(&self) -> f64 {
        self.propulsion.sea_level_thrust_n / (self.mass_properties(0.0).mass_kg * G0)
    }

    /// Reference area S = pi D^2 / 4 (m^2).
    pub fn reference_area_m2(&self) -> f64 {
        std::f64::consts::PI * self.diameter_m * self.diameter_m / 4.0
    }

    /// The two snapshots around time `t` and the weight of the second: values at t are
    /// (1 - f) a + f b. Times beyond the last snapshot use the last.
    pub fn snapshot_pair(&self, t: f64) -> (&mass::Snapshot, &mass::Snapshot, f64) {
        let s = &self.snapshots;
        let n = s.len();
        if n == 1 || t <= s[0].time_s {
            return (&s[0], &s[0], 0.0);
        }
        if t >= s[n - 1].time_s {
            return (&s[n - 1], &s[n - 1], 0.0);
        }
        let j = s.partition_point(|x| x.time_s <= t);
        let (a, b) = (&s[j - 1], &s[j]);
        (a, b, (t - a.time_s) / (b.time_s - a.time_s))
    }
}

#[cfg(test)]
mod tests;
