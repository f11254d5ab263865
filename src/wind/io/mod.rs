//! Readers of measured soundings in the formats they are published in, and the one loading
//! function every command uses for a profile file.
//!
//! | format | detected by | heights | winds | thermodynamics |
//! |---|---|---|---|---|
//! | lvwind CSV ([`csv`]) | anything else | geometric, above the pad | speed/direction or u/v | optional `pressure_*`, `temperature_*`, `dewpoint_*` columns |
//! | University of Wyoming TEXT:LIST ([`wyoming`]) | a header line with `PRES` and `HGHT` | `HGHT`, geopotential metres above mean sea level | `DRCT` (deg, from), `SKNT` (knots) | `PRES` (hPa), `TEMP`, `DWPT` (C) |
//! | ARM `sondewnpn` netCDF-3 ([`arm`]) | the bytes `CDF\x01` or `CDF\x02` | `alt`, geometric metres above mean sea level | `u_wind`, `v_wind` (m/s, toward) | `pres` (hPa), `tdry`, `dp` (C) |
//!
//! [`load_sounding`] reads any of them into a [`Sounding`]: the wind profile (altitudes above
//! the pad, SI), the levels as read, and a [`SoundingReport`] of what was done: levels
//! dropped (blank, flagged bad, below the pad, not ascending) with where, the altitude
//! reference, and the warnings of the quality checks. The rules, in the order applied:
//!
//! 1. **Heights to geometric**: a geopotential height H (m') becomes the geometric height
//!    z = r0 H / (r0 - H), r0 = 6,356.766 km (the US76 relation).
//! 2. **Altitude reference**: h = z - z_pad with z_pad from `--site-elevation` or, without
//!    it, the file's own: the ARM launch level (the first good `alt`), the Wyoming
//!    `Station elevation:` line or else the station's first level with a height and a
//!    temperature. Levels with h < 0 are dropped ("below the pad"), and with
//!    `--ramp-below M` those with h < M (the wind is then ramped linearly from zero at the
//!    pad to the first level kept, as the seed paper's profiles were).
//! 3. **Ascending only**: a level not higher than the highest level kept so far is dropped
//!    (a repeated level, or a balloon that sank a little); if the balloon sank more than
//!    [`MAX_SINK_M`] below its highest level the file is refused, naming the level (lvwind
//!    reads one ascent, not a descent).
//! 4. At least two levels must remain.
//!
//! Quality warnings (the profile is flown as read; nothing is altered):
//! gaps wider than [`MAX_GAP_M`] between levels (the flight interpolates linearly across
//! them), a first level more than [`MAX_FIRST_LEVEL_M`] above the pad (the wind is ramped
//! linearly to zero below it), a wind over [`SURFACE_WIND_M_S`] at the pad (the vehicle lifts
//! off into it at angles of attack the quasi-steady aerodynamics do not cover), and spikes: a level i whose vector wind differs from the mean
//! of its two neighbours by d > [`SPIKE_M_S`] with d / dz > [`SPIKE_SHEAR_PER_S`] (dz the
//! nearer neighbour's spacing) while the neighbours differ from each other by less than d.

pub mod arm;
pub mod csv;
mod sounding;
pub mod wyoming;

pub use sounding::{
    attach_air, level_wind, AltitudeReference, DroppedLevels, HeightKind, LoadOptions, Location,
    QualityWarning, RawLevel, RawSounding, Sounding, SoundingFormat, SoundingLevel, SoundingReport,
    MAX_FIRST_LEVEL_M, MAX_GAP_M, MAX_SINK_M, SPIKE_M_S, SPIKE_SHEAR_PER_S, SURFACE_WIND_M_S,
};

use crate::wind::{ProfileError, WindProfile};
use std::fmt::Write as _;
use std::path::Path;

