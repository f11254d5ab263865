//! Where a recording goes: the atomic file, a spawned viewer, a running one.

use super::{
    record_flight, send_blueprint, Destinations, RecordError, RecordOptions, RecordSummary,
    APPLICATION_ID,
};
use crate::flight::Trajectory;
use crate::fsutil::temporary_sibling;
use crate::vehicle::Vehicle;
use crate::wind::WindProfile;
use rerun::sink::{FileSink, GrpcSink, LogSink};
use rerun::RecordingStreamBuilder;
use std::path::Path;
use std::time::Duration;

/// Records `flight` to `dest`: builds one [`rerun::RecordingStream`] with the default
/// [`blueprint`](super::blueprint), logs with [`record_flight`], flushes and closes it.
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
    if dest.is_empty() {
        return Err(RecordError::Options(
            "no destination for the recording".into(),
        ));
    }
    let mut summary = None;
    if let Some(path) = &dest.save {
        // the file on its own stream: a viewer that does not answer cannot hold it up
        summary = Some(write_file(path, vehicle, profile, flight, rigid, options)?);
    }
    if dest.spawn || dest.connect.is_some() {
        summary = Some(stream_to_viewers(
            dest, vehicle, profile, flight, rigid, options,
        )?);
    }
    Ok(summary.expect("a destination"))
}

fn record_to(
    sinks: Vec<Box<dyn LogSink>>,
    vehicle: &Vehicle,
    profile: Option<&WindProfile>,
    flight: &Trajectory,
    rigid: Option<&Trajectory>,
    options: &RecordOptions,
    flush_timeout: Duration,
) -> Result<(RecordSummary, Result<(), String>), RecordError> {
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
    let flushed = rec.flush_with_timeout(flush_timeout);
    rec.finalize_deferred_sinks();
    drop(rec);
    Ok((summary, flushed.map_err(|e| e.to_string())))
}

fn write_file(
    path: &Path,
    vehicle: &Vehicle,
    profile: Option<&WindProfile>,
    flight: &Trajectory,
    rigid: Option<&Trajectory>,
    options: &RecordOptions,
) -> Result<RecordSummary, RecordError> {
    let tmp = temporary_sibling(path);
    crate::output_set::register_temporary(&tmp);
    let result = (|| {
        let sink = FileSink::new(&tmp).map_err(|e| RecordError::File {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        let (summary, flushed) = record_to(
            vec![Box::new(sink)],
            vehicle,
            profile,
            flight,
            rigid,
            options,
            Duration::from_secs(60),
        )?;
        if let Err(e) = flushed {
            return Err(RecordError::File {
                path: path.to_path_buf(),
                message: format!("flush failed: {e}"),
            });
        }
        finish_file(&tmp, path)?;
        Ok(summary)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    crate::output_set::unregister_temporary(&tmp);
    result
}

/// Streams to the spawned and/or connected viewer on a thread of its own, waiting at most
/// the time-out: a viewer that is not listening makes the SDK block, not fail.
fn stream_to_viewers(
    dest: &Destinations,
    vehicle: &Vehicle,
    profile: Option<&WindProfile>,
    flight: &Trajectory,
    rigid: Option<&Trajectory>,
    options: &RecordOptions,
) -> Result<RecordSummary, RecordError> {
    let timeout = dest.viewer_timeout.unwrap_or(Duration::from_secs_f64(
        crate::limits::DEFAULT_VIEWER_TIMEOUT_S,
    ));
    let what = match (&dest.connect, dest.spawn) {
        (Some(url), _) => url.clone(),
        (None, _) => "the spawned viewer".to_string(),
    };
    let (tx, rx) = std::sync::mpsc::channel();
    let (dest, vehicle, profile, flight, rigid, options) = (
        dest.clone(),
        vehicle.clone(),
        profile.cloned(),
        flight.clone(),
        rigid.cloned(),
        options.clone(),
    );
    std::thread::Builder::new()
        .name("lvwind-viewer".into())
        .spawn(move || {
            let r = (|| {
                let mut sinks: Vec<Box<dyn LogSink>> = Vec::new();
                if dest.spawn {
                    let info = rerun::spawn(&rerun::SpawnOptions::default()).map_err(|e| {
                        // the SDK's message runs over several lines: keep the first
                        let e = e.to_string();
                        let first = e.lines().find(|l| !l.trim().is_empty()).unwrap_or("");
                        RecordError::Viewer(format!(
                            "cannot spawn a viewer: {} (the viewer is the `rerun` of \
                                 `pip install rerun-sdk==0.36.3`, on PATH)",
                            first.trim()
                        ))
                    })?;
                    sinks.push(Box::new(grpc_sink(&format!(
                        "rerun+http://127.0.0.1:{}/proxy",
                        info.port
                    ))?));
                }
                if let Some(url) = &dest.connect {
                    sinks.push(Box::new(grpc_sink(url)?));
                }
                let (summary, flushed) = record_to(
                    sinks,
                    &vehicle,
                    profile.as_ref(),
                    &flight,
                    rigid.as_ref(),
                    &options,
                    timeout,
                )?;
                flushed.map_err(|e| RecordError::Viewer(format!("flush failed: {e}")))?;
                Ok(summary)
            })();
            let _ = tx.send(r);
        })
        .map_err(|e| RecordError::Viewer(format!("cannot start the streaming thread: {e}")))?;
    match rx.recv_timeout(timeout) {
        Ok(r) => r.map_err(|e| match e {
            RecordError::Viewer(m) => RecordError::Viewer(format!("{what}: {m}")),
            e => e,
        }),
        // the thread stays blocked in the SDK; the program ends without waiting for it
        Err(_) => Err(RecordError::Viewer(format!(
            "{what}: no viewer took the recording within {:.0} s (is one listening? --viewer-timeout sets the wait; the files are written)",
            timeout.as_secs_f64()
        ))),
    }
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
    Ok(GrpcSink::new(proxy_uri(url)?))
}

fn proxy_uri(url: &str) -> Result<rerun::external::re_uri::ProxyUri, RecordError> {
    use rerun::external::re_uri::RedapUri;
    match url.parse::<RedapUri>() {
        Ok(RedapUri::Proxy(uri)) => Ok(uri),
        Ok(_) => Err(RecordError::Viewer(format!(
            "{url}: not a viewer's proxy address (rerun+http://HOST:PORT/proxy)"
        ))),
        Err(e) => Err(RecordError::Viewer(format!(
            "{url}: not a viewer's address ({e}); the form is rerun+http://HOST:PORT/proxy"
        ))),
    }
}

/// Checks that `url` is a viewer's address (`rerun+http://HOST:PORT/proxy`), without
/// connecting: for checking a command line before the flight. The error says what is
/// wrong, naming the URL.
pub fn check_viewer_url(url: &str) -> Result<(), String> {
    match proxy_uri(url) {
        Ok(_) => Ok(()),
        Err(RecordError::Viewer(m)) => Err(m),
        Err(e) => Err(e.to_string()),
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
