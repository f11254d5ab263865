//! Exact (distribution-free) confidence statements about a batch's results: how sure a
//! batch of n flights makes us of a rate of events and of a high percentile of a peak load.
//!
//! * [`binomial_cdf`]: P(X <= k) for X ~ Binomial(n, p), the number of events (failed
//!   flights, exceedances of a limit) in n independent flights that each has probability
//!   p of one.
//! * [`clopper_pearson`]: the two-sided Clopper-Pearson ("exact") confidence interval on
//!   the probability of an event seen in k of n flights.
//! * [`quantile_upper_bound_rank`] and [`samples_needed`]: which order statistic of the n
//!   peaks of a batch bounds the p-quantile of the peak from above at a given confidence,
//!   and how many flights it takes for the largest peak to do so. For a continuous peak
//!   distribution the number B of the n peaks below the p-quantile x_p is Binomial(n, p),
//!   and the r-th smallest peak X_(r) exceeds x_p exactly when B <= r - 1: the confidence
//!   that X_(r) bounds x_p is `binomial_cdf(r - 1, n, p)`, and for the largest peak
//!   (r = n) it is 1 - p^n. This is the "p % of the cases at 90 % confidence" of NASA
//!   TP-2010-216447 with [`THREE_SIGMA_PROBABILITY`] and [`CONFIDENCE_LEVEL`].
//!
//! The binomial probabilities are the point probabilities of Loader's saddle-point
//! expansion ("Fast and Accurate Computation of Binomial Probabilities", 2000; the method of
//! R's `dbinom`), each accurate to a few units in the last place, summed over the smaller
//! tail by the ratio of successive terms (re-anchored every 32 terms) until the rest of the
//! tail is below the rounding of the sum. The interval bounds and the ranks are found by
//! bisection on that function, to the resolution of an `f64`.

/// The probability of the one-sided 3-sigma point of a normal distribution,
/// Phi(3) = 0.99865 to five digits: the 99.865th percentile of a peak load is its "3-sigma"
/// value.
pub const THREE_SIGMA_PROBABILITY: f64 = 0.99865;

/// The confidence level of a statistical load statement, 90 %: "p % of the cases at 90 %
/// confidence", as in NASA TP-2010-216447.
pub const CONFIDENCE_LEVEL: f64 = 0.90;

/// Terms of a tail summed by the ratio recurrence before the term is computed afresh from
/// Loader's expansion, which bounds the rounding the recurrence accumulates (a few units in
/// the last place per step) to about 1e-14 relative.
const REANCHOR_TERMS: usize = 32;

/// The error of Stirling's formula, ln(n!) - ln(sqrt(2 pi n) (n / e)^n), for n = 0..=15
/// (to the nearest `f64`; the value for n = 0, where the formula has no value, is never
/// used).
const STIRLING_ERROR_SMALL: [f64; 16] = [
    0.0,
    0.08106146679532726,
    0.0413406959554093,
    0.02767792568499834,
    0.020790672103765093,
    0.016644691189821193,
    0.013876128823070748,
    0.01189670994589177,
    0.010411265261972096,
    0.009255462182712733,
    0.00833056343336287,
    0.007573675487951841,
    0.00694284010720953,
    0.006408994188004207,
    0.0059513701127588475,
    0.005554733551962801,
];

/// The error of Stirling's formula, ln(n!) - ln(sqrt(2 pi n) (n / e)^n), for n >= 1: the
/// table below 16, its asymptotic series (five terms, the sixth below 1e-16 of it) above.
fn stirling_error(n: f64) -> f64 {
    if n < 16.0 {
        return STIRLING_ERROR_SMALL[n as usize];
    }
    const S0: f64 = 1.0 / 12.0;
    const S1: f64 = 1.0 / 360.0;
    const S2: f64 = 1.0 / 1260.0;
    const S3: f64 = 1.0 / 1680.0;
    const S4: f64 = 1.0 / 1188.0;
    let nn = n * n;
    (S0 - (S1 - (S2 - (S3 - S4 / nn) / nn) / nn) / nn) / n
}

