//! The vehicle definition file (TOML): the serde structures, with every quantity's unit in
//! its key name, and the validation that turns a file into a [`super::Vehicle`].
//!
//! Unknown keys are errors (a misspelt key must not be silently ignored). See
//! `assets/booster.toml` for a complete, commented example.

pub use super::parts::PropellantRole;
use super::parts::{table, verr};
use super::{ControlParams, PointMass, Propulsion, Tank, VehicleError};
use super::{MAX_MODES, MAX_TANKS};
use crate::environment::atmosphere;
use crate::numerics::Table;
use crate::units::G0;
use serde::Deserialize;

/// The whole file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleFile {
    /// A short name.
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: Option<String>,
    /// Outer shape.
    pub geometry: GeometryDef,
    /// Structural mass and stiffness along the body, and the modes to compute.
    pub structure: StructureDef,
    /// Concentrated masses (engines, payload, instruments).
    #[serde(default, rename = "point_mass")]
    pub point_masses: Vec<PointMassDef>,
    /// Propellant tanks.
    #[serde(default, rename = "tank")]
    pub tanks: Vec<TankDef>,
    /// Engines.
    pub propulsion: PropulsionDef,
    /// Aerodynamic coefficients against Mach number.
    pub aerodynamics: AerodynamicsDef,
    /// Autopilot, actuator and pitch program.
    pub control: ControlDef,
    /// Structural capability: allowables by section, factor of safety, q-alpha limit.
    #[serde(default)]
    pub allowables: Option<super::allowables::AllowablesDef>,
}

/// `[geometry]`: a cone-cylinder. Stations s are measured from the gimbal (s = 0) forward.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeometryDef {
    /// Overall length L from the gimbal to the nose tip (m).
    pub length_m: f64,
    /// Body diameter D (m); the reference area is S = pi D^2 / 4.
    pub diameter_m: f64,
    /// Length of the nose cone (m).
    pub nose_cone_length_m: f64,
}

/// `[structure]`: dry structure as piecewise-linear tables against station.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StructureDef {
    /// Stations of the tables (m), from 0 to L, strictly increasing.
    pub station_m: Vec<f64>,
    /// Dry structural mass per unit length m_s(s) (kg/m).
    pub mass_per_length_kg_m: Vec<f64>,
    /// Bending stiffness EI(s) (N m^2).
    pub bending_stiffness_n_m2: Vec<f64>,
    /// Number of free-free bending modes kept (1 to 5).
    #[serde(default = "default_modes")]
    pub modes: usize,
    /// Structural damping ratio of each mode (one per mode).
    pub damping_ratio: Vec<f64>,
    /// Number of beam finite elements (40 to 300; a multiple of 10 puts 0.3 L on a node).
    #[serde(default = "default_elements")]
    pub elements: usize,
    /// Time between the snapshots of mass properties and modes (s).
    #[serde(default = "default_snapshot_interval")]
    pub snapshot_interval_s: f64,
    /// Station of the bending-moment output of the seed paper, as a fraction of L from the
    /// gimbal (default 0.3).
    #[serde(default = "default_load_station")]
    pub load_station_fraction: f64,
}

fn default_modes() -> usize {
    3
}
fn default_elements() -> usize {
    60
}
fn default_snapshot_interval() -> f64 {
    5.0
}
fn default_load_station() -> f64 {
    0.3
}

/// `[[point_mass]]`: a concentrated mass.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointMassDef {
    /// What it is.
    pub name: String,
    /// Its station (m).
    pub station_m: f64,
    /// Its mass (kg).
    pub mass_kg: f64,
    /// Its own pitch inertia about its centre (kg m^2).
    #[serde(default)]
    pub pitch_inertia_kg_m2: f64,
}

/// `[[tank]]`: an upright cylindrical tank that drains from the top.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TankDef {
    /// What it is ("LOX", "fuel").
    pub name: String,
    /// Oxidizer or fuel: sets its share of the engine flow by the mixture ratio.
    pub role: PropellantRole,
    /// Station of the tank bottom (m).
    pub bottom_station_m: f64,
    /// Station of the tank top (m).
    pub top_station_m: f64,
    /// Inner radius R (m).
    pub radius_m: f64,
    /// Propellant density (kg/m^3).
    pub density_kg_m3: f64,
    /// Propellant mass loaded at lift-off (kg).
    pub propellant_mass_kg: f64,
    /// Damping ratio of the slosh mode (baffles raise it).
    pub slosh_damping_ratio: f64,
}

