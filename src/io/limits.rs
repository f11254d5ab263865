//! The limits of lvwind's inputs: every option and file has a bounded cost, so that no
//! input can make a command hang or exhaust memory. Each limit is an error naming the
//! option (exit code 2) and is stated in `--help` and in docs/guide/reliability.md. The limits of a
//! flight's options (`MAX_WIND_SCALE` to `MAX_SAMPLES`) are checked by the command line
//! before any flight, where the flags are.

use crate::{Error, Result};

/// Most worker threads of `lvwind batch --jobs`.
pub const MAX_JOBS: usize = 256;
/// Most profiles of one `lvwind synth --count`.
pub const MAX_SYNTH_COUNT: u64 = 1_000_000;
/// Most dispersed vehicles of one `lvwind batch --samples`.
pub const MAX_DISPERSED_SAMPLES: u64 = 1_000_000;
/// Most flights of one dispersed batch (profiles x samples with `--pairing cross`).
pub const MAX_DISPERSED_FLIGHTS: u64 = 10_000_000;
/// Most parameters of a dispersions file (each is checked at its extremes by preparing the
/// vehicle there, about 20 ms apiece).
pub const MAX_DISPERSED_PARAMETERS: usize = 200;
/// Most rows of `lvwind atmosphere` (top / step).
pub const MAX_ATMOSPHERE_ROWS: f64 = 100_000.0;
/// Highest output sample rate (Hz).
pub const MAX_SAMPLE_RATE_HZ: f64 = 10_000.0;
/// Longest flight (s) of `--time-limit`.
pub const MAX_TIME_LIMIT_S: f64 = 3_600.0;
/// Most output samples of one flight (`--sample-rate` x `--time-limit`): about 0.6 GB.
pub const MAX_SAMPLES: f64 = 1_000_000.0;
/// Range of `--max-step` (s).
pub const MAX_STEP_RANGE_S: (f64, f64) = (1e-6, 10.0);
/// Largest `--wind-scale` magnitude.
pub const MAX_WIND_SCALE: f64 = 100.0;
/// Largest gust amplitude |A| (m/s): about 490 ft/s, above any measured jet-stream speed.
pub const MAX_GUST_AMPLITUDE_M_S: f64 = 150.0;
/// Thinnest gust (m).
pub const MIN_GUST_THICKNESS_M: f64 = 10.0;
/// Default time-out of `--connect` and `--spawn` (s).
pub const DEFAULT_VIEWER_TIMEOUT_S: f64 = 30.0;
/// Longest `--viewer-timeout` (s).
pub const MAX_VIEWER_TIMEOUT_S: f64 = 3_600.0;

fn bad(m: String) -> Error {
    Error::Input(m)
}

/// Checks `--jobs` (0: one per core).
pub fn check_jobs(jobs: usize) -> Result<()> {
    if jobs > MAX_JOBS {
        return Err(bad(format!(
            "--jobs {jobs}: at most {MAX_JOBS} worker threads"
        )));
    }
    Ok(())
}

/// The pool of `jobs` worker threads (0: one per core) the parallel commands (batch,
/// sweep) fly on.
pub fn worker_pool(jobs: usize) -> Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| Error::Run(format!("cannot start the worker threads: {e}")))
}

/// Checks `--count` of `synth`.
pub fn check_synth_count(count: u64) -> Result<()> {
    if count == 0 || count > MAX_SYNTH_COUNT {
        return Err(bad(format!(
            "--count {count}: give 1 to {MAX_SYNTH_COUNT} profiles"
        )));
    }
    Ok(())
}

/// Checks the step and top of `atmosphere` (SI): at most [`MAX_ATMOSPHERE_ROWS`] rows.
pub fn check_atmosphere(step_m: f64, top_m: f64) -> Result<()> {
    if !(top_m.is_finite() && top_m >= 0.0) {
        return Err(bad(format!("--top {top_m} m: must be finite and >= 0")));
    }
    if top_m / step_m > MAX_ATMOSPHERE_ROWS {
        return Err(bad(format!(
            "--step: {step_m} m gives more than {MAX_ATMOSPHERE_ROWS:.0} rows up to {top_m} m; use a larger step"
        )));
    }
    Ok(())
}

/// Checks `--axial-accel` (SI): positive and finite.
pub fn check_axial_accel(a: Option<f64>) -> Result<()> {
    match a {
        Some(x) if !(x.is_finite() && x > 0.0) => Err(bad(format!(
            "--axial-accel {x}: must be a positive acceleration"
        ))),
        _ => Ok(()),
    }
}

/// Checks `--viewer-timeout` (s).
pub fn check_viewer_timeout(s: f64) -> Result<std::time::Duration> {
    if !(s > 0.0 && s <= MAX_VIEWER_TIMEOUT_S) {
        return Err(bad(format!(
            "--viewer-timeout {s}: must be within 0 (exclusive) to {MAX_VIEWER_TIMEOUT_S} s"
        )));
    }
    Ok(std::time::Duration::from_secs_f64(s))
}
