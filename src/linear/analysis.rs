//! The analysis along the flight: at each chosen time, the closed-loop eigenvalues with
//! their labels, the rigid loop's margins, the gain or phase stabilization of each bending
//! and slosh mode, the wind-to-bending-moment frequency response (also against the
//! altitude wavelength), and the check of the derivatives with a second step; the table,
//! the JSON and the matrices as CSV.

use super::margins;
pub use super::margins::times_every;
pub use super::margins::Shortfall;
use super::modes::{self, Mode};
use super::response::{self, Bode, MarginCriteria, Margins, ModeStabilization};
use super::{
    linearize_open_plane, reference_states_within, Loop, StateSpace, DEFAULT_RELATIVE_STEP,
    HIGHEST_FREQUENCY_HZ, INPUT_WIND, LOWEST_FREQUENCY_HZ, OUTPUT_LOAD_MOMENT,
    OUTPUT_MOMENT_ALONG_BODY,
};
use crate::flight::{FlightError, FlightOptions};
use crate::flight::{Model, Plane, StateLayout};
use crate::io::write_atomic;
use crate::vehicle::Vehicle;
use crate::wind::WindProfile;
use nalgebra::DMatrix;
use serde::Serialize;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

/// Settings of the analysis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AnalysisOptions {
    /// The step of the linearization (epsilon of [`LinearizeOptions`](super::LinearizeOptions)).
    pub relative_step: f64,
    /// The second step, for the check of the derivatives.
    pub second_relative_step: f64,
    /// Lowest frequency of the responses and of the margin search (Hz).
    pub lowest_frequency_hz: f64,
    /// Highest frequency (Hz).
    pub highest_frequency_hz: f64,
    /// Points of the Bode diagrams.
    pub bode_points: usize,
    /// The criteria the margins are judged by.
    pub criteria: MarginCriteria,
}

impl Default for AnalysisOptions {
    fn default() -> Self {
        AnalysisOptions {
            relative_step: DEFAULT_RELATIVE_STEP,
            second_relative_step: 1e-4,
            lowest_frequency_hz: LOWEST_FREQUENCY_HZ,
            highest_frequency_hz: HIGHEST_FREQUENCY_HZ,
            bode_points: 400,
            criteria: MarginCriteria::default(),
        }
    }
}

/// How closely two linearizations with different steps agree.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DerivativeCheck {
    /// The step used.
    pub relative_step: f64,
    /// The second step.
    pub second_relative_step: f64,
    /// Largest |lambda_1 - lambda_2| / |lambda_1| over the closed-loop eigenvalues.
    pub eigenvalue_relative_difference: f64,
    /// Largest |A_1 - A_2| entry over the largest |A_1| entry of its row.
    pub matrix_relative_difference: f64,
}

/// The wind-to-bending-moment frequency response at the load station.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WindToMoment {
    /// The load station (m).
    pub station_m: f64,
    /// The vertical speed used for the wavelengths (m/s).
    pub vertical_speed_m_s: f64,
    /// Frequency (Hz).
    pub frequency_hz: Vec<f64>,
    /// Altitude wavelength lambda = vertical speed / f (m): the thickness of a wind layer
    /// cycle the vehicle crosses in one period.
    pub wavelength_m: Vec<f64>,
    /// |G| (N m per m/s).
    pub magnitude_n_m_per_m_s: Vec<f64>,
    /// arg G (deg, unwrapped).
    pub phase_deg: Vec<f64>,
    /// |G| at the lowest frequency of the diagram (N m per m/s): the quasi-steady answer
    /// (at zero frequency the lateral drift follows the wind and the load vanishes).
    pub low_frequency_n_m_per_m_s: f64,
    /// The peak |G| (N m per m/s), located on the exact response: every local maximum of
    /// the diagram's grid and every closed-loop oscillatory mode refined by a
    /// golden-section search to 1e-7 relative in frequency ([`response::refine_peak`]).
    pub peak_n_m_per_m_s: f64,
    /// Its frequency (Hz).
    pub peak_frequency_hz: f64,
    /// Its wavelength (m).
    pub peak_wavelength_m: f64,
    /// |G| at the peak frequency along the body, at each grid edge (N m per m/s).
    pub along_body_at_peak_n_m_per_m_s: Vec<f64>,
    /// The grid edges (m).
    pub stations_m: Vec<f64>,
}

