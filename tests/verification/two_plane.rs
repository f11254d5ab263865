//! The flight in both planes (the vector wind) against the oracles of its symmetry: what the
//! yaw plane must do because it is the pitch plane turned 90 degrees about the vertical.
//!
//! - a profile with no crosswind flies the pitch-plane flight to the bit, its yaw states
//!   exactly zero;
//! - in vertical flight (a pitch program without kick) a crosswind loads the yaw plane exactly
//!   as the same wind as a tailwind loads the pitch plane, and a profile turned through any
//!   angle gives the same resultant moment history with its plane components turned;
//! - the loads of both planes close at both free ends;
//! - with the forces off, momentum and energy are conserved in 3-D.

#![allow(clippy::needless_range_loop)]

use crate::common::trail;
use lvwind::flight::{
    bending_moments, fly, FlightOptions, Gravity, Model, ModelOptions, StateLayout, Trajectory,
};
use lvwind::numerics::{Integrator, Tolerances};
use lvwind::vehicle::Vehicle;
use lvwind::wind::{ProfileMetadata, WindMode, WindProfile};

const EAST: WindMode = WindMode::Vector { azimuth_deg: 90.0 };

/// Trail E's speeds blowing toward the direction `angle_deg` counterclockwise from east
/// (0: a tailwind of an east launch, 90: toward the north, a crosswind along +Y).
fn turned_trail_e(angle_deg: f64) -> WindProfile {
    let p = trail("trail-e.csv");
    let (s, c) = angle_deg.to_radians().sin_cos();
    let east: Vec<f64> = p.speeds_m_s().iter().map(|w| w * c).collect();
    let north: Vec<f64> = p.speeds_m_s().iter().map(|w| w * s).collect();
    WindProfile::from_components(
        ProfileMetadata::default(),
        p.altitudes_m().to_vec(),
        east,
        north,
    )
    .unwrap()
}

/// A profile file whose wind blows from due west (the design wind, direction 270 deg at
/// every level) has no crosswind at all for an east launch: the compass point is resolved
/// exactly (`sin_cos_deg`; cos(270 deg) in radians is -1.8e-16, a crosswind that took the
/// flight through the two-plane expressions), so that the flight in both planes is the
/// pitch plane's to the bit, its yaw states exactly zero.
#[test]
fn a_west_wind_read_from_a_file_is_no_crosswind_for_an_east_launch() {
    let v = Vehicle::default_booster();
    let p = trail("design-1pct.csv");
    assert!(p.altitudes_m().iter().all(|&h| p.crosswind(h, EAST) == 0.0));
    let one = flight(&v, &p, WindMode::Azimuth { azimuth_deg: 90.0 });
    let two = flight(&v, &p, EAST);
    type Field = fn(&lvwind::flight::Sample) -> f64;
    let fields: [Field; 3] = [
        |s| s.bending_moment_n_m,
        |s| s.alpha_total_rad,
        |s| s.gimbal_rad,
    ];
    for f in fields {
        assert_eq!(series(&one, f), series(&two, f));
    }
    for s in &two.samples {
        let y = s.yaw.as_ref().expect("flown in both planes");
        assert_eq!(
            (y.yaw_rad, y.crossrange_m, y.bending_moment_n_m),
            (0.0, 0.0, 0.0),
            "t = {} s",
            s.time_s
        );
    }
}

/// The booster with its pitch program held vertical (no kick).
fn vertical_booster() -> Vehicle {
    let mut v = Vehicle::default_booster();
    let (_, duration) = v.control.kick.expect("the booster's program is generated");
    v.control.kick = Some((0.0, duration));
    v.prepare("vertical booster").unwrap();
    v
}

fn flight(v: &Vehicle, p: &WindProfile, mode: WindMode) -> Trajectory {
    flight_to(v, p, mode, FlightOptions::default().relative_tolerance)
}

