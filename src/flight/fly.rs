//! Flying: the equations integrated from lift-off to a stop condition, the samples read off
//! the dense output on a thread of their own.

use super::trajectory::{named, state_name};
use super::trajectory::{StaticOnTrajectory, STATIC_ON_TRAJECTORY_TOLERANCE};
use crate::flight::StateLayout;
use crate::flight::{AboveProfileTop, FlightError, FlightOptions, Sample, StopReason, Trajectory};
use crate::flight::{Evaluation, Model};
use crate::flight::{FlightSolver, FlightSystem};
use crate::numerics::{IntegrationStats, Integrator};
use crate::vehicle::Vehicle;
use crate::wind::WindProfile;
use std::sync::atomic::{AtomicBool, Ordering};

/// Flies `vehicle` through `profile` (None: calm air) with `options`.
///
/// Stops at burnout, at the top of the profile (unless `above_profile_top` is `Hold`), or
/// at the time limit. A state that grows beyond physical meaning (a nose deflection over
/// a tenth of the length, a slosh mass outside its tank, an angle of attack over 30
/// degrees) stops the flight with [`FlightError::Diverged`] naming it.
///
/// The integration and the samples (an evaluation and the loads at each output time, read
/// off the dense output) run on two threads: the integrator sends each sample's time and
/// state to the sampler in order, and the result, the samples and the first error in time
/// order, is the same as one thread's. (The static-aeroelastic reference's integrator and
/// sampler each start their static solves from their own previous one: the solution is the
/// same to the solve's tolerance, [`crate::flight::RELATIVE_TOLERANCE`].)
pub fn fly(
    vehicle: &Vehicle,
    profile: Option<&WindProfile>,
    options: &FlightOptions,
) -> Result<Trajectory, FlightError> {
    check_options(options)?;
    let o = options;
    let model = Model::new(vehicle, profile, o.model);
    let lay = model.layout;
    let mut samples = Vec::with_capacity((o.time_limit_s.min(400.0) * o.sample_rate_hz) as usize);
    let mut statics = Vec::new();
    let (stop, stats) = fly_sampling_in_parallel(&model, o, profile, &mut samples, &mut statics)?;
    Ok(Trajectory {
        vehicle: vehicle.name.clone(),
        profile: profile.map(|p| p.metadata.name.clone()),
        profile_top_m: profile.map(|p| p.top_m()),
        options: o.clone(),
        modes: lay.modes,
        slosh: lay.slosh,
        samples,
        stop,
        stats,
        load_stations_m: vehicle.grid.edges.clone(),
        load_station_m: vehicle.load_station_m,
        static_on_trajectory: statics,
    })
}

