//! `lvwind sweep`: a 1-cosine gust swept over half-wavelengths and altitudes
//! ([`lvwind::study::sweep`]), the worst load and dynamic increment, a table, JSON and a
//! heat map.

use super::options::{FlightArgs, ProfileArg, VehicleArg};
use clap::Args;
use lvwind::study::sweep::{self, SweepOptions};
use lvwind::units::{Quantity, UnitSystem};
use lvwind::{Error, Result};
use std::path::PathBuf;

/// Options of `lvwind sweep`.
#[derive(Debug, Args)]
#[command(mut_arg("profile", |a| a.help("Wind profile the gusts are added to (default: trail C, embedded in the program)")))]
pub struct SweepArgs {
    /// Which vehicle.
    #[command(flatten)]
    pub vehicle: VehicleArg,
    /// Which wind.
    #[command(flatten)]
    pub wind: ProfileArg,
    /// Gust amplitude (m/s, or ft/s with --units us): by default the 9 m/s of the Apollo
    /// and Space Shuttle discrete-gust criterion (NASA-HDBK-1001).
    #[arg(long, allow_hyphen_values = true)]
    pub amplitude: Option<f64>,
    /// Half-wavelengths H (m, or ft), comma-separated; the gust's whole thickness is 2H
    /// (default 15,20,30,40,50,60,80,100,150,200,300,400,600 m).
    #[arg(long, value_delimiter = ',')]
    pub half_wavelengths: Vec<f64>,
    /// Altitudes of the gust's centre (m, or ft), comma-separated (default 1 to 16 km every
    /// kilometre).
    #[arg(long, value_delimiter = ',')]
    pub altitudes: Vec<f64>,
    /// Cycles of the gust: 1 the discrete 1-cosine gust; 2 to 20 a train of that many end to
    /// end (a sustained sinusoid of wavelength 2H), to find the resonant wavelength.
    #[arg(long, default_value_t = 1)]
    pub cycles: u32,
    /// Worker threads (0: one per core); at most 256.
    #[arg(long, default_value_t = 0)]
    pub jobs: usize,
    /// How each flight is flown: wind mode, tolerances, stops.
    #[command(flatten)]
    pub flight: FlightArgs,
    /// Unit system of the options, the table and the recording (sweep.json is SI).
    #[arg(long, value_parser = super::values::units(), default_value = "si")]
    pub units: UnitSystem,
    /// Output directory: sweep.json, sweep.rrd.
    #[arg(long, default_value_os_t = super::default_out(""))]
    pub out: PathBuf,
    /// Print the sweep as JSON instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Do not write sweep.rrd.
    #[arg(long)]
    pub no_record: bool,
}

/// The names `lvwind sweep` owns in its `--out`.
const SWEEP_OUTPUTS: [&str; 2] = ["sweep.json", "sweep.rrd"];

/// Runs `lvwind sweep`: flies the gusts, writes `OUT/sweep.json` and `OUT/sweep.rrd`, and
/// prints the table (or the JSON).
pub fn sweep(a: SweepArgs) -> Result<()> {
    a.flight.check_finite()?;
    a.flight.check()?;
    lvwind::io::check_jobs(a.jobs)?;
    let v = a.vehicle.load()?;
    let profile = a.wind.load()?;
    let len = |x: f64| a.units.to_si(Quantity::Length, x);
    let o = SweepOptions {
        amplitude_m_s: a.amplitude.map_or(sweep::DESIGN_GUST_AMPLITUDE_M_S, |x| {
            a.units.to_si(Quantity::Speed, x)
        }),
        half_wavelengths_m: if a.half_wavelengths.is_empty() {
            sweep::DEFAULT_HALF_WAVELENGTHS_M.to_vec()
        } else {
            a.half_wavelengths.iter().map(|x| len(*x)).collect()
        },
        altitudes_m: if a.altitudes.is_empty() {
            sweep::default_altitudes_m()
        } else {
            a.altitudes.iter().map(|x| len(*x)).collect()
        },
        cycles: a.cycles,
        pad_s: lvwind::analysis::LayerOptions::default().pad_s,
        flight: a.flight.options(true),
    };
    let s = sweep::sweep(&v, profile.as_ref(), &o, a.jobs, &|| {})?;
    let table = lvwind::report::format_sweep(&s, a.units);
    let set = lvwind::io::OutputSet::begin(&a.out, &SWEEP_OUTPUTS)?;
    let mut json = serde_json::to_string_pretty(&s).map_err(|e| Error::Run(e.to_string()))?;
    json.push('\n');
    let p = set.dir().join("sweep.json");
    lvwind::io::write_atomic(&p, json.as_bytes())
        .map_err(|e| Error::Run(format!("{}: cannot write: {e}", p.display())))?;
    if !a.no_record {
        lvwind::record::save_sweep_recording(&set.dir().join("sweep.rrd"), &s, a.units, &table)
            .map_err(|e| Error::Run(set.shown(&e.to_string())))?;
    }
    set.commit()?;
    if a.json {
        print!("{json}");
    } else {
        print!("{table}");
        println!(
            "wrote {}{}",
            a.out.join("sweep.json").display(),
            if a.no_record {
                String::new()
            } else {
                format!(" and {}", a.out.join("sweep.rrd").display())
            }
        );
    }
    Ok(())
}
