//! Margins of safety of a flight's loads against the vehicle's allowables
//! ([`crate::vehicle::Allowables`]): along the body at every sample, their minimum over the
//! flight with its station, time and limiting indicator, and the load increments that
//! protect a verdict against the wind changing between the balloon and the launch.
//!
//! At station s the thin-walled shell of radius R(s) carries the axial compressive load P(s)
//! (compression positive) and the bending moment M(s) as an equivalent axial load
//! P_eq = P +- 2 |M| / R, spread over the circumference 2 pi R: the line loads
//!
//! N_c(s) = P / (2 pi R) + |M| / (pi R^2)   (the compressive side),
//! N_t(s) = |M| / (pi R^2) - P / (2 pi R)   (the tensile side),
//!
//! in N per metre of circumference. Each load L with an allowable A has the margin of safety
//! MS = A / (FS x L) - 1 (FS the factor of safety); a load that is not positive has no
//! margin to lose. The indicators are the two line loads and the bending moment at every
//! grid edge with a positive radius (the nose tip has none), and the whole vehicle's q-alpha
//! q |alpha_total| in aerodynamic flight. Tank pressure, which relieves the compression, is
//! not modelled: the line loads are those of an unpressurized shell (conservative).
//!
//! Flown in both planes, M is the resultant |(M_pitch, M_yaw)| at each edge (the shell is
//! axisymmetric, so that its largest line load lies in the plane of the resultant moment)
//! and alpha_total the total angle of attack alpha_T ([`Sample::moment_magnitude_at`],
//! [`Sample::total_angle_of_attack_rad`]).

use crate::flight::{Sample, Trajectory};
use crate::vehicle::{Airframe, Allowables};
use serde::Serialize;

/// What a margin of safety is judged on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Indicator {
    /// The compressive line load N_c (N/m).
    CompressionLineLoad,
    /// The tensile line load N_t (N/m).
    TensionLineLoad,
    /// The bending moment |M| (N m).
    BendingMoment,
    /// q-alpha, q |alpha_total| (Pa rad).
    QAlpha,
}

/// The indicators, in the order of the tables.
pub const INDICATORS: [Indicator; 4] = [
    Indicator::CompressionLineLoad,
    Indicator::TensionLineLoad,
    Indicator::BendingMoment,
    Indicator::QAlpha,
];

impl Indicator {
    /// The key (as in JSON and CSV).
    pub fn key(self) -> &'static str {
        match self {
            Indicator::CompressionLineLoad => "compression_line_load",
            Indicator::TensionLineLoad => "tension_line_load",
            Indicator::BendingMoment => "bending_moment",
            Indicator::QAlpha => "q_alpha",
        }
    }

    /// In words, for the printed tables.
    pub fn words(self) -> &'static str {
        match self {
            Indicator::CompressionLineLoad => "compression line load",
            Indicator::TensionLineLoad => "tension line load",
            Indicator::BendingMoment => "bending moment",
            Indicator::QAlpha => "q-alpha",
        }
    }

    /// The per-section allowables of a body indicator (None for q-alpha or when not given).
    fn per_section(self, a: &Allowables) -> Option<&[f64]> {
        match self {
            Indicator::CompressionLineLoad => a.compression_line_load_n_m.as_deref(),
            Indicator::TensionLineLoad => a.tension_line_load_n_m.as_deref(),
            Indicator::BendingMoment => a.bending_moment_n_m.as_deref(),
            Indicator::QAlpha => None,
        }
    }
}

/// The line loads (N_c, N_t) (N/m) of the axial compressive load `axial_n` (N) and the
/// bending moment `moment_n_m` (N m) on a shell of radius `radius_m` (m).
pub fn line_loads(axial_n: f64, moment_n_m: f64, radius_m: f64) -> (f64, f64) {
    let axial = axial_n / (2.0 * std::f64::consts::PI * radius_m);
    let bending = moment_n_m.abs() / (std::f64::consts::PI * radius_m * radius_m);
    (axial + bending, bending - axial)
}

/// The margin of safety A / (FS L) - 1 of the load `load` against the allowable `allowable`
/// with the factor of safety `fs`; +infinity for a load that is not positive.
pub fn margin_of_safety(allowable: f64, fs: f64, load: f64) -> f64 {
    if load > 0.0 {
        allowable / (fs * load) - 1.0
    } else {
        f64::INFINITY
    }
}

