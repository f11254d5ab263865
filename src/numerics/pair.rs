//! Two f64 lanes side by side: the pitch plane's and the yaw plane's value of one quantity,
//! so that a flight in both planes does each operation on both at once (SSE2's two lanes
//! on x86_64, whose every processor has them; two scalars elsewhere). Each lane's result is
//! the scalar operation's to the bit: the lanes are added and multiplied one by one, in
//! the same order, with no fused multiply-add.

#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
use std::arch::x86_64::{__m128d, _mm_add_pd, _mm_mul_pd, _mm_set1_pd, _mm_set_pd, _mm_sub_pd};

/// The register of the two lanes.
#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
type Lanes = __m128d;
/// The two lanes, where there is no SSE2.
#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
type Lanes = [f64; 2];

/// Two f64 lanes, (lane 0, lane 1).
#[derive(Clone, Copy)]
pub struct Pair(Lanes);

impl std::fmt::Debug for Pair {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let [a, b] = self.lanes();
        f.debug_tuple("Pair").field(&a).field(&b).finish()
    }
}

impl Default for Pair {
    fn default() -> Self {
        Pair::splat(0.0)
    }
}

impl Pair {
    /// (a, b).
    #[inline(always)]
    pub fn new(a: f64, b: f64) -> Pair {
        #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
        // SAFETY: the target has SSE2 (the cfg above).
        return Pair(unsafe { _mm_set_pd(b, a) });
        #[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
        return Pair([a, b]);
    }

    /// (x, x).
    #[inline(always)]
    pub fn splat(x: f64) -> Pair {
        #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
        // SAFETY: the target has SSE2 (the cfg above).
        return Pair(unsafe { _mm_set1_pd(x) });
        #[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
        return Pair([x, x]);
    }

    /// Each entry of `a` and `b` side by side: `(a[i], b[i])` in entry `i`.
    #[inline(always)]
    pub fn zip<const N: usize>(a: &[f64; N], b: &[f64; N]) -> [Pair; N] {
        std::array::from_fn(|i| Pair::new(a[i], b[i]))
    }

    /// [lane 0, lane 1].
    #[inline(always)]
    pub fn lanes(self) -> [f64; 2] {
        #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
        {
            // SAFETY: __m128d and [f64; 2] are both 16 bytes of two f64, lane 0 first.
            unsafe { std::mem::transmute::<__m128d, [f64; 2]>(self.0) }
        }
        #[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
        self.0
    }
}

/// `impl std::ops::$op for Pair`: `$intrinsic` of the two registers (SSE2), or `$symbol` of
/// each lane.
macro_rules! lane_by_lane {
    ($op:ident, $method:ident, $intrinsic:ident, $symbol:tt) => {
        impl std::ops::$op for Pair {
            type Output = Pair;
            #[inline(always)]
            fn $method(self, o: Pair) -> Pair {
                #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
                // SAFETY: the target has SSE2 (the cfg above).
                return Pair(unsafe { $intrinsic(self.0, o.0) });
                #[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
                return Pair([self.0[0] $symbol o.0[0], self.0[1] $symbol o.0[1]]);
            }
        }
    };
}

lane_by_lane!(Add, add, _mm_add_pd, +);
lane_by_lane!(Sub, sub, _mm_sub_pd, -);
lane_by_lane!(Mul, mul, _mm_mul_pd, *);

impl std::ops::AddAssign for Pair {
    #[inline(always)]
    fn add_assign(&mut self, o: Pair) {
        *self = *self + o;
    }
}

/// A value of one plane (f64) or of two side by side ([`Pair`]): what the equations of
/// both planes are written once over, each lane's result the scalar one's to the bit.
pub trait Lane:
    Copy
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<Output = Self>
    + std::ops::AddAssign
{
    /// The value `x` in every lane.
    fn splat(x: f64) -> Self;
    /// Lane `i`'s value (f64: its one lane, 0).
    fn lane(self, i: usize) -> f64;
    /// The value whose lane `i` is `f(i)`.
    fn gather(f: impl Fn(usize) -> f64) -> Self;
}

impl Lane for f64 {
    #[inline(always)]
    fn splat(x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn lane(self, _: usize) -> f64 {
        self
    }
    #[inline(always)]
    fn gather(f: impl Fn(usize) -> f64) -> f64 {
        f(0)
    }
}

impl Lane for Pair {
    #[inline(always)]
    fn splat(x: f64) -> Pair {
        Pair::splat(x)
    }
    #[inline(always)]
    fn lane(self, i: usize) -> f64 {
        self.lanes()[i]
    }
    #[inline(always)]
    fn gather(f: impl Fn(usize) -> f64) -> Pair {
        Pair::new(f(0), f(1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_lane_is_the_scalar_operation_to_the_bit() {
        // values whose products and sums round (and a subnormal, and a negative zero)
        let xs = [
            0.1,
            -0.3,
            1.0 / 3.0,
            7.25e-310,
            -0.0,
            1e300,
            2.0f64.sqrt(),
            -1e-8,
        ];
        for &a in &xs {
            for &b in &xs {
                for &c in &xs {
                    let (p, q) = (Pair::new(a, b), Pair::new(c, a));
                    let bits = |x: [f64; 2]| x.map(f64::to_bits);
                    assert_eq!(bits((p + q).lanes()), bits([a + c, b + a]));
                    assert_eq!(bits((p - q).lanes()), bits([a - c, b - a]));
                    assert_eq!(bits((p * q).lanes()), bits([a * c, b * a]));
                    let mut r = p;
                    r += Pair::splat(c) * q;
                    assert_eq!(bits(r.lanes()), bits([a + c * c, b + c * a]));
                }
            }
        }
    }
}