/// A matrix set for the JSON: names and rows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Matrices {
    /// Open or closed loop.
    pub loop_: Loop,
    /// State names.
    pub states: Vec<String>,
    /// Input names.
    pub inputs: Vec<String>,
    /// Output names.
    pub outputs: Vec<String>,
    /// A, row by row.
    pub a: Vec<Vec<f64>>,
    /// B.
    pub b: Vec<Vec<f64>>,
    /// C.
    pub c: Vec<Vec<f64>>,
    /// D.
    pub d: Vec<Vec<f64>>,
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|r| m.row(r).iter().copied().collect())
        .collect()
}

impl Matrices {
    /// The matrices of `ss`.
    pub fn of(ss: &StateSpace) -> Matrices {
        Matrices {
            loop_: ss.loop_,
            states: ss.state_names.clone(),
            inputs: ss.input_names.clone(),
            outputs: ss.output_names.clone(),
            a: rows(&ss.a),
            b: rows(&ss.b),
            c: rows(&ss.c),
            d: rows(&ss.d),
        }
    }
}

/// The analysis at one flight time.
#[derive(Debug, Clone, Serialize)]
pub struct TimeAnalysis {
    /// Flight time t (s).
    pub time_s: f64,
    /// Altitude (m).
    pub altitude_m: f64,
    /// Airspeed (m/s).
    pub airspeed_m_s: f64,
    /// Mach number.
    pub mach: f64,
    /// Dynamic pressure (Pa).
    pub dynamic_pressure_pa: f64,
    /// Vertical speed (m/s).
    pub vertical_speed_m_s: f64,
    /// No closed-loop eigenvalue lies in the right half plane (an eigenvalue within 1e-8 of
    /// the largest's size of the imaginary axis counts as neutral: the free lateral drift
    /// of the vehicle at rest on the pad).
    pub stable: bool,
    /// The closed-loop eigenvalues with their labels.
    pub closed_loop_modes: Vec<Mode>,
    /// The eigenvalues of the open loop (broken at the actuator input).
    pub open_loop_modes: Vec<Mode>,
    /// Margins of the rigid loop (bending and slosh frozen).
    pub rigid_loop: Margins,
    /// Crossings of the full (flexible) loop, each labelled with what it belongs to
    /// ([`response::label_crossings`]).
    pub flexible_loop: Margins,
    /// Gain or phase stabilization of each bending and slosh mode.
    pub mode_stabilization: Vec<ModeStabilization>,
    /// Every criterion of [`AnalysisOptions::criteria`] this time fails, and a closed loop
    /// that is unstable (empty: the loop meets them all).
    pub shortfalls: Vec<Shortfall>,
    /// Wind to bending moment at the load station.
    pub wind_to_moment: WindToMoment,
    /// Bode diagram of the full loop L.
    pub loop_bode: Bode,
    /// Bode diagram of the rigid loop.
    pub rigid_loop_bode: Bode,
    /// The derivative check.
    pub derivative_check: DerivativeCheck,
    /// The closed-loop matrices.
    pub closed_loop: Matrices,
    /// The matrices of the loop open at the actuator input.
    pub open_loop: Matrices,
    /// The matrices of the rigid loop, open at the actuator input.
    pub rigid_open_loop: Matrices,
    /// The linear models (for the CSV export; not in the JSON).
    #[serde(skip)]
    pub models: [StateSpace; 3],
    /// Flown in both planes (the vector wind): the yaw plane's loop, analysed as the pitch
    /// plane's is, and how its linear model differs from the pitch plane's (None, and not
    /// in the JSON, flown in the pitch plane alone).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub yaw: Option<Box<YawAnalysis>>,
}

/// The analysis of one plane's loop at one flight time: what [`TimeAnalysis`] holds of the
/// pitch plane, for the yaw plane ([`YawAnalysis`]).
#[derive(Debug, Clone, Serialize)]
pub struct PlaneAnalysis {
    /// No closed-loop eigenvalue grows ([`TimeAnalysis::stable`]).
    pub stable: bool,
    /// The closed-loop eigenvalues with their labels.
    pub closed_loop_modes: Vec<Mode>,
    /// The eigenvalues of the open loop (broken at the plane's actuator input).
    pub open_loop_modes: Vec<Mode>,
    /// Margins of the rigid loop (bending and slosh frozen).
    pub rigid_loop: Margins,
    /// Crossings of the flexible loop, each labelled with what it belongs to.
    pub flexible_loop: Margins,
    /// Gain or phase stabilization of each bending and slosh mode.
    pub mode_stabilization: Vec<ModeStabilization>,
    /// Every criterion the plane's loop fails at this time (empty: it meets them all).
    pub shortfalls: Vec<Shortfall>,
    /// The plane's wind (the crosswind W_c in yaw) to its bending moment at the load
    /// station.
    pub wind_to_moment: WindToMoment,
    /// Bode diagram of the flexible loop L.
    pub loop_bode: Bode,
    /// Bode diagram of the rigid loop.
    pub rigid_loop_bode: Bode,
    /// The derivative check.
    pub derivative_check: DerivativeCheck,
    /// The closed-loop matrices.
    pub closed_loop: Matrices,
    /// The matrices of the loop open at the actuator input.
    pub open_loop: Matrices,
    /// The matrices of the rigid loop, open at the actuator input.
    pub rigid_open_loop: Matrices,
    /// The linear models (closed, open, rigid open; for the CSV export, not in the JSON).
    #[serde(skip)]
    pub models: [StateSpace; 3],
}

