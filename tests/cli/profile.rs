//! Integration tests of `lvwind atmosphere`, `lvwind profile` and `lvwind gust` that drive
//! the real binary: the text and JSON reports, the profile loader's error messages for
//! malformed files, and the gust writer's output files (the shipped profiles against the
//! seed paper's Table I and RMS differences are in tests/calibration/paper.rs).

use crate::common::{
    compare_args, lvwind, ok, one_line_error, parse_json, shear_rows, shipped, TempDir,
};
use std::ffi::OsStr;
use std::path::Path;

#[test]
fn text_report_lists_every_layer_thickness() {
    let path = shipped("trail-c.csv");
    // several thicknesses given at once
    let text = ok(
        lvwind([
            OsStr::new("profile"),
            path.as_os_str(),
            OsStr::new("--units"),
            OsStr::new("us"),
            OsStr::new("--layers"),
            OsStr::new("1000,2000,3000,5000"),
        ]),
        "four layers",
    );
    let got: Vec<String> = shear_rows(&text).into_iter().map(|r| r.0).collect();
    assert_eq!(got, ["1,000", "2,000", "3,000", "5,000"], "{text}");
    // the default layers: 1,000, 3,000 and 5,000 ft
    let text = ok(
        lvwind([
            OsStr::new("profile"),
            path.as_os_str(),
            OsStr::new("--units"),
            OsStr::new("us"),
        ]),
        "default layers",
    );
    let got: Vec<String> = shear_rows(&text).into_iter().map(|r| r.0).collect();
    assert_eq!(got, ["1,000", "3,000", "5,000"], "{text}");
    // in SI the thicknesses are given and printed in m
    let text = ok(
        lvwind([
            OsStr::new("profile"),
            path.as_os_str(),
            OsStr::new("--layers"),
            OsStr::new("300,1500"),
        ]),
        "SI layers",
    );
    let got: Vec<String> = shear_rows(&text).into_iter().map(|r| r.0).collect();
    assert_eq!(got, ["300", "1,500"], "{text}");
    assert!(text.contains("layer, m"), "{text}");
}

#[test]
fn a_layer_thicker_than_the_profile_is_null_and_dashes() {
    // trail B spans 13,000 to about 37,000 ft: no 30,000 ft layer fits.
    let path = shipped("trail-b.csv");
    let args = |json: bool| {
        let mut a = vec![
            OsStr::new("profile").to_os_string(),
            path.clone().into_os_string(),
            "--units".into(),
            "us".into(),
            "--layers".into(),
            "1000,30000".into(),
        ];
        if json {
            a.push("--json".into());
        }
        a
    };
    let j = parse_json(&ok(lvwind(args(true)), "trail-b json"), "trail-b");
    let e = &j["profiles"][0]["max_shear"];
    assert!(e[0]["layer"].is_object(), "{j}");
    assert!(e[1]["layer"].is_null(), "{j}");
    let text = ok(lvwind(args(false)), "trail-b text");
    let row = text
        .lines()
        .find(|l| l.trim_start().starts_with("30,000"))
        .unwrap_or_else(|| panic!("no 30,000 ft row:\n{text}"));
    assert!(row.contains("--") && row.contains("thinner"), "{row}");
}

/// A malformed profile file: its name, its bytes, the line of the fault (`None`: there
/// is no line to name) and words the message must contain.
struct Bad {
    name: &'static str,
    bytes: Vec<u8>,
    line: Option<u64>,
    words: &'static [&'static str],
}

const HEADER: &str = "altitude_ft,speed_ft_s,direction_deg";

