//! The wind profile: horizontal wind against altitude (SI), interpolated, and its
//! resolution onto the flight's plane.

use crate::numerics::{sin_cos_deg, Pair};
use serde::Serialize;

/// The descriptive metadata of a profile file (its `# key: value` comment lines).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ProfileMetadata {
    /// `# name:` a short name (defaults to the file stem).
    pub name: String,
    /// `# site:` where the sounding was made.
    pub site: Option<String>,
    /// `# date:` when it was made.
    pub date: Option<String>,
    /// `# source:` where the data come from.
    pub source: Option<String>,
    /// `# method:` how they were measured or constructed.
    pub method: Option<String>,
}

/// A horizontal wind profile: wind vector against geometric altitude.
#[derive(Debug, Clone, PartialEq)]
pub struct WindProfile {
    /// Metadata from the file's comment lines.
    pub metadata: ProfileMetadata,
    /// Geometric altitude of each point, h (m), strictly increasing.
    altitude_m: Vec<f64>,
    /// The mean spacing of the points (m), the first guess of the look-up
    /// ([`crate::numerics::interval_index`]).
    altitude_step_m: f64,
    /// East component of the wind (toward east positive), u (m/s).
    east_m_s: Vec<f64>,
    /// North component of the wind (toward north positive), v (m/s).
    north_m_s: Vec<f64>,
    /// Wind speed |W| at each point (m/s).
    speed_m_s: Vec<f64>,
    /// The measured air of a sounding (pressure, temperature, humidity), if the file has it.
    air: Option<std::sync::Arc<crate::environment::ProfileAir>>,
}

/// The wind at one altitude.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WindSample {
    /// East component u (m/s), toward east positive.
    pub east_m_s: f64,
    /// North component v (m/s), toward north positive.
    pub north_m_s: f64,
    /// Speed |W| (m/s), interpolated from the speeds of the points.
    pub speed_m_s: f64,
}

/// How the vector wind is reduced to the in-plane wind the pitch-plane vehicle sees.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
#[serde(tag = "mode", rename_all = "lowercase")]
pub enum WindMode {
    /// The component along the flight azimuth (degrees clockwise from north), tailwind positive.
    Azimuth {
        /// Flight azimuth, degrees from north toward east (90 = an easterly launch).
        azimuth_deg: f64,
    },
    /// The seed paper's choice: the magnitude of the wind vector, applied as a tailwind.
    #[default]
    Magnitude,
    /// The whole vector, flown in both planes: the component along the flight azimuth as
    /// the tailwind (the pitch plane, as [`WindMode::Azimuth`]) and the component along the
    /// azimuth 90 degrees to the left of it as the crosswind (the yaw plane,
    /// [`WindMode::crosswind`]).
    Vector {
        /// Flight azimuth, degrees from north toward east (90 = an easterly launch).
        azimuth_deg: f64,
    },
}

impl WindMode {
    /// The in-plane (tailwind-positive) wind W (m/s) of a wind sample.
    pub fn in_plane(self, w: WindSample) -> f64 {
        component(self.tailwind_axis(), w)
    }

    /// The crosswind W_c (m/s) of a wind sample: in [`WindMode::Vector`] the component
    /// toward the azimuth 90 degrees left of the flight azimuth (the +Y axis of the flight
    /// frame X downrange, Y to the left, Z up); zero in the pitch-plane modes.
    pub fn crosswind(self, w: WindSample) -> f64 {
        match self.crosswind_axis() {
            Some(axis) => component(Some(axis), w),
            None => 0.0,
        }
    }

    /// The mode's two axes, their sines and cosines taken once ([`WindAxes`]).
    pub fn axes(self) -> WindAxes {
        WindAxes {
            tailwind: self.tailwind_axis(),
            crosswind: self.crosswind_axis(),
        }
    }

    /// (sin a, cos a) of the flight azimuth a in the azimuth and vector modes; None in
    /// magnitude mode (the speed is the in-plane wind).
    fn tailwind_axis(self) -> Axis {
        match self {
            WindMode::Magnitude => None,
            WindMode::Azimuth { azimuth_deg } | WindMode::Vector { azimuth_deg } => {
                Some(sin_cos_deg(azimuth_deg))
            }
        }
    }

    /// (sin c, cos c) of the crosswind axis's azimuth c = A - 90 deg in [`WindMode::Vector`];
    /// None in the pitch-plane modes.
    fn crosswind_axis(self) -> Option<(f64, f64)> {
        match self {
            WindMode::Vector { azimuth_deg } => Some(sin_cos_deg(azimuth_deg - 90.0)),
            _ => None,
        }
    }

