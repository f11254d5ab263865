//! `lvwind batch --dispersions`: dispersed vehicles drawn by seed, the same rows for any
//! thread count and any sharding, a dispersion of zero width equal to the batch of one
//! vehicle, a planted dependence ranked first with the inert parameters near zero, the
//! flexible-loop gain margin equal to `lvwind stability --calm`'s, and bad input refused.

use crate::common::{error_line, lvwind_in, ok, temp_dir};
use lvwind::study::Dispersions;
use lvwind::vehicle::DEFAULT_BOOSTER_TOML;
use std::path::Path;

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn trail(name: &str) -> String {
    format!("{}/profiles/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// Three parameters of different kinds: a normal, a uniform and a scaled table.
const THREE: &str = r#"
[[parameter]]
key = "structure.damping_ratio.0"
distribution = "normal"
sigma = 0.003

[[parameter]]
key = "control.attitude_sensor_station_m"
distribution = "uniform"
low = 17.0
high = 23.0

[[parameter]]
key = "structure.bending_stiffness_n_m2"
scale = true
distribution = "normal"
sigma = 0.05
"#;

fn batch(d: &Path, extra: &[&str]) {
    let mut args: Vec<String> = Vec::new();
    if extra.first() != Some(&"batch") {
        args.push("batch".into());
    }
    args.extend(extra.iter().map(|s| s.to_string()));
    ok(lvwind_in(d, &args), &args.join(" "));
}

/// The rows of a batch.csv: header and records.
fn csv_rows(p: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(p).unwrap();
    let h = r.headers().unwrap().iter().map(str::to_string).collect();
    let rows = r
        .records()
        .map(|x| x.unwrap().iter().map(str::to_string).collect())
        .collect();
    (h, rows)
}

#[test]
fn dispersed_rows_are_the_same_for_any_threads_and_sharding() {
    let d = temp_dir("dispersed-shards");
    std::fs::write(d.join("three.toml"), THREE).unwrap();
    let (c, e) = (trail("trail-c.csv"), trail("trail-e.csv"));
    let cross = [
        "--dispersions",
        "three.toml",
        "--samples",
        "3",
        "--seed",
        "11",
        "--stats",
    ];
    let with = |out: &str, more: &[&str]| {
        let mut a: Vec<&str> = vec![&c, &e];
        a.extend(cross);
        a.extend(["--out", out]);
        a.extend(more);
        batch(&d, &a);
    };
    with("one", &["--jobs", "1"]);
    with("two", &["--jobs", "2"]);
    for s in ["0/4", "1/4", "2/4", "3/4"] {
        with(&format!("shard{}", &s[..1]), &["--shard", s, "--jobs", "2"]);
    }
    ok(
        lvwind_in(
            &d,
            [
                "batch", "merge", "shard2", "shard0", "shard3", "shard1", "--stats", "--out",
                "merged",
            ],
        ),
        "merge",
    );
    // the rows and their statistics, the sensitivity among them
    for f in ["batch.csv", "batch.json", "stats.txt", "stats.json"] {
        let one = read(&d.join("one").join(f));
        assert_eq!(one, read(&d.join("two").join(f)), "{f}: --jobs 1 vs 2");
        assert_eq!(one, read(&d.join("merged").join(f)), "{f}: merged shards");
    }
    // six rows, profile-major, samples 0..3, each with the values of its sample
    let dispersions =
        Dispersions::parse(THREE, "three.toml", DEFAULT_BOOSTER_TOML, "booster").unwrap();
    let (h, rows) = csv_rows(&d.join("one/batch.csv"));
    let at = |name: &str| h.iter().position(|x| x == name).unwrap();
    assert_eq!(rows.len(), 6);
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r[at("status")], "ok", "{r:?}");
        let j = (i % 3) as u64;
        assert_eq!(r[at("sample")], j.to_string());
        assert!(r[at("profile")].ends_with(if i < 3 { "trail-c.csv" } else { "trail-e.csv" }));
        let v = dispersions.sample(11, j);
        for (k, p) in dispersions.parameters.iter().enumerate() {
            assert_eq!(r[at(&p.key)].parse::<f64>().unwrap(), v[k], "{}", p.key);
        }
    }
    // the same sample flies the same vehicle through both profiles, and the samples differ
    let m = |r: &Vec<String>| r[at("peak_bending_moment_n_m")].clone();
    assert_ne!(m(&rows[0]), m(&rows[1]));
    // the seed is recorded, and a shard of another seed is refused by the merge
    let json: serde_json::Value = serde_json::from_str(&read(&d.join("one/batch.json"))).unwrap();
    assert_eq!(json["dispersion"]["seed"], 11);
    assert_eq!(json["dispersion"]["pairing"], "cross");
    assert_eq!(json["rows"][4]["sample"], 1);
    let mut a: Vec<&str> = vec![&c, &e];
    a.extend([
        "--dispersions",
        "three.toml",
        "--samples",
        "3",
        "--seed",
        "12",
    ]);
    a.extend(["--out", "other", "--shard", "1/4"]);
    batch(&d, &a);
    let r = lvwind_in(
        &d,
        [
            "batch", "merge", "shard0", "other", "shard2", "shard3", "--out", "bad",
        ],
    );
    let m = error_line(&r, "merge of two seeds");
    assert!(m.contains("dispersion seed 12 vs 11"), "{m}");
    assert_eq!(r.code, Some(2));
}

