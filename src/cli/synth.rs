//! `lvwind synth`: synthetic wind profiles from a documented stochastic model.

use clap::Args;
use lvwind::units::UnitSystem;
use lvwind::wind;
use lvwind::wind::synth::{self, SynthModel};
use lvwind::{Error, Result};
use std::path::PathBuf;

/// Options of `lvwind synth`.
#[derive(Debug, Args)]
pub struct SynthArgs {
    /// Number of profiles, 1 to 1,000,000.
    #[arg(long)]
    pub count: u64,
    /// Seed of the random numbers: the same seed gives the same profiles.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Index of the first profile (to extend a set: the profile of a given seed and index
    /// is always the same).
    #[arg(long, default_value_t = 0)]
    pub first: u64,
    /// Output directory (files synth-00000.csv, ...).
    #[arg(long)]
    pub out: PathBuf,
    /// Model file (default: the embedded assets/synth-winter.toml).
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Units of the written files.
    #[arg(long, value_parser = super::values::units(), default_value = "us")]
    pub units: UnitSystem,
}

/// Generates and writes the profiles `a` asks for, in parallel.
pub fn synth(a: SynthArgs) -> Result<()> {
    let model = match &a.model {
        Some(p) => SynthModel::load(p).map_err(|e| Error::Input(e.to_string()))?,
        None => SynthModel::default_winter(),
    };
    if a.count == 0 {
        return Err(Error::Input("--count: give at least one profile".into()));
    }
    lvwind::io::check_synth_count(a.count)?;
    let end = a
        .first
        .checked_add(a.count)
        .ok_or_else(|| Error::Input("--first + --count overflows".into()))?;
    std::fs::create_dir_all(&a.out)
        .map_err(|e| Error::Run(format!("{}: cannot create: {e}", a.out.display())))?;
    let spectrum = model.spectrum();
    use rayon::prelude::*;
    (a.first..end).into_par_iter().try_for_each(|i| {
        let p = synth::generate_with(&model, &spectrum, a.seed, i);
        let path = a.out.join(synth::file_name(i, end));
        wind::io::csv::write_profile(&p.profile, &path, a.units)
            .map_err(|e| Error::Run(format!("{}: cannot write: {e}", path.display())))
    })?;
    println!(
        "wrote {} profiles ({} to {}) in {} (model '{}', seed {})",
        a.count,
        synth::file_name(a.first, end),
        synth::file_name(end - 1, end),
        a.out.display(),
        model.name,
        a.seed
    );
    Ok(())
}