/// The flight with the integrator's relative and absolute tolerances at `tolerance`. The
/// symmetry oracles fly at 1e-11: the equations are symmetric, but the integrator's error
/// norm measures the pitch attitude from the horizontal (theta near 90 deg) and the yaw
/// attitude from zero, so that the two planes take slightly different steps; at the flights'
/// 1e-6 that alone moves the moments by some 2e-5 of their peak.
fn flight_to(v: &Vehicle, p: &WindProfile, mode: WindMode, tolerance: f64) -> Trajectory {
    let mut o = FlightOptions::default();
    o.model.wind_mode = mode;
    o.relative_tolerance = tolerance;
    o.absolute_tolerance = tolerance;
    o.min_step_s = 1e-10;
    fly(v, Some(p), &o).unwrap()
}

/// The symmetry oracles' tolerance.
const TIGHT: f64 = 1e-13;

/// The largest |a - b| over the largest |a| of two series.
fn relative_difference(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let peak = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let diff = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    diff / peak
}

fn series(t: &Trajectory, f: impl Fn(&lvwind::flight::Sample) -> f64) -> Vec<f64> {
    t.samples.iter().map(f).collect()
}

#[test]
fn with_no_crosswind_the_two_plane_flight_is_the_pitch_plane_flight() {
    // an east launch in trail E blowing toward the east: W_c = east sin(0) + north cos(0)
    // is exactly zero at every level
    let v = Vehicle::default_booster();
    let p = turned_trail_e(0.0);
    let one = flight(&v, &p, WindMode::Azimuth { azimuth_deg: 90.0 });
    let two = flight(&v, &p, EAST);
    assert_eq!(one.samples.len(), two.samples.len());
    let mut worst = 0.0f64;
    type Field = fn(&lvwind::flight::Sample) -> f64;
    let fields: [(&str, Field); 8] = [
        ("bending moment", |s| s.bending_moment_n_m),
        ("angle of attack", |s| s.alpha_total_rad),
        ("dynamic pressure", |s| s.dynamic_pressure_pa),
        ("gimbal", |s| s.gimbal_rad),
        ("altitude", |s| s.altitude_m),
        ("downrange", |s| s.downrange_m),
        ("mode 1", |s| s.modal_m[0]),
        ("slosh 1", |s| s.slosh_m[0]),
    ];
    for (name, f) in fields {
        let d = relative_difference(&series(&one, f), &series(&two, f));
        eprintln!("no crosswind: {name} differs by {d:e} of its peak");
        worst = worst.max(d);
    }
    for (a, b) in one.samples.iter().zip(&two.samples) {
        let d = relative_difference(
            &a.bending_moment_distribution_n_m,
            &b.bending_moment_distribution_n_m,
        );
        worst = worst.max(d);
        let y = b.yaw.as_ref().expect("flown in both planes");
        assert!(a.yaw.is_none());
        let zero = [
            y.crossrange_m,
            y.crosswind_m_s,
            y.sideslip_rad,
            y.yaw_rad,
            y.yaw_rate_rad_s,
            y.gimbal_rad,
            y.bending_moment_n_m,
        ];
        assert!(
            zero.iter().all(|x| *x == 0.0)
                && y.modal_m.iter().all(|x| *x == 0.0)
                && y.slosh_m.iter().all(|x| *x == 0.0)
                && y.bending_moment_distribution_n_m.iter().all(|x| *x == 0.0),
            "a yaw state is not zero at {} s: {zero:?}",
            b.time_s
        );
    }
    assert!(worst <= 1e-12, "the pitch plane differs by {worst:e}");
}

/// The resultant moment at the load station and its two plane components, per sample.
fn plane_moments(t: &Trajectory) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let y = |s: &lvwind::flight::Sample| s.yaw.clone().expect("flown in both planes");
    (
        series(t, |s| y(s).resultant_moment_n_m),
        series(t, |s| s.bending_moment_n_m),
        series(t, |s| y(s).bending_moment_n_m),
    )
}

