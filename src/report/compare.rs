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
