//! The Rerun recording of a flight: the bending, the slosh and the wind together, for
//! inspection in the Rerun viewer.
//!
//! Everything here consumes a flown and summarized [`Study`] after the fact; nothing is
//! logged from inside the integrator, and nothing is analysed again: the shear layers and
//! warnings recorded are the summary's. [`record_flight`] logs a study into any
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
//!     psi = delta - sigma, the gimbal angle delta multiplied by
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
//!   slosh coordinates (millimetres), angles in degrees, the rest SI. When the flight carries
//!   its decomposition ([`crate::analysis::decomposition`]), the static-aeroelastic reference's moment
//!   at the station beside the flexible and rigid ones, and the dynamic increment
//!   M_flex - M_static-elastic with its envelope (+ and -) and the slosh contribution
//!   (`plots/loads/dynamic_increment/...`, a tab of its own).
//! - **Shear layers and warnings** ([`marks`]): the profile's significant shear layers
//!   ([`crate::analysis::layers`]) as thick strips on the wind profile of the environment view, a
//!   marker at each crossing on the bending-moment and q1 plots, and a text log (`events`)
//!   with one entry per crossing (its response) and per warning ([`crate::analysis::trust`]), at its
//!   time, so that scrubbing to a layer shows what it did.
//! - `about`: a short text that says all this in the viewer.

pub mod compare;
mod geometry;
mod layout;
pub mod marks;
mod scene;
mod series;
pub mod stability;
mod write;

pub use geometry::{moment_color, EdgeShapes};
pub use layout::{blueprint, send_blueprint, send_layout};
pub use series::CHUNK_ROWS;
pub use write::{check_viewer_url, save_recording, write_recording, write_stream};

use crate::study::Study;
use crate::vehicle::structure::StructureError;
use crate::vehicle::Vehicle;
use crate::wind::WindProfile;
use rerun::RecordingStream;
use std::path::PathBuf;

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
    /// The significant shear layers on the wind profile (static).
    pub const SHEAR_LAYERS: &str = "world/wind_profile/shear_layers";
    /// Markers at the shear-layer crossings on the bending-moment plot (N m).
    pub const BENDING_MOMENT_LAYERS: &str = "plots/loads/bending_moment/layer_crossings";
    /// Markers at the shear-layer crossings on the modes plot (q1, mm).
    pub const MODE_LAYERS: &str = "plots/modes/layer_crossings";
    /// Text log of the shear-layer crossings and the warnings, at their times.
    pub const EVENTS: &str = "events";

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
    /// Bending moment at the load station, static-aeroelastic reference (N m).
    pub const BENDING_MOMENT_STATIC_ELASTIC: &str = "plots/loads/bending_moment/static_elastic";
    /// The dynamic increment at the load station, M_flex - M_static-elastic, and its
    /// envelope (N m).
    pub const DYNAMIC_INCREMENT: &str = "plots/loads/dynamic_increment";
    /// The dynamic increment M_flex - M_static-elastic (N m).
    pub const DYNAMIC_INCREMENT_VALUE: &str = "plots/loads/dynamic_increment/value";
    /// Its envelope, + (N m).
    pub const DYNAMIC_INCREMENT_ENVELOPE_UPPER: &str =
        "plots/loads/dynamic_increment/envelope_upper";
    /// Its envelope, - (N m).
    pub const DYNAMIC_INCREMENT_ENVELOPE_LOWER: &str =
        "plots/loads/dynamic_increment/envelope_lower";
    /// The slosh contribution to the station moment (N m).
    pub const SLOSH_MOMENT: &str = "plots/loads/dynamic_increment/slosh";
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
    /// Give up streaming to the viewer(s) after this long (None: 30 s); the file is
    /// written first, on its own, and is not affected.
    pub viewer_timeout: Option<std::time::Duration>,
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

/// Logs the flight of `study` (with its rigid comparison and decomposition, when flown)
/// into `rec`: the vehicle in body axes, the environment, the bending moment along the
/// body, the time series, and the shear layers and warnings of the study's summary; see
/// the module documentation for what each entity shows. `profile` is the wind profile
/// flown (None: calm air). Nothing but static data and columns is sent: the stream's own
/// time is not touched.
pub fn record_flight(
    rec: &RecordingStream,
    vehicle: &Vehicle,
    profile: Option<&WindProfile>,
    study: &Study,
    options: &RecordOptions,
) -> Result<RecordSummary, RecordError> {
    let (flight, rigid) = (&study.flight, study.rigid());
    options.check()?;
    if flight.samples.is_empty() {
        return Err(RecordError::Options("the trajectory has no samples".into()));
    }
    let shapes = EdgeShapes::compute(vehicle);
    // the light data first: a viewer that streams the recording shows the plots at once
    scene::log_about(rec, vehicle, flight, rigid, options)?;
    series::log_time_series(rec, vehicle, flight, rigid, study.decomposition())?;
    scene::log_world(rec, profile, flight)?;
    marks::log_layers_and_warnings(rec, profile, study)?;
    scene::log_moment_along_body(rec, vehicle, flight, rigid)?;
    scene::log_vehicle(rec, vehicle, &shapes, flight, options)?;
    Ok(RecordSummary {
        samples: flight.samples.len(),
        rigid_samples: rigid.map_or(0, |r| r.samples.len()),
    })
}
