//! `lvwind run`: one flight with its references ([`lvwind::study::study`]), its files
//! (timeseries.csv, summary.json, the recording) and its summary.

use super::options::{FlightArgs, ProfileArg, RecordingArgs, SoundingArgs, VehicleArg};
use clap::{Args, Parser};
use lvwind::flight::FlightError;
use lvwind::io::OutputSet;
use lvwind::record::{self, RecordOptions};
use lvwind::study::{Role, Study, StudyError, StudyOptions};
use lvwind::units::UnitSystem;
use lvwind::vehicle::Vehicle;
use lvwind::wind::io::{self, SoundingReport};
use lvwind::wind::{self, WindProfile};
use lvwind::{report, Error, Result};
use std::path::{Path, PathBuf};

/// Options of `lvwind run`.
#[derive(Debug, Clone, Args)]
#[command(
    mut_arg("save", |a| a.help("Write the Rerun recording here instead of OUT/flight.rrd")),
    mut_arg("deflection_scale", |a| a.help(
        "Magnification of the bending deflection and slosh displacement in the recording's \
         vehicle view"
    ))
)]
pub struct RunArgs {
    /// Which vehicle.
    #[command(flatten)]
    pub vehicle: VehicleArg,
    /// Which wind.
    #[command(flatten)]
    pub wind: ProfileArg,
    /// Format and pad elevation of the --profile file.
    #[command(flatten)]
    pub sounding: SoundingArgs,
    /// How the flight is flown: wind mode, tolerances, sample rate, stops.
    #[command(flatten)]
    pub flight: FlightArgs,
    /// Fly only the rigid vehicle (elastic and slosh freedoms frozen).
    #[arg(long)]
    pub rigid: bool,
    /// Skip the rigid comparison flight (no dynamic amplification).
    #[arg(long)]
    pub no_compare: bool,
    /// Output directory.
    /// (default: $LVWIND_OUT, else the user's data directory, $XDG_DATA_HOME/lvwind or
    /// ~/.local/share/lvwind; never the current directory).
    #[arg(long, default_value_os_t = super::default_out(""))]
    pub out: PathBuf,
    /// Unit system of the printed summary.
    #[arg(long, value_parser = super::values::units(), default_value = "si")]
    pub units: UnitSystem,
    /// The recording: --save, --no-record, --spawn, --connect, --deflection-scale.
    #[command(flatten)]
    pub recording: RecordingArgs,
    /// Print the summary (with its shear layers and warnings) as JSON (SI) instead of text.
    #[arg(long)]
    pub json: bool,
    /// Give up streaming to the viewer of --connect or --spawn after this many seconds
    /// (the file recording is written first and is not affected); at most 3,600.
    #[arg(long, value_name = "SECONDS", default_value_t = lvwind::io::DEFAULT_VIEWER_TIMEOUT_S)]
    pub viewer_timeout: f64,
}

impl Default for RunArgs {
    /// The options of `lvwind` without a subcommand: `lvwind run` with every default.
    fn default() -> Self {
        RunOnly::parse_from(["run"]).args
    }
}

#[derive(Parser)]
struct RunOnly {
    #[command(flatten)]
    args: RunArgs,
}

/// What `lvwind run` flew.
struct Flown {
    vehicle: Vehicle,
    /// None: calm air.
    profile: Option<WindProfile>,
    /// The flight, its references and its summary (with the sounding's report).
    study: Study,
}

/// The profile file at `path` read with `how` (any format), with the report of the
/// reading; without a path the embedded default (trail C) and no report.
fn load_sounding_or_default(
    path: Option<&Path>,
    how: &SoundingArgs,
) -> Result<(WindProfile, Option<SoundingReport>)> {
    match path {
        Some(p) => {
            let s = io::load_sounding(p, &how.options())?;
            Ok((s.profile, Some(s.report)))
        }
        None if how.any() => Err(Error::Input(
            "--format, --site-elevation and --ramp-below need a --profile file".into(),
        )),
        None => Ok((wind::load_profile_or_default(None)?, None)),
    }
}

/// The error of a failed study of `lvwind run` (`rigid`: the flight asked for is rigid);
/// a failed flight through a sounding that warned of a wind at the pad says so.
fn run_error(e: StudyError, rigid: bool, sounding: Option<&SoundingReport>) -> Error {
    let (role, error) = match e {
        StudyError::Flight {
            error: FlightError::Options(m),
            ..
        } => return Error::Input(m),
        StudyError::Decomposition(m) => return Error::Run(m),
        StudyError::Flight { role, error } => (role, error),
    };
    let m = match (role, rigid) {
        (Role::Flight, false) => format!("flexible flight: {error}"),
        (Role::Flight, true) | (Role::Rigid, _) => format!("rigid flight: {error}"),
        (Role::StaticElastic, _) => format!("static-aeroelastic reference flight: {error}"),
    };
    let hint = sounding.filter(|_| role == Role::Flight).and_then(|r| {
        r.warnings
            .iter()
            .find(|w| w.check == "surface-wind")
            .map(|w| format!(" ({}: {})", r.file, w.message))
    });
    Error::Run(m + &hint.unwrap_or_default())
}

