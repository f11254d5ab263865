//! Vehicle dispersions: a file naming vehicle keys (the keys `--set` takes, array elements
//! by index) each with a distribution, validated against the vehicle it disperses, and the
//! dispersed vehicles drawn from it deterministically by seed and sample index; and the
//! rank correlations that say which parameter drives an output.
//!
//! The file (TOML, every value in the unit of the key it disperses):
//!
//! ```toml
//! [[parameter]]
//! key = "structure.damping_ratio.0"   # mode 1's damping ratio
//! distribution = "normal"             # mean: the vehicle's own value unless `mean` is given
//! sigma = 0.003
//! truncate_sigma = 3.0                # optional, default 3: samples beyond are drawn again
//!
//! [[parameter]]
//! key = "control.attitude_sensor_station_m"
//! distribution = "uniform"
//! low = 18.0
//! high = 23.0
//!
//! [[parameter]]
//! key = "structure.elements"
//! distribution = "discrete"
//! values = [60, 80]                    # each equally likely
//!
//! [[parameter]]
//! key = "structure.bending_stiffness_n_m2"   # the whole table
//! scale = true                        # the draw multiplies the key's own value(s)
//! distribution = "normal"             # mean 1 unless `mean` is given
//! sigma = 0.05
//! ```
//!
//! Sample j of seed S draws every parameter, in the file's order, from the ChaCha8 stream j
//! of the key (S, "dispersn"): the same values on every machine, for any thread count and
//! any sharding, and never the streams of `lvwind synth` with the same seed. Each
//! distribution's extremes (mean +- truncate_sigma sigma, the uniform bounds, every discrete
//! value) are checked when the file is read by preparing the vehicle there, so that a bound
//! outside a key's range is refused by name before any flight.

use crate::vehicle::Vehicle;
use crate::{Error, Result};
use serde::Deserialize;

/// The dispersions file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct DispersionFileDef {
    #[serde(rename = "parameter")]
    parameters: Vec<ParameterDef>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct ParameterDef {
    key: String,
    distribution: String,
    #[serde(default)]
    mean: Option<f64>,
    #[serde(default)]
    sigma: Option<f64>,
    #[serde(default)]
    truncate_sigma: Option<f64>,
    #[serde(default)]
    low: Option<f64>,
    #[serde(default)]
    high: Option<f64>,
    #[serde(default)]
    values: Option<Vec<f64>>,
    #[serde(default)]
    scale: bool,
}

/// The distribution of one parameter.
#[derive(Debug, Clone, PartialEq)]
pub enum Distribution {
    /// Normal with `mean` and `sigma`, truncated at `truncate_sigma` standard deviations
    /// (drawn again beyond).
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation (0: the mean always).
        sigma: f64,
        /// The truncation, in standard deviations.
        truncate_sigma: f64,
    },
    /// Uniform between `low` and `high`.
    Uniform {
        /// Lower bound.
        low: f64,
        /// Upper bound (equal to `low`: that value always).
        high: f64,
    },
    /// One of `values`, each equally likely.
    Discrete {
        /// The values.
        values: Vec<f64>,
    },
}

impl Distribution {
    /// The values at the ends of the distribution (checked against the vehicle).
    fn extremes(&self) -> Vec<f64> {
        match self {
            Distribution::Normal {
                mean,
                sigma,
                truncate_sigma,
            } => vec![mean - truncate_sigma * sigma, mean + truncate_sigma * sigma],
            Distribution::Uniform { low, high } => vec![*low, *high],
            Distribution::Discrete { values } => values.clone(),
        }
    }

    /// One draw from `rng`.
    fn draw(&self, rng: &mut crate::wind::synth::Stream) -> f64 {
        match self {
            Distribution::Normal {
                mean,
                sigma,
                truncate_sigma,
            } => {
                if *sigma == 0.0 {
                    return *mean;
                }
                loop {
                    let z = rng.normal();
                    if z.abs() <= *truncate_sigma {
                        return mean + sigma * z;
                    }
                }
            }
            Distribution::Uniform { low, high } => {
                let u = rng.uniform();
                if low == high {
                    *low
                } else {
                    low + (high - low) * u
                }
            }
            Distribution::Discrete { values } => {
                let u = rng.uniform();
                values[((u * values.len() as f64) as usize).min(values.len() - 1)]
            }
        }
    }
}

