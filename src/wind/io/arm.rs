//! ARM `sondewnpn` radiosonde files (netCDF-3, classic or 64-bit offset), read with the
//! pure-Rust `netcdf3` crate.
//!
//! One level per record along the `time` dimension. Used variables (float or double, one
//! dimension, all of the same length):
//!
//! | variable | units | use |
//! |---|---|---|
//! | `alt` | m | geometric altitude above mean sea level (required) |
//! | `u_wind`, `v_wind` | m/s | east and north wind components, toward (required) |
//! | `pres` | hPa | pressure (optional) |
//! | `tdry` | C | temperature (optional; with `pres` the sounding's atmosphere) |
//! | `dp` | C | dew point (optional; the humidity) |
//!
//! A value equal to the variable's `missing_value` (or `_FillValue`, default -9999) or not
//! finite is blank. Each used variable's `qc_<name>` integer companion is read where
//! present: a nonzero flag with any bit that the file assesses as `Bad` (the variable's
//! `bit_N_assessment` or the global `qc_bit_N_assessment`; a bit without an assessment
//! counts as bad) drops the level; bits assessed `Indeterminate` (for example "difference
//! from the previous value exceeds valid_delta") keep it and are counted in the report.
//! The `qc_time` and `qc_asc` flags concern the sampling interval and the ascent rate, not
//! the values lvwind uses, and are not applied. The pad elevation is the first good `alt`
//! (the launch level). Site, time (`base_time` + `time_offset`), datastream and sonde
//! serial go into the profile's metadata.

use super::{HeightKind, Location, RawLevel, RawSounding, SoundingFormat};
use crate::wind::{ProfileError, ProfileMetadata};
use netcdf3::{DataSet, DataType, DataVector, FileReader};

/// The wind and thermodynamic variables lvwind reads, with their accepted units.
const VARIABLES: [(&str, &[&str], bool); 6] = [
    ("alt", &["m", "meters above Mean Sea Level"], true),
    ("u_wind", &["m/s"], true),
    ("v_wind", &["m/s"], true),
    ("pres", &["hPa", "mb"], false),
    ("tdry", &["C", "degC"], false),
    ("dp", &["C", "degC"], false),
];

fn type_name(t: DataType) -> &'static str {
    match t {
        DataType::I8 => "byte",
        DataType::U8 => "char",
        DataType::I16 => "short",
        DataType::I32 => "int",
        DataType::F32 => "float",
        DataType::F64 => "double",
    }
}

/// Civil date (year, month, day) of a day count since 1970-01-01 (H. Hinnant's algorithm).
fn civil_from_days(z: i64) -> (i64, u32, u32) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let y = yoe + era * 400;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    (if m <= 2 { y + 1 } else { y }, m, d)
}

/// "YYYY-MM-DD hh:mm:ss UTC" of `seconds` since 1970-01-01 00:00 UTC.
pub fn utc_text(seconds: f64) -> String {
    let s = seconds.floor() as i64;
    let (y, m, d) = civil_from_days(s.div_euclid(86_400));
    let r = s.rem_euclid(86_400);
    format!(
        "{y:04}-{m:02}-{d:02} {:02}:{:02}:{:02} UTC",
        r / 3600,
        (r / 60) % 60,
        r % 60
    )
}

struct Reader<'a> {
    reader: FileReader,
    path: &'a str,
    file_len: usize,
}

