//! The recording of a comparison: several flights in one file, each case a labelled entity
//! subtree `cases/<label>/...`, its time series overlaid with the other cases' in the same
//! plots (one colour per case, the same in every view), its vehicle in a view of its own
//! beside the others, every case's wind profile in one view, and the lesson's text.
//!
//! What each case holds (all on the [`TIMELINE`], one row per sample):
//! - `cases/<label>/plots/<quantity>`: the series of [`QUANTITIES`] (bending moment at the
//!   load station, modal and slosh coordinates, gimbal angle, angle of attack, wind,
//!   dynamic pressure, altitude), each named by its case's label (the plot's title names
//!   the quantity and its unit);
//!   a case flown in both planes (the vector wind) adds those of [`TWO_PLANE_QUANTITIES`]
//!   (the yaw plane's moment, the resultant, the sideslip, the crosswind);
//! - `cases/<label>/vehicle/...`: the deformed centreline (deflection magnified by the
//!   comparison's deflection scale, in the case's colour), the undeformed one (static) and
//!   the slosh masses at their displaced positions, in body axes as in a single flight's
//!   recording, at [`VEHICLE_RATE_HZ`];
//! - `wind_profiles/<label>`: the in-plane wind flown against altitude (km) (static) and the
//!   vehicle's current point on it.

use super::focus::Focus;
use super::geometry::{lerp_snap, EdgeShapes};
use super::layout::ViewTimes;
use super::series::{send_rows, send_rows_of, time_column, Rows};
use super::{send_layout, write_stream, Destinations, RecordError, TIMELINE};
use crate::flight::{Sample, Trajectory};
use crate::vehicle::Vehicle;
use crate::wind::WindProfile;
use rerun::blueprint::{
    Blueprint, BlueprintPanel, Horizontal, SelectionPanel, Spatial2DView, Spatial3DView, Tabs,
    TextDocumentView, TimePanel, TimeSeriesView, Vertical,
};
use rerun::{
    Color, LineStrips2D, LineStrips3D, Points2D, Points3D, Radius, RecordingStream, Scalars,
    SeriesLines, TextDocument, ViewCoordinates,
};

/// Root of the cases.
pub const CASES: &str = "cases";
/// The lesson's text (markdown).
pub const LESSON: &str = "lesson";
/// Root of the wind profiles of all cases.
pub const WIND_PROFILES: &str = "wind_profiles";

/// The most vehicle drawings a second of flight gets (Hz): enough for the first bending
/// mode (about 2.4 Hz, ten drawings a cycle) and the slosh (under 1.5 Hz); the time series
/// keep every sample of the flight.
pub const VEHICLE_RATE_HZ: f64 = 25.0;

/// One case to record.
#[derive(Debug, Clone, Copy)]
pub struct CaseRecord<'a> {
    /// The label (letters, digits, `-`, `_`).
    pub label: &'a str,
    /// The vehicle flown.
    pub vehicle: &'a Vehicle,
    /// The wind profile flown (None: calm air).
    pub profile: Option<&'a WindProfile>,
    /// The flight.
    pub flight: &'a Trajectory,
}

pub use crate::study::Lesson;

/// A time series of a comparison: key (the entity name), title, how to read it off a sample.
pub type Quantity = (&'static str, &'static str, fn(&Sample) -> f64);

