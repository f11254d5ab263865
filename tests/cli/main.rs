//! The command line as a user meets it: the commands, their outputs and messages, the recordings, the demos.

#[path = "../common/mod.rs"]
mod common;

mod dispersions;
mod ensemble;
mod lessons;
mod profile;
mod record;
mod sweep;
mod two_plane;
mod usage;
mod vehicle;
mod verdict;
