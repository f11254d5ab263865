//! The rows of a batch: one flight's peaks or why it failed, and the shard it belongs to.

use crate::flight::StopReason;
use serde::Serialize;
use std::path::Path;

/// A deterministic slice of a batch: the `index`-th (0-based) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
pub struct Shard {
    /// Which slice, 0 to count - 1.
    pub index: usize,
    /// How many slices.
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> std::result::Result<Shard, String> {
        let bad = || format!("'{s}': give I/N with 0 <= I < N, for example 0/4");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl Shard {
    /// The items at positions p with p mod count == index.
    pub fn select<T>(&self, items: Vec<T>) -> Vec<T> {
        items
            .into_iter()
            .enumerate()
            .filter(|(p, _)| p % self.count == self.index)
            .map(|(_, x)| x)
            .collect()
    }
}

/// The sort key of a profile path: its text.
pub fn path_key(p: &Path) -> String {
    p.display().to_string()
}

/// The peaks of one flight, SI; each signed value is the one of largest magnitude.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FlightPeaks {
    /// Why the flight ended.
    pub stop: StopReason,
    /// Final time (s).
    pub final_time_s: f64,
    /// Peak bending moment at the load station (N m).
    pub peak_bending_moment_n_m: f64,
    /// Its time (s).
    pub peak_bending_moment_time_s: f64,
    /// Its altitude (m).
    pub peak_bending_moment_altitude_m: f64,
    /// Peak q alpha (Pa rad).
    pub peak_q_alpha_pa_rad: f64,
    /// Its time (s).
    pub peak_q_alpha_time_s: f64,
    /// Peak gimbal angle (rad).
    pub peak_gimbal_rad: f64,
    /// Peak total angle of attack (rad).
    pub peak_alpha_total_rad: f64,
    /// Peak bending moment of the rigid comparison (N m), with `--rigid-compare`.
    pub rigid_peak_bending_moment_n_m: Option<f64>,
    /// The elastic increment as a fraction of the rigid peak, |M_flex| / |M_rigid| - 1, with
    /// `--rigid-compare`: the whole elastic increment, static and dynamic (the column was
    /// `dynamic_amplification` in `lvwind-batch 1`).
    pub elastic_increment_fraction: Option<f64>,
    /// Peak bending moment of the static-aeroelastic reference (N m), with `--rigid-compare`.
    pub static_elastic_peak_bending_moment_n_m: Option<f64>,
    /// Static aeroelastic factor |M_static-elastic| / |M_rigid|, with `--rigid-compare`.
    pub static_aeroelastic_factor: Option<f64>,
    /// Dynamic amplification |M_flex| / |M_static-elastic|, with `--rigid-compare`.
    pub dynamic_amplification_factor: Option<f64>,
    /// Peak of the dynamic increment M_flex - M_static-elastic at the station (N m), with
    /// `--rigid-compare`.
    pub peak_dynamic_increment_n_m: Option<f64>,
    /// The smallest margin of safety of each indicator of
    /// [`crate::analysis::INDICATORS`] (None: the vehicle has no allowable for it, or its load
    /// is never positive); no persistence increment.
    pub margins_of_safety: [Option<f64>; 4],
    /// The smallest margin of safety of the flight, of any indicator.
    pub minimum_margin_of_safety: Option<f64>,
    /// Its indicator.
    pub limiting_indicator: Option<crate::analysis::Indicator>,
    /// Its station (m; None for q-alpha).
    pub limiting_station_m: Option<f64>,
    /// Its time (s).
    pub limiting_time_s: Option<f64>,
    /// The calendar month of the sounding (1 to 12): from its own date, else from the name
    /// of the directory holding it ("2019-01", "01", "jan", "january"); None when neither
    /// says.
    pub month: Option<u32>,
    /// The smallest upper gain margin of the flexible loop (dB), over lift-off and every
    /// 10 s to burnout, of the flight's vehicle in calm air (the "GM+" of the flexible loop
    /// in `lvwind stability --calm`); with `batch --dispersions ... --loop-margins` only.
    pub flexible_loop_gain_margin_db: Option<f64>,
    /// The yaw plane's and the resultant's peaks, in a batch flown in both planes
    /// (`--wind-mode vector`); None in the pitch plane alone, where the fields above are
    /// the whole flight's and, flown in both planes, the pitch plane's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub two_plane: Option<TwoPlanePeaks>,
}

/// The peaks of one flight in both planes ([`crate::analysis::TwoPlaneSummary`]), SI; each
/// signed value is the one of largest magnitude. The moments are at the load station but
/// for the resultant envelope's, the largest anywhere along the body.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TwoPlanePeaks {
    /// Peak yaw-plane bending moment at the load station M_yaw (N m).
    pub peak_yaw_bending_moment_n_m: f64,
    /// Its time (s).
    pub peak_yaw_bending_moment_time_s: f64,
    /// Peak resultant bending moment at the load station |(M_pitch, M_yaw)| (N m).
    pub peak_resultant_moment_n_m: f64,
    /// Its time (s).
    pub peak_resultant_moment_time_s: f64,
    /// Its direction atan2(M_yaw, M_pitch) (deg from the pitch plane's positive moment).
    pub peak_resultant_direction_deg: f64,
    /// The largest resultant moment anywhere along the body (N m): the peak of the
    /// resultant envelope.
    pub resultant_envelope_peak_n_m: f64,
    /// Its station (m from the gimbal).
    pub resultant_envelope_station_m: f64,
    /// Its time (s).
    pub resultant_envelope_time_s: f64,
    /// Its direction atan2(M_yaw, M_pitch) (deg).
    pub resultant_envelope_direction_deg: f64,
    /// Peak total angle of attack of both planes alpha_T = atan2(|(v_a, w_a)|, u_a) (rad),
    /// in aerodynamic flight.
    pub peak_alpha_total_both_planes_rad: f64,
    /// Peak q alpha_T on the total angle of both planes (Pa rad), in aerodynamic flight.
    pub peak_q_alpha_total_pa_rad: f64,
    /// Peak sideslip beta (rad), in aerodynamic flight.
    pub peak_sideslip_rad: f64,
}

