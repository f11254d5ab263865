//! The yaw plane's frozen-time linear analysis (a flight in both planes, the vector wind)
//! against the oracles of its symmetry with the pitch plane, python-control on its own
//! exported matrices, and the integrated nonlinear flight:
//!
//! - in vertical flight in calm air the yaw plane is the pitch plane turned 90 degrees about
//!   the vertical: its A, B, C, D equal the pitch plane's, and python-control finds the same
//!   margins in the two planes' exported loops;
//! - pitched over, the normal gravity gives one entry, dv'/dtheta = dw'/dpsi = g sin(theta),
//!   alike in both planes; the rest of A differs only by the pitch plane's gravity-turn
//!   reference (with its pitch rate, trim angle of attack, deflections and controller states
//!   set to zero the two planes' A are equal), and the wind input by the tailwind's normal
//!   share sin(theta);
//! - closing the yaw loop algebraically equals differencing the flown (closed) model;
//! - a sinusoidal crosswind flown through the nonlinear two-plane flight loads the yaw plane
//!   as the crosswind-to-moment frequency response says;
//! - `lvwind stability --wind-mode vector` exports the yaw plane's matrices, on which
//!   python-control finds the margins the command reports, and records its margins;
//! - the control-margin check of a flight in both planes judges the yaw loop too.

use crate::common;
use lvwind::flight::{self, FlightOptions, Model, StateLayout};
use lvwind::linear::{self, AnalysisOptions, Freedom, LinearizeOptions, Loop, Plane, StateSpace};
use lvwind::numerics::{Integrator, OdeSystem, Tolerances};
use lvwind::vehicle::Vehicle;
use lvwind::wind::WindMode;
use nalgebra::DMatrix;
use std::f64::consts::PI;

const VECTOR: WindMode = WindMode::Vector { azimuth_deg: 90.0 };

/// The flight options of a flight in both planes.
fn two_plane_options() -> FlightOptions {
    let mut o = FlightOptions::default();
    o.model.wind_mode = VECTOR;
    o
}

/// The booster with its pitch program held vertical (no kick).
fn vertical_booster() -> Vehicle {
    let mut v = Vehicle::default_booster();
    let (_, duration) = v.control.kick.expect("the booster's program is generated");
    v.control.kick = Some((0.0, duration));
    v.prepare("x").unwrap();
    v
}

/// The largest |a - b| entry over the largest |a| entry of its row.
fn row_relative(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    assert_eq!(a.shape(), b.shape());
    let mut m: f64 = 0.0;
    for r in 0..a.nrows() {
        let scale = a.row(r).amax().max(1e-300);
        for c in 0..a.ncols() {
            m = m.max((a[(r, c)] - b[(r, c)]).abs() / scale);
        }
    }
    m
}

/// The two planes' open loops of `model` at `x` and `t`.
fn open_loops(model: &Model, x: &[f64], t: f64) -> (StateSpace, StateSpace) {
    (
        linear::linearize_open_plane(model, x, t, 1e-5, Plane::Pitch),
        linear::linearize_open_plane(model, x, t, 1e-5, Plane::Yaw),
    )
}

