//! Teaching demos: built-in lessons, each a comparison ([`crate::study::compare`]) whose winds and
//! vehicle overrides the program generates (nothing is read from hidden files), with a
//! markdown explanation that is logged into the recording, and the figure the lesson shows
//! measured on the flights themselves.
//!
//! | demo | cases | what it shows |
//! |---|---|---|
//! | `resonance` | smooth jet; + sinusoid tuned to mode 1; + same amplitude 8x longer | a wind whose encounter frequency is the first bending frequency drives mode 1 resonantly |
//! | `shear-layer` | trail C rigid; static-aeroelastic; flexible | what the bending adds at a shear layer, statically and dynamically |
//! | `sensor-station` | gyros at the shipped station; gyros at 16.0 m | a sensor at the wrong station destabilizes mode 1 |
//! | `slosh` | 1-cosine gust tuned to the slosh frequency, slosh free; the same, slosh frozen; a detuned gust, slosh free | the slosh masses answer to gusts at their own frequency |
//! | `repeatability` | trails A, B, C | smoke trails measured minutes apart give different loads |
//! | `directional-shear` | a wind of constant speed turning through 90 deg across 8-9 km: the speed as the tailwind (pitch plane); both planes with the turn straddling the flight azimuth; both planes turning from downrange to the crosswind | the load follows the change of the wind vector: where the turn straddles the azimuth the yaw plane is loaded and the pitch plane stays quiet above the layer, and the magnitude sees no layer at all |
//!
//! The generated winds are written in SI as [`WindProfile`]s; each demo's doc comment says
//! how it is built.

use crate::error::{Error, Result};
use crate::flight::{FlightOptions, Sample, Trajectory};
use crate::study::Lesson;
use crate::study::{build_cases, fly_cases, CaseResult, CaseSpec, CaseWind, CaseWindMode};
use crate::units::FT;
use crate::wind::{self, ProfileMetadata, WindProfile};
use std::f64::consts::PI;

/// A built-in lesson.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Demo {
    /// Its name on the command line.
    pub name: &'static str,
    /// One line on what it shows.
    pub summary: &'static str,
}

/// Every built-in lesson, in teaching order.
pub const DEMOS: [Demo; 6] = [
    Demo {
        name: "resonance",
        summary: "a sinusoidal wind tuned to the first bending mode near max q, against the same amplitude detuned and a smooth jet",
    },
    Demo {
        name: "shear-layer",
        summary: "trail C's shear layer at 22-27 kft flown rigid, static-aeroelastic and flexible",
    },
    Demo {
        name: "sensor-station",
        summary: "the gyros at the shipped station and at 16.0 m, where mode 1 goes unstable",
    },
    Demo {
        name: "slosh",
        summary: "a 1-cosine gust tuned to the slosh frequency, slosh free and frozen, against a detuned gust",
    },
    Demo {
        name: "repeatability",
        summary: "smoke trails A, B and C, measured minutes apart: how much their loads differ",
    },
    Demo {
        name: "directional-shear",
        summary: "a wind of constant speed turning 90 deg across 8-9 km, flown in both planes: the yaw plane loaded, the pitch plane quiet",
    },
];

/// A figure a lesson measured on its flights.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Figure {
    /// What it is.
    pub name: String,
    /// Its value.
    pub value: f64,
    /// Its unit ("" for a ratio).
    pub unit: String,
}

/// A lesson flown: its cases, its text, its figures.
#[derive(Debug, Clone)]
pub struct DemoRun {
    /// The demo.
    pub demo: Demo,
    /// The flown cases, in the order of the lesson.
    pub results: Vec<CaseResult>,
    /// The lesson's text and focus.
    pub lesson: Lesson,
    /// The figures the lesson shows.
    pub figures: Vec<Figure>,
}

impl DemoRun {
    /// The figure named `name`.
    pub fn figure(&self, name: &str) -> Option<f64> {
        self.figures
            .iter()
            .find(|f| f.name == name)
            .map(|f| f.value)
    }

    /// The flight of case `label`.
    pub fn flight(&self, label: &str) -> Option<&Trajectory> {
        self.results
            .iter()
            .find(|r| r.case.label == label)
            .map(|r| &r.trajectory)
    }
}

/// Flies the demo `name` (one of [`DEMOS`]) with the flight settings `base`.
pub fn run_demo(name: &str, base: &FlightOptions) -> Result<DemoRun> {
    let demo = DEMOS
        .iter()
        .copied()
        .find(|d| d.name == name)
        .ok_or_else(|| {
            let names: Vec<&str> = DEMOS.iter().map(|d| d.name).collect();
            Error::Input(format!(
                "unknown demo '{}' (the demos are: {})",
                name.chars().take(40).collect::<String>(),
                names.join(", ")
            ))
        })?;
    match demo.name {
        "resonance" => resonance(demo, base),
        "shear-layer" => shear_layer(demo, base),
        "sensor-station" => sensor_station(demo, base),
        "slosh" => slosh(demo, base),
        "directional-shear" => directional_shear(demo, base),
        _ => repeatability(demo, base),
    }
}

// ---------------------------------------------------------------------------------------
// measures

/// The samples with time in `[a, b]`.
pub fn window(samples: &[Sample], (a, b): (f64, f64)) -> &[Sample] {
    let i = samples.partition_point(|s| s.time_s < a);
    let j = samples.partition_point(|s| s.time_s <= b);
    &samples[i..j.max(i)]
}

/// The largest |x| of `value` over the samples.
pub fn peak_abs(samples: &[Sample], value: impl Fn(&Sample) -> f64) -> f64 {
    samples.iter().map(|s| value(s).abs()).fold(0.0, f64::max)
}

