//! Adaptive Runge-Kutta integration: the Dormand-Prince 5(4) embedded pair (fifth-order
//! solution, fourth-order error estimate, first-same-as-last), f64 throughout, with
//! relative and absolute tolerances, minimum and maximum steps. Generic over any
//! [`OdeSystem`]; nothing here knows about launch vehicles.
//!
//! [`Integrator::advance_to`] integrates exactly to a requested time (the last step is
//! shortened to land on it), so output at a fixed sample rate needs no interpolation.

/// A system of first-order ordinary differential equations x' = f(t, x).
pub trait OdeSystem {
    /// Length of the state vector.
    fn dimension(&self) -> usize;
    /// Writes f(t, x) into `dx`.
    fn derivative(&self, t: f64, x: &[f64], dx: &mut [f64]);
}

/// Step-size control settings.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Tolerances {
    /// Relative tolerance.
    pub relative: f64,
    /// Absolute tolerance of each component (same units as the component).
    pub absolute: Vec<f64>,
    /// Smallest step allowed (s); needing a smaller one is an error.
    pub min_step_s: f64,
    /// Largest step allowed (s).
    pub max_step_s: f64,
}

/// Why integration stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IntegrationError {
    /// The error estimate could not be met with the minimum step.
    #[error("the step size fell below the minimum {min_step_s:e} s at t = {time_s:.4} s (state component {component} changing too fast)")]
    StepTooSmall {
        /// Time (s).
        time_s: f64,
        /// Minimum step (s).
        min_step_s: f64,
        /// The component with the largest error.
        component: usize,
    },
    /// A state component became NaN or infinite.
    #[error("state component {component} became non-finite at t = {time_s:.4} s")]
    NonFinite {
        /// Time (s).
        time_s: f64,
        /// The component.
        component: usize,
    },
}

/// Counters of the work done.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct IntegrationStats {
    /// Accepted steps.
    pub accepted_steps: usize,
    /// Rejected steps.
    pub rejected_steps: usize,
    /// Derivative evaluations.
    pub evaluations: usize,
}

// Dormand-Prince coefficients (Hairer, Norsett & Wanner, Solving ODEs I, table 5.2).
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// Fifth-order minus fourth-order weights: the error estimate.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Exponent of the previous error in the PI step-size controller.
const PI_BETA: f64 = 0.04;

/// Dense-output weights of the Dormand-Prince pair (Hairer's DOPRI5, CONTD5): a
/// fourth-order continuous extension over each accepted step.
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// A Dormand-Prince integrator with its work buffers and current step size.
#[derive(Debug, Clone)]
pub struct Integrator {
    tol: Tolerances,
    k: [Vec<f64>; 7],
    tmp: Vec<f64>,
    next: Vec<f64>,
    step: f64,
    fsal_valid: bool,
    /// Dense-output coefficients of the last accepted step, and its start and length.
    rcont: [Vec<f64>; 5],
    last_step: (f64, f64),
    err_old: f64,
    /// Components measured together with a partner in the error norm
    /// ([`Integrator::with_pairs`]): for each component, its partner's index, and whether it
    /// is the second of its pair (counted with the first). Empty: every component alone.
    pairs: Vec<(Option<usize>, bool)>,
    /// A third component measured with a pair ([`Integrator::with_third`]): the pair's first
    /// component and the third's index.
    third: Option<(usize, usize)>,
    /// The groups the error norm measures together, in the components' order, with their
    /// work buffers; None without pairs.
    groups: Option<Box<Groups>>,
    /// Work counters.
    pub stats: IntegrationStats,
}

impl Integrator {
    /// An integrator for systems of dimension `dim` with tolerances `tol` and first step `h0`.
    pub fn new(dim: usize, tol: Tolerances, h0: f64) -> Integrator {
        assert_eq!(
            tol.absolute.len(),
            dim,
            "one absolute tolerance per component"
        );
        let z = vec![0.0; dim];
        let step = h0.clamp(tol.min_step_s, tol.max_step_s);
        Integrator {
            tol,
            k: std::array::from_fn(|_| z.clone()),
            tmp: z.clone(),
            next: z.clone(),
            step,
            fsal_valid: false,
            rcont: std::array::from_fn(|_| z.clone()),
            last_step: (0.0, 0.0),
            err_old: 1e-4,
            pairs: Vec::new(),
            third: None,
            groups: None,
            stats: IntegrationStats::default(),
        }
    }

