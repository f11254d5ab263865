//! The batch confidence statistics (`lvwind::study::ensemble::confidence`) against
//! scipy.stats, an oracle nobody here wrote: the Clopper-Pearson bounds against
//! `beta.ppf`, the ranks of the order statistics that bound a p-quantile against a scan of
//! `binom.cdf`, and the binomial distribution function against `binom.cdf`, all from one
//! Python process.

use lvwind::study::ensemble::confidence::{
    binomial_cdf, clopper_pearson, quantile_upper_bound_rank,
};

/// scipy's answers for the cases: per interval case (k, n, level) its (lower, upper), per
/// rank case (n, p, level) the smallest r in 1..=n with binom.cdf(r - 1, n, p) >= level
/// (None when there is none), per cdf case (k, n, p) binom.cdf(k, n, p).
#[derive(serde::Deserialize)]
struct Scipy {
    intervals: Vec<(f64, f64)>,
    ranks: Vec<Option<usize>>,
    cdfs: Vec<f64>,
}

const SCRIPT: &str = r#"
import sys, json
import numpy as np
from scipy.stats import beta, binom
cases = json.loads(sys.stdin.read())
intervals = []
for k, n, level in cases["intervals"]:
    a = (1.0 - level) / 2.0
    lo = 0.0 if k == 0 else float(beta.ppf(a, k, n - k + 1))
    hi = 1.0 if k == n else float(beta.ppf(1.0 - a, k + 1, n - k))
    intervals.append([lo, hi])
ranks = []
for n, p, level in cases["ranks"]:
    r = np.arange(1, n + 1)
    ok = np.nonzero(binom.cdf(r - 1, n, p) >= level)[0]
    ranks.append(int(r[ok[0]]) if len(ok) else None)
cdfs = [float(binom.cdf(k, n, p)) for k, n, p in cases["cdfs"]]
print(json.dumps({"intervals": intervals, "ranks": ranks, "cdfs": cdfs}))
"#;

/// Runs [`SCRIPT`] with `python` on the cases (JSON on its standard input).
fn scipy_answers(python: &str, cases: &serde_json::Value) -> Scipy {
    serde_json::from_value(crate::common::python_json(python, SCRIPT, cases))
        .expect("scipy's answers read")
}

#[test]
fn confidence_bounds_and_ranks_equal_scipy_stats() {
    let Some(python) = crate::common::python_with("scipy.stats, numpy", "confidence") else {
        return;
    };
    // interval cases: events k of n trials, at 90 and 95 %, k = 0 and k = n among them
    let mut intervals: Vec<(usize, usize, f64)> = Vec::new();
    for n in [1usize, 7, 50, 1000, 20_000] {
        let mut ks = vec![0, 1, 2, n / 10, n / 3, n / 2, n - n / 50, n - 1, n];
        ks.retain(|&k| k <= n);
        ks.sort_unstable();
        ks.dedup();
        for k in ks {
            for level in [0.90, 0.95] {
                intervals.push((k, n, level));
            }
        }
    }
    // p-quantile cases at 90 % (and the 3-sigma point at 95 %)
    let mut ranks: Vec<(usize, f64, f64)> = Vec::new();
    for n in [10usize, 100, 1000, 1705, 2000, 5000] {
        for p in [0.9, 0.99, 0.99865] {
            ranks.push((n, p, 0.90));
        }
        ranks.push((n, 0.99865, 0.95));
    }
    // the distribution function: both tails, small and large n (to a million)
    let cdfs: Vec<(usize, usize, f64)> = vec![
        (0, 1, 0.3),
        (3, 7, 0.4),
        (25, 50, 0.5),
        (10, 1000, 0.01),
        (3, 1000, 0.01),
        (980, 1000, 0.99),
        (10_000, 20_000, 0.5),
        (19_990, 20_000, 0.99865),
        (1702, 1705, 0.99865),
        (1704, 1705, 0.99865),
        (299_000, 1_000_000, 0.3),
        (300_500, 1_000_000, 0.3),
        (999_000, 1_000_000, 0.999),
    ];
    let cases = serde_json::json!({
        "intervals": intervals,
        "ranks": ranks,
        "cdfs": cdfs,
    });
    let scipy = scipy_answers(&python, &cases);
    assert_eq!(scipy.intervals.len(), intervals.len());
    assert_eq!(scipy.ranks.len(), ranks.len());
    assert_eq!(scipy.cdfs.len(), cdfs.len());

    let mut worst_bound = (0.0f64, String::new());
    for (&(k, n, level), &(lo0, hi0)) in intervals.iter().zip(&scipy.intervals) {
        let (lo, hi) = clopper_pearson(k, n, level);
        for (what, ours, theirs) in [("lower", lo, lo0), ("upper", hi, hi0)] {
            let d = (ours - theirs).abs();
            assert!(
                d <= 1e-9,
                "k = {k}, n = {n}, level {level}: {what} bound {ours} against scipy's {theirs}"
            );
            if d >= worst_bound.0 {
                worst_bound = (d, format!("{what} k = {k} n = {n} level {level}"));
            }
        }
    }
    for (&(n, p, level), &r0) in ranks.iter().zip(&scipy.ranks) {
        let r = quantile_upper_bound_rank(n, p, level);
        assert_eq!(r, r0, "n = {n}, p = {p}, level {level}");
    }
    let mut worst_cdf = (0.0f64, String::new());
    for (&(k, n, p), &c0) in cdfs.iter().zip(&scipy.cdfs) {
        let c = binomial_cdf(k, n, p);
        let d = (c - c0).abs();
        assert!(
            d <= 1e-10,
            "P(X <= {k}; n = {n}, p = {p}) = {c} against scipy's {c0}"
        );
        if d >= worst_cdf.0 {
            worst_cdf = (d, format!("k = {k} n = {n} p = {p}"));
        }
    }
    eprintln!(
        "confidence vs scipy.stats: {} interval bounds, worst |diff| {:.2e} ({}); {} ranks all equal; {} cdf points, worst |diff| {:.2e} ({})",
        2 * intervals.len(),
        worst_bound.0,
        worst_bound.1,
        ranks.len(),
        cdfs.len(),
        worst_cdf.0,
        worst_cdf.1
    );
}
