//! The files of a batch, and the merge of shards.
//!
//! A batch directory holds
//! * `batch.csv`: one row per flight (columns [`COLUMNS`], SI, units in the names; a batch
//!   flown in both planes, `--wind-mode vector`, adds the columns [`TWO_PLANE_COLUMNS`]
//!   after them, its pitch plane's peaks keeping the columns of [`COLUMNS`]; a failed
//!   flight has `status` = `failed`, the reason in `error` and empty numbers; a flight with
//!   warnings ([`crate::analysis::assess`]) has `status` = `warning` or `untrusted`, its numbers, and
//!   its warnings in `error`, separated by [`WARNING_SEPARATOR`]);
//! * `batch.json`: the same rows, with the vehicle and the settings of the batch;
//! * `shard.json`, for a run with `--shard I/N`: the shard and the number of profiles of the
//!   whole batch, so that a merge can tell whether every shard is there;
//! * with `--stats`: `stats.txt`, `stats.json` and `stats.rrd` (see [`super::stats`]).
//!
//! Every number is written as the shortest decimal that reads back as the same `f64`
//! (Rust's `Display` in the CSV, `serde_json` in the JSON), and a merge reads the rows back
//! from `batch.csv` with Rust's exact parser, so that the merge of the shards writes the
//! same bytes as one run over the whole batch.

use super::{FlightPeaks, FlightRow, Shard};
use crate::flight::StopReason;
use crate::io::write_atomic;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The columns of `batch.csv` (a batch flown in both planes adds [`TWO_PLANE_COLUMNS`] after
/// them; a batch with `--dispersions` adds one column per dispersed parameter after those,
/// named by its key, holding the sample's value).
pub const COLUMNS: [&str; 29] = [
    "profile",
    "status",
    "error",
    "stop",
    "final_time_s",
    "peak_bending_moment_n_m",
    "peak_bending_moment_time_s",
    "peak_bending_moment_altitude_m",
    "peak_q_alpha_pa_rad",
    "peak_q_alpha_time_s",
    "peak_gimbal_rad",
    "peak_alpha_total_rad",
    "rigid_peak_bending_moment_n_m",
    "elastic_increment_fraction",
    "static_elastic_peak_bending_moment_n_m",
    "static_aeroelastic_factor",
    "dynamic_amplification_factor",
    "peak_dynamic_increment_n_m",
    "margin_compression_line_load",
    "margin_tension_line_load",
    "margin_bending_moment",
    "margin_q_alpha",
    "minimum_margin_of_safety",
    "limiting_indicator",
    "limiting_station_m",
    "limiting_time_s",
    "month",
    "flexible_loop_gain_margin_db",
    "sample",
];

/// The columns a batch flown in both planes (`--wind-mode vector`) adds after [`COLUMNS`]:
/// the fields of [`super::TwoPlanePeaks`], in its order (SI; the angles in rad but the
/// directions, in deg from the pitch plane's positive moment toward the yaw plane's).
pub const TWO_PLANE_COLUMNS: [&str; 12] = [
    "peak_yaw_bending_moment_n_m",
    "peak_yaw_bending_moment_time_s",
    "peak_resultant_moment_n_m",
    "peak_resultant_moment_time_s",
    "peak_resultant_direction_deg",
    "resultant_envelope_peak_n_m",
    "resultant_envelope_station_m",
    "resultant_envelope_time_s",
    "resultant_envelope_direction_deg",
    "peak_alpha_total_both_planes_rad",
    "peak_q_alpha_total_pa_rad",
    "peak_sideslip_rad",
];

/// Between the warnings of a row in the `error` column of `batch.csv`.
pub const WARNING_SEPARATOR: &str = " | ";

/// The format tag of `batch.json`.
pub const FORMAT: &str = "lvwind-batch 4";

/// What a batch was flown with: the same for every shard of one batch.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct BatchHeader {
    /// [`FORMAT`].
    pub format: String,
    /// The vehicle's name.
    pub vehicle: String,
    /// Whether each flight has its rigid comparison.
    pub rigid_compare: bool,
    /// The flight settings, in words.
    pub settings: BTreeMap<String, String>,
    /// Content hashes of the vehicle and the profiles ([`crate::study::ensemble::provenance`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub provenance: Option<crate::study::ensemble::provenance::Provenance>,
    /// The vehicle dispersions, in a batch with `--dispersions`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dispersion: Option<DispersionRecord>,
    /// Whether the flights were flown in both planes (`--wind-mode vector`): the rows then
    /// carry the yaw plane's and the resultant's peaks ([`TWO_PLANE_COLUMNS`]). Written
    /// only when true, so that a pitch-plane batch's `batch.json` is what it always was.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub two_plane: bool,
}

