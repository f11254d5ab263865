//! Comparisons: several flights ("cases") of the same study side by side, for teaching and
//! for what-if questions. A case is a label and what differs from the default flight: the
//! wind profile (a file, calm air, or one the program generated), the vehicle file,
//! `--set key=value` overrides of the vehicle definition, physics switches (rigid,
//! slosh or bending frozen, a wind scale), and how the wind is flown (`wind-mode=`: the
//! pitch plane alone, or both planes with the vector wind, whose cases carry the yaw
//! plane's and the resultant's peaks beside the pitch plane's).
//!
//! [`parse_case`] reads a case from its command-line form, [`build_cases`] loads and checks
//! every case (each override checked like the file itself), [`fly_cases`] flies them and
//! summarizes each; [`crate::record::compare`] writes them into one recording, each case a
//! labelled entity subtree `cases/<label>/...`.

use crate::analysis::{summarize, FlightSummary};
use crate::error::{Error, Result};
use crate::flight::{fly, FlightError, FlightOptions, Response, Trajectory};
use crate::vehicle::{Vehicle, DEFAULT_BOOSTER_TOML};
use crate::wind::{self, WindProfile};
use rayon::prelude::*;
use serde::Serialize;
use std::path::PathBuf;

/// What the comparison is about: its title, the text shown beside it, and the stretch of
/// flight time to look at (the time panel opens with it selected).
#[derive(Debug, Clone, PartialEq)]
pub struct Lesson {
    /// The title (the recording's name).
    pub title: String,
    /// The explanation, markdown.
    pub markdown: String,
    /// The stretch of flight time the lesson is about (s).
    pub focus_s: Option<(f64, f64)>,
}

/// Where a case's wind comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum CaseWind {
    /// The embedded default profile (trail C).
    Default,
    /// Calm air.
    Calm,
    /// A profile file.
    File(PathBuf),
    /// A profile built by the program (the demos' generated winds).
    Profile(Box<WindProfile>),
}

/// How a case flies the profile's vector wind when it says so itself (`wind-mode=`),
/// instead of the comparison's wind mode ([`crate::wind::WindMode`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CaseWindMode {
    /// The vector magnitude as a tailwind, the pitch plane alone (the seed paper's choice).
    Magnitude,
    /// The component along the flight azimuth, the pitch plane alone.
    Azimuth,
    /// The whole vector in both planes: the component along the azimuth in pitch, the
    /// crosswind (toward 90 deg left of the azimuth) in yaw.
    Vector,
}

impl CaseWindMode {
    /// The wind mode at flight azimuth `azimuth_deg` (deg from north toward east).
    pub fn at(self, azimuth_deg: f64) -> crate::wind::WindMode {
        use crate::wind::WindMode;
        match self {
            CaseWindMode::Magnitude => WindMode::Magnitude,
            CaseWindMode::Azimuth => WindMode::Azimuth { azimuth_deg },
            CaseWindMode::Vector => WindMode::Vector { azimuth_deg },
        }
    }
}

/// The flight azimuth (deg from north, 90 = east) of a case that names a wind mode needing
/// one but neither gives `azimuth=` nor flies in a comparison whose wind mode has one: the
/// default of `--azimuth`.
pub const DEFAULT_CASE_AZIMUTH_DEG: f64 = 90.0;

/// One case of a comparison, as asked for.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseSpec {
    /// The label: letters, digits, `-` and `_` (it names the case's entity subtree).
    pub label: String,
    /// The wind.
    pub wind: CaseWind,
    /// The vehicle file (None: the embedded default booster).
    pub vehicle: Option<PathBuf>,
    /// Overrides of the vehicle definition, `(dotted key, TOML value)`, applied in order.
    pub overrides: Vec<(String, String)>,
    /// Fly rigid (elastic and slosh freedoms frozen).
    pub rigid: bool,
    /// Fly the static-aeroelastic reference (elastic and slosh freedoms in static
    /// equilibrium at every instant, [`crate::flight::FlightSystem`]).
    pub static_aeroelastic: bool,
    /// The slosh masses free (false freezes them).
    pub slosh: bool,
    /// The bending modes free (false freezes them).
    pub bending: bool,
    /// Factor on the wind (1 as given).
    pub wind_scale: f64,
    /// The case's own wind mode (None: the comparison's).
    pub wind_mode: Option<CaseWindMode>,
    /// The case's own flight azimuth A (deg from north toward east) for its wind mode
    /// (None: the comparison's azimuth, else [`DEFAULT_CASE_AZIMUTH_DEG`]).
    pub azimuth_deg: Option<f64>,
}

