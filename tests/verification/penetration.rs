//! Gust penetration against its oracles: the kinematics of a gust front sweeping along the
//! body, and the identity of the flights with and without it where the wind is uniform.
//!
//! - a wind uniform in altitude gives the same flight, to the bit, with penetration on and
//!   off (the extra angle is the difference of the wind-induced angles at the segment's and
//!   the reference point's altitude, zero there), while a measured profile does not;
//! - a step in the wind meets the nose first and the gimbal (body length)/(climb rate)
//!   later: each segment's angle of attack jumps at the first sample after the segment's own
//!   altitude h + (s - x_cg) sin(theta) passes the step, by the angle of the step's wind
//!   computed here from the state; without penetration the whole body jumps at once, when
//!   the reference point passes it;
//! - the loads still balance at both free ends while the front is on the body.

// The checks index parallel per-segment arrays (grid, angles) by one index, as the library
// does.
#![allow(clippy::needless_range_loop)]

use lvwind::flight::{
    bending_moments, fly, local_angles_of_attack, FlightOptions, Model, ModelOptions, StateLayout,
};
use lvwind::numerics::{Integrator, Tolerances};
use lvwind::vehicle::{Vehicle, DEFAULT_BOOSTER_TOML};
use lvwind::wind::{ProfileMetadata, WindProfile};

/// A profile of the in-plane wind `east` (m/s, a tailwind in magnitude mode) at the
/// altitudes `alt` (m).
fn profile(alt: &[f64], east: &[f64]) -> WindProfile {
    let north = vec![0.0; alt.len()];
    WindProfile::from_components(
        ProfileMetadata::default(),
        alt.to_vec(),
        east.to_vec(),
        north,
    )
    .unwrap()
}

fn options(gust_penetration: bool) -> FlightOptions {
    let mut o = FlightOptions::default();
    o.model.gust_penetration = gust_penetration;
    o
}

#[test]
fn a_wind_uniform_in_altitude_flies_the_same_with_and_without_penetration() {
    let v = Vehicle::default_booster();
    // 5 m/s from the pad to 30 km (a stronger wind at the pad is an angle of attack beyond
    // the flight's limit at lift-off): every segment sees the reference point's wind
    let uniform = profile(&[0.0, 30_000.0], &[5.0, 5.0]);
    let on = fly(&v, Some(&uniform), &options(true)).unwrap();
    let off = fly(&v, Some(&uniform), &options(false)).unwrap();
    assert!(on.options.model.gust_penetration && !off.options.model.gust_penetration);
    assert_eq!(on.samples.len(), off.samples.len());
    assert!(on.samples.len() > 1000, "{} samples", on.samples.len());
    for (a, b) in on.samples.iter().zip(&off.samples) {
        assert_eq!(a, b, "uniform wind: the flights part at {} s", a.time_s);
    }
    // the oracle is not blind: through a measured profile the two flights differ
    let e = crate::common::trail("trail-e.csv");
    let on = fly(&v, Some(&e), &options(true)).unwrap();
    let off = fly(&v, Some(&e), &options(false)).unwrap();
    let peak = |t: &lvwind::flight::Trajectory| crate::common::peak(t, |s| s.bending_moment_n_m);
    let (p_on, p_off) = (peak(&on), peak(&off));
    eprintln!("trail E peak moment at the station: on {p_on:.4e}, off {p_off:.4e} N m");
    assert!(
        (p_on / p_off - 1.0).abs() > 1e-4,
        "trail E: penetration changed the peak moment by only {:.2e}",
        p_on / p_off - 1.0
    );
}

/// The booster with no pitch kick: vertical all the way (the zero-lift program of a
/// vertical rise stays vertical).
fn vertical_booster() -> Vehicle {
    let text = DEFAULT_BOOSTER_TOML.replace("kick_deg = 2.75", "kick_deg = 0.0");
    assert_ne!(text, DEFAULT_BOOSTER_TOML, "the kick line moved");
    Vehicle::from_toml(&text, "vertical booster").unwrap()
}

