//! University of Wyoming upper-air soundings, "TEXT:LIST" output.
//!
//! ```text
//! 72357 OUN Norman Observations at 12Z 22 May 2011
//!
//! -----------------------------------------------------------------------------
//!    PRES   HGHT   TEMP   DWPT   RELH   MIXR   DRCT   SKNT   THTA   THTE   THTV
//!     hPa     m      C      C      %    g/kg    deg   knot     K      K      K
//! -----------------------------------------------------------------------------
//!  1000.0     36
//!   966.0    345   22.2   21.0     93  16.50    180      7  298.3  346.4  301.2
//! ```
//!
//! A fixed-width table: each column ends where its header name ends, values are
//! right-aligned under it (a value must end exactly there) and a blank cell is a missing
//! value. The columns are found from
//! the header line (so the order and the set of columns may vary), their units from the
//! line below it; `PRES` (hPa), `HGHT` (m, geopotential, above mean sea level), `DRCT`
//! (deg, from) and `SKNT` (knot) are needed, `TEMP` and `DWPT` (C) are used when present.
//! A value that is not inside one column (a shifted column) or is not a number is an
//! error naming the line; a row without a height or a wind is dropped and reported.
//! The table ends at a blank line or at a line beginning with a letter (the station
//! information block that follows it in
//! the web output, whose `Station elevation:` gives the pad elevation; without one the
//! station's first level with a height and a temperature (the surface) is the pad.
//! HTML tags (the `<PRE>` of the web page) are ignored.

use super::{HeightKind, Location, RawLevel, RawSounding, SoundingFormat};
use crate::units::KNOT;
use crate::wind::{components_from_direction, ProfileError, ProfileMetadata};

const MONTHS: [&str; 12] = [
    "Jan", "Feb", "Mar", "Apr", "May", "Jun", "Jul", "Aug", "Sep", "Oct", "Nov", "Dec",
];

/// A line with its HTML tags removed.
fn strip_tags(line: &str) -> std::borrow::Cow<'_, str> {
    if !line.contains('<') {
        return line.into();
    }
    let mut out = String::with_capacity(line.len());
    let mut inside = false;
    for c in line.chars() {
        match c {
            '<' => inside = true,
            '>' if inside => inside = false,
            _ if !inside => out.push(c),
            _ => {}
        }
    }
    out.into()
}

/// The whitespace-separated tokens of `line` with their byte ranges.
fn tokens(line: &str) -> Vec<(usize, usize, &str)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, c) in line.char_indices() {
        if c.is_whitespace() {
            if let Some(s) = start.take() {
                out.push((s, i, &line[s..i]));
            }
        } else if start.is_none() {
            start = Some(i);
        }
    }
    if let Some(s) = start {
        out.push((s, line.len(), &line[s..]));
    }
    out
}

/// "12Z 22 May 2011" as "2011-05-22 12:00 UTC" (the text itself when it is not of that form).
fn iso_date(text: &str) -> String {
    let t: Vec<&str> = text.split_whitespace().collect();
    if let [hour, day, month, year] = t[..] {
        if let (Some(h), Ok(d), Some(m), Ok(y)) = (
            hour.strip_suffix('Z').and_then(|h| h.parse::<u32>().ok()),
            day.parse::<u32>(),
            MONTHS.iter().position(|x| x.eq_ignore_ascii_case(month)),
            year.parse::<u32>(),
        ) {
            return format!("{y:04}-{:02}-{d:02} {h:02}:00 UTC", m + 1);
        }
    }
    text.to_string()
}

/// An error of the file `path` at `line`.
fn error_at(path: &str, line: Option<u64>, message: String) -> ProfileError {
    ProfileError {
        path: path.to_string(),
        line,
        message,
    }
}

/// The fixed-width table's columns: (name, start, end), each starting where the previous
/// one ends, with the unit under each (empty where none is given).
struct Table {
    columns: Vec<(String, usize, usize)>,
    units: Vec<String>,
}

/// Where the needed and the optional columns of the table stand.
struct WyomingColumns {
    pres: usize,
    hght: usize,
    drct: usize,
    sknt: usize,
    temp: Option<usize>,
    dwpt: Option<usize>,
}

/// One data row's values (None: a blank cell).
struct WyomingRow {
    pres: Option<f64>,
    hght: Option<f64>,
    drct: Option<f64>,
    sknt: Option<f64>,
    temp: Option<f64>,
    dwpt: Option<f64>,
}

