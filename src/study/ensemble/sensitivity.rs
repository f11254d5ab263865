//! Which dispersed parameter drives an output: for each output of a dispersed batch (the
//! peak bending moment, the peak resultant moment of a batch flown in both planes, the
//! dynamic amplification, the smallest margin of safety, the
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
const OUTPUTS: [Output; 6] = [
    Output {
        key: "peak_bending_moment_n_m",
        label: "peak bending moment at the station (magnitude)",
        value: |p| Some(p.peak_bending_moment_n_m.abs()),
    },
    // flown in both planes only (None otherwise, and then not in the tables)
    Output {
        key: "peak_resultant_moment_n_m",
        label: "peak resultant moment at the station",
        value: |p| p.two_plane.map(|t| t.peak_resultant_moment_n_m.abs()),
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

/// How many parameters of each output `stats.rrd` draws: the strongest by |PRCC|.
pub const SCATTERS_PER_OUTPUT: usize = 3;

/// The printed unit of output `key` and the factor from SI.
fn output_unit(key: &str, units: crate::units::UnitSystem) -> (String, f64) {
    use crate::units::Quantity;
    match key {
        "peak_bending_moment_n_m" | "peak_resultant_moment_n_m" => (
            units.label(Quantity::Moment).into(),
            units.factor(Quantity::Moment),
        ),
        "peak_gimbal_rad" => ("deg".into(), 180.0 / std::f64::consts::PI),
        "flexible_loop_gain_margin_db" => ("dB".into(), 1.0),
        _ => (String::new(), 1.0),
    }
}

/// `x` with four significant digits.
fn sig4(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let d = (3 - x.abs().log10().floor() as i32).max(0) as usize;
    format!("{x:.d$}")
}

/// The entity under which the scatter of `output` against `parameter` is drawn.
pub fn scatter_entity(output: &str, parameter: &str) -> String {
    format!("batch/sensitivity/{output}/{}", parameter.replace('.', "_"))
}

/// The width and height of a scatter's frame, in the 2-D view's units.
const FRAME: (f32, f32) = (100.0, 60.0);

/// Logs the scatter plots of `s` into `rec`: for each output, its
/// [`SCATTERS_PER_OUTPUT`] strongest parameters, each under [`scatter_entity`] as the
/// flights' points in a frame (the parameter's range across, the output's up, in `units`)
/// with the ranges written at the frame's edges.
pub fn log_scatters(
    rec: &rerun::RecordingStream,
    s: &SensitivityStats,
    units: crate::units::UnitSystem,
) -> Result<(), rerun::RecordingStreamError> {
    use rerun::{Color, LineStrips2D, Points2D, Radius};
    let grey = Color::from_rgb(150, 150, 150);
    for out in &s.outputs {
        let (unit, f) = output_unit(out.output, units);
        let ys: Vec<f64> = out.values.iter().map(|v| v * f).collect();
        let (ylo, yhi) = range(&ys);
        for p in out.ranking.iter().take(SCATTERS_PER_OUTPUT) {
            let k = s
                .parameters
                .iter()
                .position(|q| q == &p.parameter)
                .expect("a ranked parameter is a parameter");
            let xs = &out.columns[k];
            let (xlo, xhi) = range(xs);
            let base = scatter_entity(out.output, &p.parameter);
            // the 2-D view's y axis points down: the output's up is -y
            let at = |x: f64, y: f64| {
                (
                    (FRAME.0 as f64 * (x - xlo) / (xhi - xlo)) as f32,
                    -(FRAME.1 as f64 * (y - ylo) / (yhi - ylo)) as f32,
                )
            };
            let points: Vec<(f32, f32)> = xs.iter().zip(&ys).map(|(x, y)| at(*x, *y)).collect();
            rec.log_static(
                format!("{base}/points"),
                &Points2D::new(points)
                    .with_colors([Color::from_rgb(70, 130, 220)])
                    .with_radii([Radius::new_ui_points(3.0)]),
            )?;
            let (w, h) = FRAME;
            rec.log_static(
                format!("{base}/frame"),
                &LineStrips2D::new([vec![[0.0, 0.0], [w, 0.0], [w, -h], [0.0, -h], [0.0, 0.0]]])
                    .with_colors([grey])
                    .with_radii([Radius::new_ui_points(0.75)]),
            )?;
            let unit = if unit.is_empty() {
                String::new()
            } else {
                format!(" {unit}")
            };
            rec.log_static(
                format!("{base}/labels"),
                &Points2D::new([(0.0, 6.0), (w, 6.0), (-2.0, 0.0), (-2.0, -h)])
                    .with_colors([grey])
                    .with_radii([Radius::new_ui_points(0.5)])
                    .with_labels([
                        sig4(xlo),
                        sig4(xhi),
                        format!("{}{unit}", sig4(ylo)),
                        format!("{}{unit}", sig4(yhi)),
                    ]),
            )?;
        }
    }
    Ok(())
}

/// The smallest and largest of `v`, widened to a unit span around a constant.
fn range(v: &[f64]) -> (f64, f64) {
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.5, lo + 0.5)
    }
}

/// The views of the scatter plots of `s`: one tab per output, each its strongest
/// parameters side by side, titled with the parameter's key, its PRCC and rho (the frame's
/// edges carry the ranges: the parameter's across, the output's up).
pub fn scatter_views(s: &SensitivityStats) -> rerun::blueprint::Tabs {
    use rerun::blueprint::{Horizontal, Spatial2DView};
    rerun::blueprint::Tabs::new(s.outputs.iter().map(|out| {
        Horizontal::new(out.ranking.iter().take(SCATTERS_PER_OUTPUT).map(|p| {
            Spatial2DView::new(format!(
                "{}: PRCC {:+.3}, rho {:+.3}",
                p.parameter, p.partial_rank_correlation, p.rank_correlation
            ))
            .with_origin(scatter_entity(out.output, &p.parameter))
            .into()
        }))
        .with_name(format!("what drives the {}", out.label))
        .into()
    }))
}
