//! The shear layers and the flight's warnings in the recording: the layers marked on the
//! wind profile view, each crossing as a text-log entry and as a marker on the bending
//! moment and mode plots at its time, each warning as a text-log entry at its time.

use super::{paths, RecordError, TIMELINE};
use crate::analysis::FlightWarning;
use crate::analysis::{self, LayerInspection};
use crate::flight::Trajectory;
use crate::study::Study;
use crate::wind::WindProfile;
use rerun::{
    components::MarkerShape, Color, LineStrips3D, Radius, RecordingStream, Scalars, SeriesPoints,
    TextLog, TimeColumn,
};

/// The text of a layer crossing's log entry.
pub fn crossing_text(i: usize, r: &analysis::LayerResponse, column: &str) -> String {
    let l = &r.layer;
    let mm = |x: Option<f64>| x.map_or("-".into(), |v| format!("{:.2} mm", 1e3 * v));
    format!(
        "shear layer {} crossed: {:.0}-{:.0} m ({:.0} m thick), shear {:.4} 1/s ({:+.1} m/s); \
         q {:.0} Pa, Mach {:.2}; {column}: peak {} at {}; |q1| peak {}, mode-1 ringing {}; \
         dominant frequency {}; \
         slosh |xi| peak {}",
        i + 1,
        l.bottom_m,
        l.top_m,
        l.thickness_m,
        l.shear_per_s,
        l.speed_change_m_s,
        r.dynamic_pressure_pa.unwrap_or(0.0),
        r.mach.unwrap_or(0.0),
        r.peak_increment_n_m
            .map_or("-".into(), |m| format!("{m:.4e} N m")),
        r.peak_increment_time_s
            .map_or("-".into(), |t| format!("{t:.2} s")),
        mm(r.first_mode_peak_m),
        r.first_mode_oscillation_m
            .map_or("-".into(), |v| format!("{:.3} mm", 1e3 * v)),
        r.dominant_frequency_hz
            .map_or("-".into(), |f| format!("{f:.2} Hz")),
        r.slosh_peak_m
            .iter()
            .map(|x| format!("{:.1} mm", 1e3 * x))
            .collect::<Vec<_>>()
            .join(", ")
    )
}

/// Logs the shear layers of `profile` that the study inspected and the study's warnings,
/// as its summary holds them (the same options, so the recording and summary.json agree).
pub(super) fn log_layers_and_warnings(
    rec: &RecordingStream,
    profile: Option<&WindProfile>,
    study: &Study,
) -> Result<(), RecordError> {
    let (flight, inspection) = (&study.flight, study.summary.layers.as_ref());
    if let (Some(p), Some(i)) = (profile, inspection) {
        log_on_profile(rec, p, flight, i)?;
        log_crossing_markers(rec, flight, i)?;
    }
    log_events(rec, inspection, &study.summary.warnings)
}

/// The layers as thick strips over the wind profile line of the world view (the same
/// drawing scale as `scene::log_world`: the strongest wind spans a quarter of the height).
fn log_on_profile(
    rec: &RecordingStream,
    p: &WindProfile,
    flight: &Trajectory,
    i: &LayerInspection,
) -> Result<(), RecordError> {
    if i.layers.is_empty() {
        return Ok(());
    }
    let mode = flight.options.model.wind_mode;
    let scale = flight.options.model.wind_scale;
    let top = p.top_m();
    let hmax = flight.samples.iter().fold(top, |m, s| m.max(s.altitude_m));
    let mut alts: Vec<f64> = vec![0.0];
    alts.extend(p.altitudes_m().iter().copied().filter(|&h| h > 0.0));
    // flown in both planes, the wind's crosswind along Y, as the profile is drawn
    let two_plane = super::series::is_two_plane(flight);
    let crosswind = |h: f64| {
        if two_plane {
            scale * p.crosswind(h, mode)
        } else {
            0.0
        }
    };
    let wmax = alts
        .iter()
        .map(|&h| (scale * p.in_plane(h, mode)).hypot(crosswind(h)))
        .fold(0.0f64, f64::max)
        .max(1e-6);
    let k = 0.25 * hmax / wmax;
    let x0 = -(k * wmax) - 0.05 * hmax;
    let at = |h: f64| {
        [
            (x0 + k * scale * p.in_plane(h, mode)) as f32,
            (k * crosswind(h)) as f32,
            h as f32,
        ]
    };
    let strips: Vec<Vec<[f32; 3]>> = i
        .layers
        .iter()
        .map(|r| {
            let (b, t) = (r.layer.bottom_m, r.layer.top_m);
            let mut pts = vec![at(b)];
            pts.extend(
                p.altitudes_m()
                    .iter()
                    .filter(|&&h| h > b && h < t)
                    .map(|&h| at(h)),
            );
            pts.push(at(t));
            pts
        })
        .collect();
    let labels: Vec<String> = i
        .layers
        .iter()
        .enumerate()
        .map(|(n, r)| {
            format!(
                "layer {}: {:.0}-{:.0} m, {:.4} 1/s{}",
                n + 1,
                r.layer.bottom_m,
                r.layer.top_m,
                r.layer.shear_per_s,
                r.crossing_time_s
                    .map_or(String::new(), |t| format!(", crossed at {t:.1} s"))
            )
        })
        .collect();
    rec.log_static(
        paths::SHEAR_LAYERS,
        &LineStrips3D::new(strips)
            .with_colors([Color::from_rgb(255, 215, 0)])
            .with_radii([Radius::new_ui_points(4.0)])
            .with_labels(labels),
    )?;
    Ok(())
}

