//! The cases of a comparison side by side, as `lvwind compare` prints them.

use crate::study::CaseRow;

/// The comparison table as text, in SI or the paper's units (the warnings: [`format_case_warnings`]).
pub fn format_case_rows(rows: &[CaseRow], units: crate::units::UnitSystem) -> String {
    use crate::units::Quantity;
    let ml = units.label(Quantity::Moment);
    let du = units.label(Quantity::Displacement);
    let d = |x: f64| units.from_si(Quantity::Displacement, x);
    let mut out = String::from(
        "peaks over each whole flight: the bending moment at the load station (and its time), |q1| at the\n  nose, the largest |xi| of the slosh masses, the gimbal angle and the total angle of attack (deg)\n",
    );
    out += &format!(
        "{:<14} {:<22} {:>11} {:>5} {:>8} {:>8} {:>7} {:>7}  ended\n",
        "case",
        "response",
        format!("peak M, {ml}"),
        "at, s",
        format!("|q1|, {du}"),
        format!("|xi|, {du}"),
        "gimbal",
        "alpha"
    );
    for r in rows {
        out.push_str(&format!(
            "{:<14} {:<22} {:>11} {:>5.1} {:>8.2} {:>8.1} {:>7.2} {:>7.2}  {} at {:.1} s\n",
            r.label,
            r.response,
            crate::units::grouped(
                units.from_si(Quantity::Moment, r.peak_bending_moment_n_m.0),
                0
            ),
            r.peak_bending_moment_n_m.1,
            d(r.peak_first_mode_m),
            d(r.peak_slosh_m),
            r.peak_gimbal_rad.to_degrees(),
            r.peak_alpha_total_rad.to_degrees(),
            r.stop,
            r.final_time_s
        ));
    }
    out += &format_two_plane_rows(rows, units);
    out
}

/// The block of the cases flown in both planes (the vector wind), printed under the
/// comparison table (empty when no case is): for each, the peak yaw-plane moment M_yaw and
/// the peak resultant |(M_pitch, M_yaw)| at the load station beside the table's pitch-plane
/// peak, with their times, the resultant's direction atan2(M_yaw, M_pitch), the peak of the
/// resultant along the body and its station, the peak sideslip and total angle of attack of
/// both planes.
pub fn format_two_plane_rows(rows: &[CaseRow], units: crate::units::UnitSystem) -> String {
    use crate::units::{grouped, Quantity};
    let two: Vec<(&CaseRow, &crate::study::CaseTwoPlane)> = rows
        .iter()
        .filter_map(|r| r.two_plane.as_ref().map(|t| (r, t)))
        .collect();
    if two.is_empty() {
        return String::new();
    }
    let ml = units.label(Quantity::Moment);
    let ll = units.label(Quantity::Length);
    let m = |x: f64| grouped(units.from_si(Quantity::Moment, x), 0);
    let mut out = format!(
        "both planes (the vector wind; for these cases the table above is the pitch plane's): the peak\n  \
         pitch and yaw moments at the load station and their resultant |M| ({ml}; and times), its direction\n  \
         from the pitch plane (deg), the peak |M| along the body and its station ({ll}), the peak sideslip\n  \
         and the total angle of attack of both planes (deg)\n",
    );
    out += &format!(
        "{:<14} {:>11} {:>11} {:>5} {:>11} {:>5} {:>6} {:>11} {:>6} {:>6} {:>7}\n",
        "case",
        "M pitch",
        "M yaw",
        "at, s",
        "|M|",
        "at, s",
        "dir",
        "|M| body",
        "at",
        "beta",
        "alpha_T"
    );
    for (r, t) in two {
        let p = &t.peaks;
        out += &format!(
            "{:<14} {:>11} {:>11} {:>5.1} {:>11} {:>5.1} {:>+6.1} {:>11} {:>6.1} {:>+6.2} {:>7.2}\n",
            r.label,
            m(r.peak_bending_moment_n_m.0),
            m(p.peak_yaw_bending_moment_n_m),
            p.peak_yaw_bending_moment_time_s,
            m(p.peak_resultant_moment_n_m),
            p.peak_resultant_moment_time_s,
            p.peak_resultant_direction_deg,
            m(p.resultant_envelope_peak_n_m),
            units.from_si(Quantity::Length, p.resultant_envelope_station_m),
            p.peak_sideslip_rad.to_degrees(),
            p.peak_alpha_total_both_planes_rad.to_degrees()
        );
    }
    out
}

/// The warnings of the cases of a comparison, a line each (`lvwind compare` and the demos
/// print them on stderr, after the table).
pub fn format_case_warnings(rows: &[CaseRow]) -> String {
    let mut out = String::new();
    for r in rows {
        for w in &r.warnings {
            out.push_str(&format!(
                "  WARNING ({}), case {}: {}\n",
                if w.untrusted { "untrusted" } else { "warning" },
                r.label,
                w.message
            ));
        }
    }
    out
}
