//! Statistics of a batch's peak loads: mean, standard deviation, percentiles, maximum,
//! histogram and exceedance of each peak quantity over the flights that succeeded.
//!
//! * Each quantity is the magnitude of the flight's signed peak (the dynamic amplification,
//!   a signed ratio, is taken as it is).
//! * The standard deviation is the sample one (divisor n - 1; 0 for one flight).
//! * The p-th percentile is the linear interpolation between order statistics
//!   x_(1) <= ... <= x_(n) at the rank 1 + (n - 1) p (Hyndman and Fan's type 7, the
//!   default of NumPy and R).
//! * The histogram has `bins` equal bins from the smallest to the largest value (the last
//!   bin includes the largest); the exceedance of a bin is the fraction of the flights whose
//!   value is at least the bin's lower edge, P(X >= x).
//!
//! The statistics are computed from the values sorted in increasing order, so they do not
//! depend on the order of the rows, and the printed text uses fixed formats.

use super::confidence::{self, CONFIDENCE_LEVEL as LEVEL, THREE_SIGMA_PROBABILITY as P3};
use super::{FlightPeaks, FlightRow};
use crate::units::{Quantity, UnitSystem};
use serde::Serialize;
use std::fmt::Write as _;

/// A peak quantity of the statistics.
#[derive(Debug, Clone, Copy)]
pub struct PeakQuantity {
    /// Key (SI, unit in the name), as in `stats.json` and the recording's entity paths.
    pub key: &'static str,
    /// Words, for the printed tables.
    pub label: &'static str,
    kind: Kind,
    value: fn(&FlightPeaks) -> Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Moment,
    QAlpha,
    Angle,
    Fraction,
    Ratio,
}

/// The quantities, in the order of the tables. Those of the flights in both planes (the
/// resultant, the yaw plane, the total angle of both planes and the sideslip:
/// [`super::TwoPlanePeaks`]) have values only in a batch flown with the vector wind, and
/// appear only there; the others are then the pitch plane's.
pub const QUANTITIES: [PeakQuantity; 14] = [
    PeakQuantity {
        key: "peak_bending_moment_n_m",
        label: "peak bending moment at the station",
        kind: Kind::Moment,
        value: |p| Some(p.peak_bending_moment_n_m.abs()),
    },
    PeakQuantity {
        key: "peak_resultant_moment_n_m",
        label: "resultant moment at the station",
        kind: Kind::Moment,
        value: |p| p.two_plane.map(|t| t.peak_resultant_moment_n_m.abs()),
    },
    PeakQuantity {
        key: "resultant_envelope_peak_n_m",
        label: "resultant moment, along the body",
        kind: Kind::Moment,
        value: |p| p.two_plane.map(|t| t.resultant_envelope_peak_n_m.abs()),
    },
    PeakQuantity {
        key: "peak_yaw_bending_moment_n_m",
        label: "yaw bending moment at the station",
        kind: Kind::Moment,
        value: |p| p.two_plane.map(|t| t.peak_yaw_bending_moment_n_m.abs()),
    },
    PeakQuantity {
        key: "load_to_allowable_ratio",
        label: "FS x load / allowable (limiting)",
        kind: Kind::Ratio,
        value: |p| p.minimum_margin_of_safety.map(|m| 1.0 / (1.0 + m)),
    },
    PeakQuantity {
        key: "peak_q_alpha_pa_rad",
        label: "max q-alpha",
        kind: Kind::QAlpha,
        value: |p| Some(p.peak_q_alpha_pa_rad.abs()),
    },
    PeakQuantity {
        key: "peak_q_alpha_total_pa_rad",
        label: "max q-alpha on the total angle",
        kind: Kind::QAlpha,
        value: |p| p.two_plane.map(|t| t.peak_q_alpha_total_pa_rad.abs()),
    },
    PeakQuantity {
        key: "peak_gimbal_rad",
        label: "peak gimbal angle",
        kind: Kind::Angle,
        value: |p| Some(p.peak_gimbal_rad.abs()),
    },
    PeakQuantity {
        key: "peak_alpha_total_rad",
        label: "peak total angle of attack",
        kind: Kind::Angle,
        value: |p| Some(p.peak_alpha_total_rad.abs()),
    },
    PeakQuantity {
        key: "peak_alpha_total_both_planes_rad",
        label: "total angle of attack, both planes",
        kind: Kind::Angle,
        value: |p| {
            p.two_plane
                .map(|t| t.peak_alpha_total_both_planes_rad.abs())
        },
    },
    PeakQuantity {
        key: "peak_sideslip_rad",
        label: "peak sideslip",
        kind: Kind::Angle,
        value: |p| p.two_plane.map(|t| t.peak_sideslip_rad.abs()),
    },
    PeakQuantity {
        key: "elastic_increment_fraction",
        label: "flexible/rigid - 1 (all elastic)",
        kind: Kind::Fraction,
        value: |p| p.elastic_increment_fraction,
    },
    PeakQuantity {
        key: "static_aeroelastic_factor",
        label: "static aeroelastic factor - 1",
        kind: Kind::Fraction,
        value: |p| p.static_aeroelastic_factor.map(|x| x - 1.0),
    },
    PeakQuantity {
        key: "dynamic_amplification_factor",
        label: "dynamic amplification - 1",
        kind: Kind::Fraction,
        value: |p| p.dynamic_amplification_factor.map(|x| x - 1.0),
    },
];