/// The yaw plane at one flight time of a flight in both planes: its loop (opened at the
/// yaw actuator's input, its wind input the crosswind W_c, its outputs the yaw plane's:
/// [`super::linearize_plane`]) analysed as the pitch plane's, and how its linear model
/// differs from the pitch plane's.
#[derive(Debug, Clone, Serialize)]
pub struct YawAnalysis {
    /// The yaw plane's analysis.
    #[serde(flatten)]
    pub plane: PlaneAnalysis,
    /// Its open-loop A against the pitch plane's.
    pub difference_from_pitch: PlaneDifference,
    /// What the two per-plane models leave out: the coupling of the planes at this
    /// reference (zero to round-off without a crosswind).
    pub coupling: super::PlaneCoupling,
}

/// How the yaw plane's open-loop A differs from the pitch plane's at one flight time, the
/// states of both in the same order ([w, psi, psi', r_i, ...] against [v, theta, theta',
/// q_i, ...]). The yaw plane is the pitch plane's equations turned 90 degrees about the
/// vertical: in vertical flight in calm air the two are equal. Pitched over, the normal
/// gravity, -g cos(theta) in pitch and g sin(psi) sin(theta) in yaw, has the same
/// derivative g sin(theta) in both planes (about psi = 0), so that the entry dv'/dtheta it
/// gives is the same, and it gives no other (the axial gravity's variation -g cos(theta)
/// with theta acts on the axial velocity u, held); what differs is
///
/// - the terms of second order in the states at the pitch plane's gravity-turn reference,
///   which the yaw plane's (its states zero without a crosswind) does not carry: the pitch
///   rate theta', the trim angle of attack and gimbal angle, the static deflections of the
///   modes and slosh masses (about 1e-6 of their rows in calm air);
/// - in wind, the wind's geometry: its normal component turns alike in both planes
///   (dv_a/dtheta = dw_a/dpsi = W cos(theta)), its axial component by W sin(theta) with
///   theta but by the crosswind W_c with psi (through the trim angle of attack: the theta
///   column), and the stations' altitudes of the gust penetration turn with theta alone.
///
/// (The wind inputs differ too, in B: the tailwind's normal component is W sin(theta), the
/// crosswind is normal to the body.)
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlaneDifference {
    /// The rigid-body states' names, pitch / yaw: "v / w (m/s)", "theta / psi (rad)",
    /// "theta' / psi' (rad/s)".
    pub rigid_states: [String; 3],
    /// The pitch plane's rigid-body block of A: rows d/dt of (v, theta, theta'), columns
    /// (v, theta, theta') (SI units: 1/s, m/s^2 per rad, ...).
    pub pitch_rigid: [[f64; 3]; 3],
    /// The yaw plane's: rows d/dt of (w, psi, psi'), columns (w, psi, psi').
    pub yaw_rigid: [[f64; 3]; 3],
    /// yaw_rigid - pitch_rigid.
    pub yaw_minus_pitch_rigid: [[f64; 3]; 3],
    /// Every entry of A (the whole open loop, rigid block included) whose difference exceeds
    /// [`PLANE_DIFFERENCE_FLOOR`] of the largest |A| entry of its row in the pitch plane:
    /// (row state, column state, pitch value, yaw value), largest relative difference first.
    pub differing_entries: Vec<DifferingEntry>,
    /// The largest |A_yaw - A_pitch| entry over the largest |A_pitch| entry of its row.
    pub largest_relative_difference: f64,
}