/// The step gust: calm up to `STEP_M`, `STEP_WIND` m/s above it (over 1 cm).
const STEP_M: f64 = 3000.0;
const STEP_WIND: f64 = 10.0;
/// The sample period (s), the flight's default sample rate of 100 Hz.
const DT: f64 = 0.01;

fn step_profile() -> WindProfile {
    profile(
        &[0.0, STEP_M, STEP_M + 0.01, 30_000.0],
        &[0.0, 0.0, STEP_WIND, STEP_WIND],
    )
}

/// One sample of the flight through the step: time, state, the local angles of attack at
/// the segment midpoints.
struct StepSample {
    t: f64,
    x: Vec<f64>,
    alpha: Vec<f64>,
}

/// The flight of `v` through the step with penetration `on`, sampled every `DT` from a
/// little before the nose reaches the step until the gimbal is well past it.
fn through_the_step(v: &Vehicle, on: bool) -> Vec<StepSample> {
    let p = step_profile();
    let opts = ModelOptions {
        gust_penetration: on,
        ..ModelOptions::default()
    };
    let model = Model::new(v, Some(&p), opts);
    let tol = Tolerances {
        relative: 1e-8,
        absolute: model.state_scales().iter().map(|s| s * 1e-8).collect(),
        min_step_s: 1e-10,
        max_step_s: 0.01,
    };
    let mut it = Integrator::new(model.layout.len(), tol, 1e-3);
    let (mut t, mut x) = (0.0, model.initial_state());
    let mut dx = vec![0.0; model.layout.len()];
    let mut out = Vec::new();
    let length = v.length_m;
    for k in 1.. {
        let tt = k as f64 * DT;
        it.advance_to(&model, &mut t, &mut x, tt).unwrap();
        let h = x[StateLayout::Z];
        if h + length < STEP_M - 50.0 {
            continue;
        }
        let ev = model.evaluate(t, &x, &mut dx);
        out.push(StepSample {
            t,
            x: x.clone(),
            alpha: local_angles_of_attack(&ev),
        });
        if h - length > STEP_M + 50.0 {
            break;
        }
        assert!(tt < 200.0, "the flight never passed the step");
    }
    out
}

/// The first sample at which the angle of segment `j` jumps by more than `jump` (rad)
/// from the sample before.
fn first_jump(samples: &[StepSample], j: usize, jump: f64) -> usize {
    (1..samples.len())
        .find(|&k| (samples[k].alpha[j] - samples[k - 1].alpha[j]).abs() > jump)
        .unwrap_or_else(|| panic!("segment {j} never jumps by {jump:e} rad"))
}

/// The altitude (m) of station `s` (m from the gimbal) of the state `x` with the reference
/// point at station `xcg` (m): h + (s - x_cg) sin(theta), computed here.
fn station_altitude(x: &[f64], s: f64, xcg: f64) -> f64 {
    x[StateLayout::Z] + (s - xcg) * x[StateLayout::THETA].sin()
}

