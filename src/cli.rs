//! The command line: clap definitions and dispatch. Thin: every command calls public
//! library functions and prints what they return.

use crate::report;
use crate::units::{Quantity, UnitSystem};
use crate::wind::{self, gust};
use crate::{Error, Result};
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// lvwind: fly a flexible launch vehicle through a detailed wind profile.
#[derive(Debug, Parser)]
#[command(name = "lvwind", version, about, long_about = None)]
pub struct Cli {
    /// What to do (default: `run`, the default flight).
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Print the US Standard Atmosphere 1976 as a table.
    Atmosphere(AtmosphereArgs),
    /// Analyse wind profiles: peak wind, maximum shear by layer, RMS differences.
    Profile(ProfileArgs),
    /// Superpose a 1-cosine gust on a profile and write the result as a profile file.
    Gust(GustArgs),
}

/// Options of `lvwind atmosphere`.
#[derive(Debug, Args)]
pub struct AtmosphereArgs {
    /// Unit system of the table and of --step/--top.
    #[arg(long, value_enum, default_value_t = UnitSystem::Si)]
    pub units: UnitSystem,
    /// Altitude step (m, or ft with --units us); default 2,000 m or 5,000 ft.
    #[arg(long)]
    pub step: Option<f64>,
    /// Top of the table (m, or ft with --units us); default 86,000 m or 280,000 ft.
    #[arg(long)]
    pub top: Option<f64>,
}

/// Options of `lvwind profile`.
#[derive(Debug, Args)]
pub struct ProfileArgs {
    /// Profile files to analyse.
    #[arg(required_unless_present = "compare")]
    pub files: Vec<PathBuf>,
    /// Layer thicknesses for the maximum shear, comma-separated (m, or ft with --units us);
    /// default 1,000, 3,000 and 5,000 ft.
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
    #[arg(long, value_enum, default_value_t = UnitSystem::Si)]
    pub units: UnitSystem,
    /// Print JSON (SI units, names carry the unit) instead of tables.
    #[arg(long)]
    pub json: bool,
}

/// Options of `lvwind gust`.
#[derive(Debug, Args)]
pub struct GustArgs {
    /// The profile to add the gust to.
    pub profile: PathBuf,
    /// Peak speed increment of the gust (m/s, or ft/s with --units us); negative for a lull.
    #[arg(long, allow_hyphen_values = true)]
    pub amplitude: f64,
    /// Thickness: the altitude span of the whole gust (m, or ft).
    #[arg(long)]
    pub thickness: f64,
    /// Altitude of the gust's centre (m, or ft).
    #[arg(long)]
    pub centre: f64,
    /// Where to write the new profile file.
    #[arg(long, short)]
    pub out: PathBuf,
    /// Unit system of the options and of the written file.
    #[arg(long, value_enum, default_value_t = UnitSystem::Si)]
    pub units: UnitSystem,
}

/// Runs the command line `cli`, printing its output; returns the error to report.
pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Some(Command::Atmosphere(a)) => atmosphere(a),
        Some(Command::Profile(a)) => profile(a),
        Some(Command::Gust(a)) => gust(a),
        None => {
            // Until the flight exists the main job is the analysis of the default profile.
            profile(ProfileArgs {
                files: vec![default_profile_path()],
                layers: None,
                compare: None,
                bands: None,
                units: UnitSystem::Si,
                json: false,
            })
        }
    }
}

/// The default profile, trail C, shipped in `profiles/`.
pub fn default_profile_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("profiles/trail-c.csv")
}

fn positive_lengths(values: &[f64], what: &str, units: UnitSystem) -> Result<Vec<f64>> {
    values
        .iter()
        .map(|&v| {
            if v.is_finite() && v > 0.0 {
                Ok(units.to_si(Quantity::Length, v))
            } else {
                Err(Error::Input(format!(
                    "{what}: {v} is not a positive length"
                )))
            }
        })
        .collect()
}

fn atmosphere(a: AtmosphereArgs) -> Result<()> {
    let (step, top) = match a.units {
        UnitSystem::Si => (a.step.unwrap_or(2000.0), a.top.unwrap_or(86_000.0)),
        UnitSystem::Us => (a.step.unwrap_or(5000.0), a.top.unwrap_or(280_000.0)),
    };
    let step = positive_lengths(&[step], "--step", a.units)?[0];
    let top = a.units.to_si(Quantity::Length, top);
    let rows = report::atmosphere_table(step, top)?;
    print!("{}", report::format_atmosphere(&rows, a.units));
    Ok(())
}

fn profile(a: ProfileArgs) -> Result<()> {
    let layers = match &a.layers {
        Some(l) => positive_lengths(l, "--layers", a.units)?,
        None => report::default_layers_m(),
    };
    let mut json = serde_json::Map::new();
    let mut summaries = Vec::new();
    for f in &a.files {
        let p = wind::load_profile(f)?;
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
                .map(|x| x * crate::units::FT)
                .collect(),
        };
        if edges.len() < 2 || edges.windows(2).any(|w| w[1] <= w[0]) {
            return Err(Error::Input(
                "--bands: give at least two strictly increasing altitudes".into(),
            ));
        }
        let profiles = files
            .iter()
            .map(|f| wind::load_profile(f))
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

fn gust(a: GustArgs) -> Result<()> {
    let p = wind::load_profile(&a.profile)?;
    let g = gust::OneMinusCosineGust {
        amplitude_m_s: a.units.to_si(Quantity::Speed, a.amplitude),
        thickness_m: a.units.to_si(Quantity::Length, a.thickness),
        centre_m: a.units.to_si(Quantity::Length, a.centre),
    };
    let q = gust::superpose(&p, &g)
        .map_err(|e| Error::Input(format!("{}: {e}", a.profile.display())))?;
    wind::format::write_profile(&q, &a.out, a.units)
        .map_err(|e| Error::Run(format!("{}: cannot write: {e}", a.out.display())))?;
    println!("wrote {} ({} points)", a.out.display(), q.len());
    Ok(())
}
