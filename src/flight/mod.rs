//! The flight: integrate the equations of motion from lift-off to a stop condition and
//! return a [`Trajectory`], a plain list of samples at a fixed rate. Nothing is printed or
//! logged from inside the loop; everything else consumes the trajectory.

pub mod loads;
pub mod model;
pub mod state;
pub mod static_elastic;
pub mod terms;

pub use model::{Evaluation, Gravity, Model, ModelOptions, EARTH_RADIUS_M};
pub use state::{AccelerationLayout, StateLayout, MAX_DOF, MAX_STATE};

use crate::flight::static_elastic::FlightSystem;
use crate::numerics::integrate::{IntegrationError, IntegrationStats, Integrator, Tolerances};
use crate::vehicle::{Vehicle, MAX_MODES, MAX_TANKS};
use crate::wind::WindProfile;
use serde::Serialize;
use std::sync::atomic::{AtomicBool, Ordering};

/// What the flight does above the top of the wind profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum AboveProfileTop {
    /// The flight ends at the top of the measured data (the seed paper's practice).
    End,
    /// The last measured wind holds above the top; the flight goes on.
    Hold,
}

/// Settings of one flight.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlightOptions {
    /// Physics switches and the wind mode.
    pub model: ModelOptions,
    /// Relative tolerance of the integrator.
    pub relative_tolerance: f64,
    /// Absolute tolerance, as a fraction of each state's typical magnitude.
    pub absolute_tolerance: f64,
    /// Smallest step (s).
    pub min_step_s: f64,
    /// Largest step (s).
    pub max_step_s: f64,
    /// Output sample rate (Hz).
    pub sample_rate_hz: f64,
    /// Longest flight (s).
    pub time_limit_s: f64,
    /// What to do above the top of the profile.
    pub above_profile_top: AboveProfileTop,
}

impl Default for FlightOptions {
    fn default() -> Self {
        FlightOptions {
            model: ModelOptions::default(),
            relative_tolerance: 1e-6,
            absolute_tolerance: 1e-6,
            min_step_s: 1e-7,
            max_step_s: 0.05,
            sample_rate_hz: 100.0,
            time_limit_s: 300.0,
            above_profile_top: AboveProfileTop::End,
        }
    }
}

impl FlightOptions {
    /// The integrator's tolerances of these options for a state whose components have the
    /// typical sizes `scales` (the absolute tolerance is per component, a fraction of each).
    pub fn tolerances(&self, scales: &[f64]) -> Tolerances {
        Tolerances {
            relative: self.relative_tolerance,
            absolute: scales.iter().map(|s| s * self.absolute_tolerance).collect(),
            min_step_s: self.min_step_s,
            max_step_s: self.max_step_s,
        }
    }
}

/// Why the flight ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum StopReason {
    /// A tank ran dry.
    Burnout,
    /// The vehicle reached the top of the wind profile.
    ProfileTop,
    /// The time limit.
    TimeLimit,
}