#[test]
fn in_vertical_flight_the_yaw_plane_linear_model_is_the_pitch_planes() {
    let v = vertical_booster();
    let o = two_plane_options();
    let times = [0.0, 30.0, 60.0, 90.0, 120.0];
    let model = Model::new(&v, None, o.model);
    let mut rigid_options = o.model;
    rigid_options.response = flight::Response::Rigid;
    let rigid = Model::new(&v, None, rigid_options);
    let states = linear::reference_states(&v, None, &o, &times).unwrap();
    for (t, x) in times.iter().zip(&states) {
        let (p, y) = open_loops(&model, x, *t);
        let xr = linear::map_state(&model.layout, x, &rigid.layout);
        let (pr, yr) = open_loops(&rigid, &xr, *t);
        let d = [
            row_relative(&p.a, &y.a),
            row_relative(&p.b, &y.b),
            row_relative(&p.c, &y.c),
            row_relative(&p.d, &y.d),
            row_relative(&pr.a, &yr.a),
            row_relative(&pr.c, &yr.c),
        ];
        eprintln!(
            "t = {t} s: yaw against pitch, A {:.1e}, B {:.1e}, C {:.1e}, D {:.1e}; rigid A {:.1e}, C {:.1e}",
            d[0], d[1], d[2], d[3], d[4], d[5]
        );
        // measured at most 2.0e-11 (A), 9.0e-14 (B), 8.2e-10 (C): the two planes' steps
        // differ (theta near pi/2 against psi = 0), the truncation error with them. D to
        // 1.4e-8 at 120 s: the moment at 8.47 m crosses zero there (7.8e-3 N m per m/s
        // against 0.88 at the load station), and the finite differences' round-off, 1.1e-10
        // N m per m/s in every row, is 1.4e-8 of that row
        for (k, e) in d.iter().enumerate() {
            let bound = if k == 3 { 1e-7 } else { 1e-8 };
            assert!(*e < bound, "t = {t} s: matrix {k} differs by {e:.2e}");
        }
        assert_eq!(p.state_names.len(), y.state_names.len());
        assert_eq!(y.state_names[1], "psi (rad)");
        assert_eq!(y.input_names[0], "crosswind W_c (m/s)");
    }
    // python-control's margins of both planes' exported loops, flexible and rigid
    let Some(py) = common::python_with(
        "control, numpy",
        "in_vertical_flight_the_yaw_plane_linear_model_is_the_pitch_planes",
    ) else {
        return;
    };
    let r = linear::analyse(
        &v,
        None,
        &o,
        &linear::Times::At(vec![30.0, 60.0, 90.0]),
        &AnalysisOptions::default(),
    )
    .unwrap();
    let dir = common::TempDir::new("two-plane-vertical-margins");
    linear::write_outputs(dir.path(), &r).unwrap();
    for a in &r.times {
        let m = linear::matrices_dir(dir.path(), a.time_s);
        let y = &a.yaw.as_ref().expect("flown in both planes").plane;
        for (sub, ours_pitch, ours_yaw) in [
            ("open", &a.flexible_loop, &y.flexible_loop),
            ("rigid-open", &a.rigid_loop, &y.rigid_loop),
        ] {
            let input = serde_json::json!({
                "pitch": m.join(sub).to_str().unwrap(),
                "yaw": m.join("yaw").join(sub).to_str().unwrap(),
            });
            let pc = common::python_json(&py, MARGINS_OF_BOTH, &input);
            eprintln!("t = {} s, {sub}: python-control {pc}", a.time_s);
            let list = |plane: &str, key: &str| -> Vec<f64> {
                pc[plane][key]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|v| v.as_f64().unwrap())
                    .collect()
            };
            // the two planes' loops have the same crossings with the same margins
            for key in ["gm_db", "wpc", "pm", "wgc"] {
                let (lp, ly) = (list("pitch", key), list("yaw", key));
                assert_eq!(lp.len(), ly.len(), "t = {}: {sub} {key}", a.time_s);
                for (u, w) in lp.iter().zip(&ly) {
                    assert!(
                        (u - w).abs() <= 1e-6 * u.abs().max(1.0),
                        "t = {}: {sub} {key}: pitch {u}, yaw {w}",
                        a.time_s
                    );
                }
            }
            // and they are lvwind's: each phase margin python-control finds in the band is
            // the one lvwind reports nearest in frequency, in both planes
            for (plane, ours) in [("pitch", ours_pitch), ("yaw", ours_yaw)] {
                for (pm, w) in list(plane, "pm").iter().zip(list(plane, "wgc")) {
                    if !(2.0 * PI * 0.002..=2.0 * PI * 50.0).contains(&w) {
                        continue;
                    }
                    let c = ours
                        .gain_crossings
                        .iter()
                        .min_by(|a, b| {
                            let fa = (a.frequency_hz * 2.0 * PI - w).abs();
                            let fb = (b.frequency_hz * 2.0 * PI - w).abs();
                            fa.total_cmp(&fb)
                        })
                        .expect("a gain crossing");
                    let diff = ((c.margin - pm + 540.0).rem_euclid(360.0) - 180.0).abs();
                    assert!(
                        diff < 0.5,
                        "t = {}: {plane} {sub}: {} deg vs python-control {pm} deg",
                        a.time_s,
                        c.margin
                    );
                }
            }
        }
        // lvwind's own headline margins of the two planes agree as well
        let close = |u: Option<f64>, w: Option<f64>| match (u, w) {
            (Some(u), Some(w)) => (u - w).abs() < 1e-6,
            (None, None) => true,
            _ => false,
        };
        for (lp, ly) in [
            (&a.rigid_loop, &y.rigid_loop),
            (&a.flexible_loop, &y.flexible_loop),
        ] {
            assert!(close(lp.phase_margin_deg, ly.phase_margin_deg));
            assert!(close(lp.upper_gain_margin_db, ly.upper_gain_margin_db));
            assert!(close(lp.lower_gain_margin_db, ly.lower_gain_margin_db));
        }
        let (wp, wy) = (&a.wind_to_moment, &y.wind_to_moment);
        assert!(
            (wp.peak_n_m_per_m_s / wy.peak_n_m_per_m_s - 1.0).abs() < 1e-6,
            "t = {}: wind-to-moment peaks {} and {}",
            a.time_s,
            wp.peak_n_m_per_m_s,
            wy.peak_n_m_per_m_s
        );
        let yaw = a.yaw.as_ref().unwrap();
        assert!(yaw.difference_from_pitch.differing_entries.is_empty());
    }
}

