//! The static-aeroelastic reference flight and the decomposition of the load, against
//! independent oracles: a direct static solve of the modal equations assembled by hand from
//! the vehicle's mode data, the resonance of a sinusoidal wind whose encounter frequency
//! sits on the first mode, and the three flights' own moments sample by sample.

// the sums index parallel arrays (modes, tanks, segments) by the same index, as the library does
#![allow(clippy::needless_range_loop)]

use crate::common::{self, trail};
use lvwind::analysis;
use lvwind::flight::{FlightOptions, Sample, Trajectory};
use lvwind::study::{self, fly_decomposed};
use lvwind::vehicle::Snapshot;
use lvwind::vehicle::Vehicle;
use lvwind::wind::{ProfileMetadata, WindMode, WindProfile};
use nalgebra::{DMatrix, DVector};

/// The elastic coordinates (q_1..q_n, xi_1..xi_m) in static equilibrium at the state of
/// sample `s`, solved directly from the modal and slosh stiffness equations assembled here
/// from the snapshot's mode data by segment sums (not through lvwind's dynamics):
///
/// - mode i: M_i w_i^2 q_i = Q_i(q) + T_lat phi_i(0) + sum_k m_k a_x phi_i'(s_k) y_k
///   - sum_k m_k phi_i(s_k) (a_lat + d_k theta'')
/// - slosh k: m_k w_k^2 xi_k = -m_k (a_lat + d_k theta'') [+ m_k a_x sigma_k, the reciprocal
///   couple, when `reciprocal`]
///
/// with the segment aerodynamics n_j = q S C_N_alpha,j (alpha_t + sum phi_i'(s_j) q_i -
/// theta' (s_j - x_cg) / V), the thrust T at psi = delta - sum phi_i'(0) q_i (linearized),
/// a_lat = (T_lat + N) / m the lateral specific force (gravity cancels), theta'' = (M_aero +
/// M_thrust + a_x S1) / I, y_k = sum phi_i(s_k) q_i + xi_k and w_k^2 a_x times the tank's
/// frequency factor. The system is linear: assembled column by column and solved.
fn direct_static_solve(v: &Vehicle, snap: &Snapshot, s: &Sample, reciprocal: bool) -> Vec<f64> {
    let n = snap.modes;
    let ns = snap.slosh.len();
    let (c_cone, c_cyl, _) = v.aero.coefficients(s.mach);
    let qs = s.dynamic_pressure_pa * v.reference_area_m2();
    let (m, xcg, inertia) = (
        snap.mass.mass_kg,
        snap.mass.cg_station_m,
        snap.mass.pitch_inertia_kg_m2,
    );
    let thd = s.pitch_rate_rad_s;
    let thrust = s.thrust_n;
    let ax = (thrust * s.gimbal_rad.cos() - s.drag_n) / m;
    let g = &v.grid;
    let residual = |z: &[f64]| -> Vec<f64> {
        let q = &z[..n];
        let xi = &z[n..];
        let (mut normal, mut moment) = (0.0, 0.0);
        let mut gen = vec![0.0; n];
        for j in 0..g.len() {
            let sj = g.mids[j];
            let mut alpha = s.alpha_total_rad - thd * (sj - xcg) / s.airspeed_m_s;
            for i in 0..n {
                alpha += snap.slope_mid[i][j] * q[i];
            }
            let nj = qs * (c_cone * g.cone_weight[j] + c_cyl * g.cylinder_weight[j]) * alpha;
            normal += nj;
            moment += (sj - xcg) * nj;
            for i in 0..n {
                gen[i] += snap.phi_mid[i][j] * nj;
            }
        }
        let sigma: f64 = (0..n).map(|i| snap.gimbal[i][1] * q[i]).sum();
        let ug: f64 = (0..n).map(|i| snap.gimbal[i][0] * q[i]).sum();
        let psi = s.gimbal_rad - sigma;
        let t_lat = -thrust * psi;
        let m_thrust = xcg * thrust * psi - ug * thrust;
        let y: Vec<f64> = (0..ns)
            .map(|k| (0..n).map(|i| snap.slosh[k].phi[i] * q[i]).sum::<f64>() + xi[k])
            .collect();
        let s1: f64 = (0..ns).map(|k| snap.slosh[k].mass_kg * y[k]).sum();
        let a_lat = (t_lat + normal) / m;
        let thdd = (moment + m_thrust + ax * s1) / inertia;
        let mut r = vec![0.0; n + ns];
        for i in 0..n {
            let w = snap.frequency_rad_s[i];
            let mut load = gen[i] + t_lat * snap.gimbal[i][0];
            for k in 0..ns {
                let sk = &snap.slosh[k];
                let dk = sk.station_m - xcg;
                load += sk.mass_kg * ax * sk.slope[i] * y[k]
                    - sk.mass_kg * sk.phi[i] * (a_lat + dk * thdd);
            }
            r[i] = snap.generalized_mass_kg[i] * w * w * q[i] - load;
        }
        for k in 0..ns {
            let sk = &snap.slosh[k];
            let dk = sk.station_m - xcg;
            let wk2 = sk.frequency_squared_per_accel * ax;
            let mut load = -sk.mass_kg * (a_lat + dk * thdd);
            if reciprocal {
                let sigma_k: f64 = (0..n).map(|i| sk.slope[i] * q[i]).sum();
                load += sk.mass_kg * ax * sigma_k;
            }
            r[n + k] = sk.mass_kg * wk2 * xi[k] - load;
        }
        r
    };
    let dim = n + ns;
    let r0 = residual(&vec![0.0; dim]);
    let mut k = DMatrix::zeros(dim, dim);
    for j in 0..dim {
        let mut e = vec![0.0; dim];
        e[j] = 1.0;
        let rj = residual(&e);
        for i in 0..dim {
            k[(i, j)] = rj[i] - r0[i];
        }
    }
    let z = k
        .lu()
        .solve(&(-DVector::from_vec(r0)))
        .expect("a regular stiffness");
    z.iter().copied().collect()
}

