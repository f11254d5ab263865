//! `lvwind compare` and `lvwind demo`: each demo's lesson checked against the physics it
//! claims (measured on its own flights, not against stored output), a two-case comparison
//! read back equal to the single-case runs, and bad cases refused with one line.

use crate::common::rrd::{cli_or_skip, csv, decode, nanos};
use crate::common::{lvwind, ok, one_line_error, TempDir};
use lvwind::flight::FlightOptions;
use lvwind::study::{run_demo, DemoRun};
use std::process::Command;

fn demo(name: &str) -> DemoRun {
    run_demo(name, &FlightOptions::default()).unwrap()
}

fn figure(run: &DemoRun, name: &str) -> f64 {
    run.figure(name)
        .unwrap_or_else(|| panic!("{}: no figure '{name}': {:?}", run.demo.name, run.figures))
}

#[test]
fn the_resonant_wind_drives_the_first_mode_far_more_than_the_detuned_one() {
    let run = demo("resonance");
    let (r, d, s) = (
        figure(&run, "oscillating station moment, resonant"),
        figure(&run, "oscillating station moment, detuned"),
        figure(&run, "oscillating station moment, smooth"),
    );
    assert!(r >= 2.0 * d, "resonant {r} N m, detuned {d} N m");
    assert!(r >= 10.0 * s, "resonant {r} N m, smooth {s} N m");
    // the tuning: the encounter frequency is the first mode's near max q, about 2.4 Hz,
    // and the vehicle meets the resonant sinusoid at an altitude wavelength near 500 ft
    let f1 = figure(&run, "first bending frequency at max q");
    assert!((2.2..2.6).contains(&f1), "f1 {f1} Hz");
    // q1 itself rings: its oscillation about its running mean over one mode-1 period is
    // larger for the resonant wind (its whole-flight peak is the static deflection's)
    let ring = |label: &str| {
        lvwind::study::oscillation_about_running_mean(
            &run.flight(label).unwrap().samples,
            |s| s.modal_m[0],
            1.0 / f1,
            run.lesson.focus_s.unwrap(),
        )
    };
    assert!(
        ring("resonant") > 2.0 * ring("detuned"),
        "{} {}",
        ring("resonant"),
        ring("detuned")
    );
}

#[test]
fn mode_one_grows_with_the_gyros_at_16_m_and_decays_at_the_shipped_station() {
    let run = demo("sensor-station");
    let shipped = figure(&run, "shipped: growth of q1");
    let moved = figure(&run, "gyros-16m: growth of q1");
    assert!(shipped < 0.5, "shipped growth {shipped}");
    assert!(moved > 10.0, "16 m growth {moved}");
    // the gust excites both alike: the difference is the feedback, not the input
    let (a, b) = (
        figure(&run, "shipped: peak |q1| in the 5 s after the gust"),
        figure(&run, "gyros-16m: peak |q1| in the 5 s after the gust"),
    );
    assert!((a / b - 1.0).abs() < 0.5, "{a} {b}");
}

#[test]
fn the_slosh_tuned_gust_moves_the_slosh_masses_three_times_as_much() {
    let run = demo("slosh");
    let ratio = figure(&run, "tuned / detuned");
    assert!(ratio >= 3.0, "tuned/detuned {ratio}");
    // Abramson's frequency under thrust: f = sqrt(xi1 a_x / R tanh(xi1 h / R)) / 2 pi is
    // within the range of this booster's tanks at a few g
    let f = figure(&run, "slosh frequency at the gust");
    assert!((0.5..1.2).contains(&f), "{f} Hz");
    // with the slosh frozen its coordinates stay zero
    let frozen = run.flight("tuned-frozen").unwrap();
    assert_eq!(frozen.slosh, 0);
}

#[test]
fn trails_a_b_and_c_differ_in_peak_moment_by_the_readme_s_three_and_a_half_percent() {
    let run = demo("repeatability");
    let spread = figure(&run, "largest difference / largest peak");
    // docs/guide/teaching.md: the largest difference is 3.5 % of the largest peak (pinned
    // within half a point so that a drift is seen)
    assert!((spread - 0.035).abs() < 0.005, "spread {spread}");
}

