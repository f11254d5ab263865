//! Interpolation: the one linear interpolation of the program ([`lerp`]), and the
//! piecewise-linear tables used for every tabulated input (structure against station,
//! coefficients against Mach number, attitude command against time).

/// (1 - f) a + f b, written a + f (b - a): the interpolation between two values, the one
/// the whole program uses (tables, snapshots, profiles, stations).
#[inline]
pub fn lerp(a: f64, b: f64, f: f64) -> f64 {
    a + f * (b - a)
}

/// The index j of the interval of the strictly increasing `xs` that holds `x`,
/// `xs[j - 1] <= x < xs[j]`, for `xs[0] < x < xs[last]` (what `xs.partition_point(|v| v <= x)`
/// finds). `mean_step` = `(xs[last] - xs[0]) / (n - 1)` gives the first guess, right at once
/// on an evenly spaced grid (a pitch program, a synthetic profile); where the guess and its
/// neighbours miss, a binary search finds it.
#[inline]
pub fn interval_index(xs: &[f64], x: f64, mean_step: f64) -> usize {
    let guess = ((x - xs[0]) / mean_step) as usize + 1;
    for j in [guess, guess + 1, guess - 1] {
        if holds(xs, x, j) {
            return j;
        }
    }
    xs.partition_point(|&v| v <= x)
}

/// [`interval_index`], tried first at the intervals next to `hint` (the last one found: a
/// run of nearby values, such as the stations along the body, crosses from one interval to
/// the next); the same index (one interval holds `x`), whatever the hint (`usize::MAX` for
/// none).
#[inline]
pub fn interval_index_near(xs: &[f64], x: f64, mean_step: f64, hint: usize) -> usize {
    for j in [hint.wrapping_add(1), hint.wrapping_sub(1)] {
        if holds(xs, x, j) {
            return j;
        }
    }
    interval_index(xs, x, mean_step)
}

/// Whether the interval j of `xs`, `xs[j - 1] <= x < xs[j]`, holds `x`.
#[inline(always)]
fn holds(xs: &[f64], x: f64, j: usize) -> bool {
    (1..xs.len()).contains(&j) && xs[j - 1] <= x && x < xs[j]
}

/// How many of the strictly increasing `xs` lie below `x` (what
/// `xs.partition_point(|v| v < x)` finds), from the first guess of evenly spaced points
/// `mean_step` apart, checked, with a binary search where the guess misses.
#[inline]
pub fn count_below(xs: &[f64], x: f64, mean_step: f64) -> usize {
    let n = xs.len();
    // x in (xs[g], xs[g + 1]] on an even grid: g + 1 below it (g when it is xs[g] itself)
    let g = ((x - xs[0]) / mean_step).max(0.0) as usize;
    for j in [g + 1, g] {
        if j <= n && (j == 0 || xs[j - 1] < x) && (j == n || xs[j] >= x) {
            return j;
        }
    }
    xs.partition_point(|&v| v < x)
}

/// The mean spacing of the strictly increasing `xs` (1 for a single point), the first guess
/// of [`interval_index`].
pub fn mean_step(xs: &[f64]) -> f64 {
    match xs {
        [first, .., last] => (last - first) / (xs.len() - 1) as f64,
        _ => 1.0,
    }
}

/// Where a value falls among a table's abscissae ([`Table::locate`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Located {
    /// At or before the first point.
    First,
    /// At or after the last point.
    Last,
    /// Inside the interval `[x[j - 1], x[j])`, at the weight f of `x[j]`.
    Inside(usize, f64),
}

/// A piecewise-linear function y(x) through points with strictly increasing x; constant
/// beyond the ends (the caller validates the range where that matters).
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    x: Vec<f64>,
    y: Vec<f64>,
    /// The mean spacing of x, the first guess of [`interval_index`].
    step: f64,
}

impl Table {
    /// A table through `(x[i], y[i])`; `None` unless x is strictly increasing, the lengths
    /// agree, there is at least one point and every value is finite.
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Option<Table> {
        let ok = !x.is_empty()
            && x.len() == y.len()
            && x.iter().chain(&y).all(|v| v.is_finite())
            && x.windows(2).all(|w| w[1] > w[0]);
        ok.then(|| Table {
            step: mean_step(&x),
            x,
            y,
        })
    }

