//! Studies: a flight flown with its reference flights and summarized, the one way every
//! command and test asks for a load case.
//!
//! A study flies the flight asked for and, with its references, the rigid comparison (the
//! elastic and slosh freedoms frozen) and the static-aeroelastic reference (the elastic
//! freedoms held in static equilibrium), and decomposes the load
//! ([`crate::analysis::decomposition`]). It then summarizes the flight
//! ([`crate::analysis::summary::summarize`]), names what the model cannot trust in it
//! ([`crate::analysis::trust::assess`]) and, when asked, inspects the shear layers of the profile and
//! the response to each ([`crate::analysis::layers::inspect`]) and judges the attitude loop along the
//! flight ([`crate::linear::margins::check_flight`]).
//!
//! [`study`] is used by `lvwind run`, by the seed paper's Table I ([`table`], trails C to G),
//! by the ensemble ([`ensemble`], one study per profile) and by the tests.

pub mod compare;
pub mod demo;
pub mod ensemble;
mod load_case;
pub mod table;

pub use load_case::{
    fly_decomposed, fly_with_references, rigid_options, static_elastic_options, study, References,
    Role, Study, StudyError, StudyOptions, CONTROL_MARGIN_INTERVAL_S,
};
pub use table::table_rows;
