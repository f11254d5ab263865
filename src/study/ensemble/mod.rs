//! Ensembles: fly one vehicle through many wind profiles in parallel and summarize the
//! peak loads of each flight, one row per flight; statistics over the rows
//! ([`stats`]); the row files, shards and their merge ([`output`]).
//!
//! The vehicle is prepared once (its mass snapshots and beam modes) and shared by all the
//! flights; each flight is a [`crate::study::study`] with the same options (with its
//! references under `--rigid-compare`), its peaks and warnings a row. A flight that fails (an unreadable or malformed profile,
//! a diverging state, an integration that cannot meet its tolerance, even a panic) gives a
//! row with the reason, and the others go on.
//!
//! # Order and determinism
//!
//! The profiles are sorted by their path as text (as given on the command line, joined
//! with the file names of the directories given), and the rows are in that order whatever
//! the number of threads. Shard I of N (0-based) is the profiles at positions p with
//! p mod N = I of that sorted list: each shard is a deterministic slice, and the union of
//! the N shards is the whole list. Numbers in `batch.csv` and `batch.json` are written with
//! the shortest decimal that reads back as the same `f64`, so a merge of shards reads back
//! exactly the values a single run holds and writes the same bytes.

pub mod confidence;
pub mod dispersed;
mod fly;
pub mod merge;
pub mod output;
pub mod provenance;
mod rows;
pub mod sensitivity;
pub mod stats;

pub use dispersed::{fly_dispersed, DispersedBatch, Pairing};
pub use fly::{fly_profile, BatchSettings};
pub use rows::{month_of, month_of_name, path_key, FlightPeaks, FlightRow, Shard, TwoPlanePeaks};

use crate::vehicle::Vehicle;
use crate::{Error, Result};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// The profile files of `inputs` ([`collect_profiles_noting`] without its notes).
pub fn collect_profiles(inputs: &[PathBuf]) -> Result<Vec<PathBuf>> {
    collect_profiles_noting(inputs).map(|(p, _)| p)
}

/// Whether the file at `path` is a sounding lvwind reads: a `*.csv` file (lvwind CSV), or a
/// file whose first bytes are a Wyoming TEXT:LIST or ARM netCDF sounding
/// ([`crate::wind::io::detect_format`]), whatever its name. A file that cannot be opened
/// counts as one (its flight then fails with the reason).
pub fn looks_like_a_sounding(path: &Path) -> bool {
    use std::io::Read as _;
    if path
        .extension()
        .is_some_and(|x| x.eq_ignore_ascii_case("csv"))
    {
        return true;
    }
    let Ok(f) = std::fs::File::open(path) else {
        return true;
    };
    let mut head = Vec::with_capacity(8192);
    if f.take(8192).read_to_end(&mut head).is_err() {
        return true;
    }
    !matches!(
        crate::wind::io::detect_format(&head),
        crate::wind::io::SoundingFormat::Csv
    )
}

/// The profile files of `inputs`, with a note for each file left out: each file as given
/// and every regular file directly in each directory that is a sounding
/// ([`looks_like_a_sounding`]: lvwind CSV by its name, Wyoming and ARM by their content);
/// sorted by their path as text, without duplicates. A file that is not a sounding (a
/// README.md caught by a glob) is skipped with a note naming it.
///
/// A path that names nothing (and no shipped profile), a directory that cannot be listed or
/// holds no sounding, or no profile at all, is an input error.
pub fn collect_profiles_noting(inputs: &[PathBuf]) -> Result<(Vec<PathBuf>, Vec<String>)> {
    let mut out = Vec::new();
    let mut notes = Vec::new();
    let skipped = |p: &Path| {
        format!(
            "{}: skipped, not a sounding (lvwind CSV by its .csv name, Wyoming TEXT:LIST or ARM netCDF by its content)",
            p.display()
        )
    };
    for input in inputs {
        if input.is_dir() {
            let entries = std::fs::read_dir(input).map_err(|e| {
                Error::Input(format!(
                    "{}: cannot list the directory: {e}",
                    input.display()
                ))
            })?;
            let mut n = 0;
            let mut names = Vec::new();
            for entry in entries {
                let entry = entry.map_err(|e| {
                    Error::Input(format!(
                        "{}: cannot list the directory: {e}",
                        input.display()
                    ))
                })?;
                names.push(input.join(entry.file_name()));
            }
            names.sort();
            for path in names {
                if !path.is_file() {
                    continue;
                }
                if looks_like_a_sounding(&path) {
                    out.push(path);
                    n += 1;
                } else {
                    notes.push(skipped(&path));
                }
            }
            if n == 0 {
                return Err(Error::Input(format!(
                    "{}: the directory holds no sounding (no *.csv profile, Wyoming or ARM file)",
                    input.display()
                )));
            }
        } else if std::fs::symlink_metadata(input).is_err()
            && crate::wind::io::shipped_by_name(input).is_none()
        {
            // a path that names nothing is a mistake in the command, not a failed flight
            return Err(Error::Input(format!(
                "{}: no such file or directory (nor a shipped profile: {})",
                input.display(),
                crate::wind::io::shipped_names()
            )));
        } else if input.is_file() && !looks_like_a_sounding(input) {
            notes.push(skipped(input));
        } else {
            out.push(input.clone());
        }
    }
    if out.is_empty() {
        return Err(Error::Input(if notes.is_empty() {
            "no profiles given".into()
        } else {
            format!("no profiles given: {}", notes.join("; "))
        }));
    }
    let mut keyed: Vec<(String, PathBuf)> = out.into_iter().map(|p| (path_key(&p), p)).collect();
    keyed.sort_by(|a, b| a.0.cmp(&b.0));
    keyed.dedup_by(|a, b| a.0 == b.0);
    Ok((keyed.into_iter().map(|(_, p)| p).collect(), notes))
}