impl CaseSpec {
    /// The default flight under `label`: the default vehicle through the default profile,
    /// flexible.
    pub fn new(label: &str) -> CaseSpec {
        CaseSpec {
            label: label.to_string(),
            wind: CaseWind::Default,
            vehicle: None,
            overrides: Vec::new(),
            rigid: false,
            static_aeroelastic: false,
            slosh: true,
            bending: true,
            wind_scale: 1.0,
            wind_mode: None,
            azimuth_deg: None,
        }
    }
}

/// Reads a case from its command-line form `LABEL[:ITEM,ITEM,...]`, each item one of
/// `profile=FILE`, `calm`, `vehicle=FILE`, `set.KEY=VALUE` (an override of the vehicle
/// definition, e.g. `set.control.attitude_sensor_station_m=16.0`), `rigid`,
/// `static-aeroelastic`, `no-slosh`, `no-bending`, `wind-scale=X`, `wind-mode=MODE`
/// (`magnitude`, `azimuth` or `vector`: [`CaseWindMode`]) and `azimuth=DEG`.
pub fn parse_case(text: &str) -> Result<CaseSpec> {
    let bad = |m: String| Error::Input(format!("--case {}: {m}", cut(text)));
    let (label, rest) = text.split_once(':').unwrap_or((text, ""));
    check_label(label).map_err(bad)?;
    let mut c = CaseSpec::new(label);
    for item in case_items(rest).map_err(bad)? {
        let (key, value) = match item.split_once('=') {
            Some((k, v)) => (k.trim(), Some(v.trim())),
            None => (item, None),
        };
        match (key, value) {
            ("calm", None) => c.wind = CaseWind::Calm,
            ("rigid", None) => c.rigid = true,
            ("static-aeroelastic", None) => c.static_aeroelastic = true,
            ("no-slosh", None) => c.slosh = false,
            ("no-bending", None) => c.bending = false,
            ("profile", Some(v)) if !v.is_empty() => c.wind = CaseWind::File(v.into()),
            ("vehicle", Some(v)) if !v.is_empty() => c.vehicle = Some(v.into()),
            ("wind-scale", Some(v)) => {
                c.wind_scale = v
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite() && x.abs() <= 10.0)
                    .ok_or_else(|| bad(format!("wind-scale={v}: not a number from -10 to 10")))?
            }
            ("wind-mode", Some(v)) => {
                c.wind_mode = Some(match v {
                    "magnitude" => CaseWindMode::Magnitude,
                    "azimuth" => CaseWindMode::Azimuth,
                    "vector" => CaseWindMode::Vector,
                    _ => {
                        return Err(bad(format!(
                            "wind-mode={}: give magnitude, azimuth or vector",
                            cut(v)
                        )))
                    }
                })
            }
            ("azimuth", Some(v)) => {
                c.azimuth_deg = Some(
                    v.parse::<f64>()
                        .ok()
                        .filter(|x| x.is_finite() && x.abs() <= 360.0)
                        .ok_or_else(|| {
                            bad(format!(
                                "azimuth={}: not an angle from -360 to 360 deg",
                                cut(v)
                            ))
                        })?,
                )
            }
            (k, Some(v)) if k.starts_with("set.") && k.len() > 4 => {
                c.overrides.push((k[4..].to_string(), v.to_string()))
            }
            _ => {
                return Err(bad(format!(
                    "unknown item '{}' (known: profile=FILE, calm, vehicle=FILE, \
                     set.KEY=VALUE, rigid, static-aeroelastic, no-slosh, no-bending, \
                     wind-scale=X, wind-mode=magnitude|azimuth|vector, azimuth=DEG)",
                    cut(item)
                )))
            }
        }
    }
    Ok(c)
}

