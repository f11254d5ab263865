//! A flight's settings and its result: the trajectory, a plain list of samples at a fixed
//! rate, why it ended, and why a flight could not be completed.

use crate::flight::loads;
use crate::flight::{Evaluation, Model, ModelOptions};
use crate::flight::{Plane, StateLayout, MAX_STATE};
use crate::numerics::{IntegrationError, IntegrationStats, Tolerances};
use crate::vehicle::{MAX_MODES, MAX_TANKS};
use serde::Serialize;

/// What the flight does above the top of the wind profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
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
    /// Also solve, at every sample, the static-aeroelastic equilibrium on the flight's own
    /// rigid-body and controller state ([`Trajectory::static_on_trajectory`]): the reference
    /// of the one-trajectory decomposition. Off by default (it costs a static solve per sample).
    pub static_on_trajectory: bool,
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
            static_on_trajectory: false,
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

impl std::fmt::Display for StopReason {
    /// In words, as the reports print it: "burnout", "the profile's top", "the time limit".
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            StopReason::Burnout => "burnout",
            StopReason::ProfileTop => "the profile's top",
            StopReason::TimeLimit => "the time limit",
        })
    }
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
    /// Axial compressive load P(s) at every grid edge (N, compression positive; see
    /// [`crate::flight::SampleLoads::axial_load_n`]).
    pub axial_load_distribution_n: Vec<f64>,
    /// The largest elastic slope along the body, |u'(s)| = |sum phi_i'(s) q_i| at the
    /// segment midpoints (rad; the small-deflection bound of [`crate::analysis::assess`]).
    pub peak_elastic_slope_rad: f64,
    /// The largest bending moment along the body |M| (N m, the sample's part of the
    /// envelope; [`Sample::bending_moment_distribution_n_m`] says where).
    pub peak_moment_along_body_n_m: f64,
    /// The largest extreme-fibre bending strain r |M| / EI along the body (the
    /// linear-elastic bound of [`crate::analysis::assess`]).
    pub peak_bending_strain: f64,
    /// Part of [`Sample::bending_moment_n_m`] carried by the slosh masses' motion relative
    /// to their tanks (N m, [`crate::flight::slosh_relative_moment`]); zero with the
    /// slosh frozen.
    pub slosh_relative_moment_n_m: f64,
    /// The yaw plane and the resultant loads, flown in both planes (None in the pitch
    /// plane alone).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub yaw: Option<YawSample>,
}

/// The yaw plane of one sample of a flight in both planes, and the loads of both planes
/// together. The pitch plane's fields of [`Sample`] keep the pitch plane's values.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct YawSample {
    /// Crossrange Y (m, to the left of the flight azimuth).
    pub crossrange_m: f64,
    /// Crosswind at the vehicle W_c (m/s, along +Y).
    pub crosswind_m_s: f64,
    /// Sideslip beta (rad): the yaw plane's angle of the air.
    pub sideslip_rad: f64,
    /// Total angle of attack of both planes alpha_T = atan2(|(v_a, w_a)|, u_a) (rad).
    pub total_angle_of_attack_rad: f64,
    /// Yaw attitude psi (rad, the body axis turned toward -Y).
    pub yaw_rad: f64,
    /// The body's yaw rate Omega_y (rad/s; psi' while the body has not rolled from the Euler
    /// frame and does not pitch).
    pub yaw_rate_rad_s: f64,
    /// The body's roll phi from the Euler frame of theta and psi (rad): the body's axes
    /// n_p, n_y, on which every plane's quantity is a component, are the Euler frame's
    /// rolled through phi (docs/equations.md, "The yaw plane").
    pub roll_rad: f64,
    /// The gimbal's yaw angle delta_y (rad).
    pub gimbal_rad: f64,
    /// The yaw autopilot's command (rad).
    pub gimbal_command_rad: f64,
    /// The yaw plane's modal coordinates r_i (m).
    pub modal_m: [f64; MAX_MODES],
    /// The yaw plane's slosh coordinates eta_k (m).
    pub slosh_m: [f64; MAX_TANKS],
    /// The yaw plane's bending moment at the load station by force summation (N m).
    pub bending_moment_n_m: f64,
    /// The same by the mode-displacement sum (N m).
    pub bending_moment_modal_n_m: f64,
    /// The yaw plane's bending moment by force summation at every grid edge (N m).
    pub bending_moment_distribution_n_m: Vec<f64>,
    /// Part of the yaw plane's moment at the load station carried by the slosh masses'
    /// motion relative to their tanks (N m).
    pub slosh_relative_moment_n_m: f64,
    /// The resultant bending moment at the load station |(M_pitch, M_yaw)| (N m).
    pub resultant_moment_n_m: f64,
    /// The direction of the resultant moment at the load station: the plane of the load,
    /// atan2(M_yaw, M_pitch) (degrees from the pitch plane's positive moment toward the yaw
    /// plane's).
    pub resultant_direction_deg: f64,
    /// The largest resultant moment along the body (N m).
    pub peak_resultant_along_body_n_m: f64,
    /// Its station (m from the gimbal).
    pub peak_resultant_station_m: f64,
    /// The largest extreme-fibre strain of the resultant moment along the body, r |M| / EI.
    pub peak_resultant_strain: f64,
    /// The largest resultant elastic slope along the body, |(u'_pitch, u'_yaw)| at the
    /// segment midpoints (rad; the small-deflection bound of [`crate::analysis::assess`]).
    pub peak_resultant_elastic_slope_rad: f64,
}

