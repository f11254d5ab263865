//! Shear-layer inspection: which shear layers of a wind profile the vehicle met, when, and
//! what the structure did there.
//!
//! A profile's *significant shear layers* are found as `lvwind profile` finds its maximum
//! shears ([`crate::wind::analysis`]): the shear of a layer of thickness dh is
//! |V(h + dh) - V(h)| / dh (1/s), V the wind speed (flown in both planes, the wind vector's
//! |W(h + dh) - W(h)| / dh, [`LayerOptions::vector_shear`]). For each thickness of
//! [`LayerOptions::thicknesses_m`] (default the four of the seed paper's Table I: 1,000, 2,000,
//! 3,000 and 5,000 ft) the layers are taken strongest first, each one not overlapping a
//! stronger one of the same thickness, while their shear is at least
//! [`LayerOptions::relative_threshold`] of that thickness's maximum (and at least
//! [`LayerOptions::min_shear_per_s`], 0.005 1/s), up to
//! [`LayerOptions::per_thickness`] of them. Layers of different thicknesses that overlap in
//! altitude are one feature of the profile: the list keeps one row per feature, the layer
//! whose shear is the largest fraction of its thickness's maximum (on a tie the thinner),
//! so the strongest layer at every thickness is listed unless a thinner one at the same
//! altitudes stands for it.
//!
//! For each layer, on the flight flown ([`inspect`]):
//! * the crossing time t_c: when the vehicle's altitude passes the layer's mid-altitude
//!   (h_bottom + h_top) / 2 (linear between samples), with the dynamic pressure q and the
//!   Mach number there; `None` if the flight ended below it;
//! * the response window [t(h_bottom) - pad, t(h_top) + pad], pad = [`LayerOptions::pad_s`]:
//!   the time the vehicle spends in the layer, widened by the time the structure takes to
//!   answer; where two layers' windows overlap they are cut at the middle of the overlap
//!   ([`disjoint_windows`]), so that every sample's response is credited to one layer at most
//!   (two layers 2 s apart used to show the same peak, each crediting it to itself);
//! * in the window: the peak increment of the bending moment at the load station over the
//!   reference flight, M_flexible - M_reference (N m), the reference being the
//!   static-elastic flight when one is given (the *dynamic* increment) or else the rigid one
//!   (the flexible-minus-rigid increment, static aeroelastic offset included), see
//!   [`IncrementReference`]; the peak |q1| (m at the nose); the peak of q1's ringing, its
//!   oscillatory part at and above the mode-1 frequency ([`crate::numerics::oscillatory_part`]);
//!   the dominant frequency (Hz,
//!   [`dominant_frequency_hz`]) of q1, less the static-elastic flight's q1 when that is
//!   given (the dynamic part; without it q1 itself, whose slow quasi-static part, at the
//!   frequency of the rigid-body and autopilot response, 0.2 to 0.5 Hz, then dominates
//!   unless a mode rings); the peak |xi_k| of each slosh mass (m).

use crate::flight::{Sample, Trajectory};
use crate::units::FT;
use crate::wind::WindProfile;
use serde::Serialize;

/// How the layers are found and the windows drawn.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LayerOptions {
    /// Layer thicknesses dh (m).
    pub thicknesses_m: Vec<f64>,
    /// Most layers kept per thickness.
    pub per_thickness: usize,
    /// Smallest shear kept, as a fraction of the thickness's maximum shear.
    pub relative_threshold: f64,
    /// Smallest shear kept at all (1/s).
    pub min_shear_per_s: f64,
    /// Widening of the response window on each side of the layer (s).
    pub pad_s: f64,
    /// Whether the shear is the wind vector's, |W(h + dh) - W(h)| / dh, rather than the
    /// speed's: set for a flight in both planes, where a wind that turns at constant speed
    /// (a directional shear) loads the structure as a change of speed does.
    pub vector_shear: bool,
}