/// A load increment added to every sample's loads before they are judged: at each grid edge
/// for the body indicators, one value for q-alpha.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoadIncrement {
    /// Where it comes from, in words.
    pub source: String,
    /// Compressive line load increment at each grid edge (N/m).
    pub compression_line_load_n_m: Vec<f64>,
    /// Tensile line load increment at each grid edge (N/m).
    pub tension_line_load_n_m: Vec<f64>,
    /// Bending moment increment at each grid edge (N m).
    pub bending_moment_n_m: Vec<f64>,
    /// q-alpha increment (Pa rad).
    pub q_alpha_pa_rad: f64,
}

impl LoadIncrement {
    fn at(&self, i: Indicator, e: usize) -> f64 {
        match i {
            Indicator::CompressionLineLoad => self.compression_line_load_n_m[e],
            Indicator::TensionLineLoad => self.tension_line_load_n_m[e],
            Indicator::BendingMoment => self.bending_moment_n_m[e],
            Indicator::QAlpha => self.q_alpha_pa_rad,
        }
    }
}

/// The largest load of each indicator over a flight: at each grid edge for the body
/// indicators (over every sample), and q-alpha's over the samples in aerodynamic flight.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoadEnvelopes {
    /// Grid-edge stations (m).
    pub station_m: Vec<f64>,
    /// Largest compressive line load at each edge (N/m; 0 at an edge without radius).
    pub compression_line_load_n_m: Vec<f64>,
    /// Largest tensile line load at each edge (N/m; it may be negative: never in tension).
    pub tension_line_load_n_m: Vec<f64>,
    /// Largest |M| at each edge (N m).
    pub bending_moment_n_m: Vec<f64>,
    /// Largest q |alpha_total| (Pa rad).
    pub q_alpha_pa_rad: f64,
}

/// The radius of every grid edge of `airframe`, with None where the shell has none (the
/// nose tip).
fn edge_radii(airframe: &Airframe, stations: &[f64]) -> Vec<Option<f64>> {
    let tiny = 1e-9 * airframe.length_m;
    stations
        .iter()
        .map(|&s| Some(airframe.radius_at(s)).filter(|r| *r > tiny))
        .collect()
}

/// The q-alpha of sample `s`: q |alpha_total| in aerodynamic flight (flown in both planes,
/// q alpha_T), else 0.
pub fn q_alpha_of(s: &Sample) -> f64 {
    if s.in_aerodynamic_flight() {
        s.dynamic_pressure_pa * s.total_angle_of_attack_rad()
    } else {
        0.0
    }
}

/// The loads of indicator `i` at edge `e` of sample `s` (the radius `r` of the edge).
fn load_at(i: Indicator, s: &Sample, e: usize, r: Option<f64>) -> Option<f64> {
    let m = s.moment_magnitude_at(e);
    match i {
        Indicator::BendingMoment => Some(m),
        Indicator::QAlpha => Some(q_alpha_of(s)),
        _ => {
            let (c, t) = line_loads(s.axial_load_distribution_n[e], m, r?);
            Some(if i == Indicator::CompressionLineLoad {
                c
            } else {
                t
            })
        }
    }
}

/// The envelope of every indicator's load over the flight `t` of `airframe`.
pub fn load_envelopes(airframe: &Airframe, t: &Trajectory) -> LoadEnvelopes {
    let st = &t.load_stations_m;
    let radii = edge_radii(airframe, st);
    let n = st.len();
    let mut env = LoadEnvelopes {
        station_m: st.clone(),
        compression_line_load_n_m: vec![0.0; n],
        tension_line_load_n_m: vec![f64::NEG_INFINITY; n],
        bending_moment_n_m: vec![0.0; n],
        q_alpha_pa_rad: 0.0,
    };
    let mut mom = vec![0.0; n];
    for s in &t.samples {
        s.moment_magnitudes_into(&mut mom);
        for (e, &m) in mom.iter().enumerate() {
            env.bending_moment_n_m[e] = env.bending_moment_n_m[e].max(m);
            if let Some(r) = radii[e] {
                let (c, tn) = line_loads(s.axial_load_distribution_n[e], m, r);
                env.compression_line_load_n_m[e] = env.compression_line_load_n_m[e].max(c);
                env.tension_line_load_n_m[e] = env.tension_line_load_n_m[e].max(tn);
            }
        }
        env.q_alpha_pa_rad = env.q_alpha_pa_rad.max(q_alpha_of(s));
    }
    for v in &mut env.tension_line_load_n_m {
        if !v.is_finite() {
            *v = 0.0;
        }
    }
    env
}

