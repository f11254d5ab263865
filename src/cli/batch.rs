//! `lvwind batch` and `lvwind batch merge`: many profiles flown in parallel, one row of peak
//! loads per flight, statistics, shards and their merge ([`lvwind::study::ensemble`]).

use super::options::{FlightArgs, SoundingArgs, VehicleArg};
use clap::{Args, Subcommand};
use lvwind::io::{OutputSet, BATCH_OUTPUTS};
use lvwind::study::ensemble::{self, output, DispersedBatch, FlightRow, Outputs, Pairing};
use lvwind::units::UnitSystem;
use lvwind::wind::io::LoadOptions;
use lvwind::{Error, Result};
use std::collections::BTreeMap;
use std::path::PathBuf;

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
    /// Which vehicle.
    #[command(flatten)]
    pub vehicle: VehicleArg,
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
    pub shard: Option<ensemble::Shard>,
    /// Worker threads (0: one per core); at most 256.
    #[arg(long, default_value_t = 0)]
    pub jobs: usize,
    /// Output directory: batch.csv, batch.json (shard.json, stats.*).
    #[arg(long, default_value_os_t = super::default_out("batch"))]
    pub out: PathBuf,
    /// How each profile file is read: its format and the pad elevation (as for `run`).
    #[command(flatten)]
    pub sounding: SoundingArgs,
    /// How each flight is flown: wind mode, tolerances, sample rate, stops.
    #[command(flatten)]
    pub flight: FlightArgs,
    /// Unit system of the printed statistics (the CSV and JSON files are SI).
    #[arg(long, value_parser = super::values::units(), default_value = "si")]
    pub units: UnitSystem,
    /// Vehicle dispersions (TOML): fly a dispersed vehicle, drawn from this file, in each
    /// flight, and rank the parameters by how they drive the peaks (with --stats).
    #[arg(long, value_name = "FILE")]
    pub dispersions: Option<PathBuf>,
    /// The number of dispersed vehicles (default with --pairing one-to-one: one per
    /// profile).
    /// At most 1,000,000, and 10,000,000 flights in one batch.
    #[arg(long, requires = "dispersions")]
    pub samples: Option<u64>,
    /// The seed of the dispersed vehicles' draws.
    #[arg(long, requires = "dispersions", default_value_t = 1)]
    pub seed: u64,
    /// How the dispersed vehicles meet the profiles: every sample against every profile
    /// (cross), or sample j with the j-th profile of the sorted list (one-to-one).
    #[arg(long, requires = "dispersions", value_parser = super::values::pairing(), default_value = "cross")]
    pub pairing: Pairing,
    /// Also compute each dispersed vehicle's flexible-loop gain margin (calm air, lift-off
    /// and every 10 s, as `lvwind stability --calm`).
    #[arg(long, requires = "dispersions")]
    pub loop_margins: bool,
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
    #[arg(long, default_value_os_t = super::default_out("batch-merged"))]
    pub out: PathBuf,
    /// Write and print the statistics.
    #[arg(long)]
    pub stats: bool,
    /// Histogram bins of the statistics.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub bins: u32,
    /// Unit system of the printed statistics.
    #[arg(long, value_parser = super::values::units(), default_value = "si")]
    pub units: UnitSystem,
}

/// The settings of the batch in words (written into batch.json and compared by a merge):
/// the flight options, and how the profiles were read when not by default.
fn settings_in_words(f: &FlightArgs, load: &LoadOptions) -> BTreeMap<String, String> {
    let lower = |x: String| x.to_lowercase();
    let flight = [
        ("wind_mode", lower(format!("{:?}", f.wind_mode))),
        ("azimuth_deg", f.azimuth.to_string()),
        ("wind_scale", f.wind_scale.to_string()),
        ("relative_tolerance", f.rtol.to_string()),
        ("absolute_tolerance", f.atol.to_string()),
        ("max_step_s", f.max_step.to_string()),
        ("sample_rate_hz", f.sample_rate.to_string()),
        ("time_limit_s", f.time_limit.to_string()),
        ("above_top", lower(format!("{:?}", f.above_top))),
        ("atmosphere", lower(format!("{:?}", f.atmosphere))),
        ("gust_penetration", (!f.no_gust_penetration).to_string()),
    ];
    let reading = [
        ("format", load.format.map(|x| lower(format!("{x:?}")))),
        (
            "site_elevation_m",
            load.site_elevation_m.map(|x| x.to_string()),
        ),
        ("ramp_below_m", load.ramp_below_m.map(|x| x.to_string())),
    ];
    let mut settings: BTreeMap<String, String> = flight
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect();
    for (k, v) in reading {
        if let Some(v) = v {
            settings.insert(k.to_string(), v);
        }
    }
    settings
}

