//! Free-free Euler-Bernoulli bending modes of a launch vehicle modelled as a beam.
//!
//! Conventions: SI units. Station `s` (m) runs along the body from the gimbal
//! (aft end, `s = 0`) to the nose (`s = L`). `u(s)` is the lateral deflection (m),
//! `u'(s)` the slope (rad), `u''(s)` the curvature (1/m).
//!
//! Discretisation: Hermite-cubic beam elements with two DOF per node (deflection,
//! rotation), stored interleaved `[u_0, u'_0, u_1, u'_1, ...]`, and consistent mass
//! matrices. Point masses enter through the element shape functions at their
//! station (`m N^T N`, rotary inertia `J N'^T N'`), so they need not sit on a node.
//! The modes solve `K phi = omega^2 M phi`; the two rigid-body modes are dropped.

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use thiserror::Error;

/// Rigid-body eigenvalues must satisfy `|omega^2| <= RIGID_TOL * omega_1^2` (or round-off).
const RIGID_TOL: f64 = 1e-6;

/// A concentrated mass on the vehicle and its beam: engines, payload, instruments. The one
/// point-mass type of lvwind: the vehicle definition's `[[point_mass]]` and the beam's.
#[derive(Debug, Clone, PartialEq)]
pub struct PointMass {
    /// What it is (may be empty).
    pub name: String,
    /// Station s of the mass (m), within `[0, L]`.
    pub station_m: f64,
    /// Mass m (kg), `>= 0`.
    pub mass_kg: f64,
    /// Own pitch inertia J about its centre (kg m^2), `>= 0`.
    pub pitch_inertia_kg_m2: f64,
}

impl PointMass {
    /// An unnamed point mass of `mass_kg` (kg) at station `station_m` (m) with its own
    /// pitch inertia `pitch_inertia_kg_m2` (kg m^2).
    pub const fn new(station_m: f64, mass_kg: f64, pitch_inertia_kg_m2: f64) -> Self {
        Self {
            name: String::new(),
            station_m,
            mass_kg,
            pitch_inertia_kg_m2,
        }
    }
}

/// Beam discretisation: nodes at stations `node_s` (m, strictly increasing,
/// `node_s[0] = 0`), per-element (between node `j` and `j + 1`) properties, and
/// point masses at arbitrary stations.
#[derive(Debug, Clone, PartialEq)]
pub struct Beam {
    /// Node stations `s_j` (m).
    pub node_s: Vec<f64>,
    /// Mass per unit length `rho A` of each element (kg/m), `> 0`.
    pub mass_per_length: Vec<f64>,
    /// Bending stiffness `EI` of each element (N m^2), `> 0`.
    pub ei: Vec<f64>,
    /// Point masses (any stations in `[0, L]`).
    pub point_masses: Vec<PointMass>,
}

/// Invalid beam input or a failed modal solution.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StructureError {
    /// Fewer than 2 elements (`node_s.len() - 1`).
    #[error("beam needs at least 2 elements, got {n_elements}")]
    TooFewElements { n_elements: usize },
    /// A per-element vector does not have one entry per element.
    #[error("{quantity} has {actual} entries, expected {expected} (one per element)")]
    LengthMismatch {
        quantity: &'static str,
        expected: usize,
        actual: usize,
    },
    /// `node_s[0]` (m) is not 0.
    #[error("node_s[0] = {value} m, the first node must be at s = 0")]
    FirstStationNotZero { value: f64 },
    /// A node station (m) is non-finite or not above its predecessor.
    #[error("node_s[{index}] = {value} m must be finite and > node_s[{}] = {previous} m", index - 1)]
    NonIncreasingStation {
        index: usize,
        value: f64,
        previous: f64,
    },
    /// `mass_per_length` (kg/m) or `ei` (N m^2) of an element is not finite and > 0.
    #[error("{quantity}[{index}] = {value} must be finite and > 0")]
    InvalidElementProperty {
        quantity: &'static str,
        index: usize,
        value: f64,
    },
    /// A point-mass station (m) lies outside `[0, L]`.
    #[error("point_masses[{index}].s = {s} m is outside the beam [0, {length}] m")]
    PointMassOutOfRange { index: usize, s: f64, length: f64 },
    /// A point mass (kg) or rotary inertia (kg m^2) is negative or non-finite.
    #[error("point_masses[{index}].{quantity} = {value} must be finite and >= 0")]
    InvalidPointMass {
        index: usize,
        quantity: &'static str,
        value: f64,
    },
    /// The Cholesky factorisation of the mass matrix failed.
    #[error("mass matrix is not positive definite (Cholesky failed)")]
    MassNotPositiveDefinite,
    /// More elastic modes requested than the model has (`2 n_nodes - 2`).
    #[error("requested {requested} elastic modes, the model has only {available}")]
    TooManyModes { requested: usize, available: usize },
    /// The third-lowest eigenvalue (rad^2/s^2) is not positive.
    #[error("first elastic eigenvalue omega^2 = {omega_sq} rad^2/s^2 is not positive")]
    NoPositiveElasticFrequency { omega_sq: f64 },
    /// Rigid-body eigenvalues (rad^2/s^2) are not clearly below the first elastic one.
    #[error(
        "rigid-body omega^2 = {rigid:?} rad^2/s^2 not separated from the first elastic \
         omega^2 = {first_elastic} rad^2/s^2 (round-off level {noise}); nearly a mechanism?"
    )]
    RigidModesNotSeparated {
        rigid: [f64; 2],
        first_elastic: f64,
        noise: f64,
    },
}

impl Beam {
    /// Uniform beam of `length` (m), `mass_per_length` (kg/m) and bending stiffness
    /// `ei` (N m^2), split into `n_elements` equal elements, without point masses.
    pub fn uniform(length: f64, mass_per_length: f64, ei: f64, n_elements: usize) -> Beam {
        let n = n_elements.max(1) as f64;
        Beam {
            node_s: (0..=n_elements).map(|j| length * (j as f64 / n)).collect(),
            mass_per_length: vec![mass_per_length; n_elements],
            ei: vec![ei; n_elements],
            point_masses: Vec::new(),
        }
    }

