//! Reliability: each failure of issue 13 reproduced and now handled. No panic from any
//! input, no hang, no silent nonsense, output sets that are whole, messages that show what
//! is invisible.

use crate::common::{error_line, lvwind_in, ok, one_line_error, Run, TempDir};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_lvwind")
}

/// Exit code 2 with one line on stderr containing every one of `words`.
fn rejected(r: &Run, words: &[&str], what: &str) {
    assert_eq!(r.code, Some(2), "{what}: {}", r.stderr);
    let line = one_line_error(r, what);
    for w in words {
        assert!(line.contains(w), "{what}: '{w}' not in: {line}");
    }
    assert!(line.len() < 400, "{what}: too long: {}", line.len());
}

// ---------------------------------------------------------------- panics

#[test]
fn a_nan_state_is_a_flight_failure_naming_the_time_and_the_freedom() {
    // the library path: a wind so strong that the state becomes non-finite (it used to
    // reach `.expect("clamped")` in the derivative)
    let v = lvwind::vehicle::Vehicle::default_booster();
    let p = lvwind::wind::shipped_profile("trail-c.csv")
        .unwrap()
        .unwrap();
    let mut o = lvwind::flight::FlightOptions::default();
    o.model.wind_scale = 1e50;
    let e = lvwind::flight::fly(&v, Some(&p), &o).unwrap_err();
    let m = e.to_string();
    assert!(m.contains("t = "), "{m}");
    assert!(
        !m.contains("component"),
        "the freedom is named in words: {m}"
    );
    assert!(
        [
            "velocity",
            "altitude",
            "attitude",
            "pitch",
            "bending",
            "slosh",
            "downrange",
            "controller",
            "angle"
        ]
        .iter()
        .any(|w| m.contains(w)),
        "{m}"
    );
    // the command line: out of bounds, exit 2 before flying
    let d = TempDir::new("nan");
    let r = lvwind_in(d.path(), ["run", "--wind-scale", "1e50", "--no-record"]);
    rejected(&r, &["--wind-scale"], "wind scale 1e50");
    // at the bound the flight fails cleanly (exit 1) or flies, never panics
    let r = lvwind_in(
        d.path(),
        ["run", "--wind-scale", "100", "--no-record", "--no-compare"],
    );
    assert!(matches!(r.code, Some(0) | Some(1)), "{}", r.stderr);
}

#[test]
fn a_synth_model_with_extreme_values_is_refused_not_a_panic() {
    let d = TempDir::new("synth-panic");
    // finite and ordered, so it passed the old validation; the speeds overflowed to
    // infinity and `generate` panicked on the profile it could not build
    let text = lvwind::wind::synth::DEFAULT_MODEL_TOML.replace(
        "peak_speed_ft_s = { mean = 180.0, sd = 50.0, min = 60.0, max = 330.0 }",
        "peak_speed_ft_s = { mean = 1e300, sd = 50.0, min = 60.0, max = 1e308 }",
    );
    assert_ne!(text, lvwind::wind::synth::DEFAULT_MODEL_TOML);
    d.write("m.toml", text);
    let r = lvwind_in(
        d.path(),
        ["synth", "--count", "1", "--out", "o", "--model", "m.toml"],
    );
    rejected(&r, &["m.toml"], "extreme synth model");
    // a step too fine for the written files' 4 decimals: lvwind would reject its own files
    let text =
        lvwind::wind::synth::DEFAULT_MODEL_TOML.replace("step_ft = 50.0", "step_ft = 0.0001");
    d.write("fine.toml", text);
    let r = lvwind_in(
        d.path(),
        [
            "synth",
            "--count",
            "1",
            "--out",
            "o",
            "--model",
            "fine.toml",
        ],
    );
    rejected(&r, &["grid.step_ft"], "too fine a grid");
}

