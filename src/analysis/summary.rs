//! Flight summaries and the CSV time history: what `lvwind run` writes.

use crate::flight::{StopReason, Trajectory};
use crate::io::write_atomic;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

use crate::analysis::Decomposition;
pub use crate::analysis::Peak;

fn peak_by(t: &Trajectory, f: impl Fn(&crate::flight::Sample) -> f64) -> Peak {
    crate::analysis::peak_by(&t.samples, f)
}

/// The peak of `f` over the samples in aerodynamic flight
/// ([`Sample::in_aerodynamic_flight`](crate::flight::Sample::in_aerodynamic_flight)): the angle of
/// attack of a vehicle at rest in the wind by the pad is no flight quantity.
fn peak_in_flight(t: &Trajectory, f: impl Fn(&crate::flight::Sample) -> f64) -> Peak {
    crate::analysis::peak_by(&t.samples, |s| {
        if s.in_aerodynamic_flight() {
            f(s)
        } else {
            0.0
        }
    })
}

/// The largest difference between the force-summation and the mode-displacement moment at
/// the load station, as a fraction of the peak, that a three-mode model is expected to show:
/// the mode-displacement sum leaves out the higher modes' static share of the load. The
/// verification case bounds the shipped booster's 9.6 % through trail E at this 12 %
/// (`force_summation_agrees_with_the_mode_displacement_sum`, docs/verification.md). The
/// force summation is the load lvwind reports.
pub const MODE_DISPLACEMENT_AGREEMENT: f64 = 0.12;

/// The flight's peaks and milestones, SI, names carrying their units.
#[derive(Debug, Clone, Serialize)]
pub struct FlightSummary {
    /// Vehicle name.
    pub vehicle: String,
    /// Profile name.
    pub profile: Option<String>,
    /// Why it ended.
    pub stop: StopReason,
    /// Final time (s).
    pub final_time_s: f64,
    /// Final altitude (m).
    pub final_altitude_m: f64,
    /// Load station (m from the gimbal).
    pub load_station_m: f64,
    /// Whether the flight took each segment's wind at its own altitude (gust penetration,
    /// [`crate::flight::ModelOptions::gust_penetration`]) or the CG's along the whole body.
    pub gust_penetration: bool,
    /// Peak bending moment at the load station, force summation (N m).
    pub peak_bending_moment_n_m: Peak,
    /// Largest difference between the force-summation and mode-displacement moments at the
    /// station, relative to the peak (a check of the modal truncation; judged against
    /// [`MODE_DISPLACEMENT_AGREEMENT`]).
    pub mode_displacement_difference_fraction: f64,
    /// Peak dynamic pressure (Pa).
    pub peak_dynamic_pressure_pa: Peak,
    /// Peak total angle of attack alpha_t (rad), in aerodynamic flight
    /// ([`AERODYNAMIC_FLIGHT_PA`](crate::flight::AERODYNAMIC_FLIGHT_PA)).
    pub peak_alpha_total_rad: Peak,
    /// Peak q alpha_t (Pa rad), in aerodynamic flight.
    pub peak_q_alpha_pa_rad: Peak,
    /// Peak gimbal angle (rad).
    pub peak_gimbal_rad: Peak,
    /// Time of Mach 1 (s), if reached.
    pub mach_one_time_s: Option<f64>,
    /// Altitude at 15 s (m), if flown.
    pub altitude_at_15_s_m: Option<f64>,
    /// Altitude at 85 s (m), if flown.
    pub altitude_at_85_s_m: Option<f64>,
    /// Peak |q_i| of each mode (m).
    pub peak_modal_m: Vec<f64>,
    /// Peak |xi_k| of each slosh mass (m).
    pub peak_slosh_m: Vec<f64>,
    /// Peak of the bending moment anywhere along the body (N m) and its station (m).
    pub envelope_peak_n_m: (f64, f64),
    /// The elastic increment as a fraction of the rigid peak, peak|BM_flexible| /
    /// peak|BM_rigid| - 1 (with a rigid run): the whole elastic increment, static and
    /// dynamic, mostly the static offset (it was `dynamic_amplification`, a name that now
    /// means only flexible over static-elastic: `decomposition.dynamic_amplification`).
    pub elastic_increment_fraction: Option<f64>,
    /// Peak bending moment of the rigid comparison (N m).
    pub rigid_peak_bending_moment_n_m: Option<Peak>,
    /// Accepted integration steps.
    pub integration_steps: usize,
    /// Derivative evaluations.
    pub derivative_evaluations: usize,
    /// Where the load comes from (rigid, static-aeroelastic, dynamic, slosh), when the
    /// references were flown ([`crate::analysis::decompose`]).
    pub decomposition: Option<Decomposition>,
    /// How the profile file was read (format, levels dropped, altitude reference, quality
    /// warnings, the atmosphere flown), when the flight's profile came from a file.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sounding: Option<crate::wind::io::SoundingReport>,
    /// Warnings: what the model cannot trust in this flight ([`crate::analysis::assess`];
    /// empty until the caller fills it in, as [`crate::study::study`] does).
    pub warnings: Vec<crate::analysis::FlightWarning>,
    /// The shear layers of the profile and the response to each
    /// ([`crate::analysis::inspect`]; None in calm air or until the caller fills it in, as
    /// [`crate::study::study`] does when asked).
    pub layers: Option<crate::analysis::LayerInspection>,
    /// The attitude loop judged along the flight ([`crate::linear::check_flight`]:
    /// the rigid and flexible loops' margins and each mode's stabilization, every 10 s);
    /// None until the caller fills it in, as [`crate::study::study`] does when asked.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub control_margins: Option<crate::linear::ControlMargins>,
    /// The margins of safety against the vehicle's allowables, when it has them
    /// ([`crate::analysis::structural_margins`], no load increment).
    pub structural_margins: Option<crate::analysis::FlightMargins>,
    /// The yaw plane and the resultant loads, flown in both planes (the vector wind).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub two_plane: Option<TwoPlaneSummary>,
}

