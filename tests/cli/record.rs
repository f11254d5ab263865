//! The Rerun recording of `lvwind run`: read back with Rerun's own decoder (the entity
//! paths, the number of samples, scalars equal to the CSV values at the same times, the
//! blueprint), written atomically, and accepted by the official CLI (`rerun rrd verify`,
//! `rerun rrd print -v` from the `rerun-sdk==0.36.3` Python package that `.ci/run` installs).

use crate::common::rrd::{cli_or_skip, csv, decode, nanos};
use crate::common::temp_dir;
use lvwind::record::{self, paths, RecordOptions, TIMELINE};
use lvwind::vehicle::Vehicle;
use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};
use std::collections::BTreeSet;
use std::ffi::OsStr;
use std::os::unix::process::CommandExt as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

fn lvwind<I, S>(args: I) -> std::process::Output
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    let out = Command::new(env!("CARGO_BIN_EXE_lvwind"))
        .args(args)
        .output()
        .expect("cannot start lvwind");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "lvwind panicked:\n{stderr}");
    out
}

/// The default profile's flight in the pitch plane (`lvwind run --wind-mode magnitude`, 100
/// Hz, with the rigid comparison), flown once for all the tests of this file, into its own
/// directory: the recording's pitch-plane structure (the flight in both planes, the default,
/// is [`vector_run`]'s and the ARM sounding's below).
fn default_run() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = temp_dir("default");
        let out = lvwind([
            OsStr::new("run"),
            OsStr::new("--wind-mode"),
            OsStr::new("magnitude"),
            OsStr::new("--out"),
            dir.as_os_str(),
        ]);
        assert!(
            out.status.success(),
            "lvwind run failed:\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(stdout.contains("flight.rrd"), "{stdout}");
        dir
    })
}

#[test]
fn the_recording_reads_back_with_rerun_s_decoder() {
    let dir = default_run();
    let rrd = dir.join("flight.rrd");
    let d = decode(&rrd);
    let table = csv(&dir.join("timeseries.csv"));
    let n = table["time_s"].len();
    assert!(
        n > 8_000,
        "a full flight at 100 Hz has ~9,000 samples, got {n}"
    );

    // every entity the recording promises
    let vehicle = Vehicle::default_booster();
    let expected: Vec<String> = [
        paths::CENTRELINE,
        paths::OUTLINE,
        paths::OUTLINE_UNDEFORMED,
        paths::SLOSH,
        paths::THRUST,
        paths::AIR_VELOCITY,
        paths::WIND,
        paths::STATIONS,
        paths::TRAJECTORY,
        paths::WORLD_VEHICLE,
        paths::WIND_PROFILE,
        paths::WIND_PROFILE_ARROWS,
        paths::WIND_PROFILE_MARK,
        paths::ALTITUDE_MARK,
        paths::MOMENT_FLEXIBLE,
        paths::MOMENT_RIGID,
        paths::MOMENT_ENVELOPE,
        paths::MOMENT_AXES,
        paths::MOMENT_LABELS,
        paths::MOMENT_AT_STATION,
        paths::ALTITUDE,
        paths::MACH,
        paths::DYNAMIC_PRESSURE,
        paths::ANGLES_OF_ATTACK,
        paths::Q_ALPHA,
        paths::BENDING_MOMENT_FLEXIBLE,
        paths::BENDING_MOMENT_MODAL,
        paths::BENDING_MOMENT_RIGID,
        paths::BENDING_MOMENT_STATIC_ELASTIC,
        paths::DYNAMIC_INCREMENT,
        paths::ATTITUDE,
        paths::GIMBAL,
        paths::MODES,
        paths::SLOSH_PLOTS,
        paths::WIND_AT_VEHICLE,
        paths::ABOUT,
    ]
    .iter()
    .map(|p| p.to_string())
    .collect();
    let modes = vehicle.modal_damping.len();
    let entities = d.entities();
    for e in &expected {
        assert!(
            entities.contains(&format!("/{e}")),
            "missing entity {e}; the recording has {entities:?}"
        );
    }

    // one row a sample on every time series of the flexible flight, each line of a
    // multi-line entity at its instance
    for e in [
        paths::ALTITUDE,
        paths::BENDING_MOMENT_FLEXIBLE,
        paths::GIMBAL,
        paths::MODES,
        paths::SLOSH_PLOTS,
        paths::ANGLES_OF_ATTACK,
        paths::WIND_AT_VEHICLE,
    ] {
        assert_eq!(d.rows(e), n, "{e}: rows");
    }
    // the geometry at every other sample (100 Hz flown, drawn at 50 Hz), from the first:
    // the drawn times are the flight's samples 0, 2, 4, ...
    let drawn: Vec<i64> = table["time_s"]
        .iter()
        .step_by(2)
        .map(|t| nanos(t.expect("a time")))
        .collect();
    assert_eq!(lvwind::record::GEOMETRY_RATE_HZ, 50.0);
    for e in [
        paths::CENTRELINE,
        paths::OUTLINE,
        paths::SLOSH,
        paths::THRUST,
        paths::AIR_VELOCITY,
        paths::WIND,
        paths::WORLD_VEHICLE,
        paths::WIND_PROFILE_MARK,
        paths::MOMENT_FLEXIBLE,
    ] {
        assert_eq!(d.times(e), drawn, "{e}: drawn times");
    }

    // the centreline: 15 coloured pieces (31 of the 61 grid edges) at every drawn sample
    let strips = rerun::LineStrips3D::descriptor_strips().component;
    assert_eq!(vehicle.grid.edges.len(), 61);
    for c in d.temporal(paths::CENTRELINE) {
        for offsets in c.iter_component_offsets(strips) {
            assert_eq!(offsets.len, 15);
        }
    }

    // scalars equal the CSV at the same times
    for (entity, column) in [
        (paths::ALTITUDE, "altitude_m"),
        (paths::BENDING_MOMENT_FLEXIBLE, "bending_moment_n_m"),
        (paths::BENDING_MOMENT_MODAL, "bending_moment_modal_n_m"),
        (paths::WIND_AT_VEHICLE, "wind_m_s"),
        (paths::BENDING_MOMENT_RIGID, "bending_moment_rigid_n_m"),
    ] {
        let series = d.scalars(entity);
        let mut compared = 0;
        for (t, v) in table["time_s"].iter().zip(&table[column]) {
            let (Some(t), Some(v)) = (t, v) else { continue };
            let got = series
                .get(&nanos(*t))
                .unwrap_or_else(|| panic!("{entity}: no value at t = {t} s"));
            assert_eq!(got, v, "{entity} at t = {t} s: recording vs CSV {column}");
            compared += 1;
        }
        assert!(compared > 8_000, "{entity}: compared only {compared} rows");
    }
    // the lines of multi-line entities: the modal coordinates in mm equal the CSV's metres
    // times 1000, the gimbal angle in degrees the CSV's radians
    for i in 0..modes {
        let q = d.line(paths::mode(i));
        let col = &table[&format!("modal_q{}_m", i + 1)];
        for (t, v) in table["time_s"].iter().zip(col) {
            let (Some(t), Some(v)) = (t, v) else { continue };
            assert_eq!(q[&nanos(*t)], 1e3 * v, "q{} at {t} s", i + 1);
        }
    }
    let delta = d.line(paths::GIMBAL_ANGLE);
    for (t, v) in table["time_s"].iter().zip(&table["gimbal_angle_rad"]) {
        let (Some(t), Some(v)) = (t, v) else { continue };
        assert_eq!(delta[&nanos(*t)], v.to_degrees(), "delta at {t} s");
    }

    // the layout travels with the recording
    assert!(
        d.blueprint_entities.iter().any(|e| e == "/viewport"),
        "no blueprint viewport: {:?}",
        d.blueprint_entities
    );
    assert!(
        d.blueprint_entities.iter().any(|e| e.starts_with("/view/")),
        "no blueprint views"
    );
    // the time-series views show the whole flight
    assert!(
        d.blueprint_entities
            .iter()
            .filter(|e| e.ends_with("/TimeAxis"))
            .count()
            >= 5,
        "no time-axis properties: {:?}",
        d.blueprint_entities
    );

    // nothing half-written beside it
    let names: BTreeSet<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        names,
        ["flight.rrd", "summary.json", "timeseries.csv"]
            .iter()
            .map(|s| s.to_string())
            .collect()
    );
}

