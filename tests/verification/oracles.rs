//! Verification that can fail: each test states a law the equations must obey and checks
//! the program against it with an oracle computed here, independently of the program's
//! own intermediate values.
//!
//! - free-end balance: the loads summed from the nose vanish at the gimbal once the thrust
//!   is applied where it acts (and nothing is left at the nose tip), rigid and flexible;
//! - power balance: along a flight with every force on, the mechanical energy changes at the
//!   rate the forces work, in total and for the elastic and slosh motion alone;
//! - free decay: a small modal or slosh deflection at a frozen time oscillates at the
//!   frequency and decays at the damping ratio that the modal analysis and the
//!   spring-mass analog (with the body's reaction and the thrust) predict;
//! - the shaping filter and actuator answer a step as their transfer functions do
//!   (scipy.signal as the oracle).
//!
//! `docs/verification.md` lists the figures and the mutations each test catches.

// The kernels here index parallel arrays (modes, tanks, segments) by one index, as the
// library does.
#![allow(clippy::needless_range_loop)]

use crate::common::trail;
use lvwind::flight::bending_moments;
use lvwind::flight::{Gravity, Model, ModelOptions, StateLayout};
use lvwind::numerics::{Integrator, Tolerances};
use lvwind::vehicle::Vehicle;
use lvwind::wind::WindProfile;
use std::f64::consts::PI;

fn lerp(a: f64, b: f64, f: f64) -> f64 {
    a + f * (b - a)
}

/// The states of `model` at the times `times` (increasing, after the vertical rise), flown
/// from lift-off with the flight's tolerances.
fn states_at(model: &Model, times: &[f64]) -> Vec<(f64, Vec<f64>)> {
    let tol = Tolerances {
        relative: 1e-7,
        absolute: model.state_scales().iter().map(|s| s * 1e-7).collect(),
        min_step_s: 1e-8,
        max_step_s: 0.05,
    };
    let mut it = Integrator::new(model.layout.len(), tol, 1e-3);
    let mut x = model.initial_state();
    let mut t = 0.0;
    // the pitch program has a corner at the end of the vertical rise: land on it
    it.advance_to(
        model,
        &mut t,
        &mut x,
        model.vehicle.control.vertical_until_s,
    )
    .unwrap();
    times
        .iter()
        .map(|&tt| {
            it.advance_to(model, &mut t, &mut x, tt).unwrap();
            (t, x.clone())
        })
        .collect()
}

/// Sample times along the flight through a trail: every 0.5 s from 16 s to 84 s, off the
/// snapshot times (every 5 s), where the interpolated properties have corners.
fn flight_times() -> Vec<f64> {
    (0..137).map(|k| 16.25 + 0.5 * k as f64).collect()
}

// ---------------------------------------------------------------------------------------
// Free-end balance

