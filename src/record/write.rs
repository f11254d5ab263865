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
    let name = format!(
        "{} through {}",
        flight.vehicle,
        flight.profile.as_deref().unwrap_or("calm air")
    );
    write_stream(dest, &name, |rec| {
        send_blueprint(rec, vehicle, flight, options)?;
        record_flight(rec, vehicle, profile, flight, rigid, options)
    })
}

/// Builds one [`rerun::RecordingStream`] named `name` for `dest`, lets `log` fill it (the
/// blueprint first), flushes and closes it; the file destination is written atomically as
/// [`write_recording`] describes. Every recording lvwind makes goes through here.
pub fn write_stream<T>(
    dest: &Destinations,
    name: &str,
    log: impl FnOnce(&rerun::RecordingStream) -> Result<T, RecordError>,
) -> Result<T, RecordError> {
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
        if sinks.is_empty() {
            return Err(RecordError::Options(
                "no destination for the recording".into(),
            ));
        }
        let rec = RecordingStreamBuilder::new(APPLICATION_ID)
            .recording_name(name)
            .set_sinks(sinks)?;
        let summary = log(&rec)?;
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
