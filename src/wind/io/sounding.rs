//! A sounding as read: its levels, what was dropped and why, the altitude reference and
//! the quality warnings, and the bounds of the checks.

use crate::wind::{direction_from_components, ProfileMetadata, WindProfile};
use serde::Serialize;

/// Largest sink below the highest level so far that is dropped rather than refused (m).
pub const MAX_SINK_M: f64 = 200.0;
/// Widest spacing between levels that is not warned about (m).
pub const MAX_GAP_M: f64 = 500.0;
/// Highest first level above the pad that is not warned about (m).
pub const MAX_FIRST_LEVEL_M: f64 = 100.0;
/// Largest wind at the pad that is not warned about (m/s).
pub const SURFACE_WIND_M_S: f64 = 5.0;
/// Spike test: smallest deviation from the neighbours' mean that is a spike (m/s).
pub const SPIKE_M_S: f64 = 5.0;
/// Spike test: smallest deviation per metre of spacing that is a spike (1/s).
pub const SPIKE_SHEAR_PER_S: f64 = 0.1;

/// The formats a profile file can be in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SoundingFormat {
    /// lvwind's own CSV profile file.
    Csv,
    /// University of Wyoming upper-air sounding, TEXT:LIST.
    Wyoming,
    /// ARM `sondewnpn` radiosonde datastream, netCDF-3.
    Arm,
}

impl SoundingFormat {
    /// The format in words.
    pub fn describe(self) -> &'static str {
        match self {
            SoundingFormat::Csv => "lvwind CSV",
            SoundingFormat::Wyoming => "University of Wyoming TEXT:LIST sounding",
            SoundingFormat::Arm => "ARM sondewnpn netCDF-3",
        }
    }
}

/// How a profile file is read.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LoadOptions {
    /// Force the format (None: detect it from the content).
    pub format: Option<SoundingFormat>,
    /// Elevation of the pad above mean sea level, geometric (m); None: the file's own.
    pub site_elevation_m: Option<f64>,
    /// Drop the levels below this height above the pad (m), so that the wind is ramped
    /// linearly from zero at the pad to the first level kept (the seed paper's practice:
    /// its profiles begin at 13,000 ft). None: every level is kept.
    pub ramp_below_m: Option<f64>,
}

/// How the heights of a file are given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum HeightKind {
    /// Geometric metres above mean sea level.
    GeometricMsl,
    /// Geopotential metres above mean sea level.
    GeopotentialMsl,
    /// Geometric metres above the pad (lvwind CSV).
    GeometricAbovePad,
}

impl HeightKind {
    pub fn describe(self) -> &'static str {
        match self {
            HeightKind::GeometricMsl => "geometric m above mean sea level",
            HeightKind::GeopotentialMsl => "geopotential m above mean sea level",
            HeightKind::GeometricAbovePad => "geometric m above the pad",
        }
    }
}

/// Where a level is in its file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Location {
    /// A 1-based line of a text file.
    Line(u64),
    /// A 0-based record (index along the `time` dimension) of a netCDF file.
    Record(usize),
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Location::Line(l) => write!(f, "line {l}"),
            Location::Record(r) => write!(f, "record {r}"),
        }
    }
}

/// One level of a sounding as read from its file (heights as the file gives them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RawLevel {
    /// Where it is in the file.
    pub location: Location,
    /// Height in the file's [`HeightKind`] (m).
    pub height_m: f64,
    /// East component of the wind u (m/s, toward east).
    pub east_m_s: f64,
    /// North component of the wind v (m/s, toward north).
    pub north_m_s: f64,
    /// Pressure p (Pa), if measured.
    pub pressure_pa: Option<f64>,
    /// Temperature T (K), if measured.
    pub temperature_k: Option<f64>,
    /// Dew point Td (K), if measured.
    pub dewpoint_k: Option<f64>,
}

impl RawLevel {
    /// A level from the meteorological units both published formats use: pressure in hPa,
    /// temperature and dew point in degrees Celsius (converted to Pa and K here).
    pub fn from_met_units(
        location: Location,
        height_m: f64,
        (east_m_s, north_m_s): (f64, f64),
        pressure_hpa: Option<f64>,
        temperature_c: Option<f64>,
        dewpoint_c: Option<f64>,
    ) -> RawLevel {
        RawLevel {
            location,
            height_m,
            east_m_s,
            north_m_s,
            pressure_pa: pressure_hpa.map(|p| p * 100.0),
            temperature_k: temperature_c.map(|t| t + 273.15),
            dewpoint_k: dewpoint_c.map(|t| t + 273.15),
        }
    }
}

