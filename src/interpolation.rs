//! Interpolation: the one linear interpolation of the program ([`lerp`]), and the
//! piecewise-linear tables used for every tabulated input (structure against station,
//! coefficients against Mach number, attitude command against time).

/// (1 - f) a + f b, written a + f (b - a): the interpolation between two values, the one
/// the whole program uses (tables, snapshots, profiles, stations).
#[inline]
pub fn lerp(a: f64, b: f64, f: f64) -> f64 {
    a + f * (b - a)
}

/// A piecewise-linear function y(x) through points with strictly increasing x; constant
/// beyond the ends (the caller validates the range where that matters).
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    x: Vec<f64>,
    y: Vec<f64>,
}

impl Table {
    /// A table through (x[i], y[i]); `None` unless x is strictly increasing, the lengths
    /// agree, there is at least one point and every value is finite.
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Option<Table> {
        let ok = !x.is_empty()
            && x.len() == y.len()
            && x.iter().chain(&y).all(|v| v.is_finite())
            && x.windows(2).all(|w| w[1] > w[0]);
        ok.then_some(Table { x, y })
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
        let n = self.x.len();
        if n == 1 || x <= self.x[0] {
            return self.y[0];
        }
        if x >= self.x[n - 1] {
            return self.y[n - 1];
        }
        let j = self.x.partition_point(|&v| v <= x);
        let (x0, x1, y0, y1) = (self.x[j - 1], self.x[j], self.y[j - 1], self.y[j]);
        lerp(y0, y1, (x - x0) / (x1 - x0))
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