/// The dynamic pressure of the vehicle's own motion, q_V = rho V^2 / 2 with V its speed over
/// the ground, from which its angle of attack is a flight quantity (Pa; 1 kPa, 21 psf, is
/// V = 40 m/s at sea level, about 4 s after lift-off). Below it the vehicle stands or creeps
/// in the wind by the pad: alpha_t = atan2(-v_a, u_a) goes to -90 deg as V goes to 0 in any
/// wind, on no load worth the name (q alpha_t of a 10 m/s wind at rest is 96 Pa rad). The
/// peaks of alpha_t and q alpha_t count only the samples at or above it
/// ([`Sample::in_aerodynamic_flight`]). (The divergence check's bound of 30 deg, the end of
/// the quasi-steady aerodynamics, holds from an air's dynamic pressure of 100 Pa: a model
/// limit, not a peak.)
pub const AERODYNAMIC_FLIGHT_PA: f64 = 1_000.0;

/// The vehicle's own dynamic pressure q_V = rho V^2 / 2 (Pa) from the air's dynamic pressure
/// q = rho V_a^2 / 2 (Pa), the airspeed V_a and the speed over the ground V (m/s): q (V / V_a)^2
/// (zero in still air at rest).
fn own_dynamic_pressure_pa(dynamic_pressure_pa: f64, airspeed_m_s: f64, velocity_m_s: f64) -> f64 {
    if airspeed_m_s > 1e-9 {
        dynamic_pressure_pa * (velocity_m_s / airspeed_m_s).powi(2)
    } else {
        0.0
    }
}

impl Sample {
    /// The gimbal angle of `plane`'s axis (rad): the pitch axis's, or the yaw axis's of a
    /// sample flown in both planes (None for a sample without its yaw plane).
    pub fn gimbal_rad_in(&self, plane: Plane) -> Option<f64> {
        match plane {
            Plane::Pitch => Some(self.gimbal_rad),
            Plane::Yaw => self.yaw.as_ref().map(|y| y.gimbal_rad),
        }
    }

    /// The modal coordinates (m at the nose: q_i in pitch, r_i in yaw) and the slosh
    /// displacements (m: xi_k, eta_k) of `plane` (None for the yaw plane of a sample
    /// without it).
    pub fn elastic_coordinates_in(&self, plane: Plane) -> Option<(&[f64], &[f64])> {
        match plane {
            Plane::Pitch => Some((&self.modal_m, &self.slosh_m)),
            Plane::Yaw => self.yaw.as_ref().map(|y| (&y.modal_m[..], &y.slosh_m[..])),
        }
    }

    /// Whether the vehicle is in aerodynamic flight at this sample: its own dynamic pressure
    /// q_V = rho V^2 / 2 at least [`AERODYNAMIC_FLIGHT_PA`].
    pub fn in_aerodynamic_flight(&self) -> bool {
        own_dynamic_pressure_pa(
            self.dynamic_pressure_pa,
            self.airspeed_m_s,
            self.velocity_m_s,
        ) >= AERODYNAMIC_FLIGHT_PA
    }