/// Loads the vehicle and the profile of `a` and flies the study it asks for.
fn fly(a: &RunArgs) -> Result<Flown> {
    let vehicle = a.vehicle.load()?;
    let (profile, mut sounding) = if a.wind.calm {
        (None, None)
    } else {
        let (p, r) = load_sounding_or_default(a.wind.profile.as_deref(), &a.sounding)?;
        (Some(p), r)
    };
    let atmosphere =
        io::describe_atmosphere(profile.as_ref(), a.flight.atmosphere).map_err(|m| {
            match &a.wind.profile {
                Some(p) => Error::Input(format!("{}: {m}", p.display())),
                None => Error::Input(m),
            }
        })?;
    if let Some(r) = sounding.as_mut() {
        r.atmosphere = Some(atmosphere);
    }
    let options = StudyOptions {
        layers: Some(lvwind::analysis::LayerOptions::default()),
        // the attitude loop judged along the flight (not for a rigid flight: its flexible
        // loop is not flown)
        control_margins: (!a.rigid).then(lvwind::linear::MarginCriteria::default),
        ..StudyOptions::new(a.flight.options(!a.rigid), !(a.rigid || a.no_compare))
    };
    let mut study = lvwind::study::study(&vehicle, profile.as_ref(), &options)
        .map_err(|e| run_error(e, a.rigid, sounding.as_ref()))?;
    study.summary.sounding = sounding;
    Ok(Flown {
        vehicle,
        profile,
        study,
    })
}

/// Writes the recording of `r` to `path`; returns its size (MB) and the time it took (s).
fn save(path: &Path, r: &Flown, options: &RecordOptions) -> Result<(f64, f64)> {
    let start = std::time::Instant::now();
    record::save_recording(path, &r.vehicle, r.profile.as_ref(), &r.study, options)
        .map_err(|e| Error::Run(e.to_string()))?;
    let mb = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0) as f64 / 1e6;
    Ok((mb, start.elapsed().as_secs_f64()))
}

/// Runs `lvwind run`: checks the options, flies, writes the output set (staged and swapped
/// into place together), prints the summary and streams the recording to a viewer; the
/// exit status says whether the model can trust the flight.
pub fn run(a: &RunArgs) -> Result<()> {
    a.recording.check()?;
    let viewer_timeout = lvwind::io::check_viewer_timeout(a.viewer_timeout)?;
    a.flight.check()?;
    let record_options = RecordOptions {
        deflection_scale: a.recording.deflection_scale,
        ..RecordOptions::default()
    };
    let set = OutputSet::begin(&a.out, &lvwind::io::RUN_OUTPUTS)?;
    let paths = a.recording.staged_paths(
        &set,
        &a.out,
        "flight.rrd",
        &["timeseries.csv", "summary.json"],
        "the run's",
    )?;
    let r = fly(a)?;
    let s = &r.study;
    lvwind::analysis::write_outputs(set.dir(), &s.flight, s.rigid(), &s.summary).map_err(|e| {
        Error::Run(format!(
            "{}: cannot write the outputs: {e}",
            a.out.display()
        ))
    })?;
    let recorded = match &paths {
        Some((staged, shown)) => Some((
            save(staged, &r, &record_options).map_err(|e| match e {
                Error::Run(m) => Error::Run(set.shown(&m)),
                e => e,
            })?,
            shown,
        )),
        None => None,
    };
    set.commit()?;
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&s.summary).expect("serializable")
        );
    } else {
        print_summary(a, s);
        if let Some(((mb, took), p)) = recorded {
            println!(
                "wrote {} ({mb:.1} MB, recorded in {took:.2} s)",
                p.display()
            );
        }
    }
    if a.recording.spawn || a.recording.connect.is_some() {
        let dest = record::Destinations {
            save: None,
            spawn: a.recording.spawn,
            connect: a.recording.connect.clone(),
            viewer_timeout: Some(viewer_timeout),
        };
        record::write_recording(
            &dest,
            &r.vehicle,
            r.profile.as_ref(),
            &r.study,
            &record_options,
        )
        .map_err(|e| Error::Run(e.to_string()))?;
        if !a.json {
            println!("streamed the recording to the viewer");
        }
    }
    lvwind::analysis::exit_status(&s.summary.warnings)
}

/// The text summary: the sounding's report, the peaks, the shear layers and the files
/// written on stdout, the warnings on stderr.
fn print_summary(a: &RunArgs, s: &Study) {
    if let Some(r) = &s.summary.sounding {
        // lvwind CSV profiles are prepared files: their report only with the measured air
        if r.format != io::SoundingFormat::Csv
            || a.flight.atmosphere == lvwind::environment::AtmosphereModel::Sounding
        {
            print!("{}", lvwind::report::format_sounding_report(r));
        }
    }
    print!("{}", report::format_summary(&s.summary, a.units));
    if let Some(l) = &s.summary.layers {
        print!("{}", lvwind::report::format_inspection(l, a.units));
    }
    if let Some(l) = s
        .summary
        .two_plane
        .as_ref()
        .and_then(|t| t.yaw_layers.as_ref())
    {
        println!("  the yaw plane's response to the same layers:");
        print!("{}", lvwind::report::format_inspection(l, a.units));
    }
    // warnings on stderr: the flight's, then the control margins' shortfalls (a loop that
    // meets the criteria is said on stdout)
    eprint!("{}", lvwind::report::format_warnings(&s.summary.warnings));
    if let Some(c) = &s.summary.control_margins {
        let text =
            lvwind::report::format_shortfall_groups(&c.shortfalls, &c.criteria, c.times_s.len());
        if c.shortfalls.is_empty() {
            print!("{text}");
        } else {
            eprint!("{text}");
        }
    }
    println!(
        "wrote {} and {}",
        a.out.join("timeseries.csv").display(),
        a.out.join("summary.json").display()
    );
}