impl Reader<'_> {
    fn err(&self, message: String) -> ProfileError {
        ProfileError {
            path: self.path.to_string(),
            line: None,
            message,
        }
    }

    fn ds(&self) -> &DataSet {
        self.reader.data_set()
    }

    /// The data of variable `name`, after checking that the file can hold it.
    fn read(&mut self, name: &str) -> Result<DataVector, ProfileError> {
        let var = self
            .ds()
            .get_var(name)
            .ok_or_else(|| self.err(format!("variable '{name}' is missing")))?;
        let bytes = var.len().saturating_mul(var.data_type().size_of());
        if bytes > self.file_len {
            return Err(self.err(format!(
                "variable '{name}': the header declares {} values ({bytes} bytes), more than the file's {} bytes (truncated or corrupt file)",
                var.len(),
                self.file_len
            )));
        }
        self.reader.read_var(name).map_err(|e| {
            self.err(format!(
                "variable '{name}': cannot read its data ({}): the file is truncated or corrupt",
                match e {
                    netcdf3::ReadError::IOErrorKind(k) => format!("{k:?}"),
                    e => e.to_string(),
                }
            ))
        })
    }

    /// Variable `name` as f64 values (float or double only), of length `n` if given.
    fn floats(&mut self, name: &str, n: Option<usize>) -> Result<Vec<f64>, ProfileError> {
        let var = self
            .ds()
            .get_var(name)
            .ok_or_else(|| self.err(format!("variable '{name}' is missing")))?;
        let t = var.data_type();
        if !matches!(t, DataType::F32 | DataType::F64) {
            return Err(self.err(format!(
                "variable '{name}' is of type {}; lvwind expects float or double",
                type_name(t)
            )));
        }
        if var.num_dims() != 1 {
            return Err(self.err(format!(
                "variable '{name}' has {} dimensions; lvwind expects one (time)",
                var.num_dims()
            )));
        }
        if let Some(n) = n {
            if var.len() != n {
                return Err(self.err(format!(
                    "variable '{name}' has {} values but 'alt' has {n}",
                    var.len()
                )));
            }
        }
        Ok(match self.read(name)? {
            DataVector::F32(v) => v.into_iter().map(f64::from).collect(),
            DataVector::F64(v) => v,
            _ => unreachable!("type checked above"),
        })
    }

    /// Integer flags of `name` (byte, short or int) of length `n`.
    fn flags(&mut self, name: &str, n: usize) -> Result<Vec<i64>, ProfileError> {
        let var = self.ds().get_var(name).expect("checked by the caller");
        let t = var.data_type();
        if var.len() != n {
            return Err(self.err(format!(
                "variable '{name}' has {} values but 'alt' has {n}",
                var.len()
            )));
        }
        Ok(match self.read(name)? {
            DataVector::I8(v) => v.into_iter().map(i64::from).collect(),
            DataVector::I16(v) => v.into_iter().map(i64::from).collect(),
            DataVector::I32(v) => v.into_iter().map(i64::from).collect(),
            _ => {
                return Err(self.err(format!(
                    "variable '{name}' is of type {}; a QC flag must be an integer",
                    type_name(t)
                )))
            }
        })
    }

    fn missing_value(&self, name: &str) -> f64 {
        let ds = self.ds();
        for a in ["missing_value", "_FillValue"] {
            if let Some(v) = ds.get_var_attr_f32(name, a).and_then(|v| v.first()) {
                return f64::from(*v);
            }
            if let Some(v) = ds.get_var_attr_f64(name, a).and_then(|v| v.first()) {
                return *v;
            }
        }
        -9999.0
    }

    fn text_attr(&self, var: Option<&str>, name: &str) -> Option<String> {
        let s = match var {
            Some(v) => self.ds().get_var_attr_as_string(v, name),
            None => self.ds().get_global_attr_as_string(name),
        }?;
        let s = s.trim_matches(char::from(0)).trim().to_string();
        (!s.is_empty()).then_some(s)
    }

    /// The bits (1-based) of a QC variable that the file assesses as bad (no assessment: bad).
    fn bad_bits(&self, qc_name: &str) -> u64 {
        let mut mask = 0u64;
        for bit in 1..=32u32 {
            let key = format!("bit_{bit}_assessment");
            let assessment = self
                .text_attr(Some(qc_name), &key)
                .or_else(|| self.text_attr(None, &format!("qc_{key}")));
            let bad = !matches!(assessment.as_deref(), Some(a) if a.eq_ignore_ascii_case("indeterminate"));
            if bad {
                mask |= 1 << (bit - 1);
            }
        }
        mask
    }
}