/// One entry of A in which the planes differ ([`PlaneDifference::differing_entries`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DifferingEntry {
    /// The row: d/dt of this state (the pitch plane's name).
    pub row: String,
    /// The column: the derivative by this state (the pitch plane's name).
    pub column: String,
    /// A_pitch there.
    pub pitch: f64,
    /// A_yaw there.
    pub yaw: f64,
    /// |A_yaw - A_pitch| over the largest |A_pitch| entry of the row.
    pub relative_difference: f64,
}

/// Below this share of its row's largest entry a difference of the two planes' A is taken
/// as the linearization's round-off (the central differences are good to about 1e-9 of
/// each entry: [`super::DerivativeCheck`]).
pub const PLANE_DIFFERENCE_FLOOR: f64 = 1e-7;

impl PlaneDifference {
    /// The difference of the yaw plane's open loop `yaw` from the pitch plane's `pitch`
    /// (two linearizations of one model at one state, [`super::linearize_plane`]).
    pub fn of(pitch: &StateSpace, yaw: &StateSpace) -> PlaneDifference {
        let block = |ss: &StateSpace| {
            let mut m = [[0.0; 3]; 3];
            for (r, row) in m.iter_mut().enumerate() {
                for (c, v) in row.iter_mut().enumerate() {
                    *v = ss.a[(r, c)];
                }
            }
            m
        };
        let (p, y) = (block(pitch), block(yaw));
        let mut d = [[0.0; 3]; 3];
        for r in 0..3 {
            for c in 0..3 {
                d[r][c] = y[r][c] - p[r][c];
            }
        }
        let mut entries = Vec::new();
        let mut largest: f64 = 0.0;
        for r in 0..pitch.a.nrows() {
            let scale = pitch.a.row(r).amax().max(1e-300);
            for c in 0..pitch.a.ncols() {
                let (a, b) = (pitch.a[(r, c)], yaw.a[(r, c)]);
                let rel = (b - a).abs() / scale;
                largest = largest.max(rel);
                if rel > PLANE_DIFFERENCE_FLOOR {
                    entries.push(DifferingEntry {
                        row: pitch.state_names[r].clone(),
                        column: pitch.state_names[c].clone(),
                        pitch: a,
                        yaw: b,
                        relative_difference: rel,
                    });
                }
            }
        }
        entries.sort_by(|a, b| b.relative_difference.total_cmp(&a.relative_difference));
        let names = |i: usize| format!("{} / {}", pitch.state_names[i], yaw.state_names[i]);
        PlaneDifference {
            rigid_states: [names(0), names(1), names(2)],
            pitch_rigid: p,
            yaw_rigid: y,
            yaw_minus_pitch_rigid: d,
            differing_entries: entries,
            largest_relative_difference: largest,
        }
    }
}

#[derive(Debug, Clone, Serialize)]
pub struct StabilityReport {
    /// Vehicle name.
    pub vehicle: String,
    /// Profile name (None: calm air).
    pub profile: Option<String>,
    /// The settings.
    pub options: AnalysisOptions,
    /// One analysis per time.
    pub times: Vec<TimeAnalysis>,
    /// The robustness of the verdict under dispersions, when asked for
    /// ([`super::robustness::robustness`], at the same times).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub robustness: Option<Vec<super::robustness::RobustnessRow>>,
}

/// Largest |lambda_1 - lambda_2| / |lambda_1|, pairing each eigenvalue of `a` with the
/// nearest of `b`; an eigenvalue smaller than 1e-8 of the largest (a free integrator, such
/// as the lateral drift at rest) is measured against that instead of its own size.
pub fn eigenvalue_difference(a: &[Mode], b: &[Mode]) -> f64 {
    let floor = 1e-8 * a.iter().map(|m| m.eigenvalue().norm()).fold(0.0, f64::max);
    a.iter()
        .map(|m| {
            let l = m.eigenvalue();
            b.iter()
                .map(|n| (n.eigenvalue() - l).norm())
                .fold(f64::INFINITY, f64::min)
                / l.norm().max(floor).max(1e-300)
        })
        .fold(0.0, f64::max)
}