/// `[propulsion]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PropulsionDef {
    /// Thrust at sea level T_sl (N); thrust in flight is T = T_sl + (p0 - p(h)) A_e.
    pub sea_level_thrust_n: f64,
    /// Vacuum specific impulse Isp_vac (s): mass flow = T_vac / (Isp_vac g0).
    pub vacuum_specific_impulse_s: f64,
    /// Total nozzle exit area A_e (m^2).
    pub nozzle_exit_area_m2: f64,
    /// Oxidizer-to-fuel mass flow ratio.
    pub mixture_ratio: f64,
}

/// `[aerodynamics]`: tables against Mach number, linearly interpolated.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AerodynamicsDef {
    /// Mach numbers of the tables, from 0, strictly increasing.
    pub mach: Vec<f64>,
    /// Normal-force-coefficient slope of the nose cone, C_N_alpha (1/rad, on S),
    /// distributed as the cone's cross-section area grows (slender-body theory).
    pub cone_normal_force_slope_per_rad: Vec<f64>,
    /// Normal-force-coefficient slope of the cylinder (1/rad, on S), uniform along it.
    pub cylinder_normal_force_slope_per_rad: Vec<f64>,
    /// Axial-force coefficient C_A (on S).
    pub axial_force_coefficient: Vec<f64>,
}

/// `[control]`: attitude-and-rate autopilot, shaping network and actuator.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlDef {
    /// Attitude gain a0 (rad of gimbal command per rad of attitude error).
    pub attitude_gain: f64,
    /// Rate gain a1 (rad of command per rad/s of rate) (s).
    pub rate_gain_s: f64,
    /// Station of the attitude gyro (m).
    pub attitude_sensor_station_m: f64,
    /// Station of the rate gyro (m).
    pub rate_sensor_station_m: f64,
    /// Natural frequency of the second-order low-pass shaping filter (Hz).
    pub filter_frequency_hz: f64,
    /// Damping ratio of the shaping filter.
    pub filter_damping_ratio: f64,
    /// Real pole p of the actuator (rad/s).
    pub actuator_pole_rad_s: f64,
    /// Natural frequency w_a of the actuator's second-order part (Hz).
    pub actuator_frequency_hz: f64,
    /// Damping ratio z_a of the actuator.
    pub actuator_damping_ratio: f64,
    /// Gimbal deflection limit (deg).
    pub max_gimbal_deg: f64,
    /// Gimbal rate limit (deg/s).
    pub max_gimbal_rate_deg_s: f64,
    /// The pitch program.
    pub pitch_program: PitchProgramDef,
}

/// `[control.pitch_program]`: vertical rise, then a pitch-over. Either an explicit table
/// (`time_s`, `attitude_deg`) or a kick (`kick_deg` over `kick_duration_s`) after which the
/// program follows the zero-lift (gravity-turn) attitude that lvwind generates for the vehicle.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PitchProgramDef {
    /// End of the vertical rise (s).
    pub vertical_until_s: f64,
    /// Pitch-over kick angle (deg) for a generated program.
    #[serde(default)]
    pub kick_deg: Option<f64>,
    /// Duration of the kick (s) for a generated program.
    #[serde(default)]
    pub kick_duration_s: Option<f64>,
    /// Explicit program: times (s).
    #[serde(default)]
    pub time_s: Option<Vec<f64>>,
    /// Explicit program: attitude command theta_c (deg from the horizontal).
    #[serde(default)]
    pub attitude_deg: Option<Vec<f64>>,
}

// ---------------------------------------------------------------------------------------
// Validation and conversion to SI, section by section.

/// The allowed values of one key: its bounds and unit. The lower bound is included
/// ([`Range::within`]) or excluded ([`Range::above`]); the upper bound is included.
pub(super) struct Range<'a> {
    key: &'a str,
    low: f64,
    low_included: bool,
    high: f64,
    unit: &'a str,
}