/// The items of a case after its label: split at the commas outside brackets, so that an
/// array can be given to `set.` (`set.KEY=[1, 2, 3]`); blank items are skipped, an
/// unbalanced bracket is an error.
fn case_items(rest: &str) -> std::result::Result<Vec<&str>, String> {
    let mut items = Vec::new();
    let (mut depth, mut start) = (0usize, 0usize);
    for (i, ch) in rest.char_indices() {
        match ch {
            '[' => depth += 1,
            ']' => {
                depth = depth
                    .checked_sub(1)
                    .ok_or_else(|| format!("a ']' without its '[' at character {}", i + 1))?
            }
            ',' if depth == 0 => {
                items.push(&rest[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    if depth > 0 {
        return Err("a '[' without its ']'".into());
    }
    items.push(&rest[start..]);
    Ok(items
        .into_iter()
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect())
}

fn check_label(label: &str) -> std::result::Result<(), String> {
    if label.is_empty() || label.len() > 40 {
        return Err("a case needs a label of 1 to 40 characters before the ':'".into());
    }
    match label
        .chars()
        .find(|c| !(c.is_ascii_alphanumeric() || *c == '-' || *c == '_'))
    {
        Some(c) => Err(format!(
            "the label '{}' has '{c}': use letters, digits, '-' and '_'",
            cut(label)
        )),
        None => Ok(()),
    }
}

/// At most 80 characters of `s`, for echoing input in messages.
fn cut(s: &str) -> String {
    if s.chars().count() <= 80 {
        s.to_string()
    } else {
        format!("{}...", s.chars().take(77).collect::<String>())
    }
}

/// The value at the dotted `key` of a vehicle definition `root` (array elements by index,
/// `tanks.0.radius_m`), if there is one: the keys `--set` and a dispersions file name.
pub(crate) fn definition_slot<'a>(
    root: &'a mut toml::Table,
    key: &str,
) -> Option<&'a mut toml::Value> {
    let mut parts = key.split('.');
    let mut slot = root.get_mut(parts.next().unwrap_or(""))?;
    for part in parts {
        slot = match slot {
            toml::Value::Table(t) => t.get_mut(part),
            toml::Value::Array(a) => part.parse::<usize>().ok().and_then(|i| a.get_mut(i)),
            _ => None,
        }?;
    }
    Some(slot)
}

/// Applies `overrides` (dotted keys, TOML values) to the vehicle definition `text` (named
/// `file` in errors) and returns the new definition. Each key must exist in the definition
/// (array elements by index, `tanks.0.radius_m`) and each value must be a TOML value of the
/// same type as the one it replaces (an integer may replace a float).
pub fn apply_overrides(text: &str, file: &str, overrides: &[(String, String)]) -> Result<String> {
    use toml::Value;
    let mut root: toml::Table = text
        .parse()
        .map_err(|e: toml::de::Error| Error::Input(format!("{file}: {}", e.message())))?;
    for (key, value) in overrides {
        let bad = |m: &str| Error::Input(format!("{file}: --set {}={}: {m}", cut(key), cut(value)));
        let new: Value = format!("v = {value}")
            .parse::<toml::Table>()
            .ok()
            .and_then(|mut t| t.remove("v"))
            .ok_or_else(|| {
                bad("the value is not a TOML value (a number, true/false, a quoted string)")
            })?;
        let slot = definition_slot(&mut root, key)
            .ok_or_else(|| bad("the vehicle definition has no such key"))?;
        *slot = match (&*slot, new) {
            (Value::Float(_), Value::Integer(i)) => Value::Float(i as f64),
            (old, new) if std::mem::discriminant(old) == std::mem::discriminant(&new) => new,
            (old, _) => {
                return Err(bad(&format!(
                    "the key holds a {}, not a value of that type",
                    old.type_str()
                )))
            }
        };
    }
    toml::to_string(&root).map_err(|e| Error::Input(format!("{file}: {e}")))
}

/// A case ready to fly: its vehicle prepared, its profile loaded, its options set.
#[derive(Debug, Clone)]
pub struct Case {
    /// The label.
    pub label: String,
    /// The vehicle (with the case's overrides).
    pub vehicle: Vehicle,
    /// The wind profile (None: calm air).
    pub profile: Option<WindProfile>,
    /// The flight's settings.
    pub options: FlightOptions,
}

/// Loads and checks every case of `specs` with the flight settings `base` (the physics
/// switches and the wind mode of each case applied on top): labels unique, vehicle files
/// and overrides valid (an override is checked like the file itself), profiles readable, an
/// `azimuth=` only for a case flown along an azimuth. Cases that share a vehicle file and
/// overrides share one prepared vehicle.
pub fn build_cases(specs: &[CaseSpec], base: &FlightOptions) -> Result<Vec<Case>> {
    if specs.is_empty() {
        return Err(Error::Input(
            "a comparison needs at least one --case".into(),
        ));
    }
    if specs.len() > 8 {
        return Err(Error::Input(format!(
            "a comparison takes at most 8 cases ({} given)",
            specs.len()
        )));
    }
    // prepared vehicles by (file, overrides)
    let mut vehicles: Vec<(VehicleKey, Vehicle)> = Vec::new();
    let mut cases = Vec::with_capacity(specs.len());
    for (i, s) in specs.iter().enumerate() {
        check_label(&s.label).map_err(Error::Input)?;
        if specs[..i].iter().any(|o| o.label == s.label) {
            return Err(Error::Input(format!(
                "--case {}: the label is used twice",
                s.label
            )));
        }
        let key = (s.vehicle.clone(), s.overrides.clone());
        let vehicle = match vehicles.iter().find(|(k, _)| *k == key) {
            Some((_, v)) => v.clone(),
            None => {
                let v = load_case_vehicle(s)?;
                vehicles.push((key, v.clone()));
                v
            }
        };
        let profile = match &s.wind {
            CaseWind::Default => Some(
                wind::shipped_profile(wind::DEFAULT_PROFILE)
                    .expect("the default profile is shipped")?,
            ),
            CaseWind::Calm => None,
            CaseWind::File(p) => Some(wind::load_profile(p)?),
            CaseWind::Profile(p) => Some(p.as_ref().clone()),
        };
        let mut options = base.clone();
        let dynamic = Response::dynamic(s.bending, s.slosh);
        options.model.response = match (s.rigid, s.static_aeroelastic) {
            (true, _) => Response::Rigid,
            (false, true) => dynamic.static_elastic_reference(),
            (false, false) => dynamic,
        };
        options.model.wind_scale *= s.wind_scale;
        options.model.wind_mode = case_wind_mode(s, base.model.wind_mode)?;
        cases.push(Case {
            label: s.label.clone(),
            vehicle,
            profile,
            options,
        });
    }
    Ok(cases)
}

/// The wind mode case `s` flies in a comparison flown with `base`: its own `wind-mode=` at
/// its `azimuth=`, else at the comparison's azimuth, else at
/// [`DEFAULT_CASE_AZIMUTH_DEG`]; without its own, the comparison's turned to its
/// `azimuth=`. An `azimuth=` for a case flown with the magnitude is refused: it would
/// change nothing.
fn case_wind_mode(s: &CaseSpec, base: crate::wind::WindMode) -> Result<crate::wind::WindMode> {
    use crate::wind::WindMode;
    let base_azimuth = match base {
        WindMode::Azimuth { azimuth_deg } | WindMode::Vector { azimuth_deg } => Some(azimuth_deg),
        WindMode::Magnitude => None,
    };
    let azimuth = s
        .azimuth_deg
        .or(base_azimuth)
        .unwrap_or(DEFAULT_CASE_AZIMUTH_DEG);
    let mode = match s.wind_mode {
        Some(m) => m.at(azimuth),
        None => match base {
            WindMode::Magnitude => WindMode::Magnitude,
            WindMode::Azimuth { .. } => WindMode::Azimuth {
                azimuth_deg: azimuth,
            },
            WindMode::Vector { .. } => WindMode::Vector {
                azimuth_deg: azimuth,
            },
        },
    };
    if s.azimuth_deg.is_some() && mode == WindMode::Magnitude {
        return Err(Error::Input(format!(
            "--case {}: azimuth= needs the case flown along an azimuth (wind-mode=azimuth or \
             vector; it flies the magnitude, which has none)",
            s.label
        )));
    }
    Ok(mode)
}

/// What makes two cases' vehicles the same: the file and the overrides.
type VehicleKey = (Option<PathBuf>, Vec<(String, String)>);

fn load_case_vehicle(s: &CaseSpec) -> Result<Vehicle> {
    let (text, file) = match &s.vehicle {
        // through the input layer, as `--vehicle` (a regular file of bounded size: a FIFO or a
        // device is refused before a byte is read)
        Some(p) => (
            crate::io::read_text(p).map_err(|e| {
                Error::Input(format!(
                    "{}: {}: cannot read the vehicle file: {}",
                    p.display(),
                    e.line.map_or("file".into(), |l| format!("line {l}")),
                    e.message
                ))
            })?,
            p.display().to_string(),
        ),
        None => (
            DEFAULT_BOOSTER_TOML.to_string(),
            "assets/booster.toml".into(),
        ),
    };
    let text = if s.overrides.is_empty() {
        text
    } else {
        apply_overrides(&text, &file, &s.overrides)?
    };
    let shown = if s.overrides.is_empty() {
        file
    } else {
        let sets: Vec<String> = s
            .overrides
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        format!("{file} (with --set {})", sets.join(", "))
    };
    Vehicle::from_toml(&text, &shown).map_err(|e| Error::Input(e.to_string()))
}

/// One flown case.
#[derive(Debug, Clone)]
pub struct CaseResult {
    /// The case.
    pub case: Case,
    /// Its flight.
    pub trajectory: Trajectory,
    /// Its summary.
    pub summary: FlightSummary,
}

/// Flies every case (in parallel) and summarizes each, with the warnings `run` gives
/// ([`crate::analysis::assess`]). A case that fails to fly fails the
/// comparison, naming the case (bad flight options are input errors, exit 2; a flight
/// failure exits 1).
pub fn fly_cases(cases: Vec<Case>) -> Result<Vec<CaseResult>> {
    cases
        .into_par_iter()
        .map(|case| {
            let trajectory =
                fly(&case.vehicle, case.profile.as_ref(), &case.options).map_err(|e| match e {
                    FlightError::Options(m) => Error::Input(format!("case {}: {m}", case.label)),
                    e => Error::Run(format!("case {}: {e}", case.label)),
                })?;
            let mut summary = summarize(&trajectory, None, None);
            // the warnings `run` gives the same flight (its reliability layer)
            summary.warnings = crate::analysis::assess(
                &case.vehicle,
                &trajectory,
                &crate::analysis::TrustCriteria::default(),
            );
            Ok(CaseResult {
                case,
                trajectory,
                summary,
            })
        })
        .collect()
}

/// The figures of one case for the comparison table and its JSON.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseRow {
    /// The label.
    pub label: String,
    /// The vehicle flown (with its overrides).
    pub vehicle: String,
    /// The profile flown (None: calm air).
    pub profile: Option<String>,
    /// Flexible, rigid, or which freedoms are frozen.
    pub response: String,
    /// Why the flight ended.
    pub stop: crate::flight::StopReason,
    /// Final time (s).
    pub final_time_s: f64,
    /// Peak bending moment at the load station (N m) and its time (s).
    pub peak_bending_moment_n_m: (f64, f64),
    /// Peak |q1|, the first mode's nose deflection (m).
    pub peak_first_mode_m: f64,
    /// Peak |xi_k| over the slosh masses (m).
    pub peak_slosh_m: f64,
    /// Peak gimbal angle (rad).
    pub peak_gimbal_rad: f64,
    /// Peak total angle of attack (rad), in aerodynamic flight (flown in both planes, the
    /// pitch plane's angle of attack; the total of both planes is in `two_plane`).
    pub peak_alpha_total_rad: f64,
    /// Flown in both planes (the vector wind): the yaw plane's and the resultant's peaks
    /// (the fields above are then the pitch plane's); None in the pitch plane alone.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub two_plane: Option<CaseTwoPlane>,
    /// The flight's warnings ([`crate::analysis::assess`], as `run` gives them).
    pub warnings: Vec<CaseWarning>,
    /// Whether one of them makes the flight untrusted (`run` exits 1 on it).
    pub untrusted: bool,
}

/// The peaks of a case flown in both planes, beside its pitch plane's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CaseTwoPlane {
    /// The flight azimuth A (deg from north toward east): the pitch plane holds it, the
    /// crosswind is along 90 deg to its left.
    pub azimuth_deg: f64,
    /// The peaks ([`crate::study::ensemble::TwoPlanePeaks`], as a batch row carries them).
    #[serde(flatten)]
    pub peaks: crate::study::ensemble::TwoPlanePeaks,
    /// Peak yaw gimbal angle delta_y (rad).
    pub peak_yaw_gimbal_rad: f64,
    /// Peak crossrange drift Y (m, to the left of the azimuth).
    pub peak_crossrange_m: f64,
}

/// One warning of a case: its line, and whether it makes the flight untrusted.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseWarning {
    /// The line for the user.
    pub message: String,
    /// Whether the model cannot trust the flight for it (exit code 1).
    pub untrusted: bool,
}