/// The largest departure of `value` from its running mean over one `period_s` centred on
/// each sample, over the samples with time in `win`: the amplitude of what oscillates at
/// the frequency 1/period or faster, with the slowly varying part (the quasi-static load)
/// removed. A sinusoid of amplitude A at exactly that period gives A; a ramp gives 0.
pub fn oscillation_about_running_mean(
    samples: &[Sample],
    value: impl Fn(&Sample) -> f64,
    period_s: f64,
    win: (f64, f64),
) -> f64 {
    let x: Vec<f64> = samples.iter().map(value).collect();
    let t: Vec<f64> = samples.iter().map(|s| s.time_s).collect();
    let f = vec![1.0 / period_s; t.len()];
    let oscillation = crate::numerics::oscillatory_part(&t, &x, &f);
    t.iter()
        .zip(&oscillation)
        .filter(|(ti, _)| **ti >= win.0 && **ti <= win.1)
        .fold(0.0f64, |m, (_, o)| m.max(o.abs()))
}

/// The end of the longest flight of `results` (s).
fn end_time(results: &[CaseResult]) -> f64 {
    results
        .iter()
        .filter_map(|r| r.trajectory.samples.last())
        .map(|s| s.time_s)
        .fold(0.0, f64::max)
}

/// The first bending frequency f1 (Hz) of `flight`'s vehicle at time `t`.
fn first_mode_hz(v: &crate::vehicle::Vehicle, t: f64) -> f64 {
    v.at(t).omega[0] / (2.0 * PI)
}

/// The time of the peak dynamic pressure of `flight`.
fn max_q_time(flight: &Trajectory) -> f64 {
    flight
        .samples
        .iter()
        .max_by(|a, b| a.dynamic_pressure_pa.total_cmp(&b.dynamic_pressure_pa))
        .map_or(0.0, |s| s.time_s)
}

/// The flight time at altitude `h` (first crossing, linear between samples).
fn time_at_altitude(flight: &Trajectory, h: f64) -> Option<f64> {
    crate::analysis::time_at_altitude(&flight.samples, h)
}

// ---------------------------------------------------------------------------------------
// generated winds

/// Altitudes 0 to `top` every `dh` (m).
fn grid(top: f64, dh: f64) -> Vec<f64> {
    let n = (top / dh).ceil() as usize;
    (0..=n).map(|i| (i as f64 * dh).min(top)).collect()
}

fn eastward(name: &str, method: String, h: Vec<f64>, w: Vec<f64>) -> Result<WindProfile> {
    let north = vec![0.0; h.len()];
    WindProfile::from_components(
        ProfileMetadata {
            name: name.into(),
            source: Some("generated by lvwind demo".into()),
            method: Some(method),
            ..ProfileMetadata::default()
        },
        h,
        w,
        north,
    )
    .map_err(|e| Error::Run(format!("demo profile {name}: {e:?}")))
}

/// The smooth jet of the resonance demo: W(h) = (5 + 40 exp(-((h - 12 km)/5 km)^2)) m/s
/// toward the east, ramped from zero at the surface to full over the first kilometre,
/// every 5 m to 45 km.
pub fn smooth_jet(h: f64) -> f64 {
    (5.0 + 40.0 * (-((h - 12_000.0) / 5_000.0).powi(2)).exp()) * (h / 1000.0).min(1.0)
}

/// The band of the resonance demo's sinusoid: 25,000 to 50,000 ft (m).
pub const SINUSOID_BAND_M: (f64, f64) = (25_000.0 * FT, 50_000.0 * FT);

/// The amplitude of the resonance demo's sinusoid: 15 ft/s (m/s).
pub const SINUSOID_AMPLITUDE_M_S: f64 = 15.0 * FT;

/// The smooth jet plus, inside [`SINUSOID_BAND_M`], a sinusoid of amplitude
/// [`SINUSOID_AMPLITUDE_M_S`] whose phase is 2 pi (f1 / `detune`) times the time the
/// reference flight `through` takes to climb to that altitude: flown at that climb, the
/// vehicle meets it at the first bending frequency f1 (taken at the time of maximum dynamic
/// pressure) divided by `detune`. Its altitude wavelength is the climb rate over that
/// frequency (about 150 m, 500 ft, at max q for `detune` = 1).
fn tuned_sinusoid(through: &Trajectory, f1: f64, detune: f64, name: &str) -> Result<WindProfile> {
    let (lo, hi) = SINUSOID_BAND_M;
    let t0 = time_at_altitude(through, lo)
        .ok_or_else(|| Error::Run("the reference flight does not reach the sinusoid".into()))?;
    let h = grid(45_000.0, 5.0);
    let w = h
        .iter()
        .map(|&x| {
            let mut w = smooth_jet(x);
            if x > lo && x < hi {
                if let Some(t) = time_at_altitude(through, x) {
                    w += SINUSOID_AMPLITUDE_M_S * (2.0 * PI * f1 / detune * (t - t0)).sin();
                }
            }
            w
        })
        .collect();
    eastward(
        name,
        format!(
            "smooth jet 5 + 40 exp(-((h - 12 km)/5 km)^2) m/s plus a 15 ft/s sinusoid from \
             25,000 to 50,000 ft met at {:.3} Hz along the smooth jet's flight",
            f1 / detune
        ),
        h,
        w,
    )
}

/// Calm air to 80 km with one 1-cosine gust toward the east: peak `amplitude` (m/s),
/// thickness `thickness` (m), centred at `centre` (m).
fn calm_with_gust(name: &str, centre: f64, thickness: f64, amplitude: f64) -> Result<WindProfile> {
    let mut h = grid(80_000.0, 200.0);
    let (a, b) = (centre - 0.5 * thickness, centre + 0.5 * thickness);
    let fine = (thickness / 200.0).max(1.0);
    h.retain(|&x| x < a || x > b);
    let n = ((b - a) / fine).ceil() as usize;
    h.extend((0..=n).map(|i| a + (b - a) * i as f64 / n as f64));
    h.sort_by(f64::total_cmp);
    h.dedup_by(|x, y| (*x - *y).abs() < 1e-6);
    let w = h
        .iter()
        .map(|&x| {
            if x > a && x < b {
                0.5 * amplitude * (1.0 - (2.0 * PI * (x - a) / thickness).cos())
            } else {
                0.0
            }
        })
        .collect();
    eastward(
        name,
        format!(
            "calm air with one 1-cosine gust of {amplitude:.1} m/s, {thickness:.0} m thick, \
             centred at {centre:.0} m"
        ),
        h,
        w,
    )
}

