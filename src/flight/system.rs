//! The static-aeroelastic reference flight: the same vehicle with its bending modes and slosh
//! masses held in static equilibrium at every instant under the instantaneous loads.
//!
//! The elastic coordinates are *residualized*: the modal inertia and damping (and the
//! slosh masses' relative inertia and damping) are dropped, and at every evaluation of the
//! derivative the elastic coordinates z = (q_1..q_n, xi_1..xi_m) are solved from the
//! stiffness equations K z = Q(z), with the generalized forces Q taken from the full model:
//! the aerodynamic forces at the deflected shape (the aerodynamic stiffness), the thrust
//! turning with the tail and acting at the gimbal's deflection, the slosh couples, gravity
//! and the d'Alembert loads of the rigid-body accelerations (which depend on z too).
//!
//! The condition is exact in terms of the flexible model's own equations: the full mass
//! matrix A times the accelerations equals the right-hand side; the elastic accelerations
//! vanish (q'' = 0, xi'' = 0) exactly when the elastic rows of the right-hand side equal the
//! coupling of the elastic rows to the rigid accelerations, i.e. when the elastic freedoms
//! are in equilibrium in the accelerating body frame. So z solves E(z) = 0, E the elastic
//! accelerations the flexible model computes at the state (rigid state, z, z' = 0). E is
//! affine in z up to second-order terms (sin psi, S1, J2), and its Jacobian changes only
//! with the flight condition, so Newton's method started from the previous call's solution
//! with a Jacobian (finite differences) at most [`JACOBIAN_AGE_S`] old converges in two or
//! three evaluations, to [`RELATIVE_TOLERANCE`] of the solution. The system keeps that
//! solution and the Jacobian's factors between calls (a starting point only: the result is
//! the converged static solution wherever the iteration started).
//!
//! The integrated state is the rigid one (position, velocity, attitude, rate, controller);
//! the gyros see the static elastic slope, as they would on the flexible vehicle.

use crate::flight::Sample;
use crate::flight::{Evaluation, Model, StateLayout};
use crate::numerics::OdeSystem;
use crate::vehicle::{MAX_MODES, MAX_TANKS};
use nalgebra::{SMatrix, SVector};

/// Largest number of elastic coordinates (modes and slosh masses, in both planes).
const MAX_ELASTIC: usize = 2 * (MAX_MODES + MAX_TANKS);
/// Longest full state vector.
use super::state::MAX_STATE;

type ElasticMat = SMatrix<f64, MAX_ELASTIC, MAX_ELASTIC>;
type ElasticVec = SVector<f64, MAX_ELASTIC>;
type ElasticDim = nalgebra::Const<MAX_ELASTIC>;

/// Longest flight time (s) a Jacobian of the static equations is reused over.
pub const JACOBIAN_AGE_S: f64 = 0.1;
/// Convergence of the static solve: the last Newton correction relative to the solution.
pub const RELATIVE_TOLERANCE: f64 = 1e-6;

/// The previous static solution and the factors of a recent Jacobian: the starting point
/// of the next solve.
#[derive(Debug, Clone)]
struct Cache {
    z: ElasticVec,
    lu: Option<nalgebra::LU<f64, ElasticDim, ElasticDim>>,
    jacobian_time_s: f64,
}

/// The equations a flight integrates: the model as it is (flexible or rigid), or, for the
/// static-aeroelastic reference ([`crate::flight::Response::StaticElastic`]), the
/// rigid-body and controller states with the elastic freedoms solved statically.
#[derive(Debug, Clone)]
pub struct FlightSystem<'a> {
    /// The full model (its layout holds the elastic coordinates).
    pub model: Model<'a>,
    /// Whether the elastic coordinates are held in static equilibrium.
    pub static_elastic: bool,
    /// The layout of the integrated state.
    pub integrated: StateLayout,
    /// Each integrated state's index and its index in the full state: the rigid-body and
    /// controller states, taken once.
    rigid_map: Vec<(usize, usize)>,
}

/// One thread's evaluator of a [`FlightSystem`]: the system, shared by reference (it is
/// `Sync`; nothing of it is copied), and the static solution and Jacobian of this
/// evaluator's own previous calls, the starting point of its next static solve. The
/// integrator and the sampler of a flight each have one.
#[derive(Debug)]
pub struct FlightSolver<'s, 'a> {
    /// The system evaluated.
    pub system: &'s FlightSystem<'a>,
    /// The last static solution and Jacobian (the starting point of the next solve).
    cache: std::cell::RefCell<Cache>,
    /// Convergence of the static solve (the last correction relative to the solution).
    relative_tolerance: f64,
}