/// The keys of the quantities of the flights in both planes.
pub const TWO_PLANE_KEYS: [&str; 6] = [
    "peak_resultant_moment_n_m",
    "resultant_envelope_peak_n_m",
    "peak_yaw_bending_moment_n_m",
    "peak_q_alpha_total_pa_rad",
    "peak_alpha_total_both_planes_rad",
    "peak_sideslip_rad",
];

impl PeakQuantity {
    /// The printed unit and the factor from SI.
    fn unit(&self, units: UnitSystem) -> (String, f64) {
        match self.kind {
            Kind::Moment => (
                units.label(Quantity::Moment).into(),
                units.factor(Quantity::Moment),
            ),
            Kind::QAlpha => (
                format!("{} deg", units.label(Quantity::Pressure)),
                units.factor(Quantity::Pressure) * 180.0 / std::f64::consts::PI,
            ),
            Kind::Angle => ("deg".into(), 180.0 / std::f64::consts::PI),
            Kind::Fraction => ("%".into(), 100.0),
            Kind::Ratio => ("".into(), 1.0),
        }
    }

    /// Decimals of the printed values.
    fn decimals(&self, units: UnitSystem) -> usize {
        match (self.kind, units) {
            (Kind::Moment, _) | (Kind::QAlpha, UnitSystem::Si) => 0,
            (Kind::QAlpha, UnitSystem::Us) => 1,
            (Kind::Angle, _) => 3,
            (Kind::Fraction, _) => 2,
            (Kind::Ratio, _) => 3,
        }
    }
}

/// One bin of a histogram.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Bin {
    /// Lower edge (SI).
    pub low: f64,
    /// Upper edge (SI).
    pub high: f64,
    /// Flights in the bin.
    pub count: usize,
    /// Fraction of the flights with a value >= `low`.
    pub exceedance_fraction: f64,
}

/// The statistics of one quantity.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct QuantityStats {
    /// Its key.
    pub quantity: &'static str,
    /// Flights with a value.
    pub flights: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub std: f64,
    /// Smallest value.
    pub min: f64,
    /// Median.
    pub p50: f64,
    /// 90th percentile.
    pub p90: f64,
    /// 95th percentile.
    pub p95: f64,
    /// 99th percentile.
    pub p99: f64,
    /// Largest value.
    pub max: f64,
    /// The 99.865th percentile (the one-sided 3-sigma point), type 7.
    pub p99865: f64,
    /// The order statistic that bounds the 99.865th percentile from above with 90 %
    /// confidence ([`super::confidence::quantile_upper_bound_rank`]); None when the batch
    /// is too small for one.
    pub p99865_upper_bound_90: Option<f64>,
    /// Its rank (1-based, increasing order).
    pub p99865_upper_bound_rank: Option<usize>,
    /// Flights needed for the bound to exist (1,705).
    pub flights_needed_for_bound: usize,
    /// The profile of the flight with the largest value (the first of equal ones, in the
    /// batch's order; empty from [`describe`], which sees values only).
    pub max_profile: String,
    /// Histogram and exceedance.
    pub histogram: Vec<Bin>,
}