impl Default for LayerOptions {
    fn default() -> Self {
        LayerOptions {
            thicknesses_m: [1000.0, 2000.0, 3000.0, 5000.0]
                .iter()
                .map(|x| x * FT)
                .collect(),
            per_thickness: 3,
            relative_threshold: 0.6,
            min_shear_per_s: 0.005,
            pad_s: 2.0,
            vector_shear: false,
        }
    }
}

/// A shear layer of a profile.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Layer {
    /// Thickness dh (m).
    pub thickness_m: f64,
    /// Bottom h (m).
    pub bottom_m: f64,
    /// Top h + dh (m).
    pub top_m: f64,
    /// V(h + dh) - V(h) (m/s).
    pub speed_change_m_s: f64,
    /// Shear |dV| / dh (1/s).
    pub shear_per_s: f64,
    /// Shear as a fraction of the profile's largest at this thickness.
    pub relative_shear: f64,
}

impl Layer {
    /// Mid-altitude (h_bottom + h_top) / 2 (m).
    pub fn altitude_m(&self) -> f64 {
        0.5 * (self.bottom_m + self.top_m)
    }

    fn overlaps(&self, o: &Layer) -> bool {
        self.bottom_m < o.top_m && o.bottom_m < self.top_m
    }
}

/// What the bending-moment increment of a layer's response is measured against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum IncrementReference {
    /// The static-elastic flight (elastic freedoms in static equilibrium): the increment
    /// is the dynamic one.
    StaticElastic,
    /// The rigid flight: the increment is flexible minus rigid, the static aeroelastic
    /// offset included.
    Rigid,
    /// No reference flight: no increment.
    None,
}

impl IncrementReference {
    /// The column name of the increment, in words.
    pub fn column(&self) -> &'static str {
        match self {
            IncrementReference::StaticElastic => "dynamic increment (flex - static)",
            IncrementReference::Rigid => "increment (flex - rigid)",
            IncrementReference::None => "increment (no reference)",
        }
    }
}

/// The response of the flight to one layer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LayerResponse {
    /// The layer.
    pub layer: Layer,
    /// Mid-altitude (m).
    pub altitude_m: f64,
    /// Time the vehicle passes the mid-altitude (s); None if it never got there.
    pub crossing_time_s: Option<f64>,
    /// Dynamic pressure q at the crossing (Pa).
    pub dynamic_pressure_pa: Option<f64>,
    /// Mach number at the crossing.
    pub mach: Option<f64>,
    /// The response window (s).
    pub window_s: Option<(f64, f64)>,
    /// Peak of M_flexible - M_reference at the load station in the window (N m, signed).
    pub peak_increment_n_m: Option<f64>,
    /// Its time (s).
    pub peak_increment_time_s: Option<f64>,
    /// Peak |q1| in the window (m, nose deflection of mode 1).
    pub first_mode_peak_m: Option<f64>,
    /// Peak of the oscillatory part of q1 in the window (m at the nose): q1 less its
    /// moving average over one period of mode 1 ([`crate::numerics::oscillatory_part`]), the
    /// ringing of the mode without its quasi-static deflection.
    pub first_mode_oscillation_m: Option<f64>,
    /// Dominant frequency of q1 in the window (Hz).
    pub dominant_frequency_hz: Option<f64>,
    /// Peak |xi_k| of each slosh mass in the window (m).
    pub slosh_peak_m: Vec<f64>,
}

/// The shear-layer inspection of a flight.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LayerInspection {
    /// What the increments are measured against.
    pub reference: IncrementReference,
    /// The column name of the increment.
    pub increment_column: String,
    /// The options used.
    pub options: LayerOptions,
    /// One row per layer, in the order the vehicle meets them (by altitude).
    pub layers: Vec<LayerResponse>,
}

