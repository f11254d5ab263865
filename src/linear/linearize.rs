//! The linearization about the flight: central differences of the model's derivatives and
//! outputs at reference states of the flight.

use crate::control::CONTROL_STATES;
use crate::flight::{at_station, bending_moments};
use crate::flight::{FlightError, FlightOptions};
use crate::flight::{Model, StateLayout};
use crate::numerics::Integrator;
use crate::vehicle::Vehicle;
use crate::wind::WindProfile;
use nalgebra::DMatrix;

use super::state_space::*;

/// The outputs y of `model` at (t, x) (see the module documentation for the order).
pub fn outputs(model: &Model, t: f64, x: &[f64], dx: &mut [f64]) -> Vec<f64> {
    let ev = model.evaluate(t, x, dx);
    let bm = bending_moments(&ev);
    let v = model.vehicle;
    let mut y = Vec::with_capacity(OUTPUT_MOMENT_ALONG_BODY + bm.force_summation_n_m.len());
    y.push(ev.control.sensed_attitude_rad);
    y.push(ev.control.sensed_rate_rad_s);
    y.push(ev.control.gimbal_rad);
    y.push(ev.alpha_total_rad);
    y.push(ev.control.gimbal_command_rad);
    y.push(at_station(
        &v.grid.edges,
        &bm.force_summation_n_m,
        v.load_station_m,
    ));
    y.extend_from_slice(&bm.force_summation_n_m);
    y
}

/// The names of the outputs of a vehicle with grid edges `edges` and load station `load`.
fn output_names(edges: &[f64], load: f64) -> Vec<String> {
    let mut n = vec![
        "sensed attitude theta_f (rad)".to_string(),
        "sensed rate theta_f' (rad/s)".to_string(),
        "gimbal angle delta (rad)".to_string(),
        "angle of attack alpha_t (rad)".to_string(),
        "autopilot command beta_c (rad)".to_string(),
        format!("bending moment at the load station {load:.2} m (N m)"),
    ];
    for s in edges {
        n.push(format!("bending moment at {s:.2} m (N m)"));
    }
    n
}

