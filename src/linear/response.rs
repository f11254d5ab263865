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
use super::state_space::HessenbergForm;
use super::{Freedom, Loop, StateSpace, INPUT_ACTUATOR, OUTPUT_COMMAND};
use nalgebra::Complex;
use serde::Serialize;
use std::f64::consts::PI;

/// G(j w) from input `input` to every output, at the angular frequency `w` (rad/s), through
/// the model's Hessenberg form (made at the first call and kept). `None` if
/// j w I - A is singular (w on an undamped pole).
pub fn response_all(ss: &StateSpace, input: usize, w: f64) -> Option<Vec<Complex<f64>>> {
    let hf = ss.hessenberg_form();
    let y = hf.solve(w, input)?;
    Some(
        (0..hf.cq.nrows())
            .map(|o| output_of(ss, hf, &y, input, o))
            .collect(),
    )
}

/// Output `o` of the input `input` from the Hessenberg solution `y`: D + (C Q) y.
fn output_of(
    ss: &StateSpace,
    hf: &HessenbergForm,
    y: &[Complex<f64>],
    input: usize,
    o: usize,
) -> Complex<f64> {
    let mut g = Complex::new(ss.d[(o, input)], 0.0);
    for (k, yk) in y.iter().enumerate() {
        g += yk * hf.cq[(o, k)];
    }
    g
}

/// G(j w) from `input` to `output` only (one output row of C Q), at `w` (rad/s).
fn response_one(ss: &StateSpace, input: usize, output: usize, w: f64) -> Option<Complex<f64>> {
    let hf = ss.hessenberg_form();
    let y = hf.solve(w, input)?;
    Some(output_of(ss, hf, &y, input, output))
}

/// G(j w) from `input` to `output` at the angular frequency `w` (rad/s).
pub fn response(ss: &StateSpace, input: usize, output: usize, w: f64) -> Complex<f64> {
    response_one(ss, input, output, w).unwrap_or(Complex::new(f64::INFINITY, 0.0))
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
    /// What the crossing belongs to: `None` (serialized "rigid body") for a crossing of the
    /// rigid-body loop, else the bending or slosh mode whose resonance makes it
    /// ([`label_crossings`]).
    #[serde(serialize_with = "serialize_belongs_to")]
    pub belongs_to: Option<Freedom>,
}

impl Crossing {
    /// What the crossing belongs to, in words: "rigid body", "bending 1", "slosh 2".
    pub fn belongs_to_label(&self) -> String {
        belongs_to_label(self.belongs_to)
    }
}

/// "rigid body" for `None`, else the freedom's label.
fn belongs_to_label(f: Option<Freedom>) -> String {
    f.map_or_else(|| "rigid body".to_string(), |f| f.label())
}

fn serialize_belongs_to<S: serde::Serializer>(
    f: &Option<Freedom>,
    s: S,
) -> Result<S::Ok, S::Error> {
    s.serialize_str(&belongs_to_label(*f))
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
                belongs_to: None,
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
                    belongs_to: None,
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

/// Labels the crossings of the flexible loop `flexible` by what they belong to: each
/// crossing of the rigid loop `rigid` claims the flexible crossing of its kind (gain or
/// phase) nearest to it in frequency, one to one, that is the same crossing moved a little
/// by the modes (within a factor 1.25 in frequency and 3 dB or 15 deg in margin); every
/// other crossing belongs to the bending or slosh mode of `open_modes` (the open loop's,
/// oscillatory) nearest to it in logarithmic frequency. (A rigid crossing that a mode's
/// resonance swallows, as mode 1 swallows the rigid loop's phase crossing at 1.5 Hz, claims
/// nothing: the crossing the flexible loop has there is the mode's.)
pub fn label_crossings(flexible: &mut Margins, rigid: &Margins, open_modes: &[Mode]) {
    let flex_modes: Vec<&Mode> = open_modes
        .iter()
        .filter(|m| {
            matches!(m.freedom, Freedom::Bending(_) | Freedom::Slosh(_)) && m.imag_rad_s > 0.0
        })
        .collect();
    // `angles`: the margins are phases (deg), compared modulo 360
    let label =
        |list: &mut Vec<Crossing>, rigid_list: &[Crossing], same_margin: f64, angles: bool| {
            let mut claimed = vec![false; list.len()];
            let mut used = vec![false; rigid_list.len()];
            // the rigid crossings, nearest pairs first
            let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
            for (j, r) in rigid_list.iter().enumerate() {
                for (i, c) in list.iter().enumerate() {
                    let d = (c.frequency_hz / r.frequency_hz).ln().abs();
                    let dm = if angles {
                        (c.margin - r.margin + 540.0).rem_euclid(360.0) - 180.0
                    } else {
                        c.margin - r.margin
                    };
                    if d < 1.25f64.ln() && dm.abs() <= same_margin {
                        pairs.push((d, i, j));
                    }
                }
            }
            pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
            for (_, i, j) in pairs {
                if !claimed[i] && !used[j] {
                    claimed[i] = true;
                    used[j] = true;
                }
            }
            for (i, c) in list.iter_mut().enumerate() {
                c.belongs_to = if claimed[i] {
                    None
                } else {
                    flex_modes
                        .iter()
                        .min_by(|a, b| {
                            let da = (c.frequency_hz / a.damped_frequency_hz).ln().abs();
                            let db = (c.frequency_hz / b.damped_frequency_hz).ln().abs();
                            da.total_cmp(&db)
                        })
                        .map(|m| m.freedom)
                };
            }
        };
    label(
        &mut flexible.gain_crossings,
        &rigid.gain_crossings,
        15.0,
        true,
    );
    label(
        &mut flexible.phase_crossings,
        &rigid.phase_crossings,
        3.0,
        false,
    );
}

/// The criteria the loops are judged by. The defaults are the conventional ones of launch
/// vehicle attitude control (NASA SP-8036, *Effects of structural flexibility on launch
/// vehicle control systems*, 1970, and the practice that followed it): 6 dB of gain margin
/// and 30 deg of phase margin at every crossing of the loop, and for each bending and
/// slosh mode either 6 dB of attenuation (gain stabilization) or 30 deg of phase margin
/// that survives the 6 dB of gain uncertainty (phase stabilization; [`Stabilization`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MarginCriteria {
    /// The least gain margin at every phase crossing, up and down (dB), and the least
    /// attenuation of a gain-stabilized mode.
    pub gain_margin_db: f64,
    /// The least phase margin at every gain crossing (deg), and the least distance from
    /// -180 deg of a phase-stabilized mode's arc.
    pub phase_margin_deg: f64,
}

