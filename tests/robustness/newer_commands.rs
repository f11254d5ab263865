//! The newer commands (compare, demo, stability, sweep) held to what run and batch give: whole
//! output sets under signals and concurrent runs, `--no-record` without a stale recording,
//! the exit code of run on a flight the model cannot trust, the reference flight's
//! divergence and distinct matrix names in stability.

use crate::common::{error_line, lvwind_in, ok, one_line_error, TempDir};
use crate::reliability::{read_set, temporaries, term_at, SmallDisk};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Instant;

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_lvwind")
}

/// One command and the files of its output set in `o`: the first is its JSON (the same
/// bytes on every run), the last its recording.
struct Command3 {
    what: &'static str,
    args: Vec<&'static str>,
    names: Vec<&'static str>,
}

fn commands() -> Vec<Command3> {
    vec![
        Command3 {
            what: "compare",
            args: vec![
                "compare",
                "--case",
                "a",
                "--case",
                "b:wind-scale=0.5",
                "--time-limit",
                "60",
                "--out",
                "o",
            ],
            names: vec!["compare.json", "compare.rrd"],
        },
        Command3 {
            what: "demo",
            args: vec!["demo", "repeatability", "--out", "o"],
            names: vec!["demo-repeatability.json", "demo-repeatability.rrd"],
        },
        Command3 {
            what: "stability",
            args: vec!["stability", "--calm", "--at", "10,20", "--out", "o"],
            names: vec![
                "stability.json",
                "matrices/t010.0/closed/A.csv",
                "matrices/t020.0/open/B.csv",
                "stability.rrd",
            ],
        },
        Command3 {
            what: "sweep",
            args: vec![
                "sweep",
                "--calm",
                "--half-wavelengths",
                "40,80",
                "--altitudes",
                "8000,12000",
                "--out",
                "o",
            ],
            names: vec!["sweep.json", "sweep.rrd"],
        },
    ]
}

/// An old set of made-up bytes, one file per name, and a file of the user's own beside it.
fn plant_old_set(o: &Path, names: &[&str]) -> Vec<Option<Vec<u8>>> {
    let _ = std::fs::remove_dir_all(o);
    for n in names {
        let p = o.join(n);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(&p, format!("old {n}")).unwrap();
    }
    std::fs::write(o.join("mine.txt"), "keep").unwrap();
    read_set(o, names)
}

#[cfg(unix)]
#[test]
fn sigterm_of_compare_demo_and_stability_leaves_the_old_set_or_the_new_one() {
    for c in commands() {
        let d = TempDir::new(&format!("term-{}", c.what));
        let o = d.path().join("o");
        // the new set for reference (its JSON is the same on every run); the run's length
        // the shortest of three (the first is the slowest, its caches cold)
        let mut full = std::time::Duration::MAX;
        for _ in 0..3 {
            let start = Instant::now();
            ok(lvwind_in(d.path(), &c.args), c.what);
            full = full.min(start.elapsed());
        }
        let reference = read_set(&o, &c.names);
        let (mut saw_old, mut saw_new) = (0, 0);
        for k in 0..8 {
            let old = plant_old_set(&o, &c.names);
            let after = full.mul_f64(k as f64 / 7.0 * 1.5);
            let code = term_at(&c.args, d.path(), after);
            let now = read_set(&o, &c.names);
            let what = format!("{} killed after {after:?} (exit {code:?})", c.what);
            assert!(
                temporaries(d.path()).is_empty(),
                "{what}: {:?}",
                temporaries(d.path())
            );
            assert_eq!(
                std::fs::read_to_string(o.join("mine.txt")).unwrap(),
                "keep",
                "{what}"
            );
            if now == old {
                saw_old += 1;
            } else {
                // the whole new set: every file new, the JSON as the reference's
                assert_eq!(now[0], reference[0], "{what}: a mixed set");
                for (i, n) in c.names.iter().enumerate() {
                    assert!(
                        now[i].is_some() && now[i] != old[i],
                        "{what}: {n} is old or gone"
                    );
                }
                saw_new += 1;
            }
        }
        eprintln!(
            "{}: old set {saw_old} times, new set {saw_new} times",
            c.what
        );
        // as for run: the early kills must leave the old set (the late ones may find the run
        // done, or not yet swapped)
        assert!(saw_old > 0, "{}: {saw_old} old, {saw_new} new", c.what);
    }
}

