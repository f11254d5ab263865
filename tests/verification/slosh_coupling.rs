//! Two doubts about the slosh masses in the elastic equations (issue 11, item 7 (a), (b)),
//! settled against independent oracles: a frozen slosh mass rides with the structure (the
//! beam finite-element model with the liquid attached as point masses), and the coupling of
//! the modes with the slosh masses through the axial specific force is reciprocal
//! (Maxwell-Betti: the coupling derives from a potential).

use lvwind::flight::{Gravity, Model, ModelOptions, StateLayout};
use lvwind::vehicle::Vehicle;
use lvwind::vehicle::{free_free_modes, PointMass};
use nalgebra::DMatrix;

#[test]
fn a_frozen_slosh_mass_rides_with_the_structure() {
    // Bending free, slosh frozen, nothing acting (no gravity, air, thrust or control; the
    // properties those of lift-off): the free vibration of the modes. The frozen liquid
    // must vibrate with the tank walls, so the first frequency is that of the beam with
    // the slosh masses attached, computed by the structure's own finite-element solver.
    let v = Vehicle::default_booster();
    let opts = ModelOptions {
        response: lvwind::flight::Response::dynamic(true, false),
        gravity: Gravity::Off,
        aerodynamics: false,
        thrust: false,
        control: false,
        ..ModelOptions::default()
    };
    let model = Model::new(&v, None, opts);
    let lay = model.layout;
    assert_eq!((lay.modes, lay.slosh), (3, 0));
    let n = lay.modes;
    let x0 = model.initial_state();
    let mut dx = vec![0.0; x0.len()];
    // the linear map q -> q'' (rates zero): q'' = -D q, D's eigenvalues w^2
    let h = 1e-4;
    let mut d = DMatrix::zeros(n, n);
    for j in 0..n {
        let mut x = x0.clone();
        x[lay.q(j)] = h;
        let ev = model.evaluate(0.0, &x, &mut dx);
        for i in 0..n {
            d[(i, j)] = -ev.accel[3 + i] / h;
        }
    }
    let mut w2: Vec<f64> = d
        .schur()
        .eigenvalues()
        .expect("real eigenvalues")
        .iter()
        .copied()
        .collect();
    w2.sort_by(f64::total_cmp);
    let f_model = w2[0].sqrt() / (2.0 * std::f64::consts::PI);
    let snap = &v.snapshots[0];
    let mut beam = v.beam(0.0);
    for s in &snap.slosh {
        beam.point_masses
            .push(PointMass::new(s.station_m, s.mass_kg, 0.0));
    }
    let with_liquid = free_free_modes(&beam, 3).unwrap();
    let f_oracle = with_liquid.frequency_rad_s(0) / (2.0 * std::f64::consts::PI);
    let f_empty = snap.frequency_hz(0);
    eprintln!(
        "first mode at lift-off: {f_model:.4} Hz with the frozen liquid riding, {f_oracle:.4} Hz \
         (beam with the slosh masses attached), {f_empty:.4} Hz without them"
    );
    assert!(
        (f_model / f_oracle - 1.0).abs() < 0.01,
        "model {f_model} Hz vs beam with the liquid {f_oracle} Hz"
    );
    assert!(
        f_empty / f_oracle - 1.0 > 0.02,
        "the liquid should lower the frequency: {f_empty} vs {f_oracle}"
    );
}

#[test]
fn the_slosh_coupling_is_reciprocal() {
    // The axial specific force a_x acts on slosh mass k at its offset from the tilted tank
    // axis: the potential -m_k a_x xi_k sigma_k (sigma_k = sum phi_i'(s_k) q_i, the tank's
    // slope) gives the couple m_k a_x phi_i'(s_k) xi_k on mode i and the force
    // m_k a_x sigma_k along the tank on the liquid. The cross stiffness must be symmetric:
    // d F_q_i / d xi_k = d F_xi_k / d q_i. Measured from the model's accelerations times the
    // mass matrix rows (written here from the documented kinetic energy), with thrust on
    // (a_x > 0) and nothing else acting.
    let v = Vehicle::default_booster();
    let opts = ModelOptions {
        gravity: Gravity::Off,
        aerodynamics: false,
        control: false,
        ..ModelOptions::default()
    };
    let model = Model::new(&v, None, opts);
    let lay = model.layout;
    let (n, ns) = (lay.modes, lay.slosh);
    assert_eq!((n, ns), (3, 2));
    let t = 60.0;
    let mut x0 = model.initial_state();
    x0[StateLayout::Z] = 10_000.0;
    let mut dx = vec![0.0; x0.len()];
    // generalized forces on the elastic rows: F_e = A_e a (rates zero)
    let forces = |x: &[f64], dx: &mut [f64]| -> (Vec<f64>, f64, Vec<f64>) {
        let ev = model.evaluate(t, x, dx);
        let p = ev.vehicle_at;
        let a = ev.accel;
        let xcg = p.cg_m;
        let mut f = vec![0.0; n + ns];
        for i in 0..n {
            let mut r = p.gen_mass[i] * a[3 + i];
            for k in 0..ns {
                let (mk, dk, ph) = (p.slosh_mass[k], p.slosh_station[k] - xcg, p.slosh_phi[k][i]);
                r += mk * ph * (a[1] + dk * a[2] + a[3 + n + k]);
                for l in 0..n {
                    r += mk * ph * p.slosh_phi[k][l] * a[3 + l];
                }
            }
            f[i] = r;
        }
        for k in 0..ns {
            let (mk, dk) = (p.slosh_mass[k], p.slosh_station[k] - xcg);
            let mut r = mk * (a[1] + dk * a[2] + a[3 + n + k]);
            for l in 0..n {
                r += mk * p.slosh_phi[k][l] * a[3 + l];
            }
            f[n + k] = r;
        }
        let stiff = (0..n)
            .map(|i| p.gen_mass[i] * p.omega[i] * p.omega[i])
            .collect();
        (f, ev.axial_specific_force_m_s2, stiff)
    };
    let (f0, ax, stiff) = forces(&x0, &mut dx);
    assert!(ax > 5.0, "thrusting: a_x = {ax}");
    let coord = |j: usize| if j < n { lay.q(j) } else { lay.xi(j - n) };
    let h = 1e-4;
    let mut k = DMatrix::zeros(n + ns, n + ns);
    for j in 0..n + ns {
        let mut x = x0.clone();
        x[coord(j)] = h;
        let (fj, _, _) = forces(&x, &mut dx);
        for i in 0..n + ns {
            k[(i, j)] = -(fj[i] - f0[i]) / h;
        }
    }
    let mut largest: f64 = 0.0;
    for i in 0..n {
        for kk in 0..ns {
            let (qx, xq) = (k[(i, n + kk)], k[(n + kk, i)]);
            largest = largest.max(qx.abs() / stiff[i]);
            eprintln!(
                "mode {} / slosh {}: K_qxi {qx:.6e}, K_xiq {xq:.6e}",
                i + 1,
                kk + 1
            );
            assert!(
                (qx - xq).abs() <= 1e-6 * qx.abs().max(xq.abs()).max(1.0),
                "mode {} / slosh {}: {qx:e} vs {xq:e}",
                i + 1,
                kk + 1
            );
        }
    }
    eprintln!(
        "largest cross stiffness: {:.3} % of the modal stiffness",
        100.0 * largest
    );
}
