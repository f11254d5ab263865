//! The margins of safety and the launch verdict against oracles (the axial load's balance at
//! both free ends is checked with the bending moment's, in oracles.rs): the margin at the load station computed by hand from
//! timeseries.csv and the thin-shell line-load formulas, the verdict at allowables set to
//! 1.10 and 0.90 of the limiting load, and a persistence increment of zero for a sounding
//! judged against itself.

use crate::common::{self, TempDir};
use lvwind::analysis::{Indicator, INDICATORS};
use lvwind::vehicle::Vehicle;
use std::f64::consts::PI;

/// Column `name` of a CSV header.
fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("timeseries.csv has no column {name}"))
}

/// The margin at the load station by hand from timeseries.csv's moment and axial load there,
/// at three samples, against the file's own column: N_c = P / (2 pi R) + |M| / (pi R^2) and
/// N_t = |M| / (pi R^2) - P / (2 pi R) on the cylinder (R = D / 2), the allowable of the LOX
/// tank section typed from assets/booster.toml, MS = A / (1.4 N) - 1.
#[test]
fn the_margin_at_the_load_station_is_the_hand_computation() {
    let dir = TempDir::new("margins-csv");
    let out = dir.path().join("out");
    let run = common::lvwind_in(
        dir.path(),
        [
            "run",
            "--no-record",
            "--no-compare",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    common::ok(run, "run");
    let text = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let (header, rows) = common::csv_numbers(&text);
    let header = &header[..];
    let (ct, cm, cp, cms) = (
        column(header, "time_s"),
        column(header, "bending_moment_n_m"),
        column(header, "axial_load_n"),
        column(header, "load_station_margin_of_safety"),
    );
    // flown in both planes (the default), the moment judged is the resultant of the two
    // planes' |(M_p, M_y)|
    let cmy = column(header, "yaw_bending_moment_n_m");
    // typed from assets/booster.toml: D = 3.3235 m, the LOX tank (10.2 to 20.0 m) allows
    // 437,591 N/m in compression and in tension, FS 1.4; the load station 11.73 m
    let (r, allow, fs) = (3.3235 / 2.0, 437_591.0, 1.4);
    for want in [30.0, 64.6, 85.0] {
        let row = rows
            .iter()
            .min_by(|a, b| (a[ct] - want).abs().total_cmp(&(b[ct] - want).abs()))
            .unwrap();
        let (m, p) = (row[cm].hypot(row[cmy]), row[cp]);
        let axial = p / (2.0 * PI * r);
        let bending = m.abs() / (PI * r * r);
        let (nc, nt) = (axial + bending, bending - axial);
        let mut hand = allow / (fs * nc) - 1.0;
        if nt > 0.0 {
            hand = hand.min(allow / (fs * nt) - 1.0);
        }
        let file = row[cms];
        eprintln!(
            "t = {:.2} s: M {m:.0} N m, P {p:.0} N, N_c {nc:.0} N/m: MS by hand {hand:.6}, file {file:.6}",
            row[ct]
        );
        assert!(
            (hand - file).abs() <= 1e-9 * (1.0 + hand.abs()),
            "at {} s: {hand} against {file}",
            row[ct]
        );
    }
}

/// assets/booster.toml with every allowable multiplied by `c`, written into `dir`.
fn scaled_booster(dir: &TempDir, c: f64) -> std::path::PathBuf {
    let mut doc: toml::Table = toml::from_str(lvwind::vehicle::DEFAULT_BOOSTER_TOML).unwrap();
    let a = doc["allowables"].as_table_mut().unwrap();
    for key in [
        "compression_line_load_n_m",
        "tension_line_load_n_m",
        "bending_moment_n_m",
    ] {
        if let Some(v) = a.get_mut(key) {
            for x in v.as_array_mut().unwrap() {
                let y = x.as_float().or(x.as_integer().map(|i| i as f64)).unwrap();
                *x = toml::Value::Float(c * y);
            }
        }
    }
    if let Some(q) = a.get_mut("q_alpha_pa_rad") {
        let y = q.as_float().or(q.as_integer().map(|i| i as f64)).unwrap();
        *q = toml::Value::Float(c * y);
    }
    dir.write(
        &format!("booster-x{c}.toml"),
        toml::to_string(&doc).unwrap(),
    )
}

/// The verdict's JSON of `lvwind verdict trail-c` with `extra` arguments, and its exit code.
fn verdict_json(extra: &[&str]) -> (serde_json::Value, Option<i32>) {
    let mut args = vec!["verdict", "trail-c", "--json"];
    args.extend_from_slice(extra);
    let run = common::lvwind(&args);
    let code = run.code;
    assert!(
        matches!(code, Some(0) | Some(3)),
        "lvwind {args:?}: exit {code:?}\n{}",
        run.stderr
    );
    (common::parse_json(&run.stdout, "verdict"), code)
}

/// With the allowables set to 1.10 times (FS x the trail-C load at its limiting station) the
/// verdict is GO with +0.10 at that station and time; at 0.90 times it is NO-GO (exit 3)
/// with -0.10 there. The allowables are scaled by one factor, so that the limiting station
/// and time cannot move.
#[test]
fn the_verdict_at_1_10_and_0_90_of_the_trail_c_load() {
    let (v, code) = verdict_json(&[]);
    assert_eq!(code, Some(0), "trail C is GO with the shipped allowables");
    let lim = &v["limiting"];
    let (load, allowable) = (
        common::num(&lim["load"], "load"),
        common::num(&lim["allowable"], "allowable"),
    );
    let fs = common::num(&v["margins"]["factor_of_safety"], "fs");
    let dir = TempDir::new("verdict-scaled");
    for (k, go, want) in [(1.10, true, 0.10), (0.90, false, -0.10)] {
        let c = k * fs * load / allowable;
        let f = scaled_booster(&dir, c);
        let (w, code) = verdict_json(&["--vehicle", f.to_str().unwrap()]);
        let l = &w["limiting"];
        let ms = common::num(&l["margin_of_safety"], "ms");
        eprintln!(
            "allowables x {c:.6} ({k} FS L): {} MS {ms:+.9} at {} m, {} s",
            l["indicator"], l["station_m"], l["time_s"]
        );
        assert_eq!(w["go"].as_bool(), Some(go));
        assert_eq!(code, Some(if go { 0 } else { 3 }));
        assert!((ms - want).abs() < 1e-6, "{k}: MS {ms}");
        assert_eq!(l["station_m"], lim["station_m"]);
        assert_eq!(l["time_s"], lim["time_s"]);
        assert_eq!(l["indicator"], lim["indicator"]);
    }
}

/// A sounding judged with itself as the earlier one has a persistence increment of zero: its
/// margins are its own.
#[test]
fn a_sounding_judged_against_itself_has_no_persistence_increment() {
    let (v, _) = verdict_json(&["--earlier", "trail-c"]);
    let inc = &v["margins"]["increment"];
    for key in [
        "compression_line_load_n_m",
        "tension_line_load_n_m",
        "bending_moment_n_m",
    ] {
        for x in inc[key].as_array().unwrap() {
            assert_eq!(x.as_f64(), Some(0.0), "{key}");
        }
    }
    assert_eq!(
        v["limiting"]["margin_of_safety"],
        v["without_increment"]["margin_of_safety"]
    );
}

/// The shipped allowables are the ones `--design-allowables` designs to the 1-percent design
/// wind, as assets/booster.toml says; every shipped profile is GO and the design wind 1.3
/// times stronger is NO-GO.
#[test]
fn the_shipped_allowables_are_designed_to_the_design_wind() {
    let run = common::lvwind(["verdict", "design-1pct", "--design-allowables"]);
    let text = common::ok(run, "design");
    let designed: toml::Table = toml::from_str(&text).expect("TOML");
    let shipped: toml::Table = toml::from_str(lvwind::vehicle::DEFAULT_BOOSTER_TOML).unwrap();
    assert_eq!(designed["allowables"], shipped["allowables"]);
    for p in [
        "design-1pct",
        "trail-a",
        "trail-b",
        "trail-c",
        "trail-d",
        "trail-e",
        "trail-f",
        "trail-g",
    ] {
        let run = common::lvwind(["verdict", p]);
        assert_eq!(run.code, Some(0), "{p}: {}{}", run.stdout, run.stderr);
        assert!(run.stdout.contains("verdict: GO"), "{p}");
    }
    let run = common::lvwind(["verdict", "design-1pct", "--wind-scale", "1.3"]);
    assert_eq!(run.code, Some(3), "{}{}", run.stdout, run.stderr);
    assert!(run.stdout.contains("verdict: NO-GO"));
}

/// Every indicator has its words and key, and the q-alpha margin is judged with the factor of
/// safety like the rest: at trail C's largest q-alpha, MS = A / (FS q alpha) - 1.
#[test]
fn the_q_alpha_margin_is_the_definition() {
    assert_eq!(INDICATORS.len(), 4);
    let v = Vehicle::default_booster();
    let a = v.allowables.as_ref().expect("shipped allowables");
    let study = lvwind::study::study(
        &v,
        Some(&common::trail("trail-c.csv")),
        &lvwind::study::StudyOptions::new(lvwind::flight::FlightOptions::default(), false),
    )
    .unwrap();
    let m = study.summary.structural_margins.as_ref().unwrap();
    let q = m
        .by_indicator
        .iter()
        .find(|p| p.indicator == Indicator::QAlpha)
        .unwrap();
    let peak = study.summary.peak_q_alpha_pa_rad.value.abs();
    let want = a.q_alpha_pa_rad.unwrap() / (a.factor_of_safety * peak) - 1.0;
    assert!(
        (q.margin_of_safety - want).abs() < 1e-12,
        "{} against {want}",
        q.margin_of_safety
    );
    assert!((q.time_s - study.summary.peak_q_alpha_pa_rad.time_s).abs() < 1e-12);
}

/// The simpler form, an allowable bending moment alone: set to c times trail C's envelope
/// peak |M| (summary.json's `envelope_peak_n_m`, found by the summary from the samples), one
/// section, the smallest margin is c / FS - 1 at the envelope peak's station.
#[test]
fn a_bending_moment_allowable_alone_is_judged_at_the_envelope_peak() {
    let text = lvwind::vehicle::DEFAULT_BOOSTER_TOML;
    let at = text.find("\n[allowables]").unwrap();
    let base = Vehicle::default_booster();
    let o = lvwind::study::StudyOptions::new(lvwind::flight::FlightOptions::default(), false);
    let p = common::trail("trail-c.csv");
    let s = lvwind::study::study(&base, Some(&p), &o).unwrap();
    let (peak, station) = s.summary.envelope_peak_n_m;
    let c = 2.0;
    let section = format!(
        "\n[allowables]\nfactor_of_safety = 1.25\nsection_station_m = [0.0, {}]\nbending_moment_n_m = [{:e}]\n",
        base.length_m,
        c * peak.abs()
    );
    let v = Vehicle::from_toml(&format!("{}{section}", &text[..at]), "moment.toml").unwrap();
    let m = lvwind::study::study(&v, Some(&p), &o).unwrap();
    let least = m.summary.structural_margins.unwrap().minimum.unwrap();
    assert_eq!(least.indicator, Indicator::BendingMoment);
    assert!(
        (least.margin_of_safety - (c / 1.25 - 1.0)).abs() < 1e-12,
        "{least:?}"
    );
    assert_eq!(least.station_m, Some(station));
}
