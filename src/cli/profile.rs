//! `lvwind profile`: peak wind, maximum shear by layer, RMS differences of wind profiles.

use super::options::{positive_lengths, SoundingArgs};
use clap::Args;
use lvwind::report;
use lvwind::units::UnitSystem;
use lvwind::wind;
use lvwind::{Error, Result};
use std::path::PathBuf;

/// Options of `lvwind profile`.
#[derive(Debug, Args)]
pub struct ProfileArgs {
    /// Profile files to analyse: at least one, unless --compare names them.
    #[arg(required_unless_present = "compare", value_name = "FILES")]
    pub files: Vec<PathBuf>,
    /// Layer thicknesses for the maximum shear, comma-separated, in the unit system of
    /// --units (m, or ft with --units us); default the seed paper's 1,000, 3,000 and
    /// 5,000 ft, which are 304.8, 914.4 and 1,524 m (printed as 305, 914 and 1,524 m).
    #[arg(long, value_delimiter = ',')]
    pub layers: Option<Vec<f64>>,
    /// Print the RMS vector wind difference table of these profiles (two or more).
    #[arg(long, num_args = 2.., value_name = "FILE")]
    pub compare: Option<Vec<PathBuf>>,
    /// Altitude band edges for --compare, comma-separated (m, or ft with --units us);
    /// default the paper's 13,000, 23,000, 31,000, 37,000 and 50,000 ft.
    #[arg(long, value_delimiter = ',')]
    pub bands: Option<Vec<f64>>,
    /// Unit system of the report and of --layers/--bands.
    #[arg(long, value_parser = super::values::units(), default_value = "si")]
    pub units: UnitSystem,
    /// Print JSON (SI units, names carry the unit) instead of tables.
    #[arg(long)]
    pub json: bool,
    /// Format and pad elevation of the files.
    #[command(flatten)]
    pub sounding: SoundingArgs,
}

/// Prints the analysis of the profiles of `a` (tables, or JSON).
pub fn profile(a: ProfileArgs) -> Result<()> {
    let layers = match &a.layers {
        Some(l) => positive_lengths(l, "--layers", a.units)?,
        None => report::default_layers_m(),
    };
    let mut json = serde_json::Map::new();
    let mut summaries = Vec::new();
    let mut reports = Vec::new();
    for f in &a.files {
        let s = wind::io::load_sounding(f, &a.sounding.options())?;
        if !a.json && s.report.format != wind::io::SoundingFormat::Csv {
            print!("{}", lvwind::report::format_sounding_report(&s.report));
        }
        let p = s.profile;
        reports.push(s.report);
        summaries.push(report::summarize_profile(
            &f.display().to_string(),
            &p,
            &layers,
        ));
    }
    if !a.json {
        for s in &summaries {
            println!("{}", report::format_profile_summary(s, a.units));
        }
    }
    if !reports.is_empty() {
        json.insert(
            "sources".into(),
            serde_json::to_value(&reports).expect("serializable"),
        );
    }
    if !summaries.is_empty() {
        json.insert(
            "profiles".into(),
            serde_json::to_value(&summaries).expect("serializable"),
        );
    }
    if let Some(files) = &a.compare {
        let edges = match &a.bands {
            Some(b) => positive_lengths(b, "--bands", a.units)?,
            None => [13_000.0, 23_000.0, 31_000.0, 37_000.0, 50_000.0]
                .iter()
                .map(|x| x * lvwind::units::FT)
                .collect(),
        };
        if edges.len() < 2 || edges.windows(2).any(|w| w[1] <= w[0]) {
            return Err(Error::Input(
                "--bands: give at least two strictly increasing altitudes".into(),
            ));
        }
        let profiles = files
            .iter()
            .map(|f| wind::io::load_sounding(f, &a.sounding.options()).map(|s| s.profile))
            .collect::<std::result::Result<Vec<_>, _>>()?;
        let c = report::compare_profiles(&profiles, &edges);
        if a.json {
            json.insert(
                "comparison".into(),
                serde_json::to_value(&c).expect("serializable"),
            );
        } else {
            print!("{}", report::format_comparison(&c, a.units));
        }
    }
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&json).expect("serializable")
        );
    }
    Ok(())
}