#[test]
fn static_reference_matches_a_direct_static_solve_at_three_frozen_times() {
    let v = Vehicle::default_booster();
    let p = trail("trail-e.csv");
    // the hand-assembled equations carry no P-delta (the geometric stiffness of the axial
    // compression and the drag's moment, checked by tests/verification/oracles.rs): switched off here, so
    // that both sides solve the same statics
    let mut o = study::static_elastic_options(&FlightOptions::default());
    o.model.p_delta = false;
    // nor gust penetration (each segment's wind at its own altitude, checked by
    // tests/verification/penetration.rs and the power balance of oracles.rs): the
    // hand-assembled aerodynamics take the CG's angle of attack
    o.model.gust_penetration = false;
    let t = lvwind::flight::fly(&v, Some(&p), &o).unwrap();
    assert_eq!(
        (t.modes, t.slosh),
        (3, 2),
        "the reference carries the elastic coordinates"
    );
    let mut checked = 0;
    for want in [40.0, 60.0, 75.0] {
        let snap = v
            .snapshots
            .iter()
            .min_by(|a, b| (a.time_s - want).abs().total_cmp(&(b.time_s - want).abs()))
            .unwrap();
        let s = t
            .samples
            .iter()
            .find(|s| (s.time_s - snap.time_s).abs() < 1e-9)
            .unwrap_or_else(|| panic!("no sample at the snapshot time {} s", snap.time_s));
        let z = direct_static_solve(&v, snap, s, true);
        let got: Vec<f64> = (0..3)
            .map(|i| s.modal_m[i])
            .chain((0..2).map(|k| s.slosh_m[k]))
            .collect();
        eprintln!(
            "t = {:.1} s: direct {z:?}\n            flight {got:?}",
            s.time_s
        );
        for (j, (a, b)) in got.iter().zip(&z).enumerate() {
            assert!(
                (a - b).abs() <= 0.01 * b.abs(),
                "t = {} s, coordinate {j}: static reference {a:.6e}, direct solve {b:.6e}",
                s.time_s
            );
        }
        // the elastic accelerations of the reference are zero: the mode and slosh rates
        // stay zero
        assert!(s.modal_rate_m_s.iter().all(|x| *x == 0.0));
        checked += 1;
    }
    assert_eq!(checked, 3);
}