/// Worst free-end residuals along the flight through trail E: (|BM(0)| / peak |BM|,
/// |V(0) - T sin psi| / peak |V|, the largest |BM| or |V| at the nose tip / the peaks), and
/// the axial compressive load's: |P(0) - T cos psi| / T and the largest |P| at the nose tip.
fn free_end_residuals_with_axial(opts: ModelOptions, what: &str) -> (f64, f64, f64, (f64, f64)) {
    let v = Vehicle::default_booster();
    let p = trail("trail-e.csv");
    let model = Model::new(&v, Some(&p), opts);
    let (mut pk_m, mut pk_v, mut m0, mut v0, mut tip) = (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let (mut p0, mut ptip) = (0.0f64, 0.0f64);
    let mut dx = vec![0.0; model.layout.len()];
    for (t, x) in states_at(&model, &flight_times()) {
        let ev = model.evaluate(t, &x, &mut dx);
        let bm = bending_moments(&ev);
        let (m, s) = (&bm.force_summation_n_m, &bm.shear_force_n);
        pk_m = m.iter().fold(pk_m, |a, b| a.max(b.abs()));
        pk_v = s.iter().fold(pk_v, |a, b| a.max(b.abs()));
        // the thrust at the gimbal, T (cos psi, -sin psi): its lateral part closes the shear
        m0 = m0.max(m[0].abs());
        v0 = v0.max((s[0] + ev.thrust_lateral_n).abs());
        tip = tip
            .max(m.last().unwrap().abs())
            .max(s.last().unwrap().abs());
        // the axial load: the thrust's axial part T cos(psi) at the gimbal, nothing at the tip
        let p = lvwind::flight::sample_loads(&ev, v.load_station_m).axial_load_n;
        let thrust = ev.thrust_n * ev.thrust_angle_rad.cos();
        p0 = p0.max((p[0] - thrust).abs() / thrust);
        ptip = ptip.max(p.last().unwrap().abs());
    }
    eprintln!(
        "free ends ({what}): BM(0) {:.3e} of peak {pk_m:.3e} N m; V(0) - T sin psi {:.3e} of peak {pk_v:.3e} N; P(0) - T cos psi {p0:.2e} of T, P at the tip {ptip:e} N",
        m0,
        v0
    );
    (m0 / pk_m, v0 / pk_v, tip / pk_m.min(pk_v), (p0, ptip))
}

/// Asserts that the loads of a flight with `opts` close at both free ends to about twice
/// what the summation achieves (exactly at the nose tip): the gimbal moment within 0.1 % of
/// the peak moment (measured 0.047 to 0.054 %, flexible, slosh frozen and rigid, the
/// quadrature of the distributed loads against the pitch equation's integrals), the shear
/// within 0.02 % of the peak shear (measured 0.0046 to 0.0072 %).
fn assert_free_ends_balance(opts: ModelOptions, what: &str) {
    let (m0, v0, tip, (p0, ptip)) = free_end_residuals_with_axial(opts, what);
    // the axial load sums m_j a_xl + D_j: at the gimbal m a_xl + D, which the axial equation
    // of motion makes T cos(psi) but for its terms in the first moment S1 of the elastic and
    // slosh displacements about the reference point (S1 theta'' + 2 theta' S1'), which the
    // uniform a_xl leaves out: measured 6.6e-16 of T rigid, 3.8e-7 with the slosh frozen,
    // 6.2e-6 flexible; within 2e-5
    assert!(
        p0 < 2e-5,
        "{what}: axial load at the gimbal off T cos psi by {p0:.2e} of T"
    );
    assert!(ptip == 0.0, "{what}: axial load at the nose tip {ptip:e}");
    assert!(
        m0 < 1e-3,
        "{what}: BM at the gimbal is {:.2} % of the peak",
        100.0 * m0
    );
    assert!(
        v0 < 2e-4,
        "{what}: shear at the gimbal less the lateral thrust is {:.2} % of the peak",
        100.0 * v0
    );
    assert!(tip == 0.0, "{what}: load at the nose tip {tip:e}");
}

#[test]
fn loads_balance_at_both_free_ends_in_flexible_flight() {
    assert_free_ends_balance(ModelOptions::default(), "flexible");
}

#[test]
fn loads_balance_at_both_free_ends_with_the_slosh_frozen_and_the_bending_free() {
    // the frozen slosh masses ride with the bending structure (dynamics.rs): the loads must
    // carry them with the tank wall's acceleration, or the gimbal moment does not close
    let frozen = ModelOptions {
        response: lvwind::flight::Response::dynamic(true, false),
        ..ModelOptions::default()
    };
    assert_free_ends_balance(frozen, "slosh frozen");
}

#[test]
fn loads_balance_at_both_free_ends_in_rigid_flight() {
    let rigid = ModelOptions {
        response: lvwind::flight::Response::Rigid,
        ..ModelOptions::default()
    };
    assert_free_ends_balance(rigid, "rigid");
}

#[test]
fn with_the_p_delta_switch_off_the_gimbal_moment_is_the_drags_missing_moment() {
    // With ModelOptions::p_delta off the pitch equation lacks the drag's moment D u_D at the
    // cone's deflection (u_D = sum w_cone,j u_j) while the loads still sum it: BM(0) is then
    // D u_D (the pitch acceleration short by D u_D / I, whose inertia about the gimbal is
    // I theta''), to the summation's quadrature (0.05 % of the peak).
    let v = Vehicle::default_booster();
    let p = trail("trail-e.csv");
    let opts = ModelOptions {
        p_delta: false,
        ..ModelOptions::default()
    };
    let model = Model::new(&v, Some(&p), opts);
    let lay = model.layout;
    let g = &v.grid;
    let mut dx = vec![0.0; lay.len()];
    let (mut pk, mut worst, mut largest) = (0.0f64, 0.0f64, 0.0f64);
    for (t, x) in states_at(&model, &flight_times()) {
        let ev = model.evaluate(t, &x, &mut dx);
        let bm = bending_moments(&ev);
        let (sa, sb, f) = v.snapshot_pair(t);
        let mut ud = 0.0;
        for j in 0..g.len() {
            for i in 0..lay.modes {
                ud += g.cone_weight[j] * lerp(sa.phi_mid[i][j], sb.phi_mid[i][j], f) * x[lay.q(i)];
            }
        }
        let dm = ev.drag_n * ud;
        pk = bm
            .force_summation_n_m
            .iter()
            .fold(pk, |a, b| a.max(b.abs()));
        worst = worst.max((bm.force_summation_n_m[0] - dm).abs());
        largest = largest.max(dm.abs());
    }
    eprintln!(
        "p_delta off: |BM(0) - D u_D| {worst:.3e}, |D u_D| up to {largest:.3e}, peak {pk:.3e} N m"
    );
    assert!(
        largest > 2e-3 * pk,
        "the drag's moment {largest:e} is too small to tell"
    );
    assert!(worst < 5e-4 * pk, "BM(0) is not D u_D: {worst:e} of {pk:e}");
}

/// The booster with `extra` kg m^2 of pitch inertia added to its payload (a point mass of
/// no inertia of its own), the snapshots and pitch program prepared again.
fn booster_with_payload_inertia(extra: f64) -> (Vehicle, usize) {
    let mut v = Vehicle::default_booster();
    let p = v
        .point_masses
        .iter()
        .position(|p| p.name == "payload")
        .expect("the booster carries a payload");
    assert_eq!(v.point_masses[p].pitch_inertia_kg_m2, 0.0);
    v.point_masses[p].pitch_inertia_kg_m2 += extra;
    v.prepare("booster with payload inertia").unwrap();
    (v, p)
}

#[test]
fn a_point_masss_pitch_inertia_adds_its_couple_where_it_sits_and_keeps_the_gimbal_balanced() {
    // A differential oracle. Give the payload (35.3 m) a pitch inertia dI = 1e6 kg m^2 and
    // evaluate the rigid vehicle with and without it at the same states along trail E. The
    // pitch equation then has dI more inertia and the loads one more couple, -dI theta'',
    // acting at the payload's station and nowhere else:
    // - the moment difference M_dI(s) - M_0(s) jumps by -dI theta''_dI across the payload's
    //   station going aft (each side extrapolated to it, linearly from its two nearest edges, which
    //   leaves the smooth part's change of slope and curvature; the difference otherwise
    //   comes from the change of theta'' alone, smooth except for the payload's own
    //   lateral inertia, a change of slope);
    // - the gimbal moment of the heavier vehicle still balances: BM(0) changes by no more
    //   than the summation's quadrature residual scaled with theta''.
    let d_inertia = 1e6;
    let base = Vehicle::default_booster();
    let (heavy, p) = booster_with_payload_inertia(d_inertia);
    let sp = heavy.point_masses[p].station_m;
    let prof = trail("trail-e.csv");
    let rigid = ModelOptions {
        response: lvwind::flight::Response::Rigid,
        ..ModelOptions::default()
    };
    let m0 = Model::new(&base, Some(&prof), rigid);
    let m1 = Model::new(&heavy, Some(&prof), rigid);
    let e = &heavy.grid.edges;
    let k = e.iter().rposition(|&s| s < sp).unwrap();
    assert!(k >= 1 && k + 2 < e.len());
    let (mut d0, mut d1) = (vec![0.0; m0.layout.len()], vec![0.0; m1.layout.len()]);
    let (mut worst_jump, mut worst_gimbal, mut peak): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for (t, x) in states_at(&m0, &flight_times()) {
        let (ev0, ev1) = (m0.evaluate(t, &x, &mut d0), m1.evaluate(t, &x, &mut d1));
        let thdd = d1[StateLayout::THETA_DOT];
        let (b0, b1) = (bending_moments(&ev0), bending_moments(&ev1));
        let dm: Vec<f64> = (0..e.len())
            .map(|j| b1.force_summation_n_m[j] - b0.force_summation_n_m[j])
            .collect();
        let side = |a: usize, b: usize| dm[b] + (dm[b] - dm[a]) * (sp - e[b]) / (e[b] - e[a]);
        // aft across the station: the couple acts on every station behind it
        let jump = side(k - 1, k) - side(k + 2, k + 1);
        let want = -d_inertia * thdd;
        worst_jump = worst_jump.max((jump - want).abs());
        worst_gimbal = worst_gimbal.max(dm[0].abs());
        peak = peak.max(want.abs());
    }
    // measured against the largest couple of the flight (theta'' passes through zero)
    let (worst_jump, worst_gimbal) = (worst_jump / peak, worst_gimbal / peak);
    eprintln!(
        "payload couple: jump within {:.2e} of -dI theta'' (largest {peak:.3e} N m); gimbal moment changed by {:.2e} of it",
        worst_jump, worst_gimbal
    );
    assert!(peak > 1e3, "theta'' too small to test: {peak}");
    // measured: 1.2e-4 and 2.9e-4 (the extrapolation's and the quadrature's residuals); a
    // couple of half its size would leave 0.5
    assert!(
        worst_jump < 1e-3,
        "the couple's jump is off by {:.2} %",
        100.0 * worst_jump
    );
    assert!(
        worst_gimbal < 1e-3,
        "the gimbal moment moved by {:.2} % of the couple",
        100.0 * worst_gimbal
    );
}

#[test]
fn loads_and_modes_carry_the_same_modal_forces() {
    // The force-summation moment and the mode-displacement moment EI u'' must have the same
    // modal content: int BM phi_i'' ds is the generalized elastic force of mode i whichever
    // route gives BM (by parts twice, both ends free). With the P-delta stiffness in the
    // modal equations they agree to 1 % of the largest modal force; without it (the loads
    // sum the axial loads at the deflection, the modes do not feel them) mode 1 is 8 % off.
    // Point by point they differ more (up to 10 % of the peak at the load station), since
    // three modes represent the moment's shape only roughly: see docs/verification.md.
    let v = Vehicle::default_booster();
    let p = trail("trail-e.csv");
    let model = Model::new(&v, Some(&p), ModelOptions::default());
    let lay = model.layout;
    let g = &v.grid;
    let mut dx = vec![0.0; lay.len()];
    let mut worst: f64 = 0.0;
    for (t, x) in states_at(
        &model,
        &[35.0, 45.0, 50.0, 57.0, 60.0, 65.0, 70.0, 75.0, 80.0],
    ) {
        let ev = model.evaluate(t, &x, &mut dx);
        let bm = bending_moments(&ev);
        let (sa, _, _) = v.snapshot_pair(t);
        let project = |m: &[f64], i: usize| -> f64 {
            (0..g.edges.len() - 1)
                .map(|e| {
                    0.5 * (g.edges[e + 1] - g.edges[e])
                        * (m[e] * sa.curvature_edge[i][e] + m[e + 1] * sa.curvature_edge[i][e + 1])
                })
                .sum()
        };
        let fs: Vec<f64> = (0..lay.modes)
            .map(|i| project(&bm.force_summation_n_m, i))
            .collect();
        let md: Vec<f64> = (0..lay.modes)
            .map(|i| project(&bm.mode_displacement_n_m, i))
            .collect();
        let scale = md.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        for i in 0..lay.modes {
            worst = worst.max((fs[i] - md[i]).abs() / scale);
        }
    }
    eprintln!("modal content of the force-summation vs the mode-displacement moment: {:.3} % of the largest", 100.0 * worst);
    assert!(
        worst < 0.01,
        "modal forces differ by {:.2} %",
        100.0 * worst
    );
}

// ---------------------------------------------------------------------------------------
// Power balance

/// The mechanical energy of the flight state, (total, elastic and slosh): the kinetic
/// energy of every modelled mass point from its velocity (body-axis components, P at the
/// CG, modes orthogonal to the rigid motions) plus the modal strain energy; and the part
/// that moves relative to the body: 1/2 M_i q_i'^2 + 1/2 M_i w_i^2 q_i^2 + 1/2 m_k y_k'^2.
fn energies(model: &Model, t: f64, x: &[f64]) -> (f64, f64) {
    let v = model.vehicle;
    let lay = model.layout;
    let p = v.at(t.min(v.burn_time_s));
    let (u, vv, thd) = (
        x[StateLayout::U],
        x[StateLayout::V],
        x[StateLayout::THETA_DOT],
    );
    let (mut s1, mut s1d, mut j2, mut cross, mut elastic) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for i in 0..lay.modes {
        let (q, qd) = (x[lay.q(i)], x[lay.q_dot(i)]);
        j2 += p.gen_mass[i] * q * q;
        elastic += 0.5 * p.gen_mass[i] * (qd * qd + p.omega[i] * p.omega[i] * q * q);
    }
    for k in 0..lay.slosh {
        let mk = p.slosh_mass[k];
        let dk = p.slosh_station[k] - p.cg_m;
        let (mut y, mut yd) = (x[lay.xi(k)], x[lay.xi_dot(k)]);
        for i in 0..lay.modes {
            y += p.slosh_phi[k][i] * x[lay.q(i)];
            yd += p.slosh_phi[k][i] * x[lay.q_dot(i)];
        }
        s1 += mk * y;
        s1d += mk * yd;
        j2 += mk * y * y;
        cross += thd * mk * dk * yd;
        elastic += 0.5 * mk * yd * yd;
    }
    let m = p.mass_kg;
    let total = 0.5 * m * (u * u + vv * vv) - u * thd * s1
        + vv * s1d
        + cross
        + 0.5 * thd * thd * (p.inertia_kg_m2 + j2)
        + elastic;
    (total, elastic)
}

/// The power of every force on the flight state (t, x), each from its own force and the
/// velocity of the point it acts on: (total, on the elastic and slosh motion relative to
/// the body, the sum of the magnitudes of the terms of each).
fn powers(model: &Model, t: f64, x: &[f64], dx: &[f64]) -> ([f64; 2], [f64; 2]) {
    let v = model.vehicle;
    let lay = model.layout;
    let (n, ns) = (lay.modes, lay.slosh);
    let tp = t.min(v.burn_time_s);
    let p = v.at(tp);
    let (sa, sb) = (p.before, p.after);
    let f = p.weight;
    let mut scratch = vec![0.0; x.len()];
    let ev = model.evaluate(t, x, &mut scratch);
    let (u, vv, th, thd) = (
        x[StateLayout::U],
        x[StateLayout::V],
        x[StateLayout::THETA],
        x[StateLayout::THETA_DOT],
    );
    let (sth, cth) = th.sin_cos();
    let xcg = p.cg_m;
    let q = |i: usize| x[lay.q(i)];
    let qd = |i: usize| x[lay.q_dot(i)];
    let mut total = Vec::new();
    let mut rel = Vec::new();

    // thrust T (cos psi, -sin psi) at the gimbal, at (-x_cg, u_g) from P
    let (ug, ugd) = (0..n).fold((0.0, 0.0), |a, i| {
        (a.0 + p.gimbal[i][0] * q(i), a.1 + p.gimbal[i][0] * qd(i))
    });
    let (tx, ty) = (
        ev.thrust_n * ev.thrust_angle_rad.cos(),
        -ev.thrust_n * ev.thrust_angle_rad.sin(),
    );
    total.push(tx * (u - thd * ug) + ty * (vv - thd * xcg + ugd));
    rel.push(ty * ugd);

    // aerodynamic normal force n_j at each segment (segment sums, not the influence
    // coefficients), drag spread over the cone at the elastic deflection; with gust
    // penetration each segment's wind angle from the wind at its own altitude
    // h + (s - x_cg) sin(theta), atan2(-(v + W sin theta), u - W cos theta)
    let g = &v.grid;
    let penetration = model.options.gust_penetration && model.wind.is_some();
    let wind_angle = |s: f64| {
        if !penetration {
            return ev.alpha_total_rad;
        }
        let w = model.wind_at(x[StateLayout::Z] + (s - xcg) * sth);
        (-(vv + w * sth)).atan2(u - w * cth)
    };
    let qs = ev.dynamic_pressure_pa * v.reference_area_m2();
    let va = ev.airspeed_m_s;
    let (mut p_aero, mut p_aero_rel, mut p_drag) = (0.0, 0.0, 0.0);
    for j in 0..g.len() {
        let s = g.mids[j];
        let (mut uj, mut ujd, mut sj) = (0.0, 0.0, 0.0);
        for i in 0..n {
            uj += lerp(sa.phi_mid[i][j], sb.phi_mid[i][j], f) * q(i);
            ujd += lerp(sa.phi_mid[i][j], sb.phi_mid[i][j], f) * qd(i);
            sj += lerp(sa.slope_mid[i][j], sb.slope_mid[i][j], f) * q(i);
        }
        let alpha = wind_angle(s) + sj - (thd * (s - xcg) + ujd) / va;
        let nj = qs
            * (ev.normal_force_slopes[0] * g.cone_weight[j]
                + ev.normal_force_slopes[1] * g.cylinder_weight[j])
            * alpha;
        p_aero += nj * (vv + thd * (s - xcg) + ujd);
        p_aero_rel += nj * ujd;
        p_drag += -ev.drag_n * g.cone_weight[j] * (u - thd * uj);
    }
    total.push(p_aero);
    total.push(p_drag);
    rel.push(p_aero_rel);

    // gravity on all the mass: -g d/dt (m Z + cos(theta) S1) at fixed mass
    let (mut s1, mut s1d) = (0.0, 0.0);
    let mut y = [0.0; 4];
    let mut yd = [0.0; 4];
    for k in 0..ns {
        y[k] = x[lay.xi(k)];
        yd[k] = x[lay.xi_dot(k)];
        for i in 0..n {
            y[k] += p.slosh_phi[k][i] * q(i);
            yd[k] += p.slosh_phi[k][i] * qd(i);
        }
        s1 += p.slosh_mass[k] * y[k];
        s1d += p.slosh_mass[k] * yd[k];
    }
    let gr = ev.gravity_m_s2;
    total.push(-gr * (p.mass_kg * (u * sth + vv * cth) - sth * thd * s1 + cth * s1d));

    // structural damping of the modes
    let damp: f64 = (0..n)
        .map(|i| -2.0 * p.zeta[i] * p.omega[i] * p.gen_mass[i] * qd(i) * qd(i))
        .sum();
    total.push(damp);
    rel.push(damp);

    // slosh: spring w_k^2 = (w^2/a_x) a_x and damper 2 z w m_k on xi_k
    let ax = ev.axial_specific_force_m_s2;
    for k in 0..ns {
        let mk = p.slosh_mass[k];
        let w2 = p.slosh_fsq[k] * ax.max(0.0);
        let (xi, xid) = (x[lay.xi(k)], x[lay.xi_dot(k)]);
        let ps = -mk * w2 * xi * xid - 2.0 * p.slosh_zeta[k] * w2.sqrt() * mk * xid * xid;
        total.push(ps);
        rel.push(ps);
    }

    // the slosh masses' axial loads at their offset from the deflected tank: the couple
    // m_k a_x xi_k on the beam at s_k (it turns with the slope there)
    let mut p_couple = 0.0;
    for k in 0..ns {
        for i in 0..n {
            p_couple += p.slosh_slope[k][i] * p.slosh_mass[k] * ax * x[lay.xi(k)] * qd(i);
        }
    }
    // and its reciprocal on the slosh mass, m_k a_x sigma_k along the tilted tank's lateral
    // direction (sigma_k the tank's slope): together the work of the potential
    // -m_k a_x xi_k sigma_k (docs/equations.md, "Slosh coupling")
    for k in 0..ns {
        let sigma: f64 = (0..n).map(|i| p.slosh_slope[k][i] * q(i)).sum();
        p_couple += p.slosh_mass[k] * ax * sigma * x[lay.xi_dot(k)];
    }
    total.push(p_couple);
    rel.push(p_couple);

    // the compression P(s) through the bending slope: int P u' u'' ds (P-delta), P(s) the
    // axial load of every mass forward of s and the drag forward of s
    let mut p_geo = 0.0;
    if model.options.p_delta {
        for j in 0..g.len() {
            let mid = g.mids[j];
            let mut ahead = 0.0;
            let mut drag_ahead = 0.0;
            for jj in 0..g.len() {
                let w = if jj > j {
                    1.0
                } else if jj == j {
                    0.5
                } else {
                    0.0
                };
                ahead += w * lerp(sa.segment_mass_kg[jj], sb.segment_mass_kg[jj], f);
                drag_ahead += w * g.cone_weight[jj];
            }
            ahead += v
                .point_masses
                .iter()
                .filter(|pm| pm.station_m > mid)
                .map(|pm| pm.mass_kg)
                .sum::<f64>();
            for k in 0..v.tanks.len() {
                if p.slosh_station[k] > mid {
                    ahead += p.slosh_mass[k];
                }
            }
            let compression = ax * ahead + ev.drag_n * drag_ahead;
            let (mut sl, mut sld) = (0.0, 0.0);
            for i in 0..n {
                let ph = lerp(sa.slope_mid[i][j], sb.slope_mid[i][j], f);
                sl += ph * q(i);
                sld += ph * qd(i);
            }
            p_geo += compression * sl * sld * (g.edges[j + 1] - g.edges[j]);
        }
    }
    total.push(p_geo);
    rel.push(p_geo);

    // the body's motion working on the elastic and slosh masses (the frame's lateral
    // acceleration and gravity on the slosh masses, the centrifugal load on the modes)
    let (vdot, thdd) = (dx[StateLayout::V], dx[StateLayout::THETA_DOT]);
    for k in 0..ns {
        let dk = p.slosh_station[k] - xcg;
        let frame = vdot + thd * u + thdd * dk - thd * thd * y[k] + gr * cth;
        rel.push(-p.slosh_mass[k] * yd[k] * frame);
    }
    rel.push(thd * thd * (0..n).map(|i| p.gen_mass[i] * q(i) * qd(i)).sum::<f64>());

    let sum = |a: &[f64]| {
        [
            a.iter().sum::<f64>(),
            a.iter().map(|x| x.abs()).sum::<f64>(),
        ]
    };
    (sum(&total), sum(&rel))
}

/// The rate of change of the energies along the flow at fixed time: the directional
/// derivative of `energies` along dx (central difference; the elastic energy is quadratic,
/// so that one is exact to round-off).
fn energy_rates(model: &Model, t: f64, x: &[f64], dx: &[f64]) -> (f64, f64) {
    let h = 1e-4;
    let shifted = |s: f64| -> Vec<f64> { x.iter().zip(dx).map(|(a, b)| a + s * h * b).collect() };
    let (a, b) = (
        energies(model, t, &shifted(1.0)),
        energies(model, t, &shifted(-1.0)),
    );
    ((a.0 - b.0) / (2.0 * h), (a.1 - b.1) / (2.0 * h))
}

/// Worst power-balance residuals along the flight through `profile` (total, elastic), each
/// relative to the sum of the magnitudes of its power terms at that instant; and the
/// largest mass-flow power (the explicit rate of the energy at a fixed state) relative to
/// the thrust's power.
fn power_balance(v: &Vehicle, profile: &str, times: &[f64]) -> (f64, f64, f64) {
    let p = trail(profile);
    let model = Model::new(v, Some(&p), ModelOptions::default());
    let mut dx = vec![0.0; model.layout.len()];
    let (mut worst_total, mut worst_rel, mut flow) = (0.0f64, 0.0f64, 0.0f64);
    for (t, x) in states_at(&model, times) {
        model.evaluate(t, &x, &mut dx);
        let (de, de_rel) = energy_rates(&model, t, &x, &dx);
        let (pt, pr) = powers(&model, t, &x, &dx);
        worst_total = worst_total.max((de - pt[0]).abs() / pt[1]);
        worst_rel = worst_rel.max((de_rel - pr[0]).abs() / pr[1]);
        if std::env::var("LVWIND_DEBUG").is_ok() {
            eprintln!(
                "{t:.2}: total {:.3e} of {:.3e}; elastic {:.3e} of {:.3e} (de {:.4e} p {:.4e})",
                de - pt[0],
                pt[1],
                de_rel - pr[0],
                pr[1],
                de_rel,
                pr[0]
            );
        }
        // the mass-flow term: dE/dt = (forces' power) + dE/dt at fixed state (off the
        // snapshot times, where the interpolated properties have corners)
        if (t / v.snapshot_interval_s).fract().abs() < 1e-9 {
            continue;
        }
        let h = 1e-3;
        let et = (energies(&model, t + h, &x).0 - energies(&model, t - h, &x).0) / (2.0 * h);
        flow = flow.max(et.abs() / pt[1]);
    }
    eprintln!(
        "power balance through {profile}: total {worst_total:.2e}, elastic and slosh {worst_rel:.2e} (of the sum of |terms|); mass-flow power up to {flow:.2e} of it"
    );
    (worst_total, worst_rel, flow)
}

#[test]
fn energy_changes_at_the_power_of_the_forces_along_a_flight() {
    let v = Vehicle::default_booster();
    // between snapshots: the derivative interpolates the aerodynamic influence coefficients
    // (products of mode values) linearly, the oracle the mode values themselves, which
    // differ by f (1 - f) of the products' changes over 5 s: a few 1e-7 of the elastic power
    let (total, elastic, flow) = power_balance(&v, "trail-e.csv", &flight_times());
    assert!(
        total < 1e-8,
        "total energy rate off by {total:e} of the power terms"
    );
    assert!(
        elastic < 1e-5,
        "elastic and slosh energy rate off by {elastic:e} of the power terms"
    );
    // the mass flow changes the energy too, as derived in docs/equations.md: it is not zero
    assert!(flow > 1e-4, "mass-flow power {flow:e}");
    // at the snapshot times nothing is interpolated: the balance holds to round-off
    let snapshots: Vec<f64> = (4..=16).map(|k| 5.0 * k as f64).collect();
    let (total, elastic, _) = power_balance(&v, "trail-e.csv", &snapshots);
    assert!(
        total < 1e-9,
        "at the snapshots: total energy rate off by {total:e}"
    );
    assert!(
        elastic < 1e-9,
        "at the snapshots: elastic and slosh energy rate off by {elastic:e}"
    );
}

// ---------------------------------------------------------------------------------------
// Free decay

/// The booster with its properties frozen at the snapshot at `t` (s).
fn frozen_at(t: f64) -> Vehicle {
    let mut v = Vehicle::default_booster();
    let s = v
        .snapshots
        .iter()
        .find(|s| s.time_s == t)
        .expect("a snapshot at that time")
        .clone();
    v.snapshots = vec![s];
    v
}

/// Peaks of a sampled signal (time, value), refined by a parabola through each local
/// maximum and its neighbours.
fn peaks(ts: &[f64], ys: &[f64]) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for i in 1..ys.len() - 1 {
        if ys[i] > ys[i - 1] && ys[i] >= ys[i + 1] && ys[i] > 0.0 {
            let (a, b, c) = (ys[i - 1], ys[i], ys[i + 1]);
            let d = 0.5 * (a - c) / (a - 2.0 * b + c);
            let h = ts[i + 1] - ts[i];
            out.push((ts[i] + d * h, b - 0.25 * (a - c) * d));
        }
    }
    out
}

