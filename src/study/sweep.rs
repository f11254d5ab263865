//! The tuned-gust sweep: which gust wavelengths and altitudes hurt the vehicle, whatever
//! profile it flies.
//!
//! A 1-cosine gust ([`crate::wind::OneMinusCosineGust`]) of half-wavelength H (its whole
//! thickness 2H: one cycle of a cosine of wavelength 2H) and amplitude A is superposed on
//! the profile (or on calm air), centred at each altitude h_c of a grid, for each H of a
//! grid; each gusted profile is flown with its references ([`crate::study::study`] with the
//! rigid and static-aeroelastic flights), in parallel. In the gust's window, from the time
//! the vehicle reaches h_c - H less [`SweepOptions::pad_s`] to the time it reaches h_c + H
//! plus it, each cell records the peak bending moment at the load station M_flex and the
//! peak dynamic increment M_flex - M_static-elastic (the modal dynamics the gust excites),
//! and the same two peaks of the flight without the gust in the same window, so that what
//! the gust adds can be read.
//!
//! With [`SweepOptions::cycles`] N > 1 the gust is a train of N such cycles end to end, a
//! sustained sinusoid of wavelength 2H: a single pulse excites a mode best when it lasts
//! longer than the mode's period (for the shipped booster at max q, 2H = 1.26 times the
//! resonant wavelength), a train at the resonant wavelength itself.
//!
//! The amplitude is one number for every H: by default [`DESIGN_GUST_AMPLITUDE_M_S`], the
//! 9 m/s (about 30 ft/s) discrete gust of the Apollo and Space Shuttle design criteria for
//! half-wavelengths of 60 to 300 m (NASA-HDBK-1001, Leahy 2008, section 2.3); outside
//! that band the criterion's magnitude is lower, so a fixed 9 m/s is conservative there.

use crate::flight::FlightOptions;
use crate::vehicle::Vehicle;
use crate::wind::{OneMinusCosineGust, WindProfile};
use crate::{Error, Result};
use rayon::prelude::*;
use serde::Serialize;

/// The gust amplitude of the Apollo and Space Shuttle discrete-gust criterion (m/s), for
/// half-wavelengths of 60 to 300 m (NASA-HDBK-1001, Leahy 2008).
pub const DESIGN_GUST_AMPLITUDE_M_S: f64 = 9.0;

/// The default half-wavelengths H (m): 15 to 600 m, about evenly on a log scale.
pub const DEFAULT_HALF_WAVELENGTHS_M: [f64; 13] = [
    15.0, 20.0, 30.0, 40.0, 50.0, 60.0, 80.0, 100.0, 150.0, 200.0, 300.0, 400.0, 600.0,
];

/// The default altitudes of the gust's centre (m): 1 to 16 km every kilometre.
pub fn default_altitudes_m() -> Vec<f64> {
    (1..=16).map(|k| f64::from(k) * 1000.0).collect()
}

/// The most cycles of a tuned gust train ([`SweepOptions::cycles`]).
pub const MAX_GUST_CYCLES: u32 = 20;

/// The most cells of one sweep (each is three flights).
pub const MAX_SWEEP_CELLS: usize = 10_000;

/// What a sweep flies.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepOptions {
    /// The gust amplitude A (m/s).
    pub amplitude_m_s: f64,
    /// The half-wavelengths H (m).
    pub half_wavelengths_m: Vec<f64>,
    /// The altitudes of the gust's centre h_c (m).
    pub altitudes_m: Vec<f64>,
    /// Cycles N of the gust: 1 the discrete 1-cosine gust of the design criteria; N > 1 a
    /// train of N of them end to end (a sustained sinusoid of wavelength 2H, 2NH thick,
    /// centred at h_c), whose response builds up at resonance as a single pulse's cannot.
    pub cycles: u32,
    /// The widening of the gust's window on each side (s).
    pub pad_s: f64,
    /// How each flight is flown.
    #[serde(skip)]
    pub flight: FlightOptions,
}

