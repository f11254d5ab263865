//! `lvwind sweep`: the tuned-gust sweep measures what the gust does (in calm air the
//! dynamic increment is linear in the gust's amplitude, as the linear model says), its
//! worst cell is the flight `lvwind gust` then `lvwind batch --rigid-compare` fly, and bad
//! options are refused.

use crate::common::{error_line, lvwind_in, ok, temp_dir};
use std::path::Path;

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn cell_value(s: &serde_json::Value, i: usize, key: &str) -> f64 {
    s["cells"][i][key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} of cell {i}: {s}"))
}

#[test]
fn in_calm_air_the_dynamic_increment_is_linear_in_the_gust_amplitude() {
    // at 12 km (about 70 s, far from the pitch program's corners at 15 to 23 s) the
    // flight is a linear system about its calm trajectory: twice the gust, twice the
    // dynamic increment, to the nonlinearity of the trajectory's change (well under 1 %)
    let d = temp_dir("sweep-linear");
    for (a, out) in [("2", "one"), ("4", "two")] {
        ok(
            lvwind_in(
                &d,
                [
                    "sweep",
                    "--calm",
                    "--amplitude",
                    a,
                    "--half-wavelengths",
                    "40,150",
                    "--altitudes",
                    "12000",
                    "--out",
                    out,
                ],
            ),
            "sweep --calm",
        );
    }
    let (s1, s2) = (
        json(&d.join("one/sweep.json")),
        json(&d.join("two/sweep.json")),
    );
    for i in 0..2 {
        let (x1, x2) = (
            cell_value(&s1, i, "peak_dynamic_increment_n_m"),
            cell_value(&s2, i, "peak_dynamic_increment_n_m"),
        );
        // the calm flight's own increment b in the window adds to the gust's without
        // doubling: the ratio may differ from 2 by at most 2 |b| / |x1| (plus 1 % for the
        // trajectory's change)
        let b = cell_value(&s1, i, "baseline_peak_dynamic_increment_n_m");
        assert!(b.abs() < 0.1 * x1.abs(), "{b} {x1}");
        let ratio = x2 / x1;
        assert!(
            (ratio - 2.0).abs() < 2.0 * b.abs() / x1.abs() + 0.01,
            "cell {i}: {x2} / {x1} = {ratio}"
        );
        // the moment the gust adds, M_gust(t) - M_calm(t), doubles too
        let r =
            cell_value(&s2, i, "peak_gust_moment_n_m") / cell_value(&s1, i, "peak_gust_moment_n_m");
        assert!((r - 2.0).abs() < 0.02, "cell {i}: added moment ratio {r}");
    }
    // the gust crosses in 2H / (vertical speed): the duration the sweep reports
    let v = cell_value(&s1, 0, "vertical_speed_m_s");
    let dur = cell_value(&s1, 0, "gust_duration_s");
    assert!((dur - 80.0 / v).abs() < 1e-12 && v > 200.0, "{dur} {v}");
}

#[test]
fn the_worst_cell_is_the_flight_gust_and_batch_fly() {
    let d = temp_dir("sweep-worst");
    let e = format!("{}/profiles/trail-e.csv", env!("CARGO_MANIFEST_DIR"));
    ok(
        lvwind_in(
            &d,
            [
                "sweep",
                "--profile",
                &e,
                "--half-wavelengths",
                "20,30,60",
                "--altitudes",
                "5000,6000",
                "--out",
                "s",
            ],
        ),
        "sweep",
    );
    let s = json(&d.join("s/sweep.json"));
    let w = s["worst_dynamic_increment"].as_u64().unwrap() as usize;
    let (h, alt) = (
        cell_value(&s, w, "half_wavelength_m"),
        cell_value(&s, w, "altitude_m"),
    );
    let peak = cell_value(&s, w, "peak_dynamic_increment_n_m");
    // every other cell's increment is smaller
    for i in 0..6 {
        assert!(cell_value(&s, i, "peak_dynamic_increment_n_m").abs() <= peak.abs());
    }
    std::fs::create_dir_all(d.join("g")).unwrap();
    ok(
        lvwind_in(
            &d,
            [
                "gust",
                &e,
                "--amplitude",
                "9",
                "--thickness",
                &(2.0 * h).to_string(),
                "--centre",
                &alt.to_string(),
                "--out",
                "g/gusted.csv",
            ],
        ),
        "gust",
    );
    ok(
        lvwind_in(&d, ["batch", "g", "--rigid-compare", "--out", "b"]),
        "batch",
    );
    let b = json(&d.join("b/batch.json"));
    let whole = b["rows"][0]["peak_dynamic_increment_n_m"].as_f64().unwrap();
    // the gust's is the flight's largest increment, so the whole flight's peak is the
    // window's (the gust written to a file and read back: to its 0.1 mm and 1 mm/s)
    assert!(
        (whole - peak).abs() < 1e-3 * peak.abs(),
        "batch {whole} vs sweep {peak}"
    );
}