impl<'a> FlightSystem<'a> {
    /// The system for `model`: static-elastic when its options ask for it (flexible and
    /// `static_aeroelastic`) and it has elastic coordinates.
    pub fn new(model: Model<'a>) -> FlightSystem<'a> {
        let o = model.options;
        let static_elastic =
            o.response.is_static_elastic() && model.layout.modes + model.layout.slosh > 0;
        let integrated = if static_elastic {
            StateLayout {
                modes: 0,
                slosh: 0,
                yaw: model.layout.yaw,
            }
        } else {
            model.layout
        };
        let rigid_map = integrated
            .rigid_and_control()
            .into_iter()
            .zip(model.layout.rigid_and_control())
            .collect();
        FlightSystem {
            model,
            static_elastic,
            integrated,
            rigid_map,
        }
    }

    /// A new evaluator of this system for one thread, its static solve starting cold.
    pub fn solver(&self) -> FlightSolver<'_, 'a> {
        self.solver_to(RELATIVE_TOLERANCE)
    }

    /// As [`FlightSystem::solver`], its static solves converged to `relative_tolerance`.
    pub fn solver_to(&self, relative_tolerance: f64) -> FlightSolver<'_, 'a> {
        FlightSolver {
            relative_tolerance,
            system: self,
            cache: std::cell::RefCell::new(Cache {
                z: ElasticVec::zeros(),
                lu: None,
                jacobian_time_s: f64::NEG_INFINITY,
            }),
        }
    }

    /// The integrated state at lift-off.
    pub fn initial_state(&self) -> Vec<f64> {
        self.reduce(&self.model.initial_state())
    }

    /// Typical magnitudes of the integrated state components.
    pub fn state_scales(&self) -> Vec<f64> {
        self.reduce(&self.model.state_scales())
    }

    /// The integrated part of a full state.
    pub fn reduce(&self, full: &[f64]) -> Vec<f64> {
        if !self.static_elastic {
            return full.to_vec();
        }
        let r = self.integrated;
        let mut out = vec![0.0; r.len()];
        for &(i, j) in &self.rigid_map {
            out[i] = full[j];
        }
        out
    }
}

impl<'a> FlightSolver<'_, 'a> {
    /// The full state (elastic coordinates included) at integrated state `x`, time `t`:
    /// `x` itself for a dynamic flight; for the static-elastic one, the rigid and controller
    /// states of `x` with the elastic coordinates in static equilibrium and their rates zero.
    pub fn full_state(&self, t: f64, x: &[f64]) -> Vec<f64> {
        if !self.system.static_elastic {
            return x.to_vec();
        }
        let mut full = vec![0.0; self.system.model.layout.len()];
        let mut dx = [0.0; MAX_STATE];
        self.solve(t, x, &mut full, &mut dx[..self.system.model.layout.len()]);
        full
    }

