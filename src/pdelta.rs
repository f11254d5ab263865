//! P-delta: the axial loads acting at the elastic deflection.
//!
//! The thrust accelerates the vehicle along its axis; every mass element answers with its
//! axial inertia, and the drag pushes on the nose cone. The structure between them is in
//! compression, P(s) = a_x mu(s) + D c(s) at station s, with a_x = (T cos psi - D)/m the
//! axial specific force, mu(s) the mass forward of s (structure, fixed propellant, point
//! masses and the slosh masses, which load the structure through their tanks) and c(s) the
//! share of the drag forward of s (the drag spread over the cone like its normal force).
//!
//! A bent beam under compression is shortened by (1/2) int u'^2 ds, and the potential of the
//! axial loads, -(1/2) int P u'^2 ds, gives the modes the generalized force
//! Q_i = sum_l G_il q_l with the geometric stiffness G_il = int P phi_i' phi_l' ds (the
//! compression softens the structure). This is the modal form of the P-delta moments that
//! `loads::bending_moments` sums: the same axial loads at their lateral offsets.
//! `docs/equations.md` ("P-delta") derives it and says how it moves the results.

use crate::dynamics::lerp;
use crate::vehicle::mass::Snapshot;
use crate::vehicle::{Vehicle, MAX_MODES};

/// The geometric stiffness G_il = int P(s) phi_i'(s) phi_l'(s) ds (N/m) of the first `n`
/// modes at interpolation weight `f` between snapshots `sa` and `sb`, for the axial
/// specific force a_x (m/s^2) and the drag D (N) given as `(a_x, D)`. The slosh
/// masses `slosh` ((station m, mass kg) for every tank) are counted in the compression
/// below their stations. Midpoint rule over the vehicle's grid.
pub fn geometric_stiffness(
    v: &Vehicle,
    sa: &Snapshot,
    sb: &Snapshot,
    f: f64,
    n: usize,
    (axial_specific_force, drag): (f64, f64),
    slosh: &[(f64, f64)],
) -> [[f64; MAX_MODES]; MAX_MODES] {
    let g = &v.grid;
    let mut out = [[0.0; MAX_MODES]; MAX_MODES];
    if n == 0 {
        return out;
    }
    // mass and drag share forward of the top of each segment, swept from the nose
    let (mut mass_ahead, mut drag_ahead) = (0.0, 0.0);
    for j in (0..g.len()).rev() {
        let (lo, hi) = (g.edges[j], g.edges[j + 1]);
        let mj = lerp(sa.segment_mass_kg[j], sb.segment_mass_kg[j], f);
        let wj = g.cone_weight[j];
        let mid = g.mids[j];
        let mut concentrated = 0.0;
        for pm in &v.point_masses {
            if pm.station_m > mid {
                concentrated += pm.mass_kg;
            }
        }
        for &(sk, mk) in slosh {
            if sk > mid {
                concentrated += mk;
            }
        }
        let compression = axial_specific_force * (mass_ahead + 0.5 * mj + concentrated)
            + drag * (drag_ahead + 0.5 * wj);
        mass_ahead += mj;
        drag_ahead += wj;
        let ds = hi - lo;
        let mut slope = [0.0; MAX_MODES];
        for i in 0..n {
            slope[i] = lerp(sa.slope_mid[i][j], sb.slope_mid[i][j], f);
        }
        for i in 0..n {
            for l in 0..n {
                out[i][l] += compression * slope[i] * slope[l] * ds;
            }
        }
    }
    out
}