fn with_profile(label: &str, p: WindProfile) -> CaseSpec {
    let mut c = CaseSpec::new(label);
    c.wind = CaseWind::Profile(Box::new(p));
    c
}

fn fly(specs: &[CaseSpec], base: &FlightOptions) -> Result<Vec<CaseResult>> {
    fly_cases(build_cases(specs, base)?)
}

fn fig(name: &str, value: f64, unit: &str) -> Figure {
    Figure {
        name: name.into(),
        value,
        unit: unit.into(),
    }
}

// ---------------------------------------------------------------------------------------
// the lessons

/// `resonance`: the default booster through a smooth jet ([`smooth_jet`]), through the
/// same jet with a sinusoid tuned to the first bending mode ([`SINUSOID_BAND_M`],
/// [`SINUSOID_AMPLITUDE_M_S`], met at f1 at max q along the smooth flight's climb), and
/// with the same sinusoid eight times longer in wavelength (met at f1/8). The figure: the
/// station moment's oscillation about its running mean over one first-mode period
/// ([`oscillation_about_running_mean`]) inside the band, each case, and the ratio
/// resonant/detuned.
fn resonance(demo: Demo, base: &FlightOptions) -> Result<DemoRun> {
    let h = grid(45_000.0, 5.0);
    let w = h.iter().map(|&x| smooth_jet(x)).collect();
    let smooth = eastward(
        "smooth jet",
        "5 + 40 exp(-((h - 12 km)/5 km)^2) m/s toward the east".into(),
        h,
        w,
    )?;
    let mut results = fly(&[with_profile("smooth", smooth)], base)?;
    let reference = &results[0];
    let tq = max_q_time(&reference.trajectory);
    let f1 = first_mode_hz(&reference.case.vehicle, tq);
    let resonant = tuned_sinusoid(&reference.trajectory, f1, 1.0, "jet + resonant sinusoid")?;
    let detuned = tuned_sinusoid(&reference.trajectory, f1, 8.0, "jet + detuned sinusoid")?;
    results.extend(fly(
        &[
            with_profile("resonant", resonant),
            with_profile("detuned", detuned),
        ],
        base,
    )?);
    let band = (
        time_at_altitude(&results[0].trajectory, SINUSOID_BAND_M.0).unwrap_or(0.0),
        time_at_altitude(&results[0].trajectory, SINUSOID_BAND_M.1).unwrap_or(f64::MAX),
    );
    let osc = |r: &CaseResult| {
        oscillation_about_running_mean(
            &r.trajectory.samples,
            |s| s.bending_moment_n_m,
            1.0 / f1,
            band,
        )
    };
    let (s, r, d) = (osc(&results[0]), osc(&results[1]), osc(&results[2]));
    let figures = vec![
        fig("first bending frequency at max q", f1, "Hz"),
        fig("time of max q", tq, "s"),
        fig("oscillating station moment, smooth", s, "N m"),
        fig("oscillating station moment, resonant", r, "N m"),
        fig("oscillating station moment, detuned", d, "N m"),
        fig("resonant / detuned", r / d.max(1e-9), ""),
        fig(
            "peak station moment, resonant / smooth",
            results[1].summary.peak_bending_moment_n_m.value.abs()
                / results[0]
                    .summary
                    .peak_bending_moment_n_m
                    .value
                    .abs()
                    .max(1e-9),
            "",
        ),
    ];
    let markdown = format!(
        "# Resonance: a wind met at the bending frequency\n\n\
         Three flights of the same booster. **smooth**: a jet stream with no detail. \
         **resonant**: the same jet with a 15 ft/s sinusoid between 25,000 and 50,000 ft \
         whose wavelength (about {:.0} ft at max q) makes the vehicle meet it at the first \
         bending frequency, {f1:.2} Hz near max q ({tq:.0} s). **detuned**: the same \
         amplitude, eight times the wavelength.\n\n\
         **What to look at**: the first-mode plot (q1) and the bending moment between \
         {:.0} s and {:.0} s. The resonant wind drives mode 1 a little more each cycle, and \
         the load at the station oscillates on top of its slow rise; the detuned wind of \
         the same strength moves the vehicle as a whole but hardly bends it.\n\n\
         **Measured in this recording**: the station moment's oscillation about its running \
         mean over one mode-1 period, inside the band: smooth {s:.0} N m, resonant {r:.0} N m, \
         detuned {d:.0} N m, **{:.1} times** as much resonant as detuned.\n\n\
         **The physics**: a wind profile is a forcing in time once the vehicle climbs \
         through it; a wavelength lambda met at climb rate V_z forces at f = V_z / lambda. \
         A lightly damped mode forced at its own frequency builds up to about 1/(2 zeta) \
         times its static response.",
        reference_wavelength_ft(&results[0].trajectory, tq, f1),
        band.0,
        band.1,
        r / d.max(1e-9)
    );
    Ok(DemoRun {
        demo,
        results,
        lesson: Lesson {
            title: "lvwind demo: resonance".into(),
            markdown,
            focus_s: Some(band),
        },
        figures,
    })
}

fn reference_wavelength_ft(flight: &Trajectory, t: f64, f1: f64) -> f64 {
    let s = window(&flight.samples, (t - 0.5, t + 0.5));
    match (s.first(), s.last()) {
        (Some(a), Some(b)) if b.time_s > a.time_s => {
            (b.altitude_m - a.altitude_m) / (b.time_s - a.time_s) / f1 / FT
        }
        _ => 0.0,
    }
}