/// A wind of `amplitude` (m/s) varying as a sine of altitude with wavelength `wavelength_m`
/// between `bottom_m` and `top_m` (a whole number of wavelengths, zero outside), flown in
/// azimuth mode so it is signed; the profile runs to 20 km.
fn sinusoid(amplitude: f64, wavelength_m: f64, bottom_m: f64, top_m: f64) -> WindProfile {
    let dz = wavelength_m / 40.0;
    let mut h = vec![0.0];
    let mut z = bottom_m;
    while z <= top_m + 1e-9 {
        h.push(z);
        z += dz;
    }
    h.push(20_000.0);
    let east: Vec<f64> = h
        .iter()
        .map(|&z| {
            if z > bottom_m && z < top_m {
                amplitude * (2.0 * std::f64::consts::PI * (z - bottom_m) / wavelength_m).sin()
            } else {
                0.0
            }
        })
        .collect();
    let north = vec![0.0; h.len()];
    WindProfile::from_components(
        ProfileMetadata {
            name: format!("sinusoid {wavelength_m:.0} m"),
            ..Default::default()
        },
        h,
        east,
        north,
    )
    .unwrap()
}

/// A smooth jet: a Gaussian of `peak` m/s at 11 km, 3 km wide (standard deviation).
fn smooth_jet(peak: f64) -> WindProfile {
    let h: Vec<f64> = (0..=200).map(|i| 100.0 * i as f64).collect();
    let east: Vec<f64> = h
        .iter()
        .map(|&z| peak * (-0.5 * ((z - 11_000.0) / 3_000.0).powi(2)).exp())
        .collect();
    let north = vec![0.0; h.len()];
    WindProfile::from_components(
        ProfileMetadata {
            name: "smooth jet".into(),
            ..Default::default()
        },
        h,
        east,
        north,
    )
    .unwrap()
}

fn azimuth_east() -> FlightOptions {
    let mut o = FlightOptions::default();
    o.model.wind_mode = WindMode::Azimuth { azimuth_deg: 90.0 };
    o
}

fn amplification(v: &Vehicle, p: &WindProfile) -> (f64, f64) {
    let (_, r) = fly_decomposed(v, Some(p), &azimuth_east()).unwrap();
    let d = r.decomposition;
    (d.dynamic_amplification, d.static_aeroelastic_factor)
}

#[test]
fn a_sinusoid_on_the_first_mode_amplifies_more_than_a_long_one_and_a_smooth_jet() {
    // 15 ft/s between 25,000 and 50,000 ft: at 500 ft (152 m) the vehicle, climbing at
    // 367 m/s at max q (75 s, 39,000 ft), meets it at 2.41 Hz, on the first mode (2.39 Hz
    // at 75 s); at 4,000 ft at 0.30 Hz, far below it.
    let ft = lvwind::units::FT;
    let v = Vehicle::default_booster();
    let (a500, s500) = amplification(
        &v,
        &sinusoid(15.0 * ft, 500.0 * ft, 25_000.0 * ft, 50_000.0 * ft),
    );
    let (a4000, s4000) = amplification(
        &v,
        &sinusoid(15.0 * ft, 4_000.0 * ft, 25_000.0 * ft, 50_000.0 * ft),
    );
    let (ajet, sjet) = amplification(&v, &smooth_jet(60.0));
    eprintln!(
        "dynamic amplification: 500 ft {a500:.4} (static factor {s500:.4}), 4,000 ft {a4000:.4} \
         ({s4000:.4}), smooth jet {ajet:.4} ({sjet:.4})"
    );
    assert!(
        a500 - 1.0 > 3.0 * (a4000 - 1.0).abs().max(0.01),
        "resonant {a500} vs long wavelength {a4000}"
    );
    assert!(
        a500 - 1.0 > 3.0 * (ajet - 1.0).abs().max(0.01),
        "resonant {a500} vs smooth jet {ajet}"
    );
    assert!((ajet - 1.0).abs() < 0.01, "smooth jet: {ajet}");
}

fn check_parts_against_the_flights(
    f: &Trajectory,
    s: &Trajectory,
    r: &Trajectory,
    d: &lvwind::analysis::Decomposition,
) -> f64 {
    assert!(d.samples + 1 >= f.samples.len().min(s.samples.len()).min(r.samples.len()));
    let mut worst: f64 = 0.0;
    for (j, p) in d.series.iter().enumerate() {
        let (a, b, c) = (&f.samples[j], &s.samples[j], &r.samples[j]);
        assert_eq!(p.time_s, a.time_s);
        assert_eq!(p.flexible_n_m, a.bending_moment_n_m);
        assert_eq!(p.static_elastic_n_m, b.bending_moment_n_m);
        assert_eq!(p.rigid_n_m, c.bending_moment_n_m);
        assert_eq!(
            p.dynamic_increment_n_m,
            a.bending_moment_n_m - f.static_on_trajectory[j].bending_moment_n_m
        );
        assert_eq!(
            p.dynamic_increment_two_flight_n_m,
            a.bending_moment_n_m - b.bending_moment_n_m
        );
        assert_eq!(
            c.slosh_relative_moment_n_m, 0.0,
            "the rigid flight has no slosh"
        );
        let sum = p.rigid_n_m
            + p.static_aeroelastic_increment_n_m
            + p.dynamic_modal_increment_n_m
            + p.slosh_n_m;
        let scale = a
            .bending_moment_n_m
            .abs()
            .max(1e-9 * d.peak_flexible_n_m.value.abs());
        worst = worst.max((sum - a.bending_moment_n_m).abs() / scale);
    }
    worst
}

