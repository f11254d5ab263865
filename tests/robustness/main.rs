//! Robustness: hostile input, signals, full disks, pipes, concurrent runs; never a panic, never a half-written output set.

#[path = "../common/mod.rs"]
mod common;

mod fuzz;
mod newer_commands;
mod reliability;
