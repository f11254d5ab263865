//! The standard-atmosphere table of `lvwind atmosphere`.

use crate::environment::atmosphere::{self, AtmosphereState};
use crate::units::{Quantity, UnitSystem};
use std::fmt::Write as _;

use crate::units::grouped;

/// The standard-atmosphere table as text.
pub fn format_atmosphere(rows: &[AtmosphereState], units: UnitSystem) -> String {
    let mut o = String::new();
    let q = |k, x| units.from_si(k, x);
    let _ = writeln!(
        o,
        "US Standard Atmosphere 1976 (geometric altitude)\n{:>12} {:>10} {:>14} {:>14} {:>12}",
        format!("alt, {}", units.label(Quantity::Length)),
        format!("T, {}", units.label(Quantity::Temperature)),
        format!("p, {}", if units == UnitSystem::Si { "Pa" } else { "psf" }),
        format!("rho, {}", units.label(Quantity::Density)),
        format!("a, {}", units.label(Quantity::Speed)),
    );
    for s in rows {
        let _ = writeln!(
            o,
            "{:>12} {:>10.2} {:>14.6e} {:>14.6e} {:>12.2}",
            grouped(q(Quantity::Length, s.altitude_m), 0),
            q(Quantity::Temperature, s.temperature_k),
            q(Quantity::Pressure, s.pressure_pa),
            q(Quantity::Density, s.density_kg_m3),
            q(Quantity::Speed, s.speed_of_sound_m_s),
        );
    }
    o
}

/// The atmosphere table from 0 to `top_m` every `step_m` (both m).
pub fn atmosphere_table(step_m: f64, top_m: f64) -> crate::Result<Vec<AtmosphereState>> {
    atmosphere::table(step_m, top_m)
        .map_err(|e| crate::Error::Input(format!("atmosphere table: {e}")))
}