/// Every layer of thickness `dh` at the exact candidate bottoms of the piecewise-linear
/// profile (its points and the points minus dh), as [`crate::wind::max_shear`].
///
/// With `vector_shear` the change is the wind vector's, |W(h + dh) - W(h)| (its components
/// are piecewise linear, so that the change's magnitude is largest at those bottoms too).
fn candidates(p: &WindProfile, dh: f64, vector_shear: bool) -> Vec<Layer> {
    let (lo, hi) = (p.bottom_m(), p.top_m());
    if !(dh > 0.0) || hi - lo < dh {
        return Vec::new();
    }
    let change = |a: f64, b: f64| {
        let (x, y) = (p.sample(a), p.sample(b));
        if vector_shear {
            (y.east_m_s - x.east_m_s).hypot(y.north_m_s - x.north_m_s)
        } else {
            y.speed_m_s - x.speed_m_s
        }
    };
    let mut hs: Vec<f64> = p
        .altitudes_m()
        .iter()
        .flat_map(|&h| [h, h - dh])
        .filter(|&h| h >= lo && h + dh <= hi + 1e-9 * hi.abs().max(1.0))
        .collect();
    hs.sort_by(f64::total_cmp);
    hs.dedup();
    hs.into_iter()
        .map(|h| {
            let dv = change(h, (h + dh).min(hi));
            Layer {
                thickness_m: dh,
                bottom_m: h,
                top_m: h + dh,
                speed_change_m_s: dv,
                shear_per_s: dv.abs() / dh,
                relative_shear: 0.0,
            }
        })
        .collect()
}

/// The significant shear layers of `p` (see the module documentation), by altitude.
pub fn significant_layers(p: &WindProfile, o: &LayerOptions) -> Vec<Layer> {
    let mut all: Vec<Layer> = Vec::new();
    for &dh in &o.thicknesses_m {
        let mut c = candidates(p, dh, o.vector_shear);
        let max = c.iter().map(|l| l.shear_per_s).fold(0.0, f64::max);
        if !(max > 0.0) {
            continue;
        }
        c.sort_by(|a, b| b.shear_per_s.total_cmp(&a.shear_per_s));
        let mut kept: Vec<Layer> = Vec::new();
        for mut l in c {
            if kept.len() >= o.per_thickness
                || l.shear_per_s < o.relative_threshold * max
                || l.shear_per_s < o.min_shear_per_s
            {
                break;
            }
            if kept.iter().all(|k| !k.overlaps(&l)) {
                l.relative_shear = l.shear_per_s / max;
                kept.push(l);
            }
        }
        all.extend(kept);
    }
    // one row per feature: the most exceptional layer at its own thickness, the thinner on
    // a tie
    all.sort_by(|a, b| {
        b.relative_shear
            .total_cmp(&a.relative_shear)
            .then(a.thickness_m.total_cmp(&b.thickness_m))
    });
    let mut out: Vec<Layer> = Vec::new();
    for l in all {
        if out.iter().all(|k| !k.overlaps(&l)) {
            out.push(l);
        }
    }
    out.sort_by(|a, b| a.bottom_m.total_cmp(&b.bottom_m));
    out
}

/// The first time (s) the altitude of `samples` reaches `h` (m), linear between samples;
/// None if it never does.
pub fn time_at_altitude(samples: &[Sample], h: f64) -> Option<f64> {
    let t: Vec<f64> = samples.iter().map(|s| s.time_s).collect();
    let z: Vec<f64> = samples.iter().map(|s| s.altitude_m).collect();
    crate::numerics::first_time_reaching(&t, &z, h)
}

/// The value of `f` along `samples` at time `t`, linear between samples (None outside).
pub fn at_time(samples: &[Sample], t: f64, f: impl Fn(&Sample) -> f64) -> Option<f64> {
    let (first, last) = (samples.first()?, samples.last()?);
    if t < first.time_s - 1e-9 || t > last.time_s + 1e-9 {
        return None;
    }
    let j = samples.partition_point(|s| s.time_s < t);
    if j == 0 {
        return Some(f(first));
    }
    if j >= samples.len() {
        return Some(f(last));
    }
    let (a, b) = (&samples[j - 1], &samples[j]);
    let w = (t - a.time_s) / (b.time_s - a.time_s);
    Some(f(a) + w * (f(b) - f(a)))
}