#[test]
fn in_vertical_flight_a_crosswind_loads_the_yaw_plane_as_a_tailwind_loads_the_pitch_plane() {
    let v = vertical_booster();
    let tail = flight_to(&v, &turned_trail_e(0.0), EAST, TIGHT);
    let cross = flight_to(&v, &turned_trail_e(90.0), EAST, TIGHT);
    assert_eq!(tail.samples.len(), cross.samples.len());
    let (_, tail_pitch, tail_yaw) = plane_moments(&tail);
    let (_, cross_pitch, cross_yaw) = plane_moments(&cross);
    let same = relative_difference(&tail_pitch, &cross_yaw);
    let quiet = relative_difference(&tail_pitch, &vec![0.0; tail_pitch.len()]);
    let left = cross_pitch
        .iter()
        .chain(&tail_yaw)
        .fold(0.0f64, |m, x| m.max(x.abs()));
    let peak = tail_pitch.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    eprintln!(
        "vertical flight: yaw moment under the crosswind against the pitch moment under the tailwind {same:e} of the peak {peak:.0} N m; the quiet planes {:e}",
        left / peak
    );
    assert!(
        quiet == 1.0 && peak > 1e5,
        "the tailwind loads the pitch plane"
    );
    assert!(same <= 1e-9, "the planes differ by {same:e}");
    assert!(
        left <= 1e-9 * peak,
        "the other plane carries {:e}",
        left / peak
    );
    // along the body, and the sideslip as the angle of attack
    for (a, b) in tail.samples.iter().zip(&cross.samples) {
        let yb = b.yaw.as_ref().unwrap();
        let d = relative_difference(
            &a.bending_moment_distribution_n_m,
            &yb.bending_moment_distribution_n_m,
        );
        let scale = peak.max(1.0);
        let worst = a
            .bending_moment_distribution_n_m
            .iter()
            .zip(&yb.bending_moment_distribution_n_m)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        assert!(
            worst <= 1e-9 * scale,
            "at {} s the distributions differ by {d:e}",
            a.time_s
        );
        assert!((a.alpha_total_rad - yb.sideslip_rad).abs() <= 1e-9 * 0.1);
        assert!((a.gimbal_rad - yb.gimbal_rad).abs() <= 1e-9 * 0.1);
    }
}

#[test]
fn in_vertical_flight_a_profile_turned_through_right_angles_turns_the_loads_with_it() {
    let v = vertical_booster();
    let base = flight_to(&v, &turned_trail_e(0.0), EAST, TIGHT);
    let (r0, p0, _) = plane_moments(&base);
    for angle in [90.0f64, 180.0, 270.0] {
        let turned = flight_to(&v, &turned_trail_e(angle), EAST, TIGHT);
        let (r, p, y) = plane_moments(&turned);
        let (s, c) = angle.to_radians().sin_cos();
        let rotated_p: Vec<f64> = p0.iter().map(|m| m * c).collect();
        let rotated_y: Vec<f64> = p0.iter().map(|m| m * s).collect();
        let dr = relative_difference(&r0, &r);
        let comp = p
            .iter()
            .zip(&rotated_p)
            .chain(y.iter().zip(&rotated_y))
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        let peak = r0.iter().fold(0.0f64, |m, x| m.max(*x));
        eprintln!(
            "turned {angle} deg: resultant {dr:e}, components {:e} of the peak",
            comp / peak
        );
        assert!(
            dr <= 1e-9,
            "turned {angle} deg: the resultant differs by {dr:e}"
        );
        assert!(
            comp <= 1e-9 * peak,
            "turned {angle} deg: components off by {:e}",
            comp / peak
        );
    }
}

/// The symmetry at any angle: the vertical flight through trail E and the same profile
/// turned through 30, 45, 135 and 250 degrees. The body frame does not roll, so that the
/// turned flight's body is the first's turned about the vertical and rolled through the
/// angle at lift-off: its resultant moment history is the first's, its plane components the
/// first's turned by the angle, and its yaw attitude and roll move where the first's are zero
/// (docs/equations.md, "The yaw plane").
#[test]
fn in_vertical_flight_a_profile_turned_through_any_angle_turns_the_loads_with_it() {
    let v = vertical_booster();
    let base = flight_to(&v, &turned_trail_e(0.0), EAST, TIGHT);
    let (r0, p0, _) = plane_moments(&base);
    let peak = r0.iter().fold(0.0f64, |m, x| m.max(*x));
    for angle in [30.0f64, 45.0, 135.0, 250.0] {
        let turned = flight_to(&v, &turned_trail_e(angle), EAST, TIGHT);
        let (r, p, y) = plane_moments(&turned);
        let (s, c) = angle.to_radians().sin_cos();
        let dr = relative_difference(&r0, &r);
        let comp = p.iter().zip(&p0).zip(&y).fold(0.0f64, |m, ((a, b), z)| {
            m.max((a - b * c).abs()).max((z - b * s).abs())
        });
        let yawed = turned
            .samples
            .iter()
            .fold(0.0f64, |m, s| m.max(s.yaw.as_ref().unwrap().yaw_rad.abs()));
        eprintln!(
            "turned {angle} deg: resultant {dr:e}, components {:e} of the peak {peak:.0} N m; largest yaw attitude {yawed:.3e} rad",
            comp / peak
        );
        assert!(yawed > 1e-4, "turned {angle} deg: the yaw plane moved");
        assert!(
            dr <= 1e-9,
            "turned {angle} deg: the resultant differs by {dr:e}"
        );
        assert!(
            comp <= 1e-9 * peak,
            "turned {angle} deg: components off by {:e}",
            comp / peak
        );
    }
}