/// The check of the derivatives: the open loop `open` (at the options' relative step,
/// closed-loop modes `cl_modes`) against a second linearization at the second step.
fn derivative_check(
    model: &Model,
    x: &[f64],
    t: f64,
    options: &AnalysisOptions,
    open: &StateSpace,
    cl_modes: &[Mode],
) -> Result<DerivativeCheck, String> {
    let open2 = linearize_open_plane(model, x, t, options.second_relative_step, open.plane);
    let cl2 = modes::modes(&open2.close_loop())
        .ok_or_else(|| format!("t = {t} s: the eigenvalue iteration did not converge"))?;
    let mut mat_diff: f64 = 0.0;
    for r in 0..open.a.nrows() {
        let scale = open.a.row(r).amax().max(1e-300);
        for c in 0..open.a.ncols() {
            mat_diff = mat_diff.max((open.a[(r, c)] - open2.a[(r, c)]).abs() / scale);
        }
    }
    Ok(DerivativeCheck {
        relative_step: options.relative_step,
        second_relative_step: options.second_relative_step,
        eigenvalue_relative_difference: eigenvalue_difference(cl_modes, &cl2),
        matrix_relative_difference: mat_diff,
    })
}

/// The wind-to-bending-moment response of the closed loop `closed` over the frequencies
/// `grid` (Hz), at vertical speed `vz` (the wavelengths): at the load station of `model`,
/// and along the body at the peak frequency.
fn wind_to_moment(
    model: &Model,
    closed: &StateSpace,
    cl_modes: &[Mode],
    grid: &[f64],
    vz: f64,
) -> WindToMoment {
    let g = response::bode(grid, |w| {
        response::response(closed, INPUT_WIND, OUTPUT_LOAD_MOMENT, w)
    });
    let (fpk, peak) = refined_peak(closed, grid, &g.magnitude, cl_modes);
    let along = response::response_all(closed, INPUT_WIND, 2.0 * PI * fpk)
        .map(|y| {
            y[OUTPUT_MOMENT_ALONG_BODY..]
                .iter()
                .map(|c| c.norm())
                .collect()
        })
        .unwrap_or_default();
    let wavelength = |f: f64| vz.abs() / f;
    WindToMoment {
        station_m: model.vehicle.load_station_m,
        vertical_speed_m_s: vz,
        wavelength_m: grid.iter().map(|&f| wavelength(f)).collect(),
        low_frequency_n_m_per_m_s: g.magnitude.first().copied().unwrap_or(0.0),
        peak_n_m_per_m_s: peak,
        peak_frequency_hz: fpk,
        peak_wavelength_m: wavelength(fpk),
        along_body_at_peak_n_m_per_m_s: along,
        stations_m: closed.moment_stations_m.clone(),
        frequency_hz: g.frequency_hz,
        magnitude_n_m_per_m_s: g.magnitude,
        phase_deg: g.phase_deg,
    }
}

/// The peak of the wind-to-moment response of `closed` at the load station: each local
/// maximum of `magnitude` (on `grid`, Hz) refined between its neighbours, and each
/// oscillatory closed-loop mode of `cl_modes` inside the grid refined within
/// f (1 +- max(3 zeta, 0.005)), by [`response::refine_peak`] to 1e-7 relative; the largest:
/// (frequency (Hz), |G|).
fn refined_peak(
    closed: &StateSpace,
    grid: &[f64],
    magnitude: &[f64],
    cl_modes: &[Mode],
) -> (f64, f64) {
    let g =
        |f: f64| response::response(closed, INPUT_WIND, OUTPUT_LOAD_MOMENT, 2.0 * PI * f).norm();
    let n = grid.len().min(magnitude.len());
    if n == 0 {
        return (0.0, 0.0);
    }
    let mut brackets = Vec::new();
    for i in 0..n {
        let left = i == 0 || magnitude[i] >= magnitude[i - 1];
        let right = i + 1 == n || magnitude[i] >= magnitude[i + 1];
        if left && right {
            brackets.push((grid[i.saturating_sub(1)], grid[(i + 1).min(n - 1)]));
        }
    }
    for m in cl_modes {
        let f = m.damped_frequency_hz;
        if m.imag_rad_s > 0.0 && f > grid[0] && f < grid[n - 1] {
            let b = (3.0 * m.damping_ratio.abs()).max(0.005);
            brackets.push((
                (f * (1.0 - b)).max(grid[0]),
                (f * (1.0 + b)).min(grid[n - 1]),
            ));
        }
    }
    brackets
        .into_iter()
        .filter(|(a, b)| b > a)
        .map(|(a, b)| response::refine_peak(g, a, b, 1e-7))
        .chain(std::iter::once((grid[0], magnitude[0])))
        .filter(|(_, v)| v.is_finite())
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((grid[0], 0.0))
}

