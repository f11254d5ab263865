//! Usage errors as clap reports them (issue 26): the message whole, with the Usage line of
//! the subcommand and the hint to its --help, on stderr, exit code 2; nothing on stdout.

use std::process::Command;

fn lvwind(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_lvwind"))
        .args(args)
        .output()
        .expect("cannot start lvwind")
}

#[test]
fn a_usage_error_exits_2_with_clap_s_usage_line() {
    for (args, usage) in [
        (&["run", "--bogus"][..], "Usage: lvwind run [OPTIONS]"),
        (&["profile"][..], "Usage: lvwind profile <FILES>..."),
        (&["batch"][..], "Usage: lvwind batch <INPUTS>..."),
        // a value clap cannot parse: clap names the option (and gives no Usage line)
        (
            &["run", "--sample-rate", "fast"][..],
            "for '--sample-rate <SAMPLE_RATE>'",
        ),
        (&["no-such-command"][..], "Usage: lvwind [COMMAND]"),
    ] {
        let out = lvwind(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(out.stdout.is_empty(), "{args:?}: stdout not empty");
        assert!(stderr.starts_with("error: "), "{args:?}: {stderr}");
        assert!(
            stderr.contains(usage),
            "{args:?}: no '{usage}' in:\n{stderr}"
        );
        assert!(
            stderr.contains("For more information, try '--help'."),
            "{args:?}: no help hint in:\n{stderr}"
        );
    }
}

/// `--units us` converts every printed length (issue 26): the flight summary and its shear-layer
/// table carry no SI length, moment or pressure label, and the layer table's small
/// displacements are the SI run's millimetres over 25.4 (inches).
#[test]
fn units_us_converts_every_printed_length() {
    let run = |units: &str| {
        let out = lvwind(&[
            "run",
            "--profile",
            "trail-e",
            "--no-record",
            "--units",
            units,
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).unwrap()
    };
    let (si, us) = (run("si"), run("us"));
    let si_label = |line: &str| {
        let words: Vec<&str> = line
            .split(|c: char| c.is_whitespace() || ",():;".contains(c))
            .filter(|w| !w.is_empty())
            .collect();
        words
            .iter()
            .any(|w| ["m", "mm", "Pa", "kg", "m/s"].contains(w))
            || line.contains("N m")
    };
    for line in us.lines() {
        assert!(!si_label(line), "an SI unit in the US output: {line}");
    }
    assert!(
        si.lines().any(si_label),
        "the oracle finds SI labels in the SI output"
    );
    // the layer rows: |q1|, ring and |xi| (mm in SI, in in US)
    let row = |text: &str| -> Vec<f64> {
        let i = text
            .lines()
            .position(|l| l.contains("|q1|"))
            .expect("the layer table");
        let cols: Vec<&str> = text
            .lines()
            .nth(i + 1)
            .unwrap()
            .split_whitespace()
            .collect();
        let n = cols.len();
        let xi: Vec<f64> = cols[n - 1].split('/').map(|x| x.parse().unwrap()).collect();
        vec![
            cols[n - 4].parse().unwrap(),
            cols[n - 3].parse().unwrap(),
            xi[0],
        ]
    };
    let (a, b) = (row(&si), row(&us));
    for ((mm, inch), digits) in a.iter().zip(&b).zip([0.005, 0.00005, 0.005]) {
        assert!(
            (mm / 25.4 - inch).abs() <= digits + 0.01 * inch.abs(),
            "{mm} mm is not {inch} in"
        );
    }
}

/// Without --out nothing is written into the current directory (issue 26): the outputs go
/// to $LVWIND_OUT, else $XDG_DATA_HOME/lvwind, and the run says where.
#[test]
fn without_out_nothing_is_written_into_the_current_directory() {
    let dir = crate::common::temp_dir("default-out");
    let cwd = dir.join("work");
    let xdg = dir.join("xdg");
    std::fs::create_dir_all(&cwd).unwrap();
    let run = |env: &[(&str, &std::path::Path)]| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_lvwind"));
        c.current_dir(&cwd)
            .env_remove("LVWIND_OUT")
            .env("XDG_DATA_HOME", &xdg)
            .args(["run", "--no-record", "--no-compare", "--sample-rate", "10"]);
        for (k, v) in env {
            c.env(k, v);
        }
        let out = c.output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).unwrap()
    };
    let stdout = run(&[]);
    let there = xdg.join("lvwind");
    assert!(there.join("timeseries.csv").is_file() && there.join("summary.json").is_file());
    assert!(
        stdout.contains(&there.join("timeseries.csv").display().to_string()),
        "{stdout}"
    );
    assert_eq!(
        std::fs::read_dir(&cwd).unwrap().count(),
        0,
        "the current directory was written"
    );
    let chosen = dir.join("chosen");
    run(&[("LVWIND_OUT", &chosen)]);
    assert!(chosen.join("summary.json").is_file());
    assert_eq!(std::fs::read_dir(&cwd).unwrap().count(), 0);
    std::fs::remove_dir_all(&dir).unwrap();
}