/// python-control's every crossing of the loop L = -beta_c / u_a of the exported open
/// loops `pitch` and `yaw` (directories of the JSON on stdin).
const MARGINS_OF_BOTH: &str = r#"
import sys, json, numpy as np, control
dirs = json.load(sys.stdin)
out = {}
for plane, d in dirs.items():
    A, B, C, D = (np.loadtxt(f"{d}/{m}.csv", delimiter=",", ndmin=2) for m in "ABCD")
    outputs = open(f"{d}/outputs.txt").read().splitlines()
    k = [i for i, n in enumerate(outputs) if n.startswith("autopilot command")][0]
    L = control.ss(A, B[:, 1:2], -C[k:k+1, :], -D[k:k+1, 1:2])
    gms, pms, sms, wpc, wgc, wms = control.stability_margins(L, returnall=True)
    keep = [i for i, w in enumerate(wpc) if 2*np.pi*0.002 <= w <= 2*np.pi*50]
    out[plane] = {"gm_db": [float(20*np.log10(gms[i])) for i in keep], "wpc": [float(wpc[i]) for i in keep],
                  "pm": [float(p) for p in pms], "wgc": [float(w) for w in wgc]}
print(json.dumps(out))
"#;

#[test]
fn pitched_over_the_planes_differ_only_by_the_gravity_turn_reference_and_the_winds_geometry() {
    // The booster's calm flight in both planes (no crosswind: the yaw states stay zero), at
    // three times of its gravity turn. The entries named:
    // - A[v', theta] and A[w', psi]: the normal gravity's, g(h) sin(theta) in both planes;
    // - the rest of the theta and psi columns: zero in both (gravity gives no other entry);
    // - B[., W] and B[., W_c]: the wind input, the tailwind's normal share sin(theta) of
    //   the crosswind's at the reference with the gravity turn's quantities removed;
    // - every other entry: equal once the pitch plane's gravity-turn reference (v, theta',
    //   q_i, q_i', xi_k, xi_k', its controller) is set to zero, and within 1e-5 of its row at
    //   the flight's reference (the second-order terms that reference carries).
    let v = Vehicle::default_booster();
    let o = two_plane_options();
    let model = Model::new(&v, None, o.model);
    let lay = model.layout;
    let times = [30.0, 60.0, 90.0];
    let states = linear::reference_states(&v, None, &o, &times).unwrap();
    for (t, x) in times.iter().zip(&states) {
        let theta = x[StateLayout::THETA];
        let mut dx = vec![0.0; x.len()];
        let g = model.evaluate(*t, x, &mut dx).gravity_m_s2;
        assert!(
            x[lay.w()] == 0.0 && x[lay.psi()] == 0.0,
            "calm air: no yaw motion"
        );
        let (p, y) = open_loops(&model, x, *t);
        let gravity = g * theta.sin();
        for (plane, ss) in [("pitch", &p), ("yaw", &y)] {
            let e = (ss.a[(0, 1)] - gravity).abs() / gravity;
            assert!(
                e < 1e-8,
                "t = {t} s, {plane}: A[v', theta] {} against g sin(theta) {gravity} ({e:.1e})",
                ss.a[(0, 1)]
            );
            for r in 1..ss.states() {
                let scale = ss.a.row(r).amax();
                assert!(
                    ss.a[(r, 1)].abs() < 1e-9 * scale,
                    "t = {t} s, {plane}: A[{}, theta] = {}",
                    ss.state_names[r],
                    ss.a[(r, 1)]
                );
            }
        }
        let diff = linear::PlaneDifference::of(&p, &y);
        eprintln!(
            "t = {t} s: theta {:.2} deg, g sin(theta) {gravity:.6} m/s^2 per rad; A differs by at most {:.2e} of its row, in {} entries over 1e-7 (the largest d/dt {} by {}); actuator input {:.1e}",
            theta.to_degrees(),
            diff.largest_relative_difference,
            diff.differing_entries.len(),
            diff.differing_entries[0].row,
            diff.differing_entries[0].column,
            (p.b.column(1) - y.b.column(1)).amax() / p.b.column(1).amax()
        );
        // measured 4.9e-7, 4.1e-6 and 3.5e-6 at 30, 60 and 90 s
        assert!(
            diff.largest_relative_difference < 1e-5,
            "t = {t} s: {diff:?}"
        );
        assert!(
            (p.b.column(1) - y.b.column(1)).amax() < 1e-9 * p.b.column(1).amax(),
            "t = {t} s: the actuator inputs differ"
        );
        // the pitch plane's gravity-turn reference removed
        let mut xs = x.clone();
        xs[StateLayout::V] = 0.0;
        xs[StateLayout::THETA_DOT] = 0.0;
        for i in 0..lay.modes {
            xs[lay.q(i)] = 0.0;
            xs[lay.q_dot(i)] = 0.0;
        }
        for k in 0..lay.slosh {
            xs[lay.xi(k)] = 0.0;
            xs[lay.xi_dot(k)] = 0.0;
        }
        for c in 0..5 {
            xs[lay.control() + c] = 0.0;
        }
        let (ps, ys) = open_loops(&model, &xs, *t);
        let da = row_relative(&ps.a, &ys.a);
        let dc = row_relative(&ps.c, &ys.c);
        let wind = ps.b.column(0) - ys.b.column(0) * theta.sin();
        let dw = wind.amax() / ps.b.column(0).amax();
        eprintln!(
            "  gravity-turn reference removed: A {da:.1e}, C {dc:.1e}, B[., W] - sin(theta) B[., W_c] {dw:.1e}"
        );
        // measured 9.2e-12 to 2.0e-11 (A); C 7.4e-6 and 1.2e-5 at 30 and 60 s: the
        // autopilots see the rotation onto the commanded axis as a vector
        // (cross_plane::attitude_errors), so that with the pitch attitude off its command by
        // d (the reference's theta against theta_c) a yaw attitude psi is seen as
        // psi d / tan(d), less by d^2 / 3 than the pitch plane sees its own
        assert!(da < 1e-9, "t = {t} s: A {da:.2e}");
        assert!(dc < 1e-4, "t = {t} s: C {dc:.2e}");
        assert!(dw < 1e-7, "t = {t} s: the wind inputs {dw:.2e}");
    }
}