/// The default flight, `lvwind run` (both planes through trail C), flown once.
fn vector_run() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = temp_dir("default-vector");
        let out = lvwind([OsStr::new("run"), OsStr::new("--out"), dir.as_os_str()]);
        assert!(
            out.status.success(),
            "lvwind run failed:\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        dir
    })
}

#[test]
fn the_file_is_within_its_budget() {
    // issue 26: a pitch-plane recording at most 10 MB (it was 29.3 MB with the geometry at
    // 100 Hz, every grid edge and one entity a line); the default, in both planes, at most
    // 20 MB as the ARM sounding's (15.8 MB measured through trail C)
    let size = |d: &Path| std::fs::metadata(d.join("flight.rrd")).unwrap().len();
    let (pitch, both) = (size(default_run()), size(vector_run()));
    eprintln!("trail C's recording: {pitch} bytes in the pitch plane, {both} in both planes");
    assert!(pitch <= 10_000_000, "flight.rrd is {pitch} bytes");
    assert!(both <= 20_000_000, "the default flight.rrd is {both} bytes");
    let d = decode(&vector_run().join("flight.rrd"));
    assert!(
        d.entities().iter().any(|e| e.contains("yaw")),
        "flown in both planes"
    );
}

/// The recording opens on its event: the time panel selects the strongest shear-layer
/// response's window of the summary, the plots' time axes span it with 10 s each side, and a
/// vehicle view is pinned at a drawn instant inside it. In a flight in both planes the
/// strongest response is either plane's: through trail C the yaw plane's.
#[test]
fn the_recording_opens_on_the_strongest_layer_response() {
    assert_eq!(
        opens_on_the_strongest_layer_response(default_run()),
        "pitch"
    );
    assert_eq!(opens_on_the_strongest_layer_response(vector_run()), "yaw");
}

/// Checks that the recording in `dir` opens on the strongest layer response of its summary,
/// and returns the plane whose response that is.
fn opens_on_the_strongest_layer_response(dir: &Path) -> &'static str {
    let d = decode(&dir.join("flight.rrd"));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    // the oracle: the layer with the largest |increment| in summary.json, of either plane
    let planes = [
        ("pitch", &summary["layers"]["layers"]),
        ("yaw", &summary["two_plane"]["yaw_layers"]["layers"]),
    ];
    let (plane, strongest) = planes
        .iter()
        .filter_map(|(p, l)| Some((*p, l.as_array()?)))
        .flat_map(|(p, l)| l.iter().map(move |r| (p, r)))
        .filter(|(_, l)| l["peak_increment_n_m"].is_number())
        .max_by(|a, b| {
            let m = |x: &serde_json::Value| x["peak_increment_n_m"].as_f64().unwrap().abs();
            m(a.1).total_cmp(&m(b.1))
        })
        .expect("a layer with a response");
    let w = &strongest["window_s"];
    let (a, b) = (w[0].as_f64().unwrap(), w[1].as_f64().unwrap());
    let bt = d.blueprint_times();
    assert_eq!(bt.selection, Some((nanos(a), nanos(b))), "{bt:?}");
    assert!(bt.plot_ranges.len() >= 5, "{bt:?}");
    for r in &bt.plot_ranges {
        assert_eq!(*r, (Some(nanos(a - 10.0)), Some(nanos(b + 10.0))), "{bt:?}");
    }
    assert_eq!(bt.pinned.len(), 1, "{bt:?}");
    let (title, t0, t1) = &bt.pinned[0];
    assert_eq!(t0, t1, "one instant");
    assert!(title.starts_with("vehicle at"), "{title}");
    assert_eq!(title.contains("yaw plane"), plane == "yaw", "{title}");
    let peak = strongest["peak_increment_time_s"].as_f64().unwrap();
    assert!(
        (*t0 as f64 * 1e-9 - peak).abs() <= 0.01 + 1e-9,
        "{t0} vs {peak}"
    );
    // the pinned instant is a drawn one: the vehicle is there to show
    assert!(d.times(paths::CENTRELINE).contains(t0));
    plane
}