#[test]
fn the_decomposition_adds_up_to_the_flexible_moment_at_every_sample() {
    let v = Vehicle::default_booster();
    for name in ["trail-e.csv", "trail-g.csv"] {
        let p = trail(name);
        let (f, refs) = fly_decomposed(&v, Some(&p), &FlightOptions::default()).unwrap();
        let (s, r) = (refs.static_elastic, refs.rigid);
        let worst = check_parts_against_the_flights(&f, &s, &r, &refs.decomposition);
        eprintln!("{name}: largest relative error of the sum {worst:.2e}");
        assert!(worst < 1e-6, "{name}: the parts miss M_f by {worst:e}");
        let d = refs.decomposition.clone();
        assert!((d.largest_sum_error() - worst).abs() < 1e-12);
        // the ratios are those of the flights' own peaks
        let peak = |t: &Trajectory| {
            t.samples
                .iter()
                .map(|x| x.bending_moment_n_m.abs())
                .fold(0.0, f64::max)
        };
        assert!((d.static_aeroelastic_factor - peak(&s) / peak(&r)).abs() < 1e-12);
        assert!((d.dynamic_amplification - peak(&f) / peak(&s)).abs() < 1e-12);
        // the fractions at the peak add up to one
        let pk = d.peak;
        let total = pk.rigid_fraction
            + pk.static_aeroelastic_fraction
            + pk.dynamic_modal_fraction
            + pk.slosh_fraction;
        assert!(
            (total - 1.0).abs() < 1e-9,
            "{name}: fractions sum to {total}"
        );
    }
}

#[test]
fn run_writes_the_decomposition_into_summary_and_timeseries() {
    let dir = common::TempDir::new("decomposition-run");
    let out = dir.path().join("out");
    let text = common::ok(
        common::lvwind([
            "run",
            "--profile",
            "profiles/trail-c.csv",
            "--no-record",
            "--out",
            out.to_str().unwrap(),
        ]),
        "run",
    );
    assert!(text.contains("static aeroelastic factor"), "{text}");
    assert!(text.contains("dynamic amplification"), "{text}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let d = &json["decomposition"];
    let saf = d["static_aeroelastic_factor"].as_f64().unwrap();
    let da = d["dynamic_amplification"].as_f64().unwrap();
    assert!(
        (1.02..1.2).contains(&saf) && (0.95..1.2).contains(&da),
        "{d}"
    );
    // no key with two meanings: dynamic_amplification is flexible/static-elastic only, and
    // the whole elastic increment over the rigid peak has its own name; both against the
    // summary's own peaks
    assert!(
        json.get("dynamic_amplification").is_none(),
        "the old top-level key"
    );
    let peak = |k: &str| json[k]["value"].as_f64().unwrap().abs();
    let inc = json["elastic_increment_fraction"].as_f64().unwrap();
    let (mf, mr) = (
        peak("peak_bending_moment_n_m"),
        peak("rigid_peak_bending_moment_n_m"),
    );
    assert!(
        (inc - (mf / mr - 1.0)).abs() < 1e-12,
        "{inc} vs {mf} / {mr} - 1"
    );
    let ms = d["peak_static_elastic_n_m"]["value"]
        .as_f64()
        .unwrap()
        .abs();
    assert!((da - mf / ms).abs() < 1e-12, "{da} vs {mf} / {ms}");
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    };
    let (cf, cs, cd, ce) = (
        col("bending_moment_n_m"),
        col("bending_moment_static_elastic_on_trajectory_n_m"),
        col("dynamic_increment_n_m"),
        col("dynamic_increment_envelope_n_m"),
    );
    let (cs2, cd2) = (
        col("bending_moment_static_elastic_n_m"),
        col("dynamic_increment_two_flight_n_m"),
    );
    let mut rows = 0;
    for line in csv.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        if f[cs].is_empty() {
            continue;
        }
        let x = |c: usize| f[c].parse::<f64>().unwrap();
        assert!((x(cf) - x(cs) - x(cd)).abs() <= 1e-6 * x(cf).abs().max(1.0));
        assert!((x(cf) - x(cs2) - x(cd2)).abs() <= 1e-6 * x(cf).abs().max(1.0));
        assert!(x(ce) >= x(cd).abs());
        rows += 1;
    }
    assert!(rows > 1000, "{rows} rows with the decomposition");
}