/// The statistics of a batch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BatchStats {
    /// Flights in the batch.
    pub flights: usize,
    /// Flights that failed (not in the statistics).
    pub failed: usize,
    /// Flights that flew but are not load cases ([`crate::analysis::WarningKind::NotALoadCase`]:
    /// not in the statistics).
    pub not_load_cases: usize,
    /// How the percentiles are defined.
    pub percentile_definition: &'static str,
    /// One entry per quantity that has values.
    pub quantities: Vec<QuantityStats>,
    /// The exceedance of the allowables and the launch availability, when the flights have
    /// margins of safety (the vehicle has allowables).
    pub structural: Option<StructuralStats>,
    /// Which dispersed parameter drives each output, in a batch with `--dispersions`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sensitivity: Option<super::sensitivity::SensitivityStats>,
}

/// A probability estimated from `count` of `flights` with its two-sided 90 % Clopper-Pearson
/// interval ([`super::confidence::clopper_pearson`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Rate {
    /// Flights with the event.
    pub count: usize,
    /// Flights judged.
    pub flights: usize,
    /// count / flights.
    pub probability: f64,
    /// Lower end of the 90 % interval.
    pub lower_90: f64,
    /// Upper end of the 90 % interval.
    pub upper_90: f64,
}

impl Rate {
    /// `count` of `flights`.
    pub fn of(count: usize, flights: usize) -> Rate {
        let (lower_90, upper_90) = confidence::clopper_pearson(count, flights, LEVEL);
        Rate {
            count,
            flights,
            probability: if flights > 0 {
                count as f64 / flights as f64
            } else {
                0.0
            },
            lower_90,
            upper_90,
        }
    }
}

/// The exceedance of one indicator's allowable.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Exceedance {
    /// The indicator.
    pub indicator: crate::analysis::Indicator,
    /// Flights whose margin of safety of it is negative, of those judged on it.
    pub rate: Rate,
}

/// The availability of one calendar month.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MonthAvailability {
    /// Month, 1 to 12.
    pub month: u32,
    /// Flights of the month that are GO (every margin at least zero).
    pub availability: Rate,
}

/// The batch judged against the vehicle's allowables (no persistence increment: the
/// ensemble is the wind's variability itself).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StructuralStats {
    /// The confidence of the intervals (0.90).
    pub confidence: f64,
    /// Each indicator's probability of exceedance.
    pub exceedance: Vec<Exceedance>,
    /// The probability that any allowable is exceeded.
    pub any_exceedance: Rate,
    /// The launch availability, the probability that none is: GO flights / flights.
    pub availability: Rate,
    /// The availability by calendar month, for the flights whose month is known.
    pub by_month: Vec<MonthAvailability>,
}

/// The structural statistics of the load-case flights `ok` (None when none has margins).
fn structural_stats(ok: &[&FlightPeaks]) -> Option<StructuralStats> {
    let judged: Vec<&&FlightPeaks> = ok
        .iter()
        .filter(|p| p.minimum_margin_of_safety.is_some())
        .collect();
    if judged.is_empty() {
        return None;
    }
    let exceeded = |p: &FlightPeaks| p.minimum_margin_of_safety.is_some_and(|m| m < 0.0);
    let exceedance = crate::analysis::INDICATORS
        .iter()
        .enumerate()
        .filter_map(|(k, &indicator)| {
            let with: Vec<f64> = judged
                .iter()
                .filter_map(|p| p.margins_of_safety[k])
                .collect();
            (!with.is_empty()).then(|| Exceedance {
                indicator,
                rate: Rate::of(with.iter().filter(|m| **m < 0.0).count(), with.len()),
            })
        })
        .collect();
    let n = judged.len();
    let bad = judged.iter().filter(|p| exceeded(p)).count();
    let by_month = (1..=12)
        .filter_map(|m| {
            let of: Vec<&&&FlightPeaks> = judged.iter().filter(|p| p.month == Some(m)).collect();
            (!of.is_empty()).then(|| MonthAvailability {
                month: m,
                availability: Rate::of(of.iter().filter(|p| !exceeded(p)).count(), of.len()),
            })
        })
        .collect();
    Some(StructuralStats {
        confidence: LEVEL,
        exceedance,
        any_exceedance: Rate::of(bad, n),
        availability: Rate::of(n - bad, n),
        by_month,
    })
}

/// The month's short name.
pub fn month_name(m: u32) -> &'static str {
    super::rows::MONTH_NAMES[(m as usize).clamp(1, 12) - 1]
}

/// The percentile definition, in words.
pub const PERCENTILE_DEFINITION: &str =
    "linear interpolation between order statistics at rank 1 + (n - 1) p (Hyndman-Fan type 7)";