/// The table rows of `results`, in order.
pub fn case_rows(results: &[CaseResult]) -> Vec<CaseRow> {
    results
        .iter()
        .map(|r| {
            let s = &r.summary;
            let m = &r.case.options.model;
            let response = m.response.describe();
            CaseRow {
                label: r.case.label.clone(),
                vehicle: r.trajectory.vehicle.clone(),
                profile: r.trajectory.profile.clone(),
                response: response.into(),
                stop: s.stop,
                final_time_s: s.final_time_s,
                peak_bending_moment_n_m: (
                    s.peak_bending_moment_n_m.value,
                    s.peak_bending_moment_n_m.time_s,
                ),
                peak_first_mode_m: s.peak_modal_m.first().copied().unwrap_or(0.0),
                peak_slosh_m: s.peak_slosh_m.iter().copied().fold(0.0, f64::max),
                peak_gimbal_rad: s.peak_gimbal_rad.value.abs(),
                peak_alpha_total_rad: s.peak_alpha_total_rad.value.abs(),
                two_plane: s.two_plane.as_ref().map(|t| CaseTwoPlane {
                    azimuth_deg: match m.wind_mode {
                        crate::wind::WindMode::Vector { azimuth_deg }
                        | crate::wind::WindMode::Azimuth { azimuth_deg } => azimuth_deg,
                        crate::wind::WindMode::Magnitude => f64::NAN,
                    },
                    peaks: crate::study::ensemble::TwoPlanePeaks::of(t),
                    peak_yaw_gimbal_rad: t.peak_yaw_gimbal_rad.value,
                    peak_crossrange_m: t.peak_crossrange_m.value,
                }),
                warnings: s
                    .warnings
                    .iter()
                    .map(|w| CaseWarning {
                        message: w.message.clone(),
                        untrusted: w.untrusted,
                    })
                    .collect(),
                untrusted: s.warnings.iter().any(|w| w.untrusted),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_array_goes_to_set_whole_and_brackets_must_balance() {
        let c = parse_case("a:set.x.y=[1, 2,3],no-slosh").unwrap();
        assert_eq!(
            c.overrides,
            vec![("x.y".to_string(), "[1, 2,3]".to_string())]
        );
        assert!(!c.slosh);
        for bad in ["a:set.x=[1,2", "a:set.x=1]", "a:set.x=[[1],2"] {
            let e = parse_case(bad).unwrap_err().to_string();
            assert!(e.contains("without its"), "{bad}: {e}");
        }
    }

    #[test]
    fn a_case_reads_every_item() {
        let c = parse_case(
            "gyro16:profile=p.csv,vehicle=v.toml,set.control.rate_gain_s=0.4,no-slosh,wind-scale=-1",
        )
        .unwrap();
        assert_eq!(c.label, "gyro16");
        assert_eq!(c.wind, CaseWind::File("p.csv".into()));
        assert_eq!(c.vehicle, Some("v.toml".into()));
        assert_eq!(
            c.overrides,
            vec![("control.rate_gain_s".to_string(), "0.4".to_string())]
        );
        assert!(!c.slosh && c.bending && !c.rigid);
        assert_eq!(c.wind_scale, -1.0);
        assert_eq!((c.wind_mode, c.azimuth_deg), (None, None));
        let v = parse_case("two:wind-mode=vector,azimuth=120").unwrap();
        assert_eq!(
            (v.wind_mode, v.azimuth_deg),
            (Some(CaseWindMode::Vector), Some(120.0))
        );
        assert_eq!(parse_case("plain").unwrap(), CaseSpec::new("plain"));
        for bad in [
            "",
            ":calm",
            "a b:calm",
            "x:wibble",
            "x:wind-scale=1e9",
            "x:profile=",
            "x:wind-mode=sideways",
            "x:wind-mode=",
            "x:azimuth=north",
            "x:azimuth=1e3",
        ] {
            let e = parse_case(bad).unwrap_err().to_string();
            assert!(e.starts_with("--case") && !e.contains('\n'), "{bad}: {e}");
        }
    }

    #[test]
    fn a_case_flies_its_own_wind_mode_at_its_own_or_the_comparisons_azimuth() {
        use crate::wind::WindMode;
        let spec = |t: &str| parse_case(t).unwrap();
        let east = WindMode::Azimuth { azimuth_deg: 70.0 };
        let mode = |t: &str, base| case_wind_mode(&spec(t), base);
        // its own mode at the comparison's azimuth, or at its own
        assert_eq!(
            mode("a:wind-mode=vector", east).unwrap(),
            WindMode::Vector { azimuth_deg: 70.0 }
        );
        assert_eq!(
            mode("a:wind-mode=vector,azimuth=10", east).unwrap(),
            WindMode::Vector { azimuth_deg: 10.0 }
        );
        // the comparison's magnitude has no azimuth: the default east
        assert_eq!(
            mode("a:wind-mode=vector", WindMode::Magnitude).unwrap(),
            WindMode::Vector {
                azimuth_deg: DEFAULT_CASE_AZIMUTH_DEG
            }
        );
        assert_eq!(
            mode("a:wind-mode=magnitude", east).unwrap(),
            WindMode::Magnitude
        );
        // the comparison's mode turned to the case's azimuth, or kept
        assert_eq!(
            mode("a:azimuth=200", east).unwrap(),
            WindMode::Azimuth { azimuth_deg: 200.0 }
        );
        assert_eq!(mode("a", east).unwrap(), east);
        // an azimuth the magnitude would ignore is refused
        for (t, base) in [
            ("a:azimuth=10", WindMode::Magnitude),
            ("a:wind-mode=magnitude,azimuth=10", east),
        ] {
            let e = mode(t, base).unwrap_err().to_string();
            assert!(e.contains("azimuth= needs"), "{t}: {e}");
        }
    }

    #[test]
    fn overrides_replace_existing_keys_only_and_keep_types() {
        let text = "[control]\nrate_gain_s = 0.5\nname = \"x\"\n[[tanks]]\nradius_m = 1.5\n";
        let out = apply_overrides(
            text,
            "f.toml",
            &[
                ("control.rate_gain_s".into(), "1".into()),
                ("tanks.0.radius_m".into(), "1.25".into()),
            ],
        )
        .unwrap();
        let t: toml::Table = out.parse().unwrap();
        assert_eq!(t["control"]["rate_gain_s"].as_float(), Some(1.0));
        assert_eq!(t["tanks"][0]["radius_m"].as_float(), Some(1.25));
        for (k, v, says) in [
            ("control.rate_gain", "1", "no such key"),
            ("tanks.1.radius_m", "1", "no such key"),
            ("control.rate_gain_s", "fast", "not a TOML value"),
            ("control.rate_gain_s", "\"fast\"", "holds a float"),
            ("control.name", "3", "holds a string"),
        ] {
            let e = apply_overrides(text, "f.toml", &[(k.into(), v.into())])
                .unwrap_err()
                .to_string();
            assert!(e.starts_with("f.toml: --set") && e.contains(says), "{e}");
        }
    }
}