    /// The integrator with the components of each pair (i, j) of `pairs` measured as one
    /// vector in the error norm: the pair's error |(e_i, e_j)| against the tolerance
    /// atol_i + rtol max(|(x_i, x_j)|, |(x_i, x_j)| after the step), the RMS taken over the
    /// components less the pairs. So a state whose second components are zero has the norm
    /// of the state without them (the two-plane flight with no crosswind takes the steps of
    /// the pitch-plane flight), and the norm is the same whichever component of a pair
    /// carries the motion (a crosswind in yaw takes the steps of a tailwind in pitch).
    pub fn with_pairs(mut self, pairs: &[(usize, usize)]) -> Integrator {
        let n = self.tmp.len();
        self.pairs = vec![(None, false); if pairs.is_empty() { 0 } else { n }];
        for &(i, j) in pairs {
            assert!(i < n && j < n && i != j, "a pair of two components");
            self.pairs[i] = (Some(j), false);
            self.pairs[j] = (Some(i), true);
        }
        self.groups = Groups::new(&self.pairs, self.third, &self.tol.absolute);
        self
    }

    /// The integrator with the component `k` measured as a third component of the pair
    /// whose first component is `first` ([`Integrator::with_pairs`], which must come first):
    /// the group's error |(e_i, e_j, e_k)| against its size |(x_i, x_j, x_k)|, counted once.
    /// A third component that stays zero leaves the norm of the pair (the body's roll in a
    /// flight in both planes with no crosswind).
    pub fn with_third(mut self, first: usize, k: usize) -> Integrator {
        let n = self.tmp.len();
        assert!(
            first < n && k < n && self.pairs.get(first).is_some_and(|p| p.0.is_some() && !p.1),
            "a pair's first component and a third"
        );
        self.pairs[k] = (None, true);
        self.third = Some((first, k));
        self.groups = Groups::new(&self.pairs, self.third, &self.tol.absolute);
        self
    }

    /// Forgets the stored derivative: call after changing the state or the system between
    /// calls to [`Integrator::advance_to`].
    pub fn reset(&mut self) {
        self.fsal_valid = false;
    }

    /// The dimension of the state vector.
    pub fn dimension(&self) -> usize {
        self.tmp.len()
    }

    /// The step size the next step will try (s).
    pub fn step_size(&self) -> f64 {
        self.step
    }

    /// Integrates `x` from `*t` to `t_end` in adaptive steps, landing exactly on `t_end`.
    pub fn advance_to<S: OdeSystem>(
        &mut self,
        sys: &S,
        t: &mut f64,
        x: &mut [f64],
        t_end: f64,
    ) -> Result<(), IntegrationError> {
        self.advance(sys, t, x, t_end, false)
    }

    /// Takes one accepted adaptive step from `*t`, not beyond `t_limit` (rejected tries are
    /// repeated with smaller steps); afterwards [`Integrator::interpolate`] gives the state
    /// anywhere inside the step.
    pub fn step<S: OdeSystem>(
        &mut self,
        sys: &S,
        t: &mut f64,
        x: &mut [f64],
        t_limit: f64,
    ) -> Result<(), IntegrationError> {
        self.advance(sys, t, x, t_limit, true)
    }

