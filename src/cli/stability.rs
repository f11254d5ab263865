//! `lvwind stability`: the thin command over [`lvwind::linear::analyse`].

use super::options::{FlightArgs, ProfileArg, VehicleArg};
use lvwind::flight::FlightError;
use lvwind::linear::{self, AnalysisOptions, Times};
use lvwind::{Error, Result};
use std::path::PathBuf;

/// Options of `lvwind stability`.
#[derive(Debug, Clone, clap::Args)]
#[command(mut_arg("profile", |a| a.help("Wind profile file (default: trail C, embedded in the program)")))]
pub struct StabilityArgs {
    /// Which vehicle.
    #[command(flatten)]
    pub vehicle: VehicleArg,
    /// Which wind.
    #[command(flatten)]
    pub wind: ProfileArg,
    /// How the reference flight is flown: wind mode, tolerances, stops.
    #[command(flatten)]
    pub flight: FlightArgs,
    /// Analysis times (s), comma-separated (default: --every 10).
    #[arg(long, value_delimiter = ',', conflicts_with = "every")]
    pub at: Vec<f64>,
    /// Analyse every S seconds from lift-off to the end of the flight.
    #[arg(long, value_name = "S")]
    pub every: Option<f64>,
    /// Relative step epsilon of the central differences.
    #[arg(long, default_value_t = 1e-5)]
    pub step: f64,
    /// The second step, for the check of the derivatives.
    #[arg(long, default_value_t = 1e-4)]
    pub check_step: f64,
    /// Print each analysed time in detail (eigenvalues, every crossing, each mode's
    /// stabilization, the wind-to-moment response) after the summary table.
    #[arg(long, short)]
    pub verbose: bool,
    /// Also disperse the parameters that decide the margins (gyro station, modal damping,
    /// bending frequencies, actuator bandwidth), one at a time, and report the smallest
    /// dispersion of each that breaks a criterion the nominal vehicle meets.
    #[arg(long)]
    pub robustness: bool,
    /// Print everything as JSON instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Output directory: stability.json, matrices/, stability.rrd.
    /// (default: $LVWIND_OUT, else the user's data directory, $XDG_DATA_HOME/lvwind or
    /// ~/.local/share/lvwind; never the current directory).
    #[arg(long, default_value_os_t = super::default_out(""))]
    pub out: PathBuf,
    /// Do not write stability.rrd.
    #[arg(long)]
    pub no_record: bool,
}

/// The names `lvwind stability` owns in its `--out`.
const STABILITY_OUTPUTS: [&str; 3] = ["stability.json", "matrices", "stability.rrd"];

/// Runs `lvwind stability`: flies the reference flight, analyses it, writes
/// `OUT/stability.json`, `OUT/matrices/tTTT.T/{closed,open,rigid-open}/{A,B,C,D}.csv` (with
/// `--wind-mode vector` the yaw plane's in `OUT/matrices/tTTT.T/yaw/...`) and
/// `OUT/stability.rrd`, and prints the table (or the JSON).
pub fn stability(a: &StabilityArgs) -> Result<()> {
    let v = a.vehicle.load()?;
    let profile = a.wind.load()?;
    // the options checked as run checks them, before anything is flown
    a.flight.check()?;
    if let Some(t) = a.at.iter().find(|t| !t.is_finite()) {
        return Err(Error::Input(format!("--at: {t} is not a time")));
    }
    if !(a.check_step > 0.0 && a.check_step < 0.1) || a.check_step == a.step {
        return Err(Error::Input(format!(
            "--check-step {}: must lie between 0 and 0.1 and differ from --step",
            a.check_step
        )));
    }
    let times = match (a.at.is_empty(), a.every) {
        (false, _) => Times::At(a.at.clone()),
        (true, Some(s)) => Times::Every(s),
        (true, None) => Times::Every(10.0),
    };
    let options = AnalysisOptions {
        relative_step: a.step,
        second_relative_step: a.check_step,
        ..AnalysisOptions::default()
    };
    let report = linear::analyse(
        &v,
        profile.as_ref(),
        &a.flight.options(true),
        &times,
        &options,
    )
    .map_err(|e| match e {
        FlightError::Options(m) => Error::Input(m),
        e => Error::Run(format!("reference flight: {e}")),
    })?;
    if report.times.is_empty() {
        return Err(Error::Input(
            "no analysis time lies inside the flight".into(),
        ));
    }
    let mut report = report;
    if a.robustness {
        let times: Vec<f64> = report.times.iter().map(|t| t.time_s).collect();
        report.robustness = Some(
            lvwind::linear::robustness(
                &v,
                profile.as_ref(),
                &a.flight.options(true),
                &times,
                &options.criteria,
            )
            .map_err(|e| Error::Run(format!("robustness: {e}")))?,
        );
    }
    // one output set, as run's: staged, locked, swapped into place whole (a stale recording
    // does not survive --no-record; a signal leaves the old set or the new one)
    let set = lvwind::io::OutputSet::begin(&a.out, &STABILITY_OUTPUTS)?;
    linear::write_outputs(set.dir(), &report).map_err(|e| {
        Error::Run(format!(
            "{}: cannot write the outputs: {e}",
            a.out.display()
        ))
    })?;
    let rrd = a.out.join("stability.rrd");
    if !a.no_record {
        lvwind::record::save_stability_recording(&set.dir().join("stability.rrd"), &report)
            .map_err(|e| Error::Run(set.shown(&e.to_string())))?;
    }
    set.commit()?;
    if a.json {
        let json = serde_json::to_string_pretty(&report).map_err(|e| Error::Run(e.to_string()))?;
        println!("{json}");
    } else {
        print!(
            "{}",
            lvwind::report::format_stability_report(&report, a.verbose)
        );
        println!(
            "wrote {}, {}{}",
            a.out.join("stability.json").display(),
            a.out.join("matrices").display(),
            if a.no_record {
                String::new()
            } else {
                format!(" and {}", rrd.display())
            }
        );
    }
    Ok(())
}
