//! The vehicle as defined: its fields, the grid of segments along the body, and the mass
//! properties against time computed exactly from the distribution.
//!
//! The mass distribution at time t is the dry structure m_s(s), the point masses, and in
//! each tank the liquid split by the spring-mass analog into a slosh mass m_k at its station
//! and a fixed part spread uniformly over the liquid column (an approximation: Abramson's
//! fixed mass sits at one height; spreading it keeps the beam smooth and moves the liquid's
//! centre of gravity by a fraction of the column). The beam of the bending modes carries
//! everything but the slosh masses; the rigid body carries everything, with the slosh
//! masses at their neutral positions.

use super::aero::{self, Aerodynamics};
use super::parts::{Propulsion, Tank};
use super::slosh::{cylinder_analog, SloshAnalog};
use super::structure::{Beam, PointMass};
use crate::control::ControlParams;
use crate::control::PitchProgramInput;
use crate::numerics::Table;
use crate::units::G0;

/// The vehicle as defined, validated: geometry, structure, tanks, propulsion, aerodynamics
/// and control; [`Vehicle`](super::Vehicle) adds the snapshots it flies with.
#[derive(Debug, Clone)]
pub struct Airframe {
    /// Name from the file.
    pub name: String,
    /// Description from the file.
    pub description: Option<String>,
    /// Length L (m).
    pub length_m: f64,
    /// Diameter D (m).
    pub diameter_m: f64,
    /// Nose cone length (m).
    pub nose_cone_length_m: f64,
    /// Dry structural mass per length m_s(s) (kg/m).
    pub structure_mass: Table,
    /// Bending stiffness EI(s) (N m^2).
    pub bending_stiffness: Table,
    /// Damping ratio of each kept mode.
    pub modal_damping: Vec<f64>,
    /// Number of beam elements.
    pub elements: usize,
    /// Point masses.
    pub point_masses: Vec<PointMass>,
    /// Tanks.
    pub tanks: Vec<Tank>,
    /// Engines.
    pub propulsion: Propulsion,
    /// Aerodynamics.
    pub aero: aero::Aerodynamics,
    /// Control parameters.
    pub control: ControlParams,
    /// Attitude command theta_c(t) (rad from the horizontal); set by [`Vehicle::prepare`](super::Vehicle::prepare).
    pub pitch_program: Table,
    /// Burn time t_b: the first tank to run dry (s).
    pub burn_time_s: f64,
    /// The station of the seed paper's bending-moment output (m).
    pub load_station_m: f64,
    /// Snapshot interval (s).
    pub snapshot_interval_s: f64,
    /// The segments along the body used for aerodynamics, loads and the beam elements.
    pub grid: Grid,
    /// Structural capability, when the file gives it (`[allowables]`).
    pub allowables: Option<super::Allowables>,
}

/// The segments (beam elements) along the body: uniform, from the gimbal to the nose.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Segment edges (m), `edges[0]` = 0, `edges[n]` = L.
    pub edges: Vec<f64>,
    /// Segment midpoints (m).
    pub mids: Vec<f64>,
    /// Share of the cone's C_N_alpha on each segment.
    pub cone_weight: Vec<f64>,
    /// Share of the cylinder's C_N_alpha on each segment.
    pub cylinder_weight: Vec<f64>,
    /// Both shares of each segment side by side, (cone, cylinder): the aerodynamics' sums of
    /// both components read them in one load.
    pub weights: Vec<[f64; 2]>,
    /// The spacing of the midpoints (m), the first guess of a look-up among them
    /// ([`crate::numerics::count_below`]).
    pub mid_step_m: f64,
}

impl Grid {
    /// `n` equal segments over [0, `length`], with the aerodynamic weights of `aero`.
    pub fn new(length: f64, n: usize, aero: &Aerodynamics) -> Grid {
        let edges: Vec<f64> = (0..=n).map(|i| length * i as f64 / n as f64).collect();
        let mids: Vec<f64> = edges.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
        let cone_weight: Vec<f64> = edges
            .windows(2)
            .map(|w| aero.cone_share(w[0], w[1]))
            .collect();
        let cylinder_weight: Vec<f64> = edges
            .windows(2)
            .map(|w| aero.cylinder_share(w[0], w[1]))
            .collect();
        let weights = cone_weight
            .iter()
            .zip(&cylinder_weight)
            .map(|(&c, &y)| [c, y])
            .collect();
        Grid {
            edges,
            mid_step_m: crate::numerics::mean_step(&mids),
            mids,
            cone_weight,
            cylinder_weight,
            weights,
        }
    }

    /// Number of segments.
    pub fn len(&self) -> usize {
        self.mids.len()
    }

    /// True when there are no segments (never, for a valid vehicle).
    pub fn is_empty(&self) -> bool {
        self.mids.is_empty()
    }
}

/// Whole-vehicle mass properties at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// Time (s).
    pub time_s: f64,
    /// Total mass m (kg).
    pub mass_kg: f64,
    /// Station of the centre of gravity x_cg (m from the gimbal).
    pub cg_station_m: f64,
    /// Pitch inertia about the CG, I (kg m^2).
    pub pitch_inertia_kg_m2: f64,
    /// Propellant remaining (kg).
    pub propellant_kg: f64,
}

/// Moments [m, m s, m s^2] of a uniform mass over [a, b].
fn uniform_moments(mass: f64, a: f64, b: f64) -> [f64; 3] {
    if mass == 0.0 || b <= a {
        return [0.0; 3];
    }
    [
        mass,
        mass * 0.5 * (a + b),
        mass * (a * a + a * b + b * b) / 3.0,
    ]
}