impl BatchHeader {
    /// The keys of the dispersed parameters (the extra columns of `batch.csv`), if any.
    pub fn parameter_keys(&self) -> Vec<String> {
        self.dispersion.as_ref().map_or_else(Vec::new, |d| {
            d.parameters.iter().map(|p| p.key.clone()).collect()
        })
    }
}

/// What the vehicles of a dispersed batch were drawn with: the same for every shard.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct DispersionRecord {
    /// The dispersions file's name (without its directory).
    pub file: String,
    /// SHA-256 of its bytes.
    pub sha256: String,
    /// The seed of the draws.
    pub seed: u64,
    /// The number of dispersed vehicles.
    pub samples: u64,
    /// `cross` (every sample against every profile) or `one-to-one` (sample j with the j-th
    /// profile of the sorted list).
    pub pairing: String,
    /// Whether each dispersed vehicle's flexible-loop gain margin was computed.
    pub loop_margins: bool,
    /// The parameters, in the file's order.
    pub parameters: Vec<ParameterRecord>,
}

/// One dispersed parameter as `batch.json` records it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ParameterRecord {
    /// The vehicle key.
    pub key: String,
    /// Its distribution, in words ([`crate::study::dispersion::Parameter::describe`]).
    pub distribution: String,
}

/// `shard.json`: which shard a directory holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShardRecord {
    /// The shard.
    #[serde(flatten)]
    pub shard: Shard,
    /// The number of flights of the whole batch (profiles, or profile and sample pairs),
    /// before slicing.
    pub total_flights: usize,
}

fn stop_name(s: StopReason) -> &'static str {
    match s {
        StopReason::Burnout => "burnout",
        StopReason::ProfileTop => "profile-top",
        StopReason::TimeLimit => "time-limit",
    }
}

fn parse_stop(s: &str) -> Option<StopReason> {
    [
        StopReason::Burnout,
        StopReason::ProfileTop,
        StopReason::TimeLimit,
    ]
    .into_iter()
    .find(|x| stop_name(*x) == s)
}

fn num(x: f64) -> String {
    format!("{x}")
}

fn opt(x: Option<f64>) -> String {
    x.map(num).unwrap_or_default()
}

fn sample(r: &FlightRow) -> String {
    r.sample.map_or(String::new(), |j| j.to_string())
}

/// The values of the [`TWO_PLANE_COLUMNS`] of a row (empty fields for a flight without
/// them: a failed one).
fn two_plane_fields(p: Option<&super::TwoPlanePeaks>) -> Vec<String> {
    match p {
        Some(t) => [
            t.peak_yaw_bending_moment_n_m,
            t.peak_yaw_bending_moment_time_s,
            t.peak_resultant_moment_n_m,
            t.peak_resultant_moment_time_s,
            t.peak_resultant_direction_deg,
            t.resultant_envelope_peak_n_m,
            t.resultant_envelope_station_m,
            t.resultant_envelope_time_s,
            t.resultant_envelope_direction_deg,
            t.peak_alpha_total_both_planes_rad,
            t.peak_q_alpha_total_pa_rad,
            t.peak_sideslip_rad,
        ]
        .map(num)
        .to_vec(),
        None => vec![String::new(); TWO_PLANE_COLUMNS.len()],
    }
}

/// The columns of a `batch.csv`: whether it has the [`TWO_PLANE_COLUMNS`], and the keys of
/// the dispersed parameters' columns (empty for a batch of one vehicle).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct CsvColumns {
    /// The batch was flown in both planes ([`BatchHeader::two_plane`]).
    pub two_plane: bool,
    /// The dispersed parameters' keys ([`BatchHeader::parameter_keys`]).
    pub parameter_keys: Vec<String>,
}

impl CsvColumns {
    /// The columns of the batch of `header`.
    pub fn of(header: &BatchHeader) -> CsvColumns {
        CsvColumns {
            two_plane: header.two_plane,
            parameter_keys: header.parameter_keys(),
        }
    }
}

