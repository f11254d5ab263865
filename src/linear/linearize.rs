//! The linearization about the flight: central differences of the model's derivatives and
//! outputs at reference states of the flight.

use crate::control::CONTROL_STATES;
use crate::flight::{at_station, bending_moments};
use crate::flight::{FlightError, FlightOptions};
use crate::flight::{Model, Plane, StateLayout};
use crate::numerics::Integrator;
use crate::vehicle::Vehicle;
use crate::wind::WindProfile;
use nalgebra::DMatrix;
use serde::Serialize;

use super::state_space::*;

/// The outputs y of `model` at (t, x) (see the module documentation for the order).
pub fn outputs(model: &Model, t: f64, x: &[f64], dx: &mut [f64]) -> Vec<f64> {
    outputs_of_plane(model, t, x, dx, Plane::Pitch)
}

/// The outputs y of `plane` of `model` at (t, x), in the order of the pitch plane's
/// (module documentation): the yaw plane's sensed attitude psi_f and rate psi_f', its gimbal
/// angle delta_y, the sideslip beta, its autopilot command beta_cy and its bending moments
/// (about the axis normal to the yaw plane, [`crate::flight::Evaluation::yaw_view`]).
///
/// # Panics
///
/// For the yaw plane of a model flown in the pitch plane alone.
pub fn outputs_of_plane(
    model: &Model,
    t: f64,
    x: &[f64],
    dx: &mut [f64],
    plane: Plane,
) -> Vec<f64> {
    let ev = model.evaluate(t, x, dx);
    let ev = match plane {
        Plane::Pitch => ev,
        Plane::Yaw => ev
            .yaw_view()
            .expect("the yaw plane's outputs need a model flown in both planes"),
    };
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

/// The names of the outputs of `plane` of a vehicle with grid edges `edges` and load
/// station `load`.
fn output_names(edges: &[f64], load: f64, plane: Plane) -> Vec<String> {
    let mut n = match plane {
        Plane::Pitch => vec![
            "sensed attitude theta_f (rad)".to_string(),
            "sensed rate theta_f' (rad/s)".to_string(),
            "gimbal angle delta (rad)".to_string(),
            "angle of attack alpha_t (rad)".to_string(),
            "autopilot command beta_c (rad)".to_string(),
            format!("bending moment at the load station {load:.2} m (N m)"),
        ],
        Plane::Yaw => vec![
            "sensed attitude psi_f (rad)".to_string(),
            "sensed rate psi_f' (rad/s)".to_string(),
            "gimbal angle delta_y (rad)".to_string(),
            "sideslip beta (rad)".to_string(),
            "autopilot command beta_cy (rad)".to_string(),
            format!("bending moment at the load station {load:.2} m (N m, yaw plane)"),
        ],
    };
    let plane_note = if plane == Plane::Yaw {
        ", yaw plane"
    } else {
        ""
    };
    for s in edges {
        n.push(format!("bending moment at {s:.2} m (N m{plane_note})"));
    }
    n
}

/// The autopilot's outputs of `plane` in the evaluation `ev`.
fn control_of(ev: &crate::flight::Evaluation, plane: Plane) -> crate::control::ControlOutput {
    match plane {
        Plane::Pitch => ev.control,
        Plane::Yaw => {
            ev.yaw
                .as_ref()
                .expect("the yaw plane's linearization needs a model flown in both planes")
                .control
        }
    }
}

/// The actuator input (rad) of `plane`'s loop opened at its actuator ([`Model::actuator_input_rad`],
/// [`Model::yaw_actuator_input_rad`]).
fn set_actuator_input(m: &mut Model, plane: Plane, u: f64) {
    match plane {
        Plane::Pitch => m.actuator_input_rad = Some(u),
        Plane::Yaw => m.yaw_actuator_input_rad = Some(u),
    }
}

/// The wind input of `plane` (m/s): the wind offset in pitch, the crosswind offset in yaw.
fn wind_input<'m>(m: &'m mut Model, plane: Plane) -> &'m mut f64 {
    match plane {
        Plane::Pitch => &mut m.wind_offset_m_s,
        Plane::Yaw => &mut m.crosswind_offset_m_s,
    }
}

/// Linearizes `model` about the full state `x_ref` at flight time `t` (time frozen),
/// by central differences with scaled steps (module documentation). The returned model
/// has the loop open or closed as `options.loop_` asks (closed: [`StateSpace::close_loop`]
/// of the open-loop linearization). The pitch plane ([`linearize_plane`]).
pub fn linearize(model: &Model, x_ref: &[f64], t: f64, options: &LinearizeOptions) -> StateSpace {
    linearize_plane(model, x_ref, t, options, Plane::Pitch)
}

