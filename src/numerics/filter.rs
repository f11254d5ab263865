//! Zero-phase Butterworth filtering of a uniformly sampled series, and its split into
//! frequency bands that add up to the series.
//!
//! The low-pass is a digital Butterworth filter of order [`BUTTERWORTH_ORDER`] by the bilinear
//! transform with a pre-warped cut-off, as second-order sections; it is run forward and then
//! backward (`filtfilt`), each pass started in the steady state of the series' first value,
//! which is what `scipy.signal.sosfiltfilt(sos, x, padtype=None)` computes. The result has
//! no phase shift and the magnitude |H|^2: -6 dB at the cut-off.

/// The order of the low-pass filters (two second-order sections).
pub const BUTTERWORTH_ORDER: usize = 4;

/// One second-order section: b0, b1, b2 over 1, a1, a2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Biquad {
    /// Numerator b0, b1, b2.
    pub b: [f64; 3],
    /// Denominator a1, a2 (a0 = 1).
    pub a: [f64; 2],
}

impl Biquad {
    /// The section's gain at zero frequency, (b0 + b1 + b2) / (1 + a1 + a2).
    fn dc_gain(&self) -> f64 {
        (self.b[0] + self.b[1] + self.b[2]) / (1.0 + self.a[0] + self.a[1])
    }

    /// Filters `x` in place (transposed direct form II), started in the steady state of a
    /// constant input equal to `x[0]`.
    fn run(&self, x: &mut [f64]) {
        let Some(&x0) = x.first() else { return };
        let ([b0, b1, b2], [a1, a2]) = (self.b, self.a);
        let y0 = self.dc_gain() * x0;
        let mut z2 = b2 * x0 - a2 * y0;
        let mut z1 = b1 * x0 - a1 * y0 + z2;
        for v in x.iter_mut() {
            let u = *v;
            let y = b0 * u + z1;
            z1 = b1 * u - a1 * y + z2;
            z2 = b2 * u - a2 * y;
            *v = y;
        }
    }
}

/// The second-order sections of a digital Butterworth low-pass of order
/// [`BUTTERWORTH_ORDER`] with cut-off `cutoff_hz` at the sample rate `sample_rate_hz`
/// (0 < cut-off < half the rate): the analog prototype's poles
/// p_k = -sin((2k + 1) pi / 2n) + i cos((2k + 1) pi / 2n) scaled by the pre-warped
/// W = 2 f_s tan(pi f_c / f_s), each conjugate pair W^2 / (s^2 - 2 Re(p) W s + W^2)
/// mapped by s = 2 f_s (z - 1) / (z + 1). `None` for a cut-off outside that range.
pub fn butterworth_lowpass(cutoff_hz: f64, sample_rate_hz: f64) -> Option<Vec<Biquad>> {
    if !(cutoff_hz > 0.0 && sample_rate_hz > 0.0 && cutoff_hz < 0.5 * sample_rate_hz) {
        return None;
    }
    let n = BUTTERWORTH_ORDER;
    let k = 2.0 * sample_rate_hz;
    let w = k * (std::f64::consts::PI * cutoff_hz / sample_rate_hz).tan();
    Some(
        (0..n / 2)
            .map(|j| {
                let re = -((2 * j + 1) as f64 * std::f64::consts::PI / (2 * n) as f64).sin();
                let a0 = k * k - 2.0 * re * w * k + w * w;
                let a1 = (2.0 * w * w - 2.0 * k * k) / a0;
                let a2 = (k * k + 2.0 * re * w * k + w * w) / a0;
                let g = w * w / a0;
                Biquad {
                    b: [g, 2.0 * g, g],
                    a: [a1, a2],
                }
            })
            .collect(),
    )
}

/// `x` filtered forward and backward through the sections `sos`, each pass started in the
/// steady state of its input's first value (zero phase; as
/// `scipy.signal.sosfiltfilt(sos, x, padtype=None)`).
pub fn filtfilt(sos: &[Biquad], x: &[f64]) -> Vec<f64> {
    let mut y = x.to_vec();
    for s in sos {
        s.run(&mut y);
    }
    y.reverse();
    for s in sos {
        s.run(&mut y);
    }
    y.reverse();
    y
}

