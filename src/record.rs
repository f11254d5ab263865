//! The Rerun recording of a flight: the bending, the slosh and the wind together, for
//! inspection in the Rerun viewer.
//!
//! Everything here consumes a flown [`Trajectory`] after the fact; nothing is logged from
//! inside the integrator. [`record_flight`] logs a trajectory into any
//! [`rerun::RecordingStream`]; [`write_recording`] builds the stream (file, spawned viewer,
//! running viewer), sends the default layout ([`blueprint`], by [`send_blueprint`]) with it and, for a file, writes
//! it atomically; [`save_recording`] is the file-only case.
//!
//! # What is recorded
//!
//! One timeline, [`TIMELINE`] (`flight_time`, a duration in seconds), one row per sample.
//! Every entity path is a constant of [`paths`].
//!
//! - **The vehicle in body axes** (`vehicle/...`, a 3-D view). The origin is the gimbal
//!   (station s = 0); x runs along the undeformed centreline to the nose (s = L) and is *up*
//!   on screen; y is x turned +90 degrees (docs/equations.md), to the *left* on screen, so at
//!   lift-off downrange is to the right. Lengths are in metres. The frame turns with the
//!   vehicle: the rigid attitude shows in the direction of the wind arrow, not in the body.
//!   - the deformed centreline u(s) = sum_i phi_i(s) q_i at the grid edges (61 for the
//!     booster), the shapes from [`EdgeShapes`], drawn as one
//!     segment per beam element coloured by the local bending moment (blue negative, red
//!     positive, full colour at the flight's peak |M|), with the lateral deflection
//!     multiplied by [`RecordOptions::deflection_scale`];
//!   - the outline (cylinder and nose cone) bent with the centreline (at every other grid
//!     edge and the cone base), and the undeformed
//!     outline as a faint reference;
//!   - the slosh masses at s_k, y_k = sum_i phi_i(s_k) q_i + xi_k (magnified like the
//!     deflection), their radii growing as the cube root of the slosh mass;
//!   - the thrust as an arrow whose tip is the gimbal, along T (cos psi, -sin psi) with
//!     psi = delta + sigma, the gimbal angle delta multiplied by
//!     [`RecordOptions::gimbal_angle_scale`] and the elastic slope sigma at the gimbal by the
//!     deflection scale (so the thrust line stays true to the drawn centreline); its length
//!     is proportional to the thrust;
//!   - the velocity relative to the air, along (cos alpha_t, -sin alpha_t), from the nose,
//!     of a fixed length ([`RecordOptions::air_velocity_arrow_m`]) and labelled with the
//!     airspeed and alpha_t; the wind at the vehicle, W (cos theta, -sin theta), from beside
//!     the body at the CG station, W times [`RecordOptions::wind_arrow_s`] long. Both angles
//!     are true (not magnified); the values are those of the reference point (the CG).
//! - **The environment** (`world/...`, a 3-D view, X downrange, Z up, metres): the
//!   trajectory, the vehicle's position, the in-plane wind profile as flown (the profile's
//!   wind reduced by the flight's wind mode and scale) as a line and arrows against altitude
//!   beside the pad, static, and an arrow and a line marking the vehicle's current altitude
//!   on it.
//! - **The bending moment along the body** (`loads_along_body/...`, a 2-D view with the
//!   station up, as in the vehicle view, and the moment across): the flexible distribution
//!   at each sample, the rigid one when flown, the flight's envelope (static), the load
//!   station and labelled scales.
//! - **Time series** (`plots/...`): one entity a series, sent as columns, each named, with
//!   its unit, and coloured by a static `SeriesLines`. Lengths in metres except the modal and
//!   slosh coordinates (millimetres), angles in degrees, the rest SI.
//! - `about`: a short text that says all this in the viewer.

use crate::flight::{Sample, Trajectory};
use crate::fsutil::temporary_sibling;
use crate::vehicle::structure::{free_free_modes, StructureError};
use crate::vehicle::Vehicle;
use crate::wind::WindProfile;
use rerun::blueprint::{
    Blueprint, BlueprintPanel, Horizontal, SelectionPanel, Spatial2DView, Spatial3DView, Tabs,
    TextDocumentView, TimePanel, TimeSeriesView, Vertical,
};
use rerun::sink::{FileSink, GrpcSink, LogSink};
use rerun::{
    Arrows3D, Color, LineStrips2D, LineStrips3D, Points2D, Points3D, Radius, RecordingStream,
    RecordingStreamBuilder, Scalars, SeriesLines, TextDocument, TimeColumn, ViewCoordinates,
};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// The application id of lvwind's recordings.
pub const APPLICATION_ID: &str = "lvwind";

/// The one timeline: flight time, a duration in seconds.
pub const TIMELINE: &str = "flight_time";

/// Every entity path of the recording, in one place.
pub mod paths {
    /// Root of the vehicle in body axes (origin at the gimbal, x to the nose).
    pub const VEHICLE: &str = "vehicle";
    /// The deformed centreline, one segment per beam element, coloured by bending moment.
    pub const CENTRELINE: &str = "vehicle/centreline";
    /// The outline (cylinder and cone), bent with the centreline.
    pub const OUTLINE: &str = "vehicle/outline";
    /// The undeformed outline (static, faint).
    pub const OUTLINE_UNDEFORMED: &str = "vehicle/outline_undeformed";
    /// The slosh masses at their displaced positions.
    pub const SLOSH: &str = "vehicle/slosh";
    /// The thrust of the gimbaled engine.
    pub const THRUST: &str = "vehicle/thrust";
    /// The velocity relative to the air.
    pub const AIR_VELOCITY: &str = "vehicle/air_velocity";
    /// The wind at the vehicle.
    pub const WIND: &str = "vehicle/wind";
    /// Marked stations: load station, gyros (static).
    pub const STATIONS: &str = "vehicle/stations";

    /// Root of the world frame (X downrange, Z up).
    pub const WORLD: &str = "world";
    /// The trajectory (static).
    pub const TRAJECTORY: &str = "world/trajectory";
    /// The vehicle's position.
    pub const WORLD_VEHICLE: &str = "world/vehicle";
    /// The in-plane wind profile against altitude, as a line (static).
    pub const WIND_PROFILE: &str = "world/wind_profile";
    /// The in-plane wind profile as arrows (static).
    pub const WIND_PROFILE_ARROWS: &str = "world/wind_profile/arrows";
    /// The wind at the vehicle's current altitude, on the profile.
    pub const WIND_PROFILE_MARK: &str = "world/wind_profile/at_vehicle";
    /// A line from the profile to the vehicle at its current altitude.
    pub const ALTITUDE_MARK: &str = "world/altitude_mark";

    /// Root of the bending moment along the body (2-D).
    pub const LOADS_ALONG_BODY: &str = "loads_along_body";
    /// The flexible vehicle's distribution at each sample.
    pub const MOMENT_FLEXIBLE: &str = "loads_along_body/flexible";
    /// The rigid vehicle's distribution at each sample.
    pub const MOMENT_RIGID: &str = "loads_along_body/rigid";
    /// The envelope of the flexible distribution over the flight (static).
    pub const MOMENT_ENVELOPE: &str = "loads_along_body/envelope";
    /// Axes, scale marks and the load station (static).
    pub const MOMENT_AXES: &str = "loads_along_body/axes";
    /// Scale labels (static).
    pub const MOMENT_LABELS: &str = "loads_along_body/labels";
    /// The value at the load station, labelled.
    pub const MOMENT_AT_STATION: &str = "loads_along_body/at_station";

