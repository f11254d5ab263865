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

/// Parses a Wyoming TEXT:LIST sounding; `path` names it in messages.
pub fn parse(text: &str, path: &str, default_name: &str) -> Result<RawSounding, ProfileError> {
    let err = |line: Option<u64>, message: String| ProfileError {
        path: path.to_string(),
        line,
        message,
    };
    let lines: Vec<std::borrow::Cow<'_, str>> = text.lines().map(strip_tags).collect();
    let header_index = lines
        .iter()
        .position(|l| {
            let t: Vec<&str> = l.split_whitespace().collect();
            t.contains(&"PRES") && t.contains(&"HGHT")
        })
        .ok_or_else(|| {
            err(
                None,
                "no University of Wyoming table header (a line naming PRES and HGHT)".into(),
            )
        })?;
    let hl = header_index as u64 + 1;
    // columns: (name, start, end) with start the previous column's end
    let mut columns: Vec<(String, usize, usize)> = Vec::new();
    let mut prev_end = 0;
    for (_, end, name) in tokens(&lines[header_index]) {
        columns.push((name.to_string(), prev_end, end));
        prev_end = end;
    }
    let find = |name: &str| columns.iter().position(|c| c.0 == name);
    // a unit lies inside its column; a value ends exactly where its column ends
    let column_of = |start: usize, end: usize| {
        columns
            .iter()
            .position(|c| end > c.1 && end <= c.2)
            .filter(|&k| start >= columns[k].1)
    };
    let value_column = |start: usize, end: usize| {
        columns
            .iter()
            .position(|c| end == c.2)
            .filter(|&k| start >= columns[k].1)
    };
    // the units line
    let units_line = lines.get(header_index + 1).ok_or_else(|| {
        err(
            Some(hl),
            "the table header is the last line: no units line and no data".into(),
        )
    })?;
    let mut units = vec![String::new(); columns.len()];
    for (s, e, u) in tokens(units_line) {
        if u.starts_with("---") {
            return Err(err(
                Some(hl + 1),
                "no units line below the table header (PRES hPa, HGHT m, ...)".into(),
            ));
        }
        match column_of(s, e) {
            Some(k) => units[k] = u.to_string(),
            None => {
                return Err(err(
                    Some(hl + 1),
                    format!("unit '{u}' is not under a column of the header"),
                ))
            }
        }
    }
    let need = |name: &str, unit: &str| -> Result<Option<usize>, ProfileError> {
        match find(name) {
            None => Ok(None),
            Some(k) if units[k] == unit => Ok(Some(k)),
            Some(k) => Err(err(
                Some(hl + 1),
                format!("column {name} is in '{}', expected '{unit}'", units[k]),
            )),
        }
    };
    let missing =
        |name: &str, what: &str| err(Some(hl), format!("the table has no {name} column ({what})"));
    let c_pres = need("PRES", "hPa")?.ok_or_else(|| missing("PRES", "pressure, hPa"))?;
    let c_hght = need("HGHT", "m")?.ok_or_else(|| missing("HGHT", "geopotential height, m"))?;
    let c_drct = need("DRCT", "deg")?.ok_or_else(|| missing("DRCT", "wind direction, deg"))?;
    let c_sknt = need("SKNT", "knot")?.ok_or_else(|| missing("SKNT", "wind speed, knot"))?;
    let c_temp = need("TEMP", "C")?;
    let c_dwpt = need("DWPT", "C")?;

    // title: the line above the header naming the observations, else the first non-empty
    // line above it that is not a rule
    let above = || lines[..header_index].iter().map(|l| l.trim());
    let title = above()
        .find(|l| l.contains(" Observations at "))
        .or_else(|| above().find(|l| !l.is_empty() && !l.starts_with("---")))
        .unwrap_or("");
    let (site, date) = match title.split_once(" Observations at ") {
        Some((s, d)) => (Some(s.trim().to_string()), Some(iso_date(d.trim()))),
        None if !title.is_empty() => (Some(title.to_string()), None),
        None => (None, None),
    };

    let mut raw = RawSounding {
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
    };
    if c_temp.is_none() {
        raw.notes
            .push("no TEMP column: no thermodynamic levels".into());
    }

    let mut i = header_index + 2;
    // rules below the units line
    while i < lines.len() && lines[i].trim().starts_with("---") {
        i += 1;
    }
    let first_data_line = i as u64 + 1;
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
        let mut cells: Vec<Option<&str>> = vec![None; columns.len()];
        for (s, e, v) in tokens(line) {
            match value_column(s, e) {
                Some(k) if cells[k].is_none() => cells[k] = Some(v),
                _ => {
                    return Err(err(
                        Some(ln),
                        format!(
                            "'{v}' at columns {}-{} does not end where a column of the header ends (a shifted column?)",
                            s + 1,
                            e
                        ),
                    ))
                }
            }
        }
        let value = |k: usize| -> Result<Option<f64>, ProfileError> {
            match cells[k] {
                None => Ok(None),
                Some(v) => match v.parse::<f64>() {
                    Ok(x) if x.is_finite() => Ok(Some(x)),
                    _ => Err(err(
                        Some(ln),
                        format!("column {}: '{v}' is not a number", columns[k].0),
                    )),
                },
            }
        };
        let (pres, hght, drct, sknt) = (
            value(c_pres)?,
            value(c_hght)?,
            value(c_drct)?,
            value(c_sknt)?,
        );
        let temp = match c_temp {
            Some(k) => value(k)?,
            None => None,
        };
        let dwpt = match c_dwpt {
            Some(k) => value(k)?,
            None => None,
        };
        if let Some(p) = pres {
            if !(p > 0.0 && p <= 1100.0) {
                return Err(err(
                    Some(ln),
                    format!("PRES = {p} hPa is not a pressure of the atmosphere (0 to 1,100 hPa)"),
                ));
            }
        }
        for (name, t) in [("TEMP", temp), ("DWPT", dwpt)] {
            if let Some(t) = t {
                if !(-150.0..=60.0).contains(&t) {
                    return Err(err(
                        Some(ln),
                        format!("{name} = {t} C is outside -150 to 60 C"),
                    ));
                }
            }
        }
        let Some(h) = hght else {
            raw.dropped
                .push((Location::Line(ln), "no height (blank HGHT)".into()));
            continue;
        };
        if surface.is_none() && temp.is_some() {
            surface = Some((h, ln));
        }
        let (Some(d), Some(s)) = (drct, sknt) else {
            raw.dropped
                .push((Location::Line(ln), "no wind (blank DRCT or SKNT)".into()));
            continue;
        };
        if !(0.0..=360.0).contains(&d) {
            return Err(err(
                Some(ln),
                format!("DRCT = {d}: a direction must be within 0 to 360 degrees"),
            ));
        }
        if !(0.0..=300.0).contains(&s) {
            return Err(err(
                Some(ln),
                format!("SKNT = {s} knot is not a wind speed (0 to 300 knot)"),
            ));
        }
        let (east, north) = components_from_direction(s * KNOT, d);
        raw.levels.push(RawLevel::from_met_units(
            Location::Line(ln),
            h,
            (east, north),
            pres,
            temp,
            dwpt,
        ));
    }
    if raw.levels_in_file == 0 {
        return Err(err(
            Some(first_data_line),
            "the table has no data rows".into(),
        ));
    }
    // the station information block, if any
    for (k, line) in lines.iter().enumerate().skip(i) {
        if let Some((key, v)) = line.split_once(':') {
            if key.trim() == "Station elevation" {
                let e: f64 = v.trim().parse().map_err(|_| {
                    err(
                        Some(k as u64 + 1),
                        format!("Station elevation: '{}' is not a number", v.trim()),
                    )
                })?;
                raw.file_elevation =
                    Some((e, format!("the file's Station elevation, line {}", k + 1)));
            }
        }
    }
    if raw.file_elevation.is_none() {
        if let Some((h, ln)) = surface {
            raw.file_elevation = Some((h, format!("the station's first level, line {ln}")));
        }
    }
    Ok(raw)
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
