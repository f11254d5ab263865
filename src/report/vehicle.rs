//! The vehicle table of `lvwind vehicle`: mass properties, modes, slosh and aerodynamics against time.

use crate::units::{Quantity, UnitSystem};
use serde::Serialize;
use std::fmt::Write as _;

/// One row of the vehicle table: properties at one time.
#[derive(Debug, Clone, Serialize)]
pub struct VehicleRow {
    /// Time (s).
    pub time_s: f64,
    /// Mass (kg).
    pub mass_kg: f64,
    /// CG station (m from the gimbal).
    pub cg_station_m: f64,
    /// Pitch inertia about the CG (kg m^2).
    pub pitch_inertia_kg_m2: f64,
    /// Bending frequencies (Hz).
    pub bending_frequency_hz: Vec<f64>,
    /// Generalized masses (kg).
    pub generalized_mass_kg: Vec<f64>,
    /// Slosh masses (kg), one per tank.
    pub slosh_mass_kg: Vec<f64>,
    /// Slosh frequencies (Hz) at the axial specific force of this time in a vacuum-free,
    /// drag-free estimate T_sl/m (or the one asked for).
    pub slosh_frequency_hz: Vec<f64>,
    /// Axial specific force used for the slosh frequencies (m/s^2).
    pub axial_accel_m_s2: f64,
    /// Centre of pressure at Mach 0 (m from the gimbal).
    pub cp_station_m: f64,
    /// Static margin (x_cg - x_cp)/D in calibers: negative when the CP is ahead of the CG
    /// (aerodynamically unstable, as launch vehicles are).
    pub static_margin_calibers: f64,
}

/// The vehicle's properties at `times` (s). The slosh frequencies use `axial_accel` (m/s^2)
/// if given, else the lift-off axial specific force T_sl / m0 at every time.
pub fn vehicle_rows(
    v: &crate::vehicle::Vehicle,
    times: &[f64],
    axial_accel: Option<f64>,
) -> Vec<VehicleRow> {
    let a_lift = v.propulsion.sea_level_thrust_n / v.mass_properties(0.0).mass_kg;
    let ax = axial_accel.unwrap_or(a_lift);
    times
        .iter()
        .map(|&t| {
            let t = t.clamp(0.0, v.burn_time_s);
            let s = crate::vehicle::Snapshot::compute(v, t)
                .expect("the vehicle was prepared, so its modes exist");
            let cp = v.aero.centre_of_pressure(0.0);
            VehicleRow {
                time_s: t,
                mass_kg: s.mass.mass_kg,
                cg_station_m: s.mass.cg_station_m,
                pitch_inertia_kg_m2: s.mass.pitch_inertia_kg_m2,
                bending_frequency_hz: (0..s.modes).map(|i| s.frequency_hz(i)).collect(),
                generalized_mass_kg: s.generalized_mass_kg.clone(),
                slosh_mass_kg: s.slosh.iter().map(|k| k.mass_kg).collect(),
                slosh_frequency_hz: s
                    .slosh
                    .iter()
                    .map(|k| {
                        (k.frequency_squared_per_accel * ax).sqrt() / (2.0 * std::f64::consts::PI)
                    })
                    .collect(),
                axial_accel_m_s2: ax,
                cp_station_m: cp,
                static_margin_calibers: (s.mass.cg_station_m - cp) / v.diameter_m,
            }
        })
        .collect()
}

/// The vehicle table as text.
pub fn format_vehicle(
    v: &crate::vehicle::Vehicle,
    rows: &[VehicleRow],
    units: UnitSystem,
) -> String {
    let mut o = String::new();
    let l = |x: f64| units.from_si(Quantity::Length, x);
    let _ = writeln!(o, "{}", v.name);
    let _ = writeln!(
        o,
        "  length {:.2} {lu}, diameter {:.3} {lu} ({:.1} % of L), nose cone {:.2} {lu} ({:.1} % of L)",
        l(v.length_m),
        l(v.diameter_m),
        100.0 * v.diameter_m / v.length_m,
        l(v.nose_cone_length_m),
        100.0 * v.nose_cone_length_m / v.length_m,
        lu = units.label(Quantity::Length)
    );
    let _ = writeln!(
        o,
        "  lift-off thrust-to-weight {:.3}; sea-level thrust {} {}; mass flow {:.1} {}/s; burn time {:.1} s",
        v.liftoff_thrust_to_weight(),
        crate::units::grouped(units.from_si(Quantity::Force, v.propulsion.sea_level_thrust_n), 0),
        units.label(Quantity::Force),
        units.from_si(Quantity::Mass, v.propulsion.mass_flow_kg_s),
        units.label(Quantity::Mass),
        v.burn_time_s
    );
    let _ = writeln!(
        o,
        "  bending-moment station {:.2} {} ({:.0} % of L forward of the gimbal); slosh frequencies at a_x = {:.2} {}",
        l(v.load_station_m),
        units.label(Quantity::Length),
        100.0 * v.load_station_m / v.length_m,
        rows.first().map(|r| units.from_si(Quantity::Acceleration, r.axial_accel_m_s2)).unwrap_or(0.0),
        units.label(Quantity::Acceleration)
    );
    let nm = rows
        .first()
        .map(|r| r.bending_frequency_hz.len())
        .unwrap_or(0);
    let nk = rows.first().map(|r| r.slosh_mass_kg.len()).unwrap_or(0);
    let _ = write!(
        o,
        "{:>7} {:>12} {:>9} {:>12}",
        "t, s",
        format!("mass, {}", units.label(Quantity::Mass)),
        format!("cg, {}", units.label(Quantity::Length)),
        format!("I, {}", units.label(Quantity::Inertia))
    );
    for i in 0..nm {
        let _ = write!(o, " {:>8}", format!("f{}, Hz", i + 1));
    }
    for k in 0..nk {
        let _ = write!(
            o,
            " {:>11} {:>9}",
            format!("ms{}, {}", k + 1, units.label(Quantity::Mass)),
            format!("fs{}, Hz", k + 1)
        );
    }
    let _ = writeln!(
        o,
        " {:>9} {:>8}",
        format!("cp, {}", units.label(Quantity::Length)),
        "margin"
    );
    for r in rows {
        let _ = write!(
            o,
            "{:>7.1} {:>12} {:>9.3} {:>12}",
            r.time_s,
            crate::units::grouped(units.from_si(Quantity::Mass, r.mass_kg), 0),
            l(r.cg_station_m),
            crate::units::grouped(units.from_si(Quantity::Inertia, r.pitch_inertia_kg_m2), 0)
        );
        for f in &r.bending_frequency_hz {
            let _ = write!(o, " {:>8.3}", f);
        }
        for (m, f) in r.slosh_mass_kg.iter().zip(&r.slosh_frequency_hz) {
            let _ = write!(
                o,
                " {:>11} {:>9.3}",
                crate::units::grouped(units.from_si(Quantity::Mass, *m), 1),
                f
            );
        }
        let _ = writeln!(
            o,
            " {:>9.3} {:>8.2}",
            l(r.cp_station_m),
            r.static_margin_calibers
        );
    }
    o
}