/// The peaks of a flight in both planes: the yaw plane's, and those of the resultant of the
/// two planes' loads. The fields of [`FlightSummary`] keep the pitch plane's.
#[derive(Debug, Clone, Serialize)]
pub struct TwoPlaneSummary {
    /// Peak yaw-plane bending moment at the load station (N m).
    pub peak_yaw_bending_moment_n_m: Peak,
    /// Peak resultant bending moment at the load station |(M_pitch, M_yaw)| (N m).
    pub peak_resultant_moment_n_m: Peak,
    /// The direction of the resultant at its peak, atan2(M_yaw, M_pitch) (deg from the pitch
    /// plane's positive moment).
    pub peak_resultant_direction_deg: f64,
    /// The largest resultant moment anywhere along the body (N m), its station (m), time
    /// (s) and direction (deg).
    pub resultant_envelope_peak: ResultantPeak,
    /// The envelope of the resultant moment along the body: at each grid edge the largest
    /// resultant over the flight (N m), at [`crate::flight::Trajectory::load_stations_m`].
    pub resultant_envelope_n_m: Vec<f64>,
    /// Peak sideslip beta (rad), in aerodynamic flight.
    pub peak_sideslip_rad: Peak,
    /// Peak total angle of attack of both planes alpha_T (rad), in aerodynamic flight.
    pub peak_total_angle_of_attack_rad: Peak,
    /// Peak q alpha_T on the total angle (Pa rad), in aerodynamic flight.
    pub peak_q_alpha_total_pa_rad: Peak,
    /// Peak gimbal angle in yaw (rad).
    pub peak_yaw_gimbal_rad: Peak,
    /// Peak crossrange drift (m).
    pub peak_crossrange_m: Peak,
    /// Peak |r_i| of each yaw-plane mode (m).
    pub peak_yaw_modal_m: Vec<f64>,
    /// Peak |eta_k| of each slosh mass in yaw (m).
    pub peak_yaw_slosh_m: Vec<f64>,
    /// The yaw plane's load decomposed (rigid, static-aeroelastic, dynamic, slosh) as the
    /// pitch plane's is, when the references were flown ([`crate::study::References`]).
    pub yaw_decomposition: Option<Decomposition>,
    /// The shear layers of the profile and the yaw plane's response to each (the layers
    /// are found on the wind speed, so they are the pitch plane's;
    /// [`crate::analysis::inspect`] of the flights' yaw views), when asked.
    pub yaw_layers: Option<crate::analysis::LayerInspection>,
}

/// The largest resultant moment along the body over a flight.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct ResultantPeak {
    /// The resultant |(M_pitch, M_yaw)| (N m).
    pub moment_n_m: f64,
    /// Station (m from the gimbal).
    pub station_m: f64,
    /// Time (s).
    pub time_s: f64,
    /// Direction atan2(M_yaw, M_pitch) there (deg).
    pub direction_deg: f64,
}

