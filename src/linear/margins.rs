//! The criteria the attitude loop is judged by, at one flight time and along a flight:
//! the rigid and flexible loops' margins at every crossing, each bending and slosh mode's
//! stabilization ([`MarginCriteria`]), and the closed loop's stability; what falls short,
//! as [`Shortfall`]s, and grouped over the analysed times as [`ShortfallGroup`]s.

use super::modes::{self, Mode};
use super::response::{self, Crossing, MarginCriteria, Margins, ModeStabilization, Stabilization};
use super::{
    linearize_open, linearize_open_plane, map_state, reference_states_within, StateSpace,
    DEFAULT_RELATIVE_STEP, HIGHEST_FREQUENCY_HZ, LOWEST_FREQUENCY_HZ,
};
use crate::flight::{FlightError, FlightOptions, Model, Plane};
use crate::vehicle::Vehicle;
use crate::wind::WindProfile;
use rayon::prelude::*;
use serde::Serialize;

/// One criterion an analysed time fails.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Shortfall {
    /// What falls short: "closed loop", "rigid loop", or the bending or slosh mode (or
    /// "rigid body") a flexible-loop crossing or a mode's stabilization belongs to.
    pub belongs_to: String,
    /// The quantity, in words, with its unit.
    pub quantity: String,
    /// Its value (in the quantity's unit).
    pub value: f64,
    /// The criterion (same unit).
    pub limit: f64,
    /// One line for the user.
    pub message: String,
}

/// The loops at one flight time and what they are judged by: the linear models (the
/// flexible loop open at the actuator, closed, and the rigid loop open), the eigenvalues,
/// the margins and each mode's stabilization, and the shortfalls.
#[derive(Debug, Clone)]
pub struct Loops {
    /// Flight time (s).
    pub time_s: f64,
    /// The plane whose loop this is.
    pub plane: Plane,
    /// The flexible loop, open at the actuator input.
    pub open: StateSpace,
    /// The closed loop.
    pub closed: StateSpace,
    /// The rigid loop (bending and slosh frozen), open at the actuator input.
    pub rigid_open: StateSpace,
    /// The closed-loop eigenvalues, labelled.
    pub closed_loop_modes: Vec<Mode>,
    /// The open-loop eigenvalues, labelled.
    pub open_loop_modes: Vec<Mode>,
    /// No closed-loop eigenvalue grows.
    pub stable: bool,
    /// The rigid loop's margins.
    pub rigid_loop: Margins,
    /// The flexible loop's margins, each crossing labelled.
    pub flexible_loop: Margins,
    /// Each bending and slosh mode's stabilization.
    pub mode_stabilization: Vec<ModeStabilization>,
    /// What falls short of the criteria.
    pub shortfalls: Vec<Shortfall>,
}

/// The loops of `model` at the full state `x` and time `t` (linearized with relative step
/// `eps`; margins searched between `band` (Hz)), judged by `criteria`: the pitch plane's
/// ([`loops_of_plane`]).
pub fn loops(
    model: &Model,
    x: &[f64],
    t: f64,
    eps: f64,
    band: (f64, f64),
    criteria: &MarginCriteria,
) -> Result<Loops, String> {
    loops_of_plane(model, x, t, eps, band, criteria, Plane::Pitch)
}

/// [`loops`] of the loop of `plane` (the yaw plane's: [`super::linearize_plane`]); the yaw
/// plane's shortfalls say so in their quantity ("yaw plane: rigid loop phase margin
/// (deg)") and message ("t = 60.0 s, yaw plane: ..."), so that grouped with the pitch
/// plane's they stay apart.
///
/// # Panics
///
/// For the yaw plane of a model flown in the pitch plane alone.
pub fn loops_of_plane(
    model: &Model,
    x: &[f64],
    t: f64,
    eps: f64,
    band: (f64, f64),
    criteria: &MarginCriteria,
    plane: Plane,
) -> Result<Loops, String> {
    let open = linearize_open_plane(model, x, t, eps, plane);
    let closed = open.close_loop();
    let fail = || format!("t = {t} s: the eigenvalue iteration did not converge");
    let cl_modes = modes::modes(&closed).ok_or_else(fail)?;
    let ol_modes = modes::modes(&open).ok_or_else(fail)?;
    let mut ro = model.options;
    ro.response = crate::flight::Response::Rigid;
    let rigid_model = Model::new(model.vehicle, model.wind, ro);
    let xr = map_state(&model.layout, x, &rigid_model.layout);
    let rigid_open = linearize_open_plane(&rigid_model, &xr, t, eps, plane);
    let rigid_loop = response::loop_margins(&rigid_open, band.0, band.1);
    let mut flexible_loop = response::loop_margins(&open, band.0, band.1);
    response::label_crossings(&mut flexible_loop, &rigid_loop, &ol_modes);
    let stab = response::mode_stabilization(&open, &ol_modes, criteria);
    let mut l = Loops {
        time_s: t,
        plane,
        open,
        closed,
        rigid_open,
        stable: closed_loop_stable(&cl_modes),
        closed_loop_modes: cl_modes,
        open_loop_modes: ol_modes,
        rigid_loop,
        flexible_loop,
        mode_stabilization: stab,
        shortfalls: Vec::new(),
    };
    l.shortfalls = shortfalls(&l, criteria);
    if plane == Plane::Yaw {
        for x in &mut l.shortfalls {
            x.quantity = format!("yaw plane: {}", x.quantity);
            x.message = x.message.replacen(" s: ", " s, yaw plane: ", 1);
        }
    }
    Ok(l)
}