#[test]
fn a_full_stdout_is_a_one_line_error_not_a_panic() {
    let full = Path::new("/dev/full");
    if !full.exists() {
        return;
    }
    for args in [vec!["atmosphere"], vec!["vehicle"]] {
        let out = Command::new(bin())
            .args(&args)
            .stdout(std::fs::File::create(full).unwrap())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains("stdout"), "{err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn a_closed_pipe_ends_quietly() {
    let mut child = Command::new(bin())
        .args(["atmosphere", "--step", "10"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

// ---------------------------------------------------------------- hangs and limits

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

#[test]
fn connect_without_a_viewer_times_out_naming_the_url_and_the_file_is_complete() {
    let d = TempDir::new("connect");
    let url = format!("rerun+http://127.0.0.1:{}/proxy", free_port());
    let start = Instant::now();
    let r = lvwind_in(
        d.path(),
        [
            "run",
            "--calm",
            "--no-compare",
            "--time-limit",
            "5",
            "--connect",
            &url,
            "--viewer-timeout",
            "2",
        ],
    );
    let took = start.elapsed().as_secs_f64();
    assert_eq!(r.code, Some(1), "{}", r.stderr);
    let line = error_line(&r, "connect");
    assert!(line.contains(&url), "{line}");
    // the SDK retries a refused connection: the time-out ends it (or a failed flush)
    assert!(
        line.contains("--viewer-timeout") || line.contains("flush failed"),
        "{line}"
    );
    assert!(took < 30.0, "took {took} s");
    // the file recording was written first, completely
    let entries = std::fs::read_dir(d.path().join("out"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect::<Vec<_>>();
    assert!(entries.contains(&"flight.rrd".to_string()), "{entries:?}");
    assert!(
        !entries.iter().any(|e| e.contains("partial")),
        "{entries:?}"
    );
    let r = lvwind_in(d.path(), ["run", "--viewer-timeout", "0", "--no-record"]);
    rejected(&r, &["--viewer-timeout"], "zero time-out");
}

#[test]
fn unbounded_options_are_refused_with_their_limit() {
    let d = TempDir::new("limits");
    let r = lvwind_in(d.path(), ["atmosphere", "--step", "1e-6"]);
    rejected(&r, &["--step", "100000"], "atmosphere step");
    let r = lvwind_in(d.path(), ["synth", "--count", "100000000", "--out", "s"]);
    rejected(&r, &["--count", "1000000"], "synth count");
    assert!(!d.path().join("s").exists());
    let p = repo("profiles/trail-c.csv");
    let p = p.to_str().unwrap();
    let r = lvwind_in(d.path(), ["batch", p, "--jobs", "100000"]);
    rejected(&r, &["--jobs", "256"], "jobs");
    let r = lvwind_in(d.path(), ["run", "--sample-rate", "1e6", "--no-record"]);
    rejected(&r, &["--sample-rate"], "sample rate");
    let r = lvwind_in(
        d.path(),
        [
            "run",
            "--sample-rate",
            "10000",
            "--time-limit",
            "3000",
            "--no-record",
        ],
    );
    rejected(&r, &["samples"], "samples per flight");
    // bad flight options in a batch: exit 2 before flying, not rows of failures
    let r = lvwind_in(d.path(), ["batch", p, "--rtol", "2"]);
    rejected(&r, &["--rtol"], "batch rtol");
    let r = lvwind_in(d.path(), ["batch", p, "--time-limit=-1"]);
    rejected(&r, &["--time-limit"], "batch time limit");
    assert!(!d.path().join("out").exists());
}

#[cfg(unix)]
#[test]
fn a_fifo_is_refused_before_reading_and_the_batch_goes_on() {
    use std::os::unix::ffi::OsStrExt;
    let d = TempDir::new("fifo");
    std::fs::create_dir(d.path().join("p")).unwrap();
    std::fs::copy(repo("profiles/trail-c.csv"), d.path().join("p/c.csv")).unwrap();
    let fifo = d.path().join("p/pipe.csv");
    let c = std::ffi::CString::new(fifo.as_os_str().as_bytes()).unwrap();
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0);
    let start = Instant::now();
    // named explicitly (a directory listing only takes regular files)
    let r = lvwind_in(d.path(), ["batch", "p/c.csv", "p/pipe.csv"]);
    assert!(start.elapsed() < Duration::from_secs(60));
    assert_eq!(r.code, Some(1), "{}", r.stderr);
    let csv = std::fs::read_to_string(d.path().join("out/batch/batch.csv")).unwrap();
    assert!(csv.contains("named pipe"), "{csv}");
    assert!(csv.lines().any(|l| l.starts_with("p/c.csv,ok")), "{csv}");
    // and as a vehicle or a profile of `run`
    let r = lvwind_in(d.path(), ["vehicle", "p/pipe.csv"]);
    rejected(&r, &["named pipe"], "fifo vehicle");
    let r = lvwind_in(d.path(), ["profile", "p/pipe.csv"]);
    rejected(&r, &["named pipe"], "fifo profile");
}

// ---------------------------------------------------------------- silent nonsense

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

#[test]
fn the_profile_top_stop_does_not_depend_on_the_sample_rate() {
    let d = TempDir::new("top");
    // a profile that ends at 3,000 m
    let mut text = String::from("altitude_m,speed_m_s,direction_deg\n");
    for i in 0..=30 {
        text.push_str(&format!("{},{},270\n", i * 100, i as f64 * 0.2));
    }
    d.write("low.csv", text);
    let stop = |rate: &str, out: &str| {
        ok(
            lvwind_in(
                d.path(),
                [
                    "run",
                    "--profile",
                    "low.csv",
                    "--sample-rate",
                    rate,
                    "--no-record",
                    "--no-compare",
                    "--out",
                    out,
                ],
            ),
            rate,
        );
        let s = json(&d.path().join(out).join("summary.json"));
        (
            s["final_time_s"].as_f64().unwrap(),
            s["final_altitude_m"].as_f64().unwrap(),
            s["stop"].as_str().unwrap().to_string(),
        )
    };
    let (t_fine, h_fine, why_fine) = stop("100", "fine");
    let (t_coarse, h_coarse, why_coarse) = stop("0.001", "coarse");
    assert_eq!(why_fine, "profile-top");
    assert_eq!(why_coarse, "profile-top");
    // the crossing is located inside the step: at the profile's top whatever the rate
    assert!((h_coarse - 3000.0).abs() < 0.01, "{h_coarse}");
    assert!((h_fine - 3000.0).abs() < 0.01, "{h_fine}");
    assert!((t_coarse - t_fine).abs() < 1e-6, "{t_coarse} vs {t_fine}");
}

#[test]
fn the_same_profile_under_three_spellings_is_flown_once() {
    let d = TempDir::new("dups");
    std::fs::create_dir(d.path().join("p")).unwrap();
    std::fs::copy(repo("profiles/trail-c.csv"), d.path().join("p/c.csv")).unwrap();
    std::fs::copy(repo("profiles/trail-c.csv"), d.path().join("p/copy.csv")).unwrap();
    let r = lvwind_in(
        d.path(),
        [
            "batch",
            "p/c.csv",
            "./p/c.csv",
            "p/../p/c.csv",
            "p/copy.csv",
            "--time-limit",
            "20",
        ],
    );
    ok(r.clone_run(), "dups");
    let csv = std::fs::read_to_string(d.path().join("out/batch/batch.csv")).unwrap();
    assert_eq!(csv.lines().count(), 2, "{csv}");
    assert_eq!(r.stderr.matches("flown once").count(), 3, "{}", r.stderr);
}

/// The shipped trails `letters` copied into `dir/p/` (as `p/c.csv`, ...).
fn copy_trails(dir: &Path, letters: &[&str]) {
    std::fs::create_dir(dir.join("p")).unwrap();
    for l in letters {
        std::fs::copy(
            repo(&format!("profiles/trail-{l}.csv")),
            dir.join(format!("p/{l}.csv")),
        )
        .unwrap();
    }
}

#[test]
fn merge_refuses_shards_of_another_vehicle_or_another_profile_set() {
    let d = TempDir::new("provenance");
    copy_trails(d.path(), &["c", "d"]);
    // the same name, another structure
    let v = lvwind::vehicle::DEFAULT_BOOSTER_TOML;
    let changed = v.replacen("\n", "\n# a different file\n", 1);
    d.write("other.toml", changed);
    let fly = |shard: &str, out: &str, extra: &[&str]| {
        let mut args = vec![
            "batch",
            "p",
            "--time-limit",
            "10",
            "--shard",
            shard,
            "--out",
            out,
        ];
        args.extend_from_slice(extra);
        ok(lvwind_in(d.path(), &args), out);
    };
    fly("0/2", "s0", &[]);
    fly("1/2", "s1", &[]);
    fly("1/2", "s1v", &["--vehicle", "other.toml"]);
    ok(
        lvwind_in(d.path(), ["batch", "merge", "s0", "s1", "--out", "m"]),
        "merge",
    );
    let r = lvwind_in(d.path(), ["batch", "merge", "s0", "s1v", "--out", "m2"]);
    rejected(&r, &["vehicle_sha256"], "other vehicle");
    // another profile set: d changed
    std::fs::write(
        d.path().join("p/d.csv"),
        std::fs::read_to_string(d.path().join("p/d.csv"))
            .unwrap()
            .replacen("\n", "\n# changed\n", 1),
    )
    .unwrap();
    fly("1/2", "s1p", &[]);
    let r = lvwind_in(d.path(), ["batch", "merge", "s0", "s1p", "--out", "m3"]);
    rejected(&r, &["profile_set_sha256"], "other profile set");
}

#[test]
fn honest_flags_for_vehicle_and_gust_options() {
    let d = TempDir::new("flags");
    let r = lvwind_in(d.path(), ["vehicle", "--axial-accel=-9.8"]);
    rejected(&r, &["--axial-accel"], "negative axial accel");
    let p = repo("profiles/trail-c.csv");
    let p = p.to_str().unwrap();
    for (args, word) in [
        (
            vec![
                "--amplitude",
                "1e308",
                "--thickness",
                "300",
                "--centre",
                "9000",
            ],
            "--amplitude",
        ),
        (
            vec![
                "--amplitude",
                "10",
                "--thickness",
                "1e10",
                "--centre",
                "9000",
            ],
            "profile",
        ),
        (
            vec!["--amplitude", "10", "--thickness", "300", "--centre", "1e7"],
            "profile",
        ),
        (
            vec![
                "--amplitude",
                "10",
                "--thickness",
                "0.001",
                "--centre",
                "9000",
            ],
            "--thickness",
        ),
    ] {
        let mut a = vec!["gust", p, "--out", "g.csv"];
        a.extend(args);
        let r = lvwind_in(d.path(), &a);
        rejected(&r, &[word], &format!("{a:?}"));
        assert!(!d.path().join("g.csv").exists());
    }
}

// ---------------------------------------------------------------- messages

#[test]
fn invisible_characters_are_named_and_a_bom_is_accepted() {
    let d = TempDir::new("invisible");
    let good = std::fs::read_to_string(repo("profiles/trail-c.csv")).unwrap();
    let mut bom = b"\xEF\xBB\xBF".to_vec();
    bom.extend_from_slice(good.as_bytes());
    d.write("bom.csv", &bom);
    ok(lvwind_in(d.path(), ["profile", "bom.csv"]), "BOM");
    let utf16: Vec<u8> = [0xFF, 0xFE]
        .into_iter()
        .chain(good.encode_utf16().flat_map(|u| u.to_le_bytes()))
        .collect();
    d.write("u16.csv", utf16);
    let r = lvwind_in(d.path(), ["profile", "u16.csv"]);
    rejected(&r, &["u16.csv", "UTF-16"], "UTF-16");
    d.write("nul.csv", "altitude_ft,sp\0eed_ft_s,direction_deg\n0,1,2\n");
    let r = lvwind_in(d.path(), ["profile", "nul.csv"]);
    rejected(&r, &["nul.csv:1", "NUL byte at column 15"], "NUL");
    d.write(
        "cr.csv",
        "altitude_ft,speed_ft_s,direction_deg\r0,1,2\r1000,1,2\r",
    );
    let r = lvwind_in(d.path(), ["profile", "cr.csv"]);
    rejected(&r, &["cr.csv:1", "carriage return"], "lone CR");
    let long = "x".repeat(10_000_000);
    d.write("long.csv", format!("altitude_ft,{long}\n0,1\n1,2\n"));
    let r = lvwind_in(d.path(), ["profile", "long.csv"]);
    rejected(&r, &["long.csv", "more characters"], "10 MB field");
    // a zero-width character inside a column name is shown
    d.write(
        "zw.csv",
        "altitude_ft,speed_ft_s\u{200B},direction_deg\n0,1,2\n1,2,3\n",
    );
    let r = lvwind_in(d.path(), ["profile", "zw.csv"]);
    rejected(&r, &["U+200B"], "zero-width space");
}

#[test]
fn synth_model_errors_are_one_line() {
    let d = TempDir::new("synth-line");
    d.write("bad.toml", "name = \"x\"\n[grid]\ntop_ft = [1, 2\n");
    let r = lvwind_in(
        d.path(),
        ["synth", "--count", "1", "--out", "o", "--model", "bad.toml"],
    );
    rejected(&r, &["bad.toml", "line"], "synth toml syntax");
}

// ---------------------------------------------------------------- whole output sets

trait CloneRun {
    fn clone_run(&self) -> Run;
}
impl CloneRun for Run {
    fn clone_run(&self) -> Run {
        Run {
            code: self.code,
            stdout: self.stdout.clone(),
            stderr: self.stderr.clone(),
        }
    }
}

/// Every entry under `dir` (recursively) whose name marks a temporary file.
pub(crate) fn temporaries(dir: &Path) -> Vec<String> {
    let mut v = Vec::new();
    if let Ok(rd) = std::fs::read_dir(dir) {
        for e in rd.flatten() {
            let n = e.file_name().to_string_lossy().into_owned();
            if n.contains(".partial") || n.contains(".lvwind-") {
                v.push(e.path().display().to_string());
            }
            if e.path().is_dir() {
                v.extend(temporaries(&e.path()));
            }
        }
    }
    v
}

pub(crate) fn read_set(dir: &Path, names: &[&str]) -> Vec<Option<Vec<u8>>> {
    names
        .iter()
        .map(|n| std::fs::read(dir.join(n)).ok())
        .collect()
}

/// Runs lvwind with `args` in `dir`, sends it SIGTERM after `after`, and returns its exit code.
pub(crate) fn term_at(args: &[&str], dir: &Path, after: Duration) -> Option<i32> {
    let mut child = Command::new(bin())
        .current_dir(dir)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(after);
    unsafe {
        libc::kill(child.id() as i32, libc::SIGTERM);
    }
    let st = child.wait().unwrap();
    st.code()
}

#[cfg(unix)]
#[test]
fn sigterm_of_run_at_any_moment_leaves_the_old_set_or_the_new_one() {
    let d = TempDir::new("term-run");
    let names = ["timeseries.csv", "summary.json", "flight.rrd"];
    let base = [
        "run",
        "--no-compare",
        "--time-limit",
        "40",
        "--sample-rate",
        "20",
        "--out",
        "o",
    ];
    let with = |scale: &str| {
        let mut v: Vec<&str> = base.to_vec();
        v.extend(["--wind-scale", scale]);
        v.into_iter().map(String::from).collect::<Vec<String>>()
    };
    // the new set, for reference, then the old set in place
    let new_args = with("1");
    let new_args: Vec<&str> = new_args.iter().map(|s| s.as_str()).collect();
    ok(lvwind_in(d.path(), &new_args), "reference");
    let reference = read_set(&d.path().join("o"), &names);
    let old_args = with("0.5");
    let old_args: Vec<&str> = old_args.iter().map(|s| s.as_str()).collect();
    // a foreign entry in --out must survive every swap
    let start = Instant::now();
    ok(lvwind_in(d.path(), &old_args), "old");
    let full = start.elapsed();
    std::fs::create_dir_all(d.path().join("o/batch")).unwrap();
    std::fs::write(d.path().join("o/batch/keep.txt"), "mine").unwrap();
    let mut saw_old = 0;
    let mut saw_new = 0;
    for k in 0..8 {
        let old = read_set(&d.path().join("o"), &names);
        let after = full.mul_f64(k as f64 / 7.0 * 1.1);
        let code = term_at(&new_args, d.path(), after);
        let now = read_set(&d.path().join("o"), &names);
        let tmp = temporaries(d.path());
        assert!(tmp.is_empty(), "after {after:?} (exit {code:?}): {tmp:?}");
        assert_eq!(
            std::fs::read_to_string(d.path().join("o/batch/keep.txt")).unwrap(),
            "mine"
        );
        if now == old {
            saw_old += 1;
        } else {
            // the new set: CSV and JSON as the reference, a complete recording
            assert_eq!(now[0], reference[0], "after {after:?}: a mixed set");
            assert_eq!(now[1], reference[1], "after {after:?}: a mixed set");
            assert!(now[2].as_ref().is_some_and(|b| b.len() > 1000));
            assert_ne!(now[2], old[2], "after {after:?}: an old recording");
            saw_new += 1;
            // put the old set back for the next round
            ok(lvwind_in(d.path(), &old_args), "old again");
        }
    }
    eprintln!("run: old set {saw_old} times, new set {saw_new} times");
    assert!(saw_old > 0);
}

#[cfg(unix)]
#[test]
fn sigterm_of_batch_at_any_moment_leaves_the_old_set_or_the_new_one() {
    let d = TempDir::new("term-batch");
    std::fs::create_dir(d.path().join("p")).unwrap();
    for l in ["c", "d", "e", "f"] {
        std::fs::copy(
            repo(&format!("profiles/trail-{l}.csv")),
            d.path().join(format!("p/{l}.csv")),
        )
        .unwrap();
    }
    let names = ["batch.csv", "batch.json", "stats.txt", "stats.json"];
    let args_for = |scale: &'static str| {
        vec![
            "batch",
            "p",
            "--stats",
            "--time-limit",
            "40",
            "--jobs",
            "2",
            "--out",
            "b",
            "--wind-scale",
            scale,
        ]
    };
    ok(lvwind_in(d.path(), args_for("1")), "reference");
    let reference = read_set(&d.path().join("b"), &names);
    let start = Instant::now();
    ok(lvwind_in(d.path(), args_for("0.5")), "old");
    let full = start.elapsed();
    let mut saw_new = 0;
    for k in 0..6 {
        let old = read_set(&d.path().join("b"), &names);
        let after = full.mul_f64(k as f64 / 5.0 * 1.1);
        let code = term_at(&args_for("1"), d.path(), after);
        let now = read_set(&d.path().join("b"), &names);
        let tmp = temporaries(d.path());
        assert!(tmp.is_empty(), "after {after:?} (exit {code:?}): {tmp:?}");
        if now != old {
            // the CSV and the statistics text carry no time: byte-identical to the reference
            assert_eq!(now[0], reference[0], "after {after:?}: a mixed set");
            assert_eq!(now[2], reference[2], "after {after:?}: a mixed set");
            assert!(now[1].is_some() && now[3].is_some());
            saw_new += 1;
            ok(lvwind_in(d.path(), args_for("0.5")), "old again");
        }
    }
    eprintln!("batch: new set {saw_new} of 6");
}

#[cfg(unix)]
#[test]
fn sigkill_leftovers_are_cleaned_by_the_next_run() {
    let d = TempDir::new("kill");
    let args = [
        "run",
        "--no-compare",
        "--time-limit",
        "40",
        "--sample-rate",
        "20",
        "--out",
        "o",
    ];
    ok(lvwind_in(d.path(), args), "first");
    std::fs::write(d.path().join("o/mine.txt"), "keep").unwrap();
    for ms in [300, 900] {
        let mut child = Command::new(bin())
            .current_dir(d.path())
            .args(args)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(ms));
        child.kill().unwrap();
        child.wait().unwrap();
    }
    // a leftover of a dead run, as an older lvwind left them
    std::fs::write(d.path().join("o/.flight.rrd.partial-999999"), "x").unwrap();
    ok(lvwind_in(d.path(), args), "after the kills");
    assert!(
        temporaries(d.path()).is_empty(),
        "{:?}",
        temporaries(d.path())
    );
    assert_eq!(
        std::fs::read_to_string(d.path().join("o/mine.txt")).unwrap(),
        "keep"
    );
}

#[cfg(unix)]
#[test]
fn a_second_run_on_the_same_out_is_refused_while_the_first_writes() {
    let d = TempDir::new("lock");
    let args = [
        "run",
        "--no-compare",
        "--time-limit",
        "60",
        "--out",
        "o",
        "--no-record",
    ];
    let mut first = Command::new(bin())
        .current_dir(d.path())
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let lock = d.path().join(".o.lvwind-lock");
    let t0 = Instant::now();
    while !lock.exists() && t0.elapsed() < Duration::from_secs(20) {
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(lock.exists());
    let r = lvwind_in(d.path(), args);
    let st = first.wait().unwrap();
    assert_eq!(st.code(), Some(0));
    assert_eq!(r.code, Some(1), "{}", r.stderr);
    let line = one_line_error(&r, "lock");
    assert!(line.contains("another lvwind"), "{line}");
    assert!(temporaries(d.path()).is_empty());
}

#[test]
fn save_may_not_overwrite_another_output_of_the_run() {
    let d = TempDir::new("save");
    std::fs::create_dir(d.path().join("o")).unwrap();
    for name in ["timeseries.csv", "summary.json"] {
        let target = format!("o/{name}");
        let r = lvwind_in(d.path(), ["run", "--out", "o", "--save", &target]);
        rejected(&r, &["--save", name], name);
    }
    let r = lvwind_in(d.path(), ["run", "--out", ".", "--no-record"]);
    rejected(&r, &["--out"], "out is the current directory");
}

#[cfg(unix)]
#[test]
fn an_out_that_is_a_link_keeps_the_link_and_the_set_goes_where_it_points() {
    let d = TempDir::new("link");
    std::fs::create_dir(d.path().join("real")).unwrap();
    std::fs::write(d.path().join("real/mine.txt"), "keep").unwrap();
    std::os::unix::fs::symlink("real", d.path().join("o")).unwrap();
    let args = [
        "run",
        "--calm",
        "--no-compare",
        "--time-limit",
        "5",
        "--no-record",
        "--out",
        "o",
    ];
    ok(lvwind_in(d.path(), args), "through a link");
    assert!(std::fs::symlink_metadata(d.path().join("o"))
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(d.path().join("real/summary.json").is_file());
    assert_eq!(
        std::fs::read_to_string(d.path().join("real/mine.txt")).unwrap(),
        "keep"
    );
    assert!(temporaries(d.path()).is_empty());
}

#[test]
fn a_flight_too_short_to_be_a_load_case_is_flagged_and_left_out_of_the_statistics() {
    // a profile that ends 400 m up: the flight stops at its top after a few seconds, at a
    // dynamic pressure of a few hundred pascals, and its "amplification" is no load figure
    let d = TempDir::new("short");
    std::fs::create_dir(d.path().join("p")).unwrap();
    std::fs::copy(repo("profiles/trail-c.csv"), d.path().join("p/c.csv")).unwrap();
    std::fs::write(
        d.path().join("p/short.csv"),
        "# name: short\naltitude_m,speed_m_s,direction_deg\n100,5,270\n400,8,270\n",
    )
    .unwrap();
    let r = lvwind_in(
        d.path(),
        ["batch", "p", "--stats", "--rigid-compare", "--out", "out"],
    );
    ok(r.clone_run(), "batch with a short profile");
    let csv = std::fs::read_to_string(d.path().join("out/batch.csv")).unwrap();
    let short = csv.lines().find(|l| l.contains("short.csv")).unwrap();
    assert!(
        short.contains(",warning,") && short.contains("not a load case"),
        "{short}"
    );
    let long = csv.lines().find(|l| l.contains("c.csv")).unwrap();
    assert!(long.contains(",ok,"), "{long}");
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.path().join("out/stats.json")).unwrap())
            .unwrap();
    assert_eq!(stats["flights"], 2);
    assert_eq!(stats["not_load_cases"], 1);
    for q in stats["quantities"].as_array().unwrap() {
        assert_eq!(q["flights"], 1, "{q}");
    }
    // the same flight alone: a warning naming the dynamic pressure, exit 0
    let run = lvwind_in(
        d.path(),
        [
            "run",
            "--profile",
            "p/short.csv",
            "--no-record",
            "--out",
            "one",
        ],
    );
    // a warning: on stderr
    let err = run.stderr.clone();
    ok(run, "run short");
    assert!(err.contains("not a load case"), "{err}");
}

/// A small tmpfs mounted at `dir` for the test's life (root only: the tests run as root
/// here and in CI; elsewhere the test says it is skipped, and fails under CI=true).
pub(crate) struct SmallDisk(pub(crate) PathBuf);

impl SmallDisk {
    pub(crate) fn mount(dir: &Path, size: &str) -> Option<SmallDisk> {
        std::fs::create_dir_all(dir).unwrap();
        let ok = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
            .arg(dir)
            .status()
            .map(|s| s.success())
            .unwrap_or(false);
        ok.then(|| SmallDisk(dir.to_path_buf()))
    }
}

impl SmallDisk {
    /// [`SmallDisk::mount`], or None with a note that `test` is skipped; under CI=true a
    /// tmpfs that cannot be mounted fails the test instead (CI runs as root).
    pub(crate) fn mount_or_skip(dir: &Path, size: &str, test: &str) -> Option<SmallDisk> {
        let disk = SmallDisk::mount(dir, size);
        if disk.is_none() {
            assert!(
                std::env::var("CI").as_deref() != Ok("true"),
                "CI=true but a tmpfs cannot be mounted (the test needs root)"
            );
            eprintln!("note: {test} skipped: cannot mount a tmpfs (not root)");
        }
        disk
    }
}

impl Drop for SmallDisk {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

#[test]
fn a_full_disk_leaves_the_old_batch_set_whole_and_no_temporary() {
    let d = TempDir::new("fulldisk");
    let Some(disk) = SmallDisk::mount_or_skip(&d.path().join("disk"), "4m", "a_full_disk_...")
    else {
        return;
    };
    std::fs::create_dir(d.path().join("p")).unwrap();
    for l in ["c", "d", "e"] {
        std::fs::copy(
            repo(&format!("profiles/trail-{l}.csv")),
            d.path().join(format!("p/{l}.csv")),
        )
        .unwrap();
    }
    let out = disk.0.join("out");
    let out_s = out.to_str().unwrap().to_string();
    ok(
        lvwind_in(
            d.path(),
            ["batch", "p/c.csv", "p/d.csv", "--stats", "--out", &out_s],
        ),
        "first batch",
    );
    let names = ["batch.csv", "batch.json", "stats.txt", "stats.json"];
    let before = read_set(&out, &names);
    assert!(before.iter().all(|f| f.is_some()), "the first set is whole");
    // fill the disk to the last block
    let mut fill = std::fs::File::create(disk.0.join("fill")).unwrap();
    let block = vec![0u8; 4096];
    while std::io::Write::write_all(&mut fill, &block).is_ok() {}
    let _ = fill.sync_all();
    drop(fill);
    let r = lvwind_in(
        d.path(),
        [
            "batch", "p/c.csv", "p/d.csv", "p/e.csv", "--stats", "--out", &out_s,
        ],
    );
    assert_ne!(r.code, Some(0), "a batch onto a full disk cannot succeed");
    assert_eq!(r.stderr.lines().count(), 1, "{}", r.stderr);
    assert_eq!(read_set(&out, &names), before, "the old set is untouched");
    assert!(
        temporaries(&disk.0).is_empty(),
        "{:?}",
        temporaries(&disk.0)
    );
}

#[test]
fn merge_refuses_a_batch_csv_edited_or_taken_from_another_batch() {
    // batch.csv and batch.json are written together: a peak edited in the CSV, or the CSV of
    // another batch copied under this batch's JSON (its provenance intact), must not merge
    let d = TempDir::new("merge-edited");
    copy_trails(d.path(), &["c", "d"]);
    for (shard, out, extra) in [
        ("0/2", "s0", "10"),
        ("1/2", "s1", "10"),
        ("1/2", "s1b", "12"),
    ] {
        ok(
            lvwind_in(
                d.path(),
                [
                    "batch",
                    "p",
                    "--time-limit",
                    extra,
                    "--shard",
                    shard,
                    "--out",
                    out,
                ],
            ),
            out,
        );
    }
    ok(
        lvwind_in(d.path(), ["batch", "merge", "s0", "s1", "--out", "m"]),
        "intact merge",
    );
    // one digit of one peak changed in the CSV
    let csv_path = d.path().join("s1/batch.csv");
    let csv = std::fs::read_to_string(&csv_path).unwrap();
    let row = csv.lines().nth(1).unwrap().to_string();
    let cells: Vec<&str> = row.split(',').collect();
    let k = cells
        .iter()
        .rposition(|c| c.parse::<f64>().is_ok_and(|v| v != 0.0))
        .expect("a number in the row");
    let mut edited: Vec<String> = cells.iter().map(|c| c.to_string()).collect();
    edited[k] = format!("{}", edited[k].parse::<f64>().unwrap() * 1.5);
    std::fs::write(&csv_path, csv.replacen(&row, &edited.join(","), 1)).unwrap();
    let r = lvwind_in(d.path(), ["batch", "merge", "s0", "s1", "--out", "m2"]);
    rejected(
        &r,
        &["s1/batch.csv", "batch.json", "disagree", "row 1"],
        "edited peak",
    );
    assert!(!d.path().join("m2/batch.csv").exists(), "nothing written");
    // the rows of another batch (a longer time limit) under this one's batch.json
    std::fs::copy(d.path().join("s1b/batch.csv"), &csv_path).unwrap();
    let r = lvwind_in(d.path(), ["batch", "merge", "s0", "s1", "--out", "m3"]);
    rejected(&r, &["disagree"], "another batch's rows");
}
