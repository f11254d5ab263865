//! Shear-layer inspection and untrustworthy-flight warnings, on real flights.
//!
//! Oracles: the seed paper's Table I (each trail's layer, altitude range and shear), the
//! trajectory itself (the altitude at a crossing time, interpolated here independently of
//! the library), and for the warnings the gyro-at-16-m vehicle whose mode-1 limit cycle was
//! found by hand (issue 11: from about 110 s, 0.57 m of nose deflection) against the shipped
//! booster, which the calm-flight survey of its gyro stations shows stable.

use crate::common::{error_line, lvwind, TempDir};
use lvwind::analysis::{assess, TrustCriteria, WarningKind};
use lvwind::analysis::{inspect, LayerOptions};
use lvwind::flight::{fly, FlightOptions, Trajectory};
use lvwind::units::FT;
use lvwind::vehicle::Vehicle;
use lvwind::wind::shipped_profile;

fn flights(v: &Vehicle, name: &str) -> (lvwind::wind::WindProfile, Trajectory, Trajectory) {
    let p = shipped_profile(name).unwrap().unwrap();
    let fly_ = |flexible: bool| {
        let mut o = FlightOptions::default();
        o.model.response = lvwind::flight::Response::dynamic(flexible, flexible);
        fly(v, Some(&p), &o).unwrap()
    };
    let (f, r) = (fly_(true), fly_(false));
    (p, f, r)
}

/// The altitude of `t` at time `time`, linear between samples (written here, not taken
/// from the library).
fn altitude_at(t: &Trajectory, time: f64) -> f64 {
    let s = &t.samples;
    for w in s.windows(2) {
        if w[0].time_s <= time && time <= w[1].time_s {
            let f = (time - w[0].time_s) / (w[1].time_s - w[0].time_s);
            return w[0].altitude_m + f * (w[1].altitude_m - w[0].altitude_m);
        }
    }
    panic!("{time} s is outside the flight");
}

#[test]
fn table_i_layers_are_listed_and_crossed_when_the_trajectory_says() {
    let v = Vehicle::default_booster();
    // trail, layer (ft), shear (1/s): Table I of the seed paper
    let table = [
        ("c", (22_000.0, 27_000.0), 0.021),
        ("d", (37_000.0, 40_000.0), 0.013),
        ("e", (19_000.0, 20_000.0), 0.020),
        ("f", (37_000.0, 39_000.0), 0.027),
        ("g", (32_000.0, 35_000.0), 0.017),
    ];
    for (trail, (lo, hi), shear) in table {
        let (p, f, r) = flights(&v, &format!("trail-{trail}.csv"));
        let i = inspect(&p, &f, None, Some(&r), None, &LayerOptions::default());
        assert!(!i.layers.is_empty(), "trail {trail}: no layers");
        // the layers do not overlap
        for w in i.layers.windows(2) {
            assert!(
                w[0].layer.top_m <= w[1].layer.bottom_m + 1e-6,
                "trail {trail}: overlap"
            );
        }
        // Table I gives its ranges to the nearest 1,000 ft: half of that either side
        let tol = 500.0 * FT;
        let found = i
            .layers
            .iter()
            .find(|l| l.layer.bottom_m >= lo * FT - tol && l.layer.top_m <= hi * FT + tol);
        let Some(l) = found else {
            panic!(
                "trail {trail}: no layer inside {lo}-{hi} ft; layers {:?}",
                i.layers
                    .iter()
                    .map(|l| (
                        l.layer.bottom_m / FT,
                        l.layer.top_m / FT,
                        l.layer.shear_per_s
                    ))
                    .collect::<Vec<_>>()
            )
        };
        // its shear at least the paper's (the paper's layer is inside, or the same, and a
        // thinner layer inside shows a larger shear), and of the paper's size
        assert!(
            l.layer.shear_per_s >= 0.9 * shear && l.layer.shear_per_s <= 3.0 * shear,
            "trail {trail}: shear {} vs Table I {shear}",
            l.layer.shear_per_s
        );
        for l in &i.layers {
            let Some(tc) = l.crossing_time_s else {
                // not reached: the flight ended below it
                assert!(f.samples.last().unwrap().altitude_m < l.altitude_m);
                continue;
            };
            let h = altitude_at(&f, tc);
            assert!(
                (h - l.altitude_m).abs() < 0.5,
                "trail {trail}: altitude {h} at the crossing {tc} s, layer at {}",
                l.altitude_m
            );
            let (t0, t1) = l.window_s.unwrap();
            assert!(t0 < tc && tc < t1);
            // the vehicle is inside the layer's altitudes at the ends of its crossing, unless
            // the window begins where another one's ends (an overlap cut at its middle)
            let cut = i
                .layers
                .iter()
                .filter_map(|o| o.window_s)
                .any(|(_, e)| lvwind::numerics::next_after(e) == t0);
            assert!(cut || altitude_at(&f, (t0 + 2.0).min(tc)) <= l.layer.bottom_m + 1.0);
            // no time in two windows
            for o in i.layers.iter().filter_map(|o| o.window_s) {
                assert!(
                    o == (t0, t1) || o.1 < t0 || o.0 > t1,
                    "{o:?} overlaps {t0}..{t1}"
                );
            }
            assert!(l.first_mode_peak_m.unwrap() > 0.0);
            assert_eq!(l.slosh_peak_m.len(), 2);
        }
    }
}

