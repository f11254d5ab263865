//! Frequency responses of a linear model: G(j w) = C (j w I - A)^-1 B + D; the loop
//! transfer function at the actuator input and its margins; the gain or phase
//! stabilization of each bending and slosh mode.
//!
//! Conventions: with the loop open at the actuator input ([`super::Loop::OpenAtActuator`]),
//! L(s) = -beta_c(s) / u_a(s), so that the closed loop is 1 + L = 0 (negative feedback).
//! A gain crossing is |L| = 1, with phase margin PM = 180 deg + arg L (wrapped to
//! -180..180); a phase crossing is L real and negative, with gain margin GM = -20 log10 |L|
//! dB (positive: the gain may rise by GM; negative: it may fall by |GM|, the low-frequency
//! margin of an aerodynamically unstable vehicle). Crossings are found on a logarithmic
//! grid and refined by bisection to 1e-10 relative in frequency.

use super::modes::Mode;
use super::{Freedom, Loop, StateSpace, INPUT_ACTUATOR, OUTPUT_COMMAND};
use nalgebra::{Complex, DMatrix};
use serde::Serialize;
use std::f64::consts::PI;

/// G(j w) from input `input` to every output, at the angular frequency `w` (rad/s).
/// `None` if j w I - A is singular (w on an undamped pole).
pub fn response_all(ss: &StateSpace, input: usize, w: f64) -> Option<Vec<Complex<f64>>> {
    let n = ss.states();
    let m = DMatrix::from_fn(n, n, |r, c| {
        let d = if r == c {
            Complex::new(0.0, w)
        } else {
            Complex::new(0.0, 0.0)
        };
        d - Complex::new(ss.a[(r, c)], 0.0)
    });
    let b = DMatrix::from_fn(n, 1, |r, _| Complex::new(ss.b[(r, input)], 0.0));
    let x = m.lu().solve(&b)?;
    Some(
        (0..ss.c.nrows())
            .map(|o| {
                let mut y = Complex::new(ss.d[(o, input)], 0.0);
                for k in 0..n {
                    y += x[(k, 0)] * ss.c[(o, k)];
                }
                y
            })
            .collect(),
    )
}

/// G(j w) from `input` to `output` at the angular frequency `w` (rad/s).
pub fn response(ss: &StateSpace, input: usize, output: usize, w: f64) -> Complex<f64> {
    response_all(ss, input, w)
        .map(|y| y[output])
        .unwrap_or(Complex::new(f64::INFINITY, 0.0))
}

/// The loop transfer function L(j w) = -beta_c / u_a of an open-loop model at `w` (rad/s).
pub fn loop_transfer(open: &StateSpace, w: f64) -> Complex<f64> {
    debug_assert_eq!(open.loop_, Loop::OpenAtActuator);
    -response(open, INPUT_ACTUATOR, OUTPUT_COMMAND, w)
}

/// `count` frequencies (Hz) from `lo` to `hi`, logarithmically spaced.
pub fn log_grid(lo: f64, hi: f64, count: usize) -> Vec<f64> {
    let (a, b) = (lo.ln(), hi.ln());
    (0..count)
        .map(|i| (a + (b - a) * i as f64 / (count - 1).max(1) as f64).exp())
        .collect()
}

/// A Bode diagram: frequencies, magnitude and phase.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bode {
    /// Frequency f (Hz).
    pub frequency_hz: Vec<f64>,
    /// |G| (in the unit of the output per unit of the input; for a loop, plain).
    pub magnitude: Vec<f64>,
    /// 20 log10 |G| (dB).
    pub magnitude_db: Vec<f64>,
    /// arg G (deg), unwrapped along the frequency axis.
    pub phase_deg: Vec<f64>,
}

/// The Bode diagram of `g` at the frequencies `f_hz`.
pub fn bode(f_hz: &[f64], g: impl Fn(f64) -> Complex<f64>) -> Bode {
    let vals: Vec<Complex<f64>> = f_hz.iter().map(|f| g(2.0 * PI * f)).collect();
    let mut phase = Vec::with_capacity(vals.len());
    let mut prev: Option<f64> = None;
    for v in &vals {
        let mut p = v.arg().to_degrees();
        if let Some(q) = prev {
            while p - q > 180.0 {
                p -= 360.0;
            }
            while p - q < -180.0 {
                p += 360.0;
            }
        }
        prev = Some(p);
        phase.push(p);
    }
    Bode {
        frequency_hz: f_hz.to_vec(),
        magnitude: vals.iter().map(|v| v.norm()).collect(),
        magnitude_db: vals.iter().map(|v| 20.0 * v.norm().log10()).collect(),
        phase_deg: phase,
    }
}

/// One crossing of the loop.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Crossing {
    /// Frequency (Hz).
    pub frequency_hz: f64,
    /// The margin there: phase margin (deg) at a gain crossing, gain margin (dB) at a
    /// phase crossing.
    pub margin: f64,
}