    /// The bending moment's magnitude at grid edge `e` (N m): |M| in the pitch plane alone,
    /// the resultant |(M_pitch, M_yaw)| flown in both planes, taken as the sample's own
    /// loads take it ([`crate::numerics::norm2`]), so that the peaks they keep and every
    /// envelope and margin of the resultant agree to the bit.
    #[inline]
    pub fn moment_magnitude_at(&self, e: usize) -> f64 {
        let m = self.bending_moment_distribution_n_m[e];
        match &self.yaw {
            Some(y) => crate::numerics::norm2(m, y.bending_moment_distribution_n_m[e]),
            None => m.abs(),
        }
    }

    /// [`Sample::moment_magnitude_at`] at every grid edge, into `out` (one value per edge;
    /// a loop without a branch, each value to the bit).
    pub fn moment_magnitudes_into(&self, out: &mut [f64]) {
        let m = &self.bending_moment_distribution_n_m[..out.len()];
        match &self.yaw {
            Some(y) => {
                let my = &y.bending_moment_distribution_n_m[..out.len()];
                for ((o, p), y) in out.iter_mut().zip(m).zip(my) {
                    *o = crate::numerics::norm2_both_branches(*p, *y);
                }
            }
            None => {
                for (o, p) in out.iter_mut().zip(m) {
                    *o = p.abs();
                }
            }
        }
    }

    /// The bending moment's magnitude at station `station_m` of the grid edges `edges`
    /// (N m), each plane's distribution interpolated there ([`crate::flight::at_station`]).
    pub fn moment_magnitude_at_station(&self, edges: &[f64], station_m: f64) -> f64 {
        let at = |d: &[f64]| crate::flight::at_station(edges, d, station_m);
        let m = at(&self.bending_moment_distribution_n_m);
        match &self.yaw {
            Some(y) => m.hypot(at(&y.bending_moment_distribution_n_m)),
            None => m.abs(),
        }
    }

    /// The total angle of attack (rad, not negative): |alpha_total| in the pitch plane
    /// alone, alpha_T = atan2(|(v_a, w_a)|, u_a) flown in both planes.
    pub fn total_angle_of_attack_rad(&self) -> f64 {
        self.yaw
            .as_ref()
            .map_or(self.alpha_total_rad.abs(), |y| y.total_angle_of_attack_rad)
    }
}

/// A flown trajectory.
#[derive(Debug, Clone, Serialize)]
pub struct Trajectory {
    /// Vehicle name.
    pub vehicle: String,
    /// Profile name (None: calm).
    pub profile: Option<String>,
    /// The top of the profile's data (m; None: calm), where the flight ends or holds the
    /// last wind ([`AboveProfileTop`]).
    pub profile_top_m: Option<f64>,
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
    /// With [`FlightOptions::static_on_trajectory`] and elastic freedoms: at every sample,
    /// the static-aeroelastic equilibrium on this flight's own rigid-body and controller
    /// state (empty otherwise). Not in JSON.
    #[serde(skip)]
    pub static_on_trajectory: Vec<StaticOnTrajectory>,
}