impl Table {
    /// Reads the columns from the header line `header` and their units from the line
    /// below it (`units_line`, at 1-based line `hl + 1`).
    fn read(header: &str, units_line: &str, hl: u64, path: &str) -> Result<Table, ProfileError> {
        let mut columns: Vec<(String, usize, usize)> = Vec::new();
        let mut prev_end = 0;
        for (_, end, name) in tokens(header) {
            columns.push((name.to_string(), prev_end, end));
            prev_end = end;
        }
        let mut table = Table {
            units: vec![String::new(); columns.len()],
            columns,
        };
        for (s, e, u) in tokens(units_line) {
            if u.starts_with("---") {
                return Err(error_at(
                    path,
                    Some(hl + 1),
                    "no units line below the table header (PRES hPa, HGHT m, ...)".into(),
                ));
            }
            match table.column_of(s, e) {
                Some(k) => table.units[k] = u.to_string(),
                None => {
                    return Err(error_at(
                        path,
                        Some(hl + 1),
                        format!("unit '{u}' is not under a column of the header"),
                    ))
                }
            }
        }
        Ok(table)
    }

    /// The column a unit at bytes `start..end` lies inside.
    fn column_of(&self, start: usize, end: usize) -> Option<usize> {
        self.columns
            .iter()
            .position(|c| end > c.1 && end <= c.2)
            .filter(|&k| start >= self.columns[k].1)
    }

    /// The column a value at bytes `start..end` belongs to: it ends exactly where its
    /// column ends.
    fn value_column(&self, start: usize, end: usize) -> Option<usize> {
        self.columns
            .iter()
            .position(|c| end == c.2)
            .filter(|&k| start >= self.columns[k].1)
    }

    /// The column `name` if the table has it, checked to be in `unit`.
    fn need(
        &self,
        name: &str,
        unit: &str,
        hl: u64,
        path: &str,
    ) -> Result<Option<usize>, ProfileError> {
        match self.columns.iter().position(|c| c.0 == name) {
            None => Ok(None),
            Some(k) if self.units[k] == unit => Ok(Some(k)),
            Some(k) => Err(error_at(
                path,
                Some(hl + 1),
                format!("column {name} is in '{}', expected '{unit}'", self.units[k]),
            )),
        }
    }

    /// The needed columns (PRES, HGHT, DRCT, SKNT) and the optional ones (TEMP, DWPT).
    fn wyoming_columns(&self, hl: u64, path: &str) -> Result<WyomingColumns, ProfileError> {
        let missing = |name: &str, what: &str| {
            error_at(
                path,
                Some(hl),
                format!("the table has no {name} column ({what})"),
            )
        };
        let need = |name: &str, unit: &str, what: &str| {
            self.need(name, unit, hl, path)?
                .ok_or_else(|| missing(name, what))
        };
        Ok(WyomingColumns {
            pres: need("PRES", "hPa", "pressure, hPa")?,
            hght: need("HGHT", "m", "geopotential height, m")?,
            drct: need("DRCT", "deg", "wind direction, deg")?,
            sknt: need("SKNT", "knot", "wind speed, knot")?,
            temp: self.need("TEMP", "C", hl, path)?,
            dwpt: self.need("DWPT", "C", hl, path)?,
        })
    }

    /// Reads the data row `line` (1-based line `ln`): each value in the column it ends
    /// under, parsed and checked (pressure, temperatures).
    fn row(
        &self,
        line: &str,
        ln: u64,
        c: &WyomingColumns,
        path: &str,
    ) -> Result<WyomingRow, ProfileError> {
        let err = |message: String| error_at(path, Some(ln), message);
        let mut cells: Vec<Option<&str>> = vec![None; self.columns.len()];
        for (s, e, v) in tokens(line) {
            match self.value_column(s, e) {
                Some(k) if cells[k].is_none() => cells[k] = Some(v),
                _ => {
                    return Err(err(format!(
                        "'{v}' at columns {}-{} does not end where a column of the header ends (a shifted column?)",
                        s + 1,
                        e
                    )))
                }
            }
        }
        let value = |k: usize| -> Result<Option<f64>, ProfileError> {
            match cells[k] {
                None => Ok(None),
                Some(v) => match v.parse::<f64>() {
                    Ok(x) if x.is_finite() => Ok(Some(x)),
                    _ => Err(err(format!(
                        "column {}: '{v}' is not a number",
                        self.columns[k].0
                    ))),
                },
            }
        };
        let optional = |k: Option<usize>| match k {
            Some(k) => value(k),
            None => Ok(None),
        };
        let row = WyomingRow {
            pres: value(c.pres)?,
            hght: value(c.hght)?,
            drct: value(c.drct)?,
            sknt: value(c.sknt)?,
            temp: optional(c.temp)?,
            dwpt: optional(c.dwpt)?,
        };
        if let Some(p) = row.pres {
            if !(p > 0.0 && p <= 1100.0) {
                return Err(err(format!(
                    "PRES = {p} hPa is not a pressure of the atmosphere (0 to 1,100 hPa)"
                )));
            }
        }
        for (name, t) in [("TEMP", row.temp), ("DWPT", row.dwpt)] {
            if let Some(t) = t {
                if !(-150.0..=60.0).contains(&t) {
                    return Err(err(format!("{name} = {t} C is outside -150 to 60 C")));
                }
            }
        }
        Ok(row)
    }
}

