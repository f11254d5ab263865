//! The command line: clap definitions and dispatch. Thin: every command calls public
//! library functions and prints what they return.

use crate::report;
use crate::units::{Quantity, UnitSystem};
use crate::wind::{self, gust};
use crate::{Error, Result};
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

mod lessons;
pub use lessons::{CompareArgs, ComparisonOutput, DemoArgs};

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
    /// Fly the vehicle through a wind profile and write the results (the default command).
    Run(RunArgs),
    /// Fly trails C to G and print the seed paper's Table I beside lvwind's values.
    Table(TableArgs),
    /// Show a vehicle's mass properties, bending modes, slosh and aerodynamics against time.
    Vehicle(VehicleArgs),
    /// Fly many wind profiles in parallel: one row of peak loads per flight, statistics,
    /// shards (`batch merge` combines them).
    Batch(BatchArgs),
    /// Generate synthetic wind profiles from a documented stochastic model.
    Synth(SynthArgs),
    /// Fly several cases (profiles, vehicles, `--set` overrides, switches) into one
    /// recording, their series overlaid and their vehicles side by side.
    Compare(lessons::CompareArgs),
    /// Built-in teaching demos, each a comparison with its explanation (`--list`).
    Demo(lessons::DemoArgs),
    /// Write any readable sounding (Wyoming TEXT:LIST, ARM netCDF-3, lvwind CSV) as an
    /// lvwind CSV profile file.
    Convert(ConvertArgs),
    /// Frozen-time linear analysis along the flight: eigenvalues, loop margins, wind to load.
    Stability(crate::linear::command::StabilityArgs),
}

/// How a profile file is read: its format and the pad elevation.
#[derive(Debug, Clone, Default, Args)]
pub struct SoundingArgs {
    /// Format of the profile file (default: detected from its content).
    #[arg(long, value_enum)]
    pub format: Option<crate::wind::readers::SoundingFormat>,
    /// Elevation of the pad above mean sea level (m, geometric); altitudes above mean sea
    /// level become altitudes above the pad (default: the file's own surface elevation).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub site_elevation: Option<f64>,
    /// Drop the sounding's levels below M m above the pad: the wind is then ramped linearly
    /// from zero at the pad to the first level kept (the seed paper's practice).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub ramp_below: Option<f64>,
}

impl SoundingArgs {
    /// The load options these arguments give.
    pub fn options(&self) -> crate::wind::readers::LoadOptions {
        crate::wind::readers::LoadOptions {
            format: self.format,
            site_elevation_m: self.site_elevation,
            ramp_below_m: self.ramp_below,
        }
    }
}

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

/// How the profile's vector wind becomes the in-plane wind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum WindModeArg {
    /// The vector magnitude as a tailwind (the seed paper's choice).
    Magnitude,
    /// The component along --azimuth, tailwind positive.
    Azimuth,
}

/// The options of a flight shared by `lvwind run` and `lvwind batch`.
#[derive(Debug, Clone, Args)]
pub struct FlightArgs {
    /// Wind mode.
    #[arg(long, value_enum, default_value_t = WindModeArg::Magnitude)]
    pub wind_mode: WindModeArg,
    /// Flight azimuth for --wind-mode azimuth (degrees from north; 90 = east).
    #[arg(long, default_value_t = 90.0)]
    pub azimuth: f64,
    /// Factor on the wind (-1 flies it as a headwind), -100 to 100.
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub wind_scale: f64,
    /// Relative tolerance of the integrator.
    #[arg(long, default_value_t = 1e-6)]
    pub rtol: f64,
    /// Absolute tolerance, as a fraction of each state's typical size.
    #[arg(long, default_value_t = 1e-6)]
    pub atol: f64,
    /// Largest integration step (s), 1e-6 to 10.
    #[arg(long, default_value_t = 0.05)]
    pub max_step: f64,
    /// Output sample rate (Hz), at most 10,000, and at most 1,000,000 samples
    /// (--sample-rate x --time-limit).
    #[arg(long, default_value_t = 100.0)]
    pub sample_rate: f64,
    /// Longest flight (s), at most 3,600.
    #[arg(long, default_value_t = 300.0)]
    pub time_limit: f64,
    /// Above the top of the profile: end the flight, or hold the last wind.
    #[arg(long, value_enum, default_value_t = crate::flight::AboveProfileTop::End)]
    pub above_top: crate::flight::AboveProfileTop,
    /// Atmosphere: US76, or the sounding's measured pressure and temperature (blended into
    /// US76 above its top).
    #[arg(long, value_enum, default_value_t = crate::wind::readers::air::AtmosphereModel::Standard)]
    pub atmosphere: crate::wind::readers::air::AtmosphereModel,
}