impl<'a> Range<'a> {
    /// `low <= v <= high` (in `unit`, which may carry what the bound is).
    pub(super) fn within(key: &'a str, low: f64, high: f64, unit: &'a str) -> Range<'a> {
        Range {
            key,
            low,
            low_included: true,
            high,
            unit,
        }
    }

    /// `low < v <= high`.
    pub(super) fn above(key: &'a str, low: f64, high: f64, unit: &'a str) -> Range<'a> {
        Range {
            low_included: false,
            ..Range::within(key, low, high, unit)
        }
    }

    /// `v` if it is finite and allowed, else the error naming `path` and the key.
    pub(super) fn check(&self, path: &str, v: f64) -> Result<f64, VehicleError> {
        let low_ok = if self.low_included {
            v >= self.low
        } else {
            v > self.low
        };
        if v.is_finite() && low_ok && v <= self.high {
            return Ok(v);
        }
        let (lo, hi, unit) = (self.low, self.high, self.unit);
        let message = if self.low_included {
            format!("{v} is outside the allowed range {lo} to {hi} {unit}")
        } else {
            format!("{v} must be greater than {lo} and at most {hi} {unit}")
        };
        Err(verr(path, self.key, message))
    }
}

/// Checks every entry `key[i]` of `values` against the bounds of `range`.
fn check_each(path: &str, key: &str, values: &[f64], range: Range) -> Result<(), VehicleError> {
    for (i, &v) in values.iter().enumerate() {
        let k = format!("{key}[{i}]");
        Range { key: &k, ..range }.check(path, v)?;
    }
    Ok(())
}

/// What the sections after `[geometry]` are checked against: the file and the shape.
pub(super) struct Context<'a> {
    /// The file, as given.
    pub path: &'a str,
    /// Length L (m).
    pub length_m: f64,
    /// Diameter D (m).
    pub diameter_m: f64,
}

impl GeometryDef {
    /// Checks the shape: 0 < L <= 500 m, 0 < D <= L / 2, 0 <= nose cone <= 0.9 L.
    pub(super) fn validate<'a>(&self, path: &'a str) -> Result<Context<'a>, VehicleError> {
        let len = Range::above("geometry.length_m", 0.0, 500.0, "m").check(path, self.length_m)?;
        let half = "m (half the length)";
        Range::above("geometry.diameter_m", 0.0, 0.5 * len, half).check(path, self.diameter_m)?;
        let cone = "m (0.9 of the length)";
        Range::within("geometry.nose_cone_length_m", 0.0, 0.9 * len, cone)
            .check(path, self.nose_cone_length_m)?;
        Ok(Context {
            path,
            length_m: len,
            diameter_m: self.diameter_m,
        })
    }
}

/// The `[structure]` section in SI.
pub(super) struct Structure {
    /// Dry structural mass per length m_s(s) (kg/m).
    pub structure_mass: Table,
    /// Bending stiffness EI(s) (N m^2).
    pub bending_stiffness: Table,
    /// Damping ratio of each kept mode.
    pub modal_damping: Vec<f64>,
    /// Number of beam elements.
    pub elements: usize,
    /// Time between snapshots (s).
    pub snapshot_interval_s: f64,
    /// Station of the seed paper's bending-moment output (m).
    pub load_station_m: f64,
}