/// The states of `model` every 0.5 s from 16.25 s to 84.25 s, flown from lift-off.
fn states_along(model: &Model) -> Vec<(f64, Vec<f64>)> {
    let tol = Tolerances {
        relative: 1e-7,
        absolute: model.state_scales().iter().map(|s| s * 1e-7).collect(),
        min_step_s: 1e-8,
        max_step_s: 0.05,
    };
    let (first, roll) = model.layout.roll_with_attitudes().unwrap();
    let mut it = Integrator::new(model.layout.len(), tol, 1e-3)
        .with_pairs(&model.layout.plane_pairs())
        .with_third(first, roll);
    let (mut x, mut t) = (model.initial_state(), 0.0);
    it.advance_to(
        model,
        &mut t,
        &mut x,
        model.vehicle.control.vertical_until_s,
    )
    .unwrap();
    (0..137)
        .map(|k| {
            it.advance_to(model, &mut t, &mut x, 16.25 + 0.5 * k as f64)
                .unwrap();
            (t, x.clone())
        })
        .collect()
}

#[test]
fn the_loads_of_both_planes_balance_at_both_free_ends() {
    // trail E blowing toward 60 deg from the east: both planes loaded, the booster pitching
    // over (its gravity turn in the pitch plane)
    let v = Vehicle::default_booster();
    let p = turned_trail_e(60.0);
    let opts = ModelOptions {
        wind_mode: EAST,
        ..ModelOptions::default()
    };
    let model = Model::new(&v, Some(&p), opts);
    let mut dx = vec![0.0; model.layout.len()];
    // per plane: peak |BM|, peak |V|, worst |BM(0)|, worst |V(0) - T sin psi|, worst tip
    let mut w = [[0.0f64; 5]; 2];
    for (t, x) in states_along(&model) {
        let ev = model.evaluate(t, &x, &mut dx);
        let yaw = ev.yaw_view().expect("flown in both planes");
        for (k, e) in [ev, yaw].iter().enumerate() {
            let bm = bending_moments(e);
            let (m, s) = (&bm.force_summation_n_m, &bm.shear_force_n);
            w[k][0] = m.iter().fold(w[k][0], |a, b| a.max(b.abs()));
            w[k][1] = s.iter().fold(w[k][1], |a, b| a.max(b.abs()));
            w[k][2] = w[k][2].max(m[0].abs());
            w[k][3] = w[k][3].max((s[0] + e.thrust_lateral_n).abs());
            w[k][4] = w[k][4]
                .max(m.last().unwrap().abs())
                .max(s.last().unwrap().abs());
        }
    }
    for (k, plane) in ["pitch", "yaw"].iter().enumerate() {
        let [pm, pv, m0, v0, tip] = w[k];
        eprintln!(
            "{plane}: BM(0) {:.3e} of the peak {pm:.3e} N m, V(0) - T sin psi {:.3e} of the peak {pv:.3e} N",
            m0 / pm,
            v0 / pv
        );
        assert!(pm > 1e5, "{plane}: loaded");
        // the pitch plane's bounds (tests/verification/oracles.rs): 0.1 % and 0.02 %
        assert!(
            m0 < 1e-3 * pm,
            "{plane}: BM at the gimbal {:.3e} of the peak",
            m0 / pm
        );
        assert!(
            v0 < 2e-4 * pv,
            "{plane}: shear at the gimbal {:.3e} of the peak",
            v0 / pv
        );
        assert!(tip == 0.0, "{plane}: load at the nose tip {tip:e}");
    }
}

