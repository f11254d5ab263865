//! The two-plane flight (`--wind-mode vector`) through `lvwind batch` and `lvwind compare`:
//! each batch row and each comparison case carries the yaw plane's and the resultant's peaks
//! that `lvwind run` gives the same flight in its summary.json (the oracle: the same flight
//! summarized by the command that flies it alone), the statistics cover the resultant, the
//! shards of a two-plane batch merge into the single run, and a pitch-plane batch does not
//! merge with a two-plane one.

use crate::common::rrd::{csv, decode, nanos};
use crate::common::{lvwind, lvwind_in, num, ok, one_line_error, parse_json, TempDir};
use std::collections::BTreeMap;
use std::path::Path;

/// A real ARM sounding (flown with `--ramp-below 100`: its wind at the pad is 10 m/s): its
/// wind turns with height, so both planes are loaded.
const SONDE: &str = "profiles/real/sgpsondewnpnC1.b1.20190101.053200.cdf";

/// A real Wyoming sounding, which flies as measured down to the pad.
const WYOMING: &str = "profiles/real/oun-20110522-12z-wyoming.txt";

/// The package directory.
fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// `lvwind run` of `profile` with `extra` arguments into `out`: its summary.json.
fn run_summary(profile: &str, extra: &[&str], out: &Path) -> serde_json::Value {
    let mut args = vec![
        "run",
        "--profile",
        profile,
        "--no-record",
        "--no-compare",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend(extra);
    ok(lvwind(&args), "run");
    parse_json(
        &std::fs::read_to_string(out.join("summary.json")).unwrap(),
        "summary.json",
    )
}

/// Whether `a` (read exactly from batch.csv) is `b` (read from a JSON file): the same `f64`
/// but for the last bits, which serde_json's parser (without its `float_roundtrip` feature)
/// may round off by an ulp.
fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 4.0 * f64::EPSILON * b.abs()
}

/// The rows of a batch.csv by profile: column name to field.
fn csv_rows(path: &Path) -> BTreeMap<String, BTreeMap<String, String>> {
    let mut rd = ::csv::Reader::from_path(path).unwrap();
    let header: Vec<String> = rd.headers().unwrap().iter().map(String::from).collect();
    rd.records()
        .map(|r| {
            let r = r.unwrap();
            let row: BTreeMap<String, String> = header
                .iter()
                .cloned()
                .zip(r.iter().map(String::from))
                .collect();
            (row["profile"].clone(), row)
        })
        .collect()
}

