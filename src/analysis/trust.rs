//! Flights the model cannot trust: warnings read off a flown trajectory.
//!
//! Three things a flight can do that the model does not represent faithfully, each checked
//! after the flight by [`assess`] and reported as a [`FlightWarning`] naming the time and
//! the quantity:
//!
//! 1. **Sustained actuator saturation** ([`WarningKind::GimbalRateSaturation`],
//!    [`WarningKind::GimbalDeflectionSaturation`]): the gimbal at its rate limit
//!    (|d delta / dt| >= 98 % of the limit, the rate taken as the backward difference of
//!    the sampled gimbal angle, exact on a rate-limited ramp) or at its deflection limit
//!    (|delta| >= 99.9 % of it) for at least [`TrustCriteria::saturation_fraction`] of a
//!    window of [`TrustCriteria::saturation_window_s`]. The autopilot is then no longer the
//!    linear loop it was designed as, and the 3rd-order actuator with hard limits is a crude
//!    model of a hydraulic servo at its flow limit. A warning; the exit code stays 0.
//! 2. **Elastic deformation beyond the linear structural model**
//!    ([`WarningKind::LargeElasticDeformation`]), two bounds:
//!    * the elastic slope |u'(s)| = |sum phi_i'(s) q_i| anywhere on the body above
//!      [`TrustCriteria::max_elastic_slope_rad`] (0.1 rad): the small-deflection model
//!      writes sin(u') = u' and cos(u') = 1 in the local angle of attack, the thrust line and
//!      the axial loads; at 0.1 rad those errors are 0.17 % and 0.5 % and grow as the square
//!      of the slope;
//!    * the extreme-fibre strain e = r |M(s)| / EI(s) (r = D / 2, the body radius, which
//!      overstates it on the cone) above [`TrustCriteria::max_strain`] (0.3 %): the model's
//!      constant EI is the linear-elastic stiffness; the aluminium alloys of tank skins
//!      (2014-T6, 2219-T87: yield 350 to 400 MPa at E = 72 GPa) leave their linear range at
//!      about 0.4 to 0.55 % strain, and a pressure-stabilized skin wrinkles before that.
//!      For the booster (EI = 1.374e9 N m^2, r = 1.66 m) 0.3 % is a station moment of
//!      2.5e6 N m, 4.5 times the largest of Table I.
//!
//!    The flight's loads are not to be trusted: exit code 1.
//! 3. **A growing oscillation** ([`WarningKind::GrowingOscillation`]) of a bending mode
//!    q_i or a slosh mass xi_k: the coordinate's oscillatory part is kept
//!    ([`oscillatory_part`](crate::numerics::oscillatory_part): the coordinate less its moving average over one period of the
//!    mode's own frequency, which takes out the quasi-static part that follows the load),
//!    the record is cut into consecutive windows of
//!    [`TrustCriteria::oscillation_window_s`], the amplitude A_w of each is half the
//!    peak-to-peak of that part less its least-squares line over the window, and the
//!    oscillation grows when A_w rises by at least
//!    [`TrustCriteria::growth_per_window`] in each of [`TrustCriteria::growth_windows`]
//!    successive windows and ends above [`TrustCriteria::modal_floor_m`] (bending, nose
//!    deflection) or [`TrustCriteria::slosh_floor_m`] (slosh). A forced response to a
//!    shear layer rises for a window or two and decays; an instability (a mode the loop
//!    destabilizes, or a limit cycle building up) keeps growing. The warning gives the
//!    onset, the growth rate sigma = ln(A_end / A_start) / (t_end - t_start) and the
//!    amplitude reached. Exit code 1: the flight's loads are those of an unstable vehicle.
//!
//! Flown in both planes, checks 1 and 3 also read the yaw plane's gimbal axis and its own
//! modal and slosh coordinates, their warnings named "yaw plane: ..."; check 2 reads the
//! resultant slope and moment of both planes together (what the small-deflection model and
//! the material see), and the load case is the planes' shared dynamic pressure.

use crate::flight::{Plane, Sample, Trajectory};
use crate::vehicle::Vehicle;
use serde::Serialize;

/// The bounds of [`assess`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrustCriteria {
    /// Window of the saturation test (s).
    pub saturation_window_s: f64,
    /// Fraction of that window at a limit that makes the saturation sustained.
    pub saturation_fraction: f64,
    /// Largest elastic slope a small-deflection model represents (rad).
    pub max_elastic_slope_rad: f64,
    /// Largest extreme-fibre strain of the linear-elastic structure.
    pub max_strain: f64,
    /// Window of the oscillation amplitude (s).
    pub oscillation_window_s: f64,
    /// Successive windows of growth that make a growing oscillation.
    pub growth_windows: usize,
    /// Growth per window that counts (1.2: 20 %).
    pub growth_per_window: f64,
    /// Smallest bending amplitude at the end of the growth (m at the nose).
    pub modal_floor_m: f64,
    /// Smallest slosh amplitude at the end of the growth (m).
    pub slosh_floor_m: f64,
    /// Smallest peak dynamic pressure of a flight that is a load case (Pa): a flight that
    /// never reaches it (a profile that ends a few hundred metres up, a time limit of a few
    /// seconds) never meets the air loads the station moment is designed for, and its
    /// figures (an "amplification" of -97 %) are not loads.
    pub min_load_case_dynamic_pressure_pa: f64,
}