/// One cell of the sweep: a half-wavelength and an altitude, and what the flight did in
/// the gust's window.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepCell {
    /// Half-wavelength H (m).
    pub half_wavelength_m: f64,
    /// Altitude of the gust's centre (m).
    pub altitude_m: f64,
    /// When the vehicle passes the centre (s); None if the flight ends below it.
    pub crossing_time_s: Option<f64>,
    /// The vehicle's vertical speed there (m/s).
    pub vertical_speed_m_s: Option<f64>,
    /// Dynamic pressure there (Pa).
    pub dynamic_pressure_pa: Option<f64>,
    /// The time the vehicle takes through the gust at that speed, 2NH / vertical speed (s;
    /// N the cycles).
    pub gust_duration_s: Option<f64>,
    /// Peak bending moment at the load station in the window (N m, signed).
    pub peak_bending_moment_n_m: Option<f64>,
    /// Peak dynamic increment M_flex - M_static-elastic in the window (N m, signed).
    pub peak_dynamic_increment_n_m: Option<f64>,
    /// The same peaks of the flight without the gust, in the same window (N m, signed).
    pub baseline_peak_bending_moment_n_m: Option<f64>,
    /// The baseline's peak dynamic increment in the window (N m, signed).
    pub baseline_peak_dynamic_increment_n_m: Option<f64>,
    /// The peak of what the gust adds to the moment, M_gust(t) - M_baseline(t) at the same
    /// times, in the window (N m, signed): linear in the amplitude for a small gust.
    pub peak_gust_moment_n_m: Option<f64>,
    /// Why the cell has no values (a gust outside the profile, a failed flight).
    pub failed: Option<String>,
}

/// The sweep: every cell, and the worst of each measure.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sweep {
    /// The vehicle's name.
    pub vehicle: String,
    /// The profile's name ("calm air" without one).
    pub profile: String,
    /// The options.
    pub options: SweepOptions,
    /// Whether the flights took each segment's wind at its own altitude (gust penetration,
    /// [`crate::flight::ModelOptions::gust_penetration`]) or the CG's along the whole body.
    pub gust_penetration: bool,
    /// The cells, by half-wavelength then altitude.
    pub cells: Vec<SweepCell>,
    /// The cell of the largest |peak bending moment|.
    pub worst_load: Option<usize>,
    /// The cell of the largest |peak dynamic increment|.
    pub worst_dynamic_increment: Option<usize>,
}

/// A calm profile from the surface to 40 km (above any flight of the booster to burnout).
fn calm_profile() -> WindProfile {
    let h = vec![0.0, 40_000.0];
    let zero = vec![0.0; 2];
    WindProfile::from_parts(
        crate::wind::ProfileMetadata {
            name: "calm air".into(),
            ..Default::default()
        },
        h,
        zero.clone(),
        zero.clone(),
        zero,
    )
    .expect("a valid calm profile")
}

/// The peaks (signed) of the moment and the dynamic increment of `st` in `(t0, t1)`.
fn peaks_in(st: &crate::study::Study, (t0, t1): (f64, f64)) -> (Option<f64>, Option<f64>) {
    use crate::analysis::peak_of;
    let within = |t: f64| t >= t0 && t <= t1;
    let s = &st.flight.samples;
    let moment = s.iter().any(|x| within(x.time_s)).then(|| {
        peak_of(
            s.iter()
                .filter(|x| within(x.time_s))
                .map(|x| (x.bending_moment_n_m, x.time_s, x.altitude_m)),
        )
        .value
    });
    let dynamic = st.decomposition().and_then(|d| {
        d.series.iter().any(|p| within(p.time_s)).then(|| {
            peak_of(
                d.series
                    .iter()
                    .filter(|p| within(p.time_s))
                    .map(|p| (p.dynamic_increment_n_m, p.time_s, 0.0)),
            )
            .value
        })
    });
    (moment, dynamic)
}

/// The index of the sample nearest `t`.
fn nearest(s: &[crate::flight::Sample], t: f64) -> usize {
    let j = s.partition_point(|x| x.time_s < t).min(s.len() - 1);
    if j > 0 && (s[j - 1].time_s - t).abs() < (s[j].time_s - t).abs() {
        j - 1
    } else {
        j
    }
}