/// `shear-layer`: trail C (the embedded default) flown rigid, static-aeroelastic (the
/// elastic freedoms in static equilibrium at every instant) and flexible; the focus is the
/// crossing of its Table I layer, 22,000 to 27,000 ft. The figures: each flight's peak
/// station moment, the static aeroelastic factor (static-elastic / rigid), the dynamic
/// amplification (flexible / static-elastic), and the largest dynamic increment
/// |M_flexible - M_static-elastic| while the vehicle is in the layer.
fn shear_layer(demo: Demo, base: &FlightOptions) -> Result<DemoRun> {
    let trail = |label: &str, rigid: bool, static_aeroelastic: bool| {
        let mut c = CaseSpec::new(label);
        c.rigid = rigid;
        c.static_aeroelastic = static_aeroelastic;
        c
    };
    let results = fly(
        &[
            trail("rigid", true, false),
            trail("static-elastic", false, true),
            trail("flexible", false, false),
        ],
        base,
    )?;
    let (lo, hi) = (22_000.0 * FT, 27_000.0 * FT);
    let t = &results[2].trajectory;
    let (t0, t1) = (
        time_at_altitude(t, lo).unwrap_or(0.0),
        time_at_altitude(t, hi).unwrap_or(0.0),
    );
    let focus = (t0 - 3.0, t1 + 3.0);
    let peak = |r: &CaseResult| r.summary.peak_bending_moment_n_m;
    let (pr, ps, pf) = (peak(&results[0]), peak(&results[1]), peak(&results[2]));
    let static_factor = ps.value.abs() / pr.value.abs().max(1e-9);
    let dynamic = pf.value.abs() / ps.value.abs().max(1e-9);
    // the dynamic increment in the layer: flexible minus static-elastic at the same times
    let reference = &results[1].trajectory.samples;
    let increment = window(&t.samples, (t0, t1))
        .iter()
        .filter_map(|x| {
            let j = reference.partition_point(|y| y.time_s < x.time_s - 1e-9);
            reference
                .get(j)
                .filter(|y| (y.time_s - x.time_s).abs() < 1e-9)
                .map(|y| (x.bending_moment_n_m - y.bending_moment_n_m).abs())
        })
        .fold(0.0, f64::max);
    let figures = vec![
        fig("peak station moment, rigid", pr.value, "N m"),
        fig("peak station moment, static-elastic", ps.value, "N m"),
        fig("peak station moment, flexible", pf.value, "N m"),
        fig("static aeroelastic factor", static_factor, ""),
        fig("dynamic amplification", dynamic, ""),
        fig("largest dynamic increment in the layer", increment, "N m"),
    ];
    let markdown = format!(
        "# A shear layer: trail C at 22,000-27,000 ft\n\n\
         Trail C (the seed paper's Table I: a shear of 0.021 1/s over 22-27 kft, the peak \
         moment -0.55e6 ft-lb at 64 s), flown three ways: **rigid** (bending and slosh \
         frozen), **static-elastic** (the structure bent as it would be if the load were \
         applied slowly: the elastic freedoms in static equilibrium at every instant) and \
         **flexible** (the bending modes and the slosh free).\n\n\
         **What to look at**: the bending moment between {t0:.0} s and {t1:.0} s, where the \
         vehicle crosses the layer; the wind plot shows the wind falling through it, the \
         angle of attack swinging, the gimbal answering, and q1 following the load. The \
         gap between rigid and static-elastic is the static aeroelastic offset of this \
         booster (the bent body carries more angle of attack, and the thrust acts at the \
         deflected gimbal), present in any slowly varying wind; the gap between \
         static-elastic and flexible is the dynamic response to the layer's detail.\n\n\
         **Measured in this recording**: peak station moment rigid {:.3e} N m, \
         static-elastic {:.3e} N m, flexible {:.3e} N m: static aeroelastic factor \
         {static_factor:.3}, dynamic amplification {dynamic:.3}; the largest dynamic \
         increment in the layer is {increment:.0} N m ({:.1} % of the flexible peak).",
        pr.value,
        ps.value,
        pf.value,
        100.0 * increment / pf.value.abs().max(1e-9)
    );
    Ok(DemoRun {
        demo,
        results,
        lesson: Lesson {
            title: "lvwind demo: shear-layer".into(),
            markdown,
            focus_s: Some(focus),
        },
        figures,
    })
}

/// The gust of the sensor-station demo: 10 m/s, 400 m thick, centred at 20 km (crossed at
/// about 95 s); calm air elsewhere to 80 km, so the flight goes on to burnout.
pub const SENSOR_GUST: (f64, f64, f64) = (20_000.0, 400.0, 10.0);

/// The gyro station of the sensor-station demo's second case (m from the gimbal).
pub const UNSTABLE_GYRO_STATION_M: f64 = 16.0;

