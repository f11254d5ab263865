//! The seed paper's Table I beside lvwind's values, as `lvwind table` prints it.

use std::fmt::Write as _;

use crate::study::TableRow;

/// The table as text, in the paper's units.
pub fn format_table(rows: &[TableRow]) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "Table I: maximum wind shear and bending moment at 0.3 L forward of the gimbal (paper | lvwind)");
    let _ = writeln!(
        o,
        "(flown as the paper did: the wind at the CG's altitude along the whole body, no gust penetration)"
    );
    let _ = writeln!(
        o,
        "{:<6} {:>13} {:>23} {:>15} {:>25} {:>10} {:>8} {:>12}",
        "trail",
        "time, s",
        "altitude range, kft",
        "shear, 1/s",
        "bending moment, ft-lb",
        "ratio",
        "flex/rig",
        "other sign"
    );
    for r in rows {
        let _ = writeln!(
            o,
            "{:<6} {:>5.0} | {:>5.1} {:>9} | {:>9} {:>6.3} | {:>6.4} {:>11.2e} | {:>11.2e} {:>10.2} {:>7.1}% {:>12.2e}",
            r.trail,
            r.paper_time_s,
            r.time_s,
            format!("{:.0}-{:.0}", r.paper_layer_ft.0 / 1000.0, r.paper_layer_ft.1 / 1000.0),
            format!("{:.1}-{:.1}", r.layer_ft.0 / 1000.0, r.layer_ft.1 / 1000.0),
            r.paper_shear_per_s,
            r.shear_per_s,
            r.paper_bending_moment_ft_lb,
            r.bending_moment_ft_lb,
            r.bending_moment_ft_lb / r.paper_bending_moment_ft_lb,
            100.0 * r.elastic_increment_fraction,
            r.opposite_bending_moment_ft_lb
        );
    }
    let _ = writeln!(
        o,
        "\nWhere the load comes from (flexible/rigid = static aeroelastic factor x dynamic amplification)"
    );
    let _ = writeln!(
        o,
        "{:<6} {:>13} {:>13} {:>13} {:>15} {:>14}   paper",
        "trail", "flex/rigid", "static fact.", "dyn. amplif.", "dyn. at peak", "dyn. local"
    );
    for r in rows {
        let _ = writeln!(
            o,
            "{:<6} {:>13.4} {:>13.4} {:>13.4} {:>14.1}% {:>14}   {}",
            r.trail,
            1.0 + r.elastic_increment_fraction,
            r.static_aeroelastic_factor,
            r.dynamic_amplification_factor,
            100.0 * r.dynamic_fraction_at_peak,
            r.local_dynamic_amplification
                .map_or("-".into(), |x| format!("{x:.4}")),
            r.paper_elastic_figure
        );
    }
    o
}