/// The deviance term x ln(x / m) + m - x (x >= 0, m = m_hi + m_lo > 0, m_lo a correction
/// below the rounding of m_hi), without the cancellation of that form when x is near m (a
/// series in (x - m) / (x + m) there). The correction matters: with n = 1e6 trials the
/// rounding of n p alone would move the probability of a point 500 events from the mean by
/// 3e-14.
fn deviance(x: f64, m_hi: f64, m_lo: f64) -> f64 {
    let m = m_hi + m_lo;
    if (x - m).abs() < 0.1 * (x + m) {
        // x - m_hi is exact here (the two within a factor of 2 of each other)
        let d = (x - m_hi) - m_lo;
        let mut v = d / (x + m);
        let mut s = d * v;
        if s.abs() < f64::MIN_POSITIVE {
            return s;
        }
        let mut ej = 2.0 * x * v;
        v *= v;
        for j in 1..1000 {
            ej *= v;
            let s1 = s + ej / (2 * j + 1) as f64;
            if s1 == s {
                return s1;
            }
            s = s1;
        }
    }
    x * (x / m_hi).ln() - x * (m_lo / m_hi).ln_1p() + (m_hi - x) + m_lo
}

/// a b as the sum of its rounded value and the rounding error (exact, by a fused
/// multiply-add).
fn two_product(a: f64, b: f64) -> (f64, f64) {
    let hi = a * b;
    (hi, a.mul_add(b, -hi))
}

/// a + b as the sum of its rounded value and the rounding error (exact, Knuth's two-sum).
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// P(X = x) for X ~ Binomial(n, p), 0 < p < 1, x <= n, by Loader's saddle-point expansion,
/// with the means n p and n (1 - p) carried to twice the precision of an `f64`: accurate to
/// a few units in the last place over the whole range.
fn binomial_pmf(x: usize, n: usize, p: f64) -> f64 {
    let (xf, nf) = (x as f64, n as f64);
    if x == 0 {
        return (nf * (-p).ln_1p()).exp();
    }
    if x == n {
        return (nf * p.ln()).exp();
    }
    // n p = np_hi + np_lo and n (1 - p) = n - n p = nq_hi + nq_lo, to about 1e-32 relative
    let (np_hi, np_lo) = two_product(nf, p);
    let (nq_hi, e) = two_sum(nf, -np_hi);
    let nq_lo = e - np_lo;
    let lc = stirling_error(nf)
        - stirling_error(xf)
        - stirling_error(nf - xf)
        - deviance(xf, np_hi, np_lo)
        - deviance(nf - xf, nq_hi, nq_lo);
    let lf = (2.0 * std::f64::consts::PI).ln() + xf.ln() + (-xf / nf).ln_1p();
    (lc - 0.5 * lf).exp()
}

/// The sum of P(X = j) for j from `start` on, stepping by `ratio(j)` = P(X = next) /
/// P(X = j) until `done(j)` (the end of the support); the terms must decrease (the tail
/// away from the mode), so that the rest of the tail after a term t with ratio r is below
/// t r / (1 - r), and the sum stops when that is below the rounding of the sum.
fn tail_sum(
    start: usize,
    next: impl Fn(usize) -> usize,
    ratio: impl Fn(usize) -> f64,
    done: impl Fn(usize) -> bool,
    pmf: impl Fn(usize) -> f64,
) -> f64 {
    let tolerance = 0.25 * f64::EPSILON;
    let mut j = start;
    let mut term = pmf(j);
    // compensated (Kahan) summation: the terms are positive and fall, the sum dominates
    let (mut sum, mut carry) = (term, 0.0f64);
    let mut steps = 0;
    while !done(j) && term > 0.0 {
        let r = ratio(j);
        j = next(j);
        steps += 1;
        term = if steps % REANCHOR_TERMS == 0 {
            pmf(j)
        } else {
            term * r
        };
        let y = term - carry;
        let t = sum + y;
        carry = (t - sum) - y;
        sum = t;
        // the ratios fall further away from the mode: the rest is below term r / (1 - r)
        let r = ratio(j);
        if term * r <= (1.0 - r) * sum * tolerance {
            break;
        }
    }
    sum - carry
}