/// The dominant frequency (Hz) of the signal `x` sampled at the times `t` (uniform steps):
/// the peak of the periodogram of x with its straight-line fit removed and a Hann window
/// applied, searched between two cycles per record and the lower of the Nyquist frequency and
/// [`HIGHEST_FREQUENCY_HZ`](crate::linear::HIGHEST_FREQUENCY_HZ) (50 Hz, the top of every
/// frequency the tool analyses, the Nyquist frequency of the default 100 Hz samples) on a grid
/// of a tenth of the record's resolution, df = 0.1 / span: the bins of the DFT of the windowed
/// signal zero-padded to m = 10 (n - 1) samples, which are j df, by the FFT (`rustfft`) in
/// O(m log m). Where a step is not uniform (as at a flight's last sample), the DFT is summed
/// directly at each frequency of the same grid instead (`periodogram_peak_direct`), in
/// O(n^2). The lowest frequency of the largest power, where two are equal.
/// None for fewer than 8 samples or a signal that is a straight line.
pub fn dominant_frequency_hz(t: &[f64], x: &[f64]) -> Option<f64> {
    let (y, band, dt) = windowed(t, x)?;
    let t = &t[..y.len()];
    let uniform = t
        .windows(2)
        .all(|w| ((w[1] - w[0]) - dt).abs() <= 1e-9 * dt);
    Some(if uniform {
        periodogram_peak_fft(&y, band.1, dt)
    } else {
        periodogram_peak_direct(t, &y, band, dt)
    })
}

/// What [`dominant_frequency_hz`] searches: the signal `x` at the times `t` less its
/// straight-line fit, times a Hann window; the band (f_lo, f_hi) (Hz) and the mean step dt
/// (s). None where it finds no frequency.
fn windowed(t: &[f64], x: &[f64]) -> Option<(Vec<f64>, (f64, f64), f64)> {
    let n = t.len().min(x.len());
    if n < 8 {
        return None;
    }
    let (t, x) = (&t[..n], &x[..n]);
    let span = t[n - 1] - t[0];
    if !(span > 0.0) {
        return None;
    }
    let dt = span / (n - 1) as f64;
    let line = crate::numerics::Line::fit(t, x);
    let pi = std::f64::consts::PI;
    let y: Vec<f64> = (0..n)
        .map(|i| {
            let hann = 0.5 - 0.5 * (2.0 * pi * i as f64 / (n - 1) as f64).cos();
            hann * line.residual(t[i], x[i])
        })
        .collect();
    let scale = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let size = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if !(scale > 1e-9 * size) || !(scale > 0.0) {
        return None;
    }
    let (f_lo, f_hi) = (
        2.0 / span,
        (0.5 / dt).min(crate::linear::HIGHEST_FREQUENCY_HZ),
    );
    (f_hi > f_lo).then_some((y, (f_lo, f_hi), dt))
}

/// The frequency (Hz) of the largest power of the windowed signal `y` (uniform steps of `dt`
/// s) on the grid j df, df = 0.1 / span, from two cycles a record (j = 20) to `f_hi`: the
/// bins of the FFT of `y` zero-padded to m = 10 (n - 1) samples (bin j at j / (m dt) = j df).
fn periodogram_peak_fft(y: &[f64], f_hi: f64, dt: f64) -> f64 {
    use rustfft::num_complex::Complex;
    let n = y.len();
    let m = 10 * (n - 1);
    let df = 1.0 / (m as f64 * dt);
    let mut buf: Vec<Complex<f64>> = (0..m)
        .map(|i| Complex::new(y.get(i).copied().unwrap_or(0.0), 0.0))
        .collect();
    rustfft::FftPlanner::new()
        .plan_fft_forward(m)
        .process(&mut buf);
    // the last bin at or below f_hi (the Nyquist bin m / 2 at most)
    let last = ((f_hi / df * (1.0 + 1e-12)).floor() as usize).min(m / 2);
    let mut best = (0usize, f64::NEG_INFINITY);
    for (j, z) in buf.iter().enumerate().take(last + 1).skip(20) {
        let power = z.norm_sqr();
        if power > best.1 {
            best = (j, power);
        }
    }
    best.0 as f64 * df
}