/// The p-quantile (0 <= p <= 1) of sorted values by linear interpolation between order
/// statistics (type 7).
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    let n = sorted.len();
    if n == 1 {
        return sorted[0];
    }
    let h = (n - 1) as f64 * p;
    let lo = h.floor() as usize;
    if lo + 1 >= n {
        return sorted[n - 1];
    }
    sorted[lo] + (h - lo as f64) * (sorted[lo + 1] - sorted[lo])
}

/// The statistics of `values` (any order, at least one) with `bins` histogram bins.
pub fn describe(quantity: &'static str, values: &[f64], bins: usize) -> QuantityStats {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    let mean = v.iter().sum::<f64>() / n as f64;
    let std = if n > 1 {
        (v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1) as f64).sqrt()
    } else {
        0.0
    };
    let (min, max) = (v[0], v[n - 1]);
    let rank = confidence::quantile_upper_bound_rank(n, P3, LEVEL);
    let nb = if max > min { bins.max(1) } else { 1 };
    let width = (max - min) / nb as f64;
    let edge = |i: usize| {
        if i == nb {
            max
        } else {
            min + width * i as f64
        }
    };
    let mut histogram = Vec::with_capacity(nb);
    for i in 0..nb {
        let (low, high) = (edge(i), edge(i + 1));
        let from = v.partition_point(|x| *x < low);
        let to = if i + 1 == nb {
            n
        } else {
            v.partition_point(|x| *x < high)
        };
        histogram.push(Bin {
            low,
            high,
            count: to - from,
            exceedance_fraction: (n - from) as f64 / n as f64,
        });
    }
    QuantityStats {
        quantity,
        flights: n,
        mean,
        std,
        min,
        p50: percentile(&v, 0.5),
        p90: percentile(&v, 0.9),
        p95: percentile(&v, 0.95),
        p99: percentile(&v, 0.99),
        max,
        p99865: percentile(&v, P3),
        p99865_upper_bound_90: rank.map(|r| v[r - 1]),
        p99865_upper_bound_rank: rank,
        flights_needed_for_bound: confidence::samples_needed(P3, LEVEL),
        max_profile: String::new(),
        histogram,
    }
}

/// The statistics of the successful rows of a batch that are load cases; `parameter_keys`
/// name the dispersed parameters of a batch with `--dispersions` (empty otherwise), for the
/// sensitivity.
pub fn batch_stats(rows: &[FlightRow], bins: usize, parameter_keys: &[String]) -> BatchStats {
    let is_load_case = |r: &FlightRow| {
        !r.warnings
            .iter()
            .any(|w| w.starts_with(crate::analysis::NOT_A_LOAD_CASE))
    };
    // a flight by its profile, and its sample in a dispersed batch
    let name = |r: &FlightRow| match r.sample {
        Some(j) => format!("{} (sample {j})", r.profile),
        None => r.profile.clone(),
    };
    let ok: Vec<(String, &FlightPeaks)> = rows
        .iter()
        .filter(|r| is_load_case(r))
        .filter_map(|r| r.result.as_ref().ok().map(|p| (name(r), p)))
        .collect();
    let not_load_cases = rows
        .iter()
        .filter(|r| r.result.is_ok() && !is_load_case(r))
        .count();
    let quantities = QUANTITIES
        .iter()
        .filter_map(|q| {
            let values: Vec<(&str, f64)> = ok
                .iter()
                .filter_map(|(name, p)| (q.value)(p).map(|v| (name.as_str(), v)))
                .collect();
            (!values.is_empty()).then(|| {
                let v: Vec<f64> = values.iter().map(|x| x.1).collect();
                let mut st = describe(q.key, &v, bins);
                st.max_profile = values
                    .iter()
                    .find(|x| x.1 == st.max)
                    .map_or(String::new(), |x| x.0.to_string());
                st
            })
        })
        .collect();
    let peaks: Vec<&FlightPeaks> = ok.iter().map(|(_, p)| *p).collect();
    let load_cases: Vec<&FlightRow> = rows
        .iter()
        .filter(|r| r.result.is_ok() && is_load_case(r))
        .collect();
    BatchStats {
        sensitivity: super::sensitivity::sensitivity(&load_cases, parameter_keys),
        flights: rows.len(),
        failed: rows.len() - ok.len() - not_load_cases,
        not_load_cases,
        percentile_definition: PERCENTILE_DEFINITION,
        quantities,
        structural: structural_stats(&peaks),
    }
}