/// Linear momentum (X, Y, Z) and energy of the force-free model flown in both planes: each
/// plane's terms of the pitch plane's oracle (tests/verification/oracles.rs) with the body
/// rates, in the body frame x_b = cos(psi) e_theta - sin(psi) Y and the Euler frame's n_p,
/// n_y rolled through phi, and the planes' cross term Omega_p Omega_y J2_py of the energy.
fn force_free_invariants_3d(model: &Model, x: &[f64]) -> ([f64; 3], f64) {
    let v = model.vehicle;
    let lay = model.layout;
    let p = v.at(0.0);
    let (u, th) = (x[StateLayout::U], x[StateLayout::THETA]);
    let psi = x[lay.psi()];
    let (sth, cth) = th.sin_cos();
    let (sps, cps) = psi.sin_cos();
    let e_theta = [cth, 0.0, sth];
    let xb = [cps * cth, -sps, cps * sth];
    // the Euler frame's normals, then the body's: rolled through phi
    let np_e = [-sth, 0.0, cth];
    let ny_e = [-sps * e_theta[0], -cps, -sps * e_theta[2]];
    let (sph, cph) = x[lay.roll()].sin_cos();
    let np: [f64; 3] = std::array::from_fn(|d| cph * np_e[d] + sph * ny_e[d]);
    let ny: [f64; 3] = std::array::from_fn(|d| cph * ny_e[d] - sph * np_e[d]);
    let ax = model.options.slosh_accel_override.unwrap();
    let mut mom = [0.0; 3];
    let mut energy = 0.0;
    // each plane: (lateral velocity, rate, modes, slosh, lateral axis)
    let planes = [
        (
            x[StateLayout::V],
            x[StateLayout::THETA_DOT],
            lay.q(0),
            lay.q_dot(0),
            lay.xi(0),
            lay.xi_dot(0),
            np,
        ),
        (
            x[lay.w()],
            x[lay.psi_dot()],
            lay.r(0),
            lay.r_dot(0),
            lay.eta(0),
            lay.eta_dot(0),
            ny,
        ),
    ];
    let m = p.mass_kg;
    energy += 0.5 * m * u * u;
    for d in 0..3 {
        mom[d] += m * u * xb[d];
    }
    for (vv, rate, q0, qd0, xi0, xid0, axis) in planes {
        let (mut s1, mut s1d, mut j2) = (0.0, 0.0, 0.0);
        for i in 0..lay.modes {
            j2 += p.gen_mass[i] * x[q0 + i].powi(2);
            energy += 0.5 * p.gen_mass[i] * x[qd0 + i].powi(2);
            energy += 0.5 * p.gen_mass[i] * (p.omega[i] * x[q0 + i]).powi(2);
        }
        for k in 0..lay.slosh {
            let mk = p.slosh_mass[k];
            let dk = p.slosh_station[k] - p.cg_m;
            let (mut y, mut yd) = (x[xi0 + k], x[xid0 + k]);
            for i in 0..lay.modes {
                y += p.slosh_phi[k][i] * x[q0 + i];
                yd += p.slosh_phi[k][i] * x[qd0 + i];
            }
            s1 += mk * y;
            s1d += mk * yd;
            j2 += mk * y * y;
            energy += 0.5 * mk * yd * yd + rate * mk * dk * yd;
            energy += 0.5 * mk * p.slosh_fsq[k] * ax * x[xi0 + k].powi(2);
        }
        energy += 0.5 * m * vv * vv - u * rate * s1
            + vv * s1d
            + 0.5 * rate * rate * (p.inertia_kg_m2 + j2);
        for d in 0..3 {
            mom[d] += m * vv * axis[d] + s1d * axis[d] - rate * s1 * xb[d];
        }
    }
    // the planes' cross term of the axial velocity's square, (u - Omega_p y - Omega_y z)^2:
    // Omega_p Omega_y J2_py
    let mut j2_py = 0.0;
    for i in 0..lay.modes {
        j2_py += p.gen_mass[i] * x[lay.q(i)] * x[lay.r(i)];
    }
    for k in 0..lay.slosh {
        let (mut y, mut z) = (x[lay.xi(k)], x[lay.eta(k)]);
        for i in 0..lay.modes {
            y += p.slosh_phi[k][i] * x[lay.q(i)];
            z += p.slosh_phi[k][i] * x[lay.r(i)];
        }
        j2_py += p.slosh_mass[k] * y * z;
    }
    energy += x[StateLayout::THETA_DOT] * x[lay.psi_dot()] * j2_py;
    (mom, energy)
}