    /// Beam length `L` (m): the station of the last node.
    pub fn length(&self) -> f64 {
        self.node_s.last().copied().unwrap_or(0.0)
    }

    /// Total mass (kg): distributed plus point masses.
    pub fn total_mass(&self) -> f64 {
        let distributed: f64 = self
            .node_s
            .windows(2)
            .zip(&self.mass_per_length)
            .map(|(w, m)| m * (w[1] - w[0]))
            .sum();
        distributed + self.point_masses.iter().map(|p| p.mass_kg).sum::<f64>()
    }

    /// Checks all input conditions listed in [`StructureError`].
    pub fn validate(&self) -> Result<(), StructureError> {
        let n_el = self.node_s.len().saturating_sub(1);
        if n_el < 2 {
            return Err(StructureError::TooFewElements { n_elements: n_el });
        }
        for (quantity, v) in [("mass_per_length", &self.mass_per_length), ("ei", &self.ei)] {
            if v.len() != n_el {
                let (expected, actual) = (n_el, v.len());
                return Err(StructureError::LengthMismatch {
                    quantity,
                    expected,
                    actual,
                });
            }
        }
        if self.node_s[0] != 0.0 {
            return Err(StructureError::FirstStationNotZero {
                value: self.node_s[0],
            });
        }
        for (j, w) in self.node_s.windows(2).enumerate() {
            if !(w[1] > w[0] && w[1].is_finite()) {
                let (value, previous) = (w[1], w[0]);
                return Err(StructureError::NonIncreasingStation {
                    index: j + 1,
                    value,
                    previous,
                });
            }
        }
        for (quantity, v) in [("mass_per_length", &self.mass_per_length), ("ei", &self.ei)] {
            if let Some((index, &value)) = v.iter().enumerate().find(|(_, x)| !valid_positive(**x))
            {
                return Err(StructureError::InvalidElementProperty {
                    quantity,
                    index,
                    value,
                });
            }
        }
        let length = self.length();
        for (index, p) in self.point_masses.iter().enumerate() {
            if !(0.0..=length).contains(&p.station_m) {
                return Err(StructureError::PointMassOutOfRange {
                    index,
                    s: p.station_m,
                    length,
                });
            }
            for (quantity, value) in [
                ("mass", p.mass_kg),
                ("rotary_inertia", p.pitch_inertia_kg_m2),
            ] {
                if !(value >= 0.0 && value.is_finite()) {
                    return Err(StructureError::InvalidPointMass {
                        index,
                        quantity,
                        value,
                    });
                }
            }
        }
        Ok(())
    }
}

fn valid_positive(x: f64) -> bool {
    x > 0.0 && x.is_finite()
}

/// Hermite cubic shape functions at `xi = (s - s_e) / l` of an element of length `l`:
/// `[N, dN/ds, d2N/ds2]` for DOF order `[u_a, u'_a, u_b, u'_b]`.
fn hermite(xi: f64, l: f64) -> [[f64; 4]; 3] {
    let (x2, x3) = (xi * xi, xi * xi * xi);
    [
        [
            1.0 - 3.0 * x2 + 2.0 * x3,
            l * (xi - 2.0 * x2 + x3),
            3.0 * x2 - 2.0 * x3,
            l * (x3 - x2),
        ],
        [
            6.0 * (x2 - xi) / l,
            1.0 - 4.0 * xi + 3.0 * x2,
            6.0 * (xi - x2) / l,
            3.0 * x2 - 2.0 * xi,
        ],
        [
            (12.0 * xi - 6.0) / (l * l),
            (6.0 * xi - 4.0) / l,
            (6.0 - 12.0 * xi) / (l * l),
            (6.0 * xi - 2.0) / l,
        ],
    ]
}

/// Element index and local coordinate `xi` in `[0, 1]` of station `s` (clamped to `[0, L]`).
fn locate(node_s: &[f64], s: f64) -> (usize, f64) {
    let n_el = node_s.len() - 1;
    let s = s.clamp(0.0, node_s[n_el]);
    let e = node_s.partition_point(|&x| x <= s).clamp(1, n_el) - 1;
    (e, (s - node_s[e]) / (node_s[e + 1] - node_s[e]))
}

/// Assembles the global stiffness `K` and consistent mass `M` matrices of a valid beam.
fn assemble(beam: &Beam) -> (DMatrix<f64>, DMatrix<f64>) {
    let ndof = 2 * beam.node_s.len();
    let mut k = DMatrix::zeros(ndof, ndof);
    let mut m = DMatrix::zeros(ndof, ndof);
    for (e, w) in beam.node_s.windows(2).enumerate() {
        let l = w[1] - w[0];
        let (kc, mc) = (beam.ei[e] / l.powi(3), beam.mass_per_length[e] * l / 420.0);
        let ke = [
            [12.0, 6.0 * l, -12.0, 6.0 * l],
            [6.0 * l, 4.0 * l * l, -6.0 * l, 2.0 * l * l],
            [-12.0, -6.0 * l, 12.0, -6.0 * l],
            [6.0 * l, 2.0 * l * l, -6.0 * l, 4.0 * l * l],
        ];
        let me = [
            [156.0, 22.0 * l, 54.0, -13.0 * l],
            [22.0 * l, 4.0 * l * l, 13.0 * l, -3.0 * l * l],
            [54.0, 13.0 * l, 156.0, -22.0 * l],
            [-13.0 * l, -3.0 * l * l, -22.0 * l, 4.0 * l * l],
        ];
        for a in 0..4 {
            for b in 0..4 {
                k[(2 * e + a, 2 * e + b)] += kc * ke[a][b];
                m[(2 * e + a, 2 * e + b)] += mc * me[a][b];
            }
        }
    }
    for p in &beam.point_masses {
        let (e, xi) = locate(&beam.node_s, p.station_m);
        let [n, dn, _] = hermite(xi, beam.node_s[e + 1] - beam.node_s[e]);
        for a in 0..4 {
            for b in 0..4 {
                m[(2 * e + a, 2 * e + b)] +=
                    p.mass_kg * n[a] * n[b] + p.pitch_inertia_kg_m2 * dn[a] * dn[b];
            }
        }
    }
    (k, m)
}