/// The integration on this thread and the samples on another (rayon), joined by a channel in
/// time order; the samples are appended to `samples`, and with
/// [`FlightOptions::static_on_trajectory`] and elastic freedoms the static equilibrium on
/// each sample's own rigid-body and controller state to `statics`.
fn fly_sampling_in_parallel(
    model: &Model,
    o: &FlightOptions,
    profile: Option<&WindProfile>,
    samples: &mut Vec<Sample>,
    statics: &mut Vec<StaticOnTrajectory>,
) -> Result<(StopReason, IntegrationStats), FlightError> {
    let stop = &AtomicBool::new(false);
    // the states go over in batches (fewer hand-overs), each a flat run of (t, x) rows
    const BATCH: usize = 32;
    // one system, shared by the two threads, and a solver of it for each (a static-aeroelastic
    // one keeps the previous static solution of its side)
    let system = FlightSystem::new(model.clone());
    let (integrator, sampler) = (system.solver(), system.solver());
    // the static-aeroelastic system of the same model, solved on the flight's own states
    let statics_system = (o.static_on_trajectory && model.layout.modes + model.layout.slosh > 0)
        .then(|| {
            let mut m = model.clone();
            m.options.response = m.options.response.static_elastic_reference();
            FlightSystem::new(m)
        });
    let statics_solver = statics_system
        .as_ref()
        .map(|s| s.solver_to(STATIC_ON_TRAJECTORY_TOLERANCE));
    let width = 1 + system.integrated.len();
    let (tx, rx) = std::sync::mpsc::channel::<Vec<f64>>();
    let (integrated, sampled) = rayon::join(
        move || {
            let mut batch = Vec::with_capacity(BATCH * width);
            let mut sink = |t: f64, x: &[f64]| {
                batch.push(t);
                batch.extend_from_slice(x);
                if batch.len() >= BATCH * width {
                    let full = std::mem::replace(&mut batch, Vec::with_capacity(BATCH * width));
                    // the receiver gone means the sampler stopped at an error of its own
                    tx.send(full).map_err(|_| sampler_stopped())?;
                }
                Ok(())
            };
            let r = integrate(&integrator, o, profile, &mut sink, stop);
            if !batch.is_empty() {
                let _ = tx.send(batch);
            }
            drop(tx);
            r
        },
        move || -> Result<(), FlightError> {
            let system = sampler;
            let mut static_at = |t: f64, full: &[f64]| {
                if let Some(solver) = &statics_solver {
                    let (s, _, _) = solver.sample(t, &solver.system.reduce(full));
                    let (yaw_m, yaw_slosh) = s.yaw.as_ref().map_or((0.0, 0.0), |y| {
                        (y.bending_moment_n_m, y.slosh_relative_moment_n_m)
                    });
                    statics.push(StaticOnTrajectory {
                        bending_moment_n_m: s.bending_moment_n_m,
                        slosh_relative_moment_n_m: s.slosh_relative_moment_n_m,
                        yaw_bending_moment_n_m: yaw_m,
                        yaw_slosh_relative_moment_n_m: yaw_slosh,
                    });
                }
            };
            let x0 = system.system.initial_state();
            let (s0, _, full0) = system.sample(0.0, &x0);
            static_at(0.0, &full0);
            samples.push(s0);
            for rows in rx {
                for row in rows.chunks_exact(width) {
                    let (t, x) = (row[0], &row[1..]);
                    let (s, ev, full) = system.sample(t, x);
                    static_at(t, &full);
                    if let Err(e) = check_divergence(model.vehicle, &model.layout, &full, &ev, t) {
                        stop.store(true, Ordering::Relaxed);
                        return Err(e);
                    }
                    samples.push(s);
                }
            }
            Ok(())
        },
    );
    // a divergence found by the sampler comes before anything the integrator met later
    sampled?;
    integrated
}

/// The error the integrator's side sees once the sampler has stopped (never returned: the
/// sampler's own error is).
fn sampler_stopped() -> FlightError {
    FlightError::Options("the sampler stopped".into())
}

/// What receives the state at each output time: (time, integrated state).
type SampleSink<'s> = dyn FnMut(f64, &[f64]) -> Result<(), FlightError> + 's;

/// Checks the options of a flight.
fn check_options(o: &FlightOptions) -> Result<(), FlightError> {
    if !(o.sample_rate_hz > 0.0 && o.sample_rate_hz <= 10_000.0) {
        return Err(FlightError::Options(format!(
            "sample rate {} Hz is outside 0 to 10,000 Hz",
            o.sample_rate_hz
        )));
    }
    if !(o.relative_tolerance > 0.0 && o.relative_tolerance < 1.0 && o.absolute_tolerance > 0.0) {
        return Err(FlightError::Options(
            "tolerances must be positive and the relative one below 1".into(),
        ));
    }
    if !(o.min_step_s > 0.0 && o.max_step_s >= o.min_step_s) {
        return Err(FlightError::Options("need 0 < min step <= max step".into()));
    }
    if !(o.time_limit_s > 0.0) {
        return Err(FlightError::Options(
            "the time limit must be positive".into(),
        ));
    }
    Ok(())
}

