//! The vehicle prepared for flight: loaded from its file, validated, and its snapshots
//! (mass properties and modes) and pitch program computed.

use super::aero;
use super::airframe::{Airframe, Grid};
use super::definition::{self, VehicleFile};
use super::parts::{verr, VehicleError, MIN_FIRST_BENDING_HZ};
use super::snapshot::Snapshot;
use crate::control::zero_lift_pitch_program;
use std::path::Path;

/// The vehicle, validated and prepared for flight: its [`Airframe`] (every field of which
/// reads through the vehicle, `vehicle.length_m`) and the snapshots of its mass properties
/// and modes. The airframe is what the snapshots are computed from, so the vehicle owns
/// both rather than the airframe owning its own snapshots.
#[derive(Debug, Clone)]
pub struct Vehicle {
    /// The vehicle as defined.
    pub airframe: Airframe,
    /// Mass properties and modes at the snapshot times.
    pub snapshots: Vec<Snapshot>,
}

impl std::ops::Deref for Vehicle {
    type Target = Airframe;
    fn deref(&self) -> &Airframe {
        &self.airframe
    }
}

impl std::ops::DerefMut for Vehicle {
    /// The airframe to change (a `--set` override, a test): call [`Vehicle::prepare`] after,
    /// for snapshots of the changed airframe.
    fn deref_mut(&mut self) -> &mut Airframe {
        &mut self.airframe
    }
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

impl Vehicle {
    /// Loads and prepares the vehicle defined in the TOML file at `path`.
    pub fn load(path: &Path) -> Result<Vehicle, VehicleError> {
        let shown = path.display().to_string();
        let text = crate::io::read_text(path).map_err(|e| {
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
            let line = crate::io::toml_error_line(text, &e)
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
        let allowables = (d.allowables.as_ref())
            .map(|a| a.convert(path, len))
            .transpose()?;
        let mut v = Vehicle {
            airframe: Airframe {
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
                grid: Grid::new(len, structure.elements, &aero),
                aero,
                control,
                pitch_program,
                burn_time_s: burn_time,
                load_station_m: structure.load_station_m,
                snapshot_interval_s: structure.snapshot_interval_s,
                allowables,
            },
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
            let s = Snapshot::compute(self, t).map_err(|e| {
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

    /// The two snapshots around time `t` and the weight of the second: values at t are
    /// (1 - f) a + f b. Times beyond the last snapshot use the last.
    #[inline]
    pub fn snapshot_pair(&self, t: f64) -> (&Snapshot, &Snapshot, f64) {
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