/// One dispersed parameter: its key and its distribution.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// The vehicle key, as `--set` takes it.
    pub key: String,
    /// Whether the key holds an integer (its draws are rounded to one).
    pub integer: bool,
    /// Whether the draw is a factor on the key's own value (`scale = true`: every element
    /// of an array, the stiffness table, a coefficient table, scaled together) rather than
    /// the value itself.
    pub scale: bool,
    /// The key's own value in the vehicle definition (each element of an array).
    own: Vec<f64>,
    /// Whether the key holds an array.
    array: bool,
    /// The distribution.
    pub distribution: Distribution,
}

/// A validated dispersions file for one vehicle definition.
#[derive(Debug, Clone)]
pub struct Dispersions {
    /// The file, as named.
    pub file: String,
    /// The parameters, in the file's order.
    pub parameters: Vec<Parameter>,
    /// The vehicle definition they disperse (TOML text) and its name in messages.
    vehicle_text: String,
    vehicle_file: String,
}

/// An example dispersions file for the shipped booster: mode 1's damping ratio (normal,
/// sigma 0.003 about its 0.01), the attitude sensor's station (uniform, 18 to 23 m) and the
/// beam's element count (60 or 80).
pub const EXAMPLE: &str = r#"
[[parameter]]
key = "structure.damping_ratio.0"
distribution = "normal"
sigma = 0.003

[[parameter]]
key = "control.attitude_sensor_station_m"
distribution = "uniform"
low = 18.0
high = 23.0

[[parameter]]
key = "structure.elements"
distribution = "discrete"
values = [60, 80]
"#;

/// The keys (their last part) that hold a count: their draws are whole numbers, and only a
/// discrete distribution disperses them.
const INTEGER_KEYS: [&str; 2] = ["modes", "elements"];

/// The key bytes of the dispersions' family of random streams.
const STREAM_TAG: [u8; 8] = *b"dispersn";

/// The value of `key` in the vehicle definition `root` (a number; with `scale`, a number
/// or an array of numbers), or why not.
fn value_of(
    root: &mut toml::Table,
    key: &str,
    scale: bool,
) -> std::result::Result<toml::Value, String> {
    let slot = super::compare::definition_slot(root, key)
        .ok_or("the vehicle definition has no such key")?;
    let number = |v: &toml::Value| matches!(v, toml::Value::Float(_) | toml::Value::Integer(_));
    match slot {
        v if number(v) => Ok(v.clone()),
        toml::Value::Array(a) if scale && !a.is_empty() && a.iter().all(number) => Ok(slot.clone()),
        toml::Value::Array(_) if !scale => Err(
            "the key holds an array: give one element (KEY.0) or scale the whole table with \
             `scale = true`"
                .into(),
        ),
        v => Err(format!(
            "the key holds a {}, not a number: it cannot be dispersed",
            v.type_str()
        )),
    }
}

/// The numbers of a TOML number or array of numbers.
fn numbers_of(v: &toml::Value) -> Vec<f64> {
    let one = |v: &toml::Value| v.as_float().or(v.as_integer().map(|i| i as f64));
    match v {
        toml::Value::Array(a) => a.iter().filter_map(one).collect(),
        v => one(v).into_iter().collect(),
    }
}

/// The 1-based line of the `n`-th (0-based) `[[parameter]]` of `text`.
fn parameter_line(text: &str, n: usize) -> usize {
    text.lines()
        .enumerate()
        .filter(|(_, l)| l.trim_start().starts_with("[[parameter]]"))
        .nth(n)
        .map_or(1, |(i, _)| i + 1)
}