    /// Whether the flight flies both planes (the vector wind).
    pub fn is_two_plane(self) -> bool {
        matches!(self, WindMode::Vector { .. })
    }
}

/// A wind mode's axes ([`WindMode::axes`]): what reading a wind component of the mode
/// needs, the sines and cosines of its azimuths taken once (a flight's model keeps them,
/// and its evaluations read the profile without a trigonometric function).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindAxes {
    /// The in-plane wind's: (sin a, cos a) of the flight azimuth a; None in magnitude mode.
    tailwind: Axis,
    /// The crosswind's: (sin c, cos c) of c = a - 90 deg; None in the pitch-plane modes.
    crosswind: Axis,
}

impl WindAxes {
    /// [`WindMode::in_plane`] of the mode of these axes, to the bit.
    #[inline]
    pub fn in_plane(self, w: WindSample) -> f64 {
        component(self.tailwind, w)
    }

    /// [`WindMode::crosswind`] of the mode of these axes, to the bit.
    #[inline]
    pub fn crosswind(self, w: WindSample) -> f64 {
        match self.crosswind {
            Some(axis) => component(Some(axis), w),
            None => 0.0,
        }
    }
}

/// The component of the wind sample `w` along `axis` ((sin, cos) of its azimuth; None:
/// the speed).
#[inline(always)]
fn component(axis: Axis, w: WindSample) -> f64 {
    match axis {
        None => w.speed_m_s,
        Some((sa, ca)) => w.east_m_s * sa + w.north_m_s * ca,
    }
}

/// East and north components (m/s, toward) of a wind of `speed` blowing *from* `direction_deg`
/// (meteorological convention: 270 is a west wind, blowing toward the east), exact at the
/// compass points ([`sin_cos_deg`]: a west wind has no north component at all).
pub fn components_from_direction(speed: f64, direction_deg: f64) -> (f64, f64) {
    let (s, c) = sin_cos_deg(direction_deg);
    // a zero component is +0 (-speed * 0 would be -0)
    let toward = |v: f64| if v == 0.0 { 0.0 } else { -speed * v };
    (toward(s), toward(c))
}

/// Meteorological "from" direction (degrees in [0, 360)) of a wind with components (east, north).
pub fn direction_from_components(east: f64, north: f64) -> f64 {
    if east == 0.0 && north == 0.0 {
        return 0.0;
    }
    let d = (-east).atan2(-north).to_degrees();
    let d = d.rem_euclid(360.0);
    if d >= 360.0 {
        0.0
    } else {
        d
    }
}

/// Why a set of points cannot form a profile (used by constructors from code, not files).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PointsError {
    /// Fewer than two points.
    #[error("a profile needs at least two points, got {0}")]
    TooFew(usize),
    /// The arrays have different lengths.
    #[error("altitude, east and north arrays differ in length")]
    Lengths,
    /// A value is not finite or out of range.
    #[error("point {index}: {problem}")]
    Point {
        /// Index of the offending point.
        index: usize,
        /// What is wrong.
        problem: String,
    },
}

impl WindProfile {
    /// A profile from SI points: altitude (m, strictly increasing, >= 0) and the east and
    /// north wind components (m/s). The speed at each point is the vector magnitude.
    pub fn from_components(
        metadata: ProfileMetadata,
        altitude_m: Vec<f64>,
        east_m_s: Vec<f64>,
        north_m_s: Vec<f64>,
    ) -> Result<Self, PointsError> {
        let speed = east_m_s
            .iter()
            .zip(&north_m_s)
            .map(|(e, n)| e.hypot(*n))
            .collect();
        Self::from_parts(metadata, altitude_m, east_m_s, north_m_s, speed)
    }

    /// A profile from SI points with speeds given separately (they must equal the vector
    /// magnitudes to round-off; a file may give speed and direction, which this keeps exact).
    pub(crate) fn from_parts(
        metadata: ProfileMetadata,
        altitude_m: Vec<f64>,
        east_m_s: Vec<f64>,
        north_m_s: Vec<f64>,
        speed_m_s: Vec<f64>,
    ) -> Result<Self, PointsError> {
        let n = altitude_m.len();
        if east_m_s.len() != n || north_m_s.len() != n || speed_m_s.len() != n {
            return Err(PointsError::Lengths);
        }
        if n < 2 {
            return Err(PointsError::TooFew(n));
        }
        for i in 0..n {
            let bad = |problem: String| Err(PointsError::Point { index: i, problem });
            let (h, e, no, s) = (altitude_m[i], east_m_s[i], north_m_s[i], speed_m_s[i]);
            if !(h.is_finite() && e.is_finite() && no.is_finite() && s.is_finite()) {
                return bad("a value is not finite".into());
            }
            if h < 0.0 {
                return bad(format!("altitude {h} m is below the surface"));
            }
            if s < 0.0 {
                return bad(format!("speed {s} m/s is negative"));
            }
            if i > 0 && h <= altitude_m[i - 1] {
                return bad(format!(
                    "altitude {h} m does not increase (previous {} m)",
                    altitude_m[i - 1]
                ));
            }
        }
        Ok(WindProfile {
            metadata,
            altitude_step_m: crate::numerics::mean_step(&altitude_m),
            altitude_m,
            east_m_s,
            north_m_s,
            speed_m_s,
            air: None,
        })
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.altitude_m.len()
    }

