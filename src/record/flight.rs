//! A study's flight logged into a recording stream.

use super::{focus, marks, scene, series, EdgeShapes, RecordError, RecordOptions, RecordSummary};
use crate::study::Study;
use crate::vehicle::Vehicle;
use crate::wind::WindProfile;
use rerun::RecordingStream;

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
    let drawn = focus::drawn(flight);
    let drawn_rigid = rigid.map(focus::drawn);
    // the vehicle first: a viewer loads a file in order, and the vehicle at the event is
    // what the recording opens on; then the plots, the moment along the body, the rest
    scene::log_about(rec, vehicle, flight, rigid, options)?;
    let first = focus::flight_focus(study).time_s;
    scene::log_vehicle(rec, vehicle, &shapes, (flight, &drawn), options, first)?;
    series::log_time_series(
        rec,
        vehicle,
        flight,
        rigid,
        (
            (study.decomposition(), study.yaw_decomposition()),
            study.summary.structural_margins.as_ref(),
        ),
    )?;
    marks::log_layers_and_warnings(rec, profile, study)?;
    scene::log_moment_along_body(rec, vehicle, flight, (&drawn, drawn_rigid.as_ref()))?;
    scene::log_margin_along_body(rec, vehicle, &drawn)?;
    scene::log_world(rec, profile, (flight, &drawn))?;
    Ok(RecordSummary {
        samples: flight.samples.len(),
        rigid_samples: rigid.map_or(0, |r| r.samples.len()),
    })
}
