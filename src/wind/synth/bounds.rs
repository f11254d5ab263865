//! The physical bounds of a synthetic-wind model, checked when a model is loaded (by
//! [`super::SynthModel`]'s validation) so that
//! every profile `lvwind synth` writes is one that lvwind reads back.
//!
//! | key | bound |
//! |---|---|
//! | `name` | 1 to 80 characters, no control characters |
//! | `grid.step_ft` | at least 1 ft (the files carry 4 decimals) |
//! | `grid.top_ft` | at most [`MAX_TOP_FT`] (above the US76 table's 86 km) |
//! | speeds of `[base]` (`min`, `max`) | within 0 to [`MAX_SPEED_FT_S`] |
//! | `base.peak_altitude_ft`, `base.width_above_ft` | at most [`MAX_TOP_FT`] |
//! | `base.rise_exponent` | at most 20 |
//! | `base.direction_deg`, `base.turning_deg_per_10000_ft` | within -3,600 to 3,600 |
//! | `perturbation.reference_thickness_ft` | at most `grid.top_ft` |
//! | `perturbation.outer_scale_ft` | at most 100 `grid.top_ft` |
//! | `perturbation.crosswind_ratio` | at most 10 |
//! | (`grid.top_ft` / `grid.step_ft`) x `perturbation.spectral_bins` | at most [`MAX_POINTS_TIMES_BINS`] |
//! | RMS perturbation sqrt(Var P) (1 + crosswind_ratio) | at most [`MAX_RMS_PERTURBATION_FT_S`] |

/// Highest grid top and altitudes of a model (ft): 300,000 ft (91 km).
pub const MAX_TOP_FT: f64 = 300_000.0;
/// Largest speed of the base wind's distributions (ft/s): three times the strongest jet
/// streams measured (about 300 ft/s).
pub const MAX_SPEED_FT_S: f64 = 1_000.0;
/// Most grid points x spectral bins of one profile (the cost of a field): 50,000,000, about
/// 0.1 s per profile.
pub const MAX_POINTS_TIMES_BINS: f64 = 5e7;
/// Largest RMS perturbation (ft/s), along plus cross wind.
pub const MAX_RMS_PERTURBATION_FT_S: f64 = 500.0;