    /// Always false: a profile has at least two points.
    pub fn is_empty(&self) -> bool {
        self.altitude_m.is_empty()
    }

    /// The altitudes of the points (m).
    pub fn altitudes_m(&self) -> &[f64] {
        &self.altitude_m
    }

    /// The speeds of the points (m/s).
    pub fn speeds_m_s(&self) -> &[f64] {
        &self.speed_m_s
    }

    /// The east components of the points (m/s).
    pub fn east_m_s(&self) -> &[f64] {
        &self.east_m_s
    }

    /// The north components of the points (m/s).
    pub fn north_m_s(&self) -> &[f64] {
        &self.north_m_s
    }

    /// Lowest measured altitude (m).
    pub fn bottom_m(&self) -> f64 {
        self.altitude_m[0]
    }

    /// Highest measured altitude (m): where the data end.
    pub fn top_m(&self) -> f64 {
        *self.altitude_m.last().expect("at least two points")
    }

    /// The wind at geometric altitude `h` (m): linear interpolation between points,
    /// linear to zero at the surface below the lowest point, the last value above the top.
    pub fn sample(&self, h: f64) -> WindSample {
        let hs = &self.altitude_m;
        let at = |i: usize| WindSample {
            east_m_s: self.east_m_s[i],
            north_m_s: self.north_m_s[i],
            speed_m_s: self.speed_m_s[i],
        };
        // `!(h > ...)`: a NaN altitude (a diverged state) takes this branch, not an index
        if !(h > hs[0]) {
            let f = if hs[0] > 0.0 {
                (h / hs[0]).clamp(0.0, 1.0)
            } else {
                1.0
            };
            let w = at(0);
            return WindSample {
                east_m_s: w.east_m_s * f,
                north_m_s: w.north_m_s * f,
                speed_m_s: w.speed_m_s * f,
            };
        }
        let n = hs.len();
        if h >= hs[n - 1] {
            return at(n - 1);
        }
        let j = crate::numerics::interval_index(hs, h, self.altitude_step_m); // hs[j-1] <= h < hs[j]
        let (i0, i1) = (j - 1, j);
        let f = (h - hs[i0]) / (hs[i1] - hs[i0]);
        let lerp = |a: f64, b: f64| crate::numerics::lerp(a, b, f);
        WindSample {
            east_m_s: lerp(self.east_m_s[i0], self.east_m_s[i1]),
            north_m_s: lerp(self.north_m_s[i0], self.north_m_s[i1]),
            speed_m_s: lerp(self.speed_m_s[i0], self.speed_m_s[i1]),
        }
    }

    /// The in-plane wind W (m/s, tailwind positive) at altitude `h` (m) for `mode`.
    pub fn in_plane(&self, h: f64, mode: WindMode) -> f64 {
        mode.in_plane(self.sample(h))
    }

