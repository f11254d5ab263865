//! Regression pins: figures held within a band so that drift is seen.

#[path = "../common/mod.rs"]
mod common;

mod pins;
