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
mod airframe;
pub mod at;
pub mod definition;
mod parts;
mod prepared;
pub mod slosh;
pub mod snapshot;
pub mod structure;

pub use airframe::{Airframe, Grid, MassProperties};
pub use parts::{
    ModalMatrix, Propulsion, Tank, VehicleError, MAX_MODES, MAX_TANKS, MIN_FIRST_BENDING_HZ,
};
pub use prepared::{load_or_default, Vehicle, DEFAULT_BOOSTER_TOML};
pub use structure::PointMass;

#[cfg(test)]
mod tests;