/// Rigid translation `u = 1` and rigid rotation about station `pivot` (`u = s - pivot`).
fn rigid_vectors(node_s: &[f64], pivot: f64) -> [DVector<f64>; 2] {
    let n = 2 * node_s.len();
    let t = DVector::from_fn(n, |i, _| if i % 2 == 0 { 1.0 } else { 0.0 });
    let r = DVector::from_fn(n, |i, _| {
        if i % 2 == 0 {
            node_s[i / 2] - pivot
        } else {
            1.0
        }
    });
    [t, r]
}

/// The lowest elastic free-free bending modes of a [`Beam`], sorted by ascending frequency.
///
/// Each mode shape is normalised so that its nose deflection is `phi_i(L) = 1`, i.e. the
/// modal coordinate `q_i` is the nose deflection in metres. (If `|phi_i(L)|` were below
/// `1e-8` of the largest nodal deflection, which does not happen for free-free modes, the
/// largest-magnitude nodal deflection is set to `+1` instead.) Shapes are exactly
/// M-orthogonal (to round-off) to rigid translation and rotation. Accessors taking a mode
/// index `i` (0-based, lowest first) panic if `i >= len()`.
#[derive(Debug, Clone)]
pub struct FreeFreeModes {
    node_s: Vec<f64>,
    omega: Vec<f64>,
    generalized_mass: Vec<f64>,
    vectors: Vec<DVector<f64>>,
}

/// The lowest `p` eigenpairs of `K phi = lambda M phi` (ascending, M-normalised vectors)
/// and the largest eigenvalue (rad^2/s^2), which sets the solver's round-off level.
struct Eigenpairs {
    values: Vec<f64>,
    vectors: Vec<DVector<f64>>,
    largest: f64,
}

/// Half-bandwidth of the assembled matrices: an element couples the 4 DOF of its 2 nodes.
const BAND: usize = 3;
/// Most subspace iterations before the dense solver takes over.
const MAX_SUBSPACE_ITERATIONS: usize = 200;
/// Convergence of a subspace iteration: the relative change of each elastic Ritz vector in
/// one iteration. The vectors settle at a round-off floor near 1e-11 (the shifted matrix
/// has a condition number near omega_max^2 / sigma); a change below this tolerance leaves
/// an error of about the change times the convergence ratio, at most 0.1 here.
const SUBSPACE_TOL: f64 = 1e-10;
/// The largest change per iteration accepted as a round-off floor: a finer mesh has a larger
/// omega_max^2 / sigma and a higher floor (about 1e-8 at 300 elements); the iteration stops
/// there once the change no longer halves.
const SUBSPACE_FLOOR: f64 = 1e-6;
/// Power iterations for the largest eigenvalue (a round-off scale; within 3e-7 of the dense
/// solver's on every beam of the band-solver test: 40, 60 and 300 elements).
const POWER_ITERATIONS: usize = 40;

/// The Cholesky factor `L` of a symmetric positive-definite band matrix (half-bandwidth
/// [`BAND`]), row `i` holding `L[i][i - BAND ..= i]` (zero before the first column).
struct BandCholesky {
    rows: Vec<[f64; BAND + 1]>,
}

impl BandCholesky {
    /// Factors `a`; `None` if `a` is not positive definite.
    fn new(a: &BandMatrix) -> Option<BandCholesky> {
        let n = a.rows.len();
        let mut rows = vec![[0.0; BAND + 1]; n];
        for i in 0..n {
            for d in 0..=BAND {
                // column j = i - BAND + d
                let Some(j) = (i + d).checked_sub(BAND) else {
                    continue;
                };
                let mut s = a.rows[i][d];
                // sum over k < j of L[i][k] L[j][k], both within the band
                for e in 0..d {
                    // column k = i - BAND + e, none before the first
                    let Some(k) = (i + e).checked_sub(BAND) else {
                        continue;
                    };
                    if k + BAND >= j {
                        s -= rows[i][e] * rows[j][k + BAND - j];
                    }
                }
                rows[i][d] = if d == BAND {
                    if !(s > 0.0) {
                        return None;
                    }
                    s.sqrt()
                } else {
                    s / rows[j][BAND]
                };
            }
        }
        Some(BandCholesky { rows })
    }

    /// Overwrites each column `b` of `x` with `A^-1 b` (`A = L L^T`). The columns are
    /// substituted side by side, row by row, so that their dependency chains overlap.
    fn solve_in_place(&self, x: &mut DMatrix<f64>) {
        let n = self.rows.len();
        let xs = x.as_mut_slice();
        let q = xs.len() / n;
        for i in 0..n {
            let r = &self.rows[i];
            for c in 0..q {
                let col = &mut xs[c * n..(c + 1) * n];
                let mut s = col[i];
                for d in 0..BAND {
                    if i + d >= BAND {
                        s -= r[d] * col[i + d - BAND];
                    }
                }
                col[i] = s / r[BAND];
            }
        }
        for i in (0..n).rev() {
            for c in 0..q {
                let col = &mut xs[c * n..(c + 1) * n];
                let mut s = col[i];
                for d in 1..=BAND.min(n - 1 - i) {
                    s -= self.rows[i + d][BAND - d] * col[i + d];
                }
                col[i] = s / self.rows[i][BAND];
            }
        }
    }
}

