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

use super::parts::{MAX_MODES, MAX_TANKS};
use super::prepared::Vehicle;
pub use super::snapshot::SegmentAt;
use super::snapshot::{AeroCoefficients, IntervalTerms, SegmentPhis, Snapshot};

pub use crate::numerics::lerp;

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

    /// The mode shapes phi_i at every segment's midpoint ([`VehicleAt::segment`]'s), for a
    /// sweep along the body: the interval's terms are looked up once.
    #[inline(always)]
    pub fn segment_phis(&self) -> SegmentPhis<'v> {
        self.interval().segment_phis(self.weight, self.modes)
    }

    /// The mode shapes phi_i at point mass `p` of the vehicle's list.
    #[inline]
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