/// (P(X <= k), P(X > k)) for X ~ Binomial(n, p): the smaller tail summed, the other its
/// complement, so that each is accurate to about 1e-15 absolute and the summed one to
/// about 1e-14 relative.
fn binomial_tails(k: usize, n: usize, p: f64) -> (f64, f64) {
    assert!(
        (0.0..=1.0).contains(&p),
        "binomial probability p = {p} is not in [0, 1]"
    );
    if k >= n || p == 0.0 {
        return (1.0, 0.0);
    }
    if p == 1.0 {
        return (0.0, 1.0);
    }
    let q = 1.0 - p;
    let nf = n as f64;
    let pmf = |j: usize| binomial_pmf(j, n, p);
    if (k as f64) < nf * p {
        // below the mean: P(X = j - 1) / P(X = j) = j q / ((n - j + 1) p) < 1 for j <= k
        let lower = tail_sum(
            k,
            |j| j - 1,
            |j| (j as f64 * q) / ((nf - j as f64 + 1.0) * p),
            |j| j == 0,
            pmf,
        )
        .min(1.0);
        (lower, 1.0 - lower)
    } else {
        // at or above the mean: P(X = j + 1) / P(X = j) = (n - j) p / ((j + 1) q) < 1 for j > k
        let upper = tail_sum(
            k + 1,
            |j| j + 1,
            |j| ((nf - j as f64) * p) / ((j as f64 + 1.0) * q),
            |j| j == n,
            pmf,
        )
        .min(1.0);
        (1.0 - upper, upper)
    }
}

/// P(X <= k) for X ~ Binomial(n, p): the probability of at most k events in n independent
/// trials (flights) that each has probability p of one.
///
/// Exact at p = 0 (1) and p = 1 (1 when k >= n, else 0), 1 for k >= n; otherwise accurate
/// to about 1e-15 absolute (and about 1e-14 relative in the lower tail, below the mean
/// n p) for n up to 1e6 and beyond, with a cost that grows as sqrt(n).
///
/// # Panics
///
/// When p is not in [0, 1] (or is NaN).
pub fn binomial_cdf(k: usize, n: usize, p: f64) -> f64 {
    binomial_tails(k, n, p).0
}

