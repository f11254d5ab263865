//! Signal helpers on sampled time series: the least-squares line, the oscillatory part
//! about a running mean of one period, and the first time a series reaches a level.

/// The least-squares line through (t, x): x is about `x_mean + slope (t - t_mean)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    /// The mean of t.
    pub t_mean: f64,
    /// The mean of x.
    pub x_mean: f64,
    /// The slope dx/dt (0 when t does not vary).
    pub slope: f64,
}

impl Line {
    /// The least-squares line through the first min(len) points of `t` and `x`.
    pub fn fit(t: &[f64], x: &[f64]) -> Line {
        let n = t.len().min(x.len());
        let (t, x) = (&t[..n], &x[..n]);
        let m = n as f64;
        let tm = t.iter().sum::<f64>() / m;
        let xm = x.iter().sum::<f64>() / m;
        let (mut sxt, mut stt) = (0.0, 0.0);
        for k in 0..n {
            sxt += (t[k] - tm) * (x[k] - xm);
            stt += (t[k] - tm) * (t[k] - tm);
        }
        Line {
            t_mean: tm,
            x_mean: xm,
            slope: if stt > 0.0 { sxt / stt } else { 0.0 },
        }
    }

    /// x less the line at t: the detrended value.
    pub fn residual(&self, t: f64, x: f64) -> f64 {
        x - self.x_mean - self.slope * (t - self.t_mean)
    }
}

/// The first time `t` at which `y` reaches `level`, linear between samples: `t[0]` when
/// it starts there or above, None when it never does.
pub fn first_time_reaching(t: &[f64], y: &[f64], level: f64) -> Option<f64> {
    let n = t.len().min(y.len());
    if n == 0 {
        return None;
    }
    if y[0] >= level {
        return Some(t[0]);
    }
    (1..n)
        .find(|&j| y[j - 1] < level && y[j] >= level)
        .map(|j| {
            let f = (level - y[j - 1]) / (y[j] - y[j - 1]);
            t[j - 1] + f * (t[j] - t[j - 1])
        })
}

/// The oscillatory part of `x` sampled at the uniform times `t`: x less its centred moving
/// average over one period 1 / f_j of the oscillation expected at sample j (`freq_hz[j]`,
/// Hz). The average of one period takes out a sinusoid of that frequency and keeps any
/// motion much slower (a straight line exactly), so what is left is the oscillation at
/// and above f_j; the quasi-static response, which follows the load, goes.
pub fn oscillatory_part(t: &[f64], x: &[f64], freq_hz: &[f64]) -> Vec<f64> {
    let n = t.len().min(x.len()).min(freq_hz.len());
    if n < 2 {
        return x[..n].to_vec();
    }
    let dt = (t[n - 1] - t[0]) / (n - 1) as f64;
    let mut prefix = vec![0.0; n + 1];
    for j in 0..n {
        prefix[j + 1] = prefix[j] + x[j];
    }
    (0..n)
        .map(|j| {
            let f = freq_hz[j];
            if !(f > 0.0) || !(dt > 0.0) {
                return 0.0;
            }
            // a window of (2 m + 1 + 2 r) samples, one period: the m samples either side
            // and the next ones weighted by the fraction r; near the ends it shrinks to
            // stay centred
            let hw = (0.5 / (f * dt) - 0.5).max(0.0);
            // hw >= 0: the integer part by truncation (no libm floor call per sample)
            let whole = hw as usize;
            let (mut m, mut r) = (whole, hw - whole as f64);
            let room = j.min(n - 1 - j);
            if m >= room {
                (m, r) = (room, 0.0);
            }
            let (a, b) = (j - m, j + m);
            let mut sum = prefix[b + 1] - prefix[a];
            if r > 0.0 {
                sum += r * (x[a - 1] + x[b + 1]);
            }
            x[j] - sum / ((2 * m + 1) as f64 + 2.0 * r)
        })
        .collect()
}