/// The drift of momentum and energy over 10 s of the force-free booster flown in both planes
/// from the state `set` makes of the initial state.
fn force_free_drift(set: impl Fn(&StateLayout, &mut Vec<f64>)) -> (f64, f64) {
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
        wind_mode: EAST,
        ..ModelOptions::default()
    };
    let model = Model::new(&v, None, opts);
    let lay = model.layout;
    let mut x = model.initial_state();
    set(&lay, &mut x);
    let tol = Tolerances {
        relative: 1e-12,
        absolute: model.state_scales().iter().map(|s| s * 1e-12).collect(),
        min_step_s: 1e-9,
        max_step_s: 0.01,
    };
    let (first, roll) = lay.roll_with_attitudes().unwrap();
    let mut it = Integrator::new(lay.len(), tol, 1e-4)
        .with_pairs(&lay.plane_pairs())
        .with_third(first, roll);
    let (p0, e0) = force_free_invariants_3d(&model, &x);
    let pn = p0.iter().map(|c| c * c).sum::<f64>().sqrt();
    let (mut t, mut worst) = (0.0, (0.0f64, 0.0f64));
    for k in 1..=100 {
        it.advance_to(&model, &mut t, &mut x, k as f64 * 0.1)
            .unwrap();
        let (p, e) = force_free_invariants_3d(&model, &x);
        let dp = (0..3).map(|d| (p[d] - p0[d]).powi(2)).sum::<f64>().sqrt();
        worst = (worst.0.max(dp / pn), worst.1.max((e - e0).abs() / e0));
    }
    assert!(
        x[lay.r(0)].abs() > 1e-4 && x[lay.eta(0)].abs() > 1e-3,
        "the yaw plane moved"
    );
    worst
}

#[test]
fn the_force_free_vehicle_flown_in_both_planes_conserves_momentum_and_energy() {
    // the yaw plane in motion alone: the pitch plane's oracle turned 90 degrees
    let yaw_alone = force_free_drift(|lay, x| {
        x[StateLayout::U] = 30.0;
        x[lay.w()] = 0.5;
        x[lay.psi_dot()] = 0.01;
        x[lay.r_dot(0)] = 0.05;
        x[lay.r_dot(1)] = -0.02;
        x[lay.eta_dot(0)] = 0.3;
        x[lay.eta_dot(1)] = -0.2;
        x[lay.eta(1)] = 0.05;
    });
    // both planes in motion at once
    let both = force_free_drift(|lay, x| {
        x[StateLayout::U] = 30.0;
        x[StateLayout::V] = 0.5;
        x[StateLayout::THETA_DOT] = 0.01;
        x[lay.q_dot(0)] = 0.05;
        x[lay.xi_dot(0)] = 0.3;
        x[lay.w()] = -0.3;
        x[lay.psi_dot()] = 0.007;
        x[lay.r_dot(0)] = -0.04;
        x[lay.r_dot(1)] = -0.02;
        x[lay.eta_dot(0)] = 0.2;
        x[lay.eta(1)] = 0.05;
    });
    eprintln!(
        "force-free, the yaw plane alone: momentum drift {:e}, energy drift {:e}",
        yaw_alone.0, yaw_alone.1
    );
    eprintln!(
        "force-free, both planes: momentum drift {:e}, energy drift {:e}",
        both.0, both.1
    );
    assert!(
        yaw_alone.0 < 1e-9 && yaw_alone.1 < 1e-7,
        "yaw alone {yaw_alone:?}"
    );
    assert!(both.1 < 1e-7, "both planes: energy drift {:e}", both.1);
    // the body frame does not roll (its roll phi from the Euler frame a state) and the planes
    // couple through the exact rotating-frame terms (cross_plane.rs): measured 2.9e-14
    assert!(both.0 < 1e-9, "both planes: momentum drift {:e}", both.0);
}

