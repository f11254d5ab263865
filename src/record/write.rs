//! Where a recording goes: the atomic file, a spawned viewer, a running one.

use super::{
    record_flight, send_blueprint, Destinations, RecordError, RecordOptions, RecordSummary,
    APPLICATION_ID,
};
use crate::io::write_atomic_with;
use crate::study::Study;
use crate::vehicle::Vehicle;
use crate::wind::WindProfile;
use rerun::sink::{GrpcSink, LogSink};
use rerun::{RecordingStream, RecordingStreamBuilder};
use std::path::Path;
use std::sync::Arc;
use std::time::Duration;

/// Records the flight of `study` to `dest`: builds one [`rerun::RecordingStream`] with the default
/// [`blueprint`](super::blueprint), logs with [`record_flight`], flushes and closes it.
///
/// A file is written to a temporary sibling and renamed to its final name only when the
/// recording is complete (its footer written), by [`write_atomic_with`]; on any failure the
/// temporary file is removed and nothing appears under the final name. A viewer to spawn
/// is the `rerun` program on PATH; a viewer that cannot be reached is reported by the Rerun
/// SDK's log and does not fail the file.
pub fn write_recording(
    dest: &Destinations,
    vehicle: &Vehicle,
    profile: Option<&WindProfile>,
    study: &Study,
    options: &RecordOptions,
) -> Result<RecordSummary, RecordError> {
    options.check()?;
    let flight = &study.flight;
    let name = format!(
        "{} through {}",
        flight.vehicle,
        flight.profile.as_deref().unwrap_or("calm air")
    );
    // owned copies: a viewer is fed from a thread of its own
    let (vehicle, profile, study, options) = (
        vehicle.clone(),
        profile.cloned(),
        study.clone(),
        options.clone(),
    );
    write_stream(dest, &name, move |rec| {
        send_blueprint(rec, &vehicle, &study, &options)?;
        record_flight(rec, &vehicle, profile.as_ref(), &study, &options)
    })
}

/// What fills a recording stream: the blueprint first, then the data; called once per
/// stream (the file's, and the viewers').
pub type LogFn<T> = dyn Fn(&RecordingStream) -> Result<T, RecordError> + Send + Sync;

/// Builds the recording streams of `dest`, named `name`, and lets `log` fill each: the file
/// on a stream of its own, written atomically ([`write_recording`] says how), then the
/// spawned or connected viewer on a thread, waited for at most the destination's time-out
/// (a viewer that does not listen makes the SDK block, not fail). Every recording lvwind
/// makes goes through here.
pub fn write_stream<T, F>(dest: &Destinations, name: &str, log: F) -> Result<T, RecordError>
where
    T: Send + 'static,
    F: Fn(&RecordingStream) -> Result<T, RecordError> + Send + Sync + 'static,
{
    if dest.is_empty() {
        return Err(RecordError::Options(
            "no destination for the recording".into(),
        ));
    }
    let log: Arc<LogFn<T>> = Arc::new(log);
    let mut out = None;
    if let Some(path) = &dest.save {
        // the file on its own stream: a viewer that does not answer cannot hold it up
        out = Some(write_file(path, name, &*log)?);
    }
    if dest.spawn || dest.connect.is_some() {
        out = Some(stream_to_viewers(dest, name, log)?);
    }
    Ok(out.expect("a destination"))
}

fn record_to<T>(
    sinks: Vec<Box<dyn LogSink>>,
    name: &str,
    log: &LogFn<T>,
    flush_timeout: Duration,
) -> Result<(T, Result<(), String>), RecordError> {
    let rec = RecordingStreamBuilder::new(APPLICATION_ID)
        .recording_name(name)
        .set_sinks(sinks)?;
    let summary = log(&rec)?;
    let flushed = rec.flush_with_timeout(flush_timeout);
    rec.finalize_deferred_sinks();
    drop(rec);
    Ok((summary, flushed.map_err(|e| e.to_string())))
}

/// Records to the file `path` on a stream of its own, named `name` and filled by `log`,
/// atomically ([`write_atomic_with`]): the file appears only complete and not empty.
fn write_file<T>(path: &Path, name: &str, log: &LogFn<T>) -> Result<T, RecordError> {
    let err = |message: String| RecordError::File {
        path: path.to_path_buf(),
        message,
    };
    write_atomic_with(
        path,
        |tmp| {
            let (sink, encoder) = CheckedFileSink::create(tmp).map_err(&err)?;
            let (summary, flushed) =
                record_to(vec![Box::new(sink)], name, log, Duration::from_secs(60))?;
            // the first write error, if any, is the one to report (a full disk)
            let finished = encoder.finish();
            if let Err(e) = finished {
                return Err(err(e));
            }
            if let Err(e) = flushed {
                return Err(err(format!("flush failed: {e}")));
            }
            check_complete(tmp).map_err(&err)?;
            Ok(summary)
        },
        |e| err(e.to_string()),
    )
}

/// The encoder of an `.rrd` file and the first error its writes met.
struct EncoderState {
    encoder: Option<rerun::external::re_log_encoding::Encoder<std::io::BufWriter<std::fs::File>>>,
    error: Option<String>,
}

