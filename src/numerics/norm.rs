//! The length of a two-component vector, for the hot paths.
/// |(a, b)|, the length of a vector of two components of similar, moderate size (a state's
/// pair, an air velocity: nowhere near the overflow that `f64::hypot` guards against), in a
/// fraction of `hypot`'s time: |a| exactly when b is zero (and |b| when a is), so that a
/// vector along one axis has its component's length to the bit; else sqrt(a^2 + b^2),
/// within an ulp of `hypot`, and the same for (b, a).
#[inline(always)]
pub fn norm2(a: f64, b: f64) -> f64 {
    if b == 0.0 {
        a.abs()
    } else if a == 0.0 {
        b.abs()
    } else {
        (a * a + b * b).sqrt()
    }
}

/// [`norm2`] to the bit with both of its branches computed and one kept: no branch, so that
/// a loop of it is a vector loop (the square root is taken where it is not needed).
#[inline(always)]
pub fn norm2_both_branches(a: f64, b: f64) -> f64 {
    let both = (a * a + b * b).sqrt();
    let one = if a == 0.0 { b.abs() } else { both };
    if b == 0.0 {
        a.abs()
    } else {
        one
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_branches_give_norm2_to_the_bit() {
        let values = [
            0.0,
            -0.0,
            1.0,
            -3.5,
            1e-300,
            -2.5e-310,
            7e150,
            f64::NAN,
            f64::INFINITY,
        ];
        for &a in &values {
            for &b in &values {
                let (x, y) = (norm2(a, b), norm2_both_branches(a, b));
                assert!(x.to_bits() == y.to_bits(), "({a}, {b}): {x} against {y}");
            }
        }
    }
}