/// The margins of a loop.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Margins {
    /// Every gain crossing |L| = 1 with its phase margin (deg).
    pub gain_crossings: Vec<Crossing>,
    /// Every phase crossing (L real, negative) with its gain margin (dB).
    pub phase_crossings: Vec<Crossing>,
    /// The smallest phase margin (deg) of the gain crossings.
    pub phase_margin_deg: Option<f64>,
    /// The frequency of that gain crossing (Hz).
    pub gain_crossover_hz: Option<f64>,
    /// The smallest positive gain margin (dB): how much the gain may rise.
    pub upper_gain_margin_db: Option<f64>,
    /// Its frequency (Hz).
    pub upper_gain_margin_hz: Option<f64>,
    /// The negative gain margin nearest 0 dB: how much the gain may fall (dB, negative).
    pub lower_gain_margin_db: Option<f64>,
    /// Its frequency (Hz).
    pub lower_gain_margin_hz: Option<f64>,
}

/// Phase margin (deg) of a loop value on the unit circle: 180 + arg L, wrapped to
/// -180..180.
pub fn phase_margin_of(l: Complex<f64>) -> f64 {
    let mut pm = 180.0 + l.arg().to_degrees();
    if pm > 180.0 {
        pm -= 360.0;
    }
    pm
}

/// Refines the root of `g` between `a` and `b` (Hz), where it changes sign, by bisection.
fn bisect(mut a: f64, mut b: f64, g: impl Fn(f64) -> f64) -> f64 {
    let mut ga = g(a);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        let gm = g(m);
        if (ga < 0.0) == (gm < 0.0) {
            a = m;
            ga = gm;
        } else {
            b = m;
        }
        if (b - a) <= 1e-10 * b {
            break;
        }
    }
    0.5 * (a + b)
}

/// The crossings of the loop `l(w)` (w in rad/s) between `lo` and `hi` (Hz), searched on a
/// grid of `count` logarithmically spaced frequencies and refined by bisection.
pub fn crossings(l: impl Fn(f64) -> Complex<f64>, lo: f64, hi: f64, count: usize) -> Margins {
    let grid = log_grid(lo, hi, count);
    let lf = |f: f64| l(2.0 * PI * f);
    let vals: Vec<Complex<f64>> = grid.iter().map(|&f| lf(f)).collect();
    let mut gain = Vec::new();
    let mut phase = Vec::new();
    for i in 1..grid.len() {
        let (p, q) = (vals[i - 1], vals[i]);
        if !(p.norm().is_finite() && q.norm().is_finite()) {
            continue;
        }
        if (p.norm() - 1.0) * (q.norm() - 1.0) < 0.0 {
            let f = bisect(grid[i - 1], grid[i], |f| lf(f).norm().ln());
            gain.push(Crossing {
                frequency_hz: f,
                margin: phase_margin_of(lf(f)),
            });
        }
        // the negative real axis: Im changes sign where Re < 0
        if p.im * q.im < 0.0 && (p.re < 0.0 || q.re < 0.0) {
            let f = bisect(grid[i - 1], grid[i], |f| lf(f).im);
            let v = lf(f);
            if v.re < 0.0 {
                phase.push(Crossing {
                    frequency_hz: f,
                    margin: -20.0 * v.norm().log10(),
                });
            }
        }
    }
    let pm = gain
        .iter()
        .min_by(|a, b| a.margin.abs().total_cmp(&b.margin.abs()))
        .copied();
    let upper = phase
        .iter()
        .filter(|c| c.margin > 0.0)
        .min_by(|a, b| a.margin.total_cmp(&b.margin))
        .copied();
    let lower = phase
        .iter()
        .filter(|c| c.margin < 0.0)
        .max_by(|a, b| a.margin.total_cmp(&b.margin))
        .copied();
    Margins {
        phase_margin_deg: pm.map(|c| c.margin),
        gain_crossover_hz: pm.map(|c| c.frequency_hz),
        upper_gain_margin_db: upper.map(|c| c.margin),
        upper_gain_margin_hz: upper.map(|c| c.frequency_hz),
        lower_gain_margin_db: lower.map(|c| c.margin),
        lower_gain_margin_hz: lower.map(|c| c.frequency_hz),
        gain_crossings: gain,
        phase_crossings: phase,
    }
}

/// The margins of the loop of the open-loop model `open` between `lo` and `hi` (Hz).
pub fn loop_margins(open: &StateSpace, lo: f64, hi: f64) -> Margins {
    crossings(|w| loop_transfer(open, w), lo, hi, 1500)
}

/// How the loop treats one bending or slosh mode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Stabilization {
    /// The loop gain stays below 1 around the mode: `margin_db` below 0 dB at its peak.
    Gain {
        /// -20 log10 of the peak |L| near the mode (dB).
        margin_db: f64,
    },
    /// The loop gain exceeds 1 around the mode; the mode is stable if the arc of the loop
    /// outside the unit circle keeps away from -180 deg.
    Phase {
        /// How far the arc's phases (from one gain crossing, through the peak, to the other)
        /// stay from -180 deg (deg); negative when the arc covers -180 deg (the loop
        /// crosses the negative real axis beyond -1: the mode is destabilized), by the
        /// distance to the nearer end. NaN if a crossing is not found within 0.6 to 1.6
        /// times the mode's frequency.
        phase_margin_deg: f64,
        /// The peak loop gain near the mode (dB, positive).
        peak_gain_db: f64,
    },
}

