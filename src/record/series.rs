//! The time series (`plots/...`) and the chunked sending of per-sample columns.

use super::{paths, RecordError, TIMELINE};
use crate::analysis::Decomposition;
use crate::flight::{Plane, Sample, Trajectory, YawSample};
use crate::vehicle::Vehicle;
use rerun::{Color, RecordingStream, Scalars, SeriesLines, TimeColumn};

pub(super) fn time_column(samples: &[Sample]) -> TimeColumn {
    TimeColumn::new_duration_secs(TIMELINE, samples.iter().map(|s| s.time_s))
}

/// Rows per chunk of the per-sample columns. One chunk per entity is fastest to write, but
/// the official checker (`rerun rrd verify`) takes a time quadratic in a chunk's rows for
/// list components (over ten minutes for 9,000 rows of line strips); chunks of this size keep it to
/// seconds and add about a tenth of a second to writing a 9,000-sample flight.
pub const CHUNK_ROWS: usize = 128;

/// Sends per-sample columns of `path` in chunks of [`CHUNK_ROWS`] rows: `build` makes the
/// component columns of a range of samples.
pub(super) fn send_rows<I>(
    rec: &RecordingStream,
    path: &str,
    samples: &[Sample],
    build: impl Fn(std::ops::Range<usize>) -> Result<I, RecordError>,
) -> Result<(), RecordError>
where
    I: IntoIterator<Item = rerun::SerializedComponentColumn>,
{
    send_rows_of(rec, path, samples, Rows::All, build)
}

/// Which of a per-sample column's chunks ([`CHUNK_ROWS`] rows each, from the first sample)
/// [`send_rows_of`] sends: all, only the one holding a sample, or all the others. The
/// vehicle view sends the chunk of the instant a recording opens on before the others, so
/// that a viewer loading the file in order draws the vehicle there first.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Rows {
    /// Every chunk.
    All,
    /// The chunk that holds this sample.
    Only(usize),
    /// Every chunk but the one that holds this sample.
    AllBut(usize),
}

/// [`send_rows`] for the chunks `rows` selects.
pub(super) fn send_rows_of<I>(
    rec: &RecordingStream,
    path: &str,
    samples: &[Sample],
    rows: Rows,
    build: impl Fn(std::ops::Range<usize>) -> Result<I, RecordError>,
) -> Result<(), RecordError>
where
    I: IntoIterator<Item = rerun::SerializedComponentColumn>,
{
    let n = samples.len();
    let mut start = 0;
    while start < n {
        let r = start..(start + CHUNK_ROWS).min(n);
        let holds = |i: usize| r.contains(&i);
        let send = match rows {
            Rows::All => true,
            Rows::Only(i) => holds(i),
            Rows::AllBut(i) => !holds(i),
        };
        if send {
            rec.send_columns(path, [time_column(&samples[r.clone()])], build(r.clone())?)?;
        }
        start = r.end;
    }
    Ok(())
}

/// One time series: an entity, a name with its unit, a colour.
struct Series<'a> {
    path: String,
    name: String,
    color: Color,
    samples: &'a [Sample],
    value: Box<dyn Fn(&Sample) -> f64 + 'a>,
}

fn rgb(c: u32) -> Color {
    Color::from_rgb((c >> 16) as u8, (c >> 8) as u8, c as u8)
}

const PALETTE: [u32; 6] = [0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd, 0x8c564b];