/// The vertical speed dh/dt at sample `j` of `s` (m/s): the central difference.
fn vertical_speed(s: &[crate::flight::Sample], j: usize) -> Option<f64> {
    let (a, b) = (j.saturating_sub(1), (j + 1).min(s.len() - 1));
    (b > a).then(|| (s[b].altitude_m - s[a].altitude_m) / (s[b].time_s - s[a].time_s))
}

/// Sweeps a 1-cosine gust over `o`'s half-wavelengths and altitudes, superposed on
/// `profile` (calm air without one), flying `vehicle` on `jobs` threads (0: one per core).
/// A cell whose gust does not fit the profile, or whose flight fails, carries the reason;
/// the others go on. Errors: bad options (no cell, a half-wavelength below 5 m, more than
/// [`MAX_SWEEP_CELLS`] cells, an amplitude out of range) and a baseline flight that fails.
pub fn sweep(
    vehicle: &Vehicle,
    profile: Option<&WindProfile>,
    o: &SweepOptions,
    jobs: usize,
    progress: &(dyn Fn() + Sync),
) -> Result<Sweep> {
    let cells = o.half_wavelengths_m.len() * o.altitudes_m.len();
    if cells == 0 {
        return Err(Error::Input(
            "give at least one half-wavelength and one altitude".into(),
        ));
    }
    if cells > MAX_SWEEP_CELLS {
        return Err(Error::Input(format!(
            "{cells} cells (half-wavelengths x altitudes): at most {MAX_SWEEP_CELLS}"
        )));
    }
    let min_half = 0.5 * crate::io::MIN_GUST_THICKNESS_M;
    if let Some(h) = o
        .half_wavelengths_m
        .iter()
        .find(|h| !(h.is_finite() && **h >= min_half))
    {
        return Err(Error::Input(format!(
            "--half-wavelengths: {h} m is not a half-wavelength of at least {min_half} m"
        )));
    }
    if let Some(h) = o.altitudes_m.iter().find(|h| !h.is_finite()) {
        return Err(Error::Input(format!("--altitudes: {h} is not an altitude")));
    }
    if !(1..=MAX_GUST_CYCLES).contains(&o.cycles) {
        return Err(Error::Input(format!(
            "--cycles: {} is not 1 to {MAX_GUST_CYCLES}",
            o.cycles
        )));
    }
    if !(o.pad_s.is_finite() && o.pad_s >= 0.0) {
        return Err(Error::Input(format!("the window's pad {} s", o.pad_s)));
    }
    let calm;
    let base = match profile {
        Some(p) => p,
        None => {
            calm = calm_profile();
            &calm
        }
    };
    crate::wind::check_gust_amplitude(o.amplitude_m_s)?;
    let so = crate::study::StudyOptions::new(o.flight.clone(), true);
    let baseline = crate::study::study(vehicle, Some(base), &so)
        .map_err(|e| Error::Run(format!("the flight without the gust: {e}")))?;
    let grid: Vec<(f64, f64)> = o
        .half_wavelengths_m
        .iter()
        .flat_map(|&hw| o.altitudes_m.iter().map(move |&h| (hw, h)))
        .collect();
    let pool = crate::io::worker_pool(jobs)?;
    let cells: Vec<SweepCell> = pool.install(|| {
        grid.par_iter()
            .map(|&(half, h)| {
                let c = cell(vehicle, base, &baseline, &so, o, half, h);
                progress();
                c
            })
            .collect()
    });
    let worst = |f: fn(&SweepCell) -> Option<f64>| {
        cells
            .iter()
            .enumerate()
            .filter_map(|(i, c)| f(c).map(|v| (i, v.abs())))
            .reduce(|a, b| if b.1 > a.1 { b } else { a })
            .map(|x| x.0)
    };
    Ok(Sweep {
        vehicle: vehicle.name.clone(),
        profile: base.metadata.name.clone(),
        options: o.clone(),
        gust_penetration: o.flight.model.gust_penetration,
        worst_load: worst(|c| c.peak_bending_moment_n_m),
        worst_dynamic_increment: worst(|c| c.peak_dynamic_increment_n_m),
        cells,
    })
}