#[test]
fn the_shear_layer_demo_peaks_at_the_layer_crossing() {
    let run = demo("shear-layer");
    let (lo, hi) = run.lesson.focus_s.unwrap();
    let flexible = run.flight("flexible").unwrap();
    let peak = flexible
        .samples
        .iter()
        .max_by(|a, b| {
            a.bending_moment_n_m
                .abs()
                .total_cmp(&b.bending_moment_n_m.abs())
        })
        .unwrap();
    assert!(
        peak.time_s > lo && peak.time_s < hi,
        "{} not in {lo}..{hi}",
        peak.time_s
    );
    // at the layer, 22,000 to 27,000 ft (6.7 to 8.2 km)
    assert!(
        (6_000.0..9_000.0).contains(&peak.altitude_m),
        "{}",
        peak.altitude_m
    );
    // the static aeroelastic factor of this booster is about 1.10 (docs/verification.md);
    // the dynamic amplification of a smooth layer stays near 1
    let sf = figure(&run, "static aeroelastic factor");
    let da = figure(&run, "dynamic amplification");
    assert!((1.05..1.15).contains(&sf), "static factor {sf}");
    assert!((0.97..1.05).contains(&da), "dynamic amplification {da}");
    // static-elastic x dynamic = flexible / rigid, from the three peaks
    let p = |n: &str| figure(&run, &format!("peak station moment, {n}")).abs();
    assert!((sf * da - p("flexible") / p("rigid")).abs() < 1e-12);
}

#[test]
fn the_directional_shear_loads_the_yaw_plane_and_leaves_the_pitch_plane_quiet() {
    use lvwind::study::{DIRECTIONAL_SHEAR_LAYER_M, DIRECTIONAL_SHEAR_SPEED_M_S};
    let run = demo("directional-shear");
    let v = DIRECTIONAL_SHEAR_SPEED_M_S;
    // the wind the straddling flight met: its crosswind reverses by sqrt(2) V across the
    // layer, its downrange wind is the same above as below (the turn straddles the azimuth)
    let dc = figure(&run, "straddling: crosswind change across the layer");
    let dd = figure(&run, "straddling: downrange wind change across the layer");
    assert!(
        (dc - 2f64.sqrt() * v).abs() < 0.01 * v,
        "crosswind change {dc}"
    );
    assert!(dd.abs() < 0.01 * v, "downrange change {dd}");
    // the figures are the flights' own: the peaks above 9.5 km recomputed here
    let (lo, hi) = DIRECTIONAL_SHEAR_LAYER_M;
    let above = |label: &str, f: fn(&lvwind::flight::Sample) -> f64| {
        let t = run.flight(label).unwrap();
        t.samples
            .iter()
            .filter(|s| s.altitude_m >= hi + 0.5 * (hi - lo))
            .map(|s| f(s).abs())
            .fold(0.0, f64::max)
    };
    let pitch = |s: &lvwind::flight::Sample| s.bending_moment_n_m;
    let yaw = |s: &lvwind::flight::Sample| s.yaw.as_ref().unwrap().bending_moment_n_m;
    let (sp, sy) = (
        figure(&run, "straddling: peak pitch moment above the layer"),
        figure(&run, "straddling: peak yaw moment above the layer"),
    );
    assert_eq!(sp.abs(), above("straddling", pitch));
    assert_eq!(sy.abs(), above("straddling", yaw));
    // the pitch plane quiet, the yaw plane loaded: ten times the pitch plane's at least
    assert!(sy.abs() >= 10.0 * sp.abs(), "yaw {sy} N m, pitch {sp} N m");
    let ratio = figure(&run, "straddling: yaw / pitch above the layer");
    assert!((ratio - sy.abs() / sp.abs()).abs() < 1e-12 * ratio);
    // and loaded as the pitch plane would be by the same wind history: the yaw plane is the
    // pitch plane turned 90 deg, so a flight in the pitch plane alone along the straddling
    // flight's crosswind axis (azimuth 45 - 90 = -45 deg: its tailwind is that flight's
    // crosswind) is the oracle, but for one difference of geometry: a horizontal crosswind
    // is normal to the body whatever its climb, a horizontal tailwind only by its part
    // sin(gamma) normal to a body climbing at gamma, so the yaw plane carries 1/sin(gamma)
    // times the pitch plane's moment
    let mut o = FlightOptions::default();
    o.model.wind_mode = lvwind::wind::WindMode::Azimuth { azimuth_deg: -45.0 };
    let p = lvwind::study::directional_shear_profile().unwrap();
    let alone =
        lvwind::flight::fly(&lvwind::vehicle::Vehicle::default_booster(), Some(&p), &o).unwrap();
    let peak = alone
        .samples
        .iter()
        .enumerate()
        .filter(|(_, s)| s.altitude_m >= hi + 0.5 * (hi - lo))
        .max_by(|a, b| {
            a.1.bending_moment_n_m
                .abs()
                .total_cmp(&b.1.bending_moment_n_m.abs())
        })
        .unwrap();
    let oracle = peak.1.bending_moment_n_m.abs();
    let (a, b) = (&alone.samples[peak.0 - 5], &alone.samples[peak.0 + 5]);
    let gamma = (b.altitude_m - a.altitude_m).atan2(b.downrange_m - a.downrange_m);
    let r = sy.abs() / (oracle / gamma.sin());
    eprintln!(
        "directional shear above the layer: straddling yaw {sy:.0} N m, pitch {sp:.0} N m; the \
         pitch plane alone along its crosswind axis {oracle:.0} N m at a climb of {:.1} deg \
         (yaw / (that / sin gamma) {r:.3})",
        gamma.to_degrees()
    );
    assert!(
        (r - 1.0).abs() < 0.05,
        "yaw {sy} N m vs the pitch plane's {oracle} N m / sin {:.1} deg for the same wind",
        gamma.to_degrees()
    );
    // the resultant points into the yaw plane (+-90 deg from the pitch plane)
    let dir = figure(&run, "straddling: resultant direction at the yaw peak");
    assert!((dir.abs() - 90.0).abs() < 10.0, "direction {dir} deg");
    // turning from downrange to the crosswind loads both planes: the resultant between them
    let (dp, dy, dr) = (
        figure(&run, "from-downrange: peak pitch moment above the layer").abs(),
        figure(&run, "from-downrange: peak yaw moment above the layer").abs(),
        figure(
            &run,
            "from-downrange: peak resultant moment above the layer",
        ),
    );
    assert!(dp > 0.3 * dr && dy > 0.3 * dr, "{dp} {dy} {dr}");
    let dd = figure(&run, "from-downrange: resultant direction at its peak");
    let off_axis = (dd.abs() % 90.0).min(90.0 - dd.abs() % 90.0);
    assert!(off_axis > 15.0, "direction {dd} deg");
    // the seed paper's reduction, the speed as the tailwind, sees no layer: constant speed
    let m = figure(&run, "magnitude: peak moment above the layer").abs();
    assert!(m < 0.1 * sy.abs(), "magnitude {m} N m, yaw {sy} N m");
    // the lesson states the measured figures
    let text = &run.lesson.markdown;
    for says in [
        format!("{ratio:.0} times"),
        format!("{:.0} N m", sy),
        format!("{:.0} N m", sp),
    ] {
        assert!(text.contains(&says), "{says} not in the lesson:\n{text}");
    }
}