/// Options of `lvwind run`.
#[derive(Debug, Clone, Args)]
pub struct RunArgs {
    /// Vehicle file (default: the embedded assets/booster.toml).
    #[arg(long)]
    pub vehicle: Option<PathBuf>,
    /// Wind profile file (default: trail C, profiles/trail-c.csv, embedded in the program).
    #[arg(long)]
    pub profile: Option<PathBuf>,
    /// Fly in calm air (no profile).
    #[arg(long, conflicts_with = "profile")]
    pub calm: bool,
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
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Unit system of the printed summary.
    #[arg(long, value_enum, default_value_t = UnitSystem::Si)]
    pub units: UnitSystem,
    /// Write the Rerun recording here instead of OUT/flight.rrd.
    #[arg(long, value_name = "PATH", conflicts_with = "no_record")]
    pub save: Option<PathBuf>,
    /// Do not write the Rerun recording file.
    #[arg(long)]
    pub no_record: bool,
    /// Spawn a Rerun viewer (`rerun` on PATH) and stream the recording to it.
    #[arg(long)]
    pub spawn: bool,
    /// Stream the recording to a running Rerun viewer.
    #[arg(long, value_name = "URL", num_args = 0..=1,
          default_missing_value = "rerun+http://127.0.0.1:9876/proxy")]
    pub connect: Option<String>,
    /// Magnification of the bending deflection and slosh displacement in the recording's
    /// vehicle view.
    #[arg(long, default_value_t = 20.0)]
    pub deflection_scale: f64,
    /// Print the summary (with its shear layers and warnings) as JSON (SI) instead of text.
    #[arg(long)]
    pub json: bool,
    /// Give up streaming to the viewer of --connect or --spawn after this many seconds
    /// (the file recording is written first and is not affected); at most 3,600.
    #[arg(long, value_name = "SECONDS", default_value_t = crate::limits::DEFAULT_VIEWER_TIMEOUT_S)]
    pub viewer_timeout: f64,
}

impl Default for RunArgs {
    fn default() -> Self {
        RunArgs::parse_from(["run"])
    }
}

#[derive(Parser)]
struct RunOnly {
    #[command(flatten)]
    args: RunArgs,
}

impl RunArgs {
    fn parse_from<I: IntoIterator<Item = &'static str>>(it: I) -> RunArgs {
        RunOnly::parse_from(it).args
    }
}

/// Options of `lvwind table`.
#[derive(Debug, Args)]
pub struct TableArgs {
    /// Vehicle file (default: the embedded booster).
    #[arg(long)]
    pub vehicle: Option<PathBuf>,
    /// Directory holding trail-c.csv ... trail-g.csv (default: the shipped profiles,
    /// embedded in the program).
    #[arg(long)]
    pub profiles: Option<PathBuf>,
    /// JSON output.
    #[arg(long)]
    pub json: bool,
}

/// Options of `lvwind vehicle`.
#[derive(Debug, Args)]
pub struct VehicleArgs {
    /// The vehicle file (default: the embedded assets/booster.toml).
    pub file: Option<PathBuf>,
    /// Times (s), comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = vec![0.0, 30.0, 60.0, 90.0])]
    pub at: Vec<f64>,
    /// Axial specific force for the slosh frequencies (m/s^2, or ft/s^2 with --units us),
    /// positive; default the lift-off value T_sl / m0.
    #[arg(long)]
    pub axial_accel: Option<f64>,
    /// Print the mode shapes at the stations at the first --at time instead.
    #[arg(long)]
    pub modes: bool,
    /// Print the attitude program instead.
    #[arg(long)]
    pub pitch_program: bool,
    /// Unit system.
    #[arg(long, value_enum, default_value_t = UnitSystem::Si)]
    pub units: UnitSystem,
    /// JSON output.
    #[arg(long)]
    pub json: bool,
}

/// Options of `lvwind atmosphere`.
#[derive(Debug, Args)]
pub struct AtmosphereArgs {
    /// Unit system of the table and of --step/--top.
    #[arg(long, value_enum, default_value_t = UnitSystem::Si)]
    pub units: UnitSystem,
    /// Altitude step (m, or ft with --units us); default 2,000 m or 5,000 ft; at most
    /// 100,000 rows.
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
    /// Format and pad elevation of the files.
    #[command(flatten)]
    pub sounding: SoundingArgs,
}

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
    #[arg(long, value_enum, default_value_t = UnitSystem::Si)]
    pub units: UnitSystem,
    /// Format and pad elevation of the profile file.
    #[command(flatten)]
    pub sounding: SoundingArgs,
}

/// Runs the command line `cli`, printing its output; returns the error to report.
pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Some(Command::Atmosphere(a)) => atmosphere(a),
        Some(Command::Profile(a)) => profile(a),
        Some(Command::Gust(a)) => gust(a),
        Some(Command::Vehicle(a)) => vehicle(a),
        Some(Command::Run(a)) => run_flight(&a),
        Some(Command::Table(a)) => table(a),
        Some(Command::Batch(a)) => batch(a),
        Some(Command::Synth(a)) => synth(a),
        Some(Command::Compare(a)) => lessons::compare(a),
        Some(Command::Demo(a)) => lessons::demo(a),
        Some(Command::Convert(a)) => convert(a),
        Some(Command::Stability(a)) => crate::linear::command::stability(&a),
        None => run_flight(&RunArgs::default()),
    }
}