/// One output sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sample {
    /// Time t (s).
    pub time_s: f64,
    /// Downrange distance X (m).
    pub downrange_m: f64,
    /// Altitude h (m).
    pub altitude_m: f64,
    /// Inertial speed |V| (m/s).
    pub velocity_m_s: f64,
    /// Airspeed V_a (m/s).
    pub airspeed_m_s: f64,
    /// Mach number.
    pub mach: f64,
    /// Dynamic pressure q (Pa).
    pub dynamic_pressure_pa: f64,
    /// Rigid angle of attack alpha (rad).
    pub alpha_rad: f64,
    /// Wind-induced angle of attack alpha_w (rad).
    pub alpha_wind_rad: f64,
    /// Total angle of attack alpha + alpha_w (rad).
    pub alpha_total_rad: f64,
    /// Attitude theta (rad).
    pub theta_rad: f64,
    /// Attitude command theta_c (rad).
    pub theta_command_rad: f64,
    /// Pitch rate (rad/s).
    pub pitch_rate_rad_s: f64,
    /// Gimbal angle delta (rad).
    pub gimbal_rad: f64,
    /// Autopilot command beta_c (rad).
    pub gimbal_command_rad: f64,
    /// In-plane wind at the vehicle W (m/s, tailwind positive).
    pub wind_m_s: f64,
    /// Thrust (N).
    pub thrust_n: f64,
    /// Axial force (N).
    pub drag_n: f64,
    /// Mass (kg).
    pub mass_kg: f64,
    /// CG station (m).
    pub cg_station_m: f64,
    /// Modal coordinates q_i (m: nose deflection of each mode).
    pub modal_m: [f64; MAX_MODES],
    /// Modal velocities (m/s).
    pub modal_rate_m_s: [f64; MAX_MODES],
    /// Slosh coordinates xi_k (m, from the deformed centreline).
    pub slosh_m: [f64; MAX_TANKS],
    /// Slosh mass stations s_k (m).
    pub slosh_station_m: [f64; MAX_TANKS],
    /// Slosh masses m_k (kg).
    pub slosh_mass_kg: [f64; MAX_TANKS],
    /// Bending frequencies (Hz).
    pub bending_frequency_hz: [f64; MAX_MODES],
    /// Bending moment at the load station by force summation (N m).
    pub bending_moment_n_m: f64,
    /// Bending moment at the load station by the mode-displacement sum (N m).
    pub bending_moment_modal_n_m: f64,
    /// Bending moment by force summation at every grid edge (N m).
    pub bending_moment_distribution_n_m: Vec<f64>,
    /// The largest elastic slope along the body, |u'(s)| = |sum phi_i'(s) q_i| at the
    /// segment midpoints (rad; the small-deflection bound of [`crate::analysis::trust`]).
    pub peak_elastic_slope_rad: f64,
    /// The largest bending moment along the body |M| (N m, the sample's part of the
    /// envelope; [`Sample::bending_moment_distribution_n_m`] says where).
    pub peak_moment_along_body_n_m: f64,
    /// The largest extreme-fibre bending strain r |M| / EI along the body (the
    /// linear-elastic bound of [`crate::analysis::trust`]).
    pub peak_bending_strain: f64,
    /// Part of [`Sample::bending_moment_n_m`] carried by the slosh masses' motion relative
    /// to their tanks (N m, [`crate::flight::static_elastic::slosh_relative_moment`]); zero with the
    /// slosh frozen.
    pub slosh_relative_moment_n_m: f64,
}

/// A flown trajectory.
#[derive(Debug, Clone, Serialize)]
pub struct Trajectory {
    /// Vehicle name.
    pub vehicle: String,
    /// Profile name (None: calm).
    pub profile: Option<String>,
    /// Settings.
    pub options: FlightOptions,
    /// Number of modes and slosh masses flown.
    pub modes: usize,
    /// Number of free slosh masses.
    pub slosh: usize,
    /// The samples.
    pub samples: Vec<Sample>,
    /// Why it ended.
    pub stop: StopReason,
    /// Integrator work.
    pub stats: IntegrationStats,
    /// Stations of the bending-moment distribution (m).
    pub load_stations_m: Vec<f64>,
    /// The load station of [`Sample::bending_moment_n_m`] (m).
    pub load_station_m: f64,
}

/// A flight that could not be completed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FlightError {
    /// The integrator failed.
    #[error("integration failed: {0}")]
    Integration(#[from] IntegrationError),
    /// A state grew beyond any physical meaning.
    #[error(
        "the flight diverged at t = {time_s:.3} s: {state} reached {value:.4e} (limit {limit:.3e})"
    )]
    Diverged {
        /// Time (s).
        time_s: f64,
        /// Which state, in words.
        state: String,
        /// Its value.
        value: f64,
        /// The limit it crossed.
        limit: f64,
    },
    /// Bad options.
    #[error("bad flight option: {0}")]
    Options(String),
    /// The integrator could not meet its tolerance with the smallest step.
    #[error("the step size fell below the minimum {min_step_s:e} s at t = {time_s:.4} s ({state} changing too fast)")]
    StepTooSmall {
        /// Time (s).
        time_s: f64,
        /// Which state, in words.
        state: String,
        /// The minimum step (s).
        min_step_s: f64,
    },
}

