//! Numerical tools with no physics in them: the adaptive Runge-Kutta integrator, event
//! location, interpolation and the signal helpers.

pub mod events;
pub mod integrate;
pub mod interpolation;