fn quantity(key: &str) -> &'static PeakQuantity {
    QUANTITIES
        .iter()
        .find(|q| q.key == key)
        .expect("a known quantity")
}

/// The statistics as the text of `stats.txt` (and of the terminal), in `units`.
pub fn format_stats(s: &BatchStats, units: UnitSystem) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "ensemble statistics of {} flights ({} failed{}, not counted); peaks by magnitude",
        s.flights,
        s.failed,
        if s.not_load_cases > 0 {
            format!(", {} not load cases", s.not_load_cases)
        } else {
            String::new()
        }
    );
    if s.quantities.is_empty() {
        let _ = writeln!(o, "no flight succeeded: no statistics");
        return o;
    }
    if s.quantities
        .iter()
        .any(|q| TWO_PLANE_KEYS.contains(&q.quantity))
    {
        let _ = writeln!(
            o,
            "flown in both planes (the vector wind): the resultant, yaw, total-angle and sideslip rows are of both planes, the others the pitch plane's"
        );
    }
    let _ = writeln!(
        o,
        "{:<34} {:>7} {:>4} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "quantity", "unit", "n", "mean", "std", "p50", "p90", "p95", "p99", "max"
    );
    for q in &s.quantities {
        let pq = quantity(q.quantity);
        let (unit, f) = pq.unit(units);
        let d = pq.decimals(units);
        let _ = writeln!(
            o,
            "{:<34} {:>7} {:>4} {:>9.d$} {:>9.d$} {:>9.d$} {:>9.d$} {:>9.d$} {:>9.d$} {:>9.d$}",
            pq.label,
            unit,
            q.flights,
            q.mean * f,
            q.std * f,
            q.p50 * f,
            q.p90 * f,
            q.p95 * f,
            q.p99 * f,
            q.max * f,
        );
    }
    let _ = writeln!(
        o,
        "std: sample (n - 1); percentiles: {}",
        s.percentile_definition
    );
    let _ = writeln!(
        o,
        "\nthe 99.865th percentile (3 sigma) and its upper bound at 90 % confidence (order statistics):"
    );
    for q in &s.quantities {
        let pq = quantity(q.quantity);
        let (unit, f) = pq.unit(units);
        let d = pq.decimals(units);
        let bound = match (q.p99865_upper_bound_90, q.p99865_upper_bound_rank) {
            (Some(b), Some(r)) => format!("{:>9.d$} (the {r}th of {} values)", b * f, q.flights),
            _ => format!(
                "too few flights for a bound: {} needed, {} flown",
                q.flights_needed_for_bound, q.flights
            ),
        };
        let _ = writeln!(
            o,
            "  {:<34} {:>9.d$} {:<7} {bound}",
            pq.label,
            q.p99865 * f,
            unit
        );
    }
    if let Some(st) = &s.structural {
        o.push_str(&format_structural(st));
    }
    if let Some(se) = &s.sensitivity {
        o.push_str(&super::sensitivity::format_sensitivity(se));
    }
    let _ = writeln!(o, "\nthe flight of each maximum:");
    for q in &s.quantities {
        let pq = quantity(q.quantity);
        let (unit, f) = pq.unit(units);
        let d = pq.decimals(units);
        let _ = writeln!(
            o,
            "  {:<34} {:>9.d$} {:<7} {}",
            pq.label,
            q.max * f,
            unit,
            q.max_profile
        );
    }
    for q in &s.quantities {
        let pq = quantity(q.quantity);
        let (unit, f) = pq.unit(units);
        let d = pq.decimals(units);
        let _ = writeln!(o, "\nhistogram and exceedance of the {} ({unit})", pq.label);
        let _ = writeln!(
            o,
            "{:>14} {:>14} {:>8} {:>11}  ",
            "from", "to", "flights", "P(X>=from)"
        );
        let peak = q
            .histogram
            .iter()
            .map(|b| b.count)
            .max()
            .unwrap_or(1)
            .max(1);
        for b in &q.histogram {
            let bar = "#".repeat((b.count * 30).div_ceil(peak));
            let _ = writeln!(
                o,
                "{:>14.d$} {:>14.d$} {:>8} {:>11.4}  {bar}",
                b.low * f,
                b.high * f,
                b.count,
                b.exceedance_fraction,
            );
        }
    }
    o
}

