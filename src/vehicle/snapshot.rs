//! Mass properties against time and the snapshots (mass, CG, inertia, modes, slosh,
//! aerodynamic influence coefficients) the flight interpolates between.
//!
//! The mass distribution at time t is the dry structure m_s(s), the point masses, and in
//! each tank the liquid split by the spring-mass analog into a slosh mass m_k at its station
//! and a fixed part spread uniformly over the liquid column (an approximation: Abramson's
//! fixed mass sits at one height; spreading it keeps the beam smooth and moves the liquid's
//! centre of gravity by a fraction of the column). The beam of the bending modes carries
//! everything but the slosh masses; the rigid body carries everything, with the slosh
//! masses at their neutral positions.

use super::aero::Aerodynamics;
use super::at::IntervalTerms;
use super::slosh::{cylinder_analog, SloshAnalog};
use super::structure::{self, Beam};
use super::{Vehicle, MAX_MODES};
use std::sync::OnceLock;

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
    /// The spacing of the midpoints (m), the first guess of a look-up among them
    /// ([`crate::numerics::interpolation::count_below`]).
    pub mid_step_m: f64,
}

impl Grid {
    /// `n` equal segments over [0, `length`], with the aerodynamic weights of `aero`.
    pub fn new(length: f64, n: usize, aero: &Aerodynamics) -> Grid {
        let edges: Vec<f64> = (0..=n).map(|i| length * i as f64 / n as f64).collect();
        let mids: Vec<f64> = edges.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
        let cone_weight = edges
            .windows(2)
            .map(|w| aero.cone_share(w[0], w[1]))
            .collect();
        let cylinder_weight = edges
            .windows(2)
            .map(|w| aero.cylinder_share(w[0], w[1]))
            .collect();
        Grid {
            edges,
            mid_step_m: crate::numerics::interpolation::mean_step(&mids),
            mids,
            cone_weight,
            cylinder_weight,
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
struct Liquid {
    analog: SloshAnalog,
    bottom: f64,
    depth: f64,
}

impl Vehicle {
    fn liquids(&self, t: f64) -> Vec<Liquid> {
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

/// One tank's slosh mode in a snapshot.
#[derive(Debug, Clone, PartialEq)]
pub struct SloshSnapshot {
    /// Slosh mass m_k (kg).
    pub mass_kg: f64,
    /// Station of the slosh mass s_k (m).
    pub station_m: f64,
    /// w_k^2 per unit axial specific force (1/m).
    pub frequency_squared_per_accel: f64,
    /// Damping ratio z_k.
    pub damping_ratio: f64,
    /// phi_i(s_k) for each mode.
    pub phi: [f64; MAX_MODES],
    /// phi_i'(s_k) for each mode (1/m).
    pub slope: [f64; MAX_MODES],
}

/// Aerodynamic influence coefficients of one C_N_alpha component (cone or cylinder): sums
/// over the segments of the component's weight w_j times powers of s_j and mode values.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AeroCoefficients {
    /// sum w, sum w s, sum w s^2.
    pub a: [f64; 3],
    /// sum w phi_i, sum w s phi_i.
    pub f: [[f64; 2]; MAX_MODES],
    /// sum w phi_i', sum w s phi_i'.
    pub g: [[f64; 2]; MAX_MODES],
    /// sum w phi_i phi_l.
    pub ff: [[f64; MAX_MODES]; MAX_MODES],
    /// sum w phi_i phi_l'.
    pub fg: [[f64; MAX_MODES]; MAX_MODES],
}

impl AeroCoefficients {
    /// The coefficients of the component whose weights per segment are `w`, at the segment
    /// midpoints `s`, for the mode shapes `phi` and slopes `slope` there (`[mode][segment]`).
    pub fn compute(w: &[f64], s: &[f64], phi: &[Vec<f64>], slope: &[Vec<f64>]) -> AeroCoefficients {
        let mut c = AeroCoefficients::default();
        for j in 0..w.len() {
            let (wj, sj) = (w[j], s[j]);
            if wj == 0.0 {
                continue;
            }
            c.a[0] += wj;
            c.a[1] += wj * sj;
            c.a[2] += wj * sj * sj;
            for i in 0..phi.len() {
                c.f[i][0] += wj * phi[i][j];
                c.f[i][1] += wj * sj * phi[i][j];
                c.g[i][0] += wj * slope[i][j];
                c.g[i][1] += wj * sj * slope[i][j];
                for l in 0..phi.len() {
                    c.ff[i][l] += wj * phi[i][j] * phi[l][j];
                    c.fg[i][l] += wj * phi[i][j] * slope[l][j];
                }
            }
        }
        c
    }
}

/// Mass properties, modes and slosh at one time: what the flight interpolates.
#[derive(Debug, Clone)]
pub struct Snapshot {
    /// Time of the snapshot (s).
    pub time_s: f64,
    /// Whole-vehicle mass properties.
    pub mass: MassProperties,
    /// Number of modes.
    pub modes: usize,
    /// Bending frequencies w_i (rad/s).
    pub frequency_rad_s: Vec<f64>,
    /// Generalized masses M_i (kg), of the non-sloshing distribution, phi_i(L) = 1.
    pub generalized_mass_kg: Vec<f64>,
    /// phi_i at the segment midpoints `[mode][segment]`.
    pub phi_mid: Vec<Vec<f64>>,
    /// phi_i' at the segment midpoints (1/m).
    pub slope_mid: Vec<Vec<f64>>,
    /// phi_i'' at the segment edges (1/m^2), for the mode-displacement bending moment.
    pub curvature_edge: Vec<Vec<f64>>,
    /// EI at the segment edges (N m^2).
    pub ei_edge: Vec<f64>,
    /// The extreme-fibre strain per unit bending moment r / EI at the segment edges
    /// (1/(N m), r = D / 2; NaN where EI is not positive).
    pub strain_per_moment_edge: Vec<f64>,
    /// phi_i(0) and phi_i'(0): at the gimbal.
    pub gimbal: Vec<[f64; 2]>,
    /// phi_i' at the attitude gyro.
    pub slope_attitude_sensor: Vec<f64>,
    /// phi_i' at the rate gyro.
    pub slope_rate_sensor: Vec<f64>,
    /// Distributed (non-sloshing) mass on each segment (kg).
    pub segment_mass_kg: Vec<f64>,
    /// phi_i at each point mass `[point][mode]`.
    pub phi_point: Vec<Vec<f64>>,
    /// Slosh modes, one per tank.
    pub slosh: Vec<SloshSnapshot>,
    /// Aerodynamic influence coefficients: [cone, cylinder].
    pub aero: [AeroCoefficients; 2],
    /// The beam's free-free modes themselves: shapes at any station.
    pub beam_modes: structure::FreeFreeModes,
    /// The precomputed terms of the interval to the next snapshot (made on first use).
    next_interval: OnceLock<IntervalTerms>,
    /// The same for this snapshot alone (the last one, or times outside the snapshots).
    own_interval: OnceLock<IntervalTerms>,
}

impl Snapshot {
    /// Computes the snapshot of `v` at time `t`: mass properties, the free-free modes of the
    /// non-sloshing beam, the slosh analogs and the aerodynamic influence coefficients.
    pub fn compute(v: &Vehicle, t: f64) -> Result<Snapshot, structure::StructureError> {
        let n = v.modal_damping.len();
        let beam = v.beam(t);
        let modes = structure::free_free_modes(&beam, n)?;
        let g = &v.grid;
        let per_mode = |f: &dyn Fn(usize, f64) -> f64, xs: &[f64]| -> Vec<Vec<f64>> {
            (0..n)
                .map(|i| xs.iter().map(|&s| f(i, s)).collect())
                .collect()
        };
        let phi_mid = per_mode(&|i, s| modes.shape(i, s), &g.mids);
        let slope_mid = per_mode(&|i, s| modes.slope(i, s), &g.mids);
        let curvature_edge = per_mode(&|i, s| modes.curvature(i, s), &g.edges);
        let liquids = v.liquids(t);
        let slosh = v
            .tanks
            .iter()
            .zip(&liquids)
            .map(|(k, l)| {
                let sk = l.bottom + l.analog.slosh_height_m;
                let mut phi = [0.0; MAX_MODES];
                let mut slope = [0.0; MAX_MODES];
                for i in 0..n {
                    phi[i] = modes.shape(i, sk);
                    slope[i] = modes.slope(i, sk);
                }
                SloshSnapshot {
                    mass_kg: l.analog.slosh_mass_kg,
                    station_m: sk,
                    frequency_squared_per_accel: l.analog.frequency_squared_per_accel,
                    damping_ratio: k.slosh_damping_ratio,
                    phi,
                    slope,
                }
            })
            .collect();
        let widths: Vec<f64> = g.edges.windows(2).map(|w| w[1] - w[0]).collect();
        let ei_edge: Vec<f64> = g
            .edges
            .iter()
            .map(|&s| v.bending_stiffness.eval(s))
            .collect();
        let c = &v.control;
        Ok(Snapshot {
            time_s: t,
            mass: v.mass_properties(t),
            modes: n,
            frequency_rad_s: (0..n).map(|i| modes.frequency_rad_s(i)).collect(),
            generalized_mass_kg: (0..n).map(|i| modes.generalized_mass(i)).collect(),
            aero: [
                AeroCoefficients::compute(&g.cone_weight, &g.mids, &phi_mid, &slope_mid),
                AeroCoefficients::compute(&g.cylinder_weight, &g.mids, &phi_mid, &slope_mid),
            ],
            phi_mid,
            slope_mid,
            curvature_edge,
            strain_per_moment_edge: ei_edge
                .iter()
                .map(|ei| {
                    if *ei > 0.0 {
                        0.5 * v.diameter_m / ei
                    } else {
                        f64::NAN
                    }
                })
                .collect(),
            ei_edge,
            gimbal: (0..n)
                .map(|i| [modes.shape(i, 0.0), modes.slope(i, 0.0)])
                .collect(),
            slope_attitude_sensor: (0..n)
                .map(|i| modes.slope(i, c.attitude_sensor_station_m))
                .collect(),
            slope_rate_sensor: (0..n)
                .map(|i| modes.slope(i, c.rate_sensor_station_m))
                .collect(),
            segment_mass_kg: beam
                .mass_per_length
                .iter()
                .zip(&widths)
                .map(|(m, w)| m * w)
                .collect(),
            phi_point: v
                .point_masses
                .iter()
                .map(|p| (0..n).map(|i| modes.shape(i, p.station_m)).collect())
                .collect(),
            slosh,
            beam_modes: modes,
            next_interval: OnceLock::new(),
            own_interval: OnceLock::new(),
        })
    }

    /// The precomputed terms of the interval from this snapshot to `next` (this snapshot
    /// itself, or the one after it) of vehicle `v`, computed on first use.
    pub fn interval_terms(&self, next: &Snapshot, v: &Vehicle) -> &IntervalTerms {
        if std::ptr::eq(self, next) {
            self.own_interval
                .get_or_init(|| IntervalTerms::compute(v, self, self))
        } else {
            self.next_interval
                .get_or_init(|| IntervalTerms::compute(v, self, next))
        }
    }

    /// Bending frequency of mode `i` in Hz.
    pub fn frequency_hz(&self, i: usize) -> f64 {
        self.frequency_rad_s[i] / (2.0 * std::f64::consts::PI)
    }
}