/// True when no closed-loop mode grows (real parts at most 1e-8 of the spectral radius).
fn closed_loop_stable(cl_modes: &[Mode]) -> bool {
    let rho = cl_modes
        .iter()
        .map(|m| m.eigenvalue().norm())
        .fold(0.0, f64::max);
    cl_modes.iter().all(|m| m.real_per_s <= 1e-8 * rho)
}

/// The criteria the loops `a` fail by `c`.
fn shortfalls(a: &Loops, c: &MarginCriteria) -> Vec<Shortfall> {
    let mut out = Vec::new();
    let mut push =
        |belongs_to: String, quantity: String, value: f64, limit: f64, message: String| {
            out.push(Shortfall {
                belongs_to,
                quantity,
                value,
                limit,
                message,
            })
        };
    if !a.stable {
        for m in a.closed_loop_modes.iter().filter(|m| m.real_per_s > 0.0) {
            push(
                m.freedom.label(),
                "closed-loop damping ratio".into(),
                m.damping_ratio,
                0.0,
                format!(
                    "t = {:.1} s: the closed loop is unstable in {} ({:.2} Hz, damping ratio {:.4})",
                    a.time_s,
                    m.freedom.label(),
                    m.frequency_hz,
                    m.damping_ratio
                ),
            );
        }
    }
    let (g, p) = (c.gain_margin_db, c.phase_margin_deg);
    let t = a.time_s;
    for (name, loop_) in [
        ("rigid loop", &a.rigid_loop),
        ("flexible loop", &a.flexible_loop),
    ] {
        // (the crossings, the criterion, the margin in words, its unit, its format)
        type Kind<'a> = (&'a [Crossing], f64, &'a str, &'a str, fn(f64) -> String);
        let kinds: [Kind; 2] = [
            (&loop_.gain_crossings, p, "phase margin", "deg", |v| {
                format!("{v:.1}")
            }),
            (&loop_.phase_crossings, g, "gain margin", "dB", |v| {
                format!("{v:+.2}")
            }),
        ];
        for (crossings, limit, what, unit, fmt) in kinds {
            for x in crossings.iter().filter(|x| x.margin.abs() < limit) {
                let who = if name == "rigid loop" {
                    "rigid body".to_string()
                } else {
                    x.belongs_to_label()
                };
                push(
                    who.clone(),
                    format!("{name} {what} ({unit})"),
                    x.margin,
                    limit,
                    format!(
                        "t = {t:.1} s: {name} {what} {} {unit} at {:.3} Hz ({who}), less than {limit:.0} {unit}",
                        fmt(x.margin),
                        x.frequency_hz
                    ),
                );
            }
        }
    }
    for m in &a.mode_stabilization {
        if let Stabilization::Insufficient {
            attenuation_db,
            phase_margin_deg,
        } = m.stabilization
        {
            push(
                m.freedom.label(),
                "phase stabilization within the gain criterion (deg)".into(),
                phase_margin_deg,
                p,
                format!(
                    "t = {t:.1} s: {} is neither gain stabilized (peak loop gain {:+.1} dB, {g:.0} dB of attenuation asked) nor phase stabilized (within {g:.0} dB of 0 dB its loop phase comes {:.1} deg from -180 deg, {p:.0} deg asked)",
                    m.freedom.label(),
                    -attenuation_db,
                    phase_margin_deg
                ),
            );
        }
    }
    out
}

/// One criterion that falls short at some of the analysed times, with its worst case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShortfallGroup {
    /// What falls short ([`Shortfall::belongs_to`]).
    pub belongs_to: String,
    /// The quantity ([`Shortfall::quantity`]).
    pub quantity: String,
    /// At how many of the analysed times.
    pub times: usize,
    /// Of how many analysed times.
    pub of: usize,
    /// The worst: the smallest margin, the most negative stabilization or damping.
    pub worst: Shortfall,
}