    /// A cursor reading the in-plane wind of `mode` at a run of nearby altitudes
    /// ([`InPlaneCursor::at`]): the piece of the profile (linear in altitude between two
    /// levels) that held the last altitude is kept, and an altitude on it costs one
    /// multiply-add (the altitudes of the segments along the body fall on one or a few
    /// pieces).
    pub fn in_plane_cursor(&self, mode: WindMode) -> InPlaneCursor<'_> {
        self.in_plane_cursor_on(mode.axes())
    }

    /// [`WindProfile::in_plane_cursor`] of the mode whose axes are `axes`.
    pub fn in_plane_cursor_on(&self, axes: WindAxes) -> InPlaneCursor<'_> {
        InPlaneCursor {
            profile: self,
            axis: axes.tailwind,
            piece: Piece::EMPTY,
        }
    }

    /// A cursor reading the tailwind and the crosswind of `mode` together
    /// ([`VectorCursor`]); None in the pitch-plane modes.
    pub fn vector_cursor(&self, mode: WindMode) -> Option<VectorCursor<'_>> {
        self.vector_cursor_on(mode.axes())
    }

    /// [`WindProfile::vector_cursor`] of the mode whose axes are `axes`.
    pub fn vector_cursor_on(&self, axes: WindAxes) -> Option<VectorCursor<'_>> {
        let cross = axes.crosswind?;
        Some(VectorCursor {
            profile: self,
            axes: (axes.tailwind, Some(cross)),
            piece: Piece::EMPTY,
            values: Pair::splat(0.0),
            slopes: Pair::splat(0.0),
        })
    }

    /// The crosswind W_c (m/s, [`WindMode::crosswind`]) at altitude `h` (m) for `mode`.
    pub fn crosswind(&self, h: f64, mode: WindMode) -> f64 {
        mode.crosswind(self.sample(h))
    }

    /// A cursor reading the crosswind of `mode` ([`WindMode::crosswind`]) as
    /// [`WindProfile::in_plane_cursor`] reads the in-plane wind; None in the pitch-plane
    /// modes (no crosswind).
    pub fn crosswind_cursor(&self, mode: WindMode) -> Option<InPlaneCursor<'_>> {
        self.crosswind_cursor_on(mode.axes())
    }

    /// [`WindProfile::crosswind_cursor`] of the mode whose axes are `axes`.
    pub fn crosswind_cursor_on(&self, axes: WindAxes) -> Option<InPlaneCursor<'_>> {
        axes.crosswind.map(|axis| InPlaneCursor {
            profile: self,
            axis: Some(axis),
            piece: Piece::EMPTY,
        })
    }

    /// The same profile with the wind reversed (every vector turned 180 degrees): a
    /// tailwind becomes a headwind of the same strength in azimuth mode. (In magnitude mode
    /// the speed is kept; a flight's wind scale of -1 flies it as a headwind.)
    pub fn reversed(&self) -> WindProfile {
        WindProfile {
            metadata: ProfileMetadata {
                name: format!("{} (reversed)", self.metadata.name),
                ..self.metadata.clone()
            },
            altitude_m: self.altitude_m.clone(),
            altitude_step_m: self.altitude_step_m,
            east_m_s: self.east_m_s.iter().map(|x| -x).collect(),
            north_m_s: self.north_m_s.iter().map(|x| -x).collect(),
            speed_m_s: self.speed_m_s.clone(),
            air: self.air.clone(),
        }
    }

    /// The measured atmosphere of the sounding this profile was read from, if it had
    /// pressure and temperature (see [`crate::environment::MeasuredAtmosphere`]).
    pub fn measured_air(&self) -> Option<&crate::environment::MeasuredAtmosphere> {
        self.air.as_deref().map(|a| &a.atmosphere)
    }

    /// Pressure p (Pa), temperature T (K) and dew point Td (K) measured at point `i`, where
    /// the file gave them.
    pub fn level_air(&self, i: usize) -> (Option<f64>, Option<f64>, Option<f64>) {
        self.air
            .as_deref()
            .and_then(|a| a.levels.get(i).copied())
            .unwrap_or((None, None, None))
    }

    /// The profile with the measured atmosphere `air` and the per-point measurements
    /// `levels` (p Pa, T K, Td K, one per point) attached.
    pub fn with_measured_air(
        mut self,
        air: crate::environment::MeasuredAtmosphere,
        levels: Vec<(Option<f64>, Option<f64>, Option<f64>)>,
    ) -> WindProfile {
        self.air = Some(std::sync::Arc::new(crate::environment::ProfileAir {
            atmosphere: air,
            levels,
        }));
        self
    }
}

/// The in-plane wind of one profile and wind mode read at a run of altitudes, the piece of
/// the profile that held the last one kept ([`WindProfile::in_plane_cursor`]).
#[derive(Debug, Clone)]
pub struct InPlaneCursor<'p> {
    profile: &'p WindProfile,
    /// (sin a, cos a) of the azimuth a in azimuth mode; None in magnitude mode.
    axis: Option<(f64, f64)>,
    /// The piece of the profile of the last look-up.
    piece: Piece,
}

/// One linear piece of the in-plane wind, W = value + (h - origin) slope for
/// low <= h < high.
#[derive(Debug, Clone, Copy)]
struct Piece {
    low: f64,
    high: f64,
    origin: f64,
    value: f64,
    slope: f64,
    /// Its place among the levels ([`piece_index`]); `usize::MAX` for none.
    index: usize,
}

impl Piece {
    /// No altitude is on it.
    const EMPTY: Piece = Piece {
        low: f64::INFINITY,
        high: f64::NEG_INFINITY,
        origin: 0.0,
        value: 0.0,
        slope: 0.0,
        index: usize::MAX,
    };

