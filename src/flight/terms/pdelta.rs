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
//! [`crate::flight::bending_moments`] sums: the same axial loads at their lateral offsets.
//! In the pitch equation the drag acts at the cone's deflection u_D = sum q_i f_i / a_0 (the
//! cone's normal-force-weighted mean deflection): the moment D u_D = D sum q_i F_i, with F_i
//! the cone's influence coefficient sum w phi_i. `docs/equations.md` ("P-delta") derives it.

use crate::flight::ElasticState;
use crate::vehicle::ModalMatrix;
use crate::vehicle::VehicleAt;
use crate::vehicle::MAX_MODES;

/// The geometric stiffness G_il = int P(s) phi_i'(s) phi_l'(s) ds (N/m) of the free modes
/// at `at`, for the axial specific force a_x (m/s^2) and the drag D (N) given as
/// `(a_x, D)`; the slosh masses of every tank count in the compression below their stations.
/// Midpoint rule over the vehicle's grid, evaluated from the interval's polynomial terms
/// ([`crate::vehicle::IntervalTerms`]).
#[inline(always)]
pub fn geometric_stiffness(
    at: &VehicleAt,
    modes: usize,
    (axial_specific_force, drag): (f64, f64),
) -> ModalMatrix {
    let mut out = [[0.0; MAX_MODES]; MAX_MODES];
    if modes == 0 {
        return out;
    }
    let (t, f, ax) = (at.interval(), at.weight, axial_specific_force);
    let mids = &at.vehicle.grid.mids;
    // G is symmetric (its terms are, exactly): the upper triangle, mirrored
    let (m, d) = (&t.mass, &t.drag);
    for i in 0..modes {
        for l in i..modes {
            out[i][l] = ax * (m[0][i][l] + f * (m[1][i][l] + f * (m[2][i][l] + f * m[3][i][l])))
                + drag * (d[0][i][l] + f * (d[1][i][l] + f * d[2][i][l]));
        }
    }
    let step = at.vehicle.grid.mid_step_m;
    for k in 0..at.vehicle.tanks.len() {
        let (sk, mk) = (at.slosh_station[k], at.slosh_mass[k]);
        // the segments whose midpoints lie below the slosh mass
        let p = &t.prefix[crate::numerics::count_below(mids, sk, step)];
        for i in 0..modes {
            for l in i..modes {
                out[i][l] += ax * mk * (p[0][i][l] + f * (p[1][i][l] + f * p[2][i][l]));
            }
        }
    }
    for i in 0..modes {
        for l in 0..i {
            out[i][l] = out[l][i];
        }
    }
    out
}

/// The pitching moment of the drag acting at the cone's elastic deflection, D sum q_i F_i
/// (N m), with F_i the cone's influence coefficient sum w phi_i.
pub fn drag_moment(at: &VehicleAt, drag: f64, el: &ElasticState) -> f64 {
    let mut m = 0.0;
    for i in 0..el.modes {
        m += drag * el.q[i] * at.of(|s| s.aero[0].f[i][0]);
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::lerp;
    use crate::vehicle::Vehicle;

    /// The midpoint rule summed segment by segment, the compression swept from the nose:
    /// the oracle of the polynomial form.
    fn direct(at: &VehicleAt, n: usize, ax: f64, drag: f64) -> ModalMatrix {
        let v = at.vehicle;
        let g = &v.grid;
        let mut out = [[0.0; MAX_MODES]; MAX_MODES];
        let (mut mass_ahead, mut drag_ahead) = (0.0, 0.0);
        for j in (0..g.len()).rev() {
            let s = at.segment(j);
            let mid = g.mids[j];
            let mut concentrated: f64 = v
                .point_masses
                .iter()
                .filter(|p| p.station_m > mid)
                .map(|p| p.mass_kg)
                .sum();
            for k in 0..v.tanks.len() {
                if at.slosh_station[k] > mid {
                    concentrated += at.slosh_mass[k];
                }
            }
            let p = ax * (mass_ahead + 0.5 * s.mass_kg + concentrated)
                + drag * (drag_ahead + 0.5 * g.cone_weight[j]);
            mass_ahead += s.mass_kg;
            drag_ahead += g.cone_weight[j];
            for i in 0..n {
                for l in 0..n {
                    out[i][l] += p * s.slope[i] * s.slope[l] * (g.edges[j + 1] - g.edges[j]);
                }
            }
        }
        out
    }

    #[test]
    fn the_polynomial_terms_equal_the_midpoint_sum_at_any_time() {
        let v = Vehicle::default_booster();
        for t in [0.0, 3.7, 41.2, 77.77, 119.0, v.burn_time_s, 1e4] {
            let at = v.at(t);
            let n = at.modes;
            let (a, b) = (
                direct(&at, n, 23.5, 4.1e5),
                geometric_stiffness(&at, n, (23.5, 4.1e5)),
            );
            for i in 0..n {
                for l in 0..n {
                    let scale = a[i][i].abs().max(a[l][l].abs());
                    assert!(
                        (a[i][l] - b[i][l]).abs() <= 1e-12 * scale,
                        "t = {t}: G[{i}][{l}] {} direct, {} polynomial",
                        a[i][l],
                        b[i][l]
                    );
                }
            }
        }
        assert_eq!(lerp(1.0, 3.0, 0.25), 1.5);
    }
}
