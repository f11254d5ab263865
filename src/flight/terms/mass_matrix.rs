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
//! couplings but have no row of their own. The matrix is symmetric positive definite; the
//! flight builds it by its parts ([`mass_matrix_parts`]) and solves it by its structure
//! ([`solve_structured`]: the slosh and axial rows eliminated, a Cholesky factorization of
//! the rest).

use crate::flight::{ElasticState, MAX_DOF};
use crate::numerics::with_const;
use crate::vehicle::VehicleAt;
use crate::vehicle::{MAX_MODES, MAX_TANKS};
use nalgebra::SVector;

#[cfg(test)] // the dense reference of the tests below
/// The mass matrix at its largest size.
pub type MassMatrix = nalgebra::SMatrix<f64, MAX_DOF, MAX_DOF>;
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
#[inline(always)]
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

/// Largest (v', theta'', q'') block: 2 + the most modes.
pub const MAX_BLOCK: usize = 2 + MAX_MODES;

/// The mass matrix by its structure (see [`solve_structured`]). A free slosh mass m_k moves
/// with the acceleration g_k . (v', theta'', q'') + xi_k'', g_k = (1, d_k, phi_1k .. phi_nk),
/// so its kinetic energy adds m_k [g_k; 1] [g_k; 1]^T to the rows (v, theta, q, xi_k): the
/// matrix is the block of the rest of the vehicle (everything but the free slosh masses),
/// those rank-one terms, and the axial row.
#[derive(Debug, Clone, Copy)]
pub struct MassMatrixParts {
    /// Number of bending modes n.
    pub modes: usize,
    /// Number of free slosh masses.
    pub slosh: usize,
    /// The rest of the vehicle's (v', theta'', q_i'') block, [row][column] over
    /// (v, theta, q_1..q_n); the lower triangle (column <= row) holds it. Its modal rows
    /// couple to v and theta (and to each other) only through the frozen slosh masses that
    /// ride with the structure.
    pub rest: [[f64; MAX_BLOCK]; MAX_BLOCK],
    /// Whether any frozen slosh mass couples the modal rows (otherwise the modal part of
    /// `rest` is the diagonal of the generalized masses).
    pub modes_coupled: bool,
    /// The axial row: the mass m and its coupling to theta'', -S1.
    pub axial: (f64, f64),
    /// Each free slosh mass: m_k g_k (its row's coupling to v, theta, q) and its diagonal
    /// m_k (held at 1e-9 kg or more).
    pub slosh_rows: [([f64; MAX_BLOCK], f64); MAX_TANKS],
}

/// The mass matrix of the vehicle at `at` with the elastic state `el`, by its parts.
#[inline(always)]
pub fn mass_matrix_parts(at: &VehicleAt, el: &ElasticState, sums: &InertiaSums) -> MassMatrixParts {
    let (n, ns, nt) = (el.modes, el.slosh, el.riding);
    let mut p = MassMatrixParts {
        modes: n,
        slosh: ns,
        rest: [[0.0; MAX_BLOCK]; MAX_BLOCK],
        modes_coupled: n > 0 && nt > ns,
        axial: (at.mass_kg, -sums.s1),
        slosh_rows: [([0.0; MAX_BLOCK], 0.0); MAX_TANKS],
    };
    let b = &mut p.rest;
    b[0][0] = at.mass_kg;
    b[1][1] = theta_theta(at, ns, sums.j2);
    for k in 0..nt {
        let mk = at.slosh_mass[k];
        let dk = at.slosh_station[k] - at.cg_m;
        if k < ns {
            // a free mass: its own row, and out of the rest
            let row = &mut p.slosh_rows[k];
            row.0[0] = mk;
            row.0[1] = mk * dk;
            for i in 0..n {
                row.0[2 + i] = mk * at.slosh_phi[k][i];
            }
            row.1 = mk.max(1e-9);
            b[0][0] -= mk;
            b[1][0] -= mk * dk;
            continue;
        }
        for i in 0..n {
            let ph = at.slosh_phi[k][i];
            b[2 + i][0] += mk * ph;
            b[2 + i][1] += mk * dk * ph;
            for l in 0..=i {
                b[2 + i][2 + l] += mk * ph * at.slosh_phi[k][l];
            }
        }
    }
    for i in 0..n {
        b[2 + i][2 + i] += at.gen_mass[i];
    }
    p
}