/// The stabilization of one mode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ModeStabilization {
    /// Which mode.
    pub freedom: Freedom,
    /// The open-loop mode's damped frequency (Hz).
    pub frequency_hz: f64,
    /// The frequency of the peak |L| near it (Hz).
    pub peak_frequency_hz: f64,
    /// The loop phase at that peak (deg, -180..180).
    pub peak_phase_deg: f64,
    /// Gain or phase stabilized, and by how much.
    pub stabilization: Stabilization,
}

/// For each oscillatory bending and slosh mode of the open loop (`open_modes`, from
/// [`super::modes::modes`] of `open`): the loop's peak gain near the mode's damped
/// frequency f0 (within f0 (1 +- b), b = max(4 zeta, 0.02), zeta the open-loop mode's
/// damping ratio, but not past 0.45 of the way to a neighbouring oscillatory mode: the
/// resonance, apart from a neighbouring mode's), and whether it is gain
/// stabilized (peak |L| < 1) or phase stabilized; for the latter, the gain crossings on
/// either side of the peak (searched outward to 0.6 f0 and 1.6 f0) and the phase margin of
/// the arc between them ([`Stabilization::Phase`]).
pub fn mode_stabilization(open: &StateSpace, open_modes: &[Mode]) -> Vec<ModeStabilization> {
    let lf = |f: f64| loop_transfer(open, 2.0 * PI * f);
    let mut out = Vec::new();
    for m in open_modes {
        if !matches!(m.freedom, Freedom::Bending(_) | Freedom::Slosh(_)) || m.imag_rad_s <= 0.0 {
            continue;
        }
        let f0 = m.damped_frequency_hz;
        // not past halfway to a neighbouring oscillatory mode
        let gap = open_modes
            .iter()
            .filter(|o| o.imag_rad_s > 0.0 && !std::ptr::eq(*o, m))
            .map(|o| (o.damped_frequency_hz / f0 - 1.0).abs())
            .fold(f64::INFINITY, f64::min);
        let b = (4.0 * m.damping_ratio.abs()).max(0.02).min(0.45 * gap);
        let grid = log_grid(f0 * (1.0 - b), f0 * (1.0 + b), 201);
        let (fp, peak) = grid
            .iter()
            .map(|&f| (f, lf(f)))
            .max_by(|a, b| a.1.norm().total_cmp(&b.1.norm()))
            .unwrap_or((f0, Complex::new(0.0, 0.0)));
        let stabilization = if peak.norm() < 1.0 {
            Stabilization::Gain {
                margin_db: -20.0 * peak.norm().log10(),
            }
        } else {
            // outward from the peak to where |L| falls through 1, on each side, keeping the
            // phase (unwrapped from the peak's) along the arc outside the unit circle
            let p0 = peak.arg().to_degrees();
            let (mut lo_ph, mut hi_ph) = (p0, p0);
            let mut closed = true;
            for (limit, step) in [(0.6 * f0, 0.998f64), (1.6 * f0, 1.002f64)] {
                let mut f = fp;
                let mut prev = p0;
                let mut found = false;
                loop {
                    let g = f * step;
                    if (step < 1.0 && g < limit) || (step > 1.0 && g > limit) {
                        break;
                    }
                    let v = lf(g);
                    let at = if v.norm() < 1.0 {
                        lf(bisect(f.min(g), f.max(g), |x| lf(x).norm().ln()))
                    } else {
                        v
                    };
                    let mut ph = at.arg().to_degrees();
                    while ph - prev > 180.0 {
                        ph -= 360.0;
                    }
                    while ph - prev < -180.0 {
                        ph += 360.0;
                    }
                    prev = ph;
                    lo_ph = lo_ph.min(ph);
                    hi_ph = hi_ph.max(ph);
                    if v.norm() < 1.0 {
                        found = true;
                        break;
                    }
                    f = g;
                }
                closed &= found;
            }
            // the arc outside the unit circle covers phases lo_ph..hi_ph: it crosses the
            // negative real axis beyond -1 (destabilizing) if it covers -180 + 360 k
            let k = ((lo_ph + 180.0) / 360.0).ceil();
            let inside = -180.0 + 360.0 * k;
            let pm = if !closed {
                f64::NAN
            } else if inside <= hi_ph {
                -(inside - lo_ph).min(hi_ph - inside)
            } else {
                // nearest -180 + 360 k outside the interval
                let below = inside - 360.0;
                (lo_ph - below).min(inside - hi_ph)
            };
            Stabilization::Phase {
                phase_margin_deg: pm,
                peak_gain_db: 20.0 * peak.norm().log10(),
            }
        };
        out.push(ModeStabilization {
            freedom: m.freedom,
            frequency_hz: f0,
            peak_frequency_hz: fp,
            peak_phase_deg: peak.arg().to_degrees(),
            stabilization,
        });
    }
    out
}