/// Linearizes `model` about the full state `x_ref` at flight time `t` (time frozen),
/// by central differences with scaled steps (module documentation). The returned model
/// has the loop open or closed as `options.loop_` asks (closed: [`StateSpace::close_loop`]
/// of the open-loop linearization).
pub fn linearize(model: &Model, x_ref: &[f64], t: f64, options: &LinearizeOptions) -> StateSpace {
    let lay = model.layout;
    let states = linear_states(&lay);
    let n = states.len();
    let scales = model.state_scales();
    let eps = options.relative_step;
    let nf = lay.len();
    // the reference command: with the loop open at the actuator, the filter is driven by
    // the command the autopilot gives at the reference
    let mut dx = vec![0.0; nf];
    let ev_ref = model.evaluate(t, x_ref, &mut dx);
    let beta_ref = ev_ref.control.gimbal_command_rad;
    let mut open = model.clone();
    open.actuator_input_rad = Some(beta_ref);
    // at rest in calm air (lift-off) every aerodynamic force is of second order in the
    // airspeed, so its derivatives are zero; the differences would straddle the corner of
    // the angle of attack at zero airspeed and return O(h) instead
    if ev_ref.airspeed_m_s < AT_REST_AIRSPEED_M_S {
        open.options.aerodynamics = false;
    }
    let w_ref = open.wind_offset_m_s;
    let y_len = outputs(&open, t, x_ref, &mut dx).len();

    let mut a = DMatrix::zeros(n, n);
    let mut b = DMatrix::zeros(n, 2);
    let mut c = DMatrix::zeros(y_len, n);
    let mut d = DMatrix::zeros(y_len, 2);
    let (mut dp, mut dm) = (vec![0.0; nf], vec![0.0; nf]);
    // one central difference: the state-derivative and output columns
    let mut central = |mp: &Model, xp: &[f64], mm: &Model, xm: &[f64], h: f64| {
        let yp = outputs(mp, t, xp, &mut dp);
        let ym = outputs(mm, t, xm, &mut dm);
        let fcol: Vec<f64> = states
            .iter()
            .map(|(fi, _, _)| (dp[*fi] - dm[*fi]) / (2.0 * h))
            .collect();
        let ycol: Vec<f64> = (0..y_len).map(|r| (yp[r] - ym[r]) / (2.0 * h)).collect();
        (fcol, ycol)
    };
    for (j, (fi, _, _)) in states.iter().enumerate() {
        let h = eps * x_ref[*fi].abs().max(scales[*fi]);
        let (mut xp, mut xm) = (x_ref.to_vec(), x_ref.to_vec());
        xp[*fi] += h;
        xm[*fi] -= h;
        let (fcol, ycol) = central(&open, &xp, &open, &xm, h);
        a.set_column(j, &nalgebra::DVector::from_vec(fcol));
        c.set_column(j, &nalgebra::DVector::from_vec(ycol));
    }
    // inputs: the wind (typical size 10 m/s) and the actuator input (0.01 rad)
    let h = eps * 10.0;
    let (mut mp, mut mm) = (open.clone(), open.clone());
    mp.wind_offset_m_s = w_ref + h;
    mm.wind_offset_m_s = w_ref - h;
    let (fcol, ycol) = central(&mp, x_ref, &mm, x_ref, h);
    b.set_column(INPUT_WIND, &nalgebra::DVector::from_vec(fcol));
    d.set_column(INPUT_WIND, &nalgebra::DVector::from_vec(ycol));
    let h = eps * beta_ref.abs().max(0.01);
    let (mut mp, mut mm) = (open.clone(), open.clone());
    mp.actuator_input_rad = Some(beta_ref + h);
    mm.actuator_input_rad = Some(beta_ref - h);
    let (fcol, ycol) = central(&mp, x_ref, &mm, x_ref, h);
    b.set_column(INPUT_ACTUATOR, &nalgebra::DVector::from_vec(fcol));
    d.set_column(INPUT_ACTUATOR, &nalgebra::DVector::from_vec(ycol));
    let v = model.vehicle;
    let ss = StateSpace {
        time_s: t,
        loop_: Loop::OpenAtActuator,
        a,
        b,
        c,
        d,
        state_names: states.iter().map(|s| s.1.clone()).collect(),
        input_names: vec!["wind W (m/s)".into(), "actuator input u_a (rad)".into()],
        output_names: output_names(&v.grid.edges, v.load_station_m),
        freedoms: states.iter().map(|s| s.2).collect(),
        state_index: states.iter().map(|s| s.0).collect(),
        moment_stations_m: v.grid.edges.clone(),
        reference_state: x_ref.to_vec(),
        hessenberg: std::sync::OnceLock::new(),
    };
    match options.loop_ {
        Loop::OpenAtActuator => ss,
        Loop::Closed => ss.close_loop(),
    }
}

/// The same full state for a model with another layout (e.g. the rigid model of a flexible
/// flight's state): the rigid, controller and common modal/slosh states copied, the rest
/// zero.
pub fn map_state(from: &StateLayout, x: &[f64], to: &StateLayout) -> Vec<f64> {
    let mut y = vec![0.0; to.len()];
    y[..6].copy_from_slice(&x[..6]);
    for i in 0..from.modes.min(to.modes) {
        y[to.q(i)] = x[from.q(i)];
        y[to.q_dot(i)] = x[from.q_dot(i)];
    }
    for k in 0..from.slosh.min(to.slosh) {
        y[to.xi(k)] = x[from.xi(k)];
        y[to.xi_dot(k)] = x[from.xi_dot(k)];
    }
    for c in 0..CONTROL_STATES {
        y[to.control() + c] = x[from.control() + c];
    }
    y
}