impl Dispersions {
    /// Reads the dispersions `text` (file `file`) for the vehicle definition `vehicle_text`
    /// (named `vehicle_file`): every key must exist in the vehicle and hold a number, every
    /// distribution be well formed, and the vehicle valid at each distribution's extremes.
    /// An error names the file, the line of the parameter, its key and the problem.
    pub fn parse(
        text: &str,
        file: &str,
        vehicle_text: &str,
        vehicle_file: &str,
    ) -> Result<Dispersions> {
        let def: DispersionFileDef = toml::from_str(text).map_err(|e| {
            let line = crate::io::toml_error_line(text, &e).unwrap_or(1);
            Error::Input(format!("{file}:{line}: {}", e.message().replace('\n', " ")))
        })?;
        let most = crate::io::MAX_DISPERSED_PARAMETERS;
        if def.parameters.len() > most {
            return Err(Error::Input(format!(
                "{file}: {} parameters: at most {most}",
                def.parameters.len()
            )));
        }
        if def.parameters.is_empty() {
            return Err(Error::Input(format!(
                "{file}: no [[parameter]]: nothing to disperse"
            )));
        }
        let mut root: toml::Table = vehicle_text.parse().map_err(|e: toml::de::Error| {
            Error::Input(format!("{vehicle_file}: {}", e.message()))
        })?;
        let mut parameters = Vec::new();
        for (n, p) in def.parameters.iter().enumerate() {
            let line = parameter_line(text, n);
            let bad =
                |m: String| Error::Input(format!("{file}:{line}: parameter '{}': {m}", p.key));
            if parameters.iter().any(|q: &Parameter| q.key == p.key) {
                return Err(bad("given twice".into()));
            }
            let slot = value_of(&mut root, &p.key, p.scale)
                .map_err(|m| bad(format!("{m} ({vehicle_file})")))?;
            let own_values = numbers_of(&slot);
            // the counts (modes, elements) are integers; any other number written without a
            // decimal point (q_alpha_pa_rad = 7555) is a real number, made a float here
            let count = INTEGER_KEYS
                .iter()
                .any(|k| p.key.rsplit('.').next() == Some(k));
            if count && p.scale {
                return Err(bad(format!(
                    "the key holds an integer: it cannot be scaled ({vehicle_file})"
                )));
            }
            let integer = count;
            if !count {
                if let Some(v) = super::compare::definition_slot(&mut root, &p.key) {
                    let float = |v: &mut toml::Value| {
                        if let toml::Value::Integer(i) = *v {
                            *v = toml::Value::Float(i as f64);
                        }
                    };
                    match v {
                        toml::Value::Array(a) => a.iter_mut().for_each(float),
                        v => float(v),
                    }
                }
            }
            // the mean of a scale factor is 1: the vehicle's own values
            let own = if p.scale { 1.0 } else { own_values[0] };
            let need = |v: Option<f64>, what: &str| {
                v.filter(|x| x.is_finite()).ok_or_else(|| {
                    bad(format!(
                        "a {} distribution needs a finite {what}",
                        p.distribution
                    ))
                })
            };
            let extra = |names: &[(&str, bool)]| -> Result<()> {
                for (name, given) in names {
                    if *given {
                        return Err(bad(format!(
                            "'{name}' does not belong to a {} distribution",
                            p.distribution
                        )));
                    }
                }
                Ok(())
            };
            let distribution = match p.distribution.as_str() {
                "normal" => {
                    extra(&[
                        ("low", p.low.is_some()),
                        ("high", p.high.is_some()),
                        ("values", p.values.is_some()),
                    ])?;
                    let sigma = need(p.sigma, "sigma")?;
                    let truncate_sigma = p.truncate_sigma.unwrap_or(3.0);
                    if sigma < 0.0 {
                        return Err(bad(format!("sigma {sigma} must not be negative")));
                    }
                    if !(truncate_sigma.is_finite() && truncate_sigma >= 0.5) {
                        return Err(bad(format!(
                            "truncate_sigma {truncate_sigma} must be at least 0.5"
                        )));
                    }
                    Distribution::Normal {
                        mean: p.mean.unwrap_or(own),
                        sigma,
                        truncate_sigma,
                    }
                }
                "uniform" => {
                    extra(&[
                        ("mean", p.mean.is_some()),
                        ("sigma", p.sigma.is_some()),
                        ("truncate_sigma", p.truncate_sigma.is_some()),
                        ("values", p.values.is_some()),
                    ])?;
                    let (low, high) = (need(p.low, "low")?, need(p.high, "high")?);
                    if high < low {
                        return Err(bad(format!("high {high} is below low {low}")));
                    }
                    Distribution::Uniform { low, high }
                }
                "discrete" => {
                    extra(&[
                        ("mean", p.mean.is_some()),
                        ("sigma", p.sigma.is_some()),
                        ("truncate_sigma", p.truncate_sigma.is_some()),
                        ("low", p.low.is_some()),
                        ("high", p.high.is_some()),
                    ])?;
                    let values = p.values.clone().unwrap_or_default();
                    if values.is_empty() || values.iter().any(|v| !v.is_finite()) {
                        return Err(bad(
                            "a discrete distribution needs a list of finite values".into()
                        ));
                    }
                    if integer && values.iter().any(|v| v.fract() != 0.0) {
                        return Err(bad(
                            "the key holds an integer: every value must be a whole number".into(),
                        ));
                    }
                    Distribution::Discrete { values }
                }
                other => {
                    return Err(bad(format!(
                        "distribution '{other}': must be 'normal', 'uniform' or 'discrete'"
                    )))
                }
            };
            if integer && !matches!(distribution, Distribution::Discrete { .. }) {
                return Err(bad(
                    "the key holds an integer: give it a discrete distribution".into(),
                ));
            }
            parameters.push(Parameter {
                key: p.key.clone(),
                integer,
                scale: p.scale,
                own: own_values,
                array: matches!(slot, toml::Value::Array(_)),
                distribution,
            });
        }
        let d = Dispersions {
            file: file.to_string(),
            parameters,
            // with the dispersed real numbers written as floats
            vehicle_text: toml::to_string(&root)
                .map_err(|e| Error::Input(format!("{vehicle_file}: {e}")))?,
            vehicle_file: vehicle_file.to_string(),
        };
        // each extreme, one parameter at a time: the vehicle must be valid there
        for (n, p) in d.parameters.iter().enumerate() {
            for x in p.distribution.extremes() {
                if let Err(e) = d.vehicle_with(&[(p.key.clone(), p.value_text(x))]) {
                    let line = parameter_line(text, n);
                    return Err(Error::Input(format!(
                        "{file}:{line}: parameter '{}': at {x} the vehicle is not valid: {}",
                        p.key,
                        crate::io::one_line(&e.to_string())
                    )));
                }
            }
        }
        Ok(d)
    }