#[test]
fn closing_the_yaw_loop_algebraically_equals_linearizing_the_flown_yaw_loop() {
    // The closed yaw loop of StateSpace::close_loop (the loop opened at the yaw actuator,
    // closed through the exported command row) against the flown model (its yaw loop
    // closed) differenced column by column in the yaw states: the yaw actuator input's
    // plumbing checked by the model itself.
    let v = Vehicle::default_booster();
    let o = two_plane_options();
    let profile = lvwind::wind::load_profile_or_default(None).unwrap();
    let model = Model::new(&v, Some(&profile), o.model);
    for t in [30.0, 70.0] {
        let x = linear::reference_states(&v, Some(&profile), &o, &[t])
            .unwrap()
            .remove(0);
        let closed = linear::linearize_plane(
            &model,
            &x,
            t,
            &LinearizeOptions {
                relative_step: 1e-5,
                loop_: Loop::Closed,
            },
            Plane::Yaw,
        );
        let scales = model.state_scales();
        let (mut dp, mut dm) = (vec![0.0; x.len()], vec![0.0; x.len()]);
        let mut worst: f64 = 0.0;
        for (j, &fj) in closed.state_index.iter().enumerate() {
            let h = 1e-5 * x[fj].abs().max(scales[fj]);
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[fj] += h;
            xm[fj] -= h;
            model.evaluate(t, &xp, &mut dp);
            model.evaluate(t, &xm, &mut dm);
            for (r, &fr) in closed.state_index.iter().enumerate() {
                let direct = (dp[fr] - dm[fr]) / (2.0 * h);
                let scale = closed.a.row(r).amax();
                worst = worst.max((direct - closed.a[(r, j)]).abs() / scale);
            }
        }
        eprintln!("t = {t} s: closed yaw loop against the flown model {worst:.1e}");
        assert!(worst < 1e-6, "t = {t} s: {worst}");
        // the yaw states were differenced: the crossrange row is not in the model, the yaw
        // controller's are
        assert!(closed.state_index.contains(&model.layout.yaw_control()));
        assert!(closed.freedoms.contains(&Freedom::Bending(0)));
    }
}

