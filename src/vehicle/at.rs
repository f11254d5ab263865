//! The vehicle at one time: [`Vehicle::at`] finds the two snapshots around `t` and
//! interpolates between them, once. Everything the flight, the loads and the outputs read of
//! the vehicle at a time comes from a [`VehicleAt`]: its scalars (mass, CG, inertia, modal
//! frequencies and masses, sensor slopes, slosh analogs) are interpolated when it is made;
//! per-segment values (mass, mode shape and slope at the midpoints, curvature at the edges)
//! are interpolated on request without allocating; mode shapes are available at any station
//! (edges included) from the snapshots' own beam solutions, so nothing re-solves an
//! eigenproblem after preparation.
//!
//! Between two snapshots every property is linear in the weight f of the later one,
//! v(f) = v_a + f (v_b - v_a) ([`lerp`]). The P-delta geometric stiffness is a product of
//! such values, a polynomial in f whose coefficients [`IntervalTerms`] precomputes once per
//! snapshot interval (on first use).

use super::snapshot::{AeroCoefficients, Snapshot};
use super::{Vehicle, MAX_MODES, MAX_TANKS};

pub use crate::numerics::interpolation::lerp;

/// A square matrix of modal coefficients `[i][l]` (the first `modes` rows and columns used).
pub type ModalMatrix = [[f64; MAX_MODES]; MAX_MODES];

/// The vehicle's properties at one time, interpolated between two snapshots.
#[derive(Debug, Clone, Copy)]
pub struct VehicleAt<'v> {
    /// The vehicle.
    pub vehicle: &'v Vehicle,
    /// The snapshot at or before the time.
    pub before: &'v Snapshot,
    /// The snapshot after the time (the same as `before` outside the snapshots' span).
    pub after: &'v Snapshot,
    /// Interpolation weight f of `after`: a value at the time is (1 - f) before + f after.
    pub weight: f64,
    /// Number of bending modes in the snapshots.
    pub modes: usize,
    /// Mass m (kg).
    pub mass_kg: f64,
    /// CG station x_cg (m).
    pub cg_m: f64,
    /// Pitch inertia about the CG I (kg m^2).
    pub inertia_kg_m2: f64,
    /// Bending frequency w_i (rad/s).
    pub omega: [f64; MAX_MODES],
    /// Generalized mass M_i (kg).
    pub gen_mass: [f64; MAX_MODES],
    /// Modal damping ratio z_i.
    pub zeta: [f64; MAX_MODES],
    /// Mode shape and slope at the gimbal, [phi_i(0), phi_i'(0)] (1, 1/m).
    pub gimbal: [[f64; 2]; MAX_MODES],
    /// Mode slope at the attitude gyro phi_i'(x_theta) (1/m).
    pub slope_att: [f64; MAX_MODES],
    /// Mode slope at the rate gyro phi_i'(x_rate) (1/m).
    pub slope_rate: [f64; MAX_MODES],
    /// Slosh mass m_k (kg).
    pub slosh_mass: [f64; MAX_TANKS],
    /// Slosh mass station s_k (m).
    pub slosh_station: [f64; MAX_TANKS],
    /// Slosh frequency squared per unit axial specific force w_k^2 / a_x (1/m).
    pub slosh_fsq: [f64; MAX_TANKS],
    /// Slosh damping ratio z_k.
    pub slosh_zeta: [f64; MAX_TANKS],
    /// Mode shape at the slosh masses phi_i(s_k), `[k][i]`.
    pub slosh_phi: [[f64; MAX_MODES]; MAX_TANKS],
    /// Mode slope at the slosh masses phi_i'(s_k) (1/m), `[k][i]`.
    pub slosh_slope: [[f64; MAX_MODES]; MAX_TANKS],
    /// Number of tanks (slosh masses, free or frozen).
    pub riding_tanks: usize,
}

/// The aerodynamic influence coefficients of one component at a time
/// ([`AeroCoefficients`] of the two snapshots, each value interpolated when it is read).
#[derive(Debug, Clone, Copy)]
pub struct AeroAt<'v> {
    before: &'v AeroCoefficients,
    after: &'v AeroCoefficients,
    weight: f64,
}