    /// The values of sample `index` of `seed`, one per parameter in the file's order.
    pub fn sample(&self, seed: u64, index: u64) -> Vec<f64> {
        let mut rng = crate::wind::synth::Stream::tagged(seed, STREAM_TAG, index);
        self.parameters
            .iter()
            .map(|p| {
                let x = p.distribution.draw(&mut rng);
                if p.integer {
                    x.round()
                } else {
                    x
                }
            })
            .collect()
    }

    /// The vehicle with `overrides` (key, TOML value) applied to its definition.
    fn vehicle_with(&self, overrides: &[(String, String)]) -> Result<Vehicle> {
        let text = super::apply_overrides(&self.vehicle_text, &self.vehicle_file, overrides)?;
        Vehicle::from_toml(&text, &self.vehicle_file).map_err(|e| Error::Input(e.to_string()))
    }

    /// The vehicle with the parameter values `values` (one per parameter, as
    /// [`Dispersions::sample`] gives them), prepared for flight.
    pub fn vehicle(&self, values: &[f64]) -> Result<Vehicle> {
        let overrides: Vec<(String, String)> = (self.parameters.iter().zip(values))
            .map(|(p, v)| (p.key.clone(), p.value_text(*v)))
            .collect();
        self.vehicle_with(&overrides)
    }
}

