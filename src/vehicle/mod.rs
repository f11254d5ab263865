//! The vehicle: geometry, mass and its distribution against time, free-free bending modes,
//! propellant slosh, aerodynamics, propulsion and the control parameters, loaded from a
//! definition file (see [`definition`]) and prepared for flight as interpolated snapshots.
//!
//! Stations s are measured along the undeformed centreline from the gimbal (s = 0) to the
//! nose tip (s = L). Mass properties and modes are computed at snapshot times (every
//! `structure.snapshot_interval_s` of the burn) and interpolated linearly in between; the
//! rate of change of mode shapes is neglected, as in the seed paper.

pub use crate::control::ControlParams;

pub mod aero;
pub mod at;
pub mod definition;
pub mod slosh;
pub mod snapshot;
pub mod structure;

use crate::control::guidance::{zero_lift_pitch_program, PitchProgramInput};
use crate::numerics::interpolation::Table;
use crate::units::G0;
use definition::{PropellantRole, VehicleFile};
use std::fmt;
use std::path::Path;
pub use structure::PointMass;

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
    pub grid: snapshot::Grid,
    /// Mass properties and modes at the snapshot times.
    pub snapshots: Vec<snapshot::Snapshot>,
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
        let text = crate::io::input::read_text(path).map_err(|e| {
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
        Vehicle::from_definition(&def, path)
    }

    /// Validates a parsed definition section by section, converts it to SI and prepares it
    /// for flight (the snapshots and, for a generated program, the pitch program).
    pub fn from_definition(d: &VehicleFile, path: &str) -> Result<Vehicle, VehicleError> {
        let g = &d.geometry;
        let cx = g.validate(path)?;
        let structure = d.structure.convert(&cx)?;
        let point_masses = (d.point_masses.iter().enumerate())
            .map(|(i, p)| p.convert(i, &cx))
            .collect::<Result<Vec<_>, _>>()?;
        let propulsion = d.propulsion.convert(&cx)?;
        let (tanks, burn_time) = definition::convert_tanks(&d.tanks, &propulsion, &cx)?;
        let len = cx.length_m;
        let aero = aero::Aerodynamics::new(
            path,
            &d.aerodynamics,
            len,
            g.diameter_m,
            g.nose_cone_length_m,
        )?;
        let (control, pitch_program) = d.control.convert(&cx, burn_time)?;
        let mut v = Vehicle {
            name: d.name.clone(),
            description: d.description.clone(),
            length_m: len,
            diameter_m: g.diameter_m,
            nose_cone_length_m: g.nose_cone_length_m,
            structure_mass: structure.structure_mass,
            bending_stiffness: structure.bending_stiffness,
            modal_damping: structure.modal_damping,
            elements: structure.elements,
            point_masses,
            tanks,
            propulsion,
            grid: snapshot::Grid::new(len, structure.elements, &aero),
            aero,
            control,
            pitch_program,
            burn_time_s: burn_time,
            load_station_m: structure.load_station_m,
            snapshot_interval_s: structure.snapshot_interval_s,
            snapshots: Vec::new(),
        };
        let tw = v.liftoff_thrust_to_weight();
        if tw <= 1.0 {
            return Err(verr(path, "propulsion.sea_level_thrust_n", format!("lift-off thrust-to-weight ratio is {tw:.3}: it must exceed 1 for the vehicle to rise")));
        }
        v.prepare(path)?;
        Ok(v)
    }

    /// Computes the snapshots (mass properties and modes) and, for a generated program, the
    /// zero-lift pitch program. Every constructor does it; call it again after changing the
    /// fields of a vehicle (its stiffness, damping, tanks...).
    pub fn prepare(&mut self, path: &str) -> Result<(), VehicleError> {
        let n = (self.burn_time_s / self.snapshot_interval_s).ceil() as usize;
        let mut snaps = Vec::with_capacity(n + 1);
        for i in 0..=n {
            let t = (i as f64 * self.snapshot_interval_s).min(self.burn_time_s);
            let s = snapshot::Snapshot::compute(self, t).map_err(|e| {
                verr(path, "structure.bending_stiffness_n_m2", format!("the free-free modes at t = {t:.1} s cannot be computed: {e} (a structure too weak or too inconsistent to have positive bending frequencies)"))
            })?;
            let f1 = s.frequency_hz(0);
            if !(f1 >= MIN_FIRST_BENDING_HZ) {
                return Err(verr(path, "structure.bending_stiffness_n_m2", format!("the first bending frequency at t = {t:.1} s is {f1:.3e} Hz: a structure this weak cannot be flown (the allowed minimum is {MIN_FIRST_BENDING_HZ} Hz)")));
            }
            snaps.push(s);
        }
        self.snapshots = snaps;
        let generated = self
            .pitch_program_input()
            .map(|p| zero_lift_pitch_program(&p));
        if let Some(program) = generated {
            self.pitch_program = program.map_err(|e| {
                verr(path, "control.pitch_program", format!("the zero-lift pitch program cannot be generated: {e} (a vehicle that cannot fly)"))
            })?;
        }
        Ok(())
    }

    /// What [`crate::control::guidance`] needs to generate the zero-lift pitch program, for a
    /// vehicle whose program is generated (`None` for an explicit table).
    pub fn pitch_program_input(&self) -> Option<PitchProgramInput<'_>> {
        let (kick_rad, kick_duration_s) = self.control.kick?;
        Some(PitchProgramInput {
            vertical_until_s: self.control.vertical_until_s,
            kick_rad,
            kick_duration_s,
            burn_time_s: self.burn_time_s,
            liftoff_mass_kg: self.mass_properties(0.0).mass_kg,
            mass_flow_kg_s: self.propulsion.mass_flow_kg_s,
            vacuum_thrust_n: self.propulsion.vacuum_thrust_n,
            nozzle_exit_area_m2: self.propulsion.nozzle_exit_area_m2,
            reference_area_m2: self.reference_area_m2(),
            axial_force_coefficient: &self.aero.axial_force_coefficient,
        })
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
    #[inline]
    pub fn snapshot_pair(&self, t: f64) -> (&snapshot::Snapshot, &snapshot::Snapshot, f64) {
        let s = &self.snapshots;
        let n = s.len();
        if n == 1 || t <= s[0].time_s {
            return (&s[0], &s[0], 0.0);
        }
        if t >= s[n - 1].time_s {
            return (&s[n - 1], &s[n - 1], 0.0);
        }
        // the snapshots are evenly spaced: start from the interval t falls in, and step to
        // the first snapshot after t (what a binary search finds, without its scattered reads)
        let mut j = ((t / self.snapshot_interval_s) as usize + 1).clamp(1, n - 1);
        while j < n - 1 && s[j].time_s <= t {
            j += 1;
        }
        while j > 1 && s[j - 1].time_s > t {
            j -= 1;
        }
        let (a, b) = (&s[j - 1], &s[j]);
        (a, b, (t - a.time_s) / (b.time_s - a.time_s))
    }
}

#[cfg(test)]
mod tests;