impl Default for MarginCriteria {
    fn default() -> Self {
        MarginCriteria {
            gain_margin_db: 6.0,
            phase_margin_deg: 30.0,
        }
    }
}

/// How the loop treats one bending or slosh mode, judged by [`MarginCriteria`] G (dB) and
/// Phi (deg), from both the loop gain and the loop phase around the mode's resonance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case", tag = "kind")]
pub enum Stabilization {
    /// Gain stabilized: the peak loop gain near the mode is at least G below 0 dB, so no
    /// phase at all (no phase error) can destabilize it.
    Gain {
        /// -20 log10 of the peak |L| near the mode (dB, at least G).
        attenuation_db: f64,
    },
    /// Phase stabilized: wherever around the resonance the loop gain is within G of 0 dB or
    /// above (|L| >= -G dB), its phase keeps at least Phi from -180 deg, so that the mode
    /// keeps Phi of phase margin even with the loop gain G higher.
    Phase {
        /// How far that arc's phases stay from -180 deg (deg, at least Phi).
        phase_margin_deg: f64,
    },
    /// Neither: the attenuation is less than G and the arc within G of 0 dB comes closer
    /// than Phi to -180 deg (negative: it covers -180 deg, a phase crossing with less than
    /// G of gain margin).
    Insufficient {
        /// -20 log10 of the peak |L| (dB; negative when the peak is above 0 dB).
        attenuation_db: f64,
        /// How far the arc within G of 0 dB stays from -180 deg (deg).
        phase_margin_deg: f64,
    },
}

/// The stabilization of one mode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ModeStabilization {
    /// Which mode.
    pub freedom: Freedom,
    /// The open-loop mode's damped frequency (Hz).
    pub frequency_hz: f64,
    /// The frequency of the peak |L| near it (Hz), located by a golden-section search on
    /// the exact loop to 1e-7 relative.
    pub peak_frequency_hz: f64,
    /// The loop gain at that peak, 20 log10 |L| (dB).
    pub peak_gain_db: f64,
    /// The loop phase at that peak (deg, -180..180).
    pub peak_phase_deg: f64,
    /// The classical phase-stabilization margin: how far the arc of the loop outside the
    /// unit circle (|L| >= 1) stays from -180 deg (deg; negative when it covers -180 deg:
    /// the mode is destabilized). `None` when the peak is below 0 dB.
    pub phase_margin_deg: Option<f64>,
    /// Whether both arcs were found whole within 0.6 to 1.6 times the mode's frequency (when
    /// not, the walked part stands for the arc: the loop stays above the level there, as
    /// near the rigid body's crossover).
    pub arc_closed: bool,
    /// Gain or phase stabilized, or neither, and by how much.
    pub stabilization: Stabilization,
}