/// The parts of `x` (sampled at `sample_rate_hz`) in the bands between the increasing
/// `edges_hz`: the first below `edges[0]`, the j-th between `edges[j - 1]` and `edges[j]`, the
/// last above the last edge. Each low part is the zero-phase low-pass ([`filtfilt`] of
/// [`butterworth_lowpass`]) at an edge, each band the difference of the low-passes at its two
/// edges, and the last x less the low-pass at the last edge: the parts add up to x. `None`
/// if an edge is not below half the sample rate or the edges do not increase.
pub fn band_split(x: &[f64], sample_rate_hz: f64, edges_hz: &[f64]) -> Option<Vec<Vec<f64>>> {
    if edges_hz.windows(2).any(|w| w[1] <= w[0]) {
        return None;
    }
    let lows: Vec<Vec<f64>> = edges_hz
        .iter()
        .map(|&e| butterworth_lowpass(e, sample_rate_hz).map(|sos| filtfilt(&sos, x)))
        .collect::<Option<_>>()?;
    let mut parts = Vec::with_capacity(lows.len() + 1);
    let mut below: Vec<f64> = vec![0.0; x.len()];
    for low in lows.iter().chain(std::iter::once(&x.to_vec())) {
        parts.push(low.iter().zip(&below).map(|(l, b)| l - b).collect());
        below.clone_from(low);
    }
    Some(parts)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The filter's gain at `f` (Hz): |H(e^{i 2 pi f / fs})| of the cascade.
    fn gain(sos: &[Biquad], f: f64, fs: f64) -> f64 {
        let w = std::f64::consts::TAU * f / fs;
        sos.iter()
            .map(|s| {
                let z = |k: f64| (k * w).cos();
                let zs = |k: f64| -(k * w).sin();
                let (nr, ni) = (
                    s.b[0] + s.b[1] * z(1.0) + s.b[2] * z(2.0),
                    s.b[1] * zs(1.0) + s.b[2] * zs(2.0),
                );
                let (dr, di) = (
                    1.0 + s.a[0] * z(1.0) + s.a[1] * z(2.0),
                    s.a[0] * zs(1.0) + s.a[1] * zs(2.0),
                );
                (nr.hypot(ni)) / (dr.hypot(di))
            })
            .product()
    }

    #[test]
    fn the_lowpass_is_a_butterworth() {
        // |H(f)|^2 = 1 / (1 + (tan(pi f / fs) / tan(pi fc / fs))^(2n)), the bilinear map of
        // the analog Butterworth magnitude
        let (fc, fs) = (2.0, 100.0);
        let sos = butterworth_lowpass(fc, fs).unwrap();
        for f in [0.0, 0.5, 1.0, 2.0, 3.0, 5.0, 20.0, 45.0] {
            let r = (std::f64::consts::PI * f / fs).tan() / (std::f64::consts::PI * fc / fs).tan();
            let want = 1.0 / (1.0 + r.powi(2 * BUTTERWORTH_ORDER as i32)).sqrt();
            assert!((gain(&sos, f, fs) - want).abs() < 1e-12, "{f} Hz");
        }
        assert!(butterworth_lowpass(50.0, 100.0).is_none());
        assert!(butterworth_lowpass(0.0, 100.0).is_none());
    }

    #[test]
    fn bands_separate_sines_and_add_up() {
        let fs = 100.0;
        let t: Vec<f64> = (0..6000).map(|i| i as f64 / fs).collect();
        let tone = |a: f64, f: f64| -> Vec<f64> {
            t.iter()
                .map(|&t| a * (std::f64::consts::TAU * f * t).sin())
                .collect()
        };
        let (slow, mid, fast) = (tone(3.0, 0.2), tone(2.0, 2.0), tone(1.0, 9.0));
        let x: Vec<f64> = (0..t.len()).map(|i| slow[i] + mid[i] + fast[i]).collect();
        let parts = band_split(&x, fs, &[0.5, 5.0]).unwrap();
        assert_eq!(parts.len(), 3);
        for i in 0..x.len() {
            let sum: f64 = parts.iter().map(|p| p[i]).sum();
            assert!((sum - x[i]).abs() < 1e-12);
        }
        // away from the ends each band holds its own tone, to the leak of |H|^2 of order 4
        // at 0.4 and 1.8 times an edge (6.5e-4 and 0.009 of the tone)
        for (p, want) in parts.iter().zip([&slow, &mid, &fast]) {
            let worst = (1000..5000)
                .map(|i| (p[i] - want[i]).abs())
                .fold(0.0, f64::max);
            assert!(worst < 0.02, "{worst}");
        }
        assert!(band_split(&x, fs, &[5.0, 0.5]).is_none());
    }
}
