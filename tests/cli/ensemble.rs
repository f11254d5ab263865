//! Integration tests of `lvwind synth` and `lvwind batch` (and `batch merge`) that drive
//! the real binary: determinism of the synthetic profiles and of the batch summaries, the
//! shard/merge identity, failures that are named while the rest of the batch finishes,
//! and the shear statistics of the synthetic profiles against the model they claim.

use crate::common::{lvwind_in, ok, temp_dir};
use std::path::Path;

/// One international foot, m.
const FT: f64 = 0.3048;

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

const SUMMARY_FILES: [&str; 4] = ["batch.csv", "batch.json", "stats.txt", "stats.json"];

fn assert_same_files(a: &Path, b: &Path, names: &[&str]) {
    for n in names {
        assert!(
            read(&a.join(n)) == read(&b.join(n)),
            "{n} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

#[test]
fn synth_is_deterministic_for_a_seed_at_50_ft() {
    let d = temp_dir("synth");
    for out in ["a", "b"] {
        ok(
            lvwind_in(&d, ["synth", "--count", "4", "--seed", "3", "--out", out]),
            "synth",
        );
    }
    ok(
        lvwind_in(&d, ["synth", "--count", "4", "--seed", "4", "--out", "c"]),
        "synth",
    );
    for i in 0..4 {
        let name = format!("synth-{i:05}.csv");
        let (a, b, c) = (
            read(&d.join("a").join(&name)),
            read(&d.join("b").join(&name)),
            read(&d.join("c").join(&name)),
        );
        assert_eq!(a, b, "{name}: the same seed gave different files");
        assert_ne!(a, c, "{name}: another seed gave the same file");
        let p = lvwind::wind::load_profile(&d.join("a").join(&name)).unwrap();
        assert_eq!(p.len(), 1201);
        let h = p.altitudes_m();
        assert!(h.windows(2).all(|w| (w[1] - w[0] - 50.0 * FT).abs() < 1e-6));
        assert!((p.top_m() - 60_000.0 * FT).abs() < 1e-6);
        let method = p.metadata.method.unwrap();
        assert!(method.starts_with("synthetic:"), "{method}");
        assert!(method.contains(&format!("seed 3, index {i}")), "{method}");
    }
    // a later start index gives the same profile for the same index
    ok(
        lvwind_in(
            &d,
            [
                "synth", "--count", "2", "--first", "2", "--seed", "3", "--out", "e",
            ],
        ),
        "synth --first",
    );
    assert_eq!(
        read(&d.join("a/synth-00003.csv")),
        read(&d.join("e/synth-00003.csv"))
    );
    // a bad model file is named with its key, exit 2
    std::fs::write(
        d.join("bad.toml"),
        lvwind::wind::synth::DEFAULT_MODEL_TOML.replace("step_ft = 50.0", "step_ft = 200.0"),
    )
    .unwrap();
    let r = lvwind_in(
        &d,
        ["synth", "--count", "1", "--out", "f", "--model", "bad.toml"],
    );
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    assert!(r.stderr.contains("bad.toml") && r.stderr.contains("grid.step_ft"));
    std::fs::remove_dir_all(&d).unwrap();
}

/// Least-squares slope and intercept of y against x.
fn fit(x: &[f64], y: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    let slope = sxy / sxx;
    (slope, my - slope * mx)
}

/// RMS change of `series` (one value per 50-ft grid point, over the altitude window
/// `from..to` indices) across `lag` points, pooled over all series.
fn rms_change(series: &[Vec<f64>], lag: usize, from: usize, to: usize) -> f64 {
    let (mut s, mut n) = (0.0, 0.0);
    for v in series {
        for j in from..to - lag {
            let d = v[j + lag] - v[j];
            s += d * d;
            n += 1.0;
        }
    }
    (s / n).sqrt()
}

#[test]
fn synthetic_shear_follows_the_dh_power_law_of_the_model() {
    use lvwind::wind::synth::{generate, SynthModel};
    let model = SynthModel::default_winter();
    let spectrum = model.spectrum();
    let hurst = model.perturbation.hurst_exponent;
    let sigma_ref = model.perturbation.rms_change_at_reference_ft_s;
    let d = temp_dir("shear");
    let (mut along, mut speed) = (Vec::new(), Vec::new());
    for i in 0..300 {
        let g = generate(&model, 2024, i);
        // the speeds as a flight reads them: written to a profile file and loaded back
        let path = d.join(format!("p{i}.csv"));
        lvwind::wind::io::csv::write_profile(&g.profile, &path, lvwind::units::UnitSystem::Us)
            .unwrap();
        let p = lvwind::wind::load_profile(&path).unwrap();
        speed.push(
            p.speeds_m_s()
                .iter()
                .zip(&g.base_speed_m_s)
                .map(|(s, b)| (s - b) / FT)
                .collect::<Vec<f64>>(),
        );
        along.push(g.along_m_s.iter().map(|x| x / FT).collect::<Vec<f64>>());
    }
    // 13,000 to 55,000 ft: above the surface taper, where the base wind is strong
    let (from, to) = (13_000 / 50, 55_000 / 50);
    let layers_ft = [
        100.0, 200.0, 300.0, 500.0, 700.0, 1000.0, 1500.0, 2000.0, 3000.0, 5000.0,
    ];
    let logs: Vec<f64> = layers_ft.iter().map(|x: &f64| x.ln()).collect();
    let mut report = String::new();
    for (what, series) in [("along-wind", &along), ("speed", &speed)] {
        let rms: Vec<f64> = layers_ft
            .iter()
            .map(|dh| rms_change(series, (*dh / 50.0) as usize, from, to))
            .collect();
        let (exponent, intercept) = fit(&logs, &rms.iter().map(|r| r.ln()).collect::<Vec<_>>());
        let at_ref = (intercept + exponent * 1000f64.ln()).exp();
        report.push_str(&format!(
            "{what}: exponent {exponent:.3}, RMS at 1,000 ft {:.2} ft/s (fit {at_ref:.2}), RMS {:?}\n",
            rms[5], rms
        ));
        assert!(
            (exponent - hurst).abs() < 0.1,
            "{what}: fitted exponent {exponent:.3} vs the model's {hurst}\n{report}"
        );
        assert!(
            (rms[5] / sigma_ref - 1.0).abs() < 0.15 && (at_ref / sigma_ref - 1.0).abs() < 0.15,
            "{what}: RMS change at 1,000 ft {:.2} (fit {at_ref:.2}) vs the file's {sigma_ref}\n{report}",
            rms[5]
        );
        if what == "along-wind" {
            // the along-wind field against the model's exact structure function, lag by lag
            for (dh, r) in layers_ft.iter().zip(&rms) {
                let model_rms = spectrum.structure_function(dh * FT).sqrt() / FT;
                assert!(
                    (r / model_rms - 1.0).abs() < 0.06,
                    "along-wind RMS over {dh} ft: {r:.3} vs the model's {model_rms:.3}\n{report}"
                );
            }
        }
    }
    // thin layers carry the largest shears: the RMS shear falls with thickness
    let shear_100 = rms_change(&speed, 2, from, to) / 100.0;
    let shear_5000 = rms_change(&speed, 100, from, to) / 5000.0;
    assert!(shear_100 > 2.0 * shear_5000, "{shear_100} vs {shear_5000}");
    eprintln!("{report}");
    std::fs::remove_dir_all(&d).unwrap();
}

/// Makes `count` synthetic profiles of `seed` in `dir/profiles`.
fn synth_in(dir: &Path, count: usize, seed: u64) {
    ok(
        lvwind_in(
            dir,
            [
                "synth",
                "--count",
                &count.to_string(),
                "--seed",
                &seed.to_string(),
                "--out",
                "profiles",
            ],
        ),
        "synth",
    );
}

#[test]
fn same_seed_gives_byte_identical_summaries_and_no_progress_bar_off_a_terminal() {
    let (a, b) = (temp_dir("same-a"), temp_dir("same-b"));
    for d in [&a, &b] {
        synth_in(d, 8, 11);
        let run = lvwind_in(d, ["batch", "profiles", "--stats", "--out", "out"]);
        assert!(
            run.stderr.is_empty(),
            "a batch that succeeds off a terminal prints nothing on stderr (no progress bar):\n{}",
            run.stderr
        );
        let stdout = ok(run, "batch");
        assert!(stdout.contains("flew 8 profiles"), "{stdout}");
        assert!(stdout.contains("p99"), "{stdout}");
    }
    assert_same_files(&a.join("out"), &b.join("out"), &SUMMARY_FILES);
    // the Rerun recording of the histograms: an .rrd file (magic "RRF2"), no temporary left
    let rrd = read(&a.join("out/stats.rrd"));
    assert!(
        rrd.starts_with(b"RRF2") && rrd.len() > 1000,
        "{} bytes",
        rrd.len()
    );
    let left: Vec<_> = std::fs::read_dir(a.join("out"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("partial"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
    // the rows are in path order and carry the peaks
    let csv = String::from_utf8(read(&a.join("out/batch.csv"))).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 9);
    assert!(lines[0].starts_with("profile,status,error,stop,final_time_s,peak_bending_moment_n_m"));
    for (i, l) in lines[1..].iter().enumerate() {
        assert!(
            l.starts_with(&format!("profiles/synth-{i:05}.csv,ok,,")),
            "{l}"
        );
    }
    let json: serde_json::Value = serde_json::from_slice(&read(&a.join("out/stats.json"))).unwrap();
    let q = &json["quantities"][0];
    assert_eq!(q["quantity"], "peak_bending_moment_n_m");
    assert_eq!(q["flights"], 8);
    let (p50, p99, max) = (
        q["p50"].as_f64().unwrap(),
        q["p99"].as_f64().unwrap(),
        q["max"].as_f64().unwrap(),
    );
    assert!(0.0 < p50 && p50 <= p99 && p99 <= max, "{q}");
    // the statistics files go when a later run does not ask for them
    ok(
        lvwind_in(&a, ["batch", "profiles", "--out", "out"]),
        "batch",
    );
    assert!(!a.join("out/stats.txt").exists());
    std::fs::remove_dir_all(&a).unwrap();
    std::fs::remove_dir_all(&b).unwrap();
}

#[test]
fn four_shards_merge_into_the_single_run() {
    let d = temp_dir("shards");
    synth_in(&d, 10, 5);
    let common = ["--rigid-compare", "--stats", "--units", "us"];
    let mut args = vec!["batch", "profiles", "--out", "single"];
    args.extend(common);
    ok(lvwind_in(&d, &args), "single batch");
    for i in 0..4 {
        let shard = format!("{i}/4");
        let out = format!("shard-{i}");
        let mut args = vec!["batch", "profiles", "--shard", &shard, "--out", &out];
        args.extend(common);
        let s = ok(lvwind_in(&d, &args), "shard");
        assert!(s.contains(&format!("(shard {i}/4 of 10)")), "{s}");
    }
    // shard 1 of 4 holds positions 1, 5 and 9
    let csv = String::from_utf8(read(&d.join("shard-1/batch.csv"))).unwrap();
    let names: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "profiles/synth-00001.csv",
            "profiles/synth-00005.csv",
            "profiles/synth-00009.csv"
        ]
    );
    let merged = ok(
        lvwind_in(
            &d,
            [
                "batch", "merge", "shard-3", "shard-1", "shard-0", "shard-2", "--out", "merged",
                "--stats", "--units", "us",
            ],
        ),
        "merge",
    );
    assert!(merged.contains("10 flights, 0 failed"), "{merged}");
    assert_same_files(&d.join("single"), &d.join("merged"), &SUMMARY_FILES);
    // with --rigid-compare the rows carry the amplification
    let stats = String::from_utf8(read(&d.join("merged/stats.txt"))).unwrap();
    assert!(stats.contains("dynamic amplification"), "{stats}");
    assert!(stats.contains("static aeroelastic factor"), "{stats}");
    assert!(stats.contains("ft-lb"), "{stats}");
    // and the decomposition: the static factor and the dynamic amplification of each flight,
    // whose product is the flexible/rigid ratio
    let csv = String::from_utf8(read(&d.join("merged/batch.csv"))).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let (ca, cs, cd) = (
        col("elastic_increment_fraction"),
        col("static_aeroelastic_factor"),
        col("dynamic_amplification_factor"),
    );
    for line in csv.lines().skip(1) {
        let f: Vec<f64> = line
            .split(',')
            .map(|x| x.parse::<f64>().unwrap_or(f64::NAN))
            .collect();
        assert!((f[cs] * f[cd] - (1.0 + f[ca])).abs() < 1e-9, "{line}");
        assert!(f[cs] > 1.0, "{line}");
    }
    // a missing shard, a shard twice, and batches flown differently are refused
    let r = lvwind_in(
        &d,
        [
            "batch", "merge", "shard-0", "shard-1", "shard-2", "--out", "m2",
        ],
    );
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    assert!(r.stderr.contains("missing shard(s) 3/4"), "{}", r.stderr);
    let r = lvwind_in(
        &d,
        [
            "batch", "merge", "shard-0", "shard-0", "shard-1", "--out", "m3",
        ],
    );
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    assert!(r.stderr.contains("given twice"), "{}", r.stderr);
    ok(
        lvwind_in(
            &d,
            [
                "batch",
                "profiles",
                "--shard",
                "3/4",
                "--out",
                "other-3",
                "--wind-scale",
                "0.5",
                "--rigid-compare",
            ],
        ),
        "shard with another wind scale",
    );
    let r = lvwind_in(
        &d,
        [
            "batch", "merge", "shard-0", "shard-1", "shard-2", "other-3", "--out", "m4",
        ],
    );
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    assert!(r.stderr.contains("wind_scale"), "{}", r.stderr);
    let r = lvwind_in(&d, ["batch", "profiles", "--shard", "4/4"]);
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_broken_file_and_a_diverging_profile_are_named_and_the_rest_finishes() {
    let d = temp_dir("failures");
    synth_in(&d, 3, 9);
    std::fs::write(
        d.join("profiles/broken.csv"),
        "altitude_ft,speed_ft_s,direction_deg\n0,0,270\n1000,abc,270\n",
    )
    .unwrap();
    // a 2,000 ft/s jump at 20,000 ft: the angle of attack passes 30 degrees
    std::fs::write(
        d.join("profiles/diverging.csv"),
        "# name: diverging\naltitude_ft,speed_ft_s,direction_deg\n0,0,270\n20000,20,270\n20100,2000,270\n60000,2000,270\n",
    )
    .unwrap();
    let r = lvwind_in(&d, ["batch", "profiles", "--stats", "--out", "out"]);
    assert_eq!(
        r.code,
        Some(1),
        "stdout:\n{}\nstderr:\n{}",
        r.stdout,
        r.stderr
    );
    assert!(r.stderr.contains("2 of 5 flights failed"), "{}", r.stderr);
    assert!(
        r.stderr
            .contains("profiles/broken.csv: bad profile: profiles/broken.csv:3:"),
        "{}",
        r.stderr
    );
    assert!(
        r.stderr
            .contains("profiles/diverging.csv: flexible flight: the flight diverged"),
        "{}",
        r.stderr
    );
    let csv = String::from_utf8(read(&d.join("out/batch.csv"))).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 5, "{csv}");
    assert!(rows[0].starts_with("profiles/broken.csv,failed,"), "{csv}");
    assert!(
        rows[1].starts_with("profiles/diverging.csv,failed,"),
        "{csv}"
    );
    assert!(rows[1].contains("total angle of attack"), "{csv}");
    for r in &rows[2..] {
        assert!(r.contains(",ok,"), "{r}");
    }
    let json: serde_json::Value = serde_json::from_slice(&read(&d.join("out/batch.json"))).unwrap();
    assert_eq!(json["failed"], 2);
    assert_eq!(json["rows"][1]["status"], "failed");
    let stats = String::from_utf8(read(&d.join("out/stats.txt"))).unwrap();
    assert!(
        stats.contains("5 flights (2 failed, not counted)"),
        "{stats}"
    );
    // nothing to fly: an input error
    std::fs::create_dir_all(d.join("empty")).unwrap();
    let r = lvwind_in(&d, ["batch", "empty"]);
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    assert!(r.stderr.contains("no *.csv profile"), "{}", r.stderr);
    std::fs::remove_dir_all(&d).unwrap();
}

/// The statistics name the profile of each maximum (issue 26): the oracle is batch.csv, the
/// row with the largest |value| of each quantity.
#[test]
fn the_statistics_name_the_profile_of_each_maximum() {
    let dir = temp_dir("batch-extremes");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut args: Vec<String> = ["batch", "--stats", "--out"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    args.push(dir.join("b").to_string_lossy().into_owned());
    for t in ["a", "c", "e", "g"] {
        args.push(
            root.join(format!("profiles/trail-{t}.csv"))
                .to_string_lossy()
                .into_owned(),
        );
    }
    ok(lvwind_in(root, &args), "batch --stats");
    let csv = String::from_utf8(read(&dir.join("b/batch.csv"))).unwrap();
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let stats: serde_json::Value =
        serde_json::from_slice(&read(&dir.join("b/stats.json"))).unwrap();
    let text = String::from_utf8(read(&dir.join("b/stats.txt"))).unwrap();
    for q in stats["quantities"].as_array().unwrap() {
        let key = q["quantity"].as_str().unwrap();
        // the load ratio FS L / A is 1 / (1 + MS) of the row's smallest margin
        let ratio = key == "load_to_allowable_ratio";
        let column = if ratio {
            "minimum_margin_of_safety"
        } else {
            key
        };
        let col = head.iter().position(|h| *h == column).expect(key);
        let best = rows
            .iter()
            .max_by(|a, b| {
                let v = |r: &Vec<&str>| {
                    let x = r[col].parse::<f64>().unwrap();
                    if ratio {
                        1.0 / (1.0 + x)
                    } else {
                        x.abs()
                    }
                };
                v(a).total_cmp(&v(b))
            })
            .unwrap();
        assert_eq!(q["max_profile"], best[0], "{key}");
        assert!(
            text.lines().any(
                |l| l.contains(best[0]) && l.trim_start().starts_with("peak")
                    || l.contains(best[0]) && l.trim_start().starts_with("max")
                    || l.contains(best[0]) && l.trim_start().starts_with("FS x load")
            ),
            "{key}: {} not named in stats.txt",
            best[0]
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A folder of soundings is taken by their formats (issue 26): lvwind CSV by name, Wyoming
/// (here with a .txt name) by its content; a README.md beside them, in the folder or given
/// as by a glob, is skipped with a note naming it, and nothing else is a profile: an
/// input error (exit 2).
#[test]
fn a_folder_of_soundings_is_taken_by_format_and_other_files_are_skipped_with_a_note() {
    let dir = temp_dir("batch-folder");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let s = dir.join("soundings");
    std::fs::create_dir_all(&s).unwrap();
    std::fs::copy(root.join("profiles/trail-c.csv"), s.join("trail-c.csv")).unwrap();
    std::fs::copy(
        root.join("profiles/real/oun-20110522-12z-wyoming.txt"),
        s.join("norman.txt"),
    )
    .unwrap();
    std::fs::copy(root.join("profiles/real/README.md"), s.join("README.md")).unwrap();
    let out = dir.join("b");
    let run = lvwind_in(
        root,
        ["batch", s.to_str().unwrap(), "--out", out.to_str().unwrap()],
    );
    let stderr = run.stderr.clone();
    ok(run, "batch of a folder");
    let csv = String::from_utf8(read(&out.join("batch.csv"))).unwrap();
    let flown: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(flown.len(), 2, "{csv}");
    assert!(flown.iter().any(|p| p.ends_with("norman.txt")), "{flown:?}");
    assert!(
        flown.iter().any(|p| p.ends_with("trail-c.csv")),
        "{flown:?}"
    );
    assert!(
        stderr.lines().any(|l| l.starts_with("note: ")
            && l.contains("README.md")
            && l.contains("not a sounding")),
        "{stderr}"
    );
    // only files that are not soundings: an input error naming them
    let run = lvwind_in(
        root,
        [
            "batch",
            s.join("README.md").to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    assert!(
        run.stderr.contains("README.md: skipped, not a sounding"),
        "{}",
        run.stderr
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