/// The real two-plane flight (nothing frozen) with a sinusoidal crosswind
/// W_c = amp sin(w (t - t_on)) added at every altitude from `t_on`.
struct Crosswinded<'a> {
    model: Model<'a>,
    amp: f64,
    w: f64,
    t_on: f64,
}

impl Crosswinded<'_> {
    fn at(&self, t: f64) -> Model<'_> {
        let mut m = self.model.clone();
        if t > self.t_on {
            m.crosswind_offset_m_s = self.amp * (self.w * (t - self.t_on)).sin();
        }
        m
    }
}

impl OdeSystem for Crosswinded<'_> {
    fn dimension(&self) -> usize {
        self.model.layout.len()
    }
    fn derivative(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.at(t).evaluate(t, x, dx);
    }
}

#[test]
fn a_sinusoidal_crosswind_loads_the_yaw_plane_as_its_frequency_response_says() {
    // At maximum dynamic pressure of the calm flight in both planes, the crosswind-to-yaw-
    // bending-moment response at mode 1's damped frequency, |G(j w)| of the closed yaw loop,
    // against the integrated nonlinear flight through a 0.1 m/s crosswind sinusoid at that
    // frequency from 10 s before (the yaw plane's bending moment at the load station, the
    // calm flight's subtracted), as the pitch plane's test does with a tailwind.
    let v = Vehicle::default_booster();
    let o = two_plane_options();
    let model = Model::new(&v, None, o.model);
    let calm = flight::fly(&v, None, &o).expect("calm flight");
    let tq = calm
        .samples
        .iter()
        .max_by(|a, b| a.dynamic_pressure_pa.total_cmp(&b.dynamic_pressure_pa))
        .unwrap()
        .time_s;
    let state = |t: f64| {
        linear::reference_states(&v, None, &o, &[t])
            .unwrap()
            .remove(0)
    };
    let x0 = state(tq);
    let ss = linear::linearize_plane(&model, &x0, tq, &LinearizeOptions::default(), Plane::Yaw);
    let modes = linear::modes(&ss).unwrap();
    let m1 = linear::find(&modes, Freedom::Bending(0)).unwrap();
    let w = m1.imag_rad_s;
    let g = linear::response(&ss, linear::INPUT_WIND, linear::OUTPUT_LOAD_MOMENT, w);
    let (amp, t_on) = (0.1, tq - 10.0);
    let start = state(t_on);
    let dt = 0.002;
    let count = (11.0 / dt) as usize;
    let tol = Tolerances {
        relative: 1e-9,
        absolute: model.state_scales().iter().map(|s| s * 1e-9).collect(),
        min_step_s: 1e-9,
        max_step_s: 0.002,
    };
    let yaw_moment = |amp: f64| {
        let sys = Crosswinded {
            model: model.clone(),
            amp,
            w,
            t_on,
        };
        let mut integ = Integrator::new(start.len(), tol.clone(), 1e-4);
        let (mut x, mut t) = (start.clone(), t_on);
        let mut out = Vec::with_capacity(count);
        for k in 0..count {
            let tk = t_on + k as f64 * dt;
            integ.advance_to(&sys, &mut t, &mut x, tk).unwrap();
            let (s, _) = flight::sample(&sys.at(tk), tk, &x);
            out.push(s.yaw.expect("flown in both planes").bending_moment_n_m);
        }
        out
    };
    let (b0, b1) = (yaw_moment(0.0), yaw_moment(amp));
    let period = 2.0 * PI / w;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..count {
        let t = t_on + k as f64 * dt;
        if (t - tq).abs() <= period {
            let d = b1[k] - b0[k];
            lo = lo.min(d);
            hi = hi.max(d);
        }
    }
    let measured = 0.5 * (hi - lo) / amp;
    let err = (measured - g.norm()).abs() / g.norm();
    eprintln!(
        "max q at {tq:.1} s, yaw mode 1 at {:.3} Hz: flight {measured:.4e} N m per m/s, |G(jw)| {:.4e}, {:.1} %",
        w / (2.0 * PI),
        g.norm(),
        100.0 * err
    );
    assert!(err < 0.15, "off by {:.1} %", 100.0 * err);
}

