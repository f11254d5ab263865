//! The sensitivity measures of dispersed batches (`lvwind::study::rank_correlation`,
//! `partial_rank_correlation`) against scipy and numpy on the same data: Spearman's rho
//! against `scipy.stats.spearmanr`, and the partial rank correlation against the
//! correlation of the residuals of `scipy.stats.rankdata` ranks regressed on the other
//! ranks (and a constant) with `numpy.linalg.lstsq`.

use lvwind::study::{partial_rank_correlation, rank_correlation};

const SCRIPT: &str = r#"
import sys, json
import numpy as np
from scipy.stats import spearmanr, rankdata
d = json.loads(sys.stdin.read())
cols = [np.array(c) for c in d["columns"]]
y = np.array(d["output"])
rho = [float(spearmanr(c, y).statistic) for c in cols]
prcc = []
for p in range(len(cols)):
    others = [rankdata(cols[q]) for q in range(len(cols)) if q != p]
    X = np.column_stack([np.ones(len(y))] + others)
    def resid(v):
        beta = np.linalg.lstsq(X, v, rcond=None)[0]
        return v - X @ beta
    a, b = resid(rankdata(cols[p])), resid(rankdata(y))
    prcc.append(float(a @ b / np.sqrt((a @ a) * (b @ b))))
print(json.dumps({"rho": rho, "prcc": prcc}))
"#;

/// A deterministic pseudo-random number in [0, 1) (a 64-bit LCG, Knuth's MMIX constants).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn rank_correlations_equal_scipy_and_numpy() {
    let Some(python) = crate::common::python_with("scipy.stats, numpy", "sensitivity") else {
        return;
    };
    let mut r = Lcg(2026);
    let n = 60;
    // four parameters: a strong monotone driver, a weak one, an inert one, and a discrete
    // one with many ties; the output a nonlinear function of them and some noise
    let x1: Vec<f64> = (0..n).map(|_| r.next()).collect();
    let x2: Vec<f64> = (0..n).map(|_| 10.0 + 5.0 * r.next()).collect();
    let x3: Vec<f64> = (0..n).map(|_| r.next()).collect();
    let x4: Vec<f64> = (0..n).map(|_| (r.next() * 3.0).floor()).collect();
    let y: Vec<f64> = (0..n)
        .map(|i| (3.0 * x1[i]).exp() + 0.4 * x2[i] + 0.5 * x4[i] + r.next())
        .collect();
    let columns = vec![x1, x2, x3, x4];
    let data = serde_json::json!({ "columns": columns, "output": y });
    let v = crate::common::python_json(&python, SCRIPT, &data);
    for p in 0..columns.len() {
        let rho = rank_correlation(&columns[p], &y);
        let prcc = partial_rank_correlation(&columns, &y, p);
        let (want_rho, want_prcc) = (
            v["rho"][p].as_f64().unwrap(),
            v["prcc"][p].as_f64().unwrap(),
        );
        assert!(
            (rho - want_rho).abs() < 1e-12,
            "rho {p}: {rho} vs {want_rho}"
        );
        assert!(
            (prcc - want_prcc).abs() < 1e-10,
            "PRCC {p}: {prcc} vs {want_prcc}"
        );
    }
    // and the planted order: the strong driver first, the inert one last
    let prcc: Vec<f64> = (0..4)
        .map(|p| partial_rank_correlation(&columns, &y, p).abs())
        .collect();
    assert!(prcc[0] > prcc[1] && prcc[1] > prcc[2], "{prcc:?}");
    assert!(prcc[2] < 0.3, "{prcc:?}");
}
