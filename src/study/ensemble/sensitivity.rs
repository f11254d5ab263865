//! Which dispersed parameter drives an output: for each output of a dispersed batch (the
//! peak bending moment, the dynamic amplification, the smallest margin of safety, the
//! flexible-loop gain margin, the peak gimbal angle), every parameter's Spearman rank
//! correlation rho with it over the flights, and its partial rank correlation (PRCC, the
//! other parameters held), ranked by |PRCC|.
//!
//! The ranking is by PRCC because a few dozen samples correlate the parameters with each
//! other by chance (|rho| of 0.3 between two independent draws is common at n = 40), and a
//! weak parameter then borrows the rho of a strong one, even with the wrong sign; PRCC
//! removes the others' share first. rho is printed beside it: the share of the output's
//! spread a parameter explains alone.
//!
//! An inert parameter's correlation with c other parameters held has t = r sqrt((n - 2 - c)
//! / (1 - r^2)) about standard normal, so |r| below 1.96 / sqrt(n - 2 - c + 1.96^2) cannot
//! be told from no dependence at 95 % ([`SensitivityStats::noise_level_95`] for rho, c = 0;
//! [`SensitivityStats::partial_noise_level_95`] for PRCC, c = parameters - 1). In a `cross`
//! batch the flights of one sample share its values, and n counts the samples.

use super::{FlightPeaks, FlightRow};
use crate::study::dispersion::{partial_rank_correlation, rank_correlation};
use serde::Serialize;
use std::fmt::Write as _;

/// An output of the sensitivity tables.
struct Output {
    key: &'static str,
    label: &'static str,
    value: fn(&FlightPeaks) -> Option<f64>,
}

/// The outputs, in the order of the tables.
const OUTPUTS: [Output; 5] = [
    Output {
        key: "peak_bending_moment_n_m",
        label: "peak bending moment at the station (magnitude)",
        value: |p| Some(p.peak_bending_moment_n_m.abs()),
    },
    Output {
        key: "dynamic_amplification_factor",
        label: "dynamic amplification |M_flex| / |M_static-elastic|",
        value: |p| p.dynamic_amplification_factor,
    },
    Output {
        key: "minimum_margin_of_safety",
        label: "smallest margin of safety",
        value: |p| p.minimum_margin_of_safety,
    },
    Output {
        key: "flexible_loop_gain_margin_db",
        label: "flexible-loop gain margin (dB)",
        value: |p| p.flexible_loop_gain_margin_db,
    },
    Output {
        key: "peak_gimbal_rad",
        label: "peak gimbal angle (magnitude)",
        value: |p| Some(p.peak_gimbal_rad.abs()),
    },
];

/// One parameter's dependence with an output.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParameterCorrelation {
    /// The parameter's key.
    pub parameter: String,
    /// Spearman's rank correlation rho.
    pub rank_correlation: f64,
    /// The partial rank correlation (PRCC), the other parameters held.
    pub partial_rank_correlation: f64,
}

/// The ranking of the parameters for one output.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OutputSensitivity {
    /// The output's key (SI, as in `batch.csv`).
    pub output: &'static str,
    /// In words.
    pub label: &'static str,
    /// The flights with a value.
    pub flights: usize,
    /// The parameters, the largest |PRCC| first.
    pub ranking: Vec<ParameterCorrelation>,
    /// The flights' values (SI), for the scatter plots.
    #[serde(skip)]
    pub values: Vec<f64>,
    /// The parameters' values of the same flights (one column per parameter).
    #[serde(skip)]
    pub columns: Vec<Vec<f64>>,
}

/// The sensitivity of a dispersed batch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SensitivityStats {
    /// The method, in words.
    pub method: &'static str,
    /// The dispersed parameters, in the file's order.
    pub parameters: Vec<String>,
    /// The distinct samples among the flights counted.
    pub samples: usize,
    /// An inert parameter's |rho| stays below it 95 % of the time.
    pub noise_level_95: f64,
    /// An inert parameter's |PRCC| stays below it 95 % of the time.
    pub partial_noise_level_95: f64,
    /// One entry per output that has values.
    pub outputs: Vec<OutputSensitivity>,
}

/// The method of [`SensitivityStats`], in words.
pub const METHOD: &str = "Spearman rank correlation rho (ties at their mean rank) and partial rank correlation PRCC (ranks regressed by least squares on the other parameters' ranks), ranked by |PRCC|";