impl TwoPlanePeaks {
    /// The two-plane peaks of a flight's summary `t`.
    pub fn of(t: &crate::analysis::TwoPlaneSummary) -> TwoPlanePeaks {
        let e = &t.resultant_envelope_peak;
        TwoPlanePeaks {
            peak_yaw_bending_moment_n_m: t.peak_yaw_bending_moment_n_m.value,
            peak_yaw_bending_moment_time_s: t.peak_yaw_bending_moment_n_m.time_s,
            peak_resultant_moment_n_m: t.peak_resultant_moment_n_m.value,
            peak_resultant_moment_time_s: t.peak_resultant_moment_n_m.time_s,
            peak_resultant_direction_deg: t.peak_resultant_direction_deg,
            resultant_envelope_peak_n_m: e.moment_n_m,
            resultant_envelope_station_m: e.station_m,
            resultant_envelope_time_s: e.time_s,
            resultant_envelope_direction_deg: e.direction_deg,
            peak_alpha_total_both_planes_rad: t.peak_total_angle_of_attack_rad.value,
            peak_q_alpha_total_pa_rad: t.peak_q_alpha_total_pa_rad.value,
            peak_sideslip_rad: t.peak_sideslip_rad.value,
        }
    }
}

/// The months' short names, January first.
pub const MONTH_NAMES: [&str; 12] = [
    "Jan", "Feb", "Mar", "Apr", "May", "Jun", "Jul", "Aug", "Sep", "Oct", "Nov", "Dec",
];

/// The month (1 to 12) a directory's name says: "2019-01", "01", "1", "jan", "January".
pub fn month_of_name(name: &str) -> Option<u32> {
    let n = name.trim().to_ascii_lowercase();
    let tail = n.rsplit(['-', '_']).next().unwrap_or(&n);
    if let Ok(m) = tail.parse::<u32>() {
        return (1..=12).contains(&m).then_some(m);
    }
    let full = [
        "january",
        "february",
        "march",
        "april",
        "may",
        "june",
        "july",
        "august",
        "september",
        "october",
        "november",
        "december",
    ];
    (0..12)
        .find(|&i| {
            tail == MONTH_NAMES[i].to_ascii_lowercase()
                || tail == full[i]
                || (tail == "sept" && i == 8)
        })
        .map(|i| i as u32 + 1)
}

/// The month of a sounding: its date's, else its directory's ([`month_of_name`]).
pub fn month_of(date: Option<&str>, path: &Path) -> Option<u32> {
    date.and_then(crate::wind::ReleaseTime::parse)
        .map(|t| t.month)
        .or_else(|| {
            path.parent()
                .and_then(|d| d.file_name())
                .and_then(|d| month_of_name(&d.to_string_lossy()))
        })
}

/// One flight of a batch: its profile and its peaks, or why it failed.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightRow {
    /// The profile's path, as text.
    pub profile: String,
    /// The peaks, or the reason of the failure.
    pub result: std::result::Result<FlightPeaks, String>,
    /// The warnings of a flight that succeeded ([`crate::analysis::assess`]), one line each.
    pub warnings: Vec<String>,
    /// Whether one of them makes the flight untrusted ([`crate::analysis::FlightWarning::untrusted`]).
    pub untrusted: bool,
    /// The dispersed vehicle's sample index, in a batch with `--dispersions`.
    pub sample: Option<u64>,
    /// Its dispersed parameters' values, in the dispersions file's order (empty otherwise).
    pub parameters: Vec<f64>,
}

impl FlightRow {
    /// Whether the flight succeeded.
    pub fn ok(&self) -> bool {
        self.result.is_ok()
    }

    /// The row's status: `failed`, `untrusted` (a warning the model cannot trust),
    /// `warning` (warnings only) or `ok`.
    pub fn status(&self) -> &'static str {
        if self.result.is_err() {
            "failed"
        } else if self.untrusted {
            "untrusted"
        } else if !self.warnings.is_empty() {
            "warning"
        } else {
            "ok"
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn months_of_directory_names_and_dates() {
        use super::{month_of, month_of_name};
        for (n, m) in [
            ("2019-01", Some(1)),
            ("01", Some(1)),
            ("12", Some(12)),
            ("Jan", Some(1)),
            ("september", Some(9)),
            ("sept", Some(9)),
            ("winds_2020_may", Some(5)),
            ("13", None),
            ("soundings", None),
        ] {
            assert_eq!(month_of_name(n), m, "{n}");
        }
        let p = std::path::Path::new("by-month/03/x.cdf");
        assert_eq!(month_of(Some("2006-01-19 05:03:00 UTC"), p), Some(1));
        assert_eq!(month_of(None, p), Some(3));
        assert_eq!(month_of(Some("1963 (reconstructed)"), p), Some(3));
    }
}