/// Damping ratio and undamped natural frequency (rad/s) from the peaks of a free decay:
/// the logarithmic decrement over the peaks and the mean period.
fn decay_fit(pk: &[(f64, f64)]) -> (f64, f64) {
    let n = (pk.len() - 1) as f64;
    let period = (pk.last().unwrap().0 - pk[0].0) / n;
    let delta = (pk[0].1 / pk.last().unwrap().1).ln() / n;
    let zeta = delta / (4.0 * PI * PI + delta * delta).sqrt();
    (zeta, 2.0 * PI / period / (1.0 - zeta * zeta).sqrt())
}

/// Integrates `model` from `x` for `duration` s, sampling `index` of the state every `dt`.
fn record(
    model: &Model,
    mut x: Vec<f64>,
    index: usize,
    duration: f64,
    dt: f64,
) -> (Vec<f64>, Vec<f64>) {
    let tol = Tolerances {
        relative: 1e-10,
        absolute: model.state_scales().iter().map(|s| s * 1e-10).collect(),
        min_step_s: 1e-9,
        max_step_s: dt,
    };
    let mut it = Integrator::new(model.layout.len(), tol, 1e-4);
    let mut t = 0.0;
    let (mut ts, mut ys) = (vec![0.0], vec![x[index]]);
    let steps = (duration / dt).round() as usize;
    let mut rigid: f64 = 0.0;
    for k in 1..=steps {
        it.advance_to(model, &mut t, &mut x, k as f64 * dt).unwrap();
        ts.push(t);
        ys.push(x[index]);
        rigid = rigid
            .max(x[StateLayout::U].abs())
            .max(x[StateLayout::V].abs())
            .max(x[StateLayout::THETA_DOT].abs() * model.vehicle.length_m);
    }
    if !model.options.thrust {
        // without thrust (and with no air, gravity or slosh) a free-free mode moves no rigid
        // freedom: the body stays at rest
        assert!(rigid < 1e-9, "the body moved at {rigid:e} m/s");
    }
    (ts, ys)
}