    /// Root of the time series.
    pub const PLOTS: &str = "plots";
    /// Altitude (m).
    pub const ALTITUDE: &str = "plots/flight/altitude";
    /// Mach number.
    pub const MACH: &str = "plots/flight/mach";
    /// Dynamic pressure (Pa).
    pub const DYNAMIC_PRESSURE: &str = "plots/flight/dynamic_pressure";
    /// Angles of attack (deg).
    pub const ANGLES_OF_ATTACK: &str = "plots/aero";
    /// Rigid angle of attack alpha (deg).
    pub const ALPHA: &str = "plots/aero/alpha";
    /// Wind-induced angle of attack alpha_w (deg).
    pub const ALPHA_WIND: &str = "plots/aero/alpha_w";
    /// Total angle of attack (deg).
    pub const ALPHA_TOTAL: &str = "plots/aero/alpha_total";
    /// q alpha (Pa deg).
    pub const Q_ALPHA: &str = "plots/loads/q_alpha";
    /// Bending moments at the load station.
    pub const BENDING_MOMENT: &str = "plots/loads/bending_moment";
    /// Bending moment at the load station, flexible, force summation (N m).
    pub const BENDING_MOMENT_FLEXIBLE: &str = "plots/loads/bending_moment/flexible";
    /// Bending moment at the load station, flexible, mode-displacement check (N m).
    pub const BENDING_MOMENT_MODAL: &str = "plots/loads/bending_moment/mode_displacement";
    /// Bending moment at the load station, rigid comparison (N m).
    pub const BENDING_MOMENT_RIGID: &str = "plots/loads/bending_moment/rigid";
    /// Attitude.
    pub const ATTITUDE: &str = "plots/control/attitude";
    /// Attitude theta (deg).
    pub const THETA: &str = "plots/control/attitude/theta";
    /// Attitude command theta_c (deg).
    pub const THETA_COMMAND: &str = "plots/control/attitude/theta_c";
    /// Gimbal.
    pub const GIMBAL: &str = "plots/control/gimbal";
    /// Gimbal angle delta (deg).
    pub const GIMBAL_ANGLE: &str = "plots/control/gimbal/delta";
    /// Autopilot command beta_c (deg).
    pub const GIMBAL_COMMAND: &str = "plots/control/gimbal/beta_c";
    /// Modal coordinates: `plots/modes/q1` ... (mm).
    pub const MODES: &str = "plots/modes";
    /// Slosh coordinates: `plots/slosh/xi1` ... (mm).
    pub const SLOSH_PLOTS: &str = "plots/slosh";
    /// Wind at the vehicle (m/s).
    pub const WIND_AT_VEHICLE: &str = "plots/wind/at_vehicle";
    /// Explanatory text.
    pub const ABOUT: &str = "about";

    /// The path of modal coordinate `i` (0-based): `plots/modes/q{i+1}`.
    pub fn mode(i: usize) -> String {
        format!("{MODES}/q{}", i + 1)
    }

    /// The path of slosh coordinate `k` (0-based): `plots/slosh/xi{k+1}`.
    pub fn slosh(k: usize) -> String {
        format!("{SLOSH_PLOTS}/xi{}", k + 1)
    }
}

/// How the recording draws the vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordOptions {
    /// Factor on the lateral elastic deflection and the slosh displacement in the vehicle
    /// view (1 draws them true).
    pub deflection_scale: f64,
    /// Factor on the gimbal angle in the vehicle view.
    pub gimbal_angle_scale: f64,
    /// Length of the air-relative velocity arrow (m).
    pub air_velocity_arrow_m: f64,
    /// The wind arrow is the distance the wind covers in this time (s): W times this long.
    pub wind_arrow_s: f64,
    /// Length of the thrust arrow at the flight's largest thrust (m).
    pub thrust_arrow_m: f64,
}

impl Default for RecordOptions {
    fn default() -> Self {
        RecordOptions {
            deflection_scale: 20.0,
            gimbal_angle_scale: 10.0,
            air_velocity_arrow_m: 8.0,
            wind_arrow_s: 0.15,
            thrust_arrow_m: 10.0,
        }
    }
}

impl RecordOptions {
    fn check(&self) -> Result<(), RecordError> {
        let ok = |x: f64| x.is_finite() && x >= 0.0;
        if ok(self.deflection_scale)
            && ok(self.gimbal_angle_scale)
            && ok(self.air_velocity_arrow_m)
            && ok(self.wind_arrow_s)
            && ok(self.thrust_arrow_m)
        {
            Ok(())
        } else {
            Err(RecordError::Options(format!(
                "the drawing scales must be finite and not negative: {self:?}"
            )))
        }
    }
}

/// Where a recording goes: any combination of a file, a spawned viewer and a running one.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Destinations {
    /// Write the recording to this `.rrd` file, atomically.
    pub save: Option<PathBuf>,
    /// Spawn a Rerun viewer (the `rerun` program on PATH) and stream to it.
    pub spawn: bool,
    /// Stream to a running viewer at this URL (`rerun+http://127.0.0.1:9876/proxy`).
    pub connect: Option<String>,
}

impl Destinations {
    /// True when there is nowhere to send the recording.
    pub fn is_empty(&self) -> bool {
        self.save.is_none() && !self.spawn && self.connect.is_none()
    }
}

