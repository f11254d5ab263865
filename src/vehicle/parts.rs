//! The parts of a vehicle definition: tanks, propulsion, the bounds on modes and tanks,
//! and the errors of a vehicle file.

use crate::numerics::Table;
use std::fmt;

/// Which propellant a tank holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PropellantRole {
    /// Oxidizer (liquid oxygen).
    Oxidizer,
    /// Fuel (RP-1).
    Fuel,
}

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

/// A square matrix of modal coefficients `[i][l]` (the first `modes` rows and columns used).
pub type ModalMatrix = [[f64; MAX_MODES]; MAX_MODES];

pub(super) fn verr(path: &str, key: impl Into<String>, message: impl Into<String>) -> VehicleError {
    VehicleError {
        path: path.to_string(),
        key: key.into(),
        message: message.into(),
    }
}

pub(super) fn table(
    path: &str,
    xkey: &str,
    x: &[f64],
    ykey: &str,
    y: &[f64],
) -> Result<Table, VehicleError> {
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