#[test]
fn bending_modes_decay_at_their_damping_ratio_and_frequency() {
    // Structure alone at 60 s (no air, thrust, gravity, control; slosh frozen): each mode
    // is a damped oscillator with the modal analysis's frequency and the input damping.
    // The modal analysis is of the non-sloshing beam; a frozen slosh mass rides with the
    // structure and lowers the frequencies (tests/verification/slosh_coupling.rs checks that against the
    // beam with the masses attached), so here the slosh masses are taken out.
    let mut v = frozen_at(60.0);
    for s in &mut v.snapshots[0].slosh {
        s.mass_kg = 0.0;
    }
    let opts = ModelOptions {
        response: lvwind::flight::Response::dynamic(true, false),
        gravity: Gravity::Off,
        aerodynamics: false,
        thrust: false,
        control: false,
        vacuum: true,
        ..ModelOptions::default()
    };
    let model = Model::new(&v, None, opts);
    let lay = model.layout;
    let snap = &v.snapshots[0];
    for i in 0..lay.modes {
        let w = snap.frequency_rad_s[i];
        let mut x = model.initial_state();
        x[lay.q(i)] = 0.01;
        let period = 2.0 * PI / w;
        let (ts, ys) = record(&model, x, lay.q(i), 12.0 * period, period / 400.0);
        let (zeta, wn) = decay_fit(&peaks(&ts, &ys));
        let z0 = v.modal_damping[i];
        eprintln!(
            "mode {}: damping {zeta:.5} (input {z0}), {:.4} Hz (modal analysis {:.4} Hz)",
            i + 1,
            wn / (2.0 * PI),
            w / (2.0 * PI)
        );
        assert!(
            (zeta / z0 - 1.0).abs() < 0.02,
            "mode {}: damping ratio {zeta} vs {z0}",
            i + 1
        );
        assert!(
            (wn / w - 1.0).abs() < 0.02,
            "mode {}: frequency {wn} vs {w} rad/s",
            i + 1
        );
    }
}

/// The coupled slosh modes of the two tanks on the free rigid body under the axial
/// specific force `ax`: with the lateral and pitch reactions eliminated, M xi'' + C xi' +
/// K xi = 0, M_kl = m_k delta_kl - m_k m_l / m - m_k d_k m_l d_l / I, K_kl = k_k delta_kl +
/// m_k d_k a_x m_l / I (the slosh masses' axial inertia at their offsets turns the body),
/// C = diag(2 z_k w_k m_k). Returns, for each mode, (undamped frequency rad/s, damping
/// ratio, eigenvector of the undamped problem), from the eigenvalues of the first-order
/// system.
fn slosh_modes(v: &Vehicle, ax: f64) -> Vec<(f64, f64, [f64; 2])> {
    use nalgebra::{Matrix2, Matrix4};
    let s = &v.snapshots[0];
    let (m, i0, xcg) = (
        s.mass.mass_kg,
        s.mass.pitch_inertia_kg_m2,
        s.mass.cg_station_m,
    );
    let mk = [s.slosh[0].mass_kg, s.slosh[1].mass_kg];
    let dk = [s.slosh[0].station_m - xcg, s.slosh[1].station_m - xcg];
    let kk = [
        mk[0] * s.slosh[0].frequency_squared_per_accel * ax,
        mk[1] * s.slosh[1].frequency_squared_per_accel * ax,
    ];
    let mass = Matrix2::from_fn(|a, b| {
        (if a == b { mk[a] } else { 0.0 }) - mk[a] * mk[b] / m - mk[a] * dk[a] * mk[b] * dk[b] / i0
    });
    let stiff = Matrix2::from_fn(|a, b| {
        (if a == b { kk[a] } else { 0.0 }) + mk[a] * dk[a] * ax * mk[b] / i0
    });
    let damp = Matrix2::from_fn(|a, b| {
        if a == b {
            2.0 * s.slosh[a].damping_ratio * (kk[a] / mk[a]).sqrt() * mk[a]
        } else {
            0.0
        }
    });
    let minv = mass.try_inverse().unwrap();
    let (mk_, mc) = (minv * stiff, minv * damp);
    let sys = Matrix4::from_fn(|r, c| match (r < 2, c < 2) {
        (true, true) => 0.0,
        (true, false) => {
            if c - 2 == r {
                1.0
            } else {
                0.0
            }
        }
        (false, true) => -mk_[(r - 2, c)],
        (false, false) => -mc[(r - 2, c - 2)],
    });
    let ev = sys.complex_eigenvalues();
    // undamped problem for the mode shapes: eigenvalues of M^-1 K
    let (a, b, c, d) = (mk_[(0, 0)], mk_[(0, 1)], mk_[(1, 0)], mk_[(1, 1)]);
    let tr = a + d;
    let disc = ((a - d) * (a - d) + 4.0 * b * c).sqrt();
    let mut out = Vec::new();
    for w2 in [0.5 * (tr - disc), 0.5 * (tr + disc)] {
        // the damped pair nearest this frequency
        let lam = ev
            .iter()
            .filter(|l| l.im > 0.0)
            .min_by(|x, y| {
                (x.norm() - w2.sqrt())
                    .abs()
                    .partial_cmp(&(y.norm() - w2.sqrt()).abs())
                    .unwrap()
            })
            .unwrap();
        let shape = if b.abs() > 1e-12 * tr {
            [b, w2 - a]
        } else {
            [w2 - d, c]
        };
        let norm = shape[0].hypot(shape[1]);
        out.push((
            lam.norm(),
            -lam.re / lam.norm(),
            [shape[0] / norm, shape[1] / norm],
        ));
    }
    out
}