    /// Writes the full state of integrated state `x` into `full` (the static solution) and
    /// the full derivative there into `dx`; returns the evaluation.
    ///
    /// Newton's method on E(z) = 0 from the previous call's solution, with the Jacobian of
    /// an earlier call (E is affine in z to second order and its Jacobian changes only with
    /// the flight condition): recomputed by finite differences at the first call, when it
    /// is older than [`JACOBIAN_AGE_S`] of flight time, and whenever three steps have not
    /// converged. Converged: the last correction below the solver's tolerance
    /// ([`RELATIVE_TOLERANCE`] unless [`FlightSystem::solver_to`] says otherwise) of z (and
    /// of 1e-6 m). The solution does not depend on where the iteration started beyond that
    /// tolerance.
    fn solve(&self, t: f64, x: &[f64], full: &mut [f64], dx: &mut [f64]) -> Evaluation<'a> {
        let (f, r) = (self.system.model.layout, self.system.integrated);
        full.fill(0.0);
        if f.yaw {
            for &(i, j) in &self.system.rigid_map {
                full[j] = x[i];
            }
        } else {
            full[..6].copy_from_slice(&x[..6]);
            full[f.control()..f.len()].copy_from_slice(&x[r.control()..r.len()]);
        }
        let per_plane = f.modes + f.slosh;
        let ne = if f.yaw { 2 * per_plane } else { per_plane };
        let coord = |j: usize| f.elastic_index(j);
        let elastic = |ev: &Evaluation| {
            let mut e = ElasticVec::zeros();
            for j in 0..per_plane {
                e[j] = ev.accel[3 + j];
            }
            if let Some(y) = &ev.yaw {
                for j in 0..per_plane {
                    e[per_plane + j] = y.accel[3 + j];
                }
            }
            e
        };
        let mut cache = self.cache.borrow_mut();
        let mut z = cache.z;
        if !z.iter().all(|v| v.is_finite()) {
            z = ElasticVec::zeros();
        }
        let set = |full: &mut [f64], z: &ElasticVec| {
            for j in 0..ne {
                full[coord(j)] = z[j];
            }
        };
        set(full, &z);
        let mut ev = self.system.model.evaluate(t, full, dx);
        let mut e = elastic(&ev);
        let stale = |c: &Cache| c.lu.is_none() || (t - c.jacobian_time_s).abs() > JACOBIAN_AGE_S;
        if stale(&cache) {
            cache.lu = self.jacobian(t, full, dx, &z, &e, ne, &coord, &elastic);
            cache.jacobian_time_s = t;
        }
        let mut fresh = cache.jacobian_time_s == t;
        let mut iterations = 0;
        loop {
            let dz = match cache.lu.as_ref().and_then(|lu| lu.solve(&(-e))) {
                Some(d) if d.iter().all(|v| v.is_finite()) => d,
                _ => {
                    // no static equilibrium (a singular stiffness, e.g. slosh with no
                    // axial acceleration): the undeformed vehicle
                    cache.z = ElasticVec::zeros();
                    cache.lu = None;
                    set(full, &ElasticVec::zeros());
                    return self.system.model.evaluate(t, full, dx);
                }
            };
            if dz.amax() <= self.relative_tolerance * (z.amax() + 1e-6) {
                break;
            }
            z += dz;
            set(full, &z);
            ev = self.system.model.evaluate(t, full, dx);
            e = elastic(&ev);
            iterations += 1;
            if iterations % 3 == 0 {
                if fresh || iterations > 12 {
                    break;
                }
                cache.lu = self.jacobian(t, full, dx, &z, &e, ne, &coord, &elastic);
                cache.jacobian_time_s = t;
                fresh = true;
            }
        }
        cache.z = z;
        ev
    }

    /// The LU factors of dE/dz at `z` (where E = `e`), by forward differences of 1 mm.
    #[allow(clippy::too_many_arguments)]
    fn jacobian(
        &self,
        t: f64,
        full: &mut [f64],
        dx: &mut [f64],
        z: &ElasticVec,
        e: &ElasticVec,
        ne: usize,
        coord: &dyn Fn(usize) -> usize,
        elastic: &dyn Fn(&Evaluation) -> ElasticVec,
    ) -> Option<nalgebra::LU<f64, ElasticDim, ElasticDim>> {
        const H: f64 = 1e-3;
        let mut jac = ElasticMat::identity();
        for j in 0..ne {
            full[coord(j)] = z[j] + H;
            let ej = elastic(&self.system.model.evaluate(t, full, dx));
            full[coord(j)] = z[j];
            for i in 0..ne {
                jac[(i, j)] = (ej[i] - e[i]) / H;
            }
        }
        Some(jac.lu())
    }

    /// The sample at integrated state `x`, its evaluation and the full state (`x` itself
    /// unless the system is static-aeroelastic).
    pub fn sample<'x>(
        &self,
        t: f64,
        x: &'x [f64],
    ) -> (Sample, Evaluation<'a>, std::borrow::Cow<'x, [f64]>) {
        if !self.system.static_elastic {
            let (s, ev) = crate::flight::sample(&self.system.model, t, x);
            return (s, ev, std::borrow::Cow::Borrowed(x));
        }
        let full = self.full_state(t, x);
        let (s, ev) = crate::flight::sample(&self.system.model, t, &full);
        (s, ev, std::borrow::Cow::Owned(full))
    }
}