/// The two-plane peaks of `t` (None flown in the pitch plane alone).
pub fn summarize_two_plane(t: &Trajectory) -> Option<TwoPlaneSummary> {
    let first = t.samples.first()?.yaw.as_ref()?;
    let y = |f: fn(&crate::flight::YawSample) -> f64| {
        move |s: &crate::flight::Sample| f(s.yaw.as_ref().expect("two planes"))
    };
    let resultant = peak_by(t, y(|y| y.resultant_moment_n_m));
    let at_peak = t
        .samples
        .iter()
        .find(|s| s.time_s == resultant.time_s)
        .and_then(|s| s.yaw.as_ref())
        .map_or(0.0, |y| y.resultant_direction_deg);
    let mut envelope = vec![0.0f64; first.bending_moment_distribution_n_m.len()];
    let mut along = vec![0.0f64; envelope.len()];
    let mut top = ResultantPeak {
        moment_n_m: 0.0,
        station_m: 0.0,
        time_s: 0.0,
        direction_deg: 0.0,
    };
    for s in &t.samples {
        s.moment_magnitudes_into(&mut along);
        for (v, m) in envelope.iter_mut().zip(&along) {
            *v = v.max(*m);
        }
        // the first edge of the first sample with the largest resultant
        let here = along.iter().fold(0.0f64, |a, m| a.max(*m));
        if here > top.moment_n_m {
            let e = along.iter().position(|m| *m == here).expect("the largest");
            let ys = s.yaw.as_ref().expect("two planes");
            let (mp, my) = (
                s.bending_moment_distribution_n_m[e],
                ys.bending_moment_distribution_n_m[e],
            );
            top = ResultantPeak {
                moment_n_m: here,
                station_m: t.load_stations_m[e],
                time_s: s.time_s,
                direction_deg: my.atan2(mp).to_degrees(),
            };
        }
    }
    let peaks = |n: usize, f: fn(&crate::flight::YawSample, usize) -> f64| -> Vec<f64> {
        (0..n)
            .map(|i| {
                t.samples
                    .iter()
                    .map(|s| f(s.yaw.as_ref().expect("two planes"), i).abs())
                    .fold(0.0, f64::max)
            })
            .collect()
    };
    Some(TwoPlaneSummary {
        peak_yaw_bending_moment_n_m: peak_by(t, y(|y| y.bending_moment_n_m)),
        peak_resultant_moment_n_m: resultant,
        peak_resultant_direction_deg: at_peak,
        resultant_envelope_peak: top,
        resultant_envelope_n_m: envelope,
        peak_sideslip_rad: peak_in_flight(t, y(|y| y.sideslip_rad)),
        peak_total_angle_of_attack_rad: peak_in_flight(t, y(|y| y.total_angle_of_attack_rad)),
        peak_q_alpha_total_pa_rad: peak_in_flight(t, |s| {
            s.dynamic_pressure_pa * y(|y| y.total_angle_of_attack_rad)(s)
        }),
        peak_yaw_gimbal_rad: peak_by(t, y(|y| y.gimbal_rad)),
        peak_crossrange_m: peak_by(t, y(|y| y.crossrange_m)),
        peak_yaw_modal_m: peaks(t.modes, |y, i| y.modal_m[i]),
        peak_yaw_slosh_m: peaks(t.slosh, |y, k| y.slosh_m[k]),
        yaw_decomposition: None,
        yaw_layers: None,
    })
}

fn value_at(t: &Trajectory, time: f64, f: impl Fn(&crate::flight::Sample) -> f64) -> Option<f64> {
    let s = &t.samples;
    let j = s.partition_point(|x| x.time_s < time);
    if j == 0 || j >= s.len() {
        return None;
    }
    let (a, b) = (&s[j - 1], &s[j]);
    let w = (time - a.time_s) / (b.time_s - a.time_s);
    Some(f(a) + w * (f(b) - f(a)))
}