/// A symmetric band matrix (half-bandwidth [`BAND`]), row `i` holding
/// `a[i][i - BAND ..= i + BAND]` (zero outside the matrix).
struct BandMatrix {
    rows: Vec<[f64; 2 * BAND + 1]>,
}

impl BandMatrix {
    /// The band of `a`.
    fn new(a: &DMatrix<f64>) -> BandMatrix {
        let n = a.nrows();
        let rows = (0..n)
            .map(|i| {
                std::array::from_fn(|d| {
                    let j = (i + d).wrapping_sub(BAND);
                    if j < n {
                        a[(i, j)]
                    } else {
                        0.0
                    }
                })
            })
            .collect();
        BandMatrix { rows }
    }

    /// `a + f b`.
    fn plus(&self, f: f64, b: &BandMatrix) -> BandMatrix {
        let rows = self.rows.iter().zip(&b.rows);
        BandMatrix {
            rows: rows
                .map(|(x, y)| std::array::from_fn(|d| x[d] + f * y[d]))
                .collect(),
        }
    }

    /// `y = a x` for one vector.
    fn mul_into(&self, x: &[f64], y: &mut [f64]) {
        let n = self.rows.len();
        for i in 0..n {
            let r = &self.rows[i];
            let mut s = 0.0;
            if i >= BAND && i + BAND < n {
                let xi = &x[i - BAND..=i + BAND];
                for d in 0..=2 * BAND {
                    s += r[d] * xi[d];
                }
            } else {
                for d in 0..=2 * BAND {
                    let j = (i + d).wrapping_sub(BAND);
                    if j < n {
                        s += r[d] * x[j];
                    }
                }
            }
            y[i] = s;
        }
    }

    /// `a x`, column by column.
    fn mul(&self, x: &DMatrix<f64>) -> DMatrix<f64> {
        let n = self.rows.len();
        let mut y = DMatrix::zeros(n, x.ncols());
        for (xc, yc) in x
            .as_slice()
            .chunks_exact(n)
            .zip(y.as_mut_slice().chunks_exact_mut(n))
        {
            self.mul_into(xc, yc);
        }
        y
    }

    /// `a x` for one vector.
    fn mul_vector(&self, x: &DVector<f64>) -> DVector<f64> {
        let mut y = DVector::zeros(x.len());
        self.mul_into(x.as_slice(), y.as_mut_slice());
        y
    }
}

/// The reference solver: Cholesky `M = L L^T` and the dense symmetric eigenproblem of
/// `L^-1 K L^-T` (all `2 n_nodes` eigenpairs, of which the lowest `p` are kept).
fn dense_eigenpairs(
    k: &DMatrix<f64>,
    m: &DMatrix<f64>,
    p: usize,
) -> Result<Eigenpairs, StructureError> {
    let not_pd = || StructureError::MassNotPositiveDefinite;
    let chol = m.clone().cholesky().ok_or_else(not_pd)?;
    let l = chol.l();
    let y = l.solve_lower_triangular(k).ok_or_else(not_pd)?; // L^-1 K
    let c = l
        .solve_lower_triangular(&y.transpose())
        .ok_or_else(not_pd)?; // L^-1 K L^-T
    let eig = SymmetricEigen::new((&c + c.transpose()) * 0.5);
    let mut order: Vec<usize> = (0..m.nrows()).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let vectors = order[..p]
        .iter()
        .map(|&col| l.tr_solve_lower_triangular(&eig.eigenvectors.column(col).into_owned()))
        .collect::<Option<Vec<_>>>()
        .ok_or_else(not_pd)?; // L^-T z
    Ok(Eigenpairs {
        values: order[..p].iter().map(|&j| eig.eigenvalues[j]).collect(),
        vectors,
        largest: eig.eigenvalues[*order.last().expect("ndof > 0")],
    })
}

/// The largest eigenvalue of `K phi = lambda M phi` by power iteration on `M^-1 K` (the
/// Rayleigh quotient, from below); `None` if `M` is not positive definite.
fn largest_eigenvalue(kb: &BandMatrix, mb: &BandMatrix) -> Option<f64> {
    let mc = BandCholesky::new(mb)?;
    let n = kb.rows.len();
    let mut x = DMatrix::from_fn(n, 1, |i, _| if (i / 2) % 2 == 0 { 1.0 } else { -1.0 });
    let mut lambda = 0.0;
    for _ in 0..POWER_ITERATIONS {
        let mut y = kb.mul(&x);
        lambda = x.dot(&y) / x.dot(&mb.mul(&x));
        mc.solve_in_place(&mut y);
        let norm = y.norm();
        x = y / norm;
    }
    Some(lambda)
}

/// Smooth start vectors at the nodes `node_s`: rigid translation and rotation, then
/// `cos(j pi s / L)` (deflection and slope) for j = 2, 3, ...
fn start_vectors(node_s: &[f64], q: usize) -> DMatrix<f64> {
    let len = node_s[node_s.len() - 1];
    DMatrix::from_fn(2 * node_s.len(), q, |i, c| {
        let (s, slope) = (node_s[i / 2], i % 2 == 1);
        match (c, slope) {
            (0, false) => 1.0,
            (0, true) => 0.0,
            (1, false) => s,
            (1, true) => 1.0,
            _ => {
                let w = c as f64 * std::f64::consts::PI / len;
                if slope {
                    -w * (w * s).sin()
                } else {
                    (w * s).cos()
                }
            }
        }
    })
}