/// The shortfalls of `times` (each analysed time's list) grouped by what falls short and
/// the quantity, in the order first met.
pub fn group_shortfalls<'a>(
    times: impl IntoIterator<Item = &'a [Shortfall]>,
) -> Vec<ShortfallGroup> {
    let mut groups: Vec<ShortfallGroup> = Vec::new();
    let mut n = 0;
    for list in times {
        n += 1;
        let mut seen: Vec<(&str, &str)> = Vec::new();
        for x in list {
            let key = (x.belongs_to.as_str(), x.quantity.as_str());
            let first_at_this_time = !seen.contains(&key);
            seen.push(key);
            let signed = x.quantity.contains("damping") || x.quantity.contains("stabilization");
            let badness = |s: &Shortfall| if signed { s.value } else { s.value.abs() };
            match groups
                .iter_mut()
                .find(|g| g.belongs_to == x.belongs_to && g.quantity == x.quantity)
            {
                Some(g) => {
                    g.times += usize::from(first_at_this_time);
                    if badness(x) < badness(&g.worst) {
                        g.worst = x.clone();
                    }
                }
                None => groups.push(ShortfallGroup {
                    belongs_to: x.belongs_to.clone(),
                    quantity: x.quantity.clone(),
                    times: 1,
                    of: 0,
                    worst: x.clone(),
                }),
            }
        }
    }
    for g in &mut groups {
        g.of = n;
    }
    groups
}

/// The control-margin check of a flight: the loops judged at every so many seconds of it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ControlMargins {
    /// The criteria.
    pub criteria: MarginCriteria,
    /// The analysed flight times (s).
    pub times_s: Vec<f64>,
    /// What falls short, grouped (empty: the loop meets the criteria at every time).
    pub shortfalls: Vec<ShortfallGroup>,
}

/// The control-margin check of the flight of `vehicle` through `profile` with `options`:
/// the loops linearized about the flight at lift-off and every `every_s` seconds to its
/// end (the times it reaches), judged by `criteria`, in parallel over the times; the
/// margins searched from 0.002 to 50 Hz, as `lvwind stability` does.
pub fn check_flight(
    vehicle: &Vehicle,
    profile: Option<&WindProfile>,
    options: &FlightOptions,
    every_s: f64,
    criteria: &MarginCriteria,
) -> Result<ControlMargins, FlightError> {
    let times = times_every(vehicle, options, every_s);
    check_flight_at(vehicle, profile, options, &times, criteria)
}

/// As [`check_flight`], at the flight times `times` (those the flight reaches). Flown in
/// both planes (the vector wind) the yaw loop is judged too ([`loops_of_plane`]), its
/// shortfalls named "yaw plane: ...".
pub fn check_flight_at(
    vehicle: &Vehicle,
    profile: Option<&WindProfile>,
    options: &FlightOptions,
    times: &[f64],
    criteria: &MarginCriteria,
) -> Result<ControlMargins, FlightError> {
    let states = reference_states_within(vehicle, profile, options, times, false)?;
    let model = Model::new(vehicle, profile, options.model);
    // flown in both planes, each time's shortfalls are its pitch loop's and its yaw loop's
    let planes: &[Plane] = if model.layout.yaw {
        &[Plane::Pitch, Plane::Yaw]
    } else {
        &[Plane::Pitch]
    };
    let judged: Vec<(f64, Vec<Shortfall>)> = states
        .par_iter()
        .map(|(t, x)| {
            let mut all = Vec::new();
            for &plane in planes {
                let l = loops_of_plane(
                    &model,
                    x,
                    *t,
                    DEFAULT_RELATIVE_STEP,
                    (LOWEST_FREQUENCY_HZ, HIGHEST_FREQUENCY_HZ),
                    criteria,
                    plane,
                )?;
                all.extend(l.shortfalls);
            }
            Ok((*t, all))
        })
        .collect::<Result<_, String>>()
        .map_err(FlightError::Options)?;
    Ok(ControlMargins {
        criteria: *criteria,
        times_s: judged.iter().map(|l| l.0).collect(),
        shortfalls: group_shortfalls(judged.iter().map(|l| l.1.as_slice())),
    })
}

/// The smallest upper gain margin of the flexible loop (dB: how far the loop gain may rise
/// before a crossing goes unstable, "GM+" of `lvwind stability`'s flexible loop) of
/// `vehicle` flown with `options` in calm air, over lift-off and every `every_s` seconds to
/// the end of the flight; None when no time has a positive gain margin.
pub fn smallest_flexible_gain_margin_db(
    vehicle: &Vehicle,
    options: &FlightOptions,
    every_s: f64,
) -> Result<Option<f64>, FlightError> {
    let times = times_every(vehicle, options, every_s);
    let states = reference_states_within(vehicle, None, options, &times, false)?;
    let model = Model::new(vehicle, None, options.model);
    let margins = states
        .par_iter()
        .map(|(t, x)| {
            let open = linearize_open(&model, x, *t, DEFAULT_RELATIVE_STEP);
            response::loop_margins(&open, LOWEST_FREQUENCY_HZ, HIGHEST_FREQUENCY_HZ)
                .upper_gain_margin_db
        })
        .collect::<Vec<Option<f64>>>();
    Ok(margins.into_iter().flatten().reduce(f64::min))
}

/// Lift-off and every `every_s` seconds to the end of the flight of `vehicle` flown with
/// `flight` (burnout or the time limit, whichever comes first).
pub fn times_every(vehicle: &Vehicle, flight: &FlightOptions, every_s: f64) -> Vec<f64> {
    let end = flight.time_limit_s.min(vehicle.burn_time_s);
    let n = (end / every_s + 1e-9).floor() as usize;
    (0..=n).map(|i| i as f64 * every_s).collect()
}
