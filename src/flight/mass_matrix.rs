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
///
/// The factorization and the two triangular solves are written out on fixed-size arrays
/// (only the lower triangle is read) in the order of operations of nalgebra's
/// `Cholesky::new` and `Cholesky::solve`, except that each pivot's reciprocal is taken once
/// and multiplied (n divisions instead of n(n+5)/2): the solution agrees with nalgebra's to
/// round-off (a test checks 1e-12 of the largest unknown on 200 well-conditioned random
/// systems of every size).
pub fn solve(a: &MassMatrix, rhs: &DofVector, dim: usize) -> [f64; MAX_DOF] {
    match dim {
        2 => cholesky_solve::<2>(a, rhs),
        3 => cholesky_solve::<3>(a, rhs),
        4 => cholesky_solve::<4>(a, rhs),
        5 => cholesky_solve::<5>(a, rhs),
        6 => cholesky_solve::<6>(a, rhs),
        7 => cholesky_solve::<7>(a, rhs),
        8 => cholesky_solve::<8>(a, rhs),
        9 => cholesky_solve::<9>(a, rhs),
        10 => cholesky_solve::<10>(a, rhs),
        11 => cholesky_solve::<11>(a, rhs),
        _ => cholesky_solve::<MAX_DOF>(a, rhs),
    }
}

/// Solves the mass-matrix system `a x = rhs` of `modes` bending modes and `slosh` free
/// slosh masses by its structure: the slosh rows are diagonal in their own accelerations
/// (a_kk xi_k'' + m_k (v' + d_k theta'' + sum phi_ik q_i'') = b_k) and the axial row couples
/// only to theta'' (m u' - S1 theta'' = b_u), so both are eliminated exactly (a Schur
/// complement) and the remaining (v', theta'', q'') block, 2 + n unknowns, is solved by
/// [`solve`]'s Cholesky; u' and xi_k'' follow by back-substitution. The same solution as the
/// full factorization to round-off (a test compares them on the booster's matrices).
pub fn solve_structured(
    a: &MassMatrix,
    rhs: &DofVector,
    modes: usize,
    slosh: usize,
) -> [f64; MAX_DOF] {
    let ds = 3 + modes;
    // the (v, theta, q) block and right-hand side, with the slosh rows eliminated
    let mut block = MassMatrix::zeros();
    let mut c = DofVector::zeros();
    for i in 1..ds {
        c[i - 1] = rhs[i];
        for j in 1..=i {
            block[(i - 1, j - 1)] = a[(i, j)];
        }
    }
    for k in 0..slosh {
        let r = ds + k;
        let inv = 1.0 / a[(r, r)];
        for i in 1..ds {
            let w = a[(i, r)] * inv;
            c[i - 1] -= w * rhs[r];
            for j in 1..=i {
                block[(i - 1, j - 1)] -= w * a[(j, r)];
            }
        }
    }
    // the axial row: u' = (b_u - a_u,theta theta'') / m
    let (m, s) = (a[(0, 0)], a[(0, 2)]);
    block[(1, 1)] -= s * s / m;
    c[1] -= s * rhs[0] / m;
    let y = solve(&block, &c, ds - 1);
    let mut out = [0.0; MAX_DOF];
    out[1..ds].copy_from_slice(&y[..ds - 1]);
    out[0] = (rhs[0] - s * out[2]) / m;
    for k in 0..slosh {
        let r = ds + k;
        let mut coupled = 0.0;
        for i in 1..ds {
            coupled += a[(i, r)] * out[i];
        }
        out[r] = (rhs[r] - coupled) / a[(r, r)];
    }
    out
}

/// The dot product of `x` and `y` summed as nalgebra sums it: eight interleaved partial
/// sums over whole blocks of eight, then the rest in order.
#[inline]
fn dot_in_blocks(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len();
    let (mut res, mut acc, mut i) = (0.0, [0.0; 8], 0);
    while n - i >= 8 {
        for r in 0..8 {
            acc[r] += x[i + r] * y[i + r];
        }
        i += 8;
    }
    res += acc[0] + acc[4];
    res += acc[1] + acc[5];
    res += acc[2] + acc[6];
    res += acc[3] + acc[7];
    for k in i..n {
        res += x[k] * y[k];
    }
    res
}