#[test]
fn envelope_holds_the_largest_magnitude_within_the_window() {
    let t: Vec<f64> = (0..100).map(|i| 0.01 * i as f64).collect();
    let x: Vec<f64> = t
        .iter()
        .map(|&t| (2.0 * std::f64::consts::PI * 2.0 * t).sin())
        .collect();
    let e = analysis::envelope(&t, &x, |_| 0.25 + 1e-9);
    // a 2 Hz sine: within a quarter second either side there is always a crest
    for j in 25..75 {
        assert!(e[j] > 0.99, "envelope {} at {}", e[j], t[j]);
    }
    for j in 0..100 {
        assert!(e[j] >= x[j].abs());
    }
}

#[test]
fn envelope_equals_the_direct_maximum_over_every_window() {
    // the definition, sample by sample, against the linear-time envelope: a half width that
    // changes slowly (the queue's case) and one that jumps back and forth (windows that move
    // back, scanned directly), over a signal with repeated and negative values
    let n = 3000;
    let t: Vec<f64> = (0..n).map(|i| 0.004 * i as f64).collect();
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let k = (i * 7919 % 1009) as f64;
            ((k / 100.0).sin() * 3.0).round() / 3.0 - 0.1 * (i % 5) as f64
        })
        .collect();
    let direct = |hw: &dyn Fn(usize) -> f64| -> Vec<f64> {
        (0..n)
            .map(|j| {
                (0..n)
                    .filter(|&i| (t[i] - t[j]).abs() <= hw(j))
                    .map(|i| x[i].abs())
                    .fold(0.0, f64::max)
            })
            .collect()
    };
    let slow = |j: usize| 0.25 / (2.0 + 0.5 * j as f64 / n as f64);
    let jumpy = |j: usize| if j % 3 == 0 { 0.3 } else { 0.02 };
    assert_eq!(analysis::envelope(&t, &x, slow), direct(&slow));
    assert_eq!(analysis::envelope(&t, &x, jumpy), direct(&jumpy));
}

#[test]
fn the_one_trajectory_increment_vanishes_where_the_structure_is_in_static_equilibrium() {
    // A flight whose elastic freedoms are in static equilibrium at every sample (the
    // static-aeroelastic reference itself, through trail C) has no dynamic response: the
    // static solve on its own state must give back its moment, to the reference's own solve
    // tolerance (1e-6 of the elastic coordinates) and not more.
    let v = Vehicle::default_booster();
    let p = trail("trail-c.csv");
    let mut o = study::static_elastic_options(&FlightOptions::default());
    o.static_on_trajectory = true;
    let flight = lvwind::flight::fly(&v, Some(&p), &o).unwrap();
    assert_eq!(flight.static_on_trajectory.len(), flight.samples.len());
    let peak = common::peak(&flight, |s| s.bending_moment_n_m).abs();
    let worst = flight
        .samples
        .iter()
        .zip(&flight.static_on_trajectory)
        .map(|(s, st)| (s.bending_moment_n_m - st.bending_moment_n_m).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "static flight through trail C: largest |M_s - M_s1| {worst:.3e} N m, {:.2e} of the peak {peak:.0} N m",
        worst / peak
    );
    assert!(worst < 1e-6 * peak, "{worst} N m against {peak} N m");
}

/// The one-trajectory decomposition of the booster through `name` (None: calm air).
fn decomposed(name: Option<&str>) -> (Trajectory, analysis::Decomposition) {
    let v = Vehicle::default_booster();
    let p = name.map(trail);
    let (f, r) = fly_decomposed(&v, p.as_ref(), &FlightOptions::default()).unwrap();
    (f, r.decomposition)
}