/// The (theta, theta) entry of the rest of the vehicle's block: I + J2 less m_k d_k^2 of
/// each of the `free` free slosh masses, in their order.
#[inline(always)]
fn theta_theta(at: &VehicleAt, free: usize, j2: f64) -> f64 {
    let mut v = at.inertia_kg_m2 + j2;
    for k in 0..free {
        let dk = at.slosh_station[k] - at.cg_m;
        v -= at.slosh_mass[k] * dk * dk;
    }
    v
}

impl MassMatrixParts {
    /// The rows of the other plane of a flight in both planes whose sums are `sums`, on the
    /// vehicle at `at` (the one these parts are of): its axial row's -S1 and its
    /// (theta, theta) entry with its J2, the only entries in which the planes' parts differ
    /// ([`mass_matrix_parts`] of the other plane's elastic state, to the bit).
    #[inline(always)]
    pub fn other_plane_rows(&self, at: &VehicleAt, sums: &InertiaSums) -> (f64, f64) {
        (-sums.s1, theta_theta(at, self.slosh, sums.j2))
    }

    #[cfg(test)] // the dense reference of the tests below
    /// The whole symmetric matrix over (u', v', theta'', q_i'', xi_k''); the rows beyond
    /// the unknowns hold the identity.
    pub fn full(&self) -> MassMatrix {
        let (n, ns) = (self.modes, self.slosh);
        let ds = 3 + n;
        let nb = ds - 1;
        let mut a = MassMatrix::identity();
        a[(0, 0)] = self.axial.0;
        a[(0, 2)] = self.axial.1;
        a[(2, 0)] = self.axial.1;
        for i in 0..nb {
            for j in 0..=i {
                let mut v = self.rest[i][j];
                for (col, _) in &self.slosh_rows[..ns] {
                    // m_k g_i g_j = (m_k g_i) (m_k g_j) / m_k
                    if col[0] != 0.0 {
                        v += col[i] * col[j] / col[0];
                    }
                }
                a[(1 + i, 1 + j)] = v;
                a[(1 + j, 1 + i)] = v;
            }
        }
        for k in 0..ns {
            let (col, diag) = &self.slosh_rows[k];
            let r = ds + k;
            for i in 0..nb {
                a[(1 + i, r)] = col[i];
                a[(r, 1 + i)] = col[i];
            }
            a[(r, r)] = *diag;
        }
        a
    }
}

#[cfg(test)] // the dense reference of the tests below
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
    let a = |r: usize, c: usize| a[(r, c)];
    let rhs = rhs.as_slice();
    let mut out = [0.0; MAX_DOF];
    match dim {
        2 => cholesky_solve::<2>(a, rhs, &mut out),
        3 => cholesky_solve::<3>(a, rhs, &mut out),
        4 => cholesky_solve::<4>(a, rhs, &mut out),
        5 => cholesky_solve::<5>(a, rhs, &mut out),
        6 => cholesky_solve::<6>(a, rhs, &mut out),
        7 => cholesky_solve::<7>(a, rhs, &mut out),
        8 => cholesky_solve::<8>(a, rhs, &mut out),
        9 => cholesky_solve::<9>(a, rhs, &mut out),
        10 => cholesky_solve::<10>(a, rhs, &mut out),
        11 => cholesky_solve::<11>(a, rhs, &mut out),
        _ => cholesky_solve::<MAX_DOF>(a, rhs, &mut out),
    }
    out
}

/// Solves the mass-matrix system `p x = rhs` by its structure. Each free slosh row reads
/// m_k (g_k . y + xi_k'') = b_k with y = (v', theta'', q''), so xi_k'' = b_k / m_k - g_k . y;
/// put into the (v, theta, q) rows, the slosh masses' rank-one terms cancel exactly and
/// leave the rest of the vehicle's block with the right-hand side b - sum_k g_k b_k. The
/// axial row (m u' - S1 theta'' = b_u) is eliminated the same way (theta'' gains
/// -S1^2 / m). What remains is solved by the Cholesky factorization of [`solve`], or, when
/// no frozen slosh mass couples the modes (the flexible flight's case), as the 2 x 2
/// (v, theta) system and n modal equations M_i q_i'' = c_i; u' and xi_k'' follow by
/// back-substitution. The same solution as the full factorization to round-off (a test
/// compares them on the booster's matrices).
#[inline(always)]
pub fn solve_structured(p: &MassMatrixParts, rhs: &DofVector) -> [f64; MAX_DOF] {
    solve_structured_with(p, (p.axial, p.rest[1][1], 0.0), rhs)
}

