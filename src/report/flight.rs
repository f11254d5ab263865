//! The flight summary of `lvwind run`.

use crate::units::{Quantity, UnitSystem};
use std::fmt::Write as _;

use crate::units::grouped;

/// Writes the line of the peak angle `name` (rad, written in degrees) with its time.
fn write_peak_angle(o: &mut String, name: &str, peak: &crate::analysis::Peak) {
    let _ = writeln!(
        o,
        "  {name}: {:+.2} deg at {:.1} s",
        peak.value.to_degrees(),
        peak.time_s
    );
}

/// The parts of the load at the peak `p`, "rigid M (f %) + static aeroelastic ... + slosh
/// M (f %)", moments written by `mo`.
fn peak_parts(p: &crate::analysis::PeakParts, mo: impl Fn(f64) -> String) -> String {
    format!(
        "rigid {} ({:.1} %) + static aeroelastic {} ({:+.1} %) + dynamic (modal) {} ({:+.1} %) + slosh {} ({:+.1} %)",
        mo(p.parts.rigid_n_m),
        100.0 * p.rigid_fraction,
        mo(p.parts.static_aeroelastic_increment_n_m),
        100.0 * p.static_aeroelastic_fraction,
        mo(p.parts.dynamic_modal_increment_n_m),
        100.0 * p.dynamic_modal_fraction,
        mo(p.parts.slosh_n_m),
        100.0 * p.slosh_fraction
    )
}