/// A recording that could not be made.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// Bad drawing options or an empty trajectory.
    #[error("recording: {0}")]
    Options(String),
    /// The mode shapes could not be recomputed.
    #[error("recording: the mode shapes of a snapshot: {0}")]
    Modes(#[from] StructureError),
    /// The recording stream failed.
    #[error("recording: {0}")]
    Stream(#[from] rerun::RecordingStreamError),
    /// Data could not be serialized.
    #[error("recording: {0}")]
    Serialization(#[from] rerun::SerializationError),
    /// The file could not be created or completed.
    #[error("{path}: cannot write the recording: {message}")]
    File {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// A viewer could not be spawned or reached.
    #[error("recording: {0}")]
    Viewer(String),
}

/// What [`record_flight`] logged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RecordSummary {
    /// Samples of the flight (rows on the timeline).
    pub samples: usize,
    /// Samples of the rigid comparison.
    pub rigid_samples: usize,
}

// ---------------------------------------------------------------------------------------
// Geometry

/// The mode shapes phi_i at the grid edges of every snapshot of a vehicle, recomputed once
/// from the snapshot's beam with [`free_free_modes`] (the snapshots keep them at the segment
/// midpoints only), and interpolated in time exactly as the flight interpolates the
/// snapshots ([`Vehicle::snapshot_pair`]).
#[derive(Debug, Clone)]
pub struct EdgeShapes {
    /// phi_i(s_j) per snapshot, indexed `[snapshot][mode][edge]`.
    shapes: Vec<Vec<Vec<f64>>>,
}

impl EdgeShapes {
    /// Computes the shapes of `vehicle`'s snapshots at its grid edges.
    pub fn compute(vehicle: &Vehicle) -> Result<EdgeShapes, StructureError> {
        let mut shapes = Vec::with_capacity(vehicle.snapshots.len());
        for snap in &vehicle.snapshots {
            let modes = free_free_modes(&vehicle.beam(snap.time_s), snap.modes)?;
            shapes.push(
                (0..snap.modes)
                    .map(|i| {
                        vehicle
                            .grid
                            .edges
                            .iter()
                            .map(|&s| modes.shape(i, s))
                            .collect()
                    })
                    .collect(),
            );
        }
        Ok(EdgeShapes { shapes })
    }

    /// phi_i at the grid edges at time `t` (linear between snapshots), indexed `[mode][edge]`.
    pub fn at(&self, vehicle: &Vehicle, t: f64) -> Vec<Vec<f64>> {
        let (a, b, f) = vehicle.snapshot_pair(t);
        let index = |x: &crate::vehicle::mass::Snapshot| {
            vehicle
                .snapshots
                .iter()
                .position(|s| std::ptr::eq(s, x))
                .expect("a snapshot of the vehicle")
        };
        let (ia, ib) = (index(a), index(b));
        self.shapes[ia]
            .iter()
            .zip(&self.shapes[ib])
            .map(|(pa, pb)| {
                pa.iter()
                    .zip(pb)
                    .map(|(x, y)| (1.0 - f) * x + f * y)
                    .collect()
            })
            .collect()
    }

    /// The elastic deflection u(s_j) = sum_i phi_i(s_j) q_i at the grid edges (m) at time
    /// `t` for the modal coordinates `q`.
    pub fn deflection(&self, vehicle: &Vehicle, t: f64, q: &[f64]) -> Vec<f64> {
        let phi = self.at(vehicle, t);
        let mut u = vec![0.0; vehicle.grid.edges.len()];
        for (shape, qi) in phi.iter().zip(q) {
            for (uj, p) in u.iter_mut().zip(shape) {
                *uj += p * qi;
            }
        }
        u
    }
}

/// Snapshot values interpolated at `t` the way the flight does: (1 - f) a + f b.
fn lerp_snap(vehicle: &Vehicle, t: f64, f: impl Fn(&crate::vehicle::mass::Snapshot) -> f64) -> f64 {
    let (a, b, w) = vehicle.snapshot_pair(t);
    (1.0 - w) * f(a) + w * f(b)
}

/// Outline radius at station `s` (m): the cylinder, then the cone to the tip.
fn outline_radius(v: &Vehicle, s: f64) -> f64 {
    let r = 0.5 * v.diameter_m;
    let cone_base = v.length_m - v.nose_cone_length_m;
    if s <= cone_base || v.nose_cone_length_m <= 0.0 {
        r
    } else {
        r * ((v.length_m - s) / v.nose_cone_length_m).max(0.0)
    }
}

/// The outline of the body with the centreline at lateral positions `y` (drawn) over the
/// stations `s`: up one side, over the tip, down the other and across the base, with each
/// side offset along the local normal of the drawn centreline.
fn outline(v: &Vehicle, s: &[f64], y: &[f64]) -> Vec<[f32; 3]> {
    let n = s.len();
    let normal = |j: usize| {
        let (a, b) = (j.saturating_sub(1), (j + 1).min(n - 1));
        let (dx, dy) = (s[b] - s[a], y[b] - y[a]);
        let l = dx.hypot(dy).max(1e-12);
        (-dy / l, dx / l)
    };
    let mut pts = Vec::with_capacity(2 * n + 1);
    for j in 0..n {
        let (nx, ny) = normal(j);
        let r = outline_radius(v, s[j]);
        pts.push([(s[j] + r * nx) as f32, (y[j] + r * ny) as f32, 0.0]);
    }
    for j in (0..n).rev() {
        let (nx, ny) = normal(j);
        let r = outline_radius(v, s[j]);
        pts.push([(s[j] - r * nx) as f32, (y[j] - r * ny) as f32, 0.0]);
    }
    pts.push(pts[0]);
    pts
}

/// The stations of the outline: the grid edges with the cone base inserted, and the
/// interpolation weights from the edges: (station, edge index j, weight of edge j + 1).
fn outline_stations(v: &Vehicle) -> Vec<(f64, usize, f64)> {
    let e = &v.grid.edges;
    let cone_base = v.length_m - v.nose_cone_length_m;
    let mut out = Vec::with_capacity(e.len() + 1);
    for j in 0..e.len() {
        // every other edge is smooth enough for the outline and halves its data
        if j % 2 == 0 || j + 1 == e.len() || (e[j] - cone_base).abs() < 1e-9 {
            out.push((e[j], j, 0.0));
        }
        if j + 1 < e.len() && e[j] < cone_base && cone_base < e[j + 1] {
            let f = (cone_base - e[j]) / (e[j + 1] - e[j]);
            if f > 1e-9 && f < 1.0 - 1e-9 {
                out.push((cone_base, j, f));
            }
        }
    }
    out
}

fn interpolate_edges(values: &[f64], stations: &[(f64, usize, f64)]) -> Vec<f64> {
    stations
        .iter()
        .map(|&(_, j, f)| {
            if f == 0.0 {
                values[j]
            } else {
                (1.0 - f) * values[j] + f * values[j + 1]
            }
        })
        .collect()
}

/// Diverging colour of a bending moment: `x` = M / M_peak, blue (-1) through light grey (0)
/// to red (+1).
pub fn moment_color(x: f64) -> Color {
    let x = if x.is_finite() {
        x.clamp(-1.0, 1.0)
    } else {
        0.0
    };
    let grey = [215.0, 215.0, 215.0];
    let end = if x < 0.0 {
        [40.0, 100.0, 235.0]
    } else {
        [235.0, 45.0, 35.0]
    };
    let a = x.abs();
    let c = |k: usize| (grey[k] + a * (end[k] - grey[k])).round() as u8;
    Color::from_rgb(c(0), c(1), c(2))
}

/// A round step of about a fifth of `range`: 1, 2 or 5 times a power of ten.
fn nice_step(range: f64) -> f64 {
    if !(range > 0.0) || !range.is_finite() {
        return 1.0;
    }
    let raw = range / 5.0;
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    p * if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    }
}

/// A bending moment as text with a metric prefix: `-1.37 MN m`.
fn moment_text(m: f64) -> String {
    let a = m.abs();
    if a >= 1e6 {
        format!("{:.2} MN m", m / 1e6)
    } else if a >= 1e3 {
        format!("{:.0} kN m", m / 1e3)
    } else {
        format!("{m:.0} N m")
    }
}

// ---------------------------------------------------------------------------------------
// Logging

fn time_column(samples: &[Sample]) -> TimeColumn {
    TimeColumn::new_duration_secs(TIMELINE, samples.iter().map(|s| s.time_s))
}

/// Rows per chunk of the per-sample columns. One chunk per entity is fastest to write, but
/// the official checker (`rerun rrd verify`) takes a time quadratic in a chunk's rows for
/// list components (an hour for 9,000 rows of line strips); chunks of this size keep it to
/// seconds and add about a tenth of a second to writing a 9,000-sample flight.
pub const CHUNK_ROWS: usize = 128;

/// Sends per-sample columns of `path` in chunks of [`CHUNK_ROWS`] rows: `build` makes the
/// component columns of a range of samples.
fn send_rows<I>(
    rec: &RecordingStream,
    path: &str,
    samples: &[Sample],
    build: impl Fn(std::ops::Range<usize>) -> Result<I, RecordError>,
) -> Result<(), RecordError>
where
    I: IntoIterator<Item = rerun::SerializedComponentColumn>,
{
    let n = samples.len();
    let mut start = 0;
    while start < n {
        let r = start..(start + CHUNK_ROWS).min(n);
        rec.send_columns(path, [time_column(&samples[r.clone()])], build(r.clone())?)?;
        start = r.end;
    }
    Ok(())
}

/// One time series: an entity, a name with its unit, a colour.
struct Series<'a> {
    path: String,
    name: String,
    color: Color,
    samples: &'a [Sample],
    value: Box<dyn Fn(&Sample) -> f64 + 'a>,
}

fn rgb(c: u32) -> Color {
    Color::from_rgb((c >> 16) as u8, (c >> 8) as u8, c as u8)
}

const PALETTE: [u32; 6] = [0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd, 0x8c564b];

fn send_series(rec: &RecordingStream, s: &Series<'_>) -> Result<(), RecordError> {
    rec.log_static(
        s.path.as_str(),
        &SeriesLines::new()
            .with_names([s.name.as_str()])
            .with_colors([s.color])
            .with_widths([if s.path == paths::BENDING_MOMENT_FLEXIBLE {
                3.0
            } else {
                1.5
            }]),
    )?;
    let values: Vec<f64> = s.samples.iter().map(|x| (s.value)(x)).collect();
    rec.send_columns(
        s.path.as_str(),
        [time_column(s.samples)],
        Scalars::new(values).columns_of_unit_batches()?,
    )?;
    Ok(())
}

