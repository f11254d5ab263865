//! `lvwind verdict`: fly a measured sounding and judge its loads against the vehicle's
//! allowables: GO or NO-GO, the limiting indicator, its station and time, the margin table
//! ([`lvwind::study::launch_verdict`]). With `--design-allowables`, print instead the
//! allowables designed to the profile ([`lvwind::analysis::design_allowables`]).
//!
//! Exit codes: 0 GO, 3 NO-GO (a verdict, not an error of the program), 2 bad input, 1 a
//! flight that failed or that the model cannot trust (no verdict).

use super::options::{FlightArgs, SoundingArgs, VehicleArg};
use clap::Args;
use lvwind::study::{launch_verdict, StudyOptions, VerdictError, VerdictOptions};
use lvwind::units::UnitSystem;
use lvwind::wind::{io, ReleaseTime, WindProfile};
use lvwind::{Error, Result};
use std::path::{Path, PathBuf};

/// The exit code of a NO-GO verdict.
pub const NO_GO_EXIT_CODE: i32 = 3;

/// Options of `lvwind verdict`.
#[derive(Debug, Clone, Args)]
pub struct VerdictArgs {
    /// The sounding to judge: any file lvwind reads (Wyoming TEXT:LIST, ARM netCDF-3, lvwind
    /// CSV) or a shipped profile's name (trail-c, design-1pct...).
    pub sounding: PathBuf,
    /// An earlier sounding of the same day: the load change between the two is added to
    /// each load as the persistence increment (without it, --persistence-fraction of each
    /// load is).
    #[arg(long, value_name = "FILE")]
    pub earlier: Option<PathBuf>,
    /// The statistical persistence increment without --earlier, a fraction of each load's
    /// envelope (0 to 1).
    #[arg(long, value_name = "FRACTION", default_value_t = lvwind::analysis::STATISTICAL_PERSISTENCE_FRACTION)]
    pub persistence_fraction: f64,
    /// Which vehicle (it needs an [allowables] section; the embedded booster has one).
    #[command(flatten)]
    pub vehicle: VehicleArg,
    /// Format and pad elevation of the sounding files.
    #[command(flatten)]
    pub how: SoundingArgs,
    /// How the flights are flown.
    #[command(flatten)]
    pub flight: FlightArgs,
    /// Print the [allowables] section designed to this profile instead of a verdict: each
    /// section's largest line load times the factor of safety and (1 + --design-margin).
    #[arg(long, conflicts_with = "earlier")]
    pub design_allowables: bool,
    /// The margin of safety the design profile keeps at its worst station
    /// (--design-allowables).
    #[arg(long, default_value_t = 0.10, requires = "design_allowables")]
    pub design_margin: f64,
    /// The ultimate factor of safety of the designed allowables (--design-allowables).
    #[arg(long, default_value_t = 1.4, requires = "design_allowables")]
    pub factor_of_safety: f64,
    /// Unit system of the printed verdict.
    #[arg(long, value_parser = super::values::units(), default_value = "si")]
    pub units: UnitSystem,
    /// Print the verdict as JSON (SI).
    #[arg(long)]
    pub json: bool,
}

/// The profile of `path` and its release time, when its metadata dates it.
fn load(path: &Path, how: &SoundingArgs) -> Result<(WindProfile, Option<ReleaseTime>)> {
    let s = io::load_sounding(path, &how.options())?;
    let when = s
        .profile
        .metadata
        .date
        .as_deref()
        .and_then(ReleaseTime::parse);
    Ok((s.profile, when))
}

fn verdict_error(e: VerdictError) -> Error {
    match e {
        VerdictError::NoAllowables(_) => Error::Input(e.to_string()),
        VerdictError::Flight(lvwind::study::StudyError::Flight {
            error: lvwind::flight::FlightError::Options(m),
            ..
        }) => Error::Input(m),
        e => Error::Run(e.to_string()),
    }
}

/// Runs `lvwind verdict`.
pub fn verdict(a: &VerdictArgs) -> Result<()> {
    a.flight.check()?;
    let f = a.persistence_fraction;
    if !(f.is_finite() && (0.0..=1.0).contains(&f)) {
        return Err(Error::Input(format!(
            "--persistence-fraction {f}: must be within 0 to 1"
        )));
    }
    let vehicle = a.vehicle.load()?;
    let (profile, when) = load(&a.sounding, &a.how)?;
    let study = StudyOptions::new(a.flight.options(true), false);
    if a.design_allowables {
        return design(a, &vehicle, &profile, &study);
    }
    let earlier = match &a.earlier {
        Some(p) => {
            let (e, then) = load(p, &a.how)?;
            let hours = match (when, then) {
                (Some(w), Some(t)) => Some(w.hours_since_epoch() - t.hours_since_epoch()),
                _ => None,
            };
            if let Some(h) = hours.filter(|h| *h < 0.0) {
                return Err(Error::Input(format!(
                    "--earlier {}: released {:.1} h after {}: the earlier sounding must come first",
                    p.display(),
                    -h,
                    a.sounding.display()
                )));
            }
            Some((e, p.display().to_string(), hours))
        }
        None => None,
    };
    let options = VerdictOptions {
        study,
        persistence_fraction: f,
    };
    let (v, _) = launch_verdict(
        &vehicle,
        &profile,
        earlier.as_ref().map(|(p, n, h)| (p, n.clone(), *h)),
        &options,
    )
    .map_err(verdict_error)?;
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&v).expect("serializable")
        );
    } else {
        println!("{} through {}", vehicle.name, profile.metadata.name);
        print!("{}", lvwind::report::format_verdict(&v, a.units));
        eprint!("{}", lvwind::report::format_warnings(&v.warnings));
    }
    if !v.go {
        std::process::exit(NO_GO_EXIT_CODE);
    }
    Ok(())
}

/// `--design-allowables`: the allowables designed to the profile, printed as TOML.
fn design(
    a: &VerdictArgs,
    vehicle: &lvwind::vehicle::Vehicle,
    profile: &WindProfile,
    study: &StudyOptions,
) -> Result<()> {
    let (m, fs) = (a.design_margin, a.factor_of_safety);
    if !(m.is_finite() && (0.0..=1.0).contains(&m)) {
        return Err(Error::Input(format!(
            "--design-margin {m}: must be within 0 to 1"
        )));
    }
    if !(fs.is_finite() && lvwind::vehicle::FACTOR_OF_SAFETY_RANGE.contains(&fs)) {
        return Err(Error::Input(format!(
            "--factor-of-safety {fs}: must be within 1 to 3"
        )));
    }
    let s = lvwind::study::study(vehicle, Some(profile), study)
        .map_err(|e| verdict_error(VerdictError::Flight(e)))?;
    lvwind::analysis::exit_status(&s.summary.warnings)?;
    let sections = vehicle
        .allowables
        .as_ref()
        .map_or(vec![0.0, vehicle.length_m], |x| x.section_station_m.clone());
    let d = lvwind::analysis::design_allowables(vehicle, &s.flight, &sections, fs, m);
    let comment = [
        format!(
            "designed by `lvwind verdict {} --design-allowables --design-margin {m} --factor-of-safety {fs}`:",
            a.sounding.display()
        ),
        format!(
            "each section's largest line load through {} times {fs} x (1 + {m}); tension as compression;",
            profile.metadata.name
        ),
        "q-alpha likewise.".to_string(),
    ];
    print!("{}", lvwind::report::format_allowables_toml(&d, &comment));
    Ok(())
}