impl Trajectory {
    /// The yaw plane of a flight in both planes as a flight of its own: every sample's
    /// pitch-plane fields hold the yaw plane's values (the yaw moment at the station and
    /// along the body, the yaw modes and slosh, the sideslip as the angle of attack, the
    /// yaw gimbal, the crosswind as the wind, psi as the attitude with a zero command), so
    /// that what reads a pitch-plane flight (the decomposition, the layer inspection) reads
    /// the yaw plane. None flown in the pitch plane alone.
    pub fn yaw_view(&self) -> Option<Trajectory> {
        self.samples.first()?.yaw.as_ref()?;
        let samples = self
            .samples
            .iter()
            .map(|s| {
                let y = s.yaw.as_ref().expect("every sample of a two-plane flight");
                let d = &y.bending_moment_distribution_n_m;
                Sample {
                    downrange_m: y.crossrange_m,
                    alpha_rad: 0.0,
                    alpha_wind_rad: y.sideslip_rad,
                    alpha_total_rad: y.sideslip_rad,
                    theta_rad: y.yaw_rad,
                    theta_command_rad: 0.0,
                    pitch_rate_rad_s: y.yaw_rate_rad_s,
                    gimbal_rad: y.gimbal_rad,
                    gimbal_command_rad: y.gimbal_command_rad,
                    wind_m_s: y.crosswind_m_s,
                    modal_m: y.modal_m,
                    slosh_m: y.slosh_m,
                    bending_moment_n_m: y.bending_moment_n_m,
                    bending_moment_modal_n_m: y.bending_moment_modal_n_m,
                    bending_moment_distribution_n_m: d.clone(),
                    peak_moment_along_body_n_m: d.iter().fold(0.0, |m, x| m.max(x.abs())),
                    // the strain and the slope of both planes together: the material sees
                    // the resultant moment, the small-deflection model the resultant slope
                    peak_bending_strain: y.peak_resultant_strain,
                    peak_elastic_slope_rad: y.peak_resultant_elastic_slope_rad,
                    slosh_relative_moment_n_m: y.slosh_relative_moment_n_m,
                    yaw: None,
                    axial_load_distribution_n: s.axial_load_distribution_n.clone(),
                    // the rest of the sample's fields, all plain values, copied (cloning the
                    // whole sample would copy both planes' distributions only to drop them)
                    ..*s
                }
            })
            .collect();
        // every field written out (`..self.clone()` would copy all the samples to drop them)
        let Trajectory {
            vehicle,
            profile,
            profile_top_m,
            options,
            modes,
            slosh,
            samples: _,
            stop,
            stats,
            load_stations_m,
            load_station_m,
            static_on_trajectory,
        } = self;
        Some(Trajectory {
            vehicle: vehicle.clone(),
            profile: profile.clone(),
            profile_top_m: *profile_top_m,
            options: options.clone(),
            modes: *modes,
            slosh: *slosh,
            samples,
            stop: *stop,
            stats: *stats,
            load_stations_m: load_stations_m.clone(),
            load_station_m: *load_station_m,
            static_on_trajectory: static_on_trajectory
                .iter()
                .map(|o| StaticOnTrajectory {
                    bending_moment_n_m: o.yaw_bending_moment_n_m,
                    slosh_relative_moment_n_m: o.yaw_slosh_relative_moment_n_m,
                    yaw_bending_moment_n_m: 0.0,
                    yaw_slosh_relative_moment_n_m: 0.0,
                })
                .collect(),
        })
    }
}

/// The static-aeroelastic equilibrium at one sample of a flight, on its own rigid-body and
/// controller state: the elastic and slosh coordinates solved from K z = Q(z) as the
/// static-aeroelastic reference solves them ([`crate::flight::FlightSystem`]), to
/// [`STATIC_ON_TRAJECTORY_TOLERANCE`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticOnTrajectory {
    /// Bending moment at the load station M_s1 (N m).
    pub bending_moment_n_m: f64,
    /// The part of it carried by the slosh masses' static offsets S_s1 (N m).
    pub slosh_relative_moment_n_m: f64,
    /// Flown in both planes, the yaw plane's bending moment at the load station (N m; zero
    /// in the pitch plane alone).
    pub yaw_bending_moment_n_m: f64,
    /// The yaw plane's part of it carried by the slosh masses' static offsets (N m).
    pub yaw_slosh_relative_moment_n_m: f64,
}

