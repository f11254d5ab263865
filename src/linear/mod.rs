//! Frozen-time linear analysis: the equations of motion linearized about the flown
//! trajectory at chosen flight times, with the vehicle's coefficients held at that time.
//!
//! # The linear model
//!
//! At a flight time t the pure derivative [`Model::evaluate`] is differentiated about the
//! flight's state x_ref(t) with the time argument held at t (mass, inertia, modes, slosh,
//! thrust, pitch program: the vehicle as it is at t). The altitude, downrange distance and
//! axial velocity are held too (the atmosphere, Mach number and airspeed of t): they change
//! over tens of seconds, the pitch-plane freedoms over a second or less. What remains is
//!
//! ```text
//! x' = A x + B u,    y = C x + D u
//! x = [v, theta, theta', q_1..q_n, q_1'..q_n', xi_1..xi_m, xi_1'..xi_m', b, b', e, delta, delta']
//! u = [W (wind speed at the vehicle, m/s, tailwind positive), u_a (rad)]
//! y = [theta_f, theta_f', delta, alpha_t, beta_c, M(s_load), M(s_0) .. M(s_N)]
//! ```
//!
//! (perturbations about the reference, SI units). With the loop **open at the actuator
//! input** ([`Loop::OpenAtActuator`]) u_a drives the shaping filter in place of the
//! autopilot command beta_c, which stays an output: the loop transfer function is
//! L(s) = -beta_c(s) / u_a(s) ([`response::loop_transfer`]). With the loop **closed**
//! ([`Loop::Closed`]) u_a is a command added to beta_c.
//!
//! # The derivatives
//!
//! Central differences with scaled steps: column j of [A B] and [C D] is
//! (f(x + h_j e_j) - f(x - h_j e_j)) / (2 h_j) with h_j = epsilon max(|x_j|, s_j), s_j the
//! state's typical size ([`Model::state_scales`]: 10 m/s for v, 1 rad, 0.1 rad/s, 1 cm for
//! q_i, ...) and epsilon = [`LinearizeOptions::relative_step`] (1e-5 by default: the
//! truncation error epsilon^2 and the round-off 1e-16/epsilon are both below 1e-9 of each
//! entry). The derivative check ([`analysis::DerivativeCheck`]) repeats the linearization
//! with a second step and reports the largest differences of the matrices and of the
//! eigenvalues.
//!
//! At rest in calm air (the lift-off state, airspeed below [`AT_REST_AIRSPEED_M_S`]) the
//! aerodynamic forces, all of second order in the airspeed, have zero derivatives; the
//! differences are then taken with the aerodynamics off, as the angle of attack
//! atan2(-v_a, u_a) has a corner at zero airspeed that a difference would straddle.
//!
//! The outputs come from the same evaluation: the gyros' readings and the gimbal angle from
//! [`crate::flight::Evaluation::control`], the angle of attack, and the bending moment
//! by force summation ([`crate::flight::loads::bending_moments`]), which depends on the
//! accelerations and so on the wind directly (a D term).

pub mod analysis;
pub mod margins;
pub mod modes;
pub mod response;
pub mod robustness;

use crate::control::CONTROL_STATES;
use crate::flight::loads;
use crate::flight::{FlightError, FlightOptions};
use crate::flight::{Model, StateLayout};
use crate::numerics::integrate::Integrator;
use crate::vehicle::Vehicle;
use crate::wind::WindProfile;
use nalgebra::DMatrix;
use serde::Serialize;

/// Index of the wind input W (m/s).
pub const INPUT_WIND: usize = 0;
/// Index of the actuator input u_a (rad): the filter's drive with the loop open, a command
/// added to the autopilot's with it closed.
pub const INPUT_ACTUATOR: usize = 1;
/// Index of the sensed attitude theta_f (rad).
pub const OUTPUT_SENSED_ATTITUDE: usize = 0;
/// Index of the sensed rate theta_f' (rad/s).
pub const OUTPUT_SENSED_RATE: usize = 1;
/// Index of the gimbal angle delta (rad).
pub const OUTPUT_GIMBAL: usize = 2;
/// Index of the total angle of attack alpha_t (rad).
pub const OUTPUT_ALPHA: usize = 3;
/// Index of the autopilot command beta_c (rad).
pub const OUTPUT_COMMAND: usize = 4;
/// Index of the bending moment at the load station (N m).
pub const OUTPUT_LOAD_MOMENT: usize = 5;
/// Index of the bending moment at the first grid edge (s = 0); edge e is this plus e.
pub const OUTPUT_MOMENT_ALONG_BODY: usize = 6;