/// The persistence increment of a verdict on the flight `later` given the flight `earlier`
/// through a sounding released before it: at each grid edge and for each indicator the
/// change of the flight's envelope, |envelope(later) - envelope(earlier)|, taken to go on
/// changing by as much again before the launch.
pub fn persistence_increment(
    airframe: &Airframe,
    later: &Trajectory,
    earlier: &Trajectory,
    source: String,
) -> LoadIncrement {
    let (a, b) = (
        load_envelopes(airframe, later),
        load_envelopes(airframe, earlier),
    );
    let diff = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(p, q)| (p - q).abs()).collect();
    LoadIncrement {
        source,
        compression_line_load_n_m: diff(&a.compression_line_load_n_m, &b.compression_line_load_n_m),
        tension_line_load_n_m: diff(&a.tension_line_load_n_m, &b.tension_line_load_n_m),
        bending_moment_n_m: diff(&a.bending_moment_n_m, &b.bending_moment_n_m),
        q_alpha_pa_rad: (a.q_alpha_pa_rad - b.q_alpha_pa_rad).abs(),
    }
}

/// The statistical increment of a verdict without an earlier sounding: `fraction` of the
/// bending part of each load, as a wind change raises the bending moment and leaves the
/// axial load (thrust, drag and inertia) nearly as it is: at each grid edge `fraction` times
/// the flight's envelope of |M|, as a moment and as the line load f |M| / (pi R^2) it adds on
/// both sides of the shell; `fraction` of the largest q-alpha. See
/// [`STATISTICAL_PERSISTENCE_FRACTION`] for the default and its basis.
pub fn statistical_increment(
    airframe: &Airframe,
    t: &Trajectory,
    fraction: f64,
    source: String,
) -> LoadIncrement {
    let env = load_envelopes(airframe, t);
    let radii = edge_radii(airframe, &env.station_m);
    let moment: Vec<f64> = env
        .bending_moment_n_m
        .iter()
        .map(|m| fraction * m)
        .collect();
    let line: Vec<f64> = (moment.iter().zip(&radii))
        .map(|(m, r)| r.map_or(0.0, |r| line_loads(0.0, *m, r).0))
        .collect();
    LoadIncrement {
        source,
        compression_line_load_n_m: line.clone(),
        tension_line_load_n_m: line,
        bending_moment_n_m: moment,
        q_alpha_pa_rad: fraction * env.q_alpha_pa_rad,
    }
}

/// The default statistical persistence increment, as a fraction of each station's largest
/// bending moment. An assumed allowance, not a derived one: the wind-change statistics it
/// stands for (the load change over the 0.75 to 4 h between a balloon and the launch, from
/// many balloon pairs) are a launch site's and a vehicle programme's own; lvwind ships one
/// measured pair, which `lvwind verdict --earlier` uses instead (docs/guide/verdict.md).
pub const STATISTICAL_PERSISTENCE_FRACTION: f64 = 0.10;

/// One margin of safety: where and when it is, and what it is made of.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MarginPoint {
    /// The indicator judged.
    pub indicator: Indicator,
    /// MS = A / (FS L) - 1.
    pub margin_of_safety: f64,
    /// Station (m); None for q-alpha (the whole vehicle).
    pub station_m: Option<f64>,
    /// Time (s).
    pub time_s: f64,
    /// Altitude (m).
    pub altitude_m: f64,
    /// The limit load L judged, the increment included (N/m, N m or Pa rad).
    pub load: f64,
    /// The part of `load` that is the increment.
    pub increment: f64,
    /// The allowable A.
    pub allowable: f64,
}