/// `sensor-station`: the default booster with its gyros at the shipped station and with
/// both at [`UNSTABLE_GYRO_STATION_M`], through [`SENSOR_GUST`]. The figures: the peak
/// |q1| in the 5 s after the gust and in the last 15 s of the flight, and their ratio (the
/// growth of mode 1) for each.
fn sensor_station(demo: Demo, base: &FlightOptions) -> Result<DemoRun> {
    let (centre, thick, amp) = SENSOR_GUST;
    let p = calm_with_gust("calm with a gust at 20 km", centre, thick, amp)?;
    let mut moved = with_profile("gyros-16m", p.clone());
    let station = format!("{UNSTABLE_GYRO_STATION_M:.1}");
    moved.overrides = vec![
        ("control.attitude_sensor_station_m".into(), station.clone()),
        ("control.rate_sensor_station_m".into(), station),
    ];
    let results = fly(&[with_profile("shipped", p), moved], base)?;
    let t = &results[0].trajectory;
    let after = time_at_altitude(t, centre + 0.5 * thick).unwrap_or(0.0);
    let mut figures = Vec::new();
    let mut growth = Vec::new();
    for r in &results {
        let s = &r.trajectory.samples;
        let end = s.last().map_or(0.0, |x| x.time_s);
        let early = peak_abs(window(s, (after, after + 5.0)), |x| x.modal_m[0]);
        let late = peak_abs(window(s, (end - 15.0, end)), |x| x.modal_m[0]);
        let g = late / early.max(1e-12);
        figures.push(fig(
            &format!("{}: peak |q1| in the 5 s after the gust", r.case.label),
            early,
            "m",
        ));
        figures.push(fig(
            &format!("{}: peak |q1| in the last 15 s", r.case.label),
            late,
            "m",
        ));
        figures.push(fig(&format!("{}: growth of q1", r.case.label), g, ""));
        growth.push(g);
    }
    let gyro = results[0].case.vehicle.control.attitude_sensor_station_m;
    let end = end_time(&results);
    let markdown = format!(
        "# Where the gyros sit decides whether mode 1 is stable\n\n\
         The same booster twice: **shipped**, its attitude and rate gyros at {gyro:.1} m \
         from the gimbal; **gyros-16m**, both at 16.0 m. Calm air but for one gust at 20 km \
         (about {after:.0} s) that sets mode 1 ringing.\n\n\
         **What to look at**: q1 after {after:.0} s. The gyros sense the attitude plus the \
         local slope of the bending, phi'(x) q1, and the autopilot feeds it to the engine. \
         At the shipped station the slope has the sign that makes the engine damp the mode; \
         at 16.0 m, aft of where the mode-1 slope changes sign, the feedback drives it, and \
         the mode grows into a limit cycle held by the actuator's rate limit.\n\n\
         **Measured in this recording**: peak |q1| late in the flight over peak |q1| just \
         after the gust: shipped {:.2}, gyros at 16.0 m {:.1}.",
        growth[0], growth[1]
    );
    Ok(DemoRun {
        demo,
        results,
        lesson: Lesson {
            title: "lvwind demo: sensor-station".into(),
            markdown,
            focus_s: Some((after - 5.0, end)),
        },
        figures,
    })
}

/// The slosh demo's gust: amplitude (m/s) and centre altitude (m).
pub const SLOSH_GUST: (f64, f64) = (8.0, 5_000.0);

/// `slosh`: calm air with one 1-cosine gust ([`SLOSH_GUST`]) whose duration, at the climb
/// rate of a calm flight, is one period of the first tank's slosh frequency there (tuned),
/// flown with the slosh free and frozen; and a gust four and a half periods long (detuned),
/// slosh free. The figure: the peak |xi1| in the 10 s after each gust has passed, and the
/// ratio tuned/detuned.
fn slosh(demo: Demo, base: &FlightOptions) -> Result<DemoRun> {
    let (amp, centre) = SLOSH_GUST;
    let calm = fly(
        &[{
            let mut c = CaseSpec::new("calm");
            c.wind = CaseWind::Calm;
            c
        }],
        base,
    )?;
    let t = &calm[0].trajectory;
    let tc = time_at_altitude(t, centre).unwrap_or(0.0);
    let at = window(&t.samples, (tc - 0.5, tc + 0.5));
    let (climb, ax) = match (at.first(), at.last()) {
        (Some(a), Some(b)) if b.time_s > a.time_s => (
            (b.altitude_m - a.altitude_m) / (b.time_s - a.time_s),
            (a.thrust_n - a.drag_n) / a.mass_kg,
        ),
        _ => return Err(Error::Run("the calm flight does not reach the gust".into())),
    };
    let v = &calm[0].case.vehicle;
    let fs = (v.at(tc).slosh_fsq[0] * ax).sqrt() / (2.0 * PI);
    let tuned_thickness = climb / fs;
    let detuned_thickness = 4.5 * climb / fs;
    let tuned = calm_with_gust("tuned gust", centre, tuned_thickness, amp)?;
    let detuned = calm_with_gust("detuned gust", centre, detuned_thickness, amp)?;
    let mut frozen = with_profile("tuned-frozen", tuned.clone());
    frozen.slosh = false;
    let results = fly(
        &[
            with_profile("tuned", tuned),
            frozen,
            with_profile("detuned", detuned),
        ],
        base,
    )?;
    let after = |r: &CaseResult, thick: f64| {
        let t0 = time_at_altitude(&r.trajectory, centre + 0.5 * thick).unwrap_or(0.0);
        peak_abs(window(&r.trajectory.samples, (t0, t0 + 10.0)), |s| {
            s.slosh_m[0]
        })
    };
    let (xt, xd) = (
        after(&results[0], tuned_thickness),
        after(&results[2], detuned_thickness),
    );
    let name = v.tanks.first().map_or("first tank", |t| t.name.as_str());
    let figures = vec![
        fig("slosh frequency at the gust", fs, "Hz"),
        fig("tuned gust thickness", tuned_thickness, "m"),
        fig("detuned gust thickness", detuned_thickness, "m"),
        fig("peak |xi1| after the tuned gust", xt, "m"),
        fig("peak |xi1| after the detuned gust", xd, "m"),
        fig("tuned / detuned", xt / xd.max(1e-12), ""),
    ];
    let markdown = format!(
        "# Slosh: the propellant answers at its own frequency\n\n\
         Calm air but for one 1-cosine gust of {amp:.0} m/s at {:.1} km (about {tc:.0} s). \
         The {name}'s first slosh mode is at {fs:.2} Hz there (its spring stiffens with the \
         axial acceleration, {ax:.1} m/s^2). **tuned**: the gust lasts one slosh period \
         ({tuned_thickness:.0} m thick at the climb rate of {climb:.0} m/s). \
         **tuned-frozen**: the same gust with the slosh masses frozen. **detuned**: a gust \
         of the same strength 4.5 periods long ({detuned_thickness:.0} m).\n\n\
         **What to look at**: the slosh plot (xi1, xi2) after {tc:.0} s. After the tuned \
         gust the liquid keeps sloshing, lightly damped; after the long one it comes back \
         almost to rest, because a pulse several periods long hardly has energy at the \
         slosh frequency. With the slosh frozen the vehicle's gimbal and moment history \
         change: the sloshing mass feeds back into the rigid-body motion.\n\n\
         **Measured in this recording**: peak |xi1| in the 10 s after each gust: tuned \
         {:.1} mm, detuned {:.1} mm, **{:.1} times** as much.",
        centre / 1e3,
        1e3 * xt,
        1e3 * xd,
        xt / xd.max(1e-12)
    );
    let focus = (tc - 3.0, tc + 15.0);
    Ok(DemoRun {
        demo,
        results,
        lesson: Lesson {
            title: "lvwind demo: slosh".into(),
            markdown,
            focus_s: Some(focus),
        },
        figures,
    })
}

