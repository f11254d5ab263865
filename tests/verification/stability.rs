//! Frozen-time linear analysis against independent oracles: the nonlinear model's own
//! free and forced responses (integrated, not linearized), python-control's margins on the
//! exported matrices, and the nonlinear behaviour of a vehicle with its gyros moved aft.

use crate::common;
use lvwind::flight::{self, FlightOptions};
use lvwind::flight::{Model, StateLayout};
use lvwind::linear::{self, AnalysisOptions, Freedom, LinearizeOptions, Loop, Mode};
use lvwind::numerics::{Integrator, OdeSystem, Tolerances};
use lvwind::vehicle::Vehicle;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The nonlinear equations with the time argument (the vehicle's coefficients) frozen at
/// `t0` and the altitude, downrange distance and axial velocity held: the system the
/// frozen-time linearization describes, integrated as it stands.
struct Frozen<'a> {
    model: Model<'a>,
    t0: f64,
}

impl OdeSystem for Frozen<'_> {
    fn dimension(&self) -> usize {
        self.model.layout.len()
    }
    fn derivative(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        self.model.evaluate(self.t0, x, dx);
        dx[StateLayout::X] = 0.0;
        dx[StateLayout::Z] = 0.0;
        dx[StateLayout::U] = 0.0;
    }
}

/// The real flight (nothing frozen) with a sinusoidal wind W = amp sin(w (t - t_on)) added
/// at every altitude from `t_on`.
struct Gusted<'a> {
    model: Model<'a>,
    amp: f64,
    w: f64,
    t_on: f64,
}

impl Gusted<'_> {
    fn at(&self, t: f64) -> Model<'_> {
        let mut m = self.model.clone();
        if t > self.t_on {
            m.wind_offset_m_s = self.amp * (self.w * (t - self.t_on)).sin();
        }
        m
    }
}

impl OdeSystem for Gusted<'_> {
    fn dimension(&self) -> usize {
        self.model.layout.len()
    }
    fn derivative(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.at(t).evaluate(t, x, dx);
    }
}

fn tight(model: &Model, rtol: f64) -> Tolerances {
    Tolerances {
        relative: rtol,
        absolute: model.state_scales().iter().map(|s| s * rtol).collect(),
        min_step_s: 1e-9,
        max_step_s: 0.002,
    }
}

/// Integrates `sys` from `x0` at `t0` and samples `out(t, x)` every `dt` for `count` samples.
fn run<S: OdeSystem>(
    sys: &S,
    tol: Tolerances,
    t0: f64,
    x0: &[f64],
    dt: f64,
    count: usize,
    out: impl Fn(f64, &[f64]) -> f64,
) -> Vec<f64> {
    let mut integ = Integrator::new(x0.len(), tol, 1e-4);
    let mut x = x0.to_vec();
    let mut t = t0;
    let mut v = Vec::with_capacity(count);
    for k in 0..count {
        let tk = t0 + k as f64 * dt;
        integ
            .advance_to(sys, &mut t, &mut x, tk)
            .expect("integrates");
        v.push(out(tk, &x));
    }
    v
}

/// The extrema of `y` (sampled every `dt`): (time, value), by parabolic interpolation.
fn extrema(y: &[f64], dt: f64) -> Vec<(f64, f64)> {
    let mut e = Vec::new();
    for i in 1..y.len() - 1 {
        let (a, b, c) = (y[i - 1], y[i], y[i + 1]);
        if (b > a && b >= c) || (b < a && b <= c) {
            let den = a - 2.0 * b + c;
            let off = if den != 0.0 { 0.5 * (a - c) / den } else { 0.0 };
            e.push(((i as f64 + off) * dt, b - 0.25 * (a - c) * off));
        }
    }
    e
}

/// Frequency (Hz, undamped natural) and damping ratio of the free oscillation `y` by the
/// period between extrema and the logarithmic decrement of the half peak-to-peak
/// amplitudes (which removes a slow drift), skipping the first `skip` extrema.
fn log_decrement(y: &[f64], dt: f64, skip: usize) -> (f64, f64) {
    let e = extrema(y, dt);
    let e = &e[skip..];
    assert!(e.len() >= 4, "too few extrema: {}", e.len());
    // half peak-to-peak amplitudes between successive extrema, at their mid-times
    let amp: Vec<(f64, f64)> = e
        .windows(2)
        .map(|w| (0.5 * (w[0].0 + w[1].0), 0.5 * (w[0].1 - w[1].1).abs()))
        .collect();
    let n = amp.len() - 1;
    let half_periods = n as f64;
    let td = 2.0 * (amp[n].0 - amp[0].0) / half_periods;
    // decrement per period
    let delta = 2.0 * (amp[0].1 / amp[n].1).ln() / half_periods;
    let zeta = delta / (4.0 * PI * PI + delta * delta).sqrt();
    let wd = 2.0 * PI / td;
    let wn = wd / (1.0 - zeta * zeta).sqrt();
    (wn / (2.0 * PI), zeta)
}

/// The poles s_i (1/s) of the sum of damped exponentials that make up the free response
/// `y` (sampled every `dt`), by the matrix-pencil method (Hua and Sarkar 1990): the
/// Hankel matrix of the samples, its singular vectors truncated to the singular values
/// above 1e-10 of the largest (at most `order`), and the eigenvalues z_i = exp(s_i dt) of
/// the pencil of the shifted singular vectors. The response of the integrated nonlinear
/// model is measured, with every mode it carries, not assumed to be one.
fn matrix_pencil(y: &[f64], dt: f64, order: usize) -> Vec<nalgebra::Complex<f64>> {
    use nalgebra::DMatrix;
    let n = y.len();
    let l = n / 3;
    let h = DMatrix::from_fn(n - l, l + 1, |r, c| y[r + c]);
    let svd = h.svd(false, true);
    let vt = svd.v_t.unwrap();
    let smax = svd.singular_values[0];
    let m = svd
        .singular_values
        .iter()
        .take_while(|&&s| s > 1e-8 * smax)
        .count()
        .min(order);
    // V' rows 0..m, columns: first l (V1) and last l (V2) of the l+1
    let v = vt.rows(0, m).transpose(); // (l+1) x m
    let v1 = v.rows(0, l).into_owned();
    let v2 = v.rows(1, l).into_owned();
    let p = v1.pseudo_inverse(1e-14).unwrap() * v2;
    let z = p.complex_eigenvalues();
    z.iter().map(|z| z.ln() / dt).collect()
}