/// Convergence of the static solve on a flight's own state (the last Newton correction
/// relative to the solution): tighter than the reference flight's, since nothing is
/// integrated through it.
pub const STATIC_ON_TRAJECTORY_TOLERANCE: f64 = 1e-11;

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
pub(super) fn named(lay: &StateLayout, e: IntegrationError) -> FlightError {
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

pub(super) fn state_name(lay: &StateLayout, i: usize) -> String {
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
    if lay.yaw && i >= lay.pitch_len() {
        let yaw_names = [
            "crossrange Y",
            "yaw-normal velocity w",
            "yaw attitude psi",
            "yaw rate",
        ];
        if i < lay.r(0) {
            return yaw_names[i - lay.pitch_len()].into();
        }
        for m in 0..lay.modes {
            if i == lay.r(m) {
                return format!("yaw bending mode {} coordinate r{}", m + 1, m + 1);
            }
            if i == lay.r_dot(m) {
                return format!("yaw bending mode {} rate", m + 1);
            }
        }
        for k in 0..lay.slosh {
            if i == lay.eta(k) {
                return format!("slosh mass {} yaw displacement", k + 1);
            }
            if i == lay.eta_dot(k) {
                return format!("slosh mass {} yaw velocity", k + 1);
            }
        }
        if i == lay.roll() {
            return "body roll phi from the Euler frame".into();
        }
        return "yaw controller state".into();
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
    let v = model.vehicle;
    // the loads take the extra angles of penetration the evaluation's pass took
    let mut angles = Vec::with_capacity(v.grid.len());
    let ev = model.evaluate_keeping_angles(t, x, &mut dx[..x.len()], Some(&mut angles));
    let kept = (angles.len() == v.grid.len()).then_some(&angles[..]);
    let lay = model.layout;
    let yaw_view = ev.yaw_view();
    let station = v.load_station_m;
    let (bm, bm_yaw) = match &yaw_view {
        Some(yv) => {
            let (pitch, yaw) = loads::sample_loads_in_planes((&ev, yv), station, kept);
            (pitch, Some(yaw))
        }
        None => (loads::sample_loads_kept(&ev, station, kept), None),
    };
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
    let yaw = yaw_view
        .zip(bm_yaw)
        .map(|(yv, yaw_loads)| yaw_sample(model, x, (&ev, &yv), (&bm, yaw_loads)));
    let w = if lay.yaw { x[lay.w()] } else { 0.0 };
    let s = Sample {
        time_s: t,
        downrange_m: x[StateLayout::X],
        altitude_m: x[StateLayout::Z],
        velocity_m_s: u.hypot(vv).hypot(w),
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
        axial_load_distribution_n: bm.axial_load_n,
        peak_moment_along_body_n_m: bm.peak_moment_n_m,
        peak_bending_strain: bm.peak_strain,
        peak_elastic_slope_rad: bm.peak_elastic_slope_rad,
        slosh_relative_moment_n_m: crate::flight::slosh_relative_moment(&ev, v.load_station_m),
        yaw,
    };
    (s, ev)
}

/// The yaw plane's part of the sample at state `x` of `model` flown in both planes, of the
/// evaluation `ev` and its yaw view `yv`, with the pitch plane's loads `pitch` and the yaw
/// plane's `bm` (with the resultant's peaks).
fn yaw_sample(
    model: &Model,
    x: &[f64],
    (ev, yv): (&Evaluation, &Evaluation),
    (pitch, bm): (&loads::SampleLoads, loads::YawLoads),
) -> YawSample {
    let (lay, v) = (model.layout, model.vehicle);
    let mut modal = [0.0; MAX_MODES];
    for (i, m) in modal.iter_mut().enumerate().take(lay.modes) {
        *m = x[lay.r(i)];
    }
    let mut slosh = [0.0; MAX_TANKS];
    for (k, e) in slosh.iter_mut().enumerate().take(lay.slosh) {
        *e = x[lay.eta(k)];
    }
    let (mp, my) = (pitch.at_station_n_m, bm.at_station_n_m);
    let y = ev.yaw.as_ref().expect("a yaw view has a yaw plane");
    YawSample {
        crossrange_m: x[lay.crossrange()],
        crosswind_m_s: y.crosswind_m_s,
        sideslip_rad: y.sideslip_rad,
        total_angle_of_attack_rad: ev.total_angle_of_attack_rad,
        yaw_rad: x[lay.psi()],
        yaw_rate_rad_s: x[lay.psi_dot()],
        roll_rad: x[lay.roll()],
        gimbal_rad: y.control.gimbal_rad,
        gimbal_command_rad: y.control.gimbal_command_rad,
        modal_m: modal,
        slosh_m: slosh,
        bending_moment_n_m: my,
        bending_moment_modal_n_m: bm.modal_at_station_n_m,
        slosh_relative_moment_n_m: crate::flight::slosh_relative_moment(yv, v.load_station_m),
        bending_moment_distribution_n_m: bm.distribution_n_m,
        resultant_moment_n_m: mp.hypot(my),
        resultant_direction_deg: my.atan2(mp).to_degrees(),
        peak_resultant_along_body_n_m: bm.peak_resultant_n_m,
        peak_resultant_station_m: bm.peak_resultant_station_m,
        peak_resultant_strain: bm.peak_resultant_strain,
        peak_resultant_elastic_slope_rad: bm.peak_resultant_elastic_slope_rad,
    }
}