/// `repeatability`: trails A, B and C (the seed paper's smoke trails measured minutes
/// apart at the same site) flown flexible. The figures: each peak station moment, and the
/// largest difference between two of them relative to the largest.
fn repeatability(demo: Demo, base: &FlightOptions) -> Result<DemoRun> {
    let trail = |letter: char| -> Result<CaseSpec> {
        let name = format!("trail-{letter}.csv");
        let p = wind::shipped_profile(&name)
            .ok_or_else(|| Error::Run(format!("{name} is not shipped")))??;
        Ok(with_profile(&format!("trail-{letter}"), p))
    };
    let results = fly(&[trail('a')?, trail('b')?, trail('c')?], base)?;
    let peaks: Vec<f64> = results
        .iter()
        .map(|r| r.summary.peak_bending_moment_n_m.value)
        .collect();
    let largest = peaks.iter().map(|p| p.abs()).fold(0.0, f64::max);
    let spread = peaks
        .iter()
        .flat_map(|a| peaks.iter().map(move |b| (a - b).abs()))
        .fold(0.0, f64::max);
    let mut figures: Vec<Figure> = results
        .iter()
        .zip(&peaks)
        .map(|(r, p)| fig(&format!("peak station moment, {}", r.case.label), *p, "N m"))
        .collect();
    figures.push(fig(
        "largest difference / largest peak",
        spread / largest.max(1e-9),
        "",
    ));
    let markdown = format!(
        "# Repeatability: three measurements of the same wind\n\n\
         Trails A, B and C of the seed paper are smoke trails released minutes apart at the \
         same site; their RMS vector differences are 1.1 to 3.1 ft/s (Table II). The same \
         booster flies each.\n\n\
         **What to look at**: the wind plot, nearly the same three times, and the bending \
         moment, which is not: the detail the three measurements disagree on is what the \
         structure answers to.\n\n\
         **Measured in this recording**: peak station moment A {:.3e}, B {:.3e}, C {:.3e} N m; \
         the largest difference is **{:.1} %** of the largest peak.",
        peaks[0],
        peaks[1],
        peaks[2],
        100.0 * spread / largest.max(1e-9)
    );
    let tmax = results[2].summary.peak_bending_moment_n_m.time_s;
    Ok(DemoRun {
        demo,
        results,
        lesson: Lesson {
            title: "lvwind demo: repeatability".into(),
            markdown,
            focus_s: Some((tmax - 15.0, tmax + 15.0)),
        },
        figures,
    })
}

/// The speed of the directional-shear demo's wind V (m/s): 15 m/s, constant above 5 km.
pub const DIRECTIONAL_SHEAR_SPEED_M_S: f64 = 15.0;

/// The layer across which the directional-shear demo's wind turns (m above the pad): from
/// toward the east below 8 km to toward the north above 9 km.
pub const DIRECTIONAL_SHEAR_LAYER_M: (f64, f64) = (8_000.0, 9_000.0);

/// The flight azimuths of the directional-shear demo's two flights in both planes (deg from
/// north): 45 (north-east), where the turn from east to north straddles the azimuth, and 90
/// (east), where the wind turns from downrange to the crosswind (+Y, the north).
pub const DIRECTIONAL_SHEAR_AZIMUTHS_DEG: (f64, f64) = (45.0, 90.0);

/// The directional-shear demo's wind at altitude `h` (m): (east, north) components (m/s,
/// toward). Its speed is V = [`DIRECTIONAL_SHEAR_SPEED_M_S`] above 5 km, rising from zero
/// at the pad as V (1 - cos(pi h / 5 km)) / 2 below (no kink where it reaches V); its
/// direction theta (from toward the east, counter-clockwise) is 0 below the layer
/// [`DIRECTIONAL_SHEAR_LAYER_M`], 90 deg above it, and turns between as
/// 90 deg (1 - cos(pi x)) / 2, x the fraction of the layer climbed. Its speed never
/// changes across the layer: only its direction does.
pub fn directional_shear_wind(h: f64) -> (f64, f64) {
    let speed = DIRECTIONAL_SHEAR_SPEED_M_S
        * if h < 5_000.0 {
            0.5 * (1.0 - (PI * h.max(0.0) / 5_000.0).cos())
        } else {
            1.0
        };
    let (lo, hi) = DIRECTIONAL_SHEAR_LAYER_M;
    let x = ((h - lo) / (hi - lo)).clamp(0.0, 1.0);
    let theta = 0.5 * PI * 0.5 * (1.0 - (PI * x).cos());
    (speed * theta.cos(), speed * theta.sin())
}

