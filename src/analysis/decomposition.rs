//! Where the load comes from: the bending moment at the load station of a flexible flight
//! split into the moment of the rigid vehicle, the static-aeroelastic increment, the dynamic
//! (modal) increment and the slosh contribution.
//!
//! Three flights of the same vehicle through the same wind are flown: the flexible flight,
//! its static-aeroelastic reference (elastic and slosh freedoms in static equilibrium,
//! [`crate::flight::FlightSystem`]) and the rigid comparison (both frozen). The flexible
//! flight also carries, at every sample, the static equilibrium on its *own* rigid-body and
//! controller state ([`crate::flight::Trajectory::static_on_trajectory`]): the
//! one-trajectory reference M_s1, whose difference from M_f is the modal and slosh dynamics
//! alone, with none of the slow drift between two separately flown trajectories.
//!
//! With M_f, M_s, M_r the station moments of the three flights at the same time, M_s1 the
//! one-trajectory static moment, and S_f, S_s1 the parts of M_f and M_s1 carried by the
//! slosh masses' motion relative to their tanks
//! ([`crate::flight::Sample::slosh_relative_moment_n_m`]; S_r = 0):
//!
//! - rigid: M_r;
//! - static-aeroelastic increment: M_s1 - S_s1 - M_r (the bent vehicle's extra aerodynamic
//!   and thrust load, in equilibrium);
//! - dynamic (modal) increment: (M_f - M_s1) - (S_f - S_s1) (the bending modes' vibration);
//! - slosh contribution: S_f (the liquid's relative motion, static and dynamic);
//!
//! which add up to M_f exactly. The dynamic increment of the whole response is M_f - M_s1
//! (modal and slosh dynamics together), split into frequency bands ([`Band`]) that add up
//! to it. A flexible flight flown without the one-trajectory reference (older callers) is
//! decomposed on the reference flight, M_s1 = M_s, and [`Decomposition::increment_basis`]
//! says so. The two-flight increment M_f - M_s stays in every sample
//! ([`Parts::dynamic_increment_two_flight_n_m`]).
//!
//! Two ratios of peaks (each flight's own peak |M| at the station): the static-aeroelastic
//! factor peak|M_s| / peak|M_r| and the dynamic amplification peak|M_f| / peak|M_s|, both
//! of separately flown flights as the seed paper defines them. `docs/equations.md` relates
//! them to the seed paper's figures. The three flights are flown, and the decomposition
//! attached, by [`crate::study::fly_with_references`].

use super::peak::Peak;
use crate::flight::{Sample, StaticOnTrajectory, Trajectory};
use serde::Serialize;

/// The parts of the station moment at one instant (N m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Parts {
    /// Time t (s).
    pub time_s: f64,
    /// Flexible flight's moment M_f (N m).
    pub flexible_n_m: f64,
    /// Static-aeroelastic reference flight's moment M_s (N m).
    pub static_elastic_n_m: f64,
    /// Static-aeroelastic moment on the flexible flight's own state M_s1 (N m; M_s when the
    /// flight carries no one-trajectory reference).
    pub static_elastic_on_trajectory_n_m: f64,
    /// Rigid comparison's moment M_r (N m).
    pub rigid_n_m: f64,
    /// Static-aeroelastic increment M_s1 - S_s1 - M_r (N m).
    pub static_aeroelastic_increment_n_m: f64,
    /// Dynamic (modal) increment (M_f - M_s1) - (S_f - S_s1) (N m).
    pub dynamic_modal_increment_n_m: f64,
    /// Slosh contribution S_f (N m).
    pub slosh_n_m: f64,
    /// Dynamic increment of the whole response M_f - M_s1 (N m).
    pub dynamic_increment_n_m: f64,
    /// Dynamic increment against the reference flight, M_f - M_s (N m): it holds the slow
    /// drift of two separately flown trajectories as well.
    pub dynamic_increment_two_flight_n_m: f64,
}

impl Parts {
    /// The parts at one instant from the three flights' samples at that instant and the
    /// static equilibrium on the flexible flight's own state (`None`: the reference flight's).
    pub fn of(
        flexible: &Sample,
        static_elastic: &Sample,
        rigid: &Sample,
        on_trajectory: Option<&StaticOnTrajectory>,
    ) -> Parts {
        let (mf, ms, mr) = (
            flexible.bending_moment_n_m,
            static_elastic.bending_moment_n_m,
            rigid.bending_moment_n_m,
        );
        let (ms1, ss1) = match on_trajectory {
            Some(o) => (o.bending_moment_n_m, o.slosh_relative_moment_n_m),
            None => (ms, static_elastic.slosh_relative_moment_n_m),
        };
        let sf = flexible.slosh_relative_moment_n_m;
        Parts {
            time_s: flexible.time_s,
            flexible_n_m: mf,
            static_elastic_n_m: ms,
            static_elastic_on_trajectory_n_m: ms1,
            rigid_n_m: mr,
            static_aeroelastic_increment_n_m: ms1 - ss1 - mr,
            dynamic_modal_increment_n_m: (mf - ms1) - (sf - ss1),
            slosh_n_m: sf,
            dynamic_increment_n_m: mf - ms1,
            dynamic_increment_two_flight_n_m: mf - ms,
        }
    }