/// Sends the lines of one entity (consecutive [`Series`] of the same path, on the same
/// samples) as one column of scalar batches, line `i` at instance `i` of every row, named,
/// coloured and widened by one static `SeriesLines`.
fn send_series(rec: &RecordingStream, lines: &[Series<'_>]) -> Result<(), RecordError> {
    let Some(first) = lines.first() else {
        return Ok(());
    };
    let samples = first.samples;
    if lines
        .iter()
        .any(|l| l.path != first.path || l.samples.len() != samples.len())
    {
        return Err(RecordError::Options(format!(
            "{}: the lines of one entity must share its samples",
            first.path
        )));
    }
    rec.log_static(
        first.path.as_str(),
        &SeriesLines::new()
            .with_names(lines.iter().map(|l| l.name.as_str()))
            .with_colors(lines.iter().map(|l| l.color))
            .with_widths(lines.iter().map(|l| {
                if l.path == paths::BENDING_MOMENT_FLEXIBLE
                    || l.path == paths::BENDING_MOMENT_RESULTANT
                {
                    3.0
                } else {
                    1.5
                }
            })),
    )?;
    let k = lines.len();
    let mut values = Vec::with_capacity(k * samples.len());
    for x in samples {
        values.extend(lines.iter().map(|l| (l.value)(x)));
    }
    rec.send_columns(
        first.path.as_str(),
        [time_column(samples)],
        Scalars::new(values).columns(std::iter::repeat_n(k, samples.len()))?,
    )?;
    Ok(())
}

/// A series of the flight's own samples that needs nothing but the sample: its entity,
/// its name with the unit, its colour (0xRRGGBB) and its value.
type SampleSeries = (&'static str, &'static str, u32, fn(&Sample) -> f64);

/// The flight state's series: altitude, Mach number, dynamic pressure, the angles of
/// attack and q alpha.
const FLIGHT_STATE_SERIES: [SampleSeries; 7] = [
    (paths::ALTITUDE, "altitude (m)", 0x1f77b4, |s| s.altitude_m),
    (paths::MACH, "Mach number", 0x2ca02c, |s| s.mach),
    (
        paths::DYNAMIC_PRESSURE,
        "dynamic pressure q (Pa)",
        0x9467bd,
        |s| s.dynamic_pressure_pa,
    ),
    (paths::ALPHA.entity, "alpha, rigid (deg)", 0x1f77b4, |s| {
        s.alpha_rad.to_degrees()
    }),
    (
        paths::ALPHA_WIND.entity,
        "alpha_w, wind-induced (deg)",
        0xff7f0e,
        |s| s.alpha_wind_rad.to_degrees(),
    ),
    (
        paths::ALPHA_TOTAL.entity,
        "alpha total (deg)",
        0x7f7f7f,
        |s| s.alpha_total_rad.to_degrees(),
    ),
    (paths::Q_ALPHA, "q alpha total (Pa deg)", 0xd62728, |s| {
        s.dynamic_pressure_pa * s.alpha_total_rad.to_degrees()
    }),
];

/// The attitude and control series: pitch attitude and its command, gimbal angle and the
/// autopilot's command.
const ATTITUDE_SERIES: [SampleSeries; 4] = [
    (paths::THETA.entity, "theta (deg)", 0x1f77b4, |s| {
        s.theta_rad.to_degrees()
    }),
    (
        paths::THETA_COMMAND.entity,
        "theta_c, command (deg)",
        0x7f7f7f,
        |s| s.theta_command_rad.to_degrees(),
    ),
    (
        paths::GIMBAL_ANGLE.entity,
        "gimbal angle delta (deg)",
        0xff7f0e,
        |s| s.gimbal_rad.to_degrees(),
    ),
    (
        paths::GIMBAL_COMMAND.entity,
        "autopilot command beta_c (deg)",
        0x7f7f7f,
        |s| s.gimbal_command_rad.to_degrees(),
    ),
];

impl<'a> Series<'a> {
    /// The series at `path` named `name`, in `color` (0xRRGGBB), of `value` at `samples`.
    fn new(
        path: &str,
        name: String,
        color: u32,
        samples: &'a [Sample],
        value: Box<dyn Fn(&Sample) -> f64 + 'a>,
    ) -> Series<'a> {
        Series {
            path: path.to_string(),
            name,
            color: rgb(color),
            samples,
            value,
        }
    }

    /// The series of one row of a table of [`SampleSeries`] over `samples`.
    fn of_row((path, name, color, value): SampleSeries, samples: &'a [Sample]) -> Series<'a> {
        Series::new(path, name.into(), color, samples, Box::new(value))
    }

    /// The series of `table` over `samples`.
    fn of_table(
        table: &'static [SampleSeries],
        samples: &'a [Sample],
    ) -> impl Iterator<Item = Series<'a>> {
        table.iter().map(move |&(path, name, color, value)| {
            Series::new(path, name.into(), color, samples, Box::new(value))
        })
    }
}