/// The profile file at `path`, or, without one, the embedded default (trail C).
pub fn load_profile_or_default(path: Option<&std::path::Path>) -> Result<wind::WindProfile> {
    match path {
        Some(p) => Ok(wind::load_profile(p)?),
        None => Ok(wind::shipped_profile(wind::DEFAULT_PROFILE).expect("shipped")?),
    }
}

/// The profile file at `path` read with `how` (any format), with the report of the
/// reading; without a path the embedded default (trail C) and no report.
pub fn load_sounding_or_default(
    path: Option<&std::path::Path>,
    how: &SoundingArgs,
) -> Result<(wind::WindProfile, Option<wind::readers::SoundingReport>)> {
    match path {
        Some(p) => {
            let s = wind::readers::load_sounding(p, &how.options())?;
            Ok((s.profile, Some(s.report)))
        }
        None => {
            if how.format.is_some() || how.site_elevation.is_some() || how.ramp_below.is_some() {
                return Err(Error::Input(
                    "--format, --site-elevation and --ramp-below need a --profile file".into(),
                ));
            }
            Ok((load_profile_or_default(None)?, None))
        }
    }
}

fn convert(a: ConvertArgs) -> Result<()> {
    let s = wind::readers::load_sounding(&a.file, &a.sounding.options())?;
    wind::readers::write_csv(&s, &a.out)
        .map_err(|e| Error::Run(format!("{}: cannot write: {e}", a.out.display())))?;
    print!("{}", wind::readers::format_report(&s.report));
    println!("wrote {} ({} levels)", a.out.display(), s.levels.len());
    Ok(())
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
    crate::limits::check_atmosphere(step, top)?;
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
    let mut reports = Vec::new();
    for f in &a.files {
        let s = wind::readers::load_sounding(f, &a.sounding.options())?;
        if !a.json && s.report.format != wind::readers::SoundingFormat::Csv {
            print!("{}", wind::readers::format_report(&s.report));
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
            .map(|f| wind::readers::load_sounding(f, &a.sounding.options()).map(|s| s.profile))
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
    let p = wind::readers::load_sounding(&a.profile, &a.sounding.options())?.profile;
    let g = gust::OneMinusCosineGust {
        amplitude_m_s: a.units.to_si(Quantity::Speed, a.amplitude),
        thickness_m: a.units.to_si(Quantity::Length, a.thickness),
        centre_m: a.units.to_si(Quantity::Length, a.centre),
    };
    crate::limits::check_gust(&p, &g)?;
    let q = gust::superpose(&p, &g)
        .map_err(|e| Error::Input(format!("{}: {e}", a.profile.display())))?;
    wind::format::write_profile(&q, &a.out, a.units)
        .map_err(|e| Error::Run(format!("{}: cannot write: {e}", a.out.display())))?;
    println!("wrote {} ({} points)", a.out.display(), q.len());
    Ok(())
}

/// The embedded default vehicle file, `assets/booster.toml` (its bytes are hashed into a
/// batch's provenance).
pub const DEFAULT_VEHICLE_TOML: &str = crate::vehicle::DEFAULT_BOOSTER_TOML;

/// Loads the vehicle at `path`, or the embedded default.
pub fn load_vehicle(path: Option<&std::path::Path>) -> Result<crate::vehicle::Vehicle> {
    match path {
        Some(p) => crate::vehicle::Vehicle::load(p).map_err(|e| Error::Input(e.to_string())),
        None => Ok(crate::vehicle::Vehicle::default_booster()),
    }
}

fn vehicle(a: VehicleArgs) -> Result<()> {
    let v = load_vehicle(a.file.as_deref())?;
    for &t in &a.at {
        if !(t.is_finite() && t >= 0.0 && t <= v.burn_time_s) {
            return Err(Error::Input(format!(
                "--at: {t} s is outside the burn, 0 to {:.1} s",
                v.burn_time_s
            )));
        }
    }
    if a.pitch_program {
        let p = &v.pitch_program;
        if a.json {
            let rows: Vec<_> = p
                .xs()
                .iter()
                .zip(p.ys())
                .map(|(t, th)| serde_json::json!({"time_s": t, "attitude_deg": th.to_degrees()}))
                .collect();
            println!(
                "{}",
                serde_json::to_string_pretty(&rows).expect("serializable")
            );
        } else {
            println!(
                "# attitude command theta_c against time (zero-lift program of {})",
                v.name
            );
            println!(
                "time_s = [{}]",
                p.xs()
                    .iter()
                    .map(|t| format!("{t:.2}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            println!(
                "attitude_deg = [{}]",
                p.ys()
                    .iter()
                    .map(|t| format!("{:.4}", t.to_degrees()))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
        return Ok(());
    }
    if a.modes {
        let t = a.at.first().copied().unwrap_or(0.0);
        // one eigenproblem: the modes of the beam at t give the shapes, frequencies and masses
        let modes = crate::vehicle::structure::free_free_modes(&v.beam(t), v.modal_damping.len())
            .map_err(|e| Error::Run(e.to_string()))?;
        let hz = |i: usize| modes.frequency_rad_s(i) / (2.0 * std::f64::consts::PI);
        if a.json {
            let st: Vec<_> = v.grid.edges.iter().map(|&x| serde_json::json!({
                "station_m": x,
                "shape": (0..modes.len()).map(|i| modes.shape(i, x)).collect::<Vec<_>>(),
                "slope_per_m": (0..modes.len()).map(|i| modes.slope(i, x)).collect::<Vec<_>>(),
            })).collect();
            println!("{}", serde_json::to_string_pretty(&serde_json::json!({"time_s": t, "frequency_hz": (0..modes.len()).map(hz).collect::<Vec<_>>(), "generalized_mass_kg": (0..modes.len()).map(|i| modes.generalized_mass(i)).collect::<Vec<_>>(), "stations": st})).expect("serializable"));
        } else {
            println!("free-free bending modes at t = {t:.1} s (normalized to 1 at the nose)");
            print!("{:>10}", format!("s, {}", a.units.label(Quantity::Length)));
            for i in 0..modes.len() {
                print!("  {:>9}", format!("phi{} ({:.2} Hz)", i + 1, hz(i)));
            }
            println!();
            for &x in v.grid.edges.iter().step_by(2) {
                print!("{:>10.2}", a.units.from_si(Quantity::Length, x));
                for i in 0..modes.len() {
                    print!("  {:>16.4}", modes.shape(i, x));
                }
                println!();
            }
        }
        return Ok(());
    }
    let ax = a
        .axial_accel
        .map(|x| a.units.to_si(Quantity::Acceleration, x));
    crate::limits::check_axial_accel(ax)?;
    let rows = report::vehicle_rows(&v, &a.at, ax);
    if a.json {
        println!("{}", serde_json::to_string_pretty(&serde_json::json!({"name": v.name, "liftoff_thrust_to_weight": v.liftoff_thrust_to_weight(), "burn_time_s": v.burn_time_s, "rows": rows})).expect("serializable"));
    } else {
        print!("{}", report::format_vehicle(&v, &rows, a.units));
    }
    Ok(())
}

/// The flight options of `a`.
pub fn flight_options(a: &FlightArgs, flexible: bool) -> crate::flight::FlightOptions {
    use crate::wind::WindMode;
    let mut o = crate::flight::FlightOptions::default();
    o.model.wind_mode = match a.wind_mode {
        WindModeArg::Magnitude => WindMode::Magnitude,
        WindModeArg::Azimuth => WindMode::Azimuth {
            azimuth_deg: a.azimuth,
        },
    };
    o.model.wind_scale = a.wind_scale;
    o.model.flexible = flexible;
    o.relative_tolerance = a.rtol;
    o.absolute_tolerance = a.atol;
    o.max_step_s = a.max_step;
    o.sample_rate_hz = a.sample_rate;
    o.time_limit_s = a.time_limit;
    o.above_profile_top = a.above_top;
    o.model.atmosphere = a.atmosphere;
    o
}

/// The result of `lvwind run`: the flight, its rigid comparison, the summary.
pub struct RunResult {
    /// The vehicle flown.
    pub vehicle: crate::vehicle::Vehicle,
    /// The wind profile flown (None: calm air).
    pub profile: Option<wind::WindProfile>,
    /// The flight as asked (flexible unless --rigid).
    pub trajectory: crate::flight::Trajectory,
    /// The rigid comparison, when flown.
    pub rigid: Option<crate::flight::Trajectory>,
    /// The static-aeroelastic reference, flown with the rigid comparison (the flight then
    /// carries the decomposition of its load).
    pub static_elastic: Option<crate::flight::Trajectory>,
    /// The summary.
    pub summary: crate::summary::FlightSummary,
    /// How the profile file was read (None: the embedded default or calm air).
    pub sounding: Option<wind::readers::SoundingReport>,
}

/// Flies what `a` asks for (loading the vehicle and the profile) and returns the result.
pub fn execute_run(a: &RunArgs) -> Result<RunResult> {
    let v = load_vehicle(a.vehicle.as_deref())?;
    let (profile, mut sounding) = if a.calm {
        (None, None)
    } else {
        let (p, r) = load_sounding_or_default(a.profile.as_deref(), &a.sounding)?;
        (Some(p), r)
    };
    let atmosphere = wind::readers::describe_atmosphere(profile.as_ref(), a.flight.atmosphere)
        .map_err(|m| match &a.profile {
            Some(p) => Error::Input(format!("{}: {m}", p.display())),
            None => Error::Input(m),
        })?;
    if let Some(r) = sounding.as_mut() {
        r.atmosphere = Some(atmosphere);
    }
    if !a.flight.wind_scale.is_finite() || !a.flight.azimuth.is_finite() {
        return Err(Error::Input(
            "--wind-scale and --azimuth must be finite".into(),
        ));
    }
    let fly_with = |o: &crate::flight::FlightOptions, what: &str| {
        crate::flight::fly(&v, profile.as_ref(), o).map_err(|e| match e {
            crate::flight::FlightError::Options(m) => Error::Input(m),
            e => Error::Run(format!("{what}: {e}")),
        })
    };
    crate::limits::check_flight_args(&a.flight)?;
    let fly = |flexible: bool| {
        fly_with(
            &flight_options(&a.flight, flexible),
            if flexible {
                "flexible flight"
            } else {
                "rigid flight"
            },
        )
    };
    let mut trajectory = fly(!a.rigid).map_err(|e| match (e, &sounding) {
        // say what the sounding's reading warned of: a wind at the pad lifts off into it
        (Error::Run(m), Some(r)) => match r.warnings.iter().find(|w| w.check == "surface-wind") {
            Some(w) => Error::Run(format!("{m} ({}: {})", r.file, w.message)),
            None => Error::Run(m),
        },
        (e, _) => e,
    })?;
    let rigid = if a.rigid || a.no_compare {
        None
    } else {
        Some(fly(false)?)
    };
    let static_elastic = match &rigid {
        Some(r) => {
            let s = fly_with(
                &crate::decomposition::static_elastic_options(&flight_options(&a.flight, true)),
                "static-aeroelastic reference flight",
            )?;
            crate::decomposition::attach(&mut trajectory, &s, r).map_err(Error::Run)?;
            Some(s)
        }
        None => None,
    };
    let mut summary = crate::summary::summarize(&trajectory, rigid.as_ref());
    summary.sounding = sounding.clone();
    summary.warnings =
        crate::trust::assess(&v, &trajectory, &crate::trust::TrustCriteria::default());
    summary.layers = profile.as_ref().map(|p| {
        crate::layers::inspect(
            p,
            &trajectory,
            static_elastic.as_ref(),
            rigid.as_ref(),
            &crate::layers::LayerOptions::default(),
        )
    });
    Ok(RunResult {
        vehicle: v,
        profile,
        trajectory,
        rigid,
        static_elastic,
        summary,
        sounding,
    })
}

fn run_flight(a: &RunArgs) -> Result<()> {
    use crate::record;
    let record_options = record::RecordOptions {
        deflection_scale: a.deflection_scale,
        ..record::RecordOptions::default()
    };
    if !(a.deflection_scale.is_finite() && a.deflection_scale >= 0.0) {
        return Err(Error::Input(format!(
            "--deflection-scale: {} must be finite and not negative",
            a.deflection_scale
        )));
    }
    if let Some(url) = &a.connect {
        record::check_viewer_url(url).map_err(|e| Error::Input(format!("--connect {e}")))?;
    }
    let viewer_timeout = crate::limits::check_viewer_timeout(a.viewer_timeout)?;
    crate::limits::check_flight_args(&a.flight)?;
    // the whole set (CSV, JSON, recording) is staged and swapped into place together
    let set = crate::output_set::OutputSet::begin(&a.out, &crate::output_set::RUN_OUTPUTS)?;
    // --save inside --out is part of the set; it may not overwrite another of its files
    let (save_staged, save_shown) = match (&a.save, a.no_record) {
        (_, true) => (None, None),
        (None, false) => (
            Some(set.dir().join("flight.rrd")),
            Some(a.out.join("flight.rrd")),
        ),
        (Some(p), false) => match set.name_inside(p) {
            Some(n) if n == "timeseries.csv" || n == "summary.json" => {
                return Err(Error::Input(format!(
                    "--save {}: would overwrite the run's own {n}",
                    p.display()
                )))
            }
            Some(n) => (Some(set.dir().join(n)), Some(p.clone())),
            None => (Some(p.clone()), Some(p.clone())),
        },
    };
    let r = execute_run(a)?;
    crate::summary::write_outputs(set.dir(), &r.trajectory, r.rigid.as_ref(), &r.summary).map_err(
        |e| {
            Error::Run(format!(
                "{}: cannot write the outputs: {e}",
                a.out.display()
            ))
        },
    )?;
    let mut recorded = None;
    if let Some(path) = &save_staged {
        let start = std::time::Instant::now();
        record::save_recording(
            path,
            &r.vehicle,
            r.profile.as_ref(),
            &r.trajectory,
            r.rigid.as_ref(),
            &record_options,
        )
        .map_err(|e| Error::Run(e.to_string()))?;
        let mb = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0) as f64 / 1e6;
        recorded = Some((mb, start.elapsed().as_secs_f64()));
    }
    set.commit()?;
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&r.summary).expect("serializable")
        );
    } else {
        if let Some(s) = &r.sounding {
            // lvwind CSV profiles are prepared files: their report only with the measured air
            if s.format != wind::readers::SoundingFormat::Csv
                || a.flight.atmosphere == wind::readers::air::AtmosphereModel::Sounding
            {
                print!("{}", wind::readers::format_report(s));
            }
        }
        print!("{}", report::format_summary(&r.summary, a.units));
        if let Some(l) = &r.summary.layers {
            print!("{}", crate::layers::format_inspection(l, a.units));
        }
        print!("{}", crate::trust::format_warnings(&r.summary.warnings));
        println!(
            "wrote {} and {}",
            a.out.join("timeseries.csv").display(),
            a.out.join("summary.json").display()
        );
        if let (Some((mb, took)), Some(p)) = (recorded, &save_shown) {
            println!(
                "wrote {} ({mb:.1} MB, recorded in {took:.2} s)",
                p.display()
            );
        }
    }
    if a.spawn || a.connect.is_some() {
        let dest = record::Destinations {
            save: None,
            spawn: a.spawn,
            connect: a.connect.clone(),
            viewer_timeout: Some(viewer_timeout),
        };
        record::write_recording(
            &dest,
            &r.vehicle,
            r.profile.as_ref(),
            &r.trajectory,
            r.rigid.as_ref(),
            &record_options,
        )
        .map_err(|e| Error::Run(e.to_string()))?;
        if !a.json {
            println!("streamed the recording to the viewer");
        }
    }
    crate::trust::exit_status(&r.summary.warnings)
}

/// Flies trails C to G from `dir` with `vehicle` (flexible and rigid) and returns the rows
/// of the seed paper's Table I beside the program's values.
pub fn table_rows(
    vehicle: &crate::vehicle::Vehicle,
    dir: Option<&std::path::Path>,
) -> Result<Vec<report::TableRow>> {
    use crate::units::{FT, FT_LBF};
    let mut rows = Vec::new();
    for (letter, t, layer, shear, bm) in report::TABLE_I {
        let name = format!("trail-{}.csv", letter.to_ascii_lowercase());
        let path = dir.map_or_else(|| PathBuf::from("profiles").join(&name), |d| d.join(&name));
        let p = match dir {
            Some(_) => wind::load_profile(&path)?,
            None => wind::shipped_profile(&name).expect("shipped")?,
        };
        let fly = |flexible: bool| {
            let mut o = crate::flight::FlightOptions::default();
            o.model.flexible = flexible;
            crate::flight::fly(vehicle, Some(&p), &o)
                .map_err(|e| Error::Run(format!("trail {letter}: {e}")))
        };
        let (mut flex, rigid) = (fly(true)?, fly(false)?);
        let stat = {
            let o = crate::decomposition::static_elastic_options(
                &crate::flight::FlightOptions::default(),
            );
            crate::flight::fly(vehicle, Some(&p), &o)
                .map_err(|e| Error::Run(format!("trail {letter}: static-elastic: {e}")))?
        };
        crate::decomposition::attach(&mut flex, &stat, &rigid)
            .map_err(|e| Error::Run(format!("trail {letter}: {e}")))?;
        let s = crate::summary::summarize(&flex, Some(&rigid));
        let d = flex.decomposition.as_ref().expect("attached");
        let paper = report::PAPER_ELASTIC_FIGURES
            .iter()
            .find(|x| x.0 == letter)
            .copied()
            .unwrap_or((letter, None, "-"));
        // the paper lists the peak of one sign (F and G: "about +-300,000 / +-500,000"):
        // compare the peak of the paper's sign, and show the other
        let signed = |sign: f64| {
            flex.samples.iter().fold(
                crate::summary::Peak {
                    value: 0.0,
                    time_s: 0.0,
                    altitude_m: 0.0,
                },
                |b, x| {
                    if x.bending_moment_n_m * sign > b.value * sign {
                        crate::summary::Peak {
                            value: x.bending_moment_n_m,
                            time_s: x.time_s,
                            altitude_m: x.altitude_m,
                        }
                    } else {
                        b
                    }
                },
            )
        };
        let (same_sign, opposite) = (signed(bm.signum()), signed(-bm.signum()));
        let l = wind::analysis::max_shear(&p, (layer.1 - layer.0) * FT).ok_or_else(|| {
            Error::Input(format!(
                "{}: thinner than the paper's layer",
                path.display()
            ))
        })?;
        rows.push(report::TableRow {
            trail: letter.into(),
            paper_time_s: t,
            paper_layer_ft: layer,
            paper_shear_per_s: shear,
            paper_bending_moment_ft_lb: bm,
            time_s: same_sign.time_s,
            altitude_ft: same_sign.altitude_m / FT,
            layer_ft: (l.bottom_m / FT, l.top_m / FT),
            shear_per_s: l.shear_per_s,
            bending_moment_ft_lb: same_sign.value / FT_LBF,
            opposite_bending_moment_ft_lb: opposite.value / FT_LBF,
            rigid_bending_moment_ft_lb: s
                .rigid_peak_bending_moment_n_m
                .map(|r| r.value / FT_LBF)
                .unwrap_or(0.0),
            dynamic_amplification: s.dynamic_amplification.unwrap_or(0.0),
            static_aeroelastic_factor: d.static_aeroelastic_factor,
            dynamic_amplification_factor: d.dynamic_amplification,
            dynamic_fraction_at_peak: if d.peak.parts.flexible_n_m != 0.0 {
                d.peak.parts.dynamic_increment_n_m / d.peak.parts.flexible_n_m
            } else {
                0.0
            },
            local_dynamic_amplification: paper
                .1
                .and_then(|t| d.local_dynamic_amplification(t, 1.0)),
            paper_elastic_figure: paper.2.into(),
        });
    }
    Ok(rows)
}

fn table(a: TableArgs) -> Result<()> {
    let v = load_vehicle(a.vehicle.as_deref())?;
    let rows = table_rows(&v, a.profiles.as_deref())?;
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&rows).expect("serializable")
        );
    } else {
        print!("{}", report::format_table(&rows));
    }
    Ok(())
}

