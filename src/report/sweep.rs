//! The printed report of a tuned-gust sweep ([`crate::study::sweep`]).

use crate::study::sweep::{Sweep, SweepCell};
use crate::units::{grouped, Quantity, UnitSystem};
use std::fmt::Write as _;

/// One cell's place in words: "H 40 m at 12.0 km (75.2 s, q 35.8 kPa, the gust crossed in
/// 0.22 s)".
fn place(c: &SweepCell, units: UnitSystem) -> String {
    let len = |m: f64| {
        format!(
            "{} {}",
            grouped(units.from_si(Quantity::Length, m), 0),
            units.label(Quantity::Length)
        )
    };
    let mut s = format!("H {} at {}", len(c.half_wavelength_m), len(c.altitude_m));
    if let (Some(t), Some(q), Some(d)) =
        (c.crossing_time_s, c.dynamic_pressure_pa, c.gust_duration_s)
    {
        let _ = write!(
            s,
            " ({t:.1} s, q {} {}, the gust crossed in {d:.2} s)",
            grouped(units.from_si(Quantity::Pressure, q), 0),
            units.label(Quantity::Pressure)
        );
    }
    s
}

/// The report of `s` in `units`: the worst dynamic increment and the worst bending moment
/// with where they are, then the table of the peak dynamic increment by altitude (rows,
/// highest first) and half-wavelength (columns), in thousands of the moment unit.
pub fn format_sweep(s: &Sweep, units: UnitSystem) -> String {
    let mut o = String::new();
    let (mu, mf) = (
        units.label(Quantity::Moment),
        units.factor(Quantity::Moment),
    );
    let failed = s.cells.iter().filter(|c| c.failed.is_some()).count();
    let _ = writeln!(
        o,
        "tuned-gust sweep: {} through {} with {} {} {} 1-cosine gust{}: {} half-wavelengths x {} altitudes ({} cells, {failed} without values)",
        s.vehicle,
        s.profile,
        if s.options.cycles > 1 {
            format!("a train of {}", s.options.cycles)
        } else {
            "a".to_string()
        },
        grouped(units.from_si(Quantity::Speed, s.options.amplitude_m_s), 1),
        units.label(Quantity::Speed),
        if s.options.cycles > 1 { "s end to end" } else { "" },
        s.options.half_wavelengths_m.len(),
        s.options.altitudes_m.len(),
        s.cells.len()
    );
    let money = |v: f64| format!("{} {mu}", grouped(v.abs() * mf, 0));
    type Peak = fn(&SweepCell) -> Option<f64>;
    let worst: [(&str, Option<usize>, Peak, Peak); 2] = [
        (
            "dynamic increment",
            s.worst_dynamic_increment,
            |c| c.peak_dynamic_increment_n_m,
            |c| c.baseline_peak_dynamic_increment_n_m,
        ),
        (
            "bending moment",
            s.worst_load,
            |c| c.peak_bending_moment_n_m,
            |c| c.baseline_peak_bending_moment_n_m,
        ),
    ];
    for (what, at, with, without) in worst {
        if let Some(w) = at {
            let c = &s.cells[w];
            let _ = writeln!(
                o,
                "worst {what}: {} at {}; without the gust {} there",
                money(with(c).unwrap_or(0.0)),
                place(c, units),
                money(without(c).unwrap_or(0.0))
            );
        }
    }
    let _ = writeln!(
        o,
        "peak dynamic increment (1000 {mu}) by gust centre altitude ({}, rows) and half-wavelength H ({}, columns):",
        units.label(Quantity::Length),
        units.label(Quantity::Length)
    );
    let na = s.options.altitudes_m.len();
    let _ = write!(o, "{:>8}", "");
    for h in &s.options.half_wavelengths_m {
        let _ = write!(o, "{:>7}", grouped(units.from_si(Quantity::Length, *h), 0));
    }
    let _ = writeln!(o);
    for k in (0..na).rev() {
        let a = s.options.altitudes_m[k];
        let _ = write!(o, "{:>8}", grouped(units.from_si(Quantity::Length, a), 0));
        for i in 0..s.options.half_wavelengths_m.len() {
            let c = &s.cells[i * na + k];
            let cell = match c.peak_dynamic_increment_n_m {
                Some(v) => format!("{:.1}", v.abs() * mf / 1000.0),
                None => "-".into(),
            };
            let _ = write!(o, "{cell:>7}");
        }
        let _ = writeln!(o);
    }
    o
}