/// [`solve_structured`] of `p` with its axial row replaced by `axial`, its (theta, theta)
/// entry by `entry` and `less` taken from that (the same solution as of a copy of `p` so
/// changed, to the bit; [`solve_two_plane`] solves such systems).
#[inline(always)]
fn solve_structured_with(
    p: &MassMatrixParts,
    changes: ((f64, f64), f64, f64),
    rhs: &DofVector,
) -> [f64; MAX_DOF] {
    let [out] = solve_structured_many(p, changes, [rhs]);
    out
}

/// [`solve_structured_with`] of each of the `R` right-hand sides `rhs`, what depends on the
/// matrix alone (the reciprocals of the slosh diagonals and of the mass, the (v, theta)
/// determinant) taken once: each solution to the bit the one of its own call.
#[inline(always)]
fn solve_structured_many<const R: usize>(
    p: &MassMatrixParts,
    (axial, entry, less): ((f64, f64), f64, f64),
    rhs: [&DofVector; R],
) -> [[f64; MAX_DOF]; R] {
    let ds = 3 + p.modes;
    let nb = ds - 1;
    let block = &p.rest;
    let mut c = [[0.0; MAX_BLOCK]; R];
    for (c, rhs) in c.iter_mut().zip(rhs) {
        c[..nb].copy_from_slice(&rhs.as_slice()[1..ds]);
    }
    // each slosh diagonal's reciprocal, taken once
    let mut inv_diag = [0.0; MAX_TANKS];
    for k in 0..p.slosh {
        let (col, diag) = &p.slosh_rows[k];
        inv_diag[k] = 1.0 / diag;
        for (c, rhs) in c.iter_mut().zip(rhs) {
            let w = rhs[ds + k] * inv_diag[k];
            for i in 0..nb {
                c[i] -= col[i] * w;
            }
        }
    }
    // the axial row: u' = (b_u - a_u,theta theta'') / m
    let (m, s) = axial;
    let inv_m = 1.0 / m;
    let theta_theta = (entry - less) - s * s * inv_m;
    for (c, rhs) in c.iter_mut().zip(rhs) {
        c[1] -= s * rhs[0] * inv_m;
    }
    let mut out = [[0.0; MAX_DOF]; R];
    if p.modes_coupled {
        let a = |r: usize, col: usize| {
            if (r, col) == (1, 1) {
                theta_theta
            } else {
                block[r][col]
            }
        };
        for (out, c) in out.iter_mut().zip(&c) {
            let y = &mut out[1..ds];
            with_const!(nb, N in [2 3 4 5 6] else MAX_BLOCK => cholesky_solve::<N>(a, c, y))
        }
    } else {
        let Some(((a00, a10, a11), inv_det)) = lateral_system(p, theta_theta) else {
            for out in &mut out {
                out[..ds].fill(f64::NAN);
            }
            return out;
        };
        for (out, c) in out.iter_mut().zip(&c) {
            out[1] = (c[0] * a11 - a10 * c[1]) * inv_det;
            out[2] = (a00 * c[1] - a10 * c[0]) * inv_det;
            for i in 0..p.modes {
                out[3 + i] = c[2 + i] / block[2 + i][2 + i];
            }
        }
    }
    for (out, rhs) in out.iter_mut().zip(rhs) {
        out[0] = (rhs[0] - s * out[2]) * inv_m;
        slosh_accelerations(p, &rhs.as_slice()[ds..], &inv_diag, out);
    }
    out
}

/// The free slosh masses' accelerations xi_k'' = (b_k - m_k g_k . y) / m_k of `p`'s
/// solution `out` once its (v, theta, q) accelerations y are in, with the slosh rows'
/// right-hand sides `rhs` (b_k) and the reciprocals `inv_diag` of their diagonals.
#[inline(always)]
fn slosh_accelerations(
    p: &MassMatrixParts,
    rhs: &[f64],
    inv_diag: &[f64; MAX_TANKS],
    out: &mut [f64; MAX_DOF],
) {
    let ds = 3 + p.modes;
    for k in 0..p.slosh {
        let (col, _) = &p.slosh_rows[k];
        let mut coupled = 0.0;
        for i in 0..ds - 1 {
            coupled += col[i] * out[1 + i];
        }
        out[ds + k] = (rhs[k] - coupled) * inv_diag[k];
    }
}