impl EncoderState {
    /// Keeps the first error and drops the encoder: nothing more is written.
    fn fail(&mut self, e: impl std::fmt::Display) {
        self.error.get_or_insert_with(|| e.to_string());
        self.encoder = None;
    }

    /// The first error, if any.
    fn result(&self) -> Result<(), String> {
        self.error.clone().map_or(Ok(()), Err)
    }

    /// Writes the end of the file (its footer) and flushes it; the first error.
    fn finish(&mut self) -> Result<(), String> {
        if let Some(mut e) = self.encoder.take() {
            let done = e.finish().map_err(|x| x.to_string()).and_then(|()| {
                use std::io::Write as _;
                e.into_inner()
                    .map_err(|x| x.to_string())?
                    .flush()
                    .map_err(|x| x.to_string())
            });
            if let Err(m) = done {
                self.fail(m);
            }
        }
        self.result()
    }
}

/// The file sink of a recording: the SDK's file sink's encoding (compressed, with its
/// footer), done on the recording's own thread, so that a write that fails (a full disk)
/// is kept and reported, and every later message dropped. (The SDK's `FileSink` writes on
/// a thread of its own, whose death on ENOSPC can leave the stream's flush waiting for
/// ever: `compare` hung on a full tmpfs.)
struct CheckedFileSink(Arc<std::sync::Mutex<EncoderState>>);

/// The handle that finishes a [`CheckedFileSink`]'s file after its stream is dropped.
struct CheckedFile(Arc<std::sync::Mutex<EncoderState>>);

impl CheckedFileSink {
    /// Creates the file `path` and its encoder.
    fn create(path: &Path) -> Result<(CheckedFileSink, CheckedFile), String> {
        use rerun::external::re_log_encoding::{Encoder, EncodingOptions};
        let file = std::fs::File::create(path).map_err(|e| e.to_string())?;
        let encoder = Encoder::new_eager(
            rerun::external::re_build_info::CrateVersion::LOCAL,
            EncodingOptions::PROTOBUF_COMPRESSED,
            std::io::BufWriter::new(file),
        )
        .map_err(|e| e.to_string())?;
        let state = Arc::new(std::sync::Mutex::new(EncoderState {
            encoder: Some(encoder),
            error: None,
        }));
        Ok((CheckedFileSink(state.clone()), CheckedFile(state)))
    }
}

impl CheckedFile {
    /// Finishes the file: its footer, the last bytes; the first error of all its writes.
    fn finish(&self) -> Result<(), String> {
        self.0
            .lock()
            .map_err(|_| "the recording's writer failed".to_string())?
            .finish()
    }
}

impl LogSink for CheckedFileSink {
    fn send(&self, msg: rerun::external::re_log_types::LogMsg) {
        let Ok(mut s) = self.0.lock() else { return };
        if let Some(e) = s.encoder.as_mut() {
            if let Err(x) = e.append(&msg) {
                s.fail(x);
            }
        }
    }

    fn flush_blocking(&self, _timeout: Duration) -> Result<(), rerun::sink::SinkFlushError> {
        let Ok(mut s) = self.0.lock() else {
            return Err(rerun::sink::SinkFlushError::failed(
                "the recording's writer failed",
            ));
        };
        if let Some(e) = s.encoder.as_mut() {
            if let Err(x) = e.flush_blocking() {
                s.fail(x);
            }
        }
        s.result().map_err(rerun::sink::SinkFlushError::failed)
    }
}

/// Streams to the spawned and/or connected viewer on a thread of its own, waiting at most
/// the time-out: a viewer that is not listening makes the SDK block, not fail.
fn stream_to_viewers<T: Send + 'static>(
    dest: &Destinations,
    name: &str,
    log: Arc<LogFn<T>>,
) -> Result<T, RecordError> {
    let timeout = dest
        .viewer_timeout
        .unwrap_or(Duration::from_secs_f64(crate::io::DEFAULT_VIEWER_TIMEOUT_S));
    let what = match (&dest.connect, dest.spawn) {
        (Some(url), _) => url.clone(),
        (None, _) => "the spawned viewer".to_string(),
    };
    let (tx, rx) = std::sync::mpsc::channel();
    let (dest, name) = (dest.clone(), name.to_string());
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
                let (summary, flushed) = record_to(sinks, &name, &*log, timeout)?;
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

/// Records the flight of `study` to the file `path` only, atomically; see
/// [`write_recording`].
pub fn save_recording(
    path: &Path,
    vehicle: &Vehicle,
    profile: Option<&WindProfile>,
    study: &Study,
    options: &RecordOptions,
) -> Result<RecordSummary, RecordError> {
    let dest = Destinations {
        save: Some(path.to_path_buf()),
        ..Destinations::default()
    };
    write_recording(&dest, vehicle, profile, study, options)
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

/// Checks that the closed temporary file `tmp` is a complete recording (not empty); the
/// message says what is wrong.
fn check_complete(tmp: &Path) -> Result<(), String> {
    let len = std::fs::metadata(tmp).map_err(|e| e.to_string())?.len();
    if len == 0 {
        return Err("the recording came out empty".into());
    }
    Ok(())
}