#[test]
fn a_vector_batch_row_carries_the_run_summarys_two_plane_peaks() {
    let tmp = TempDir::new("two-plane-batch");
    let d = |s: &str| tmp.path().join(s);
    let profiles = [WYOMING, SONDE];
    let flight = ["--wind-mode", "vector", "--ramp-below", "100"];
    let batch = |out: &Path, extra: &[&str]| {
        let mut args = vec!["batch"];
        args.extend(profiles);
        args.extend(flight);
        args.extend(["--stats", "--jobs", "1", "--out", out.to_str().unwrap()]);
        args.extend(extra);
        ok(lvwind(&args), "batch --wind-mode vector")
    };
    let printed = batch(&d("single"), &[]);
    let rows = csv_rows(&d("single/batch.csv"));
    assert_eq!(rows.len(), 2, "{rows:?}");
    // the oracle: `lvwind run` of the same profile with the same options, alone
    for profile in profiles {
        let s = run_summary(profile, &flight, &d("run"));
        let tp = &s["two_plane"];
        let row = &rows[profile];
        let cell = |k: &str| -> f64 {
            row[k]
                .parse()
                .unwrap_or_else(|_| panic!("{profile}: {k} = '{}'", row[k]))
        };
        let e = &tp["resultant_envelope_peak"];
        for (column, expected) in [
            (
                "peak_bending_moment_n_m",
                &s["peak_bending_moment_n_m"]["value"],
            ),
            (
                "peak_yaw_bending_moment_n_m",
                &tp["peak_yaw_bending_moment_n_m"]["value"],
            ),
            (
                "peak_yaw_bending_moment_time_s",
                &tp["peak_yaw_bending_moment_n_m"]["time_s"],
            ),
            (
                "peak_resultant_moment_n_m",
                &tp["peak_resultant_moment_n_m"]["value"],
            ),
            (
                "peak_resultant_moment_time_s",
                &tp["peak_resultant_moment_n_m"]["time_s"],
            ),
            (
                "peak_resultant_direction_deg",
                &tp["peak_resultant_direction_deg"],
            ),
            ("resultant_envelope_peak_n_m", &e["moment_n_m"]),
            ("resultant_envelope_station_m", &e["station_m"]),
            ("resultant_envelope_time_s", &e["time_s"]),
            ("resultant_envelope_direction_deg", &e["direction_deg"]),
            (
                "peak_alpha_total_both_planes_rad",
                &tp["peak_total_angle_of_attack_rad"]["value"],
            ),
            (
                "peak_q_alpha_total_pa_rad",
                &tp["peak_q_alpha_total_pa_rad"]["value"],
            ),
            ("peak_sideslip_rad", &tp["peak_sideslip_rad"]["value"]),
        ] {
            let want = num(expected, column);
            assert!(
                same(cell(column), want),
                "{profile}: batch.csv {column} = {} vs run's summary.json {want}",
                cell(column)
            );
        }
        // both planes are loaded by these winds, and the resultant is at least either plane
        let (mp, my, mr) = (
            cell("peak_bending_moment_n_m").abs(),
            cell("peak_yaw_bending_moment_n_m").abs(),
            cell("peak_resultant_moment_n_m"),
        );
        assert!(
            my > 1e4 && mr >= mp.max(my) - 1e-6,
            "{profile}: {mp} {my} {mr}"
        );
        assert!(
            cell("resultant_envelope_peak_n_m") >= mr - 1e-6,
            "{profile}: the envelope along the body is at least the station's"
        );
        // batch.json holds the same figures
        let json = parse_json(
            &std::fs::read_to_string(d("single/batch.json")).unwrap(),
            "batch.json",
        );
        assert_eq!(json["two_plane"], true);
        let j = json["rows"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["profile"] == profile)
            .unwrap();
        assert!(same(
            cell("peak_resultant_moment_n_m"),
            num(&j["two_plane"]["peak_resultant_moment_n_m"], "json")
        ));
    }
    // the statistics cover the resultant as the pitch moment: its maximum is the larger
    // row's, named by its profile, with the 3-sigma point and its bound
    let stats = parse_json(
        &std::fs::read_to_string(d("single/stats.json")).unwrap(),
        "stats.json",
    );
    let q = |key: &str| {
        stats["quantities"]
            .as_array()
            .unwrap()
            .iter()
            .find(|q| q["quantity"] == key)
            .unwrap_or_else(|| panic!("stats.json has no {key}"))
            .clone()
    };
    let r = q("peak_resultant_moment_n_m");
    let (largest, by) = rows
        .iter()
        .map(|(p, row)| (row["peak_resultant_moment_n_m"].parse::<f64>().unwrap(), p))
        .fold(
            (0.0, ""),
            |a, (v, p)| {
                if v > a.0 {
                    (v, p.as_str())
                } else {
                    a
                }
            },
        );
    assert!(
        same(largest, num(&r["max"], "max")),
        "{largest} {}",
        r["max"]
    );
    assert_eq!(r["max_profile"], by);
    assert_eq!(r["flights"], 2);
    assert!(r["p99865"].is_number() && r["flights_needed_for_bound"].is_number());
    for key in [
        "resultant_envelope_peak_n_m",
        "peak_yaw_bending_moment_n_m",
        "peak_q_alpha_total_pa_rad",
        "peak_alpha_total_both_planes_rad",
        "peak_sideslip_rad",
    ] {
        assert_eq!(q(key)["flights"], 2, "{key}");
    }
    for says in [
        "flown in both planes (the vector wind)",
        "resultant moment at the station",
        "yaw bending moment at the station",
        "max q-alpha on the total angle",
    ] {
        assert!(printed.contains(says), "{says}:\n{printed}");
    }
    // the shards of a two-plane batch merge into the single run, byte for byte
    for i in 0..2 {
        let s = format!("{i}/2");
        batch(&d(&format!("shard-{i}")), &["--shard", &s]);
    }
    let dir = |s: &str| d(s).to_str().unwrap().to_string();
    ok(
        lvwind([
            "batch",
            "merge",
            &dir("shard-1"),
            &dir("shard-0"),
            "--stats",
            "--out",
            &dir("merged"),
        ]),
        "merge",
    );
    for f in ["batch.csv", "batch.json", "stats.txt", "stats.json"] {
        assert!(
            std::fs::read(d("single").join(f)).unwrap()
                == std::fs::read(d("merged").join(f)).unwrap(),
            "{f} differs between the single run and the merge"
        );
    }
    // a pitch-plane shard does not merge with a two-plane one
    let mut args = vec!["batch"];
    args.extend(profiles);
    args.extend(["--ramp-below", "100", "--shard", "1/2", "--jobs", "1"]);
    args.extend(["--wind-mode", "azimuth"]);
    let pitch = dir("pitch-1");
    args.extend(["--out", pitch.as_str()]);
    ok(lvwind(&args), "pitch shard");
    let csv_text = std::fs::read_to_string(d("pitch-1/batch.csv")).unwrap();
    assert!(!csv_text.contains("resultant"), "{csv_text}");
    let run = lvwind([
        "batch",
        "merge",
        &dir("shard-0"),
        &pitch,
        "--out",
        &dir("m2"),
    ]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    assert!(one_line_error(&run, "merge").contains("not flown alike"));
}

#[test]
fn a_vector_case_shows_its_yaw_and_resultant_peaks_beside_the_pitch_peak() {
    let tmp = TempDir::new("two-plane-compare");
    let d = |s: &str| tmp.path().join(s);
    let profile = format!("profile={WYOMING}");
    // the comparison is flown in the pitch plane; one case names the vector wind itself
    let cmp = d("cmp");
    let printed = ok(
        lvwind_in(
            root(),
            [
                "compare",
                "--case",
                &format!("pitch:{profile},wind-mode=azimuth"),
                "--case",
                &format!("both:{profile},wind-mode=vector"),
                "--out",
                cmp.to_str().unwrap(),
            ],
        ),
        "compare",
    );
    let one = run_summary(WYOMING, &["--wind-mode", "vector"], &d("run"));
    let json = parse_json(
        &std::fs::read_to_string(cmp.join("compare.json")).unwrap(),
        "compare.json",
    );
    let cases = json["cases"].as_array().unwrap();
    assert!(cases[0].get("two_plane").is_none(), "{}", cases[0]);
    let tp = &cases[1]["two_plane"];
    let want = &one["two_plane"];
    for (got, expected) in [
        (
            &cases[1]["peak_bending_moment_n_m"][0],
            &one["peak_bending_moment_n_m"]["value"],
        ),
        (
            &tp["peak_yaw_bending_moment_n_m"],
            &want["peak_yaw_bending_moment_n_m"]["value"],
        ),
        (
            &tp["peak_resultant_moment_n_m"],
            &want["peak_resultant_moment_n_m"]["value"],
        ),
        (
            &tp["peak_resultant_direction_deg"],
            &want["peak_resultant_direction_deg"],
        ),
        (
            &tp["resultant_envelope_peak_n_m"],
            &want["resultant_envelope_peak"]["moment_n_m"],
        ),
        (
            &tp["peak_sideslip_rad"],
            &want["peak_sideslip_rad"]["value"],
        ),
        (
            &tp["peak_yaw_gimbal_rad"],
            &want["peak_yaw_gimbal_rad"]["value"],
        ),
    ] {
        assert!(
            same(num(got, "compare"), num(expected, "run")),
            "{got} vs {expected}"
        );
    }
    assert_eq!(num(&tp["azimuth_deg"], "azimuth"), 90.0);
    // the table shows the vector case's yaw and resultant beside its pitch peak
    let block = printed
        .split("both planes (the vector wind")
        .nth(1)
        .unwrap_or_else(|| panic!("no two-plane block:\n{printed}"));
    let line = block
        .lines()
        .find(|l| l.starts_with("both "))
        .unwrap_or_else(|| panic!("no line of the case:\n{printed}"));
    let grouped = |x: f64| lvwind::units::grouped(x, 0);
    for v in [
        num(&one["peak_bending_moment_n_m"]["value"], "pitch"),
        num(&want["peak_yaw_bending_moment_n_m"]["value"], "yaw"),
        num(&want["peak_resultant_moment_n_m"]["value"], "resultant"),
    ] {
        assert!(line.contains(&grouped(v)), "{} not in {line}", grouped(v));
    }
    assert!(
        !block.lines().any(|l| l.starts_with("pitch ")),
        "the pitch case has no two-plane line:\n{block}"
    );
    // the recording: the yaw moment and the resultant of the vector case, sample for sample
    // the run's time series; none for the pitch case
    let rec = decode(&cmp.join("compare.rrd"));
    let series = csv(&d("run").join("timeseries.csv"));
    for (key, column) in [
        ("yaw_bending_moment", "yaw_bending_moment_n_m"),
        ("resultant_moment", "resultant_bending_moment_n_m"),
    ] {
        let got = rec.scalars(&lvwind::record::compare::series_path("both", key));
        assert_eq!(got.len(), series[column].len(), "{key}: rows");
        for (t, v) in series["time_s"].iter().zip(&series[column]) {
            let (t, v) = (t.unwrap(), v.unwrap());
            let g = got[&nanos(t)];
            assert!(
                (g - v).abs() <= 1e-9 * v.abs().max(1.0),
                "{key}: {g} vs {v}"
            );
        }
        assert!(rec
            .scalars(&lvwind::record::compare::series_path("pitch", key))
            .is_empty());
    }
    // an azimuth for a case flown with the magnitude is refused before anything is flown
    let bad = d("bad");
    let run = lvwind([
        "compare",
        "--case",
        "a:azimuth=30",
        "--case",
        "b:calm",
        "--wind-mode",
        "magnitude",
        "--out",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    assert!(one_line_error(&run, "azimuth").contains("azimuth= needs"));
    assert!(!bad.exists());
}