/// The smallest margin of one structural section.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SectionMargin {
    /// Lower boundary of the section (m).
    pub from_m: f64,
    /// Upper boundary of the section (m).
    pub to_m: f64,
    /// Its smallest margin (None when no judged load is positive in it).
    pub minimum: Option<MarginPoint>,
}

/// The margins of safety of a flight.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlightMargins {
    /// The factor of safety FS applied.
    pub factor_of_safety: f64,
    /// The smallest margin of the flight, of any indicator (None when no judged load is
    /// positive).
    pub minimum: Option<MarginPoint>,
    /// The smallest margin of each judged indicator (those with an allowable and a positive
    /// load), in the order of [`INDICATORS`].
    pub by_indicator: Vec<MarginPoint>,
    /// The smallest margin of each structural section.
    pub by_section: Vec<SectionMargin>,
    /// The increment added to the loads, if any.
    pub increment: Option<LoadIncrement>,
    /// The smallest margin at each sample, of any indicator and station (+infinity where no
    /// judged load is positive); not in JSON (timeseries.csv carries it).
    #[serde(skip)]
    pub minimum_by_sample: Vec<f64>,
    /// The smallest margin of the body indicators at the load station at each sample, from
    /// the moment and axial load interpolated there (+infinity where none is loaded); not in
    /// JSON (timeseries.csv carries it beside the moment and the axial load it comes from).
    #[serde(skip)]
    pub load_station_by_sample: Vec<f64>,
}

/// The smallest margin of the body indicators at station `station` (m) of a body of radius
/// `r` there, under the moment `m` (N m) and the axial compressive load `p` (N), without
/// increment.
fn margin_at_station(a: &Allowables, station: f64, r: Option<f64>, m: f64, p: f64) -> f64 {
    let fs = a.factor_of_safety;
    let mut least = f64::INFINITY;
    let lines = r.map(|r| line_loads(p, m, r));
    for i in &INDICATORS[..3] {
        let Some(per) = i.per_section(a) else {
            continue;
        };
        let load = match i {
            Indicator::CompressionLineLoad => lines.map(|l| l.0),
            Indicator::TensionLineLoad => lines.map(|l| l.1),
            _ => Some(m.abs()),
        };
        if let Some(load) = load {
            least = least.min(margin_of_safety(a.at(per, station), fs, load));
        }
    }
    least
}

/// The margin of indicator `i` at edge `e` of sample `s`: (MS, load, increment, allowable).
fn margin_at(
    a: &Allowables,
    i: Indicator,
    s: &Sample,
    e: usize,
    (station, r): (f64, Option<f64>),
    inc: Option<&LoadIncrement>,
) -> Option<(f64, f64, f64, f64)> {
    let allowable = match i {
        Indicator::QAlpha => a.q_alpha_pa_rad?,
        _ => a.at(i.per_section(a)?, station),
    };
    let plus = inc.map_or(0.0, |x| x.at(i, e));
    let load = load_at(i, s, e, r)? + plus;
    let ms = margin_of_safety(allowable, a.factor_of_safety, load);
    ms.is_finite().then_some((ms, load, plus, allowable))
}

/// The margin of safety along the body at sample `s`: at each grid edge, the smallest of
/// the body indicators' margins there (+infinity where none is loaded), with `inc` added
/// to the loads.
pub fn margins_along_body(
    airframe: &Airframe,
    stations: &[f64],
    s: &Sample,
    inc: Option<&LoadIncrement>,
) -> Vec<f64> {
    let Some(a) = &airframe.allowables else {
        return vec![f64::INFINITY; stations.len()];
    };
    let radii = edge_radii(airframe, stations);
    (0..stations.len())
        .map(|e| {
            INDICATORS[..3]
                .iter()
                .filter_map(|&i| margin_at(a, i, s, e, (stations[e], radii[e]), inc))
                .map(|m| m.0)
                .fold(f64::INFINITY, f64::min)
        })
        .collect()
}

