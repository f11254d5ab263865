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

use super::aerodynamics::{inverse_airspeed_of, local_angle_of_attack};
use super::model::Evaluation;
use super::state::AccelerationLayout;
use crate::vehicle::at::VehicleAt;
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

/// The loads a flight sample keeps: the force-summation distribution and the moments at the
/// load station both ways.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleLoads {
    /// By force summation (N m), at the grid edges.
    pub distribution_n_m: Vec<f64>,
    /// By force summation at the load station (N m).
    pub at_station_n_m: f64,
    /// By the mode-displacement sum at the load station (N m).
    pub modal_at_station_n_m: f64,
}

/// One concentrated load of the summation: station s (m), lateral force (N), couple (N m),
/// axial compressive load (N, aft positive) and the lateral position it acts at (m).
#[derive(Debug, Clone, Copy, Default)]
struct Item {
    station: f64,
    lateral: f64,
    couple: f64,
    axial: f64,
    offset: f64,
}

/// The accelerations and loadings every mass element sees at one evaluation.
struct Field {
    /// v' + theta' u (m/s^2).
    lat0: f64,
    /// theta'' (rad/s^2).
    thdd: f64,
    /// The axial load per unit mass, u' - theta' v + g sin(theta) (m/s^2).
    axl: f64,
    /// g cos(theta) (m/s^2).
    gc: f64,
}

impl Field {
    fn of(ev: &Evaluation) -> Field {
        let (r, acc) = (&ev.rigid, &ev.accel);
        let (sth, cth) = r.theta.sin_cos();
        Field {
            lat0: acc[AccelerationLayout::V] + r.theta_dot * r.u,
            thdd: acc[AccelerationLayout::THETA],
            axl: acc[AccelerationLayout::U] - r.theta_dot * r.v + ev.gravity_m_s2 * sth,
            gc: ev.gravity_m_s2 * cth,
        }
    }

    /// The lateral acceleration of the centreline at lever `lever` = s - x_cg, with the
    /// modes' shapes `phi` there (the elastic part from the modal accelerations).
    #[inline]
    fn lateral(&self, ev: &Evaluation, lever: f64, phi: &[f64]) -> f64 {
        let acc = ev.elastic_accelerations();
        let mut ay = self.lat0 + self.thdd * lever;
        for i in 0..ev.elastic.modes {
            ay += phi[i] * acc.0[i];
        }
        ay
    }
}

/// The per-segment loads: lateral force, axial compressive load, deflection and slope at the
/// midpoint, written into `seg` ([force, axial, u, slope] per segment).
fn segment_loads(ev: &Evaluation, fld: &Field, seg: &mut [[f64; 4]]) {
    // the mode count as a constant, so that the per-segment loops unroll
    match ev.elastic.modes {
        0 => segment_loads_n::<0>(ev, fld, seg),
        1 => segment_loads_n::<1>(ev, fld, seg),
        2 => segment_loads_n::<2>(ev, fld, seg),
        3 => segment_loads_n::<3>(ev, fld, seg),
        4 => segment_loads_n::<4>(ev, fld, seg),
        _ => segment_loads_n::<MAX_MODES>(ev, fld, seg),
    }
}

/// [`segment_loads`] with `N` free modes.
fn segment_loads_n<const N: usize>(ev: &Evaluation, fld: &Field, seg: &mut [[f64; 4]]) {
    let at = &ev.vehicle_at;
    let g = &at.vehicle.grid;
    let el = &ev.elastic;
    let xcg = at.cg_m;
    let qs = ev.dynamic_pressure_pa * at.vehicle.reference_area_m2();
    let inv_v = inverse_airspeed_of(ev.airspeed_m_s);
    let [c_cone, c_cyl] = ev.normal_force_slopes;
    let terms = at.interval();
    let qdd = ev.elastic_accelerations().0;
    let (alpha_t, thd) = (ev.alpha_total_rad, ev.rigid.theta_dot);
    for (j, out) in seg.iter_mut().enumerate() {
        let s = terms.segment(j, at.weight, N);
        let lever = g.mids[j] - xcg;
        let mut ay = fld.lat0 + fld.thdd * lever;
        let alpha = local_angle_of_attack(
            (alpha_t, thd, inv_v),
            lever,
            (&s.phi, &s.slope),
            (&el.q, &el.q_dot),
            N,
        );
        let (mut uj, mut sj) = (0.0, 0.0);
        for i in 0..N {
            ay += s.phi[i] * qdd[i];
        }
        for i in 0..N {
            uj += s.phi[i] * el.q[i];
            sj += s.slope[i] * el.q[i];
        }
        let normal = qs * (c_cone * g.cone_weight[j] + c_cyl * g.cylinder_weight[j]) * alpha;
        *out = [
            normal - s.mass_kg * (ay + fld.gc),
            s.mass_kg * fld.axl + ev.drag_n * g.cone_weight[j],
            uj,
            sj,
        ];
    }
}

