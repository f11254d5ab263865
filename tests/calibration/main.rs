//! Calibration to the seed paper: what was tuned to what, and how close it came.

#[path = "../common/mod.rs"]
mod common;

mod paper;