impl Default for TrustCriteria {
    fn default() -> Self {
        TrustCriteria {
            saturation_window_s: 2.0,
            saturation_fraction: 0.25,
            max_elastic_slope_rad: 0.1,
            max_strain: 0.003,
            oscillation_window_s: 2.0,
            growth_windows: 3,
            growth_per_window: 1.2,
            modal_floor_m: 0.01,
            slosh_floor_m: 0.05,
            min_load_case_dynamic_pressure_pa: 10_000.0,
        }
    }
}

/// What a warning is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum WarningKind {
    /// The gimbal held at its rate limit.
    GimbalRateSaturation,
    /// The gimbal held at its deflection limit.
    GimbalDeflectionSaturation,
    /// Elastic slope or strain beyond the linear structural model.
    LargeElasticDeformation,
    /// A bending or slosh oscillation that keeps growing.
    GrowingOscillation,
    /// A flight too short or too slow to be a load case (its peak dynamic pressure below
    /// [`TrustCriteria::min_load_case_dynamic_pressure_pa`]): left out of batch statistics.
    NotALoadCase,
}

/// How the message of a [`WarningKind::NotALoadCase`] warning begins (batch rows keep the
/// messages only, and the statistics leave these rows out by it).
pub const NOT_A_LOAD_CASE: &str = "not a load case";

/// One warning: what, when, how much.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlightWarning {
    /// What it is about.
    pub kind: WarningKind,
    /// When it starts (s).
    pub time_s: f64,
    /// The quantity, in words, with its unit.
    pub quantity: String,
    /// The largest value it reached (in the quantity's unit).
    pub value: f64,
    /// The bound (same unit).
    pub limit: f64,
    /// Whether it makes the flight untrusted (exit code 1).
    pub untrusted: bool,
    /// One line for the user.
    pub message: String,
}

/// The gimbal rate (rad/s) at each sample, the backward difference of the sampled angle
/// (zero at the first sample).
pub fn gimbal_rate_rad_s(samples: &[Sample]) -> Vec<f64> {
    plane_gimbal_rate_rad_s(samples, Plane::Pitch)
}

/// The gimbal angle of `plane`'s axis at sample `x` (rad; NaN for the yaw plane of a
/// sample without it, which no check flags).
fn gimbal_in(x: &Sample, plane: Plane) -> f64 {
    x.gimbal_rad_in(plane).unwrap_or(f64::NAN)
}

/// `f` of `plane`'s (modal coordinates, slosh displacements) at sample `x` (NaN for the
/// yaw plane of a sample without it).
fn coordinate(x: &Sample, plane: Plane, f: impl Fn((&[f64], &[f64])) -> f64) -> f64 {
    x.elastic_coordinates_in(plane).map_or(f64::NAN, f)
}

/// [`gimbal_rate_rad_s`] of the gimbal axis of `plane`.
fn plane_gimbal_rate_rad_s(samples: &[Sample], plane: Plane) -> Vec<f64> {
    let mut r = vec![0.0; samples.len()];
    for j in 1..samples.len() {
        let dt = samples[j].time_s - samples[j - 1].time_s;
        if dt > 0.0 {
            r[j] = (gimbal_in(&samples[j], plane) - gimbal_in(&samples[j - 1], plane)) / dt;
        }
    }
    r
}

/// The first window of `window_s` in which `flag` holds for at least `fraction` of the
/// samples: (time of its first flagged sample, flagged time over the whole flight), or
/// None.
fn sustained(
    samples: &[Sample],
    flag: &[bool],
    window_s: f64,
    fraction: f64,
) -> Option<(f64, f64)> {
    let n = samples.len();
    if n < 2 {
        return None;
    }
    let dt = (samples[n - 1].time_s - samples[0].time_s) / (n - 1) as f64;
    let w = ((window_s / dt).round() as usize).max(1);
    let need = ((fraction * w as f64).ceil() as usize).max(1);
    let total = flag.iter().filter(|f| **f).count() as f64 * dt;
    let mut count = 0;
    for j in 0..n {
        if flag[j] {
            count += 1;
        }
        if j >= w && flag[j - w] {
            count -= 1;
        }
        if count >= need {
            let start = j.saturating_sub(w - 1);
            let first = (start..=j).find(|&i| flag[i]).unwrap_or(start);
            return Some((samples[first].time_s, total));
        }
    }
    None
}