/// An error of the file `path` (not on a line).
fn file_error(path: &str, message: String) -> ProfileError {
    ProfileError {
        path: path.to_string(),
        line: None,
        message,
    }
}

/// Opens the bytes of a netCDF-3 file (classic or 64-bit offset); an error says what
/// else it is (netCDF-4, CDF-5, not netCDF) or that its header is unreadable.
fn open(bytes: Vec<u8>, path: &str) -> Result<Reader<'_>, ProfileError> {
    let err = |message: String| file_error(path, message);
    if bytes.starts_with(b"\x89HDF") {
        return Err(err(
            "a netCDF-4 (HDF5) file: lvwind reads netCDF-3 (convert it with `nccopy -k classic`)"
                .into(),
        ));
    }
    if !(bytes.starts_with(b"CDF\x01") || bytes.starts_with(b"CDF\x02")) {
        return Err(err(if bytes.starts_with(b"CDF\x05") {
            "a CDF-5 (64-bit data) netCDF file: lvwind reads netCDF-3 classic or 64-bit offset"
                .into()
        } else {
            "not a netCDF-3 file (it does not begin with the bytes CDF\\x01 or CDF\\x02)".into()
        }));
    }
    let file_len = bytes.len();
    // the counts of the header against the file's size, before the reader allocates by them
    check_header_counts(&bytes).map_err(|m| err(format!("corrupt netCDF-3 header: {m}")))?;
    let opened = std::panic::catch_unwind(move || {
        FileReader::open_seek_read(path, Box::new(std::io::Cursor::new(bytes)))
    });
    let reader = match opened {
        Ok(Ok(r)) => r,
        Ok(Err(e)) => {
            return Err(err(format!(
                "unreadable netCDF-3 header ({}): the file is truncated or corrupt",
                match e {
                    netcdf3::ReadError::IOErrorKind(k) => format!("{k:?}"),
                    e => e.to_string().chars().take(200).collect(),
                }
            )))
        }
        Err(_) => return Err(err("unreadable netCDF-3 header: the file is corrupt".into())),
    };
    Ok(Reader {
        reader,
        path,
        file_len,
    })
}

