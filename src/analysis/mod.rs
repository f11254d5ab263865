//! What a flight's samples say: the summary of peaks, the static/dynamic decomposition, the
//! trust checks and the shear-layer inspection.

mod decomposition;
mod layers;
mod margins;
mod peak;
mod summary;
mod trust;

pub use decomposition::{
    band_edges, decompose, envelope, Band, Decomposition, IncrementBasis, Parts, PeakParts,
    QUASI_STATIC_EDGE_HZ,
};
pub use layers::{
    at_time, band_window, dominant_frequency_hz, inspect, significant_layers, time_at_altitude,
    IncrementReference, Layer, LayerInspection, LayerOptions, LayerResponse,
};
pub use margins::{
    design_allowables, line_loads, load_envelopes, margin_of_safety, margins_along_body,
    persistence_increment, q_alpha_of, statistical_increment, structural_margins, FlightMargins,
    Indicator, LoadEnvelopes, LoadIncrement, MarginPoint, SectionMargin, INDICATORS,
    STATISTICAL_PERSISTENCE_FRACTION,
};
pub use peak::{peak_by, peak_of, Peak};
pub use summary::{
    summarize, summarize_two_plane, timeseries_csv, write_outputs, FlightSummary, ResultantPeak,
    TwoPlaneSummary, MODE_DISPLACEMENT_AGREEMENT,
};
pub use trust::{
    assess, exit_status, gimbal_rate_rad_s, untrusted, window_amplitudes, FlightWarning,
    TrustCriteria, WarningKind, NOT_A_LOAD_CASE,
};
