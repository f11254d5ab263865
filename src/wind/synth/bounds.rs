//! The physical bounds of a synthetic-wind model, checked when a model is loaded so that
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

use crate::units::FT;
use crate::wind::synth::SynthModel;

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

/// Checks `m` against the bounds of the module docs; the error names the key.
pub fn check(m: &SynthModel) -> Result<(), String> {
    if m.name.trim().is_empty() || m.name.chars().count() > 80 {
        return Err("name: must be 1 to 80 characters".into());
    }
    if m.name.chars().any(char::is_control) {
        return Err(format!(
            "name = '{}': control characters cannot be written into a profile's metadata",
            crate::io::input::shorten(&m.name)
        ));
    }
    let g = &m.grid;
    if g.step_ft < 1.0 {
        return Err(format!(
            "grid.step_ft = {}: at least 1 ft (the written files carry 4 decimals)",
            g.step_ft
        ));
    }
    if g.top_ft > MAX_TOP_FT {
        return Err(format!(
            "grid.top_ft = {}: at most {MAX_TOP_FT} ft",
            g.top_ft
        ));
    }
    let b = &m.base;
    for (key, d) in [
        ("base.surface_speed_ft_s", b.surface_speed_ft_s),
        ("base.peak_speed_ft_s", b.peak_speed_ft_s),
        ("base.top_speed_ft_s", b.top_speed_ft_s),
    ] {
        if d.max > MAX_SPEED_FT_S || d.mean > MAX_SPEED_FT_S {
            return Err(format!(
                "{key}: max = {} is above {MAX_SPEED_FT_S} ft/s",
                d.max
            ));
        }
    }
    for (key, d, hi) in [
        ("base.peak_altitude_ft", b.peak_altitude_ft, MAX_TOP_FT),
        ("base.width_above_ft", b.width_above_ft, MAX_TOP_FT),
        ("base.rise_exponent", b.rise_exponent, 20.0),
    ] {
        if d.max > hi {
            return Err(format!("{key}: max = {} is above {hi}", d.max));
        }
    }
    for (key, d) in [
        ("base.direction_deg", b.direction_deg),
        ("base.turning_deg_per_10000_ft", b.turning_deg_per_10000_ft),
    ] {
        if d.min < -3600.0 || d.max > 3600.0 {
            return Err(format!(
                "{key}: min and max must be within -3,600 to 3,600 (got {} to {})",
                d.min, d.max
            ));
        }
    }
    let p = &m.perturbation;
    if p.reference_thickness_ft > g.top_ft {
        return Err(format!(
            "perturbation.reference_thickness_ft = {}: at most grid.top_ft",
            p.reference_thickness_ft
        ));
    }
    if p.outer_scale_ft > 100.0 * g.top_ft {
        return Err(format!(
            "perturbation.outer_scale_ft = {}: at most 100 grid.top_ft",
            p.outer_scale_ft
        ));
    }
    if p.crosswind_ratio > 10.0 {
        return Err(format!(
            "perturbation.crosswind_ratio = {}: at most 10",
            p.crosswind_ratio
        ));
    }
    let work = (g.top_ft / g.step_ft) * p.spectral_bins as f64;
    if work > MAX_POINTS_TIMES_BINS {
        return Err(format!(
            "grid and perturbation.spectral_bins: {:.0} points x {} bins = {work:.3e} wave evaluations per field, more than {MAX_POINTS_TIMES_BINS:e}: use a coarser grid or fewer bins",
            g.top_ft / g.step_ft,
            p.spectral_bins
        ));
    }
    let rms = m.spectrum().variance().sqrt() / FT * (1.0 + p.crosswind_ratio);
    if !(rms.is_finite() && rms <= MAX_RMS_PERTURBATION_FT_S) {
        return Err(format!(
            "perturbation: the RMS perturbation would be {rms:.4e} ft/s, above {MAX_RMS_PERTURBATION_FT_S} ft/s (lower rms_change_at_reference_ft_s or outer_scale_ft)"
        ));
    }
    Ok(())
}