fn time_series<'a>(
    vehicle: &Vehicle,
    flight: &'a Trajectory,
    rigid: Option<&'a Trajectory>,
) -> Vec<Series<'a>> {
    let f = &flight.samples;
    let deg = |x: f64| x.to_degrees();
    let station = flight.load_station_m;
    let mut v: Vec<Series<'a>> = Vec::new();
    let mut add = |path: &str,
                   name: String,
                   color: u32,
                   samples: &'a [Sample],
                   value: Box<dyn Fn(&Sample) -> f64 + 'a>| {
        v.push(Series {
            path: path.to_string(),
            name,
            color: rgb(color),
            samples,
            value,
        })
    };
    add(
        paths::ALTITUDE,
        "altitude (m)".into(),
        0x1f77b4,
        f,
        Box::new(|s| s.altitude_m),
    );
    add(
        paths::MACH,
        "Mach number".into(),
        0x2ca02c,
        f,
        Box::new(|s| s.mach),
    );
    add(
        paths::DYNAMIC_PRESSURE,
        "dynamic pressure q (Pa)".into(),
        0x9467bd,
        f,
        Box::new(|s| s.dynamic_pressure_pa),
    );
    add(
        paths::ALPHA,
        "alpha, rigid (deg)".into(),
        0x1f77b4,
        f,
        Box::new(move |s| deg(s.alpha_rad)),
    );
    add(
        paths::ALPHA_WIND,
        "alpha_w, wind-induced (deg)".into(),
        0xff7f0e,
        f,
        Box::new(move |s| deg(s.alpha_wind_rad)),
    );
    add(
        paths::ALPHA_TOTAL,
        "alpha total (deg)".into(),
        0x7f7f7f,
        f,
        Box::new(move |s| deg(s.alpha_total_rad)),
    );
    add(
        paths::Q_ALPHA,
        "q alpha total (Pa deg)".into(),
        0xd62728,
        f,
        Box::new(move |s| s.dynamic_pressure_pa * deg(s.alpha_total_rad)),
    );
    add(
        paths::BENDING_MOMENT_FLEXIBLE,
        format!("M at {station:.1} m, flexible (N m)"),
        0xd62728,
        f,
        Box::new(|s| s.bending_moment_n_m),
    );
    add(
        paths::BENDING_MOMENT_MODAL,
        format!("M at {station:.1} m, mode-displacement check (N m)"),
        0xff9896,
        f,
        Box::new(|s| s.bending_moment_modal_n_m),
    );
    if let Some(r) = rigid {
        add(
            paths::BENDING_MOMENT_RIGID,
            format!("M at {station:.1} m, rigid (N m)"),
            0x1f77b4,
            &r.samples,
            Box::new(|s| s.bending_moment_n_m),
        );
    }
    add(
        paths::THETA,
        "theta (deg)".into(),
        0x1f77b4,
        f,
        Box::new(move |s| deg(s.theta_rad)),
    );
    add(
        paths::THETA_COMMAND,
        "theta_c, command (deg)".into(),
        0x7f7f7f,
        f,
        Box::new(move |s| deg(s.theta_command_rad)),
    );
    add(
        paths::GIMBAL_ANGLE,
        "gimbal angle delta (deg)".into(),
        0xff7f0e,
        f,
        Box::new(move |s| deg(s.gimbal_rad)),
    );
    add(
        paths::GIMBAL_COMMAND,
        "autopilot command beta_c (deg)".into(),
        0x7f7f7f,
        f,
        Box::new(move |s| deg(s.gimbal_command_rad)),
    );
    for i in 0..flight.modes {
        let hz = vehicle.snapshots[0].frequency_hz(i);
        add(
            &paths::mode(i),
            format!("q{} (mm at the nose; {hz:.2} Hz at lift-off)", i + 1),
            PALETTE[i % PALETTE.len()],
            f,
            Box::new(move |s| 1e3 * s.modal_m[i]),
        );
    }
    for k in 0..flight.slosh {
        let name = vehicle
            .tanks
            .get(k)
            .map(|t| t.name.as_str())
            .unwrap_or("tank");
        add(
            &paths::slosh(k),
            format!("xi{} (mm), {name}", k + 1),
            PALETTE[(k + 1) % PALETTE.len()],
            f,
            Box::new(move |s| 1e3 * s.slosh_m[k]),
        );
    }
    add(
        paths::WIND_AT_VEHICLE,
        "in-plane wind at the vehicle W (m/s, tailwind +)".into(),
        0x17becf,
        f,
        Box::new(|s| s.wind_m_s),
    );
    v
}

/// Logs `flight` (and its rigid comparison) into `rec`: the vehicle in body axes, the
/// environment, the bending moment along the body and the time series; see the module
/// documentation for what each entity shows. `profile` is the wind profile flown (None:
/// calm air). Nothing but static data and columns is sent: the stream's own time is not
/// touched.
pub fn record_flight(
    rec: &RecordingStream,
    vehicle: &Vehicle,
    profile: Option<&WindProfile>,
    flight: &Trajectory,
    rigid: Option<&Trajectory>,
    options: &RecordOptions,
) -> Result<RecordSummary, RecordError> {
    options.check()?;
    if flight.samples.is_empty() {
        return Err(RecordError::Options("the trajectory has no samples".into()));
    }
    let shapes = EdgeShapes::compute(vehicle)?;
    // the light data first: a viewer that streams the recording shows the plots at once
    log_about(rec, vehicle, flight, rigid, options)?;
    for s in time_series(vehicle, flight, rigid) {
        send_series(rec, &s)?;
    }
    log_world(rec, profile, flight)?;
    log_moment_along_body(rec, vehicle, flight, rigid)?;
    log_vehicle(rec, vehicle, &shapes, flight, options)?;
    Ok(RecordSummary {
        samples: flight.samples.len(),
        rigid_samples: rigid.map_or(0, |r| r.samples.len()),
    })
}

fn log_about(
    rec: &RecordingStream,
    vehicle: &Vehicle,
    flight: &Trajectory,
    rigid: Option<&Trajectory>,
    o: &RecordOptions,
) -> Result<(), RecordError> {
    let last = flight.samples.last().expect("checked");
    let text = format!(
        "# {vehicle} through {profile}\n\n\
         Flight of {t:.1} s ({n} samples), ended by {stop:?}. Timeline `{TIMELINE}` (s).\n\n\
         **Vehicle view** (body axes; origin at the gimbal, the nose up, y to the left; metres): \
         the centreline is coloured by the local bending moment (blue negative, red positive, \
         full colour at the flight's peak |M|), the lateral deflection and the slosh \
         displacements are magnified **x{a}**, the gimbal angle **x{g}**. The thrust arrow ends \
         at the gimbal. From the nose, the direction of the velocity relative to the air \
         (alpha true); beside the body at the CG, the wind at the vehicle ({vs} m per m/s).\n\n\
         **Bending moment along the body**: station up, moment across; orange the flexible \
         vehicle now, {rigid}grey the envelope of the flight; the line marks the load station \
         ({station:.1} m).\n\n\
         **Trajectory and wind**: X downrange, Z up (m); the in-plane wind profile as flown \
         beside the pad, the vehicle's altitude marked on it.\n\n\
         **Plots**: loads (bending moment at the load station), control (gimbal), bending \
         modes (q_i, mm at the nose), slosh (xi_k, mm), and tabs with the rest.",
        vehicle = vehicle.name,
        profile = flight.profile.as_deref().unwrap_or("calm air"),
        t = last.time_s,
        n = flight.samples.len(),
        stop = flight.stop,
        a = o.deflection_scale,
        g = o.gimbal_angle_scale,
        vs = o.wind_arrow_s,
        rigid = if rigid.is_some() {
            "blue the rigid vehicle now, "
        } else {
            ""
        },
        station = flight.load_station_m,
    );
    rec.log_static(paths::ABOUT, &TextDocument::from_markdown(text))?;
    Ok(())
}