/// The lowest `p` eigenpairs by subspace iteration with shift-invert on the band matrices
/// (Bathe): `q = min(2p, p + 8)` vectors, `Y = (K + sigma M)^-1 M X`, then Rayleigh-Ritz on
/// `Y^T K Y` and `Y^T M Y`, until every elastic Ritz vector moves by less than
/// [`SUBSPACE_TOL`] (relative) or settles on its round-off floor. `None` when the problem is too small for it to pay, or it
/// does not converge (then the dense solver answers).
fn subspace_eigenpairs(
    k: &DMatrix<f64>,
    m: &DMatrix<f64>,
    node_s: &[f64],
    p: usize,
) -> Option<Eigenpairs> {
    let n = k.nrows();
    let q = (2 * p).min(p + 8);
    if 3 * q > n {
        return None;
    }
    let (kb, mb) = (BandMatrix::new(k), BandMatrix::new(m));
    let mut x = start_vectors(node_s, q);
    // shift: a tenth of the Rayleigh quotient of the smoothest non-rigid start vector
    let x2 = x.columns(2, 1).into_owned();
    let sigma = 0.1 * x2.dot(&kb.mul(&x2)) / x2.dot(&mb.mul(&x2));
    let shifted = BandCholesky::new(&kb.plus(sigma, &mb))?;
    let mut previous: Option<DMatrix<f64>> = None;
    let mut last_change = f64::INFINITY;
    for _ in 0..MAX_SUBSPACE_ITERATIONS {
        let mut y = mb.mul(&x);
        shifted.solve_in_place(&mut y);
        let kr = y.transpose() * kb.mul(&y);
        let mr = y.transpose() * mb.mul(&y);
        let l = mr.cholesky()?.l();
        let c = l.solve_lower_triangular(&l.solve_lower_triangular(&kr)?.transpose())?;
        let eig = SymmetricEigen::new((&c + c.transpose()) * 0.5);
        let mut order: Vec<usize> = (0..q).collect();
        order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
        let z = l.tr_solve_lower_triangular(&eig.eigenvectors.select_columns(&order))?;
        x = y * z;
        let values: Vec<f64> = order.iter().map(|&j| eig.eigenvalues[j]).collect();
        let change = previous.as_ref().map_or(f64::INFINITY, |old| {
            (2..p)
                .map(|j| {
                    let (a, b) = (x.column(j), old.column(j));
                    (a - b).norm().min((a + b).norm()) / a.norm()
                })
                .fold(0.0, f64::max)
        });
        // converged, or settled on the round-off floor (no longer halving)
        if change < SUBSPACE_TOL || (change < SUBSPACE_FLOOR && change > 0.5 * last_change) {
            return Some(Eigenpairs {
                values: values[..p].to_vec(),
                vectors: (0..p).map(|j| x.column(j).into_owned()).collect(),
                largest: largest_eigenvalue(&kb, &mb)?,
            });
        }
        previous = Some(x.clone());
        last_change = change;
    }
    None
}

/// Computes the `n_modes` lowest elastic free-free modes of `beam`.
///
/// Solves `K phi = omega^2 M phi` for the lowest `n_modes + 2` eigenpairs by subspace
/// iteration with shift-invert on the band matrices (the dense symmetric eigenproblem of
/// `L^-1 K L^-T`, `M = L L^T`, answers for beams too small for it, or if it did not
/// converge); drops the two rigid-body modes after checking that both have
/// `|omega^2| <= max(1e-6 omega_1^2, 16 eps omega_max^2)` (the latter is the dense solver's
/// round-off, which dominates beyond a few hundred elements) and that
/// `omega_1^2 >= 100 max(...)`; otherwise [`StructureError::RigidModesNotSeparated`].
pub fn free_free_modes(beam: &Beam, n_modes: usize) -> Result<FreeFreeModes, StructureError> {
    beam.validate()?;
    let (k, m) = assemble(beam);
    let ndof = m.nrows();
    if n_modes > ndof - 2 {
        return Err(StructureError::TooManyModes {
            requested: n_modes,
            available: ndof - 2,
        });
    }
    let eig = match subspace_eigenpairs(&k, &m, &beam.node_s, n_modes + 2) {
        Some(e) => e,
        None => dense_eigenpairs(&k, &m, n_modes + 2)?,
    };
    modes_from_eigenpairs(beam, &m, eig)
}

/// [`free_free_modes`] by the dense reference solver alone: the oracle of the tests.
#[cfg(test)]
pub(crate) fn free_free_modes_dense(
    beam: &Beam,
    n_modes: usize,
) -> Result<FreeFreeModes, StructureError> {
    beam.validate()?;
    let (k, m) = assemble(beam);
    let eig = dense_eigenpairs(&k, &m, n_modes + 2)?;
    modes_from_eigenpairs(beam, &m, eig)
}

/// The Rayleigh quotients `phi^T K phi / phi^T M phi` (rad^2/s^2) of the mode vectors of
/// `modes` on `beam`'s matrices: each eigenvalue to the square of its vector's error.
#[cfg(test)]
pub(crate) fn rayleigh_quotients(beam: &Beam, modes: &FreeFreeModes) -> Vec<f64> {
    let (k, m) = assemble(beam);
    let quotient = |v: &DVector<f64>| v.dot(&(&k * v)) / v.dot(&(&m * v));
    modes.vectors.iter().map(quotient).collect()
}

/// The largest eigenvalue of `beam` (rad^2/s^2) by the power iteration and by the dense
/// solver: (estimate, exact).
#[cfg(test)]
pub(crate) fn largest_eigenvalue_both(beam: &Beam) -> (f64, f64) {
    let (k, m) = assemble(beam);
    let estimate = largest_eigenvalue(&BandMatrix::new(&k), &BandMatrix::new(&m)).unwrap();
    (estimate, dense_eigenpairs(&k, &m, 2).unwrap().largest)
}