    /// Its wind at altitude `h` (m), on it: value + (h - origin) slope.
    #[inline(always)]
    fn wind_at(&self, h: f64) -> f64 {
        self.value + (h - self.origin) * self.slope
    }
}

impl InPlaneCursor<'_> {
    /// The in-plane wind W (m/s, tailwind positive) at altitude `h` (m):
    /// [`WindProfile::in_plane`] at `h` to round-off (within a few 1e-16 of the wind), and
    /// exactly the level's value where the two levels around `h` have the same wind.
    #[inline]
    pub fn at(&mut self, h: f64) -> f64 {
        let p = self.piece;
        if p.low <= h && h < p.high {
            return p.wind_at(h);
        }
        self.locate(h)
    }

    /// [`InPlaneCursor::at`] off the kept piece: the piece of `h` found and kept (none for a
    /// NaN altitude, which reads NaN: a diverged state's derivative comes out NaN).
    #[cold]
    fn locate(&mut self, h: f64) -> f64 {
        if h.is_nan() {
            self.piece = Piece::EMPTY;
            return f64::NAN;
        }
        let j = piece_index(self.profile, h, self.piece.index);
        self.piece = piece(self.profile, self.axis, j, h);
        self.piece.wind_at(h)
    }
}

/// Where altitude `h` (not NaN) falls among the levels of `pr`: `n` at or above the top,
/// the level index j of the interval [j - 1, j] inside, 0 below the lowest level; inside,
/// tried first next to `hint`, the last piece's place (the stations along the body cross
/// from one piece to the next; [`crate::numerics::interval_index_near`]).
fn piece_index(pr: &WindProfile, h: f64, hint: usize) -> usize {
    let hs = &pr.altitude_m;
    let n = hs.len();
    if h >= hs[n - 1] {
        n
    } else if h > hs[0] {
        crate::numerics::interval_index_near(hs, h, pr.altitude_step_m, hint)
    } else {
        0
    }
}

/// The slope (m/s per m) of a component between two levels at altitudes `(low, high)` with
/// the values `(a, b)` there: exactly zero where the two are equal.
#[inline(always)]
fn slope_between((a, b): (f64, f64), (low, high): (f64, f64)) -> f64 {
    if a == b {
        0.0
    } else {
        (b - a) / (high - low)
    }
}

/// The piece of the component along `axis` ((sin a, cos a) of its azimuth; None the speed)
/// of `pr` at the place `j` ([`piece_index`]) of altitude `h`.
fn piece(pr: &WindProfile, axis: Option<(f64, f64)>, j: usize, h: f64) -> Piece {
    let hs = &pr.altitude_m;
    let n = hs.len();
    let level = |i: usize| match axis {
        None => pr.speed_m_s[i],
        Some((sa, ca)) => pr.east_m_s[i] * sa + pr.north_m_s[i] * ca,
    };
    let constant = |low: f64, high: f64, value: f64| Piece {
        low,
        high,
        origin: 0.0,
        value,
        slope: 0.0,
        index: j,
    };
    if j == n {
        constant(hs[n - 1], f64::INFINITY, level(n - 1))
    } else if j > 0 {
        let (a, b) = (level(j - 1), level(j));
        Piece {
            low: hs[j - 1],
            high: hs[j],
            origin: hs[j - 1],
            value: a,
            slope: slope_between((a, b), (hs[j - 1], hs[j])),
            index: j,
        }
    } else if hs[0] > 0.0 && h > 0.0 {
        // linear to zero at the surface below the lowest level
        Piece {
            low: 0.0,
            high: hs[0],
            origin: 0.0,
            value: 0.0,
            slope: level(0) / hs[0],
            index: j,
        }
    } else if hs[0] > 0.0 {
        constant(f64::NEG_INFINITY, 0.0, 0.0)
    } else {
        constant(f64::NEG_INFINITY, hs[0], level(0))
    }
}

/// (sin a, cos a) of the azimuth a of a wind component; None for the speed.
type Axis = Option<(f64, f64)>;

/// The tailwind and the crosswind of one profile in [`WindMode::Vector`] read together at a
/// run of altitudes ([`WindProfile::vector_cursor`]): [`InPlaneCursor`]'s arithmetic for
/// each, one look-up of the levels for both, the two components in the two lanes of a
/// [`Pair`].
#[derive(Debug, Clone)]
pub struct VectorCursor<'p> {
    profile: &'p WindProfile,
    /// The tailwind's and the crosswind's axes ((sin a, cos a) of their azimuths).
    axes: (Axis, Axis),
    /// The two components' pieces at the last altitude: the same altitudes (one look-up of
    /// the levels), the tailwind's value and slope in lane 0, the crosswind's in lane 1.
    piece: Piece,
    values: Pair,
    slopes: Pair,
}

