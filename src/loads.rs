//! Loads: the bending moment and shear along the body by force summation, and the bending
//! moment by the mode-displacement sum as a check.
//!
//! At station s_b the bending moment is the moment about the deflected centreline point
//! (s_b, u(s_b)) of every force on the part forward of it: the aerodynamic normal force,
//! the lateral inertia and gravity of the non-sloshing mass, the slosh masses, the own
//! pitch inertia of the point masses, and the axial loads (the axial inertia and gravity of
//! every mass, and the drag on the nose cone) acting at their elastic deflection (P-delta):
//!
//! BM(s_b) = sum_{s_j > s_b} { (s_j - s_b) [n_j - m_j (a_y(s_j) + g cos theta)]
//!                             + (m_j a_xl + D_j) (u_j - u(s_b)) }
//!         + sum_{s_k > s_b} { (s_k - s_b) [-m_k (a_y(s_k) + xi_k'' + g cos theta)]
//!                             + m_k a_xl (y_k - u(s_b)) }
//!         - sum_{s_p > s_b} I_p theta''
//!
//! with a_y(s) = v' + theta' u + theta'' (s - x_cg) + sum phi_i(s) q_i'' the lateral
//! acceleration of the centreline, a_xl = u' - theta' v + g sin(theta) the axial load per
//! unit mass (the axial specific force), u_j the elastic deflection and D_j the drag on
//! segment j (the drag spread over the cone like its normal force). The thrust acts at the
//! gimbal, s = 0, outside every sum: the free-end balance is BM(0) = 0 and
//! V(0) = T sin(psi) (the shear V(s_b) = sum of the lateral forces ahead). Positive BM is the
//! moment of a +y force ahead of the station (it bends the nose toward +y; EI u'' > 0). The
//! mode-displacement sum BM(s) = sum q_i EI(s) phi_i''(s) converges much more slowly with
//! the number of modes.

use crate::dynamics::{lerp, Evaluation, Model, StateLayout};
use crate::vehicle::MAX_MODES;

/// The bending moment at every segment edge, two ways, and the shear force.
#[derive(Debug, Clone, PartialEq)]
pub struct BendingMoments {
    /// By force summation (N m), at the grid edges.
    pub force_summation_n_m: Vec<f64>,
    /// By the mode-displacement sum (N m), at the grid edges.
    pub mode_displacement_n_m: Vec<f64>,
    /// Shear force V(s_b) by force summation (N, the sum of the body-lateral forces forward
    /// of each grid edge, +y positive); at the gimbal it balances the lateral thrust.
    pub shear_force_n: Vec<f64>,
}

/// One concentrated load of the summation: station s (m), lateral force (N), couple (N m),
/// axial compressive load (N, aft positive) and the lateral position it acts at (m).
struct Item {
    station: f64,
    lateral: f64,
    couple: f64,
    axial: f64,
    offset: f64,
}