    /// The sum rigid + static increment + dynamic (modal) increment + slosh (N m): M_f.
    pub fn sum_n_m(&self) -> f64 {
        self.rigid_n_m
            + self.static_aeroelastic_increment_n_m
            + self.dynamic_modal_increment_n_m
            + self.slosh_n_m
    }
}

/// What the dynamic increment is measured against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum IncrementBasis {
    /// The static equilibrium on the flexible flight's own state, M_f - M_s1.
    OneTrajectory,
    /// The separately flown static-aeroelastic reference, M_f - M_s.
    TwoFlights,
}

/// One frequency band of the dynamic increment M_f - M_s1.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Band {
    /// What responds in the band: "below 0.5 Hz", "slosh", "mode 1", ...
    pub name: String,
    /// Lower edge (Hz; 0 for the lowest band).
    pub low_hz: f64,
    /// Upper edge (Hz; None for the highest band).
    pub high_hz: Option<f64>,
    /// The band's largest |part| over the flight (N m), with its time and altitude.
    pub peak_n_m: Peak,
    /// That peak as a fraction of peak|M_f|.
    pub peak_fraction: f64,
    /// The band's part at the flexible peak's time (N m).
    pub at_peak_n_m: f64,
}

/// The lower edge of the slosh band (Hz): below it the increment holds what is neither slosh
/// nor bending (on one trajectory, nothing but the static solve's remainder).
pub const QUASI_STATIC_EDGE_HZ: f64 = 0.5;

/// The band edges of a flight whose bending frequencies at the peak are `f` (Hz, the first
/// `modes`): [`QUASI_STATIC_EDGE_HZ`], half the first mode's frequency (the top of the slosh
/// band), then the geometric mean of each pair of neighbouring modes; with their names.
pub fn band_edges(f: &[f64], modes: usize) -> (Vec<f64>, Vec<String>) {
    let mut edges = vec![QUASI_STATIC_EDGE_HZ];
    let mut names = vec![format!("below {QUASI_STATIC_EDGE_HZ} Hz")];
    if modes > 0 && f[0] > 2.0 * QUASI_STATIC_EDGE_HZ {
        edges.push(0.5 * f[0]);
        names.push("slosh".into());
        for i in 1..modes {
            edges.push((f[i - 1] * f[i]).sqrt());
            names.push(format!("mode {i}"));
        }
        names.push(format!("mode {modes}"));
    } else {
        names.push("slosh and bending".into());
    }
    (edges, names)
}

/// The decomposition of the flexible flight's peak, at its time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PeakParts {
    /// Altitude of the flexible flight at the peak (m).
    pub altitude_m: f64,
    /// The parts at the peak's time.
    pub parts: Parts,
    /// Rigid part as a fraction of M_f.
    pub rigid_fraction: f64,
    /// Static-aeroelastic increment as a fraction of M_f.
    pub static_aeroelastic_fraction: f64,
    /// Dynamic (modal) increment as a fraction of M_f.
    pub dynamic_modal_fraction: f64,
    /// Slosh contribution as a fraction of M_f.
    pub slosh_fraction: f64,
}