/// The directional-shear demo's profile: [`directional_shear_wind`] every 50 m to 40 km.
pub fn directional_shear_profile() -> Result<WindProfile> {
    let h = grid(40_000.0, 50.0);
    let (east, north): (Vec<f64>, Vec<f64>) = h.iter().map(|&x| directional_shear_wind(x)).unzip();
    let (lo, hi) = DIRECTIONAL_SHEAR_LAYER_M;
    WindProfile::from_components(
        ProfileMetadata {
            name: "directional shear".into(),
            source: Some("generated by lvwind demo".into()),
            method: Some(format!(
                "{DIRECTIONAL_SHEAR_SPEED_M_S:.0} m/s above 5 km (rising from zero at the pad \
                 as (1 - cos(pi h / 5 km)) / 2), blowing toward the east below {lo:.0} m, toward \
                 the north above {hi:.0} m, turning between as 90 deg (1 - cos(pi x)) / 2"
            )),
            ..ProfileMetadata::default()
        },
        h,
        east,
        north,
    )
    .map_err(|e| Error::Run(format!("demo profile directional shear: {e:?}")))
}

/// The pitch plane's and the yaw plane's moments at the load station (N m) of a sample of a
/// flight in both planes (the yaw plane's is zero in a flight in the pitch plane alone).
fn plane_moments(s: &Sample) -> (f64, f64) {
    (
        s.bending_moment_n_m,
        s.yaw.as_ref().map_or(0.0, |y| y.bending_moment_n_m),
    )
}