/// Summarizes `t`; with `rigid` (the same flight with the elastic and slosh freedoms
/// frozen) also the dynamic amplification, and with `decomposition` (of `t`'s load,
/// [`crate::analysis::decompose`]) its parts.
pub fn summarize(
    t: &Trajectory,
    rigid: Option<&Trajectory>,
    decomposition: Option<&Decomposition>,
) -> FlightSummary {
    let bm = peak_by(t, |s| s.bending_moment_n_m);
    let diff = t
        .samples
        .iter()
        .map(|s| (s.bending_moment_n_m - s.bending_moment_modal_n_m).abs())
        .fold(0.0, f64::max);
    let mach1 = t
        .samples
        .windows(2)
        .find(|w| w[0].mach < 1.0 && w[1].mach >= 1.0)
        .map(|w| {
            let f = (1.0 - w[0].mach) / (w[1].mach - w[0].mach);
            w[0].time_s + f * (w[1].time_s - w[0].time_s)
        });
    // the envelope's peak: the sample with the largest moment along the body (found by its
    // loads), then the first edge of that sample holding it
    let mut top: Option<&crate::flight::Sample> = None;
    for s in &t.samples {
        if s.peak_moment_along_body_n_m > top.map_or(0.0, |x| x.peak_moment_along_body_n_m) {
            top = Some(s);
        }
    }
    let env = top
        .and_then(|s| {
            let d = &s.bending_moment_distribution_n_m;
            let e = d
                .iter()
                .position(|m| m.abs() == s.peak_moment_along_body_n_m)?;
            Some((d[e], t.load_stations_m[e]))
        })
        .unwrap_or((0.0, 0.0));
    let rigid_bm = rigid.map(|r| peak_by(r, |s| s.bending_moment_n_m));
    let last = t.samples.last().expect("a flight has samples");
    FlightSummary {
        vehicle: t.vehicle.clone(),
        profile: t.profile.clone(),
        stop: t.stop,
        final_time_s: last.time_s,
        final_altitude_m: last.altitude_m,
        load_station_m: t.load_station_m,
        gust_penetration: t.options.model.gust_penetration,
        peak_bending_moment_n_m: bm,
        mode_displacement_difference_fraction: if bm.value != 0.0 {
            diff / bm.value.abs()
        } else {
            0.0
        },
        peak_dynamic_pressure_pa: peak_by(t, |s| s.dynamic_pressure_pa),
        peak_alpha_total_rad: peak_in_flight(t, |s| s.alpha_total_rad),
        peak_q_alpha_pa_rad: peak_in_flight(t, |s| s.dynamic_pressure_pa * s.alpha_total_rad),
        peak_gimbal_rad: peak_by(t, |s| s.gimbal_rad),
        mach_one_time_s: mach1,
        altitude_at_15_s_m: value_at(t, 15.0, |s| s.altitude_m),
        altitude_at_85_s_m: value_at(t, 85.0, |s| s.altitude_m),
        peak_modal_m: (0..t.modes)
            .map(|i| {
                t.samples
                    .iter()
                    .map(|s| s.modal_m[i].abs())
                    .fold(0.0, f64::max)
            })
            .collect(),
        peak_slosh_m: (0..t.slosh)
            .map(|k| {
                t.samples
                    .iter()
                    .map(|s| s.slosh_m[k].abs())
                    .fold(0.0, f64::max)
            })
            .collect(),
        envelope_peak_n_m: env,
        elastic_increment_fraction: rigid_bm.map(|r| bm.value.abs() / r.value.abs() - 1.0),
        rigid_peak_bending_moment_n_m: rigid_bm,
        integration_steps: t.stats.accepted_steps,
        derivative_evaluations: t.stats.evaluations,
        decomposition: decomposition.cloned(),
        sounding: None,
        warnings: Vec::new(),
        layers: None,
        control_margins: None,
        structural_margins: None,
        two_plane: summarize_two_plane(t),
    }
}

/// The column name of the dynamic increment's band `name` ("below 0.5 Hz" is
/// `below_0_5_hz`, "mode 1" `mode_1`).
pub fn band_column(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect()
}

