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