/// The series recorded for every case: `cases/<label>/plots/<key>`.
pub const QUANTITIES: [Quantity; 11] = [
    (
        "bending_moment",
        "bending moment at the load station (N m)",
        |s| s.bending_moment_n_m,
    ),
    ("q1", "first bending mode q1 (mm at the nose)", |s| {
        1e3 * s.modal_m[0]
    }),
    ("q2", "second bending mode q2 (mm at the nose)", |s| {
        1e3 * s.modal_m[1]
    }),
    ("q3", "third bending mode q3 (mm at the nose)", |s| {
        1e3 * s.modal_m[2]
    }),
    ("xi1", "slosh xi1, first tank (mm)", |s| 1e3 * s.slosh_m[0]),
    ("xi2", "slosh xi2, second tank (mm)", |s| 1e3 * s.slosh_m[1]),
    ("gimbal", "gimbal angle (deg)", |s| {
        s.gimbal_rad.to_degrees()
    }),
    ("alpha_total", "total angle of attack (deg)", |s| {
        s.alpha_total_rad.to_degrees()
    }),
    ("wind", "in-plane wind at the vehicle (m/s)", |s| s.wind_m_s),
    ("dynamic_pressure", "dynamic pressure (Pa)", |s| {
        s.dynamic_pressure_pa
    }),
    ("altitude", "altitude (m)", |s| s.altitude_m),
];

/// The series recorded besides [`QUANTITIES`] for a case flown in both planes (the vector
/// wind): `cases/<label>/plots/<key>`. Read off [`crate::flight::YawSample`]; never called
/// on a sample without one.
pub const TWO_PLANE_QUANTITIES: [Quantity; 4] = [
    (
        "yaw_bending_moment",
        "yaw bending moment at the load station (N m)",
        |s| s.yaw.as_ref().map_or(0.0, |y| y.bending_moment_n_m),
    ),
    (
        "resultant_moment",
        "resultant bending moment at the load station, |(M_pitch, M_yaw)| (N m)",
        |s| s.yaw.as_ref().map_or(0.0, |y| y.resultant_moment_n_m),
    ),
    ("sideslip", "sideslip beta (deg)", |s| {
        s.yaw.as_ref().map_or(0.0, |y| y.sideslip_rad.to_degrees())
    }),
    (
        "crosswind",
        "crosswind at the vehicle, along +Y (m/s)",
        |s| s.yaw.as_ref().map_or(0.0, |y| y.crosswind_m_s),
    ),
];

/// Whether `flight` was flown in both planes.
fn two_plane(flight: &Trajectory) -> bool {
    flight.samples.first().is_some_and(|s| s.yaw.is_some())
}

/// The entity path of series `key` of case `label`.
pub fn series_path(label: &str, key: &str) -> String {
    format!("{CASES}/{label}/plots/{key}")
}

/// The entity path of the vehicle of case `label`.
pub fn vehicle_path(label: &str) -> String {
    format!("{CASES}/{label}/vehicle")
}

/// The name of the colour of the `i`-th case ([`case_color`]).
pub fn case_color_name(i: usize) -> &'static str {
    const NAMES: [&str; 8] = [
        "red", "blue", "green", "orange", "purple", "brown", "pink", "cyan",
    ];
    NAMES[i % NAMES.len()]
}

/// The colour of the `i`-th case (the same in every view).
pub fn case_color(i: usize) -> Color {
    const PALETTE: [[u8; 3]; 8] = [
        [214, 39, 40],
        [31, 119, 180],
        [44, 160, 44],
        [255, 127, 14],
        [148, 103, 189],
        [140, 86, 75],
        [227, 119, 194],
        [23, 190, 207],
    ];
    let [r, g, b] = PALETTE[i % PALETTE.len()];
    Color::from_rgb(r, g, b)
}