impl StructureDef {
    /// Validates the tables (from the gimbal to the nose), the modes and the mesh.
    pub(super) fn convert(&self, cx: &Context) -> Result<Structure, VehicleError> {
        let (path, len) = (cx.path, cx.length_m);
        let key = "structure.station_m";
        let ms = table(
            path,
            key,
            &self.station_m,
            "structure.mass_per_length_kg_m",
            &self.mass_per_length_kg_m,
        )?;
        let ei = table(
            path,
            key,
            &self.station_m,
            "structure.bending_stiffness_n_m2",
            &self.bending_stiffness_n_m2,
        )?;
        if self.station_m[0] != 0.0 {
            let msg = format!("{} must be 0 (the gimbal)", self.station_m[0]);
            return Err(verr(path, "structure.station_m[0]", msg));
        }
        let last = *self.station_m.last().expect("at least 2 entries");
        if (last - len).abs() > 1e-9 * len {
            let k = format!("structure.station_m[{}]", self.station_m.len() - 1);
            return Err(verr(
                path,
                k,
                format!("{last} must equal geometry.length_m = {len}"),
            ));
        }
        let (m_key, ei_key) = (
            "structure.mass_per_length_kg_m",
            "structure.bending_stiffness_n_m2",
        );
        check_each(
            path,
            m_key,
            &self.mass_per_length_kg_m,
            Range::above(m_key, 0.0, 1e6, "kg/m"),
        )?;
        check_each(
            path,
            ei_key,
            &self.bending_stiffness_n_m2,
            Range::above(ei_key, 0.0, 1e15, "N m^2"),
        )?;
        if !(1..=MAX_MODES).contains(&self.modes) {
            let msg = format!(
                "{} is outside the allowed range 1 to {MAX_MODES}",
                self.modes
            );
            return Err(verr(path, "structure.modes", msg));
        }
        if self.damping_ratio.len() != self.modes {
            let msg = format!(
                "has {} entries; give one per mode ({})",
                self.damping_ratio.len(),
                self.modes
            );
            return Err(verr(path, "structure.damping_ratio", msg));
        }
        let z_key = "structure.damping_ratio";
        check_each(
            path,
            z_key,
            &self.damping_ratio,
            Range::within(z_key, 0.0, 0.5, ""),
        )?;
        if !(40..=300).contains(&self.elements) {
            let msg = format!("{} is outside the allowed range 40 to 300", self.elements);
            return Err(verr(path, "structure.elements", msg));
        }
        let dt = Range::within("structure.snapshot_interval_s", 0.5, 20.0, "s")
            .check(path, self.snapshot_interval_s)?;
        let load = Range::above("structure.load_station_fraction", 0.0, 0.999, "")
            .check(path, self.load_station_fraction)?;
        Ok(Structure {
            structure_mass: ms,
            bending_stiffness: ei,
            modal_damping: self.damping_ratio.clone(),
            elements: self.elements,
            snapshot_interval_s: dt,
            load_station_m: load * len,
        })
    }
}

impl PointMassDef {
    /// Validates the `[[point_mass]]` number `i`: on the body, positive mass.
    pub(super) fn convert(&self, i: usize, cx: &Context) -> Result<PointMass, VehicleError> {
        let k = |f: &str| format!("point_mass[{i}] ({}).{f}", self.name);
        let path = cx.path;
        Range::within(&k("station_m"), 0.0, cx.length_m, "m (on the body)")
            .check(path, self.station_m)?;
        Range::above(&k("mass_kg"), 0.0, 1e8, "kg").check(path, self.mass_kg)?;
        Range::within(&k("pitch_inertia_kg_m2"), 0.0, 1e10, "kg m^2")
            .check(path, self.pitch_inertia_kg_m2)?;
        Ok(PointMass {
            name: self.name.clone(),
            station_m: self.station_m,
            mass_kg: self.mass_kg,
            pitch_inertia_kg_m2: self.pitch_inertia_kg_m2,
        })
    }
}

impl PropulsionDef {
    /// Validates the engines and derives the vacuum thrust and the mass flow.
    pub(super) fn convert(&self, cx: &Context) -> Result<Propulsion, VehicleError> {
        let path = cx.path;
        let thrust = Range::above("propulsion.sea_level_thrust_n", 0.0, 1e9, "N")
            .check(path, self.sea_level_thrust_n)?;
        let isp = Range::above("propulsion.vacuum_specific_impulse_s", 50.0, 1000.0, "s")
            .check(path, self.vacuum_specific_impulse_s)?;
        let base = 0.8 * std::f64::consts::PI * cx.diameter_m * cx.diameter_m;
        let area = Range::within(
            "propulsion.nozzle_exit_area_m2",
            0.0,
            base,
            "m^2 (the base area, 0.8 pi D^2)",
        )
        .check(path, self.nozzle_exit_area_m2)?;
        let ratio = Range::above("propulsion.mixture_ratio", 0.0, 20.0, "")
            .check(path, self.mixture_ratio)?;
        let vacuum_thrust = thrust + atmosphere::state(0.0).expect("sea level").pressure_pa * area;
        Ok(Propulsion {
            sea_level_thrust_n: thrust,
            vacuum_thrust_n: vacuum_thrust,
            nozzle_exit_area_m2: area,
            vacuum_specific_impulse_s: isp,
            mass_flow_kg_s: vacuum_thrust / (isp * G0),
            mixture_ratio: ratio,
        })
    }
}