/// The frequency (Hz) of the largest power of the Hann-windowed, detrended signal `y` at the
/// times `t` (steps of `dt` s but for some) on the grid f_lo, f_lo + df, ... <= f_hi (df = 0.1
/// / span), the DFT summed directly at each frequency: the phasor advanced by rotation through
/// the uniform step, with exact angles where a step is not uniform. O(n^2).
fn periodogram_peak_direct(t: &[f64], y: &[f64], (f_lo, f_hi): (f64, f64), dt: f64) -> f64 {
    let n = t.len().min(y.len());
    let span = t[n - 1] - t[0];
    let pi = std::f64::consts::PI;
    let df = 0.1 / span;
    let mut best = (0.0, f64::NEG_INFINITY);
    let mut f = f_lo;
    while f <= f_hi {
        let w = 2.0 * pi * f;
        // e^{i w (t_i - t_0)} by rotation through the uniform step (exact angles where a
        // step is not uniform, as at a flight's last sample)
        let (sd, cd) = (w * dt).sin_cos();
        let (mut c, mut s) = (1.0, 0.0);
        let (mut re, mut im) = (0.0, 0.0);
        for i in 0..n {
            if i > 0 {
                if ((t[i] - t[i - 1]) - dt).abs() <= 1e-9 * dt {
                    (c, s) = (c * cd - s * sd, s * cd + c * sd);
                } else {
                    (s, c) = (w * (t[i] - t[0])).sin_cos();
                }
            }
            re += y[i] * c;
            im += y[i] * s;
        }
        let power = re * re + im * im;
        if power > best.1 {
            best = (f, power);
        }
        f += df;
    }
    best.0
}

/// Inspects the flight `flight` through `profile`: its significant layers ([`significant_layers`])
/// and the response to each. The increments come from `decomposition` (of `flight`'s load,
/// [`crate::analysis::decompose`]: its dynamic increment, on the flight's own trajectory when
/// it carries one) when given; else from `static_elastic`, the same flight with the elastic
/// freedoms in static equilibrium (two flights); without either they are measured against
/// `rigid`, and without that there are none (see [`IncrementReference`]). `static_elastic`
/// also gives the static q1 removed before a layer's dominant frequency is measured.
pub fn inspect(
    profile: &WindProfile,
    flight: &Trajectory,
    static_elastic: Option<&Trajectory>,
    rigid: Option<&Trajectory>,
    decomposition: Option<&crate::analysis::Decomposition>,
    options: &LayerOptions,
) -> LayerInspection {
    // the static-elastic moment: the decomposition of the flight's load when given (which
    // holds it at every sample, on the flight's own trajectory when it was flown with the
    // one-trajectory reference), else the reference flight
    let (reference, refr) = match (static_elastic, decomposition, rigid) {
        (_, Some(_), _) => (IncrementReference::StaticElastic, None),
        (Some(s), None, _) => (IncrementReference::StaticElastic, Some(s)),
        (None, None, Some(r)) => (IncrementReference::Rigid, Some(r)),
        (None, None, None) => (IncrementReference::None, None),
    };
    let s = &flight.samples;
    let ringing: Vec<f64> = if flight.modes > 0 {
        let t: Vec<f64> = s.iter().map(|x| x.time_s).collect();
        let q1: Vec<f64> = s.iter().map(|x| x.modal_m[0]).collect();
        let f1: Vec<f64> = s.iter().map(|x| x.bending_frequency_hz[0]).collect();
        crate::numerics::oscillatory_part(&t, &q1, &f1)
    } else {
        Vec::new()
    };
    let references = LayerReferences {
        attached: decomposition,
        increment_reference: refr,
        static_elastic,
        ringing,
    };
    let found = significant_layers(profile, options);
    let windows = disjoint_windows(
        &found
            .iter()
            .map(|l| padded_window(l, &flight.samples, options.pad_s))
            .collect::<Vec<_>>(),
    );
    let layers = found
        .into_iter()
        .zip(windows)
        .map(|(l, w)| layer_response(l, flight, &references, w))
        .collect();
    LayerInspection {
        reference,
        increment_column: reference.column().to_string(),
        options: options.clone(),
        layers,
    }
}