/// Every time series of the recording, in the order they are logged: the flight state,
/// the bending moments, the decomposition's (the pitch plane's, and the yaw plane's), the
/// attitude and control, the modes, the slosh and the wind; flown in both planes, each group
/// with its yaw plane's series (the lines of one entity consecutive).
fn time_series<'a>(
    vehicle: &Vehicle,
    flight: &'a Trajectory,
    rigid: Option<&'a Trajectory>,
    decomposition: (Option<&'a Decomposition>, Option<&'a Decomposition>),
) -> Vec<Series<'a>> {
    let f = &flight.samples;
    let two_plane = is_two_plane(flight);
    let yaw_table = |t: &'static [SampleSeries]| (if two_plane { t } else { &[] }).iter().copied();
    let mut v: Vec<Series<'a>> = Vec::new();
    // the lines of one entity consecutive: the yaw plane's angles after the pitch plane's,
    // its gimbal after the pitch gimbal
    let aero = paths::ANGLES_OF_ATTACK;
    for (j, row) in FLIGHT_STATE_SERIES.iter().copied().enumerate() {
        v.push(Series::of_row(row, f));
        let next = FLIGHT_STATE_SERIES.get(j + 1).map(|r| r.0);
        if row.0 == aero && next != Some(aero) {
            v.extend(yaw_table(&YAW_ANGLE_SERIES).map(|r| Series::of_row(r, f)));
        }
    }
    v.extend(yaw_table(&CROSSRANGE_SERIES).map(|r| Series::of_row(r, f)));
    v.extend(moment_series(flight, rigid));
    if two_plane {
        v.extend(yaw_moment_series(flight));
    }
    v.extend(decomposition_series(flight, decomposition));
    v.extend(Series::of_table(&ATTITUDE_SERIES, f));
    v.extend(yaw_table(&YAW_CONTROL_SERIES).map(|r| Series::of_row(r, f)));
    v.extend(elastic_series(vehicle, flight, Plane::Pitch));
    if two_plane {
        v.extend(elastic_series(vehicle, flight, Plane::Yaw));
    }
    v.push(Series::new(
        paths::WIND_AT_VEHICLE,
        "in-plane wind at the vehicle W (m/s, tailwind +)".into(),
        0x17becf,
        f,
        Box::new(|s| s.wind_m_s),
    ));
    v.extend(yaw_table(&CROSSWIND_SERIES).map(|r| Series::of_row(r, f)));
    v
}

/// Whether `flight` was flown in both planes (its samples carry the yaw plane).
pub(super) fn is_two_plane(flight: &Trajectory) -> bool {
    flight.samples.first().is_some_and(|s| s.yaw.is_some())
}

/// The value `f` of the yaw plane of a sample flown in both planes (NaN, a gap in the
/// line, for a sample without one).
fn yaw_value(s: &Sample, f: impl Fn(&YawSample) -> f64) -> f64 {
    s.yaw.as_ref().map_or(f64::NAN, f)
}

/// Flown in both planes: the sideslip beta and the total angle of attack of both planes
/// alpha_T, lines 3 and 4 of the angles of attack.
const YAW_ANGLE_SERIES: [SampleSeries; 2] = [
    (
        paths::SIDESLIP.entity,
        "sideslip beta (deg)",
        0x9467bd,
        |s| yaw_value(s, |y| y.sideslip_rad.to_degrees()),
    ),
    (
        paths::ANGLE_OF_ATTACK_BOTH_PLANES.entity,
        "alpha_T, both planes (deg)",
        0x8c564b,
        |s| yaw_value(s, |y| y.total_angle_of_attack_rad.to_degrees()),
    ),
];

/// Flown in both planes: the crossrange Y.
const CROSSRANGE_SERIES: [SampleSeries; 1] = [(
    paths::CROSSRANGE,
    "crossrange Y (m, left of the azimuth +)",
    0x1f77b4,
    |s| yaw_value(s, |y| y.crossrange_m),
)];

/// Flown in both planes: the gimbal's yaw angle delta_y and the yaw autopilot's command
/// (lines 2 and 3 of the gimbal plot), and the yaw attitude psi.
const YAW_CONTROL_SERIES: [SampleSeries; 3] = [
    (
        paths::GIMBAL_YAW_ANGLE.entity,
        "gimbal yaw angle delta_y (deg)",
        0x9467bd,
        |s| yaw_value(s, |y| y.gimbal_rad.to_degrees()),
    ),
    (
        paths::GIMBAL_YAW_COMMAND.entity,
        "yaw autopilot command (deg)",
        0xc5b0d5,
        |s| yaw_value(s, |y| y.gimbal_command_rad.to_degrees()),
    ),
    (
        paths::YAW_ATTITUDE,
        "yaw attitude psi (deg)",
        0x9467bd,
        |s| yaw_value(s, |y| y.yaw_rad.to_degrees()),
    ),
];

/// Flown in both planes: the crosswind at the vehicle W_c, line 1 of the wind at the vehicle.
const CROSSWIND_SERIES: [SampleSeries; 1] = [(
    paths::CROSSWIND.entity,
    "crosswind at the vehicle W_c (m/s, toward +Y)",
    0x9467bd,
    |s| yaw_value(s, |y| y.crosswind_m_s),
)];