/// The time history as CSV text (SI, units in the column names). With `rigid`, the rigid
/// comparison's bending moment at the station is added as a column (sampled at the same
/// times; empty where the rigid flight ended earlier); with `decomposition`, its parts; with
/// `margins`, the smallest margin of safety of the sample (any indicator, anywhere) and the
/// one at the load station (empty where no judged load is positive). Flown in both planes,
/// with `yaw_decomposition` ([`TwoPlaneSummary::yaw_decomposition`]), the yaw plane's parts
/// at the station: its rigid and static-aeroelastic moments, the increments between them and
/// the flexible one, its slosh part and its dynamic increment.
pub fn timeseries_csv(
    t: &Trajectory,
    rigid: Option<&Trajectory>,
    (decomposition, yaw_decomposition): (Option<&Decomposition>, Option<&Decomposition>),
    margins: Option<&crate::analysis::FlightMargins>,
) -> String {
    let mut o = String::new();
    o.push_str("time_s,altitude_m,downrange_m,mach,dynamic_pressure_pa,velocity_m_s,airspeed_m_s,alpha_rad,alpha_wind_rad,alpha_total_rad,theta_rad,theta_command_rad,pitch_rate_rad_s,gimbal_angle_rad,gimbal_command_rad,wind_m_s,thrust_n,mass_kg");
    for i in 0..t.modes {
        let _ = write!(o, ",modal_q{}_m,modal_q{}_rate_m_s", i + 1, i + 1);
    }
    for k in 0..t.slosh {
        let _ = write!(o, ",slosh_xi{}_m", k + 1);
    }
    o.push_str(",bending_moment_n_m,bending_moment_modal_n_m,axial_load_n");
    let two_plane = t.samples.first().is_some_and(|s| s.yaw.is_some());
    if two_plane {
        o.push_str(",crossrange_m,crosswind_m_s,sideslip_rad,total_angle_of_attack_rad,yaw_rad,yaw_rate_rad_s,yaw_gimbal_angle_rad,yaw_gimbal_command_rad");
        for i in 0..t.modes {
            let _ = write!(o, ",yaw_modal_r{}_m", i + 1);
        }
        for k in 0..t.slosh {
            let _ = write!(o, ",yaw_slosh_eta{}_m", k + 1);
        }
        o.push_str(",yaw_bending_moment_n_m,resultant_bending_moment_n_m,resultant_direction_deg,resultant_peak_along_body_n_m,resultant_peak_station_m");
    }
    if rigid.is_some() {
        o.push_str(",bending_moment_rigid_n_m");
    }
    let dec = decomposition;
    if dec.is_some() {
        o.push_str(",bending_moment_static_elastic_n_m,static_aeroelastic_increment_n_m,dynamic_modal_increment_n_m,slosh_moment_n_m,dynamic_increment_n_m,dynamic_increment_envelope_n_m");
        o.push_str(
            ",bending_moment_static_elastic_on_trajectory_n_m,dynamic_increment_two_flight_n_m",
        );
    }
    for b in dec.map_or(&[][..], |d| &d.bands[..]) {
        let _ = write!(o, ",dynamic_increment_{}_n_m", band_column(&b.name));
    }
    if yaw_decomposition.is_some() {
        o.push_str(",yaw_bending_moment_rigid_n_m,yaw_bending_moment_static_elastic_n_m,yaw_static_aeroelastic_increment_n_m,yaw_dynamic_modal_increment_n_m,yaw_slosh_moment_n_m,yaw_dynamic_increment_n_m");
    }
    if margins.is_some() {
        o.push_str(",minimum_margin_of_safety,load_station_margin_of_safety");
    }
    o.push('\n');
    // the rows formatted in parallel, in blocks, and joined in order
    use rayon::prelude::*;
    const BLOCK: usize = 1024;
    let blocks: Vec<String> = t
        .samples
        .par_chunks(BLOCK)
        .enumerate()
        .map(|(b, chunk)| {
            let mut o = String::with_capacity(chunk.len() * 512);
            for (i, s) in chunk.iter().enumerate() {
                let tables = (rigid, dec, yaw_decomposition, margins);
                timeseries_row(&mut o, t, tables, b * BLOCK + i, s);
            }
            o
        })
        .collect();
    for b in blocks {
        o.push_str(&b);
    }
    o
}