#[test]
fn in_vertical_flight_the_yaw_planes_decomposition_under_a_crosswind_is_the_pitch_planes_under_a_tailwind(
) {
    // the rigid, static-aeroelastic, dynamic and slosh parts: the three flights of each
    // (flexible, rigid, static-aeroelastic reference) turned with the wind
    let v = vertical_booster();
    let mut o = FlightOptions::default();
    o.model.wind_mode = EAST;
    o.relative_tolerance = TIGHT;
    o.absolute_tolerance = TIGHT;
    o.min_step_s = 1e-10;
    let decomposed = |angle: f64| {
        lvwind::study::fly_decomposed(&v, Some(&turned_trail_e(angle)), &o).expect("flies")
    };
    let ((tail_flight, tail), (cross_flight, cross)) = (decomposed(0.0), decomposed(90.0));
    let pitch = &tail.decomposition;
    let yaw = cross
        .yaw_decomposition
        .as_ref()
        .expect("flown in both planes");
    let peak = pitch.peak_static_elastic_n_m.value.abs();
    type Part = fn(&lvwind::analysis::Parts) -> f64;
    let parts: [(&str, Part); 4] = [
        ("rigid", |p| p.rigid_n_m),
        ("static aeroelastic", |p| p.static_aeroelastic_increment_n_m),
        ("dynamic (modal)", |p| p.dynamic_modal_increment_n_m),
        ("slosh", |p| p.slosh_n_m),
    ];
    for (name, f) in parts {
        let worst = pitch
            .series
            .iter()
            .zip(&yaw.series)
            .fold(0.0f64, |m, (a, b)| m.max((f(a) - f(b)).abs()));
        eprintln!(
            "decomposition, {name}: the planes differ by {:e} of the peak",
            worst / peak
        );
        // the static solves converge to 1e-6 of their solution (the references') and
        // 1e-11 (the one-trajectory reference's)
        assert!(
            worst <= 1e-6 * peak,
            "{name}: {:e} of the peak",
            worst / peak
        );
    }
    // timeseries.csv carries them: the crosswind flight's yaw_* columns are the tailwind
    // flight's pitch-plane parts of the same names
    let columns = |t: &Trajectory, d: (_, _)| {
        let text = lvwind::analysis::timeseries_csv(t, None, d, None);
        let (head, rows) = crate::common::csv_numbers(&text);
        move |name: &str| {
            let i = (head.iter().position(|h| h == name))
                .unwrap_or_else(|| panic!("no column {name} in {head:?}"));
            rows.iter().map(|r| r[i]).collect::<Vec<f64>>()
        }
    };
    let tail_csv = columns(&tail_flight, (Some(pitch), None));
    let cross_csv = columns(&cross_flight, (Some(&cross.decomposition), Some(yaw)));
    // the rigid flight's pitch-plane moment is the tailwind decomposition's (the CSV's
    // bending_moment_rigid_n_m needs the rigid trajectory)
    let rigid: Vec<f64> = pitch.series.iter().map(|p| p.rigid_n_m).collect();
    for (yaw_column, tailwind) in [
        ("yaw_bending_moment_rigid_n_m", rigid),
        (
            "yaw_bending_moment_static_elastic_n_m",
            tail_csv("bending_moment_static_elastic_n_m"),
        ),
        (
            "yaw_static_aeroelastic_increment_n_m",
            tail_csv("static_aeroelastic_increment_n_m"),
        ),
        (
            "yaw_dynamic_modal_increment_n_m",
            tail_csv("dynamic_modal_increment_n_m"),
        ),
        ("yaw_slosh_moment_n_m", tail_csv("slosh_moment_n_m")),
        (
            "yaw_dynamic_increment_n_m",
            tail_csv("dynamic_increment_n_m"),
        ),
    ] {
        let crosswind = cross_csv(yaw_column);
        let pairs = || tailwind.iter().zip(&crosswind);
        let compared = pairs()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .count();
        assert!(
            compared >= crosswind.len() * 9 / 10,
            "{yaw_column}: {compared} rows"
        );
        let worst = pairs().fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        assert!(
            worst <= 1e-6 * peak,
            "{yaw_column}: {:e} of the peak",
            worst / peak
        );
    }
}