/// Flown in both planes: the yaw plane's bending moment at the load station, the resultant
/// |(M_pitch, M_yaw)| and its direction atan2(M_yaw, M_pitch).
fn yaw_moment_series(flight: &Trajectory) -> Vec<Series<'_>> {
    let f = &flight.samples;
    let station = flight.load_station_m;
    vec![
        Series::new(
            paths::BENDING_MOMENT_YAW,
            format!("M_yaw at {station:.1} m, flexible (N m)"),
            0x9467bd,
            f,
            Box::new(|s| yaw_value(s, |y| y.bending_moment_n_m)),
        ),
        Series::new(
            paths::BENDING_MOMENT_RESULTANT,
            format!("resultant |M| at {station:.1} m (N m)"),
            0xe63cc8,
            f,
            Box::new(|s| yaw_value(s, |y| y.resultant_moment_n_m)),
        ),
        Series::new(
            paths::RESULTANT_DIRECTION,
            format!("direction of the resultant at {station:.1} m, atan2(M_yaw, M_pitch) (deg)"),
            0xe63cc8,
            f,
            Box::new(|s| yaw_value(s, |y| y.resultant_direction_deg)),
        ),
    ]
}

/// The bending moment at the load station: the flexible vehicle's, its mode-displacement
/// check and (with a comparison) the rigid vehicle's.
fn moment_series<'a>(flight: &'a Trajectory, rigid: Option<&'a Trajectory>) -> Vec<Series<'a>> {
    let f = &flight.samples;
    let station = flight.load_station_m;
    let mut v = vec![
        Series::new(
            paths::BENDING_MOMENT_FLEXIBLE,
            format!("M at {station:.1} m, flexible (N m)"),
            0xd62728,
            f,
            Box::new(|s| s.bending_moment_n_m),
        ),
        Series::new(
            paths::BENDING_MOMENT_MODAL,
            format!("M at {station:.1} m, mode-displacement check (N m)"),
            0xff9896,
            f,
            Box::new(|s| s.bending_moment_modal_n_m),
        ),
    ];
    if let Some(r) = rigid {
        v.push(Series::new(
            paths::BENDING_MOMENT_RIGID,
            format!("M at {station:.1} m, rigid (N m)"),
            0x1f77b4,
            &r.samples,
            Box::new(|s| s.bending_moment_n_m),
        ));
    }
    v
}

/// The decomposition's series (none without one), one value per common sample: the
/// static-aeroelastic reference, the dynamic increment and its envelope, the slosh part;
/// flown in both planes, the yaw plane's dynamic increment (line 5 of the increment's plot).
fn decomposition_series<'a>(
    flight: &'a Trajectory,
    (decomposition, yaw): (Option<&'a Decomposition>, Option<&'a Decomposition>),
) -> Vec<Series<'a>> {
    let Some(d) = decomposition else {
        return Vec::new();
    };
    let f = &flight.samples;
    let station = flight.load_station_m;
    let n = d.series.len();
    let fs = &f[..n.min(f.len())];
    let at = move |s: &Sample| fs.partition_point(|x| x.time_s < s.time_s).min(n - 1);
    let mut v = vec![
        Series::new(
            paths::BENDING_MOMENT_STATIC_ELASTIC,
            format!("M at {station:.1} m, static-aeroelastic reference (N m)"),
            0x2ca02c,
            fs,
            Box::new(move |s| d.series[at(s)].static_elastic_n_m),
        ),
        Series::new(
            paths::DYNAMIC_INCREMENT_VALUE.entity,
            "dynamic increment M_flex - M_static-elastic (N m)".into(),
            0xd62728,
            fs,
            Box::new(move |s| d.series[at(s)].dynamic_increment_n_m),
        ),
        Series::new(
            paths::DYNAMIC_INCREMENT_ENVELOPE_UPPER.entity,
            "its envelope, + (N m)".into(),
            0x7f7f7f,
            fs,
            Box::new(move |s| d.dynamic_increment_envelope_n_m[at(s)]),
        ),
        Series::new(
            paths::DYNAMIC_INCREMENT_ENVELOPE_LOWER.entity,
            "its envelope, - (N m)".into(),
            0x7f7f7f,
            fs,
            Box::new(move |s| -d.dynamic_increment_envelope_n_m[at(s)]),
        ),
        Series::new(
            paths::SLOSH_MOMENT.entity,
            "slosh contribution (N m)".into(),
            0x9467bd,
            fs,
            Box::new(move |s| d.series[at(s)].slosh_n_m),
        ),
    ];
    if let Some(y) = yaw.filter(|y| y.series.len() == n) {
        v.push(Series::new(
            paths::YAW_DYNAMIC_INCREMENT.entity,
            "yaw plane's dynamic increment M_flex - M_static-elastic (N m)".into(),
            0x17becf,
            fs,
            Box::new(move |s| y.series[at(s)].dynamic_increment_n_m),
        ));
    }
    v
}