/// Frequency (Hz) and damping ratio of the pole of the largest amplitude in the response
/// `y` (sampled every `dt`) among `poles` whose frequency lies within 30 % of `f_hz`: the
/// amplitudes by least squares on the Vandermonde matrix of the poles.
fn dominant_pole_near(
    y: &[f64],
    dt: f64,
    poles: &[nalgebra::Complex<f64>],
    f_hz: f64,
) -> (f64, f64) {
    use nalgebra::{Complex, DMatrix, DVector};
    let n = y.len();
    let m = poles.len();
    let v = DMatrix::from_fn(n, m, |k, i| (poles[i] * (k as f64 * dt)).exp());
    let b = DVector::from_fn(n, |k, _| Complex::new(y[k], 0.0));
    let amp = v.svd(true, true).solve(&b, 1e-14).expect("least squares");
    let (i, _) = (0..m)
        .filter(|&i| {
            let f = poles[i].norm() / (2.0 * PI);
            poles[i].im > 0.0 && (f - f_hz).abs() < 0.3 * f_hz
        })
        .map(|i| (i, amp[i].norm()))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .expect("an oscillatory pole near the first bending frequency");
    let s = poles[i];
    (s.norm() / (2.0 * PI), -s.re / s.norm())
}

fn closed_loop_modes(model: &Model, x: &[f64], t: f64, eps: f64) -> Vec<Mode> {
    let ss = linear::linearize(
        model,
        x,
        t,
        &LinearizeOptions {
            relative_step: eps,
            loop_: Loop::Closed,
        },
    );
    linear::modes(&ss).expect("eigenvalues")
}

fn mode1(modes: &[Mode]) -> Mode {
    *linear::find(modes, Freedom::Bending(0)).expect("a mode labelled bending 1")
}

fn calm_state(v: &Vehicle, t: f64) -> Vec<f64> {
    linear::reference_states(v, None, &FlightOptions::default(), &[t])
        .expect("the flight reaches t")
        .remove(0)
}

#[test]
fn a_mode_one_free_response_of_the_frozen_nonlinear_model_matches_its_eigenvalue() {
    let v = Vehicle::default_booster();
    let model = Model::new(&v, None, Default::default());
    let lay = model.layout;
    for t0 in [30.0, 60.0, 90.0] {
        let x = calm_state(&v, t0);
        let m1 = mode1(&closed_loop_modes(&model, &x, t0, 1e-5));
        // a small modal impulse: q1' by 1 mm/s (about 0.1 mm of nose deflection)
        let mut xk = x.clone();
        xk[lay.q_dot(0)] += 1e-3;
        let sys = Frozen {
            model: model.clone(),
            t0,
        };
        let dt = 0.01;
        let count = (6.0 / dt) as usize;
        let q = |_t: f64, x: &[f64]| x[lay.q(0)];
        let base = run(&sys, tight(&model, 1e-11), 0.0, &x, dt, count, q);
        let kicked = run(&sys, tight(&model, 1e-11), 0.0, &xk, dt, count, q);
        let d: Vec<f64> = kicked.iter().zip(&base).map(|(a, b)| a - b).collect();
        // the free response's poles; mode 1 is the one of the largest amplitude within 30 % of
        // the vehicle's own first bending frequency (the structure's, not the linearization's)
        let mut dx = vec![0.0; x.len()];
        let f_structure = model.evaluate(t0, &x, &mut dx).vehicle_at.omega[0] / (2.0 * PI);
        let poles = matrix_pencil(&d, dt, 24);
        let (f, zeta) = dominant_pole_near(&d, dt, &poles, f_structure);
        // the log decrement of the half peak-to-peak amplitudes, over the first cycles of
        // the second derivative (which holds the slower slosh and rigid motions down), for
        // the record
        let d2: Vec<f64> = d
            .windows(3)
            .map(|w| (w[2] - 2.0 * w[1] + w[0]) / (dt * dt))
            .collect();
        let (fl, zl) = log_decrement(&d2[..(1.5 / dt) as usize], dt, 1);
        let (ef, ez) = (
            (f - m1.frequency_hz).abs() / m1.frequency_hz,
            (zeta - m1.damping_ratio).abs() / m1.damping_ratio,
        );
        eprintln!(
            "t = {t0} s: mode 1 free response {f:.4} Hz zeta {zeta:.5} (matrix pencil; log decrement {fl:.4} Hz {zl:.5}); eigenvalue {:.4} Hz zeta {:.5}; errors {:.4} % and {:.4} %",
            m1.frequency_hz,
            m1.damping_ratio,
            100.0 * ef,
            100.0 * ez
        );
        assert!(
            ef < 0.03,
            "t = {t0} s: frequency off by {:.2} %",
            100.0 * ef
        );
        assert!(ez < 0.03, "t = {t0} s: damping off by {:.2} %", 100.0 * ez);
    }
}