#[test]
fn one_to_one_pairs_sample_j_with_the_jth_profile() {
    let d = temp_dir("dispersed-paired");
    std::fs::write(d.join("three.toml"), THREE).unwrap();
    let (c, e, g) = (
        trail("trail-c.csv"),
        trail("trail-e.csv"),
        trail("trail-g.csv"),
    );
    let base: Vec<&str> = vec!["batch", &g, &c, &e, "--dispersions", "three.toml"];
    let mut a = base.clone();
    a.extend(["--pairing", "one-to-one", "--out", "all"]);
    batch(&d, &a);
    for s in ["0/2", "1/2"] {
        let mut a = base.clone();
        let out = format!("s{}", &s[..1]);
        a.extend(["--pairing", "one-to-one", "--shard", s, "--out", &out]);
        batch(&d, &a);
    }
    ok(
        lvwind_in(&d, ["batch", "merge", "s1", "s0", "--out", "m"]),
        "merge",
    );
    assert_eq!(read(&d.join("all/batch.csv")), read(&d.join("m/batch.csv")));
    let (h, rows) = csv_rows(&d.join("all/batch.csv"));
    let at = |name: &str| h.iter().position(|x| x == name).unwrap();
    let got: Vec<(String, String)> = rows
        .iter()
        .map(|r| {
            let p = &r[at("profile")];
            (p[p.len() - 11..].to_string(), r[at("sample")].clone())
        })
        .collect();
    let want = [
        ("trail-c.csv", "0"),
        ("trail-e.csv", "1"),
        ("trail-g.csv", "2"),
    ];
    assert_eq!(
        got,
        want.map(|(a, b)| (a.to_string(), b.to_string())).to_vec()
    );
    // as many samples as profiles, or an input error
    let mut a = base.clone();
    a.extend(["--pairing", "one-to-one", "--samples", "2", "--out", "x"]);
    let r = lvwind_in(&d, &a);
    let m = error_line(&r, "one-to-one with too few samples");
    assert!(m.contains("3 profiles and 2 samples"), "{m}");
    assert_eq!(r.code, Some(2));
}

