//! What a flight's samples say: the summary of peaks, the static/dynamic decomposition, the
//! trust checks and the shear-layer inspection.

pub mod decomposition;
pub mod layers;
pub mod peak;
pub mod summary;
pub mod trust;
