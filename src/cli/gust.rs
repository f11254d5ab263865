//! `lvwind gust`: a 1-cosine gust superposed on a profile, written as a profile file.

use super::options::SoundingArgs;
use clap::Args;
use lvwind::units::{Quantity, UnitSystem};
use lvwind::wind;
use lvwind::{Error, Result};
use std::path::PathBuf;

/// Options of `lvwind gust`.
#[derive(Debug, Args)]
pub struct GustArgs {
    /// The profile to add the gust to.
    pub profile: PathBuf,
    /// Peak speed increment of the gust (m/s, or ft/s with --units us); negative for a lull;
    /// within -150 to 150 m/s.
    #[arg(long, allow_hyphen_values = true)]
    pub amplitude: f64,
    /// Thickness: the altitude span of the whole gust (m, or ft); at least 10 m, and the whole
    /// gust between the surface and the profile's top.
    #[arg(long)]
    pub thickness: f64,
    /// Altitude of the gust's centre (m, or ft).
    #[arg(long)]
    pub centre: f64,
    /// Where to write the new profile file.
    #[arg(long, short)]
    pub out: PathBuf,
    /// Unit system of the options and of the written file.
    #[arg(long, value_parser = super::values::units(), default_value = "si")]
    pub units: UnitSystem,
    /// Format and pad elevation of the profile file.
    #[command(flatten)]
    pub sounding: SoundingArgs,
}

/// Writes the profile of `a` with its gust.
pub fn gust(a: GustArgs) -> Result<()> {
    let p = wind::io::load_sounding(&a.profile, &a.sounding.options())?.profile;
    let g = wind::OneMinusCosineGust {
        amplitude_m_s: a.units.to_si(Quantity::Speed, a.amplitude),
        thickness_m: a.units.to_si(Quantity::Length, a.thickness),
        centre_m: a.units.to_si(Quantity::Length, a.centre),
    };
    lvwind::wind::check_gust(&p, &g)?;
    let q = wind::superpose(&p, &g)
        .map_err(|e| Error::Input(format!("{}: {e}", a.profile.display())))?;
    wind::io::csv::write_profile(&q, &a.out, a.units)
        .map_err(|e| Error::Run(format!("{}: cannot write: {e}", a.out.display())))?;
    println!("wrote {} ({} points)", a.out.display(), q.len());
    Ok(())
}