/// The bending modes of `plane` (mm at the nose: q_i in pitch, r_i in yaw, named with
/// their lift-off frequency) and its slosh modes (mm: xi_k, eta_k, named with their tank);
/// the yaw plane's NaN at a sample without it.
fn elastic_series<'a>(vehicle: &Vehicle, flight: &'a Trajectory, plane: Plane) -> Vec<Series<'a>> {
    let f = &flight.samples;
    let lines = match plane {
        Plane::Pitch => [paths::mode, paths::slosh],
        Plane::Yaw => [paths::yaw_mode, paths::yaw_slosh],
    };
    let mut v = Vec::new();
    for i in 0..flight.modes {
        let hz = vehicle.snapshots[0].frequency_hz(i);
        v.push(Series::new(
            lines[0](i).entity,
            format!(
                "{}{} (mm at the nose; {hz:.2} Hz at lift-off)",
                plane.modal_symbol(),
                i + 1
            ),
            PALETTE[i % PALETTE.len()],
            f,
            Box::new(move |s| {
                s.elastic_coordinates_in(plane)
                    .map_or(f64::NAN, |(q, _)| 1e3 * q[i])
            }),
        ));
    }
    for k in 0..flight.slosh {
        let name = vehicle
            .tanks
            .get(k)
            .map(|t| t.name.as_str())
            .unwrap_or("tank");
        v.push(Series::new(
            lines[1](k).entity,
            format!("{}{} (mm), {name}", plane.slosh_symbol(), k + 1),
            PALETTE[(k + 1) % PALETTE.len()],
            f,
            Box::new(move |s| {
                s.elastic_coordinates_in(plane)
                    .map_or(f64::NAN, |(_, xi)| 1e3 * xi[k])
            }),
        ));
    }
    v
}

/// Logs every time series of `flight` (and the rigid comparison's bending moment, and the
/// decomposition's series).
pub(super) fn log_time_series(
    rec: &RecordingStream,
    vehicle: &Vehicle,
    flight: &Trajectory,
    rigid: Option<&Trajectory>,
    (decomposition, margins): (
        (Option<&Decomposition>, Option<&Decomposition>),
        Option<&crate::analysis::FlightMargins>,
    ),
) -> Result<(), RecordError> {
    let all = time_series(vehicle, flight, rigid, decomposition);
    for lines in all.chunk_by(|a, b| a.path == b.path) {
        send_series(rec, lines)?;
    }
    if let Some(m) = margins {
        log_margin_series(rec, flight, m)?;
    }
    Ok(())
}

/// The rate (Hz) of the smallest-margin plot: the margins follow the loads' quasi-static
/// part, which changes over seconds.
pub const MARGIN_SERIES_RATE_HZ: f64 = 10.0;

/// Logs the smallest margin of safety of the samples of `flight` at
/// [`MARGIN_SERIES_RATE_HZ`] (a sample without a judged load is a gap in the line).
fn log_margin_series(
    rec: &RecordingStream,
    flight: &Trajectory,
    m: &crate::analysis::FlightMargins,
) -> Result<(), RecordError> {
    let k = ((flight.options.sample_rate_hz / MARGIN_SERIES_RATE_HZ).round() as usize).max(1);
    let n = m.minimum_by_sample.len().min(flight.samples.len());
    let samples: Vec<Sample> = flight.samples[..n].iter().step_by(k).cloned().collect();
    let values: Vec<f64> = (m.minimum_by_sample[..n].iter().step_by(k))
        .map(|v| if v.is_finite() { *v } else { f64::NAN })
        .collect();
    let at = |s: &Sample| samples.partition_point(|x| x.time_s < s.time_s);
    let series = [Series::new(
        paths::MINIMUM_MARGIN,
        format!(
            "smallest margin of safety (FS {}), any indicator and station",
            m.factor_of_safety
        ),
        0x2ca02c,
        &samples,
        Box::new(|s| values[at(s).min(values.len() - 1)]),
    )];
    send_series(rec, &series)
}