#[test]
fn no_record_removes_the_stale_recording_and_keeps_the_rest() {
    for c in commands() {
        let d = TempDir::new(&format!("norec-{}", c.what));
        let o = d.path().join("o");
        ok(lvwind_in(d.path(), &c.args), c.what);
        let rrd = o.join(c.names.last().unwrap());
        assert!(rrd.exists(), "{}: a recording", c.what);
        std::fs::write(o.join("mine.txt"), "keep").unwrap();
        let mut args = c.args.clone();
        args.push("--no-record");
        ok(lvwind_in(d.path(), &args), c.what);
        assert!(
            !rrd.exists(),
            "{}: the recording of the earlier run is stale",
            c.what
        );
        assert!(o.join(c.names[0]).exists(), "{}", c.what);
        assert_eq!(std::fs::read_to_string(o.join("mine.txt")).unwrap(), "keep");
    }
}

#[cfg(unix)]
#[test]
fn concurrent_compares_into_one_out_never_mix_their_sets() {
    // ten compares with ten wind scales into one --out, all at once: each one either writes
    // its whole set or is refused by the lock (exit 1, naming the other run); the set left
    // is one of theirs, with no temporary beside it
    let d = TempDir::new("compare-lock");
    let scales: Vec<String> = (1..=10).map(|k| format!("{}", 0.1 * k as f64)).collect();
    let args = |s: &str| -> Vec<String> {
        [
            "compare",
            "--case",
            "a",
            "--time-limit",
            "30",
            "--no-record",
            "--wind-scale",
            s,
        ]
        .iter()
        .map(|x| x.to_string())
        .chain(["--out".to_string(), format!("ref-{s}")])
        .collect()
    };
    let mut references = Vec::new();
    for s in &scales {
        ok(lvwind_in(d.path(), args(s)), "reference");
        references.push(std::fs::read(d.path().join(format!("ref-{s}/compare.json"))).unwrap());
    }
    let children: Vec<_> = scales
        .iter()
        .map(|s| {
            let mut a = args(s);
            let n = a.len();
            a[n - 1] = "o".into();
            Command::new(bin())
                .current_dir(d.path())
                .args(&a)
                .stdout(Stdio::null())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    let mut written = 0;
    for c in children {
        let out = c.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        match out.status.code() {
            Some(0) => written += 1,
            Some(1) => assert!(err.contains("another lvwind"), "{err}"),
            other => panic!("exit {other:?}: {err}"),
        }
    }
    assert!(written >= 1);
    let left = std::fs::read(d.path().join("o/compare.json")).unwrap();
    assert!(
        references.contains(&left),
        "the set left is none of the runs'"
    );
    assert!(
        temporaries(d.path()).is_empty(),
        "{:?}",
        temporaries(d.path())
    );
}

#[test]
fn compare_exits_as_run_does_on_a_flight_the_model_cannot_trust() {
    let d = TempDir::new("compare-trust");
    let v = d
        .write("gyro16.toml", crate::common::gyro16_text())
        .display()
        .to_string();
    let trail = crate::common::shipped("trail-e.csv").display().to_string();
    let flight = ["--above-top", "hold", "--time-limit", "150", "--no-record"];
    let mut run = vec![
        "run",
        "--vehicle",
        &v,
        "--profile",
        &trail,
        "--no-compare",
        "--out",
        "r",
    ];
    run.extend(flight);
    let r = lvwind_in(d.path(), &run);
    assert_eq!(r.code, Some(1), "run: {}", r.stderr);
    let case = format!("gyro16:vehicle={v},profile={trail}");
    let mut compare = vec!["compare", "--case", &case, "--out", "c"];
    compare.extend(flight);
    let c = lvwind_in(d.path(), &compare);
    assert_eq!(c.code, Some(1), "compare: {}", c.stderr);
    let line = error_line(&c, "compare");
    assert!(
        line.contains("case gyro16") && line.contains("growing oscillation"),
        "{line}"
    );
    // the outputs are written and carry the warnings, as run's summary does
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.path().join("c/compare.json")).unwrap())
            .unwrap();
    let case = &json["cases"][0];
    assert_eq!(case["untrusted"], true);
    assert!(!case["warnings"].as_array().unwrap().is_empty());
    assert!(
        c.stderr
            .contains("WARNING (untrusted), case gyro16: growing oscillation"),
        "{}",
        c.stderr
    );
}

