//! The vehicle model.
pub mod slosh;
pub mod structure;