/// The rows as the text of `batch.csv`, with the columns `columns`: [`COLUMNS`], then the
/// [`TWO_PLANE_COLUMNS`] of a batch flown in both planes, then the dispersed parameters'.
pub fn rows_csv(rows: &[FlightRow], columns: &CsvColumns) -> String {
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    let two_plane: &[&str] = if columns.two_plane {
        &TWO_PLANE_COLUMNS
    } else {
        &[]
    };
    let header: Vec<&str> = COLUMNS
        .iter()
        .chain(two_plane)
        .copied()
        .chain(columns.parameter_keys.iter().map(String::as_str))
        .collect();
    w.write_record(&header).expect("writing to memory");
    for r in rows {
        let rec: Vec<String> = match &r.result {
            Ok(p) => vec![
                r.profile.clone(),
                r.status().into(),
                r.warnings.join(WARNING_SEPARATOR),
                stop_name(p.stop).into(),
                num(p.final_time_s),
                num(p.peak_bending_moment_n_m),
                num(p.peak_bending_moment_time_s),
                num(p.peak_bending_moment_altitude_m),
                num(p.peak_q_alpha_pa_rad),
                num(p.peak_q_alpha_time_s),
                num(p.peak_gimbal_rad),
                num(p.peak_alpha_total_rad),
                opt(p.rigid_peak_bending_moment_n_m),
                opt(p.elastic_increment_fraction),
                opt(p.static_elastic_peak_bending_moment_n_m),
                opt(p.static_aeroelastic_factor),
                opt(p.dynamic_amplification_factor),
                opt(p.peak_dynamic_increment_n_m),
                opt(p.margins_of_safety[0]),
                opt(p.margins_of_safety[1]),
                opt(p.margins_of_safety[2]),
                opt(p.margins_of_safety[3]),
                opt(p.minimum_margin_of_safety),
                p.limiting_indicator
                    .map_or(String::new(), |i| i.key().to_string()),
                opt(p.limiting_station_m),
                opt(p.limiting_time_s),
                p.month.map_or(String::new(), |m| format!("{m:02}")),
                opt(p.flexible_loop_gain_margin_db),
                sample(r),
            ],
            Err(e) => {
                let mut v = vec![r.profile.clone(), "failed".into(), e.clone()];
                v.resize(COLUMNS.len(), String::new());
                v[COLUMNS.len() - 1] = sample(r);
                v
            }
        };
        let mut rec = rec;
        if columns.two_plane {
            rec.extend(two_plane_fields(
                r.result.as_ref().ok().and_then(|p| p.two_plane.as_ref()),
            ));
        }
        rec.extend(r.parameters.iter().map(|x| num(*x)));
        w.write_record(&rec).expect("writing to memory");
    }
    String::from_utf8(w.into_inner().expect("writing to memory")).expect("UTF-8 fields")
}