/// What a file that no reader takes is, from its first bytes, when that can be told: a
/// netCDF file of an unknown version, another binary file, an HTML page (a saved error page
/// of a sounding archive). None: text that the CSV reader is to judge.
fn not_a_profile(bytes: &[u8]) -> Option<String> {
    if bytes.starts_with(b"CDF") {
        return Some(format!(
            "a netCDF file of an unknown version (byte 4 is {:#04x}): lvwind reads netCDF-3, \
             classic (CDF\\x01) or 64-bit offset (CDF\\x02)",
            bytes.get(3).copied().unwrap_or(0)
        ));
    }
    // a NUL among the first 8 bytes, where binary formats keep their magic numbers (a NUL
    // further in, or a UTF-16 or UTF-32 text with its mark, is the text reader's to name)
    let marked = [&b"\xff\xfe"[..], b"\xfe\xff", b"\x00\x00\xfe\xff"]
        .iter()
        .any(|m| bytes.starts_with(m));
    let head = &bytes[..bytes.len().min(4096)];
    if let Some(i) = head
        .iter()
        .take(8)
        .position(|b| *b == 0)
        .filter(|_| !marked)
    {
        let shown: Vec<String> = bytes.iter().take(4).map(|b| format!("{b:02x}")).collect();
        return Some(format!(
            "a binary file (a NUL byte at byte {}; it begins with the bytes {}), not a profile: \
             lvwind reads lvwind CSV, Wyoming TEXT:LIST and ARM netCDF-3",
            i + 1,
            shown.join(" ")
        ));
    }
    let text = String::from_utf8_lossy(head);
    let start = text
        .trim_start_matches('\u{feff}')
        .trim_start()
        .to_ascii_lowercase();
    if start.starts_with("<!doctype html") || start.starts_with("<html") {
        return Some(
            "an HTML page with no sounding table (no PRES and HGHT header): a saved error \
             page? For the University of Wyoming archive save the TEXT:LIST page"
                .into(),
        );
    }
    None
}

/// The format of a file from its first bytes: netCDF-3 magic is ARM, a text line that opens
/// with the columns `PRES HGHT` (within the first 60) is Wyoming, anything else is lvwind
/// CSV.
pub fn detect_format(bytes: &[u8]) -> SoundingFormat {
    if bytes.starts_with(b"CDF\x01")
        || bytes.starts_with(b"CDF\x02")
        || bytes.starts_with(b"CDF\x05")
    {
        return SoundingFormat::Arm;
    }
    if bytes.starts_with(b"\x89HDF") {
        // netCDF-4 is refused by the ARM reader with its own message
        return SoundingFormat::Arm;
    }
    let head = &bytes[..bytes.len().min(8192)];
    let text = String::from_utf8_lossy(head);
    for line in text.lines().take(60) {
        let t: Vec<&str> = line.split_whitespace().collect();
        // the TEXT:LIST header line opens with these two columns (a text that merely
        // names them, as profiles/real/README.md does, is not a sounding)
        if t.first() == Some(&"PRES") && t.get(1) == Some(&"HGHT") {
            return SoundingFormat::Wyoming;
        }
    }
    SoundingFormat::Csv
}

fn error(path: &str, location: Option<Location>, message: String) -> ProfileError {
    match location {
        Some(Location::Line(l)) => ProfileError {
            path: path.to_string(),
            line: Some(l),
            message,
        },
        Some(Location::Record(r)) => ProfileError {
            path: path.to_string(),
            line: None,
            message: format!("record {r}: {message}"),
        },
        None => ProfileError {
            path: path.to_string(),
            line: None,
            message,
        },
    }
}

/// The text of a file's bytes, or an error naming the line of the first byte that is not UTF-8.
pub(crate) fn text_of(bytes: Vec<u8>, path: &str) -> Result<String, ProfileError> {
    // a UTF-8 byte-order mark is dropped; other encodings, NUL and control characters are
    // named with their line and column ([`crate::io::decode_text`])
    crate::io::decode_text(&bytes).map_err(|e| ProfileError {
        path: path.to_string(),
        line: e.line,
        message: e.message,
    })
}

/// The embedded copy of the shipped profile `file_name` (for example `trail-c.csv`), named
/// `profiles/<file_name>` in messages; `None` for a name that is not shipped.
pub fn shipped_profile(file_name: &str) -> Option<Result<WindProfile, ProfileError>> {
    shipped_file(file_name).map(|(n, text)| {
        let stem = n.trim_end_matches(".csv");
        csv::parse_profile(text, &format!("profiles/{n}"), stem)
    })
}

/// The entry of [`SHIPPED_PROFILES`](crate::wind::SHIPPED_PROFILES) named `file_name`
/// (`trail-c.csv`): (its file name, its text).
fn shipped_file(file_name: &str) -> Option<(&'static str, &'static str)> {
    crate::wind::SHIPPED_PROFILES
        .iter()
        .find(|(n, _)| *n == file_name)
        .copied()
}