/// The amplitude of each consecutive window of `window_s`: (window start, window end,
/// half the peak-to-peak of x less its least-squares line).
pub fn window_amplitudes(t: &[f64], x: &[f64], window_s: f64) -> Vec<(f64, f64, f64)> {
    let mut out = Vec::new();
    let n = t.len().min(x.len());
    let mut i = 0;
    while i < n {
        let t0 = t[i];
        let mut j = i;
        while j < n && t[j] < t0 + window_s - 1e-9 {
            j += 1;
        }
        if j - i >= 4 && t[j - 1] - t0 >= 0.9 * window_s - 1e-9 {
            let (tw, xw) = (&t[i..j], &x[i..j]);
            let line = crate::numerics::Line::fit(tw, xw);
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for k in 0..tw.len() {
                let r = line.residual(tw[k], xw[k]);
                lo = lo.min(r);
                hi = hi.max(r);
            }
            out.push((t0, tw[tw.len() - 1], 0.5 * (hi - lo)));
        }
        if j == i {
            j += 1;
        }
        i = j;
    }
    out
}

/// The first growing oscillation of the amplitudes `a` (see the module documentation):
/// (onset, end, starting amplitude, amplitude reached).
fn growth(a: &[(f64, f64, f64)], c: &TrustCriteria, floor: f64) -> Option<(f64, f64, f64, f64)> {
    let k = c.growth_windows.max(1);
    if a.len() < k + 1 {
        return None;
    }
    let mut run = 0;
    for w in 1..a.len() {
        if a[w].2 >= c.growth_per_window * a[w - 1].2 && a[w].2 > 0.0 {
            run += 1;
        } else {
            run = 0;
        }
        if run >= k && a[w].2 >= floor {
            // the end of the growth: go on while it still grows
            let start = w - run;
            let mut end = w;
            while end + 1 < a.len() && a[end + 1].2 >= a[end].2 {
                end += 1;
            }
            return Some((a[start].0, a[end].1, a[start].2, a[end].2));
        }
    }
    None
}

/// The warnings of `flight` flown by `vehicle` under `c` (see the module documentation),
/// by time.
pub fn assess(vehicle: &Vehicle, flight: &Trajectory, c: &TrustCriteria) -> Vec<FlightWarning> {
    let s = &flight.samples;
    let mut out = Vec::new();
    if s.len() < 2 {
        return out;
    }
    out.extend(load_case_warning(s, c).or_else(|| short_profile_warning(flight)));
    out.extend(saturation_warnings(vehicle, s, c, Plane::Pitch));
    out.extend(deformation_warnings(vehicle, flight, c));
    out.extend(oscillation_warnings(vehicle, flight, c, Plane::Pitch));
    if s[0].yaw.is_some() {
        let yaw = saturation_warnings(vehicle, s, c, Plane::Yaw)
            .into_iter()
            .chain(oscillation_warnings(vehicle, flight, c, Plane::Yaw));
        out.extend(yaw.map(|mut w| {
            w.quantity = format!("yaw plane: {}", w.quantity);
            w.message = format!("yaw plane: {}", w.message);
            w
        }));
    }
    out.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    out
}

/// Check 0, a load case at all: a warning when the flight does not reach the dynamic
/// pressures of the loads.
fn load_case_warning(s: &[Sample], c: &TrustCriteria) -> Option<FlightWarning> {
    let (q_peak, q_at) = s.iter().fold((0.0f64, 0.0), |(m, t), x| {
        if x.dynamic_pressure_pa > m {
            (x.dynamic_pressure_pa, x.time_s)
        } else {
            (m, t)
        }
    });
    if q_peak >= c.min_load_case_dynamic_pressure_pa {
        return None;
    }
    let end = s.last().map_or(0.0, |x| x.time_s);
    Some(FlightWarning {
        kind: WarningKind::NotALoadCase,
        time_s: q_at,
        quantity: "peak dynamic pressure (Pa)".into(),
        value: q_peak,
        limit: c.min_load_case_dynamic_pressure_pa,
        untrusted: false,
        message: format!(
            "{NOT_A_LOAD_CASE}: the flight ends at {end:.1} s with its dynamic pressure at most {q_peak:.0} Pa (below {:.0} Pa); its peaks are not design loads and batch statistics leave it out",
            c.min_load_case_dynamic_pressure_pa
        ),
    })
}

/// How close to max q a profile must reach for its flight to be a load case: 95 % of it.
pub const MAX_Q_FRACTION_REACHED: f64 = 0.95;

