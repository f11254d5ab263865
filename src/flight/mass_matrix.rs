//! The mass matrix: the Hessian of the kinetic energy in the accelerations
//! (u', v', theta'', q_i'', xi_k''), and its solution.
//!
//! With y_k = sum phi_i(s_k) q_i + xi_k the slosh masses' lateral positions, d_k = s_k - x_cg,
//! S1 = sum m_k y_k and J2 = sum M_i q_i^2 + sum m_k y_k^2:
//!
//!   [ m      0            -S1          0                       0      ]
//!   [ 0      m             0           sum m_k phi_ik          m_k    ]
//!   [ -S1    0             I + J2      sum m_k d_k phi_ik      m_k d_k]
//!   [ 0   sum m_k phi_ik  sum m_k d_k phi_ik  M_i d_il + sum m_k phi_ik phi_lk   m_k phi_ik ]
//!   [ 0      m_k           m_k d_k     m_k phi_ik              m_k    ]
//!
//! The frozen slosh masses that ride with the bending structure keep their modal and rigid
//! couplings but have no row of their own. The matrix is symmetric positive definite;
//! Cholesky factorization (nalgebra) at the smallest fixed size that holds it solves it.

use super::state::{ElasticState, MAX_DOF};
use crate::vehicle::at::VehicleAt;
use nalgebra::{SMatrix, SVector};

/// The mass matrix at its largest size.
pub type MassMatrix = SMatrix<f64, MAX_DOF, MAX_DOF>;
/// A right-hand side or a solution at the largest size.
pub type DofVector = SVector<f64, MAX_DOF>;

/// The slosh masses' first and second moments about the deflected centreline and their
/// rates: S1 = sum m_k y_k, S1', J2 = sum M_i q_i^2 + sum m_k y_k^2, J2'.
#[derive(Debug, Clone, Copy)]
pub struct InertiaSums {
    /// S1 (kg m).
    pub s1: f64,
    /// S1' (kg m/s).
    pub s1_dot: f64,
    /// J2 (kg m^2).
    pub j2: f64,
    /// J2' (kg m^2/s).
    pub j2_dot: f64,
}

/// The sums S1, J2 and their rates of the elastic state `el` on the vehicle at `at`.
pub fn inertia_sums(at: &VehicleAt, el: &ElasticState) -> InertiaSums {
    let (nt, y, yd) = (el.riding, &el.y, &el.y_dot);
    let m = &at.slosh_mass;
    let s1: f64 = (0..nt).map(|k| m[k] * y[k]).sum();
    let s1d: f64 = (0..nt).map(|k| m[k] * yd[k]).sum();
    let mut j2: f64 = (0..nt).map(|k| m[k] * y[k] * y[k]).sum();
    let mut j2d: f64 = (0..nt).map(|k| 2.0 * m[k] * y[k] * yd[k]).sum();
    for i in 0..el.modes {
        j2 += at.gen_mass[i] * el.q[i] * el.q[i];
        j2d += 2.0 * at.gen_mass[i] * el.q[i] * el.q_dot[i];
    }
    InertiaSums {
        s1,
        s1_dot: s1d,
        j2,
        j2_dot: j2d,
    }
}

/// The mass matrix of the vehicle at `at` with the elastic state `el`; the rows beyond the
/// unknowns hold the identity.
pub fn mass_matrix(at: &VehicleAt, el: &ElasticState, sums: &InertiaSums) -> MassMatrix {
    let (n, ns, nt) = (el.modes, el.slosh, el.riding);
    let dim = 3 + n + ns;
    let mut a = MassMatrix::zeros();
    for r in dim..MAX_DOF {
        a[(r, r)] = 1.0;
    }
    let m = at.mass_kg;
    a[(0, 0)] = m;
    a[(0, 2)] = -sums.s1;
    a[(2, 0)] = -sums.s1;
    a[(1, 1)] = m;
    a[(2, 2)] = at.inertia_kg_m2 + sums.j2;
    for k in 0..nt {
        let mk = at.slosh_mass[k];
        let dk = at.slosh_station[k] - at.cg_m;
        let r = 3 + n + k;
        let free = k < ns;
        if free {
            a[(1, r)] = mk;
            a[(r, 1)] = mk;
            a[(2, r)] = mk * dk;
            a[(r, 2)] = mk * dk;
            a[(r, r)] = mk.max(1e-9);
        }
        for i in 0..n {
            let ph = at.slosh_phi[k][i];
            a[(1, 3 + i)] += mk * ph;
            a[(3 + i, 1)] += mk * ph;
            a[(2, 3 + i)] += mk * dk * ph;
            a[(3 + i, 2)] += mk * dk * ph;
            if free {
                a[(3 + i, r)] = mk * ph;
                a[(r, 3 + i)] = mk * ph;
            }
            for l in 0..n {
                a[(3 + i, 3 + l)] += mk * ph * at.slosh_phi[k][l];
            }
        }
    }
    for i in 0..n {
        a[(3 + i, 3 + i)] += at.gen_mass[i];
    }
    a
}

/// Solves the leading `dim` x `dim` block of the symmetric positive-definite system
/// `a x = rhs` by Cholesky factorization at the smallest fixed size that holds it, so that a
/// rigid or a three-mode vehicle does not pay for the largest one. A matrix that is not
/// positive definite (it cannot be, physically) gives NaN accelerations, which the
/// integrator reports.
pub fn solve(a: &MassMatrix, rhs: &DofVector, dim: usize) -> [f64; MAX_DOF] {
    fn solve<const N: usize>(a: &MassMatrix, rhs: &DofVector) -> [f64; MAX_DOF] {
        let m: SMatrix<f64, N, N> = a.fixed_view::<N, N>(0, 0).into_owned();
        let b: SVector<f64, N> = rhs.fixed_rows::<N>(0).into_owned();
        let mut out = [0.0; MAX_DOF];
        match m.cholesky() {
            Some(ch) => {
                let x = ch.solve(&b);
                out[..N].copy_from_slice(x.as_slice());
            }
            None => out[..N].fill(f64::NAN),
        }
        out
    }
    match dim {
        3 => solve::<3>(a, rhs),
        4 => solve::<4>(a, rhs),
        5 => solve::<5>(a, rhs),
        6 => solve::<6>(a, rhs),
        7 => solve::<7>(a, rhs),
        8 => solve::<8>(a, rhs),
        9 => solve::<9>(a, rhs),
        10 => solve::<10>(a, rhs),
        11 => solve::<11>(a, rhs),
        _ => solve::<MAX_DOF>(a, rhs),
    }
}