impl Parameter {
    /// `v` as the TOML value of this parameter's key (an integer for an integer key; a float
    /// written exactly, so that it reads back to the same bits; for a scale, the key's own
    /// values times `v`, an array if the key holds one).
    fn value_text(&self, v: f64) -> String {
        // Debug writes the shortest text that reads back exactly, with a '.' or an 'e'
        if self.scale {
            let scaled: Vec<String> = self.own.iter().map(|x| format!("{:?}", x * v)).collect();
            return if self.own.len() == 1 && !self.array {
                scaled[0].clone()
            } else {
                format!("[{}]", scaled.join(", "))
            };
        }
        if self.integer {
            format!("{}", v.round() as i64)
        } else {
            format!("{v:?}")
        }
    }

    /// The distribution in words, as `batch.json` records it: "normal(mean 0.01, sigma
    /// 0.003, truncated at 3 sigma)", "uniform(18 to 23)", "discrete(60, 80)"; a scale
    /// ends with " x own value".
    pub fn describe(&self) -> String {
        let d = match &self.distribution {
            Distribution::Normal {
                mean,
                sigma,
                truncate_sigma,
            } => format!("normal(mean {mean}, sigma {sigma}, truncated at {truncate_sigma} sigma)"),
            Distribution::Uniform { low, high } => format!("uniform({low} to {high})"),
            Distribution::Discrete { values } => format!(
                "discrete({})",
                values
                    .iter()
                    .map(|v| v.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        };
        if self.scale {
            format!("{d} x own value")
        } else {
            d
        }
    }
}

/// The ranks of `x` (1 to n; ties get the mean of their ranks).
fn ranks(x: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..x.len()).collect();
    idx.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let mut r = vec![0.0; x.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && x[idx[j + 1]] == x[idx[i]] {
            j += 1;
        }
        let mean = (i + j) as f64 / 2.0 + 1.0;
        for k in i..=j {
            r[idx[k]] = mean;
        }
        i = j + 1;
    }
    r
}

/// Spearman's rank correlation of `x` and `y` (the Pearson correlation of their ranks, ties
/// at their mean rank); 0 when either is constant or there are fewer than two pairs.
pub fn rank_correlation(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len().min(y.len());
    if n < 2 {
        return 0.0;
    }
    let (rx, ry) = (ranks(&x[..n]), ranks(&y[..n]));
    let m = (n as f64 + 1.0) / 2.0;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let (a, b) = (rx[i] - m, ry[i] - m);
        sxy += a * b;
        sxx += a * a;
        syy += b * b;
    }
    if sxx == 0.0 || syy == 0.0 {
        0.0
    } else {
        sxy / (sxx * syy).sqrt()
    }
}

/// The partial rank correlation of parameter `p` of `columns` with `output` (PRCC): the
/// Pearson correlation of the residuals of the ranks of `columns[p]` and of `output`, each
/// regressed by least squares (with a constant) on the ranks of the other parameters; the
/// dependence on `p` with the others held. 0 when a residual vanishes or there are too few
/// rows (at most the number of parameters + 1).
pub fn partial_rank_correlation(columns: &[Vec<f64>], output: &[f64], p: usize) -> f64 {
    use nalgebra::{DMatrix, DVector};
    let n = output.len();
    let k = columns.len();
    if n <= k + 1 || columns.iter().any(|c| c.len() != n) {
        return 0.0;
    }
    let others: Vec<Vec<f64>> = (0..k)
        .filter(|&q| q != p)
        .map(|q| ranks(&columns[q]))
        .collect();
    let x = DMatrix::from_fn(n, others.len() + 1, |i, j| {
        if j == 0 {
            1.0
        } else {
            others[j - 1][i]
        }
    });
    let residual = |y: Vec<f64>| -> Option<DVector<f64>> {
        let y = DVector::from_vec(y);
        let beta = x.clone().svd(true, true).solve(&y, 1e-12).ok()?;
        Some(&y - &x * beta)
    };
    let (Some(a), Some(b)) = (residual(ranks(&columns[p])), residual(ranks(output))) else {
        return 0.0;
    };
    let (saa, sbb) = (a.dot(&a), b.dot(&b));
    // a residual at the rounding level of the ranks: that variable is fixed by the others
    let scale = (n * n) as f64;
    if saa <= 1e-20 * scale * scale || sbb <= 1e-20 * scale * scale {
        return 0.0;
    }
    a.dot(&b) / (saa * sbb).sqrt()
}