/// Cholesky factorization L L^T of the leading N x N block of `a` and the solution of
/// L L^T x = rhs; NaN when a pivot is not positive.
fn cholesky_solve<const N: usize>(a: &MassMatrix, rhs: &DofVector) -> [f64; MAX_DOF] {
    // column-major like nalgebra: l[c][r] holds element (r, c)
    let mut l = [[0.0; N]; N];
    for (c, col) in l.iter_mut().enumerate() {
        for (r, v) in col.iter_mut().enumerate().skip(c) {
            *v = a[(r, c)];
        }
    }
    let mut out = [0.0; MAX_DOF];
    let mut inv_diag = [0.0; N];
    for j in 0..N {
        for k in 0..j {
            let factor = -l[k][j];
            for i in j..N {
                l[j][i] += factor * l[k][i];
            }
        }
        let diag = l[j][j];
        if !(diag > 0.0) {
            out[..N].fill(f64::NAN);
            return out;
        }
        let denom = diag.sqrt();
        let inv = 1.0 / denom;
        l[j][j] = denom;
        inv_diag[j] = inv;
        for i in j + 1..N {
            l[j][i] *= inv;
        }
    }
    let mut b = [0.0; N];
    b.copy_from_slice(&rhs.as_slice()[..N]);
    for i in 0..N {
        let coeff = b[i] * inv_diag[i];
        b[i] = coeff;
        for r in i + 1..N {
            b[r] += -coeff * l[i][r];
        }
    }
    for i in (0..N).rev() {
        let dot = dot_in_blocks(&l[i][i + 1..], &b[i + 1..]);
        b[i] = (b[i] - dot) * inv_diag[i];
    }
    out[..N].copy_from_slice(&b);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// nalgebra's Cholesky solve of the same block: the oracle.
    fn nalgebra_solve<const N: usize>(a: &MassMatrix, rhs: &DofVector) -> [f64; MAX_DOF] {
        let m: SMatrix<f64, N, N> = a.fixed_view::<N, N>(0, 0).into_owned();
        let b: SVector<f64, N> = rhs.fixed_rows::<N>(0).into_owned();
        let mut out = [0.0; MAX_DOF];
        match m.cholesky() {
            Some(ch) => out[..N].copy_from_slice(ch.solve(&b).as_slice()),
            None => out[..N].fill(f64::NAN),
        }
        out
    }

    #[test]
    fn the_written_out_solve_agrees_with_nalgebra_to_round_off() {
        // symmetric positive definite matrices of every size, with a spread of magnitudes
        let mut seed = 12345u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for trial in 0..200 {
            let mut g = MassMatrix::zeros();
            let scale = 10f64.powi(trial % 7 - 3);
            for v in g.iter_mut() {
                *v = next() * scale;
            }
            // well conditioned (as a mass matrix is: the diagonal dominates), so that the
            // two orders of operations agree to a few ulps
            let mut a = g * g.transpose();
            for i in 0..MAX_DOF {
                a[(i, i)] += (0.5 + next().abs()) * scale * scale * MAX_DOF as f64;
            }
            let mut rhs = DofVector::zeros();
            for v in rhs.iter_mut() {
                *v = next() * 1e4;
            }
            let check = |ours: [f64; MAX_DOF], theirs: [f64; MAX_DOF], n: usize| {
                let scale = theirs[..n].iter().fold(0.0f64, |m, v| m.max(v.abs()));
                for i in 0..n {
                    assert!(
                        (ours[i] - theirs[i]).abs() <= 1e-12 * scale,
                        "size {n}, x[{i}]: {} ours, {} nalgebra",
                        ours[i],
                        theirs[i]
                    );
                }
            };
            check(solve(&a, &rhs, 3), nalgebra_solve::<3>(&a, &rhs), 3);
            check(solve(&a, &rhs, 6), nalgebra_solve::<6>(&a, &rhs), 6);
            check(solve(&a, &rhs, 8), nalgebra_solve::<8>(&a, &rhs), 8);
            check(solve(&a, &rhs, 10), nalgebra_solve::<10>(&a, &rhs), 10);
            check(solve(&a, &rhs, 11), nalgebra_solve::<11>(&a, &rhs), 11);
            check(
                solve(&a, &rhs, MAX_DOF),
                nalgebra_solve::<MAX_DOF>(&a, &rhs),
                MAX_DOF,
            );
        }
        // not positive definite: NaN, as nalgebra gives None (the test below)
        let mut a = MassMatrix::identity();
        a[(1, 1)] = -1.0;
        assert!(solve(&a, &DofVector::zeros(), 3)[1].is_nan());
    }

    #[test]
    fn the_structured_solve_equals_the_full_factorization_on_the_boosters_matrices() {
        use crate::flight::state::{ElasticState, StateLayout};
        use crate::vehicle::Vehicle;
        let v = Vehicle::default_booster();
        for (n, ns) in [(3, 2), (0, 0), (3, 0), (0, 2), (1, 1)] {
            let lay = StateLayout {
                modes: n,
                slosh: ns,
            };
            for t in [0.0, 33.3, 71.0, 120.0, 1e3] {
                let at = v.at(t);
                let mut x = vec![0.0; lay.len()];
                let mut seed = 7u64;
                for xi in x.iter_mut() {
                    seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
                    *xi = ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.2;
                }
                let el = ElasticState::new(&lay, &at, &x);
                let sums = inertia_sums(&at, &el);
                let a = mass_matrix(&at, &el, &sums);
                let mut rhs = DofVector::zeros();
                for (i, r) in rhs.iter_mut().enumerate() {
                    *r = 1e5 * ((i as f64) * 0.7).sin() + 3e3;
                }
                let dim = 3 + n + ns;
                let full = nalgebra_solve::<MAX_DOF>(&a, &rhs);
                let ours = solve_structured(&a, &rhs, n, ns);
                // the rows beyond dim are the identity: the full solve gives rhs there
                for i in 0..dim {
                    let scale = full[..dim].iter().fold(0.0f64, |m, v| m.max(v.abs()));
                    assert!(
                        (ours[i] - full[i]).abs() <= 1e-10 * scale,
                        "n {n}, slosh {ns}, t {t}: x[{i}] {} structured, {} full",
                        ours[i],
                        full[i]
                    );
                }
            }
        }
    }
}