/// What the responses to the layers are measured against: the decomposition of the
/// flight's load (when no static-elastic flight is given), the flight the increments are
/// measured from otherwise, the static-elastic flight, and the oscillatory part of the
/// first mode at every sample (empty without modes).
struct LayerReferences<'a> {
    attached: Option<&'a crate::analysis::Decomposition>,
    increment_reference: Option<&'a Trajectory>,
    static_elastic: Option<&'a Trajectory>,
    ringing: Vec<f64>,
}

/// The window of the layer `l` on the samples `s` ([`band_window`] of its bottom,
/// mid-altitude and top).
fn padded_window(l: &Layer, s: &[Sample], pad_s: f64) -> Option<(f64, f64)> {
    band_window(s, l.bottom_m, l.altitude_m(), l.top_m, pad_s)
}

/// The response window of the altitude band from `bottom_m` to `top_m` (m) on the samples
/// `s`: from the time the vehicle reaches its bottom to the time it reaches its top, each
/// widened by `pad_s` (s) and kept within the flight (the top not reached: the flight's
/// end); None when the flight ends below `mid_m`. A shear layer's window, and a gust's.
pub fn band_window(
    s: &[Sample],
    bottom_m: f64,
    mid_m: f64,
    top_m: f64,
    pad_s: f64,
) -> Option<(f64, f64)> {
    let tc = time_at_altitude(s, mid_m)?;
    let last = s.last().map_or(tc, |x| x.time_s);
    let t0 = time_at_altitude(s, bottom_m).unwrap_or(tc) - pad_s;
    let t1 = time_at_altitude(s, top_m).unwrap_or(last) + pad_s;
    Some((t0.max(s[0].time_s), t1.min(last)))
}

/// The windows `w` with their overlaps cut at the middle: in the order of their starts, where
/// a window ends after the next begins, the first ends at the middle m of the overlap and the
/// next begins just after m (a sample at m is the first's). No time lies in two windows.
pub fn disjoint_windows(w: &[Option<(f64, f64)>]) -> Vec<Option<(f64, f64)>> {
    let mut out = w.to_vec();
    let mut order: Vec<usize> = (0..w.len()).filter(|&i| w[i].is_some()).collect();
    order.sort_by(|&a, &b| {
        let (x, y) = (w[a].unwrap(), w[b].unwrap());
        x.0.total_cmp(&y.0).then(x.1.total_cmp(&y.1))
    });
    for pair in order.windows(2) {
        let (i, j) = (pair[0], pair[1]);
        let (Some((a0, a1)), Some((b0, b1))) = (out[i], out[j]) else {
            continue;
        };
        if a1 >= b0 {
            let m = 0.5 * (a1.min(b1) + b0);
            out[i] = Some((a0, m.max(a0)));
            out[j] = Some((crate::numerics::next_after(m).min(b1), b1));
        }
    }
    out
}