/// The liquid of one tank at time t: its analog, depth and bottom station.
#[derive(Debug, Clone, Copy)]
pub(super) struct Liquid {
    pub(super) analog: SloshAnalog,
    pub(super) bottom: f64,
    pub(super) depth: f64,
}

impl Airframe {
    pub(super) fn liquids(&self, t: f64) -> Vec<Liquid> {
        self.tanks
            .iter()
            .map(|k| {
                let m = k.propellant_mass(t);
                let h = k.depth(t);
                Liquid {
                    analog: cylinder_analog(k.radius_m, h, m),
                    bottom: k.bottom_station_m,
                    depth: h,
                }
            })
            .collect()
    }

    /// Mass, CG and pitch inertia at time `t` (s): structure, point masses and propellant
    /// (slosh masses at their neutral positions), computed exactly from the distribution.
    pub fn mass_properties(&self, t: f64) -> MassProperties {
        let mut m = self.structure_mass.moments(0.0, self.length_m);
        let mut own = 0.0;
        for p in &self.point_masses {
            m[0] += p.mass_kg;
            m[1] += p.mass_kg * p.station_m;
            m[2] += p.mass_kg * p.station_m * p.station_m;
            own += p.pitch_inertia_kg_m2;
        }
        let mut propellant = 0.0;
        for l in self.liquids(t) {
            let a = l.analog;
            propellant += a.slosh_mass_kg + a.fixed_mass_kg;
            let f = uniform_moments(a.fixed_mass_kg, l.bottom, l.bottom + l.depth);
            let sk = l.bottom + a.slosh_height_m;
            for k in 0..3 {
                m[k] += f[k];
            }
            m[0] += a.slosh_mass_kg;
            m[1] += a.slosh_mass_kg * sk;
            m[2] += a.slosh_mass_kg * sk * sk;
        }
        let cg = m[1] / m[0];
        MassProperties {
            time_s: t,
            mass_kg: m[0],
            cg_station_m: cg,
            pitch_inertia_kg_m2: m[2] - m[0] * cg * cg + own,
            propellant_kg: propellant,
        }
    }

    /// The mass per unit length of the non-sloshing distribution on each grid segment at
    /// time `t` (kg/m): structure plus the fixed part of the propellant.
    pub fn beam_mass_per_length(&self, t: f64) -> Vec<f64> {
        let liquids = self.liquids(t);
        self.grid
            .edges
            .windows(2)
            .map(|w| {
                let (a, b) = (w[0], w[1]);
                let mut mass = self.structure_mass.moments(a, b)[0];
                for l in &liquids {
                    if l.depth > 0.0 {
                        let (lo, hi) = (l.bottom, l.bottom + l.depth);
                        let overlap = (b.min(hi) - a.max(lo)).max(0.0);
                        mass += l.analog.fixed_mass_kg * overlap / l.depth;
                    }
                }
                mass / (b - a)
            })
            .collect()
    }

    /// The beam (non-sloshing distribution, EI) at time `t` for the free-free modes.
    pub fn beam(&self, t: f64) -> Beam {
        let g = &self.grid;
        let ei = g
            .edges
            .windows(2)
            .map(|w| self.bending_stiffness.moments(w[0], w[1])[0] / (w[1] - w[0]))
            .collect();
        Beam {
            node_s: g.edges.clone(),
            mass_per_length: self.beam_mass_per_length(t),
            ei,
            point_masses: self.point_masses.clone(),
        }
    }
}

impl Airframe {
    /// The outer radius R(s) of the cone-cylinder at station `s` (m): D / 2 along the
    /// cylinder, shrinking linearly over the nose cone to 0 at the tip.
    pub fn radius_at(&self, s: f64) -> f64 {
        let r = 0.5 * self.diameter_m;
        let cone_base = self.length_m - self.nose_cone_length_m;
        if s <= cone_base || self.nose_cone_length_m <= 0.0 {
            r
        } else {
            r * ((self.length_m - s) / self.nose_cone_length_m).clamp(0.0, 1.0)
        }
    }

    /// What [`crate::control::zero_lift_pitch_program`] needs to generate the zero-lift pitch program, for a
    /// vehicle whose program is generated (`None` for an explicit table).
    pub fn pitch_program_input(&self) -> Option<PitchProgramInput<'_>> {
        let (kick_rad, kick_duration_s) = self.control.kick?;
        Some(PitchProgramInput {
            vertical_until_s: self.control.vertical_until_s,
            kick_rad,
            kick_duration_s,
            burn_time_s: self.burn_time_s,
            liftoff_mass_kg: self.mass_properties(0.0).mass_kg,
            mass_flow_kg_s: self.propulsion.mass_flow_kg_s,
            vacuum_thrust_n: self.propulsion.vacuum_thrust_n,
            nozzle_exit_area_m2: self.propulsion.nozzle_exit_area_m2,
            reference_area_m2: self.reference_area_m2(),
            axial_force_coefficient: &self.aero.axial_force_coefficient,
        })
    }

    /// Lift-off thrust-to-weight ratio T_sl / (m0 g0).
    pub fn liftoff_thrust_to_weight(&self) -> f64 {
        self.propulsion.sea_level_thrust_n / (self.mass_properties(0.0).mass_kg * G0)
    }

    /// Reference area S = pi D^2 / 4 (m^2).
    pub fn reference_area_m2(&self) -> f64 {
        std::f64::consts::PI * self.diameter_m * self.diameter_m / 4.0
    }
}