/// The margins of safety of the flight `t` of `airframe` against its allowables, with `inc`
/// added to the loads; None when the vehicle has no allowables.
pub fn structural_margins(
    airframe: &Airframe,
    t: &Trajectory,
    inc: Option<&LoadIncrement>,
) -> Option<FlightMargins> {
    let a = airframe.allowables.as_ref()?;
    let st = &t.load_stations_m;
    let ne = st.len();
    let radii = edge_radii(airframe, st);
    let fs = a.factor_of_safety;
    // per edge, once: the line-load factors 1 / (2 pi R) and 1 / (pi R^2) (0 without a
    // radius), each body indicator's allowable (NaN when not judged there) and section
    let (mut per_p, mut per_m) = (vec![0.0; ne], vec![0.0; ne]);
    for e in 0..ne {
        if let Some(r) = radii[e] {
            per_p[e] = 1.0 / (2.0 * std::f64::consts::PI * r);
            per_m[e] = 1.0 / (std::f64::consts::PI * r * r);
        }
    }
    let allow: [Vec<f64>; 3] = std::array::from_fn(|k| {
        let i = INDICATORS[k];
        (0..ne)
            .map(|e| match i.per_section(a) {
                Some(v) if i == Indicator::BendingMoment || radii[e].is_some() => a.at(v, st[e]),
                _ => f64::NAN,
            })
            .collect()
    });
    let section: Vec<usize> = st.iter().map(|&x| a.section_of(x)).collect();
    let zero = vec![0.0; ne];
    let plus: [&[f64]; 3] = match inc {
        Some(x) => [
            &x.compression_line_load_n_m,
            &x.tension_line_load_n_m,
            &x.bending_moment_n_m,
        ],
        None => [&zero, &zero, &zero],
    };
    let q_plus = inc.map_or(0.0, |x| x.q_alpha_pa_rad);
    // the worst of each indicator and of each section as (load / allowable, sample, edge,
    // indicator): the margin A / (FS L) - 1 falls as L / A rises, and the first of equal
    // ones is kept, sample by sample and edge by edge as before
    type Worst = Option<(f64, usize, usize, usize)>;
    let mut by_indicator: [Worst; 4] = [None; 4];
    let mut by_section: Vec<Worst> = vec![None; a.section_station_m.len() - 1];
    let better = |w: &Worst, ratio: f64| w.is_none_or(|(r, ..)| ratio > r);
    let mut minimum_by_sample = Vec::with_capacity(t.samples.len());
    let mut load_station_by_sample = Vec::with_capacity(t.samples.len());
    let station_radius = Some(airframe.radius_at(t.load_station_m)).filter(|r| *r > 0.0);
    let mut mom = vec![0.0; ne];
    for (j, s) in t.samples.iter().enumerate() {
        let ax = &s.axial_load_distribution_n[..ne];
        s.moment_magnitudes_into(&mut mom);
        let mut most = 0.0f64;
        for k in 0..3 {
            let (al, pl) = (&allow[k][..ne], plus[k]);
            for e in 0..ne {
                let allowable = al[e];
                if allowable.is_nan() {
                    continue;
                }
                let m = mom[e];
                let load = match k {
                    0 => ax[e] * per_p[e] + m * per_m[e],
                    1 => m * per_m[e] - ax[e] * per_p[e],
                    _ => m,
                } + pl[e];
                if load <= 0.0 {
                    continue;
                }
                let ratio = load / allowable;
                most = most.max(ratio);
                if better(&by_indicator[k], ratio) {
                    by_indicator[k] = Some((ratio, j, e, k));
                }
                let sec = &mut by_section[section[e]];
                if better(sec, ratio) {
                    *sec = Some((ratio, j, e, k));
                }
            }
        }
        if let Some(q) = a.q_alpha_pa_rad {
            let load = q_alpha_of(s) + q_plus;
            if load > 0.0 {
                let ratio = load / q;
                most = most.max(ratio);
                if better(&by_indicator[3], ratio) {
                    by_indicator[3] = Some((ratio, j, 0, 3));
                }
            }
        }
        minimum_by_sample.push(if most > 0.0 {
            1.0 / (fs * most) - 1.0
        } else {
            f64::INFINITY
        });
        let (m, p) = (
            s.moment_magnitude_at_station(st, t.load_station_m),
            crate::flight::at_station(st, &s.axial_load_distribution_n, t.load_station_m),
        );
        load_station_by_sample.push(margin_at_station(a, t.load_station_m, station_radius, m, p));
    }
    // the points, their margins computed as A / (FS L) - 1 from the sample's own loads
    let point = |w: (f64, usize, usize, usize)| -> MarginPoint {
        let (_, j, e, k) = w;
        let (i, s) = (INDICATORS[k], &t.samples[j]);
        let (ms, load, increment, allowable) =
            margin_at(a, i, s, e, (st[e], radii[e]), inc).expect("a judged, positive load");
        MarginPoint {
            indicator: i,
            margin_of_safety: ms,
            station_m: (i != Indicator::QAlpha).then_some(st[e]),
            time_s: s.time_s,
            altitude_m: s.altitude_m,
            load,
            increment,
            allowable,
        }
    };
    let by_indicator: Vec<MarginPoint> = by_indicator.into_iter().flatten().map(point).collect();
    let minimum = by_indicator
        .iter()
        .min_by(|p, q| p.margin_of_safety.total_cmp(&q.margin_of_safety))
        .cloned();
    let b = &a.section_station_m;
    Some(FlightMargins {
        factor_of_safety: fs,
        minimum,
        by_indicator,
        by_section: by_section
            .into_iter()
            .enumerate()
            .map(|(j, m)| SectionMargin {
                from_m: b[j],
                to_m: b[j + 1],
                minimum: m.map(point),
            })
            .collect(),
        increment: inc.cloned(),
        minimum_by_sample,
        load_station_by_sample,
    })
}