/// The station and the date from the title: the line above the header naming the
/// observations, else the first non-empty line above it that is not a rule.
fn site_and_date(above_header: &[std::borrow::Cow<'_, str>]) -> (Option<String>, Option<String>) {
    let above = || above_header.iter().map(|l| l.trim());
    let title = above()
        .find(|l| l.contains(" Observations at "))
        .or_else(|| above().find(|l| !l.is_empty() && !l.starts_with("---")))
        .unwrap_or("");
    match title.split_once(" Observations at ") {
        Some((s, d)) => (Some(s.trim().to_string()), Some(iso_date(d.trim()))),
        None if !title.is_empty() => (Some(title.to_string()), None),
        None => (None, None),
    }
}

/// An empty Wyoming sounding named `default_name`, of the station `site` at `date`.
fn empty_sounding(default_name: &str, site: Option<String>, date: Option<String>) -> RawSounding {
    RawSounding {
        format: SoundingFormat::Wyoming,
        metadata: ProfileMetadata {
            name: default_name.to_string(),
            site: site.clone(),
            date,
            source: Some(format!(
                "University of Wyoming upper-air sounding, TEXT:LIST{}",
                site.map(|s| format!(" (station {s})")).unwrap_or_default()
            )),
            method: Some(
                "radiosonde, mandatory and significant levels; heights geopotential above mean sea level, winds in knots".into(),
            ),
        },
        heights: HeightKind::GeopotentialMsl,
        levels: vec![],
        levels_in_file: 0,
        dropped: vec![],
        file_elevation: None,
        notes: vec![],
    }
}

/// Parses a Wyoming TEXT:LIST sounding; `path` names it in messages.
pub fn parse(text: &str, path: &str, default_name: &str) -> Result<RawSounding, ProfileError> {
    let lines: Vec<std::borrow::Cow<'_, str>> = text.lines().map(strip_tags).collect();
    let header_index = lines
        .iter()
        .position(|l| {
            let t: Vec<&str> = l.split_whitespace().collect();
            t.contains(&"PRES") && t.contains(&"HGHT")
        })
        .ok_or_else(|| {
            error_at(
                path,
                None,
                "no University of Wyoming table header (a line naming PRES and HGHT)".into(),
            )
        })?;
    let hl = header_index as u64 + 1;
    let units_line = lines.get(header_index + 1).ok_or_else(|| {
        error_at(
            path,
            Some(hl),
            "the table header is the last line: no units line and no data".into(),
        )
    })?;
    let table = Table::read(&lines[header_index], units_line, hl, path)?;
    let columns = table.wyoming_columns(hl, path)?;
    let (site, date) = site_and_date(&lines[..header_index]);
    let mut raw = empty_sounding(default_name, site, date);
    if columns.temp.is_none() {
        raw.notes
            .push("no TEMP column: no thermodynamic levels".into());
    }
    let mut i = header_index + 2;
    // rules below the units line
    while i < lines.len() && lines[i].trim().starts_with("---") {
        i += 1;
    }
    let first_data_line = i as u64 + 1;
    let (end, surface) = read_levels(&lines, i, &table, &columns, path, &mut raw)?;
    check_table_is_whole(&lines, end, path)?;
    if raw.levels_in_file == 0 {
        return Err(error_at(
            path,
            Some(first_data_line),
            "the table has no data rows".into(),
        ));
    }
    read_station_elevation(&lines, end, path, &mut raw)?;
    if raw.file_elevation.is_none() {
        if let Some((h, ln)) = surface {
            raw.file_elevation = Some((h, format!("the station's first level, line {ln}")));
        }
    }
    Ok(raw)
}

/// Refuses a table that the line at index `end` cut short: after it, a second table
/// header (two soundings in one file: each its own file) or more data rows (a blank line, a
/// comment or a repeated header in the middle of the table). A table is read whole or not
/// at all.
fn check_table_is_whole(
    lines: &[std::borrow::Cow<'_, str>],
    end: usize,
    path: &str,
) -> Result<(), ProfileError> {
    let cut = end as u64 + 1;
    for (k, line) in lines.iter().enumerate().skip(end + 1) {
        let t: Vec<&str> = line.split_whitespace().collect();
        let ln = k as u64 + 1;
        if t.contains(&"PRES") && t.contains(&"HGHT") {
            return Err(error_at(
                path,
                Some(ln),
                format!(
                    "a second table header (the first table ended at line {cut}): two \
                     soundings in one file; give each its own file"
                ),
            ));
        }
        let numbers = t.iter().take_while(|w| w.parse::<f64>().is_ok()).count();
        if numbers >= 2 && numbers == t.len() {
            return Err(error_at(
                path,
                Some(cut),
                format!(
                    "the table stops here ({}) but its rows go on at line {ln}: a table is \
                     read whole or not at all; remove this line",
                    if lines[end].trim().is_empty() {
                        "a blank line".to_string()
                    } else {
                        format!("'{}'", crate::io::shorten(lines[end].trim()))
                    }
                ),
            ));
        }
    }
    Ok(())
}

/// Reads the data rows from line index `start` into `raw` until the table ends (a blank
/// line or one beginning with a letter); returns the index where it ended and the first
/// level with a height and a temperature (the surface: its height and line).
fn read_levels(
    lines: &[std::borrow::Cow<'_, str>],
    start: usize,
    table: &Table,
    columns: &WyomingColumns,
    path: &str,
    raw: &mut RawSounding,
) -> Result<(usize, Option<(f64, u64)>), ProfileError> {
    let mut i = start;
    let mut surface: Option<(f64, u64)> = None;
    while i < lines.len() {
        let line = &lines[i];
        let ln = i as u64 + 1;
        i += 1;
        let t = line.trim();
        if t.is_empty() || t.starts_with(|c: char| c.is_alphabetic()) {
            i -= 1;
            break;
        }
        if t.starts_with("---") {
            continue;
        }
        raw.levels_in_file += 1;
        let row = table.row(line, ln, columns, path)?;
        let Some(h) = row.hght else {
            raw.dropped
                .push((Location::Line(ln), "no height (blank HGHT)".into()));
            continue;
        };
        if surface.is_none() && row.temp.is_some() {
            surface = Some((h, ln));
        }
        let (Some(d), Some(s)) = (row.drct, row.sknt) else {
            raw.dropped
                .push((Location::Line(ln), "no wind (blank DRCT or SKNT)".into()));
            continue;
        };
        if !(0.0..=360.0).contains(&d) {
            return Err(error_at(
                path,
                Some(ln),
                format!("DRCT = {d}: a direction must be within 0 to 360 degrees"),
            ));
        }
        if !(0.0..=300.0).contains(&s) {
            return Err(error_at(
                path,
                Some(ln),
                format!("SKNT = {s} knot is not a wind speed (0 to 300 knot)"),
            ));
        }
        let (east, north) = components_from_direction(s * KNOT, d);
        raw.levels.push(RawLevel::from_met_units(
            Location::Line(ln),
            h,
            (east, north),
            row.pres,
            row.temp,
            row.dwpt,
        ));
    }
    Ok((i, surface))
}

/// Reads the station information block's `Station elevation:` (from line index `start`)
/// into `raw`'s file elevation.
fn read_station_elevation(
    lines: &[std::borrow::Cow<'_, str>],
    start: usize,
    path: &str,
    raw: &mut RawSounding,
) -> Result<(), ProfileError> {
    for (k, line) in lines.iter().enumerate().skip(start) {
        if let Some((key, v)) = line.split_once(':') {
            if key.trim() == "Station elevation" {
                let e: f64 = v.trim().parse().map_err(|_| {
                    error_at(
                        path,
                        Some(k as u64 + 1),
                        format!("Station elevation: '{}' is not a number", v.trim()),
                    )
                })?;
                raw.file_elevation =
                    Some((e, format!("the file's Station elevation, line {}", k + 1)));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates_and_tags() {
        assert_eq!(iso_date("12Z 22 May 2011"), "2011-05-22 12:00 UTC");
        assert_eq!(iso_date("whenever"), "whenever");
        assert_eq!(strip_tags("<PRE>  966.0</PRE>"), "  966.0");
    }
}
