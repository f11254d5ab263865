//! The project keeps its word: the architecture checked from the use lines, and every quoted output of the documentation checked against the commands.

#[path = "../common/mod.rs"]
mod common;

mod architecture;
mod readme;