/// A marker on the bending-moment plot and on the q1 plot at each crossing.
fn log_crossing_markers(
    rec: &RecordingStream,
    flight: &Trajectory,
    i: &LayerInspection,
) -> Result<(), RecordError> {
    let s = &flight.samples;
    let crossed: Vec<f64> = i.layers.iter().filter_map(|r| r.crossing_time_s).collect();
    if crossed.is_empty() {
        return Ok(());
    }
    let near = |t: f64| {
        let j = s.partition_point(|x| x.time_s < t).min(s.len() - 1);
        &s[j]
    };
    let mut series: Vec<(&str, &str, Vec<f64>)> = vec![(
        paths::BENDING_MOMENT_LAYERS,
        "shear-layer crossings (N m)",
        crossed
            .iter()
            .map(|&t| near(t).bending_moment_n_m)
            .collect(),
    )];
    if flight.modes > 0 {
        series.push((
            paths::MODE_LAYERS,
            "shear-layer crossings (q1, mm)",
            crossed.iter().map(|&t| 1e3 * near(t).modal_m[0]).collect(),
        ));
    }
    for (path, name, values) in series {
        rec.log_static(
            path,
            &SeriesPoints::new()
                .with_names([name])
                .with_colors([Color::from_rgb(20, 20, 20)])
                .with_markers([MarkerShape::Diamond])
                .with_marker_sizes([9.0]),
        )?;
        rec.send_columns(
            path,
            [TimeColumn::new_duration_secs(
                TIMELINE,
                crossed.iter().copied(),
            )],
            Scalars::new(values).columns_of_unit_batches()?,
        )?;
    }
    Ok(())
}

/// The text log: one entry per layer crossing (INFO) and per warning (WARN), at its time.
fn log_events(
    rec: &RecordingStream,
    i: Option<&LayerInspection>,
    warnings: &[FlightWarning],
) -> Result<(), RecordError> {
    let mut ev: Vec<(f64, String, &str)> = Vec::new();
    if let Some(i) = i {
        for (n, r) in i.layers.iter().enumerate() {
            if let Some(t) = r.crossing_time_s {
                ev.push((t, crossing_text(n, r, &i.increment_column), "INFO"));
            }
        }
    }
    for w in warnings {
        ev.push((
            w.time_s,
            format!(
                "{}: {}",
                if w.untrusted { "UNTRUSTED" } else { "warning" },
                w.message
            ),
            "WARN",
        ));
    }
    if ev.is_empty() {
        return Ok(());
    }
    ev.sort_by(|a, b| a.0.total_cmp(&b.0));
    rec.send_columns(
        paths::EVENTS,
        [TimeColumn::new_duration_secs(
            TIMELINE,
            ev.iter().map(|e| e.0.max(0.0)),
        )],
        TextLog::update_fields()
            .with_many_text(ev.iter().map(|e| e.1.clone()))
            .with_many_level(ev.iter().map(|e| e.2))
            .columns_of_unit_batches()?,
    )?;
    Ok(())
}
