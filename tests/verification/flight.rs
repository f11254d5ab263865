//! The verification cases of MODEL.md for the flight, each against an independent oracle:
//! the rocket equation, conservation of momentum and energy, the quasi-static limit,
//! convergence under a tighter tolerance, headwind/tailwind symmetry, stable calm flight.

use crate::common::{peak, trail};
use lvwind::flight::Gravity;
use lvwind::flight::{fly, FlightOptions};
use lvwind::numerics::Table;
use lvwind::units::G0;
use lvwind::vehicle::Vehicle;
use lvwind::wind::{components_from_direction, ProfileMetadata, WindProfile};

fn booster() -> Vehicle {
    Vehicle::default_booster()
}

#[test]
fn vacuum_vertical_flight_follows_the_rocket_equation() {
    let v = booster();
    let mut o = FlightOptions::default();
    o.model.vacuum = true;
    o.model.aerodynamics = false;
    o.model.control = false;
    o.model.gravity = Gravity::Constant;
    o.relative_tolerance = 1e-10;
    o.absolute_tolerance = 1e-10;
    let t = fly(&v, None, &o).unwrap();
    let last = t.samples.last().unwrap();
    let tb = v.burn_time_s;
    assert!((last.time_s - tb).abs() < 1e-9, "{} vs {}", last.time_s, tb);
    let m0 = v.mass_properties(0.0).mass_kg;
    let m1 = m0 - v.propulsion.mass_flow_kg_s * tb;
    let oracle = v.propulsion.vacuum_specific_impulse_s * G0 * (m0 / m1).ln() - G0 * tb;
    let rel = (last.velocity_m_s - oracle).abs() / oracle;
    assert!(
        rel < 1e-6,
        "burnout speed {} vs rocket equation {oracle}: {rel:e}",
        last.velocity_m_s
    );
}

// MODEL.md case 5 (forces off: momentum and energy conserved) is in tests/verification/oracles.rs,
// `force_free_vehicle_conserves_momentum_and_energy_oracle`, where the mutation run sees it.

fn ramp_profile(top_m: f64, top_speed: f64) -> WindProfile {
    let n = 200;
    let h: Vec<f64> = (0..=n).map(|i| top_m * i as f64 / n as f64).collect();
    let (e, no): (Vec<f64>, Vec<f64>) = h
        .iter()
        .map(|&z| components_from_direction(top_speed * z / top_m, 270.0))
        .unzip();
    WindProfile::from_components(
        ProfileMetadata {
            name: "ramp".into(),
            ..Default::default()
        },
        h,
        e,
        no,
    )
    .unwrap()
}

/// The static aeroelastic factor and the dynamic amplification of a flight through `p`
/// (the peaks of the flexible flight, its static-aeroelastic reference and its rigid
/// comparison at the load station), to 85 s. With `slosh` false the slosh masses are
/// frozen in the flexible flights (bending alone).
fn factors(v: &Vehicle, p: &WindProfile, slosh: bool) -> (f64, f64) {
    let mut o = FlightOptions::default();
    o.model.response = lvwind::flight::Response::dynamic(true, slosh);
    o.time_limit_s = 85.0;
    let (_, r) = lvwind::study::fly_decomposed(v, Some(p), &o).unwrap();
    let d = r.decomposition;
    (d.static_aeroelastic_factor, d.dynamic_amplification)
}

/// A wind growing linearly from `speed_bottom` at `bottom_m` to `speed_top` at `top_m`,
/// constant below and above, to 18 km.
fn ramp_between(bottom_m: f64, top_m: f64, speed_bottom: f64, speed_top: f64) -> WindProfile {
    let mut h = vec![0.0, bottom_m];
    let n = 200;
    for i in 1..=n {
        h.push(bottom_m + (top_m - bottom_m) * i as f64 / n as f64);
    }
    if top_m < 18_000.0 {
        h.push(18_000.0);
    }
    let (e, no): (Vec<f64>, Vec<f64>) = h
        .iter()
        .map(|&z| {
            let w = ((z - bottom_m) / (top_m - bottom_m)).clamp(0.0, 1.0);
            components_from_direction(speed_bottom + w * (speed_top - speed_bottom), 270.0)
        })
        .unzip();
    WindProfile::from_components(
        ProfileMetadata {
            name: "ramp".into(),
            ..Default::default()
        },
        h,
        e,
        no,
    )
    .unwrap()
}