/// Appends row `j` (sample `s`) of [`timeseries_csv`] to `o`.
fn timeseries_row(
    o: &mut String,
    t: &Trajectory,
    (rigid, dec, yaw_dec, margins): (
        Option<&Trajectory>,
        Option<&Decomposition>,
        Option<&Decomposition>,
        Option<&crate::analysis::FlightMargins>,
    ),
    j: usize,
    s: &crate::flight::Sample,
) {
    let _ = write!(
        o,
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
        s.time_s,
        s.altitude_m,
        s.downrange_m,
        s.mach,
        s.dynamic_pressure_pa,
        s.velocity_m_s,
        s.airspeed_m_s,
        s.alpha_rad,
        s.alpha_wind_rad,
        s.alpha_total_rad,
        s.theta_rad,
        s.theta_command_rad,
        s.pitch_rate_rad_s,
        s.gimbal_rad,
        s.gimbal_command_rad,
        s.wind_m_s,
        s.thrust_n,
        s.mass_kg
    );
    for i in 0..t.modes {
        let _ = write!(o, ",{},{}", s.modal_m[i], s.modal_rate_m_s[i]);
    }
    for k in 0..t.slosh {
        let _ = write!(o, ",{}", s.slosh_m[k]);
    }
    let _ = write!(
        o,
        ",{},{},{}",
        s.bending_moment_n_m,
        s.bending_moment_modal_n_m,
        crate::flight::at_station(
            &t.load_stations_m,
            &s.axial_load_distribution_n,
            t.load_station_m
        )
    );
    if let Some(y) = &s.yaw {
        let _ = write!(
            o,
            ",{},{},{},{},{},{},{},{}",
            y.crossrange_m,
            y.crosswind_m_s,
            y.sideslip_rad,
            y.total_angle_of_attack_rad,
            y.yaw_rad,
            y.yaw_rate_rad_s,
            y.gimbal_rad,
            y.gimbal_command_rad
        );
        for i in 0..t.modes {
            let _ = write!(o, ",{}", y.modal_m[i]);
        }
        for k in 0..t.slosh {
            let _ = write!(o, ",{}", y.slosh_m[k]);
        }
        let _ = write!(
            o,
            ",{},{},{},{},{}",
            y.bending_moment_n_m,
            y.resultant_moment_n_m,
            y.resultant_direction_deg,
            y.peak_resultant_along_body_n_m,
            y.peak_resultant_station_m
        );
    }
    if let Some(r) = rigid {
        match r.samples.get(j) {
            Some(rs) if (rs.time_s - s.time_s).abs() < 1e-9 => {
                let _ = write!(o, ",{}", rs.bending_moment_n_m);
            }
            _ => o.push(','),
        }
    }
    if let Some(d) = dec {
        match d.series.get(j) {
            Some(p) => {
                write_station_parts(o, p);
                let _ = write!(o, ",{}", d.dynamic_increment_envelope_n_m[j]);
                let _ = write!(
                    o,
                    ",{},{}",
                    p.static_elastic_on_trajectory_n_m, p.dynamic_increment_two_flight_n_m
                );
                for b in &d.band_series {
                    let _ = write!(o, ",{}", b[j]);
                }
            }
            None => {
                o.push_str(",,,,,,,,");
                o.push_str(&",".repeat(d.band_series.len()));
            }
        }
    }
    if let Some(d) = yaw_dec {
        match d.series.get(j) {
            Some(p) => {
                let _ = write!(o, ",{}", p.rigid_n_m);
                write_station_parts(o, p);
            }
            None => o.push_str(",,,,,,"),
        }
    }
    if let Some(m) = margins {
        for column in [&m.minimum_by_sample, &m.load_station_by_sample] {
            match column.get(j).filter(|v| v.is_finite()) {
                Some(v) => {
                    let _ = write!(o, ",{v}");
                }
                None => o.push(','),
            }
        }
    }
    o.push('\n');
}

/// Appends the parts of the station moment a plane's decomposition gives each sample, in
/// the CSV's order: the static-aeroelastic reference's moment, the static-aeroelastic and
/// modal increments, the slosh part and the dynamic increment.
fn write_station_parts(o: &mut String, p: &crate::analysis::Parts) {
    let _ = write!(
        o,
        ",{},{},{},{},{}",
        p.static_elastic_n_m,
        p.static_aeroelastic_increment_n_m,
        p.dynamic_modal_increment_n_m,
        p.slosh_n_m,
        p.dynamic_increment_n_m
    );
}

/// Writes `timeseries.csv` and `summary.json` into `dir` (created if missing), atomically;
/// the time series carry the decomposition the summary holds.
pub fn write_outputs(
    dir: &Path,
    t: &Trajectory,
    rigid: Option<&Trajectory>,
    summary: &FlightSummary,
) -> std::io::Result<()> {
    crate::io::create_dir_all_guarded(dir)?;
    write_atomic(
        &dir.join("timeseries.csv"),
        timeseries_csv(
            t,
            rigid,
            (
                summary.decomposition.as_ref(),
                summary
                    .two_plane
                    .as_ref()
                    .and_then(|t| t.yaw_decomposition.as_ref()),
            ),
            summary.structural_margins.as_ref(),
        )
        .as_bytes(),
    )?;
    let json = serde_json::to_string_pretty(summary).expect("serializable");
    write_atomic(&dir.join("summary.json"), json.as_bytes())
}