fn log_vehicle(
    rec: &RecordingStream,
    vehicle: &Vehicle,
    shapes: &EdgeShapes,
    flight: &Trajectory,
    o: &RecordOptions,
) -> Result<(), RecordError> {
    let samples = &flight.samples;
    let n = samples.len();
    let edges = &vehicle.grid.edges;
    let ne = edges.len();
    let a = o.deflection_scale;
    let len = vehicle.length_m;
    rec.log_static(paths::VEHICLE, &ViewCoordinates::ULB())?;

    // static: the undeformed outline and the marked stations
    let ost = outline_stations(vehicle);
    let os: Vec<f64> = ost.iter().map(|x| x.0).collect();
    rec.log_static(
        paths::OUTLINE_UNDEFORMED,
        &LineStrips3D::new([outline(vehicle, &os, &vec![0.0; os.len()])])
            .with_colors([Color::from_rgb(90, 90, 90)])
            .with_radii([Radius::new_ui_points(0.75)]),
    )?;
    let c = &vehicle.control;
    let r = 0.5 * vehicle.diameter_m;
    let mut marks = vec![(
        flight.load_station_m,
        format!("load station {:.1} m", flight.load_station_m),
    )];
    if (c.attitude_sensor_station_m - c.rate_sensor_station_m).abs() < 1e-9 {
        marks.push((
            c.attitude_sensor_station_m,
            format!("gyros {:.1} m", c.attitude_sensor_station_m),
        ));
    } else {
        marks.push((c.attitude_sensor_station_m, "attitude gyro".into()));
        marks.push((c.rate_sensor_station_m, "rate gyro".into()));
    }
    rec.log_static(
        paths::STATIONS,
        &Points3D::new(
            marks
                .iter()
                .map(|(s, _)| [*s as f32, -(1.6 * r) as f32, 0.0]),
        )
        .with_labels(marks.iter().map(|(_, l)| l.as_str()))
        .with_colors([Color::from_rgb(160, 160, 160)])
        .with_radii([Radius::new_ui_points(3.0)]),
    )?;

    // per sample
    let peak = samples
        .iter()
        .flat_map(|s| s.bending_moment_distribution_n_m.iter())
        .fold(0.0f64, |m, x| m.max(x.abs()))
        .max(1e-9);
    let t_max = samples
        .iter()
        .fold(0.0f64, |m, s| m.max(s.thrust_n))
        .max(1e-9);
    let nk = flight.slosh;
    let m_max = samples
        .iter()
        .flat_map(|s| s.slosh_mass_kg[..nk].iter())
        .fold(0.0f64, |m, x| m.max(*x))
        .max(1e-9);
    let slosh_r0 = 0.6 * vehicle.tanks.iter().map(|t| t.radius_m).fold(0.0, f64::max);

    let mut segments: Vec<[[f32; 3]; 2]> = Vec::with_capacity(n * (ne - 1));
    let mut seg_colors: Vec<Color> = Vec::with_capacity(n * (ne - 1));
    let mut outlines: Vec<Vec<[f32; 3]>> = Vec::with_capacity(n);
    let mut slosh_pos: Vec<[f32; 3]> = Vec::with_capacity(n * nk);
    let mut slosh_radii: Vec<Radius> = Vec::with_capacity(n * nk);
    let mut thrust = (Vec::with_capacity(n), Vec::with_capacity(n));
    let mut air = (Vec::with_capacity(n), Vec::with_capacity(n));
    let mut wind = (Vec::with_capacity(n), Vec::with_capacity(n));
    let mut air_labels = Vec::with_capacity(n);
    let mut wind_labels = Vec::with_capacity(n);
    for s in samples {
        let t = s.time_s;
        let u = shapes.deflection(vehicle, t, &s.modal_m[..flight.modes]);
        let y: Vec<f64> = u.iter().map(|x| a * x).collect();
        let m = &s.bending_moment_distribution_n_m;
        for j in 0..ne - 1 {
            segments.push([
                [edges[j] as f32, y[j] as f32, 0.0],
                [edges[j + 1] as f32, y[j + 1] as f32, 0.0],
            ]);
            let mj = match (m.get(j), m.get(j + 1)) {
                (Some(p), Some(q)) => 0.5 * (p + q),
                _ => 0.0,
            };
            seg_colors.push(moment_color(mj / peak));
        }
        outlines.push(outline(vehicle, &os, &interpolate_edges(&y, &ost)));
        for k in 0..nk {
            let phi: f64 = (0..flight.modes)
                .map(|i| lerp_snap(vehicle, t, |x| x.slosh[k].phi[i]) * s.modal_m[i])
                .sum();
            let yk = phi + s.slosh_m[k];
            slosh_pos.push([s.slosh_station_m[k] as f32, (a * yk) as f32, 0.0]);
            slosh_radii.push(Radius::new_scene_units(
                (slosh_r0 * (s.slosh_mass_kg[k] / m_max).max(0.0).cbrt()) as f32,
            ));
        }
        // thrust: T (cos psi, -sin psi), psi = delta + sigma, drawn magnified
        let sigma: f64 = (0..flight.modes)
            .map(|i| lerp_snap(vehicle, t, |x| x.gimbal[i][1]) * s.modal_m[i])
            .sum();
        let psi = o.gimbal_angle_scale * s.gimbal_rad + a * sigma;
        let l = o.thrust_arrow_m * (s.thrust_n / t_max).max(0.0);
        let d = [l * psi.cos(), -l * psi.sin()];
        thrust.0.push([(-d[0]) as f32, (y[0] - d[1]) as f32, 0.0]);
        thrust.1.push([d[0] as f32, d[1] as f32, 0.0]);
        // the air-relative velocity from the nose, the wind beside the body at the CG
        let nose = [len, y[ne - 1]];
        let la = if s.airspeed_m_s > 1e-3 {
            o.air_velocity_arrow_m
        } else {
            0.0
        };
        let va = [la * s.alpha_total_rad.cos(), -la * s.alpha_total_rad.sin()];
        let kw = o.wind_arrow_s * s.wind_m_s;
        let w = [kw * s.theta_rad.cos(), -kw * s.theta_rad.sin()];
        air.0.push([nose[0] as f32, nose[1] as f32, 0.0]);
        air.1.push([va[0] as f32, va[1] as f32, 0.0]);
        wind.0.push([s.cg_station_m as f32, (-2.0 * r) as f32, 0.0]);
        wind.1.push([w[0] as f32, w[1] as f32, 0.0]);
        air_labels.push(format!(
            "air-relative {:.0} m/s, alpha {:+.2} deg",
            s.airspeed_m_s,
            s.alpha_total_rad.to_degrees()
        ));
        wind_labels.push(format!("wind {:.1} m/s", s.wind_m_s));
    }

    rec.log_static(
        paths::CENTRELINE,
        &LineStrips3D::update_fields().with_radii([Radius::new_ui_points(2.5)]),
    )?;
    let m = ne - 1;
    send_rows(rec, paths::CENTRELINE, samples, |r| {
        Ok(
            LineStrips3D::new(segments[r.start * m..r.end * m].iter().copied())
                .with_colors(seg_colors[r.start * m..r.end * m].iter().copied())
                .columns(std::iter::repeat_n(m, r.len()))?,
        )
    })?;
    rec.log_static(
        paths::OUTLINE,
        &LineStrips3D::update_fields()
            .with_radii([Radius::new_ui_points(1.2)])
            .with_colors([Color::from_rgb(200, 200, 200)]),
    )?;
    send_rows(rec, paths::OUTLINE, samples, |r| {
        Ok(LineStrips3D::new(outlines[r].iter()).columns_of_unit_batches()?)
    })?;
    if nk > 0 {
        let colors: Vec<Color> = (0..nk)
            .map(|k| match vehicle.tanks.get(k).map(|t| t.role) {
                Some(crate::vehicle::definition::PropellantRole::Oxidizer) => {
                    Color::from_rgb(120, 190, 255)
                }
                _ => Color::from_rgb(255, 170, 60),
            })
            .collect();
        rec.log_static(
            paths::SLOSH,
            &Points3D::update_fields()
                .with_colors(colors)
                .with_labels((0..nk).map(|k| {
                    vehicle
                        .tanks
                        .get(k)
                        .map(|t| format!("slosh: {}", t.name))
                        .unwrap_or_default()
                })),
        )?;
        send_rows(rec, paths::SLOSH, samples, |r| {
            Ok(
                Points3D::new(slosh_pos[r.start * nk..r.end * nk].iter().copied())
                    .with_radii(slosh_radii[r.start * nk..r.end * nk].iter().copied())
                    .columns(std::iter::repeat_n(nk, r.len()))?,
            )
        })?;
    }
    let arrow_style = |path: &str, color: Color, label: Option<String>| {
        let mut a = Arrows3D::update_fields()
            .with_colors([color])
            .with_radii([Radius::new_ui_points(2.0)]);
        if let Some(l) = label {
            a = a.with_labels([l]);
        }
        rec.log_static(path, &a)
    };
    arrow_style(
        paths::THRUST,
        Color::from_rgb(255, 200, 40),
        Some(format!("thrust (gimbal angle x{})", o.gimbal_angle_scale)),
    )?;
    send_rows(rec, paths::THRUST, samples, |r| {
        Ok(Arrows3D::from_vectors(thrust.1[r.clone()].iter().copied())
            .with_origins(thrust.0[r].iter().copied())
            .columns_of_unit_batches()?)
    })?;
    arrow_style(paths::AIR_VELOCITY, Color::from_rgb(80, 220, 120), None)?;
    send_rows(rec, paths::AIR_VELOCITY, samples, |r| {
        Ok(Arrows3D::from_vectors(air.1[r.clone()].iter().copied())
            .with_origins(air.0[r.clone()].iter().copied())
            .with_labels(air_labels[r].iter().map(String::as_str))
            .columns_of_unit_batches()?)
    })?;
    arrow_style(paths::WIND, Color::from_rgb(40, 200, 255), None)?;
    send_rows(rec, paths::WIND, samples, |r| {
        Ok(Arrows3D::from_vectors(wind.1[r.clone()].iter().copied())
            .with_origins(wind.0[r.clone()].iter().copied())
            .with_labels(wind_labels[r].iter().map(String::as_str))
            .columns_of_unit_batches()?)
    })?;
    Ok(())
}