/// The flight summary as text.
pub fn format_summary(s: &crate::analysis::FlightSummary, units: UnitSystem) -> String {
    let mut o = String::new();
    let l = |x: f64| grouped(units.from_si(Quantity::Length, x), 0);
    let lu = units.label(Quantity::Length);
    let mo = |x: f64| grouped(units.from_si(Quantity::Moment, x), 0);
    let mu = units.label(Quantity::Moment);
    let pu = units.label(Quantity::Pressure);
    let _ = writeln!(
        o,
        "{} through {}",
        s.vehicle,
        s.profile.as_deref().unwrap_or("calm air")
    );
    if !s.gust_penetration {
        let _ = writeln!(
            o,
            "  no gust penetration: the wind at the CG's altitude along the whole body"
        );
    }
    let _ = writeln!(
        o,
        "  ended: {} at {:.2} s, {} {lu}",
        s.stop,
        s.final_time_s,
        l(s.final_altitude_m)
    );
    if let Some(a) = s.altitude_at_15_s_m {
        let _ = writeln!(o, "  altitude at 15 s: {} {lu}", l(a));
    }
    if let Some(t) = s.mach_one_time_s {
        let _ = writeln!(o, "  Mach 1 at {t:.1} s");
    }
    let q = s.peak_dynamic_pressure_pa;
    let _ = writeln!(
        o,
        "  peak dynamic pressure: {} {pu} at {:.1} s, {} {lu}",
        grouped(units.from_si(Quantity::Pressure, q.value), 0),
        q.time_s,
        l(q.altitude_m)
    );
    if let Some(a) = s.altitude_at_85_s_m {
        let _ = writeln!(o, "  altitude at 85 s: {} {lu}", l(a));
    }
    write_peak_angle(
        &mut o,
        "peak total angle of attack",
        &s.peak_alpha_total_rad,
    );
    let qa = s.peak_q_alpha_pa_rad;
    let _ = writeln!(
        o,
        "  peak q-alpha: {} {pu} deg at {:.1} s",
        signed_grouped(units.from_si(Quantity::Pressure, qa.value).to_degrees()),
        qa.time_s
    );
    write_peak_angle(&mut o, "peak gimbal angle", &s.peak_gimbal_rad);
    if let Some(m) = &s.structural_margins {
        o.push_str(&super::format_margin_line(m, units));
    }
    let b = s.peak_bending_moment_n_m;
    let _ = writeln!(
        o,
        "  peak bending moment at {} {lu}: {} {mu} at {:.1} s, {} {lu}",
        l(s.load_station_m),
        mo(b.value),
        b.time_s,
        l(b.altitude_m)
    );
    let f = s.mode_displacement_difference_fraction;
    let bound = crate::analysis::MODE_DISPLACEMENT_AGREEMENT;
    let _ = writeln!(
        o,
        "  mode-displacement check: largest difference {:.1} % of the peak, {} the {:.0} % the modes' truncation explains{}",
        100.0 * f,
        if f <= bound { "within" } else { "beyond" },
        100.0 * bound,
        if f <= bound {
            ""
        } else {
            ": the modes miss load, look at the moment along the body"
        }
    );
    let _ = writeln!(
        o,
        "  envelope peak: {} {mu} at station {} {lu}",
        mo(s.envelope_peak_n_m.0),
        l(s.envelope_peak_n_m.1)
    );
    if let (Some(r), Some(amp)) = (
        s.rigid_peak_bending_moment_n_m,
        s.elastic_increment_fraction,
    ) {
        let _ = writeln!(
            o,
            "  rigid vehicle: {} {mu} at {:.1} s; flexible/rigid {:+.1} % (static and dynamic)",
            mo(r.value),
            r.time_s,
            100.0 * amp
        );
    }
    if let Some(d) = &s.decomposition {
        let p = &d.peak;
        let _ = writeln!(
            o,
            "  static-aeroelastic reference: {} {mu} at {:.1} s; static aeroelastic factor {:.4}, dynamic amplification {:.4}",
            mo(d.peak_static_elastic_n_m.value),
            d.peak_static_elastic_n_m.time_s,
            d.static_aeroelastic_factor,
            d.dynamic_amplification
        );
        let _ = writeln!(
            o,
            "  the peak at {:.1} s: {} {mu}",
            p.parts.time_s,
            peak_parts(p, mo)
        );
        let basis = match d.increment_basis {
            crate::analysis::IncrementBasis::OneTrajectory => "on the flight's own trajectory",
            crate::analysis::IncrementBasis::TwoFlights => "against the reference flight",
        };
        let _ = writeln!(
            o,
            "  dynamic increment (flexible - static-elastic, {basis}): peak {} {mu} at {:.1} s ({:.1} % of the peak); two flights: {} {mu} at {:.1} s",
            mo(d.peak_dynamic_increment_n_m.value),
            d.peak_dynamic_increment_n_m.time_s,
            100.0 * d.peak_dynamic_increment_fraction,
            mo(d.peak_dynamic_increment_two_flight_n_m.value),
            d.peak_dynamic_increment_two_flight_n_m.time_s,
        );
        let bands: Vec<String> = d
            .bands
            .iter()
            .map(|b| {
                format!(
                    "{} {} ({:.1} %) at {:.1} s",
                    b.name,
                    mo(b.peak_n_m.value),
                    100.0 * b.peak_fraction,
                    b.peak_n_m.time_s
                )
            })
            .collect();
        let _ = writeln!(o, "  its bands (peak {mu}): {}", bands.join("; "));
    }
    if let Some(tp) = &s.two_plane {
        let y = tp.peak_yaw_bending_moment_n_m;
        let r = tp.peak_resultant_moment_n_m;
        let e = tp.resultant_envelope_peak;
        let _ = writeln!(
            o,
            "  both planes (the vector wind; the lines above are the pitch plane's):"
        );
        let _ = writeln!(
            o,
            "    peak yaw bending moment at {} {lu}: {} {mu} at {:.1} s; resultant {} {mu} at {:.1} s, toward {:+.1} deg from pitch",
            l(s.load_station_m),
            mo(y.value),
            y.time_s,
            mo(r.value),
            r.time_s,
            tp.peak_resultant_direction_deg
        );
        let _ = writeln!(
            o,
            "    resultant envelope peak: {} {mu} at station {} {lu}, {:.1} s, toward {:+.1} deg",
            mo(e.moment_n_m),
            l(e.station_m),
            e.time_s,
            e.direction_deg
        );
        let qa = tp.peak_q_alpha_total_pa_rad;
        let _ = writeln!(
            o,
            "    peak sideslip {:+.2} deg at {:.1} s; peak total angle of attack {:.2} deg at {:.1} s; peak q-alpha on the total {} {pu} deg at {:.1} s",
            tp.peak_sideslip_rad.value.to_degrees(),
            tp.peak_sideslip_rad.time_s,
            tp.peak_total_angle_of_attack_rad.value.to_degrees(),
            tp.peak_total_angle_of_attack_rad.time_s,
            grouped(units.from_si(Quantity::Pressure, qa.value).to_degrees(), 0),
            qa.time_s
        );
        if let Some(d) = &tp.yaw_decomposition {
            let p = &d.peak;
            let _ = writeln!(
                o,
                "    yaw plane's peak at {:.1} s: {} {mu}; dynamic increment peak {} {mu} at {:.1} s ({:.1} % of the peak)",
                p.parts.time_s,
                peak_parts(p, mo),
                mo(d.peak_dynamic_increment_n_m.value),
                d.peak_dynamic_increment_n_m.time_s,
                100.0 * d.peak_dynamic_increment_fraction
            );
        }
        let _ = writeln!(
            o,
            "    peak yaw gimbal angle {:+.2} deg at {:.1} s; peak crossrange drift {} {lu}",
            tp.peak_yaw_gimbal_rad.value.to_degrees(),
            tp.peak_yaw_gimbal_rad.time_s,
            l(tp.peak_crossrange_m.value)
        );
    }
    if !s.peak_modal_m.is_empty() {
        let _ = writeln!(
            o,
            "  peak modal deflections (nose, {lu}): {}",
            s.peak_modal_m
                .iter()
                .map(|x| format!("{:.4}", units.from_si(Quantity::Length, *x)))
                .collect::<Vec<_>>()
                .join(", ")
        );
        let _ = writeln!(
            o,
            "  peak slosh displacements ({lu}): {}",
            s.peak_slosh_m
                .iter()
                .map(|x| format!("{:.4}", units.from_si(Quantity::Length, *x)))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let _ = writeln!(
        o,
        "  integration: {} steps, {} evaluations",
        s.integration_steps, s.derivative_evaluations
    );
    o
}

/// `x` rounded, thousands grouped, with its sign (+ for positive).
fn signed_grouped(x: f64) -> String {
    let g = grouped(x, 0);
    if g.starts_with('-') || g == "0" {
        g
    } else {
        format!("+{g}")
    }
}