/// The maximum of the dynamic pressure ahead of the last sample, extrapolated from the
/// last 5 s by the least-squares parabola q(t) = c0 + c1 (t - t_end) + c2 (t - t_end)^2: its
/// vertex c0 - c1^2 / (4 c2) when it bends down (c2 < 0) and rises at the end (c1 > 0);
/// None when it does not bend down (no maximum in sight).
fn extrapolated_max_q(s: &[Sample]) -> Option<f64> {
    let end = s.last()?.time_s;
    let w: Vec<(f64, f64)> = s
        .iter()
        .filter(|x| x.time_s >= end - 5.0)
        .map(|x| (x.time_s - end, x.dynamic_pressure_pa))
        .collect();
    if w.len() < 5 {
        return None;
    }
    let mut m = nalgebra::Matrix3::<f64>::zeros();
    let mut r = nalgebra::Vector3::<f64>::zeros();
    for &(t, q) in &w {
        let b = nalgebra::Vector3::new(1.0, t, t * t);
        m += b * b.transpose();
        r += b * q;
    }
    let c = m.lu().solve(&r)?;
    (c[2] < 0.0 && c[1] > 0.0).then(|| c[0] - c[1] * c[1] / (4.0 * c[2]))
}

/// Check 0, continued: a profile that ends below max q. Flown to its top
/// ([`AboveProfileTop::End`](crate::flight::AboveProfileTop)), the flight stops there with its
/// dynamic pressure still rising (the peak at the last sample) and below
/// [`MAX_Q_FRACTION_REACHED`] of the maximum ahead ([`extrapolated_max_q`]; none in sight
/// counts as below): it never meets max q. With the last wind held above the top, the flight
/// crosses the top below that fraction of its peak dynamic pressure: max q comes in a wind
/// nobody measured. Either way the peaks are not the loads of that wind (a sounding whose
/// balloon burst at 3 km, a profile cut short): a [`WarningKind::NotALoadCase`], left out of
/// batch statistics. (Smoke trail B ends at 11.28 km with 35,563 Pa, 99.8 % of the 35,640 Pa
/// it meets with its last wind held: a load case.)
fn short_profile_warning(flight: &Trajectory) -> Option<FlightWarning> {
    let s = &flight.samples;
    let top = flight.profile_top_m?;
    let (k, peak) = s.iter().enumerate().fold((0, &s[0]), |(k, m), (i, x)| {
        if x.dynamic_pressure_pa > m.dynamic_pressure_pa {
            (i, x)
        } else {
            (k, m)
        }
    });
    let last = s.last()?;
    let (q, qkm) = (peak.dynamic_pressure_pa, peak.altitude_m / 1e3);
    let pct = 100.0 * MAX_Q_FRACTION_REACHED;
    let stopped_short = flight.stop == crate::flight::StopReason::ProfileTop
        && k + 1 == s.len()
        && extrapolated_max_q(s).is_none_or(|m| q < MAX_Q_FRACTION_REACHED * m);
    let message = if stopped_short {
        format!(
            "{NOT_A_LOAD_CASE}: the profile ends at {:.2} km, where the flight stops at {:.1} s \
             with its dynamic pressure still rising ({q:.0} Pa, below {pct:.0} % of the max q \
             ahead): it never reaches max q, so its peaks are not design loads and batch \
             statistics leave it out (does the sounding stop short?)",
            top / 1e3,
            last.time_s
        )
    } else if flight.stop != crate::flight::StopReason::ProfileTop && peak.altitude_m > top {
        let at_top = s
            .iter()
            .take_while(|x| x.altitude_m <= top)
            .last()
            .map_or(0.0, |x| x.dynamic_pressure_pa);
        if at_top >= MAX_Q_FRACTION_REACHED * q {
            return None;
        }
        format!(
            "{NOT_A_LOAD_CASE}: the profile ends at {:.2} km, below max q ({q:.0} Pa at \
             {qkm:.2} km, {:.1} s; {at_top:.0} Pa at the top), which meets the last measured \
             wind held above the top: its peaks are not the loads of this wind and batch \
             statistics leave it out",
            top / 1e3,
            peak.time_s
        )
    } else {
        return None;
    };
    Some(FlightWarning {
        kind: WarningKind::NotALoadCase,
        time_s: last.time_s.min(peak.time_s),
        quantity: "altitude of the profile's top (m)".into(),
        value: top,
        limit: peak.altitude_m,
        untrusted: false,
        message,
    })
}