fn log_world(
    rec: &RecordingStream,
    profile: Option<&WindProfile>,
    flight: &Trajectory,
) -> Result<(), RecordError> {
    let samples = &flight.samples;
    rec.log_static(paths::WORLD, &ViewCoordinates::RIGHT_HAND_Z_UP())?;
    let path: Vec<[f32; 3]> = samples
        .iter()
        .map(|s| [s.downrange_m as f32, 0.0, s.altitude_m as f32])
        .collect();
    rec.log_static(
        paths::TRAJECTORY,
        &LineStrips3D::new([path.clone()])
            .with_colors([Color::from_rgb(230, 230, 230)])
            .with_radii([Radius::new_ui_points(1.5)])
            .with_labels(["trajectory"]),
    )?;
    rec.log_static(
        paths::WORLD_VEHICLE,
        &Points3D::update_fields()
            .with_colors([Color::from_rgb(255, 120, 40)])
            .with_radii([Radius::new_ui_points(6.0)]),
    )?;
    send_rows(rec, paths::WORLD_VEHICLE, samples, |r| {
        Ok(Points3D::new(path[r].iter().copied()).columns_of_unit_batches()?)
    })?;
    let Some(p) = profile else {
        return Ok(());
    };
    // the in-plane wind as flown, against altitude, beside the pad
    let mode = flight.options.model.wind_mode;
    let scale = flight.options.model.wind_scale;
    let top = p.top_m();
    let hmax = samples.iter().fold(top, |m, s| m.max(s.altitude_m));
    let mut alts: Vec<f64> = vec![0.0];
    alts.extend(p.altitudes_m().iter().copied().filter(|&h| h > 0.0));
    if hmax > top + 1.0 {
        alts.push(hmax);
    }
    let w: Vec<f64> = alts.iter().map(|&h| scale * p.in_plane(h, mode)).collect();
    let wmax = w.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-6);
    // a metre per m/s such that the strongest wind spans a quarter of the height
    let k = 0.25 * hmax / wmax;
    let x0 = -(k * wmax) - 0.05 * hmax;
    let line: Vec<[f32; 3]> = alts
        .iter()
        .zip(&w)
        .map(|(h, w)| [(x0 + k * w) as f32, 0.0, *h as f32])
        .collect();
    rec.log_static(
        paths::WIND_PROFILE,
        &LineStrips3D::new([
            line,
            vec![[x0 as f32, 0.0, 0.0], [x0 as f32, 0.0, hmax as f32]],
        ])
        .with_colors([
            Color::from_rgb(40, 200, 255),
            Color::from_rgb(110, 110, 110),
        ])
        .with_radii([Radius::new_ui_points(1.5), Radius::new_ui_points(0.75)])
        .with_labels([
            format!("in-plane wind W(h) as flown, {k:.0} m per m/s"),
            "W = 0".to_string(),
        ]),
    )?;
    let every = (alts.len() / 40).max(1);
    let arrows: Vec<(f64, f64)> = alts
        .iter()
        .zip(&w)
        .step_by(every)
        .map(|(h, w)| (*h, *w))
        .collect();
    rec.log_static(
        paths::WIND_PROFILE_ARROWS,
        &Arrows3D::from_vectors(arrows.iter().map(|(_, w)| [(k * w) as f32, 0.0, 0.0]))
            .with_origins(arrows.iter().map(|(h, _)| [x0 as f32, 0.0, *h as f32]))
            .with_colors([Color::from_rgb(40, 140, 200)])
            .with_radii([Radius::new_ui_points(1.0)]),
    )?;
    rec.log_static(
        paths::WIND_PROFILE_MARK,
        &Arrows3D::update_fields()
            .with_colors([Color::from_rgb(255, 120, 40)])
            .with_radii([Radius::new_ui_points(3.0)]),
    )?;
    send_rows(rec, paths::WIND_PROFILE_MARK, samples, |r| {
        let s = &samples[r];
        Ok(
            Arrows3D::from_vectors(s.iter().map(|s| [(k * s.wind_m_s) as f32, 0.0, 0.0]))
                .with_origins(s.iter().map(|s| [x0 as f32, 0.0, s.altitude_m as f32]))
                .with_labels(
                    s.iter()
                        .map(|s| format!("W = {:.1} m/s at {:.0} m", s.wind_m_s, s.altitude_m)),
                )
                .columns_of_unit_batches()?,
        )
    })?;
    rec.log_static(
        paths::ALTITUDE_MARK,
        &LineStrips3D::update_fields()
            .with_colors([Color::from_rgb(255, 120, 40)])
            .with_radii([Radius::new_ui_points(0.75)]),
    )?;
    send_rows(rec, paths::ALTITUDE_MARK, samples, |r| {
        Ok(LineStrips3D::new(samples[r].iter().map(|s| {
            [
                [x0 as f32, 0.0, s.altitude_m as f32],
                [s.downrange_m as f32, 0.0, s.altitude_m as f32],
            ]
        }))
        .columns_of_unit_batches()?)
    })?;
    Ok(())
}

