//! Loads: the bending moment along the body by force summation, and by the
//! mode-displacement sum as a check.
//!
//! At station s_b the bending moment is the moment about s_b of every force on the part
//! forward of it (aerodynamic normal force, lateral inertia and gravity of the
//! non-sloshing mass, the spring forces of the slosh masses, their axial couples):
//!
//! BM(s_b) = sum_{s_j > s_b} (s_j - s_b) [n_j - m_j (a_y(s_j) + g cos theta)]
//!         + sum_{s_k > s_b} { (s_k - s_b) [-m_k (a_y(s_k) + xi_k'' + g cos theta)] + m_k a_x y_k }
//!
//! with a_y(s) = v' + theta' u + theta'' (s - x_cg) + sum phi_i(s) q_i'' the lateral
//! acceleration of the centreline. Positive BM is the moment of a +y force ahead of the
//! station (it bends the nose toward +y; EI u'' > 0). The mode-displacement sum
//! BM(s) = sum q_i EI(s) phi_i''(s) converges much more slowly with the number of modes.

use crate::dynamics::{lerp, Evaluation, Model, StateLayout};
use crate::vehicle::MAX_MODES;

/// The bending moment at every segment edge, two ways.
#[derive(Debug, Clone, PartialEq)]
pub struct BendingMoments {
    /// By force summation (N m), at the grid edges.
    pub force_summation_n_m: Vec<f64>,
    /// By the mode-displacement sum (N m), at the grid edges.
    pub mode_displacement_n_m: Vec<f64>,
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
    let thd = x[StateLayout::THETA_DOT];
    let cth = x[StateLayout::THETA].cos();
    let acc = &ev.accel;
    let lat0 = acc[1] + thd * u; // v' + theta' u
    let thdd = acc[2];
    let qdd = |i: usize| acc[3 + i];
    let q = |i: usize| x[lay.q(i)];
    let qd = |i: usize| x[lay.q_dot(i)];
    let gc = ev.gravity_m_s2 * cth;
    let qs = ev.dynamic_pressure_pa * v.reference_area_m2();
    let inv_v = 1.0 / ev.airspeed_m_s.max(1.0);
    let aero_on = model.options.aerodynamics && ev.airspeed_m_s > 1e-6;

    // (station, lateral force) items and (station, couple) items
    let mut seg_force = Vec::with_capacity(g.len());
    // concentrated items: (station, lateral force, couple)
    let mut items: Vec<(f64, f64, f64)> = Vec::with_capacity(8);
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
        for i in 0..n {
            ay += phi[i] * qdd(i);
            alpha += slope[i] * q(i) - phi[i] * qd(i) * inv_v;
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
    }
    for (pi, pm) in v.point_masses.iter().enumerate() {
        let mut ay = lat0 + thdd * (pm.station_m - xcg);
        for i in 0..n {
            ay += lerp(sa.phi_point[pi][i], sb.phi_point[pi][i], f) * qdd(i);
        }
        items.push((pm.station_m, -pm.mass_kg * (ay + gc), 0.0));
    }
    // slosh masses: free ones react through their springs; frozen ones ride with the structure
    for k in 0..v.tanks.len() {
        let (mk, sk) = (p.slosh_mass[k], p.slosh_station[k]);
        let mut ay = lat0 + thdd * (sk - xcg);
        if k < ns {
            for i in 0..n {
                ay += p.slosh_phi[k][i] * qdd(i);
            }
            ay += acc[3 + n + k];
            let couple = mk * ev.axial_specific_force_m_s2 * ev.slosh_lateral_m[k];
            items.push((sk, -mk * (ay + gc), couple));
        } else {
            // rigid flight: the tank's slosh mass is at its neutral position
            let (a, b) = (&sa.slosh[k], &sb.slosh[k]);
            let (m2, s2) = (
                lerp(a.mass_kg, b.mass_kg, f),
                lerp(a.station_m, b.station_m, f),
            );
            items.push((s2, -m2 * (lat0 + thdd * (s2 - xcg) + gc), 0.0));
        }
    }
    // sweep from the nose: segment j lies between edges j and j+1, its force at its midpoint
    let ne = g.edges.len();
    let mut fs = vec![0.0; ne];
    let (mut force, mut first) = (0.0, 0.0);
    for e in (0..ne).rev() {
        if e < g.len() {
            force += seg_force[e];
            first += g.mids[e] * seg_force[e];
        }
        let sb_ = g.edges[e];
        let mut m = first - sb_ * force;
        for &(s, fo, c) in &items {
            if s > sb_ {
                m += (s - sb_) * fo + c;
            }
        }
        fs[e] = m;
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
    }
}

/// The value of a distribution given at `edges` at station `s`, linearly interpolated.
pub fn at_station(edges: &[f64], values: &[f64], s: f64) -> f64 {
    let j = edges.partition_point(|&e| e <= s).clamp(1, edges.len() - 1);
    let (e0, e1) = (edges[j - 1], edges[j]);
    let w = ((s - e0) / (e1 - e0)).clamp(0.0, 1.0);
    values[j - 1] + w * (values[j] - values[j - 1])
}