/// Options of `lvwind batch`.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct BatchArgs {
    /// `merge`: combine the outputs of shards (or of disjoint batches).
    #[command(subcommand)]
    pub action: Option<BatchAction>,
    /// Profile files, or directories (every *.csv file directly inside).
    #[arg(required = true)]
    pub inputs: Vec<PathBuf>,
    /// Vehicle file (default: the embedded assets/booster.toml).
    #[arg(long)]
    pub vehicle: Option<PathBuf>,
    /// Also fly each profile with the rigid vehicle, for the dynamic amplification.
    #[arg(long)]
    pub rigid_compare: bool,
    /// Write and print the statistics of the peaks (stats.txt, stats.json, stats.rrd).
    #[arg(long)]
    pub stats: bool,
    /// Histogram bins of the statistics.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub bins: u32,
    /// Fly only shard I of N (0-based): the profiles at positions p with p mod N = I of the
    /// sorted list.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<crate::ensemble::Shard>,
    /// Worker threads (0: one per core); at most 256.
    #[arg(long, default_value_t = 0)]
    pub jobs: usize,
    /// Output directory: batch.csv, batch.json (shard.json, stats.*).
    #[arg(long, default_value = "out/batch")]
    pub out: PathBuf,
    /// How each flight is flown: wind mode, tolerances, sample rate, stops.
    /// How each profile file is read: its format and the pad elevation (as for `run`).
    #[command(flatten)]
    pub sounding: SoundingArgs,
    #[command(flatten)]
    pub flight: FlightArgs,
    /// Unit system of the printed statistics (the CSV and JSON files are SI).
    #[arg(long, value_enum, default_value_t = UnitSystem::Si)]
    pub units: UnitSystem,
}