/// The |r| below which a correlation of `n` pairs with `held` variables held cannot be told
/// from none at 95 %.
pub fn noise_level(n: usize, held: usize) -> f64 {
    let z = 1.96f64;
    let dof = n as f64 - 2.0 - held as f64;
    if dof <= 0.0 {
        1.0
    } else {
        z / (dof + z * z).sqrt()
    }
}

/// The sensitivity of the rows `rows` (the successful load cases of a batch) to the
/// parameters `keys`; None when the rows carry no dispersed values or there are fewer than
/// three samples.
pub fn sensitivity(rows: &[&FlightRow], keys: &[String]) -> Option<SensitivityStats> {
    if keys.is_empty() {
        return None;
    }
    let used: Vec<(&FlightRow, &FlightPeaks)> = rows
        .iter()
        .filter(|r| r.parameters.len() == keys.len())
        .filter_map(|r| r.result.as_ref().ok().map(|p| (*r, p)))
        .collect();
    let mut samples: Vec<u64> = used.iter().filter_map(|(r, _)| r.sample).collect();
    samples.sort_unstable();
    samples.dedup();
    if samples.len() < 3 {
        return None;
    }
    let outputs = OUTPUTS
        .iter()
        .filter_map(|o| {
            let with: Vec<(&FlightRow, f64)> = used
                .iter()
                .filter_map(|(r, p)| (o.value)(p).map(|v| (*r, v)))
                .collect();
            if with.len() < 3 {
                return None;
            }
            let values: Vec<f64> = with.iter().map(|x| x.1).collect();
            let columns: Vec<Vec<f64>> = (0..keys.len())
                .map(|k| with.iter().map(|x| x.0.parameters[k]).collect())
                .collect();
            let mut ranking: Vec<ParameterCorrelation> = (0..keys.len())
                .map(|k| ParameterCorrelation {
                    parameter: keys[k].clone(),
                    rank_correlation: rank_correlation(&columns[k], &values),
                    partial_rank_correlation: partial_rank_correlation(&columns, &values, k),
                })
                .collect();
            ranking.sort_by(|a, b| {
                b.partial_rank_correlation
                    .abs()
                    .total_cmp(&a.partial_rank_correlation.abs())
                    .then_with(|| {
                        b.rank_correlation
                            .abs()
                            .total_cmp(&a.rank_correlation.abs())
                    })
                    .then_with(|| a.parameter.cmp(&b.parameter))
            });
            Some(OutputSensitivity {
                output: o.key,
                label: o.label,
                flights: with.len(),
                ranking,
                values,
                columns,
            })
        })
        .collect();
    Some(SensitivityStats {
        method: METHOD,
        parameters: keys.to_vec(),
        samples: samples.len(),
        noise_level_95: noise_level(samples.len(), 0),
        partial_noise_level_95: noise_level(samples.len(), keys.len() - 1),
        outputs,
    })
}

/// The sensitivity section of `stats.txt`.
pub fn format_sensitivity(s: &SensitivityStats) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "\nsensitivity to the dispersed vehicle ({} samples): PRCC, the partial rank correlation of each parameter with each output with the other parameters held, and rho, its rank correlation alone; below |PRCC| {:.3} and |rho| {:.3} a dependence cannot be told from none at 95 %",
        s.samples, s.partial_noise_level_95, s.noise_level_95
    );
    let width = s
        .parameters
        .iter()
        .map(|k| k.len())
        .max()
        .unwrap_or(9)
        .max(9);
    for out in &s.outputs {
        let _ = writeln!(o, "  {} ({} flights):", out.label, out.flights);
        let _ = writeln!(
            o,
            "    {:>4}  {:<width$}  {:>7}  {:>7}",
            "rank", "parameter", "PRCC", "rho"
        );
        for (i, p) in out.ranking.iter().enumerate() {
            let _ = writeln!(
                o,
                "    {:>4}  {:<width$}  {:>+7.3}  {:>+7.3}{}",
                i + 1,
                p.parameter,
                p.partial_rank_correlation,
                p.rank_correlation,
                if p.partial_rank_correlation.abs() < s.partial_noise_level_95 {
                    "  (within the noise)"
                } else {
                    ""
                }
            );
        }
    }
    o
}