/// The margins of safety judge the resultant: in vertical flight a crosswind, and a wind
/// toward 45 deg, take the same margins (every indicator, its station and load) as the same
/// wind as a tailwind, and the compressive line load's margin is the one of the largest
/// P / (2 pi R) + |(M_p, M_y)| / (pi R^2) of any sample and edge.
#[test]
fn in_vertical_flight_a_crosswind_takes_the_margins_a_tailwind_takes() {
    let v = vertical_booster();
    let tail = flight_to(&v, &turned_trail_e(0.0), EAST, TIGHT);
    let cross = flight_to(&v, &turned_trail_e(90.0), EAST, TIGHT);
    let oblique = flight_to(&v, &turned_trail_e(45.0), EAST, TIGHT);
    let margins =
        |t: &Trajectory| lvwind::analysis::structural_margins(&v, t, None).expect("allowables");
    let (mt, mc, mo) = (margins(&tail), margins(&cross), margins(&oblique));
    assert!(mt.by_indicator.len() >= 3, "the indicators judged");
    assert_eq!(mt.by_indicator.len(), mc.by_indicator.len());
    assert_eq!(mt.by_indicator.len(), mo.by_indicator.len());
    for ((a, b), c) in mt
        .by_indicator
        .iter()
        .zip(&mc.by_indicator)
        .zip(&mo.by_indicator)
    {
        eprintln!(
            "{:?}: tailwind MS {:.6} at {:?} m {:.2} s; crosswind {:.6}; toward 45 deg {:.6}",
            a.indicator,
            a.margin_of_safety,
            a.station_m,
            a.time_s,
            b.margin_of_safety,
            c.margin_of_safety
        );
        assert_eq!((a.indicator, a.station_m), (b.indicator, b.station_m));
        for m in [b, c] {
            assert!(
                (a.load - m.load).abs() <= 1e-8 * a.load,
                "{:?}: the load {} against {}",
                a.indicator,
                a.load,
                m.load
            );
        }
        assert!(a.margin_of_safety.is_finite());
    }
    // the compressive line load's margin from the samples' resultants, directly:
    // N_c = P / (2 pi R) + |(M_p, M_y)| / (pi R^2)
    let a = v.allowables.as_ref().unwrap();
    let allow = a.compression_line_load_n_m.as_ref().unwrap();
    let st = &cross.load_stations_m;
    let pi = std::f64::consts::PI;
    let mut worst = (0.0f64, 0usize);
    for s in &cross.samples {
        let y = s.yaw.as_ref().unwrap();
        for e in 0..st.len() {
            let r = v.radius_at(st[e]);
            if r <= 1e-9 * v.length_m {
                continue;
            }
            let m =
                s.bending_moment_distribution_n_m[e].hypot(y.bending_moment_distribution_n_m[e]);
            let load = s.axial_load_distribution_n[e] / (2.0 * pi * r) + m / (pi * r * r);
            let ratio = load / a.at(allow, st[e]);
            if ratio > worst.0 {
                worst = (ratio, e);
            }
        }
    }
    let want = 1.0 / (a.factor_of_safety * worst.0) - 1.0;
    let got = &mc.by_indicator[0];
    assert_eq!(
        got.indicator,
        lvwind::analysis::Indicator::CompressionLineLoad
    );
    eprintln!(
        "crosswind: compression line load MS {} at {:?} m; from the resultants {want} at {} m",
        got.margin_of_safety, got.station_m, st[worst.1]
    );
    assert!(
        (got.margin_of_safety - want).abs() < 1e-12 && got.station_m == Some(st[worst.1]),
        "the compression line load's margin {} against {want} from the resultants",
        got.margin_of_safety
    );
}