/// Below this reference airspeed (m/s) the linearization takes the aerodynamic
/// derivatives as zero (module documentation).
pub const AT_REST_AIRSPEED_M_S: f64 = 1e-3;

/// Where the autopilot loop is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Loop {
    /// The autopilot drives the actuator; input u_a is added to its command.
    Closed,
    /// The loop is broken at the actuator input: u_a drives the filter, beta_c is an output.
    OpenAtActuator,
}

/// The freedom a state belongs to (and the label of an eigenvalue it dominates).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Freedom {
    /// The lateral drift of the rigid body (the normal velocity v).
    Drift,
    /// The rigid body's attitude (theta, theta'): the short-period / attitude-loop mode.
    ShortPeriod,
    /// Bending mode i (0-based).
    Bending(usize),
    /// Slosh mass k (0-based).
    Slosh(usize),
    /// The shaping filter (b, b').
    Filter,
    /// The actuator (e, delta, delta').
    Actuator,
}

impl Freedom {
    /// The label: "rigid/drift", "short period", "bending 1", "slosh 2", "filter", "actuator".
    pub fn label(&self) -> String {
        match self {
            Freedom::Drift => "rigid/drift".into(),
            Freedom::ShortPeriod => "short period".into(),
            Freedom::Bending(i) => format!("bending {}", i + 1),
            Freedom::Slosh(k) => format!("slosh {}", k + 1),
            Freedom::Filter => "filter".into(),
            Freedom::Actuator => "actuator".into(),
        }
    }
}

impl Serialize for Freedom {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.label())
    }
}

/// How the linearization is done.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinearizeOptions {
    /// epsilon: each step is epsilon max(|x_j|, s_j), s_j the state's typical size.
    pub relative_step: f64,
    /// Open or closed loop.
    pub loop_: Loop,
}

impl Default for LinearizeOptions {
    fn default() -> Self {
        LinearizeOptions {
            relative_step: 1e-5,
            loop_: Loop::Closed,
        }
    }
}

/// A linear time-invariant model x' = A x + B u, y = C x + D u, with its names.
#[derive(Debug, Clone)]
pub struct StateSpace {
    /// The frozen flight time t (s).
    pub time_s: f64,
    /// Open or closed loop.
    pub loop_: Loop,
    /// A (n x n).
    pub a: DMatrix<f64>,
    /// B (n x 2).
    pub b: DMatrix<f64>,
    /// C (p x n).
    pub c: DMatrix<f64>,
    /// D (p x 2).
    pub d: DMatrix<f64>,
    /// State names with units, e.g. "q1 (m)".
    pub state_names: Vec<String>,
    /// Input names with units.
    pub input_names: Vec<String>,
    /// Output names with units.
    pub output_names: Vec<String>,
    /// The freedom of each state.
    pub freedoms: Vec<Freedom>,
    /// Index of each state in the model's full state vector.
    pub state_index: Vec<usize>,
    /// The stations of the bending-moment outputs along the body (m), edge by edge.
    pub moment_stations_m: Vec<f64>,
    /// The full reference state x_ref(t) linearized about.
    pub reference_state: Vec<f64>,
    /// The Hessenberg form of A, B and C for the frequency responses, made at the first
    /// response ([`response::response_all`]).
    pub(crate) hessenberg: std::sync::OnceLock<response::HessenbergForm>,
}

impl StateSpace {
    /// Number of states.
    pub fn states(&self) -> usize {
        self.a.nrows()
    }

    /// The index of the state of `freedom` (its displacement first), if present.
    pub fn find(&self, freedom: Freedom) -> Option<usize> {
        self.freedoms.iter().position(|f| *f == freedom)
    }