/// Check 1, actuator saturation: the gimbal rate, then the gimbal angle, held at its limit
/// (of the gimbal axis of `plane`; each axis has its own limits).
fn saturation_warnings(
    vehicle: &Vehicle,
    s: &[Sample],
    c: &TrustCriteria,
    plane: Plane,
) -> Vec<FlightWarning> {
    let ctl = &vehicle.control;
    let mut out = Vec::new();
    let rate = plane_gimbal_rate_rad_s(s, plane);
    let rlim = ctl.max_gimbal_rate_rad_s;
    let rflag: Vec<bool> = rate.iter().map(|r| r.abs() >= 0.98 * rlim).collect();
    if let Some((t, total)) = sustained(s, &rflag, c.saturation_window_s, c.saturation_fraction) {
        let peak = rate.iter().fold(0.0f64, |m, r| m.max(r.abs()));
        out.push(FlightWarning {
            kind: WarningKind::GimbalRateSaturation,
            time_s: t,
            quantity: "gimbal rate (deg/s)".into(),
            value: peak.to_degrees(),
            limit: rlim.to_degrees(),
            untrusted: false,
            message: format!(
                "gimbal rate at its {:.1} deg/s limit from {t:.1} s ({total:.1} s in all): the autopilot is rate-limited",
                rlim.to_degrees()
            ),
        });
    }
    let dlim = ctl.max_gimbal_rad;
    let dflag: Vec<bool> = s
        .iter()
        .map(|x| gimbal_in(x, plane).abs() >= 0.999 * dlim)
        .collect();
    if let Some((t, total)) = sustained(s, &dflag, c.saturation_window_s, c.saturation_fraction) {
        out.push(FlightWarning {
            kind: WarningKind::GimbalDeflectionSaturation,
            time_s: t,
            quantity: "gimbal angle (deg)".into(),
            value: s
                .iter()
                .fold(0.0f64, |m, x| m.max(gimbal_in(x, plane).abs()))
                .to_degrees(),
            limit: dlim.to_degrees(),
            untrusted: false,
            message: format!(
                "gimbal at its {:.1} deg deflection limit from {t:.1} s ({total:.1} s in all): the autopilot has no authority left",
                dlim.to_degrees()
            ),
        });
    }
    out
}

/// The elastic deformation over a flight: the first (time, station) where the elastic
/// slope exceeds its limit and the largest (time, slope); the first (time, strain,
/// station) where the extreme-fibre strain exceeds its limit and the largest.
#[derive(Default)]
struct Deformation {
    slope_first: Option<(f64, f64)>,
    slope_max: (f64, f64),
    strain_first: Option<(f64, f64, f64)>,
    strain_max: (f64, f64, f64),
}

impl Deformation {
    /// Scans every sample of `flight`: its largest elastic slope (at the segment midpoints)
    /// and strain r |M| / EI (at the grid edges), found by the loads of the sample.
    fn scan(vehicle: &Vehicle, flight: &Trajectory, c: &TrustCriteria) -> Deformation {
        let mut d = Deformation::default();
        // the sample with the largest strain, whose station is found once at the end
        let mut strain_top: Option<&Sample> = None;
        for x in &flight.samples {
            // the largest slope and strain of the sample, found by its loads' sweep
            let u1 = peak_slope(x);
            if u1 > d.slope_max.1 {
                d.slope_max = (x.time_s, u1);
            }
            if d.slope_first.is_none() && u1 > c.max_elastic_slope_rad {
                let st = first_station_above(vehicle, flight, x, c.max_elastic_slope_rad);
                d.slope_first = Some((x.time_s, st));
            }
            let eps = peak_strain(x);
            if eps > strain_top.map_or(0.0, peak_strain) {
                strain_top = Some(x);
            }
            if d.strain_first.is_none() && eps > c.max_strain {
                d.strain_first = first_strain_edge(vehicle, flight, x, |e| e > c.max_strain);
            }
        }
        if let Some(x) = strain_top {
            let top = peak_strain(x);
            d.strain_max =
                first_strain_edge(vehicle, flight, x, |e| e == top).unwrap_or((x.time_s, top, 0.0));
        }
        d
    }
}

/// The largest elastic slope along the body at sample `x`: flown in both planes the
/// resultant |(u'_pitch, u'_yaw)| (the centreline's angle to the undeformed axis, which the
/// small-deflection model takes as small), else the pitch plane's |u'|.
fn peak_slope(x: &Sample) -> f64 {
    x.yaw.as_ref().map_or(x.peak_elastic_slope_rad, |y| {
        y.peak_resultant_elastic_slope_rad
    })
}

/// The first segment midpoint from the gimbal (m) where the elastic slope
/// |u'| = |sum phi_i'(s_j) q_i| of sample `x` of `flight` exceeds `limit` (rad; flown in
/// both planes the resultant of the two planes' slopes, each of its own modal coordinates),
/// from the mode slopes of the vehicle at the sample's time as the flight took them.
fn first_station_above(vehicle: &Vehicle, flight: &Trajectory, x: &Sample, limit: f64) -> f64 {
    let at = vehicle.at(crate::flight::property_time(
        vehicle,
        &flight.options.model,
        x.time_s,
    ));
    let terms = at.interval();
    (0..vehicle.grid.len())
        .find(|&j| {
            let seg = terms.segment(j, at.weight, flight.modes);
            let slope = |q: &[f64]| -> f64 { (0..flight.modes).map(|i| seg.slope[i] * q[i]).sum() };
            let u1 = slope(&x.modal_m);
            let u = x
                .yaw
                .as_ref()
                .map_or(u1.abs(), |y| crate::numerics::norm2(u1, slope(&y.modal_m)));
            u > limit
        })
        .map_or(vehicle.grid.mids[0], |j| vehicle.grid.mids[j])
}