impl VectorCursor<'_> {
    /// (W, W_c) (m/s) at altitude `h` (m): each [`InPlaneCursor::at`]'s value to the bit.
    #[inline(always)]
    pub fn at(&mut self, h: f64) -> (f64, f64) {
        let [w, wc] = self.at_pair(h).lanes();
        (w, wc)
    }

    /// [`VectorCursor::at`] in the lanes of a [`Pair`] (W in lane 0): value + (h - origin)
    /// slope of both pieces, which share their origin.
    #[inline(always)]
    pub fn at_pair(&mut self, h: f64) -> Pair {
        let p = self.piece;
        if !(p.low <= h && h < p.high) {
            return self.locate(h);
        }
        self.values + Pair::splat(h - p.origin) * self.slopes
    }

    /// [`VectorCursor::at_pair`] off the kept pieces: the pieces of `h` found and kept (none
    /// for a NaN altitude, which reads NaN).
    #[cold]
    fn locate(&mut self, h: f64) -> Pair {
        if h.is_nan() {
            self.piece = Piece::EMPTY;
            return Pair::splat(f64::NAN);
        }
        let pr = self.profile;
        let j = piece_index(pr, h, self.piece.index);
        let (hs, n) = (&pr.altitude_m, pr.altitude_m.len());
        match self.axes {
            (Some((st, ct)), Some((sc, cc))) if j > 0 && j < n => {
                // between two levels (the common case): both components' levels in the
                // two lanes, each [`piece`]'s value and slope to the bit
                let (sines, cosines) = (Pair::new(st, sc), Pair::new(ct, cc));
                let level = |i: usize| {
                    Pair::splat(pr.east_m_s[i]) * sines + Pair::splat(pr.north_m_s[i]) * cosines
                };
                let (a, b) = (level(j - 1), level(j));
                let (low, high) = (hs[j - 1], hs[j]);
                let ([a0, a1], [b0, b1]) = (a.lanes(), b.lanes());
                let slopes = [
                    slope_between((a0, b0), (low, high)),
                    slope_between((a1, b1), (low, high)),
                ];
                self.piece = Piece {
                    low,
                    high,
                    origin: low,
                    value: a0,
                    slope: slopes[0],
                    index: j,
                };
                (self.values, self.slopes) = (a, Pair::new(slopes[0], slopes[1]));
            }
            _ => {
                let (a, b) = (piece(pr, self.axes.0, j, h), piece(pr, self.axes.1, j, h));
                // one look-up: the same altitudes and origin for both components
                debug_assert!(a.low == b.low && a.high == b.high && a.origin == b.origin);
                self.piece = a;
                (self.values, self.slopes) =
                    (Pair::new(a.value, b.value), Pair::new(a.slope, b.slope));
            }
        }
        self.values + Pair::splat(h - self.piece.origin) * self.slopes
    }
}