/// The root in [0, 1] of a function of p that changes sign there, by bisection on [0, 1]
/// to adjacent `f64`s: `below(p)` is true when the root is above p.
fn bisect(below: impl Fn(f64) -> bool) -> f64 {
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    loop {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            return mid;
        }
        if below(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
}

/// The two-sided Clopper-Pearson ("exact") confidence interval (lower, upper) on the
/// probability of an event seen in k of n trials (flights), at confidence `level` (e.g.
/// 0.90): with a = (1 - level) / 2,
///
/// * lower = 0 when k = 0, else the p with P(X >= k; p) = a;
/// * upper = 1 when k = n, else the p with P(X <= k; p) = a;
///
/// that is, the a and 1 - a quantiles of Beta(k, n - k + 1) and Beta(k + 1, n - k)
/// (scipy.stats.beta.ppf). Each bound is found by bisection on [`binomial_cdf`] (monotone
/// in p) to adjacent `f64`s, well within 1e-12 absolute. With no trials (n = 0) the
/// interval is (0, 1).
///
/// # Panics
///
/// When k > n, or `level` is not in (0, 1).
pub fn clopper_pearson(k: usize, n: usize, level: f64) -> (f64, f64) {
    assert!(k <= n, "{k} events in {n} trials");
    assert!(
        level > 0.0 && level < 1.0,
        "confidence level {level} is not in (0, 1)"
    );
    let a = 0.5 * (1.0 - level);
    let lower = if k == 0 {
        0.0
    } else {
        // P(X >= k; p) = P(X > k - 1; p) rises with p
        bisect(|p| binomial_tails(k - 1, n, p).1 < a)
    };
    let upper = if k == n {
        1.0
    } else {
        // P(X <= k; p) falls with p
        bisect(|p| binomial_tails(k, n, p).0 > a)
    };
    (lower, upper)
}

/// The 1-based rank r of the smallest order statistic X_(r) of n samples (the r-th
/// smallest of n flights' peaks) that bounds the p-quantile of their distribution from
/// above with confidence `level`: the smallest r in 1..=n with
/// `binomial_cdf(r - 1, n, p) >= level`. None when even the largest sample (r = n, whose
/// confidence is 1 - p^n) does not: the batch is too small ([`samples_needed`]).
///
/// # Panics
///
/// When p is not in [0, 1], or `level` is not in (0, 1).
pub fn quantile_upper_bound_rank(n: usize, p: f64, level: f64) -> Option<usize> {
    assert!(
        level > 0.0 && level < 1.0,
        "confidence level {level} is not in (0, 1)"
    );
    let confident = |r: usize| binomial_cdf(r - 1, n, p) >= level;
    if n == 0 || !confident(n) {
        return None;
    }
    // the confidence rises with r: the smallest r in lo..=hi that is confident
    let (mut lo, mut hi) = (1, n);
    while lo < hi {
        let mid = lo + (hi - lo) / 2;
        if confident(mid) {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    Some(lo)
}

/// The fewest samples (flights) for which [`quantile_upper_bound_rank`] is Some: the
/// smallest n with 1 - p^n >= `level`, the batch whose largest peak bounds the p-quantile
/// with that confidence (1,705 flights for the 3-sigma point, p = 0.99865, at 90 %).
///
/// # Panics
///
/// When p is not in [0, 1) (no batch bounds the 1-quantile), or `level` is not in (0, 1).
pub fn samples_needed(p: f64, level: f64) -> usize {
    assert!(
        (0.0..1.0).contains(&p),
        "quantile probability p = {p} is not in [0, 1)"
    );
    assert!(
        level > 0.0 && level < 1.0,
        "confidence level {level} is not in (0, 1)"
    );
    // the same test as quantile_upper_bound_rank's for its largest sample
    let enough = |n: usize| binomial_cdf(n - 1, n, p) >= level;
    // ln(1 - level) / ln(p), then the integers either side checked
    let estimate = ((1.0 - level).ln() / p.ln()).ceil();
    let mut n = if estimate.is_finite() && estimate >= 1.0 {
        estimate as usize
    } else {
        1
    };
    while n > 1 && enough(n - 1) {
        n -= 1;
    }
    while !enough(n) {
        n += 1;
    }
    n
}

#[cfg(test)]
mod tests {
    use super::*;

    /// |a - b| <= tol max(|b|, tiny): a relative comparison that stays sensible at 0.
    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs().max(1e-300)
    }

    #[test]
    fn the_stirling_table_continues_into_the_series_and_matches_its_definition() {
        let ln_2pi = (2.0 * std::f64::consts::PI).ln();
        let mut ln_factorial = 0.0f64;
        for n in 1..=15usize {
            ln_factorial += (n as f64).ln();
            let direct =
                ln_factorial - (n as f64 + 0.5) * (n as f64).ln() + n as f64 - 0.5 * ln_2pi;
            assert!(
                (STIRLING_ERROR_SMALL[n] - direct).abs() < 1e-14,
                "n = {n}: table {} against {direct}",
                STIRLING_ERROR_SMALL[n]
            );
        }
        // ln(16!) - ln(15!) = ln 16: the series at 16 against the table at 15
        let at16 =
            STIRLING_ERROR_SMALL[15] + 16f64.ln() - 16.5 * 16f64.ln() + 15.5 * 15f64.ln() + 1.0;
        assert!((stirling_error(16.0) - at16).abs() < 5e-14);
    }

    #[test]
    fn binomial_cdf_is_exact_at_the_ends_of_p_and_k() {
        for n in [0, 1, 5, 1000] {
            for k in [0, 1, 3, n, n + 2] {
                assert_eq!(binomial_cdf(k, n, 0.0), 1.0);
                assert_eq!(binomial_cdf(k, n, 1.0), if k >= n { 1.0 } else { 0.0 });
            }
            assert_eq!(binomial_cdf(n, n, 0.37), 1.0);
        }
    }

    #[test]
    fn binomial_cdf_sums_the_point_probabilities_to_one_at_k_equal_n() {
        // n = 3, p = 0.3 by hand: 0.343, 0.343 + 0.441, 1 - 0.027, 1
        let hand = [0.343, 0.784, 0.973, 1.0];
        for (k, h) in hand.iter().enumerate() {
            assert!(close(binomial_cdf(k, 3, 0.3), *h, 1e-15), "k = {k}");
        }
        // the last point probability is p^n: P(X <= n - 1) + p^n = 1 = P(X <= n)
        for (n, p) in [
            (7, 0.2),
            (50, 0.5),
            (1000, 0.9),
            (1705, 0.99865),
            (20_000, 0.999),
        ] {
            let below_n = binomial_cdf(n - 1, n, p);
            let p_n = (n as f64 * p.ln()).exp();
            assert!(
                (below_n + p_n - 1.0).abs() < 1e-15,
                "n = {n}, p = {p}: {below_n} + {p_n}"
            );
            assert_eq!(binomial_cdf(n, n, p), 1.0);
            // and the increments of the cdf are the point probabilities by the recurrence
            let mut pmf = (1.0 - p).powi(n as i32);
            let mut sum = pmf;
            for k in 0..n.min(60) {
                assert!(close(binomial_cdf(k, n, p), sum, 1e-12), "n = {n}, k = {k}");
                pmf *= (n - k) as f64 * p / ((k + 1) as f64 * (1.0 - p));
                sum += pmf;
            }
        }
    }

    #[test]
    fn binomial_cdf_holds_at_a_million_trials() {
        // p = 1/2, n = 2m: P(X <= m) = (1 + C(2m, m) / 4^m) / 2, with
        // C(2m, m) / 4^m = (1 - 1/(8m) + 1/(128 m^2) + 5/(1024 m^3)) / sqrt(pi m)
        let m = 500_000.0f64;
        let central = (1.0 - 1.0 / (8.0 * m) + 1.0 / (128.0 * m * m) + 5.0 / (1024.0 * m * m * m))
            / (std::f64::consts::PI * m).sqrt();
        let got = binomial_cdf(500_000, 1_000_000, 0.5);
        assert!((got - 0.5 * (1.0 + central)).abs() < 1e-15, "{got}");
        // symmetry: P(X <= k; n, p) = P(X >= n - k; n, 1 - p) = 1 - P(X <= n - k - 1; n, 1 - p),
        // with p and 1 - p both exact (an inexact 1 - p moves the cdf by n P(X = k) dp)
        let n = 1_000_000;
        for k in [373_500, 374_700, 375_000, 375_400, 376_800] {
            let a = binomial_cdf(k, n, 0.375);
            let b = 1.0 - binomial_cdf(n - k - 1, n, 0.625);
            assert!((a - b).abs() < 1e-15, "k = {k}: {a} against {b}");
        }
        // above the mean, p = 0.3 (the f64 nearest it): the point probabilities summed from
        // j = 0 by their ratio in 45-digit decimal arithmetic give 0.862616972030637262...
        let c = binomial_cdf(300_500, n, 0.3);
        assert!((c - 0.862_616_972_030_637_3).abs() < 1e-15, "{c}");
        // the lower tail keeps its relative accuracy: P(X = 0) = q^n
        let q_n = (1e6 * (-1e-5f64).ln_1p()).exp();
        assert!(close(binomial_cdf(0, n, 1e-5), q_n, 1e-13));
    }

    #[test]
    fn no_events_give_the_upper_bound_one_minus_a_to_the_one_over_n() {
        for level in [0.9, 0.95, 0.99] {
            let a: f64 = 0.5 * (1.0 - level);
            for n in [1usize, 2, 7, 50, 1000, 20_000, 1_000_000] {
                let (lo, hi) = clopper_pearson(0, n, level);
                assert_eq!(lo, 0.0);
                // 1 - a^(1/n) without the cancellation
                let expected = -(a.ln() / n as f64).exp_m1();
                assert!(
                    close(hi, expected, 1e-12),
                    "n = {n}, level {level}: {hi} against {expected}"
                );
            }
        }
    }

    #[test]
    fn all_events_give_the_lower_bound_a_to_the_one_over_n() {
        for level in [0.9, 0.95, 0.99] {
            let a: f64 = 0.5 * (1.0 - level);
            for n in [1usize, 2, 7, 50, 1000, 20_000, 1_000_000] {
                let (lo, hi) = clopper_pearson(n, n, level);
                assert_eq!(hi, 1.0);
                let expected = a.powf(1.0 / n as f64);
                assert!(
                    (lo - expected).abs() < 1e-15,
                    "n = {n}, level {level}: {lo} against {expected}"
                );
            }
        }
    }

    #[test]
    fn the_interval_is_symmetric_in_events_and_non_events_and_covers_k_over_n() {
        assert_eq!(clopper_pearson(0, 0, 0.9), (0.0, 1.0));
        for n in [1usize, 7, 50, 1000] {
            for k in [0, 1, n / 3, n / 2, n] {
                let (lo, hi) = clopper_pearson(k, n, 0.9);
                let (lo2, hi2) = clopper_pearson(n - k, n, 0.9);
                assert!((lo - (1.0 - hi2)).abs() < 1e-15 && (hi - (1.0 - lo2)).abs() < 1e-15);
                let f = k as f64 / n as f64;
                assert!(
                    lo <= f && f <= hi && lo < hi,
                    "k = {k}, n = {n}: {lo}, {hi}"
                );
            }
        }
    }

    #[test]
    fn the_three_sigma_point_at_ninety_percent_takes_1705_flights() {
        let (p, level) = (THREE_SIGMA_PROBABILITY, CONFIDENCE_LEVEL);
        assert_eq!(samples_needed(p, level), 1705);
        assert_eq!(quantile_upper_bound_rank(1704, p, level), None);
        assert_eq!(quantile_upper_bound_rank(1705, p, level), Some(1705));
        assert_eq!(quantile_upper_bound_rank(0, p, level), None);
        // the median at 50 %: P(X <= r - 1) >= 1/2 for X ~ Binomial(n, 1/2)
        assert_eq!(quantile_upper_bound_rank(1, 0.5, 0.5), Some(1));
        assert_eq!(quantile_upper_bound_rank(3, 0.5, 0.5), Some(2));
        // the smallest confident rank: the one below it is not confident
        for (n, p) in [(2000, p), (5000, p), (100, 0.9), (1000, 0.99)] {
            let r = quantile_upper_bound_rank(n, p, level).unwrap();
            assert!(binomial_cdf(r - 1, n, p) >= level && binomial_cdf(r - 2, n, p) < level);
        }
        // samples_needed against 1 - p^n >= level either side
        for (p, level) in [
            (0.9, 0.9),
            (0.99, 0.95),
            (0.5, 0.75),
            (0.0, 0.9),
            (0.999, 0.99),
        ] {
            let n = samples_needed(p, level);
            assert!(
                1.0 - p.powi(n as i32) >= level,
                "p = {p}, level {level}: {n}"
            );
            assert!(n == 1 || 1.0 - p.powi(n as i32 - 1) < level);
            assert!(quantile_upper_bound_rank(n, p, level).is_some());
            assert!(n == 1 || quantile_upper_bound_rank(n - 1, p, level).is_none());
        }
    }
}