#[test]
fn the_bending_moment_answer_of_the_flight_to_a_sinusoidal_wind_matches_the_frequency_response() {
    let v = Vehicle::default_booster();
    let opts = FlightOptions::default();
    let model = Model::new(&v, None, opts.model);
    // maximum dynamic pressure of the calm flight
    let calm = flight::fly(&v, None, &opts).expect("calm flight");
    let tq = calm
        .samples
        .iter()
        .max_by(|a, b| a.dynamic_pressure_pa.total_cmp(&b.dynamic_pressure_pa))
        .unwrap()
        .time_s;
    let x0 = calm_state(&v, tq);
    let ss = linear::linearize(&model, &x0, tq, &LinearizeOptions::default());
    let m1 = mode1(&linear::modes(&ss).unwrap());
    let w = m1.imag_rad_s;
    let g = linear::response(&ss, linear::INPUT_WIND, linear::OUTPUT_LOAD_MOMENT, w);
    // the flight: a 0.1 m/s sinusoid from 10 s before max q; the bending moment at the load
    // station against the calm flight's, its amplitude over the two periods around max q
    let amp = 0.1;
    let t_on = tq - 10.0;
    let start = calm_state(&v, t_on);
    let dt = 0.002;
    let count = (11.0 / dt) as usize;
    let plain = Gusted {
        model: model.clone(),
        amp: 0.0,
        w,
        t_on,
    };
    let gusted = Gusted {
        model: model.clone(),
        amp,
        w,
        t_on,
    };
    let bm = |s: &Gusted| {
        run(s, tight(&model, 1e-9), t_on, &start, dt, count, |t, x| {
            flight::sample(&s.at(t), t, x).0.bending_moment_n_m
        })
    };
    let (b0, b1) = (bm(&plain), bm(&gusted));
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
        "max q at {tq:.1} s, mode 1 at {:.3} Hz: flight {measured:.4e} N m per m/s, |G(jw)| {:.4e}, {:.1} %",
        w / (2.0 * PI),
        g.norm(),
        100.0 * err
    );
    assert!(err < 0.15, "off by {:.1} %", 100.0 * err);
}

fn booster_with_gyros_at(station: f64) -> Vehicle {
    let text =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/booster.toml"))
            .unwrap();
    let text = text
        .replace(
            "attitude_sensor_station_m = 20.8",
            &format!("attitude_sensor_station_m = {station}"),
        )
        .replace(
            "rate_sensor_station_m = 20.8",
            &format!("rate_sensor_station_m = {station}"),
        );
    assert!(text.contains(&format!("rate_sensor_station_m = {station}")));
    Vehicle::from_toml(&text, "booster-16m.toml").expect("valid vehicle")
}

#[test]
fn gyros_aft_of_the_slope_node_destabilize_mode_one_late_in_flight_as_the_flight_shows() {
    let shipped = Vehicle::default_booster();
    let aft = booster_with_gyros_at(16.0);
    let late = 105.0;
    let zeta = |v: &Vehicle| {
        let model = Model::new(v, None, Default::default());
        let x = calm_state(v, late);
        mode1(&closed_loop_modes(&model, &x, late, 1e-5)).damping_ratio
    };
    let (zs, za) = (zeta(&shipped), zeta(&aft));
    eprintln!("mode 1 damping at {late} s: shipped {zs:.5}, gyros at 16.0 m {za:.5}");
    assert!(
        zs > 0.005,
        "the shipped booster's mode 1 should be stable: {zs}"
    );
    assert!(
        za < 0.002,
        "gyros at 16 m: mode 1 should be (nearly) unstable: {za}"
    );
    // the loop says the same: mode 1 phase stabilized, with a positive margin on the shipped
    // booster and a negative one (its loop arc covers -180 deg) with the gyros at 16 m
    let margin = |v: &Vehicle| {
        let model = Model::new(v, None, Default::default());
        let a = linear::analyse_state(
            &model,
            &calm_state(v, late),
            late,
            &AnalysisOptions::default(),
        )
        .unwrap();
        let m = a
            .mode_stabilization
            .iter()
            .find(|m| m.freedom == Freedom::Bending(0))
            .unwrap();
        // the classical measure: how far the arc outside the unit circle keeps from -180
        m.phase_margin_deg
            .unwrap_or_else(|| panic!("mode 1's peak loop gain is below 0 dB: {m:?}"))
    };
    let (ms, ma) = (margin(&shipped), margin(&aft));
    eprintln!(
        "mode 1 phase stabilization at {late} s: shipped {ms:.1} deg, gyros at 16.0 m {ma:.1} deg"
    );
    assert!(ms > 20.0 && ma < 0.0, "{ms} {ma}");
    // the nonlinear calm flights: mode 1 grows for the gyros at 16 m, not for the shipped
    let peak_q1 = |v: &Vehicle| {
        let t = flight::fly(v, None, &FlightOptions::default());
        match t {
            Ok(t) => t
                .samples
                .iter()
                .filter(|s| s.time_s > 115.0)
                .map(|s| s.modal_m[0].abs())
                .fold(0.0, f64::max),
            Err(_) => f64::INFINITY,
        }
    };
    let (ps, pa) = (peak_q1(&shipped), peak_q1(&aft));
    eprintln!("mode 1 after 115 s: shipped {ps:.4} m, gyros at 16.0 m {pa:.4} m");
    assert!(pa > 10.0 * ps, "{pa} vs {ps}");
}

#[test]
fn two_step_sizes_give_the_same_eigenvalues() {
    let v = Vehicle::default_booster();
    let profile = lvwind::wind::load_profile_or_default(None).unwrap();
    let opts = FlightOptions::default();
    let model = Model::new(&v, Some(&profile), opts.model);
    let times = [0.0, 30.0, 60.0, 76.0];
    let states = linear::reference_states(&v, Some(&profile), &opts, &times).unwrap();
    for (t, x) in times.iter().zip(&states) {
        let a = closed_loop_modes(&model, x, *t, 1e-5);
        let b = closed_loop_modes(&model, x, *t, 1e-4);
        assert_eq!(a.len(), b.len());
        let d = linear::eigenvalue_difference(&a, &b);
        eprintln!("t = {t} s: {} eigenvalues agree within {d:.2e}", a.len());
        // measured 1.5e-10 to 9.8e-10 (central differences, truncation of order eps^2); a
        // one-sided difference gives 1e-5
        assert!(d < 1e-8, "t = {t} s: {d}");
    }
}