/// Free slosh decay in vacuum flight at thrust `thrust_n` (N), bending frozen, control off:
/// each coupled mode's measured (frequency, damping) against `slosh_modes`.
fn slosh_decay(thrust_factor: f64) {
    let mut v = frozen_at(60.0);
    v.propulsion.vacuum_thrust_n *= thrust_factor;
    let opts = ModelOptions {
        response: lvwind::flight::Response::dynamic(false, true),
        gravity: Gravity::Off,
        aerodynamics: false,
        control: false,
        vacuum: true,
        ..ModelOptions::default()
    };
    let model = Model::new(&v, None, opts);
    let lay = model.layout;
    let ax = v.propulsion.vacuum_thrust_n / v.snapshots[0].mass.mass_kg;
    for (w, z, shape) in slosh_modes(&v, ax) {
        let mut x = model.initial_state();
        x[lay.xi(0)] = 0.01 * shape[0];
        x[lay.xi(1)] = 0.01 * shape[1];
        let track = if shape[0].abs() > shape[1].abs() {
            0
        } else {
            1
        };
        let sign = shape[track].signum();
        let period = 2.0 * PI / w;
        let (ts, ys) = record(&model, x, lay.xi(track), 6.0 * period, period / 400.0);
        let ys: Vec<f64> = ys.iter().map(|y| sign * y).collect();
        let (zeta, wn) = decay_fit(&peaks(&ts, &ys));
        eprintln!(
            "slosh at a_x = {ax:.2} m/s^2: {:.4} Hz (oracle {:.4} Hz), damping {zeta:.5} (oracle {z:.5})",
            wn / (2.0 * PI),
            w / (2.0 * PI)
        );
        assert!(
            (wn / w - 1.0).abs() < 0.02,
            "a_x {ax}: slosh frequency {wn} vs {w} rad/s"
        );
        assert!(
            (zeta / z - 1.0).abs() < 0.02,
            "a_x {ax}: slosh damping {zeta} vs {z}"
        );
    }
}

#[test]
fn slosh_decays_at_the_frequency_the_thrust_sets() {
    // w^2 is proportional to the axial acceleration: at full and at half thrust the
    // frequencies are the analog's, with the body's reaction, within 2 %
    slosh_decay(1.0);
    slosh_decay(0.5);
}

// ---------------------------------------------------------------------------------------
// Shaping filter and actuator against their transfer functions

/// The unit-step responses of the shaping filter, w_f^2 / (s^2 + 2 z_f w_f s + w_f^2), and
/// of the filter and actuator in series, with the actuator
/// w_a^2 p / ((s + p)(s^2 + 2 z_a w_a s + w_a^2)), at times `ts`, by scipy.signal.step;
/// None when Python or scipy is missing.
fn scipy_step(c: &lvwind::vehicle::ControlParams, ts: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
    let script = r#"
import sys, json
import numpy as np
from scipy import signal
wf, zf, p, wa, za = map(float, sys.argv[1:6])
t = np.array(json.loads(sys.stdin.read()))
filt = signal.lti([wf * wf], [1.0, 2 * zf * wf, wf * wf])
act_den = np.polymul([1.0, p], [1.0, 2 * za * wa, wa * wa])
both = signal.lti([wf * wf * wa * wa * p], np.polymul([1.0, 2 * zf * wf, wf * wf], act_den))
_, yf = signal.step(filt, T=t)
_, yb = signal.step(both, T=t)
print(json.dumps([list(yf), list(yb)]))
"#;
    use std::io::Write;
    use std::process::{Command, Stdio};
    let python = std::env::var("LVWIND_PYTHON").unwrap_or_else(|_| "python3".into());
    let mut child = Command::new(&python)
        .arg("-c")
        .arg(script)
        .args(
            [
                c.filter_frequency_rad_s,
                c.filter_damping_ratio,
                c.actuator_pole_rad_s,
                c.actuator_frequency_rad_s,
                c.actuator_damping_ratio,
            ]
            .map(|x| x.to_string()),
        )
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .ok()?;
    child
        .stdin
        .take()
        .unwrap()
        .write_all(serde_json::to_string(ts).unwrap().as_bytes())
        .unwrap();
    let out = child.wait_with_output().ok()?;
    if !out.status.success() {
        eprintln!("{python}: {}", String::from_utf8_lossy(&out.stderr));
        return None;
    }
    let v: (Vec<f64>, Vec<f64>) = serde_json::from_slice(&out.stdout).ok()?;
    Some(v)
}

/// Overshoot (fraction of the final value) and 10-90 % rise time (s) of a unit step response.
fn step_figures(ts: &[f64], ys: &[f64]) -> (f64, f64) {
    let peak = ys.iter().cloned().fold(f64::MIN, f64::max);
    let cross = |level: f64| {
        let i = ys.iter().position(|&y| y >= level).unwrap();
        let (t0, t1, y0, y1) = (ts[i - 1], ts[i], ys[i - 1], ys[i]);
        t0 + (level - y0) / (y1 - y0) * (t1 - t0)
    };
    (peak - 1.0, cross(0.9) - cross(0.1))
}