/// The parameters ranked by the magnitude of their rank correlation with `output`:
/// (parameter index, correlation), the strongest first. `columns[p]` holds parameter p's
/// values, one per flight, in `output`'s order.
pub fn rank_parameters(columns: &[Vec<f64>], output: &[f64]) -> Vec<(usize, f64)> {
    let mut r: Vec<(usize, f64)> = columns
        .iter()
        .enumerate()
        .map(|(p, c)| (p, rank_correlation(c, output)))
        .collect();
    r.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()).then(a.0.cmp(&b.0)));
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::DEFAULT_BOOSTER_TOML as BOOSTER;

    fn parse(text: &str) -> Result<Dispersions> {
        Dispersions::parse(text, "d.toml", BOOSTER, "assets/booster.toml")
    }

    const THREE: &str = EXAMPLE;

    #[test]
    fn samples_are_deterministic_by_seed_and_index_and_within_their_bounds() {
        let d = parse(THREE).unwrap();
        assert_eq!(d.sample(7, 3), d.sample(7, 3));
        assert_ne!(d.sample(7, 3), d.sample(7, 4));
        assert_ne!(d.sample(7, 3), d.sample(8, 3));
        for j in 0..500 {
            let v = d.sample(1, j);
            assert!((v[0] - 0.01).abs() <= 3.0 * 0.003 + 1e-15, "{v:?}");
            assert!((18.0..=23.0).contains(&v[1]));
            assert!(v[2] == 60.0 || v[2] == 80.0);
        }
        // the mean and spread of the normal draws (5,000 of them: 3 standard errors)
        let xs: Vec<f64> = (0..5000).map(|j| d.sample(2, j)[0]).collect();
        let mean = xs.iter().sum::<f64>() / 5000.0;
        assert!((mean - 0.01).abs() < 3.0 * 0.003 / 5000f64.sqrt(), "{mean}");
    }

    #[test]
    fn the_parameters_of_a_sample_are_drawn_independently() {
        // sample j's draws come one after the other from its stream: their rank
        // correlations over 5,000 samples are within 4 standard errors (4/sqrt(4999)) of 0
        let d = parse(&format!(
            "{THREE}\n[[parameter]]\nkey = \"structure.bending_stiffness_n_m2\"\nscale = true\ndistribution = \"normal\"\nsigma = 0.05\n"
        ))
        .unwrap();
        let n = 5000;
        let cols: Vec<Vec<f64>> = {
            let s: Vec<Vec<f64>> = (0..n).map(|j| d.sample(3, j)).collect();
            (0..4).map(|k| s.iter().map(|v| v[k]).collect()).collect()
        };
        for a in 0..4 {
            for b in a + 1..4 {
                let r = rank_correlation(&cols[a], &cols[b]);
                assert!(r.abs() < 4.0 / ((n - 1) as f64).sqrt(), "{a} {b}: {r}");
            }
        }
    }

    #[test]
    fn a_zero_width_dispersion_reproduces_the_vehicle_exactly() {
        let d = parse(
            "[[parameter]]\nkey = \"structure.damping_ratio.1\"\ndistribution = \"normal\"\nsigma = 0.0\n\n[[parameter]]\nkey = \"propulsion.sea_level_thrust_n\"\ndistribution = \"uniform\"\nlow = 1.8812e6\nhigh = 1.8812e6\n",
        )
        .unwrap();
        let v = d.vehicle(&d.sample(5, 0)).unwrap();
        let base = Vehicle::default_booster();
        assert_eq!(v.modal_damping, base.modal_damping);
        assert_eq!(
            v.propulsion.sea_level_thrust_n,
            base.propulsion.sea_level_thrust_n
        );
        assert_eq!(v.snapshots.len(), base.snapshots.len());
        for (a, b) in v.snapshots.iter().zip(&base.snapshots) {
            assert_eq!(a.frequency_rad_s, b.frequency_rad_s);
            assert_eq!(a.mass.mass_kg, b.mass.mass_kg);
        }
    }

    #[test]
    fn bad_files_are_refused_by_line_and_key() {
        let e = |t: &str| parse(t).unwrap_err().to_string();
        let m = e(
            "[[parameter]]\nkey = \"structure.no_such\"\ndistribution = \"normal\"\nsigma = 1.0\n",
        );
        assert!(
            m.contains("d.toml:1") && m.contains("structure.no_such") && m.contains("no such key"),
            "{m}"
        );
        let m = e("[[parameter]]\nkey = \"name\"\ndistribution = \"normal\"\nsigma = 1.0\n");
        assert!(m.contains("string, not a number"), "{m}");
        let m = e("[[parameter]]\nkey = \"structure.damping_ratio.0\"\ndistribution = \"gauss\"\nsigma = 1.0\n");
        assert!(m.contains("'gauss'"), "{m}");
        // a bound outside the key's range: damping ratio below zero at mean - 3 sigma
        let m = e("\n\n[[parameter]]\nkey = \"structure.damping_ratio.0\"\ndistribution = \"normal\"\nsigma = 0.01\n");
        assert!(
            m.contains("d.toml:3")
                && m.contains("at -0.01999")
                && m.contains("outside the allowed range"),
            "{m}"
        );
        let m = e("[[parameter]]\nkey = \"structure.modes\"\ndistribution = \"uniform\"\nlow = 2\nhigh = 3\n");
        assert!(m.contains("discrete"), "{m}");
        let m = e("[[parameter]]\nkey = \"structure.damping_ratio.0\"\ndistribution = \"uniform\"\nlow = 0.02\nhigh = 0.01\n");
        assert!(m.contains("below low"), "{m}");
        let m = e("[[parameter]]\nkey = \"structure.damping_ratio.0\"\ndistribution = \"normal\"\nsigma = 0.001\nlow = 0.0\n");
        assert!(m.contains("'low' does not belong"), "{m}");
        let m = e("[[parameter]]\nkey = \"structure.damping_ratio.0\"\ndistribution = \"normal\"\nsigma = 0.001\nwidth = 2\n");
        assert!(m.contains("d.toml:5") && m.contains("width"), "{m}");
    }

    #[test]
    fn rank_correlation_against_hand_values() {
        // y a monotone function of x: +1; reversed: -1
        let x = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert!((rank_correlation(&x, &[1.0, 4.0, 9.0, 16.0, 25.0]) - 1.0).abs() < 1e-15);
        assert!((rank_correlation(&x, &[5.0, 4.0, 3.0, 2.0, 1.0]) + 1.0).abs() < 1e-15);
        // scipy.stats.spearmanr([1, 2, 3, 4, 5], [2, 1, 4, 3, 5]) = 0.8
        assert!((rank_correlation(&x, &[2.0, 1.0, 4.0, 3.0, 5.0]) - 0.8).abs() < 1e-15);
        // with ties: spearmanr([1, 2, 2, 3], [1, 3, 2, 4]) = 0.9486832980505138
        let r = rank_correlation(&[1.0, 2.0, 2.0, 3.0], &[1.0, 3.0, 2.0, 4.0]);
        assert!((r - 0.948_683_298_050_513_8).abs() < 1e-15, "{r}");
        assert_eq!(rank_correlation(&x, &[1.0; 5]), 0.0);
    }
}
