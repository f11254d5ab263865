//! One flight of a batch: the settings every flight shares, and a profile flown into a row
//! of peaks, or the reason it failed.

use super::rows::{month_of, path_key, FlightPeaks, FlightRow};
use crate::flight::{FlightError, FlightOptions};
use crate::study::{Role, StudyError, StudyOptions};
use crate::vehicle::Vehicle;
use std::collections::BTreeMap;
use std::path::Path;

/// What every flight of a batch shares.
#[derive(Debug, Clone)]
pub struct BatchSettings {
    /// Options of the flight (flexible unless the caller says otherwise).
    pub flight: FlightOptions,
    /// Also fly the references of each flight (`--rigid-compare`): the rigid comparison
    /// and the static-aeroelastic reference, for the decomposition of the load.
    pub rigid_compare: bool,
    /// The settings in words, written into `batch.json` and compared by a merge.
    pub description: BTreeMap<String, String>,
    /// How each profile file is read (format, pad elevation, ramp below a height).
    pub load: crate::wind::io::LoadOptions,
}

fn describe(e: &StudyError) -> String {
    match e {
        StudyError::Flight {
            error: FlightError::Options(m),
            ..
        } => format!("bad flight option: {m}"),
        StudyError::Flight { role, error } => {
            let which = match role {
                Role::Flight => "flexible",
                Role::Rigid => "rigid",
                Role::StaticElastic => "static-elastic",
            };
            format!("{which} flight: {error}")
        }
        StudyError::Decomposition(m) => m.clone(),
    }
}

/// The peaks of the summary `s` of one flight.
fn peaks(s: &crate::analysis::FlightSummary, month: Option<u32>) -> FlightPeaks {
    let d = s.decomposition.as_ref();
    let m = s.structural_margins.as_ref();
    let of = |i: crate::analysis::Indicator| {
        m.and_then(|m| m.by_indicator.iter().find(|p| p.indicator == i))
            .map(|p| p.margin_of_safety)
    };
    let least = m.and_then(|m| m.minimum.as_ref());
    FlightPeaks {
        stop: s.stop,
        final_time_s: s.final_time_s,
        peak_bending_moment_n_m: s.peak_bending_moment_n_m.value,
        peak_bending_moment_time_s: s.peak_bending_moment_n_m.time_s,
        peak_bending_moment_altitude_m: s.peak_bending_moment_n_m.altitude_m,
        peak_q_alpha_pa_rad: s.peak_q_alpha_pa_rad.value,
        peak_q_alpha_time_s: s.peak_q_alpha_pa_rad.time_s,
        peak_gimbal_rad: s.peak_gimbal_rad.value,
        peak_alpha_total_rad: s.peak_alpha_total_rad.value,
        rigid_peak_bending_moment_n_m: s.rigid_peak_bending_moment_n_m.map(|p| p.value),
        elastic_increment_fraction: s.elastic_increment_fraction,
        static_elastic_peak_bending_moment_n_m: d.map(|d| d.peak_static_elastic_n_m.value),
        static_aeroelastic_factor: d.map(|d| d.static_aeroelastic_factor),
        dynamic_amplification_factor: d.map(|d| d.dynamic_amplification),
        peak_dynamic_increment_n_m: d.map(|d| d.peak_dynamic_increment_n_m.value),
        margins_of_safety: crate::analysis::INDICATORS.map(of),
        minimum_margin_of_safety: least.map(|p| p.margin_of_safety),
        limiting_indicator: least.map(|p| p.indicator),
        limiting_station_m: least.and_then(|p| p.station_m),
        limiting_time_s: least.map(|p| p.time_s),
        month,
        flexible_loop_gain_margin_db: None,
        two_plane: s.two_plane.as_ref().map(super::TwoPlanePeaks::of),
    }
}

/// Flies `vehicle` through the profile at `path` with `settings`; never panics.
pub fn fly_profile(vehicle: &Vehicle, path: &Path, settings: &BatchSettings) -> FlightRow {
    let profile = path_key(path);
    let run =
        || -> std::result::Result<(FlightPeaks, Vec<crate::analysis::FlightWarning>), String> {
            let p = crate::wind::io::load_sounding(path, &settings.load)
                .map(|s| s.profile)
                .map_err(|e| format!("bad profile: {e}"))?;
            let month = month_of(p.metadata.date.as_deref(), path);
            crate::wind::io::describe_atmosphere(Some(&p), settings.flight.model.atmosphere)
                .map_err(|m| format!("bad profile: {}: {m}", path.display()))?;
            let o = StudyOptions::new(settings.flight.clone(), settings.rigid_compare);
            let s = crate::study::study(vehicle, Some(&p), &o).map_err(|e| describe(&e))?;
            Ok((peaks(&s.summary, month), s.summary.warnings))
        };
    let result = match std::panic::catch_unwind(std::panic::AssertUnwindSafe(run)) {
        Ok(r) => r,
        Err(payload) => {
            let m = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown".into());
            Err(format!("internal error (a bug in lvwind): {m}"))
        }
    };
    let (result, warnings) = match result {
        Ok((p, w)) => (Ok(p), w),
        Err(e) => (Err(e), Vec::new()),
    };
    FlightRow {
        profile,
        result,
        untrusted: crate::analysis::untrusted(&warnings),
        warnings: warnings.into_iter().map(|w| w.message).collect(),
        sample: None,
        parameters: Vec::new(),
    }
}
