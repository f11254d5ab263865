//! The command line: the clap definitions and the dispatch, one file per subcommand. Thin:
//! every command calls public library functions and prints what they return.

use clap::{Parser, Subcommand};
use lvwind::Result;

mod atmosphere;
mod batch;
mod compare;
mod convert;
mod demo;
mod gust;
mod options;
mod profile;
mod run;
mod stability;
mod sweep;
mod synth;
mod table;
mod values;
mod vehicle;
mod verdict;

/// The directory a command writes into when `--out` is not given, never the current
/// directory (which may be a checkout or wherever the user stands): `$LVWIND_OUT`, else
/// `$XDG_DATA_HOME/lvwind`, else `$HOME/.local/share/lvwind` (the XDG default), else the
/// system's temporary directory's `lvwind`; then `sub` below it (`batch`, ...; "" for the
/// directory itself). Shown in each command's --help as its default.
pub fn default_out(sub: &str) -> std::path::PathBuf {
    let set = |k: &str| std::env::var_os(k).filter(|v| !v.is_empty());
    let base = if let Some(d) = set("LVWIND_OUT") {
        std::path::PathBuf::from(d)
    } else if let Some(d) = set("XDG_DATA_HOME") {
        std::path::PathBuf::from(d).join("lvwind")
    } else if let Some(h) = set("HOME") {
        std::path::PathBuf::from(h).join(".local/share/lvwind")
    } else {
        std::env::temp_dir().join("lvwind")
    };
    if sub.is_empty() {
        base
    } else {
        base.join(sub)
    }
}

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
    Atmosphere(atmosphere::AtmosphereArgs),
    /// Analyse wind profiles: peak wind, maximum shear by layer, RMS differences.
    Profile(profile::ProfileArgs),
    /// Superpose a 1-cosine gust on a profile and write the result as a profile file.
    Gust(gust::GustArgs),
    /// Fly the vehicle through a wind profile and write the results (the default command).
    Run(run::RunArgs),
    /// Fly trails C to G and print the seed paper's Table I beside lvwind's values (with
    /// the paper's wind at the CG's altitude along the body: no gust penetration).
    Table(table::TableArgs),
    /// Show a vehicle's mass properties, bending modes, slosh and aerodynamics against time.
    Vehicle(vehicle::VehicleArgs),
    /// Fly many wind profiles in parallel: one row of peak loads per flight, statistics,
    /// shards (`batch merge` combines them).
    Batch(batch::BatchArgs),
    /// Generate synthetic wind profiles from a documented stochastic model.
    Synth(synth::SynthArgs),
    /// Fly several cases (profiles, vehicles, `--set` overrides, switches) into one
    /// recording, their series overlaid and their vehicles side by side.
    Compare(compare::CompareArgs),
    /// Built-in teaching demos, each a comparison with its explanation (`--list`).
    Demo(demo::DemoArgs),
    /// Write any readable sounding (Wyoming TEXT:LIST, ARM netCDF-3, lvwind CSV) as an
    /// lvwind CSV profile file.
    Convert(convert::ConvertArgs),
    /// Frozen-time linear analysis along the flight: eigenvalues, loop margins, wind to load.
    Stability(stability::StabilityArgs),
    /// Sweep a 1-cosine gust over half-wavelengths and altitudes: the worst load and
    /// dynamic increment, where, and a heat map.
    Sweep(sweep::SweepArgs),
    /// Judge a measured sounding's loads against the vehicle's allowables: GO or NO-GO,
    /// the limiting indicator and the margin table (exit 0 GO, 3 NO-GO).
    Verdict(verdict::VerdictArgs),
}

/// Runs the command line `cli`, printing its output; returns the error to report.
pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Some(Command::Atmosphere(a)) => atmosphere::atmosphere(a),
        Some(Command::Profile(a)) => profile::profile(a),
        Some(Command::Gust(a)) => gust::gust(a),
        Some(Command::Vehicle(a)) => vehicle::vehicle(a),
        Some(Command::Run(a)) => run::run(&a),
        Some(Command::Table(a)) => table::table(a),
        Some(Command::Batch(a)) => batch::batch(a),
        Some(Command::Synth(a)) => synth::synth(a),
        Some(Command::Compare(a)) => compare::compare(a),
        Some(Command::Demo(a)) => demo::demo(a),
        Some(Command::Convert(a)) => convert::convert(a),
        Some(Command::Stability(a)) => stability::stability(&a),
        Some(Command::Verdict(a)) => verdict::verdict(&a),
        Some(Command::Sweep(a)) => sweep::sweep(a),
        None => run::run(&run::RunArgs::default()),
    }
}

/// Parses the command line as [`Cli`] with every option that takes a value accepting a
/// negative number (`--sample-rate -1` reaches the option's own check, which names it,
/// instead of clap's "unexpected argument '-1'").
pub fn parse() -> std::result::Result<Cli, clap::Error> {
    use clap::{CommandFactory, FromArgMatches};
    fn negatives(cmd: clap::Command) -> clap::Command {
        cmd.mut_args(|a| {
            if a.get_action().takes_values() && !a.is_positional() {
                a.allow_negative_numbers(true)
            } else {
                a
            }
        })
        .mut_subcommands(negatives)
    }
    let matches = negatives(Cli::command()).try_get_matches()?;
    Cli::from_arg_matches(&matches)
}