#[test]
fn closing_the_loop_algebraically_equals_linearizing_the_closed_loop() {
    let v = Vehicle::default_booster();
    let model = Model::new(&v, None, Default::default());
    let t = 60.0;
    let x = calm_state(&v, t);
    let closed = linear::linearize(&model, &x, t, &LinearizeOptions::default());
    // direct: the model as flown (loop closed), differentiated column by column
    let mut dp = vec![0.0; x.len()];
    let mut dm = vec![0.0; x.len()];
    let scales = model.state_scales();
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
            assert!(
                (direct - closed.a[(r, j)]).abs() <= 1e-6 * scale,
                "A[{r}][{j}]: {direct} vs {}",
                closed.a[(r, j)]
            );
        }
    }
}

/// The `rerun` CLI: `LVWIND_RERUN_CLI`, else `.venv/bin/rerun` of the checkout.
fn rerun_cli() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("LVWIND_RERUN_CLI") {
        return Some(PathBuf::from(p));
    }
    let venv = Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/rerun");
    venv.exists().then_some(venv)
}

/// The Python with python-control: `LVWIND_PYTHON`, else the `python` beside
/// `LVWIND_RERUN_CLI`, else `.venv/bin/python` of the checkout.
fn python_with_control() -> Option<PathBuf> {
    let mut c = Vec::new();
    if let Some(p) = std::env::var_os("LVWIND_PYTHON") {
        c.push(PathBuf::from(p));
    }
    if let Some(p) = std::env::var_os("LVWIND_RERUN_CLI") {
        if let Some(d) = Path::new(&p).parent() {
            c.push(d.join("python"));
        }
    }
    c.push(Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/python"));
    c.into_iter().find(|p| {
        Command::new(p)
            .args(["-c", "import control, numpy"])
            .output()
            .map(|o| o.status.success())
            .unwrap_or(false)
    })
}

/// The (margin, angular frequency in rad/s) pairs of python-control's lists `key` and
/// `wkey` in the JSON `pc`.
fn pc_pairs(pc: &serde_json::Value, key: &str, wkey: &str) -> Vec<(f64, f64)> {
    pc[key]
        .as_array()
        .unwrap()
        .iter()
        .zip(pc[wkey].as_array().unwrap())
        .map(|(m, w)| (m.as_f64().unwrap_or(f64::NAN), w.as_f64().unwrap()))
        .collect()
}

/// lvwind's crossing of the JSON list `list` nearest to `w` (rad/s).
fn nearest_crossing(list: &serde_json::Value, w: f64) -> serde_json::Value {
    list.as_array()
        .unwrap()
        .iter()
        .min_by(|a, b| {
            let fa = a["frequency_hz"].as_f64().unwrap() * 2.0 * PI;
            let fb = b["frequency_hz"].as_f64().unwrap() * 2.0 * PI;
            (fa - w).abs().total_cmp(&(fb - w).abs())
        })
        .cloned()
        .expect("a crossing")
}

#[test]
fn rigid_loop_margins_agree_with_python_control_on_the_exported_matrices() {
    let Some(py) = python_with_control() else {
        if std::env::var("CI").as_deref() == Ok("true") {
            panic!("CI=true but no Python with python-control (.ci/run installs it into .venv)");
        }
        eprintln!("note: skipped: no Python with python-control (set LVWIND_PYTHON)");
        return;
    };
    let dir = common::TempDir::new("stability-margins");
    let out = dir.path().join("out");
    let run = common::lvwind([
        "stability",
        "--calm",
        "--at",
        "30,60,90",
        "--no-record",
        "--out",
        out.to_str().unwrap(),
    ]);
    common::ok(run, "lvwind stability");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("stability.json")).unwrap())
            .unwrap();
    let script = r#"
import sys, json, numpy as np, control
d = sys.argv[1]
A, B, C, D = (np.loadtxt(f"{d}/{m}.csv", delimiter=",", ndmin=2) for m in "ABCD")
outputs = open(f"{d}/outputs.txt").read().splitlines()
k = [i for i, n in enumerate(outputs) if n.startswith("autopilot command")][0]
# L = -beta_c / u_a, the loop broken at the actuator input (input 1)
L = control.ss(A, B[:, 1:2], -C[k:k+1, :], -D[k:k+1, 1:2])
gm, pm, wcg, wcp = control.margin(L)
gms, pms, sms, wpc, wgc, wms = control.stability_margins(L, returnall=True)
print(json.dumps({"gm_db": float(20*np.log10(gm)), "pm": float(pm), "wcg": float(wcg), "wcp": float(wcp),
  "all_gm_db": [float(20*np.log10(g)) for g in gms], "all_wpc": [float(w) for w in wpc],
  "all_pm": [float(p) for p in pms], "all_wgc": [float(w) for w in wgc]}))