/// The booster with its bending stiffness multiplied by `k` (and re-prepared).
fn stiffened(k: f64) -> Vehicle {
    let mut v = booster();
    let ei = &v.bending_stiffness;
    v.bending_stiffness =
        Table::new(ei.xs().to_vec(), ei.ys().iter().map(|y| y * k).collect()).unwrap();
    v.prepare("booster, stiffened").unwrap();
    v
}

#[test]
fn quasi_static_limit_flexible_equals_static_elastic() {
    // The same 36 m/s of wind change at two time scales: grown over 18 km (0.002 1/s, some
    // 50 s of flight) and over 30 m at 9 km (about 0.1 s, a fraction of the first mode's
    // 0.45 s period). The slow one excites no dynamics: the flexible flight's peak equals
    // its static-aeroelastic reference's within 1 %, while the static factor keeps the
    // bent vehicle's extra load (about 1.10). The fast one rings the first mode: a clearly
    // larger dynamic amplification, so this comparison can fail.
    let v = booster();
    let slow = ramp_profile(18_000.0, 36.0);
    let fast = ramp_between(9_000.0, 9_030.0, 0.0, 36.0);
    let (saf, da) = factors(&v, &slow, true);
    let (saf_fast, da_fast) = factors(&v, &fast, true);
    eprintln!(
        "slow ramp: static factor {saf:.4}, dynamic amplification {da:.4}; \
         fast ramp: {saf_fast:.4}, {da_fast:.4}"
    );
    assert!(
        (da - 1.0).abs() < 0.01,
        "slowly varying wind: dynamic amplification {da}"
    );
    assert!(
        (1.05..1.15).contains(&saf),
        "slowly varying wind: static aeroelastic factor {saf}, not near 1.10"
    );
    assert!(
        da_fast - 1.0 > 0.03 && da_fast - 1.0 > 3.0 * (da - 1.0).abs(),
        "a 36 m/s change over 30 m: dynamic amplification {da_fast} (slow {da})"
    );
    // The static offset is a static deflection, proportional to the compliance: for the
    // bending alone (slosh frozen) it falls as 1/EI when the structure is stiffened, and a
    // vehicle ten times stiffer is within MODEL.md's 2 % of rigid.
    let offset = |v: &Vehicle| factors(v, &slow, false).0 - 1.0;
    let (e1, e4, e10) = (
        offset(&v),
        offset(&stiffened(4.0)),
        offset(&stiffened(10.0)),
    );
    eprintln!("bending-only static offset: {e1:.5} (EI), {e4:.5} (4 EI), {e10:.5} (10 EI)");
    assert!(e1 > 0.0, "the elastic offset {e1} should add load");
    for (k, e) in [(4.0, e4), (10.0, e10)] {
        let scale = e1 / e;
        assert!(
            (scale / k - 1.0).abs() < 0.15,
            "stiffness x{k}: the offset fell by {scale:.2}, not by about {k}"
        );
    }
    assert!(e10.abs() < 0.02, "ten times stiffer: static offset {e10}");
}

#[test]
fn tighter_tolerance_changes_the_peak_bending_moment_by_less_than_0_1_percent() {
    let v = booster();
    let p = trail("trail-c.csv");
    let mut o = FlightOptions::default();
    let a = peak(&fly(&v, Some(&p), &o).unwrap(), |s| s.bending_moment_n_m);
    o.relative_tolerance /= 10.0;
    o.absolute_tolerance /= 10.0;
    let b = peak(&fly(&v, Some(&p), &o).unwrap(), |s| s.bending_moment_n_m);
    assert!((a / b - 1.0).abs() < 1e-3, "{a} vs {b}");
}

