//! The vehicle: geometry, mass and its distribution against time, free-free bending modes,
//! propellant slosh, aerodynamics, propulsion and the control parameters, loaded from a
//! definition file (see [`VehicleFile`]) and prepared for flight as interpolated snapshots.
//!
//! Stations s are measured along the undeformed centreline from the gimbal (s = 0) to the
//! nose tip (s = L). Mass properties and modes are computed at snapshot times (every
//! `structure.snapshot_interval_s` of the burn) and interpolated linearly in between; the
//! rate of change of mode shapes is neglected, as in the seed paper.

pub use crate::control::ControlParams;

mod aero;
mod airframe;
mod allowables;
mod at;
mod definition;
mod parts;
mod prepared;
mod slosh;
mod snapshot;
mod structure;

pub use aero::Aerodynamics;
pub use airframe::{Airframe, Grid, MassProperties};
pub use allowables::{Allowables, AllowablesDef, FACTOR_OF_SAFETY_RANGE};
pub use at::{AeroAt, VehicleAt};
pub use definition::{
    AerodynamicsDef, ControlDef, GeometryDef, PitchProgramDef, PointMassDef, PropulsionDef,
    StructureDef, TankDef, VehicleFile,
};
pub use parts::{
    ModalMatrix, PropellantRole, Propulsion, Tank, VehicleError, MAX_MODES, MAX_TANKS,
    MIN_FIRST_BENDING_HZ,
};
pub use prepared::{load_or_default, Vehicle, DEFAULT_BOOSTER_TOML};
pub use slosh::{cylinder_analog, SloshAnalog, XI1};
pub use snapshot::{
    AeroCoefficients, IntervalTerms, SegmentAt, SegmentColumns, SegmentPhis, SloshSnapshot,
    Snapshot,
};
pub use structure::{free_free_modes, Beam, FreeFreeModes, PointMass, StructureError};

#[cfg(test)]
mod tests;