fn bad(name: &'static str, text: &str, line: Option<u64>, words: &'static [&'static str]) -> Bad {
    Bad {
        name,
        bytes: text.replace("{H}", HEADER).into_bytes(),
        line,
        words,
    }
}

fn malformed_files() -> Vec<Bad> {
    let mut v = vec![
        bad(
            "unknown-column",
            "altitude_ft,speed_ft_s,direction_deg,ozone_ppm\n1000,10,270,250\n2000,20,270,249\n",
            Some(1),
            &["unknown column", "ozone_ppm"],
        ),
        bad(
            "unit-missing",
            "altitude,speed_ft_s,direction_deg\n1000,10,270\n2000,20,270\n",
            Some(1),
            &["unit", "altitude"],
        ),
        bad(
            "speed-unit-missing",
            "altitude_ft,speed,direction_deg\n1000,10,270\n2000,20,270\n",
            Some(1),
            &["unit", "speed"],
        ),
        bad(
            "unknown-unit",
            "altitude_km,speed_ft_s,direction_deg\n1,10,270\n2,20,270\n",
            Some(1),
            &["unknown", "unit", "km"],
        ),
        bad(
            "unknown-direction-unit",
            "altitude_ft,speed_ft_s,direction_rad\n1000,10,4.7\n2000,20,4.7\n",
            Some(1),
            &["unknown", "unit", "rad"],
        ),
        bad(
            "missing-direction",
            "altitude_ft,speed_ft_s\n1000,10\n2000,20\n",
            Some(1),
            &["missing", "direction"],
        ),
        bad(
            "missing-altitude",
            "speed_ft_s,direction_deg\n10,270\n20,270\n",
            Some(1),
            &["missing", "altitude"],
        ),
        bad(
            "missing-v",
            "altitude_ft,u_ft_s\n1000,10\n2000,20\n",
            Some(1),
            &["missing", "v"],
        ),
        bad(
            "duplicate-column",
            "altitude_ft,speed_ft_s,speed_kt,direction_deg\n1000,10,6,270\n2000,20,12,270\n",
            Some(1),
            &["duplicate", "speed"],
        ),
        bad(
            "duplicate-altitude",
            "altitude_ft,altitude_m,speed_ft_s,direction_deg\n1000,304.8,10,270\n2000,609.6,20,270\n",
            Some(1),
            &["duplicate", "altitude"],
        ),
        bad(
            "polar-and-cartesian",
            "altitude_ft,speed_ft_s,direction_deg,u_ft_s,v_ft_s\n1000,10,270,10,0\n2000,20,270,20,0\n",
            Some(1),
            &["both"],
        ),
        bad(
            "non-numeric",
            "{H}\n1000,10,270\n2000,fast,270\n3000,30,270\n",
            Some(3),
            &["not a number", "fast"],
        ),
        bad(
            "nan",
            "{H}\n1000,10,270\n2000,20,270\n3000,NaN,270\n",
            Some(4),
            &["finite"],
        ),
        bad(
            "inf",
            "{H}\n1000,10,270\n2000,inf,270\n",
            Some(3),
            &["finite"],
        ),
        bad(
            "overflow-to-inf",
            "{H}\n1e400,10,270\n2000,20,270\n",
            Some(2),
            &["finite"],
        ),
        bad(
            "negative-speed",
            "{H}\n1000,10,270\n2000,-20,270\n",
            Some(3),
            &["negative", "speed"],
        ),
        bad(
            "direction-above-360",
            "{H}\n1000,10,270\n2000,20,400\n",
            Some(3),
            &["direction", "360"],
        ),
        bad(
            "direction-negative",
            "{H}\n1000,10,-10\n2000,20,270\n",
            Some(2),
            &["direction", "360"],
        ),
        bad(
            "negative-altitude",
            "{H}\n-100,10,270\n2000,20,270\n",
            Some(2),
            &["altitude", "negative"],
        ),
        bad(
            "equal-altitudes",
            "{H}\n1000,10,270\n2000,20,270\n2000,30,270\n",
            Some(4),
            &["increas"],
        ),
        bad(
            "decreasing-altitudes",
            "{H}\n1000,10,270\n2000,20,270\n1500,30,270\n",
            Some(4),
            &["increas"],
        ),
        bad(
            "too-few-fields",
            "{H}\n1000,10,270\n2000,20\n",
            Some(3),
            &["fields"],
        ),
        bad(
            "too-many-fields",
            "{H}\n1000,10,270,5\n2000,20,270\n",
            Some(2),
            &["fields"],
        ),
        bad(
            "empty-field",
            "{H}\n1000,10,270\n2000,,270\n",
            Some(3),
            &["missing", "speed_ft_s"],
        ),
        bad(
            "one-data-row",
            "{H}\n1000,10,270\n",
            Some(2),
            &["at least two"],
        ),
        bad("header-only", "{H}\n", Some(1), &["at least two"]),
        bad("empty-file", "", None, &[]),
        bad("blank-lines-only", "\n\n   \n", None, &[]),
    ];
    let mut not_utf8 = format!("{HEADER}\n1000,10,270\n2000,2").into_bytes();
    not_utf8.extend_from_slice(&[0xff, 0xfe]);
    not_utf8.extend_from_slice(b"0,270\n3000,30,270\n");
    v.push(Bad {
        name: "not-utf8",
        bytes: not_utf8,
        line: Some(3),
        words: &["UTF-8"],
    });
    v
}

/// Comment and blank lines put before every malformed file's text: line numbers must
/// count them.
const PREAMBLE: &str = "# name: broken\n# site: nowhere\n\n   # an indented comment\n";
const PREAMBLE_LINES: u64 = 4;

/// Runs `lvwind profile` on `path` and checks the one-line error for `case`, its line
/// shifted by `shift`.
fn check_bad(path: &Path, case: &Bad, shift: u64, variant: &str) {
    let what = format!("{} ({variant})", case.name);
    let run = lvwind([OsStr::new("profile"), path.as_os_str()]);
    assert_eq!(run.code, Some(2), "{what}: stderr:\n{}", run.stderr);
    assert!(
        run.stdout.is_empty(),
        "{what}: stdout not empty:\n{}",
        run.stdout
    );
    let msg = one_line_error(&run, &what);
    let shown = path.display().to_string();
    assert!(msg.contains(&shown), "{what}: the path is not named: {msg}");
    if let Some(line) = case.line {
        let at = format!("{shown}:{}:", line + shift);
        assert!(msg.contains(&at), "{what}: expected '{at}' in: {msg}");
    }
    for w in case.words {
        assert!(
            msg.to_lowercase().contains(&w.to_lowercase()),
            "{what}: expected '{w}' in: {msg}"
        );
    }
}

#[test]
fn malformed_files_are_reported_with_file_line_and_reason() {
    let dir = TempDir::new("malformed");
    let cases = malformed_files();
    assert!(cases.len() >= 12);
    for case in &cases {
        // as written
        let p = dir.write(&format!("{}.csv", case.name), &case.bytes);
        check_bad(&p, case, 0, "plain");
        // after comment and blank lines
        let mut b = PREAMBLE.as_bytes().to_vec();
        b.extend_from_slice(&case.bytes);
        let p = dir.write(&format!("{}-commented.csv", case.name), &b);
        check_bad(&p, case, PREAMBLE_LINES, "after comments");
        // the same with CRLF line ends
        let mut crlf = Vec::new();
        for &c in &b {
            if c == b'\n' {
                crlf.push(b'\r');
            }
            crlf.push(c);
        }
        let p = dir.write(&format!("{}-crlf.csv", case.name), &crlf);
        check_bad(&p, case, PREAMBLE_LINES, "CRLF after comments");
    }
}

#[test]
fn comment_lines_between_data_rows_count_too() {
    let dir = TempDir::new("interleaved");
    let text = format!(
        "# name: t\n{HEADER}\n1000,10,270\n# one\n\n# two\n2000,20,270\n# three\n3000,-30,270\n"
    );
    let p = dir.write("interleaved.csv", text.as_bytes());
    let run = lvwind([OsStr::new("profile"), p.as_os_str()]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    let msg = one_line_error(&run, "interleaved");
    assert!(
        msg.contains(&format!("{}:9:", p.display())),
        "expected line 9: {msg}"
    );
    assert!(msg.contains("negative"), "{msg}");
}

#[test]
fn a_malformed_file_among_good_ones_is_named() {
    let dir = TempDir::new("among");
    let good = dir.write(
        "good.csv",
        format!("{HEADER}\n0,0,0\n100,5,90\n").as_bytes(),
    );
    let broken = dir.write(
        "broken.csv",
        format!("{HEADER}\n0,0,0\n0,5,90\n").as_bytes(),
    );
    // as a file to analyse
    let run = lvwind([OsStr::new("profile"), good.as_os_str(), broken.as_os_str()]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    let msg = one_line_error(&run, "profile good broken");
    assert!(msg.contains(&format!("{}:3:", broken.display())), "{msg}");
    // in a comparison
    let run = lvwind([
        OsStr::new("profile"),
        OsStr::new("--compare"),
        good.as_os_str(),
        broken.as_os_str(),
    ]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    let msg = one_line_error(&run, "compare good broken");
    assert!(msg.contains(&format!("{}:3:", broken.display())), "{msg}");
    // and the good file alone is fine
    ok(lvwind([OsStr::new("profile"), good.as_os_str()]), "good");
}

#[test]
fn a_missing_path_is_named() {
    let dir = TempDir::new("missing");
    let p = dir.path().join("no-such-profile.csv");
    let run = lvwind([OsStr::new("profile"), p.as_os_str()]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    let msg = one_line_error(&run, "missing path");
    assert!(msg.contains(&p.display().to_string()), "{msg}");
    // a directory is not a profile either
    let run = lvwind([OsStr::new("profile"), dir.path().as_os_str()]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    let msg = one_line_error(&run, "directory");
    assert!(msg.contains(&dir.path().display().to_string()), "{msg}");
}

#[test]
fn bad_layer_and_band_options_exit_2() {
    let c = shipped("trail-c.csv");
    for layers in ["0", "-1000", "1000,0", "nan", "inf"] {
        let run = lvwind([
            OsStr::new("profile"),
            c.as_os_str(),
            OsStr::new(&format!("--layers={layers}")),
        ]);
        assert_eq!(run.code, Some(2), "--layers {layers}: {}", run.stderr);
        let msg = one_line_error(&run, layers);
        assert!(msg.contains("--layers"), "{msg}");
    }
    for bands in ["5000", "30000,20000", "10000,10000"] {
        let mut a = compare_args(false);
        a.push(format!("--bands={bands}").into());
        let run = lvwind(a);
        assert_eq!(run.code, Some(2), "--bands {bands}: {}", run.stderr);
        let msg = one_line_error(&run, bands);
        assert!(msg.contains("--bands"), "{msg}");
    }
}

/// The data rows of `lvwind atmosphere` output: lines whose first field is an altitude.
fn atmosphere_rows(text: &str) -> Vec<Vec<String>> {
    text.lines()
        .map(|l| l.split_whitespace().map(str::to_string).collect::<Vec<_>>())
        .filter(|t| {
            t.len() == 5
                && t[0].replace(',', "").parse::<f64>().is_ok()
                && t[1].parse::<f64>().is_ok()
        })
        .collect()
}

#[test]
fn atmosphere_table_and_its_option_errors() {
    let text = ok(lvwind(["atmosphere", "--units", "si"]), "atmosphere si");
    let rows = atmosphere_rows(&text);
    // 0 to 86,000 m every 2,000 m
    assert_eq!(rows.len(), 44, "{text}");
    assert_eq!(rows[0][0], "0", "{text}");
    assert_eq!(rows[0][1], "288.15", "sea-level temperature: {text}");
    let p0: f64 = rows[0][2].parse().unwrap();
    assert!((p0 - 101_325.0).abs() < 1.0, "sea-level pressure {p0}");
    assert_eq!(rows[43][0], "86,000", "{text}");
    // temperature falls through the troposphere
    let t1: f64 = rows[1][1].parse().unwrap();
    assert!(t1 < 288.15, "{text}");

    let text = ok(lvwind(["atmosphere", "--units", "us"]), "atmosphere us");
    let rows = atmosphere_rows(&text);
    assert_eq!(rows[0][1], "518.67", "sea level in R: {text}");

    for args in [
        &["atmosphere", "--step", "0"][..],
        &["atmosphere", "--step=-100"][..],
        &["atmosphere", "--top", "90000"][..],
        &["atmosphere", "--units", "si", "--top", "90000"][..],
        &["atmosphere", "--top=-10"][..],
    ] {
        let run = lvwind(args);
        assert_eq!(run.code, Some(2), "{args:?}: {}", run.stderr);
        one_line_error(&run, &format!("{args:?}"));
        assert!(run.stdout.is_empty(), "{args:?}: {}", run.stdout);
    }
}

/// The data rows (altitude, speed, direction) of a profile file in ft and ft/s, read
/// directly; the header must be `altitude_ft,speed_ft_s,direction_deg`.
fn read_us_rows(path: &Path) -> Vec<(f64, f64, f64)> {
    let text = std::fs::read_to_string(path).expect("cannot read a profile");
    let mut lines = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'));
    assert_eq!(lines.next(), Some(HEADER), "{}", path.display());
    lines
        .map(|l| {
            let f: Vec<f64> = l
                .split(',')
                .map(|x| x.trim().parse().expect("a number"))
                .collect();
            assert_eq!(f.len(), 3, "{l}");
            (f[0], f[1], f[2])
        })
        .collect()
}

fn row_at(rows: &[(f64, f64, f64)], alt_ft: f64) -> (f64, f64, f64) {
    *rows
        .iter()
        .find(|r| (r.0 - alt_ft).abs() < 1e-6)
        .unwrap_or_else(|| panic!("no row at {alt_ft} ft"))
}

fn gust_args(out: &Path, amplitude: &str, centre: &str) -> Vec<std::ffi::OsString> {
    vec![
        "gust".into(),
        shipped("trail-c.csv").into_os_string(),
        "--units".into(),
        "us".into(),
        format!("--amplitude={amplitude}").into(),
        "--thickness".into(),
        "1000".into(),
        "--centre".into(),
        centre.into(),
        "--out".into(),
        out.as_os_str().to_os_string(),
    ]
}

#[test]
fn gust_raises_the_speed_at_its_centre() {
    let dir = TempDir::new("gust");
    let out = dir.path().join("g.csv");
    let stdout = ok(lvwind(gust_args(&out, "30", "35000")), "gust");
    assert!(stdout.contains("wrote"), "{stdout}");
    assert!(out.exists());
    assert_eq!(dir.entries(), ["g.csv"], "a temporary file was left behind");

    // the written file is a valid profile
    let j = parse_json(
        &ok(
            lvwind([OsStr::new("profile"), out.as_os_str(), OsStr::new("--json")]),
            "reload",
        ),
        "reload",
    );
    assert_eq!(j["profiles"][0]["metadata"]["name"], "trail-c+gust", "{j}");

    let original = read_us_rows(&shipped("trail-c.csv"));
    let gusted = read_us_rows(&out);
    let (_, v0, d0) = row_at(&original, 35_000.0);
    let (_, v1, d1) = row_at(&gusted, 35_000.0);
    assert!(
        (v1 - v0 - 30.0).abs() < 0.01,
        "at the centre: {v0} ft/s -> {v1} ft/s"
    );
    assert!((d1 - d0).abs() < 0.01, "direction {d0} -> {d1}");
    // half the amplitude a quarter-thickness from the centre, nothing outside the gust
    for (h, dv) in [
        (34_750.0, 15.0),
        (35_250.0, 15.0),
        (34_500.0, 0.0),
        (35_500.0, 0.0),
        (30_000.0, 0.0),
        (40_000.0, 0.0),
    ] {
        let before = row_at(&original, h).1;
        let after = row_at(&gusted, h).1;
        assert!(
            (after - before - dv).abs() < 0.01,
            "at {h} ft: {before} -> {after}, expected +{dv}"
        );
    }
    // the original points are all kept
    for r in &original {
        row_at(&gusted, r.0);
    }
}

#[test]
fn a_lull_that_reverses_the_wind_exits_2_and_writes_nothing() {
    let dir = TempDir::new("lull");
    let out = dir.path().join("g.csv");
    let run = lvwind(gust_args(&out, "-300", "35000"));
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    let msg = one_line_error(&run, "lull");
    assert!(msg.contains("negative"), "{msg}");
    assert!(!out.exists());
    assert!(dir.entries().is_empty(), "{:?}", dir.entries());
    // a smaller lull is fine
    ok(lvwind(gust_args(&out, "-30", "35000")), "small lull");
    let (_, v0, _) = row_at(&read_us_rows(&shipped("trail-c.csv")), 35_000.0);
    let (_, v1, _) = row_at(&read_us_rows(&out), 35_000.0);
    assert!((v1 - v0 + 30.0).abs() < 0.01, "{v0} -> {v1}");
}

#[test]
fn a_gust_written_into_a_missing_directory_fails_and_leaves_nothing() {
    let dir = TempDir::new("nodir");
    let missing = dir.path().join("no-such-dir");
    let out = missing.join("g.csv");
    let run = lvwind(gust_args(&out, "30", "35000"));
    assert_ne!(run.code, Some(0), "{}", run.stdout);
    assert!(run.code.is_some(), "killed by a signal");
    let msg = one_line_error(&run, "missing directory");
    assert!(msg.contains(&out.display().to_string()), "{msg}");
    assert!(!out.exists());
    assert!(!missing.exists());
    assert!(dir.entries().is_empty(), "{:?}", dir.entries());
}

/// KNOWN FAILURE (bug in src/wind/gust.rs + src/wind/format.rs, see the report): the
/// gust adds points that coincide with original points to within the writer's 0.001 ft
/// but not within `superpose`'s 1e-6 m de-duplication tolerance, so the written file has
/// two rows with the same altitude and `lvwind profile` rejects it.
#[test]
fn a_gust_file_always_reloads() {
    let dir = TempDir::new("reload");
    for centre in ["35000", "35000.0004", "35000.3", "34987.5"] {
        let out = dir.path().join(format!("g-{centre}.csv"));
        ok(lvwind(gust_args(&out, "30", centre)), centre);
        ok(
            lvwind([OsStr::new("profile"), out.as_os_str()]),
            &format!("reload of the gust centred at {centre} ft"),
        );
    }
}

/// KNOWN FAILURE (cosmetic bug in src/wind/format.rs, see the report): the message for a
/// non-increasing altitude quotes the previous altitude after a round trip through SI
/// (`3.3000000000000003`), not as written in the file.
#[test]
fn non_increasing_altitude_message_quotes_the_file() {
    let dir = TempDir::new("quote");
    let p = dir.write(
        "same.csv",
        format!("{HEADER}\n3.3,10,270\n3.3,20,270\n").as_bytes(),
    );
    let run = lvwind([OsStr::new("profile"), p.as_os_str()]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    let msg = one_line_error(&run, "same altitude");
    assert!(msg.contains("line 2 has 3.3)"), "{msg}");
}

#[test]
fn a_shipped_profile_flies_by_its_name_as_by_its_path() {
    // `--profile trail-e` from any directory: the copy embedded in the program, named as the
    // file; the same summary as `--profile <checkout>/profiles/trail-e.csv`
    let d = crate::common::TempDir::new("by-name");
    let path = crate::common::shipped("trail-e.csv");
    let run = |profile: &str, out: &str| {
        crate::common::ok(
            crate::common::lvwind_in(
                d.path(),
                [
                    "run",
                    "--profile",
                    profile,
                    "--no-compare",
                    "--no-record",
                    "--time-limit",
                    "30",
                    "--out",
                    out,
                ],
            ),
            profile,
        );
        std::fs::read_to_string(d.path().join(out).join("timeseries.csv")).unwrap()
    };
    assert_eq!(run("trail-e", "a"), run(path.to_str().unwrap(), "b"));
    assert_eq!(run("trail-e.csv", "c"), run("trail-e", "a"));
    // a file of that name here comes first
    d.write(
        "trail-e",
        std::fs::read_to_string(crate::common::shipped("trail-c.csv")).unwrap(),
    );
    assert_ne!(run("trail-e", "e"), run(path.to_str().unwrap(), "b"));
    // a name that is neither: the shipped names listed
    let r = crate::common::lvwind_in(d.path(), ["profile", "trail-x"]);
    assert_eq!(r.code, Some(2));
    let line = crate::common::one_line_error(&r, "trail-x");
    assert!(
        line.contains("trail-x") && line.contains("design-1pct"),
        "{line}"
    );
}

#[test]
fn batch_refuses_a_path_that_names_nothing_and_takes_shipped_names_with_their_hashes() {
    let d = crate::common::TempDir::new("batch-paths");
    let trail = crate::common::shipped("trail-c.csv");
    let r = crate::common::lvwind_in(
        d.path(),
        ["batch", "nosuch.csv", trail.to_str().unwrap(), "--out", "b"],
    );
    assert_eq!(
        r.code,
        Some(2),
        "a usage error, not a failed flight: {}",
        r.stderr
    );
    assert!(crate::common::one_line_error(&r, "nosuch").contains("nosuch.csv: no such file"));
    assert!(
        !d.path().join("b").exists(),
        "nothing flown, nothing written"
    );
    // shipped names: flown, and hashed by their embedded bytes (the file's own bytes)
    crate::common::ok(
        crate::common::lvwind_in(
            d.path(),
            [
                "batch",
                "trail-e",
                "trail-c",
                "--time-limit",
                "5",
                "--out",
                "n",
            ],
        ),
        "names",
    );
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.path().join("n/batch.json")).unwrap())
            .unwrap();
    let hashes = &j["provenance"]["profiles_sha256"];
    assert_eq!(hashes.as_object().unwrap().len(), 2, "{hashes}");
    assert_eq!(j["rows"].as_array().unwrap().len(), 2);
}