/// "0.9920 (0.9869 to 0.9955)": a rate with its interval.
fn rate_text(r: &Rate) -> String {
    format!(
        "{:.4} ({:.4} to {:.4}), {} of {}",
        r.probability, r.lower_90, r.upper_90, r.count, r.flights
    )
}

/// The exceedance and availability section of `stats.txt`.
pub fn format_structural(st: &StructuralStats) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "\nagainst the allowables (margins of safety of each flight, no persistence increment), with {:.0} % Clopper-Pearson intervals:",
        100.0 * st.confidence
    );
    let _ = writeln!(
        o,
        "  launch availability (every margin >= 0): {}",
        rate_text(&st.availability)
    );
    let _ = writeln!(
        o,
        "  probability of any exceedance:           {}",
        rate_text(&st.any_exceedance)
    );
    for e in &st.exceedance {
        let _ = writeln!(
            o,
            "  P(exceed the {} allowable): {}",
            e.indicator.words(),
            rate_text(&e.rate)
        );
    }
    if !st.by_month.is_empty() {
        let _ = writeln!(
            o,
            "  availability by month (the sounding's date, else its directory):"
        );
        for m in &st.by_month {
            let _ = writeln!(
                o,
                "    {}  {}",
                month_name(m.month),
                rate_text(&m.availability)
            );
        }
    }
    o
}

/// The statistics as the text of `stats.json` (SI).
pub fn stats_json(s: &BatchStats) -> String {
    let mut t = serde_json::to_string_pretty(s).expect("serializable");
    t.push('\n');
    t
}

/// The entity paths of the batch recording, named in one place.
pub mod entity {
    /// The statistics table (a text document).
    pub const TABLE: &str = "batch/stats";
    /// The histogram of quantity `key` (a bar chart over the bin centres).
    pub fn histogram(key: &str) -> String {
        format!("batch/histogram/{key}")
    }
    /// The exceedance curve of quantity `key` (scalars on the `bin` timeline).
    pub fn exceedance(key: &str) -> String {
        format!("batch/exceedance/{key}")
    }
    /// The timeline of the exceedance curves: the bin's index, lower edge first.
    pub const BIN_TIMELINE: &str = "bin";
    /// The launch availability of each calendar month (a bar chart over the months 1 to 12).
    pub const AVAILABILITY_BY_MONTH: &str = "batch/availability_by_month";
}

/// The layout of `stats.rrd`: the statistics table beside, in tabs, the scatter plots of
/// the sensitivity (in a dispersed batch), the histograms with the availability by month,
/// and the exceedance curves.
fn blueprint(s: &BatchStats) -> rerun::blueprint::Blueprint {
    use rerun::blueprint::components::PanelState;
    use rerun::blueprint::{
        BarChartView, Blueprint, BlueprintPanel, Horizontal, SelectionPanel, Tabs,
        TextDocumentView, TimeSeriesView, Vertical,
    };
    let mut bars: Vec<rerun::blueprint::ContainerLike> = s
        .quantities
        .iter()
        .map(|q| {
            BarChartView::new(format!("histogram: {}", quantity(q.quantity).label))
                .with_origin(entity::histogram(q.quantity))
                .into()
        })
        .collect();
    if s.structural
        .as_ref()
        .is_some_and(|st| !st.by_month.is_empty())
    {
        bars.push(
            BarChartView::new("launch availability by month (1 = January)")
                .with_origin(entity::AVAILABILITY_BY_MONTH)
                .into(),
        );
    }
    let curves = s.quantities.iter().map(|q| {
        TimeSeriesView::new(format!(
            "exceedance P(X >= bin's lower edge): {}",
            quantity(q.quantity).label
        ))
        .with_origin(entity::exceedance(q.quantity))
        .into()
    });
    let mut right: Vec<rerun::blueprint::ContainerLike> = Vec::new();
    if let Some(se) = &s.sensitivity {
        right.push(super::sensitivity::scatter_views(se).into());
    }
    right.push(Tabs::new(bars).into());
    right.push(Tabs::new(curves).into());
    let shares: Vec<f32> = if right.len() == 3 {
        vec![0.5, 0.25, 0.25]
    } else {
        vec![0.5, 0.5]
    };
    Blueprint::new(
        Horizontal::new([
            TextDocumentView::new("the statistics (stats.txt)")
                .with_origin(entity::TABLE)
                .into(),
            Vertical::new(right).with_row_shares(shares).into(),
        ])
        .with_column_shares([0.4, 0.6]),
    )
    .with_auto_views(false)
    .with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Collapsed))
    .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
}