/// The concentrated loads: the point masses (their own pitch inertia as a couple) and the
/// slosh masses (free ones through their springs; frozen ones riding with the structure at
/// their tank's deflection, xi_k = 0), appended to `items`.
fn concentrated_loads(ev: &Evaluation, fld: &Field, items: &mut Vec<Item>) {
    let at = &ev.vehicle_at;
    let v = at.vehicle;
    let el = &ev.elastic;
    let xcg = at.cg_m;
    for (pi, pm) in v.point_masses.iter().enumerate() {
        let phi = at.point_phi(pi);
        let ay = fld.lateral(ev, pm.station_m - xcg, &phi);
        items.push(Item {
            station: pm.station_m,
            lateral: -pm.mass_kg * (ay + fld.gc),
            couple: -pm.pitch_inertia_kg_m2 * fld.thdd,
            axial: pm.mass_kg * fld.axl,
            offset: el.modal_sum(&phi),
        });
    }
    let acc = ev.elastic_accelerations();
    for k in 0..v.tanks.len() {
        let (mk, sk) = (at.slosh_mass[k], at.slosh_station[k]);
        let mut ay = fld.lateral(ev, sk - xcg, &at.slosh_phi[k]);
        // a free mass adds its own acceleration; a frozen one rides with the tank wall
        let offset = if k < el.slosh {
            ay += acc.1[k];
            ev.slosh_lateral_m[k]
        } else {
            el.modal_sum(&at.slosh_phi[k])
        };
        items.push(Item {
            station: sk,
            lateral: -mk * (ay + fld.gc),
            couple: 0.0,
            axial: mk * fld.axl,
            offset,
        });
    }
}

/// The elastic deflection at the grid edges: at the gimbal from the modes' values there,
/// elsewhere the mean of the Taylor estimates from the two neighbouring midpoints.
fn edge_deflection(at: &VehicleAt, ev: &Evaluation, seg: &[[f64; 4]], e: usize) -> f64 {
    let g = &at.vehicle.grid;
    if e == 0 {
        return ev.elastic.gimbal_deflection_m;
    }
    let below = seg[e - 1][2] + seg[e - 1][3] * (g.edges[e] - g.mids[e - 1]);
    if e < g.len() {
        0.5 * (below + seg[e][2] - seg[e][3] * (g.mids[e] - g.edges[e]))
    } else {
        below
    }
}

/// The force-summation bending moment and the shear at every grid edge, written into
/// `moment` and `shear`, swept from the nose: segment j lies between edges j and j+1, its
/// force at its midpoint.
fn force_summation(ev: &Evaluation, moment: &mut [f64], mut shear: Option<&mut [f64]>) {
    let at = &ev.vehicle_at;
    let g = &at.vehicle.grid;
    let fld = Field::of(ev);
    let mut seg = vec![[0.0; 4]; g.len()];
    segment_loads(ev, &fld, &mut seg);
    let mut items = Vec::with_capacity(at.vehicle.point_masses.len() + at.vehicle.tanks.len());
    concentrated_loads(ev, &fld, &mut items);
    // from the nose down: each concentrated load joins the sums once the sweep passes it
    items.sort_by(|a, b| b.station.total_cmp(&a.station));
    let ne = g.edges.len();
    let (mut force, mut first, mut axial, mut axial_u) = (0.0, 0.0, 0.0, 0.0);
    let mut ahead = ItemSums::default();
    let mut next_item = 0;
    for e in (0..ne).rev() {
        if e < g.len() {
            let [f, a, u, _] = seg[e];
            force += f;
            first += g.mids[e] * f;
            axial += a;
            axial_u += a * u;
        }
        let (sb, ub) = (g.edges[e], edge_deflection(at, ev, &seg, e));
        while next_item < items.len() && items[next_item].station > sb {
            ahead.add(&items[next_item]);
            next_item += 1;
        }
        moment[e] = first - sb * force + axial_u - ub * axial + ahead.moment(sb, ub);
        if let Some(s) = shear.as_deref_mut() {
            s[e] = force + ahead.lateral;
        }
    }
}