/// The response of `flight` to the layer `l`: the flight state at its crossing and, in
/// its response window `window` ([`padded_window`], cut by [`disjoint_windows`]), the peak
/// load increment, the first mode's peak, oscillation and dominant frequency, and the slosh
/// peaks.
fn layer_response(
    l: Layer,
    flight: &Trajectory,
    refs: &LayerReferences,
    window: Option<(f64, f64)>,
) -> LayerResponse {
    let s = &flight.samples;
    let h = l.altitude_m();
    let tc = time_at_altitude(s, h);
    let mut r = LayerResponse {
        layer: l,
        altitude_m: h,
        crossing_time_s: tc,
        dynamic_pressure_pa: None,
        mach: None,
        window_s: None,
        peak_increment_n_m: None,
        peak_increment_time_s: None,
        first_mode_peak_m: None,
        first_mode_oscillation_m: None,
        dominant_frequency_hz: None,
        slosh_peak_m: Vec::new(),
    };
    let (Some(tc), Some((t0, t1))) = (tc, window) else {
        return r;
    };
    r.dynamic_pressure_pa = at_time(s, tc, |x| x.dynamic_pressure_pa);
    r.mach = at_time(s, tc, |x| x.mach);
    r.window_s = Some((t0, t1));
    let win: Vec<&Sample> = s
        .iter()
        .filter(|x| x.time_s >= t0 && x.time_s <= t1)
        .collect();
    let best = peak_increment(refs, &win, (t0, t1));
    r.peak_increment_n_m = best.map(|b| b.0);
    r.peak_increment_time_s = best.map(|b| b.1);
    if !refs.ringing.is_empty() {
        r.first_mode_oscillation_m = Some(
            s.iter()
                .zip(&refs.ringing)
                .filter(|(x, _)| x.time_s >= t0 && x.time_s <= t1)
                .map(|(_, h)| h.abs())
                .fold(0.0, f64::max),
        );
    }
    if flight.modes > 0 && !win.is_empty() {
        r.first_mode_peak_m = Some(win.iter().map(|x| x.modal_m[0].abs()).fold(0.0, f64::max));
        let tt: Vec<f64> = win.iter().map(|x| x.time_s).collect();
        // with the static-elastic flight: its q1 (the static deflection) removed
        let q1: Vec<f64> = win
            .iter()
            .map(|x| {
                x.modal_m[0]
                    - refs
                        .static_elastic
                        .and_then(|st| at_time(&st.samples, x.time_s, |y| y.modal_m[0]))
                        .unwrap_or(0.0)
            })
            .collect();
        r.dominant_frequency_hz = dominant_frequency_hz(&tt, &q1);
    }
    r.slosh_peak_m = (0..flight.slosh)
        .map(|k| win.iter().map(|x| x.slosh_m[k].abs()).fold(0.0, f64::max))
        .collect();
    r
}