#[test]
fn save_and_no_record_choose_the_file() {
    let dir = temp_dir("options");
    let other = dir.join("elsewhere.rrd");
    let args = |extra: &[&OsStr]| {
        let mut a: Vec<&OsStr> = vec![
            OsStr::new("run"),
            OsStr::new("--sample-rate"),
            OsStr::new("10"),
            OsStr::new("--no-compare"),
            OsStr::new("--out"),
            dir.as_os_str(),
        ];
        a.extend_from_slice(extra);
        lvwind(a)
    };
    let out = args(&[OsStr::new("--save"), other.as_os_str()]);
    assert!(out.status.success());
    assert!(other.exists() && !dir.join("flight.rrd").exists());
    std::fs::remove_file(&other).unwrap();
    let out = args(&[OsStr::new("--no-record")]);
    assert!(out.status.success());
    assert!(!other.exists() && !dir.join("flight.rrd").exists());
    let out = args(&[OsStr::new("--deflection-scale"), OsStr::new("nan")]);
    assert_eq!(out.status.code(), Some(2));
    // a URL that is no viewer's address: bad input, found before the flight
    std::fs::remove_file(dir.join("timeseries.csv")).unwrap();
    let out = args(&[OsStr::new("--connect"), OsStr::new("http://127.0.0.1:9876")]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("--connect http://127.0.0.1:9876: not a viewer's address"),
        "{stderr}"
    );
    assert!(!dir.join("timeseries.csv").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

fn short_flight() -> (Vehicle, lvwind::study::Study) {
    let v = Vehicle::default_booster();
    let o = lvwind::flight::FlightOptions {
        time_limit_s: 2.0,
        sample_rate_hz: 20.0,
        ..Default::default()
    };
    let t = lvwind::study::study(&v, None, &lvwind::study::StudyOptions::new(o, false)).unwrap();
    (v, t)
}

#[test]
fn a_failed_recording_leaves_no_file() {
    let dir = temp_dir("atomic");
    let (v, mut t) = short_flight();
    let path = dir.join("flight.rrd");
    // a complete one first
    record::save_recording(&path, &v, None, &t, &RecordOptions::default()).unwrap();
    assert!(path.exists());
    std::fs::remove_file(&path).unwrap();
    // a failure after the file was opened: nothing under the final name, no temporary
    t.flight.samples.clear();
    let e = record::save_recording(&path, &v, None, &t, &RecordOptions::default());
    assert!(e.is_err());
    // bad options
    let (_, t) = short_flight();
    let bad = RecordOptions {
        deflection_scale: f64::NAN,
        ..RecordOptions::default()
    };
    assert!(record::save_recording(&path, &v, None, &t, &bad).is_err());
    // a directory that does not exist
    let missing = dir.join("no-such-dir").join("flight.rrd");
    assert!(record::save_recording(&missing, &v, None, &t, &RecordOptions::default()).is_err());
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
    assert!(left.is_empty(), "left behind: {left:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The `rerun` CLI of the pinned Python package: `LVWIND_RERUN_CLI`, else `.venv/bin/rerun`
/// of the checkout, else `rerun` on PATH.
#[test]
fn the_official_cli_verifies_and_prints_the_recording() {
    let Some(cli) = cli_or_skip("the_official_cli_verifies_and_prints_the_recording") else {
        return;
    };
    let rrd = default_run().join("flight.rrd");
    let out = Command::new(&cli)
        .args([OsStr::new("rrd"), OsStr::new("verify"), rrd.as_os_str()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "rerun rrd verify failed:\n{stderr}");
    assert!(stderr.contains("verified without error"), "{stderr}");

    let out = Command::new(&cli)
        .args([
            OsStr::new("rrd"),
            OsStr::new("print"),
            OsStr::new("-v"),
            rrd.as_os_str(),
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "rerun rrd print -v failed");
    let text = String::from_utf8_lossy(&out.stdout);
    for (entity, archetype) in [
        (paths::CENTRELINE, "LineStrips3D"),
        (paths::OUTLINE, "LineStrips3D"),
        (paths::SLOSH, "Points3D"),
        (paths::THRUST, "Arrows3D"),
        (paths::WIND, "Arrows3D"),
        (paths::AIR_VELOCITY, "Arrows3D"),
        (paths::WIND_PROFILE, "LineStrips3D"),
        (paths::TRAJECTORY, "LineStrips3D"),
        (paths::MOMENT_FLEXIBLE, "LineStrips2D"),
        (paths::MOMENT_ENVELOPE, "LineStrips2D"),
        (paths::BENDING_MOMENT_FLEXIBLE, "Scalars"),
        (paths::BENDING_MOMENT_RIGID, "Scalars"),
        (paths::GIMBAL, "Scalars"),
        (paths::ABOUT, "TextDocument"),
    ] {
        let needle = format!("/{entity}@{archetype}:");
        assert!(
            text.contains(&needle),
            "rerun rrd print -v shows no {needle}"
        );
    }
    assert!(text.contains("Blueprint"), "no blueprint store");
}

/// Decodes the messages of a stream that may end mid-message (a receiver still writing),
/// keeping the recording chunks read before the end.
fn decode_partial(path: &Path) -> Vec<Chunk> {
    let file = std::fs::File::open(path).unwrap();
    let mut chunks = Vec::new();
    for msg in DecoderApp::decode_lazy(std::io::BufReader::new(file)) {
        match msg {
            Ok(LogMsg::ArrowMsg(store, arrow)) if store.is_recording() => {
                chunks.push(Chunk::from_arrow_msg(&arrow).expect("a valid chunk"))
            }
            Ok(_) => {}
            Err(_) => break,
        }
    }
    chunks
}

/// A receiver process group, stopped when dropped (also when the test fails).
struct Receiver(std::process::Child);

impl Drop for Receiver {
    fn drop(&mut self) {
        let _ = Command::new("kill")
            .args(["-KILL", "--", &format!("-{}", self.0.id())])
            .status();
        let _ = self.0.wait();
    }
}

#[test]
fn connect_streams_to_a_running_viewer() {
    let Some(cli) = cli_or_skip("connect_streams_to_a_running_viewer") else {
        return;
    };
    let dir = temp_dir("connect");
    let received = dir.join("received.rrd");
    let port = 19_300 + (std::process::id() % 500) as u16;
    // a headless receiver: the official CLI saving what it is sent
    let receiver = Command::new(&cli)
        .args([OsStr::new("--port"), OsStr::new(&port.to_string())])
        .args([OsStr::new("--save"), received.as_os_str()])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        // its own process group: the pip-installed `rerun` is a Python wrapper that starts
        // the real binary as a child, and both must be stopped
        .process_group(0)
        .spawn()
        .expect("start the rerun receiver");
    let receiver = Receiver(receiver);
    let url = format!("rerun+http://127.0.0.1:{port}/proxy");
    let listening = (0..100).any(|_| {
        std::thread::sleep(std::time::Duration::from_millis(100));
        std::net::TcpStream::connect(("127.0.0.1", port)).is_ok()
    });
    let out = listening.then(|| {
        lvwind([
            OsStr::new("run"),
            OsStr::new("--sample-rate"),
            OsStr::new("10"),
            OsStr::new("--no-compare"),
            OsStr::new("--no-record"),
            OsStr::new("--connect"),
            OsStr::new(&url),
            OsStr::new("--out"),
            dir.join("out").as_os_str(),
        ])
    });
    // wait until the receiver's file stops growing, then stop it
    let mut last = 0;
    for _ in 0..50 {
        std::thread::sleep(std::time::Duration::from_millis(200));
        let len = std::fs::metadata(&received).map(|m| m.len()).unwrap_or(0);
        if len > 0 && len == last {
            break;
        }
        last = len;
    }
    drop(receiver);
    assert!(listening, "the receiver did not listen on port {port}");
    let out = out.unwrap();
    assert!(
        out.status.success(),
        "lvwind run --connect failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!dir.join("out").join("flight.rrd").exists());
    let chunks = decode_partial(&received);
    let rows = |entity: &str| -> usize {
        let want = format!("/{entity}");
        chunks
            .iter()
            .filter(|c| c.entity_path().to_string() == want && !c.is_static())
            .map(|c| c.num_rows())
            .sum()
    };
    let samples = std::fs::read_to_string(dir.join("out").join("timeseries.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    assert_eq!(rows(paths::ALTITUDE), samples, "streamed altitude rows");
    assert_eq!(rows(paths::CENTRELINE), samples, "streamed centreline rows");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The shear layers in the recording of the default flight (trail C): each layer of
/// summary.json drawn on the wind profile, a text-log entry at each crossing time and a
/// marker there on the bending-moment and q1 plots with the flight's own values (the CSV).
#[test]
fn shear_layer_crossings_are_on_the_timeline() {
    let dir = default_run();
    let d = decode(&dir.join("flight.rrd"));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let layers = summary["layers"]["layers"].as_array().unwrap();
    let crossings: Vec<f64> = layers
        .iter()
        .filter_map(|l| l["crossing_time_s"].as_f64())
        .collect();
    assert!(crossings.len() >= 2, "{layers:?}");
    let entities = d.entities();
    assert!(entities.contains(&format!("/{}", paths::SHEAR_LAYERS)));
    // the text log: one row per crossing (and per warning: none here), at the crossing times
    let text = rerun::TextLog::descriptor_text().component;
    let mut logged: Vec<(i64, String)> = Vec::new();
    for c in d.temporal(paths::EVENTS) {
        let times = c
            .timelines()
            .get(&rerun::TimelineName::from(TIMELINE))
            .unwrap()
            .times_raw()
            .to_vec();
        let texts: Vec<String> = c
            .iter_slices::<String>(text)
            .map(|v| v.into_iter().map(|s| s.to_string()).collect::<String>())
            .collect();
        logged.extend(times.into_iter().zip(texts));
    }
    assert_eq!(logged.len(), crossings.len(), "{logged:?}");
    for (t, (lt, s)) in crossings.iter().zip(&logged) {
        assert_eq!(*lt, nanos(*t));
        assert!(s.contains("shear layer") && s.contains("crossed"), "{s}");
    }
    // the markers carry the flight's values at the sample at (or just after) the crossing
    let table = csv(&dir.join("timeseries.csv"));
    let times: Vec<f64> = table["time_s"].iter().map(|x| x.unwrap()).collect();
    let bm = d.scalars(paths::BENDING_MOMENT_LAYERS);
    let q1 = d.scalars(paths::MODE_LAYERS);
    for t in &crossings {
        let j = times.partition_point(|x| x < t);
        let m = bm[&nanos(*t)];
        assert_eq!(m, table["bending_moment_n_m"][j].unwrap());
        assert!((q1[&nanos(*t)] - 1e3 * table["modal_q1_m"][j].unwrap()).abs() < 1e-9);
    }
}

/// The recording is drawn from the study that the summary was made from: a study of trail E
/// with layer options and trust criteria of its own (thinner layers, a lower shear threshold,
/// an elastic-slope bound that the flight exceeds) is written as summary.json and as a
/// recording, and the recording's text log holds exactly summary.json's layer crossings and
/// warnings, at their times, in time order. The options differ from the defaults in what they
/// find (checked here), so a recording that re-analysed the flight with the defaults fails.
#[test]
fn the_recordings_events_are_the_layers_and_warnings_of_summary_json() {
    use lvwind::analysis::LayerOptions;
    use lvwind::analysis::TrustCriteria;
    use lvwind::study::{study, StudyOptions};
    let v = Vehicle::default_booster();
    let p = lvwind::wind::shipped_profile("trail-e.csv")
        .unwrap()
        .unwrap();
    let layers = LayerOptions {
        thicknesses_m: vec![150.0, 450.0],
        per_thickness: 4,
        relative_threshold: 0.4,
        min_shear_per_s: 0.004,
        pad_s: 1.0,
        ..LayerOptions::default()
    };
    let trust = TrustCriteria {
        max_elastic_slope_rad: 1e-4,
        ..TrustCriteria::default()
    };
    let mut o = StudyOptions::new(lvwind::flight::FlightOptions::default(), true);
    o.layers = Some(layers.clone());
    o.trust = trust;
    let s = study(&v, Some(&p), &o).unwrap();
    let mut defaults = o.clone();
    defaults.layers = Some(LayerOptions::default());
    defaults.trust = TrustCriteria::default();
    let d = study(&v, Some(&p), &defaults).unwrap();
    let count = |s: &lvwind::study::Study| {
        let l = s.summary.layers.as_ref().unwrap().layers.len();
        (l, s.summary.warnings.len())
    };
    assert_ne!(count(&s).0, count(&d).0, "the layer options change nothing");
    assert!(
        count(&s).1 > count(&d).1,
        "the trust criteria change nothing"
    );

    let dir = temp_dir("drawn-from-study");
    lvwind::analysis::write_outputs(&dir, &s.flight, s.rigid(), &s.summary).unwrap();
    let rrd = dir.join("flight.rrd");
    record::save_recording(&rrd, &v, Some(&p), &s, &RecordOptions::default()).unwrap();
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();

    // what summary.json says the log must hold: (time, what the text must contain)
    let mut want: Vec<(i64, Vec<String>)> = Vec::new();
    for (n, l) in json["layers"]["layers"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
    {
        let Some(t) = l["crossing_time_s"].as_f64() else {
            continue;
        };
        let layer = &l["layer"];
        let mut needles = vec![format!(
            "shear layer {} crossed: {:.0}-{:.0} m",
            n + 1,
            layer["bottom_m"].as_f64().unwrap(),
            layer["top_m"].as_f64().unwrap()
        )];
        if let Some(m) = l["peak_increment_n_m"].as_f64() {
            needles.push(format!("peak {m:.4e} N m"));
        }
        want.push((nanos(t), needles));
    }
    for w in json["warnings"].as_array().unwrap() {
        let tag = if w["untrusted"].as_bool().unwrap() {
            "UNTRUSTED"
        } else {
            "warning"
        };
        let text = format!("{tag}: {}", w["message"].as_str().unwrap());
        want.push((nanos(w["time_s"].as_f64().unwrap()), vec![text]));
    }
    want.sort_by_key(|w| w.0);

    let decoded = decode(&rrd);
    let text = rerun::TextLog::descriptor_text().component;
    let mut logged: Vec<(i64, String)> = Vec::new();
    for c in decoded.temporal(paths::EVENTS) {
        let times = c
            .timelines()
            .get(&rerun::TimelineName::from(TIMELINE))
            .unwrap()
            .times_raw()
            .to_vec();
        let texts: Vec<String> = c
            .iter_slices::<String>(text)
            .map(|v| v.into_iter().map(|s| s.to_string()).collect::<String>())
            .collect();
        logged.extend(times.into_iter().zip(texts));
    }
    assert_eq!(
        logged.len(),
        want.len(),
        "logged {logged:#?}\nsummary.json {want:#?}"
    );
    for ((lt, text), (wt, needles)) in logged.iter().zip(&want) {
        assert_eq!(lt, wt, "{text}");
        for needle in needles {
            assert!(text.contains(needle.as_str()), "{text:?} lacks {needle:?}");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The stability recording opens on its worst analysed time: the time panel selects it
/// (half-way to its neighbours), and the loop-magnitude view is pinned at it. The oracle is
/// stability.json: the time with the most shortfalls, ties to the smallest flexible-loop
/// phase margin.
#[test]
fn the_stability_recording_opens_on_the_worst_time() {
    let dir = run_into("stability-focus", &["stability", "--calm", "--every", "10"]);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("stability.json")).unwrap())
            .unwrap();
    let times = json["times"].as_array().unwrap();
    let key = |x: &serde_json::Value| {
        (
            x["shortfalls"].as_array().unwrap().len(),
            -x["flexible_loop"]["phase_margin_deg"]
                .as_f64()
                .unwrap_or(f64::INFINITY),
        )
    };
    let (i, worst) = times
        .iter()
        .enumerate()
        .max_by(|a, b| {
            let (ka, kb) = (key(a.1), key(b.1));
            ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
        })
        .unwrap();
    assert!(!worst["shortfalls"].as_array().unwrap().is_empty());
    let t = |j: usize| times[j]["time_s"].as_f64().unwrap();
    let tw = t(i);
    let (before, after) = (t(i.saturating_sub(1)), t((i + 1).min(times.len() - 1)));
    let d = decode(&dir.join("stability.rrd"));
    let bt = d.blueprint_times();
    assert_eq!(
        bt.selection,
        Some((nanos(0.5 * (before + tw)), nanos(0.5 * (tw + after)))),
        "{bt:?}"
    );
    assert_eq!(bt.pinned.len(), 1, "{bt:?}");
    assert_eq!((bt.pinned[0].1, bt.pinned[0].2), (nanos(tw), nanos(tw)));
    assert!(bt.pinned[0].0.starts_with("loop |L| at"), "{bt:?}");
    // no legends over the plots: the text "lines" names each line's colour instead
    assert!(d.entities().contains("/lines"), "{:?}", d.entities());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A demo's recording opens on its lesson: the time panel selects the lesson's stretch, and
/// each case's vehicle view is pinned at the drawn instant nearest the largest |moment at
/// the load station| of any case inside it (read back from the recording's own series).
#[test]
fn a_demo_recording_opens_on_the_lesson_s_stretch() {
    use lvwind::record::compare::{series_path, vehicle_path};
    let dir = run_into("demo-focus", &["demo", "resonance"]);
    let d = decode(&dir.join("demo-resonance.rrd"));
    let bt = d.blueprint_times();
    let (a, b) = bt.selection.expect("a time selection");
    assert!(a < b, "{bt:?}");
    let cases = ["smooth", "resonant", "detuned"];
    let mut peak = (0.0f64, 0i64);
    for c in cases {
        for (t, m) in d.scalars(&series_path(c, "bending_moment")) {
            if t >= a && t <= b && m.abs() > peak.0 {
                peak = (m.abs(), t);
            }
        }
    }
    assert_eq!(bt.pinned.len(), cases.len(), "{bt:?}");
    for c in cases {
        let (_, t0, t1) = bt
            .pinned
            .iter()
            .find(|p| p.0.starts_with(&format!("{c} at")))
            .unwrap_or_else(|| panic!("no pinned view of {c}: {bt:?}"));
        assert_eq!(t0, t1);
        // drawn at 25 Hz: within half a drawing interval of the peak, and drawn there
        assert!((t0 - peak.1).abs() <= 20_000_000, "{c}: {t0} vs {}", peak.1);
        assert!(d
            .times(&format!("{}/centreline", vehicle_path(c)))
            .contains(t0));
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Runs `lvwind ARGS --out DIR` into a fresh directory tagged `tag`, asserts that it
/// succeeded, and returns the directory.
fn run_into(tag: &str, args: &[&str]) -> PathBuf {
    let dir = temp_dir(tag);
    let mut a: Vec<&OsStr> = args.iter().map(OsStr::new).collect();
    a.extend([OsStr::new("--out"), dir.as_os_str()]);
    let out = lvwind(a);
    assert!(
        out.status.success(),
        "lvwind {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    dir
}

/// The margin of safety along the body (issue 23) is drawn at 10 Hz through the flight, and
/// in the colour its sign gives: trail C's margins are all positive (timeseries.csv's
/// smallest margin of every sample, of any indicator, is above zero), so every strip of every
/// row is green.
#[test]
fn the_margin_along_the_body_is_drawn_at_10_hz_green_where_positive() {
    let dir = default_run();
    let d = decode(&dir.join("flight.rrd"));
    let cols = csv(&dir.join("timeseries.csv"));
    let least = cols["minimum_margin_of_safety"]
        .iter()
        .flatten()
        .fold(f64::INFINITY, |a, b| a.min(*b));
    assert!(least > 0.0, "trail C's smallest margin {least}");
    let times = d.times(paths::MARGIN_ALONG_BODY);
    let end = cols["time_s"]
        .iter()
        .flatten()
        .fold(0.0f64, |a, b| a.max(*b));
    assert_eq!(times[0], 0);
    // every 0.1 s; the flight's last sample (the profile top, met between two samples) may
    // close the series sooner
    let last = times.len() - 2;
    for (k, w) in times.windows(2).enumerate() {
        if k == last && w[1] == nanos(end) {
            assert!(w[1] - w[0] <= nanos(0.1), "the last row");
            continue;
        }
        assert_eq!(w[1] - w[0], nanos(0.1), "10 Hz");
    }
    assert!(
        (times.len() as f64 - (10.0 * end).floor() - 1.0).abs() <= 1.0,
        "{} rows for {end} s",
        times.len()
    );
    let green = 0x3c_c8_5a_ff_u32;
    let colors = rerun::LineStrips2D::descriptor_colors().component;
    let mut n = 0;
    for c in d.temporal(paths::MARGIN_ALONG_BODY) {
        for row in c.iter_slices::<u32>(colors) {
            assert!(!row.is_empty());
            for &k in row {
                assert_eq!(k, green, "a strip not green");
                n += 1;
            }
        }
    }
    assert!(n >= times.len());
}

/// The smallest-margin plot reads back equal to timeseries.csv's `minimum_margin_of_safety`
/// at every tenth sample (10 Hz of the 100 Hz flight).
#[test]
fn the_minimum_margin_plot_is_the_csv_column_at_10_hz() {
    let dir = default_run();
    let d = decode(&dir.join("flight.rrd"));
    let cols = csv(&dir.join("timeseries.csv"));
    let plot = d.scalars(paths::MINIMUM_MARGIN);
    let (t, m) = (&cols["time_s"], &cols["minimum_margin_of_safety"]);
    let mut n = 0;
    for j in (0..t.len()).step_by(10) {
        let (Some(tj), Some(mj)) = (t[j], m[j]) else {
            continue;
        };
        let v = plot[&nanos(tj)];
        assert!(
            (v - mj).abs() <= 1e-12 * mj.abs(),
            "at {tj} s: {v} against {mj}"
        );
        n += 1;
    }
    assert_eq!(n, plot.len(), "one plotted value per tenth sample");
}

/// The ARM sounding of 2019-01-01 (05:32 UTC) flown in both planes (`--wind-mode vector`,
/// the default azimuth, the wind ramped in below 100 m), once for the tests of this file.
fn two_plane_run() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let profile = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/profiles/real/sgpsondewnpnC1.b1.20190101.053200.cdf"
        );
        run_into(
            "two-plane",
            &[
                "run",
                "--profile",
                profile,
                "--ramp-below",
                "100",
                "--wind-mode",
                "vector",
            ],
        )
    })
}

/// The entities that only a flight in both planes records.
const TWO_PLANE_ENTITIES: [&str; 14] = [
    paths::RESULTANT_MOMENT,
    paths::NOSE_DEFLECTION,
    paths::WORLD_AXES,
    paths::MOMENT_YAW,
    paths::MOMENT_RESULTANT,
    paths::MOMENT_RESULTANT_ENVELOPE,
    paths::RESULTANT_AT_STATION,
    paths::CROSSRANGE,
    paths::BENDING_MOMENT_YAW,
    paths::BENDING_MOMENT_RESULTANT,
    paths::RESULTANT_DIRECTION,
    paths::YAW_ATTITUDE,
    paths::YAW_MODES,
    paths::YAW_SLOSH_PLOTS,
];

/// The yaw plane's time series of a flight in both planes read back with Rerun's decoder
/// equal to timeseries.csv's columns at every sample (the same f64, in the recording's
/// units: degrees of the CSV's radians, millimetres of its metres), one row a sample; the
/// pitch plane's lines of the shared entities keep their places.
#[test]
fn the_two_plane_series_read_back_equal_to_the_csv() {
    let dir = two_plane_run();
    let d = decode(&dir.join("flight.rrd"));
    let table = csv(&dir.join("timeseries.csv"));
    let n = table["time_s"].len();
    assert!(n > 5_000, "{n} samples");
    let entities = d.entities();
    for e in TWO_PLANE_ENTITIES {
        assert!(entities.contains(&format!("/{e}")), "missing {e}");
    }
    let same =
        |got: &std::collections::BTreeMap<i64, f64>, column: &str, unit: &dyn Fn(f64) -> f64| {
            let mut compared = 0;
            for (t, v) in table["time_s"].iter().zip(&table[column]) {
                let (Some(t), Some(v)) = (t, v) else { continue };
                let g = got
                    .get(&nanos(*t))
                    .unwrap_or_else(|| panic!("{column}: no value at t = {t} s"));
                assert_eq!(*g, unit(*v), "{column} at t = {t} s");
                compared += 1;
            }
            assert_eq!(compared, n, "{column}: compared {compared} of {n} rows");
            assert_eq!(got.len(), n, "{column}: one row a sample");
        };
    let si = |v: f64| v;
    let deg = |v: f64| v.to_degrees();
    let mm = |v: f64| 1e3 * v;
    for (entity, column) in [
        (paths::CROSSRANGE, "crossrange_m"),
        (paths::BENDING_MOMENT_YAW, "yaw_bending_moment_n_m"),
        (
            paths::BENDING_MOMENT_RESULTANT,
            "resultant_bending_moment_n_m",
        ),
        (paths::RESULTANT_DIRECTION, "resultant_direction_deg"),
        // the pitch plane's, unchanged beside them
        (paths::BENDING_MOMENT_FLEXIBLE, "bending_moment_n_m"),
    ] {
        same(&d.scalars(entity), column, &si);
    }
    // the tailwind and the crosswind, two lines of the wind at the vehicle
    same(
        &d.line(paths::Line::of(paths::WIND_AT_VEHICLE, 0)),
        "wind_m_s",
        &si,
    );
    same(&d.line(paths::CROSSWIND), "crosswind_m_s", &si);
    // the yaw plane's dynamic increment, line 5 of the increment's plot beside the pitch
    // plane's, at the samples the three flights share (the CSV's other rows are empty)
    for (line, column) in [
        (paths::YAW_DYNAMIC_INCREMENT, "yaw_dynamic_increment_n_m"),
        (paths::DYNAMIC_INCREMENT_VALUE, "dynamic_increment_n_m"),
    ] {
        let got = d.line(line);
        let rows: Vec<(f64, f64)> = (table["time_s"].iter().zip(&table[column]))
            .filter_map(|(t, v)| Some(((*t)?, (*v)?)))
            .collect();
        assert!(rows.len() + 10 >= n, "{column}: {} of {n} rows", rows.len());
        assert_eq!(got.len(), rows.len(), "{column}: one row a shared sample");
        for (t, v) in rows {
            assert_eq!(got.get(&nanos(t)), Some(&v), "{column} at t = {t} s");
        }
    }
    same(&d.scalars(paths::YAW_ATTITUDE), "yaw_rad", &deg);
    for (line, column) in [
        (paths::SIDESLIP, "sideslip_rad"),
        (
            paths::ANGLE_OF_ATTACK_BOTH_PLANES,
            "total_angle_of_attack_rad",
        ),
        (paths::GIMBAL_YAW_ANGLE, "yaw_gimbal_angle_rad"),
        (paths::GIMBAL_YAW_COMMAND, "yaw_gimbal_command_rad"),
        (paths::ALPHA_TOTAL, "alpha_total_rad"),
        (paths::GIMBAL_ANGLE, "gimbal_angle_rad"),
        (paths::GIMBAL_COMMAND, "gimbal_command_rad"),
    ] {
        same(&d.line(line), column, &deg);
    }
    let vehicle = Vehicle::default_booster();
    let modes = vehicle.modal_damping.len();
    for i in 0..modes {
        same(
            &d.line(paths::yaw_mode(i)),
            &format!("yaw_modal_r{}_m", i + 1),
            &mm,
        );
    }
    let tanks = vehicle.tanks.len();
    assert!(tanks >= 1);
    for k in 0..tanks {
        same(
            &d.line(paths::yaw_slosh(k)),
            &format!("yaw_slosh_eta{}_m", k + 1),
            &mm,
        );
    }
    // the yaw plane is loaded: the resultant leaves the pitch plane
    let peak_yaw = table["yaw_bending_moment_n_m"]
        .iter()
        .flatten()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(peak_yaw > 1e5, "peak |M_yaw| {peak_yaw} N m");
}

/// The beam of a flight in both planes is drawn bent out of the pitch plane: at every drawn
/// sample the centreline's nose is at y = a sum_i q_i and z = a sum_i r_i (the mode shapes
/// are 1 at the nose; a the deflection scale), the CSV's modal coordinates; the wind marks
/// point the wind's way, (W, W_c) of the CSV at the vehicle, and the vehicle is at its
/// crossrange.
#[test]
fn the_two_plane_beam_bends_out_of_the_pitch_plane_as_the_csv_says() {
    let dir = two_plane_run();
    let d = decode(&dir.join("flight.rrd"));
    let table = csv(&dir.join("timeseries.csv"));
    let a = RecordOptions::default().deflection_scale;
    let modes = Vehicle::default_booster().modal_damping.len();
    let col = |name: &str, j: usize| table[name][j].expect("a value");
    let row_of: std::collections::BTreeMap<i64, usize> = table["time_s"]
        .iter()
        .enumerate()
        .map(|(j, t)| (nanos(t.expect("a time")), j))
        .collect();
    let strips = rerun::LineStrips3D::descriptor_strips().component;
    let (mut checked, mut out_of_plane) = (0, 0.0f64);
    for c in d.temporal(paths::CENTRELINE) {
        let times = c
            .timelines()
            .get(&rerun::TimelineName::from(TIMELINE))
            .unwrap()
            .times_raw()
            .to_vec();
        for (t, row) in times
            .iter()
            .zip(c.iter_component::<rerun::components::LineStrip3D>(strips))
        {
            let j = row_of[t];
            let nose: [f32; 3] = row.last().unwrap().0.last().unwrap().0;
            let q: f64 = (0..modes)
                .map(|i| col(&format!("modal_q{}_m", i + 1), j))
                .sum();
            let r: f64 = (0..modes)
                .map(|i| col(&format!("yaw_modal_r{}_m", i + 1), j))
                .sum();
            let tol = 1e-4 * (1.0 + a * q.abs().max(r.abs()));
            assert!(
                ((nose[1] as f64) - a * q).abs() < tol,
                "y at {t} ns: {nose:?}, a q {}",
                a * q
            );
            assert!(
                ((nose[2] as f64) - a * r).abs() < tol,
                "z at {t} ns: {nose:?}, a r {}",
                a * r
            );
            out_of_plane = out_of_plane.max((nose[2] as f64).abs());
            checked += 1;
        }
    }
    assert!(checked > 2_500, "{checked} drawn samples");
    assert!(
        out_of_plane > 0.1,
        "the nose leaves the pitch plane by {out_of_plane} m drawn"
    );
    // the wind mark at the vehicle is along (W, W_c)
    let vectors = rerun::Arrows3D::descriptor_vectors().component;
    let (mut marks, mut scale) = (0, None::<f64>);
    for c in d.temporal(paths::WIND_PROFILE_MARK) {
        let times = c
            .timelines()
            .get(&rerun::TimelineName::from(TIMELINE))
            .unwrap()
            .times_raw()
            .to_vec();
        for (t, v) in times
            .iter()
            .zip(c.iter_component::<rerun::components::Vector3D>(vectors))
        {
            let j = row_of[t];
            let (w, wc) = (col("wind_m_s", j), col("crosswind_m_s", j));
            let v: [f32; 3] = v[0].0 .0;
            assert_eq!(v[2], 0.0);
            if w.hypot(wc) > 1.0 {
                // one drawing scale, metres per m/s, for the whole profile
                let k = (v[0] as f64).hypot(v[1] as f64) / w.hypot(wc);
                let k0 = *scale.get_or_insert(k);
                assert!(
                    (k - k0).abs() < 1e-4 * k0,
                    "scale {k} against {k0} at {t} ns"
                );
                assert!(
                    ((v[0] as f64) - k * w).abs() < 1e-3 * k * w.hypot(wc),
                    "at {t} ns"
                );
                assert!(
                    ((v[1] as f64) - k * wc).abs() < 1e-3 * k * w.hypot(wc),
                    "at {t} ns"
                );
                marks += 1;
            }
        }
    }
    assert!(marks > 1_000, "{marks} wind marks compared");
    // the vehicle at its crossrange
    let positions = rerun::Points3D::descriptor_positions().component;
    for c in d.temporal(paths::WORLD_VEHICLE) {
        let times = c
            .timelines()
            .get(&rerun::TimelineName::from(TIMELINE))
            .unwrap()
            .times_raw()
            .to_vec();
        for (t, p) in times
            .iter()
            .zip(c.iter_component::<rerun::components::Position3D>(positions))
        {
            let j = row_of[t];
            assert_eq!(p[0].0 .0[1], col("crossrange_m", j) as f32, "at {t} ns");
        }
    }
}

/// The recording of a flight in both planes is accepted by the official CLI (`rerun rrd
/// verify`), which shows its yaw plane's entities with their archetypes (`rerun rrd print
/// -v`), and it stays within its budget: 20,000,000 bytes for the ARM sounding's 102 s flight
/// in both planes (18.0 MB measured; the pitch-plane default's budget is 10,000,000).
#[test]
fn the_official_cli_verifies_the_two_plane_recording_within_its_budget() {
    let rrd = two_plane_run().join("flight.rrd");
    let size = std::fs::metadata(&rrd).unwrap().len();
    assert!(
        size <= TWO_PLANE_BUDGET_BYTES,
        "two-plane flight.rrd is {size} bytes"
    );
    let Some(cli) =
        cli_or_skip("the_official_cli_verifies_the_two_plane_recording_within_its_budget")
    else {
        return;
    };
    let out = Command::new(&cli)
        .args([OsStr::new("rrd"), OsStr::new("verify"), rrd.as_os_str()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "rerun rrd verify failed:\n{stderr}");
    assert!(stderr.contains("verified without error"), "{stderr}");
    let out = Command::new(&cli)
        .args([
            OsStr::new("rrd"),
            OsStr::new("print"),
            OsStr::new("-v"),
            rrd.as_os_str(),
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "rerun rrd print -v failed");
    let text = String::from_utf8_lossy(&out.stdout);
    for (entity, archetype) in [
        (paths::RESULTANT_MOMENT, "Arrows3D"),
        (paths::MOMENT_YAW, "LineStrips2D"),
        (paths::MOMENT_RESULTANT, "LineStrips2D"),
        (paths::RESULTANT_AT_STATION, "Points2D"),
        (paths::CROSSRANGE, "Scalars"),
        (paths::BENDING_MOMENT_YAW, "Scalars"),
        (paths::BENDING_MOMENT_RESULTANT, "Scalars"),
        (paths::RESULTANT_DIRECTION, "Scalars"),
        (paths::YAW_ATTITUDE, "Scalars"),
        (paths::YAW_MODES, "Scalars"),
        (paths::YAW_SLOSH_PLOTS, "Scalars"),
        (paths::NOSE_DEFLECTION, "Arrows3D"),
        (paths::WORLD_AXES, "Arrows3D"),
    ] {
        let needle = format!("/{entity}@{archetype}:");
        assert!(
            text.contains(&needle),
            "rerun rrd print -v shows no {needle}"
        );
    }
}

/// The byte budget of the two-plane recording of the ARM sounding.
const TWO_PLANE_BUDGET_BYTES: u64 = 20_000_000;

/// A flight in the pitch plane alone records none of the yaw plane's entities, and its
/// shared entities keep their lines: three angles of attack, two gimbal lines.
#[test]
fn a_pitch_plane_recording_has_no_yaw_plane() {
    let d = decode(&default_run().join("flight.rrd"));
    let entities = d.entities();
    for e in TWO_PLANE_ENTITIES {
        assert!(
            !entities.contains(&format!("/{e}")),
            "{e} in a pitch-plane recording"
        );
    }
    let scalars = rerun::Scalars::descriptor_scalars().component;
    for (entity, lines) in [
        (paths::ANGLES_OF_ATTACK, 3),
        (paths::GIMBAL, 2),
        (paths::WIND_AT_VEHICLE, 1),
    ] {
        for c in d.temporal(entity) {
            for row in c.iter_slices::<f64>(scalars) {
                assert_eq!(row.len(), lines, "{entity}");
            }
        }
    }
}