#[test]
fn stability_in_both_planes_exports_the_yaw_loop_that_python_control_finds_the_margins_of() {
    let dir = common::TempDir::new("stability-two-plane");
    let out = dir.path().join("out");
    let stdout = common::ok(
        common::lvwind([
            "stability",
            "--wind-mode",
            "vector",
            "--at",
            "30,60,90",
            "--verbose",
            "--out",
            out.to_str().unwrap(),
        ]),
        "lvwind stability --wind-mode vector",
    );
    // the recording carries the yaw plane's margins beside the pitch plane's
    match std::env::var_os("LVWIND_RERUN_CLI") {
        Some(cli) => {
            let p = std::process::Command::new(cli)
                .args(["rrd", "print", "-v"])
                .arg(out.join("stability.rrd"))
                .output()
                .unwrap();
            assert!(p.status.success());
            let text = String::from_utf8_lossy(&p.stdout);
            for e in [
                "/margins/rigid_loop_phase_margin_deg",
                "/yaw_margins/rigid_loop_phase_margin_deg",
                "/yaw_margins/flexible_loop_upper_gain_margin_db",
            ] {
                assert!(text.contains(e), "{e} missing from the recording");
            }
        }
        None if std::env::var("CI").as_deref() == Ok("true") => {
            panic!("CI=true but no rerun CLI (LVWIND_RERUN_CLI)")
        }
        None => eprintln!("note: recording check skipped: no rerun CLI (set LVWIND_RERUN_CLI)"),
    }
    for text in [
        "yaw plane (the loop of the yaw gimbal axis",
        "the planes compared, pitch/yaw",
        "the linear models, yaw minus pitch",
        "yaw plane, closed loop stable",
    ] {
        assert!(stdout.contains(text), "{text} missing from\n{stdout}");
    }
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("stability.json")).unwrap())
            .unwrap();
    // the pitch-plane wind modes have no yaw plane
    let pitch_only = common::ok(
        common::lvwind([
            "stability",
            "--at",
            "60",
            "--wind-mode",
            "magnitude",
            "--json",
            "--no-record",
            "--out",
            dir.path().join("pitch").to_str().unwrap(),
        ]),
        "lvwind stability --json",
    );
    let p: serde_json::Value = serde_json::from_str(&pitch_only).unwrap();
    assert!(p["times"][0].get("yaw").is_none());
    assert!(!linear::matrices_dir(&dir.path().join("pitch"), 60.0)
        .join("yaw")
        .exists());
    let Some(py) = common::python_with(
        "control, numpy",
        "stability_in_both_planes_exports_the_yaw_loop_that_python_control_finds_the_margins_of",
    ) else {
        return;
    };
    for (i, t) in [30.0, 60.0, 90.0].iter().enumerate() {
        let yaw = &report["times"][i]["yaw"];
        let m = linear::matrices_dir(&out, *t).join("yaw");
        for f in ["states.txt", "inputs.txt", "outputs.txt"] {
            assert!(m.join("open").join(f).exists());
        }
        let states = std::fs::read_to_string(m.join("open/states.txt")).unwrap();
        assert!(states.starts_with("w (m/s)\npsi (rad)\npsi' (rad/s)\nr1 (m)"));
        for (sub, key) in [("rigid-open", "rigid_loop"), ("open", "flexible_loop")] {
            let input = serde_json::json!({ "yaw": m.join(sub).to_str().unwrap() });
            let pc = common::python_json(&py, MARGINS_OF_BOTH, &input)["yaw"].clone();
            let ours = &yaw[key];
            eprintln!("t = {t} s, yaw {sub}: python-control {pc}\n  lvwind {ours}");
            let mut compared = 0;
            let nearest = |list: &serde_json::Value, w: f64| {
                list.as_array()
                    .unwrap()
                    .iter()
                    .min_by(|a, b| {
                        let fa = (a["frequency_hz"].as_f64().unwrap() * 2.0 * PI - w).abs();
                        let fb = (b["frequency_hz"].as_f64().unwrap() * 2.0 * PI - w).abs();
                        fa.total_cmp(&fb)
                    })
                    .map(|c| c["margin"].as_f64().unwrap())
                    .expect("a crossing")
            };
            let pairs = |k: &str, wk: &str| -> Vec<(f64, f64)> {
                pc[k]
                    .as_array()
                    .unwrap()
                    .iter()
                    .zip(pc[wk].as_array().unwrap())
                    .map(|(a, b)| (a.as_f64().unwrap_or(f64::NAN), b.as_f64().unwrap()))
                    .collect()
            };
            for (g, w) in pairs("gm_db", "wpc") {
                if !g.is_finite() {
                    continue;
                }
                let ours = nearest(&ours["phase_crossings"], w);
                assert!(
                    (ours - g).abs() < 0.1,
                    "t = {t}, yaw {sub}: gain margin {ours} dB vs python-control {g} dB at {w} rad/s"
                );
                compared += 1;
            }
            for (pm, w) in pairs("pm", "wgc") {
                if !(2.0 * PI * 0.002..=2.0 * PI * 50.0).contains(&w) {
                    continue;
                }
                let ours = nearest(&ours["gain_crossings"], w);
                let diff = ((ours - pm + 540.0).rem_euclid(360.0) - 180.0).abs();
                assert!(
                    diff < 0.5,
                    "t = {t}, yaw {sub}: phase margin {ours} deg vs python-control {pm} deg at {w} rad/s"
                );
                compared += 1;
            }
            assert!(compared >= 2, "t = {t}, yaw {sub}: {compared} crossings");
        }
        // beside pitch's: the same loop to a few parts in 1e4 (trail C's crosswind is weak),
        // and a crosswind-to-moment peak of its own
        let pitch = &report["times"][i];
        let (pp, yp) = (
            pitch["rigid_loop"]["phase_margin_deg"].as_f64().unwrap(),
            yaw["rigid_loop"]["phase_margin_deg"].as_f64().unwrap(),
        );
        assert!((pp - yp).abs() < 0.1, "t = {t}: rigid PM {pp} and {yp}");
        assert!(yaw["wind_to_moment"]["peak_n_m_per_m_s"].as_f64().unwrap() > 0.0);
        // the coupling of the planes: sin(phi), the body's roll from the Euler frame of the
        // attitudes (theta' = (cos(phi) Omega_p - sin(phi) Omega_y) / cos(psi)): measured
        // 5.0e-5, 6.1e-4 and 1.17e-3 at 30, 60 and 90 s
        assert!(yaw["coupling"]["pitch_by_yaw"].as_f64().unwrap() < 2e-3);
    }
}