/// Parses the text of a `batch.csv`; `path` names it in errors. Returns the rows and its
/// columns (the [`TWO_PLANE_COLUMNS`] when its header has them after [`COLUMNS`], and the
/// dispersed parameters' keys after those).
pub fn parse_rows_csv(text: &str, path: &str) -> Result<(Vec<FlightRow>, CsvColumns)> {
    let err = |line: u64, m: String| Error::Input(format!("{path}:{line}: {m}"));
    let mut rd = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(text.as_bytes());
    let header = rd
        .headers()
        .map_err(|e| err(1, format!("unreadable CSV: {e}")))?
        .clone();
    if header.len() < COLUMNS.len() || header.iter().take(COLUMNS.len()).ne(COLUMNS) {
        return Err(err(
            1,
            format!(
                "not an lvwind batch.csv: the columns must be {}",
                COLUMNS.join(",")
            ),
        ));
    }
    let two_plane = header
        .iter()
        .skip(COLUMNS.len())
        .take(TWO_PLANE_COLUMNS.len())
        .eq(TWO_PLANE_COLUMNS);
    // the first column of the dispersed parameters'
    let first_key = COLUMNS.len()
        + if two_plane {
            TWO_PLANE_COLUMNS.len()
        } else {
            0
        };
    let keys: Vec<String> = header.iter().skip(first_key).map(str::to_string).collect();
    let mut rows = Vec::new();
    for rec in rd.records() {
        let rec = rec.map_err(|e| {
            let line = e.position().map_or(0, |p| p.line());
            err(line, format!("unreadable CSV: {e}"))
        })?;
        let line = rec.position().map_or(0, |p| p.line());
        let field = |i: usize| rec.get(i).unwrap_or("");
        let number = |i: usize| -> Result<f64> {
            field(i).parse::<f64>().map_err(|_| {
                err(
                    line,
                    format!("{} = '{}' is not a number", COLUMNS[i], field(i)),
                )
            })
        };
        let optional = |i: usize| -> Result<Option<f64>> {
            if field(i).is_empty() {
                Ok(None)
            } else {
                number(i).map(Some)
            }
        };
        let status = field(1);
        // the two-plane peaks of a successful flight of a batch flown in both planes: every
        // column a number
        let two_plane_peaks = || -> Result<Option<super::TwoPlanePeaks>> {
            if !two_plane {
                return Ok(None);
            }
            let name = |k: usize| TWO_PLANE_COLUMNS[k];
            let v = (0..TWO_PLANE_COLUMNS.len())
                .map(|k| {
                    let i = COLUMNS.len() + k;
                    field(i).parse::<f64>().map_err(|_| {
                        err(
                            line,
                            format!("{} = '{}' is not a number", name(k), field(i)),
                        )
                    })
                })
                .collect::<Result<Vec<f64>>>()?;
            Ok(Some(super::TwoPlanePeaks {
                peak_yaw_bending_moment_n_m: v[0],
                peak_yaw_bending_moment_time_s: v[1],
                peak_resultant_moment_n_m: v[2],
                peak_resultant_moment_time_s: v[3],
                peak_resultant_direction_deg: v[4],
                resultant_envelope_peak_n_m: v[5],
                resultant_envelope_station_m: v[6],
                resultant_envelope_time_s: v[7],
                resultant_envelope_direction_deg: v[8],
                peak_alpha_total_both_planes_rad: v[9],
                peak_q_alpha_total_pa_rad: v[10],
                peak_sideslip_rad: v[11],
            }))
        };
        let result = match status {
            "ok" | "warning" | "untrusted" => Ok(FlightPeaks {
                stop: parse_stop(field(3)).ok_or_else(|| {
                    err(line, format!("stop = '{}' is not a stop reason", field(3)))
                })?,
                final_time_s: number(4)?,
                peak_bending_moment_n_m: number(5)?,
                peak_bending_moment_time_s: number(6)?,
                peak_bending_moment_altitude_m: number(7)?,
                peak_q_alpha_pa_rad: number(8)?,
                peak_q_alpha_time_s: number(9)?,
                peak_gimbal_rad: number(10)?,
                peak_alpha_total_rad: number(11)?,
                rigid_peak_bending_moment_n_m: optional(12)?,
                elastic_increment_fraction: optional(13)?,
                static_elastic_peak_bending_moment_n_m: optional(14)?,
                static_aeroelastic_factor: optional(15)?,
                dynamic_amplification_factor: optional(16)?,
                peak_dynamic_increment_n_m: optional(17)?,
                margins_of_safety: [optional(18)?, optional(19)?, optional(20)?, optional(21)?],
                minimum_margin_of_safety: optional(22)?,
                limiting_indicator: match field(23) {
                    "" => None,
                    k => Some(
                        crate::analysis::INDICATORS
                            .into_iter()
                            .find(|i| i.key() == k)
                            .ok_or_else(|| {
                                err(
                                    line,
                                    format!("limiting_indicator = '{k}' is not an indicator"),
                                )
                            })?,
                    ),
                },
                limiting_station_m: optional(24)?,
                limiting_time_s: optional(25)?,
                month: match field(26) {
                    "" => None,
                    m => Some(
                        m.parse::<u32>()
                            .ok()
                            .filter(|m| (1..=12).contains(m))
                            .ok_or_else(|| err(line, format!("month = '{m}' is not 01 to 12")))?,
                    ),
                },
                flexible_loop_gain_margin_db: optional(27)?,
                two_plane: two_plane_peaks()?,
            }),
            "failed" => Err(field(2).to_string()),
            s => {
                return Err(err(
                    line,
                    format!("status = '{s}': must be 'ok', 'warning', 'untrusted' or 'failed'"),
                ))
            }
        };
        let warnings = match status {
            "warning" | "untrusted" => field(2)
                .split(WARNING_SEPARATOR)
                .map(str::to_string)
                .collect(),
            _ => Vec::new(),
        };
        let sample = match field(28) {
            "" => None,
            j => Some(
                j.parse::<u64>()
                    .map_err(|_| err(line, format!("sample = '{j}' is not a sample index")))?,
            ),
        };
        let parameters = (0..keys.len())
            .map(|k| {
                let i = first_key + k;
                field(i).parse::<f64>().map_err(|_| {
                    err(
                        line,
                        format!("{} = '{}' is not a number", keys[k], field(i)),
                    )
                })
            })
            .collect::<Result<Vec<f64>>>()?;
        if !keys.is_empty() && sample.is_none() {
            return Err(err(line, "a dispersed row without its sample index".into()));
        }
        rows.push(FlightRow {
            profile: field(0).to_string(),
            result,
            warnings,
            untrusted: status == "untrusted",
            sample,
            parameters,
        });
    }
    Ok((
        rows,
        CsvColumns {
            two_plane,
            parameter_keys: keys,
        },
    ))
}

#[derive(Serialize)]
struct JsonRow<'a> {
    profile: &'a str,
    #[serde(skip_serializing_if = "Option::is_none")]
    sample: Option<u64>,
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    parameters: BTreeMap<&'a str, f64>,
    status: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    error: Option<&'a str>,
    #[serde(skip_serializing_if = "<[String]>::is_empty")]
    warnings: &'a [String],
    #[serde(flatten)]
    peaks: Option<&'a FlightPeaks>,
}

#[derive(Serialize)]
struct BatchJson<'a> {
    #[serde(flatten)]
    header: &'a BatchHeader,
    flights: usize,
    failed: usize,
    rows: Vec<JsonRow<'a>>,
}