#[test]
fn demo_list_names_every_demo_and_unknown_names_are_refused() {
    let out = ok(lvwind(["demo", "--list"]), "demo --list");
    for d in lvwind::study::DEMOS {
        assert!(out.contains(d.name), "{out}");
    }
    let tmp = TempDir::new("demo-unknown");
    let run = lvwind(["demo", "wibble", "--out", tmp.path().to_str().unwrap()]);
    assert_eq!(run.code, Some(2));
    let e = one_line_error(&run, "unknown demo");
    assert!(
        e.contains("unknown demo 'wibble'") && e.contains("resonance"),
        "{e}"
    );
    assert!(tmp.entries().is_empty(), "{:?}", tmp.entries());
}

#[test]
fn bad_cases_give_one_line_and_leave_nothing() {
    let tmp = TempDir::new("compare-bad");
    let out = tmp.path().to_str().unwrap().to_string();
    for (case, code, says) in [
        ("a:set.control.no_such_key=1", 2, "no such key"),
        (
            "a:set.control.attitude_sensor_station_m=far",
            2,
            "not a TOML value",
        ),
        (
            "a:set.control.attitude_sensor_station_m=\"x\"",
            2,
            "holds a float",
        ),
        (
            "a:set.control.attitude_sensor_station_m=-5",
            2,
            "attitude_sensor_station_m",
        ),
        ("a:profile=/no/such/file.csv", 2, "/no/such/file.csv"),
        ("a:wibble", 2, "unknown item"),
        ("a b:calm", 2, "label"),
        // flies, then fails: the structure shaken apart by a wind a hundred times trail C's
        ("a:wind-scale=10,set.control.rate_gain_s=0.0", 1, "case a"),
    ] {
        let run = lvwind(["compare", "--case", case, "--case", "b:calm", "--out", &out]);
        if code == 1 && run.code == Some(0) {
            // a vehicle that survives it is not a failure case on this build: say so
            panic!("{case}: expected a flight failure, the flight succeeded");
        }
        assert_eq!(run.code, Some(code), "{case}: {}", run.stderr);
        let e = one_line_error(&run, case);
        assert!(e.contains(says), "{case}: {e}");
        assert!(tmp.entries().is_empty(), "{case}: left {:?}", tmp.entries());
    }
    let run = lvwind([
        "compare", "--case", "a:calm", "--case", "a:calm", "--out", &out,
    ]);
    assert_eq!(run.code, Some(2));
    assert!(one_line_error(&run, "twice").contains("used twice"));
}