/// Allowables designed to the flight `t` of `airframe` (a design wind's): for each section
/// between the boundaries `sections` (m) and each line load, FS (1 + `design_margin`) times
/// the largest load of the flight anywhere in the section, so that the design flight has
/// the margin of safety `design_margin` at its worst station; the tensile allowable equal to
/// the compressive one (a stiffened shell buckles in compression before it fails in tension,
/// so that tension does not limit unless a file says otherwise); the q-alpha limit FS
/// (1 + `design_margin`) times the flight's largest q-alpha. No bending-moment allowable
/// (the line loads carry the moment).
pub fn design_allowables(
    airframe: &Airframe,
    t: &Trajectory,
    sections: &[f64],
    factor_of_safety: f64,
    design_margin: f64,
) -> Allowables {
    let env = load_envelopes(airframe, t);
    let k = factor_of_safety * (1.0 + design_margin);
    let probe = Allowables {
        factor_of_safety,
        section_station_m: sections.to_vec(),
        compression_line_load_n_m: None,
        tension_line_load_n_m: None,
        bending_moment_n_m: None,
        q_alpha_pa_rad: None,
    };
    let mut worst = vec![0.0f64; sections.len() - 1];
    for (e, &st) in env.station_m.iter().enumerate() {
        // an edge on a boundary loads both sections
        for (j, w) in worst.iter_mut().enumerate() {
            if st >= sections[j] && st <= sections[j + 1] {
                *w = w.max(env.compression_line_load_n_m[e]);
            }
        }
    }
    let compression: Vec<f64> = worst.iter().map(|w| k * w).collect();
    Allowables {
        tension_line_load_n_m: Some(compression.clone()),
        compression_line_load_n_m: Some(compression),
        q_alpha_pa_rad: Some(k * env.q_alpha_pa_rad),
        ..probe
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_loads_of_a_shell() {
        // P = 2 pi R N0 alone gives N0 on both sides, compressive and (negative) tensile
        let r = 1.5;
        let (c, t) = line_loads(2.0 * std::f64::consts::PI * r * 100.0, 0.0, r);
        assert!((c - 100.0).abs() < 1e-12 && (t + 100.0).abs() < 1e-12);
        // M alone: sigma t = M / (pi R^2) on both sides, whatever its sign
        let (c, t) = line_loads(0.0, -std::f64::consts::PI * r * r * 40.0, r);
        assert!((c - 40.0).abs() < 1e-12 && (t - 40.0).abs() < 1e-12);
    }

    #[test]
    fn margin_of_safety_definition() {
        assert!((margin_of_safety(154.0, 1.4, 100.0) - 0.1).abs() < 1e-12);
        assert_eq!(margin_of_safety(1.0, 1.4, 0.0), f64::INFINITY);
        assert_eq!(margin_of_safety(1.0, 1.4, -3.0), f64::INFINITY);
    }
}