impl AeroAt<'_> {
    /// sum w s^k (k = 0, 1, 2).
    #[inline]
    pub fn a(&self, k: usize) -> f64 {
        lerp(self.before.a[k], self.after.a[k], self.weight)
    }
    /// sum w phi_i (k = 0) and sum w s phi_i (k = 1).
    #[inline]
    pub fn f(&self, i: usize, k: usize) -> f64 {
        lerp(self.before.f[i][k], self.after.f[i][k], self.weight)
    }
    /// sum w phi_i' (k = 0) and sum w s phi_i' (k = 1).
    #[inline]
    pub fn g(&self, i: usize, k: usize) -> f64 {
        lerp(self.before.g[i][k], self.after.g[i][k], self.weight)
    }
    /// sum w phi_i phi_l.
    #[inline]
    pub fn ff(&self, i: usize, l: usize) -> f64 {
        lerp(self.before.ff[i][l], self.after.ff[i][l], self.weight)
    }
    /// sum w phi_i phi_l'.
    #[inline]
    pub fn fg(&self, i: usize, l: usize) -> f64 {
        lerp(self.before.fg[i][l], self.after.fg[i][l], self.weight)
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

impl Vehicle {
    /// The vehicle at time `t` (s): the snapshots around it and their interpolation. Times
    /// before the first snapshot use the first, after the last the last.
    #[inline]
    pub fn at(&self, t: f64) -> VehicleAt<'_> {
        let (a, b, f) = self.snapshot_pair(t);
        let n = a.modes;
        let mut p = VehicleAt {
            vehicle: self,
            before: a,
            after: b,
            weight: f,
            modes: n,
            mass_kg: lerp(a.mass.mass_kg, b.mass.mass_kg, f),
            cg_m: lerp(a.mass.cg_station_m, b.mass.cg_station_m, f),
            inertia_kg_m2: lerp(a.mass.pitch_inertia_kg_m2, b.mass.pitch_inertia_kg_m2, f),
            omega: [0.0; MAX_MODES],
            gen_mass: [0.0; MAX_MODES],
            zeta: [0.0; MAX_MODES],
            gimbal: [[0.0; 2]; MAX_MODES],
            slope_att: [0.0; MAX_MODES],
            slope_rate: [0.0; MAX_MODES],
            slosh_mass: [0.0; MAX_TANKS],
            slosh_station: [0.0; MAX_TANKS],
            slosh_fsq: [0.0; MAX_TANKS],
            slosh_zeta: [0.0; MAX_TANKS],
            slosh_phi: [[0.0; MAX_MODES]; MAX_TANKS],
            slosh_slope: [[0.0; MAX_MODES]; MAX_TANKS],
            riding_tanks: a.slosh.len(),
        };
        for i in 0..n {
            p.omega[i] = lerp(a.frequency_rad_s[i], b.frequency_rad_s[i], f);
            p.gen_mass[i] = lerp(a.generalized_mass_kg[i], b.generalized_mass_kg[i], f);
            p.zeta[i] = self.modal_damping[i];
            p.gimbal[i] = [
                lerp(a.gimbal[i][0], b.gimbal[i][0], f),
                lerp(a.gimbal[i][1], b.gimbal[i][1], f),
            ];
            p.slope_att[i] = lerp(a.slope_attitude_sensor[i], b.slope_attitude_sensor[i], f);
            p.slope_rate[i] = lerp(a.slope_rate_sensor[i], b.slope_rate_sensor[i], f);
        }
        for (k, (sa, sb)) in a.slosh.iter().zip(&b.slosh).enumerate() {
            p.slosh_mass[k] = lerp(sa.mass_kg, sb.mass_kg, f);
            p.slosh_station[k] = lerp(sa.station_m, sb.station_m, f);
            p.slosh_fsq[k] = lerp(
                sa.frequency_squared_per_accel,
                sb.frequency_squared_per_accel,
                f,
            );
            p.slosh_zeta[k] = sa.damping_ratio;
            for i in 0..n {
                p.slosh_phi[k][i] = lerp(sa.phi[i], sb.phi[i], f);
                p.slosh_slope[k][i] = lerp(sa.slope[i], sb.slope[i], f);
            }
        }
        p
    }
}

impl<'v> VehicleAt<'v> {
    /// A value of the two snapshots at this time.
    #[inline]
    pub fn of(&self, value: impl Fn(&Snapshot) -> f64) -> f64 {
        lerp(value(self.before), value(self.after), self.weight)
    }

    /// Grid segment `j`: its mass, mode shapes and slopes at the midpoint.
    #[inline]
    pub fn segment(&self, j: usize) -> SegmentAt {
        self.interval().segment(j, self.weight, self.modes)
    }

    /// The mode shapes phi_i at point mass `p` of the vehicle's list.
    pub fn point_phi(&self, p: usize) -> [f64; MAX_MODES] {
        let mut out = [0.0; MAX_MODES];
        for (i, o) in out.iter_mut().enumerate().take(self.modes) {
            *o = lerp(
                self.before.phi_point[p][i],
                self.after.phi_point[p][i],
                self.weight,
            );
        }
        out
    }

    /// Mode curvature phi_i''(s_e) at grid edge `e` (1/m^2).
    #[inline]
    pub fn curvature_edge(&self, i: usize, e: usize) -> f64 {
        lerp(
            self.before.curvature_edge[i][e],
            self.after.curvature_edge[i][e],
            self.weight,
        )
    }

    /// Mode shape phi_i(s) at any station `s` (m, clamped to the body), from the
    /// snapshots' beam solutions.
    pub fn shape(&self, i: usize, s: f64) -> f64 {
        lerp(
            self.before.beam_modes.shape(i, s),
            self.after.beam_modes.shape(i, s),
            self.weight,
        )
    }

    /// Mode slope phi_i'(s) at any station `s` (m, clamped to the body) (1/m).
    pub fn slope(&self, i: usize, s: f64) -> f64 {
        lerp(
            self.before.beam_modes.slope(i, s),
            self.after.beam_modes.slope(i, s),
            self.weight,
        )
    }

    /// The aerodynamic influence coefficients of component `c` (0 the cone, 1 the cylinder)
    /// at this time, interpolated as they are read.
    #[inline]
    pub fn aero(&self, c: usize) -> AeroAt<'v> {
        AeroAt {
            before: &self.before.aero[c],
            after: &self.after.aero[c],
            weight: self.weight,
        }
    }

    /// The precomputed terms of this time's snapshot interval.
    pub fn interval(&self) -> &'v IntervalTerms {
        self.before.interval_terms(self.after, self.vehicle)
    }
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
    pub fn compute(v: &Vehicle, a: &Snapshot, b: &Snapshot) -> IntervalTerms {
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

    /// Segment `j` at weight `f` with the first `modes` modes: v_a + f (v_b - v_a), the
    /// same value as [`lerp`].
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
