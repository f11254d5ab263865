//! The linear model: x' = A x + B u, y = C x + D u, its inputs, outputs and freedoms.

use crate::control::CONTROL_STATES;
use crate::flight::{Plane, StateLayout};
use nalgebra::DMatrix;
use serde::Serialize;

use nalgebra::Complex;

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
    /// The plane whose loop this is: the pitch plane, or flown in both planes the yaw
    /// plane (its states w, psi, psi', r_i, eta_k and the yaw controller's; its inputs the
    /// crosswind W_c and the yaw actuator input; its outputs the yaw plane's).
    pub plane: Plane,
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
    pub(crate) hessenberg: std::sync::OnceLock<HessenbergForm>,
}

impl StateSpace {
    /// The model's Hessenberg form, made at the first call and kept.
    pub(super) fn hessenberg_form(&self) -> &HessenbergForm {
        self.hessenberg.get_or_init(|| HessenbergForm::of(self))
    }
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

/// The states of `plane`'s linear model (indices into the full state, names, freedoms), in the same order in both planes (so that the two
/// planes' matrices compare entry by entry): pitch [v, theta, theta', q_i, q_i', xi_k,
/// xi_k', b, b', e, delta, delta'], yaw [w, psi, psi', r_i, r_i', eta_k, eta_k', and the yaw
/// controller's b, b', e, delta, delta'], each with the freedom of its pitch partner.
pub(super) fn linear_states_of(lay: &StateLayout, plane: Plane) -> Vec<(usize, String, Freedom)> {
    let yaw = plane == Plane::Yaw;
    let (w, att, rate, q, qd, xi, xid, c0) = if yaw {
        (
            lay.w(),
            lay.psi(),
            lay.psi_dot(),
            lay.r(0),
            lay.r_dot(0),
            lay.eta(0),
            lay.eta_dot(0),
            lay.yaw_control(),
        )
    } else {
        (
            StateLayout::V,
            StateLayout::THETA,
            StateLayout::THETA_DOT,
            lay.q(0),
            lay.q_dot(0),
            lay.xi(0),
            lay.xi_dot(0),
            lay.control(),
        )
    };
    let (vn, an, mn, sn) = if yaw {
        ("w", "psi", "r", "eta")
    } else {
        ("v", "theta", "q", "xi")
    };
    let mut s = vec![
        (w, format!("{vn} (m/s)"), Freedom::Drift),
        (att, format!("{an} (rad)"), Freedom::ShortPeriod),
        (rate, format!("{an}' (rad/s)"), Freedom::ShortPeriod),
    ];
    for i in 0..lay.modes {
        s.push((q + i, format!("{mn}{} (m)", i + 1), Freedom::Bending(i)));
    }
    for i in 0..lay.modes {
        s.push((qd + i, format!("{mn}{}' (m/s)", i + 1), Freedom::Bending(i)));
    }
    for k in 0..lay.slosh {
        s.push((xi + k, format!("{sn}{} (m)", k + 1), Freedom::Slosh(k)));
    }
    for k in 0..lay.slosh {
        s.push((xid + k, format!("{sn}{}' (m/s)", k + 1), Freedom::Slosh(k)));
    }
    let names = [
        ("filter b (rad)", Freedom::Filter),
        ("filter b' (rad/s)", Freedom::Filter),
        ("actuator lag e (rad)", Freedom::Actuator),
        ("gimbal delta (rad)", Freedom::Actuator),
        ("gimbal rate delta' (rad/s)", Freedom::Actuator),
    ];
    let prefix = if yaw { "yaw " } else { "" };
    for (c, (name, f)) in names.iter().enumerate().take(CONTROL_STATES) {
        s.push((c0 + c, format!("{prefix}{name}"), *f));
    }
    s
}

/// A model's A, B and C in Hessenberg form: A = Q H Q^T with H upper Hessenberg and Q
/// orthogonal (nalgebra's Householder reduction), kept with Q^T B and C Q, so that
/// G(j w) = C Q (j w I - H)^-1 Q^T B + D costs O(n^2) a frequency instead of the O(n^3)
/// of a full factorization of j w I - A.
#[derive(Debug, Clone)]
pub struct HessenbergForm {
    h: DMatrix<f64>,
    qtb: DMatrix<f64>,
    pub(super) cq: DMatrix<f64>,
}

impl HessenbergForm {
    pub(super) fn of(ss: &StateSpace) -> HessenbergForm {
        let (q, h) = nalgebra::linalg::Hessenberg::new(ss.a.clone()).unpack();
        HessenbergForm {
            qtb: q.transpose() * &ss.b,
            cq: &ss.c * &q,
            h,
        }
    }

    /// (j w I - H)^-1 r for the column `input` of Q^T B, by Gaussian elimination with
    /// partial pivoting between neighbouring rows (all a Hessenberg matrix needs); `None`
    /// when a pivot vanishes (w on an undamped pole).
    pub(super) fn solve(&self, w: f64, input: usize) -> Option<Vec<Complex<f64>>> {
        let n = self.h.nrows();
        let mut m: Vec<Complex<f64>> = Vec::with_capacity(n * n);
        for r in 0..n {
            for c in 0..n {
                let d = if r == c { w } else { 0.0 };
                m.push(Complex::new(-self.h[(r, c)], d));
            }
        }
        let mut y: Vec<Complex<f64>> = (0..n)
            .map(|r| Complex::new(self.qtb[(r, input)], 0.0))
            .collect();
        for k in 0..n.saturating_sub(1) {
            if m[(k + 1) * n + k].norm() > m[k * n + k].norm() {
                for c in k..n {
                    m.swap(k * n + c, (k + 1) * n + c);
                }
                y.swap(k, k + 1);
            }
            let p = m[k * n + k];
            if p.norm() == 0.0 {
                return None;
            }
            let l = m[(k + 1) * n + k] / p;
            if l.norm() != 0.0 {
                for c in k..n {
                    let v = m[k * n + c];
                    m[(k + 1) * n + c] -= l * v;
                }
                let v = y[k];
                y[k + 1] -= l * v;
            }
        }
        for k in (0..n).rev() {
            let mut v = y[k];
            for c in k + 1..n {
                v -= m[k * n + c] * y[c];
            }
            let p = m[k * n + k];
            if p.norm() == 0.0 {
                return None;
            }
            y[k] = v / p;
        }
        if y.iter().all(|v| v.re.is_finite() && v.im.is_finite()) {
            Some(y)
        } else {
            None
        }
    }
}