    /// The state at time `t` inside the last accepted step, by the fourth-order continuous
    /// extension of the Dormand-Prince pair, written into `out`.
    pub fn interpolate(&self, t: f64, out: &mut [f64]) {
        let (t0, h) = self.last_step;
        let th = if h > 0.0 {
            ((t - t0) / h).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let th1 = 1.0 - th;
        let r = &self.rcont;
        for i in 0..out.len() {
            out[i] = r[0][i] + th * (r[1][i] + th1 * (r[2][i] + th * (r[3][i] + th1 * r[4][i])));
        }
    }

    /// Advances `x` from `*t` toward `t_end` in accepted adaptive steps (only one with
    /// `dense_single_step`), landing exactly on `t_end`.
    fn advance<S: OdeSystem>(
        &mut self,
        sys: &S,
        t: &mut f64,
        x: &mut [f64],
        t_end: f64,
        dense_single_step: bool,
    ) -> Result<(), IntegrationError> {
        while *t < t_end {
            if !self.fsal_valid {
                sys.derivative(*t, x, &mut self.k[0]);
                self.stats.evaluations += 1;
                self.fsal_valid = true;
            }
            let remaining = t_end - *t;
            let last = self.step >= remaining * (1.0 - 1e-12);
            let h = if last { remaining } else { self.step };
            self.stages(sys, *t, x, h);
            let (err, worst) = self.error_norm(*t, x, h)?;
            // PI step-size control with Lund stabilization (Hairer & Wanner, DOPRI5:
            // beta = 0.04): it damps the step-size oscillation at the stability boundary
            // that a plain controller shows on the stiff bending and actuator modes.
            let err11 = err.max(1e-10).powf(0.2 - 0.75 * PI_BETA);
            let factor = if err <= 1.0 {
                (0.9 / (err11 / self.err_old.powf(PI_BETA))).clamp(0.2, 10.0)
            } else {
                (0.9 / err11).clamp(0.2, 1.0)
            };
            if err <= 1.0 {
                // dense output of this step (before k[0] is replaced by the FSAL value)
                self.store_dense_output(x, h);
                self.last_step = (*t, h);
                *t = if last { t_end } else { *t + h };
                x.copy_from_slice(&self.next);
                self.k.swap(0, 6); // first same as last
                self.err_old = err.max(1e-4);
                self.stats.accepted_steps += 1;
                if !last || factor < 1.0 {
                    self.step = (h * factor).clamp(self.tol.min_step_s, self.tol.max_step_s);
                }
                if dense_single_step {
                    return Ok(());
                }
            } else {
                self.stats.rejected_steps += 1;
                if h <= self.tol.min_step_s * (1.0 + 1e-9) {
                    return Err(IntegrationError::StepTooSmall {
                        time_s: *t,
                        min_step_s: self.tol.min_step_s,
                        component: worst,
                    });
                }
                self.step = (h * factor.min(1.0)).max(self.tol.min_step_s);
            }
        }
        Ok(())
    }

    /// Evaluates the stages 2 to 7 of a step of size `h` from (`t`, `x`) into `k[1..7]`;
    /// the fifth-order solution (the seventh stage's state) into `next`.
    #[inline]
    fn stages<S: OdeSystem>(&mut self, sys: &S, t: f64, x: &[f64], h: f64) {
        let n = x.len();
        for s in 1..7 {
            // h a_sj once per stage; the sum over j in the same order for every component
            let mut ha = [0.0; 6];
            for (j, a) in A[s].iter().enumerate().take(s) {
                ha[j] = h * a;
            }
            let (k, out) = (&self.k, &mut self.tmp[..n]);
            match s {
                1 => stage_state::<1>(x, k, &ha, out),
                2 => stage_state::<2>(x, k, &ha, out),
                3 => stage_state::<3>(x, k, &ha, out),
                4 => stage_state::<4>(x, k, &ha, out),
                5 => stage_state::<5>(x, k, &ha, out),
                _ => stage_state::<6>(x, k, &ha, out),
            }
            if s == 6 {
                self.next.copy_from_slice(&self.tmp);
            }
            let (head, tail) = self.k.split_at_mut(s);
            let _ = head;
            sys.derivative(t + C[s] * h, &self.tmp, &mut tail[0]);
            self.stats.evaluations += 1;
        }
    }

    /// The error norm of the step of size `h` from `x` (RMS of the error scaled by the
    /// tolerances) and the component with the largest scaled error; an error at `t` when
    /// the error or the new state is not finite.
    #[inline]
    fn error_norm(&mut self, t: f64, x: &[f64], h: f64) -> Result<(f64, usize), IntegrationError> {
        let n = x.len();
        // every component's error first, into the stages' work state (free until the next
        // step's stages): a vector loop, each error summed in the same order as one at a time
        let k: [&[f64]; 7] = std::array::from_fn(|j| &self.k[j][..n]);
        for (i, out) in self.tmp[..n].iter_mut().enumerate() {
            let mut e = 0.0;
            for j in 0..7 {
                e += E[j] * k[j][i];
            }
            *out = e * h;
        }
        if let Some(mut groups) = self.groups.take() {
            let norm = self.paired_error_norm(t, x, &mut groups);
            self.groups = Some(groups);
            return norm;
        }
        let errors = &self.tmp[..n];
        let mut sum = 0.0;
        let mut worst = (0.0, 0usize);
        for (i, &e) in errors.iter().enumerate() {
            let sc = self.tol.absolute[i] + self.tol.relative * x[i].abs().max(self.next[i].abs());
            let r = e / sc;
            if !r.is_finite() || !self.next[i].is_finite() {
                return Err(IntegrationError::NonFinite {
                    time_s: t,
                    component: i,
                });
            }
            if r.abs() > worst.0 {
                worst = (r.abs(), i);
            }
            sum += r * r;
        }
        Ok(((sum / n as f64).sqrt(), worst.1))
    }

    /// [`Integrator::error_norm`] with the pairs of [`Integrator::with_pairs`] (their groups
    /// `g`, taken out of `self` while their work buffers are written), of the components'
    /// errors in the stages' work state.
    fn paired_error_norm(
        &self,
        t: f64,
        x: &[f64],
        g: &mut Groups,
    ) -> Result<(f64, usize), IntegrationError> {
        let n = x.len();
        let (errors, next, tol) = (&self.tmp[..n], &self.next[..n], &self.tol);
        // every group's scaled error, run by run of components (and partners) next to one
        // another: slices of the state read in place, in loops without branches that the
        // compiler makes vector loops; then the third's group; then the sum in the
        // components' order
        let m = g.members.len();
        let (scale, r) = (&g.absolute[..m], &mut g.r[..m]);
        let relative = tol.relative;
        let norm = super::norm::norm2_both_branches;
        for run in &g.runs {
            let (i, len, at) = (run.first, run.len, run.at);
            let (ea, xa, na) = (&errors[i..i + len], &x[i..i + len], &next[i..i + len]);
            let (scale, r) = (&scale[at..at + len], &mut r[at..at + len]);
            match run.partner {
                Some(j) => {
                    let (eb, xb, nb) = (&errors[j..j + len], &x[j..j + len], &next[j..j + len]);
                    for k in 0..len {
                        let e = norm(ea[k], eb[k]);
                        let size = norm(xa[k], xb[k]);
                        let size_next = norm(na[k], nb[k]);
                        r[k] = e / (scale[k] + relative * size.max(size_next));
                    }
                }
                None => {
                    for k in 0..len {
                        let size = xa[k].abs().max(na[k].abs());
                        r[k] = ea[k].abs() / (scale[k] + relative * size);
                    }
                }
            }
        }
        if let Some((at, (first, j), k3)) = g.third {
            let e = super::norm::norm2(super::norm::norm2(errors[first], errors[j]), errors[k3]);
            let size = super::norm::norm2(super::norm::norm2(x[first], x[j]), x[k3]);
            let size_next = super::norm::norm2(super::norm::norm2(next[first], next[j]), next[k3]);
            r[at] = e / (scale[at] + relative * size.max(size_next));
        }
        let (mut sum, mut worst) = (0.0_f64, (0.0, 0usize));
        for (k, &rk) in r.iter().enumerate() {
            if rk > worst.0 {
                worst = (rk, g.members[k].0);
            }
            sum += rk * rk;
        }
        let finite = |v: &[f64]| v.iter().fold(true, |ok, v| ok & v.is_finite());
        if !(finite(next) && finite(r)) {
            // the first component in order with a non-finite new state or scaled error
            let mut k = 0;
            let component = (0..n)
                .find(|&i| {
                    let bad_error = k < m && g.members[k].0 == i && {
                        k += 1;
                        !r[k - 1].is_finite()
                    };
                    !next[i].is_finite() || bad_error
                })
                .unwrap_or(0);
            return Err(IntegrationError::NonFinite {
                time_s: t,
                component,
            });
        }
        Ok(((sum / m as f64).sqrt(), worst.1))
    }

    /// Stores the coefficients of the continuous extension of the accepted step of size
    /// `h` from `x` (to `next`) in `rcont`.
    #[inline]
    fn store_dense_output(&mut self, x: &[f64], h: f64) {
        let n = x.len();
        // every slice cut to n: a vector loop without bounds checks
        let (next, k): (&[f64], [&[f64]; 7]) =
            (&self.next[..n], std::array::from_fn(|j| &self.k[j][..n]));
        let [r0, r1, r2, r3, r4] = &mut self.rcont;
        let (r0, r1, r2, r3, r4) = (
            &mut r0[..n],
            &mut r1[..n],
            &mut r2[..n],
            &mut r3[..n],
            &mut r4[..n],
        );
        for i in 0..n {
            let ydiff = next[i] - x[i];
            let bspl = h * k[0][i] - ydiff;
            r0[i] = x[i];
            r1[i] = ydiff;
            r2[i] = bspl;
            r3[i] = ydiff - h * k[6][i] - bspl;
            let mut d = 0.0;
            for j in 0..7 {
                d += D[j] * k[j][i];
            }
            r4[i] = h * d;
        }
    }
}

/// The components the paired error norm measures together ([`Integrator::with_pairs`]):
/// each counted component with its partner, in the components' order, and the vector
/// loop's work buffers.
#[derive(Debug, Clone)]
struct Groups {
    /// The first component of each group and its partner (None: a component alone).
    members: Vec<(usize, Option<usize>)>,
    /// The group with the third component ([`Integrator::with_third`]): its place among
    /// the groups, its pair and the third.
    third: Option<(usize, (usize, usize), usize)>,
    /// The members in runs of components next to one another.
    runs: Vec<Run>,
    /// The first components' absolute tolerances.
    absolute: Vec<f64>,
    /// The groups' scaled errors.
    r: Vec<f64>,
}

impl Groups {
    /// The groups of `pairs` ([`Integrator::pairs`]) with the third component `third`;
    /// None without pairs.
    fn new(
        pairs: &[(Option<usize>, bool)],
        third: Option<(usize, usize)>,
        absolute: &[f64],
    ) -> Option<Box<Groups>> {
        if pairs.is_empty() {
            return None;
        }
        let members: Vec<(usize, Option<usize>)> = (pairs.iter().enumerate())
            .filter(|(_, p)| !p.1)
            .map(|(i, p)| (i, p.0))
            .collect();
        let mut runs: Vec<Run> = Vec::new();
        for (at, &(i, j)) in members.iter().enumerate() {
            match runs.last_mut() {
                // the next component, and the next partner (or none again)
                Some(run) if run.first + run.len == i && run.partner.map(|p| p + run.len) == j => {
                    run.len += 1
                }
                _ => runs.push(Run {
                    first: i,
                    partner: j,
                    len: 1,
                    at,
                }),
            }
        }
        Some(Box::new(Groups {
            third: third.and_then(|(first, k)| {
                let at = members.iter().position(|g| g.0 == first)?;
                Some((at, (first, members[at].1?), k))
            }),
            absolute: members.iter().map(|g| absolute[g.0]).collect(),
            r: vec![0.0; members.len()],
            members,
            runs,
        }))
    }
}

/// A run of [`Groups`]' members: `len` components from `first` on, with the partners from
/// `partner` on (None: components alone), the groups `at` on.
#[derive(Debug, Clone, Copy)]
struct Run {
    first: usize,
    partner: Option<usize>,
    len: usize,
    at: usize,
}

/// The state of a stage with `S` earlier stages: `out[i] = x[i] + sum_j ha[j] k[j][i]`, the
/// sum over j in order for every component (the slices cut to one length, so that the
/// compiler makes it a vector loop over the components).
#[inline(always)]
fn stage_state<const S: usize>(x: &[f64], k: &[Vec<f64>; 7], ha: &[f64; 6], out: &mut [f64]) {
    let n = out.len();
    let x = &x[..n];
    let k: [&[f64]; S] = std::array::from_fn(|j| &k[j][..n]);
    for i in 0..n {
        let mut acc = x[i];
        for j in 0..S {
            acc += ha[j] * k[j][i];
        }
        out[i] = acc;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Oscillator(f64);
    impl OdeSystem for Oscillator {
        fn dimension(&self) -> usize {
            2
        }
        fn derivative(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
            dx[0] = x[1];
            dx[1] = -self.0 * self.0 * x[0];
        }
    }

    fn tol(rel: f64) -> Tolerances {
        Tolerances {
            relative: rel,
            absolute: vec![rel; 2],
            min_step_s: 1e-10,
            max_step_s: 1.0,
        }
    }

    #[test]
    fn harmonic_oscillator_matches_the_analytic_solution() {
        let w = 3.0;
        for rel in [1e-6, 1e-9] {
            let mut it = Integrator::new(2, tol(rel), 1e-3);
            let (mut t, mut x) = (0.0, vec![1.0, 0.0]);
            for k in 1..=100 {
                it.advance_to(&Oscillator(w), &mut t, &mut x, k as f64 * 0.1)
                    .unwrap();
                assert_eq!(t, k as f64 * 0.1);
            }
            let err = (x[0] - (w * t).cos()).abs();
            assert!(err < 100.0 * rel, "rel {rel}: error {err}");
        }
    }

    /// An integrator of dimension 12 with the pairs (0, 7), (3, 8), (4, 9) .. (6, 11) and
    /// the third component 2 with the pair of 3 (components 1 alone; the runs of a flight
    /// in both planes: the first two pairs apart, then a run), its stages' errors `e`, its
    /// state before and after the step `x` and `next`.
    fn paired(e: &[f64], next: &[f64]) -> Integrator {
        let n = 12;
        let t = Tolerances {
            relative: 1e-6,
            absolute: (0..n).map(|i| 1e-3 * (1.0 + i as f64)).collect(),
            min_step_s: 1e-10,
            max_step_s: 1.0,
        };
        let mut it = Integrator::new(n, t, 1e-3)
            .with_pairs(&[(0, 7), (3, 8), (4, 9), (5, 10), (6, 11)])
            .with_third(3, 2);
        it.tmp.copy_from_slice(e);
        it.next.copy_from_slice(next);
        it
    }

    #[test]
    fn the_paired_norm_is_the_rms_of_each_groups_scaled_error() {
        // the oracle from the definition, with f64::hypot: each group's error
        // |(e_i, e_j[, e_k])| against atol_i + rtol max(|x_group|, |next_group|), the RMS
        // over the groups (1 alone, (0, 7), (3, 8, 2), (4, 9), (5, 10), (6, 11))
        let mut seed = 7u64;
        let mut random = || crate::numerics::test_uniform(&mut seed);
        for trial in 0..50 {
            let e: Vec<f64> = (0..12).map(|_| 1e-4 * random()).collect();
            let x: Vec<f64> = (0..12).map(|_| random()).collect();
            let mut next: Vec<f64> = (0..12).map(|_| random()).collect();
            if trial % 5 == 0 {
                // a flight with no crosswind: every second component and the third zero
                next[2] = 0.0;
                for j in 7..12 {
                    next[j] = 0.0;
                }
            }
            let it = paired(&e, &next);
            let mut groups = it.groups.clone().unwrap();
            let (norm, worst) = it.paired_error_norm(0.0, &x, &mut groups).unwrap();
            let groups: [&[usize]; 6] = [&[0, 7], &[1], &[3, 8, 2], &[4, 9], &[5, 10], &[6, 11]];
            let size = |v: &[f64], g: &[usize]| g.iter().fold(0.0, |a: f64, &i| a.hypot(v[i]));
            let scaled: Vec<f64> = (groups.iter())
                .map(|g| {
                    let sc = it.tol.absolute[g[0]] + 1e-6 * size(&x, g).max(size(&next, g));
                    size(&e, g) / sc
                })
                .collect();
            let rms = (scaled.iter().map(|r| r * r).sum::<f64>() / 6.0).sqrt();
            assert!(
                (norm - rms).abs() <= 1e-14 * rms,
                "{trial}: {norm} against {rms}"
            );
            let k = (0..6)
                .max_by(|&a, &b| scaled[a].total_cmp(&scaled[b]))
                .unwrap();
            assert_eq!(worst, groups[k][0], "{trial}: the worst group");
        }
    }

    #[test]
    fn the_paired_norm_names_the_first_non_finite_component() {
        let (e, x) = (vec![1e-6; 12], vec![1.0; 12]);
        // a new state's NaN (in a second component, 8, or the third, 2) and an infinite
        // error: the earlier in the state vector is named, an error by its group's first
        // component (11's by 6), as when the components are checked one at a time
        for (bad_next, bad_error, named) in [(8, 5, 5), (8, 11, 6), (2, 6, 2), (11, 1, 1)] {
            let mut next = vec![1.0; 12];
            next[bad_next] = f64::NAN;
            let mut e = e.clone();
            e[bad_error] = f64::INFINITY;
            let it = paired(&e, &next);
            let mut groups = it.groups.clone().unwrap();
            match it.paired_error_norm(3.0, &x, &mut groups) {
                Err(IntegrationError::NonFinite { time_s, component }) => {
                    assert_eq!((time_s, component), (3.0, named), "{bad_next}, {bad_error}")
                }
                other => panic!("{bad_next}, {bad_error}: {other:?}"),
            }
        }
    }

    /// An integrator whose tolerances are so loose that every step is accepted at `h`.
    fn fixed_step(h: f64) -> Integrator {
        let t0 = Tolerances {
            relative: 1e9,
            absolute: vec![1e9; 2],
            min_step_s: h,
            max_step_s: h,
        };
        Integrator::new(2, t0, h)
    }

    #[test]
    fn fifth_order_convergence_with_fixed_steps() {
        // with huge tolerances every step is accepted at max_step: the error falls ~ h^5
        let run = |h: f64| {
            let mut it = fixed_step(h);
            let (mut t, mut x) = (0.0, vec![1.0, 0.0]);
            it.advance_to(&Oscillator(1.0), &mut t, &mut x, 2.0)
                .unwrap();
            (x[0] - 2f64.cos()).abs()
        };
        let (e1, e2) = (run(0.1), run(0.05));
        let order = (e1 / e2).log2();
        assert!(order > 4.6 && order < 5.6, "observed order {order}");
    }

    #[test]
    fn dense_output_is_fourth_order_accurate_inside_steps() {
        // large fixed steps, compared with the analytic solution at interior points
        let run = |h: f64| {
            let mut it = fixed_step(h);
            let (mut t, mut x) = (0.0, vec![1.0, 0.0]);
            let mut worst: f64 = 0.0;
            let mut out = vec![0.0; 2];
            while t < 2.0 - 1e-12 {
                it.step(&Oscillator(1.0), &mut t, &mut x, 2.0).unwrap();
                for f in [0.25, 0.5, 0.75] {
                    let tt = t - h + f * h;
                    it.interpolate(tt, &mut out);
                    worst = worst
                        .max((out[0] - tt.cos()).abs())
                        .max((out[1] + tt.sin()).abs());
                }
                it.interpolate(t, &mut out);
                assert!(
                    (out[0] - x[0]).abs() < 1e-14,
                    "the interpolant ends on the step"
                );
            }
            worst
        };
        let (e1, e2) = (run(0.2), run(0.1));
        let order = (e1 / e2).log2();
        assert!(
            order > 3.6,
            "dense output order {order} (errors {e1:e}, {e2:e})"
        );
        assert!(e2 < 1e-5, "{e2:e}");
    }

    #[test]
    fn reports_non_finite_states() {
        struct Blow;
        impl OdeSystem for Blow {
            fn dimension(&self) -> usize {
                1
            }
            fn derivative(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
                dx[0] = x[0] * x[0];
            }
        }
        let t0 = Tolerances {
            relative: 1e-6,
            absolute: vec![1e-6],
            min_step_s: 1e-6,
            max_step_s: 0.1,
        };
        let mut it = Integrator::new(1, t0, 1e-3);
        let (mut t, mut x) = (0.0, vec![1.0]);
        assert!(it.advance_to(&Blow, &mut t, &mut x, 2.0).is_err());
    }
}