/// A sounding as a reader returns it, before the altitude reference and the checks.
#[derive(Debug, Clone, PartialEq)]
pub struct RawSounding {
    /// The file's format.
    pub format: SoundingFormat,
    /// Its metadata.
    pub metadata: ProfileMetadata,
    /// How its heights are given.
    pub heights: HeightKind,
    /// The levels with a wind, in file order.
    pub levels: Vec<RawLevel>,
    /// Number of levels (rows or records) in the file.
    pub levels_in_file: usize,
    /// Levels the reader dropped, with the reason (blank, flagged bad).
    pub dropped: Vec<(Location, String)>,
    /// The pad's elevation according to the file, in its height kind (m), and where it is from.
    pub file_elevation: Option<(f64, String)>,
    /// Remarks for the report (flags kept, columns missing).
    pub notes: Vec<String>,
}

/// One level of a read sounding, altitude above the pad.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SoundingLevel {
    /// Geometric altitude above the pad h (m).
    pub altitude_m: f64,
    /// East component u (m/s, toward east).
    pub east_m_s: f64,
    /// North component v (m/s, toward north).
    pub north_m_s: f64,
    /// Pressure p (Pa).
    pub pressure_pa: Option<f64>,
    /// Temperature T (K).
    pub temperature_k: Option<f64>,
    /// Dew point Td (K).
    pub dewpoint_k: Option<f64>,
}

/// Levels dropped for one reason.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DroppedLevels {
    /// Why.
    pub reason: String,
    /// How many.
    pub count: usize,
    /// Where (lines or records).
    pub locations: Vec<String>,
}

/// The altitude reference of a read sounding.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AltitudeReference {
    /// How the file gives its heights.
    pub heights_in_file: HeightKind,
    /// Whether geopotential heights were converted to geometric.
    pub geopotential_converted: bool,
    /// Elevation of the pad above mean sea level, geometric, z_pad (m).
    pub site_elevation_m: f64,
    /// Where the elevation comes from.
    pub source: String,
}

/// A warning of the quality checks.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct QualityWarning {
    /// Which check: `gap`, `first-level`, `spike`.
    pub check: String,
    /// The level (line or record).
    pub location: String,
    /// What it found.
    pub message: String,
}

/// What reading a profile file did: written to summary.json and printed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SoundingReport {
    /// The file.
    pub file: String,
    /// Its format.
    pub format: SoundingFormat,
    /// Levels in the file.
    pub levels_in_file: usize,
    /// Levels in the profile.
    pub levels_used: usize,
    /// Levels dropped, by reason.
    pub dropped: Vec<DroppedLevels>,
    /// The altitude reference.
    pub altitude_reference: AltitudeReference,
    /// Levels with pressure and temperature (0: none; `--atmosphere sounding` needs them).
    pub thermodynamic_levels: usize,
    /// Levels with a dew point.
    pub humidity_levels: usize,
    /// Quality warnings.
    pub warnings: Vec<QualityWarning>,
    /// Remarks.
    pub notes: Vec<String>,
    /// The atmosphere the flight used (set by `lvwind run`).
    pub atmosphere: Option<String>,
}

/// A read profile file: the profile, its levels, and the report.
#[derive(Debug, Clone, PartialEq)]
pub struct Sounding {
    /// The wind profile (with its measured air when the file has pressure and temperature).
    pub profile: WindProfile,
    /// The levels of the profile, altitudes above the pad.
    pub levels: Vec<SoundingLevel>,
    /// What was done.
    pub report: SoundingReport,
}

/// `profile` with the measured air of `levels` (those with pressure and temperature)
/// attached, when there are at least two such levels.
pub fn attach_air(
    profile: WindProfile,
    levels: &[SoundingLevel],
    site_elevation_m: f64,
) -> WindProfile {
    let air_levels: Vec<(f64, f64, f64, Option<f64>)> = levels
        .iter()
        .filter_map(|l| match (l.pressure_pa, l.temperature_k) {
            (Some(p), Some(t)) => Some((l.altitude_m, p, t, l.dewpoint_k)),
            _ => None,
        })
        .collect();
    let per_level = levels
        .iter()
        .map(|l| (l.pressure_pa, l.temperature_k, l.dewpoint_k))
        .collect();
    match crate::environment::MeasuredAtmosphere::new(&air_levels, site_elevation_m) {
        Some(a) => profile.with_measured_air(a, per_level),
        None => profile,
    }
}

