//! The wind profile file format (CSV with `#` metadata lines), its loader and writer.
//!
//! ```text
//! # name: trail-c
//! # site: NASA Wallops Station, Virginia
//! # date: ...
//! # source: ...
//! # method: ...
//! altitude_ft,speed_ft_s,direction_deg
//! 13000,110.25,268.4
//! ...
//! ```
//! Lines beginning with `#` are comments; those of the form `# key: value` with the keys
//! `name`, `site`, `date`, `source`, `method` are the metadata. The first other line is
//! the header: each column name is a quantity and its unit:
//!
//! | quantity | column names |
//! |---|---|
//! | geometric altitude | `altitude_ft`, `altitude_m` |
//! | wind speed | `speed_ft_s`, `speed_m_s`, `speed_kt` |
//! | direction the wind blows **from** (meteorological), degrees | `direction_deg` |
//! | east / north components (toward), instead of speed and direction | `u_ft_s`, `v_ft_s`, `u_m_s`, `v_m_s`, `u_kt`, `v_kt` |
//!
//! | pressure (optional) | `pressure_pa`, `pressure_hpa` |
//! | temperature, dew point (optional) | `temperature_k`, `temperature_c`, `dewpoint_k`, `dewpoint_c` |
//!
//! Every row needs a value in every wind and altitude column; the optional thermodynamic
//! columns may be blank (not measured at that level). Altitudes must be >= 0 and strictly
//! increasing, speeds >= 0, directions in [0, 360], pressures and temperatures positive,
//! every value finite, at least two rows. With pressure and temperature the profile carries
//! its measured air for `--atmosphere sounding`; a `# site_elevation_m:` line gives the
//! pad's elevation above mean sea level, where that air joins US76 above its top (0 without).

use crate::units::{FT, KNOT};
use crate::wind::{
    components_from_direction, direction_from_components, ProfileMetadata, WindProfile,
};
use std::path::Path;

pub use crate::error::ProfileError;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Column {
    Altitude,
    Speed,
    Direction,
    East,
    North,
    Pressure,
    Temperature,
    Dewpoint,
}

/// The factor of a Celsius column: the value is converted by adding 273.15 K.
const CELSIUS: f64 = f64::INFINITY;

impl Column {
    fn what(self) -> &'static str {
        match self {
            Column::Altitude => "altitude",
            Column::Speed => "speed",
            Column::Direction => "direction",
            Column::East => "u (east component)",
            Column::North => "v (north component)",
            Column::Pressure => "pressure",
            Column::Temperature => "temperature",
            Column::Dewpoint => "dew point",
        }
    }
}

/// Parses one header name into its quantity and the factor to SI.
fn parse_column(name: &str) -> Result<(Column, f64), String> {
    let lower = name.trim().to_ascii_lowercase();
    let (quantity, unit) = match lower.split_once('_') {
        Some((q, u)) => (q, u),
        None => (lower.as_str(), ""),
    };
    let speed_unit = |u: &str| match u {
        "ft_s" | "fps" => Some(FT),
        "m_s" => Some(1.0),
        "kt" | "kts" | "knots" => Some(KNOT),
        _ => None,
    };
    let col = match quantity {
        "altitude" | "alt" | "height" => Column::Altitude,
        "speed" => Column::Speed,
        "direction" | "dir" => Column::Direction,
        "u" | "east" => Column::East,
        "v" | "north" => Column::North,
        "pressure" => Column::Pressure,
        "temperature" => Column::Temperature,
        "dewpoint" => Column::Dewpoint,
        _ => {
            return Err(format!(
                "unknown column '{name}' (known: altitude_ft|m, speed_ft_s|m_s|kt, direction_deg, u_<unit>, v_<unit>)"
            ))
        }
    };
    if unit.is_empty() {
        return Err(format!(
            "column '{name}' does not declare its unit (for example {}_{})",
            quantity,
            if col == Column::Altitude {
                "ft"
            } else if col == Column::Direction {
                "deg"
            } else {
                "ft_s"
            }
        ));
    }
    let factor = match col {
        Column::Altitude => match unit {
            "ft" => Some(FT),
            "m" => Some(1.0),
            _ => None,
        },
        Column::Direction => match unit {
            "deg" | "degrees" => Some(1.0),
            _ => None,
        },
        Column::Pressure => match unit {
            "pa" => Some(1.0),
            "hpa" | "mb" => Some(100.0),
            _ => None,
        },
        Column::Temperature | Column::Dewpoint => match unit {
            "k" => Some(1.0),
            "c" => Some(CELSIUS),
            _ => None,
        },
        _ => speed_unit(unit),
    };
    let allowed = match col {
        Column::Altitude => "ft or m",
        Column::Direction => "deg",
        Column::Pressure => "pa or hpa",
        Column::Temperature | Column::Dewpoint => "k or c",
        _ => "ft_s, m_s or kt",
    };
    factor.map(|f| (col, f)).ok_or_else(|| {
        format!(
            "column '{name}': unknown {} unit '{unit}' (use {allowed})",
            col.what()
        )
    })
}