#[test]
fn a_two_case_comparison_reads_back_equal_to_the_single_runs() {
    let tmp = TempDir::new("compare-two");
    let dir = tmp.path();
    let d = |s: &str| dir.join(s).to_str().unwrap().to_string();
    let gyro = "set.control.attitude_sensor_station_m=19.5";
    ok(
        lvwind([
            "compare",
            "--case",
            "trail-c",
            "--case",
            &format!("moved:{gyro},no-slosh"),
            "--wind-mode",
            "magnitude",
            "--out",
            &d("cmp"),
        ]),
        "compare",
    );
    // the same two flights alone: the first by `lvwind run`, the second through a vehicle
    // file with that key changed
    ok(
        lvwind([
            "run",
            "--no-record",
            "--no-compare",
            "--wind-mode",
            "magnitude",
            "--out",
            &d("one"),
        ]),
        "run trail C",
    );
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/booster.toml"),
    )
    .unwrap();
    let moved = lvwind::study::apply_overrides(
        &text,
        "booster.toml",
        &[("control.attitude_sensor_station_m".into(), "19.5".into())],
    )
    .unwrap();
    let vfile = tmp.write("moved.toml", moved);
    // the second alone, through the library (`run` has no flag to freeze the slosh alone)
    let v = lvwind::vehicle::Vehicle::load(&vfile).unwrap();
    let mut o = FlightOptions::default();
    o.model.response = lvwind::flight::Response::dynamic(true, false);
    let p = lvwind::wind::shipped_profile(lvwind::wind::DEFAULT_PROFILE)
        .unwrap()
        .unwrap();
    let alone = lvwind::flight::fly(&v, Some(&p), &o).unwrap();

    let rrd = dir.join("cmp").join("compare.rrd");
    let rec = decode(&rrd);
    let one = csv(&dir.join("one").join("timeseries.csv"));
    let check = |label: &str, key: &str, times: &[Option<f64>], values: &[f64]| {
        let got = rec.scalars(&lvwind::record::compare::series_path(label, key));
        assert_eq!(got.len(), values.len(), "{label}/{key}: rows");
        for (t, v) in times.iter().zip(values) {
            let g = got[&nanos(t.unwrap())];
            assert!(
                (g - v).abs() <= 1e-9 * v.abs().max(1.0),
                "{label}/{key}: {g} vs {v}"
            );
        }
    };
    check(
        "trail-c",
        "bending_moment",
        &one["time_s"],
        &one["bending_moment_n_m"]
            .iter()
            .map(|x| x.unwrap())
            .collect::<Vec<_>>(),
    );
    check(
        "trail-c",
        "altitude",
        &one["time_s"],
        &one["altitude_m"]
            .iter()
            .map(|x| x.unwrap())
            .collect::<Vec<_>>(),
    );
    let q1: Vec<f64> = one["modal_q1_m"].iter().map(|x| 1e3 * x.unwrap()).collect();
    check("trail-c", "q1", &one["time_s"], &q1);
    let times: Vec<Option<f64>> = alone.samples.iter().map(|s| Some(s.time_s)).collect();
    let bm: Vec<f64> = alone.samples.iter().map(|s| s.bending_moment_n_m).collect();
    check("moved", "bending_moment", &times, &bm);
    // the frozen slosh is not recorded as a series
    assert!(rec.scalars("cases/moved/plots/xi1").is_empty());
    // both vehicles and the lesson are there; the blueprint overlays the two cases
    let entities = rec.entities();
    for e in [
        "/cases/trail-c/vehicle/centreline",
        "/cases/moved/vehicle/centreline",
        "/lesson",
        "/wind_profiles/moved",
    ] {
        assert!(entities.contains(e), "{e} missing: {entities:?}");
    }
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("cmp").join("compare.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(json["cases"].as_array().unwrap().len(), 2);
    if let Some(cli) = cli_or_skip("a_two_case_comparison_reads_back_equal_to_the_single_runs") {
        let out = Command::new(cli)
            .args(["rrd", "verify"])
            .arg(&rrd)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "rerun rrd verify: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}