/// The names the shipped profiles go by (`trail-a, ..., design-1pct`), for messages.
pub fn shipped_names() -> String {
    crate::wind::SHIPPED_PROFILES
        .iter()
        .map(|(n, _)| n.trim_end_matches(".csv"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Whether `path` is a bare name (no directory) that names nothing here: where a shipped
/// profile's name is looked for.
fn bare_name_of_nothing(path: &Path) -> bool {
    path.to_str()
        .is_some_and(|n| !n.contains(['/', '\\']) && std::fs::symlink_metadata(path).is_err())
}

/// The profile file at `path`, or without one the embedded default profile
/// ([`DEFAULT_PROFILE`](crate::wind::DEFAULT_PROFILE), trail C, named `profiles/trail-c.csv` in messages).
pub fn load_profile_or_default(
    path: Option<&std::path::Path>,
) -> Result<WindProfile, ProfileError> {
    match path {
        Some(p) => load_profile(p),
        None => {
            shipped_profile(crate::wind::DEFAULT_PROFILE).expect("the default profile is shipped")
        }
    }
}

/// The shipped profile a path names when no file is there: a bare name of one of
/// [`SHIPPED_PROFILES`](crate::wind::SHIPPED_PROFILES), with or without `.csv` (`trail-e`,
/// `design-1pct.csv`), read from the copy embedded in the program: (its file name, its
/// text). A file of that name in the current directory comes first.
pub fn shipped_by_name(path: &Path) -> Option<(&'static str, &'static str)> {
    if !bare_name_of_nothing(path) {
        return None;
    }
    let name = path.to_str()?;
    if name.ends_with(".csv") {
        shipped_file(name)
    } else {
        shipped_file(&format!("{name}.csv"))
    }
}

/// Reads the profile file at `path` in any supported format (detected from its content
/// unless `options.format` forces one): the one loading function of `run`, `profile`,
/// `batch`, `gust` and `convert`. A bare name of a shipped profile with no file of that name
/// here (`trail-e`) reads the copy embedded in the program, named `profiles/trail-e.csv`.
///
/// Every problem is a [`ProfileError`] naming the file and the line, record or variable.
pub fn load_sounding(path: &Path, options: &LoadOptions) -> Result<Sounding, ProfileError> {
    if let Some((file, text)) = shipped_by_name(path) {
        let stem = file.trim_end_matches(".csv");
        return read_sounding(
            text.as_bytes().to_vec(),
            &format!("profiles/{file}"),
            stem,
            options,
        );
    }
    let shown = path.display().to_string();
    // regular files only, opened without blocking (a FIFO cannot hang a batch), size capped
    let bytes = crate::io::read_bytes(path).map_err(|e| ProfileError {
        path: shown.clone(),
        line: e.line,
        // a bare name that is neither a file here nor a shipped profile: name those
        message: if bare_name_of_nothing(path) {
            format!(
                "{} (the shipped profiles, by name: {})",
                e.message,
                shipped_names()
            )
        } else {
            e.message
        },
    })?;
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    read_sounding(bytes, &shown, &stem, options)
}

/// Reads a profile file's `bytes`; `path` names it in messages, `default_name` names the
/// profile when the file does not.
pub fn read_sounding(
    bytes: Vec<u8>,
    path: &str,
    default_name: &str,
    options: &LoadOptions,
) -> Result<Sounding, ProfileError> {
    if let Some(e) = options.site_elevation_m {
        if !(e.is_finite() && (-500.0..=9000.0).contains(&e)) {
            return Err(error(
                path,
                None,
                format!("--site-elevation {e} m is not an elevation on Earth (-500 to 9,000 m)"),
            ));
        }
    }
    if let Some(m) = options.ramp_below_m {
        if !(m.is_finite() && m >= 0.0) {
            return Err(error(
                path,
                None,
                format!("--ramp-below {m} m must be a height above the pad (0 or more)"),
            ));
        }
    }
    let format = options.format.unwrap_or_else(|| detect_format(&bytes));
    let raw = match format {
        SoundingFormat::Csv => {
            if options.ramp_below_m.is_some() {
                return Err(error(
                    path,
                    None,
                    "--ramp-below applies to soundings (Wyoming, ARM); edit an lvwind CSV file's rows instead".into(),
                ));
            }
            if options.site_elevation_m.is_some() {
                return Err(error(
                    path,
                    None,
                    "--site-elevation applies to soundings with heights above mean sea level (Wyoming, ARM); an lvwind CSV file's altitudes are already above the pad".into(),
                ));
            }
            if let Some(what) = not_a_profile(&bytes) {
                return Err(error(path, None, what));
            }
            let text = text_of(bytes, path)?;
            let profile = csv::parse_profile(&text, path, default_name).map_err(|mut e| {
                e.message = crate::io::shorten(&e.message);
                e
            })?;
            return Ok(csv_sounding(profile, path));
        }
        SoundingFormat::Wyoming => {
            let text = text_of(bytes, path)?;
            wyoming::parse(&text, path, default_name)?
        }
        SoundingFormat::Arm => arm::parse(bytes, path, default_name)?,
    };
    finish(raw, path, options)
}

/// The report and levels of a profile read from lvwind CSV.
fn csv_sounding(profile: WindProfile, path: &str) -> Sounding {
    let air = profile.measured_air();
    let levels: Vec<SoundingLevel> = (0..profile.len())
        .map(|i| {
            let (p, t, td) = profile.level_air(i);
            SoundingLevel {
                altitude_m: profile.altitudes_m()[i],
                east_m_s: profile.east_m_s()[i],
                north_m_s: profile.north_m_s()[i],
                pressure_pa: p,
                temperature_k: t,
                dewpoint_k: td,
            }
        })
        .collect();
    let report = SoundingReport {
        file: path.to_string(),
        format: SoundingFormat::Csv,
        levels_in_file: profile.len(),
        levels_used: profile.len(),
        dropped: vec![],
        altitude_reference: AltitudeReference {
            heights_in_file: HeightKind::GeometricAbovePad,
            geopotential_converted: false,
            site_elevation_m: air.map_or(0.0, |a| a.site_elevation_m),
            source: if air.is_some() {
                "the file's '# site_elevation_m:' line (0 without one)".into()
            } else {
                "altitudes above the pad as written".into()
            },
        },
        thermodynamic_levels: air.map_or(0, |a| a.len()),
        humidity_levels: air.map_or(0, |a| a.humidity_levels),
        warnings: vec![],
        notes: vec![],
        atmosphere: None,
    };
    Sounding {
        profile,
        levels,
        report,
    }
}

/// Geometric height z (m) of the geopotential height `h` (m'): z = r0 H / (r0 - H).
pub fn geometric_from_geopotential(h: f64) -> f64 {
    let r0 = crate::environment::atmosphere::GEOPOTENTIAL_R0_M;
    r0 * h / (r0 - h)
}

fn group_dropped(dropped: &[(Location, String)]) -> Vec<DroppedLevels> {
    let mut out: Vec<DroppedLevels> = Vec::new();
    for (loc, reason) in dropped {
        match out.iter_mut().find(|d| &d.reason == reason) {
            Some(d) => {
                d.count += 1;
                d.locations.push(loc.to_string());
            }
            None => out.push(DroppedLevels {
                reason: reason.clone(),
                count: 1,
                locations: vec![loc.to_string()],
            }),
        }
    }
    out
}

fn too_few(path: &str, n: usize, in_file: usize, dropped: &[(Location, String)]) -> ProfileError {
    error(
        path,
        None,
        format!(
            "{n} usable level(s) of {in_file} in the file (dropped: {}): a profile needs at least two",
            group_dropped(dropped)
                .iter()
                .map(|d| format!("{} {}", d.count, d.reason))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    )
}

/// The geometric height of a height `h` of the kind `heights` (geopotential heights
/// converted; the others as they are).
fn geometric_height(heights: HeightKind, h: f64) -> f64 {
    match heights {
        HeightKind::GeopotentialMsl => geometric_from_geopotential(h),
        _ => h,
    }
}

/// The pad's elevation (geometric, m) and where it comes from: `--site-elevation`, else
/// the file's, else 0 for heights above the pad; an error when none applies.
fn site_elevation(
    raw: &RawSounding,
    path: &str,
    options: &LoadOptions,
) -> Result<(f64, String), ProfileError> {
    Ok(match (options.site_elevation_m, &raw.file_elevation) {
        (Some(e), _) => (e, "--site-elevation".to_string()),
        (None, Some((e, from))) => (geometric_height(raw.heights, *e), from.clone()),
        (None, None) => {
            match raw.heights {
                HeightKind::GeometricAbovePad => (0.0, "heights above the pad".to_string()),
                _ => return Err(error(
                    path,
                    None,
                    "the file gives no surface elevation: give the pad's with --site-elevation M"
                        .into(),
                )),
            }
        }
    })
}

/// The levels of one ascent above the pad: the raw levels at their height above the pad
/// (at `site_elevation_m` below them, the elevation's source named where a level is dropped
/// below it), those below the pad, below `--ramp-below` or not above
/// the highest so far added to `dropped`; with the location of each level kept. A
/// balloon that sinks more than [`MAX_SINK_M`] is an error.
fn ascent_levels(
    raw: &RawSounding,
    path: &str,
    options: &LoadOptions,
    (site_elevation_m, source): (f64, &str),
    dropped: &mut Vec<(Location, String)>,
) -> Result<(Vec<SoundingLevel>, Vec<Location>), ProfileError> {
    let below = format!("below the pad ({site_elevation_m:.0} m, from {source})");
    let mut levels: Vec<SoundingLevel> = Vec::with_capacity(raw.levels.len());
    let mut locations: Vec<Location> = Vec::with_capacity(raw.levels.len());
    for l in &raw.levels {
        let h = geometric_height(raw.heights, l.height_m) - site_elevation_m;
        if h < 0.0 {
            dropped.push((l.location, below.clone()));
            continue;
        }
        if let Some(m) = options.ramp_below_m {
            if h < m {
                dropped.push((
                    l.location,
                    format!("below --ramp-below {m} m (the wind is ramped to zero below the first level kept)"),
                ));
                continue;
            }
        }
        if let Some(top) = levels.last() {
            if h <= top.altitude_m {
                let sink = top.altitude_m - h;
                if sink > MAX_SINK_M {
                    return Err(error(
                        path,
                        Some(l.location),
                        format!(
                            "the balloon sank to {h:.1} m above the pad, {sink:.0} m below its highest level so far ({}, {:.1} m): lvwind reads one ascent; cut the descent off the file",
                            locations.last().expect("a level"),
                            top.altitude_m
                        ),
                    ));
                }
                dropped.push((
                    l.location,
                    "not above the highest level so far (repeated level or a balloon that sank)"
                        .into(),
                ));
                continue;
            }
        }
        levels.push(SoundingLevel {
            altitude_m: h,
            east_m_s: l.east_m_s,
            north_m_s: l.north_m_s,
            pressure_pa: l.pressure_pa,
            temperature_k: l.temperature_k,
            dewpoint_k: l.dewpoint_k,
        });
        locations.push(l.location);
    }
    Ok((levels, locations))
}

/// The quality checks of the kept `levels` (at `locations`): a high first level, a
/// strong wind at the pad, gaps and spikes (see the module documentation).
fn quality_warnings(levels: &[SoundingLevel], locations: &[Location]) -> Vec<QualityWarning> {
    let mut warnings = Vec::new();
    if levels[0].altitude_m > MAX_FIRST_LEVEL_M {
        warnings.push(QualityWarning {
            check: "first-level".into(),
            location: locations[0].to_string(),
            message: format!(
                "the first level is {:.0} m above the pad: the wind is ramped linearly to zero below it",
                levels[0].altitude_m
            ),
        });
    }
    let (_, w0) = level_wind(&levels[0]);
    if levels[0].altitude_m < 10.0 && w0 > SURFACE_WIND_M_S {
        warnings.push(QualityWarning {
            check: "surface-wind".into(),
            location: locations[0].to_string(),
            message: format!(
                "the wind at the pad is {w0:.1} m/s: at lift-off speeds it gives angles of attack beyond the quasi-steady aerodynamics (a flight stops above 30 deg); --ramp-below M ramps the wind from zero at the pad instead"
            ),
        });
    }
    for i in 1..levels.len() {
        let gap = levels[i].altitude_m - levels[i - 1].altitude_m;
        if gap > MAX_GAP_M {
            warnings.push(QualityWarning {
                check: "gap".into(),
                location: locations[i].to_string(),
                message: format!(
                    "{gap:.0} m gap from {:.0} to {:.0} m above the pad ({} to {}): the wind is interpolated linearly across it",
                    levels[i - 1].altitude_m,
                    levels[i].altitude_m,
                    locations[i - 1],
                    locations[i]
                ),
            });
        }
    }
    for i in 1..levels.len().saturating_sub(1) {
        let (a, b, c) = (&levels[i - 1], &levels[i], &levels[i + 1]);
        let de = b.east_m_s - 0.5 * (a.east_m_s + c.east_m_s);
        let dn = b.north_m_s - 0.5 * (a.north_m_s + c.north_m_s);
        let d = de.hypot(dn);
        let dz = (b.altitude_m - a.altitude_m).min(c.altitude_m - b.altitude_m);
        let across = (c.east_m_s - a.east_m_s).hypot(c.north_m_s - a.north_m_s);
        if d > SPIKE_M_S && d / dz > SPIKE_SHEAR_PER_S && across < d {
            warnings.push(QualityWarning {
                check: "spike".into(),
                location: locations[i].to_string(),
                message: format!(
                    "spike at {:.0} m above the pad: the wind differs by {d:.1} m/s from the mean of its neighbours {dz:.0} m away (kept as measured)",
                    b.altitude_m
                ),
            });
        }
    }
    warnings
}

/// Applies the altitude reference, the ascending rule and the quality checks to a raw
/// sounding (see the module documentation).
pub fn finish(
    raw: RawSounding,
    path: &str,
    options: &LoadOptions,
) -> Result<Sounding, ProfileError> {
    if raw.levels.len() < 2 {
        return Err(too_few(
            path,
            raw.levels.len(),
            raw.levels_in_file,
            &raw.dropped,
        ));
    }
    for l in &raw.levels {
        sounding::check_level(
            l.height_m,
            l.east_m_s.abs().max(l.north_m_s.abs()),
            l.pressure_pa,
            [l.temperature_k, l.dewpoint_k],
        )
        .map_err(|m| error(path, Some(l.location), m))?;
    }
    let (low, high) = raw.levels.iter().fold((f64::MAX, f64::MIN), |(a, b), l| {
        (a.min(l.height_m), b.max(l.height_m))
    });
    sounding::check_span(low, high, raw.levels.len())
        .map_err(|m| error(path, None, format!("the sounding's heights: {m}")))?;
    let (site_elevation_m, source) = site_elevation(&raw, path, options)?;
    let (lo, hi) = sounding::bounds::ELEVATION_M;
    if !(lo..=hi).contains(&site_elevation_m) {
        return Err(error(
            path,
            None,
            format!(
                "the pad's elevation {site_elevation_m:.0} m ({source}) is not an elevation on \
                 Earth ({lo} to {hi} m)"
            ),
        ));
    }
    let mut dropped = raw.dropped.clone();
    let pad = (site_elevation_m, source.as_str());
    let (levels, locations) = ascent_levels(&raw, path, options, pad, &mut dropped)?;
    if levels.len() < 2 {
        return Err(too_few(path, levels.len(), raw.levels_in_file, &dropped));
    }
    let warnings = quality_warnings(&levels, &locations);
    let profile = WindProfile::from_components(
        raw.metadata.clone(),
        levels.iter().map(|l| l.altitude_m).collect(),
        levels.iter().map(|l| l.east_m_s).collect(),
        levels.iter().map(|l| l.north_m_s).collect(),
    )
    .map_err(|e| match e {
        crate::wind::PointsError::Point { index, problem } => {
            error(path, Some(locations[index]), problem)
        }
        e => error(path, None, e.to_string()),
    })?;
    let profile = attach_air(profile, &levels, site_elevation_m);
    let air = profile.measured_air();
    let report = SoundingReport {
        file: path.to_string(),
        format: raw.format,
        levels_in_file: raw.levels_in_file,
        levels_used: levels.len(),
        dropped: group_dropped(&dropped),
        altitude_reference: AltitudeReference {
            heights_in_file: raw.heights,
            geopotential_converted: raw.heights == HeightKind::GeopotentialMsl,
            site_elevation_m,
            source,
        },
        thermodynamic_levels: air.map_or(0, |a| a.len()),
        humidity_levels: air.map_or(0, |a| a.humidity_levels),
        warnings,
        notes: raw.notes,
        atmosphere: None,
    };
    Ok(Sounding {
        profile,
        levels,
        report,
    })
}

/// Loads a profile file from `path` in any format lvwind reads (lvwind CSV, University of
/// Wyoming TEXT:LIST, ARM sondewnpn netCDF-3), detected from its content, with the pad
/// elevation from the file: [`load_sounding`] with default options.
///
/// Every problem is a [`ProfileError`] naming the file and the line: unreadable file,
/// missing or unknown columns or units, malformed numbers, non-finite values, negative
/// speeds or altitudes, directions outside [0, 360], altitudes not strictly increasing,
/// fewer than two rows.
pub fn load_profile(path: &Path) -> Result<WindProfile, ProfileError> {
    load_sounding(path, &LoadOptions::default()).map(|s| s.profile)
}

/// The atmosphere a flight of `profile` with `model` uses, in words; an error when
/// `model` is [`crate::environment::AtmosphereModel::Sounding`] and the profile has no measured air.
pub fn describe_atmosphere(
    profile: Option<&WindProfile>,
    model: crate::environment::AtmosphereModel,
) -> Result<String, String> {
    match model {
        crate::environment::AtmosphereModel::Standard => {
            Ok("standard: US76 with the pad at sea level".into())
        }
        crate::environment::AtmosphereModel::Sounding => match profile.and_then(|p| p.measured_air()) {
            Some(a) => Ok(format!(
                "sounding: measured pressure and temperature from {:.0} to {:.0} m above the pad ({} levels, {} with a dew point), US76 above (pad at {:.1} m MSL) with the offset at the top faded out over {:.0} m",
                a.bottom_m(),
                a.top_m(),
                a.len(),
                a.humidity_levels,
                a.site_elevation_m,
                crate::environment::BLEND_DEPTH_M
            )),
            None => Err(format!(
                "--atmosphere sounding: the profile{} has no pressure and temperature levels",
                profile
                    .map(|p| format!(" '{}'", p.metadata.name))
                    .unwrap_or_default()
            )),
        },
    }
}

/// Writes a read sounding as an lvwind CSV profile file at `path` (atomically): its
/// metadata, `# method:` with the conversion, `# site_elevation_m:`, and the columns
/// `altitude_m,u_m_s,v_m_s` (plus `pressure_pa,temperature_k,dewpoint_k` when measured),
/// every number written so that it reads back to the same f64.
pub fn write_csv(s: &Sounding, path: &Path) -> std::io::Result<()> {
    let mut out = String::new();
    let m = &s.profile.metadata;
    let r = &s.report;
    let _ = writeln!(out, "# name: {}", m.name);
    for (k, v) in [("site", &m.site), ("date", &m.date), ("source", &m.source)] {
        if let Some(v) = v {
            let _ = writeln!(out, "# {k}: {}", v.replace('\n', " "));
        }
    }
    let dropped = if r.dropped.is_empty() {
        "none dropped".to_string()
    } else {
        r.dropped
            .iter()
            .map(|d| format!("{} dropped ({})", d.count, d.reason))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut method = format!(
        "converted by lvwind convert from {} {}: heights {}{} minus the pad elevation {} m ({}); {} of {} levels, {dropped}; winds as east/north components in m/s",
        r.format.describe(),
        r.file,
        r.altitude_reference.heights_in_file.describe(),
        if r.altitude_reference.geopotential_converted {
            " converted to geometric"
        } else {
            ""
        },
        r.altitude_reference.site_elevation_m,
        r.altitude_reference.source,
        r.levels_used,
        r.levels_in_file,
    );
    if let Some(orig) = &m.method {
        method = format!("{method}; originally: {orig}");
    }
    let _ = writeln!(out, "# method: {}", method.replace('\n', " "));
    let _ = writeln!(
        out,
        "# site_elevation_m: {:?}",
        r.altitude_reference.site_elevation_m
    );
    let thermo = s
        .levels
        .iter()
        .any(|l| l.pressure_pa.is_some() || l.temperature_k.is_some());
    if thermo {
        let _ = writeln!(
            out,
            "altitude_m,u_m_s,v_m_s,pressure_pa,temperature_k,dewpoint_k"
        );
    } else {
        let _ = writeln!(out, "altitude_m,u_m_s,v_m_s");
    }
    // `{:?}` is the shortest text that reads back to the same f64 (with an exponent for
    // tiny values, where `{}` would write every zero)
    let opt = |x: Option<f64>| x.map(|v| format!("{v:?}")).unwrap_or_default();
    for l in &s.levels {
        let _ = write!(out, "{:?},{:?},{:?}", l.altitude_m, l.east_m_s, l.north_m_s);
        if thermo {
            let _ = write!(
                out,
                ",{},{},{}",
                opt(l.pressure_pa),
                opt(l.temperature_k),
                opt(l.dewpoint_k)
            );
        }
        out.push('\n');
    }
    crate::io::write_atomic(path, out.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wind::ProfileMetadata;

    /// A raw sounding of levels (height m above the pad, u, v), one per line from line 1.
    fn raw(levels: &[(f64, f64, f64)]) -> RawSounding {
        RawSounding {
            format: SoundingFormat::Wyoming,
            metadata: ProfileMetadata::default(),
            heights: HeightKind::GeometricAbovePad,
            levels: levels
                .iter()
                .enumerate()
                .map(|(i, &(h, u, v))| RawLevel {
                    location: Location::Line(i as u64 + 1),
                    height_m: h,
                    east_m_s: u,
                    north_m_s: v,
                    pressure_pa: None,
                    temperature_k: None,
                    dewpoint_k: None,
                })
                .collect(),
            levels_in_file: levels.len(),
            dropped: vec![],
            file_elevation: None,
            notes: vec![],
        }
    }

    fn checks(levels: &[(f64, f64, f64)]) -> Vec<(String, String)> {
        finish(raw(levels), "t", &LoadOptions::default())
            .unwrap()
            .report
            .warnings
            .into_iter()
            .map(|w| (w.check, w.location))
            .collect()
    }

    #[test]
    fn each_quality_check_fires_on_its_fault_and_not_on_smooth_data() {
        // smooth: 20 m spacing, 0.3 m/s per level
        let smooth: Vec<_> = (0..50)
            .map(|i| (20.0 * i as f64, 0.3 * i as f64, 1.0))
            .collect();
        assert!(checks(&smooth).is_empty());
        // a spike: 8 m/s away from two neighbours 20 m away that agree
        let mut spiky = smooth.clone();
        spiky[25].1 += 8.0;
        assert_eq!(checks(&spiky), vec![("spike".into(), "line 26".into())]);
        // the same jump spread over a 200 m layer is shear, not a spike
        let mut sheared = smooth.clone();
        for (k, l) in sheared.iter_mut().enumerate().skip(25) {
            l.1 += 8.0 * ((k - 24) as f64 / 10.0).min(1.0);
        }
        assert!(checks(&sheared).is_empty(), "{:?}", checks(&sheared));
        // a 600 m gap
        let mut gappy = smooth.clone();
        for l in gappy.iter_mut().skip(30) {
            l.0 += 600.0;
        }
        assert_eq!(checks(&gappy), vec![("gap".into(), "line 31".into())]);
        // a first level 150 m up
        let high: Vec<_> = smooth.iter().map(|l| (l.0 + 150.0, l.1, l.2)).collect();
        assert_eq!(checks(&high), vec![("first-level".into(), "line 1".into())]);
        // 8 m/s at the pad
        let windy: Vec<_> = smooth.iter().map(|l| (l.0, l.1 + 8.0, l.2)).collect();
        assert_eq!(
            checks(&windy),
            vec![("surface-wind".into(), "line 1".into())]
        );
    }

    #[test]
    fn a_small_sink_is_dropped_a_large_one_refused() {
        let mut l: Vec<_> = (0..10).map(|i| (100.0 * i as f64, 1.0, 1.0)).collect();
        l[5].0 = 300.0; // 100 m below line 5's 400 m
        let s = finish(raw(&l), "t", &LoadOptions::default()).unwrap();
        assert_eq!(s.report.levels_used, 9);
        assert_eq!(s.report.dropped[0].locations, vec!["line 6".to_string()]);
        l[5].0 = 150.0; // 250 m below
        let e = finish(raw(&l), "t", &LoadOptions::default()).unwrap_err();
        assert_eq!(e.line, Some(6));
        assert!(
            e.message.contains("sank") && e.message.contains("line 5"),
            "{e}"
        );
    }

    #[test]
    fn geopotential_to_geometric() {
        // z = r0 H / (r0 - H): the tropopause, 11,000 m', is 11,019.1 m geometric (US76
        // table I)
        assert!((geometric_from_geopotential(11_000.0) - 11_019.1).abs() < 0.05);
        assert_eq!(geometric_from_geopotential(0.0), 0.0);
    }

    #[test]
    fn the_format_is_detected_from_the_content() {
        assert_eq!(detect_format(b"CDF\x01\0\0"), SoundingFormat::Arm);
        assert_eq!(
            detect_format(b"title\n   PRES   HGHT   TEMP\n"),
            SoundingFormat::Wyoming
        );
        assert_eq!(
            detect_format(b"altitude_m,u_m_s,v_m_s\n0,1,2\n"),
            SoundingFormat::Csv
        );
    }
}