/// The largest load increment (N m, signed) in the window `(t0, t1)` and its time: from
/// the attached decomposition's dynamic increment, else the moment of the samples `win`
/// less the reference flight's; None without a reference.
fn peak_increment(
    refs: &LayerReferences,
    win: &[&Sample],
    (t0, t1): (f64, f64),
) -> Option<(f64, f64)> {
    let mut best: Option<(f64, f64)> = None;
    if let Some(d) = refs.attached {
        for p in d.series.iter().filter(|p| p.time_s >= t0 && p.time_s <= t1) {
            let x = p.dynamic_increment_n_m;
            if best.is_none_or(|b| x.abs() > b.0.abs()) {
                best = Some((x, p.time_s));
            }
        }
    } else if let Some(refr) = refs.increment_reference {
        for x in win {
            if let Some(m) = at_time(&refr.samples, x.time_s, |y| y.bending_moment_n_m) {
                let d = x.bending_moment_n_m - m;
                if best.is_none_or(|b| d.abs() > b.0.abs()) {
                    best = Some((d, x.time_s));
                }
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wind_turning_at_constant_speed_is_a_vector_shear_and_no_speed_shear() {
        // 15 m/s turning from toward the east at 8 km to toward the north at 9 km, 9 deg per
        // 100 m level: the speed never changes; over 300 m the vector turns 27 deg, a
        // chord of 2 V sin(13.5 deg)
        let alts: Vec<f64> = (0..=170).map(|k| 100.0 * k as f64).collect();
        let angle = |h: f64| (((h - 8000.0) / 1000.0).clamp(0.0, 1.0) * 90.0).to_radians();
        let east: Vec<f64> = alts.iter().map(|&h| 15.0 * angle(h).cos()).collect();
        let north: Vec<f64> = alts.iter().map(|&h| 15.0 * angle(h).sin()).collect();
        let p = WindProfile::from_components(
            crate::wind::ProfileMetadata::default(),
            alts,
            east,
            north,
        )
        .unwrap();
        let mut o = LayerOptions {
            thicknesses_m: vec![300.0],
            ..LayerOptions::default()
        };
        assert!(significant_layers(&p, &o).is_empty(), "no speed shear");
        o.vector_shear = true;
        let found = significant_layers(&p, &o);
        let want = 2.0 * 15.0 * 13.5f64.to_radians().sin() / 300.0;
        assert!(!found.is_empty());
        for l in &found {
            assert!(
                l.bottom_m >= 8000.0 - 1e-9 && l.top_m <= 9000.0 + 1e-9,
                "{l:?}"
            );
            assert!(
                (l.shear_per_s - want).abs() < 1e-12,
                "{} against {want}",
                l.shear_per_s
            );
        }
    }

    #[test]
    fn overlapping_windows_are_cut_at_the_middle_and_the_rest_kept() {
        let w = disjoint_windows(&[
            Some((10.0, 20.0)),
            None,
            Some((18.0, 30.0)),
            Some((40.0, 45.0)),
            Some((29.0, 35.0)),
        ]);
        assert_eq!(w[0], Some((10.0, 19.0)));
        assert_eq!(w[1], None);
        assert_eq!(w[2], Some((crate::numerics::next_after(19.0), 29.5)));
        assert_eq!(w[4], Some((crate::numerics::next_after(29.5), 35.0)));
        assert_eq!(w[3], Some((40.0, 45.0)));
        // no time in two windows, and every time of the union in one
        let inside = |t: f64| {
            w.iter()
                .flatten()
                .filter(|(a, b)| t >= *a && t <= *b)
                .count()
        };
        for k in 0..=4000 {
            let t = 10.0 + 0.01 * k as f64;
            let expect = usize::from(t <= 35.0 || (40.0..=45.0).contains(&t));
            assert_eq!(inside(t), expect, "t = {t}");
        }
    }

    #[test]
    fn the_fft_finds_the_peak_the_direct_sums_find_on_the_same_grid() {
        // two sines (the larger off the grid) and a ramp, records whose m = 10 (n - 1) is of
        // every kind of length (powers of two, a prime n - 1), at 100 and at 40 Hz
        for (n, rate, f1, f2) in [
            (601, 100.0, 2.137, 7.4),
            (1025, 100.0, 0.413, 3.3),
            (1238, 100.0, 11.71, 0.9),
            (2401, 100.0, 0.2871, 1.6),
            (500, 40.0, 5.05, 19.2),
        ] {
            let t: Vec<f64> = (0..n).map(|i| 30.0 + i as f64 / rate).collect();
            let x: Vec<f64> = t
                .iter()
                .map(|&t| {
                    let w = 2.0 * std::f64::consts::PI;
                    0.02 * t + 0.003 * (w * f1 * t).sin() + 0.001 * (w * f2 * t + 0.4).cos()
                })
                .collect();
            let (y, band, dt) = windowed(&t, &x).unwrap();
            let fft = periodogram_peak_fft(&y, band.1, dt);
            let direct = periodogram_peak_direct(&t, &y, band, dt);
            let df = 0.1 / (t[n - 1] - t[0]);
            assert!(
                (fft - direct).abs() < 1e-6 * df,
                "n {n}: {fft} against {direct}"
            );
            assert!((fft - f1).abs() < df, "n {n}: {fft} Hz for {f1}");
            assert_eq!(dominant_frequency_hz(&t, &x), Some(fft));
        }
    }

    #[test]
    fn dominant_frequency_of_a_sine_on_a_ramp() {
        // 2.13 Hz at 3 mm on a 40 mm/s drift, 6 s at 100 Hz
        let t: Vec<f64> = (0..=600).map(|i| 60.0 + i as f64 * 0.01).collect();
        let x: Vec<f64> = t
            .iter()
            .map(|&t| 0.04 * (t - 60.0) + 0.003 * (2.0 * std::f64::consts::PI * 2.13 * t).sin())
            .collect();
        let f = dominant_frequency_hz(&t, &x).unwrap();
        assert!((f - 2.13).abs() < 0.02, "{f}");
        // a straight line has none
        let line: Vec<f64> = t.iter().map(|t| 3.0 * t).collect();
        assert!(dominant_frequency_hz(&t, &line).is_none());
    }
}