fn log_moment_along_body(
    rec: &RecordingStream,
    vehicle: &Vehicle,
    flight: &Trajectory,
    rigid: Option<&Trajectory>,
) -> Result<(), RecordError> {
    let st = &flight.load_stations_m;
    let len = vehicle.length_m;
    let nst = st.len();
    let mut hi = vec![f64::NEG_INFINITY; nst];
    let mut lo = vec![f64::INFINITY; nst];
    for s in &flight.samples {
        for (j, m) in s
            .bending_moment_distribution_n_m
            .iter()
            .enumerate()
            .take(nst)
        {
            hi[j] = hi[j].max(*m);
            lo[j] = lo[j].min(*m);
        }
    }
    let peak = hi
        .iter()
        .chain(&lo)
        .filter(|x| x.is_finite())
        .fold(0.0f64, |m, x| m.max(x.abs()))
        .max(1.0);
    // 2-D: x = M k (the flight's peak spans half the length), y = -s (station up)
    let k = 0.5 * len / peak;
    let pt = |m: f64, s: f64| [(k * m) as f32, (-s) as f32];
    let strip =
        |m: &[f64]| -> Vec<[f32; 2]> { m.iter().zip(st).map(|(m, s)| pt(*m, *s)).collect() };
    let clean = |v: &[f64]| -> Vec<f64> {
        v.iter()
            .map(|x| if x.is_finite() { *x } else { 0.0 })
            .collect()
    };
    rec.log_static(
        paths::MOMENT_ENVELOPE,
        &LineStrips2D::new([strip(&clean(&hi)), strip(&clean(&lo))])
            .with_colors([Color::from_rgb(130, 130, 130)])
            .with_radii([Radius::new_ui_points(1.0)])
            .with_labels(["envelope", ""])
            .with_draw_order(1.0),
    )?;
    // axes: the zero line, the moment scale, the load station
    let step = nice_step(4.0 * peak);
    let nticks = (peak / step).floor() as i64;
    let mut axes = vec![vec![pt(0.0, 0.0), pt(0.0, len)]];
    let mut labels = Vec::new();
    for i in -nticks..=nticks {
        let m = i as f64 * step;
        axes.push(vec![pt(m, -0.01 * len), pt(m, -0.03 * len)]);
        labels.push((pt(m, -0.06 * len), moment_text(m)));
    }
    axes.push(vec![
        pt(-step * nticks as f64, 0.0),
        pt(step * nticks as f64, 0.0),
    ]);
    let ls = flight.load_station_m;
    axes.push(vec![pt(-peak, ls), pt(peak, ls)]);
    labels.push((pt(peak, ls), format!("load station {ls:.1} m")));
    labels.push((pt(0.0, len), format!("nose, {len:.1} m")));
    labels.push((pt(0.0, 0.0), "gimbal, 0 m".to_string()));
    rec.log_static(
        paths::MOMENT_AXES,
        &LineStrips2D::new(axes)
            .with_colors([Color::from_rgb(90, 90, 90)])
            .with_radii([Radius::new_ui_points(0.75)])
            .with_draw_order(0.5),
    )?;
    rec.log_static(
        paths::MOMENT_LABELS,
        &Points2D::new(labels.iter().map(|(p, _)| *p))
            .with_labels(labels.iter().map(|(_, l)| l.as_str()))
            .with_colors([Color::from_rgb(170, 170, 170)])
            .with_radii([Radius::new_ui_points(1.5)]),
    )?;
    let per_sample =
        |path: &str, t: &Trajectory, color: Color, order: f32| -> Result<(), RecordError> {
            rec.log_static(
                path,
                &LineStrips2D::update_fields()
                    .with_colors([color])
                    .with_radii([Radius::new_ui_points(2.0)])
                    .with_draw_order(order),
            )?;
            send_rows(rec, path, &t.samples, |r| {
                Ok(LineStrips2D::new(
                    t.samples[r]
                        .iter()
                        .map(|s| strip(&s.bending_moment_distribution_n_m)),
                )
                .columns_of_unit_batches()?)
            })?;
            Ok(())
        };
    if let Some(r) = rigid {
        per_sample(paths::MOMENT_RIGID, r, Color::from_rgb(90, 150, 255), 2.0)?;
    }
    per_sample(
        paths::MOMENT_FLEXIBLE,
        flight,
        Color::from_rgb(255, 140, 30),
        3.0,
    )?;
    rec.log_static(
        paths::MOMENT_AT_STATION,
        &Points2D::update_fields()
            .with_colors([Color::from_rgb(255, 140, 30)])
            .with_radii([Radius::new_ui_points(4.0)])
            .with_draw_order(4.0),
    )?;
    send_rows(rec, paths::MOMENT_AT_STATION, &flight.samples, |r| {
        let s = &flight.samples[r];
        Ok(
            Points2D::new(s.iter().map(|s| pt(s.bending_moment_n_m, ls)))
                .with_labels(
                    s.iter()
                        .map(|s| format!("M = {}", moment_text(s.bending_moment_n_m))),
                )
                .columns_of_unit_batches()?,
        )
    })?;
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Layout

/// The default layout: the vehicle in body axes beside the bending moment along the body
/// and the environment, then the key time series, one plot per group: loads (the bending
/// moment at the load station, flexible and rigid), control (gimbal angle and command),
/// bending modes, slosh, and tabs with the angles of attack, q alpha, attitude, wind,
/// altitude, Mach and dynamic pressure.
pub fn blueprint(flight: &Trajectory, options: &RecordOptions) -> Blueprint {
    let vehicle = Spatial3DView::new(format!(
        "vehicle, body axes (deflection x{})",
        options.deflection_scale
    ))
    .with_origin(paths::VEHICLE);
    let along =
        Spatial2DView::new("bending moment along the body").with_origin(paths::LOADS_ALONG_BODY);
    let world = Spatial3DView::new("trajectory and wind profile").with_origin(paths::WORLD);
    let about = TextDocumentView::new("about").with_origin(paths::ABOUT);
    let ts = |name: &str, origin: &str| TimeSeriesView::new(name).with_origin(origin);
    let plots = Vertical::new([
        ts(
            &format!(
                "loads: bending moment at {:.1} m (N m)",
                flight.load_station_m
            ),
            paths::BENDING_MOMENT,
        )
        .into(),
        ts("control: gimbal angle (deg)", paths::GIMBAL).into(),
        ts("bending modes: q_i (mm at the nose)", paths::MODES).into(),
        ts("slosh: xi_k (mm)", paths::SLOSH_PLOTS).into(),
        Tabs::new([
            ts("angles of attack (deg)", paths::ANGLES_OF_ATTACK).into(),
            ts("q alpha (Pa deg)", paths::Q_ALPHA).into(),
            ts("wind at the vehicle (m/s)", paths::WIND_AT_VEHICLE).into(),
            ts("attitude (deg)", paths::ATTITUDE).into(),
            ts("altitude (m)", paths::ALTITUDE).into(),
            ts("Mach", paths::MACH).into(),
            ts("dynamic pressure (Pa)", paths::DYNAMIC_PRESSURE).into(),
        ])
        .into(),
    ]);
    let left = Horizontal::new([
        vehicle.into(),
        Vertical::new([along.into(), Tabs::new([world.into(), about.into()]).into()])
            .with_row_shares([0.6, 0.4])
            .into(),
    ])
    .with_column_shares([0.5, 0.5]);
    Blueprint::new(Horizontal::new([left.into(), plots.into()]).with_column_shares([0.55, 0.45]))
        .with_auto_views(false)
        .with_time_panel(
            TimePanel::new()
                .with_timeline(TIMELINE)
                .with_state(rerun::blueprint::components::PanelState::Collapsed)
                .with_time_selection(
                    rerun::time::TimeInt::new_temporal(0)
                        ..=rerun::time::TimeInt::new_temporal(
                            (1e9 * flight.samples.last().map_or(0.0, |s| s.time_s)).round() as i64,
                        ),
                ),
        )
        .with_blueprint_panel(
            BlueprintPanel::new().with_state(rerun::blueprint::components::PanelState::Collapsed),
        )
        .with_selection_panel(
            SelectionPanel::new().with_state(rerun::blueprint::components::PanelState::Collapsed),
        )
}

/// Sends the default layout ([`blueprint`]) to `rec`, active at once.
///
/// The layout is built with the SDK's blueprint API. Three view properties that the Rust
/// SDK's view builders do not expose (the Python SDK's `axis_x`, `plot_legend` and
/// `eye_controls`) are then added to its messages, as the blueprint archetypes the viewer
/// reads at `view/<id>/<Archetype>`: every time-series view shows the whole flight (the
/// viewer's default is a window of about a minute around the time cursor, which a file
/// opens at the end of the flight) with its legend at the top left, and the two 3-D views
/// look at their scenes square-on (the vehicle from the side, nose up; the trajectory
/// across the pitch plane, downrange to the right).
pub fn send_blueprint(
    rec: &RecordingStream,
    vehicle: &Vehicle,
    flight: &Trajectory,
    options: &RecordOptions,
) -> Result<(), RecordError> {
    use rerun::blueprint::components::{Corner2D, Eye3DKind};
    use rerun::blueprint::BlueprintActivation;
    use rerun::datatypes::{TimeRange, TimeRangeBoundary};
    use rerun::external::re_sdk_types::blueprint::archetypes::{
        EyeControls3D, PlotLegend, TimeAxis, ViewBlueprint,
    };
    use rerun::log::{Chunk, LogMsg};
    let (mem, storage) = RecordingStreamBuilder::new(APPLICATION_ID).memory()?;
    blueprint(flight, options).send(&mem, BlueprintActivation::default())?;
    let msgs = storage.take();
    drop(mem);
    let mut store = None;
    // (view path, class, origin)
    let mut views: Vec<(String, String, String)> = Vec::new();
    let class = ViewBlueprint::descriptor_class_identifier().component;
    let origin = ViewBlueprint::descriptor_space_origin().component;
    for m in &msgs {
        if let LogMsg::ArrowMsg(id, arrow) = m {
            if !id.is_blueprint() {
                continue;
            }
            store = Some(id.clone());
            let chunk = Chunk::from_arrow_msg(arrow).map_err(|e| {
                RecordError::Options(format!("the SDK's blueprint cannot be read back: {e}"))
            })?;
            let first = |c| {
                chunk
                    .iter_slices::<String>(c)
                    .flat_map(|v| v.into_iter().map(|x| x.to_string()))
                    .next()
            };
            if let Some(cl) = first(class) {
                let o = first(origin).unwrap_or_default();
                views.push((chunk.entity_path().to_string(), cl, o));
            }
        }
    }
    let Some(store) = store else {
        return Err(RecordError::Options(
            "the SDK made an empty blueprint".into(),
        ));
    };
    let (props, props_storage) = RecordingStreamBuilder::new(APPLICATION_ID)
        .recording_id(store.recording_id().clone())
        .blueprint()
        .memory()?;
    props.set_time_sequence("blueprint", 0);
    let whole = TimeRange {
        start: TimeRangeBoundary::Infinite,
        end: TimeRangeBoundary::Infinite,
    };
    let (len, r) = (vehicle.length_m as f32, 0.5 * vehicle.diameter_m as f32);
    let (xmax, zmax) = flight.samples.iter().fold((1.0f32, 1.0f32), |(x, z), s| {
        (x.max(s.downrange_m as f32), z.max(s.altitude_m as f32))
    });
    for (path, class, origin) in &views {
        let path = path.trim_start_matches('/');
        let origin = origin.trim_start_matches('/');
        match class.as_str() {
            "TimeSeries" => {
                props.log(
                    format!("{path}/TimeAxis"),
                    &TimeAxis::new().with_view_range(whole),
                )?;
                props.log(
                    format!("{path}/PlotLegend"),
                    &PlotLegend::new().with_corner(Corner2D::LeftTop),
                )?;
            }
            "3D" if origin == paths::VEHICLE => {
                // body axes: x up, y left, z toward the viewer
                let centre = [0.47 * len, -r, 0.0];
                props.log(
                    format!("{path}/EyeControls3D"),
                    &EyeControls3D::new()
                        .with_kind(Eye3DKind::Orbital)
                        .with_look_target(centre)
                        .with_position([centre[0], centre[1], 1.7 * len])
                        .with_eye_up([1.0, 0.0, 0.0]),
                )?;
            }
            "3D" if origin == paths::WORLD => {
                let centre = [0.3 * xmax, 0.0, 0.5 * zmax];
                props.log(
                    format!("{path}/EyeControls3D"),
                    &EyeControls3D::new()
                        .with_kind(Eye3DKind::Orbital)
                        .with_look_target(centre)
                        .with_position([centre[0], -1.6 * zmax, centre[2]])
                        .with_eye_up([0.0, 0.0, 1.0]),
                )?;
            }
            _ => {}
        }
    }
    let extra = props_storage.take();
    drop(props);
    let mut out = Vec::with_capacity(msgs.len() + extra.len());
    let mut activation = None;
    for m in msgs {
        match m {
            LogMsg::BlueprintActivationCommand(cmd) => activation = Some(cmd),
            m if m.store_id().is_blueprint() => out.push(m),
            _ => {}
        }
    }
    out.extend(
        extra
            .into_iter()
            .filter(|m| matches!(m, LogMsg::ArrowMsg(id, _) if id.is_blueprint())),
    );
    let activation = activation
        .ok_or_else(|| RecordError::Options("the SDK's blueprint has no activation".into()))?;
    rec.send_blueprint(out, activation);
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Writing

/// Records `flight` to `dest`: builds one [`RecordingStream`] with the default
/// [`blueprint`], logs with [`record_flight`], flushes and closes it.
///
/// A file is written to a temporary sibling ([`temporary_sibling`]) and renamed to its final
/// name only when the recording is complete (its footer written); on any failure the
/// temporary file is removed and nothing appears under the final name. A viewer to spawn
/// is the `rerun` program on PATH; a viewer that cannot be reached is reported by the Rerun
/// SDK's log and does not fail the file.
pub fn write_recording(
    dest: &Destinations,
    vehicle: &Vehicle,
    profile: Option<&WindProfile>,
    flight: &Trajectory,
    rigid: Option<&Trajectory>,
    options: &RecordOptions,
) -> Result<RecordSummary, RecordError> {
    options.check()?;
    let tmp = dest.save.as_deref().map(temporary_sibling);
    let result = (|| {
        let mut sinks: Vec<Box<dyn LogSink>> = Vec::new();
        if let (Some(tmp), Some(path)) = (&tmp, &dest.save) {
            let sink = FileSink::new(tmp).map_err(|e| RecordError::File {
                path: path.clone(),
                message: e.to_string(),
            })?;
            sinks.push(Box::new(sink));
        }
        if dest.spawn {
            let info = rerun::spawn(&rerun::SpawnOptions::default())
                .map_err(|e| RecordError::Viewer(format!("cannot spawn a viewer: {e}")))?;
            sinks.push(Box::new(grpc_sink(&format!(
                "rerun+http://127.0.0.1:{}/proxy",
                info.port
            ))?));
        }
        if let Some(url) = &dest.connect {
            sinks.push(Box::new(grpc_sink(url)?));
        }
        if sinks.is_empty() {
            return Err(RecordError::Options(
                "no destination for the recording".into(),
            ));
        }
        let name = format!(
            "{} through {}",
            flight.vehicle,
            flight.profile.as_deref().unwrap_or("calm air")
        );
        let rec = RecordingStreamBuilder::new(APPLICATION_ID)
            .recording_name(name)
            .set_sinks(sinks)?;
        send_blueprint(&rec, vehicle, flight, options)?;
        let summary = record_flight(&rec, vehicle, profile, flight, rigid, options)?;
        let flushed = rec.flush_with_timeout(Duration::from_secs(60));
        rec.finalize_deferred_sinks();
        drop(rec);
        if let Err(e) = flushed {
            if let Some(path) = &dest.save {
                return Err(RecordError::File {
                    path: path.clone(),
                    message: format!("flush failed: {e}"),
                });
            }
        }
        if let (Some(tmp), Some(path)) = (&tmp, &dest.save) {
            finish_file(tmp, path)?;
        }
        Ok(summary)
    })();
    if result.is_err() {
        if let Some(tmp) = &tmp {
            let _ = std::fs::remove_file(tmp);
        }
    }
    result
}

/// Records `flight` to the file `path` only, atomically; see [`write_recording`].
pub fn save_recording(
    path: &Path,
    vehicle: &Vehicle,
    profile: Option<&WindProfile>,
    flight: &Trajectory,
    rigid: Option<&Trajectory>,
    options: &RecordOptions,
) -> Result<RecordSummary, RecordError> {
    let dest = Destinations {
        save: Some(path.to_path_buf()),
        ..Destinations::default()
    };
    write_recording(&dest, vehicle, profile, flight, rigid, options)
}

fn grpc_sink(url: &str) -> Result<GrpcSink, RecordError> {
    use rerun::external::re_uri::RedapUri;
    match url.parse::<RedapUri>() {
        Ok(RedapUri::Proxy(uri)) => Ok(GrpcSink::new(uri)),
        Ok(_) => Err(RecordError::Viewer(format!(
            "{url}: not a viewer's proxy address (rerun+http://HOST:PORT/proxy)"
        ))),
        Err(e) => Err(RecordError::Viewer(format!("{url}: {e}"))),
    }
}

/// Checks that the closed temporary file is a complete recording, syncs it and renames it.
fn finish_file(tmp: &Path, path: &Path) -> Result<(), RecordError> {
    let err = |message: String| RecordError::File {
        path: path.to_path_buf(),
        message,
    };
    let f = std::fs::File::open(tmp).map_err(|e| err(e.to_string()))?;
    let len = f.metadata().map_err(|e| err(e.to_string()))?.len();
    if len == 0 {
        return Err(err("the recording came out empty".into()));
    }
    f.sync_all().map_err(|e| err(e.to_string()))?;
    std::fs::rename(tmp, path).map_err(|e| err(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edge_shapes_match_the_snapshots() {
        let v = Vehicle::default_booster();
        let shapes = EdgeShapes::compute(&v).unwrap();
        let n = v.grid.edges.len();
        for snap in &v.snapshots {
            let phi = shapes.at(&v, snap.time_s);
            assert_eq!(phi.len(), snap.modes);
            for i in 0..snap.modes {
                // normalized to 1 at the nose, and the gimbal value the flight uses
                assert!((phi[i][n - 1] - 1.0).abs() < 1e-9);
                assert!((phi[i][0] - snap.gimbal[i][0]).abs() < 1e-9);
                // the mean of two neighbouring edges is close to the stored midpoint value
                for j in 0..n - 1 {
                    let mean = 0.5 * (phi[i][j] + phi[i][j + 1]);
                    assert!(
                        (mean - snap.phi_mid[i][j]).abs() < 0.02,
                        "mode {i} segment {j}: {mean} vs {}",
                        snap.phi_mid[i][j]
                    );
                }
            }
        }
        // between snapshots: linear in time, as the flight interpolates
        let (a, b) = (&v.snapshots[1], &v.snapshots[2]);
        let t = 0.25 * a.time_s + 0.75 * b.time_s;
        let (pa, pb, pt) = (
            shapes.at(&v, a.time_s),
            shapes.at(&v, b.time_s),
            shapes.at(&v, t),
        );
        for j in 0..n {
            let want = 0.25 * pa[0][j] + 0.75 * pb[0][j];
            assert!((pt[0][j] - want).abs() < 1e-12);
        }
        // the deflection is the modal sum
        let q = [0.1, -0.02, 0.005];
        let u = shapes.deflection(&v, t, &q[..a.modes]);
        let want: f64 = (0..a.modes).map(|i| pt[i][n - 1] * q[i]).sum();
        assert!((u[n - 1] - want).abs() < 1e-12);
    }

    #[test]
    fn colours_scales_and_outline() {
        assert_eq!(moment_color(0.0), Color::from_rgb(215, 215, 215));
        assert_eq!(moment_color(-1.0), Color::from_rgb(40, 100, 235));
        assert_eq!(moment_color(2.0), Color::from_rgb(235, 45, 35));
        assert_eq!(moment_color(f64::NAN), moment_color(0.0));
        assert_eq!(nice_step(5.0), 1.0);
        assert_eq!(nice_step(4.0 * 1.37e6), 1e6);
        assert_eq!(moment_text(-1.37e6), "-1.37 MN m");
        let v = Vehicle::default_booster();
        let st = outline_stations(&v);
        let cone_base = v.length_m - v.nose_cone_length_m;
        assert!(st.iter().any(|s| (s.0 - cone_base).abs() < 1e-9));
        assert_eq!(st.last().unwrap().0, v.length_m);
        let s: Vec<f64> = st.iter().map(|x| x.0).collect();
        let o = outline(&v, &s, &vec![0.0; s.len()]);
        // closed, as wide as the vehicle, pointed at the nose
        assert_eq!(o.first(), o.last());
        let half = 0.5 * v.diameter_m as f32;
        assert!(o.iter().all(|p| p[1].abs() <= half + 1e-5));
        assert!(o
            .iter()
            .any(|p| (p[0] - v.length_m as f32).abs() < 1e-4 && p[1].abs() < 1e-5));
    }
}