/// The largest extreme-fibre strain r |M| / EI along the body at sample `x`: of the
/// resultant moment flown in both planes (the material sees the resultant; either plane's
/// alone can be under a limit the resultant is over), else of the pitch plane's.
fn peak_strain(x: &Sample) -> f64 {
    x.yaw
        .as_ref()
        .map_or(x.peak_bending_strain, |y| y.peak_resultant_strain)
}

/// The first grid edge from the gimbal where the extreme-fibre strain e = r |M| / EI of
/// sample `x` of `flight` satisfies `holds(e)` (|M| the resultant flown in both planes,
/// [`Sample::moment_magnitude_at`]; edges without a positive EI, whose r / EI is NaN,
/// never do): (time, strain, station).
fn first_strain_edge(
    vehicle: &Vehicle,
    flight: &Trajectory,
    x: &Sample,
    holds: impl Fn(f64) -> bool,
) -> Option<(f64, f64, f64)> {
    // r / EI at each edge (EI is the structure's: the same in every snapshot)
    let per_moment = &vehicle.snapshots[0].strain_per_moment_edge;
    per_moment
        .iter()
        .take(x.bending_moment_distribution_n_m.len())
        .enumerate()
        .map(|(i, k)| (i, k * x.moment_magnitude_at(i)))
        .find(|(_, e)| holds(*e))
        .map(|(i, e)| {
            let st = flight.load_stations_m.get(i).copied().unwrap_or(0.0);
            (x.time_s, e, st)
        })
}

/// Check 2, elastic deformation: the slope, then the strain, beyond the small-deflection
/// and linear-elastic models.
fn deformation_warnings(
    vehicle: &Vehicle,
    flight: &Trajectory,
    c: &TrustCriteria,
) -> Vec<FlightWarning> {
    let d = Deformation::scan(vehicle, flight, c);
    let mut out = Vec::new();
    if let Some((t, st)) = d.slope_first {
        out.push(FlightWarning {
            kind: WarningKind::LargeElasticDeformation,
            time_s: t,
            quantity: "elastic slope |u'| (rad)".into(),
            value: d.slope_max.1,
            limit: c.max_elastic_slope_rad,
            untrusted: true,
            message: format!(
                "elastic slope above {:.2} rad at {t:.1} s (station {st:.1} m; up to {:.3} rad at {:.1} s): beyond the small-deflection model",
                c.max_elastic_slope_rad, d.slope_max.1, d.slope_max.0
            ),
        });
    }
    if let Some((t, _, st)) = d.strain_first {
        out.push(FlightWarning {
            kind: WarningKind::LargeElasticDeformation,
            time_s: t,
            quantity: "extreme-fibre bending strain r |M| / EI (%)".into(),
            value: 100.0 * d.strain_max.1,
            limit: 100.0 * c.max_strain,
            untrusted: true,
            message: format!(
                "bending strain above {:.2} % at {t:.1} s (station {st:.1} m; up to {:.2} % at {:.1} s, station {:.1} m): beyond the linear-elastic structure",
                100.0 * c.max_strain,
                100.0 * d.strain_max.1,
                d.strain_max.0,
                d.strain_max.2
            ),
        });
    }
    out
}

/// The coordinates of `plane` watched for growing oscillations: each bending mode and each
/// slosh mass, as (name, oscillatory part at the samples, amplitude floor).
fn oscillating_coordinates(
    vehicle: &Vehicle,
    (flight, plane): (&Trajectory, Plane),
    c: &TrustCriteria,
    t: &[f64],
) -> Vec<(String, Vec<f64>, f64)> {
    let s = &flight.samples;
    let mut coords: Vec<(String, Vec<f64>, f64)> = Vec::new();
    for i in 0..flight.modes {
        let q: Vec<f64> = s
            .iter()
            .map(|x| coordinate(x, plane, |(q, _)| q[i]))
            .collect();
        let f: Vec<f64> = s.iter().map(|x| x.bending_frequency_hz[i]).collect();
        coords.push((
            format!(
                "bending mode {} ({}{}, m at the nose)",
                i + 1,
                plane.modal_symbol(),
                i + 1
            ),
            crate::numerics::oscillatory_part(t, &q, &f),
            c.modal_floor_m,
        ));
    }
    for k in 0..flight.slosh {
        let name = vehicle.tanks.get(k).map_or("tank", |t| t.name.as_str());
        let xi: Vec<f64> = s
            .iter()
            .map(|x| coordinate(x, plane, |(_, xi)| xi[k]))
            .collect();
        let f: Vec<f64> = s
            .iter()
            .map(|x| slosh_frequency_hz(vehicle, x, k))
            .collect();
        coords.push((
            format!(
                "slosh mass {} ({}{}, m), {name}",
                k + 1,
                plane.slosh_symbol(),
                k + 1
            ),
            crate::numerics::oscillatory_part(t, &xi, &f),
            c.slosh_floor_m,
        ));
    }
    coords
}

