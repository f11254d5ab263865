//! The shear layers met by a flight and the response to each, as `lvwind run` prints them.

use crate::analysis::LayerInspection;

/// The inspection as a text table (at most 120 columns), lengths in SI or the paper's US
/// units, every number in one format (thousands grouped).
pub fn format_inspection(i: &LayerInspection, units: crate::units::UnitSystem) -> String {
    use crate::units::Quantity;
    use std::fmt::Write as _;
    let mut o = String::new();
    let lu = units.label(Quantity::Length);
    let mu = units.label(Quantity::Moment);
    let pu = units.label(Quantity::Pressure);
    let l = |x: f64| units.from_si(Quantity::Length, x);
    let du = units.label(Quantity::Displacement);
    let d = |x: f64| units.from_si(Quantity::Displacement, x);
    // an inch is 25.4 mm: one more decimal in inches
    let extra = usize::from(units == crate::units::UnitSystem::Us);
    let _ = writeln!(
        o,
        "  shear layers (window: the layer +-{:.1} s, overlaps cut at their middle; increment: {}):",
        i.options.pad_s, i.increment_column
    );
    let _ = writeln!(
        o,
        "    {:>15} {:>8} {:>8} {:>8} {:>7} {:>6} {:>17} {:>8} {:>9} {:>7} {:>11}",
        format!("layer, {lu}"),
        format!("dh, {lu}"),
        "shear,1/s",
        "cross, s",
        format!("q, {pu}"),
        "Mach",
        format!("increment, {mu}"),
        format!("|q1|, {du}"),
        format!("ring, {du}"),
        "f, Hz",
        format!("|xi|, {du}")
    );
    for r in &i.layers {
        let ly = &r.layer;
        let opt = |x: Option<f64>, f: &dyn Fn(f64) -> String| x.map_or("-".to_string(), f);
        let _ = writeln!(
            o,
            "    {:>15} {:>8.0} {:>9.4} {:>8} {:>7} {:>6} {:>17} {:>8} {:>9} {:>7} {:>11}",
            format!("{:.0}-{:.0}", l(ly.bottom_m), l(ly.top_m)),
            l(ly.thickness_m),
            ly.shear_per_s,
            opt(r.crossing_time_s, &|t| format!("{t:.1}")),
            opt(r.dynamic_pressure_pa, &|q| crate::units::grouped(
                units.from_si(Quantity::Pressure, q),
                0
            )),
            opt(r.mach, &|m| format!("{m:.2}")),
            opt(r.peak_increment_n_m, &|m| crate::units::grouped(
                units.from_si(Quantity::Moment, m),
                0
            )),
            opt(r.first_mode_peak_m, &|q| format!("{:.2}", d(q))),
            opt(r.first_mode_oscillation_m, &|q| format!(
                "{:.*}",
                3 + extra,
                d(q)
            )),
            opt(r.dominant_frequency_hz, &|f| format!("{f:.2}")),
            if r.crossing_time_s.is_some() && !r.slosh_peak_m.is_empty() {
                r.slosh_peak_m
                    .iter()
                    .map(|x| format!("{:.*}", 1 + extra, d(*x)))
                    .collect::<Vec<_>>()
                    .join("/")
            } else {
                "-".into()
            }
        );
    }
    o
}