/// Writes the histograms and exceedance curves of `s` as a Rerun recording at `path`
/// (atomically: a temporary sibling renamed when complete). Values in `units`.
pub fn write_recording(
    s: &BatchStats,
    units: UnitSystem,
    path: &std::path::Path,
) -> Result<(), String> {
    let fill = |tmp: &std::path::Path| -> Result<(), Box<dyn std::error::Error>> {
        let rec = rerun::RecordingStreamBuilder::new("lvwind-batch")
            .with_blueprint(blueprint(s))
            .save(tmp)?;
        rec.log_static(
            entity::TABLE,
            &rerun::TextDocument::new(format!("```\n{}```\n", format_stats(s, units)))
                .with_media_type(rerun::MediaType::markdown()),
        )?;
        for q in &s.quantities {
            let pq = quantity(q.quantity);
            let (_, f) = pq.unit(units);
            let centres: Vec<f64> = q
                .histogram
                .iter()
                .map(|b| 0.5 * (b.low + b.high) * f)
                .collect();
            let widths: Vec<f32> = q
                .histogram
                .iter()
                .map(|b| ((b.high - b.low) * f) as f32)
                .collect();
            let counts: Vec<u64> = q.histogram.iter().map(|b| b.count as u64).collect();
            rec.log_static(
                entity::histogram(q.quantity),
                &rerun::BarChart::new(counts.as_slice())
                    .with_abscissa(centres.as_slice())
                    .with_widths(widths),
            )?;
            for (i, b) in q.histogram.iter().enumerate() {
                rec.set_time_sequence(entity::BIN_TIMELINE, i as i64);
                rec.log(
                    entity::exceedance(q.quantity),
                    &rerun::Scalars::new([b.exceedance_fraction]),
                )?;
            }
        }
        if let Some(se) = &s.sensitivity {
            super::sensitivity::log_scatters(&rec, se, units)?;
        }
        if let Some(st) = s.structural.as_ref().filter(|st| !st.by_month.is_empty()) {
            let months: Vec<f64> = st.by_month.iter().map(|m| f64::from(m.month)).collect();
            let avail: Vec<f64> = st
                .by_month
                .iter()
                .map(|m| m.availability.probability)
                .collect();
            rec.log_static(
                entity::AVAILABILITY_BY_MONTH,
                &rerun::BarChart::new(avail.as_slice())
                    .with_abscissa(months.as_slice())
                    .with_widths(vec![0.8f32; months.len()]),
            )?;
        }
        rec.flush_blocking()?;
        // the file sink writes its footer when it is finalized
        rec.finalize_deferred_sinks();
        drop(rec);
        Ok(())
    };
    crate::io::write_atomic_with(path, fill, |e| e.into())
        .map_err(|e| format!("{}: cannot write the recording: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_interpolate_between_order_statistics() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(percentile(&v, 0.5), 3.0);
        assert_eq!(percentile(&v, 0.0), 1.0);
        assert_eq!(percentile(&v, 1.0), 5.0);
        assert!((percentile(&v, 0.9) - 4.6).abs() < 1e-12);
        // numpy.percentile([1, 2, 3, 4, 5, 6, 7, 8, 9, 10], 95) = 9.55
        let w: Vec<f64> = (1..=10).map(f64::from).collect();
        assert!((percentile(&w, 0.95) - 9.55).abs() < 1e-12);
        assert_eq!(percentile(&[7.0], 0.99), 7.0);
    }

    #[test]
    fn describe_counts_every_value_once() {
        let v: Vec<f64> = (0..101).map(|i| (i as f64).sqrt()).collect();
        let s = describe("x", &v, 10);
        assert_eq!(s.histogram.iter().map(|b| b.count).sum::<usize>(), 101);
        assert_eq!(s.histogram[0].exceedance_fraction, 1.0);
        assert_eq!(s.max, 10.0);
        assert_eq!(s.min, 0.0);
        assert!((s.mean - v.iter().sum::<f64>() / 101.0).abs() < 1e-12);
        let sd = (v.iter().map(|x| (x - s.mean).powi(2)).sum::<f64>() / 100.0).sqrt();
        assert!((s.std - sd).abs() < 1e-12);
        let one = describe("x", &[3.0, 3.0], 10);
        assert_eq!(one.histogram.len(), 1);
        assert_eq!(one.histogram[0].count, 2);
    }
}