#[test]
fn bad_sweep_options_are_refused_by_name() {
    let d = temp_dir("sweep-bad");
    for (args, want) in [
        (
            vec!["--half-wavelengths", "2"],
            "half-wavelength of at least 5 m",
        ),
        (
            vec!["--amplitude", "200"],
            "--amplitude: 200 m/s is outside",
        ),
        (vec!["--altitudes", "nan"], "not an altitude"),
        (vec!["--cycles", "0"], "--cycles: 0 is not 1 to 20"),
        (vec!["--cycles", "21"], "--cycles: 21 is not 1 to 20"),
    ] {
        let mut a = vec!["sweep", "--calm", "--out", "o"];
        a.extend(args);
        let r = lvwind_in(&d, &a);
        let m = error_line(&r, &a.join(" "));
        assert!(m.contains(want), "{m}");
        assert_eq!(r.code, Some(2));
    }
    assert!(!d.join("o").exists());
}

#[test]
fn a_gust_train_is_worst_at_the_wavelength_of_the_linear_models_peak() {
    // At max q (11,000 m, 72 s) the wind-to-moment response of `lvwind stability` peaks at
    // one frequency, f_pk, that is one altitude wavelength lambda = h' / f_pk. A train of
    // six 1-cosine gusts of half-wavelength H is a sinusoid of wavelength 2H: the sweep's
    // worst dynamic increment must come at 2H within 10 % of lambda. (A single 1-cosine
    // pulse does worst at a longer gust, 2H about 1.3 lambda: printed, not asserted.)
    let d = temp_dir("sweep-resonance");
    let halves = "22,24,26,28,30,31,32,33,34,36,38,40";
    for (cycles, out) in [("6", "train"), ("1", "pulse")] {
        ok(
            lvwind_in(
                &d,
                [
                    "sweep",
                    "--calm",
                    "--cycles",
                    cycles,
                    "--amplitude",
                    "2",
                    "--half-wavelengths",
                    halves,
                    "--altitudes",
                    "11000",
                    "--no-record",
                    "--out",
                    out,
                ],
            ),
            "sweep --cycles",
        );
    }
    let worst = |name: &str| {
        let s = json(&d.join(format!("{name}/sweep.json")));
        let i = s["worst_dynamic_increment"].as_u64().unwrap() as usize;
        (
            cell_value(&s, i, "half_wavelength_m"),
            cell_value(&s, i, "crossing_time_s"),
        )
    };
    let ((h_train, t), (h_pulse, _)) = (worst("train"), worst("pulse"));
    let at = format!("{t:.2}");
    ok(
        lvwind_in(
            &d,
            [
                "stability",
                "--calm",
                "--at",
                at.as_str(),
                "--no-record",
                "--out",
                "stab",
            ],
        ),
        "stability --calm",
    );
    let st = json(&d.join("stab/stability.json"));
    let lambda = st["times"][0]["wind_to_moment"]["peak_wavelength_m"]
        .as_f64()
        .unwrap();
    eprintln!(
        "at {t:.2} s: the linear model's peak wavelength {lambda:.1} m; a 6-cycle train is worst at 2H = {:.0} m ({:.3} of it), a single pulse at 2H = {:.0} m ({:.2})",
        2.0 * h_train,
        2.0 * h_train / lambda,
        2.0 * h_pulse,
        2.0 * h_pulse / lambda
    );
    assert!(
        (2.0 * h_train / lambda - 1.0).abs() <= 0.10,
        "2H {} m against {lambda} m",
        2.0 * h_train
    );
}