/// The provenance of the flights of `paths`: the hashes of the vehicle file (or the
/// embedded default), of the whole profile set and of each profile flown.
fn provenance(
    vehicle: &VehicleArg,
    paths: &[PathBuf],
    hashes: &BTreeMap<String, String>,
) -> Result<lvwind::study::ensemble::provenance::Provenance> {
    let vehicle_sha256 = lvwind::io::sha256_hex(&match &vehicle.vehicle {
        Some(p) => {
            lvwind::io::read_bytes(p).map_err(|e| Error::Input(format!("{}: {e}", p.display())))?
        }
        None => lvwind::vehicle::DEFAULT_BOOSTER_TOML.as_bytes().to_vec(),
    });
    Ok(lvwind::study::ensemble::provenance::Provenance {
        vehicle_sha256,
        profile_set_sha256: lvwind::study::ensemble::provenance::set_hash(hashes),
        profiles_sha256: paths
            .iter()
            .filter_map(|p| {
                let k = ensemble::path_key(p);
                hashes.get(&k).map(|h| (k, h.clone()))
            })
            .collect(),
    })
}

/// The dispersed batch of `--dispersions` (its file read and validated against the
/// vehicle) and its record for `batch.json`, over `profiles` profiles; None without it.
fn dispersed_batch(
    a: &BatchArgs,
    profiles: usize,
) -> Result<Option<(DispersedBatch, output::DispersionRecord)>> {
    let Some(path) = &a.dispersions else {
        return Ok(None);
    };
    let bytes = lvwind::io::read_bytes(path)
        .map_err(|e| Error::Input(format!("{}: cannot read: {e}", path.display())))?;
    let text = String::from_utf8(bytes.clone())
        .map_err(|_| Error::Input(format!("{}: not UTF-8 text", path.display())))?;
    let (vehicle_text, vehicle_file) = match &a.vehicle.vehicle {
        Some(p) => (
            lvwind::io::read_text(p).map_err(|e| Error::Input(format!("{}: {e}", p.display())))?,
            p.display().to_string(),
        ),
        None => (
            lvwind::vehicle::DEFAULT_BOOSTER_TOML.to_string(),
            "assets/booster.toml (embedded)".to_string(),
        ),
    };
    let dispersions = lvwind::study::Dispersions::parse(
        &text,
        &path.display().to_string(),
        &vehicle_text,
        &vehicle_file,
    )?;
    let samples = match (a.samples, a.pairing) {
        (Some(n), _) => n,
        (None, Pairing::OneToOne) => profiles as u64,
        (None, Pairing::Cross) => {
            return Err(Error::Input(
                "--dispersions with --pairing cross: give the number of dispersed vehicles, --samples N".into(),
            ))
        }
    };
    let batch = DispersedBatch {
        dispersions,
        seed: a.seed,
        samples,
        pairing: a.pairing,
        loop_margins: a.loop_margins,
    };
    let name = path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into(),
    );
    let record = batch.record(&name, &bytes);
    Ok(Some((batch, record)))
}

/// A progress bar of `n` flights on a terminal, hidden otherwise.
fn progress_bar(n: usize) -> indicatif::ProgressBar {
    if !std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        return indicatif::ProgressBar::hidden();
    }
    let b = indicatif::ProgressBar::new(n as u64);
    b.set_style(
        indicatif::ProgressStyle::with_template(
            "{elapsed_precise} [{bar:40}] {pos}/{len} flights, eta {eta}",
        )
        .expect("a valid template")
        .progress_chars("=> "),
    );
    b
}