/// The running sums of the concentrated loads ahead of a station: their moment about the
/// deflected station (s_b, u_b) is sum s_k F_k - s_b sum F_k + sum C_k
/// + sum P_k y_k - u_b sum P_k.
#[derive(Debug, Default)]
struct ItemSums {
    lateral: f64,
    station_lateral: f64,
    couple: f64,
    axial: f64,
    axial_offset: f64,
}

impl ItemSums {
    fn add(&mut self, it: &Item) {
        self.lateral += it.lateral;
        self.station_lateral += it.station * it.lateral;
        self.couple += it.couple;
        self.axial += it.axial;
        self.axial_offset += it.axial * it.offset;
    }

    fn moment(&self, sb: f64, ub: f64) -> f64 {
        self.station_lateral - sb * self.lateral + self.couple + self.axial_offset - ub * self.axial
    }
}

/// The mode-displacement bending moment sum_i q_i EI(s_e) phi_i''(s_e) at grid edge `e`.
fn mode_displacement(ev: &Evaluation, e: usize) -> f64 {
    let at = &ev.vehicle_at;
    let mut m = 0.0;
    for i in 0..ev.elastic.modes {
        m += ev.elastic.q[i] * at.curvature_edge(i, e);
    }
    m * at.before.ei_edge[e]
}

/// The bending-moment distribution and the shear of the evaluation `ev` (which carries the
/// vehicle at its time, the state and the accelerations).
pub fn bending_moments(ev: &Evaluation) -> BendingMoments {
    let ne = ev.vehicle_at.vehicle.grid.edges.len();
    let mut fs = vec![0.0; ne];
    let mut shear = vec![0.0; ne];
    force_summation(ev, &mut fs, Some(&mut shear));
    BendingMoments {
        force_summation_n_m: fs,
        mode_displacement_n_m: (0..ne).map(|e| mode_displacement(ev, e)).collect(),
        shear_force_n: shear,
    }
}

/// The loads a flight sample keeps ([`SampleLoads`]) at the load station `station_m` (m).
pub fn sample_loads(ev: &Evaluation, station_m: f64) -> SampleLoads {
    let edges = &ev.vehicle_at.vehicle.grid.edges;
    let mut fs = vec![0.0; edges.len()];
    force_summation(ev, &mut fs, None);
    let (j, w) = station_weight(edges, station_m);
    let (m0, m1) = (mode_displacement(ev, j - 1), mode_displacement(ev, j));
    SampleLoads {
        at_station_n_m: crate::interpolation::lerp(fs[j - 1], fs[j], w),
        modal_at_station_n_m: crate::interpolation::lerp(m0, m1, w),
        distribution_n_m: fs,
    }
}

/// The edge interval [j - 1, j] holding station `s` and the weight of edge j.
fn station_weight(edges: &[f64], s: f64) -> (usize, f64) {
    let j = edges.partition_point(|&e| e <= s).clamp(1, edges.len() - 1);
    let (e0, e1) = (edges[j - 1], edges[j]);
    (j, ((s - e0) / (e1 - e0)).clamp(0.0, 1.0))
}

/// The value of a distribution given at `edges` at station `s`, linearly interpolated.
pub fn at_station(edges: &[f64], values: &[f64], s: f64) -> f64 {
    let (j, w) = station_weight(edges, s);
    crate::interpolation::lerp(values[j - 1], values[j], w)
}