/// Flies every profile of `paths` in parallel on `jobs` threads (0: one per core) and
/// returns the rows in the order of `paths`. `progress` is told of each finished flight.
pub fn fly_all(
    vehicle: &Vehicle,
    paths: &[PathBuf],
    settings: &BatchSettings,
    jobs: usize,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<FlightRow>> {
    let pool = crate::io::worker_pool(jobs)?;
    Ok(pool.install(|| {
        paths
            .par_iter()
            .map(|p| {
                let row = fly_profile(vehicle, p, settings);
                progress();
                row
            })
            .collect()
    }))
}

/// The number of threads `fly_all` uses for `jobs`.
pub fn thread_count(jobs: usize) -> usize {
    if jobs > 0 {
        jobs
    } else {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    }
}

/// What to write after the flights of a batch (or a merge).
#[derive(Debug, Clone)]
pub struct Outputs {
    /// The output directory.
    pub dir: PathBuf,
    /// Write `stats.txt`, `stats.json` and `stats.rrd`.
    pub stats: bool,
    /// Histogram bins.
    pub bins: usize,
    /// Units of `stats.txt` (and of the recording).
    pub units: crate::units::UnitSystem,
}

/// Writes the batch files and, when asked, the statistics into `o.dir` (removing the
/// statistics files of an earlier run otherwise); returns the statistics text.
pub fn write_outputs(
    header: &output::BatchHeader,
    rows: &[FlightRow],
    shard: Option<output::ShardRecord>,
    o: &Outputs,
) -> Result<Option<String>> {
    output::write_batch(&o.dir, header, rows, shard)?;
    let names = ["stats.txt", "stats.json", "stats.rrd"];
    if !o.stats {
        for n in names {
            let p = o.dir.join(n);
            if p.exists() {
                std::fs::remove_file(&p).map_err(|e| {
                    Error::Run(format!("{}: cannot remove a stale file: {e}", p.display()))
                })?;
            }
        }
        return Ok(None);
    }
    let s = stats::batch_stats(rows, o.bins, &header.parameter_keys());
    let text = stats::format_stats(&s, o.units);
    let write = |name: &str, bytes: &[u8]| {
        let p = o.dir.join(name);
        crate::io::write_atomic(&p, bytes)
            .map_err(|e| Error::Run(format!("{}: cannot write: {e}", p.display())))
    };
    write(names[0], text.as_bytes())?;
    write(names[1], stats::stats_json(&s).as_bytes())?;
    stats::write_recording(&s, o.units, &o.dir.join(names[2])).map_err(Error::Run)?;
    Ok(Some(text))
}

/// The error that names the failed and untrusted flights of `rows` (at most 20 by name),
/// if any.
pub fn failures(rows: &[FlightRow]) -> Option<Error> {
    let untrusted: Vec<&FlightRow> = rows.iter().filter(|r| r.untrusted).collect();
    if rows.iter().all(|r| r.ok()) && !untrusted.is_empty() {
        let mut m = format!(
            "{} of {} flights are untrusted (see batch.csv):",
            untrusted.len(),
            rows.len()
        );
        for r in untrusted.iter().take(20) {
            m.push_str(&format!("\n  {}: {}", r.profile, r.warnings.join("; ")));
        }
        return Some(Error::Run(m));
    }
    let failed: Vec<&FlightRow> = rows.iter().filter(|r| !r.ok()).collect();
    if failed.is_empty() {
        return None;
    }
    let mut m = format!("{} of {} flights failed:", failed.len(), rows.len());
    for r in failed.iter().take(20) {
        let why = r.result.as_ref().err().map_or("", |s| s.as_str());
        m.push_str(&format!("\n  {}: {why}", r.profile));
    }
    if failed.len() > 20 {
        m.push_str(&format!(
            "\n  and {} more (see batch.csv)",
            failed.len() - 20
        ));
    }
    if !untrusted.is_empty() {
        m.push_str(&format!(
            "\n  and {} flight(s) the model cannot trust (status untrusted in batch.csv)",
            untrusted.len()
        ));
    }
    Some(Error::Run(m))
}