impl OdeSystem for FlightSolver<'_, '_> {
    fn dimension(&self) -> usize {
        self.system.integrated.len()
    }
    fn derivative(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        if !self.system.static_elastic {
            self.system.model.rates(t, x, dx);
            return;
        }
        let (f, r) = (self.system.model.layout, self.system.integrated);
        let mut full = [0.0; MAX_STATE];
        let mut dfull = [0.0; MAX_STATE];
        self.solve(t, x, &mut full[..f.len()], &mut dfull[..f.len()]);
        if !f.yaw {
            dx[..6].copy_from_slice(&dfull[..6]);
            dx[r.control()..r.len()].copy_from_slice(&dfull[f.control()..f.len()]);
            return;
        }
        for &(i, j) in &self.system.rigid_map {
            dx[i] = dfull[j];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flight::ModelOptions;
    use crate::vehicle::Vehicle;

    /// A rigid-layout state in flight: 8 km, 300 m/s along the body, 12 m/s across it.
    fn flying(sys: &FlightSystem) -> Vec<f64> {
        let mut x = sys.initial_state();
        x[StateLayout::Z] = 8000.0;
        x[StateLayout::U] = 300.0;
        x[StateLayout::V] = 12.0;
        x[StateLayout::THETA] = 1.0;
        x
    }

    #[test]
    fn the_static_solution_does_not_depend_on_where_the_iteration_started() {
        let v = Vehicle::default_booster();
        let o = ModelOptions {
            response: crate::flight::Response::FLEXIBLE.static_elastic_reference(),
            ..ModelOptions::default()
        };
        let system = FlightSystem::new(Model::new(&v, None, o));
        assert!(system.static_elastic);
        assert_eq!(system.integrated.len() + 10, system.model.layout.len());
        let x = flying(&system);
        let cold = system.solver();
        let a = cold.full_state(60.0, &x);
        // another solver of the same system, warmed up at another state and time (its
        // Jacobian 0.05 s old)
        let warm = system.solver();
        let mut y = x.clone();
        y[StateLayout::V] = -20.0;
        warm.full_state(59.95, &y);
        let b = warm.full_state(60.0, &x);
        let lay = system.model.layout;
        let idx: Vec<usize> = (0..3)
            .map(|i| lay.q(i))
            .chain((0..2).map(|k| lay.xi(k)))
            .collect();
        for &i in &idx {
            assert!(
                (a[i] - b[i]).abs() <= 1e-5 * a[i].abs(),
                "component {i}: {} cold, {} warm",
                a[i],
                b[i]
            );
        }
        // and it is an equilibrium: the flexible model's elastic accelerations vanish there
        let mut dx = vec![0.0; a.len()];
        let ev = system.model.evaluate(60.0, &a, &mut dx);
        let scale = a[lay.q(0)].abs() * (2.0 * std::f64::consts::PI * 2.26f64).powi(2);
        for j in 0..5 {
            assert!(
                ev.accel[3 + j].abs() <= 1e-5 * scale,
                "elastic acceleration {j}: {}",
                ev.accel[3 + j]
            );
        }
        // the rates of the elastic coordinates are zero
        for i in 0..3 {
            assert_eq!(a[lay.q_dot(i)], 0.0);
        }
    }

    #[test]
    fn one_system_is_shared_by_reference_between_threads() {
        fn shareable<T: Sync>(_: &T) {}
        let v = Vehicle::default_booster();
        let o = ModelOptions {
            response: crate::flight::Response::FLEXIBLE.static_elastic_reference(),
            ..ModelOptions::default()
        };
        let system = FlightSystem::new(Model::new(&v, None, o));
        shareable(&system);
        let x = flying(&system);
        // two threads, each with its own cold solver of the one system: the same solution
        let (a, b) = std::thread::scope(|s| {
            let one = s.spawn(|| system.solver().full_state(60.0, &x));
            let two = s.spawn(|| system.solver().full_state(60.0, &x));
            (one.join().unwrap(), two.join().unwrap())
        });
        assert_eq!(a, b);
        assert!(a[system.model.layout.q(0)] != 0.0, "the static solve ran");
    }

    #[test]
    fn without_the_option_the_system_is_the_model() {
        let v = Vehicle::default_booster();
        let sys = FlightSystem::new(Model::new(&v, None, ModelOptions::default()));
        assert!(!sys.static_elastic);
        assert_eq!(sys.integrated, sys.model.layout);
        let mut x = sys.model.initial_state();
        x[StateLayout::Z] = 8000.0;
        x[StateLayout::U] = 300.0;
        x[sys.model.layout.q(0)] = 0.01;
        let (mut d1, mut d2) = (vec![0.0; x.len()], vec![0.0; x.len()]);
        sys.solver().derivative(60.0, &x, &mut d1);
        sys.model.evaluate(60.0, &x, &mut d2);
        assert_eq!(d1, d2);
        assert_eq!(sys.solver().full_state(60.0, &x), x);
    }
}