/// Walks the header of a netCDF-3 file (`CDF\x01` or `CDF\x02`, the layout of the netCDF
/// classic format specification: the dimension, global attribute and variable lists) and
/// checks every count against the bytes left in the file before anything is allocated by
/// it: a header that claims 2^31 dimensions in a file of a few kilobytes is refused, not
/// handed to the reader (whose allocation of 64 GB would abort the program).
fn check_header_counts(b: &[u8]) -> Result<(), String> {
    let offset64 = b.get(3) == Some(&2);
    let mut pos = 8usize; // magic and the number of records
    let word = |pos: &mut usize| -> Result<u64, String> {
        let w = b
            .get(*pos..*pos + 4)
            .ok_or_else(|| format!("it ends at byte {} inside the header", b.len()))?;
        *pos += 4;
        Ok(u32::from_be_bytes([w[0], w[1], w[2], w[3]]) as u64)
    };
    let skip = |pos: &mut usize, n: u64, what: &str| -> Result<(), String> {
        let padded = n.div_ceil(4) * 4;
        if padded > (b.len() - (*pos).min(b.len())) as u64 {
            return Err(format!(
                "{what} of {n} bytes at byte {} runs past the end of the file ({} bytes)",
                *pos,
                b.len()
            ));
        }
        *pos += padded as usize;
        Ok(())
    };
    let count = |pos: &mut usize, tag: u64, what: &str, smallest: u64| -> Result<u64, String> {
        let (t, n) = (word(pos)?, word(pos)?);
        if t == 0 && n == 0 {
            return Ok(0);
        }
        if t != tag {
            return Err(format!(
                "the {what} list has the tag {t:#x} at byte {}",
                *pos - 8
            ));
        }
        let left = (b.len() - (*pos).min(b.len())) as u64;
        if n.saturating_mul(smallest) > left {
            return Err(format!(
                "it claims {n} {what}s, more than the {left} bytes left in the file can hold"
            ));
        }
        Ok(n)
    };
    let attributes = |pos: &mut usize| -> Result<(), String> {
        for _ in 0..count(pos, 0x0C, "attribute", 12)? {
            let name = word(pos)?;
            skip(pos, name, "an attribute's name")?;
            let size = match word(pos)? {
                1 | 2 => 1,
                3 => 2,
                4 | 5 => 4,
                6 => 8,
                t => return Err(format!("an attribute of the unknown type {t}")),
            };
            let n = word(pos)?;
            skip(pos, n * size, "an attribute's values")?;
        }
        Ok(())
    };
    for _ in 0..count(&mut pos, 0x0A, "dimension", 8)? {
        let name = word(&mut pos)?;
        skip(&mut pos, name, "a dimension's name")?;
        word(&mut pos)?;
    }
    attributes(&mut pos)?;
    for _ in 0..count(&mut pos, 0x0B, "variable", 28)? {
        let name = word(&mut pos)?;
        skip(&mut pos, name, "a variable's name")?;
        let dims = word(&mut pos)?;
        skip(&mut pos, dims * 4, "a variable's dimensions")?;
        attributes(&mut pos)?;
        word(&mut pos)?; // type
        word(&mut pos)?; // size
        skip(
            &mut pos,
            if offset64 { 8 } else { 4 },
            "a variable's offset",
        )?;
    }
    Ok(())
}

/// The variables of [`VARIABLES`] as read: at each level the value (NaN where missing),
/// None for a variable the file does not have; its QC flags and the mask of the bits
/// assessed bad, where it has a QC variable; notes on levels kept though flagged.
struct ArmVariables {
    /// Levels in the file.
    n: usize,
    values: Vec<Option<Vec<f64>>>,
    bad: Vec<Option<(Vec<i64>, u64)>>,
    notes: Vec<String>,
}

impl ArmVariables {
    /// Reads every variable of [`VARIABLES`] (the required ones must be there) with its
    /// unit checked and its QC flags.
    fn read(r: &mut Reader<'_>, path: &str) -> Result<ArmVariables, ProfileError> {
        let err = |message: String| file_error(path, message);
        for (name, _, required) in VARIABLES {
            if required && !r.ds().has_var(name) {
                return Err(err(format!(
                    "variable '{name}' is missing (an ARM sondewnpn file has alt, u_wind and v_wind)"
                )));
            }
        }
        let alt = r.floats("alt", None)?;
        let n = alt.len();
        let mut out = ArmVariables {
            n,
            values: Vec::new(),
            bad: Vec::new(),
            notes: Vec::new(),
        };
        for (name, unit_names, _) in VARIABLES {
            if !r.ds().has_var(name) {
                out.values.push(None);
                out.bad.push(None);
                continue;
            }
            let unit = r.text_attr(Some(name), "units").unwrap_or_default();
            if !unit_names.contains(&unit.as_str()) {
                return Err(err(format!(
                    "variable '{name}' is in '{unit}', expected {}",
                    unit_names.join(" or ")
                )));
            }
            let mut v = if name == "alt" {
                alt.clone()
            } else {
                r.floats(name, Some(n))?
            };
            let missing = r.missing_value(name);
            for x in v.iter_mut() {
                if *x == missing || !x.is_finite() {
                    *x = f64::NAN;
                }
            }
            out.values.push(Some(v));
            let qc = format!("qc_{name}");
            let flags = if r.ds().has_var(&qc) {
                Some(out.read_qc(r, &qc, n)?)
            } else {
                None
            };
            out.bad.push(flags);
        }
        Ok(out)
    }