/// `directional-shear`: the wind of [`directional_shear_profile`], whose speed is constant
/// and whose direction turns through 90 deg across [`DIRECTIONAL_SHEAR_LAYER_M`], flown
/// three ways: `magnitude` (the seed paper's reduction, the speed as a tailwind in the pitch
/// plane), `straddling` (both planes, the vector wind, at the azimuth 45 deg, which the turn
/// straddles: the downrange component V cos 45 deg is the same above the layer as below,
/// the crosswind goes from -V sin 45 deg to +V sin 45 deg) and `from-downrange` (both
/// planes at the azimuth 90 deg: the tailwind V goes, the crosswind V comes). "Above the
/// layer" is from half the layer's thickness above its top (9.5 km) to the end of each
/// flight, once the response to the turn itself has passed. The figures: the changes of
/// the straddling flight's downrange and crosswind across the layer (read off its own
/// samples), each flight's peak pitch and yaw moments at the load station above the layer
/// (signed, the value of the largest magnitude), their ratio, and the direction of the
/// resultant atan2(M_yaw, M_pitch) at the peak.
fn directional_shear(demo: Demo, base: &FlightOptions) -> Result<DemoRun> {
    let profile = directional_shear_profile()?;
    let (straddle_az, downrange_az) = DIRECTIONAL_SHEAR_AZIMUTHS_DEG;
    let case = |label: &str, mode: CaseWindMode, azimuth: Option<f64>| {
        let mut c = with_profile(label, profile.clone());
        c.wind_mode = Some(mode);
        c.azimuth_deg = azimuth;
        c
    };
    let results = fly(
        &[
            case("magnitude", CaseWindMode::Magnitude, None),
            case("straddling", CaseWindMode::Vector, Some(straddle_az)),
            case("from-downrange", CaseWindMode::Vector, Some(downrange_az)),
        ],
        base,
    )?;
    let (lo, hi) = DIRECTIONAL_SHEAR_LAYER_M;
    let above_m = hi + 0.5 * (hi - lo);
    let straddling = &results[1].trajectory;
    let (t_lo, t_hi, t_above) = match (
        time_at_altitude(straddling, lo),
        time_at_altitude(straddling, hi),
        time_at_altitude(straddling, above_m),
    ) {
        (Some(a), Some(b), Some(c)) => (a, b, c),
        _ => {
            return Err(Error::Run(
                "the straddling flight does not climb through the layer".into(),
            ))
        }
    };
    // the wind the straddling flight met: downrange (its in-plane wind) and crosswind,
    // below the layer and above it
    let at = |t: f64, f: fn(&Sample) -> f64| {
        crate::analysis::at_time(&straddling.samples, t, f).unwrap_or(f64::NAN)
    };
    let crosswind = |s: &Sample| s.yaw.as_ref().map_or(0.0, |y| y.crosswind_m_s);
    let downrange = |s: &Sample| s.wind_m_s;
    let d_cross = at(t_hi, crosswind) - at(t_lo, crosswind);
    let d_down = at(t_hi, downrange) - at(t_lo, downrange);
    // each flight above the layer: its own crossing of 9.5 km to its end
    fn above(r: &CaseResult, above_m: f64) -> &[Sample] {
        let t = time_at_altitude(&r.trajectory, above_m).unwrap_or(f64::MAX);
        window(&r.trajectory.samples, (t, f64::MAX))
    }
    let peaks = |r: &CaseResult| {
        let s = above(r, above_m);
        let pitch = crate::analysis::peak_by(s, |x| plane_moments(x).0);
        let yaw = crate::analysis::peak_by(s, |x| plane_moments(x).1);
        (pitch, yaw)
    };
    let direction_at = |r: &CaseResult, t: f64| {
        r.trajectory
            .samples
            .iter()
            .find(|s| s.time_s == t)
            .and_then(|s| s.yaw.as_ref())
            .map_or(f64::NAN, |y| y.resultant_direction_deg)
    };
    let (mag_pitch, _) = peaks(&results[0]);
    let (sp, sy) = peaks(&results[1]);
    let (dp, dy) = peaks(&results[2]);
    let s_ratio = sy.value.abs() / sp.value.abs().max(1e-9);
    let s_dir = direction_at(&results[1], sy.time_s);
    // the climb angle gamma of the straddling flight at its yaw peak, over +-0.05 s
    let gamma = {
        let w = window(&straddling.samples, (sy.time_s - 0.05, sy.time_s + 0.05));
        match (w.first(), w.last()) {
            (Some(a), Some(b)) if b.time_s > a.time_s => (b.altitude_m - a.altitude_m)
                .atan2(b.downrange_m - a.downrange_m)
                .to_degrees(),
            _ => f64::NAN,
        }
    };
    // the resultant's peak above the layer of the flight from downrange, and its direction
    let d_res = crate::analysis::peak_by(above(&results[2], above_m), |x| {
        x.yaw.as_ref().map_or(0.0, |y| y.resultant_moment_n_m)
    });
    let d_dir = direction_at(&results[2], d_res.time_s);
    let figures = vec![
        fig("time of the layer's crossing, bottom", t_lo, "s"),
        fig("time of the layer's crossing, top", t_hi, "s"),
        fig("time of 9.5 km, above the layer", t_above, "s"),
        fig(
            "straddling: crosswind change across the layer",
            d_cross,
            "m/s",
        ),
        fig(
            "straddling: downrange wind change across the layer",
            d_down,
            "m/s",
        ),
        fig(
            "straddling: peak pitch moment above the layer",
            sp.value,
            "N m",
        ),
        fig(
            "straddling: peak yaw moment above the layer",
            sy.value,
            "N m",
        ),
        fig("straddling: yaw / pitch above the layer", s_ratio, ""),
        fig(
            "straddling: resultant direction at the yaw peak",
            s_dir,
            "deg",
        ),
        fig("straddling: climb angle at the yaw peak", gamma, "deg"),
        fig(
            "from-downrange: peak pitch moment above the layer",
            dp.value,
            "N m",
        ),
        fig(
            "from-downrange: peak yaw moment above the layer",
            dy.value,
            "N m",
        ),
        fig(
            "from-downrange: peak resultant moment above the layer",
            d_res.value,
            "N m",
        ),
        fig(
            "from-downrange: resultant direction at its peak",
            d_dir,
            "deg",
        ),
        fig(
            "magnitude: peak moment above the layer",
            mag_pitch.value,
            "N m",
        ),
    ];
    let v = DIRECTIONAL_SHEAR_SPEED_M_S;
    let markdown = format!(
        "# A directional shear: the wind turns, the load turns with it\n\n\
         One wind, three flights. It blows at {v:.0} m/s at every altitude above 5 km, toward \
         the east below {lo:.0} m and toward the north above {hi:.0} m, turning between: its \
         **speed never changes**, only its direction. **magnitude**: the seed paper's \
         reduction, the speed as a tailwind in the pitch plane. **straddling**: both planes \
         (the vector wind), launched toward the north-east ({straddle_az:.0} deg), so that \
         the turn straddles the flight azimuth. **from-downrange**: both planes, launched \
         east ({downrange_az:.0} deg): the tailwind goes and a crosswind comes.\n\n\
         **What to look at**: the bending moment plot from {t_lo:.0} s, where the vehicle \
         enters the layer (pitch and yaw, the yaw lighter), the resultant and the sideslip \
         in the tabs, and the crosswind. The structure answers to the *change* of the wind \
         vector across the layer, not to the wind itself: a steady wind of any direction \
         the vehicle soon drifts with.\n\n\
         **Measured in this recording**: across the layer the straddling flight's crosswind \
         changes by {d_cross:+.1} m/s (sqrt(2) V) and its downrange wind by {d_down:+.1} m/s. \
         Above the layer (from 9.5 km, {t_above:.0} s) its yaw moment peaks at {:.0} N m and \
         its pitch moment at only {:.0} N m: **{s_ratio:.0} times** as much in yaw, the \
         resultant toward {s_dir:+.0} deg from the pitch plane. Flown from downrange the \
         change is V in each plane: pitch {:.0} N m, yaw {:.0} N m above the layer, the \
         resultant {:.0} N m toward {d_dir:+.0} deg, between the planes. The magnitude, \
         constant, sees no layer at all: {:.0} N m above it.\n\n\
         **The lesson**: a pitch-plane analysis of the wind speed misses a directional \
         shear entirely, and one along the flight azimuth sees only its downrange part; \
         which plane is loaded, and how much, depends on how the turn lies against the \
         flight azimuth. And the yaw plane feels a crosswind in full: a horizontal \
         crosswind is normal to the climbing body, a horizontal tailwind only by its part \
         sin(gamma) normal to a body climbing at gamma ({gamma:.0} deg at the yaw peak).",
        sy.value, sp.value, dp.value, dy.value, d_res.value, mag_pitch.value
    );
    Ok(DemoRun {
        demo,
        results,
        lesson: Lesson {
            title: "lvwind demo: directional-shear".into(),
            markdown,
            focus_s: Some((t_lo - 3.0, t_above + 15.0)),
        },
        figures,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn samples(f: impl Fn(f64) -> f64) -> Vec<Sample> {
        let t0 = crate::flight::fly(
            &crate::vehicle::Vehicle::default_booster(),
            None,
            &FlightOptions {
                time_limit_s: 0.05,
                ..FlightOptions::default()
            },
        )
        .unwrap()
        .samples[0]
            .clone();
        (0..2000)
            .map(|i| {
                let mut s = t0.clone();
                s.time_s = i as f64 * 0.01;
                s.bending_moment_n_m = f(s.time_s);
                s
            })
            .collect()
    }

    #[test]
    fn the_running_mean_measure_keeps_what_oscillates_and_drops_a_ramp() {
        // a sinusoid at the period: its amplitude; a ramp: nothing; both: the amplitude
        let p = 0.4;
        let sine = samples(|t| 3.0 * (2.0 * PI * t / p).sin());
        let ramp = samples(|t| 1000.0 * t);
        let both = samples(|t| 1000.0 * t + 3.0 * (2.0 * PI * t / p).sin());
        let m = |s: &[Sample]| {
            oscillation_about_running_mean(s, |x| x.bending_moment_n_m, p, (2.0, 18.0))
        };
        assert!((m(&sine) - 3.0).abs() < 0.01, "{}", m(&sine));
        assert!(m(&ramp) < 1e-6 * 1000.0, "{}", m(&ramp));
        assert!((m(&both) - 3.0).abs() < 0.01, "{}", m(&both));
    }
}
