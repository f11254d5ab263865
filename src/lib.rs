//! # lvwind
//!
//! Flies a flexible launch vehicle up through a detailed, measured wind profile and shows
//! what the structure does: rigid-body pitch-plane motion, free-free bending modes,
//! spring-mass propellant slosh, a gimbaled engine under an attitude-and-rate autopilot,
//! quasi-steady aerodynamics and the US Standard Atmosphere 1976; the bending moment along
//! the vehicle; Rerun recordings of it all.
//!
//! The model follows the NASA Langley study of launch-vehicle responses to smoke-trail
//! wind profiles; see `docs/` for the derivation of every term and the verification cases.
//!
//! Three nouns and one verb: an environment ([`environment::atmosphere`], [`wind::WindProfile`]), a
//! vehicle, and a flight that produces a trajectory; a [`study`] flies a flight with its
//! reference flights and summarizes it. Everything the command line (the binary's `cli`
//! module) does is a public function here.

// Numerical kernels index parallel arrays (modes, tanks, segments) by the same index.
#![allow(clippy::needless_range_loop)]
// `!(x > 0.0)` is deliberate: it rejects NaN as well as non-positive values.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod analysis;
pub mod control;
pub mod environment;
pub mod error;
pub mod flight;
pub mod io;
pub mod linear;
pub mod numerics;
pub mod record;
pub mod report;
pub mod study;
pub mod units;
pub mod vehicle;
pub mod wind;

pub use error::{Error, Result};