/// The integrator's error with the state it names in words.
fn named(lay: &StateLayout, e: IntegrationError) -> FlightError {
    match e {
        IntegrationError::NonFinite { time_s, component } => FlightError::Diverged {
            time_s,
            state: format!("{} (not a finite number)", state_name(lay, component)),
            value: f64::NAN,
            limit: f64::MAX,
        },
        IntegrationError::StepTooSmall {
            time_s,
            min_step_s,
            component,
        } => FlightError::StepTooSmall {
            time_s,
            state: state_name(lay, component),
            min_step_s,
        },
    }
}

fn state_name(lay: &StateLayout, i: usize) -> String {
    let names = [
        "downrange X",
        "altitude Z",
        "axial velocity u",
        "normal velocity v",
        "attitude theta",
        "pitch rate",
    ];
    if i < 6 {
        return names[i].into();
    }
    for m in 0..lay.modes {
        if i == lay.q(m) {
            return format!("bending mode {} coordinate q{}", m + 1, m + 1);
        }
        if i == lay.q_dot(m) {
            return format!("bending mode {} rate", m + 1);
        }
    }
    for k in 0..lay.slosh {
        if i == lay.xi(k) {
            return format!("slosh mass {} displacement", k + 1);
        }
        if i == lay.xi_dot(k) {
            return format!("slosh mass {} velocity", k + 1);
        }
    }
    "controller state".into()
}

/// Builds the sample at (t, x).
pub fn sample<'a>(model: &Model<'a>, t: f64, x: &[f64]) -> (Sample, Evaluation<'a>) {
    let mut dx = [0.0; MAX_STATE];
    let ev = model.evaluate(t, x, &mut dx[..x.len()]);
    let lay = model.layout;
    let v = model.vehicle;
    let bm = loads::sample_loads(&ev, v.load_station_m);
    let mut modal = [0.0; MAX_MODES];
    let mut modal_rate = [0.0; MAX_MODES];
    let mut freq = [0.0; MAX_MODES];
    for i in 0..v.modal_damping.len() {
        freq[i] = ev.vehicle_at.omega[i] / (2.0 * std::f64::consts::PI);
    }
    for i in 0..lay.modes {
        modal[i] = x[lay.q(i)];
        modal_rate[i] = x[lay.q_dot(i)];
    }
    let mut slosh = [0.0; MAX_TANKS];
    for k in 0..lay.slosh {
        slosh[k] = x[lay.xi(k)];
    }
    let (u, vv) = (x[StateLayout::U], x[StateLayout::V]);
    let s = Sample {
        time_s: t,
        downrange_m: x[StateLayout::X],
        altitude_m: x[StateLayout::Z],
        velocity_m_s: u.hypot(vv),
        airspeed_m_s: ev.airspeed_m_s,
        mach: ev.mach,
        dynamic_pressure_pa: ev.dynamic_pressure_pa,
        alpha_rad: ev.alpha_rad(),
        alpha_wind_rad: ev.alpha_total_rad - ev.alpha_rad(),
        alpha_total_rad: ev.alpha_total_rad,
        theta_rad: x[StateLayout::THETA],
        theta_command_rad: ev.control.attitude_command_rad,
        pitch_rate_rad_s: x[StateLayout::THETA_DOT],
        gimbal_rad: ev.control.gimbal_rad,
        gimbal_command_rad: ev.control.gimbal_command_rad,
        wind_m_s: ev.wind_m_s,
        thrust_n: ev.thrust_n,
        drag_n: ev.drag_n,
        mass_kg: ev.vehicle_at.mass_kg,
        cg_station_m: ev.vehicle_at.cg_m,
        modal_m: modal,
        modal_rate_m_s: modal_rate,
        slosh_m: slosh,
        slosh_station_m: ev.vehicle_at.slosh_station,
        slosh_mass_kg: ev.vehicle_at.slosh_mass,
        bending_frequency_hz: freq,
        bending_moment_n_m: bm.at_station_n_m,
        bending_moment_modal_n_m: bm.modal_at_station_n_m,
        bending_moment_distribution_n_m: bm.distribution_n_m,
        peak_moment_along_body_n_m: bm.peak_moment_n_m,
        peak_bending_strain: bm.peak_strain,
        peak_elastic_slope_rad: bm.peak_elastic_slope_rad,
        slosh_relative_moment_n_m: crate::flight::static_elastic::slosh_relative_moment(
            &ev,
            v.load_station_m,
        ),
    };
    (s, ev)
}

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
/// same to the solve's tolerance, [`static_elastic::RELATIVE_TOLERANCE`].)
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
    let (stop, stats) = fly_sampling_in_parallel(&model, o, profile, &mut samples)?;
    Ok(Trajectory {
        vehicle: vehicle.name.clone(),
        profile: profile.map(|p| p.metadata.name.clone()),
        options: o.clone(),
        modes: lay.modes,
        slosh: lay.slosh,
        samples,
        stop,
        stats,
        load_stations_m: vehicle.grid.edges.clone(),
        load_station_m: vehicle.load_station_m,
    })
}