/// The maximum of `g` (a function of the frequency in Hz) between `lo` and `hi`, by a
/// golden-section search in the logarithm of the frequency to `rel` relative: (frequency,
/// value). Finds the peak of a unimodal stretch.
pub fn refine_peak(g: impl Fn(f64) -> f64, lo: f64, hi: f64, rel: f64) -> (f64, f64) {
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (lo.ln(), hi.ln());
    let mut c = b - r * (b - a);
    let mut d = a + r * (b - a);
    let (mut gc, mut gd) = (g(c.exp()), g(d.exp()));
    for _ in 0..200 {
        if (b - a) <= rel {
            break;
        }
        if gc > gd {
            b = d;
            d = c;
            gd = gc;
            c = b - r * (b - a);
            gc = g(c.exp());
        } else {
            a = c;
            c = d;
            gc = gd;
            d = a + r * (b - a);
            gd = g(d.exp());
        }
    }
    let m = 0.5 * (a + b);
    (m.exp(), g(m.exp()))
}

/// The phases (deg, unwrapped from the peak's) of the loop `lf` (a function of the
/// frequency in Hz) along the arc around the peak at `fp` where |L| >= `level`, walked
/// outward on each side to where |L| falls through `level` (0.2 % steps, the edge refined
/// by bisection), but not past 0.6 and 1.6 times `f0`: (lowest phase, highest phase,
/// whether both edges were found).
fn arc_phases(lf: &impl Fn(f64) -> Complex<f64>, fp: f64, f0: f64, level: f64) -> (f64, f64, bool) {
    let p0 = lf(fp).arg().to_degrees();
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
            let at = if v.norm() < level {
                lf(bisect(f.min(g), f.max(g), |x| (lf(x).norm() / level).ln()))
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
            if v.norm() < level {
                found = true;
                break;
            }
            f = g;
        }
        closed &= found;
    }
    (lo_ph, hi_ph, closed)
}

/// How far the phases `lo_ph..hi_ph` (deg) stay from -180 + 360 k: positive, the distance
/// to the nearest such phase outside the interval; negative when the interval covers one,
/// by the distance from it to the nearer end.
fn distance_from_critical(lo_ph: f64, hi_ph: f64) -> f64 {
    let k = ((lo_ph + 180.0) / 360.0).ceil();
    let inside = -180.0 + 360.0 * k;
    if inside <= hi_ph {
        -(inside - lo_ph).min(hi_ph - inside)
    } else {
        let below = inside - 360.0;
        (lo_ph - below).min(inside - hi_ph)
    }
}

/// For each oscillatory bending and slosh mode of the open loop (`open_modes`, from
/// [`super::modes::modes`] of `open`): the loop's peak gain near the mode's damped
/// frequency f0 (searched within f0 (1 +- b), b = max(4 zeta, 0.02), zeta the open-loop
/// mode's damping ratio, but not past 0.45 of the way to a neighbouring oscillatory mode:
/// the resonance, apart from a neighbouring mode's; on a 201-point grid, then refined by a
/// golden-section search to 1e-7 relative), the loop phase there, the arcs around the peak
/// where |L| >= 1 and |L| >= -G dB (walked outward to 0.6 f0 and 1.6 f0), and the
/// stabilization they give by `criteria` ([`Stabilization`]).
pub fn mode_stabilization(
    open: &StateSpace,
    open_modes: &[Mode],
    criteria: &MarginCriteria,
) -> Vec<ModeStabilization> {
    let lf = |f: f64| loop_transfer(open, 2.0 * PI * f);
    let level = 10f64.powf(-criteria.gain_margin_db / 20.0);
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
        let gains: Vec<f64> = grid.iter().map(|&f| lf(f).norm()).collect();
        let ip = (0..grid.len())
            .max_by(|&i, &j| gains[i].total_cmp(&gains[j]))
            .unwrap_or(100);
        let (lo, hi) = (
            grid[ip.saturating_sub(1)],
            grid[(ip + 1).min(grid.len() - 1)],
        );
        let (fp, _) = refine_peak(|f| lf(f).norm(), lo, hi, 1e-7);
        let peak = lf(fp);
        let peak_db = 20.0 * peak.norm().log10();
        let (phase_margin_deg, unit_closed) = if peak.norm() >= 1.0 {
            let (a, b, closed) = arc_phases(&lf, fp, f0, 1.0);
            (Some(distance_from_critical(a, b)), closed)
        } else {
            (None, true)
        };
        let (stabilization, arc_closed) = if peak_db <= -criteria.gain_margin_db {
            (
                Stabilization::Gain {
                    attenuation_db: -peak_db,
                },
                unit_closed,
            )
        } else {
            let (a, b, closed) = arc_phases(&lf, fp, f0, level);
            let d = distance_from_critical(a, b);
            let s = if d >= criteria.phase_margin_deg {
                Stabilization::Phase {
                    phase_margin_deg: d,
                }
            } else {
                Stabilization::Insufficient {
                    attenuation_db: -peak_db,
                    phase_margin_deg: d,
                }
            };
            (s, closed && unit_closed)
        };
        out.push(ModeStabilization {
            freedom: m.freedom,
            frequency_hz: f0,
            peak_frequency_hz: fp,
            peak_gain_db: peak_db,
            peak_phase_deg: peak.arg().to_degrees(),
            phase_margin_deg,
            arc_closed,
            stabilization,
        });
    }
    out
}