/// The subcommands of `lvwind batch`.
#[derive(Debug, Subcommand)]
pub enum BatchAction {
    /// Combine the outputs of the shards of a batch into the files one run would write.
    Merge(MergeArgs),
}

/// Options of `lvwind batch merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Batch output directories (or their batch.csv files).
    #[arg(required = true)]
    pub inputs: Vec<PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "out/batch-merged")]
    pub out: PathBuf,
    /// Write and print the statistics.
    #[arg(long)]
    pub stats: bool,
    /// Histogram bins of the statistics.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub bins: u32,
    /// Unit system of the printed statistics.
    #[arg(long, value_enum, default_value_t = UnitSystem::Si)]
    pub units: UnitSystem,
}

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
    #[arg(long, value_enum, default_value_t = UnitSystem::Us)]
    pub units: UnitSystem,
}

fn batch(a: BatchArgs) -> Result<()> {
    use crate::ensemble::{self, output};
    if let Some(BatchAction::Merge(m)) = a.action {
        return batch_merge(m);
    }
    if !a.flight.wind_scale.is_finite() || !a.flight.azimuth.is_finite() {
        return Err(Error::Input(
            "--wind-scale and --azimuth must be finite".into(),
        ));
    }
    // bad options are exit code 2 before any flight, not a batch of failed rows
    crate::limits::check_flight_args(&a.flight)?;
    crate::limits::check_jobs(a.jobs)?;
    let f = &a.flight;
    let mut settings = std::collections::BTreeMap::new();
    for (k, v) in [
        ("wind_mode", format!("{:?}", f.wind_mode).to_lowercase()),
        ("azimuth_deg", f.azimuth.to_string()),
        ("wind_scale", f.wind_scale.to_string()),
        ("relative_tolerance", f.rtol.to_string()),
        ("absolute_tolerance", f.atol.to_string()),
        ("max_step_s", f.max_step.to_string()),
        ("sample_rate_hz", f.sample_rate.to_string()),
        ("time_limit_s", f.time_limit.to_string()),
        ("above_top", format!("{:?}", f.above_top).to_lowercase()),
        ("atmosphere", format!("{:?}", f.atmosphere).to_lowercase()),
    ] {
        settings.insert(k.to_string(), v);
    }
    // how the profiles were read, when not by default (a merge compares it too)
    let load = a.sounding.options();
    for (k, v) in [
        (
            "format",
            load.format.map(|x| format!("{x:?}").to_lowercase()),
        ),
        (
            "site_elevation_m",
            load.site_elevation_m.map(|x| x.to_string()),
        ),
        ("ramp_below_m", load.ramp_below_m.map(|x| x.to_string())),
    ] {
        if let Some(v) = v {
            settings.insert(k.to_string(), v);
        }
    }
    let all = ensemble::collect_profiles(&a.inputs)?;
    // the same file under two spellings, or two files with the same bytes: flown once
    let set = crate::provenance::dedupe_profiles(all);
    for note in &set.duplicates {
        eprintln!("lvwind: note: {note}");
    }
    let (all, hashes) = (set.paths, set.hashes);
    let profile_set_sha256 = crate::provenance::set_hash(&hashes);
    let total = all.len();
    let paths = match a.shard {
        Some(s) => s.select(all),
        None => all,
    };
    let vehicle = load_vehicle(a.vehicle.as_deref())?;
    let vehicle_sha256 = crate::input::sha256_hex(&match &a.vehicle {
        Some(p) => crate::input::read_bytes(p)
            .map_err(|e| Error::Input(format!("{}: {e}", p.display())))?,
        None => DEFAULT_VEHICLE_TOML.as_bytes().to_vec(),
    });
    let provenance = crate::provenance::Provenance {
        vehicle_sha256,
        profile_set_sha256,
        profiles_sha256: paths
            .iter()
            .filter_map(|p| {
                let k = ensemble::path_key(p);
                hashes.get(&k).map(|h| (k, h.clone()))
            })
            .collect(),
    };
    let header = output::BatchHeader {
        format: output::FORMAT.into(),
        vehicle: vehicle.name.clone(),
        rigid_compare: a.rigid_compare,
        settings: settings.clone(),
        provenance: Some(provenance),
    };
    // the batch's files are staged and swapped into place together
    let out_set = crate::output_set::OutputSet::begin(&a.out, &crate::output_set::BATCH_OUTPUTS)?;
    let bs = ensemble::BatchSettings {
        flight: flight_options(f, true),
        rigid: a.rigid_compare.then(|| flight_options(f, false)),
        description: settings,
        load,
    };
    let threads = ensemble::thread_count(a.jobs);
    let bar = if std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        let b = indicatif::ProgressBar::new(paths.len() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{elapsed_precise} [{bar:40}] {pos}/{len} flights, eta {eta}",
            )
            .expect("a valid template")
            .progress_chars("=> "),
        );
        b
    } else {
        indicatif::ProgressBar::hidden()
    };
    let start = std::time::Instant::now();
    let rows = ensemble::fly_all(&vehicle, &paths, &bs, a.jobs, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let took = start.elapsed().as_secs_f64();
    let shard = a.shard.map(|shard| output::ShardRecord {
        shard,
        total_profiles: total,
    });
    let o = ensemble::Outputs {
        dir: a.out.clone(),
        stats: a.stats,
        bins: a.bins as usize,
        units: a.units,
    };
    let staged = ensemble::Outputs {
        dir: out_set.dir().to_path_buf(),
        ..o.clone()
    };
    let text = ensemble::write_outputs(&header, &rows, shard, &staged)?;
    out_set.commit()?;
    let failed = rows.iter().filter(|r| !r.ok()).count();
    println!(
        "flew {} profiles{} in {took:.1} s on {threads} thread(s) ({:.1} flights/s); {failed} failed",
        rows.len(),
        a.shard
            .map(|s| format!(" (shard {s} of {total})"))
            .unwrap_or_default(),
        rows.len() as f64 / took.max(1e-9),
    );
    finish_batch(&o, text, &rows)
}