/// Validates the `[[tank]]` sections against the body and the engines: each tank's share
/// of the flow of its propellant is its share of that propellant's load. Returns the tanks
/// and the burn time, when the first tank runs dry (s).
pub(super) fn convert_tanks(
    defs: &[TankDef],
    propulsion: &Propulsion,
    cx: &Context,
) -> Result<(Vec<Tank>, f64), VehicleError> {
    let path = cx.path;
    if defs.is_empty() || defs.len() > MAX_TANKS {
        let msg = format!("{} tanks; give 1 to {MAX_TANKS}", defs.len());
        return Err(verr(path, "tank", msg));
    }
    let role_total = |r: PropellantRole| {
        defs.iter()
            .filter(|t| t.role == r)
            .map(|t| t.propellant_mass_kg)
            .sum::<f64>()
    };
    let (ox_total, fu_total) = (
        role_total(PropellantRole::Oxidizer),
        role_total(PropellantRole::Fuel),
    );
    let (mdot, ratio) = (propulsion.mass_flow_kg_s, propulsion.mixture_ratio);
    let (ox_flow, fu_flow) = (mdot * ratio / (1.0 + ratio), mdot / (1.0 + ratio));
    let mut tanks = Vec::new();
    for (i, t) in defs.iter().enumerate() {
        t.validate(i, &defs[..i], cx)?;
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
    Ok((tanks, burn_time))
}

impl TankDef {
    /// Checks tank number `i` (on the body, inside it, not over its capacity, not overlapping
    /// the tanks `before` it).
    fn validate(&self, i: usize, before: &[TankDef], cx: &Context) -> Result<(), VehicleError> {
        let (path, len) = (cx.path, cx.length_m);
        let k = |f: &str| format!("tank[{i}] ({}).{f}", self.name);
        let (bottom, top) = (self.bottom_station_m, self.top_station_m);
        Range::within(&k("bottom_station_m"), 0.0, len, "m (on the body)").check(path, bottom)?;
        Range::within(
            &k("top_station_m"),
            bottom,
            len,
            "m (above the bottom, on the body)",
        )
        .check(path, top)?;
        if top <= bottom {
            return Err(verr(
                path,
                k("top_station_m"),
                "must be above bottom_station_m",
            ));
        }
        let r = Range::above(
            &k("radius_m"),
            0.0,
            0.5 * cx.diameter_m,
            "m (inside the body)",
        )
        .check(path, self.radius_m)?;
        let rho = Range::above(&k("density_kg_m3"), 0.0, 25_000.0, "kg/m^3")
            .check(path, self.density_kg_m3)?;
        let capacity = rho * std::f64::consts::PI * r * r * (top - bottom);
        Range::above(
            &k("propellant_mass_kg"),
            0.0,
            capacity,
            "kg (the tank's capacity)",
        )
        .check(path, self.propellant_mass_kg)?;
        Range::within(&k("slosh_damping_ratio"), 0.0, 0.5, "")
            .check(path, self.slosh_damping_ratio)?;
        for (j, o) in before.iter().enumerate() {
            if bottom < o.top_station_m && o.bottom_station_m < top {
                let msg = format!("tank overlaps tank[{j}] ({})", o.name);
                return Err(verr(path, k("bottom_station_m"), msg));
            }
        }
        Ok(())
    }
}

impl ControlDef {
    /// Validates the autopilot, the actuator and the pitch program, converting to radians
    /// and rad/s. Returns the parameters and the explicit program (a vertical placeholder
    /// when the program is generated; [`super::Vehicle::prepare`] generates it).
    pub(super) fn convert(
        &self,
        cx: &Context,
        burn_time_s: f64,
    ) -> Result<(ControlParams, Table), VehicleError> {
        let (path, len) = (cx.path, cx.length_m);
        let body = "m (on the body)";
        let checks: [(Range, f64); 11] = [
            (
                Range::within("control.attitude_gain", 0.0, 50.0, "rad/rad"),
                self.attitude_gain,
            ),
            (
                Range::within("control.rate_gain_s", 0.0, 50.0, "s"),
                self.rate_gain_s,
            ),
            (
                Range::within("control.attitude_sensor_station_m", 0.0, len, body),
                self.attitude_sensor_station_m,
            ),
            (
                Range::within("control.rate_sensor_station_m", 0.0, len, body),
                self.rate_sensor_station_m,
            ),
            (
                Range::above("control.filter_frequency_hz", 0.0, 100.0, "Hz"),
                self.filter_frequency_hz,
            ),
            (
                Range::above("control.filter_damping_ratio", 0.0, 5.0, ""),
                self.filter_damping_ratio,
            ),
            (
                Range::above("control.actuator_pole_rad_s", 0.0, 1000.0, "rad/s"),
                self.actuator_pole_rad_s,
            ),
            (
                Range::above("control.actuator_frequency_hz", 0.0, 200.0, "Hz"),
                self.actuator_frequency_hz,
            ),
            (
                Range::above("control.actuator_damping_ratio", 0.0, 5.0, ""),
                self.actuator_damping_ratio,
            ),
            (
                Range::above("control.max_gimbal_deg", 0.0, 30.0, "deg"),
                self.max_gimbal_deg,
            ),
            (
                Range::above("control.max_gimbal_rate_deg_s", 0.0, 200.0, "deg/s"),
                self.max_gimbal_rate_deg_s,
            ),
        ];
        for (range, v) in checks {
            range.check(path, v)?;
        }
        let (kick, pitch_program) = self.pitch_program.convert(path, burn_time_s)?;
        let two_pi = 2.0 * std::f64::consts::PI;
        let control = ControlParams {
            attitude_gain: self.attitude_gain,
            rate_gain_s: self.rate_gain_s,
            attitude_sensor_station_m: self.attitude_sensor_station_m,
            rate_sensor_station_m: self.rate_sensor_station_m,
            filter_frequency_rad_s: two_pi * self.filter_frequency_hz,
            filter_damping_ratio: self.filter_damping_ratio,
            actuator_pole_rad_s: self.actuator_pole_rad_s,
            actuator_frequency_rad_s: two_pi * self.actuator_frequency_hz,
            actuator_damping_ratio: self.actuator_damping_ratio,
            max_gimbal_rad: self.max_gimbal_deg.to_radians(),
            max_gimbal_rate_rad_s: self.max_gimbal_rate_deg_s.to_radians(),
            vertical_until_s: self.pitch_program.vertical_until_s,
            kick,
        };
        Ok((control, pitch_program))
    }
}

impl PitchProgramDef {
    /// Validates the program: an explicit table (`time_s`, `attitude_deg`) or a kick
    /// (`kick_deg`, `kick_duration_s`) to generate one, not both or parts.
    fn convert(
        &self,
        path: &str,
        burn_time_s: f64,
    ) -> Result<(Option<(f64, f64)>, Table), VehicleError> {
        Range::within(
            "control.pitch_program.vertical_until_s",
            0.0,
            burn_time_s,
            "s (the burn time)",
        )
        .check(path, self.vertical_until_s)?;
        match (&self.time_s, &self.attitude_deg, self.kick_deg, self.kick_duration_s) {
            (Some(t), Some(th), None, None) => {
                let key = "control.pitch_program.attitude_deg";
                check_each(path, key, th, Range::within(key, 0.0, 90.0, "deg"))?;
                let rad: Vec<f64> = th.iter().map(|d| d.to_radians()).collect();
                Ok((None, table(path, "control.pitch_program.time_s", t, key, &rad)?))
            }
            (None, None, Some(k), Some(dur)) => {
                Range::within("control.pitch_program.kick_deg", 0.0, 30.0, "deg").check(path, k)?;
                Range::above("control.pitch_program.kick_duration_s", 0.0, 60.0, "s").check(path, dur)?;
                let vertical = Table::new(vec![0.0], vec![std::f64::consts::FRAC_PI_2]).expect("one point");
                Ok((Some((k.to_radians(), dur)), vertical))
            }
            _ => Err(verr(path, "control.pitch_program", "give either time_s and attitude_deg (a table) or kick_deg and kick_duration_s (a generated zero-lift program), not both or parts")),
        }
    }
}
