//! The vehicle definition file (TOML): the serde structures, with every quantity's unit in
//! its key name, and the validation that turns a file into a [`super::Vehicle`].
//!
//! Unknown keys are errors (a misspelt key must not be silently ignored). See
//! `assets/booster.toml` for a complete, commented example.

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

/// Which propellant a tank holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PropellantRole {
    /// Oxidizer (liquid oxygen).
    Oxidizer,
    /// Fuel (RP-1).
    Fuel,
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