/// The text of `batch.json`.
pub fn batch_json(header: &BatchHeader, rows: &[FlightRow]) -> String {
    let keys = header.parameter_keys();
    let j = BatchJson {
        header,
        flights: rows.len(),
        failed: rows.iter().filter(|r| !r.ok()).count(),
        rows: rows
            .iter()
            .map(|r| JsonRow {
                profile: &r.profile,
                sample: r.sample,
                parameters: keys
                    .iter()
                    .map(String::as_str)
                    .zip(r.parameters.iter().copied())
                    .collect(),
                status: r.status(),
                error: r.result.as_ref().err().map(|s| s.as_str()),
                warnings: &r.warnings,
                peaks: r.result.as_ref().ok(),
            })
            .collect(),
    };
    let mut s = serde_json::to_string_pretty(&j).expect("serializable");
    s.push('\n');
    s
}

fn write_err(path: &Path, e: std::io::Error) -> Error {
    Error::Run(format!("{}: cannot write: {e}", path.display()))
}

/// Writes `batch.csv`, `batch.json` and (for a shard) `shard.json` into `dir`, creating it;
/// a `shard.json` left from an earlier run is removed when this is not a shard.
pub fn write_batch(
    dir: &Path,
    header: &BatchHeader,
    rows: &[FlightRow],
    shard: Option<ShardRecord>,
) -> Result<()> {
    crate::io::create_dir_all_guarded(dir).map_err(|e| write_err(dir, e))?;
    let p = dir.join("batch.csv");
    write_atomic(&p, rows_csv(rows, &CsvColumns::of(header)).as_bytes())
        .map_err(|e| write_err(&p, e))?;
    let p = dir.join("batch.json");
    write_atomic(&p, batch_json(header, rows).as_bytes()).map_err(|e| write_err(&p, e))?;
    let p = dir.join("shard.json");
    match shard {
        Some(s) => {
            let mut t = serde_json::to_string_pretty(&s).expect("serializable");
            t.push('\n');
            write_atomic(&p, t.as_bytes()).map_err(|e| write_err(&p, e))?;
        }
        None => {
            if p.exists() {
                std::fs::remove_file(&p).map_err(|e| write_err(&p, e))?;
            }
        }
    }
    Ok(())
}

/// One batch read back from its files.
#[derive(Debug, Clone)]
pub struct BatchFiles {
    /// Where it was read from.
    pub source: String,
    /// Its header (from `batch.json`).
    pub header: BatchHeader,
    /// Its rows (from `batch.csv`).
    pub rows: Vec<FlightRow>,
    /// Its shard (from `shard.json`), if it is one.
    pub shard: Option<ShardRecord>,
}

/// Reads the batch in `input`: a batch directory, or its `batch.csv` (with `batch.json` and
/// any `shard.json` beside it).
pub fn read_batch(input: &Path) -> Result<BatchFiles> {
    let (dir, csv_path) = if input.is_dir() {
        (input.to_path_buf(), input.join("batch.csv"))
    } else {
        (
            input
                .parent()
                .map(Path::to_path_buf)
                .unwrap_or_else(|| PathBuf::from(".")),
            input.to_path_buf(),
        )
    };
    let read = |p: &Path| {
        crate::io::read_text(p)
            .map_err(|e| Error::Input(format!("{}: cannot read: {e}", p.display())))
    };
    let (rows, columns) = parse_rows_csv(&read(&csv_path)?, &csv_path.display().to_string())?;
    let keys = columns.parameter_keys;
    let json_path = dir.join("batch.json");
    let json_text = read(&json_path)?;
    let header: BatchHeader = serde_json::from_str(&json_text).map_err(|e| {
        Error::Input(format!(
            "{}: not an lvwind batch.json: {e}",
            json_path.display()
        ))
    })?;
    if header.format != FORMAT {
        return Err(Error::Input(format!(
            "{}: format '{}', expected '{FORMAT}' (a batch of another lvwind version: fly it again; lvwind-batch 2 renamed the column dynamic_amplification, flexible/rigid - 1, to elastic_increment_fraction; lvwind-batch 3 added the margins of safety and the month; lvwind-batch 4 the sample, the dispersed parameters and the flexible-loop gain margin)",
            json_path.display(),
            header.format
        )));
    }
    if keys != header.parameter_keys() {
        return Err(Error::Input(format!(
            "{} and {} disagree: the dispersed parameters' columns are [{}], batch.json's dispersion names [{}] (fly the batch again)",
            csv_path.display(),
            json_path.display(),
            keys.join(", "),
            header.parameter_keys().join(", ")
        )));
    }
    if columns.two_plane != header.two_plane {
        return Err(Error::Input(format!(
            "{} and {} disagree: the one {} the two-plane columns ({}, ...), the other says the batch was {}flown in both planes (fly the batch again)",
            csv_path.display(),
            json_path.display(),
            if columns.two_plane { "has" } else { "lacks" },
            TWO_PLANE_COLUMNS[0],
            if header.two_plane { "" } else { "not " }
        )));
    }
    check_rows_agree(&json_text, &header, &rows, &csv_path, &json_path)?;
    let shard_path = dir.join("shard.json");
    let shard = if shard_path.exists() {
        let s: ShardRecord = serde_json::from_str(&read(&shard_path)?).map_err(|e| {
            Error::Input(format!(
                "{}: not an lvwind shard.json: {e}",
                shard_path.display()
            ))
        })?;
        if s.shard.count == 0 || s.shard.index >= s.shard.count {
            return Err(Error::Input(format!(
                "{}: shard {} is not I/N with I < N",
                shard_path.display(),
                s.shard
            )));
        }
        Some(s)
    } else {
        None
    };
    Ok(BatchFiles {
        source: input.display().to_string(),
        header,
        rows,
        shard,
    })
}