/// Analyses the loop of `plane` of `model` at the full state `x` and time `t`, the
/// responses on the frequencies `grid` (Hz), the wavelengths at the vertical speed `vz`
/// (m/s).
fn analyse_plane(
    model: &Model,
    x: &[f64],
    t: f64,
    options: &AnalysisOptions,
    plane: Plane,
    (grid, vz): (&[f64], f64),
) -> Result<PlaneAnalysis, String> {
    let (lo, hi) = (options.lowest_frequency_hz, options.highest_frequency_hz);
    let l = margins::loops_of_plane(
        model,
        x,
        t,
        options.relative_step,
        (lo, hi),
        &options.criteria,
        plane,
    )?;
    let check = derivative_check(model, x, t, options, &l.open, &l.closed_loop_modes)?;
    let (open, closed, rigid_open) = (l.open, l.closed, l.rigid_open);
    let loop_bode = response::bode(grid, |w| response::loop_transfer(&open, w));
    let rigid_loop_bode = response::bode(grid, |w| response::loop_transfer(&rigid_open, w));
    let wind_to_moment = wind_to_moment(model, &closed, &l.closed_loop_modes, grid, vz);
    Ok(PlaneAnalysis {
        stable: l.stable,
        closed_loop_modes: l.closed_loop_modes,
        open_loop_modes: l.open_loop_modes,
        rigid_loop: l.rigid_loop,
        flexible_loop: l.flexible_loop,
        mode_stabilization: l.mode_stabilization,
        shortfalls: l.shortfalls,
        wind_to_moment,
        loop_bode,
        rigid_loop_bode,
        derivative_check: check,
        closed_loop: Matrices::of(&closed),
        open_loop: Matrices::of(&open),
        rigid_open_loop: Matrices::of(&rigid_open),
        models: [closed, open, rigid_open],
    })
}

/// Analyses `model` at the full state `x` and time `t`: the pitch plane's loop, and flown
/// in both planes the yaw plane's ([`TimeAnalysis::yaw`]).
pub fn analyse_state(
    model: &Model,
    x: &[f64],
    t: f64,
    options: &AnalysisOptions,
) -> Result<TimeAnalysis, String> {
    let (lo, hi) = (options.lowest_frequency_hz, options.highest_frequency_hz);
    let grid = response::log_grid(lo.max(0.005), hi.min(30.0), options.bode_points);
    let mut dx = vec![0.0; x.len()];
    let ev = model.evaluate(t, x, &mut dx);
    let vz = dx[StateLayout::Z];
    let p = analyse_plane(model, x, t, options, Plane::Pitch, (&grid, vz))?;
    let yaw = if model.layout.yaw {
        let y = analyse_plane(model, x, t, options, Plane::Yaw, (&grid, vz))?;
        let coupling = super::plane_coupling(
            model,
            x,
            t,
            options.relative_step,
            (&p.models[1], &y.models[1]),
        );
        Some(Box::new(YawAnalysis {
            difference_from_pitch: PlaneDifference::of(&p.models[1], &y.models[1]),
            coupling,
            plane: y,
        }))
    } else {
        None
    };
    Ok(TimeAnalysis {
        time_s: t,
        altitude_m: x[StateLayout::Z],
        airspeed_m_s: ev.airspeed_m_s,
        mach: ev.mach,
        dynamic_pressure_pa: ev.dynamic_pressure_pa,
        vertical_speed_m_s: vz,
        stable: p.stable,
        closed_loop_modes: p.closed_loop_modes,
        open_loop_modes: p.open_loop_modes,
        rigid_loop: p.rigid_loop,
        flexible_loop: p.flexible_loop,
        mode_stabilization: p.mode_stabilization,
        shortfalls: p.shortfalls,
        wind_to_moment: p.wind_to_moment,
        loop_bode: p.loop_bode,
        rigid_loop_bode: p.rigid_loop_bode,
        derivative_check: p.derivative_check,
        closed_loop: p.closed_loop,
        open_loop: p.open_loop,
        rigid_open_loop: p.rigid_open_loop,
        models: p.models,
        yaw,
    })
}

/// Which flight times to analyse.
#[derive(Debug, Clone, PartialEq)]
pub enum Times {
    /// These times (each must lie inside the flight).
    At(Vec<f64>),
    /// Every so many seconds from lift-off to the end of the flight.
    Every(f64),
}

/// The most analysis times one [`analyse`] takes.
pub const MAX_ANALYSIS_TIMES: usize = 500;

