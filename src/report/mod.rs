//! Reports: the tables and JSON documents the commands print.
//!
//! Each report is a plain serializable structure built by a pure function (so a test or
//! another program can use it) and a text formatter in the chosen [`UnitSystem`](crate::units::UnitSystem).

mod atmosphere;
mod compare;
mod flight;
mod layers;
mod margins;
mod profile;
mod sounding;
mod stability;
mod sweep;
mod table;
mod vehicle;
mod warnings;

pub use atmosphere::{atmosphere_table, format_atmosphere};
pub use compare::{format_case_rows, format_case_warnings, format_two_plane_rows};
pub use flight::format_summary;
pub use layers::format_inspection;
pub use margins::{
    format_allowables_toml, format_margin_line, format_margins, format_verdict, margin_place,
    margin_text,
};
pub use profile::{
    compare_profiles, default_layers_m, format_comparison, format_profile_summary,
    summarize_profile, MaxShearEntry, ProfileSummary, RmsComparison, RmsRow,
};
pub use sounding::format_sounding_report;
pub use stability::{format_shortfall_groups, format_stability_report};
pub use sweep::format_sweep;
pub use table::format_table;
pub use vehicle::{format_vehicle, vehicle_rows, VehicleRow};
pub use warnings::format_warnings;