/// Checks that the rows of `batch.json` (its text `json_text`) are those of `batch.csv`
/// (`rows`), value for value: the two files are written together, so a row edited in one, or
/// rows copied in from another batch, make them disagree and the batch is refused.
fn check_rows_agree(
    json_text: &str,
    header: &BatchHeader,
    rows: &[FlightRow],
    csv_path: &Path,
    json_path: &Path,
) -> Result<()> {
    let parse = |t: &str| serde_json::from_str::<serde_json::Value>(t);
    let written = parse(json_text).map_err(|e| {
        Error::Input(format!(
            "{}: not an lvwind batch.json: {e}",
            json_path.display()
        ))
    })?;
    let expected = parse(&batch_json(header, rows)).expect("batch_json writes JSON");
    let empty = Vec::new();
    let list = |v: &serde_json::Value| {
        v.get("rows")
            .and_then(|r| r.as_array())
            .unwrap_or(&empty)
            .clone()
    };
    let (w, x) = (list(&written), list(&expected));
    let disagree = |what: String| {
        Err(Error::Input(format!(
            "{} and {} disagree: {what}; the two files of a batch are written together, so one \
             was edited or comes from another batch (fly the batch again)",
            csv_path.display(),
            json_path.display()
        )))
    };
    if w.len() != x.len() {
        return disagree(format!("{} rows in one, {} in the other", x.len(), w.len()));
    }
    for (i, (a, b)) in x.iter().zip(&w).enumerate() {
        if a != b {
            let key = a
                .as_object()
                .and_then(|o| {
                    o.iter()
                        .find(|(k, v)| b.get(k.as_str()) != Some(v))
                        .map(|(k, _)| k.clone())
                })
                .or_else(|| {
                    b.as_object()
                        .and_then(|o| o.keys().find(|k| a.get(k.as_str()).is_none()).cloned())
                })
                .unwrap_or_default();
            return disagree(format!(
                "row {} (profile {}) differs in {key}",
                i + 1,
                rows[i].profile
            ));
        }
    }
    for k in ["flights", "failed"] {
        if written.get(k) != expected.get(k) {
            return disagree(format!("batch.json's {k} does not count the rows"));
        }
    }
    Ok(())
}

/// What differs between two batches' dispersions, in words.
fn dispersion_difference(a: Option<&DispersionRecord>, b: Option<&DispersionRecord>) -> String {
    match (a, b) {
        (Some(a), Some(b)) => {
            let pairs = [
                ("sha256", a.sha256.clone(), b.sha256.clone()),
                ("seed", a.seed.to_string(), b.seed.to_string()),
                ("samples", a.samples.to_string(), b.samples.to_string()),
                ("pairing", a.pairing.clone(), b.pairing.clone()),
                (
                    "loop_margins",
                    a.loop_margins.to_string(),
                    b.loop_margins.to_string(),
                ),
            ];
            pairs.iter().find(|(_, x, y)| x != y).map_or(
                "the dispersed parameters differ".to_string(),
                |(k, x, y)| format!("dispersion {k} {x} vs {y}"),
            )
        }
        _ => "--dispersions in one and not the other".to_string(),
    }
}

