//! Frozen-time linear analysis: the equations of motion linearized about the flown
//! trajectory at chosen flight times, with the vehicle's coefficients held at that time.
//!
//! # The linear model
//!
//! At a flight time t the pure derivative [`Model::evaluate`](crate::flight::Model::evaluate) is differentiated about the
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
//! state's typical size ([`Model::state_scales`](crate::flight::Model::state_scales): 10 m/s for v, 1 rad, 0.1 rad/s, 1 cm for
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
//! # The yaw plane
//!
//! Flown in both planes (`WindMode::Vector`), [`linearize_plane`] linearizes the yaw plane's
//! loop about the same reference states: its states [w, psi, psi', r_i, r_i', eta_k,
//! eta_k', b, b', e, delta_y, delta_y'] (in the order of the pitch plane's, each with its
//! pitch partner's [`Freedom`]), the pitch plane's held at the reference; its inputs the
//! crosswind W_c added at every altitude
//! ([`Model::crosswind_offset_m_s`](crate::flight::Model::crosswind_offset_m_s)) and the
//! yaw actuator input (the yaw loop opened at its own actuator,
//! [`Model::yaw_actuator_input_rad`](crate::flight::Model::yaw_actuator_input_rad)); its
//! outputs the yaw plane's sensed attitude psi_f and rate, gimbal angle delta_y, sideslip
//! beta, command beta_cy and bending moments ([`outputs_of_plane`]). Without a crosswind the
//! reference's yaw states are zero and the planes are uncoupled to first order;
//! [`plane_coupling`] measures what the two per-plane models leave out.
//! [`analyse_state`] analyses the yaw loop as the pitch loop ([`YawAnalysis`]) and compares
//! the two planes' A ([`PlaneDifference`]): equal in vertical flight in calm air; pitched
//! over, the normal gravity has the same derivative g sin(theta) in both planes, and the
//! planes differ by the second-order terms at the pitch plane's gravity-turn reference and
//! by the wind's geometry.
//!
//! The outputs come from the same evaluation: the gyros' readings and the gimbal angle from
//! [`crate::flight::Evaluation::control`], the angle of attack, and the bending moment
//! by force summation ([`crate::flight::bending_moments`]), which depends on the
//! accelerations and so on the wind directly (a D term).

mod analysis;
mod linearize;
mod margins;
mod modes;
mod response;
mod robustness;
mod state_space;

pub use crate::flight::Plane;
pub use analysis::{
    analyse, analyse_state, eigenvalue_difference, matrices_dir, write_matrices, write_outputs,
    AnalysisOptions, DerivativeCheck, DifferingEntry, Matrices, PlaneAnalysis, PlaneDifference,
    StabilityReport, TimeAnalysis, Times, WindToMoment, YawAnalysis, PLANE_DIFFERENCE_FLOOR,
};
pub use linearize::{
    linearize, linearize_open, linearize_open_plane, linearize_plane, map_state, outputs,
    outputs_of_plane, plane_coupling, reference_states, reference_states_within, PlaneCoupling,
    DEFAULT_RELATIVE_STEP, HIGHEST_FREQUENCY_HZ, LOWEST_FREQUENCY_HZ,
};
pub use margins::{
    check_flight, check_flight_at, group_shortfalls, loops, loops_of_plane,
    smallest_flexible_gain_margin_db, times_every, ControlMargins, Loops, Shortfall,
    ShortfallGroup,
};
pub use modes::{eigenvalues, find, modes, Mode};
pub use response::{
    bode, crossings, label_crossings, log_grid, loop_margins, loop_transfer, mode_stabilization,
    phase_margin_of, refine_peak, response, response_all, Bode, Crossing, MarginCriteria, Margins,
    ModeStabilization, Stabilization,
};
pub use robustness::{robustness, Parameter, RobustnessRow};
pub use state_space::{
    Freedom, HessenbergForm, LinearizeOptions, Loop, StateSpace, AT_REST_AIRSPEED_M_S,
    INPUT_ACTUATOR, INPUT_WIND, OUTPUT_ALPHA, OUTPUT_COMMAND, OUTPUT_GIMBAL, OUTPUT_LOAD_MOMENT,
    OUTPUT_MOMENT_ALONG_BODY, OUTPUT_SENSED_ATTITUDE, OUTPUT_SENSED_RATE,
};
