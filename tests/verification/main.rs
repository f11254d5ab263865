//! Verification against independent oracles: analytic solutions, conservation laws, published tables, and tools nobody here wrote (scipy, python-control).

#[path = "../common/mod.rs"]
mod common;

mod confidence;
mod decomposition;
mod flight;
mod layers_trust;
mod margins;
mod oracles;
mod penetration;
mod sensitivity;
mod slosh_coupling;
mod soundings;
mod stability;
mod two_plane;
mod two_plane_stability;