#[test]
fn one_trajectory_increment_holds_no_trajectory_drift_on_trail_f() {
    // The two-flight increment M_f - M_s subtracts two separately flown trajectories, which
    // part slowly: on trail F its content below 0.5 Hz reaches 2.8 % of the peak. Measured
    // on the flight's own trajectory, what is left below 0.5 Hz is the slosh's leak through
    // the filter's skirt, at most 0.5 % of the peak (issue 25).
    let (_, d) = decomposed(Some("trail-f.csv"));
    assert_eq!(d.increment_basis, analysis::IncrementBasis::OneTrajectory);
    let low = &d.bands[0];
    assert_eq!(low.name, "below 0.5 Hz");
    let peak = d.peak_flexible_n_m.value.abs();
    let times: Vec<f64> = d.series.iter().map(|p| p.time_s).collect();
    let two: Vec<f64> = d
        .series
        .iter()
        .map(|p| p.dynamic_increment_two_flight_n_m)
        .collect();
    let two_low = lvwind::numerics::band_split(&two, 100.0, &[0.5]).unwrap();
    let two_low = two_low[0].iter().fold(0.0f64, |m, x| m.max(x.abs()));
    eprintln!(
        "trail F, below 0.5 Hz: one trajectory {:.3} % of the peak, two flights {:.3} % ({} samples to {:.1} s)",
        100.0 * low.peak_fraction,
        100.0 * two_low / peak,
        times.len(),
        times.last().unwrap()
    );
    assert!(low.peak_fraction <= 0.005, "{}", low.peak_fraction);
    assert!(
        two_low / peak > 0.02,
        "the two-flight drift is gone: {}",
        two_low / peak
    );
    // the bands add up to the increment at every sample
    for (j, p) in d.series.iter().enumerate() {
        let sum: f64 = d.band_series.iter().map(|b| b[j]).sum();
        assert!((sum - p.dynamic_increment_n_m).abs() < 1e-6, "{j}");
    }
}

#[test]
fn calm_air_rings_the_modes_five_times_less_than_the_old_pitch_program() {
    // The old program's rate steps (+-0.55 deg/s at 15, 20 and 23 s) rang mode 1 to an
    // increment of 11.1 kN m at the load station in calm air, the largest of the flight.
    // The rounded program (control::guidance) must leave at most a fifth of that.
    let (_, d) = decomposed(None);
    let worst = d.peak_dynamic_increment_n_m;
    eprintln!(
        "calm air: largest dynamic increment {:.0} N m at {:.1} s (two flights {:.0} N m)",
        worst.value, worst.time_s, d.peak_dynamic_increment_two_flight_n_m.value
    );
    assert!(worst.value.abs() < 11_100.0 / 5.0, "{worst:?}");
}

#[test]
fn the_bands_are_scipy_butterworth_filters() {
    // The bands' low-passes against scipy.signal.butter(4, f, fs) and sosfiltfilt with
    // padtype=None, on the increment of trail E.
    let Some(py) = common::python_with("scipy, numpy", "the_bands_are_scipy_butterworth_filters")
    else {
        return;
    };
    let (_, d) = decomposed(Some("trail-e.csv"));
    let x: Vec<f64> = d.series.iter().map(|p| p.dynamic_increment_n_m).collect();
    let edges: Vec<f64> = d.bands.iter().filter_map(|b| b.high_hz).collect();
    let script = r#"
import json, sys
import numpy as np
from scipy import signal
d = json.load(sys.stdin)
x = np.array(d["x"])
out, below = [], np.zeros_like(x)
for e in d["edges"]:
    low = signal.sosfiltfilt(signal.butter(4, e, fs=100.0, output="sos"), x, padtype=None)
    out.append((low - below).tolist())
    below = low
out.append((x - below).tolist())
print(json.dumps(out))
"#;
    let want = common::python_json(&py, script, &serde_json::json!({"x": x, "edges": edges}));
    let want = want.as_array().unwrap();
    assert_eq!(want.len(), d.band_series.len());
    let scale = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (k, (ours, theirs)) in d.band_series.iter().zip(want).enumerate() {
        let theirs = theirs.as_array().unwrap();
        let worst = ours
            .iter()
            .zip(theirs)
            .map(|(a, b)| (a - b.as_f64().unwrap()).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "band {} ({}): largest difference {worst:.2e} N m",
            k, d.bands[k].name
        );
        assert!(worst < 1e-9 * scale, "band {k}: {worst}");
    }
}
