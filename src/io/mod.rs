//! File plumbing: atomic writes, whole output sets, safe reading of input files, and the
//! limits every input is checked against.

mod atomic;
mod input;
mod limits;
mod output_set;

pub use atomic::{temporary_sibling, write_atomic, write_atomic_with};
pub use input::{
    decode_text, one_line, read_bytes, read_text, sha256_hex, shorten, toml_error_line,
    ReadProblem, MAX_ECHO_CHARS, MAX_INPUT_BYTES,
};
pub use limits::{
    check_atmosphere, check_axial_accel, check_jobs, check_synth_count, check_viewer_timeout,
    worker_pool, DEFAULT_VIEWER_TIMEOUT_S, MAX_ATMOSPHERE_ROWS, MAX_DISPERSED_FLIGHTS,
    MAX_DISPERSED_PARAMETERS, MAX_DISPERSED_SAMPLES, MAX_GUST_AMPLITUDE_M_S, MAX_JOBS, MAX_SAMPLES,
    MAX_SAMPLE_RATE_HZ, MAX_STEP_RANGE_S, MAX_SYNTH_COUNT, MAX_TIME_LIMIT_S, MAX_VIEWER_TIMEOUT_S,
    MAX_WIND_SCALE, MIN_GUST_THICKNESS_M,
};
pub use output_set::{
    cleanup_now, create_dir_all_guarded, create_registered, install_signal_cleanup,
    register_temporary, unregister_temporary, OutputLock, OutputSet, BATCH_OUTPUTS, RUN_OUTPUTS,
};
