//! How robust the control-margin verdict is: the parameters that decide the margins of the
//! attitude loop (the mode slope at the gyros, through their station; the modal damping;
//! the bending frequencies; the actuator's bandwidth) dispersed one at a time, each way,
//! on a ladder of growing sizes, and for each the smallest dispersion that breaks a
//! criterion the nominal vehicle meets (a [`Shortfall`](super::margins::Shortfall) of a
//! kind and a mode the nominal vehicle does not have at any analysed time), with what it
//! breaks. Each dispersed vehicle is prepared again (its modes) and flown again (its own
//! reference flight); the loops are judged at the same flight times as the nominal.

use super::margins::{check_flight_at, ShortfallGroup};
use super::response::MarginCriteria;
use crate::flight::{FlightError, FlightOptions};
use crate::numerics::Table;
use crate::vehicle::Vehicle;
use crate::wind::WindProfile;
use rayon::prelude::*;
use serde::Serialize;

/// A parameter the margins are dispersed in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Parameter {
    /// Both gyros' station (m): the mode slopes they sense.
    GyroStation,
    /// Every mode's structural damping ratio (a factor).
    ModalDamping,
    /// Every bending frequency (a factor; the stiffness EI scaled by its square).
    BendingFrequency,
    /// The actuator's bandwidth: its natural frequency and real pole (a factor).
    ActuatorBandwidth,
}

impl Parameter {
    /// Every parameter.
    pub const ALL: [Parameter; 4] = [
        Parameter::GyroStation,
        Parameter::ModalDamping,
        Parameter::BendingFrequency,
        Parameter::ActuatorBandwidth,
    ];

    /// The parameter in words.
    pub fn label(&self) -> &'static str {
        match self {
            Parameter::GyroStation => "gyro station",
            Parameter::ModalDamping => "modal damping",
            Parameter::BendingFrequency => "bending frequencies",
            Parameter::ActuatorBandwidth => "actuator bandwidth",
        }
    }

    /// The ladder of dispersions each way: (the direction in words, the levels, smallest
    /// first). Gyro station: shifts in m; the others: factors.
    fn ladders(&self) -> [(&'static str, Vec<f64>); 2] {
        match self {
            Parameter::GyroStation => [
                ("aft", vec![-0.5, -1.0, -2.0, -3.0, -4.0, -5.0]),
                ("forward", vec![0.5, 1.0, 2.0, 3.0, 4.0, 5.0]),
            ],
            Parameter::ModalDamping => [
                ("lower", vec![0.8, 0.6, 0.4, 0.2]),
                ("higher", vec![1.5, 2.0, 3.0]),
            ],
            Parameter::BendingFrequency => [
                ("lower", vec![0.95, 0.9, 0.85, 0.8, 0.7]),
                ("higher", vec![1.05, 1.1, 1.15, 1.2, 1.3]),
            ],
            Parameter::ActuatorBandwidth => [
                ("lower", vec![0.9, 0.8, 0.7, 0.5]),
                ("higher", vec![1.1, 1.2, 1.3, 1.5]),
            ],
        }
    }

    /// The dispersion `level` in words ("-2.0 m", "x0.80").
    fn level_label(&self, level: f64) -> String {
        match self {
            Parameter::GyroStation => format!("{level:+.1} m"),
            _ => format!("x{level:.2}"),
        }
    }

    /// `v` with the dispersion `level` applied and prepared again; None when the dispersed
    /// vehicle is not a vehicle (a gyro off the body, a structure too weak).
    fn apply(&self, v: &Vehicle, level: f64) -> Option<Vehicle> {
        let mut d = v.clone();
        match self {
            Parameter::GyroStation => {
                let length_m = d.length_m;
                let c = &mut d.control;
                c.attitude_sensor_station_m += level;
                c.rate_sensor_station_m += level;
                let on = |s: f64| (0.0..=length_m).contains(&s);
                if !(on(c.attitude_sensor_station_m) && on(c.rate_sensor_station_m)) {
                    return None;
                }
            }
            Parameter::ModalDamping => d.modal_damping.iter_mut().for_each(|z| *z *= level),
            Parameter::BendingFrequency => {
                let t = &d.bending_stiffness;
                let ys = t.ys().iter().map(|y| y * level * level).collect();
                d.bending_stiffness = Table::new(t.xs().to_vec(), ys)?;
            }
            Parameter::ActuatorBandwidth => {
                d.control.actuator_frequency_rad_s *= level;
                d.control.actuator_pole_rad_s *= level;
            }
        }
        d.prepare("dispersed vehicle").ok()?;
        Some(d)
    }
}

/// One parameter dispersed one way.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobustnessRow {
    /// The parameter.
    pub parameter: Parameter,
    /// Which way ("aft", "lower", ...).
    pub direction: String,
    /// The levels tried, in words, smallest first (up to the breaking one).
    pub levels_tried: Vec<String>,
    /// The smallest dispersion that breaks a criterion the nominal vehicle meets, in words;
    /// None: none of the ladder does.
    pub breaks_at: Option<String>,
    /// What it breaks (each a criterion and a mode the nominal vehicle meets).
    pub broken: Vec<ShortfallGroup>,
}

/// The robustness table of `vehicle` through `profile` flown with `options`, judged by
/// `criteria` at the flight times `times`: one row per parameter and direction
/// ([`Parameter::ALL`]), the rows in parallel.
pub fn robustness(
    vehicle: &Vehicle,
    profile: Option<&WindProfile>,
    options: &FlightOptions,
    times: &[f64],
    criteria: &MarginCriteria,
) -> Result<Vec<RobustnessRow>, FlightError> {
    let nominal = check_flight_at(vehicle, profile, options, times, criteria)?;
    let known = |g: &ShortfallGroup| {
        nominal
            .shortfalls
            .iter()
            .any(|n| n.belongs_to == g.belongs_to && n.quantity == g.quantity)
    };
    let rows: Vec<(Parameter, &'static str, Vec<f64>)> = Parameter::ALL
        .iter()
        .flat_map(|p| p.ladders().map(|(dir, levels)| (*p, dir, levels)))
        .collect();
    rows.into_par_iter()
        .map(|(p, dir, levels)| {
            let mut row = RobustnessRow {
                parameter: p,
                direction: dir.to_string(),
                levels_tried: Vec::new(),
                breaks_at: None,
                broken: Vec::new(),
            };
            for level in levels {
                let Some(d) = p.apply(vehicle, level) else {
                    break;
                };
                row.levels_tried.push(p.level_label(level));
                let judged = match check_flight_at(&d, profile, options, times, criteria) {
                    Ok(j) => j,
                    // a dispersed vehicle whose reference flight diverges breaks the loop
                    Err(e) => {
                        row.breaks_at = Some(p.level_label(level));
                        row.broken = vec![ShortfallGroup {
                            belongs_to: "flight".into(),
                            quantity: "reference flight".into(),
                            times: 0,
                            of: times.len(),
                            worst: super::margins::Shortfall {
                                belongs_to: "flight".into(),
                                quantity: "reference flight".into(),
                                value: f64::NAN,
                                limit: f64::NAN,
                                message: format!("the reference flight fails: {e}"),
                            },
                        }];
                        break;
                    }
                };
                let new: Vec<ShortfallGroup> = judged
                    .shortfalls
                    .into_iter()
                    .filter(|g| !known(g))
                    .collect();
                if !new.is_empty() {
                    row.breaks_at = Some(p.level_label(level));
                    row.broken = new;
                    break;
                }
            }
            Ok(row)
        })
        .collect()
}