    /// Closes the loop of an open-loop model: u_a = beta_c + r with r the new input
    /// ([`INPUT_ACTUATOR`]). With beta_c = C_b x + D_bw W + D_ba u_a, the actuator input is
    /// u_a = (C_b x + D_bw W + r) / (1 - D_ba), substituted in the state and output
    /// equations. A closed model is returned as it is.
    pub fn close_loop(&self) -> StateSpace {
        if self.loop_ == Loop::Closed {
            return self.clone();
        }
        let n = self.states();
        let p = self.c.nrows();
        let k = 1.0 / (1.0 - self.d[(OUTPUT_COMMAND, INPUT_ACTUATOR)]);
        let cb = self.c.row(OUTPUT_COMMAND).into_owned() * k; // 1 x n
        let dbw = self.d[(OUTPUT_COMMAND, INPUT_WIND)] * k;
        let ba = self.b.column(INPUT_ACTUATOR).into_owned(); // n x 1
        let da = self.d.column(INPUT_ACTUATOR).into_owned(); // p x 1
        let a = &self.a + &ba * &cb;
        let c = &self.c + &da * &cb;
        let mut b = DMatrix::zeros(n, 2);
        let mut d = DMatrix::zeros(p, 2);
        for r in 0..n {
            b[(r, INPUT_WIND)] = self.b[(r, INPUT_WIND)] + ba[r] * dbw;
            b[(r, INPUT_ACTUATOR)] = ba[r] * k;
        }
        for r in 0..p {
            d[(r, INPUT_WIND)] = self.d[(r, INPUT_WIND)] + da[r] * dbw;
            d[(r, INPUT_ACTUATOR)] = da[r] * k;
        }
        let mut input_names = self.input_names.clone();
        input_names[INPUT_ACTUATOR] = "command added to beta_c (rad)".into();
        StateSpace {
            a,
            b,
            c,
            d,
            loop_: Loop::Closed,
            input_names,
            hessenberg: std::sync::OnceLock::new(),
            ..self.clone()
        }
    }
}

/// The states of the linear model: indices into the full state and their names.
fn linear_states(lay: &StateLayout) -> Vec<(usize, String, Freedom)> {
    let mut s = vec![
        (StateLayout::V, "v (m/s)".to_string(), Freedom::Drift),
        (
            StateLayout::THETA,
            "theta (rad)".to_string(),
            Freedom::ShortPeriod,
        ),
        (
            StateLayout::THETA_DOT,
            "theta' (rad/s)".to_string(),
            Freedom::ShortPeriod,
        ),
    ];
    for i in 0..lay.modes {
        s.push((lay.q(i), format!("q{} (m)", i + 1), Freedom::Bending(i)));
    }
    for i in 0..lay.modes {
        s.push((
            lay.q_dot(i),
            format!("q{}' (m/s)", i + 1),
            Freedom::Bending(i),
        ));
    }
    for k in 0..lay.slosh {
        s.push((lay.xi(k), format!("xi{} (m)", k + 1), Freedom::Slosh(k)));
    }
    for k in 0..lay.slosh {
        s.push((
            lay.xi_dot(k),
            format!("xi{}' (m/s)", k + 1),
            Freedom::Slosh(k),
        ));
    }
    let c0 = lay.control();
    let names = [
        ("filter b (rad)", Freedom::Filter),
        ("filter b' (rad/s)", Freedom::Filter),
        ("actuator lag e (rad)", Freedom::Actuator),
        ("gimbal delta (rad)", Freedom::Actuator),
        ("gimbal rate delta' (rad/s)", Freedom::Actuator),
    ];
    for (c, (name, f)) in names.iter().enumerate().take(CONTROL_STATES) {
        s.push((c0 + c, name.to_string(), *f));
    }
    s
}

/// The outputs y of `model` at (t, x) (see the module documentation for the order).
pub fn outputs(model: &Model, t: f64, x: &[f64], dx: &mut [f64]) -> Vec<f64> {
    let ev = model.evaluate(t, x, dx);
    let bm = loads::bending_moments(&ev);
    let v = model.vehicle;
    let mut y = Vec::with_capacity(OUTPUT_MOMENT_ALONG_BODY + bm.force_summation_n_m.len());
    y.push(ev.control.sensed_attitude_rad);
    y.push(ev.control.sensed_rate_rad_s);
    y.push(ev.control.gimbal_rad);
    y.push(ev.alpha_total_rad);
    y.push(ev.control.gimbal_command_rad);
    y.push(loads::at_station(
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