/// Merges batches (the shards of one batch, or disjoint batches flown with the same
/// settings) into one: the union of the rows, sorted by profile path and sample.
///
/// Errors: settings that differ, a profile in two inputs, and for shards a missing or
/// repeated shard or a count of rows that is not the whole batch.
pub fn merge(parts: Vec<BatchFiles>) -> Result<(BatchHeader, Vec<FlightRow>)> {
    let first = parts
        .first()
        .ok_or_else(|| Error::Input("merge: no inputs".into()))?;
    let header = first.header.clone();
    for p in &parts[1..] {
        if p.header != header {
            let what = if p.header.vehicle != header.vehicle {
                format!("vehicle '{}' vs '{}'", p.header.vehicle, header.vehicle)
            } else if p.header.rigid_compare != header.rigid_compare {
                "--rigid-compare in one and not the other".to_string()
            } else if p.header.two_plane != header.two_plane {
                "flown in both planes (--wind-mode vector) in one and not the other".to_string()
            } else if p.header.dispersion != header.dispersion {
                dispersion_difference(p.header.dispersion.as_ref(), header.dispersion.as_ref())
            } else {
                let keys: Vec<&String> = header
                    .settings
                    .keys()
                    .chain(p.header.settings.keys())
                    .filter(|k| header.settings.get(*k) != p.header.settings.get(*k))
                    .collect();
                format!(
                    "settings differ: {}",
                    keys.first().map_or("format".to_string(), |k| format!(
                        "{k} = {} vs {}",
                        p.header.settings.get(*k).map_or("(none)", |s| s),
                        header.settings.get(*k).map_or("(none)", |s| s)
                    ))
                )
            };
            return Err(Error::Input(format!(
                "merge: {} and {} were not flown alike: {what}",
                p.source, first.source
            )));
        }
    }
    let sharded = parts.iter().filter(|p| p.shard.is_some()).count();
    let mut expected_total = None;
    if sharded > 0 {
        if sharded != parts.len() {
            return Err(Error::Input(
                "merge: some inputs are shards (they have a shard.json) and some are not".into(),
            ));
        }
        let s0 = first.shard.expect("checked");
        let mut seen = vec![None::<&str>; s0.shard.count];
        for p in &parts {
            let s = p.shard.expect("checked");
            if s.shard.count != s0.shard.count || s.total_flights != s0.total_flights {
                return Err(Error::Input(format!(
                    "merge: {} is shard {} of a batch of {} flights, {} is shard {} of {} flights",
                    p.source, s.shard, s.total_flights, first.source, s0.shard, s0.total_flights
                )));
            }
            if let Some(other) = seen[s.shard.index] {
                return Err(Error::Input(format!(
                    "merge: shard {} is given twice ({other} and {})",
                    s.shard, p.source
                )));
            }
            seen[s.shard.index] = Some(&p.source);
        }
        let missing: Vec<String> = seen
            .iter()
            .enumerate()
            .filter(|(_, s)| s.is_none())
            .map(|(i, _)| format!("{i}/{}", s0.shard.count))
            .collect();
        if !missing.is_empty() {
            return Err(Error::Input(format!(
                "merge: missing shard(s) {}",
                missing.join(", ")
            )));
        }
        expected_total = Some(s0.total_flights);
    }
    type Key = (String, Option<u64>);
    let mut rows: Vec<(Key, FlightRow)> = Vec::new();
    let mut from: BTreeMap<Key, String> = BTreeMap::new();
    for p in parts {
        for r in p.rows {
            let key = (r.profile.clone(), r.sample);
            if let Some(other) = from.insert(key.clone(), p.source.clone()) {
                return Err(Error::Input(format!(
                    "merge: profile {}{} is in both {other} and {}",
                    r.profile,
                    r.sample.map_or(String::new(), |j| format!(" (sample {j})")),
                    p.source
                )));
            }
            rows.push((key, r));
        }
    }
    if let Some(n) = expected_total {
        if rows.len() != n {
            return Err(Error::Input(format!(
                "merge: the shards hold {} rows, the batch had {n} flights",
                rows.len()
            )));
        }
    }
    rows.sort_by(|a, b| a.0.cmp(&b.0));
    Ok((header, rows.into_iter().map(|(_, r)| r).collect()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(name: &str, ok: bool) -> FlightRow {
        FlightRow {
            profile: name.into(),
            result: if ok {
                Ok(FlightPeaks {
                    stop: StopReason::ProfileTop,
                    final_time_s: 92.93,
                    peak_bending_moment_n_m: -563_091.123_456_789_1,
                    peak_bending_moment_time_s: 65.5,
                    peak_bending_moment_altitude_m: 8_565.000_000_000_1,
                    peak_q_alpha_pa_rad: -3615.2e-3,
                    peak_q_alpha_time_s: 65.2,
                    peak_gimbal_rad: 1.0 / 3.0,
                    peak_alpha_total_rad: 1e-7,
                    rigid_peak_bending_moment_n_m: None,
                    elastic_increment_fraction: Some(-0.006),
                    static_elastic_peak_bending_moment_n_m: Some(-512_000.25),
                    static_aeroelastic_factor: Some(1.0987654321),
                    dynamic_amplification_factor: None,
                    peak_dynamic_increment_n_m: Some(1e-3),
                    margins_of_safety: [Some(0.123_456_789), None, Some(-0.25), Some(3.5)],
                    minimum_margin_of_safety: Some(-0.25),
                    limiting_indicator: Some(crate::analysis::Indicator::BendingMoment),
                    limiting_station_m: Some(11.73),
                    limiting_time_s: Some(64.5),
                    month: Some(1),
                    flexible_loop_gain_margin_db: Some(2.281_234_5),
                    two_plane: None,
                })
            } else {
                Err("bad profile: x.csv:3: a, \"quoted\"\nreason".into())
            },
            warnings: Vec::new(),
            untrusted: false,
            sample: None,
            parameters: Vec::new(),
        }
    }

    #[test]
    fn csv_round_trips_exactly() {
        let mut warned = row("d.csv", true);
        warned.warnings = vec![
            "gimbal rate at its limit".into(),
            "growing, oscillation".into(),
        ];
        warned.untrusted = true;
        let mut limited = row("e.csv", true);
        limited.warnings = vec!["gimbal rate at its limit".into()];
        let rows = vec![row("a, b.csv", true), row("c.csv", false), warned, limited];
        let pitch = CsvColumns::default();
        let text = rows_csv(&rows, &pitch);
        let (back, columns) = parse_rows_csv(&text, "batch.csv").unwrap();
        assert_eq!(back, rows);
        assert_eq!(columns, pitch);
        assert_eq!(rows_csv(&back, &pitch), text);
        // a dispersed batch: the sample and the parameters' columns, a failed row included
        let keys = vec!["structure.damping_ratio.0".to_string(), "a.b".to_string()];
        let dispersed: Vec<FlightRow> = rows
            .into_iter()
            .enumerate()
            .map(|(j, mut r)| {
                r.sample = Some(j as u64 * 7);
                r.parameters = vec![0.1 + j as f64 / 3.0, -1e-9 * j as f64];
                r
            })
            .collect();
        let columns = CsvColumns {
            two_plane: false,
            parameter_keys: keys.clone(),
        };
        let text = rows_csv(&dispersed, &columns);
        let (back, c) = parse_rows_csv(&text, "batch.csv").unwrap();
        assert_eq!((back.clone(), c), (dispersed.clone(), columns.clone()));
        assert_eq!(rows_csv(&back, &columns), text);
        // flown in both planes: the two-plane columns between the fixed ones and the
        // parameters', empty in a failed row
        let two: Vec<FlightRow> = dispersed
            .into_iter()
            .map(|mut r| {
                if let Ok(p) = r.result.as_mut() {
                    p.two_plane = Some(super::super::TwoPlanePeaks {
                        peak_yaw_bending_moment_n_m: -412_345.678_9,
                        peak_yaw_bending_moment_time_s: 66.4,
                        peak_resultant_moment_n_m: 1.0 / 7.0 * 1e6,
                        peak_resultant_moment_time_s: 64.6,
                        peak_resultant_direction_deg: -177.123_456_789,
                        resultant_envelope_peak_n_m: 1_018_484.25,
                        resultant_envelope_station_m: 14.0,
                        resultant_envelope_time_s: 64.6,
                        resultant_envelope_direction_deg: 91.5,
                        peak_alpha_total_both_planes_rad: 0.129_7,
                        peak_q_alpha_total_pa_rad: 3_738.9,
                        peak_sideslip_rad: -1e-3 / 3.0,
                    });
                }
                r
            })
            .collect();
        let columns = CsvColumns {
            two_plane: true,
            parameter_keys: keys,
        };
        let text = rows_csv(&two, &columns);
        let header = text.lines().next().unwrap();
        assert!(
            header.contains(",sample,peak_yaw_bending_moment_n_m,")
                && header.ends_with("peak_sideslip_rad,structure.damping_ratio.0,a.b"),
            "{header}"
        );
        let (back, c) = parse_rows_csv(&text, "batch.csv").unwrap();
        assert_eq!((back.clone(), c), (two, columns.clone()));
        assert_eq!(rows_csv(&back, &columns), text);
    }

    #[test]
    fn shard_slices_cover_the_list_once() {
        let items: Vec<usize> = (0..10).collect();
        let mut all: Vec<usize> = (0..3)
            .flat_map(|i| Shard { index: i, count: 3 }.select(items.clone()))
            .collect();
        all.sort();
        assert_eq!(all, items);
        assert_eq!(Shard { index: 1, count: 3 }.select(items), vec![1, 4, 7]);
        assert!("3/3".parse::<Shard>().is_err());
        assert!("1/0".parse::<Shard>().is_err());
        assert!("x".parse::<Shard>().is_err());
        assert_eq!(
            "2/4".parse::<Shard>().unwrap(),
            Shard { index: 2, count: 4 }
        );
    }
}