#[test]
fn a_dispersion_of_zero_width_reproduces_the_batch_of_one_vehicle() {
    let d = temp_dir("dispersed-zero");
    std::fs::write(
        d.join("zero.toml"),
        r#"
[[parameter]]
key = "structure.damping_ratio.2"
distribution = "normal"
sigma = 0.0

[[parameter]]
key = "aerodynamics.cylinder_normal_force_slope_per_rad"
scale = true
distribution = "uniform"
low = 1.0
high = 1.0

[[parameter]]
key = "propulsion.sea_level_thrust_n"
distribution = "discrete"
values = [1.8812e6]
"#,
    )
    .unwrap();
    let (c, e) = (trail("trail-c.csv"), trail("trail-e.csv"));
    batch(&d, &[&c, &e, "--rigid-compare", "--out", "plain"]);
    batch(
        &d,
        &[
            &c,
            &e,
            "--rigid-compare",
            "--dispersions",
            "zero.toml",
            "--samples",
            "2",
            "--out",
            "zero",
        ],
    );
    let (h0, plain) = csv_rows(&d.join("plain/batch.csv"));
    let (h1, zero) = csv_rows(&d.join("zero/batch.csv"));
    // the batch's columns, the two planes' among them (the default wind mode is vector)
    let out = &lvwind::study::ensemble::output::COLUMNS;
    let n = out.len() + lvwind::study::ensemble::output::TWO_PLANE_COLUMNS.len();
    assert_eq!(h0.len(), n);
    assert_eq!(h0[..], h1[..n]);
    assert_eq!(zero.len(), 4);
    // the sample's index: the last of the pitch plane's columns, before the two planes'
    let sample = out.len() - 1;
    for (i, r) in zero.iter().enumerate() {
        // every column but the sample's index, exactly
        assert_eq!(r[..sample], plain[i / 2][..sample], "row {i}");
        assert_eq!(r[sample + 1..n], plain[i / 2][sample + 1..n], "row {i}");
        assert_eq!(r[sample], (i % 2).to_string());
        assert_eq!(r[n..], ["0.015", "1", "1881200"]);
    }
}