fn error_at(path: &str, line: Option<u64>, message: String) -> ProfileError {
    ProfileError {
        path: path.to_string(),
        line,
        message,
    }
}

/// The metadata of the `# key: value` comment lines (the name `default_name` when there
/// is no `# name:`), and the `# site_elevation_m:` value with its 1-based line.
fn comment_metadata(text: &str, default_name: &str) -> (ProfileMetadata, Option<(String, usize)>) {
    let mut meta = ProfileMetadata {
        name: default_name.to_string(),
        ..Default::default()
    };
    let mut site_elevation_line: Option<(String, usize)> = None;
    for (line_no, line) in text.lines().enumerate() {
        if let Some(rest) = line.trim_start().strip_prefix('#') {
            if let Some((k, v)) = rest.split_once(':') {
                let v = v.trim().to_string();
                match k.trim().to_ascii_lowercase().as_str() {
                    "name" if !v.is_empty() => meta.name = v,
                    "site" => meta.site = Some(v),
                    "date" => meta.date = Some(v),
                    "source" => meta.source = Some(v),
                    "method" => meta.method = Some(v),
                    "site_elevation_m" => site_elevation_line = Some((v, line_no + 1)),
                    _ => {}
                }
            }
        }
    }
    (meta, site_elevation_line)
}

/// A record of the file with its 1-based line number, or why it cannot be read.
type NumberedRecord = (u64, Result<csv::StringRecord, String>);

/// The records of `text` with their 1-based line numbers, blank and comment lines left
/// out (the csv reader's own line count skips comment lines, so lines are numbered here).
fn csv_records(text: &str) -> impl Iterator<Item = NumberedRecord> + '_ {
    text.lines().enumerate().filter_map(|(i, raw)| {
        let t = raw.trim();
        if t.is_empty() || t.starts_with('#') {
            return None;
        }
        // Plain lines (the usual case) split on commas; a line with quotes goes through the
        // csv reader, which is far slower to set up.
        let rec = if t.contains('"') {
            let mut r = csv::ReaderBuilder::new()
                .has_headers(false)
                .trim(csv::Trim::All)
                .from_reader(t.as_bytes());
            r.records()
                .next()
                .unwrap_or_else(|| Ok(csv::StringRecord::new()))
                .map_err(|e| e.to_string())
        } else {
            Ok(t.split(',').map(str::trim).collect::<csv::StringRecord>())
        };
        Some((i as u64 + 1, rec))
    })
}

/// A column of the file: its quantity, its factor to SI ([`CELSIUS`] for Celsius) and
/// its name in the header.
type FileColumn = (Column, f64, String);

/// Reads the header row `header` (at line `header_line`): its columns, checked for
/// duplicates and for an altitude and one complete wind pair; and whether the wind is
/// given as speed and direction (polar) rather than components.
fn read_header(
    header: &csv::StringRecord,
    header_line: u64,
    path: &str,
) -> Result<(Vec<FileColumn>, bool), ProfileError> {
    let err = |message: String| error_at(path, Some(header_line), message);
    let mut columns: Vec<FileColumn> = Vec::new();
    for name in header.iter() {
        let (col, factor) = parse_column(name).map_err(err)?;
        if let Some((_, _, other)) = columns.iter().find(|(c, _, _)| *c == col) {
            return Err(err(format!(
                "duplicate {} column: '{other}' and '{name}'",
                col.what()
            )));
        }
        columns.push((col, factor, name.to_string()));
    }
    let has = |c: Column| columns.iter().any(|(x, _, _)| *x == c);
    let missing = |what: &str| err(format!("missing column: {what}"));
    if !has(Column::Altitude) {
        return Err(missing("altitude (altitude_ft or altitude_m)"));
    }
    let polar = has(Column::Speed) || has(Column::Direction);
    let cartesian = has(Column::East) || has(Column::North);
    if polar && cartesian {
        return Err(err(
            "both speed/direction and u/v columns: give one pair or the other".into(),
        ));
    }
    if !polar && !cartesian {
        return Err(missing(
            "the wind (speed_<unit> with direction_deg, or u_<unit> with v_<unit>)",
        ));
    }
    if polar && !has(Column::Speed) {
        return Err(missing("speed (speed_ft_s, speed_m_s or speed_kt)"));
    }
    if polar && !has(Column::Direction) {
        return Err(missing("direction_deg (the direction the wind blows from)"));
    }
    if cartesian && !has(Column::East) {
        return Err(missing("u (east component, e.g. u_ft_s)"));
    }
    if cartesian && !has(Column::North) {
        return Err(missing("v (north component, e.g. v_ft_s)"));
    }
    Ok((columns, polar))
}

