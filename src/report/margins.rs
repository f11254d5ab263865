//! The margins of safety and the launch verdict as text, and allowables as a vehicle file's
//! `[allowables]` section.

use crate::analysis::{FlightMargins, Indicator, MarginPoint};
use crate::study::{Persistence, Verdict};
use crate::units::{grouped, Quantity, UnitSystem};
use crate::vehicle::Allowables;
use std::fmt::Write as _;

/// The value of a load of indicator `i` in `units`, with its unit.
fn load_text(i: Indicator, v: f64, units: UnitSystem) -> (String, String) {
    match i {
        Indicator::CompressionLineLoad | Indicator::TensionLineLoad => (
            grouped(units.from_si(Quantity::LineLoad, v), 0),
            units.label(Quantity::LineLoad).to_string(),
        ),
        Indicator::BendingMoment => (
            grouped(units.from_si(Quantity::Moment, v), 0),
            units.label(Quantity::Moment).to_string(),
        ),
        Indicator::QAlpha => (
            grouped(units.from_si(Quantity::Pressure, v).to_degrees(), 0),
            format!("{} deg", units.label(Quantity::Pressure)),
        ),
    }
}

/// "+0.123" (a margin of safety, three decimals, signed).
pub fn margin_text(ms: f64) -> String {
    format!("{ms:+.3}")
}

/// Where and when a margin is, in words: "compression line load at 11.7 m, 64.2 s, 9,812 m".
pub fn margin_place(p: &MarginPoint, units: UnitSystem) -> String {
    let l = |x: f64| grouped(units.from_si(Quantity::Length, x), 0);
    let lu = units.label(Quantity::Length);
    let at = match p.station_m {
        Some(s) => format!(" at {:.1} {lu}", units.from_si(Quantity::Length, s)),
        None => String::new(),
    };
    format!(
        "{}{at}, {:.1} s, {} {lu} altitude",
        p.indicator.words(),
        p.time_s,
        l(p.altitude_m)
    )
}

/// The one-line summary of a flight's smallest margin (for the flight summary).
pub fn format_margin_line(m: &FlightMargins, units: UnitSystem) -> String {
    match &m.minimum {
        Some(p) => format!(
            "  smallest margin of safety: {} ({}; factor of safety {})\n",
            margin_text(p.margin_of_safety),
            margin_place(p, units),
            m.factor_of_safety
        ),
        None => "  smallest margin of safety: none (no judged load is positive)\n".into(),
    }
}

/// The margin table: the smallest margin of each indicator, then of each section.
pub fn format_margins(m: &FlightMargins, units: UnitSystem) -> String {
    let mut o = String::new();
    let lu = units.label(Quantity::Length);
    let _ = writeln!(
        o,
        "margins of safety, MS = allowable / ({} x load) - 1{}:",
        m.factor_of_safety,
        if m.increment.is_some() {
            ", the load with its increment"
        } else {
            ""
        }
    );
    let _ = writeln!(
        o,
        "  {:<22} {:>7} {:>8} {:>7} {:>9} {:>14} {:>14} {:>14}  unit",
        "indicator",
        "MS",
        format!("at, {lu}"),
        "time, s",
        format!("alt., {lu}"),
        "load",
        "increment",
        "allowable"
    );
    let row = |o: &mut String, name: &str, p: &MarginPoint| {
        let (load, unit) = load_text(p.indicator, p.load, units);
        let (inc, _) = load_text(p.indicator, p.increment, units);
        let (allow, _) = load_text(p.indicator, p.allowable, units);
        let at = p.station_m.map_or("-".to_string(), |s| {
            format!("{:.1}", units.from_si(Quantity::Length, s))
        });
        let _ = writeln!(
            o,
            "  {name:<22} {:>7} {at:>8} {:>7.1} {:>9} {load:>14} {inc:>14} {allow:>14}  {unit}",
            margin_text(p.margin_of_safety),
            p.time_s,
            grouped(units.from_si(Quantity::Length, p.altitude_m), 0),
        );
    };
    for p in &m.by_indicator {
        row(&mut o, p.indicator.words(), p);
    }
    let _ = writeln!(
        o,
        "  by section (the smallest margin of any indicator in it):"
    );
    for s in &m.by_section {
        let name = format!(
            "{:.2} to {:.2} {lu}",
            units.from_si(Quantity::Length, s.from_m),
            units.from_si(Quantity::Length, s.to_m)
        );
        match &s.minimum {
            Some(p) => {
                let mut line = String::new();
                row(&mut line, &name, p);
                // the indicator's name after the unit
                let _ = writeln!(o, "{} ({})", line.trim_end(), p.indicator.words());
            }
            None => {
                let _ = writeln!(o, "  {name:<22} no judged load is positive");
            }
        }
    }
    o
}

/// The verdict: GO or NO-GO with the limiting indicator, the increment, the margin table.
pub fn format_verdict(v: &Verdict, units: UnitSystem) -> String {
    let mut o = String::new();
    let word = if v.go { "GO" } else { "NO-GO" };
    let _ = writeln!(
        o,
        "verdict: {word}: smallest margin of safety {} ({})",
        margin_text(v.limiting.margin_of_safety),
        margin_place(&v.limiting, units)
    );
    match &v.persistence {
        Persistence::Measured {
            earlier,
            hours_before,
        } => {
            let h = hours_before.map_or(String::new(), |h| format!(", released {h:.1} h before"));
            let _ = writeln!(
                o,
                "  persistence: the load change from {earlier}{h} added to each load, at each station"
            );
        }
        Persistence::Statistical { fraction } => {
            let _ = writeln!(
                o,
                "  persistence: {:.0} % of each station's largest bending moment added to its loads (statistical; --earlier FILE uses the change from an earlier sounding instead)",
                100.0 * fraction
            );
        }
    }
    if let Some(w) = &v.without_increment {
        let _ = writeln!(
            o,
            "  without the increment: {} ({})",
            margin_text(w.margin_of_safety),
            margin_place(w, units)
        );
    }
    o.push_str(&format_margins(&v.margins, units));
    o
}

/// `a` as the `[allowables]` section of a vehicle file, after the comment lines `comment`;
/// the loads rounded up to the unit (a designed allowable keeps at least its design margin).
pub fn format_allowables_toml(a: &Allowables, comment: &[String]) -> String {
    let mut o = String::new();
    for c in comment {
        let _ = writeln!(o, "# {c}");
    }
    let list = |v: &[f64], digits: usize| {
        v.iter()
            .map(|x| format!("{x:.digits$}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(o, "[allowables]");
    let _ = writeln!(o, "factor_of_safety = {}", a.factor_of_safety);
    let _ = writeln!(o, "section_station_m = [{}]", list(&a.section_station_m, 3));
    let fields = [
        ("compression_line_load_n_m", &a.compression_line_load_n_m),
        ("tension_line_load_n_m", &a.tension_line_load_n_m),
        ("bending_moment_n_m", &a.bending_moment_n_m),
    ];
    for (k, v) in fields {
        if let Some(v) = v {
            // rounded up: the design flight keeps at least its design margin
            let up: Vec<f64> = v.iter().map(|x| x.ceil()).collect();
            let _ = writeln!(o, "{k} = [{}]", list(&up, 0));
        }
    }
    if let Some(q) = a.q_alpha_pa_rad {
        let _ = writeln!(o, "q_alpha_pa_rad = {:.0}", q.ceil());
    }
    o
}