/// The measured air a flight with `model` through `profile` uses instead of US76: the
/// profile's with [`crate::environment::AtmosphereModel::Sounding`] when it has one, otherwise `None`.
pub fn measured(
    model: crate::environment::AtmosphereModel,
    profile: Option<&WindProfile>,
) -> Option<&crate::environment::MeasuredAtmosphere> {
    match model {
        crate::environment::AtmosphereModel::Sounding => profile.and_then(|p| p.measured_air()),
        crate::environment::AtmosphereModel::Standard => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wind::{load_profile, shipped_profile, SHIPPED_PROFILES};

    fn two_point() -> WindProfile {
        let (e0, n0) = components_from_direction(10.0, 270.0);
        let (e1, n1) = components_from_direction(30.0, 270.0);
        WindProfile::from_components(
            ProfileMetadata::default(),
            vec![1000.0, 2000.0],
            vec![e0, e1],
            vec![n0, n1],
        )
        .unwrap()
    }

    #[test]
    fn the_cursor_reads_the_wind_of_in_plane() {
        // a shipped profile (uneven levels) in both modes, at altitudes in runs up and down
        // the body, jumps, below the lowest level, above the top and NaN: within round-off
        // of the wind; and a uniform stretch exactly
        let p = shipped_profile("trail-e.csv")
            .expect("shipped")
            .expect("parses");
        let (bottom, top) = (p.bottom_m(), p.top_m());
        let mut hs = vec![-30.0, 0.0, 0.5 * bottom, bottom, top, top + 100.0, f64::NAN];
        for k in 0..400 {
            // 60 segments of 0.65 m at 3,000 m, then the same run downward, then jumps
            hs.push(3000.0 + 0.65 * (k % 60) as f64);
            hs.push(9000.0 - 0.65 * (k % 60) as f64);
            hs.push(bottom + (top - bottom) * ((k * 37) % 400) as f64 / 400.0);
        }
        for mode in [WindMode::Magnitude, WindMode::Azimuth { azimuth_deg: 73.0 }] {
            let mut c = p.in_plane_cursor(mode);
            for &h in &hs {
                let (a, b) = (c.at(h), p.in_plane(h, mode));
                assert!(
                    (a - b).abs() <= 1e-13 * (1.0 + b.abs()) || (a.is_nan() && b.is_nan()),
                    "{mode:?} at {h} m: cursor {a}, in_plane {b}"
                );
            }
        }
        let flat = WindProfile::from_components(
            ProfileMetadata::default(),
            vec![0.0, 500.0, 1000.0, 4000.0],
            vec![3.0, 7.1, 7.1, 9.0],
            vec![0.0, 0.3, 0.3, 1.0],
        )
        .unwrap();
        for mode in [WindMode::Magnitude, WindMode::Azimuth { azimuth_deg: 73.0 }] {
            let mut c = flat.in_plane_cursor(mode);
            for k in 0..60 {
                let h = 700.0 + 0.65 * k as f64;
                assert_eq!(c.at(h).to_bits(), flat.in_plane(h, mode).to_bits(), "{h} m");
            }
        }
    }

    #[test]
    fn the_search_from_the_last_piece_finds_the_place_of_the_search_from_scratch() {
        // uneven levels (a shipped profile), every hint (none, each level, past the top) and
        // altitudes below, on, between and above the levels: the place is the interval
        // xs[j - 1] <= h < xs[j] (partition_point's), whatever the hint
        let p = shipped_profile("trail-e.csv")
            .expect("shipped")
            .expect("parses");
        let hs = &p.altitude_m;
        let n = hs.len();
        let mut alts = vec![-10.0, 0.0, 0.5 * hs[0], hs[n - 1], hs[n - 1] + 1.0];
        for w in hs.windows(2) {
            alts.extend([w[0], 0.5 * (w[0] + w[1]), w[1] - 1e-9 * w[1]]);
        }
        let mut hints: Vec<usize> = (0..=n + 1).collect();
        hints.push(usize::MAX);
        for &h in &alts {
            let want = if h >= hs[n - 1] {
                n
            } else if h > hs[0] {
                hs.partition_point(|&v| v <= h)
            } else {
                0
            };
            for &hint in &hints {
                assert_eq!(piece_index(&p, h, hint), want, "{h} m, hint {hint}");
            }
        }
    }

    #[test]
    fn meteorological_direction_convention() {
        let (e, n) = components_from_direction(10.0, 270.0); // west wind blows toward east
        assert!((e - 10.0).abs() < 1e-12 && n.abs() < 1e-12);
        let (e, n) = components_from_direction(10.0, 0.0); // north wind blows toward south
        assert!(e.abs() < 1e-12 && (n + 10.0).abs() < 1e-12);
        for d in [0.0, 45.0, 135.0, 270.0, 359.0] {
            let (e, n) = components_from_direction(7.0, d);
            assert!((direction_from_components(e, n) - d).abs() < 1e-9);
        }
    }

    #[test]
    fn interpolates_and_extends_to_the_surface() {
        let p = two_point();
        assert!((p.sample(1500.0).speed_m_s - 20.0).abs() < 1e-12);
        assert!((p.sample(500.0).speed_m_s - 5.0).abs() < 1e-12);
        assert_eq!(p.sample(0.0).speed_m_s, 0.0);
        assert!((p.sample(5000.0).speed_m_s - 30.0).abs() < 1e-12);
        assert!((p.sample(1000.0).speed_m_s - 10.0).abs() < 1e-12);
        assert!((p.sample(2000.0).speed_m_s - 30.0).abs() < 1e-12);
    }

    #[test]
    fn azimuth_component_is_tailwind_positive() {
        let p = two_point();
        let east = WindMode::Azimuth { azimuth_deg: 90.0 };
        let west = WindMode::Azimuth { azimuth_deg: 270.0 };
        let north = WindMode::Azimuth { azimuth_deg: 0.0 };
        assert!((p.in_plane(2000.0, east) - 30.0).abs() < 1e-12);
        assert!((p.in_plane(2000.0, west) + 30.0).abs() < 1e-12);
        assert!(p.in_plane(2000.0, north).abs() < 1e-12);
        assert!((p.in_plane(2000.0, WindMode::Magnitude) - 30.0).abs() < 1e-12);
        let r = p.reversed();
        assert!((r.in_plane(2000.0, east) + 30.0).abs() < 1e-12);
    }

    #[test]
    fn the_crosswind_blows_toward_the_left_of_the_flight() {
        // a wind toward the north (from 180 deg): for an east launch it is a crosswind
        // along +Y (the left), for a west launch along -Y, for a north launch a tailwind
        let (e, n) = components_from_direction(20.0, 180.0);
        let p = WindProfile::from_components(
            ProfileMetadata::default(),
            vec![0.0, 10_000.0],
            vec![e, e],
            vec![n, n],
        )
        .unwrap();
        let v = |a: f64| WindMode::Vector { azimuth_deg: a };
        assert!((p.crosswind(5000.0, v(90.0)) - 20.0).abs() < 1e-12);
        assert!(p.in_plane(5000.0, v(90.0)).abs() < 1e-12);
        assert!((p.crosswind(5000.0, v(270.0)) + 20.0).abs() < 1e-12);
        assert!((p.in_plane(5000.0, v(0.0)) - 20.0).abs() < 1e-12);
        assert!(p.crosswind(5000.0, v(0.0)).abs() < 1e-12);
        // the pitch-plane modes have no crosswind; the tailwind of `vector` is `azimuth`'s
        for m in [WindMode::Magnitude, WindMode::Azimuth { azimuth_deg: 90.0 }] {
            assert_eq!(p.crosswind(5000.0, m), 0.0);
            assert!(!m.is_two_plane() && p.crosswind_cursor(m).is_none());
        }
        let q = two_point();
        for h in [0.0, 500.0, 1500.0, 2500.0, 9000.0] {
            assert_eq!(
                q.in_plane(h, v(73.0)),
                q.in_plane(h, WindMode::Azimuth { azimuth_deg: 73.0 })
            );
        }
    }

    #[test]
    fn the_vector_cursor_reads_each_component_as_its_own_cursor_does() {
        // a wind that turns and changes speed between five levels
        let (east, north): (Vec<f64>, Vec<f64>) = [
            (10.0, 270.0),
            (25.0, 300.0),
            (25.0, 300.0),
            (40.0, 20.0),
            (5.0, 140.0),
        ]
        .iter()
        .map(|&(s, d)| components_from_direction(s, d))
        .unzip();
        let p = WindProfile::from_components(
            ProfileMetadata::default(),
            vec![300.0, 1000.0, 1800.0, 2600.0, 4000.0],
            east,
            north,
        )
        .unwrap();
        let mode = WindMode::Vector { azimuth_deg: 73.0 };
        let mut both = p.vector_cursor(mode).unwrap();
        let mut tail = p.in_plane_cursor(mode);
        let mut cross = p.crosswind_cursor(mode).unwrap();
        for k in 0..400 {
            let h = -50.0 + 12.5 * k as f64;
            if k == 100 {
                // a jump back down the profile: both look up again
                assert_eq!(both.at(350.0), (tail.at(350.0), cross.at(350.0)));
            }
            let (w, wc) = both.at(h);
            assert_eq!(w, tail.at(h), "tailwind at {h} m");
            assert_eq!(wc, cross.at(h), "crosswind at {h} m");
            assert!((wc - p.crosswind(h, mode)).abs() < 1e-12);
        }
        assert!(both.at(f64::NAN).0.is_nan());
    }

    #[test]
    fn the_embedded_profiles_are_the_shipped_files() {
        for (name, _) in SHIPPED_PROFILES {
            let embedded = shipped_profile(name).unwrap().unwrap();
            let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("profiles")
                .join(name);
            let file = load_profile(&path).unwrap();
            assert_eq!(embedded.altitudes_m(), file.altitudes_m(), "{name}");
            assert_eq!(embedded.speeds_m_s(), file.speeds_m_s(), "{name}");
        }
        assert!(shipped_profile("nothing.csv").is_none());
    }

    #[test]
    fn rejects_bad_points() {
        let m = ProfileMetadata::default;
        assert!(WindProfile::from_components(m(), vec![1.0], vec![0.0], vec![0.0]).is_err());
        assert!(
            WindProfile::from_components(m(), vec![2.0, 1.0], vec![0.0; 2], vec![0.0; 2]).is_err()
        );
        assert!(
            WindProfile::from_components(m(), vec![1.0, f64::NAN], vec![0.0; 2], vec![0.0; 2])
                .is_err()
        );
    }
}
