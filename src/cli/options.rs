//! The option groups several subcommands share (each a `#[command(flatten)]` struct): how a
//! profile file is read, how a flight is flown, which vehicle and profile, where a recording
//! goes.

use clap::Args;
use lvwind::environment::AtmosphereModel;
use lvwind::flight::{AboveProfileTop, FlightOptions};
use lvwind::io::{
    MAX_SAMPLES, MAX_SAMPLE_RATE_HZ, MAX_STEP_RANGE_S, MAX_TIME_LIMIT_S, MAX_WIND_SCALE,
};
use lvwind::units::{Quantity, UnitSystem};
use lvwind::wind::io::{LoadOptions, SoundingFormat};
use lvwind::{Error, Result};
use std::path::PathBuf;

/// How a profile file is read: its format and the pad elevation.
#[derive(Debug, Clone, Default, Args)]
pub struct SoundingArgs {
    /// Format of the profile file (default: detected from its content).
    #[arg(long, value_parser = super::values::format())]
    pub format: Option<SoundingFormat>,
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
    pub fn options(&self) -> LoadOptions {
        LoadOptions {
            format: self.format,
            site_elevation_m: self.site_elevation,
            ramp_below_m: self.ramp_below,
        }
    }

    /// Whether any of these options was given.
    pub fn any(&self) -> bool {
        self.format.is_some() || self.site_elevation.is_some() || self.ramp_below.is_some()
    }
}

/// How the profile's vector wind becomes the in-plane wind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum WindModeArg {
    /// The vector magnitude as a tailwind (the seed paper's choice).
    Magnitude,
    /// The component along --azimuth, tailwind positive.
    Azimuth,
    /// The whole vector in both planes: the component along --azimuth in pitch, the
    /// crosswind (toward 90 degrees left of --azimuth) in yaw.
    Vector,
}

/// The options of a flight shared by `run`, `batch`, `compare` and `stability`.
#[derive(Debug, Clone, Args)]
pub struct FlightArgs {
    /// Wind mode: every profile lvwind reads carries the wind's direction, so that by
    /// default it flies the whole vector in both planes (`magnitude` is the seed paper's
    /// choice, which `lvwind table` keeps).
    #[arg(long, value_enum, default_value_t = WindModeArg::Vector)]
    pub wind_mode: WindModeArg,
    /// Flight azimuth for --wind-mode azimuth and vector (degrees from north; 90 = east).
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
    #[arg(long, value_parser = super::values::above_top(), default_value = "end")]
    pub above_top: AboveProfileTop,
    /// Atmosphere: US76, or the sounding's measured pressure and temperature (blended into
    /// US76 above its top).
    #[arg(long, value_parser = super::values::atmosphere(), default_value = "standard")]
    pub atmosphere: AtmosphereModel,
    /// Take the wind at the reference point's (CG's) altitude along the whole body, as the
    /// seed paper did, instead of each segment's own altitude (gust penetration, on by
    /// default: a gust front sweeps along the body from the nose to the tail).
    #[arg(long)]
    pub no_gust_penetration: bool,
}

fn bad(m: String) -> Error {
    Error::Input(m)
}

impl FlightArgs {
    /// The flight options these arguments give (the elastic freedoms free when `flexible`).
    pub fn options(&self, flexible: bool) -> FlightOptions {
        use lvwind::wind::WindMode;
        let mut o = FlightOptions::default();
        o.model.wind_mode = match self.wind_mode {
            WindModeArg::Magnitude => WindMode::Magnitude,
            WindModeArg::Azimuth => WindMode::Azimuth {
                azimuth_deg: self.azimuth,
            },
            WindModeArg::Vector => WindMode::Vector {
                azimuth_deg: self.azimuth,
            },
        };
        o.model.wind_scale = self.wind_scale;
        o.model.response = if flexible {
            lvwind::flight::Response::FLEXIBLE
        } else {
            lvwind::flight::Response::Rigid
        };
        o.relative_tolerance = self.rtol;
        o.absolute_tolerance = self.atol;
        o.max_step_s = self.max_step;
        o.sample_rate_hz = self.sample_rate;
        o.time_limit_s = self.time_limit;
        o.above_profile_top = self.above_top;
        o.model.atmosphere = self.atmosphere;
        o.model.gust_penetration = !self.no_gust_penetration;
        o
    }

    /// Checks that --wind-scale and --azimuth are finite.
    pub fn check_finite(&self) -> Result<()> {
        if !self.wind_scale.is_finite() || !self.azimuth.is_finite() {
            return Err(bad("--wind-scale and --azimuth must be finite".into()));
        }
        Ok(())
    }

    /// Checks the options before any flight: finite values within the limits of
    /// [`lvwind::io::limits`], so that a bad option is exit code 2 before anything is flown.
    pub fn check(&self) -> Result<()> {
        if !self.wind_scale.is_finite() || self.wind_scale.abs() > MAX_WIND_SCALE {
            return Err(bad(format!(
                "--wind-scale {}: must be finite, within -{MAX_WIND_SCALE} to {MAX_WIND_SCALE}",
                self.wind_scale
            )));
        }
        if !self.azimuth.is_finite() {
            return Err(bad(format!("--azimuth {}: must be finite", self.azimuth)));
        }
        check_fraction("--rtol", self.rtol)?;
        check_fraction("--atol", self.atol)?;
        let (lo, hi) = MAX_STEP_RANGE_S;
        if !(self.max_step >= lo && self.max_step <= hi) {
            return Err(bad(format!(
                "--max-step {}: must be within {lo:e} to {hi} s",
                self.max_step
            )));
        }
        self.check_sampling()
    }