/// The value of `field` in the column `(col, factor, name)`, in SI (None: a blank
/// optional cell); an error naming the line for a blank needed cell, a malformed or
/// non-finite number or a value out of its range.
fn read_field(
    (col, factor, name): &FileColumn,
    field: &str,
    err: impl Fn(String) -> ProfileError,
) -> Result<Option<f64>, ProfileError> {
    let optional = matches!(
        col,
        Column::Pressure | Column::Temperature | Column::Dewpoint
    );
    if field.is_empty() && optional {
        return Ok(None);
    }
    if field.is_empty() {
        return Err(err(format!("missing value in column {name}")));
    }
    let x: f64 = field
        .parse()
        .map_err(|_| err(format!("'{field}' in column {name} is not a number")))?;
    if !x.is_finite() {
        return Err(err(format!("{name} = {field} is not finite")));
    }
    let ok = match col {
        Column::Altitude => x >= 0.0,
        Column::Speed => x >= 0.0,
        Column::Direction => (0.0..=360.0).contains(&x),
        Column::Pressure => x > 0.0,
        Column::Temperature | Column::Dewpoint => {
            if *factor == CELSIUS {
                x > -273.15
            } else {
                x > 0.0
            }
        }
        _ => true,
    };
    if !ok {
        let why = match col {
            Column::Altitude => "an altitude must not be negative",
            Column::Speed => "a speed must not be negative",
            Column::Pressure => "a pressure must be positive",
            Column::Temperature | Column::Dewpoint => "a temperature must be above absolute zero",
            _ => "a direction must be within 0 to 360 degrees",
        };
        return Err(err(format!("{name} = {field}: {why}")));
    }
    Ok(Some(if *factor == CELSIUS {
        x + 273.15
    } else {
        x * factor
    }))
}

/// The data rows of a profile file, in SI: altitude, east and north components and speed,
/// and (where the file has air columns) pressure, temperature and dew point.
#[derive(Default)]
struct ProfileRows {
    alt: Vec<f64>,
    east: Vec<f64>,
    north: Vec<f64>,
    speed: Vec<f64>,
    air_levels: Vec<(Option<f64>, Option<f64>, Option<f64>)>,
    /// The line of the last row (the header's when there is none).
    last_line: u64,
}