/// Refuses two analysis times with the same name of their matrices ([`matrices_dir`]): the
/// same time given twice, or two closer than a nanosecond.
fn check_distinct_names(list: &[f64]) -> Result<(), String> {
    let mut named: Vec<(String, f64)> = list.iter().map(|t| (time_name(*t), *t)).collect();
    named.sort_by(|a, b| a.0.cmp(&b.0));
    for w in named.windows(2) {
        if w[0].0 == w[1].0 {
            return Err(if w[0].1 == w[1].1 {
                format!("analysis time {} s is given twice", w[0].1)
            } else {
                format!(
                    "analysis times {} s and {} s are closer than 1 ns (their matrices would \
                     share one directory, {})",
                    w[0].1, w[1].1, w[0].0
                )
            });
        }
    }
    Ok(())
}

/// Flies the reference flight as `lvwind run` flies it (the same options and their checks,
/// the same divergence checks) up to the last of `list`. When it diverges at or before that
/// time, chosen times (`strict`) are refused naming the first one the flight did not reach
/// alive (an option error), and times every so often fail with the flight's own error, as
/// `run` fails.
fn check_reference_flight(
    vehicle: &Vehicle,
    profile: Option<&WindProfile>,
    flight: &FlightOptions,
    list: &[f64],
    strict: bool,
) -> Result<(), FlightError> {
    let last = list.iter().copied().fold(0.0, f64::max);
    let mut probe = flight.clone();
    probe.time_limit_s = flight.time_limit_s.min(last + 1e-6);
    match crate::flight::fly(vehicle, profile, &probe) {
        Err(e @ FlightError::Diverged { time_s, .. }) => {
            match list
                .iter()
                .copied()
                .filter(|t| *t >= time_s)
                .reduce(f64::min)
            {
                None => Ok(()),
                Some(t) if strict => Err(FlightError::Options(format!(
                    "analysis time {t} s: the reference flight did not reach it intact ({e}, \
                     as `lvwind run` finds); analyse times before {time_s:.3} s"
                ))),
                Some(_) => Err(e),
            }
        }
        Err(e) => Err(e),
        Ok(_) => Ok(()),
    }
}

/// Flies `vehicle` through `profile` with `flight` and analyses it at `times`.
pub fn analyse(
    vehicle: &Vehicle,
    profile: Option<&WindProfile>,
    flight: &FlightOptions,
    times: &Times,
    options: &AnalysisOptions,
) -> Result<StabilityReport, FlightError> {
    let bad = |m: String| FlightError::Options(m);
    if !(options.relative_step > 0.0 && options.relative_step < 0.1) {
        return Err(bad(format!(
            "the relative step {} must lie between 0 and 0.1",
            options.relative_step
        )));
    }
    let (list, strict) = match times {
        Times::At(v) => {
            if v.is_empty() {
                return Err(bad("give at least one analysis time".into()));
            }
            (v.clone(), true)
        }
        Times::Every(s) => {
            if !(*s >= 0.1) {
                return Err(bad(format!(
                    "--every {s}: the interval must be at least 0.1 s"
                )));
            }
            (times_every(vehicle, flight, *s), false)
        }
    };
    if list.len() > MAX_ANALYSIS_TIMES {
        return Err(bad(format!(
            "{} analysis times: at most {MAX_ANALYSIS_TIMES} (each is a linearization, its \
             eigenvalues and its frequency responses); give fewer --at times or a longer --every",
            list.len()
        )));
    }
    check_distinct_names(&list).map_err(bad)?;
    check_reference_flight(vehicle, profile, flight, &list, strict)?;
    let states = reference_states_within(vehicle, profile, flight, &list, strict)?;
    let model = Model::new(vehicle, profile, flight.model);
    let mut out = Vec::with_capacity(states.len());
    for (t, x) in &states {
        out.push(analyse_state(&model, x, *t, options).map_err(FlightError::Options)?);
    }
    Ok(StabilityReport {
        vehicle: vehicle.name.clone(),
        profile: profile.map(|p| p.metadata.name.clone()),
        options: *options,
        times: out,
        robustness: None,
    })
}