/// The frequency of slosh mass `k` at the sample `x` (Hz): w_k = sqrt(w_k^2 per unit axial
/// specific force x (T - D) / m).
fn slosh_frequency_hz(vehicle: &Vehicle, x: &Sample, k: usize) -> f64 {
    let (sa, sb, w) = vehicle.snapshot_pair(x.time_s);
    let per = crate::numerics::lerp(
        sa.slosh[k].frequency_squared_per_accel,
        sb.slosh[k].frequency_squared_per_accel,
        w,
    );
    let ax = (x.thrust_n - x.drag_n) / x.mass_kg.max(1.0);
    (per * ax).max(0.0).sqrt() / (2.0 * std::f64::consts::PI)
}

/// Check 3, growing oscillations: the first growth of each watched coordinate of `plane`.
fn oscillation_warnings(
    vehicle: &Vehicle,
    flight: &Trajectory,
    c: &TrustCriteria,
    plane: Plane,
) -> Vec<FlightWarning> {
    let t: Vec<f64> = flight.samples.iter().map(|x| x.time_s).collect();
    let mut out = Vec::new();
    for (name, x, floor) in oscillating_coordinates(vehicle, (flight, plane), c, &t) {
        let a = window_amplitudes(&t, &x, c.oscillation_window_s);
        if let Some((t0, t1, a0, a1)) = growth(&a, c, floor) {
            let sigma = if a0 > 0.0 && t1 > t0 {
                (a1 / a0).ln() / (t1 - t0)
            } else {
                0.0
            };
            out.push(FlightWarning {
                kind: WarningKind::GrowingOscillation,
                time_s: t0,
                quantity: format!("amplitude of {name}"),
                value: a1,
                limit: floor,
                untrusted: true,
                message: format!(
                    "growing oscillation of {name} from {t0:.1} s: amplitude {a0:.3e} to {a1:.3e} by {t1:.1} s (growth rate {sigma:.2} 1/s)"
                ),
            });
        }
    }
    out
}

/// True when a warning of `w` makes the flight untrusted (exit code 1).
pub fn untrusted(w: &[FlightWarning]) -> bool {
    w.iter().any(|x| x.untrusted)
}