#[test]
fn a_step_gusts_front_sweeps_from_the_nose_to_the_gimbal_at_the_climb_rate() {
    let v = vertical_booster();
    let samples = through_the_step(&v, true);
    let g = &v.grid;
    let n = g.len();
    let (nose, aft) = (n - 1, 0);
    // the angle of the step's wind at the climb: about W / V at 200 m/s; the vehicle's own
    // response changes the angles by far less in one sample
    let k_mid = samples.len() / 2;
    let s = &samples[k_mid];
    let (u, vv) = (s.x[StateLayout::U], s.x[StateLayout::V]);
    let airspeed = u.hypot(vv);
    let jump = 0.25 * STEP_WIND / airspeed;
    let (k_nose, k_aft) = (
        first_jump(&samples, nose, jump),
        first_jump(&samples, aft, jump),
    );
    let cg = |k: usize| v.at(samples[k].t).cg_m;
    // each segment jumps at the first sample after its own altitude passes the step
    for (k, j) in [(k_nose, nose), (k_aft, aft)] {
        let (before, after) = (&samples[k - 1], &samples[k]);
        let s_j = g.mids[j];
        assert!(
            station_altitude(&before.x, s_j, cg(k - 1)) <= STEP_M + 0.01
                && station_altitude(&after.x, s_j, cg(k)) > STEP_M,
            "segment {j} jumped at {} s, at {:.3} m (the sample before at {:.3} m)",
            after.t,
            station_altitude(&after.x, s_j, cg(k)),
            station_altitude(&before.x, s_j, cg(k - 1))
        );
    }
    // the front takes L / h' from the nose to the gimbal: the time between the crossings of
    // the nose and the aft segment's midpoints within one sample, and so L / h' within one
    // sample and one segment
    let x = &samples[(k_nose + k_aft) / 2].x;
    let th = x[StateLayout::THETA];
    let climb = x[StateLayout::U] * th.sin() + x[StateLayout::V] * th.cos();
    let delay = samples[k_aft].t - samples[k_nose].t;
    let (span, length) = (g.mids[nose] - g.mids[aft], v.length_m);
    let expected = length / climb;
    eprintln!(
        "step front: nose at {:.2} s, gimbal at {:.2} s: {delay:.3} s; L / h' = {length:.1} m / {climb:.1} m/s = {expected:.3} s",
        samples[k_nose].t, samples[k_aft].t
    );
    assert!(expected > 10.0 * DT, "the front must cross several samples");
    assert!(
        (delay - span / climb).abs() <= DT,
        "front delay {delay:.4} s against (s_nose - s_aft) / h' {:.4} s",
        span / climb
    );
    assert!(
        (delay - expected).abs() <= DT + (length - span) / climb,
        "front delay {delay:.4} s against L / h' {expected:.4} s"
    );
    // while the front is on the body ahead of the reference point, every segment ahead of
    // it takes the step's wind and none behind it does: the local angle less the calm air's
    // (the same state with no wind) against the step wind's angle computed here
    let k_front = (k_nose..k_aft)
        .rev()
        .find(|&k| samples[k].x[StateLayout::Z] < STEP_M)
        .unwrap();
    let sf = &samples[k_front];
    let calm_model = Model::new(&v, None, ModelOptions::default());
    let mut dx = vec![0.0; sf.x.len()];
    let calm = local_angles_of_attack(&calm_model.evaluate(sf.t, &sf.x, &mut dx));
    let (th, u, vv) = (
        sf.x[StateLayout::THETA],
        sf.x[StateLayout::U],
        sf.x[StateLayout::V],
    );
    let xcg = v.at(sf.t).cg_m;
    let angle = |w: f64| (-(vv + w * th.sin())).atan2(u - w * th.cos());
    let (mut ahead, mut behind) = (0, 0);
    for j in 0..n {
        let hj = station_altitude(&sf.x, g.mids[j], xcg);
        let got = sf.alpha[j] - calm[j];
        if hj <= STEP_M {
            behind += 1;
            assert!(
                got == 0.0,
                "segment {j} at {hj:.2} m: extra angle {got:e} in calm air"
            );
        } else if hj > STEP_M + 0.01 {
            ahead += 1;
            let want = angle(STEP_WIND) - angle(0.0);
            assert!(
                (got - want).abs() < 1e-9 * want.abs(),
                "segment {j} at {hj:.2} m: extra angle {got:e} against {want:e}"
            );
        }
    }
    assert!(
        ahead > 5 && behind > 5,
        "the front at {} s: {ahead} segments ahead, {behind} behind",
        sf.t
    );
    // the resultants the equations of motion take are the sums of the distributed normal
    // load the loads take, n_j = q S (C_cone w_cone,j + C_cyl w_cyl,j) alpha_j, while the
    // front is on the body (the extra angles through the same segments)
    let step = step_profile();
    let model_on = Model::new(&v, Some(&step), ModelOptions::default());
    let mut worst = [0.0f64; 2];
    for sm in &samples[k_nose..=k_aft] {
        let ev = model_on.evaluate(sm.t, &sm.x, &mut dx);
        let qs = ev.dynamic_pressure_pa * v.reference_area_m2();
        let [c_cone, c_cyl] = ev.normal_force_slopes;
        let xcg = ev.vehicle_at.cg_m;
        let (mut normal, mut moment) = (0.0, 0.0);
        for j in 0..n {
            let nj = qs * (c_cone * g.cone_weight[j] + c_cyl * g.cylinder_weight[j]) * sm.alpha[j];
            normal += nj;
            moment += (g.mids[j] - xcg) * nj;
        }
        worst[0] = worst[0].max((normal / ev.normal_force_n - 1.0).abs());
        worst[1] = worst[1].max((moment / ev.aerodynamic_moment_n_m - 1.0).abs());
    }
    eprintln!(
        "step front: sums of the distributed load against N and M: {:.2e}, {:.2e}",
        worst[0], worst[1]
    );
    assert!(worst[0] < 1e-9 && worst[1] < 1e-9, "{worst:?}");
    // the loads close at both free ends while the front is on the body, within 1 % of the
    // peaks (measured 0.31 % and 0.17 %): the remainder is the quadrature of the distributed
    // loads against the equations' integrals (docs/equations.md, "Free-end balance"), which
    // the sudden load of a step makes larger than along a measured profile (0.05 %), and
    // which the flight without penetration shows as well when its reference point meets the
    // step (0.55 % and 0.22 % in the same window)
    let (m0, v0) = free_end_residuals(&model_on, &samples[k_nose..=k_aft]);
    eprintln!("step front on the body: BM(0) {m0:.2e} of the peak, V(0) - T sin psi {v0:.2e}");
    assert!(m0 < 1e-2 && v0 < 1e-2, "free ends: {m0:.2e}, {v0:.2e}");
    let off = through_the_step(&v, false);
    let off_model = Model::new(
        &v,
        Some(&step),
        ModelOptions {
            gust_penetration: false,
            ..ModelOptions::default()
        },
    );
    let (m0, v0) = free_end_residuals(&off_model, &off[k_nose..=k_aft]);
    eprintln!(
        "penetration off, same window: BM(0) {m0:.2e} of the peak, V(0) - T sin psi {v0:.2e}"
    );
    assert!(
        m0 < 1e-2 && v0 < 1e-2,
        "free ends, penetration off: {m0:.2e}, {v0:.2e}"
    );
}