    fn check_sampling(&self) -> Result<()> {
        let (rate, limit) = (self.sample_rate, self.time_limit);
        if !(rate > 0.0 && rate <= MAX_SAMPLE_RATE_HZ) {
            return Err(bad(format!(
                "--sample-rate {rate}: must be within 0 (exclusive) to {MAX_SAMPLE_RATE_HZ} Hz"
            )));
        }
        if !(limit > 0.0 && limit <= MAX_TIME_LIMIT_S) {
            return Err(bad(format!(
                "--time-limit {limit}: must be within 0 (exclusive) to {MAX_TIME_LIMIT_S} s"
            )));
        }
        let n = rate * limit;
        if n > MAX_SAMPLES {
            return Err(bad(format!(
                "--sample-rate {rate} x --time-limit {limit} = {n:.0} samples: at most {MAX_SAMPLES:.0} per flight"
            )));
        }
        Ok(())
    }
}

/// A tolerance: within 0 to 1 (exclusive).
fn check_fraction(flag: &str, x: f64) -> Result<()> {
    if !(x > 0.0 && x < 1.0) {
        return Err(bad(format!(
            "{flag} {x}: must be within 0 to 1 (exclusive)"
        )));
    }
    Ok(())
}

/// Which vehicle: `--vehicle`.
#[derive(Debug, Clone, Args)]
pub struct VehicleArg {
    /// Vehicle file (default: the embedded assets/booster.toml).
    #[arg(long)]
    pub vehicle: Option<PathBuf>,
}

impl VehicleArg {
    /// The vehicle of `--vehicle`, or the embedded default.
    pub fn load(&self) -> Result<lvwind::vehicle::Vehicle> {
        lvwind::vehicle::load_or_default(self.vehicle.as_deref())
    }
}

/// Which wind: `--profile` or `--calm`.
#[derive(Debug, Clone, Args)]
pub struct ProfileArg {
    /// Wind profile file (default: trail C, profiles/trail-c.csv, embedded in the program).
    #[arg(long)]
    pub profile: Option<PathBuf>,
    /// Fly in calm air (no profile).
    #[arg(long, conflicts_with = "profile")]
    pub calm: bool,
}

impl ProfileArg {
    /// The profile of `--profile` (a file or a shipped name; trail C without one), or None
    /// with `--calm`.
    pub fn load(&self) -> Result<Option<lvwind::wind::WindProfile>> {
        if self.calm {
            return Ok(None);
        }
        Ok(Some(lvwind::wind::load_profile_or_default(
            self.profile.as_deref(),
        )?))
    }
}

/// Where a recording goes besides its default file, and how its vehicle is drawn.
#[derive(Debug, Clone, Args)]
pub struct RecordingArgs {
    /// Write the Rerun recording here instead of OUT/<name>.rrd.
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
    /// Magnification of the bending deflection and slosh displacement in the vehicle views.
    #[arg(long, default_value_t = 20.0)]
    pub deflection_scale: f64,
}

impl RecordingArgs {
    /// Checks --deflection-scale and the URL of --connect.
    pub fn check(&self) -> Result<()> {
        if !(self.deflection_scale.is_finite() && self.deflection_scale >= 0.0) {
            return Err(Error::Input(format!(
                "--deflection-scale: {} must be finite and not negative",
                self.deflection_scale
            )));
        }
        if let Some(url) = &self.connect {
            lvwind::record::check_viewer_url(url)
                .map_err(|e| Error::Input(format!("--connect {e}")))?;
        }
        Ok(())
    }

    /// Where the recording of the output set `set` (for `--out` `out`) is written while the
    /// set is staged, and the path shown for it; None with --no-record. Without --save it is
    /// `default_name` in the set; a --save inside --out is part of the set and may not name
    /// one of its `other_files` (`whose` says whose, in the message); outside --out it is
    /// written where it is named.
    pub fn staged_paths(
        &self,
        set: &lvwind::io::OutputSet,
        out: &std::path::Path,
        default_name: &str,
        other_files: &[&str],
        whose: &str,
    ) -> Result<Option<(PathBuf, PathBuf)>> {
        if self.no_record {
            return Ok(None);
        }
        let Some(p) = &self.save else {
            return Ok(Some((set.dir().join(default_name), out.join(default_name))));
        };
        match set.name_inside(p) {
            Some(n) if other_files.contains(&n.as_str()) => Err(Error::Input(format!(
                "--save {}: would overwrite {whose} own {n}",
                p.display()
            ))),
            Some(n) => Ok(Some((set.dir().join(n), p.clone()))),
            None => Ok(Some((p.clone(), p.clone()))),
        }
    }
}

/// `values` (lengths in `units`) in metres, each positive; `what` names the option.
pub fn positive_lengths(values: &[f64], what: &str, units: UnitSystem) -> Result<Vec<f64>> {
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