fn finish_batch(
    o: &crate::ensemble::Outputs,
    text: Option<String>,
    rows: &[crate::ensemble::FlightRow],
) -> Result<()> {
    if let Some(t) = text {
        print!("{t}");
        println!(
            "wrote {}, {}, {}, {} and {}",
            o.dir.join("batch.csv").display(),
            o.dir.join("batch.json").display(),
            o.dir.join("stats.txt").display(),
            o.dir.join("stats.json").display(),
            o.dir.join("stats.rrd").display()
        );
    } else {
        println!(
            "wrote {} and {}",
            o.dir.join("batch.csv").display(),
            o.dir.join("batch.json").display()
        );
    }
    match crate::ensemble::failures(rows) {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

fn batch_merge(m: MergeArgs) -> Result<()> {
    use crate::ensemble;
    let parts = m
        .inputs
        .iter()
        .map(|p| ensemble::output::read_batch(p))
        .collect::<Result<Vec<_>>>()?;
    let n = parts.len();
    let (header, rows) = crate::provenance::merge_checked(parts)?;
    let o = ensemble::Outputs {
        dir: m.out.clone(),
        stats: m.stats,
        bins: m.bins as usize,
        units: m.units,
    };
    let out_set = crate::output_set::OutputSet::begin(&m.out, &crate::output_set::BATCH_OUTPUTS)?;
    let staged = ensemble::Outputs {
        dir: out_set.dir().to_path_buf(),
        ..o.clone()
    };
    let text = ensemble::write_outputs(&header, &rows, None, &staged)?;
    out_set.commit()?;
    println!(
        "merged {n} batch output(s): {} flights, {} failed",
        rows.len(),
        rows.iter().filter(|r| !r.ok()).count()
    );
    finish_batch(&o, text, &rows)
}

fn synth(a: SynthArgs) -> Result<()> {
    use crate::synth::{self, SynthModel};
    let model = match &a.model {
        Some(p) => SynthModel::load(p).map_err(|e| Error::Input(e.to_string()))?,
        None => SynthModel::default_winter(),
    };
    if a.count == 0 {
        return Err(Error::Input("--count: give at least one profile".into()));
    }
    crate::limits::check_synth_count(a.count)?;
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
        wind::format::write_profile(&p.profile, &path, a.units)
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
