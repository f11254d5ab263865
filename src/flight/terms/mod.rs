//! The physics terms of the equations of motion, one file per term, each opening with its
//! equation; [`crate::flight::Model::evaluate`] composes them.

pub mod aerodynamics;
pub mod air;
pub mod autopilot;
pub mod bending;
pub mod cross_plane;
pub mod forces;
pub mod kinematics;
pub mod mass_matrix;
pub mod pdelta;
pub mod penetration;
pub mod rigid_body;
pub mod slosh;
pub mod thrust;