/// Writes `cases` into one recording at `dest` (atomically for a file, as
/// [`super::write_recording`] does), with the comparison's layout and the lesson's text;
/// `deflection_scale` magnifies the drawn elastic deflection and slosh displacement.
pub fn write_comparison(
    dest: &Destinations,
    cases: &[CaseRecord<'_>],
    lesson: &Lesson,
    deflection_scale: f64,
) -> Result<(), RecordError> {
    if cases.is_empty() {
        return Err(RecordError::Options("a comparison needs a case".into()));
    }
    if !(deflection_scale.is_finite() && deflection_scale >= 0.0) {
        return Err(RecordError::Options(format!(
            "the deflection scale must be finite and not negative: {deflection_scale}"
        )));
    }
    if let Some(c) = cases.iter().find(|c| c.flight.samples.is_empty()) {
        return Err(RecordError::Options(format!(
            "case {}: the trajectory has no samples",
            c.label
        )));
    }
    // owned copies: a viewer is fed from a thread of its own
    let owned: Vec<(String, Vehicle, Option<WindProfile>, Trajectory)> = cases
        .iter()
        .map(|c| {
            (
                c.label.to_string(),
                c.vehicle.clone(),
                c.profile.cloned(),
                c.flight.clone(),
            )
        })
        .collect();
    let lesson = lesson.clone();
    write_stream(dest, &lesson.title.clone(), move |rec| {
        let cases: Vec<CaseRecord<'_>> = owned
            .iter()
            .map(|(label, vehicle, profile, flight)| CaseRecord {
                label,
                vehicle,
                profile: profile.as_ref(),
                flight,
            })
            .collect();
        // the longest flight sets the time axes
        let longest = cases
            .iter()
            .map(|c| c.flight)
            .max_by(|a, b| last_time(a).total_cmp(&last_time(b)))
            .expect("a case");
        let focus = comparison_focus(&cases, &lesson);
        let times = ViewTimes {
            plot_range_s: Some(focus.plot_range_s(last_time(longest))),
            pinned: cases
                .iter()
                .map(|c| {
                    (
                        pinned_title(c.label, &focus),
                        drawn_time(c.flight, focus.time_s),
                    )
                })
                .collect(),
            legends: false,
        };
        send_layout(
            rec,
            blueprint(&cases, &lesson, deflection_scale),
            cases[0].vehicle,
            longest,
            &times,
        )?;
        log_comparison(rec, &cases, &lesson, deflection_scale)
    })
}

fn last_time(t: &Trajectory) -> f64 {
    t.samples.last().map_or(0.0, |s| s.time_s)
}

/// The stride at which a case's vehicle is drawn ([`VEHICLE_RATE_HZ`] at most).
fn vehicle_stride(f: &Trajectory) -> usize {
    (f.options.sample_rate_hz / VEHICLE_RATE_HZ)
        .round()
        .max(1.0) as usize
}

/// The time of the drawn sample of `f` nearest `t` (s).
fn drawn_time(f: &Trajectory, t: f64) -> f64 {
    super::focus::nearest_drawn_time_at(f, vehicle_stride(f), t)
}

/// The title of case `label`'s vehicle view pinned at `focus`.
fn pinned_title(label: &str, focus: &Focus) -> String {
    format!("{label} at {}", focus.what)
}

/// The moment a comparison's recording opens on: within the lesson's stretch of flight
/// ([`Lesson::focus_s`]; without one, the whole flight), the largest |bending moment at
/// the load station| of any case; the stretch selected (without one, that peak +-2 s).
pub fn comparison_focus(cases: &[CaseRecord<'_>], lesson: &Lesson) -> Focus {
    let (a, b) = lesson.focus_s.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
    let peak = cases
        .iter()
        .flat_map(|c| c.flight.samples.iter().map(move |s| (c.label, s)))
        .filter(|(_, s)| s.time_s >= a && s.time_s <= b)
        .max_by(|x, y| {
            x.1.bending_moment_n_m
                .abs()
                .total_cmp(&y.1.bending_moment_n_m.abs())
        });
    let (label, t) = peak.map_or(("", 0.0), |(l, s)| (l, s.time_s));
    let window = lesson
        .focus_s
        .map_or(((t - 2.0).max(0.0), t + 2.0), |(a, b)| {
            (a.max(0.0), b.max(a))
        });
    Focus {
        time_s: t,
        window_s: window,
        what: format!("{t:.2} s (largest moment, {label})"),
    }
}

/// Logs `cases` and the lesson into `rec` (no layout; see [`write_comparison`]).
pub fn log_comparison(
    rec: &RecordingStream,
    cases: &[CaseRecord<'_>],
    lesson: &Lesson,
    deflection_scale: f64,
) -> Result<(), RecordError> {
    rec.log_static(
        LESSON,
        &TextDocument::from_markdown(lesson.markdown.clone()),
    )?;
    // the vehicles' chunks at the moment the recording opens on first (a viewer loads a
    // file in order), then the series and profiles, then the vehicles' other chunks
    let at = comparison_focus(cases, lesson).time_s;
    for (i, c) in cases.iter().enumerate() {
        log_vehicle(rec, c, case_color(i), deflection_scale, (at, true))?;
    }
    let k = log_wind_axes(rec, cases)?;
    for (i, c) in cases.iter().enumerate() {
        let color = case_color(i);
        log_series(rec, c, color)?;
        log_wind_profile(rec, c, color, (i, k))?;
    }
    for (i, c) in cases.iter().enumerate() {
        log_vehicle(rec, c, case_color(i), deflection_scale, (at, false))?;
    }
    Ok(())
}

/// Logs the axes of the wind-profile view (static): the zero-wind line up to the highest
/// case's top with altitude ticks labelled in km, and a wind axis along the ground with
/// ticks labelled in m/s, each at a round step. Returns the drawing's km per m/s, k: the
/// widest wind spans half the height.
fn log_wind_axes(rec: &RecordingStream, cases: &[CaseRecord<'_>]) -> Result<f64, RecordError> {
    let mut top_km = 1.0f64;
    let (mut wlo, mut whi) = (0.0f64, 1.0f64);
    for c in cases {
        for s in &c.flight.samples {
            top_km = top_km.max(s.altitude_m / 1e3);
            wlo = wlo.min(s.wind_m_s);
            whi = whi.max(s.wind_m_s);
        }
    }
    let k = 0.5 * top_km / (whi - wlo).max(1.0);
    let hstep = super::geometry::nice_step(top_km);
    // about three wind ticks: their labels fit the view's width
    let wstep = super::geometry::nice_step(2.0 * (whi - wlo));
    let tick = 0.015 * top_km;
    let mut lines = vec![
        vec![[0.0f32, 0.0], [0.0, (-top_km) as f32]],
        vec![
            [(k * (wlo / wstep).floor() * wstep) as f32, 0.0],
            [(k * (whi / wstep).ceil() * wstep) as f32, 0.0],
        ],
    ];
    let mut labels: Vec<([f32; 2], String)> = Vec::new();
    let mut h = hstep;
    while h <= top_km + 1e-9 {
        lines.push(vec![
            [(-tick) as f32, (-h) as f32],
            [tick as f32, (-h) as f32],
        ]);
        labels.push(([(-3.0 * tick) as f32, (-h) as f32], format!("{h:.0} km")));
        h += hstep;
    }
    let mut w = (wlo / wstep).floor() * wstep;
    while w <= (whi / wstep).ceil() * wstep + 1e-9 {
        let tk = 0.01 * top_km;
        lines.push(vec![[(k * w) as f32, 0.0], [(k * w) as f32, tk as f32]]);
        labels.push(([(k * w) as f32, (3.0 * tk) as f32], format!("{w:.0}")));
        w += wstep;
    }
    labels.push((
        [(k * whi) as f32, (8.0 * 0.01 * top_km) as f32],
        "W, m/s".to_string(),
    ));
    let axes = format!("{WIND_PROFILES}/axes");
    rec.log_static(
        axes.as_str(),
        &LineStrips2D::new(lines)
            .with_colors([Color::from_rgb(120, 120, 120)])
            .with_radii([Radius::new_ui_points(0.75)]),
    )?;
    rec.log_static(
        format!("{axes}/labels"),
        &Points2D::new(labels.iter().map(|(p, _)| *p))
            .with_labels(labels.iter().map(|(_, l)| l.as_str()))
            .with_colors([Color::from_rgb(160, 160, 160)])
            .with_radii([Radius::new_ui_points(1.0)]),
    )?;
    Ok(k)
}

fn log_series(rec: &RecordingStream, c: &CaseRecord<'_>, color: Color) -> Result<(), RecordError> {
    let f = c.flight;
    let both: &[Quantity] = if two_plane(f) {
        &TWO_PLANE_QUANTITIES
    } else {
        &[]
    };
    for &(key, _, value) in QUANTITIES.iter().chain(both) {
        let used = match key {
            "q1" => f.modes >= 1,
            "q2" => f.modes >= 2,
            "q3" => f.modes >= 3,
            "xi1" => f.slosh >= 1,
            "xi2" => f.slosh >= 2,
            _ => true,
        };
        if !used {
            continue;
        }
        let path = series_path(c.label, key);
        // the two slosh coordinates share a plot: named apart, the second one lighter
        // and the yaw plane's moment shares the pitch plane's plot, named apart and lighter
        let (name, color) = match key {
            "xi1" => (format!("{} xi1", c.label), color),
            "xi2" => (format!("{} xi2", c.label), lighter(color)),
            "yaw_bending_moment" => (format!("{} yaw", c.label), lighter(color)),
            _ => (c.label.to_string(), color),
        };
        rec.log_static(
            path.as_str(),
            &SeriesLines::new()
                .with_names([name])
                .with_colors([color])
                .with_widths([2.0]),
        )?;
        let values: Vec<f64> = f.samples.iter().map(value).collect();
        rec.send_columns(
            path.as_str(),
            [time_column(&f.samples)],
            Scalars::new(values).columns_of_unit_batches()?,
        )?;
    }
    Ok(())
}

/// `c` halfway to white.
fn lighter(c: Color) -> Color {
    let [r, g, b, _] = c.to_array();
    let half = |x: u8| ((x as u16 + 255) / 2) as u8;
    Color::from_rgb(half(r), half(g), half(b))
}

/// Logs case `c`'s wind profile as flown (the `i`-th case): W across (x = k W, `k` from
/// [`log_wind_axes`]), altitude up (y = -h in km: a 2-D view's y runs down), labelled at its
/// top with the case's label, staggered so that the labels of cases do not overlap, and the
/// vehicle's point on it at every sample.
fn log_wind_profile(
    rec: &RecordingStream,
    c: &CaseRecord<'_>,
    color: Color,
    (i, k): (usize, f64),
) -> Result<(), RecordError> {
    let path = format!("{WIND_PROFILES}/{}", c.label);
    let model = &c.flight.options.model;
    let top = c
        .flight
        .samples
        .iter()
        .fold(0.0f64, |m, s| m.max(s.altitude_m));
    let line: Vec<[f32; 2]> = match c.profile {
        Some(p) => {
            let n = 2000;
            (0..=n)
                .map(|j| {
                    let h = top * j as f64 / n as f64;
                    let w = model.wind_scale * p.in_plane(h, model.wind_mode);
                    [(k * w) as f32, (-h / 1e3) as f32]
                })
                .collect()
        }
        None => vec![[0.0, 0.0], [0.0, (-top / 1e3) as f32]],
    };
    let end = line.last().copied().unwrap_or([0.0, 0.0]);
    rec.log_static(
        path.as_str(),
        &LineStrips2D::new([line])
            .with_colors([color])
            .with_radii([Radius::new_ui_points(1.5)]),
    )?;
    // the label above the profile's top, a row per case
    let row = 0.06 * (top / 1e3).max(1.0) as f32;
    rec.log_static(
        format!("{path}/label"),
        &Points2D::new([[end[0], end[1] - row * (1.0 + i as f32)]])
            .with_colors([color])
            .with_radii([Radius::new_ui_points(2.0)])
            .with_labels([c.label]),
    )?;
    let mark = format!("{path}/at_vehicle");
    rec.log_static(
        mark.as_str(),
        &Points2D::update_fields()
            .with_colors([color])
            .with_radii([Radius::new_ui_points(6.0)]),
    )?;
    let samples = &c.flight.samples;
    send_rows(rec, &mark, samples, |r| {
        Ok(Points2D::new(
            samples[r]
                .iter()
                .map(|s| [(k * s.wind_m_s) as f32, (-s.altitude_m / 1e3) as f32]),
        )
        .columns_of_unit_batches()?)
    })
}

/// Logs case `c`'s vehicle: with `(t, true)` the statics and the chunk of drawn samples
/// that holds the one nearest `t`, with `(t, false)` every other chunk.
fn log_vehicle(
    rec: &RecordingStream,
    c: &CaseRecord<'_>,
    color: Color,
    scale: f64,
    (t, first): (f64, bool),
) -> Result<(), RecordError> {
    let root = vehicle_path(c.label);
    let (v, f) = (c.vehicle, c.flight);
    rec.log_static(root.as_str(), &ViewCoordinates::ULB())?;
    let edges = &v.grid.edges;
    let shapes = EdgeShapes::compute(v);
    let straight: Vec<[f32; 3]> = edges.iter().map(|&s| [s as f32, 0.0, 0.0]).collect();
    rec.log_static(
        format!("{root}/centreline_undeformed"),
        &LineStrips3D::new([straight])
            .with_colors([Color::from_unmultiplied_rgba(160, 160, 160, 120)])
            .with_radii([Radius::new_ui_points(1.0)]),
    )?;
    let (nk, n) = (f.slosh, f.modes);
    // the vehicle at [`VEHICLE_RATE_HZ`] at most (the plots keep every sample)
    let stride = vehicle_stride(f);
    let samples: Vec<Sample> = f.samples.iter().step_by(stride).cloned().collect();
    let nearest = super::focus::nearest_sample(&samples, t);
    let rows = if first {
        Rows::Only(nearest)
    } else {
        Rows::AllBut(nearest)
    };
    let mut lines = Vec::with_capacity(samples.len());
    let mut slosh = Vec::with_capacity(samples.len() * nk);
    for s in &samples {
        let u = shapes.deflection(v, s.time_s, &s.modal_m[..n]);
        lines.push(
            edges
                .iter()
                .zip(&u)
                .map(|(&e, &y)| [e as f32, (scale * y) as f32, 0.0])
                .collect::<Vec<_>>(),
        );
        for k in 0..nk {
            let phi: f64 = (0..n)
                .map(|i| lerp_snap(v, s.time_s, |x| x.slosh[k].phi[i]) * s.modal_m[i])
                .sum();
            slosh.push([
                s.slosh_station_m[k] as f32,
                (scale * (phi + s.slosh_m[k])) as f32,
                0.0,
            ]);
        }
    }
    let centreline = format!("{root}/centreline");
    rec.log_static(
        centreline.as_str(),
        &LineStrips3D::update_fields()
            .with_colors([color])
            .with_radii([Radius::new_ui_points(3.0)])
            .with_labels([c.label]),
    )?;
    send_rows_of(rec, &centreline, &samples, rows, |r| {
        Ok(LineStrips3D::new(lines[r].iter()).columns_of_unit_batches()?)
    })?;
    if nk > 0 {
        let path = format!("{root}/slosh");
        let r0 = 0.5 * v.tanks.iter().map(|t| t.radius_m).fold(0.0, f64::max);
        rec.log_static(
            path.as_str(),
            &Points3D::update_fields()
                .with_colors([color])
                .with_radii([Radius::new_scene_units(r0 as f32)]),
        )?;
        send_rows_of(rec, &path, &samples, rows, |r| {
            Ok(
                Points3D::new(slosh[r.start * nk..r.end * nk].iter().copied())
                    .columns(std::iter::repeat_n(nk, r.len()))?,
            )
        })?;
    }
    Ok(())
}

/// The comparison's layout: the lesson and the wind profiles on the left; the bending
/// moment, the first mode and the slosh of every case overlaid in the middle (the other
/// series in tabs below); the vehicles side by side on the right, above at the moment the
/// recording opens on ([`comparison_focus`]) and below at the time cursor. The time panel
/// opens with the lesson's stretch of flight selected.
pub fn blueprint(cases: &[CaseRecord<'_>], lesson: &Lesson, deflection_scale: f64) -> Blueprint {
    let focus = comparison_focus(cases, lesson);
    // no legends (they cover the data): the titles name each case's colour
    let colours = cases
        .iter()
        .enumerate()
        .map(|(i, c)| format!("{} {}", c.label, case_color_name(i)))
        .collect::<Vec<_>>()
        .join(", ");
    let overlay = |name: &str, keys: &[&str]| {
        TimeSeriesView::new(format!("{name}: {colours}")).with_contents(cases.iter().flat_map(
            |c| {
                keys.iter()
                    .map(|k| format!("+ /{}", series_path(c.label, k)))
                    .collect::<Vec<_>>()
            },
        ))
    };
    let title = |key: &str| {
        QUANTITIES
            .iter()
            .chain(&TWO_PLANE_QUANTITIES)
            .find(|q| q.0 == key)
            .map_or(key.to_string(), |q| q.1.to_string())
    };
    // a case flown in both planes: its yaw moment beside the pitch moment, the resultant,
    // sideslip and crosswind in tabs
    let both = cases.iter().any(|c| two_plane(c.flight));
    let moment = if both {
        overlay(
            "bending moment at the load station, pitch and yaw (lighter, named yaw) (N m)",
            &["bending_moment", "yaw_bending_moment"],
        )
    } else {
        overlay(&title("bending_moment"), &["bending_moment"])
    };
    // three rows (more would leave the plots too short for their y-axis labels)
    let mut tabs = vec![overlay("slosh xi1, xi2 (mm)", &["xi1", "xi2"]).into()];
    if both {
        tabs.extend(
            ["resultant_moment", "sideslip", "crosswind"].map(|k| overlay(&title(k), &[k]).into()),
        );
    }
    tabs.extend(
        [
            "gimbal",
            "alpha_total",
            "wind",
            "dynamic_pressure",
            "altitude",
            "q2",
            "q3",
        ]
        .map(|k| overlay(&title(k), &[k]).into()),
    );
    let plots = Vertical::new([
        moment.into(),
        overlay(&title("q1"), &["q1"]).into(),
        Tabs::new(tabs).into(),
    ])
    .with_row_shares([0.4, 0.3, 0.3]);
    let left = Vertical::new([
        TextDocumentView::new("lesson").with_origin(LESSON).into(),
        Spatial2DView::new("wind profiles: in-plane wind (m/s) across, altitude (km) up")
            .with_origin(WIND_PROFILES)
            .into(),
    ])
    .with_row_shares([0.5, 0.5]);
    let at_event = Horizontal::new(cases.iter().map(|c| {
        Spatial3DView::new(pinned_title(c.label, &focus))
            .with_origin(vehicle_path(c.label))
            .into()
    }));
    let at_cursor = Horizontal::new(cases.iter().map(|c| {
        Spatial3DView::new(format!(
            "{} at the time cursor (deflection x{deflection_scale})",
            c.label
        ))
        .with_origin(vehicle_path(c.label))
        .into()
    }));
    let vehicles = Vertical::new([at_event.into(), at_cursor.into()]);
    let ns = |t: f64| rerun::time::TimeInt::new_temporal((1e9 * t.max(0.0)).round() as i64);
    let (a, b) = focus.window_s;
    let time = TimePanel::new()
        .with_timeline(TIMELINE)
        .with_state(rerun::blueprint::components::PanelState::Expanded)
        .with_time_selection(ns(a)..=ns(b.max(a)));
    Blueprint::new(
        Horizontal::new([left.into(), plots.into(), vehicles.into()])
            .with_column_shares([0.25, 0.45, 0.3]),
    )
    .with_auto_views(false)
    .with_time_panel(time)
    .with_blueprint_panel(
        BlueprintPanel::new().with_state(rerun::blueprint::components::PanelState::Collapsed),
    )
    .with_selection_panel(
        SelectionPanel::new().with_state(rerun::blueprint::components::PanelState::Collapsed),
    )
}