/// Runs `lvwind batch` (or its `merge`): flies the profiles, writes the batch's files and
/// prints what it did; an error names the failed and untrusted flights.
pub fn batch(a: BatchArgs) -> Result<()> {
    if let Some(BatchAction::Merge(m)) = a.action {
        return merge(m);
    }
    // bad options are exit code 2 before any flight, not a batch of failed rows
    a.flight.check_finite()?;
    a.flight.check()?;
    lvwind::io::check_jobs(a.jobs)?;
    let load = a.sounding.options();
    let settings = settings_in_words(&a.flight, &load);
    let (all, notes) = ensemble::collect_profiles_noting(&a.inputs)?;
    for n in &notes {
        eprintln!("note: {n}");
    }
    // the same file under two spellings, or two files with the same bytes: flown once
    let set = lvwind::study::ensemble::provenance::dedupe_profiles(all);
    for note in &set.duplicates {
        eprintln!("lvwind: note: {note}");
    }
    let (all, hashes) = (set.paths, set.hashes);
    let vehicle = a.vehicle.load()?;
    let dispersed = dispersed_batch(&a, all.len())?;
    // the flights of the whole batch, then this shard's
    let flights: Vec<(PathBuf, Option<u64>)> = match &dispersed {
        Some((d, _)) => d
            .flights(&all)?
            .into_iter()
            .map(|(p, j)| (p, Some(j)))
            .collect(),
        None => all.into_iter().map(|p| (p, None)).collect(),
    };
    let total = flights.len();
    let flights = match a.shard {
        Some(s) => s.select(flights),
        None => flights,
    };
    let mut paths: Vec<PathBuf> = flights.iter().map(|f| f.0.clone()).collect();
    paths.dedup();
    let header = output::BatchHeader {
        format: output::FORMAT.into(),
        vehicle: vehicle.name.clone(),
        rigid_compare: a.rigid_compare,
        settings: settings.clone(),
        provenance: Some(provenance(&a.vehicle, &paths, &hashes)?),
        dispersion: dispersed.as_ref().map(|(_, r)| r.clone()),
        two_plane: a.flight.options(true).model.wind_mode.is_two_plane(),
    };
    // the batch's files are staged and swapped into place together
    let out_set = OutputSet::begin(&a.out, &BATCH_OUTPUTS)?;
    let bs = ensemble::BatchSettings {
        flight: a.flight.options(true),
        rigid_compare: a.rigid_compare,
        description: settings,
        load,
    };
    let threads = ensemble::thread_count(a.jobs);
    let bar = progress_bar(flights.len());
    let start = std::time::Instant::now();
    let rows = match &dispersed {
        Some((d, _)) => {
            let pairs: Vec<(PathBuf, u64)> = flights
                .iter()
                .map(|(p, j)| (p.clone(), j.expect("a dispersed flight has a sample")))
                .collect();
            ensemble::fly_dispersed(d, &pairs, &bs, a.jobs, &|| bar.inc(1))?
        }
        None => ensemble::fly_all(&vehicle, &paths, &bs, a.jobs, &|| bar.inc(1))?,
    };
    bar.finish_and_clear();
    let took = start.elapsed().as_secs_f64();
    let shard = a.shard.map(|shard| output::ShardRecord {
        shard,
        total_flights: total,
    });
    let o = outputs(a.out.clone(), a.stats, a.bins, a.units);
    let text = write_staged(&out_set, &o, &header, &rows, shard)?;
    out_set.commit()?;
    let failed = rows.iter().filter(|r| !r.ok()).count();
    println!(
        "flew {} {}{} in {took:.1} s on {threads} thread(s) ({:.1} flights/s); {failed} failed",
        rows.len(),
        match &dispersed {
            Some((d, _)) => format!(
                "dispersed flights ({} pairing, {} sample(s), seed {})",
                d.pairing.name(),
                d.samples,
                d.seed
            ),
            None => "profiles".into(),
        },
        a.shard
            .map(|s| format!(" (shard {s} of {total})"))
            .unwrap_or_default(),
        rows.len() as f64 / took.max(1e-9),
    );
    finish(&o, text, &rows)
}

fn outputs(dir: PathBuf, stats: bool, bins: u32, units: UnitSystem) -> Outputs {
    Outputs {
        dir,
        stats,
        bins: bins as usize,
        units,
    }
}

/// Writes the files of `o` into the staged directory of `set`; returns the statistics text.
fn write_staged(
    set: &OutputSet,
    o: &Outputs,
    header: &output::BatchHeader,
    rows: &[FlightRow],
    shard: Option<output::ShardRecord>,
) -> Result<Option<String>> {
    let staged = Outputs {
        dir: set.dir().to_path_buf(),
        ..o.clone()
    };
    ensemble::write_outputs(header, rows, shard, &staged)
}

/// Prints the statistics and the files written; the error of the failed flights, if any.
fn finish(o: &Outputs, text: Option<String>, rows: &[FlightRow]) -> Result<()> {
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
    match ensemble::failures(rows) {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

/// Runs `lvwind batch merge`: combines the outputs of shards into the files one run writes.
fn merge(m: MergeArgs) -> Result<()> {
    let parts = m
        .inputs
        .iter()
        .map(|p| output::read_batch(p))
        .collect::<Result<Vec<_>>>()?;
    let n = parts.len();
    let (header, rows) = lvwind::study::ensemble::merge::merge_checked(parts)?;
    let o = outputs(m.out.clone(), m.stats, m.bins, m.units);
    let out_set = OutputSet::begin(&m.out, &BATCH_OUTPUTS)?;
    let text = write_staged(&out_set, &o, &header, &rows, None)?;
    out_set.commit()?;
    println!(
        "merged {n} batch output(s): {} flights, {} failed",
        rows.len(),
        rows.iter().filter(|r| !r.ok()).count()
    );
    finish(&o, text, &rows)
}