#[test]
fn filter_and_actuator_step_responses_match_their_transfer_functions() {
    let v = Vehicle::default_booster();
    let c = &v.control;
    // a small step (1 mrad) stays clear of the rate and deflection limits
    let step = 1e-3;
    let dt = 1e-5;
    let n = 150_000; // 1.5 s
    let mut st = [0.0; lvwind::control::CONTROL_STATES];
    let (mut ts, mut filt, mut gimbal) = (vec![0.0], vec![0.0], vec![0.0]);
    let deriv = |s: &[f64; 5]| {
        let mut d = [0.0; 5];
        lvwind::control::actuator_derivatives(c, s, step, &mut d);
        d
    };
    for k in 1..=n {
        // classical Runge-Kutta
        let k1 = deriv(&st);
        let add = |a: &[f64; 5], b: &[f64; 5], h: f64| -> [f64; 5] {
            std::array::from_fn(|i| a[i] + h * b[i])
        };
        let k2 = deriv(&add(&st, &k1, 0.5 * dt));
        let k3 = deriv(&add(&st, &k2, 0.5 * dt));
        let k4 = deriv(&add(&st, &k3, dt));
        for i in 0..5 {
            st[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        if k % 100 == 0 {
            ts.push(k as f64 * dt);
            filt.push(st[0] / step);
            gimbal.push(st[3] / step);
        }
    }
    let Some((sf, sb)) = scipy_step(c, &ts) else {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "python3 with scipy is required under CI (see .ci/run)"
        );
        eprintln!("skipped: python3 with scipy not found (set LVWIND_PYTHON)");
        return;
    };
    let worst = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    let (ef, eb) = (worst(&filt, &sf), worst(&gimbal, &sb));
    let (of, rf) = step_figures(&ts, &filt);
    let (of0, rf0) = step_figures(&ts, &sf);
    let (ob, rb) = step_figures(&ts, &gimbal);
    let (ob0, rb0) = step_figures(&ts, &sb);
    eprintln!(
        "filter: overshoot {:.2} % (scipy {:.2} %), rise {:.4} s ({:.4} s), worst {ef:.1e}; with actuator: {:.2} % ({:.2} %), {:.4} s ({:.4} s), worst {eb:.1e}",
        100.0 * of, 100.0 * of0, rf, rf0, 100.0 * ob, 100.0 * ob0, rb, rb0
    );
    // analytic for the second-order filter: overshoot exp(-pi z / sqrt(1 - z^2))
    let z = c.filter_damping_ratio;
    let os = (-PI * z / (1.0 - z * z).sqrt()).exp();
    assert!(
        (of / os - 1.0).abs() < 0.02,
        "filter overshoot {of} vs {os}"
    );
    assert!((of / of0 - 1.0).abs() < 0.02 && (rf / rf0 - 1.0).abs() < 0.02);
    assert!(
        (ob / ob0 - 1.0).abs() < 0.02,
        "gimbal overshoot {ob} vs {ob0}"
    );
    assert!(
        (rb / rb0 - 1.0).abs() < 0.02,
        "gimbal rise time {rb} vs {rb0}"
    );
    assert!(
        ef < 1e-4 && eb < 1e-4,
        "step responses differ by {ef:e}, {eb:e}"
    );
    // and the unit static gain
    assert!((gimbal.last().unwrap() - 1.0).abs() < 1e-3);
}

#[test]
fn the_gimbal_stops_at_its_deflection_limit_and_travels_at_its_rate_limit() {
    // A 1 rad command: the gimbal runs at the rate limit (the linear response would ask for
    // far more) and stops at the deflection limit, never beyond either; it gets there in
    // about limit / rate.
    let v = Vehicle::default_booster();
    let c = &v.control;
    let (lim, rate) = (c.max_gimbal_rad, c.max_gimbal_rate_rad_s);
    let mut st = [0.0; lvwind::control::CONTROL_STATES];
    let mut d = [0.0; lvwind::control::CONTROL_STATES];
    let dt = 1e-5;
    let (mut max_rate, mut max_angle, mut reached): (f64, f64, Option<f64>) = (0.0, 0.0, None);
    for k in 1..=200_000 {
        let gimbal = lvwind::control::actuator_derivatives(c, &st, 1.0, &mut d);
        assert!(gimbal.abs() <= lim + 1e-12);
        for i in 0..st.len() {
            st[i] += dt * d[i];
        }
        max_rate = max_rate.max(d[3].abs());
        max_angle = max_angle.max(st[3].abs());
        if reached.is_none() && st[3] >= lim - 1e-6 {
            reached = Some(k as f64 * dt);
        }
    }
    let t = reached.expect("the gimbal reaches its limit");
    eprintln!(
        "limit {lim:.4} rad reached at {t:.3} s (limit / rate = {:.3} s)",
        lim / rate
    );
    assert!(max_rate <= rate + 1e-12, "rate {max_rate} beyond {rate}");
    assert!(
        max_rate >= 0.999 * rate,
        "the rate limit was never reached: {max_rate}"
    );
    assert!(
        max_angle <= lim + rate * dt, // one Euler step past the stop at most
        "deflection {max_angle} beyond {lim}"
    );
    assert!((st[3] - lim).abs() < 1e-6, "settled at {}", st[3]);
    assert!(
        t > lim / rate && t < lim / rate + 0.3,
        "reached the limit at {t} s"
    );
}

// ---------------------------------------------------------------------------------------
// The slosh analog against Abramson's tables (so that a change to the analog, which the
// decay oracle above takes as given, is seen here)

#[test]
fn slosh_analog_matches_abramsons_tables() {
    use lvwind::vehicle::cylinder_analog;
    // NASA SP-106: h/R = 1: w^2 R / a = 1.7508, m_1/m = 0.4322; h/R = 2: 1.8389, 0.2270;
    for (h, w2, frac) in [(1.0, 1.7508, 0.4322), (2.0, 1.8389, 0.2270)] {
        for r in [1.0, 1.63] {
            let a = cylinder_analog(r, h * r, 1000.0);
            assert!(
                (a.frequency_squared_per_accel * r - w2).abs() < 1e-4,
                "h/R {h}: {}",
                a.frequency_squared_per_accel * r
            );
            assert!(
                (a.slosh_mass_kg / 1000.0 - frac).abs() < 1e-4,
                "h/R {h}: {}",
                a.slosh_mass_kg
            );
            assert!((a.fixed_mass_kg / 1000.0 - (1.0 - frac)).abs() < 1e-4);
            // w^2 proportional to the axial acceleration, zero without one
            let f = a.frequency_rad_s(20.0);
            assert!((f * f - 20.0 * w2 / r).abs() < 1e-3 * f * f);
            assert_eq!(a.frequency_rad_s(-1.0), 0.0);
        }
    }
    // the slosh mass's height, Dodge (2000) for the upright cylinder: H_1 above the liquid's
    // centre of gravity, H_1 = h/2 - (2R/xi1) tanh(xi1 h / 2R): h/R = 1: -0.28881 R (below
    // the centre), h/R = 2: -0.03293 R, h/R = 4: +0.91512 R
    for (hr, above_cg) in [(1.0, -0.28881), (2.0, -0.03293), (4.0, 0.91512)] {
        let a = cylinder_analog(1.63, hr * 1.63, 1000.0);
        let got = (a.slosh_height_m - 0.5 * hr * 1.63) / 1.63;
        assert!(
            (got - above_cg).abs() < 1e-4,
            "h/R {hr}: slosh mass {got} R above the centre"
        );
    }
    // deep liquid: the slosh mass sits 2R/xi1 = 1.0863 R below the surface
    let d = cylinder_analog(1.63, 16.3, 1000.0);
    assert!(((16.3 - d.slosh_height_m) / 1.63 - 2.0 / 1.841184).abs() < 1e-6);
    assert_eq!(cylinder_analog(1.0, 0.0, 0.0).slosh_mass_kg, 0.0);
}

// ---------------------------------------------------------------------------------------
// Environment terms of the derivative: gravity and the air-relative velocity

#[test]
fn gravity_falls_as_the_inverse_square_of_the_distance() {
    // g = g0 at the surface; at 10 km the US76 tables give 9.7759 m/s^2 (their Earth radius
    // 6356.766 km; lvwind's mean radius 6371.0088 km differs by 7e-6 there)
    let g = Gravity::InverseSquare;
    assert_eq!(g.at(0.0), lvwind::units::G0);
    assert!((g.at(10_000.0) - 9.7759).abs() < 1e-4, "{}", g.at(10_000.0));
    // the inverse square: g(h1) / g(h2) = ((Re + h2) / (Re + h1))^2
    let re: f64 = 6_371_008.8;
    let ratio = g.at(50_000.0) / g.at(20_000.0);
    assert!((ratio - ((re + 20_000.0) / (re + 50_000.0)).powi(2)).abs() < 1e-12);
    assert_eq!(Gravity::Constant.at(30_000.0), lvwind::units::G0);
    assert_eq!(Gravity::Off.at(30_000.0), 0.0);
}

#[test]
fn the_air_velocity_is_the_inertial_velocity_less_the_wind() {
    // A uniform 40 m/s tailwind (along +X) and a body at 60 deg moving at (u, v) body axes:
    // the air-relative velocity, by rotating the inertial velocity less the wind into the
    // body axes here, gives the angle of attack, airspeed, Mach and dynamic pressure.
    use lvwind::wind::{components_from_direction, ProfileMetadata};
    let hs = vec![0.0, 20_000.0];
    let (e, n): (Vec<f64>, Vec<f64>) = hs
        .iter()
        .map(|_| components_from_direction(40.0, 270.0))
        .unzip();
    let wind = WindProfile::from_components(ProfileMetadata::default(), hs, e, n).unwrap();
    let v = Vehicle::default_booster();
    let model = Model::new(&v, Some(&wind), ModelOptions::default());
    let mut x = model.initial_state();
    let (th, u, vb, h) = (60f64.to_radians(), 300.0, -8.0, 9_000.0);
    x[StateLayout::Z] = h;
    x[StateLayout::U] = u;
    x[StateLayout::V] = vb;
    x[StateLayout::THETA] = th;
    let mut dx = vec![0.0; x.len()];
    let ev = model.evaluate(60.0, &x, &mut dx);
    assert!((ev.wind_m_s - 40.0).abs() < 1e-9, "wind {}", ev.wind_m_s);
    let (ex, ey) = ([th.cos(), th.sin()], [-th.sin(), th.cos()]);
    let vi = [u * ex[0] + vb * ey[0], u * ex[1] + vb * ey[1]];
    let va = [vi[0] - 40.0, vi[1]];
    let (ua, wa) = (va[0] * ex[0] + va[1] * ex[1], va[0] * ey[0] + va[1] * ey[1]);
    let speed = ua.hypot(wa);
    let atm = lvwind::environment::atmosphere::state(h).unwrap();
    assert!(
        (ev.alpha_total_rad - (-wa).atan2(ua)).abs() < 1e-12,
        "alpha {}",
        ev.alpha_total_rad
    );
    assert!((ev.alpha_rad() - (-vb).atan2(u)).abs() < 1e-12);
    assert!((ev.airspeed_m_s - speed).abs() < 1e-9);
    assert!((ev.mach - speed / atm.speed_of_sound_m_s).abs() < 1e-12);
    assert!(
        (ev.dynamic_pressure_pa / (0.5 * atm.density_kg_m3 * speed * speed) - 1.0).abs() < 1e-12
    );
    // drag q S C_A(M), C_A interpolated here in the booster file's table
    let (ms, ca) = (
        [0.0, 0.8, 1.0, 1.2, 1.5, 2.0, 3.0, 5.0],
        [0.30, 0.32, 0.45, 0.50, 0.45, 0.38, 0.30, 0.25],
    );
    let j = ms.iter().position(|&m| m > ev.mach).unwrap();
    let c_a = ca[j - 1] + (ev.mach - ms[j - 1]) / (ms[j] - ms[j - 1]) * (ca[j] - ca[j - 1]);
    let drag = ev.dynamic_pressure_pa * v.reference_area_m2() * c_a;
    assert!(
        (ev.drag_n / drag - 1.0).abs() < 1e-12,
        "drag {} vs {drag}",
        ev.drag_n
    );
    // the kinematics: dX/dt, dZ/dt are the inertial velocity (wind does not move the vehicle)
    assert!((dx[StateLayout::X] - vi[0]).abs() < 1e-9 && (dx[StateLayout::Z] - vi[1]).abs() < 1e-9);
}

// ---------------------------------------------------------------------------------------
// The derivative's force terms (moved here from src/dynamics.rs so that the mutation run,
// which builds only this test binary, sees them): a deflection that is a
// rigid rotation acts as the rotation; the slender-body normal force and moment; the
// influence coefficients against the segment sums

mod derivative {
    use super::*;
    use lvwind::vehicle::AeroCoefficients;

    /// Snapshot time used by the tests: a tabulated time, so nothing is interpolated.
    const T: f64 = 60.0;

    /// The booster with its first mode replaced, in every snapshot, by a rigid rotation
    /// about the CG: phi_1(s) = s - x_cg, phi_1' = 1. A deflection q_1 = eps of this "mode"
    /// is the body turned by eps, so it must act exactly as theta + eps does.
    fn booster_with_a_rotation_mode() -> Vehicle {
        let mut v = Vehicle::default_booster();
        let g = v.grid.clone();
        for s in &mut v.snapshots {
            let xcg = s.mass.cg_station_m;
            s.phi_mid[0] = g.mids.iter().map(|&x| x - xcg).collect();
            s.slope_mid[0] = vec![1.0; g.mids.len()];
            s.gimbal[0] = [-xcg, 1.0];
            s.slope_attitude_sensor[0] = 1.0;
            s.slope_rate_sensor[0] = 1.0;
            s.aero = [
                AeroCoefficients::compute(&g.cone_weight, &g.mids, &s.phi_mid, &s.slope_mid),
                AeroCoefficients::compute(&g.cylinder_weight, &g.mids, &s.phi_mid, &s.slope_mid),
            ];
        }
        v
    }

    /// A state in flight at 8 km: 300 m/s along the body, 12 m/s across it (alpha = -2.3 deg).
    fn flying_state(model: &Model, theta: f64, u: f64, v: f64) -> Vec<f64> {
        let mut x = model.initial_state();
        x[StateLayout::Z] = 8000.0;
        x[StateLayout::U] = u;
        x[StateLayout::V] = v;
        x[StateLayout::THETA] = theta;
        x
    }

    #[test]
    fn derivative_a_deflection_that_is_a_rigid_rotation_acts_as_the_same_rotation_of_the_body() {
        let veh = booster_with_a_rotation_mode();
        let model = Model::new(&veh, None, ModelOptions::default());
        let (theta, u, v, eps) = (1.0_f64, 300.0_f64, 12.0_f64, 1e-4_f64);
        // A: body at theta, "mode" deflected by eps. B: body at theta + eps, undeformed,
        // with the same inertial velocity (its body components turned by -eps).
        let mut xa = flying_state(&model, theta, u, v);
        xa[model.layout.q(0)] = eps;
        let (se, ce) = eps.sin_cos();
        let xb = flying_state(&model, theta + eps, u * ce + v * se, -u * se + v * ce);
        let mut dx = vec![0.0; xa.len()];
        let a = model.evaluate(T, &xa, &mut dx);
        let b = model.evaluate(T, &xb, &mut dx);
        assert!(a.thrust_n > 1e6 && a.normal_force_n.abs() > 1e4);
        // the angle of attack of B is that of A plus eps
        assert!((b.alpha_total_rad - a.alpha_total_rad - eps).abs() < 1e-12);
        // aerodynamics: the local angle of attack of A carries + phi' q
        let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
        assert!(
            rel(a.normal_force_n, b.normal_force_n) < 1e-6,
            "normal force {} (deflected) vs {} (rotated)",
            a.normal_force_n,
            b.normal_force_n
        );
        assert!(
            rel(a.aerodynamic_moment_n_m, b.aerodynamic_moment_n_m) < 1e-6,
            "aerodynamic moment {} vs {}",
            a.aerodynamic_moment_n_m,
            b.aerodynamic_moment_n_m
        );
        // thrust: the engine turns with the tail, so the inertial thrust direction
        // theta - psi is the same, and the thrust line still passes through the CG
        assert!(((theta - a.thrust_angle_rad) - (theta + eps - b.thrust_angle_rad)).abs() < 1e-15);
        let lever = a.vehicle_at.cg_m * a.thrust_n;
        assert!(
            a.thrust_moment_n_m.abs() < 1e-7 * lever,
            "thrust moment {} N m",
            a.thrust_moment_n_m
        );
        // sensors: the gyros see the rotation
        assert!((a.control.sensed_attitude_rad - b.control.sensed_attitude_rad).abs() < 1e-15);
    }

    #[test]
    fn derivative_normal_force_and_moments_match_the_segment_sums_by_hand() {
        let veh = Vehicle::default_booster();
        let model = Model::new(&veh, None, ModelOptions::default());
        let mut x = flying_state(&model, 1.0, 300.0, 12.0);
        let lay = model.layout;
        let (q, qd) = ([0.03, -0.004, 0.001], [0.2, 0.05, -0.02]);
        for i in 0..3 {
            x[lay.q(i)] = q[i];
            x[lay.q_dot(i)] = qd[i];
        }
        x[StateLayout::THETA_DOT] = 0.01;
        let mut dx = vec![0.0; x.len()];
        let ev = model.evaluate(T, &x, &mut dx);
        let snap = veh
            .snapshots
            .iter()
            .find(|s| s.time_s == T)
            .expect("a snapshot at 60 s");
        // by hand: n_j = q S (C_cone w_cone_j + C_cyl w_cyl_j) alpha_j with
        // alpha_j = alpha_t + sum phi_i'(s_j) q_i - (theta' (s_j - x_cg) + sum phi_i(s_j) q_i') / V
        let g = &veh.grid;
        let xcg = snap.mass.cg_station_m;
        let qs = ev.dynamic_pressure_pa * veh.reference_area_m2();
        let (c_cone, c_cyl) = (ev.normal_force_slopes[0], ev.normal_force_slopes[1]);
        let (mut n_sum, mut m_sum) = (0.0, 0.0);
        let mut gen = [0.0; 3];
        for j in 0..g.len() {
            let s = g.mids[j];
            let mut alpha = ev.alpha_total_rad - 0.01 * (s - xcg) / ev.airspeed_m_s;
            for i in 0..3 {
                alpha += snap.slope_mid[i][j] * q[i] - snap.phi_mid[i][j] * qd[i] / ev.airspeed_m_s;
            }
            let n = qs * (c_cone * g.cone_weight[j] + c_cyl * g.cylinder_weight[j]) * alpha;
            n_sum += n;
            m_sum += (s - xcg) * n;
            for i in 0..3 {
                gen[i] += snap.phi_mid[i][j] * n;
            }
        }
        let close = |got: f64, want: f64, what: &str| {
            assert!(
                (got - want).abs() <= 1e-9 * want.abs().max(1.0),
                "{what}: {got} vs {want} by hand"
            )
        };
        close(ev.normal_force_n, n_sum, "normal force");
        close(ev.aerodynamic_moment_n_m, m_sum, "aerodynamic moment");
        for i in 0..3 {
            close(
                ev.aerodynamic_generalized_force_n[i],
                gen[i],
                "generalized force",
            );
        }
        // thrust at the gimbal: psi = delta - sigma_g, lateral -T sin psi, moment about the CG
        // x_cg T sin psi - u_g T cos psi (u_g, sigma_g the deflection and slope at s = 0)
        let (ug, sigma): (f64, f64) = (0..3)
            .map(|i| (snap.gimbal[i][0] * q[i], snap.gimbal[i][1] * q[i]))
            .fold((0.0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1));
        let psi = ev.control.gimbal_rad - sigma;
        close(ev.thrust_angle_rad, psi, "thrust angle");
        close(
            ev.thrust_lateral_n,
            -ev.thrust_n * psi.sin(),
            "lateral thrust",
        );
        close(
            ev.thrust_moment_n_m,
            xcg * ev.thrust_n * psi.sin() - ug * ev.thrust_n * psi.cos(),
            "thrust moment",
        );
        // thrust at this altitude: T_vac - p A_e
        let p = lvwind::environment::atmosphere::state(8000.0)
            .unwrap()
            .pressure_pa;
        close(ev.thrust_n, veh.propulsion.thrust(p), "thrust");
    }
    #[test]
    fn derivative_rigid_normal_force_and_moment_are_the_slender_body_values() {
        // Independent of the grid and the influence coefficients: a rigid body at alpha_t
        // carries N = q S (C_cone + C_cyl) alpha_t, the cone's part at its area centroid
        // (2/3 of the cone length behind the tip), the cylinder's at its middle.
        let veh = Vehicle::default_booster();
        let model = Model::new(&veh, None, ModelOptions::default());
        let x = flying_state(&model, 1.0, 300.0, 12.0);
        let mut dx = vec![0.0; x.len()];
        let ev = model.evaluate(T, &x, &mut dx);
        let qs = ev.dynamic_pressure_pa * veh.reference_area_m2();
        let (c_cone, c_cyl) = (ev.normal_force_slopes[0], ev.normal_force_slopes[1]);
        let alpha = ev.alpha_total_rad;
        assert!((alpha - (-12.0f64).atan2(300.0)).abs() < 1e-15);
        let n = qs * (c_cone + c_cyl) * alpha;
        assert!(
            (ev.normal_force_n / n - 1.0).abs() < 1e-12,
            "{} vs {n}",
            ev.normal_force_n
        );
        let l = veh.length_m;
        let c0 = veh.aero.cone_base_station_m;
        let xcg = ev.vehicle_at.cg_m;
        let m = qs * alpha * (c_cone * (l - 2.0 / 3.0 * (l - c0) - xcg) + c_cyl * (0.5 * c0 - xcg));
        assert!(
            (ev.aerodynamic_moment_n_m / m - 1.0).abs() < 1e-3,
            "moment {} vs {m}",
            ev.aerodynamic_moment_n_m
        );
    }
}

// ---------------------------------------------------------------------------------------
// Forces off: momentum and energy conserved (MODEL.md case 5; moved here from
// flight_verification.rs so that the mutation run sees the second-order kinematic terms S1,
// J2, theta'^2)

/// Inertial momentum, angular momentum about the origin and energy of the force-free model.
fn force_free_invariants(model: &Model, x: &[f64]) -> ([f64; 2], f64, f64) {
    let v = model.vehicle;
    let lay = model.layout;
    let p = v.at(0.0);
    let (u, vv, th, thd) = (
        x[StateLayout::U],
        x[StateLayout::V],
        x[StateLayout::THETA],
        x[StateLayout::THETA_DOT],
    );
    let (ex, ey) = ([th.cos(), th.sin()], [-th.sin(), th.cos()]);
    let (mut s1, mut s1d, mut j2, mut hp_slosh, mut ke_slosh, mut pe) =
        (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let mut ke_modes = 0.0;
    for i in 0..lay.modes {
        j2 += p.gen_mass[i] * x[lay.q(i)].powi(2);
        ke_modes += 0.5 * p.gen_mass[i] * x[lay.q_dot(i)].powi(2);
        pe += 0.5 * p.gen_mass[i] * (p.omega[i] * x[lay.q(i)]).powi(2);
    }
    let ax = model.options.slosh_accel_override.unwrap();
    for k in 0..lay.slosh {
        let mk = p.slosh_mass[k];
        let dk = p.slosh_station[k] - p.cg_m;
        let (mut y, mut yd) = (x[lay.xi(k)], x[lay.xi_dot(k)]);
        for i in 0..lay.modes {
            y += p.slosh_phi[k][i] * x[lay.q(i)];
            yd += p.slosh_phi[k][i] * x[lay.q_dot(i)];
        }
        s1 += mk * y;
        s1d += mk * yd;
        j2 += mk * y * y;
        hp_slosh += mk * dk * yd;
        ke_slosh += 0.5 * mk * yd * yd + thd * mk * dk * yd;
        pe += 0.5 * mk * p.slosh_fsq[k] * ax * x[lay.xi(k)].powi(2);
    }
    let m = p.mass_kg;
    let vp = [u * ex[0] + vv * ey[0], u * ex[1] + vv * ey[1]];
    let vrel = [
        s1d * ey[0] - thd * s1 * ex[0],
        s1d * ey[1] - thd * s1 * ex[1],
    ];
    let mom = [m * vp[0] + vrel[0], m * vp[1] + vrel[1]];
    let r = [x[StateLayout::X], x[StateLayout::Z]];
    let cross = |a: [f64; 2], b: [f64; 2]| a[0] * b[1] - a[1] * b[0];
    let rrel = [s1 * ey[0], s1 * ey[1]];
    let h = cross(r, mom) + cross(rrel, vp) + hp_slosh + thd * (p.inertia_kg_m2 + j2);
    let e = 0.5 * m * (u * u + vv * vv) - u * thd * s1
        + vv * s1d
        + ke_modes
        + ke_slosh
        + 0.5 * thd * thd * (p.inertia_kg_m2 + j2)
        + pe;
    (mom, h, e)
}

#[test]
fn force_free_vehicle_conserves_momentum_and_energy_oracle() {
    let mut v = Vehicle::default_booster();
    v.modal_damping.iter_mut().for_each(|z| *z = 0.0);
    v.tanks.iter_mut().for_each(|k| k.slosh_damping_ratio = 0.0);
    v.prepare("test").unwrap();
    let opts = ModelOptions {
        gravity: Gravity::Off,
        aerodynamics: false,
        thrust: false,
        control: false,
        slosh_accel_override: Some(12.0),
        ..ModelOptions::default()
    };
    let model = Model::new(&v, None, opts);
    let lay = model.layout;
    let mut x = model.initial_state();
    x[StateLayout::U] = 30.0;
    x[StateLayout::V] = 0.5;
    x[StateLayout::THETA_DOT] = 0.01;
    x[lay.q_dot(0)] = 0.05;
    x[lay.q_dot(1)] = -0.02;
    x[lay.xi_dot(0)] = 0.3;
    x[lay.xi_dot(1)] = -0.2;
    x[lay.xi(1)] = 0.05;
    let tol = Tolerances {
        relative: 1e-12,
        absolute: model.state_scales().iter().map(|s| s * 1e-12).collect(),
        min_step_s: 1e-9,
        max_step_s: 0.01,
    };
    let mut it = Integrator::new(lay.len(), tol, 1e-4);
    let (p0, h0, e0) = force_free_invariants(&model, &x);
    let mut t = 0.0;
    let pn = p0[0].hypot(p0[1]);
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    for k in 1..=100 {
        it.advance_to(&model, &mut t, &mut x, k as f64 * 0.1)
            .unwrap();
        let (p, h, e) = force_free_invariants(&model, &x);
        worst.0 = worst.0.max((p[0] - p0[0]).hypot(p[1] - p0[1]) / pn);
        worst.1 = worst.1.max((h - h0).abs() / h0.abs().max(pn * v.length_m));
        worst.2 = worst.2.max((e - e0).abs() / e0);
    }
    assert!(worst.0 < 1e-9, "linear momentum drift {:e}", worst.0);
    assert!(worst.1 < 1e-9, "angular momentum drift {:e}", worst.1);
    assert!(worst.2 < 1e-7, "energy drift {:e}", worst.2);
    // the modes and slosh really moved
    assert!(x[lay.q(0)].abs() > 1e-4 && x[lay.xi(0)].abs() > 1e-3);
}

// ---------------------------------------------------------------------------------------
// The linearization's derivatives: central differences converge at second order

/// Largest entry of |[A B]_1 - [A B]_2| and |[C D]_1 - [C D]_2| over the largest entry of
/// its row (the measure of `lvwind stability`'s derivative check, for all four matrices),
/// for the open loop linearized at steps `e1` and `e2` about the state `x` at `t`.
fn open_loop_difference(model: &Model, x: &[f64], t: f64, e1: f64, e2: f64) -> f64 {
    use lvwind::linear::{linearize, LinearizeOptions, Loop};
    let at = |eps: f64| {
        linearize(
            model,
            x,
            t,
            &LinearizeOptions {
                relative_step: eps,
                loop_: Loop::OpenAtActuator,
            },
        )
    };
    let (x, y) = (at(e1), at(e2));
    // each matrix row against its largest entry (of [A B] and of [C D] together)
    let rows = |p: &nalgebra::DMatrix<f64>,
                q: &nalgebra::DMatrix<f64>,
                pi: &nalgebra::DMatrix<f64>,
                qi: &nalgebra::DMatrix<f64>| {
        let mut d: f64 = 0.0;
        for r in 0..p.nrows() {
            let scale = p.row(r).amax().max(pi.row(r).amax()).max(1e-300);
            for c in 0..p.ncols() {
                d = d.max((p[(r, c)] - q[(r, c)]).abs() / scale);
            }
            for c in 0..pi.ncols() {
                d = d.max((pi[(r, c)] - qi[(r, c)]).abs() / scale);
            }
        }
        d
    };
    rows(&x.a, &y.a, &x.b, &y.b).max(rows(&x.c, &y.c, &x.d, &y.d))
}

#[test]
fn the_linearization_converges_at_second_order_in_its_step() {
    // A central difference (f(x + h) - f(x - h)) / 2h has a truncation error of order h^2:
    // the difference between the matrices at steps 10 eps and eps shrinks about a hundredfold
    // when eps shrinks tenfold (a one-sided difference, of order h, shrinks only tenfold).
    // Richardson's argument, independent of the model: with A(eps) = A + c eps^2,
    // |A(1e-2) - A(1e-3)| / |A(1e-3) - A(1e-4)| = (1e-4 - 1e-6) / (1e-6 - 1e-8) = 100.
    let v = Vehicle::default_booster();
    let profile = lvwind::wind::load_profile_or_default(None).unwrap();
    let opts = lvwind::flight::FlightOptions::default();
    let model = Model::new(&v, Some(&profile), opts.model);
    let times = [30.0, 60.0, 90.0];
    let states = lvwind::linear::reference_states(&v, Some(&profile), &opts, &times).unwrap();
    for (t, x) in times.iter().zip(&states) {
        let coarse = open_loop_difference(&model, x, *t, 1e-2, 1e-3);
        let fine = open_loop_difference(&model, x, *t, 1e-3, 1e-4);
        let ratio = coarse / fine;
        eprintln!(
            "t = {t} s: |ABCD(1e-2) - ABCD(1e-3)| {coarse:.3e}, |ABCD(1e-3) - ABCD(1e-4)| {fine:.3e}, ratio {ratio:.1}"
        );
        assert!(
            (50.0..200.0).contains(&ratio),
            "t = {t} s: the difference shrank {ratio:.1} times for a tenfold smaller step (100 at second order, 10 at first)"
        );
    }
}