#[test]
fn calm_flight_is_stable_to_burnout() {
    let v = booster();
    let t = fly(&v, None, &FlightOptions::default()).unwrap();
    assert_eq!(t.stop, lvwind::flight::StopReason::Burnout);
    let late: Vec<_> = t
        .samples
        .iter()
        .filter(|s| s.time_s > 0.8 * v.burn_time_s)
        .collect();
    // the autopilot's command, not the clamped angle, shows whether the limit was needed
    let command = peak(&t, |s| s.gimbal_command_rad).abs();
    eprintln!(
        "calm flight: peak gimbal command {:.3} deg of the {:.1} deg limit",
        command.to_degrees(),
        v.control.max_gimbal_rad.to_degrees()
    );
    assert!(
        command < 0.5 * v.control.max_gimbal_rad,
        "calm flight commands {command} rad, more than half the limit"
    );
    for s in &t.samples {
        for q in s.modal_m {
            assert!(q.abs() < 0.05, "modal coordinate {q} at {}", s.time_s);
        }
        for xi in s.slosh_m {
            assert!(xi.abs() < 0.3, "slosh {xi} at {}", s.time_s);
        }
    }
    // no growth at the end of the burn
    let q_late = late.iter().map(|s| s.modal_m[0].abs()).fold(0.0, f64::max);
    assert!(q_late < 0.01, "{q_late}");
}

#[test]
fn force_summation_agrees_with_the_mode_displacement_sum() {
    // Two routes to the bending moment at the station: the moment of the forces ahead of it,
    // and EI times the curvature of the modal deflection. Their modal content agrees to
    // 1 % (tests/verification/oracles.rs, loads_and_modes_carry_the_same_modal_forces); point by point
    // three modes represent the shape only roughly: measured 9.6 % of the peak for trail E
    // (bound: the 12 % of MODE_DISPLACEMENT_AGREEMENT, which the printed summary judges by).
    let v = booster();
    let t = fly(&v, Some(&trail("trail-e.csv")), &FlightOptions::default()).unwrap();
    let pk = peak(&t, |s| s.bending_moment_n_m).abs();
    let worst = t
        .samples
        .iter()
        .map(|s| (s.bending_moment_n_m - s.bending_moment_modal_n_m).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "force summation vs mode sum: {:.2} % of the peak",
        100.0 * worst / pk
    );
    assert!(
        worst < lvwind::analysis::MODE_DISPLACEMENT_AGREEMENT * pk,
        "force summation and mode sum differ by {:.2} % of the peak",
        100.0 * worst / pk
    );
    for s in &t.samples {
        // nothing is forward of the nose tip
        assert!(s.bending_moment_distribution_n_m.last().unwrap().abs() < 1e-6 * pk);
    }
}

#[test]
fn the_angle_of_attack_peaks_leave_out_the_vehicle_at_rest_in_the_pad_wind() {
    // 6 m/s at the pad: at rest the wind is an angle of attack of -90 deg exactly (u_a = -W
    // cos 90 deg = 0, v_a = W), on a dynamic pressure of 22 Pa. The reported peaks of
    // alpha_t and q alpha_t are those of aerodynamic flight: the largest over the samples
    // where the vehicle's own dynamic pressure rho V^2 / 2 (rho of the 1976 standard
    // atmosphere at the sample's altitude, V its speed over the ground) is at least 1 kPa.
    let v = booster();
    let p = ramp_between(1.0, 12_000.0, 6.0, 60.0);
    let f = fly(&v, Some(&p), &FlightOptions::default()).unwrap();
    let first = &f.samples[0];
    assert!((first.alpha_total_rad + std::f64::consts::FRAC_PI_2).abs() < 1e-9);
    let flying = |s: &lvwind::flight::Sample| {
        let rho = lvwind::environment::atmosphere::state(s.altitude_m)
            .unwrap()
            .density_kg_m3;
        0.5 * rho * s.velocity_m_s * s.velocity_m_s >= 1_000.0
    };
    let expect = |g: &dyn Fn(&lvwind::flight::Sample) -> f64| {
        f.samples
            .iter()
            .filter(|s| flying(s))
            .map(|s| g(s).abs())
            .fold(0.0, f64::max)
    };
    let s = lvwind::analysis::summarize(&f, None, None);
    let alpha = s.peak_alpha_total_rad;
    assert!(alpha.time_s > 1.0, "at {} s", alpha.time_s);
    assert!(alpha.value.abs() < 30f64.to_radians());
    assert_eq!(alpha.value.abs(), expect(&|s| s.alpha_total_rad));
    assert_eq!(
        s.peak_q_alpha_pa_rad.value.abs(),
        expect(&|s| s.dynamic_pressure_pa * s.alpha_total_rad)
    );
}