/// The integration on this thread and the samples on another (rayon), joined by a channel in
/// time order; the samples are appended to `samples`.
fn fly_sampling_in_parallel(
    model: &Model,
    o: &FlightOptions,
    profile: Option<&WindProfile>,
    samples: &mut Vec<Sample>,
) -> Result<(StopReason, IntegrationStats), FlightError> {
    let stop = &AtomicBool::new(false);
    // the states go over in batches (fewer hand-overs), each a flat run of (t, x) rows
    const BATCH: usize = 32;
    // the integrator's and the sampler's own systems (a static-aeroelastic one keeps the
    // previous static solution of its side)
    let (integrator, sampler) = (
        FlightSystem::new(model.clone()),
        FlightSystem::new(model.clone()),
    );
    let width = 1 + integrator.integrated.len();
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
            samples.push(system.sample(0.0, &system.initial_state()).0);
            for rows in rx {
                for row in rows.chunks_exact(width) {
                    let (t, x) = (row[0], &row[1..]);
                    let (s, ev, full) = system.sample(t, x);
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

/// Integrates `system` from lift-off with the options `o` and hands the state at every
/// output time after lift-off to `sink` (time, integrated state), in order, until a stop
/// condition; returns why it stopped and the integrator's work. Stops early (with an error
/// that the caller discards) when `abandon` is set.
fn integrate(
    system: &FlightSystem,
    o: &FlightOptions,
    profile: Option<&WindProfile>,
    sink: &mut SampleSink,
    abandon: &AtomicBool,
) -> Result<(StopReason, IntegrationStats), FlightError> {
    let vehicle = system.model.vehicle;
    let tol = o.tolerances(&system.state_scales());
    let mut integ = Integrator::new(system.integrated.len(), tol, 1e-3);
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
            .step(system, &mut t, &mut x, limit)
            .map_err(|e| named(&system.integrated, e))?;
        // the profile-top stop as an event inside the step (independent of the sample rate)
        let top_at = top.and_then(|top| {
            crate::numerics::events::crossing(
                &integ,
                (t0, t),
                x[StateLayout::Z],
                StateLayout::Z,
                top,
            )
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
    for i in 0..lay.modes {
        let q = x[lay.q(i)];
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
        let xi = x[lay.xi(k)];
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
    if ev.dynamic_pressure_pa > 100.0 && ev.alpha_total_rad.abs() > amax {
        return diverged(
            "total angle of attack (rad)".into(),
            ev.alpha_total_rad,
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