#[test]
fn stability_refuses_times_its_reference_flight_did_not_reach_intact() {
    // the ARM sounding's 10.3 m/s at the pad: run stops the flight at 4.24 s (beyond 30 deg
    // of angle of attack); stability analysed t = 60 s of it, and now refuses it as run does
    let d = TempDir::new("stability-diverged");
    let arm = crate::common::shipped("real/sgpsondewnpnC1.b1.20190101.053200.cdf")
        .display()
        .to_string();
    let r = lvwind_in(
        d.path(),
        ["run", "--profile", &arm, "--no-compare", "--no-record"],
    );
    assert_eq!(r.code, Some(1));
    let stop = one_line_error(&r, "run");
    assert!(stop.contains("diverged at t = 4.2"), "{stop}");
    let s = lvwind_in(
        d.path(),
        ["stability", "--profile", &arm, "--at", "60", "--out", "s"],
    );
    assert_eq!(s.code, Some(2), "{}", s.stderr);
    let line = one_line_error(&s, "stability --at 60");
    assert!(
        line.contains("analysis time 60 s") && line.contains("diverged at t = 4.2"),
        "{line}"
    );
    assert!(!d.path().join("s").exists(), "nothing written");
    // every 10 s: the flight's own failure, exit 1 as run
    let e = lvwind_in(d.path(), ["stability", "--profile", &arm, "--out", "s"]);
    assert_eq!(e.code, Some(1), "{}", e.stderr);
    assert!(one_line_error(&e, "--every").contains("diverged at t = 4.2"));
    // times before the divergence are analysed
    ok(
        lvwind_in(
            d.path(),
            ["stability", "--profile", &arm, "--at", "2,3", "--out", "s"],
        ),
        "2,3",
    );
}

