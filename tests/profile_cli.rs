//! Integration tests of `lvwind atmosphere`, `lvwind profile` and `lvwind gust` that drive
//! the real binary: the shipped profiles against the seed paper's table I and RMS
//! difference table, the profile loader's error messages for malformed files, and the
//! gust writer's output files.

mod common;
use common::{lvwind, ok, one_line_error, TempDir};
use serde_json::Value;
use std::ffi::OsStr;
use std::path::{Path, PathBuf};

/// One international foot, m.
const FT: f64 = 0.3048;

/// A shipped profile file.
fn shipped(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("profiles")
        .join(name)
}

fn parse_json(stdout: &str, what: &str) -> Value {
    serde_json::from_str(stdout).unwrap_or_else(|e| panic!("{what}: not JSON ({e}):\n{stdout}"))
}

fn num(v: &Value, what: &str) -> f64 {
    v.as_f64()
        .unwrap_or_else(|| panic!("{what}: expected a number, got {v}"))
}

/// `x` with thousands separators and no decimals, as the text reports print lengths.
fn grouped(x: f64) -> String {
    let s = format!("{:.0}", x);
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// The rows (thickness, shear) of the "maximum shear by layer thickness" table of one
/// profile summary printed as text.
fn shear_rows(text: &str) -> Vec<(String, String)> {
    let mut lines = text.lines();
    lines
        .by_ref()
        .find(|l| l.trim() == "maximum shear by layer thickness:")
        .expect("no maximum shear table in the text report");
    let header = lines.next().expect("no header of the maximum shear table");
    assert!(header.contains("layer,"), "{header}");
    lines
        .take_while(|l| l.starts_with("    ") && !l.trim().is_empty())
        .map(|l| {
            let mut t = l.split_whitespace();
            (
                t.next().unwrap_or("").to_string(),
                t.next().unwrap_or("").to_string(),
            )
        })
        .collect()
}

/// The seed paper's table I: trail, maximum shear (1/s), bottom and top of the layer (ft).
const TABLE_I: [(&str, f64, f64, f64); 5] = [
    ("trail-c.csv", 0.021, 22_000.0, 27_000.0),
    ("trail-d.csv", 0.013, 37_000.0, 40_000.0),
    ("trail-e.csv", 0.020, 19_000.0, 20_000.0),
    ("trail-f.csv", 0.027, 37_000.0, 39_000.0),
    ("trail-g.csv", 0.017, 32_000.0, 35_000.0),
];

#[test]
fn max_shear_of_trails_c_to_g_matches_table_i() {
    for (file, shear, lo_ft, hi_ft) in TABLE_I {
        let path = shipped(file);
        let thickness_ft = hi_ft - lo_ft;
        let layers = format!("{thickness_ft}");
        let what = format!("{file} at {thickness_ft} ft");
        let out = ok(
            lvwind([
                OsStr::new("profile"),
                path.as_os_str(),
                OsStr::new("--units"),
                OsStr::new("us"),
                OsStr::new("--layers"),
                OsStr::new(&layers),
                OsStr::new("--json"),
            ]),
            &what,
        );
        let j = parse_json(&out, &what);
        let profiles = j["profiles"].as_array().expect("profiles array");
        assert_eq!(profiles.len(), 1, "{what}");
        let entries = profiles[0]["max_shear"]
            .as_array()
            .expect("max_shear array");
        assert_eq!(entries.len(), 1, "{what}");
        let e = &entries[0];
        assert!(
            (num(&e["thickness_m"], &what) - thickness_ft * FT).abs() < 1e-6,
            "{what}: thickness_m {}",
            e["thickness_m"]
        );
        let layer = &e["layer"];
        assert!(layer.is_object(), "{what}: no layer: {e}");
        let s = num(&layer["shear_per_s"], &what);
        assert!(
            (s - shear).abs() <= 0.25 * shear,
            "{what}: max shear {s} 1/s, table I {shear} 1/s"
        );
        let bottom_ft = num(&layer["bottom_m"], &what) / FT;
        let top_ft = num(&layer["top_m"], &what) / FT;
        assert!(
            (top_ft - bottom_ft - thickness_ft).abs() < 1e-3,
            "{what}: layer {bottom_ft}-{top_ft} ft"
        );
        assert!(
            bottom_ft >= lo_ft - 2000.0 && top_ft <= hi_ft + 2000.0,
            "{what}: layer {bottom_ft}-{top_ft} ft, table I {lo_ft}-{hi_ft} ft"
        );
        let change = num(&layer["speed_change_m_s"], &what);
        assert!(
            (change.abs() / (thickness_ft * FT) - s).abs() < 1e-9,
            "{what}: shear {s} is not |dV|/dh = {change}/{}",
            thickness_ft * FT
        );

        // The same analysis as text: the table row names the thickness in ft.
        let text = ok(
            lvwind([
                OsStr::new("profile"),
                path.as_os_str(),
                OsStr::new("--units"),
                OsStr::new("us"),
                OsStr::new("--layers"),
                OsStr::new(&layers),
            ]),
            &what,
        );
        let rows = shear_rows(&text);
        assert_eq!(rows.len(), 1, "{what}:\n{text}");
        assert_eq!(rows[0].0, grouped(thickness_ft), "{what}:\n{text}");
        let printed: f64 = rows[0].1.parse().expect("shear in the text");
        assert!((printed - s).abs() < 6e-5, "{what}: {printed} vs {s}");
        assert!(
            text.contains(&format!("{} to {}", grouped(bottom_ft), grouped(top_ft))),
            "{what}: the layer's altitudes are not printed:\n{text}"
        );
    }
}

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

/// The seed paper's RMS vector wind difference table (ft/s) by band 13-23, 23-31,
/// 31-37, 37-50 kft; `None` where the paper has `--`.
const RMS_TABLE: [(&str, &str, [Option<f64>; 4]); 3] = [
    (
        "trail-a",
        "trail-b",
        [Some(1.5), Some(2.7), Some(1.4), None],
    ),
    (
        "trail-b",
        "trail-c",
        [Some(1.6), Some(3.1), Some(1.1), None],
    ),
    (
        "trail-a",
        "trail-c",
        [Some(1.4), Some(2.0), Some(1.2), Some(1.9)],
    ),
];

fn compare_args(json: bool) -> Vec<std::ffi::OsString> {
    let mut a: Vec<std::ffi::OsString> = vec!["profile".into(), "--compare".into()];
    for t in ["trail-a.csv", "trail-b.csv", "trail-c.csv"] {
        a.push(shipped(t).into_os_string());
    }
    a.push("--units".into());
    a.push("us".into());
    if json {
        a.push("--json".into());
    }
    a
}

#[test]
fn rms_differences_of_trails_a_b_c_match_the_paper() {
    let j = parse_json(&ok(lvwind(compare_args(true)), "compare"), "compare");
    assert!(
        j.get("profiles").is_none(),
        "--compare alone should not report profiles: {j}"
    );
    let c = &j["comparison"];
    let edges: Vec<f64> = c["band_edges_m"]
        .as_array()
        .expect("band_edges_m")
        .iter()
        .map(|x| num(x, "edge") / FT)
        .collect();
    let want = [13_000.0, 23_000.0, 31_000.0, 37_000.0, 50_000.0];
    assert_eq!(edges.len(), want.len(), "{edges:?}");
    for (g, w) in edges.iter().zip(want) {
        assert!((g - w).abs() < 1e-6, "{edges:?}");
    }
    let rows = c["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), RMS_TABLE.len(), "{c}");
    for (row, (a, b, paper)) in rows.iter().zip(RMS_TABLE) {
        assert_eq!(row["a"], a, "{row}");
        assert_eq!(row["b"], b, "{row}");
        let rms = row["rms_m_s"].as_array().expect("rms_m_s");
        assert_eq!(rms.len(), 4, "{row}");
        for (k, (v, p)) in rms.iter().zip(paper).enumerate() {
            match p {
                Some(p) => {
                    let ft_s = num(v, "rms") / FT;
                    assert!(
                        ft_s >= p / 2.0 && ft_s <= p * 2.0,
                        "{a}-{b} band {k}: {ft_s} ft/s, paper {p} ft/s"
                    );
                }
                None => assert!(v.is_null(), "{a}-{b} band {k}: {v}, paper --"),
            }
        }
    }

    // The text table: one row per pair, `--` exactly where the paper has it.
    let text = ok(lvwind(compare_args(false)), "compare text");
    assert!(text.contains("13,000-23,000"), "{text}");
    assert!(text.contains("37,000-50,000"), "{text}");
    for (a, b, paper) in RMS_TABLE {
        let name = format!("{a}-{b}");
        let line = text
            .lines()
            .find(|l| l.split_whitespace().next() == Some(name.as_str()))
            .unwrap_or_else(|| panic!("no row {name}:\n{text}"));
        let cells: Vec<&str> = line.split_whitespace().skip(1).collect();
        assert_eq!(cells.len(), 4, "{line}");
        for (cell, p) in cells.iter().zip(paper) {
            match p {
                Some(p) => {
                    let x: f64 = cell
                        .parse()
                        .unwrap_or_else(|_| panic!("{name}: '{cell}' in {line}"));
                    assert!(x >= p / 2.0 && x <= p * 2.0, "{name}: {x} vs {p}");
                }
                None => assert_eq!(*cell, "--", "{line}"),
            }
        }
    }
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