    /// Reads the QC variable `qc` (flags and the bad bits' mask), noting the levels
    /// flagged Indeterminate only.
    fn read_qc(
        &mut self,
        r: &mut Reader<'_>,
        qc: &str,
        n: usize,
    ) -> Result<(Vec<i64>, u64), ProfileError> {
        let flags = r.flags(qc, n)?;
        let mask = r.bad_bits(qc);
        let indeterminate = flags
            .iter()
            .filter(|&&f| f != 0 && (f as u64) & mask == 0)
            .count();
        if indeterminate > 0 {
            self.notes.push(format!(
                "{qc}: {indeterminate} level(s) flagged Indeterminate only, kept"
            ));
        }
        Ok((flags, mask))
    }

    /// The value of variable `k` (in [`VARIABLES`]) at level `i`, if present and finite.
    fn value(&self, k: usize, i: usize) -> Option<f64> {
        self.values[k]
            .as_ref()
            .map(|v| v[i])
            .filter(|x| x.is_finite())
    }

    /// The QC variable that flags level `i` bad, if any.
    fn flagged_bad(&self, i: usize) -> Option<&'static str> {
        VARIABLES
            .iter()
            .enumerate()
            .find_map(|(k, (name, _, _))| match &self.bad[k] {
                Some((flags, mask)) if flags[i] != 0 && (flags[i] as u64) & mask != 0 => {
                    Some(*name)
                }
                _ => None,
            })
    }
}

/// Parses the bytes of an ARM `sondewnpn` netCDF-3 file; `path` names it in messages.
pub fn parse(bytes: Vec<u8>, path: &str, default_name: &str) -> Result<RawSounding, ProfileError> {
    let mut r = open(bytes, path)?;
    let vars = ArmVariables::read(&mut r, path)?;
    let n = vars.n;
    let mut raw = RawSounding {
        format: SoundingFormat::Arm,
        metadata: metadata(&mut r, default_name),
        heights: HeightKind::GeometricMsl,
        levels: Vec::with_capacity(n),
        levels_in_file: n,
        dropped: vec![],
        file_elevation: None,
        notes: vars.notes.clone(),
    };
    for i in 0..n {
        read_level(&vars, i, path, &mut raw)?;
    }
    Ok(raw)
}

/// Adds the level `i` of `vars` to `raw` (or to its dropped levels: flagged bad by a QC
/// variable, or a blank height or wind); a wind, pressure or temperature out of range is
/// an error naming the record. The first level kept is the launch level.
fn read_level(
    vars: &ArmVariables,
    i: usize,
    path: &str,
    raw: &mut RawSounding,
) -> Result<(), ProfileError> {
    if let Some(name) = vars.flagged_bad(i) {
        raw.dropped
            .push((Location::Record(i), format!("flagged bad by qc_{name}")));
        return Ok(());
    }
    let val = |k: usize| vars.value(k, i);
    let (Some(h), Some(u), Some(v)) = (val(0), val(1), val(2)) else {
        let blank = if val(0).is_none() {
            "alt"
        } else {
            "u_wind/v_wind"
        };
        raw.dropped.push((
            Location::Record(i),
            format!("blank {blank} (missing value)"),
        ));
        return Ok(());
    };
    let level_err = |m: String| file_error(path, format!("record {i}: {m}"));
    if u.abs() > 150.0 || v.abs() > 150.0 {
        return Err(level_err(format!(
            "u_wind = {u}, v_wind = {v} m/s is not a wind (over 150 m/s)"
        )));
    }
    let (p, t, td) = (val(3), val(4), val(5));
    if let Some(p) = p {
        if !(p > 0.0 && p <= 1100.0) {
            return Err(level_err(format!(
                "pres = {p} hPa is outside 0 to 1,100 hPa"
            )));
        }
    }
    for (name, t) in [("tdry", t), ("dp", td)] {
        if let Some(t) = t {
            if !(-150.0..=60.0).contains(&t) {
                return Err(level_err(format!("{name} = {t} C is outside -150 to 60 C")));
            }
        }
    }
    if raw.file_elevation.is_none() {
        raw.file_elevation = Some((h, format!("the ARM launch level (alt at record {i})")));
    }
    raw.levels.push(RawLevel::from_met_units(
        Location::Record(i),
        h,
        (u, v),
        p,
        t,
        td,
    ));
    Ok(())
}