/// The outcome of a flight with warnings `w`: an error naming the first untrusted warning
/// and how many there are (exit code 1), or Ok when none makes the flight untrusted.
pub fn exit_status(w: &[FlightWarning]) -> crate::Result<()> {
    let bad: Vec<&FlightWarning> = w.iter().filter(|x| x.untrusted).collect();
    match bad.first() {
        None => Ok(()),
        Some(first) => Err(crate::Error::Run(format!(
            "the model cannot trust this flight ({} untrusted warning{}; outputs written): {}",
            bad.len(),
            if bad.len() == 1 { "" } else { "s" },
            first.message
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn growth_is_flagged_when_it_ends_above_the_amplitude_floor_and_not_below() {
        // An oscillation that grows for 15 s and then holds its amplitude: the detector's
        // verdict hangs on the held amplitude against the floor of the coordinate's kind
        // (1 cm at the nose for a bending mode, 5 cm for a slosh mass). The 2 s windows
        // measure a held amplitude to within 10 % for mode 1 (2.0 Hz, four periods a
        // window) but only to within 20 % for the LOX slosh mass (0.6 Hz, 1.2 periods), so
        // the held amplitudes are 3 % and 25 % either side of the floor; the floor
        // comparison itself is tested exactly below.
        let v = Vehicle::default_booster();
        let c = TrustCriteria::default();
        let bending = |s: &Sample| s.bending_frequency_hz[0];
        let slosh = |s: &Sample| slosh_frequency_hz(&v, s, 1);
        type Coordinate = fn(&mut Sample) -> &mut f64;
        type Case<'a> = (
            &'a str,
            f64,
            (f64, f64),
            &'a dyn Fn(&Sample) -> f64,
            Coordinate,
        );
        let cases: [Case; 2] = [
            (
                "bending mode 1",
                c.modal_floor_m,
                (1.03, 0.97),
                &bending,
                |s| &mut s.modal_m[0],
            ),
            ("slosh mass 2", c.slosh_floor_m, (1.25, 0.8), &slosh, |s| {
                &mut s.slosh_m[1]
            }),
        ];
        for (what, floor, (up, down), frequency, coordinate) in cases {
            let above = flight_with_growth(&v, up * floor, frequency, coordinate);
            let w = growth_warnings(&v, &above);
            assert_eq!(w.len(), 1, "{what} at {up} x its floor: {w:?}");
            assert!(w[0].message.contains(what), "{}", w[0].message);
            assert!(w[0].untrusted && w[0].limit == floor);
            // the amplitude reached: the largest window amplitude of the growth's end
            assert!(
                w[0].value >= floor && (w[0].value / (up * floor) - 1.0).abs() < 0.2,
                "{what}: {} vs {}",
                w[0].value,
                up * floor
            );
            // onset: the first of the growing windows before the held amplitude
            assert!(w[0].time_s < 25.0, "{}", w[0].time_s);
            let below = flight_with_growth(&v, down * floor, frequency, coordinate);
            let w = growth_warnings(&v, &below);
            assert!(w.is_empty(), "{what} at {down} x its floor: {w:?}");
        }
        // the floor comparison on exact window amplitudes growing 1.5 times a window: a
        // growth that ends 2 % above the floor is one, 2 % below is none
        for floor in [c.modal_floor_m, c.slosh_floor_m] {
            for (end, flagged) in [(1.02 * floor, true), (0.98 * floor, false)] {
                let a: Vec<(f64, f64, f64)> = (0..8)
                    .map(|k| {
                        let t = 2.0 * k as f64;
                        (t, t + 2.0, end / 1.5f64.powi(7 - k))
                    })
                    .collect();
                assert_eq!(growth(&a, &c, floor).is_some(), flagged, "{end} vs {floor}");
            }
        }
    }

    #[test]
    fn window_amplitude_of_a_growing_sine_gives_its_rate() {
        // A e^{0.3 t} sin(2 pi 2 t) on a ramp: successive 2 s windows grow by e^0.6
        let t: Vec<f64> = (0..=3000).map(|i| i as f64 * 0.01).collect();
        let x: Vec<f64> = t
            .iter()
            .map(|&t| {
                0.01 * t + 1e-4 * (0.3 * t).exp() * (2.0 * std::f64::consts::PI * 2.0 * t).sin()
            })
            .collect();
        let a = window_amplitudes(&t, &x, 2.0);
        assert_eq!(a.len(), 15);
        for w in a.windows(2) {
            let r = (w[1].2 / w[0].2).ln() / 2.0;
            assert!((r - 0.3).abs() < 0.03, "{r}");
        }
        let c = TrustCriteria::default();
        let (t0, t1, a0, a1) = growth(&a, &c, 1e-3).unwrap();
        assert_eq!(t0, 0.0);
        assert!((t1 - 30.0).abs() < 0.02);
        let sigma = (a1 / a0).ln() / (t1 - t0);
        assert!((sigma - 0.3).abs() < 0.02, "{sigma}");
        // a decaying one never grows
        let y: Vec<f64> = t
            .iter()
            .map(|&t| (-0.3 * t).exp() * (2.0 * std::f64::consts::PI * 2.0 * t).sin())
            .collect();
        assert!(growth(&window_amplitudes(&t, &y, 2.0), &c, 0.0).is_none());
    }

    /// A calm-air flight of the shipped booster to 40 s whose bending and slosh
    /// coordinates are replaced: `coordinate(sample)` gets a sine at that coordinate's own
    /// frequency along the flight, growing at 0.3 1/s (1.82 times a 2 s window) until 25 s
    /// and holding the amplitude `held` after; every other coordinate is zero.
    fn flight_with_growth(
        v: &Vehicle,
        held: f64,
        frequency: impl Fn(&Sample) -> f64,
        coordinate: impl Fn(&mut Sample) -> &mut f64,
    ) -> Trajectory {
        let opts = crate::flight::FlightOptions {
            time_limit_s: 40.0,
            ..Default::default()
        };
        let mut flight = crate::flight::fly(v, None, &opts).unwrap();
        let mut phase = 0.0;
        let mut prev_t = 0.0;
        for s in &mut flight.samples {
            phase += 2.0 * std::f64::consts::PI * frequency(s) * (s.time_s - prev_t);
            prev_t = s.time_s;
            let amplitude = held * (0.3 * (s.time_s - 25.0).min(0.0)).exp();
            s.modal_m = [0.0; crate::vehicle::MAX_MODES];
            s.slosh_m = [0.0; crate::vehicle::MAX_TANKS];
            *coordinate(s) = amplitude * phase.sin();
        }
        flight
    }

    /// The growing-oscillation warnings of `flight`.
    fn growth_warnings(v: &Vehicle, flight: &Trajectory) -> Vec<FlightWarning> {
        assess(v, flight, &TrustCriteria::default())
            .into_iter()
            .filter(|w| w.kind == WarningKind::GrowingOscillation)
            .collect()
    }
}