/// The decomposition of a flexible flight's station moment.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Decomposition {
    /// The load station (m from the gimbal).
    pub load_station_m: f64,
    /// Static-aeroelastic factor peak|M_s| / peak|M_r|.
    pub static_aeroelastic_factor: f64,
    /// Dynamic amplification peak|M_f| / peak|M_s|.
    pub dynamic_amplification: f64,
    /// Peak of the flexible flight's moment (N m).
    pub peak_flexible_n_m: Peak,
    /// Peak of the static-aeroelastic reference's moment (N m).
    pub peak_static_elastic_n_m: Peak,
    /// Peak of the rigid comparison's moment (N m).
    pub peak_rigid_n_m: Peak,
    /// The flexible peak decomposed.
    pub peak: PeakParts,
    /// Peak of the dynamic increment M_f - M_s (N m) and its time and altitude.
    pub peak_dynamic_increment_n_m: Peak,
    /// That peak as a fraction of peak|M_f|.
    pub peak_dynamic_increment_fraction: f64,
    /// What the dynamic increment is measured against.
    pub increment_basis: IncrementBasis,
    /// Peak of the two-flight increment M_f - M_s (N m), for comparison.
    pub peak_dynamic_increment_two_flight_n_m: Peak,
    /// The dynamic increment's frequency bands ([`band_edges`] at the flexible peak's
    /// time), which add up to it.
    pub bands: Vec<Band>,
    /// Samples compared (the three flights' common samples).
    pub samples: usize,
    /// The parts at every common sample (not in JSON: timeseries.csv carries them).
    #[serde(skip)]
    pub series: Vec<Parts>,
    /// The envelope of |M_f - M_s| at every common sample (N m): its largest magnitude
    /// within half a first-mode period either side (not in JSON).
    #[serde(skip)]
    pub dynamic_increment_envelope_n_m: Vec<f64>,
    /// Each band's part of the dynamic increment at every common sample (N m; not in JSON).
    #[serde(skip)]
    pub band_series: Vec<Vec<f64>>,
}

/// The peak of the load-station moment over the first `n` samples.
fn moment_peak(samples: &[Sample], n: usize) -> Peak {
    super::peak::peak_by(&samples[..n], |s| s.bending_moment_n_m)
}

/// The envelope of `values` at `times` (increasing): at each sample the largest |value|
/// within `half_width(j)` seconds either side.
///
/// Linear in the sample count: each sample's window [L_j, R_j] is found by bisection, and
/// while the windows only move forward (L and R never decrease, as with a half width that
/// changes more slowly than time, half a first-mode period) the maxima come from a
/// monotone queue of candidates, each sample entering and leaving it once; windows that
/// move back are scanned directly.
pub fn envelope(times: &[f64], values: &[f64], half_width: impl Fn(usize) -> f64) -> Vec<f64> {
    let n = times.len().min(values.len());
    let (times, values) = (&times[..n], &values[..n]);
    let windows: Vec<(usize, usize)> = (0..n)
        .map(|j| {
            let hw = half_width(j);
            let left = times[..j].partition_point(|t| times[j] - t > hw);
            let right = j + times[j + 1..].partition_point(|t| t - times[j] <= hw);
            (left, right)
        })
        .collect();
    let scan = |(l, r): (usize, usize)| values[l..=r].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let forward = windows
        .windows(2)
        .all(|w| w[1].0 >= w[0].0 && w[1].1 >= w[0].1);
    if !forward {
        return windows.into_iter().map(scan).collect();
    }
    // indices of the window by decreasing |value|: the front is the window's largest
    let mut queue = std::collections::VecDeque::new();
    let mut next = 0;
    windows
        .into_iter()
        .map(|(l, r)| {
            while next <= r {
                let v = values[next].abs();
                while queue.back().is_some_and(|&k: &usize| values[k].abs() <= v) {
                    queue.pop_back();
                }
                queue.push_back(next);
                next += 1;
            }
            while queue.front().is_some_and(|&k| k < l) {
                queue.pop_front();
            }
            queue.front().map_or(0.0, |&k| values[k].abs())
        })
        .collect()
}

