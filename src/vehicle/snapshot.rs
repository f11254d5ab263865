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

use super::airframe::{Airframe, MassProperties};
use super::parts::{ModalMatrix, MAX_MODES};
use super::structure;
use std::sync::OnceLock;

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
    pub fn compute(v: &Airframe, t: f64) -> Result<Snapshot, structure::StructureError> {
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
    pub fn interval_terms(&self, next: &Snapshot, v: &Airframe) -> &IntervalTerms {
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

/// The values of one grid segment at a time.
#[derive(Debug, Clone, Copy)]
pub struct SegmentAt {
    /// Distributed (non-sloshing) mass of the segment m_j (kg).
    pub mass_kg: f64,
    /// Mode shapes at the midpoint phi_i(s_j).
    pub phi: [f64; MAX_MODES],
    /// Mode slopes at the midpoint phi_i'(s_j) (1/m).
    pub slope: [f64; MAX_MODES],
}

/// Terms of one snapshot interval (a to b) precomputed as polynomials in the weight f.
///
/// The geometric stiffness of the P-delta moments (`flight::pdelta`),
/// G_il(f) = sum_j P_j(f) phi_ij'(f) phi_lj'(f) ds_j with the compression
/// P_j = a_x Mhat_j(f) + D C_j + a_x sum_{k: s_k > s_j} m_k, where Mhat_j is the mass ahead of
/// segment j's midpoint (half the segment's own, and the point masses ahead) and C_j the
/// drag share ahead: with the slopes and masses linear in f, the mass part is a cubic, the
/// drag part a quadratic, and the slosh part a prefix sum of the slope products' quadratic.
#[derive(Debug, Clone, Default)]
pub struct IntervalTerms {
    /// Coefficients of f^0..f^3 of sum_j Mhat_j S_j ds_j.
    pub mass: [ModalMatrix; 4],
    /// Coefficients of f^0..f^2 of sum_j C_j S_j ds_j.
    pub drag: [ModalMatrix; 3],
    /// Prefix sums over the segments below j of the slope products S_j ds_j (f^0..f^2),
    /// `[j][power]`: index j sums segments 0..j.
    pub prefix: Vec<[ModalMatrix; 3]>,
    /// Each segment's values at a and their change from a to b, (v_a, v_b - v_a).
    pub segments: SegmentColumns,
}

/// The mode shapes phi_i(s_j) at the segment midpoints at one time
/// ([`IntervalTerms::segment_phis`]).
#[derive(Debug, Clone, Copy)]
pub struct SegmentPhis<'a> {
    /// Each mode's columns (phi_a, phi_b - phi_a) over the segments.
    columns: [[&'a [f64]; 2]; MAX_MODES],
    /// The weight f of the snapshot after the time.
    weight: f64,
    /// Number of modes read.
    modes: usize,
}

impl SegmentPhis<'_> {
    /// phi_i(s_j) of segment `j`, phi_a + f (phi_b - phi_a) ([`IntervalTerms::segment`]'s to
    /// the bit).
    #[inline(always)]
    pub fn at(&self, j: usize) -> [f64; MAX_MODES] {
        let mut phi = [0.0; MAX_MODES];
        for (p, [a, b]) in phi.iter_mut().zip(&self.columns).take(self.modes) {
            *p = a[j] + self.weight * b[j];
        }
        phi
    }

    /// phi_i(s_j) of mode `i` at the segments `first..first + out.len()`, into `out` (each
    /// [`SegmentPhis::at`]'s to the bit; a loop the compiler makes a vector loop).
    #[inline(always)]
    pub fn write_mode(&self, i: usize, first: usize, out: &mut [f64]) {
        let [a, b] = self.columns[i];
        let n = out.len();
        let (a, b) = (&a[first..first + n], &b[first..first + n]);
        for ((o, &a), &b) in out.iter_mut().zip(a).zip(b) {
            *o = a + self.weight * b;
        }
    }
}

/// The segments' values at snapshot a and their change to b, quantity by quantity: each
/// `[v_a, v_b - v_a]` pair holds one value per segment, so that a sweep over the segments
/// reads contiguous memory.
#[derive(Debug, Clone, Default)]
pub struct SegmentColumns {
    /// Distributed mass m_j (kg).
    pub mass: [Vec<f64>; 2],
    /// Mode shape at the midpoint phi_i(s_j), `[i]`.
    pub phi: [[Vec<f64>; 2]; MAX_MODES],
    /// Mode slope at the midpoint phi_i'(s_j) (1/m), `[i]`.
    pub slope: [[Vec<f64>; 2]; MAX_MODES],
}

impl SegmentColumns {
    /// The columns of the interval from snapshot `a` to `b`.
    fn compute(a: &Snapshot, b: &Snapshot) -> SegmentColumns {
        let change = |va: &[f64], vb: &[f64]| -> [Vec<f64>; 2] {
            [va.to_vec(), vb.iter().zip(va).map(|(y, x)| y - x).collect()]
        };
        let mut c = SegmentColumns {
            mass: change(&a.segment_mass_kg, &b.segment_mass_kg),
            ..SegmentColumns::default()
        };
        for i in 0..a.modes {
            c.phi[i] = change(&a.phi_mid[i], &b.phi_mid[i]);
            c.slope[i] = change(&a.slope_mid[i], &b.slope_mid[i]);
        }
        c
    }
}

impl IntervalTerms {
    /// The terms of the interval from snapshot `a` to `b` of vehicle `v`.
    pub fn compute(v: &Airframe, a: &Snapshot, b: &Snapshot) -> IntervalTerms {
        let g = &v.grid;
        let n = a.modes;
        let ns = g.len();
        let mut t = IntervalTerms {
            prefix: vec![[[[0.0; MAX_MODES]; MAX_MODES]; 3]; ns + 1],
            ..IntervalTerms::default()
        };
        // the mass ahead of each midpoint at a, and its change to b
        let (mut ahead_a, mut ahead_d, mut drag_ahead) = (0.0, 0.0, 0.0);
        let mut mhat = vec![(0.0, 0.0, 0.0); ns];
        for j in (0..ns).rev() {
            let (ma, md) = (
                a.segment_mass_kg[j],
                b.segment_mass_kg[j] - a.segment_mass_kg[j],
            );
            let points: f64 = v
                .point_masses
                .iter()
                .filter(|pm| pm.station_m > g.mids[j])
                .map(|pm| pm.mass_kg)
                .sum();
            let wj = g.cone_weight[j];
            mhat[j] = (
                ahead_a + 0.5 * ma + points,
                ahead_d + 0.5 * md,
                drag_ahead + 0.5 * wj,
            );
            ahead_a += ma;
            ahead_d += md;
            drag_ahead += wj;
        }
        for j in 0..ns {
            let ds = g.edges[j + 1] - g.edges[j];
            let (m0, m1, c) = mhat[j];
            let mut next = t.prefix[j];
            for i in 0..n {
                let (ai, di) = (a.slope_mid[i][j], b.slope_mid[i][j] - a.slope_mid[i][j]);
                for l in 0..n {
                    let (al, dl) = (a.slope_mid[l][j], b.slope_mid[l][j] - a.slope_mid[l][j]);
                    let s = [ai * al * ds, (ai * dl + di * al) * ds, di * dl * ds];
                    t.mass[0][i][l] += m0 * s[0];
                    t.mass[1][i][l] += m0 * s[1] + m1 * s[0];
                    t.mass[2][i][l] += m0 * s[2] + m1 * s[1];
                    t.mass[3][i][l] += m1 * s[2];
                    for p in 0..3 {
                        t.drag[p][i][l] += c * s[p];
                        next[p][i][l] += s[p];
                    }
                }
            }
            t.prefix[j + 1] = next;
        }
        t.segments = SegmentColumns::compute(a, b);
        t
    }

    /// The mode shapes at the segment midpoints at weight `f` with the first `modes` modes,
    /// read segment by segment ([`SegmentPhis::at`]): for a sweep along the body, which
    /// then looks the columns up once.
    #[inline(always)]
    pub fn segment_phis(&self, f: f64, modes: usize) -> SegmentPhis<'_> {
        let c = &self.segments;
        let mut columns: [[&[f64]; 2]; MAX_MODES] = [[&[]; 2]; MAX_MODES];
        for (i, col) in columns.iter_mut().enumerate().take(modes) {
            *col = [&c.phi[i][0], &c.phi[i][1]];
        }
        SegmentPhis {
            columns,
            weight: f,
            modes,
        }
    }

    /// Segment `j` at weight `f` with the first `modes` modes: v_a + f (v_b - v_a), the
    /// same value as [`lerp`](crate::numerics::lerp).
    #[inline]
    pub fn segment(&self, j: usize, f: f64, modes: usize) -> SegmentAt {
        let c = &self.segments;
        let mut s = SegmentAt {
            mass_kg: c.mass[0][j] + f * c.mass[1][j],
            phi: [0.0; MAX_MODES],
            slope: [0.0; MAX_MODES],
        };
        for i in 0..modes {
            s.phi[i] = c.phi[i][0][j] + f * c.phi[i][1][j];
            s.slope[i] = c.slope[i][0][j] + f * c.slope[i][1][j];
        }
        s
    }
}