/// Checks the rigid-body eigenvalues, purges round-off rigid content from the elastic
/// vectors and normalises each to a unit nose deflection.
fn modes_from_eigenpairs(
    beam: &Beam,
    m: &DMatrix<f64>,
    eig: Eigenpairs,
) -> Result<FreeFreeModes, StructureError> {
    let first_elastic = eig.values[2];
    if first_elastic.is_nan() || first_elastic <= 0.0 {
        return Err(StructureError::NoPositiveElasticFrequency {
            omega_sq: first_elastic,
        });
    }
    // Rigid eigenvalues must vanish relative to omega_1^2 or to the solver's round-off, and
    // omega_1^2 must stand well above that round-off.
    let noise = 16.0 * f64::EPSILON * eig.largest;
    let tol = (RIGID_TOL * first_elastic).max(noise);
    let rigid = [eig.values[0], eig.values[1]];
    if rigid.iter().any(|r| r.abs() > tol) || first_elastic < 100.0 * tol {
        return Err(StructureError::RigidModesNotSeparated {
            rigid,
            first_elastic,
            noise,
        });
    }
    // M-orthonormal rigid basis (Gram-Schmidt), to purge round-off rigid content.
    let mb = BandMatrix::new(m);
    let m_norm = |v: &DVector<f64>| v.dot(&mb.mul_vector(v)).sqrt();
    let [t, r] = rigid_vectors(&beam.node_s, 0.0);
    let e1 = &t / m_norm(&t);
    let r = &r - &e1 * e1.dot(&mb.mul_vector(&r));
    let e2 = &r / m_norm(&r);

    let n_nodes = beam.node_s.len();
    let n_modes = eig.values.len() - 2;
    let mut modes = FreeFreeModes {
        node_s: beam.node_s.clone(),
        omega: Vec::with_capacity(n_modes),
        generalized_mass: Vec::with_capacity(n_modes),
        vectors: Vec::with_capacity(n_modes),
    };
    for (mut phi, &lambda) in eig.vectors.into_iter().zip(&eig.values).skip(2) {
        for e in [&e1, &e2] {
            let proj = e.dot(&mb.mul_vector(&phi));
            phi.axpy(-proj, e, 1.0);
        }
        let tip = phi[2 * (n_nodes - 1)];
        let peak = (0..n_nodes)
            .map(|i| phi[2 * i])
            .max_by(|a, b| a.abs().total_cmp(&b.abs()))
            .unwrap_or(1.0);
        let scale = if tip.abs() >= 1e-8 * peak.abs() {
            tip
        } else {
            peak
        };
        phi /= scale;
        modes.generalized_mass.push(phi.dot(&mb.mul_vector(&phi)));
        modes.omega.push(lambda.sqrt());
        modes.vectors.push(phi);
    }
    Ok(modes)
}

impl FreeFreeModes {
    /// Number of elastic modes held.
    pub fn len(&self) -> usize {
        self.omega.len()
    }

    /// True if no elastic mode is held.
    pub fn is_empty(&self) -> bool {
        self.omega.is_empty()
    }

    /// Natural frequency `omega_i` (rad/s) of elastic mode `i`.
    pub fn frequency_rad_s(&self, i: usize) -> f64 {
        self.omega[i]
    }

    /// Generalised mass `M_i = phi_i^T M phi_i` (kg) with the FE mass matrix, for the
    /// normalisation `phi_i(L) = 1`.
    pub fn generalized_mass(&self, i: usize) -> f64 {
        self.generalized_mass[i]
    }

    /// Mode shape `phi_i(s)` (m per m of nose deflection); `s` (m) is clamped to `[0, L]`.
    pub fn shape(&self, i: usize, s: f64) -> f64 {
        self.eval(i, s, 0)
    }

    /// Mode slope `phi_i'(s)` (1/m); `s` (m) is clamped to `[0, L]`.
    pub fn slope(&self, i: usize, s: f64) -> f64 {
        self.eval(i, s, 1)
    }

    /// Mode curvature `phi_i''(s)` (1/m^2), linear within each element; `s` (m) is
    /// clamped to `[0, L]`. At a node the value of the element above it is returned.
    pub fn curvature(&self, i: usize, s: f64) -> f64 {
        self.eval(i, s, 2)
    }

    /// Node stations `s_j` (m) of the discretisation.
    pub fn node_s(&self) -> &[f64] {
        &self.node_s
    }

    /// Nodal DOF vector of mode `i`: `[u_0 (m), u'_0 (rad), u_1, u'_1, ...]` per unit nose deflection.
    pub fn nodal_vector(&self, i: usize) -> &[f64] {
        self.vectors[i].as_slice()
    }