/// The full states of the flight of `vehicle` through `profile` with `options` at the
/// flight times `times` (any order; each inside the flight), by the same integration as
/// [`crate::flight::fly`] (dense output between the adaptive steps). Returns
/// [`FlightError::Options`] for a time outside the flight (negative, past burnout or the
/// time limit, or past the top of the profile when the flight ends there).
pub fn reference_states(
    vehicle: &Vehicle,
    profile: Option<&WindProfile>,
    options: &FlightOptions,
    times: &[f64],
) -> Result<Vec<Vec<f64>>, FlightError> {
    Ok(
        reference_states_within(vehicle, profile, options, times, true)?
            .into_iter()
            .map(|(_, x)| x)
            .collect(),
    )
}

/// As [`reference_states`], returning (time, state) pairs in increasing time; with
/// `strict` false the times outside the flight are dropped instead of failing.
pub fn reference_states_within(
    vehicle: &Vehicle,
    profile: Option<&WindProfile>,
    options: &FlightOptions,
    times: &[f64],
    strict: bool,
) -> Result<Vec<(f64, Vec<f64>)>, FlightError> {
    let o = options;
    let model = Model::new(vehicle, profile, o.model);
    let end_time = if o.model.thrust {
        o.time_limit_s.min(vehicle.burn_time_s)
    } else {
        o.time_limit_s
    };
    let mut list = Vec::with_capacity(times.len());
    for &t in times {
        if !(t >= 0.0 && t <= end_time) {
            if strict {
                return Err(FlightError::Options(format!(
                    "analysis time {t} s is outside the flight (0 to {end_time:.1} s)"
                )));
            }
            continue;
        }
        list.push(t);
    }
    list.sort_by(|a, b| a.total_cmp(b));
    let tol = o.tolerances(&model.state_scales());
    let top = match (profile, o.above_profile_top) {
        (Some(p), crate::flight::AboveProfileTop::End) => Some(p.top_m()),
        _ => None,
    };
    let mut integ = Integrator::new(model.layout.len(), tol, 1e-3);
    let mut x = model.initial_state();
    let mut t = 0.0;
    let tv = vehicle.control.vertical_until_s;
    let mut out = Vec::with_capacity(list.len());
    let mut next = 0;
    while next < list.len() {
        let want = list[next];
        if want <= t + 1e-12 {
            let mut xs = x.clone();
            if (want - t).abs() > 1e-12 {
                integ.interpolate(want, &mut xs);
            }
            if let Some(top) = top {
                if xs[StateLayout::Z] > top {
                    if strict {
                        return Err(FlightError::Options(format!(
                            "analysis time {want} s is after the flight left the top of the \
                             profile ({top:.0} m)"
                        )));
                    }
                    break;
                }
            }
            out.push((want, xs));
            next += 1;
            continue;
        }
        let limit = if t < tv && tv < end_time {
            tv
        } else {
            end_time
        };
        integ.step(&model, &mut t, &mut x, limit)?;
    }
    Ok(out)
}

/// The linear model of `m` at the state `x` and time `t`, the loop open at the actuator,
/// by central differences of relative step `eps`.
pub fn linearize_open(m: &Model, x: &[f64], t: f64, eps: f64) -> StateSpace {
    linearize(
        m,
        x,
        t,
        &LinearizeOptions {
            relative_step: eps,
            loop_: Loop::OpenAtActuator,
        },
    )
}

/// The default relative step of the linearization (epsilon of [`LinearizeOptions`]).
pub const DEFAULT_RELATIVE_STEP: f64 = 1e-5;
/// The lowest frequency of the responses and of the margin search (Hz).
pub const LOWEST_FREQUENCY_HZ: f64 = 0.002;
/// The highest frequency of the responses and of the margin search (Hz).
pub const HIGHEST_FREQUENCY_HZ: f64 = 50.0;
