//! Calibration to the seed paper: the figures the model was tuned to or is compared with,
//! each within its stated band (docs/verification.md, "Calibration"): the trajectory
//! through trail E, and the profiles' maximum shear and RMS differences of Table I.

use crate::common::{compare_args, lvwind, num, ok, parse_json, shear_rows, shipped, trail};
use lvwind::flight::{fly, FlightOptions};
use lvwind::vehicle::Vehicle;
use std::ffi::OsStr;

/// One international foot, m.
const FT: f64 = 0.3048;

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

#[test]
fn trail_e_trajectory_matches_the_seed_paper() {
    // Figure 6 and the text of the seed paper, within 10 %: about 1,000 ft at 15 s, Mach 1
    // near 61 s, peak q about 740 psf near 78 s, about 54,000 ft at 85 s; and a peak gimbal
    // angle of a few degrees (the paper: 3 deg). These were calibration targets (the engine
    // and kick were sized to them), so the test is also a regression check: each figure is
    // pinned within 5 % of the value measured after the P-delta change (times within 1 s).
    use lvwind::units::{FT, PSF};
    let v = Vehicle::default_booster();
    let f = fly(&v, Some(&trail("trail-e.csv")), &FlightOptions::default()).unwrap();
    let s = lvwind::analysis::summarize(&f, None, None);
    let within = |got: f64, want: f64, what: &str| {
        assert!(
            (got / want - 1.0).abs() <= 0.10,
            "{what}: {got:.1} against the paper's {want}"
        )
    };
    let pinned = |got: f64, want: f64, tol: f64, what: &str| {
        assert!(
            (got - want).abs() <= tol,
            "{what}: {got:.3} drifted from the pinned {want} (tolerance {tol})"
        )
    };
    let alt15 = s.altitude_at_15_s_m.unwrap() / FT;
    let mach1 = s.mach_one_time_s.unwrap();
    let q = s.peak_dynamic_pressure_pa.value / PSF;
    let tq = s.peak_dynamic_pressure_pa.time_s;
    let alt85 = s.altitude_at_85_s_m.unwrap() / FT;
    let gimbal = s.peak_gimbal_rad.value.abs().to_degrees();
    let bm = s.peak_bending_moment_n_m.value.abs() / lvwind::units::FT_LBF;
    eprintln!(
        "trail E: {alt15:.0} ft at 15 s, Mach 1 at {mach1:.2} s, {q:.1} psf at {tq:.2} s, {alt85:.0} ft at 85 s, gimbal {gimbal:.3} deg, {bm:.0} ft-lb"
    );
    within(alt15, 1_000.0, "altitude at 15 s (ft)");
    within(mach1, 61.0, "Mach 1 (s)");
    within(q, 740.0, "peak q (psf)");
    within(tq, 78.0, "time of peak q (s)");
    within(alt85, 54_000.0, "altitude at 85 s (ft)");
    assert!((1.0..=6.0).contains(&gimbal), "peak gimbal {gimbal:.2} deg");
    // regression pins (values of 2026-12-15, after the P-delta change)
    pinned(alt15, 1_032.0, 0.05 * 1_032.0, "altitude at 15 s (ft)");
    pinned(mach1, 60.1, 1.0, "Mach 1 (s)");
    pinned(q, 742.0, 0.05 * 742.0, "peak q (psf)");
    pinned(tq, 75.7, 1.0, "time of peak q (s)");
    pinned(alt85, 52_420.0, 0.05 * 52_420.0, "altitude at 85 s (ft)");
    pinned(gimbal, 1.72, 0.05 * 1.72, "peak gimbal (deg)");
    pinned(
        bm,
        362_986.0,
        0.05 * 362_986.0,
        "peak bending moment (ft-lb)",
    );
}