#[test]
fn distinct_analysis_times_have_distinct_matrices_and_repeats_are_refused() {
    let d = TempDir::new("stability-names");
    ok(
        lvwind_in(
            d.path(),
            [
                "stability",
                "--calm",
                "--at",
                "60.01,60.04,60",
                "--no-record",
                "--out",
                "s",
            ],
        ),
        "three times",
    );
    let mut dirs: Vec<String> = std::fs::read_dir(d.path().join("s/matrices"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    dirs.sort();
    assert_eq!(dirs, ["t060.0", "t060.01", "t060.04"]);
    // each holds its own time's matrices (the time is in the first line of A.csv)
    for (dir, t) in [("t060.01", "t = 60.01 s"), ("t060.04", "t = 60.04 s")] {
        let a = std::fs::read_to_string(d.path().join(format!("s/matrices/{dir}/closed/A.csv")));
        assert!(a.unwrap().lines().next().unwrap().contains(t), "{dir}");
    }
    for (at, word) in [
        ("60,60", "given twice"),
        ("60,60.0000000001", "closer than 1 ns"),
    ] {
        let r = lvwind_in(d.path(), ["stability", "--calm", "--at", at, "--out", "x"]);
        assert_eq!(r.code, Some(2), "{at}: {}", r.stderr);
        assert!(one_line_error(&r, at).contains(word), "{at}");
    }
    let many: Vec<String> = (0..3000).map(|i| format!("{}", 0.01 * i as f64)).collect();
    let r = lvwind_in(
        d.path(),
        ["stability", "--calm", "--at", &many.join(","), "--out", "x"],
    );
    assert_eq!(r.code, Some(2));
    assert!(one_line_error(&r, "3000 times").contains("at most 500"));
}

#[test]
fn compare_and_stability_check_the_flight_options_as_run_does() {
    let d = TempDir::new("options");
    for bad in [
        ["--wind-scale", "1e50"],
        ["--atol", "inf"],
        ["--rtol", "0"],
        ["--sample-rate", "0"],
        ["--max-step", "1e-12"],
    ] {
        for cmd in [
            vec!["run", "--no-record"],
            vec!["compare", "--case", "a", "--no-record"],
            vec!["stability", "--calm", "--at", "10", "--no-record"],
        ] {
            let mut args = cmd.clone();
            args.extend(bad);
            args.extend(["--out", "o"]);
            let r = lvwind_in(d.path(), &args);
            assert_eq!(r.code, Some(2), "{args:?}: {}", r.stderr);
            assert!(one_line_error(&r, bad[0]).contains(bad[0]), "{args:?}");
        }
    }
    assert!(!d.path().join("o").exists());
}

#[cfg(unix)]
#[test]
fn a_case_vehicle_goes_through_the_input_layer_and_convert_keeps_a_link() {
    // vehicle= in a case is read as --vehicle is: a FIFO is refused before a byte is read
    // (it used to block forever), a device too (/dev/zero read 4.2 GB)
    let d = TempDir::new("case-vehicle");
    let fifo = d.path().join("v.fifo");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    for v in [fifo.display().to_string(), "/dev/zero".to_string()] {
        let case = format!("a:vehicle={v}");
        let start = Instant::now();
        let r = lvwind_in(d.path(), ["compare", "--case", &case, "--out", "o"]);
        assert_eq!(r.code, Some(2), "{v}: {}", r.stderr);
        assert!(one_line_error(&r, &v).contains("not a regular file"), "{v}");
        assert!(start.elapsed().as_secs() < 10, "{v}");
    }
    // convert --out onto a link: the file it names is replaced, the link kept
    std::fs::create_dir(d.path().join("real")).unwrap();
    std::fs::write(d.path().join("real/p.csv"), "old").unwrap();
    std::os::unix::fs::symlink("real/p.csv", d.path().join("p.csv")).unwrap();
    let wy = crate::common::shipped("real/oun-20110522-12z-wyoming.txt");
    ok(
        lvwind_in(
            d.path(),
            ["convert", wy.to_str().unwrap(), "--out", "p.csv"],
        ),
        "convert onto a link",
    );
    let m = std::fs::symlink_metadata(d.path().join("p.csv")).unwrap();
    assert!(m.file_type().is_symlink(), "the link is kept");
    let text = std::fs::read_to_string(d.path().join("real/p.csv")).unwrap();
    assert!(
        text.contains("altitude"),
        "the file it names is the profile"
    );
}

#[test]
fn a_full_disk_during_a_recording_fails_at_once_and_leaves_the_old_set() {
    // a 5 MB tmpfs: the first comparison's set fits, the second's recording does not. The
    // SDK's file sink used to leave the stream's flush waiting for ever (compare hung); the
    // recording's writes now fail in one line naming the file, and the old set stays whole
    let d = TempDir::new("full-recording");
    let test = "a_full_disk_during_a_recording_...";
    let Some(disk) = SmallDisk::mount_or_skip(&d.path().join("disk"), "5m", test) else {
        return;
    };
    let o = disk.0.join("o");
    let o_arg = o.display().to_string();
    let args = |scale: &'static str| {
        vec![
            "compare".to_string(),
            "--case".into(),
            "a".into(),
            "--time-limit".into(),
            "60".into(),
            "--wind-scale".into(),
            scale.into(),
            "--out".into(),
            o_arg.clone(),
        ]
    };
    ok(lvwind_in(d.path(), args("1")), "the first set");
    let names = ["compare.json", "compare.rrd"];
    let old = read_set(&o, &names);
    let start = Instant::now();
    let r = lvwind_in(d.path(), args("0.5"));
    assert!(
        start.elapsed().as_secs() < 30,
        "it took {:?}",
        start.elapsed()
    );
    assert_eq!(r.code, Some(1), "{}", r.stderr);
    let line = one_line_error(&r, "full disk");
    assert!(
        line.contains("o/compare.rrd") && line.contains("No space left"),
        "{line}"
    );
    assert_eq!(read_set(&o, &names), old, "the old set whole");
    assert!(
        temporaries(&disk.0).is_empty(),
        "{:?}",
        temporaries(&disk.0)
    );
}

#[test]
fn save_inside_an_out_that_does_not_exist_yet_goes_into_the_set() {
    // the --save path's directory is the new --out: the recording is staged with the set
    // (it used to be written straight to a directory that did not exist yet, and failed)
    let d = TempDir::new("save-new-out");
    for (args, rrd) in [
        (
            vec![
                "run",
                "--no-compare",
                "--time-limit",
                "5",
                "--out",
                "n/o",
                "--save",
                "n/o/x.rrd",
            ],
            "n/o/x.rrd",
        ),
        (
            vec![
                "compare",
                "--case",
                "a",
                "--time-limit",
                "5",
                "--out",
                "n/c",
                "--save",
                "n/c/y.rrd",
            ],
            "n/c/y.rrd",
        ),
    ] {
        ok(lvwind_in(d.path(), &args), rrd);
        assert!(d.path().join(rrd).metadata().unwrap().len() > 1000, "{rrd}");
        assert!(temporaries(d.path()).is_empty());
    }
}

#[test]
fn a_negative_value_reaches_its_options_check_and_is_named() {
    // clap took "-1" for a flag ("unexpected argument '-1'"); every option that takes a
    // value now accepts a negative number, and its own check names it
    let d = TempDir::new("negative");
    for (args, option) in [
        (vec!["run", "--sample-rate", "-1"], "--sample-rate -1"),
        (
            vec!["run", "--deflection-scale", "-1"],
            "--deflection-scale",
        ),
        (
            vec!["vehicle", "--axial-accel", "-9.8"],
            "--axial-accel -9.8",
        ),
        (vec!["profile", "--layers", "-5", "x.csv"], "--layers"),
        (vec!["stability", "--calm", "--every", "-3"], "--every -3"),
    ] {
        let r = lvwind_in(d.path(), &args);
        assert_eq!(r.code, Some(2), "{args:?}: {}", r.stderr);
        assert!(
            one_line_error(&r, option).contains(option),
            "{args:?}: {}",
            r.stderr
        );
    }
}

#[test]
fn compare_and_demo_take_the_viewer_timeout_of_run() {
    // checked before anything is flown, as run checks it
    let d = TempDir::new("viewer-timeout");
    for args in [
        vec!["compare", "--case", "a", "--viewer-timeout", "0"],
        vec!["demo", "slosh", "--viewer-timeout", "1e9"],
        vec!["run", "--viewer-timeout", "-1"],
    ] {
        let r = lvwind_in(d.path(), &args);
        assert_eq!(r.code, Some(2), "{args:?}: {}", r.stderr);
        assert!(
            one_line_error(&r, "timeout").contains("--viewer-timeout"),
            "{args:?}"
        );
    }
    assert!(
        !d.path().join("out").exists(),
        "nothing flown, nothing written"
    );
}