/// The direction (deg, from) and speed (m/s) of a level, for reports.
pub fn level_wind(l: &SoundingLevel) -> (f64, f64) {
    (
        direction_from_components(l.east_m_s, l.north_m_s),
        l.east_m_s.hypot(l.north_m_s),
    )
}

/// The physical bounds of a level of any profile or sounding, in SI.
pub mod bounds {
    /// Heights (m, above sea level or the pad): from a pad 500 m below sea level to 100 km,
    /// above every balloon's burst and the top of `lvwind synth`'s grids (300,000 ft,
    /// 91.4 km), whose every profile lvwind reads back.
    pub const HEIGHT_M: (f64, f64) = (-500.0, 100_000.0);
    /// A wind component or speed (m/s): nine times the fastest jet streams measured (near
    /// 110 m/s), and above any wind a model of `lvwind synth` makes (its bounds allow
    /// 1,000 ft/s of base wind and 500 ft/s RMS of perturbation), whose every profile lvwind
    /// reads back.
    pub const WIND_M_S: f64 = 1_000.0;
    /// Temperature and dew point (K): the coldest tropopause (about 170 K) to the hottest
    /// surface air (about 330 K), with a margin.
    pub const TEMPERATURE_K: (f64, f64) = (150.0, 350.0);
    /// Pressure against the standard atmosphere's at the same height: the weather moves it
    /// by 10 %; a factor of 5 either side is a unit slip (hPa read as Pa is a factor 100).
    pub const PRESSURE_RATIO: f64 = 5.0;
    /// A station's elevation (m): the Dead Sea shore to the highest stations.
    pub const ELEVATION_M: (f64, f64) = (-500.0, 9_000.0);
    /// A sounding whose heights span less than this (m) has its heights in km read as m.
    pub const SMALLEST_SPAN_M: f64 = 100.0;
}

/// Checks one level against the physical [`bounds`]: its height `height_m` (m; above sea
/// level or the pad, both near enough for the pressure's test), its wind `wind_m_s` (m/s,
/// the largest component or the speed), and its pressure (Pa) and temperatures (K) when it
/// has them. The message names the quantity, the value, the bound and, where one is likely,
/// the unit slip.
pub fn check_level(
    height_m: f64,
    wind_m_s: f64,
    pressure_pa: Option<f64>,
    temperatures_k: [Option<f64>; 2],
) -> Result<(), String> {
    let (lo, hi) = bounds::HEIGHT_M;
    if !(lo..=hi).contains(&height_m) {
        return Err(format!(
            "height {height_m} m is outside any sounding ({lo} to {hi} m): feet or another \
             unit read as metres?"
        ));
    }
    if wind_m_s.abs() > bounds::WIND_M_S {
        return Err(format!(
            "a wind of {} m/s is beyond any wind (at most {} m/s): cm/s, mm/s or another \
             unit read as m/s?",
            wind_m_s.abs(),
            bounds::WIND_M_S
        ));
    }
    let (tlo, thi) = bounds::TEMPERATURE_K;
    for t in temperatures_k.into_iter().flatten() {
        if !(tlo..=thi).contains(&t) {
            return Err(format!(
                "temperature {t} K ({:.1} C) is outside any atmosphere ({tlo} to {thi} K): \
                 Celsius read as kelvin, or another unit?",
                t - 273.15
            ));
        }
    }
    if let Some(p) = pressure_pa {
        let h = height_m.clamp(0.0, crate::environment::atmosphere::TOP_GEOMETRIC_M);
        if let Ok(std) = crate::environment::atmosphere::state(h) {
            let r = bounds::PRESSURE_RATIO;
            let q = std.pressure_pa;
            if !(p >= q / r && p <= q * r) {
                return Err(format!(
                    "pressure {p} Pa at {height_m} m, where the standard atmosphere has {q:.0} Pa \
                     (more than {r} times {}): {}",
                    if p < q { "less" } else { "more" },
                    if p < q {
                        "hPa read as Pa?"
                    } else {
                        "Pa read as hPa, or another unit?"
                    }
                ));
            }
        }
    }
    Ok(())
}

/// Checks that heights spanning `low_m` to `high_m` (m) over `levels` levels are not km read
/// as m: five levels or more within [`bounds::SMALLEST_SPAN_M`].
pub fn check_span(low_m: f64, high_m: f64, levels: usize) -> Result<(), String> {
    if levels >= 5 && high_m - low_m < bounds::SMALLEST_SPAN_M {
        return Err(format!(
            "its {levels} levels span only {:.1} m ({low_m} to {high_m} m): heights in km read \
             as metres?",
            high_m - low_m
        ));
    }
    Ok(())
}