/// Writes the four matrices of `ss` as CSV files `A.csv`, `B.csv`, `C.csv`, `D.csv` in
/// `dir`, each with one comment line (`#`) naming its rows and columns, and the names in
/// `states.txt`, `inputs.txt`, `outputs.txt` (one a line). In Python:
/// `A = numpy.loadtxt("A.csv", delimiter=",", ndmin=2)`. Plain writes: [`write_outputs`]
/// makes the whole set appear at once.
pub fn write_matrices(dir: &Path, ss: &StateSpace) -> std::io::Result<Vec<PathBuf>> {
    crate::io::create_dir_all_guarded(dir)?;
    let mut written = Vec::new();
    let loop_ = match (ss.loop_, ss.plane) {
        (Loop::Closed, Plane::Pitch) => "closed loop",
        (Loop::OpenAtActuator, Plane::Pitch) => "loop open at the actuator input",
        (Loop::Closed, Plane::Yaw) => "yaw plane, closed loop",
        (Loop::OpenAtActuator, Plane::Yaw) => "yaw plane, loop open at the yaw actuator input",
    };
    let mats = [
        ("A", &ss.a, "d/dt of the states", "states"),
        ("B", &ss.b, "d/dt of the states", "inputs"),
        ("C", &ss.c, "outputs", "states"),
        ("D", &ss.d, "outputs", "inputs"),
    ];
    for (name, m, r, c) in mats {
        let mut text = format!(
            "# {name} ({} x {}), {loop_}, t = {} s: rows {r}, columns {c} (see states.txt, inputs.txt, outputs.txt)\n",
            m.nrows(),
            m.ncols(),
            ss.time_s
        );
        for row in 0..m.nrows() {
            let line: Vec<String> = m.row(row).iter().map(|v| format!("{v:e}")).collect();
            text.push_str(&line.join(","));
            text.push('\n');
        }
        let p = dir.join(format!("{name}.csv"));
        std::fs::write(&p, text.as_bytes())?;
        written.push(p);
    }
    for (file, names) in [
        ("states.txt", &ss.state_names),
        ("inputs.txt", &ss.input_names),
        ("outputs.txt", &ss.output_names),
    ] {
        let p = dir.join(file);
        std::fs::write(&p, (names.join("\n") + "\n").as_bytes())?;
        written.push(p);
    }
    Ok(written)
}

/// The directory of the matrices of one analysis time under `out`:
/// `OUT/matrices/t060.0/{closed,open,rigid-open}` (60 s; 60.04 s is `t060.04`: the time to
/// the nanosecond, its trailing zeros dropped, so that distinct times have distinct names);
/// flown in both planes, the yaw plane's in `OUT/matrices/t060.0/yaw/{closed,open,rigid-open}`.
pub fn matrices_dir(out: &Path, time_s: f64) -> PathBuf {
    out.join("matrices").join(time_name(time_s))
}

/// `t` and the time `time_s` (s) to the nanosecond, its whole seconds on three digits at
/// least and its trailing zeros dropped down to one decimal: 60 s is `t060.0`, 60.04 s
/// `t060.04`.
fn time_name(time_s: f64) -> String {
    let text = format!("{time_s:.9}");
    let (whole, frac) = text.split_once('.').unwrap_or((&text, "0"));
    let frac = frac.trim_end_matches('0');
    format!("t{whole:0>3}.{}", if frac.is_empty() { "0" } else { frac })
}

/// Writes `stability.json` and the matrices of every time into `out`. The matrices are
/// written into a temporary sibling directory that replaces `OUT/matrices` only when
/// complete, and the JSON atomically ([`write_atomic`]): a failure leaves no partial set.
pub fn write_outputs(out: &Path, r: &StabilityReport) -> std::io::Result<()> {
    crate::io::create_dir_all_guarded(out)?;
    let final_dir = out.join("matrices");
    let tmp = crate::io::temporary_sibling(&final_dir);
    // removed on SIGINT/SIGTERM like the temporary file of an atomic write
    crate::io::register_temporary(&tmp);
    let result = (|| {
        let _ = std::fs::remove_dir_all(&tmp);
        for a in &r.times {
            let d = matrices_dir(&tmp.join("x"), a.time_s);
            // matrices_dir appends "matrices/tTTT.T..." to its argument
            for (sub, ss) in ["closed", "open", "rigid-open"].iter().zip(&a.models) {
                write_matrices(&d.join(sub), ss)?;
            }
            if let Some(y) = &a.yaw {
                for (sub, ss) in ["closed", "open", "rigid-open"].iter().zip(&y.plane.models) {
                    write_matrices(&d.join("yaw").join(sub), ss)?;
                }
            }
        }
        let json = serde_json::to_string_pretty(r).map_err(std::io::Error::other)?;
        if final_dir.exists() {
            std::fs::remove_dir_all(&final_dir)?;
        }
        std::fs::rename(tmp.join("x").join("matrices"), &final_dir)?;
        std::fs::remove_dir_all(&tmp)?;
        write_atomic(&out.join("stability.json"), json.as_bytes())
    })();
    if result.is_err() {
        let _ = std::fs::remove_dir_all(&tmp);
    }
    crate::io::unregister_temporary(&tmp);
    result
}