/// Reads the data rows after the header (at `header_line`) of `columns` (`polar`: wind as
/// speed and direction); altitudes must increase strictly.
fn read_rows(
    records: impl Iterator<Item = NumberedRecord>,
    columns: &[FileColumn],
    polar: bool,
    header_line: u64,
    path: &str,
) -> Result<ProfileRows, ProfileError> {
    let has = |c: Column| columns.iter().any(|(x, _, _)| *x == c);
    let thermo = has(Column::Pressure) || has(Column::Temperature) || has(Column::Dewpoint);
    let mut rows = ProfileRows {
        last_line: header_line,
        ..Default::default()
    };
    let mut prev_line = header_line;
    let altitude_index = columns
        .iter()
        .position(|c| c.0 == Column::Altitude)
        .expect("checked above");
    let mut prev_altitude = String::new();
    for (line, rec) in records {
        let err = |message: String| error_at(path, Some(line), message);
        let rec = rec.map_err(|e| err(format!("unreadable CSV: {e}")))?;
        if rec.len() != columns.len() {
            return Err(err(format!(
                "the row has {} fields but the header has {}",
                rec.len(),
                columns.len()
            )));
        }
        let mut v = [f64::NAN; 8];
        for (column, field) in columns.iter().zip(rec.iter()) {
            if let Some(x) = read_field(column, field, err)? {
                v[column.0 as usize] = x;
            }
        }
        let h = v[Column::Altitude as usize];
        if let Some(&hp) = rows.alt.last() {
            if h <= hp {
                return Err(err(format!(
                    "altitude {} does not increase (line {prev_line} has {prev_altitude}): altitudes must be strictly increasing",
                    rec.get(altitude_index).unwrap_or(""),
                )));
            }
        }
        let (e, n, s) = if polar {
            let s = v[Column::Speed as usize];
            let (e, n) = components_from_direction(s, v[Column::Direction as usize]);
            (e, n, s)
        } else {
            let (e, n) = (v[Column::East as usize], v[Column::North as usize]);
            (e, n, e.hypot(n))
        };
        let measured = |c: Column| Some(v[c as usize]).filter(|x| x.is_finite());
        super::sounding::check_level(
            h,
            s.max(e.abs()).max(n.abs()),
            measured(Column::Pressure),
            [measured(Column::Temperature), measured(Column::Dewpoint)],
        )
        .map_err(err)?;
        rows.alt.push(h);
        rows.east.push(e);
        rows.north.push(n);
        rows.speed.push(s);
        if thermo {
            rows.air_levels.push((
                measured(Column::Pressure),
                measured(Column::Temperature),
                measured(Column::Dewpoint),
            ));
        }
        prev_line = line;
        rows.last_line = line;
        prev_altitude = rec.get(altitude_index).unwrap_or("").to_string();
    }
    Ok(rows)
}

/// Parses the text of a profile file; `path` is only used in messages and `default_name`
/// names the profile when it has no `# name:` line.
pub fn parse_profile(
    text: &str,
    path: &str,
    default_name: &str,
) -> Result<WindProfile, ProfileError> {
    let (meta, site_elevation_line) = comment_metadata(text, default_name);
    let mut records = csv_records(text);
    // The header: the first non-comment, non-blank line.
    let (header, header_line) = match records.next() {
        None => {
            return Err(error_at(
                path,
                None,
                "no header row (the file has no data lines)".into(),
            ))
        }
        Some((l, Err(e))) => return Err(error_at(path, Some(l), format!("unreadable CSV: {e}"))),
        Some((l, Ok(r))) => (r, l),
    };
    let (columns, polar) = read_header(&header, header_line, path)?;
    let rows = read_rows(records, &columns, polar, header_line, path)?;
    if rows.alt.len() < 2 {
        return Err(error_at(
            path,
            Some(rows.last_line),
            format!(
                "{} data row(s): a profile needs at least two",
                rows.alt.len()
            ),
        ));
    }
    let (low, high) = (rows.alt[0], rows.alt[rows.alt.len() - 1]);
    super::sounding::check_span(low, high, rows.alt.len())
        .map_err(|m| error_at(path, None, format!("the profile's heights: {m}")))?;
    let thermo = !rows.air_levels.is_empty();
    let air_levels = rows.air_levels;
    let profile = WindProfile::from_parts(meta, rows.alt, rows.east, rows.north, rows.speed)
        .map_err(|e| error_at(path, None, e.to_string()))?;
    if !thermo {
        return Ok(profile);
    }
    with_air(profile, &air_levels, site_elevation_line, path)
}

/// `profile` with the air of the file's rows `air_levels` (pressure, temperature, dew
/// point at each level) attached, over the site elevation of `# site_elevation_m:` (its
/// value and line; 0 m without one).
fn with_air(
    profile: WindProfile,
    air_levels: &[(Option<f64>, Option<f64>, Option<f64>)],
    site_elevation_line: Option<(String, usize)>,
    path: &str,
) -> Result<WindProfile, ProfileError> {
    let site_elevation_m = match site_elevation_line {
        None => 0.0,
        Some((v, l)) => v
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| {
                error_at(
                    path,
                    Some(l as u64),
                    format!("# site_elevation_m: '{v}' is not a number of metres"),
                )
            })?,
    };
    let levels: Vec<super::SoundingLevel> = air_levels
        .iter()
        .enumerate()
        .map(|(i, &(p, t, td))| super::SoundingLevel {
            altitude_m: profile.altitudes_m()[i],
            east_m_s: profile.east_m_s()[i],
            north_m_s: profile.north_m_s()[i],
            pressure_pa: p,
            temperature_k: t,
            dewpoint_k: td,
        })
        .collect();
    Ok(super::attach_air(profile, &levels, site_elevation_m))
}