    fn eval(&self, i: usize, s: f64, derivative: usize) -> f64 {
        let (e, xi) = locate(&self.node_s, s);
        let basis = hermite(xi, self.node_s[e + 1] - self.node_s[e])[derivative];
        (0..4).map(|a| basis[a] * self.vectors[i][2 * e + a]).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // Roots of cos(x) cosh(x) = 1 (free-free beam), to 9 digits.
    const BETA_L: [f64; 3] = [4.730_040_745, 7.853_204_624, 10.995_607_838];
    const L: f64 = 10.0;
    const MPL: f64 = 3.0;
    const EI: f64 = 2.0e5;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    fn uniform_modes(n_el: usize) -> FreeFreeModes {
        free_free_modes(&Beam::uniform(L, MPL, EI, n_el), 3).unwrap()
    }

    /// Analytic free-free mode `(phi, phi'')` at `x`, normalised so that `phi(L) = 1`.
    fn analytic(beta_l: f64, x: f64) -> (f64, f64) {
        let b = beta_l / L;
        let raw = |x: f64| {
            let sigma = (beta_l.cosh() - beta_l.cos()) / (beta_l.sinh() - beta_l.sin());
            let (bx_ch, bx_c, bx_sh, bx_s) =
                ((b * x).cosh(), (b * x).cos(), (b * x).sinh(), (b * x).sin());
            (
                bx_ch + bx_c - sigma * (bx_sh + bx_s),
                b * b * (bx_ch - bx_c - sigma * (bx_sh - bx_s)),
            )
        };
        let tip = raw(L).0;
        let (p, c) = raw(x);
        (p / tip, c / tip)
    }

    #[test]
    fn uniform_frequencies_match_analytic() {
        let modes = uniform_modes(40);
        let w1 = modes.frequency_rad_s(0);
        for (i, bl) in BETA_L.iter().enumerate() {
            let w = modes.frequency_rad_s(i);
            let bl_fe = (w * (MPL * L.powi(4) / EI).sqrt()).sqrt();
            println!(
                "beta{} L = {bl_fe:.6} (error {:.2e} %)",
                i + 1,
                100.0 * rel(bl_fe, *bl)
            );
            assert!(rel(bl_fe, *bl) < 5e-3);
        }
        for (i, ratio) in [(1, 2.7565), (2, 5.4039)] {
            let r = modes.frequency_rad_s(i) / w1;
            println!(
                "omega{}/omega1 = {r:.5} (error {:.2e} %)",
                i + 1,
                100.0 * rel(r, ratio)
            );
            assert!(rel(r, ratio) < 5e-3);
        }
        // Shape and curvature against the analytic mode functions.
        for (i, &bl) in BETA_L.iter().enumerate() {
            let kmax = (0..=200)
                .map(|j| analytic(bl, L * j as f64 / 200.0).1.abs())
                .fold(0.0, f64::max);
            let (mut es, mut ec) = (0.0_f64, 0.0_f64);
            for j in 0..=200 {
                let s = L * j as f64 / 200.0;
                let (p, c) = analytic(bl, s);
                es = es.max((modes.shape(i, s) - p).abs());
                ec = ec.max((modes.curvature(i, s) - c).abs() / kmax);
            }
            println!(
                "mode {}: max |phi - phi_exact| = {es:.2e}, max curvature error / max = {ec:.2e}",
                i + 1
            );
            assert!(es < 1e-3 && ec < 0.03);
        }
    }

    #[test]
    fn mode1_nodes_at_analytic_stations() {
        let modes = uniform_modes(40);
        let f = |s: f64| modes.shape(0, s);
        let mut roots = Vec::new();
        let n = 1000;
        for j in 0..n {
            let (mut a, mut b) = (L * j as f64 / n as f64, L * (j + 1) as f64 / n as f64);
            if f(a).signum() == f(b).signum() {
                continue;
            }
            for _ in 0..60 {
                let mid = 0.5 * (a + b);
                if f(mid).signum() == f(a).signum() {
                    a = mid
                } else {
                    b = mid
                }
            }
            roots.push(0.5 * (a + b) / L);
        }
        println!("mode 1 nodes at s/L = {roots:?}");
        assert_eq!(roots.len(), 2);
        // Exact: s/L = 0.224160 and 0.775840.
        for (r, exact) in roots.iter().zip([0.224_160, 0.775_840]) {
            assert!((r - exact).abs() < 5e-3);
        }
    }

    #[test]
    fn orthogonality_to_rigid_and_between_modes() {
        let mut beam = Beam::uniform(L, MPL, EI, 40);
        beam.point_masses = vec![PointMass::new(3.3, 20.0, 4.0), PointMass::new(L, 5.0, 0.0)];
        let modes = free_free_modes(&beam, 4).unwrap();
        let (_, m) = assemble(&beam);
        let mi = |v: &DVector<f64>, w: &DVector<f64>| v.dot(&(&m * w));
        let phis: Vec<DVector<f64>> = (0..4)
            .map(|i| DVector::from_column_slice(modes.nodal_vector(i)))
            .collect();
        let mut worst = 0.0_f64;
        // Relative measure: |r^T M phi| / sqrt((r^T M r)(phi^T M phi)), an M-cosine.
        for pivot in [0.0, 4.2, L, -7.0] {
            for r in rigid_vectors(&beam.node_s, pivot) {
                for phi in &phis {
                    worst = worst.max(mi(&r, phi).abs() / (mi(&r, &r) * mi(phi, phi)).sqrt());
                }
            }
        }
        for i in 0..4 {
            for j in 0..i {
                let c = mi(&phis[i], &phis[j]).abs();
                worst =
                    worst.max(c / (modes.generalized_mass(i) * modes.generalized_mass(j)).sqrt());
            }
            assert!(rel(mi(&phis[i], &phis[i]), modes.generalized_mass(i)) < 1e-12);
            assert!((modes.shape(i, L) - 1.0).abs() < 1e-12);
        }
        println!("worst M-cosine (rigid and inter-modal) = {worst:.2e}");
        assert!(worst < 1e-9);
    }

    #[test]
    fn generalized_mass_of_uniform_mode1() {
        // Analytic: integral of phi^2 = L with phi(L) = 2, so M_1 = m L / 4 at phi(L) = 1.
        let modes = uniform_modes(40);
        let exact = MPL * L / 4.0;
        let e = rel(modes.generalized_mass(0), exact);
        println!(
            "M_1 = {} kg vs {exact} kg (error {:.2e} %)",
            modes.generalized_mass(0),
            100.0 * e
        );
        assert!(e < 5e-3);
    }

    #[test]
    fn three_masses_on_nearly_massless_beam() {
        // Massless free-free beam, masses m at both ends and M at mid-span: the symmetric
        // mode is a spring k = 48 EI / L^3 (simply-supported, central load) between M and
        // the pair 2m, so omega^2 = k (1 / M + 1 / (2 m)). Odd element count puts M mid-element.
        let (m_end, m_mid) = (50.0, 80.0);
        let mut beam = Beam::uniform(L, 1e-3 * (2.0 * m_end + m_mid) / L, EI, 21);
        beam.point_masses = [(0.0, m_end), (L / 2.0, m_mid), (L, m_end)]
            .map(|(s, mass)| PointMass::new(s, mass, 0.0))
            .to_vec();
        let modes = free_free_modes(&beam, 1).unwrap();
        let exact = (48.0 * EI / L.powi(3) * (1.0 / m_mid + 0.5 / m_end)).sqrt();
        let e = rel(modes.frequency_rad_s(0), exact);
        println!(
            "three-mass omega = {} vs {exact} rad/s (error {:.2e} %)",
            modes.frequency_rad_s(0),
            100.0 * e
        );
        assert!(e < 5e-3);
    }

    #[test]
    fn point_mass_assembly_is_exact_for_rigid_motion() {
        // Consistent mass integrates rigid motions exactly: r^T M r = total mass, and the
        // rotation about s = 0 gives int(rho A s^2) + sum(m s^2 + J), wherever the masses sit.
        let mut beam = Beam::uniform(L, MPL, EI, 7);
        beam.point_masses = vec![
            PointMass::new(1.234, 10.0, 2.5),
            PointMass::new(8.0, 3.0, 7.0),
        ];
        let (_, m) = assemble(&beam);
        let [t, r] = rigid_vectors(&beam.node_s, 0.0);
        let pitch = MPL * L.powi(3) / 3.0 + 10.0 * 1.234_f64.powi(2) + 2.5 + 3.0 * 64.0 + 7.0;
        assert!(rel(t.dot(&(&m * &t)), beam.total_mass()) < 1e-13);
        assert!(rel(r.dot(&(&m * &r)), pitch) < 1e-13);
        let first_moment = MPL * L * L / 2.0 + 10.0 * 1.234 + 3.0 * 8.0;
        assert!(rel(t.dot(&(&m * &r)), first_moment) < 1e-13);
    }

    #[test]
    fn free_end_moment_and_slope() {
        let modes = uniform_modes(40);
        for i in 0..3 {
            let kmax = (0..=400)
                .map(|j| modes.curvature(i, L * j as f64 / 400.0).abs())
                .fold(0.0, f64::max);
            let ends = modes
                .curvature(i, 0.0)
                .abs()
                .max(modes.curvature(i, L).abs());
            println!(
                "mode {}: |EI phi''| at ends / max = {:.2e}",
                i + 1,
                ends / kmax
            );
            assert!(ends / kmax < 0.03);
            let h = 1e-5;
            for s in [0.01, 1.37, 5.0, 7.77, 9.99] {
                let fd = (modes.shape(i, s + h) - modes.shape(i, s - h)) / (2.0 * h);
                assert!((modes.slope(i, s) - fd).abs() < 1e-7 * (1.0 + fd.abs()));
            }
        }
    }

    #[test]
    fn converges_with_mesh() {
        let (w20, w80) = (
            uniform_modes(20).frequency_rad_s(0),
            uniform_modes(80).frequency_rad_s(0),
        );
        println!(
            "omega1: 20 el {w20}, 80 el {w80} (diff {:.2e} %)",
            100.0 * rel(w20, w80)
        );
        assert!(rel(w20, w80) < 1e-3);
    }

    #[test]
    fn input_errors() {
        use StructureError as E;
        const fn pm(s: f64, mass: f64, j: f64) -> PointMass {
            PointMass::new(s, mass, j)
        }
        const INF: f64 = f64::INFINITY;
        type Case = (fn(&mut Beam), usize, StructureError);
        #[rustfmt::skip]
        let cases: [Case; 12] = [
            (|b| b.node_s.truncate(2), 1, E::TooFewElements { n_elements: 1 }),
            (|b| b.ei.truncate(3), 1, E::LengthMismatch { quantity: "ei", expected: 4, actual: 3 }),
            (|b| b.mass_per_length.push(1.0), 1,
                E::LengthMismatch { quantity: "mass_per_length", expected: 4, actual: 5 }),
            (|b| b.node_s[0] = 0.5, 1, E::FirstStationNotZero { value: 0.5 }),
            (|b| b.node_s[2] = 2.5, 1,
                E::NonIncreasingStation { index: 2, value: 2.5, previous: 2.5 }),
            (|b| b.node_s[4] = INF, 1,
                E::NonIncreasingStation { index: 4, value: INF, previous: 7.5 }),
            (|b| b.ei[3] = 0.0, 1, E::InvalidElementProperty { quantity: "ei", index: 3, value: 0.0 }),
            (|b| b.mass_per_length[1] = -INF, 1,
                E::InvalidElementProperty { quantity: "mass_per_length", index: 1, value: -INF }),
            (|b| b.point_masses = vec![pm(1.0, 1.0, 0.0), pm(10.1, 1.0, 0.0)], 1,
                E::PointMassOutOfRange { index: 1, s: 10.1, length: L }),
            (|b| b.point_masses.push(pm(1.0, -1.0, 0.0)), 1,
                E::InvalidPointMass { index: 0, quantity: "mass", value: -1.0 }),
            (|b| b.point_masses.push(pm(1.0, 1.0, -2.0)), 1,
                E::InvalidPointMass { index: 0, quantity: "rotary_inertia", value: -2.0 }),
            (|_| {}, 9, E::TooManyModes { requested: 9, available: 8 }),
        ];
        for (mutate, n, expected) in cases {
            let mut beam = Beam::uniform(L, MPL, EI, 4);
            mutate(&mut beam);
            assert_eq!(free_free_modes(&beam, n).unwrap_err(), expected);
        }
        let mut beam = Beam::uniform(L, MPL, EI, 4);
        assert_eq!(free_free_modes(&beam, 8).unwrap().len(), 8);
        // A near-hinge (EI 1e-12 of the rest) gives a third near-zero eigenvalue.
        beam.ei[2] *= 1e-12;
        let err = free_free_modes(&beam, 1).unwrap_err();
        assert!(matches!(err, E::RigidModesNotSeparated { .. }), "{err}");
        beam.ei[2] = f64::NAN;
        let msg = free_free_modes(&beam, 1).unwrap_err().to_string();
        assert_eq!(msg, "ei[2] = NaN must be finite and > 0");
    }
}
