//! `lvwind convert`: any readable sounding written as an lvwind CSV profile file.

use super::options::SoundingArgs;
use clap::Args;
use lvwind::wind;
use lvwind::{Error, Result};
use std::path::PathBuf;

/// Options of `lvwind convert`.
#[derive(Debug, Args)]
pub struct ConvertArgs {
    /// The sounding to convert.
    pub file: PathBuf,
    /// Where to write the lvwind CSV file.
    #[arg(long, short)]
    pub out: PathBuf,
    /// Format and pad elevation.
    #[command(flatten)]
    pub sounding: SoundingArgs,
}

/// Reads the sounding of `a`, writes it as a CSV profile and prints the reading's report.
pub fn convert(a: ConvertArgs) -> Result<()> {
    let s = wind::io::load_sounding(&a.file, &a.sounding.options())?;
    wind::io::write_csv(&s, &a.out)
        .map_err(|e| Error::Run(format!("{}: cannot write: {e}", a.out.display())))?;
    print!("{}", lvwind::report::format_sounding_report(&s.report));
    println!("wrote {} ({} levels)", a.out.display(), s.levels.len());
    Ok(())
}
