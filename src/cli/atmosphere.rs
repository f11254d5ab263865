//! `lvwind atmosphere`: the US Standard Atmosphere 1976 as a table.

use super::options::positive_lengths;
use clap::Args;
use lvwind::report;
use lvwind::units::{Quantity, UnitSystem};
use lvwind::Result;

/// Options of `lvwind atmosphere`.
#[derive(Debug, Args)]
pub struct AtmosphereArgs {
    /// Unit system of the table and of --step/--top.
    #[arg(long, value_parser = super::values::units(), default_value = "si")]
    pub units: UnitSystem,
    /// Altitude step (m, or ft with --units us); default 2,000 m or 5,000 ft; at most
    /// 100,000 rows.
    #[arg(long)]
    pub step: Option<f64>,
    /// Top of the table (m, or ft with --units us); default 86,000 m or 280,000 ft.
    #[arg(long)]
    pub top: Option<f64>,
}

/// Prints the atmosphere table `a` asks for.
pub fn atmosphere(a: AtmosphereArgs) -> Result<()> {
    let (step, top) = match a.units {
        UnitSystem::Si => (a.step.unwrap_or(2000.0), a.top.unwrap_or(86_000.0)),
        UnitSystem::Us => (a.step.unwrap_or(5000.0), a.top.unwrap_or(280_000.0)),
    };
    let step = positive_lengths(&[step], "--step", a.units)?[0];
    let top = a.units.to_si(Quantity::Length, top);
    lvwind::io::check_atmosphere(step, top)?;
    let rows = report::atmosphere_table(step, top)?;
    print!("{}", report::format_atmosphere(&rows, a.units));
    Ok(())
}