/// Solves the mass-matrix systems of a flight in both planes: the pitch plane's `p x = rhs`
/// (its axial row included) and the yaw plane's `p_yaw y = rhs_yaw` (the same structure,
/// its axial row unused: the axial acceleration u' is the one of both planes; `p_yaw` is
/// `p` but for the two entries `yaw_rows` = [`MassMatrixParts::other_plane_rows`], its
/// -S1_y and its (theta, theta) entry), coupled
/// through the two entries a 3-D derivation gives the yaw plane's rotation row
/// (docs/equations.md, "The yaw plane"): -S1_y u' (the yaw plane's first moment S1_y; the
/// axial row reads m u' - S1 Omega_p' - S1_y Omega_y' = b_u) and J2_py Omega_p' (the product
/// of inertia of the deflections, `cross_inertia` J2_py = sum M_i q_i r_i + sum m_k y_k z_k,
/// in both rotation rows).
///
/// With c = (-S1_y on u', J2_py on Omega_p') the coupling column, the yaw plane's lateral
/// rows are solved without it and for a unit load on its rotation row,
/// y = y_0 - (c . x) h, which folds the yaw plane into the pitch plane's system as the
/// rank-one change p - h_psi c c^T with the right-hand side rhs - c y_0,psi. That system
/// has the pitch plane's own structure and is solved by [`solve_structured`]; x then gives
/// y. Exact (no term dropped), and with S1_y = J2_py = 0 the pitch plane's solution is the
/// one-plane solution to the bit. Returns the pitch and yaw accelerations, the yaw plane's
/// laid out as the pitch plane's with u' in its first entry.
#[inline(always)]
pub fn solve_two_plane(
    p: &MassMatrixParts,
    mut rhs: DofVector,
    yaw_rows: (f64, f64),
    mut rhs_yaw: DofVector,
    cross_inertia: f64,
) -> ([f64; MAX_DOF], [f64; MAX_DOF]) {
    // the yaw plane's lateral rows alone: its axial row (1, 0), u' out of them
    let (c0, entry_yaw) = yaw_rows;
    let lateral = ((1.0, 0.0), entry_yaw, 0.0);
    rhs_yaw[0] = 0.0;
    let (free, h) = if p.modes_coupled {
        let mut unit = DofVector::zeros();
        unit[2] = 1.0;
        let [free, h] = solve_structured_many(p, lateral, [&rhs_yaw, &unit]);
        (free, h)
    } else {
        let [free] = solve_structured_many(p, lateral, [&rhs_yaw]);
        (free, unit_rotation_response(p, entry_yaw))
    };
    // the coupling column c: on u' (-S1_y) and on Omega_p'
    let c2 = cross_inertia;
    let pitch = (
        (p.axial.0 - c0 * c0 * h[2], p.axial.1 - c0 * c2 * h[2]),
        p.rest[1][1],
        c2 * c2 * h[2],
    );
    rhs[0] -= c0 * free[2];
    rhs[2] -= c2 * free[2];
    let acc = solve_structured_with(p, pitch, &rhs);
    let coupled = c0 * acc[0] + c2 * acc[2];
    let mut acc_yaw = [0.0; MAX_DOF];
    acc_yaw[0] = acc[0];
    for i in 1..MAX_DOF {
        acc_yaw[i] = free[i] - coupled * h[i];
    }
    (acc, acc_yaw)
}

/// The (v, theta) system of `p`'s uncoupled structure with the (theta, theta) entry
/// `theta_theta`: its entries (a00, a10, a11) and the reciprocal of its determinant, or None
/// where the system or a generalized mass is not positive (then the solution is NaN).
#[inline(always)]
fn lateral_system(p: &MassMatrixParts, theta_theta: f64) -> Option<((f64, f64, f64), f64)> {
    let block = &p.rest;
    let (a00, a10, a11) = (block[0][0], block[1][0], theta_theta);
    let det = a00 * a11 - a10 * a10;
    let modal_positive = (0..p.modes).all(|i| block[2 + i][2 + i] > 0.0);
    (a00 > 0.0 && det > 0.0 && modal_positive).then(|| ((a00, a10, a11), 1.0 / det))
}