    /// The abscissae.
    pub fn xs(&self) -> &[f64] {
        &self.x
    }

    /// The ordinates.
    pub fn ys(&self) -> &[f64] {
        &self.y
    }

    /// y at `x`, linearly interpolated, held constant beyond the ends.
    pub fn eval(&self, x: f64) -> f64 {
        self.at(self.locate(x))
    }

    /// Where `x` falls among the abscissae.
    #[inline]
    pub fn locate(&self, x: f64) -> Located {
        let n = self.x.len();
        if n == 1 || x <= self.x[0] {
            return Located::First;
        }
        if x >= self.x[n - 1] {
            return Located::Last;
        }
        let j = interval_index(&self.x, x, self.step);
        let (x0, x1) = (self.x[j - 1], self.x[j]);
        Located::Inside(j, (x - x0) / (x1 - x0))
    }

    /// y at the place `at` found by [`Table::locate`] on this table or on one with the same
    /// abscissae (tables tabulated on one grid look the place up once).
    #[inline]
    pub fn at(&self, at: Located) -> f64 {
        match at {
            Located::First => self.y[0],
            Located::Last => self.y[self.y.len() - 1],
            Located::Inside(j, f) => lerp(self.y[j - 1], self.y[j], f),
        }
    }

    /// The moments int_a^b y(x) x^k dx for k = 0, 1, 2 (exact for the piecewise-linear y),
    /// over a <= b inside the table's range.
    pub fn moments(&self, a: f64, b: f64) -> [f64; 3] {
        let mut out = [0.0; 3];
        if b <= a {
            return out;
        }
        let mut knots = vec![a];
        knots.extend(self.x.iter().copied().filter(|&v| v > a && v < b));
        knots.push(b);
        for w in knots.windows(2) {
            let m = linear_moments(w[0], w[1], self.eval(w[0]), self.eval(w[1]));
            for k in 0..3 {
                out[k] += m[k];
            }
        }
        out
    }
}

/// Moments int x^k y dx (k = 0, 1, 2) of the linear function from (a, ya) to (b, yb).
pub fn linear_moments(a: f64, b: f64, ya: f64, yb: f64) -> [f64; 3] {
    // y = ya + (yb - ya) (x - a)/(b - a); integrate exactly with Simpson's rule for k <= 2
    // (the integrands are polynomials of degree <= 3).
    let m = 0.5 * (a + b);
    let ym = 0.5 * (ya + yb);
    let h = (b - a) / 6.0;
    [
        h * (ya + 4.0 * ym + yb),
        h * (ya * a + 4.0 * ym * m + yb * b),
        h * (ya * a * a + 4.0 * ym * m * m + yb * b * b),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_holds_ends() {
        let t = Table::new(vec![0.0, 1.0, 3.0], vec![0.0, 2.0, 6.0]).unwrap();
        assert_eq!(t.eval(0.5), 1.0);
        assert_eq!(t.eval(2.0), 4.0);
        assert_eq!(t.eval(-1.0), 0.0);
        assert_eq!(t.eval(5.0), 6.0);
        assert!(Table::new(vec![0.0, 0.0], vec![1.0, 2.0]).is_none());
        assert!(Table::new(vec![0.0], vec![1.0, 2.0]).is_none());
    }

    #[test]
    fn moments_are_exact() {
        // y = x on [0, 3]: int x = 4.5, int x^2 = 9, int x^3 = 20.25
        let t = Table::new(vec![0.0, 1.0, 3.0], vec![0.0, 1.0, 3.0]).unwrap();
        let m = t.moments(0.0, 3.0);
        assert!(
            (m[0] - 4.5).abs() < 1e-12
                && (m[1] - 9.0).abs() < 1e-12
                && (m[2] - 20.25).abs() < 1e-12
        );
        let m = t.moments(0.5, 2.0); // int_{0.5}^{2} x dx = 1.875
        assert!((m[0] - 1.875).abs() < 1e-12);
    }
}