/// Decomposes the station moment of `flexible` with its static-aeroelastic reference and
/// its rigid comparison (same vehicle, wind and sample times). The three are compared over
/// their common samples (a flight that reached the profile's top a sample earlier ends the
/// comparison there). Errors name what does not match.
pub fn decompose(
    flexible: &Trajectory,
    static_elastic: &Trajectory,
    rigid: &Trajectory,
) -> Result<Decomposition, String> {
    if (flexible.load_station_m - static_elastic.load_station_m).abs() > 1e-9
        || (flexible.load_station_m - rigid.load_station_m).abs() > 1e-9
    {
        return Err("the three flights have different load stations".into());
    }
    let (f, s, r) = (&flexible.samples, &static_elastic.samples, &rigid.samples);
    let n = f
        .iter()
        .zip(s)
        .zip(r)
        .take_while(|((a, b), c)| {
            (a.time_s - b.time_s).abs() < 1e-9 && (a.time_s - c.time_s).abs() < 1e-9
        })
        .count();
    if n == 0 {
        return Err("the three flights have no common sample times".into());
    }
    // the one-trajectory reference when it covers every common sample
    let on = Some(&flexible.static_on_trajectory).filter(|o| o.len() >= n);
    let basis = if on.is_some() {
        IncrementBasis::OneTrajectory
    } else {
        IncrementBasis::TwoFlights
    };
    let series: Vec<Parts> = (0..n)
        .map(|j| Parts::of(&f[j], &s[j], &r[j], on.map(|o| &o[j])))
        .collect();
    let times: Vec<f64> = series.iter().map(|p| p.time_s).collect();
    let dynamic: Vec<f64> = series.iter().map(|p| p.dynamic_increment_n_m).collect();
    let env = envelope(&times, &dynamic, |j| {
        let f1 = f[j].bending_frequency_hz[0];
        if f1 > 0.0 {
            0.5 / f1
        } else {
            0.25
        }
    });
    let (pf, ps, pr) = (moment_peak(f, n), moment_peak(s, n), moment_peak(r, n));
    let jp = f[..n]
        .iter()
        .position(|x| x.time_s == pf.time_s)
        .unwrap_or(0);
    let at = series[jp];
    let frac = |x: f64| {
        if at.flexible_n_m != 0.0 {
            x / at.flexible_n_m
        } else {
            0.0
        }
    };
    let pd = super::peak::peak_of(
        series
            .iter()
            .zip(f)
            .map(|(p, s)| (p.dynamic_increment_n_m, p.time_s, s.altitude_m)),
    );
    let ratio = |a: f64, b: f64| if b != 0.0 { a.abs() / b.abs() } else { 0.0 };
    let pd2 = super::peak::peak_of(
        series
            .iter()
            .zip(f)
            .map(|(p, s)| (p.dynamic_increment_two_flight_n_m, p.time_s, s.altitude_m)),
    );
    let (edges, names) = band_edges(&f[jp].bending_frequency_hz, flexible.modes);
    let band_series =
        crate::numerics::band_split(&dynamic, flexible.options.sample_rate_hz, &edges)
            .unwrap_or_else(|| vec![dynamic.clone()]);
    let lows = std::iter::once(0.0).chain(edges.iter().copied());
    let highs = edges.iter().map(|&e| Some(e)).chain(std::iter::once(None));
    let bands = band_series
        .iter()
        .zip(names)
        .zip(lows.zip(highs))
        .map(|((b, name), (low_hz, high_hz))| {
            let peak =
                super::peak::peak_of(b.iter().zip(f).map(|(&v, s)| (v, s.time_s, s.altitude_m)));
            Band {
                name,
                low_hz,
                high_hz,
                peak_fraction: ratio(peak.value, pf.value),
                peak_n_m: peak,
                at_peak_n_m: b[jp],
            }
        })
        .collect();
    Ok(Decomposition {
        load_station_m: flexible.load_station_m,
        static_aeroelastic_factor: ratio(ps.value, pr.value),
        dynamic_amplification: ratio(pf.value, ps.value),
        peak_flexible_n_m: pf,
        peak_static_elastic_n_m: ps,
        peak_rigid_n_m: pr,
        peak: PeakParts {
            altitude_m: f[jp].altitude_m,
            parts: at,
            rigid_fraction: frac(at.rigid_n_m),
            static_aeroelastic_fraction: frac(at.static_aeroelastic_increment_n_m),
            dynamic_modal_fraction: frac(at.dynamic_modal_increment_n_m),
            slosh_fraction: frac(at.slosh_n_m),
        },
        peak_dynamic_increment_n_m: pd,
        peak_dynamic_increment_fraction: ratio(pd.value, pf.value),
        increment_basis: basis,
        peak_dynamic_increment_two_flight_n_m: pd2,
        bands,
        samples: n,
        series,
        dynamic_increment_envelope_n_m: env,
        band_series,
    })
}

impl Decomposition {
    /// The local dynamic amplification around time `t` (s): max|M_f| / max|M_s| over the
    /// samples within `half_window_s` of `t` (`None` if no sample is there).
    pub fn local_dynamic_amplification(&self, t: f64, half_window_s: f64) -> Option<f64> {
        let w: Vec<&Parts> = self
            .series
            .iter()
            .filter(|p| (p.time_s - t).abs() <= half_window_s)
            .collect();
        let mf = w
            .iter()
            .map(|p| p.flexible_n_m.abs())
            .fold(None, |a: Option<f64>, x| Some(a.map_or(x, |a| a.max(x))))?;
        let ms = w
            .iter()
            .map(|p| p.static_elastic_n_m.abs())
            .fold(0.0, f64::max);
        (ms > 0.0).then_some(mf / ms)
    }

    /// The largest relative error of the sum rigid + increments + slosh against M_f over
    /// the samples, relative to max(|M_f|, 1e-9 peak|M_f|) at each (a consistency check).
    pub fn largest_sum_error(&self) -> f64 {
        let floor = 1e-9 * self.peak_flexible_n_m.value.abs();
        self.series
            .iter()
            .map(|p| (p.sum_n_m() - p.flexible_n_m).abs() / p.flexible_n_m.abs().max(floor))
            .fold(0.0, f64::max)
    }
}