#[test]
fn gyros_at_16_m_limit_cycle_is_flagged_and_exits_1() {
    let dir = TempDir::new("gyro16");
    let vehicle = dir.write("gyro16.toml", crate::common::gyro16_text());
    let out = dir.path().join("out");
    let run = lvwind([
        "run".as_ref(),
        "--calm".as_ref(),
        "--no-compare".as_ref(),
        "--no-record".as_ref(),
        "--vehicle".as_ref(),
        vehicle.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(run.code, Some(1), "{}\n{}", run.stdout, run.stderr);
    assert!(run.stdout.contains("ended: burnout"), "{}", run.stdout);
    // the warnings on stderr, then the one error line
    assert!(run.stderr.contains("WARNING"), "{}", run.stderr);
    let line = error_line(&run, "run");
    assert!(line.contains("cannot trust"), "{line}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    // the limit cycle, read off the flight itself: q1 over 0.3 m at the nose
    let q1 = s["peak_modal_m"][0].as_f64().unwrap();
    assert!(q1 > 0.3, "peak q1 {q1}");
    // the first time |q1| passes 0.1 m, from the time history
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let (it, iq) = (
        head.iter().position(|c| *c == "time_s").unwrap(),
        head.iter().position(|c| *c == "modal_q1_m").unwrap(),
    );
    let t_big = lines
        .map(|l| {
            l.split(',')
                .map(|x| x.parse::<f64>().unwrap())
                .collect::<Vec<_>>()
        })
        .find(|r| r[iq].abs() > 0.1)
        .map(|r| r[it])
        .unwrap();
    // (the limit cycle grows from what excites mode 1 early in the flight: since the pitch
    // program's corners were rounded, from a seed some 20 times smaller, so later)
    assert!(
        (90.0..145.0).contains(&t_big),
        "q1 passes 0.1 m at {t_big} s"
    );
    let w = s["warnings"].as_array().unwrap();
    let kinds: Vec<&str> = w.iter().map(|x| x["kind"].as_str().unwrap()).collect();
    assert!(kinds.contains(&"growing-oscillation"), "{kinds:?}");
    assert!(kinds.contains(&"gimbal-rate-saturation"), "{kinds:?}");
    for x in w {
        let t = x["time_s"].as_f64().unwrap();
        assert!(x["quantity"].as_str().unwrap().len() > 3);
        if x["kind"] == "growing-oscillation" && x["quantity"].as_str().unwrap().contains("q1") {
            // the growth is caught before the oscillation is large
            assert!(t < t_big, "onset {t} s, q1 > 0.1 m at {t_big} s");
            assert!(t > 60.0, "onset {t} s");
            assert_eq!(x["untrusted"], true);
        }
        if x["kind"] == "gimbal-rate-saturation" {
            assert!((x["limit"].as_f64().unwrap() - 20.0).abs() < 1e-9);
            assert!(t > 60.0 && t < t_big + 20.0, "saturation from {t} s");
        }
    }
    assert!(w
        .iter()
        .any(|x| x["kind"] == "growing-oscillation"
            && x["quantity"].as_str().unwrap().contains("q1")));
}

#[test]
fn shipped_booster_through_trails_and_the_design_profile_has_no_warnings() {
    let v = Vehicle::default_booster();
    for name in [
        "trail-c.csv",
        "trail-d.csv",
        "trail-e.csv",
        "trail-f.csv",
        "trail-g.csv",
        "design-1pct.csv",
    ] {
        let p = shipped_profile(name).unwrap().unwrap();
        let t = fly(&v, Some(&p), &FlightOptions::default()).unwrap();
        let w = assess(&v, &t, &TrustCriteria::default());
        assert!(w.is_empty(), "{name}: {w:#?}");
    }
    // and the same vehicle in calm air
    let t = fly(&v, None, &FlightOptions::default()).unwrap();
    assert!(assess(&v, &t, &TrustCriteria::default()).is_empty());
}

#[test]
fn strain_bound_fires_at_its_moment_and_not_below() {
    // the booster through trail C with the wind scaled until the station moment passes
    // the 0.3 % strain moment eps EI / r; oracle: that moment, computed here
    let v = Vehicle::default_booster();
    let ei = v.snapshots[0].ei_edge[18];
    let r = 0.5 * v.diameter_m;
    let m_limit = 0.003 * ei / r;
    let p = shipped_profile("trail-c.csv").unwrap().unwrap();
    let mut o = FlightOptions::default();
    o.model.wind_scale = 1.0;
    let t = fly(&v, Some(&p), &o).unwrap();
    let peak = t
        .samples
        .iter()
        .flat_map(|s| s.bending_moment_distribution_n_m.iter())
        .fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(peak < m_limit, "trail C peak {peak} above {m_limit}");
    // a criterion set just below the flight's own peak strain fires; just above, not
    let eps_peak = t
        .samples
        .iter()
        .map(|s| {
            let (sa, sb, f) = v.snapshot_pair(s.time_s);
            s.bending_moment_distribution_n_m
                .iter()
                .enumerate()
                .map(|(e, m)| r * m.abs() / ((1.0 - f) * sa.ei_edge[e] + f * sb.ei_edge[e]))
                .fold(0.0f64, f64::max)
        })
        .fold(0.0f64, f64::max);
    let c = |eps: f64| TrustCriteria {
        max_strain: eps,
        ..TrustCriteria::default()
    };
    let below = assess(&v, &t, &c(0.99 * eps_peak));
    assert!(
        below
            .iter()
            .any(|w| w.kind == WarningKind::LargeElasticDeformation && w.untrusted),
        "{below:#?}"
    );
    assert!(assess(&v, &t, &c(1.01 * eps_peak)).is_empty());
}

#[test]
fn elastic_slope_bound_fires_at_the_flights_slope_and_not_above() {
    // oracle: the elastic slope |sum phi_i'(s_j) q_i| at every segment midpoint of every
    // sample, from the beam solutions' slopes interpolated to the sample's time (not from the
    // flight's loads)
    let v = Vehicle::default_booster();
    let p = shipped_profile("trail-c.csv").unwrap().unwrap();
    let t = fly(&v, Some(&p), &FlightOptions::default()).unwrap();
    let slopes = |x: &lvwind::flight::Sample| -> Vec<f64> {
        let at = v.at(x.time_s);
        v.grid
            .mids
            .iter()
            .map(|&s| {
                (0..t.modes)
                    .map(|i| at.slope(i, s) * x.modal_m[i])
                    .sum::<f64>()
                    .abs()
            })
            .collect()
    };
    let (mut peak, mut peak_time) = (0.0f64, 0.0);
    for x in &t.samples {
        let m = slopes(x).into_iter().fold(0.0f64, f64::max);
        if m > peak {
            (peak, peak_time) = (m, x.time_s);
        }
    }
    assert!(
        peak > 1e-4 && peak < 0.1,
        "trail C's elastic slope {peak} rad"
    );
    let c = |limit: f64| TrustCriteria {
        max_elastic_slope_rad: limit,
        ..TrustCriteria::default()
    };
    let is_slope = |w: &&lvwind::analysis::FlightWarning| {
        w.kind == WarningKind::LargeElasticDeformation && w.quantity.contains("slope")
    };
    // just below the flight's largest slope: the warning, with that slope, from the first
    // sample above the bound, at its first midpoint above it
    let limit = 0.99 * peak;
    let below = assess(&v, &t, &c(limit));
    let w = below.iter().find(is_slope).expect("a slope warning");
    assert!(w.untrusted);
    assert!(
        (w.value - peak).abs() <= 1e-9 * peak,
        "{} vs {peak}",
        w.value
    );
    let first = t
        .samples
        .iter()
        .find(|x| slopes(x).iter().any(|u| *u > limit))
        .unwrap();
    assert_eq!(w.time_s, first.time_s);
    assert!(w.time_s <= peak_time);
    let j = slopes(first).iter().position(|u| *u > limit).unwrap();
    assert!(
        w.message
            .contains(&format!("station {:.1} m", v.grid.mids[j])),
        "{}",
        w.message
    );
    // just above it: none
    assert!(!assess(&v, &t, &c(1.01 * peak)).iter().any(|w| is_slope(&w)));
}

#[test]
fn run_json_carries_the_layers_and_the_warnings_as_summary_json() {
    let dir = TempDir::new("json");
    let out = dir.path().join("out");
    let run = lvwind([
        "run".as_ref(),
        "--profile".as_ref(),
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("profiles/trail-e.csv")
            .as_os_str(),
        "--json".as_ref(),
        "--no-record".as_ref(),
        "--out".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let printed: serde_json::Value = serde_json::from_str(&run.stdout).expect("JSON only");
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(printed, file);
    assert_eq!(printed["warnings"].as_array().unwrap().len(), 0);
    let l = &printed["layers"];
    // `lvwind run` flies the static-aeroelastic reference: the increments are dynamic
    assert_eq!(l["reference"], "static-elastic");
    assert_eq!(l["increment_column"], "dynamic increment (flex - static)");
    // trail E's Table I layer, 19,000-20,000 ft, crossed before the paper's 58 s peak
    let e = l["layers"]
        .as_array()
        .unwrap()
        .iter()
        .find(|x| {
            let b = x["layer"]["bottom_m"].as_f64().unwrap() / FT;
            (18_500.0..20_500.0).contains(&b)
        })
        .expect("the 19-20 kft layer");
    let tc = e["crossing_time_s"].as_f64().unwrap();
    assert!((50.0..62.0).contains(&tc), "{tc}");
    // and the text table names it
    let text = lvwind([
        "run".as_ref(),
        "--profile".as_ref(),
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("profiles/trail-e.csv")
            .as_os_str(),
        "--no-record".as_ref(),
        "--units".as_ref(),
        "us".as_ref(),
        "--out".as_ref(),
        out.as_os_str(),
    ]);
    assert!(text.stdout.contains("shear layers"), "{}", text.stdout);
    assert!(text.stdout.contains("19100-20100"), "{}", text.stdout);
}

#[test]
fn batch_rows_of_the_16_m_gyro_vehicle_are_untrusted_and_merge_back() {
    let dir = TempDir::new("batch16");
    let vehicle = dir.write("gyro16.toml", crate::common::gyro16_text());
    let out = dir.path().join("b");
    let trail = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("profiles/trail-e.csv");
    let run = lvwind([
        "batch".as_ref(),
        trail.as_os_str(),
        "--vehicle".as_ref(),
        vehicle.as_os_str(),
        "--above-top".as_ref(),
        "hold".as_ref(),
        "--time-limit".as_ref(),
        "150".as_ref(),
        "--out".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    assert!(run.stderr.contains("untrusted"), "{}", run.stderr);
    let csv = std::fs::read_to_string(out.join("batch.csv")).unwrap();
    let row = csv.lines().nth(1).unwrap();
    assert!(row.contains(",untrusted,"), "{row}");
    assert!(
        row.contains("growing oscillation of bending mode 1"),
        "{row}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("batch.json")).unwrap()).unwrap();
    let r = &json["rows"][0];
    assert_eq!(r["status"], "untrusted");
    assert!(!r["warnings"].as_array().unwrap().is_empty());
    assert!(r["peak_bending_moment_n_m"].as_f64().is_some());
    let merged = dir.path().join("m");
    let m = lvwind([
        "batch".as_ref(),
        "merge".as_ref(),
        out.as_os_str(),
        "--out".as_ref(),
        merged.as_os_str(),
    ]);
    assert_eq!(m.code, Some(1));
    assert_eq!(
        std::fs::read_to_string(merged.join("batch.csv")).unwrap(),
        csv
    );
}

#[test]
fn with_a_static_elastic_reference_the_increment_and_frequency_are_the_dynamic_part() {
    // a reference flight that differs from the flight by a known 2.2 Hz burst in the
    // station moment and in q1 around trail E's layer: the inspection must give back the
    // burst's amplitude as the peak increment and its frequency as the dominant one
    let v = Vehicle::default_booster();
    let (p, f, _) = flights(&v, "trail-e.csv");
    let first = inspect(&p, &f, None, None, None, &LayerOptions::default());
    assert_eq!(first.reference, lvwind::analysis::IncrementReference::None);
    let l = &first.layers[0];
    assert!(l.peak_increment_n_m.is_none());
    let tc = l.crossing_time_s.unwrap();
    let pi = std::f64::consts::PI;
    let (a_m, a_q, fb) = (40_000.0, 0.004, 2.2);
    let burst = |t: f64| {
        let x = (t - tc) / 1.5;
        (-x * x).exp() * (2.0 * pi * fb * (t - tc) + 0.3).cos()
    };
    let mut st = f.clone();
    for s in &mut st.samples {
        s.bending_moment_n_m -= a_m * burst(s.time_s);
        s.modal_m[0] -= a_q * burst(s.time_s);
    }
    let i = inspect(&p, &f, Some(&st), None, None, &LayerOptions::default());
    assert_eq!(
        i.reference,
        lvwind::analysis::IncrementReference::StaticElastic
    );
    assert_eq!(i.increment_column, "dynamic increment (flex - static)");
    let r = &i.layers[0];
    // the burst's largest sample
    let want = f
        .samples
        .iter()
        .map(|s| a_m * burst(s.time_s))
        .fold(0.0f64, |m, x| if x.abs() > m.abs() { x } else { m });
    assert!((r.peak_increment_n_m.unwrap() - want).abs() < 1e-6 * a_m);
    let fd = r.dominant_frequency_hz.unwrap();
    assert!((fd - fb).abs() < 0.05 * fb, "dominant {fd} Hz");
    // without the reference, q1 itself: the quasi-static motion dominates
    assert!(l.dominant_frequency_hz.unwrap() < 1.0);
}

/// The untrusting elastic-deformation warnings of flight `t` of `v` under `c` whose quantity
/// names `what` (the slope or the strain).
fn deformation_warnings(
    v: &Vehicle,
    t: &Trajectory,
    c: &TrustCriteria,
    what: &str,
) -> Vec<lvwind::analysis::FlightWarning> {
    assess(v, t, c)
        .into_iter()
        .filter(|w| {
            w.kind == WarningKind::LargeElasticDeformation
                && w.untrusted
                && w.quantity.contains(what)
        })
        .collect()
}

/// The one warning `warnings_under(limit)` gives at a bound just under the resultant's peak
/// of a flight in both planes whose planes' peaks are (`pitch`, `yaw`), the `resultant` the
/// oracle's: each plane's peak under 0.9 of it (so that the bound fires on the resultant
/// alone), one warning at 0.99 of it with its value (`unit` times it, to 1e-9), none at
/// 1.01.
fn fires_on_the_resultant_alone(
    (pitch, yaw, resultant): (f64, f64, f64),
    unit: f64,
    warnings_under: impl Fn(f64) -> Vec<lvwind::analysis::FlightWarning>,
) -> lvwind::analysis::FlightWarning {
    assert!(
        pitch.max(yaw) < 0.9 * resultant,
        "pitch {pitch}, yaw {yaw}, resultant {resultant}"
    );
    let mut fired = warnings_under(0.99 * resultant);
    assert_eq!(fired.len(), 1, "{fired:#?}");
    let value = unit * resultant;
    assert!(
        (fired[0].value - value).abs() < 1e-9 * value,
        "{fired:#?} against {value}"
    );
    assert!(warnings_under(1.01 * resultant).is_empty());
    fired.remove(0)
}

/// The booster through trail C blowing toward the north-east of an east launch, flown in
/// both planes: its tailwind and crosswind are each 1/sqrt(2) of the speed.
fn trail_c_toward_the_north_east(v: &Vehicle) -> Trajectory {
    let p = shipped_profile("trail-c.csv").unwrap().unwrap();
    let (s, c) = 45f64.to_radians().sin_cos();
    let turned = lvwind::wind::WindProfile::from_components(
        lvwind::wind::ProfileMetadata::default(),
        p.altitudes_m().to_vec(),
        p.speeds_m_s().iter().map(|w| w * c).collect(),
        p.speeds_m_s().iter().map(|w| w * s).collect(),
    )
    .unwrap();
    let mut o = FlightOptions::default();
    o.model.wind_mode = lvwind::wind::WindMode::Vector { azimuth_deg: 90.0 };
    fly(v, Some(&turned), &o).unwrap()
}

#[test]
fn strain_bound_of_a_flight_in_both_planes_judges_the_resultant() {
    // trail C blowing toward the north-east of an east launch, flown in both planes: the
    // tailwind and the crosswind are each 1/sqrt(2) of the speed, so that each plane's
    // strain is well under the resultant's, and a bound between them must fire on the
    // resultant alone. Oracle: r |(M_pitch, M_yaw)| / EI at every edge of every sample,
    // computed here with libm's hypot and the snapshots' EI
    let v = Vehicle::default_booster();
    let t = trail_c_toward_the_north_east(&v);
    let r = 0.5 * v.diameter_m;
    let strain = |m: &dyn Fn(&lvwind::flight::Sample, usize) -> f64| -> (f64, f64) {
        let mut top = (0.0f64, 0.0);
        for x in &t.samples {
            let (sa, sb, f) = v.snapshot_pair(x.time_s);
            for (e, st) in t.load_stations_m.iter().enumerate() {
                let eps = r * m(x, e) / ((1.0 - f) * sa.ei_edge[e] + f * sb.ei_edge[e]);
                if eps > top.0 {
                    top = (eps, *st);
                }
            }
        }
        top
    };
    fn yaw(x: &lvwind::flight::Sample) -> &lvwind::flight::YawSample {
        x.yaw.as_ref().unwrap()
    }
    let (eps_pitch, _) = strain(&|x, e| x.bending_moment_distribution_n_m[e].abs());
    let (eps_yaw, _) = strain(&|x, e| yaw(x).bending_moment_distribution_n_m[e].abs());
    let (eps, station) = strain(&|x, e| {
        x.bending_moment_distribution_n_m[e].hypot(yaw(x).bending_moment_distribution_n_m[e])
    });
    // the warning's value is in percent
    let fired = fires_on_the_resultant_alone((eps_pitch, eps_yaw, eps), 100.0, |limit| {
        let c = TrustCriteria {
            max_strain: limit,
            ..TrustCriteria::default()
        };
        deformation_warnings(&v, &t, &c, "strain")
    });
    // its largest strain is at the oracle's station
    let at = format!("station {station:.1} m):");
    assert!(
        fired
            .message
            .ends_with(&format!("{at} beyond the linear-elastic structure")),
        "{fired:#?}, {at}"
    );
}

#[test]
fn elastic_slope_bound_of_a_flight_in_both_planes_judges_the_resultant() {
    // as the strain above: the centreline's slope |(u'_pitch, u'_yaw)|, each plane's
    // sum phi_i'(s_j) q_i of its own modal coordinates, from the beam solutions' slopes
    // interpolated to the sample's time (not from the flight's loads)
    let v = Vehicle::default_booster();
    let t = trail_c_toward_the_north_east(&v);
    let peak = |u: &dyn Fn(f64, f64) -> f64| -> f64 {
        let mut top = 0.0f64;
        for x in &t.samples {
            let at = v.at(x.time_s);
            let y = x.yaw.as_ref().unwrap();
            for &s in &v.grid.mids {
                let slope =
                    |q: &[f64]| -> f64 { (0..t.modes).map(|i| at.slope(i, s) * q[i]).sum() };
                top = top.max(u(slope(&x.modal_m), slope(&y.modal_m)));
            }
        }
        top
    };
    let (pitch, yaw) = (peak(&|p, _| p.abs()), peak(&|_, y| y.abs()));
    let resultant = peak(&|p, y| p.hypot(y));
    assert!(resultant < 0.1, "resultant {resultant} rad");
    fires_on_the_resultant_alone((pitch, yaw, resultant), 1.0, |limit| {
        let c = TrustCriteria {
            max_elastic_slope_rad: limit,
            ..TrustCriteria::default()
        };
        deformation_warnings(&v, &t, &c, "slope")
    });
}

#[test]
fn crosswind_warnings_in_vertical_flight_are_the_tailwinds_named_for_the_yaw_plane() {
    // the 16 m gyro vehicle (its mode-1 limit cycle, the gimbal at its rate limit) held
    // vertical, through trail E as a tailwind and then as a crosswind, both in both
    // planes: the yaw plane is the pitch plane turned about the vertical, so the crosswind's
    // yaw-plane warnings must be the tailwind's pitch-plane warnings, named for the yaw
    // plane, with the same times and values (the slope and strain bounds read the
    // resultant, the same in both flights)
    let mut v = Vehicle::from_toml(&crate::common::gyro16_text(), "gyro16.toml").unwrap();
    let (_, duration) = v.control.kick.expect("a generated pitch program");
    v.control.kick = Some((0.0, duration));
    v.prepare("vertical gyro16").unwrap();
    let p = shipped_profile("trail-e.csv").unwrap().unwrap();
    let blowing = |east: f64, north: f64| {
        lvwind::wind::WindProfile::from_components(
            lvwind::wind::ProfileMetadata::default(),
            p.altitudes_m().to_vec(),
            p.speeds_m_s().iter().map(|w| w * east).collect(),
            p.speeds_m_s().iter().map(|w| w * north).collect(),
        )
        .unwrap()
    };
    let mut o = FlightOptions::default();
    o.model.wind_mode = lvwind::wind::WindMode::Vector { azimuth_deg: 90.0 };
    // to burnout, where the limit cycle is (the last wind held above the profile's top)
    o.above_profile_top = lvwind::flight::AboveProfileTop::Hold;
    o.relative_tolerance = 1e-10;
    o.absolute_tolerance = 1e-10;
    o.min_step_s = 1e-10;
    let c = TrustCriteria::default();
    let tail = assess(&v, &fly(&v, Some(&blowing(1.0, 0.0)), &o).unwrap(), &c);
    let cross = assess(&v, &fly(&v, Some(&blowing(0.0, 1.0)), &o).unwrap(), &c);
    let kinds = |w: &[lvwind::analysis::FlightWarning]| -> Vec<WarningKind> {
        w.iter().map(|x| x.kind).collect()
    };
    assert!(
        kinds(&tail).contains(&WarningKind::GrowingOscillation)
            && kinds(&tail).contains(&WarningKind::GimbalRateSaturation),
        "{tail:#?}"
    );
    assert!(
        !tail.iter().any(|w| w.quantity.starts_with("yaw plane")),
        "{tail:#?}"
    );
    let per_plane = |k: WarningKind| {
        matches!(
            k,
            WarningKind::GrowingOscillation
                | WarningKind::GimbalRateSaturation
                | WarningKind::GimbalDeflectionSaturation
        )
    };
    for w in &tail {
        // the yaw plane's coordinates are r_i and eta_k, as the time series name them
        let want = if per_plane(w.kind) {
            let q = w.quantity.replace("(q", "(r").replace("(xi", "(eta");
            format!("yaw plane: {q}")
        } else {
            w.quantity.clone()
        };
        let twin = cross
            .iter()
            .find(|x| x.kind == w.kind && x.quantity == want)
            .unwrap_or_else(|| panic!("no {want} in {cross:#?}"));
        assert!(
            (twin.time_s - w.time_s).abs() < 1e-9
                && (twin.value - w.value).abs() <= 1e-6 * w.value.abs(),
            "{w:#?} against {twin:#?}"
        );
        assert_eq!(twin.untrusted, w.untrusted);
    }
}