/// The yaw plane's lateral rows' response to a unit load on its rotation row, where no
/// frozen slosh mass couples the modes: [`solve_structured_many`] of the right-hand side e_2
/// with the changes ((1, 0), `entry`, 0) of [`solve_two_plane`], written out on the values
/// that solve finds there (the load's zeros and one, the unit axial row's), so that only the
/// (v, theta) system and the slosh rows' back-substitution are left: the same operations on
/// the same values, to the bit (a test compares the two).
#[inline(always)]
fn unit_rotation_response(p: &MassMatrixParts, entry: f64) -> [f64; MAX_DOF] {
    let ds = 3 + p.modes;
    let mut out = [0.0; MAX_DOF];
    // the load after the slosh rows' and the axial row's elimination: (0, 1, 0, ..)
    let (c0, c1) = (0.0, 1.0);
    let Some(((a00, a10, a11), inv_det)) = lateral_system(p, entry) else {
        out[..ds].fill(f64::NAN);
        return out;
    };
    out[1] = (c0 * a11 - a10 * c1) * inv_det;
    out[2] = (a00 * c1 - a10 * c0) * inv_det;
    // the modal rows' loads are zero, their accelerations zero (out's), and so is u'; the
    // slosh rows' loads are zero
    let mut inv_diag = [0.0; MAX_TANKS];
    for (inv, (_, diag)) in inv_diag.iter_mut().zip(&p.slosh_rows).take(p.slosh) {
        *inv = 1.0 / diag;
    }
    slosh_accelerations(p, &[0.0; MAX_TANKS], &inv_diag, &mut out);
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

/// Cholesky factorization L L^T of the N x N matrix whose lower triangle `a(row, column)`
/// gives, and the solution of L L^T x = rhs (the first N values of `rhs`) into the first N
/// values of `out`; NaN when a pivot is not positive.
#[inline(always)]
fn cholesky_solve<const N: usize>(a: impl Fn(usize, usize) -> f64, rhs: &[f64], out: &mut [f64]) {
    // column-major like nalgebra: l[c][r] holds element (r, c)
    let mut l = [[0.0; N]; N];
    for (c, col) in l.iter_mut().enumerate() {
        for (r, v) in col.iter_mut().enumerate().skip(c) {
            *v = a(r, c);
        }
    }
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
            return;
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
    b.copy_from_slice(&rhs[..N]);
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
}

#[cfg(test)]
mod tests {
    use super::*;

    /// nalgebra's Cholesky solve of the same block: the oracle.
    fn nalgebra_solve<const N: usize>(a: &MassMatrix, rhs: &DofVector) -> [f64; MAX_DOF] {
        let m: nalgebra::SMatrix<f64, N, N> = a.fixed_view::<N, N>(0, 0).into_owned();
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
        let mut next = || crate::numerics::test_uniform(&mut seed);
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

    /// A state of `n` components, each uniform in [-0.1, 0.1) from the linear congruential
    /// sequence of `seed`.
    fn random_state(n: usize, mut seed: u64) -> Vec<f64> {
        (0..n)
            .map(|_| {
                seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
                ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.2
            })
            .collect()
    }

    #[test]
    fn the_other_planes_parts_are_its_own_to_the_bit() {
        use crate::flight::{ElasticState, Plane, StateLayout};
        use crate::vehicle::Vehicle;
        let v = Vehicle::default_booster();
        let bits = |p: &MassMatrixParts| {
            let mut b = vec![p.modes as u64, p.slosh as u64, u64::from(p.modes_coupled)];
            b.extend(p.rest.iter().flatten().map(|x| x.to_bits()));
            b.extend([p.axial.0.to_bits(), p.axial.1.to_bits()]);
            for (row, diag) in &p.slosh_rows {
                b.extend(row.iter().map(|x| x.to_bits()));
                b.push(diag.to_bits());
            }
            b
        };
        for (n, ns) in [(3, 2), (0, 0), (3, 0), (0, 2), (1, 1)] {
            let lay = StateLayout {
                yaw: true,
                modes: n,
                slosh: ns,
            };
            for t in [0.0, 33.3, 71.0, 120.0] {
                let at = v.at(t);
                let x = random_state(lay.len(), 11);
                let el = ElasticState::new(&lay, &at, &x);
                let el_y = ElasticState::of_plane(Plane::Yaw, &lay, &at, &x);
                let (sums, sums_y) = (inertia_sums(&at, &el), inertia_sums(&at, &el_y));
                if n + ns > 0 {
                    assert_ne!(sums.j2, sums_y.j2, "n {n}, slosh {ns}: the planes differ");
                }
                let pitch = mass_matrix_parts(&at, &el, &sums);
                let yaw = mass_matrix_parts(&at, &el_y, &sums_y);
                // the planes' parts differ only in the two entries other_plane_rows gives
                let mut other = pitch;
                (other.axial.1, other.rest[1][1]) = pitch.other_plane_rows(&at, &sums_y);
                assert_eq!(bits(&other), bits(&yaw), "n {n}, slosh {ns}, t {t}");
            }
        }
    }

    #[test]
    fn the_unit_rotation_response_is_the_general_solves_to_the_bit() {
        use crate::flight::{ElasticState, Plane, StateLayout};
        use crate::vehicle::Vehicle;
        let v = Vehicle::default_booster();
        let mut unit = DofVector::zeros();
        unit[2] = 1.0;
        let mut checked = 0;
        for (n, ns) in [(3, 2), (0, 0), (3, 0), (0, 2), (1, 1), (2, 2)] {
            let lay = StateLayout {
                yaw: true,
                modes: n,
                slosh: ns,
            };
            for t in [0.0, 33.3, 71.0, 120.0, 1e3] {
                let at = v.at(t);
                let x = random_state(lay.len(), 5);
                let el = ElasticState::new(&lay, &at, &x);
                let el_y = ElasticState::of_plane(Plane::Yaw, &lay, &at, &x);
                let parts = mass_matrix_parts(&at, &el, &inertia_sums(&at, &el));
                if parts.modes_coupled {
                    continue;
                }
                let (_, yaw_entry) = parts.other_plane_rows(&at, &inertia_sums(&at, &el_y));
                // the yaw plane's entry and the pitch plane's (a solution), a tiny one (whose
                // (v, theta) determinant is not positive where v and theta couple) and zero
                // (never positive: NaN)
                let entries = [yaw_entry, parts.rest[1][1], 1e-300, 0.0];
                for (e, entry) in entries.into_iter().enumerate() {
                    let [general] =
                        solve_structured_many(&parts, ((1.0, 0.0), entry, 0.0), [&unit]);
                    let ours = unit_rotation_response(&parts, entry);
                    let bits = |x: &[f64; MAX_DOF]| x.map(f64::to_bits);
                    assert_eq!(
                        bits(&ours),
                        bits(&general),
                        "n {n}, slosh {ns}, t {t}, entry {entry}"
                    );
                    if e != 2 {
                        let solved = ours[2] > 0.0;
                        assert_eq!(solved, e < 2, "n {n}, slosh {ns}, t {t}, entry {entry}");
                    }
                    checked += 1;
                }
            }
        }
        assert!(checked >= 80, "{checked} systems checked");
    }

    #[test]
    fn the_structured_solve_equals_the_full_factorization_on_the_boosters_matrices() {
        use crate::flight::{ElasticState, StateLayout};
        use crate::vehicle::Vehicle;
        let v = Vehicle::default_booster();
        for (n, ns) in [(3, 2), (0, 0), (3, 0), (0, 2), (1, 1)] {
            let lay = StateLayout {
                yaw: false,
                modes: n,
                slosh: ns,
            };
            for t in [0.0, 33.3, 71.0, 120.0, 1e3] {
                let at = v.at(t);
                let x = random_state(lay.len(), 7);
                let el = ElasticState::new(&lay, &at, &x);
                let sums = inertia_sums(&at, &el);
                let parts = mass_matrix_parts(&at, &el, &sums);
                let a = parts.full();
                let mut rhs = DofVector::zeros();
                for (i, r) in rhs.iter_mut().enumerate() {
                    *r = 1e5 * ((i as f64) * 0.7).sin() + 3e3;
                }
                let dim = 3 + n + ns;
                let full = nalgebra_solve::<MAX_DOF>(&a, &rhs);
                let ours = solve_structured(&parts, &rhs);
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