#[test]
fn the_control_margin_check_of_a_flight_in_both_planes_judges_the_yaw_loop_too() {
    // `lvwind run --wind-mode vector` judges both loops: each pitch-plane shortfall group of
    // trail C has its yaw-plane twin (trail C's crosswind is weak, so that the yaw loop is
    // the pitch loop to a few parts in 1e4), whose worst value is the yaw plane's of
    // `lvwind stability` at the same time; a pitch-plane flight's check has no yaw group.
    let v = Vehicle::default_booster();
    let profile = lvwind::wind::load_profile_or_default(None).unwrap();
    let times = [0.0, 30.0, 60.0];
    let o = two_plane_options();
    let c = linear::check_flight_at(&v, Some(&profile), &o, &times, &Default::default()).unwrap();
    let (pitch, yaw): (Vec<_>, Vec<_>) = c
        .shortfalls
        .iter()
        .partition(|g| !g.quantity.starts_with("yaw plane: "));
    assert!(!pitch.is_empty());
    assert_eq!(pitch.len(), yaw.len(), "{:?}", c.shortfalls);
    let r = linear::analyse(
        &v,
        Some(&profile),
        &o,
        &linear::Times::At(times.to_vec()),
        &AnalysisOptions::default(),
    )
    .unwrap();
    for p in &pitch {
        let q = format!("yaw plane: {}", p.quantity);
        let y = yaw
            .iter()
            .find(|g| g.belongs_to == p.belongs_to && g.quantity == q)
            .unwrap_or_else(|| panic!("no yaw twin of {p:?}"));
        eprintln!(
            "{}, {}: pitch {} at {} of {} times, yaw {} at {}",
            p.belongs_to, p.quantity, p.worst.value, p.times, p.of, y.worst.value, y.times
        );
        assert_eq!(p.times, y.times);
        assert!((p.worst.value - y.worst.value).abs() <= 1e-3 * p.worst.value.abs().max(1.0));
        // the worst is the stability command's yaw shortfall at its time
        let at = r
            .times
            .iter()
            .flat_map(|a| a.yaw.as_ref().unwrap().plane.shortfalls.iter())
            .any(|s| s.quantity == q && s.value == y.worst.value);
        assert!(at, "{y:?}");
    }
    let plain = FlightOptions {
        time_limit_s: 61.0,
        ..FlightOptions::default()
    };
    let c =
        linear::check_flight_at(&v, Some(&profile), &plain, &times, &Default::default()).unwrap();
    assert!(c
        .shortfalls
        .iter()
        .all(|g| !g.quantity.starts_with("yaw plane")));
}
