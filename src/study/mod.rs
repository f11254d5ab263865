//! Studies: a flight flown with its reference flights and summarized, the one way every
//! command and test asks for a load case.
//!
//! A study flies the flight asked for and, with its references, the rigid comparison (the
//! elastic and slosh freedoms frozen) and the static-aeroelastic reference (the elastic
//! freedoms held in static equilibrium), and decomposes the load
//! ([`crate::analysis::decompose`]). It then summarizes the flight
//! ([`crate::analysis::summarize`]), names what the model cannot trust in it
//! ([`crate::analysis::assess`]) and, when asked, inspects the shear layers of the profile and
//! the response to each ([`crate::analysis::inspect`]) and judges the attitude loop along the
//! flight ([`crate::linear::check_flight`]).
//!
//! [`study`] is used by `lvwind run`, by the seed paper's Table I ([`table_rows`], trails C to G),
//! by the ensemble ([`ensemble`], one study per profile) and by the tests.

mod compare;
mod demo;
pub mod dispersion;
pub mod ensemble;
mod load_case;
pub mod sweep;
mod table;
mod verdict;

pub use compare::{
    apply_overrides, build_cases, case_rows, fly_cases, parse_case, Case, CaseResult, CaseRow,
    CaseSpec, CaseTwoPlane, CaseWarning, CaseWind, CaseWindMode, Lesson, DEFAULT_CASE_AZIMUTH_DEG,
};
pub use demo::{
    directional_shear_profile, directional_shear_wind, oscillation_about_running_mean, peak_abs,
    run_demo, smooth_jet, window, Demo, DemoRun, Figure, DEMOS, DIRECTIONAL_SHEAR_AZIMUTHS_DEG,
    DIRECTIONAL_SHEAR_LAYER_M, DIRECTIONAL_SHEAR_SPEED_M_S, SENSOR_GUST, SINUSOID_AMPLITUDE_M_S,
    SINUSOID_BAND_M, SLOSH_GUST, UNSTABLE_GYRO_STATION_M,
};
pub use dispersion::{
    partial_rank_correlation, rank_correlation, rank_parameters, Dispersions, Distribution,
    Parameter,
};
pub use load_case::{
    fly_decomposed, fly_with_references, rigid_options, static_elastic_options, study, References,
    Role, Study, StudyError, StudyOptions, CONTROL_MARGIN_INTERVAL_S,
};
pub use table::{table_rows, TableIEntry, TableRow, PAPER_ELASTIC_FIGURES, TABLE_I};
pub use verdict::{launch_verdict, Persistence, Verdict, VerdictError, VerdictOptions};
