//! How a recording draws the vehicle, where it goes, and what can go wrong.

use crate::vehicle::StructureError;
use std::path::PathBuf;

/// The application id of lvwind's recordings.
pub const APPLICATION_ID: &str = "lvwind";

/// The one timeline: flight time, a duration in seconds.
pub const TIMELINE: &str = "flight_time";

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
    /// Flown in both planes: length of the resultant bending moment's arrow at the load
    /// station at the flight's largest resultant there, |(M_pitch, M_yaw)| (m).
    pub resultant_moment_arrow_m: f64,
}

impl Default for RecordOptions {
    fn default() -> Self {
        RecordOptions {
            deflection_scale: 20.0,
            gimbal_angle_scale: 10.0,
            air_velocity_arrow_m: 8.0,
            wind_arrow_s: 0.15,
            thrust_arrow_m: 10.0,
            resultant_moment_arrow_m: 6.0,
        }
    }
}

impl RecordOptions {
    pub(super) fn check(&self) -> Result<(), RecordError> {
        let ok = |x: f64| x.is_finite() && x >= 0.0;
        if ok(self.deflection_scale)
            && ok(self.gimbal_angle_scale)
            && ok(self.air_velocity_arrow_m)
            && ok(self.wind_arrow_s)
            && ok(self.thrust_arrow_m)
            && ok(self.resultant_moment_arrow_m)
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

/// What [`record_flight`](super::record_flight) logged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RecordSummary {
    /// Samples of the flight (rows on the timeline).
    pub samples: usize,
    /// Samples of the rigid comparison.
    pub rigid_samples: usize,
}