/// The bending-moment distribution of `model` at state `x`, given the evaluation `ev` of
/// the same (t, x) (which carries the accelerations).
pub fn bending_moments(model: &Model, ev: &Evaluation, x: &[f64]) -> BendingMoments {
    let v = model.vehicle;
    let lay = model.layout;
    let (n, ns) = (lay.modes, lay.slosh);
    let prop_t = if model.options.thrust {
        ev.time_s.min(v.burn_time_s)
    } else {
        0.0
    };
    let (sa, sb, f) = v.snapshot_pair(prop_t);
    let p = &ev.props;
    let g = &v.grid;
    let xcg = p.cg_m;
    let u = x[StateLayout::U];
    let vv = x[StateLayout::V];
    let thd = x[StateLayout::THETA_DOT];
    let (sth, cth) = x[StateLayout::THETA].sin_cos();
    let acc = &ev.accel;
    let lat0 = acc[1] + thd * u; // v' + theta' u
    let thdd = acc[2];
    // the axial load per unit mass: axial acceleration plus gravity's axial component
    let axl = acc[0] - thd * vv + ev.gravity_m_s2 * sth;
    let qdd = |i: usize| acc[3 + i];
    let q = |i: usize| x[lay.q(i)];
    let qd = |i: usize| x[lay.q_dot(i)];
    let gc = ev.gravity_m_s2 * cth;
    let qs = ev.dynamic_pressure_pa * v.reference_area_m2();
    let inv_v = 1.0 / ev.airspeed_m_s.max(1.0);
    let aero_on = model.options.aerodynamics && ev.airspeed_m_s > 1e-6;
    let drag = if aero_on { ev.drag_n } else { 0.0 };

    // per segment: lateral force, axial compressive load, deflection and slope at the midpoint
    let mut seg_force = Vec::with_capacity(g.len());
    let mut seg_axial = Vec::with_capacity(g.len());
    let mut seg_u = Vec::with_capacity(g.len());
    let mut seg_slope = Vec::with_capacity(g.len());
    let mut items: Vec<Item> = Vec::with_capacity(8);
    for j in 0..g.len() {
        let s = g.mids[j];
        let mut phi = [0.0; MAX_MODES];
        let mut slope = [0.0; MAX_MODES];
        for i in 0..n {
            phi[i] = lerp(sa.phi_mid[i][j], sb.phi_mid[i][j], f);
            slope[i] = lerp(sa.slope_mid[i][j], sb.slope_mid[i][j], f);
        }
        let mut ay = lat0 + thdd * (s - xcg);
        let mut alpha = ev.alpha_total_rad - thd * (s - xcg) * inv_v;
        let (mut uj, mut sj) = (0.0, 0.0);
        for i in 0..n {
            ay += phi[i] * qdd(i);
            alpha += slope[i] * q(i) - phi[i] * qd(i) * inv_v;
            uj += phi[i] * q(i);
            sj += slope[i] * q(i);
        }
        let normal = if aero_on {
            qs * (ev.normal_force_slopes[0] * g.cone_weight[j]
                + ev.normal_force_slopes[1] * g.cylinder_weight[j])
                * alpha
        } else {
            0.0
        };
        let mj = lerp(sa.segment_mass_kg[j], sb.segment_mass_kg[j], f);
        seg_force.push(normal - mj * (ay + gc));
        seg_axial.push(mj * axl + drag * g.cone_weight[j]);
        seg_u.push(uj);
        seg_slope.push(sj);
    }
    for (pi, pm) in v.point_masses.iter().enumerate() {
        let mut ay = lat0 + thdd * (pm.station_m - xcg);
        let mut up = 0.0;
        for i in 0..n {
            let ph = lerp(sa.phi_point[pi][i], sb.phi_point[pi][i], f);
            ay += ph * qdd(i);
            up += ph * q(i);
        }
        items.push(Item {
            station: pm.station_m,
            lateral: -pm.mass_kg * (ay + gc),
            couple: -pm.pitch_inertia_kg_m2 * thdd,
            axial: pm.mass_kg * axl,
            offset: up,
        });
    }
    // slosh masses: free ones react through their springs; frozen ones ride with the
    // structure at their tank's deflection, their axial load carried there
    for k in 0..v.tanks.len() {
        let (mk, sk) = (p.slosh_mass[k], p.slosh_station[k]);
        let mut ay = lat0 + thdd * (sk - xcg);
        if k < ns {
            for i in 0..n {
                ay += p.slosh_phi[k][i] * qdd(i);
            }
            ay += acc[3 + n + k];
            items.push(Item {
                station: sk,
                lateral: -mk * (ay + gc),
                couple: 0.0,
                axial: mk * axl,
                offset: ev.slosh_lateral_m[k],
            });
        } else {
            // the tank's slosh mass is frozen
            let (a, b) = (&sa.slosh[k], &sb.slosh[k]);
            let (m2, s2) = (
                lerp(a.mass_kg, b.mass_kg, f),
                lerp(a.station_m, b.station_m, f),
            );
            // it rides with the structure (dynamics.rs keeps it in the modal equations):
            // the tank wall's deflection and acceleration, xi_k = 0
            let (mut y2, mut a2) = (0.0, lat0 + thdd * (s2 - xcg));
            for i in 0..n {
                let ph = lerp(a.phi[i], b.phi[i], f);
                y2 += ph * q(i);
                a2 += ph * qdd(i);
            }
            items.push(Item {
                station: s2,
                lateral: -m2 * (a2 + gc),
                couple: 0.0,
                axial: m2 * axl,
                offset: y2,
            });
        }
    }
    // the deflection at the edges: at the gimbal from the modes' values there, elsewhere
    // the mean of the Taylor estimates from the two neighbouring midpoints
    let ne = g.edges.len();
    let mut edge_u = vec![0.0; ne];
    for i in 0..n {
        edge_u[0] += p.gimbal[i][0] * q(i);
    }
    for e in 1..ne {
        let below = seg_u[e - 1] + seg_slope[e - 1] * (g.edges[e] - g.mids[e - 1]);
        edge_u[e] = if e < g.len() {
            0.5 * (below + seg_u[e] - seg_slope[e] * (g.mids[e] - g.edges[e]))
        } else {
            below
        };
    }
    // sweep from the nose: segment j lies between edges j and j+1, its force at its midpoint
    let mut fs = vec![0.0; ne];
    let mut shear = vec![0.0; ne];
    let (mut force, mut first, mut axial, mut axial_u) = (0.0, 0.0, 0.0, 0.0);
    for e in (0..ne).rev() {
        if e < g.len() {
            force += seg_force[e];
            first += g.mids[e] * seg_force[e];
            axial += seg_axial[e];
            axial_u += seg_axial[e] * seg_u[e];
        }
        let (sb_, ub) = (g.edges[e], edge_u[e]);
        let mut m = first - sb_ * force + axial_u - ub * axial;
        let mut vs = force;
        for it in &items {
            if it.station > sb_ {
                m += (it.station - sb_) * it.lateral + it.couple + it.axial * (it.offset - ub);
                vs += it.lateral;
            }
        }
        fs[e] = m;
        shear[e] = vs;
    }

    let md = (0..g.edges.len())
        .map(|e| {
            let mut m = 0.0;
            for i in 0..n {
                m += q(i) * lerp(sa.curvature_edge[i][e], sb.curvature_edge[i][e], f);
            }
            m * sa.ei_edge[e]
        })
        .collect();
    BendingMoments {
        force_summation_n_m: fs,
        mode_displacement_n_m: md,
        shear_force_n: shear,
    }
}

/// The value of a distribution given at `edges` at station `s`, linearly interpolated.
pub fn at_station(edges: &[f64], values: &[f64], s: f64) -> f64 {
    let j = edges.partition_point(|&e| e <= s).clamp(1, edges.len() - 1);
    let (e0, e1) = (edges[j - 1], edges[j]);
    let w = ((s - e0) / (e1 - e0)).clamp(0.0, 1.0);
    values[j - 1] + w * (values[j] - values[j - 1])
}