/// Linearizes the loop of `plane` of `model` about `x_ref` at `t`, as [`linearize`] does
/// the pitch plane's: the yaw plane's states (w, psi, psi', r_i, r_i', eta_k, eta_k', its
/// controller) differenced with the pitch plane's held at the reference, its loop opened at
/// its own actuator input ([`Model::yaw_actuator_input_rad`]; the pitch loop stays as it is
/// flown), its wind input the crosswind W_c ([`Model::crosswind_offset_m_s`]), its outputs
/// [`outputs_of_plane`]. With no crosswind the reference's yaw states are zero and the
/// planes are uncoupled to first order (every coupling term is a product of the two
/// planes' perturbations, or of a perturbation and a yaw state); with a crosswind the
/// pitch-yaw coupling blocks are left out of both planes' models.
///
/// # Panics
///
/// For the yaw plane of a model flown in the pitch plane alone.
pub fn linearize_plane(
    model: &Model,
    x_ref: &[f64],
    t: f64,
    options: &LinearizeOptions,
    plane: Plane,
) -> StateSpace {
    let lay = model.layout;
    assert!(
        plane == Plane::Pitch || lay.yaw,
        "the yaw plane's linearization needs a model flown in both planes"
    );
    let states = linear_states_of(&lay, plane);
    let n = states.len();
    let scales = model.state_scales();
    let eps = options.relative_step;
    let nf = lay.len();
    // the reference command: with the loop open at the actuator, the filter is driven by
    // the command the autopilot gives at the reference
    let mut dx = vec![0.0; nf];
    let ev_ref = model.evaluate(t, x_ref, &mut dx);
    let beta_ref = control_of(&ev_ref, plane).gimbal_command_rad;
    let mut open = model.clone();
    set_actuator_input(&mut open, plane, beta_ref);
    // at rest in calm air (lift-off) every aerodynamic force is of second order in the
    // airspeed, so its derivatives are zero; the differences would straddle the corner of
    // the angle of attack at zero airspeed and return O(h) instead
    if ev_ref.airspeed_m_s < AT_REST_AIRSPEED_M_S {
        open.options.aerodynamics = false;
    }
    let w_ref = *wind_input(&mut open, plane);
    let y_len = outputs_of_plane(&open, t, x_ref, &mut dx, plane).len();

    let mut a = DMatrix::zeros(n, n);
    let mut b = DMatrix::zeros(n, 2);
    let mut c = DMatrix::zeros(y_len, n);
    let mut d = DMatrix::zeros(y_len, 2);
    let (mut dp, mut dm) = (vec![0.0; nf], vec![0.0; nf]);
    // one central difference: the state-derivative and output columns
    let mut central = |mp: &Model, xp: &[f64], mm: &Model, xm: &[f64], h: f64| {
        let yp = outputs_of_plane(mp, t, xp, &mut dp, plane);
        let ym = outputs_of_plane(mm, t, xm, &mut dm, plane);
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
    *wind_input(&mut mp, plane) = w_ref + h;
    *wind_input(&mut mm, plane) = w_ref - h;
    let (fcol, ycol) = central(&mp, x_ref, &mm, x_ref, h);
    b.set_column(INPUT_WIND, &nalgebra::DVector::from_vec(fcol));
    d.set_column(INPUT_WIND, &nalgebra::DVector::from_vec(ycol));
    let h = eps * beta_ref.abs().max(0.01);
    let (mut mp, mut mm) = (open.clone(), open.clone());
    set_actuator_input(&mut mp, plane, beta_ref + h);
    set_actuator_input(&mut mm, plane, beta_ref - h);
    let (fcol, ycol) = central(&mp, x_ref, &mm, x_ref, h);
    b.set_column(INPUT_ACTUATOR, &nalgebra::DVector::from_vec(fcol));
    d.set_column(INPUT_ACTUATOR, &nalgebra::DVector::from_vec(ycol));
    let v = model.vehicle;
    let input_names = match plane {
        Plane::Pitch => vec!["wind W (m/s)".into(), "actuator input u_a (rad)".into()],
        Plane::Yaw => vec![
            "crosswind W_c (m/s)".into(),
            "yaw actuator input u_ay (rad)".into(),
        ],
    };
    let ss = StateSpace {
        time_s: t,
        loop_: Loop::OpenAtActuator,
        plane,
        a,
        b,
        c,
        d,
        state_names: states.iter().map(|s| s.1.clone()).collect(),
        input_names,
        output_names: output_names(&v.grid.edges, v.load_station_m, plane),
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

/// How strongly the two planes' linear models couple at one reference state of a flight in
/// both planes: the entries of the state derivative's Jacobian that the per-plane models
/// of [`linearize_plane`] leave out, one plane's rates by the other plane's states.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PlaneCoupling {
    /// The largest |d(pitch state's rate)/d(yaw state)| over the largest |A| entry of its
    /// row of the pitch plane's model.
    pub pitch_by_yaw: f64,
    /// The largest |d(yaw state's rate)/d(pitch state)| over the largest |A| entry of its
    /// row of the yaw plane's model.
    pub yaw_by_pitch: f64,
}

/// The coupling of the planes of `model` at `x_ref` and `t` (relative step `eps`, both
/// loops open at their actuator inputs as in [`linearize_plane`]), measured against the two
/// planes' own open-loop models `pitch` and `yaw` of the same state. Without a crosswind the
/// reference's yaw states are zero and every coupling entry is zero to round-off (each
/// coupling term is a product of a perturbation and a yaw state or of two perturbations).
pub fn plane_coupling(
    model: &Model,
    x_ref: &[f64],
    t: f64,
    eps: f64,
    (pitch, yaw): (&StateSpace, &StateSpace),
) -> PlaneCoupling {
    let nf = model.layout.len();
    let mut dx = vec![0.0; nf];
    let ev_ref = model.evaluate(t, x_ref, &mut dx);
    let mut open = model.clone();
    for plane in [Plane::Pitch, Plane::Yaw] {
        let beta = control_of(&ev_ref, plane).gimbal_command_rad;
        set_actuator_input(&mut open, plane, beta);
    }
    if ev_ref.airspeed_m_s < AT_REST_AIRSPEED_M_S {
        open.options.aerodynamics = false;
    }
    let scales = model.state_scales();
    let (mut dp, mut dm) = (vec![0.0; nf], vec![0.0; nf]);
    // the largest |d(rate of a row of `rows`)/d(state of `columns`)| over its row's scale
    let mut largest = |rows: &StateSpace, columns: &StateSpace| {
        let row_scale: Vec<f64> = (0..rows.states())
            .map(|r| rows.a.row(r).amax().max(1e-300))
            .collect();
        let mut m: f64 = 0.0;
        for &fj in &columns.state_index {
            let h = eps * x_ref[fj].abs().max(scales[fj]);
            let (mut xp, mut xm) = (x_ref.to_vec(), x_ref.to_vec());
            xp[fj] += h;
            xm[fj] -= h;
            open.evaluate(t, &xp, &mut dp);
            open.evaluate(t, &xm, &mut dm);
            for (r, &fr) in rows.state_index.iter().enumerate() {
                m = m.max(((dp[fr] - dm[fr]) / (2.0 * h)).abs() / row_scale[r]);
            }
        }
        m
    };
    PlaneCoupling {
        pitch_by_yaw: largest(pitch, yaw),
        yaw_by_pitch: largest(yaw, pitch),
    }
}

/// The same full state for a model with another layout (e.g. the rigid model of a flexible
/// flight's state): the rigid, controller and common modal/slosh states copied (of both
/// planes when both layouts fly both), the rest zero.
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
    if from.yaw && to.yaw {
        for j in 0..4 {
            y[to.crossrange() + j] = x[from.crossrange() + j];
        }
        for i in 0..from.modes.min(to.modes) {
            y[to.r(i)] = x[from.r(i)];
            y[to.r_dot(i)] = x[from.r_dot(i)];
        }
        for k in 0..from.slosh.min(to.slosh) {
            y[to.eta(k)] = x[from.eta(k)];
            y[to.eta_dot(k)] = x[from.eta_dot(k)];
        }
        for c in 0..CONTROL_STATES {
            y[to.yaw_control() + c] = x[from.yaw_control() + c];
        }
        y[to.roll()] = x[from.roll()];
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
/// by central differences of relative step `eps` (the pitch plane).
pub fn linearize_open(m: &Model, x: &[f64], t: f64, eps: f64) -> StateSpace {
    linearize_open_plane(m, x, t, eps, Plane::Pitch)
}

/// [`linearize_open`] of the loop of `plane` ([`linearize_plane`]).
pub fn linearize_open_plane(m: &Model, x: &[f64], t: f64, eps: f64, plane: Plane) -> StateSpace {
    linearize_plane(
        m,
        x,
        t,
        &LinearizeOptions {
            relative_step: eps,
            loop_: Loop::OpenAtActuator,
        },
        plane,
    )
}

/// The default relative step of the linearization (epsilon of [`LinearizeOptions`]).
pub const DEFAULT_RELATIVE_STEP: f64 = 1e-5;
/// The lowest frequency of the responses and of the margin search (Hz).
pub const LOWEST_FREQUENCY_HZ: f64 = 0.002;
/// The highest frequency of the responses and of the margin search (Hz).
pub const HIGHEST_FREQUENCY_HZ: f64 = 50.0;