/// The largest free-end residuals of the loads of `model` at the states of `samples`:
/// |BM(0)| / peak |BM| and |V(0) - T sin psi| / peak |V| (the nose tip exactly zero).
fn free_end_residuals(model: &Model, samples: &[StepSample]) -> (f64, f64) {
    let mut dx = vec![0.0; model.layout.len()];
    let (mut m0, mut v0, mut pk_m, mut pk_v) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for sm in samples {
        let ev = model.evaluate(sm.t, &sm.x, &mut dx);
        let bm = bending_moments(&ev);
        let (m, sh) = (&bm.force_summation_n_m, &bm.shear_force_n);
        pk_m = m.iter().fold(pk_m, |a, b| a.max(b.abs()));
        pk_v = sh.iter().fold(pk_v, |a, b| a.max(b.abs()));
        m0 = m0.max(m[0].abs());
        v0 = v0.max((sh[0] + ev.thrust_lateral_n).abs());
        assert_eq!(*m.last().unwrap(), 0.0);
    }
    (m0 / pk_m, v0 / pk_v)
}

#[test]
fn without_penetration_the_whole_body_meets_a_step_gust_at_once() {
    let v = vertical_booster();
    let samples = through_the_step(&v, false);
    let n = v.grid.len();
    let s = &samples[samples.len() / 2];
    let jump = 0.25 * STEP_WIND / s.x[StateLayout::U].hypot(s.x[StateLayout::V]);
    let (k_nose, k_aft) = (
        first_jump(&samples, n - 1, jump),
        first_jump(&samples, 0, jump),
    );
    assert_eq!(
        k_nose, k_aft,
        "without penetration nose and gimbal jump together"
    );
    // when the reference point passes the step
    let k = k_nose;
    assert!(samples[k - 1].x[StateLayout::Z] <= STEP_M + 0.01);
    assert!(samples[k].x[StateLayout::Z] > STEP_M);
}