/// Integrates the system of `solver` from lift-off with the options `o` and hands the state at every
/// output time after lift-off to `sink` (time, integrated state), in order, until a stop
/// condition; returns why it stopped and the integrator's work. Stops early (with an error
/// that the caller discards) when `abandon` is set.
fn integrate(
    solver: &FlightSolver,
    o: &FlightOptions,
    profile: Option<&WindProfile>,
    sink: &mut SampleSink,
    abandon: &AtomicBool,
) -> Result<(StopReason, IntegrationStats), FlightError> {
    let system = solver.system;
    let vehicle = system.model.vehicle;
    let tol = o.tolerances(&system.state_scales());
    let mut integ = Integrator::new(system.integrated.len(), tol, 1e-3)
        .with_pairs(&system.integrated.plane_pairs());
    if let Some((first, roll)) = system.integrated.roll_with_attitudes() {
        integ = integ.with_third(first, roll);
    }
    let mut x = system.initial_state();
    let mut t = 0.0;
    let dt = 1.0 / o.sample_rate_hz;
    let end_time = if o.model.thrust {
        o.time_limit_s.min(vehicle.burn_time_s)
    } else {
        o.time_limit_s
    };
    let top = match (profile, o.above_profile_top) {
        (Some(p), AboveProfileTop::End) => Some(p.top_m()),
        _ => None,
    };
    // Adaptive steps of their own size; the samples are read off the dense output.
    let tv = vehicle.control.vertical_until_s;
    let mut xs = vec![0.0; x.len()];
    let mut k: u64 = 1;
    let stop = 'flight: loop {
        if abandon.load(Ordering::Relaxed) {
            return Err(sampler_stopped());
        }
        // land exactly on the pitch-over start: the program has a corner there
        let limit = if t < tv && tv < end_time {
            tv
        } else {
            end_time
        };
        let t0 = t;
        integ
            .step(solver, &mut t, &mut x, limit)
            .map_err(|e| named(&system.integrated, e))?;
        // the profile-top stop as an event inside the step (independent of the sample rate)
        let top_at = top.and_then(|top| {
            crate::numerics::crossing(&integ, (t0, t), x[StateLayout::Z], StateLayout::Z, top)
        });
        loop {
            let ts = (k as f64 * dt).min(end_time);
            if let Some(tc) = top_at {
                if ts >= tc - 1e-12 {
                    // the last sample is the crossing itself
                    integ.interpolate(tc, &mut xs);
                    sink(tc, &xs)?;
                    break 'flight StopReason::ProfileTop;
                }
            }
            if ts > t + 1e-12 {
                break;
            }
            if (ts - t).abs() <= 1e-12 {
                xs.copy_from_slice(&x);
            } else {
                integ.interpolate(ts, &mut xs);
            }
            sink(ts, &xs)?;
            let z = xs[StateLayout::Z];
            k += 1;
            if let Some(top) = top {
                if z >= top {
                    break 'flight StopReason::ProfileTop;
                }
            }
            if ts >= end_time - 1e-12 {
                break 'flight if o.model.thrust && ts >= vehicle.burn_time_s - 1e-9 {
                    StopReason::Burnout
                } else {
                    StopReason::TimeLimit
                };
            }
        }
    };
    Ok((stop, integ.stats))
}

fn check_divergence(
    v: &Vehicle,
    lay: &StateLayout,
    x: &[f64],
    ev: &Evaluation,
    t: f64,
) -> Result<(), FlightError> {
    let diverged = |state: String, value: f64, limit: f64| {
        Err(FlightError::Diverged {
            time_s: t,
            state,
            value,
            limit,
        })
    };
    for (i, xi) in x.iter().enumerate() {
        if !xi.is_finite() {
            return diverged(state_name(lay, i), *xi, f64::MAX);
        }
    }
    let ql = 0.1 * v.length_m;
    // flown in both planes, a mode's and a slosh mass's displacement is the vector of its
    // two planes' coordinates
    let across = |pitch: usize, yaw: usize| {
        if lay.yaw {
            x[pitch].hypot(x[yaw])
        } else {
            x[pitch]
        }
    };
    for i in 0..lay.modes {
        let q = across(lay.q(i), lay.r(i));
        if q.abs() > ql {
            return diverged(
                format!(
                    "bending mode {} coordinate q{} (nose deflection, m)",
                    i + 1,
                    i + 1
                ),
                q,
                ql,
            );
        }
    }
    for k in 0..lay.slosh {
        let xi = across(lay.xi(k), lay.eta(k));
        let r = v.tanks[k].radius_m;
        if xi.abs() > r {
            return diverged(
                format!(
                    "slosh mass {} ({}) displacement (m)",
                    k + 1,
                    v.tanks[k].name
                ),
                xi,
                r,
            );
        }
    }
    let amax = 30f64.to_radians();
    if ev.dynamic_pressure_pa > 100.0 && ev.total_angle_of_attack_rad > amax {
        return diverged(
            "total angle of attack (rad)".into(),
            ev.total_angle_of_attack_rad,
            amax,
        );
    }
    if x[StateLayout::Z] < -1.0 {
        return diverged(
            "altitude (m): the vehicle fell below the pad".into(),
            x[StateLayout::Z],
            -1.0,
        );
    }
    Ok(())
}