#[test]
fn a_planted_dependence_is_ranked_first_and_the_inert_parameters_near_zero() {
    // the cylinder's normal-force slope drives the peak moment; the factor of safety and
    // the q-alpha allowable cannot change a flight
    let d = temp_dir("dispersed-planted");
    std::fs::write(
        d.join("planted.toml"),
        r#"
[[parameter]]
key = "allowables.factor_of_safety"
distribution = "uniform"
low = 1.25
high = 1.5

[[parameter]]
key = "aerodynamics.cylinder_normal_force_slope_per_rad"
scale = true
distribution = "uniform"
low = 0.7
high = 1.3

[[parameter]]
key = "allowables.q_alpha_pa_rad"
distribution = "normal"
sigma = 500.0
"#,
    )
    .unwrap();
    let e = trail("trail-e.csv");
    batch(
        &d,
        &[
            &e,
            "--dispersions",
            "planted.toml",
            "--samples",
            "60",
            "--seed",
            "5",
            "--stats",
            "--out",
            "p",
        ],
    );
    let s: serde_json::Value = serde_json::from_str(&read(&d.join("p/stats.json"))).unwrap();
    let se = &s["sensitivity"];
    assert_eq!(se["samples"], 60);
    let out = se["outputs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|o| o["output"] == "peak_bending_moment_n_m")
        .unwrap();
    let ranking = out["ranking"].as_array().unwrap();
    assert_eq!(
        ranking[0]["parameter"],
        "aerodynamics.cylinder_normal_force_slope_per_rad"
    );
    let (prcc, rho) = (
        ranking[0]["partial_rank_correlation"].as_f64().unwrap(),
        ranking[0]["rank_correlation"].as_f64().unwrap(),
    );
    assert!(prcc > 0.95 && rho > 0.95, "{prcc} {rho}");
    // the inert ones: within the 95 % noise level of no dependence (0.25 at n = 60)
    let noise = se["partial_noise_level_95"].as_f64().unwrap();
    assert!((noise - 1.96 / (56.0f64 + 1.96 * 1.96).sqrt()).abs() < 1e-12);
    for p in &ranking[1..] {
        let (a, b) = (
            p["partial_rank_correlation"].as_f64().unwrap(),
            p["rank_correlation"].as_f64().unwrap(),
        );
        assert!(a.abs() < noise && b.abs() < noise, "{p}");
    }
    // the margin of safety is another matter: the factor of safety drives it too
    let margin = se["outputs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|o| o["output"] == "minimum_margin_of_safety")
        .unwrap();
    let fs = margin["ranking"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["parameter"] == "allowables.factor_of_safety")
        .unwrap();
    assert!(
        fs["partial_rank_correlation"].as_f64().unwrap() < -0.9,
        "{fs}"
    );
    // the printed table ranks it so, and stats.rrd holds a scatter per output and parameter
    let text = read(&d.join("p/stats.txt"));
    assert!(
        text.contains("1  aerodynamics.cylinder_normal_force_slope_per_rad"),
        "{text}"
    );
    let rec = crate::common::rrd::decode(&d.join("p/stats.rrd"));
    let entities = rec.entities();
    for o in ["peak_bending_moment_n_m", "minimum_margin_of_safety"] {
        for k in [
            "allowables_factor_of_safety",
            "aerodynamics_cylinder_normal_force_slope_per_rad",
        ] {
            let path = format!("/batch/sensitivity/{o}/{k}/points");
            assert!(entities.contains(&path), "{path} not in {entities:?}");
        }
    }
}

#[test]
fn the_flexible_loop_margin_of_a_dispersed_vehicle_is_the_one_stability_reports() {
    let d = temp_dir("dispersed-loop");
    std::fs::write(
        d.join("same.toml"),
        "[[parameter]]\nkey = \"structure.damping_ratio.0\"\ndistribution = \"normal\"\nsigma = 0.0\n",
    )
    .unwrap();
    let e = trail("trail-e.csv");
    batch(
        &d,
        &[
            &e,
            "--dispersions",
            "same.toml",
            "--samples",
            "1",
            "--loop-margins",
            "--out",
            "b",
        ],
    );
    ok(
        lvwind_in(&d, ["stability", "--calm", "--no-record", "--out", "s"]),
        "stability --calm",
    );
    let j: serde_json::Value = serde_json::from_str(&read(&d.join("s/stability.json"))).unwrap();
    let smallest = j["times"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|t| t["flexible_loop"]["upper_gain_margin_db"].as_f64())
        .fold(f64::INFINITY, f64::min);
    let (h, rows) = csv_rows(&d.join("b/batch.csv"));
    let at = h
        .iter()
        .position(|x| x == "flexible_loop_gain_margin_db")
        .unwrap();
    let got: f64 = rows[0][at].parse().unwrap();
    assert!((got - smallest).abs() < 1e-9, "{got} vs {smallest}");
    // the shipped booster's +2.3 dB at lift-off
    assert!((got - 2.28).abs() < 0.01, "{got}");
}

#[test]
fn bad_dispersion_input_is_refused_before_any_flight() {
    let d = temp_dir("dispersed-bad");
    let e = trail("trail-e.csv");
    std::fs::write(
        d.join("bad.toml"),
        "[[parameter]]\nkey = \"structure.damping_ratio.0\"\ndistribution = \"normal\"\nsigma = 0.001\n\n[[parameter]]\nkey = \"control.no_such_gain\"\ndistribution = \"uniform\"\nlow = 1.0\nhigh = 2.0\n",
    )
    .unwrap();
    let r = lvwind_in(
        &d,
        [
            &e,
            "--dispersions",
            "bad.toml",
            "--samples",
            "2",
            "--out",
            "o",
        ]
        .iter()
        .fold(vec!["batch".to_string()], |mut v, s| {
            v.push(s.to_string());
            v
        }),
    );
    let m = error_line(&r, "an unknown key");
    assert!(
        m.contains("bad.toml:6") && m.contains("control.no_such_gain") && m.contains("no such key"),
        "{m}"
    );
    assert_eq!(r.code, Some(2));
    assert!(!d.join("o").exists(), "nothing written");
    // a scale on a whole array needs `scale = true`; cross needs --samples
    std::fs::write(
        d.join("array.toml"),
        "[[parameter]]\nkey = \"structure.damping_ratio\"\ndistribution = \"normal\"\nsigma = 0.001\n",
    )
    .unwrap();
    std::fs::write(d.join("three.toml"), THREE).unwrap();
    for (file, more, want) in [
        ("array.toml", "--samples=2", "scale = true"),
        (
            "three.toml",
            "--seed=3",
            "give the number of dispersed vehicles",
        ),
        ("missing.toml", "--samples=2", "missing.toml: cannot read"),
        (
            "three.toml",
            "--samples=0",
            "give 1 to 1000000 dispersed vehicles",
        ),
        (
            "three.toml",
            "--samples=2000000",
            "give 1 to 1000000 dispersed vehicles",
        ),
    ] {
        let r = lvwind_in(&d, ["batch", &e, "--dispersions", file, more, "--out", "o"]);
        let m = error_line(&r, file);
        assert!(m.contains(want), "{m}");
        assert_eq!(r.code, Some(2));
    }
    // --samples without --dispersions is a usage error
    let r = lvwind_in(&d, ["batch", &e, "--samples", "3", "--out", "o"]);
    assert_eq!(r.code, Some(2));
}

/// The marker of the README's block quoted from the sensitivity through trail E.
const TRAIL_E_MARKER: &str = "<!-- quoted from stats.txt of lvwind batch trail-e --dispersions assets/dispersions.toml --samples 200 --rigid-compare --loop-margins --stats; tests/cli/dispersions.rs checks it -->";
/// The marker of the README's block quoted from the sensitivity through winter winds.
const WINTER_MARKER: &str = "<!-- quoted from stats.txt of lvwind synth --count 200 and lvwind batch --dispersions assets/dispersions.toml --pairing one-to-one --stats; tests/cli/dispersions.rs checks it -->";

/// The lines of the fenced block after `marker` in `text`.
fn quoted_block(text: &str, marker: &str) -> Vec<String> {
    let at = text
        .find(marker)
        .unwrap_or_else(|| panic!("README.md lacks {marker}"));
    let rest = &text[at + marker.len()..];
    let start = rest
        .find("```text\n")
        .expect("a fenced block after the marker")
        + 8;
    let end = rest[start..].find("```").expect("its end") + start;
    rest[start..end].lines().map(str::to_string).collect()
}

/// Whether each part of `quoted` between its `...` lines appears as consecutive lines of
/// `printed`, in order.
fn quoted_in_order(quoted: &[String], printed: &str) -> bool {
    let lines: Vec<&str> = printed.lines().collect();
    let mut from = 0;
    for part in quoted
        .split(|l| l.trim() == "...")
        .filter(|p| !p.is_empty())
    {
        let found = (from..lines.len().saturating_sub(part.len() - 1))
            .find(|&i| part.iter().zip(&lines[i..]).all(|(q, p)| q == p));
        match found {
            Some(i) => from = i + part.len(),
            None => return false,
        }
    }
    true
}

#[test]
fn the_readmes_sensitivity_rankings_are_what_the_batches_print() {
    let readme = read(&Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md"));
    let file = format!("{}/assets/dispersions.toml", env!("CARGO_MANIFEST_DIR"));
    let d = temp_dir("dispersed-readme");
    batch(
        &d,
        &[
            "trail-e",
            "--dispersions",
            &file,
            "--samples",
            "200",
            "--rigid-compare",
            "--loop-margins",
            "--stats",
            "--out",
            "e",
        ],
    );
    ok(
        lvwind_in(&d, ["synth", "--count", "200", "--out", "winter"]),
        "synth",
    );
    batch(
        &d,
        &[
            "winter",
            "--dispersions",
            &file,
            "--pairing",
            "one-to-one",
            "--stats",
            "--out",
            "w",
        ],
    );
    for (marker, dir) in [(TRAIL_E_MARKER, "e"), (WINTER_MARKER, "w")] {
        let quoted = quoted_block(&readme, marker);
        assert!(quoted.len() >= 3, "{quoted:?}");
        let stats = read(&d.join(dir).join("stats.txt"));
        assert!(
            quoted_in_order(&quoted, &stats),
            "README's block after {marker}:\n{}\nis not what the batch prints:\n{stats}",
            quoted.join("\n")
        );
    }
}