/// The least `f64` greater than `x` (`f64::next_up`, which is younger than the crate's
/// minimum Rust version): a time just after `x`, so that two windows meeting at `x` share
/// no time. NaN and +infinity are returned as they are.
pub fn next_after(x: f64) -> f64 {
    if x.is_nan() || x == f64::INFINITY {
        return x;
    }
    if x == 0.0 {
        return f64::from_bits(1);
    }
    let b = x.to_bits();
    f64::from_bits(if x > 0.0 { b + 1 } else { b - 1 })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn next_after_is_the_next_float_up() {
        for x in [0.0, -0.0, 1.0, -1.0, 29.5, -1e-300, f64::MAX, f64::MIN] {
            let y = next_after(x);
            assert!(y > x, "{x}");
            // nothing between them: their midpoint is one of the two
            let m = 0.5 * x + 0.5 * y;
            assert!(m == x || m == y || !m.is_finite(), "{x}");
        }
        assert_eq!(next_after(f64::MAX), f64::INFINITY);
    }

    #[test]
    fn oscillatory_part_keeps_the_mode_and_drops_the_load() {
        // 2 mm at 2.1 Hz on a quasi-static deflection of 80 mm rising and falling over 20 s
        let pi = std::f64::consts::PI;
        let t: Vec<f64> = (0..=4000).map(|i| i as f64 * 0.01).collect();
        let x: Vec<f64> = t
            .iter()
            .map(|&t| 0.08 * (pi * t / 20.0).sin() + 0.002 * (2.0 * pi * 2.1 * t).cos())
            .collect();
        let f = vec![2.1; t.len()];
        let h = oscillatory_part(&t, &x, &f);
        // away from the ends: the 2 mm cosine within 1 %, the slow part gone
        for j in 200..3800 {
            let want = 0.002 * (2.0 * pi * 2.1 * t[j]).cos();
            assert!((h[j] - want).abs() < 2e-5, "{} vs {want} at {}", h[j], t[j]);
        }
    }

    #[test]
    fn oscillatory_part_of_a_sine_sampled_over_a_whole_period_is_the_sine() {
        // The running mean over exactly one period (the 2 m + 1 samples and the two ends
        // weighted by r) is the trapezoidal rule over a whole period, which sums a
        // sinusoid sampled more than twice a period to zero exactly: the oscillatory part
        // of a sine at its own frequency is the sine itself, to round-off. A short record
        // (31 samples, 1 Hz at 10 Hz: m = 4, r = 1/2), where the sample interval comes
        // from the record's length and count.
        let t: Vec<f64> = (0..=30).map(|i| i as f64 * 0.1).collect();
        let x: Vec<f64> = t
            .iter()
            .map(|&t| 0.3 + (2.0 * std::f64::consts::PI * t + 0.4).sin())
            .collect();
        let h = oscillatory_part(&t, &x, &vec![1.0; t.len()]);
        for j in 5..26 {
            assert!(
                (h[j] - (x[j] - 0.3)).abs() < 1e-12,
                "{j}: {} vs {}",
                h[j],
                x[j] - 0.3
            );
        }
    }

    #[test]
    fn the_least_squares_line_of_a_line_is_the_line_and_leaves_no_residual() {
        let t: Vec<f64> = (0..11).map(|i| 0.3 * i as f64).collect();
        let x: Vec<f64> = t.iter().map(|t| 2.0 - 0.7 * t).collect();
        let l = Line::fit(&t, &x);
        assert!((l.slope + 0.7).abs() < 1e-12);
        assert!(t
            .iter()
            .zip(&x)
            .all(|(t, x)| l.residual(*t, *x).abs() < 1e-12));
    }

    #[test]
    fn the_first_time_reaching_a_level_interpolates_between_the_samples_around_it() {
        let (t, y) = ([0.0, 1.0, 2.0, 3.0], [0.0, 10.0, 5.0, 20.0]);
        assert_eq!(first_time_reaching(&t, &y, 2.5), Some(0.25));
        assert_eq!(first_time_reaching(&t, &y, 15.0), Some(2.0 + 10.0 / 15.0));
        assert_eq!(first_time_reaching(&t, &y, -1.0), Some(0.0));
        assert_eq!(first_time_reaching(&t, &y, 21.0), None);
    }
}