/// The profile's metadata from the file's global attributes, position and time.
fn metadata(r: &mut Reader<'_>, default_name: &str) -> ProfileMetadata {
    let first = |r: &mut Reader<'_>, name: &str| -> Option<f64> {
        if !r.ds().has_var(name) {
            return None;
        }
        let v = match r.read(name).ok()? {
            DataVector::F32(v) => v.first().map(|x| f64::from(*x)),
            DataVector::F64(v) => v.first().copied(),
            DataVector::I32(v) => v.first().map(|x| f64::from(*x)),
            _ => None,
        };
        v.filter(|x| x.is_finite() && *x != -9999.0)
    };
    let (lat, lon) = (first(r, "lat"), first(r, "lon"));
    let position = match (lat, lon) {
        (Some(la), Some(lo)) => format!(
            " ({:.2} {}, {:.2} {})",
            la.abs(),
            if la >= 0.0 { "N" } else { "S" },
            lo.abs(),
            if lo >= 0.0 { "E" } else { "W" }
        ),
        _ => String::new(),
    };
    let site = match (
        r.text_attr(None, "site_id"),
        r.text_attr(None, "facility_id"),
    ) {
        (Some(s), Some(f)) => Some(format!("ARM {} {f}{position}", s.to_uppercase())),
        (Some(s), None) => Some(format!("ARM {}{position}", s.to_uppercase())),
        (None, Some(f)) => Some(format!("ARM {f}{position}")),
        (None, None) => (!position.is_empty()).then(|| format!("ARM site{position}")),
    };
    let date = match (first(r, "base_time"), first(r, "time_offset")) {
        (Some(b), Some(o)) => Some(utc_text(b + o)),
        (Some(b), None) => Some(utc_text(b)),
        _ => None,
    };
    let sonde_type = r.text_attr(None, "launch_status").and_then(|s| {
        s.split_whitespace()
            .find(|w| w.starts_with("RS") && w[2..].starts_with(|c: char| c.is_ascii_digit()))
            .map(str::to_string)
    });
    let mut source = format!(
        "ARM datastream {}",
        r.text_attr(None, "zeb_platform")
            .unwrap_or_else(|| "sondewnpn".into())
    );
    if let Some(d) = r.text_attr(None, "dod_version") {
        source.push_str(&format!(" ({d})"));
    }
    if let Some(s) = r.text_attr(None, "serial_number") {
        source.push_str(&format!(", radiosonde {s}"));
    }
    if let Some(t) = sonde_type {
        source.push_str(&format!(" {t}"));
    }
    ProfileMetadata {
        name: default_name.to_string(),
        site,
        date,
        source: Some(source),
        method: Some(
            "radiosonde, GPS winds, one level per record; ARM qc_* flags applied (levels flagged Bad dropped)".into(),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn epoch_seconds_to_civil_time() {
        // 2019-01-01 00:00:00 UTC is 1,546,300,800 s after the epoch (date -ud @1546300800)
        assert_eq!(
            utc_text(1_546_300_800.0 + 19_920.0),
            "2019-01-01 05:32:00 UTC"
        );
        assert_eq!(utc_text(0.0), "1970-01-01 00:00:00 UTC");
        assert_eq!(utc_text(951_782_400.0), "2000-02-29 00:00:00 UTC");
    }
}