/// One cell: the gust of half-wavelength `half` centred at `h` on `base`, flown.
fn cell(
    vehicle: &Vehicle,
    base: &WindProfile,
    baseline: &crate::study::Study,
    so: &crate::study::StudyOptions,
    o: &SweepOptions,
    half: f64,
    h: f64,
) -> SweepCell {
    let mut c = SweepCell {
        half_wavelength_m: half,
        altitude_m: h,
        crossing_time_s: None,
        vertical_speed_m_s: None,
        dynamic_pressure_pa: None,
        gust_duration_s: None,
        peak_bending_moment_n_m: None,
        peak_dynamic_increment_n_m: None,
        baseline_peak_bending_moment_n_m: None,
        baseline_peak_dynamic_increment_n_m: None,
        peak_gust_moment_n_m: None,
        failed: None,
    };
    let flown = gust_train(base, o.amplitude_m_s, half, h, o.cycles)
        .and_then(|p| crate::study::study(vehicle, Some(&p), so).map_err(|e| e.to_string()));
    let st = match flown {
        Ok(st) => st,
        Err(e) => {
            c.failed = Some(crate::io::one_line(&e));
            return c;
        }
    };
    let s = &st.flight.samples;
    // the train's half thickness N H (the cycles checked by `sweep`)
    let reach = f64::from(o.cycles) * half;
    let Some(w) = crate::analysis::band_window(s, h - reach, h, h + reach, o.pad_s) else {
        c.failed = Some("the flight ends below the gust".into());
        return c;
    };
    let tc = crate::analysis::time_at_altitude(s, h);
    c.crossing_time_s = tc;
    if let Some(t) = tc {
        let j = nearest(s, t);
        c.vertical_speed_m_s = vertical_speed(s, j);
        c.dynamic_pressure_pa = Some(s[j].dynamic_pressure_pa);
        c.gust_duration_s = c
            .vertical_speed_m_s
            .filter(|v| *v > 0.0)
            .map(|v| 2.0 * reach / v);
    }
    (c.peak_bending_moment_n_m, c.peak_dynamic_increment_n_m) = peaks_in(&st, w);
    (
        c.baseline_peak_bending_moment_n_m,
        c.baseline_peak_dynamic_increment_n_m,
    ) = peaks_in(baseline, w);
    c.peak_gust_moment_n_m = gust_moment(s, &baseline.flight.samples, w);
    c
}

/// `base` with `cycles` 1-cosine gusts of amplitude `amplitude` and half-wavelength `half`
/// end to end, the train centred at `h` (each gust checked against the profile first).
fn gust_train(
    base: &WindProfile,
    amplitude: f64,
    half: f64,
    h: f64,
    cycles: u32,
) -> std::result::Result<WindProfile, String> {
    let n = cycles.max(1);
    let mut p = base.clone();
    for k in 0..n {
        let g = OneMinusCosineGust {
            amplitude_m_s: amplitude,
            thickness_m: 2.0 * half,
            centre_m: h + (f64::from(k) - 0.5 * f64::from(n - 1)) * 2.0 * half,
        };
        crate::wind::check_gust(base, &g).map_err(|e| e.to_string())?;
        p = crate::wind::superpose(&p, &g).map_err(|e| e.to_string())?;
    }
    Ok(p)
}

/// The peak of M(t) on `s` less M(t) on `base` (linear between its samples) in `(t0, t1)`.
fn gust_moment(
    s: &[crate::flight::Sample],
    base: &[crate::flight::Sample],
    (t0, t1): (f64, f64),
) -> Option<f64> {
    let added: Vec<(f64, f64, f64)> = s
        .iter()
        .filter(|x| x.time_s >= t0 && x.time_s <= t1)
        .filter_map(|x| {
            crate::analysis::at_time(base, x.time_s, |b| b.bending_moment_n_m)
                .map(|m| (x.bending_moment_n_m - m, x.time_s, x.altitude_m))
        })
        .collect();
    (!added.is_empty()).then(|| crate::analysis::peak_of(added).value)
}