"#;
    for (i, t) in [30.0, 60.0, 90.0].iter().enumerate() {
        let mdir = linear::matrices_dir(&out, *t).join("rigid-open");
        let o = Command::new(&py)
            .args(["-c", script, mdir.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let pc: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let ours = &report["times"][i]["rigid_loop"];
        eprintln!("t = {t} s: python-control {pc}\n  lvwind {ours}");
        // every phase crossing of python-control (above the search band's floor) is one of
        // ours, with the same gain margin
        let mut checked = 0;
        for (g, w) in pc_pairs(&pc, "all_gm_db", "all_wpc") {
            // lvwind searches 0.002 to 50 Hz (python-control also reports a numerical
            // phase crossing at 1,200 Hz and 311 dB, far above the actuator)
            if !(2.0 * PI * 0.002..=2.0 * PI * 50.0).contains(&w) {
                continue;
            }
            let c = nearest_crossing(&ours["phase_crossings"], w);
            let m = c["margin"].as_f64().unwrap();
            assert!(
                (m - g).abs() < 0.5,
                "t = {t}: gain margin {m} dB vs python-control {g} dB at {w} rad/s"
            );
            checked += 1;
        }
        for (p, w) in pc_pairs(&pc, "all_pm", "all_wgc") {
            let c = nearest_crossing(&ours["gain_crossings"], w);
            let m = c["margin"].as_f64().unwrap();
            let diff = ((m - p + 540.0) % 360.0 - 180.0).abs();
            assert!(
                diff < 1.0,
                "t = {t}: phase margin {m} deg vs python-control {p} deg at {w} rad/s"
            );
            checked += 1;
        }
        assert!(checked >= 2, "t = {t}: only {checked} crossings compared");
        // the headline phase margin
        let pm = ours["phase_margin_deg"].as_f64().unwrap();
        assert!(
            (pm - pc["pm"].as_f64().unwrap()).abs() < 1.0,
            "t = {t}: {pm} vs {}",
            pc["pm"]
        );
    }
}

/// The Python with python-control, or None with a note (a panic under CI=true).
fn python_or_skip() -> Option<PathBuf> {
    let py = python_with_control();
    if py.is_none() {
        if std::env::var("CI").as_deref() == Ok("true") {
            panic!("CI=true but no Python with python-control (.ci/run installs it into .venv)");
        }
        eprintln!("note: skipped: no Python with python-control (set LVWIND_PYTHON)");
    }
    py
}

/// Runs the Python `script` with the argument `dir`, returning its JSON output.
fn python_json(py: &Path, script: &str, dir: &Path) -> serde_json::Value {
    let o = Command::new(py)
        .args(["-c", script, dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// Runs `lvwind stability --calm --at AT --no-record` into a new temporary directory:
/// (the directory, its `out`, the parsed stability.json).
fn calm_stability(tag: &str, at: &str) -> (common::TempDir, PathBuf, serde_json::Value) {
    let dir = common::TempDir::new(tag);
    let out = dir.path().join("out");
    common::ok(
        common::lvwind([
            "stability",
            "--calm",
            "--at",
            at,
            "--no-record",
            "--out",
            out.to_str().unwrap(),
        ]),
        "lvwind stability",
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("stability.json")).unwrap())
            .unwrap();
    (dir, out, report)
}

#[test]
fn flexible_loop_margins_agree_with_a_gain_sweep_and_with_python_control() {
    // Two oracles on the exported flexible open loop (the loop broken at the actuator
    // input, every bending mode and slosh mass in it):
    // - a gain sweep: the loop closed through a gain k, A(k) = A + k B_a C_c / (1 - k D_cc),
    //   whose eigenvalues cross the imaginary axis at the gain margins (k = 1 is the closed
    //   loop lvwind exports, checked first); the crossing found by bisection in numpy;
    // - python-control's stability_margins with every crossing (returnall).
    let Some(py) = python_or_skip() else { return };
    let (_dir, out, report) = calm_stability("stability-flexible-margins", "0,30,60,90");
    let script = r#"
import sys, json, numpy as np, control
d = sys.argv[1]
A, B, C, D = (np.loadtxt(f"{d}/open/{m}.csv", delimiter=",", ndmin=2) for m in "ABCD")
Acl = np.loadtxt(f"{d}/closed/A.csv", delimiter=",", ndmin=2)
outputs = open(f"{d}/open/outputs.txt").read().splitlines()
k = [i for i, n in enumerate(outputs) if n.startswith("autopilot command")][0]
Ba, Cc, Dc = B[:, 1:2], C[k:k+1, :], D[k, 1]
def closed(g):
    return A + g * Ba @ Cc / (1.0 - g * Dc)
scale = np.max(np.abs(np.linalg.eigvals(A)))
def unstable(g):
    e = np.linalg.eigvals(closed(g))
    e = e[np.abs(e) > 1e-7 * scale]   # the free drift at rest: a neutral integrator
    return np.max(e.real) > 1e-9 * scale
def margin(direction):
    # the first gain (dB) from 0 dB outward at which the loop goes unstable, if any
    db = np.arange(0.0, 40.0, 0.05) * direction
    prev = 0.0
    for x in db[1:]:
        if unstable(10 ** (x / 20)):
            lo, hi = prev, x
            for _ in range(60):
                m = 0.5 * (lo + hi)
                if unstable(10 ** (m / 20)):
                    hi = m
                else:
                    lo = m
            return 0.5 * (lo + hi)
        prev = x
    return None
L = control.ss(A, Ba, -Cc, -D[k:k+1, 1:2])
gms, pms, sms, wpc, wgc, wms = control.stability_margins(L, returnall=True)
print(json.dumps({
  "closed_loop_error": float(np.max(np.abs(closed(1.0) - Acl)) / np.max(np.abs(Acl))),
  "sweep_up_db": margin(+1), "sweep_down_db": margin(-1),
  "all_gm_db": [float(20*np.log10(g)) for g in gms], "all_wpc": [float(w) for w in wpc],
  "all_pm": [float(p) for p in pms], "all_wgc": [float(w) for w in wgc]}))
"#;
    for (i, t) in [0.0, 30.0, 60.0, 90.0].iter().enumerate() {
        let pc = python_json(&py, script, &linear::matrices_dir(&out, *t));
        let ours = &report["times"][i]["flexible_loop"];
        eprintln!("t = {t} s: oracle {pc}\n  lvwind {ours}");
        assert!(pc["closed_loop_error"].as_f64().unwrap() < 1e-12, "{pc}");
        // the smallest margins up and down against the gain sweep, within 0.1 dB
        for (key, sweep) in [
            ("upper_gain_margin_db", "sweep_up_db"),
            ("lower_gain_margin_db", "sweep_down_db"),
        ] {
            match (ours[key].as_f64(), pc[sweep].as_f64()) {
                (Some(a), Some(b)) => {
                    assert!(
                        (a - b).abs() < 0.1,
                        "t = {t}: {key} {a} dB, gain sweep {b} dB"
                    )
                }
                (None, None) => {}
                (a, b) => panic!("t = {t}: {key} {a:?}, gain sweep {b:?}"),
            }
        }
        // every phase crossing of python-control within lvwind's band is one of ours
        let band = 2.0 * PI * 0.002..=2.0 * PI * 50.0;
        let mut compared = 0;
        for (g, w) in pc_pairs(&pc, "all_gm_db", "all_wpc") {
            if !band.contains(&w) || !g.is_finite() {
                continue;
            }
            let c = nearest_crossing(&ours["phase_crossings"], w);
            let m = c["margin"].as_f64().unwrap();
            assert!(
                (m - g).abs() < 0.1,
                "t = {t}: gain margin {m} dB vs python-control {g} dB at {w} rad/s"
            );
            compared += 1;
        }
        // and every gain crossing, with its phase margin; mode 1's within 0.5 deg
        let mut mode1 = 0;
        for (p, w) in pc_pairs(&pc, "all_pm", "all_wgc") {
            if !band.contains(&w) {
                continue;
            }
            let c = nearest_crossing(&ours["gain_crossings"], w);
            let m = c["margin"].as_f64().unwrap();
            let diff = ((m - p + 540.0).rem_euclid(360.0) - 180.0).abs();
            assert!(
                diff < 0.5,
                "t = {t}: phase margin {m} deg vs python-control {p} deg at {w} rad/s ({})",
                c["belongs_to"]
            );
            if c["belongs_to"] == "bending 1" {
                mode1 += 1;
            }
            compared += 1;
        }
        assert!(compared >= 4, "t = {t}: only {compared} crossings compared");
        if *t <= 30.0 {
            assert!(
                mode1 >= 1,
                "t = {t}: no gain crossing of bending 1 compared"
            );
        }
    }
}

#[test]
fn refined_wind_to_moment_peaks_match_a_dense_evaluation_of_the_response() {
    // The peak |G| of the wind-to-bending-moment response, against numpy's evaluation of
    // C (j w I - A)^-1 B + D of the exported closed loop on a dense grid (20,001 points over
    // +-5 % of lvwind's peak frequency, 5e-6 apart, and 4,001 over the whole band for the
    // global maximum): frequency and magnitude within 0.1 %.
    let Some(py) = python_or_skip() else { return };
    let (_dir, out, report) = calm_stability("stability-refined-peaks", "30,60,90");
    let script = r#"
import sys, json, numpy as np
d, f0 = sys.argv[1], float(sys.argv[2])
A, B, C, D = (np.loadtxt(f"{d}/closed/{m}.csv", delimiter=",", ndmin=2) for m in "ABCD")
outputs = open(f"{d}/closed/outputs.txt").read().splitlines()
k = [i for i, n in enumerate(outputs) if n.startswith("bending moment at the load station")][0]
n = A.shape[0]
def g(f):
    w = 2 * np.pi * f
    x = np.linalg.solve(1j * w * np.eye(n) - A, B[:, 0])
    return abs(C[k] @ x + D[k, 0])
wide = np.geomspace(0.005, 30.0, 4001)
gw = [g(f) for f in wide]
dense = np.linspace(0.95 * f0, 1.05 * f0, 20001)
gd = [g(f) for f in dense]
i = int(np.argmax(gd))
print(json.dumps({"f": float(dense[i]), "g": float(gd[i]), "wide_f": float(wide[int(np.argmax(gw))]), "wide_g": float(max(gw))}))
"#;
    for (i, t) in [30.0, 60.0, 90.0].iter().enumerate() {
        let w = &report["times"][i]["wind_to_moment"];
        let (f, g) = (
            w["peak_frequency_hz"].as_f64().unwrap(),
            w["peak_n_m_per_m_s"].as_f64().unwrap(),
        );
        let o = Command::new(&py)
            .args([
                "-c",
                script,
                linear::matrices_dir(&out, *t).to_str().unwrap(),
                &f.to_string(),
            ])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let pc: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        eprintln!("t = {t} s: lvwind peak {g:.5e} at {f:.5} Hz; numpy {pc}");
        let (nf, ng) = (pc["f"].as_f64().unwrap(), pc["g"].as_f64().unwrap());
        assert!((f / nf - 1.0).abs() < 1e-3, "t = {t}: {f} Hz vs {nf} Hz");
        assert!((g / ng - 1.0).abs() < 1e-3, "t = {t}: {g} vs {ng}");
        // the global maximum: no higher peak elsewhere (the grid's maximum may sit between
        // its points, but never above the refined one by more than 0.1 %)
        let wide = pc["wide_g"].as_f64().unwrap();
        assert!(
            wide <= g * 1.001,
            "t = {t}: {wide} at {} Hz above {g}",
            pc["wide_f"]
        );
    }
}

#[test]
fn gyros_at_16_m_are_flagged_by_the_analysis_where_mode_one_is_unstable() {
    // The limit-cycle vehicle of gyros_aft_of_the_slope_node...: `stability` flags every
    // analysed time at which its mode 1 is unstable (a shortfall naming bending 1), before
    // any flight of it is trusted; the shipped booster has no such time.
    let aft = booster_with_gyros_at(16.0);
    let times = linear::Times::At((0..=12).map(|i| 10.0 * i as f64).collect());
    let flagged = |v: &Vehicle| {
        let r = linear::analyse(
            v,
            None,
            &FlightOptions::default(),
            &times,
            &AnalysisOptions::default(),
        )
        .unwrap();
        r.times
            .iter()
            .map(|a| {
                let zeta = mode1(&a.closed_loop_modes).damping_ratio;
                let flag = a.shortfalls.iter().any(|s| {
                    s.belongs_to == "bending 1" && s.quantity == "closed-loop damping ratio"
                });
                (a.time_s, zeta, flag)
            })
            .collect::<Vec<_>>()
    };
    let aft_times = flagged(&aft);
    eprintln!("gyros at 16 m: (t, mode 1 damping, flagged) {aft_times:?}");
    let unstable = aft_times.iter().filter(|x| x.1 < 0.0).count();
    assert!(
        unstable >= 3,
        "mode 1 should be unstable late in flight: {aft_times:?}"
    );
    for (t, zeta, flag) in &aft_times {
        assert_eq!(
            *flag,
            *zeta < 0.0,
            "t = {t} s: damping {zeta}, flagged {flag}"
        );
    }
    for (t, zeta, flag) in flagged(&Vehicle::default_booster()) {
        assert!(
            zeta > 0.0 && !flag,
            "shipped booster at {t} s: {zeta} {flag}"
        );
    }
}

#[test]
fn robustness_finds_the_dispersions_that_destabilize_mode_one() {
    // Each row's breaking dispersion, checked on a vehicle built from the file with that
    // dispersion written into it (not through the robustness code's own change of the
    // vehicle): the booster with its bending frequencies 10 % lower (EI x 0.81) has an
    // unstable mode 1 at lift-off, and 5 % lower does not; moving the gyros aft breaks
    // mode 1 by 5 m (the 16.0 m vehicle, 4.8 m aft, is unstable from 80 s).
    let v = Vehicle::default_booster();
    let times: Vec<f64> = (0..=14).map(|i| 10.0 * i as f64).collect();
    let rows = linear::robustness(
        &v,
        None,
        &FlightOptions::default(),
        &times,
        &Default::default(),
    )
    .unwrap();
    let row = |p: linear::Parameter, dir: &str| {
        rows.iter()
            .find(|r| r.parameter == p && r.direction == dir)
            .unwrap()
            .clone()
    };
    let unstable_mode1 = |r: &linear::RobustnessRow| {
        r.broken
            .iter()
            .any(|g| g.belongs_to == "bending 1" && g.quantity == "closed-loop damping ratio")
    };
    let freq = row(linear::Parameter::BendingFrequency, "lower");
    assert_eq!(freq.breaks_at.as_deref(), Some("x0.90"), "{freq:?}");
    assert!(unstable_mode1(&freq), "{freq:?}");
    let gyro = row(linear::Parameter::GyroStation, "aft");
    assert!(unstable_mode1(&gyro), "{gyro:?}");
    // the oracle vehicles, from the file's text
    let text =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/booster.toml"))
            .unwrap();
    let scaled = |k: f64| {
        let line = text
            .lines()
            .find(|l| l.starts_with("bending_stiffness_n_m2"))
            .unwrap();
        let values: Vec<String> = line[line.find('[').unwrap() + 1..line.find(']').unwrap()]
            .split(',')
            .map(|x| format!("{:e}", x.trim().parse::<f64>().unwrap() * k))
            .collect();
        let t = text.replace(
            line,
            &format!("bending_stiffness_n_m2 = [{}]", values.join(", ")),
        );
        Vehicle::from_toml(&t, "booster-scaled-ei.toml").unwrap()
    };
    let mode1_at_liftoff = |v: &Vehicle| {
        let model = Model::new(v, None, Default::default());
        mode1(&closed_loop_modes(&model, &calm_state(v, 0.0), 0.0, 1e-5)).damping_ratio
    };
    let (z90, z95) = (
        mode1_at_liftoff(&scaled(0.81)),
        mode1_at_liftoff(&scaled(0.9025)),
    );
    eprintln!("mode 1 damping at lift-off: frequencies x0.90 {z90:.4}, x0.95 {z95:.4}");
    assert!(z90 < 0.0 && z95 > 0.0, "{z90} {z95}");
}

#[test]
fn the_flight_summary_carries_the_control_margin_check() {
    // `lvwind run` judges the loop along the flight every 10 s (in summary.json and as a
    // WARNING block); the check agrees with `lvwind stability` at the same times, and a
    // shortfall is a warning, not an untrusted flight (exit 0)
    let dir = common::TempDir::new("run-control-margins");
    let out = dir.path().join("out");
    let run = common::lvwind([
        "run",
        "--calm",
        "--no-compare",
        "--no-record",
        "--time-limit",
        "45",
        "--out",
        out.to_str().unwrap(),
    ]);
    let stderr = run.stderr.clone();
    common::ok(run, "lvwind run");
    assert!(stderr.contains("WARNING (control margins)"), "{stderr}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let c = &s["control_margins"];
    let times: Vec<f64> = c["times_s"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_f64().unwrap())
        .collect();
    assert_eq!(times, vec![0.0, 10.0, 20.0, 30.0, 40.0]);
    let mode1_gm = c["shortfalls"]
        .as_array()
        .unwrap()
        .iter()
        .find(|g| {
            g["belongs_to"] == "bending 1" && g["quantity"] == "flexible loop gain margin (dB)"
        })
        .expect("bending 1's gain margin falls short");
    assert_eq!(mode1_gm["times"], 5);
    // the worst is the stability command's at the same time
    let r = linear::analyse(
        &Vehicle::default_booster(),
        None,
        &FlightOptions {
            time_limit_s: 45.0,
            ..FlightOptions::default()
        },
        &linear::Times::At(times),
        &AnalysisOptions::default(),
    )
    .unwrap();
    let smallest = r
        .times
        .iter()
        .map(|a| a.flexible_loop.upper_gain_margin_db.unwrap())
        .fold(f64::INFINITY, f64::min);
    let worst = mode1_gm["worst"]["value"].as_f64().unwrap();
    assert!((worst - smallest).abs() < 1e-9, "{worst} vs {smallest}");
    // a rigid flight has no flexible loop to judge
    let rigid = common::lvwind([
        "run",
        "--calm",
        "--rigid",
        "--no-record",
        "--time-limit",
        "45",
        "--out",
        out.to_str().unwrap(),
    ]);
    common::ok(rigid, "lvwind run --rigid");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(s.get("control_margins").is_none());
}

#[test]
fn the_command_writes_the_table_json_matrices_and_recording() {
    let dir = common::TempDir::new("stability-cli");
    let out = dir.path().join("out");
    let stdout = common::ok(
        common::lvwind([
            "stability",
            "--calm",
            "--at",
            "60,90",
            "--verbose",
            "--out",
            out.to_str().unwrap(),
        ]),
        "lvwind stability",
    );
    assert!(stdout.contains("t = 60.0 s"), "{stdout}");
    assert!(stdout.contains("bending 1"), "{stdout}");
    assert!(stdout.contains("rigid loop: phase margin"), "{stdout}");
    assert!(stdout.contains("flexible loop: phase margin"), "{stdout}");
    assert!(stdout.contains("worst mode"), "{stdout}");
    for sub in ["closed", "open", "rigid-open"] {
        for f in [
            "A.csv",
            "B.csv",
            "C.csv",
            "D.csv",
            "states.txt",
            "inputs.txt",
            "outputs.txt",
        ] {
            let p = linear::matrices_dir(&out, 60.0).join(sub).join(f);
            assert!(p.exists(), "{}", p.display());
        }
    }
    let a = std::fs::read_to_string(linear::matrices_dir(&out, 60.0).join("closed/A.csv")).unwrap();
    let states =
        std::fs::read_to_string(linear::matrices_dir(&out, 60.0).join("closed/states.txt"))
            .unwrap();
    let n = states.lines().count();
    let rows: Vec<&str> = a.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(rows.len(), n);
    assert!(rows.iter().all(|r| r.split(',').count() == n));
    assert!(out.join("stability.rrd").exists());
    // the official CLI reads the recording back: verified, with the analysis's entities
    match rerun_cli() {
        Some(cli) => {
            let rrd = out.join("stability.rrd");
            let v = Command::new(&cli)
                .args(["rrd", "verify"])
                .arg(&rrd)
                .output()
                .unwrap();
            assert!(
                v.status.success(),
                "rerun rrd verify: {}",
                String::from_utf8_lossy(&v.stderr)
            );
            let p = Command::new(&cli)
                .args(["rrd", "print", "-v"])
                .arg(&rrd)
                .output()
                .unwrap();
            let text = String::from_utf8_lossy(&p.stdout);
            for e in [
                "/eigenvalues/track",
                "/eigenvalues/current",
                "/bode/loop_magnitude/curves",
                "/bode/wind_moment_wavelength/curve",
                "/margins/rigid_loop_phase_margin_deg",
            ] {
                assert!(text.contains(e), "{e} missing from the recording");
            }
        }
        None if std::env::var("CI").as_deref() == Ok("true") => {
            panic!("CI=true but no rerun CLI (.ci/run installs rerun-sdk==0.36.3 into .venv)")
        }
        None => eprintln!("note: recording check skipped: no rerun CLI (set LVWIND_RERUN_CLI)"),
    }
    // the JSON on stdout parses and carries the eigenvalues
    let json = common::ok(
        common::lvwind([
            "stability",
            "--calm",
            "--at",
            "60",
            "--json",
            "--no-record",
            "--out",
            out.to_str().unwrap(),
        ]),
        "--json",
    );
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert!(v["times"][0]["closed_loop_modes"].as_array().unwrap().len() >= 10);
    // bad input: one line, exit 2, nothing written
    let bad_out = dir.path().join("bad");
    for args in [
        vec!["stability", "--calm", "--at", "500"],
        vec!["stability", "--calm", "--every", "0"],
        vec!["stability", "--vehicle", "no-such.toml"],
        vec!["stability", "--calm", "--at", "60", "--step", "0"],
    ] {
        let mut a: Vec<&str> = args.clone();
        a.extend(["--out", bad_out.to_str().unwrap()]);
        let r = common::lvwind(&a);
        assert_eq!(r.code, Some(2), "{args:?}: {}", r.stderr);
        common::one_line_error(&r, &format!("{args:?}"));
        assert!(!bad_out.exists(), "{args:?} wrote outputs");
    }
}

#[test]
fn analysis_reports_gain_or_phase_stabilization_for_each_flexible_mode() {
    let v = Vehicle::default_booster();
    let r = linear::analyse(
        &v,
        None,
        &FlightOptions::default(),
        &linear::Times::At(vec![60.0]),
        &AnalysisOptions::default(),
    )
    .unwrap();
    let a = &r.times[0];
    assert!(a.stable);
    let labels: Vec<String> = a
        .mode_stabilization
        .iter()
        .map(|m| m.freedom.label())
        .collect();
    for l in ["bending 1", "bending 2", "bending 3", "slosh 1", "slosh 2"] {
        assert!(labels.iter().any(|x| x == l), "{l} missing from {labels:?}");
    }
    assert!(a.rigid_loop.phase_margin_deg.unwrap() > 10.0);
    assert!(a.derivative_check.eigenvalue_relative_difference < 1e-4);
}