/// Writes `profile` as a profile file at `path`, in ft and ft/s or m and m/s, with its
/// metadata; the file appears under its name only when completely written.
pub fn write_profile(
    profile: &WindProfile,
    path: &Path,
    units: crate::units::UnitSystem,
) -> std::io::Result<()> {
    use std::fmt::Write as _;
    let (lf, ln, sn) = match units {
        crate::units::UnitSystem::Us => (FT, "altitude_ft", "speed_ft_s"),
        crate::units::UnitSystem::Si => (1.0, "altitude_m", "speed_m_s"),
    };
    let m = &profile.metadata;
    let mut out = String::new();
    let _ = writeln!(out, "# name: {}", m.name);
    for (k, v) in [
        ("site", &m.site),
        ("date", &m.date),
        ("source", &m.source),
        ("method", &m.method),
    ] {
        if let Some(v) = v {
            let _ = writeln!(out, "# {k}: {v}");
        }
    }
    let _ = writeln!(out, "{ln},{sn},direction_deg");
    for i in 0..profile.len() {
        let (e, n) = (profile.east_m_s()[i], profile.north_m_s()[i]);
        let _ = writeln!(
            out,
            "{:.4},{:.4},{:.2}",
            profile.altitudes_m()[i] / lf,
            profile.speeds_m_s()[i] / lf,
            direction_from_components(e, n)
        );
    }
    crate::io::write_atomic(path, out.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "# name: t\n# site: here\n# method: by hand\naltitude_ft,speed_ft_s,direction_deg\n1000,10,270\n# a comment\n2000,20,270\n3000,30,270\n";

    fn parse(t: &str) -> Result<WindProfile, ProfileError> {
        parse_profile(t, "x.csv", "x")
    }

    #[test]
    fn reads_metadata_units_and_values() {
        let p = parse(GOOD).unwrap();
        assert_eq!(p.metadata.name, "t");
        assert_eq!(p.metadata.site.as_deref(), Some("here"));
        assert_eq!(p.len(), 3);
        assert!((p.altitudes_m()[1] - 2000.0 * FT).abs() < 1e-9);
        assert!((p.east_m_s()[2] - 30.0 * FT).abs() < 1e-9);
        let q = parse("altitude_m,u_kt,v_kt\n0,0,0\n100,3,4\n").unwrap();
        assert!((q.speeds_m_s()[1] - 5.0 * KNOT).abs() < 1e-12);
    }

    #[test]
    fn line_numbers_count_comment_lines() {
        let bad = GOOD.replace("2000,20,270", "2000,-20,270");
        let e = parse(&bad).unwrap_err();
        assert_eq!(e.line, Some(7), "{e}");
        assert!(e.message.contains("negative"), "{e}");
    }

    #[test]
    fn each_fault_is_named_with_its_line() {
        let cases: [(&str, u64, &str); 8] = [
            (
                "altitude_km,speed_ft_s,direction_deg\n1,2,3\n2,3,4\n",
                1,
                "unit",
            ),
            ("altitude_ft,speed_ft_s\n1,2\n2,3\n", 1, "direction"),
            (
                "altitude_ft,speed_ft_s,direction_deg\n1,2,3\n1,3,4\n",
                3,
                "increas",
            ),
            (
                "altitude_ft,speed_ft_s,direction_deg\n1,2,3\n2,abc,4\n",
                3,
                "not a number",
            ),
            (
                "altitude_ft,speed_ft_s,direction_deg\n1,2,3\n2,NaN,4\n",
                3,
                "finite",
            ),
            (
                "altitude_ft,speed_ft_s,direction_deg\n1,2,3\n2,3\n",
                3,
                "fields",
            ),
            (
                "altitude_ft,speed_ft_s,direction_deg\n1,2,400\n2,3,4\n",
                2,
                "direction",
            ),
            (
                "altitude_ft,speed_ft_s,direction_deg\n1,2,3\n",
                2,
                "at least two",
            ),
        ];
        for (text, line, word) in cases {
            let e = parse(text).unwrap_err();
            assert_eq!(e.line, Some(line), "{text:?}: {e}");
            assert!(e.to_string().contains(word), "{text:?}: {e}");
            assert!(e.to_string().starts_with("x.csv:"), "{e}");
        }
    }
}
