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

use super::model::Evaluation;
use super::state::AccelerationLayout;
use super::terms::aerodynamics::{inverse_airspeed_of, local_angle_of_attack, with_modes};
use crate::numerics::{Lane, Pair};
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
    /// The axial compressive load P(s) at the grid edges (N, compression positive): the
    /// axial inertia and gravity of every mass forward of the edge and the drag on the part
    /// of the nose cone forward of it, sum (m_j a_xl + D_j); 0 at the nose tip, T cos(delta)
    /// (the thrust's axial component) at the gimbal.
    pub axial_load_n: Vec<f64>,
    /// By force summation at the load station (N m).
    pub at_station_n_m: f64,
    /// By the mode-displacement sum at the load station (N m).
    pub modal_at_station_n_m: f64,
    /// The largest elastic slope along the body, |u'(s_j)| = |sum phi_i'(s_j) q_i| at the
    /// segment midpoints (rad).
    pub peak_elastic_slope_rad: f64,
    /// The largest bending moment along the body |M| (N m).
    pub peak_moment_n_m: f64,
    /// The largest extreme-fibre strain r |M| / EI along the body (edges without a
    /// positive EI left out).
    pub peak_strain: f64,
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
        let (sth, cth) = ev.sin_cos_theta;
        Field {
            lat0: acc[AccelerationLayout::V] + r.theta_dot * r.u,
            thdd: acc[AccelerationLayout::THETA],
            axl: acc[AccelerationLayout::U] - r.theta_dot * r.v + ev.gravity_m_s2 * sth
                - ev.other_plane_axial_m_s2,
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

/// The per-segment loads of one evaluation, one value per segment in each column.
#[derive(Debug, Default)]
struct SegmentLoads {
    /// Lateral force (N, +y).
    force: Vec<f64>,
    /// Axial compressive load (N).
    axial: Vec<f64>,
    /// Elastic deflection at the midpoint u_j (m).
    deflection: Vec<f64>,
    /// Elastic slope at the midpoint u'_j (rad).
    slope: Vec<f64>,
    /// Elastic deflection at the grid edges (m), one more than the segments.
    edge_deflection: Vec<f64>,
    /// The extra local angle of attack of gust penetration at the midpoint Delta alpha_j
    /// (rad; zero without it).
    extra_alpha: Vec<f64>,
}

impl SegmentLoads {
    /// The columns sized for `n` segments (their values overwritten by [`segment_loads`]).
    fn resize(&mut self, n: usize) {
        for c in [
            &mut self.force,
            &mut self.axial,
            &mut self.deflection,
            &mut self.slope,
            &mut self.extra_alpha,
        ] {
            c.resize(n, 0.0);
        }
        self.edge_deflection.resize(n + 1, 0.0);
    }
}

/// The extra local angles of gust penetration at the segment midpoints of the evaluation
/// `ev`, written into `out` (one per segment; zero where there is none).
fn extra_angles(ev: &Evaluation, out: &mut [f64]) {
    match &ev.penetration {
        Some(pen) => {
            let g = &ev.vehicle_at.vehicle.grid;
            pen.write_extra_angles(&g.mids, ev.vehicle_at.cg_m, out);
        }
        None => out.fill(0.0),
    }
}

/// The local angle of attack alpha(s_j) (rad) at every segment midpoint of the evaluation
/// `ev`: the reference point's alpha_t, the pitch rate's and the structure's terms and the
/// extra angle of gust penetration, as the normal force n_j = q S C_N_alpha w_j alpha(s_j)
/// takes it in the loads and the equations of motion.
pub fn local_angles_of_attack(ev: &Evaluation) -> Vec<f64> {
    let at = &ev.vehicle_at;
    let g = &at.vehicle.grid;
    let n = g.len();
    let mut alpha = vec![0.0; n];
    extra_angles(ev, &mut alpha);
    let modes = ev.elastic.modes;
    let inv_v = inverse_airspeed_of(ev.airspeed_m_s);
    for (j, a) in alpha.iter_mut().enumerate() {
        let seg = at.segment(j);
        *a += local_angle_of_attack(
            (ev.alpha_total_rad, ev.rigid.theta_dot, inv_v),
            g.mids[j] - at.cg_m,
            (&seg.phi, &seg.slope),
            (&ev.elastic.q, &ev.elastic.q_dot),
            modes,
        );
    }
    alpha
}

/// The per-segment loads: lateral force, axial compressive load, deflection and slope at the
/// midpoint, written into `seg` (its extra angles of gust penetration filled in already).
fn segment_loads(ev: &Evaluation, fld: &Field, seg: &mut SegmentLoads) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor has AVX2, checked just above.
        unsafe { segment_loads_avx2(ev, fld, seg) };
        return;
    }
    segment_loads_any(ev, fld, seg);
}

/// [`segment_loads`] compiled for AVX2 (four segments a vector instead of two). The same
/// operations on each segment in the same order (no fused multiply-adds): the same values
/// to the bit.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn segment_loads_avx2(ev: &Evaluation, fld: &Field, seg: &mut SegmentLoads) {
    segment_loads_any(ev, fld, seg);
}

/// [`segment_loads`] for any processor.
#[inline(always)]
fn segment_loads_any(ev: &Evaluation, fld: &Field, seg: &mut SegmentLoads) {
    // the mode count as a constant, so that the per-segment loops unroll
    with_modes!(ev.elastic.modes, N => segment_loads_n::<N>(ev, fld, seg))
}

/// [`segment_loads`] with `N` free modes: segment by segment over the interval's columns
/// (contiguous, so that the loop vectorizes).
#[inline(always)]
fn segment_loads_n<const N: usize>(ev: &Evaluation, fld: &Field, seg: &mut SegmentLoads) {
    let at = &ev.vehicle_at;
    let g = &at.vehicle.grid;
    let el = &ev.elastic;
    let xcg = at.cg_m;
    let qs = ev.dynamic_pressure_pa * at.vehicle.reference_area_m2();
    let inv_v = inverse_airspeed_of(ev.airspeed_m_s);
    let [c_cone, c_cyl] = ev.normal_force_slopes;
    let cols = &at.interval().segments;
    let f = at.weight;
    let qdd = ev.elastic_accelerations().0;
    let (alpha_t, thd) = (ev.alpha_total_rad, ev.rigid.theta_dot);
    let n = g.len();
    let (mids, cone, cyl) = (&g.mids[..n], &g.cone_weight[..n], &g.cylinder_weight[..n]);
    let extra = &seg.extra_alpha[..n];
    let (m0, m1) = (&cols.mass[0][..n], &cols.mass[1][..n]);
    let phi: [[&[f64]; 2]; N] =
        std::array::from_fn(|i| [&cols.phi[i][0][..n], &cols.phi[i][1][..n]]);
    let slope: [[&[f64]; 2]; N] =
        std::array::from_fn(|i| [&cols.slope[i][0][..n], &cols.slope[i][1][..n]]);
    let out = (
        &mut seg.force[..n],
        &mut seg.axial[..n],
        &mut seg.deflection[..n],
        &mut seg.slope[..n],
    );
    for j in 0..n {
        let mass = m0[j] + f * m1[j];
        let mut phi_j = [0.0; MAX_MODES];
        let mut slope_j = [0.0; MAX_MODES];
        for i in 0..N {
            phi_j[i] = phi[i][0][j] + f * phi[i][1][j];
            slope_j[i] = slope[i][0][j] + f * slope[i][1][j];
        }
        let lever = mids[j] - xcg;
        let mut ay = fld.lat0 + fld.thdd * lever;
        let alpha = local_angle_of_attack(
            (alpha_t, thd, inv_v),
            lever,
            (&phi_j, &slope_j),
            (&el.q, &el.q_dot),
            N,
        ) + extra[j];
        let (mut uj, mut sj) = (0.0, 0.0);
        for i in 0..N {
            ay += phi_j[i] * qdd[i];
        }
        for i in 0..N {
            uj += phi_j[i] * el.q[i];
            sj += slope_j[i] * el.q[i];
        }
        let normal = qs * (c_cone * cone[j] + c_cyl * cyl[j]) * alpha;
        out.0[j] = normal - mass * (ay + fld.gc);
        out.1[j] = mass * fld.axl + ev.drag_n * cone[j];
        out.2[j] = uj;
        out.3[j] = sj;
    }
}

/// The concentrated loads: the point masses (their own pitch inertia as a couple) and the
/// slosh masses (free ones through their springs; frozen ones riding with the structure at
/// their tank's deflection, xi_k = 0), appended to `items`.
#[inline(always)]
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

/// The elastic deflection at the grid edges, written into `seg.edge_deflection`: at the
/// gimbal from the modes' values there, elsewhere the mean of the Taylor estimates from the
/// two neighbouring midpoints (at the nose, from the one below).
#[inline(always)]
fn edge_deflections(ev: &Evaluation, seg: &mut SegmentLoads) {
    let g = &ev.vehicle_at.vehicle.grid;
    let n = g.len();
    let (u, sl) = (&seg.deflection[..n], &seg.slope[..n]);
    let (edges, mids) = (&g.edges[..n + 1], &g.mids[..n]);
    let out = &mut seg.edge_deflection[..n + 1];
    out[0] = ev.elastic.gimbal_deflection_m;
    for e in 1..n {
        let below = u[e - 1] + sl[e - 1] * (edges[e] - mids[e - 1]);
        out[e] = 0.5 * (below + u[e] - sl[e] * (mids[e] - edges[e]));
    }
    if n > 0 {
        out[n] = u[n - 1] + sl[n - 1] * (edges[n] - mids[n - 1]);
    }
}

/// The per-sample working arrays of [`force_summation`] (one set per thread, so that the
/// 15,000 samples of a flight do not allocate them 15,000 times), for up to two planes.
#[derive(Default)]
struct Scratch {
    /// The per-segment loads, plane by plane.
    segments: [SegmentLoads; 2],
    /// The concentrated loads, plane by plane.
    items: [Vec<Item>; 2],
}

thread_local! {
    static SCRATCH: std::cell::RefCell<Scratch> = std::cell::RefCell::new(Scratch::default());
}

/// The force-summation bending moment at every grid edge of `L` planes (T = f64 and L = 1,
/// or T = [`Pair`] and L = 2: one evaluation each, `evs`, plane p's written into
/// `moments[p]`), swept from the nose: segment j lies between edges j and j+1, its force at
/// its midpoint. The first plane's shear and axial compressive load are written where asked
/// for. The extra angles of gust penetration are the evaluations' own
/// ([`Penetration::write_extra_angles`](super::terms::penetration::Penetration::write_extra_angles)),
/// or plane p's lane p of `kept` where given (the angles the evaluation's pass took,
/// [`Model::evaluate_keeping_angles`](super::Model::evaluate_keeping_angles), one per
/// segment). Returns the first plane's largest elastic slope |u'| at the midpoints (rad),
/// and with two planes the largest resultant slope |(u'_pitch, u'_yaw)| (with one, the
/// first's again).
fn force_summation<T: Lane, const L: usize>(
    evs: [&Evaluation; L],
    moments: [&mut [f64]; L],
    (shear, axial): (Option<&mut [f64]>, Option<&mut [f64]>),
    kept: Option<&[(f64, f64)]>,
) -> (f64, f64) {
    SCRATCH.with(|cell| {
        let mut scratch = cell.borrow_mut();
        let Scratch { segments, items } = &mut *scratch;
        let n = evs[0].vehicle_at.vehicle.grid.len();
        for (seg, it) in segments.iter_mut().zip(items.iter_mut()).take(L) {
            seg.resize(n);
            it.clear();
        }
        let (segs, items) = (&mut segments[..L], &mut items[..L]);
        for (p, seg) in segs.iter_mut().enumerate() {
            match kept {
                Some(kept) => {
                    for (a, k) in seg.extra_alpha.iter_mut().zip(kept) {
                        *a = if p == 0 { k.0 } else { k.1 };
                    }
                }
                None => extra_angles(evs[p], &mut seg.extra_alpha),
            }
        }
        sweep::<T, L>(evs, moments, (shear, axial), segs, items)
    })
}

/// [`force_summation`] with its working arrays (`segs` sized to the grid and holding the
/// extra angles, `items` empty),
/// a plane's in each entry. The planes' sums are swept side by side in the lanes of `T`,
/// each plane's to the bit what it would be alone (the same operations in the same order).
/// Returns the slopes [`force_summation`] returns.
fn sweep<T: Lane, const L: usize>(
    evs: [&Evaluation; L],
    moments: [&mut [f64]; L],
    (mut shear, mut axial_out): (Option<&mut [f64]>, Option<&mut [f64]>),
    segs: &mut [SegmentLoads],
    items: &mut [Vec<Item>],
) -> (f64, f64) {
    let g = &evs[0].vehicle_at.vehicle.grid;
    for p in 0..L {
        let fld = Field::of(evs[p]);
        segment_loads(evs[p], &fld, &mut segs[p]);
        edge_deflections(evs[p], &mut segs[p]);
        concentrated_loads(evs[p], &fld, &mut items[p]);
        // from the nose down: each concentrated load joins the sums once the sweep passes
        // it (the planes' loads sit at the same stations, so that they sort alike)
        items[p].sort_by(|a, b| b.station.total_cmp(&a.station));
    }
    debug_assert!(items[1..L].iter().all(|it| it
        .iter()
        .map(|i| i.station)
        .eq(items[0].iter().map(|i| i.station))));
    let n = g.len();
    let ne = n + 1;
    let (edges, mids) = (&g.edges[..ne], &g.mids[..n]);
    let column = |c: fn(&SegmentLoads) -> &[f64], len: usize| -> [&[f64]; L] {
        std::array::from_fn(|p| &c(&segs[p])[..len])
    };
    let force_j = column(|s| &s.force, n);
    let axial_j = column(|s| &s.axial, n);
    let u_j = column(|s| &s.deflection, n);
    let ub_e = column(|s| &s.edge_deflection, ne);
    let lanes = |c: &[&[f64]; L], k: usize| T::gather(|p| c[p][k]);
    let mut moments = moments.map(|m| &mut m[..ne]);
    let zero = T::splat(0.0);
    let (mut force, mut first, mut axial, mut axial_u) = (zero, zero, zero, zero);
    let mut ahead = ItemSums {
        lateral: zero,
        station_lateral: zero,
        couple: zero,
        axial: zero,
        axial_offset: zero,
    };
    let mut edge = |e: usize, ahead: &ItemSums<T>| {
        // segment e lies above edge e (the nose edge n has none)
        if e < n {
            let (f, a) = (lanes(&force_j, e), lanes(&axial_j, e));
            force += f;
            first += T::splat(mids[e]) * f;
            axial += a;
            axial_u += a * lanes(&u_j, e);
        }
        let (sb, ub) = (edges[e], lanes(&ub_e, e));
        let m = first - T::splat(sb) * force + axial_u - ub * axial + ahead.moment(sb, ub);
        for (p, moment) in moments.iter_mut().enumerate() {
            moment[e] = m.lane(p);
        }
        if let Some(s) = shear.as_deref_mut() {
            s[e] = (force + ahead.lateral).lane(0);
        }
        if let Some(p) = axial_out.as_deref_mut() {
            p[e] = (axial + ahead.axial).lane(0);
        }
    };
    // edge by edge from the nose down, a concentrated load joining the sums ahead before the
    // first edge below its station: the edges between two loads' stations are swept without
    // looking at the loads
    let mut e = ne;
    for k in 0..=items[0].len() {
        let join = items[0]
            .get(k)
            .map_or(0, |it| edges.partition_point(|&s| s < it.station));
        while e > join {
            e -= 1;
            edge(e, &ahead);
        }
        if k < items[0].len() {
            ahead.add(items_side_by_side(items, k));
        }
    }
    let first = largest_of(n, |j| segs[0].slope[j].abs());
    let resultant = match &*segs {
        // the largest square, then its root: a loop without a branch
        [p, y] => {
            let (p, y) = (&p.slope[..n], &y.slope[..n]);
            largest_of(n, |j| p[j] * p[j] + y[j] * y[j]).sqrt()
        }
        _ => first,
    };
    (first, resultant)
}

/// The concentrated load `k` of every plane (`items[p][k]`, at one station), side by side.
#[inline(always)]
fn items_side_by_side<T: Lane>(items: &[Vec<Item>], k: usize) -> (f64, [T; 4]) {
    let of = |f: fn(&Item) -> f64| T::gather(|p| f(&items[p][k]));
    (
        items[0][k].station,
        [
            of(|i| i.lateral),
            of(|i| i.couple),
            of(|i| i.axial),
            of(|i| i.offset),
        ],
    )
}

/// The largest of `value(0..n)` (zero when none is above zero; NaN values are passed
/// over), kept in four running maxima in turn (no chain of compares through one).
#[inline(always)]
fn largest_of(n: usize, value: impl Fn(usize) -> f64) -> f64 {
    let mut lanes = [0.0f64; 4];
    let whole = n / 4 * 4;
    for i in (0..whole).step_by(4) {
        for (l, lane) in lanes.iter_mut().enumerate() {
            let v = value(i + l);
            if v > *lane {
                *lane = v;
            }
        }
    }
    for j in whole..n {
        let v = value(j);
        if v > lanes[0] {
            lanes[0] = v;
        }
    }
    let pick = |a: f64, b: f64| if b > a { b } else { a };
    pick(pick(lanes[0], lanes[1]), pick(lanes[2], lanes[3]))
}

/// The running sums of the concentrated loads ahead of a station: their moment about the
/// deflected station (s_b, u_b) is sum s_k F_k - s_b sum F_k + sum C_k
/// + sum P_k y_k - u_b sum P_k (in each lane of `T`, a plane's).
#[derive(Debug)]
struct ItemSums<T> {
    lateral: T,
    station_lateral: T,
    couple: T,
    axial: T,
    axial_offset: T,
}

impl<T: Lane> ItemSums<T> {
    /// Adds the load at `station` of lateral force, couple, axial load and offset
    /// `[lateral, couple, axial, offset]`.
    #[inline(always)]
    fn add(&mut self, (station, [lateral, couple, axial, offset]): (f64, [T; 4])) {
        self.lateral += lateral;
        self.station_lateral += T::splat(station) * lateral;
        self.couple += couple;
        self.axial += axial;
        self.axial_offset += axial * offset;
    }

    #[inline(always)]
    fn moment(&self, sb: f64, ub: T) -> T {
        self.station_lateral - T::splat(sb) * self.lateral + self.couple + self.axial_offset
            - ub * self.axial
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
    force_summation::<f64, 1>([ev], [&mut fs], (Some(&mut shear), None), None);
    BendingMoments {
        force_summation_n_m: fs,
        mode_displacement_n_m: (0..ne).map(|e| mode_displacement(ev, e)).collect(),
        shear_force_n: shear,
    }
}

/// The loads a flight sample keeps ([`SampleLoads`]) at the load station `station_m` (m).
pub fn sample_loads(ev: &Evaluation, station_m: f64) -> SampleLoads {
    sample_loads_kept(ev, station_m, None)
}

/// [`sample_loads`] with the extra angles of gust penetration `kept` the evaluation's pass
/// took where given (one per segment, [`Model::evaluate_keeping_angles`](super::Model::evaluate_keeping_angles)).
pub(super) fn sample_loads_kept(
    ev: &Evaluation,
    station_m: f64,
    kept: Option<&[(f64, f64)]>,
) -> SampleLoads {
    let ne = ev.vehicle_at.vehicle.grid.edges.len();
    let (mut fs, mut axial) = (vec![0.0; ne], vec![0.0; ne]);
    let (slope, _) = force_summation::<f64, 1>([ev], [&mut fs], (None, Some(&mut axial)), kept);
    plane_loads(ev, station_m, (fs, axial), slope)
}

/// The yaw plane's loads of a flight sample in both planes, and the resultant's peaks along
/// the body.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct YawLoads {
    /// The yaw plane's bending moment by force summation (N m), at the grid edges.
    pub distribution_n_m: Vec<f64>,
    /// The yaw plane's moment by force summation at the load station (N m).
    pub at_station_n_m: f64,
    /// The yaw plane's moment by the mode-displacement sum at the load station (N m).
    pub modal_at_station_n_m: f64,
    /// The largest resultant moment along the body, |(M_pitch, M_yaw)| (N m)...
    pub peak_resultant_n_m: f64,
    /// ... and the station where it is (m; the gimbal's when there is none).
    pub peak_resultant_station_m: f64,
    /// The largest extreme-fibre strain of the resultant moment, r |M| / EI (edges without a
    /// positive EI left out).
    pub peak_resultant_strain: f64,
    /// The largest resultant elastic slope along the body, |(u'_pitch, u'_yaw)| at the
    /// segment midpoints (rad).
    pub peak_resultant_elastic_slope_rad: f64,
}

/// The loads a flight sample in both planes keeps: the pitch plane's of the evaluation `ev`
/// (its [`sample_loads`]) and the yaw plane's of its yaw view `yaw`
/// ([`Evaluation::yaw_view`]), the two swept side by side, with the resultant's peaks; the
/// extra angles of gust penetration `kept` the evaluation's pass took where given, as
/// [`sample_loads_kept`].
pub(super) fn sample_loads_in_planes(
    (ev, yaw): (&Evaluation, &Evaluation),
    station_m: f64,
    kept: Option<&[(f64, f64)]>,
) -> (SampleLoads, YawLoads) {
    let edges = &ev.vehicle_at.vehicle.grid.edges;
    let ne = edges.len();
    let (mut fs, mut fs_yaw, mut axial) = (vec![0.0; ne], vec![0.0; ne], vec![0.0; ne]);
    let moments = [&mut fs[..], &mut fs_yaw[..]];
    let (slope, resultant_slope) =
        force_summation::<Pair, 2>([ev, yaw], moments, (None, Some(&mut axial)), kept);
    let per_moment = &ev.vehicle_at.before.strain_per_moment_edge;
    let (mut peak, mut station, mut strain) = (0.0f64, edges[0], 0.0f64);
    for (e, (mp, my)) in fs.iter().zip(&fs_yaw).enumerate() {
        let m = crate::numerics::norm2(*mp, *my);
        if m > peak {
            (peak, station) = (m, edges[e]);
        }
        let s = per_moment[e] * m;
        if s > strain {
            strain = s;
        }
    }
    let (at_station_n_m, modal_at_station_n_m) = moments_at_station(yaw, &fs_yaw, station_m);
    let yaw_loads = YawLoads {
        at_station_n_m,
        modal_at_station_n_m,
        distribution_n_m: fs_yaw,
        peak_resultant_n_m: peak,
        peak_resultant_station_m: station,
        peak_resultant_strain: strain,
        peak_resultant_elastic_slope_rad: resultant_slope,
    };
    (plane_loads(ev, station_m, (fs, axial), slope), yaw_loads)
}

/// A plane's [`SampleLoads`] at station `station_m` of its evaluation `ev`, from its
/// force-summation distribution `fs`, the axial load distribution `axial` and the largest
/// elastic slope `peak_elastic_slope_rad`.
#[inline(always)]
fn plane_loads(
    ev: &Evaluation,
    station_m: f64,
    (fs, axial): (Vec<f64>, Vec<f64>),
    peak_elastic_slope_rad: f64,
) -> SampleLoads {
    let (at_station_n_m, modal_at_station_n_m) = moments_at_station(ev, &fs, station_m);
    let per_moment = &ev.vehicle_at.before.strain_per_moment_edge;
    SampleLoads {
        peak_moment_n_m: largest_of(fs.len(), |e| fs[e].abs()),
        // edges without a positive EI (NaN r / EI) are passed over
        peak_strain: largest_of(fs.len(), |e| per_moment[e] * fs[e].abs()),
        peak_elastic_slope_rad,
        at_station_n_m,
        modal_at_station_n_m,
        distribution_n_m: fs,
        axial_load_n: axial,
    }
}

/// The bending moment at station `station_m` of the evaluation `ev` whose force-summation
/// distribution is `fs` (N m): by force summation and by the mode-displacement sum, each
/// interpolated between the edges either side.
fn moments_at_station(ev: &Evaluation, fs: &[f64], station_m: f64) -> (f64, f64) {
    let (j, w) = station_weight(&ev.vehicle_at.vehicle.grid.edges, station_m);
    let (m0, m1) = (mode_displacement(ev, j - 1), mode_displacement(ev, j));
    (
        crate::numerics::lerp(fs[j - 1], fs[j], w),
        crate::numerics::lerp(m0, m1, w),
    )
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
    crate::numerics::lerp(values[j - 1], values[j], w)
}

/// The part of the bending moment at station `station_m` carried by the slosh masses'
/// motion relative to their tanks (N m): over the free slosh masses ahead of the station,
/// -(s_k - s_b) m_k xi_k'' + m_k a_x xi_k, the inertia of the liquid's relative acceleration
/// and the axial couple of its relative displacement. It is what the force-summation moment
/// (src/loads.rs) would lose if the liquid rode with the tank wall at the same structural
/// motion; zero when the slosh is frozen.
pub fn slosh_relative_moment(ev: &Evaluation, station_m: f64) -> f64 {
    let p = &ev.vehicle_at;
    let xi_ddot = ev.elastic_accelerations().1;
    let mut m = 0.0;
    for k in 0..ev.elastic.slosh {
        let (mk, sk) = (p.slosh_mass[k], p.slosh_station[k]);
        if sk > station_m {
            m += -(sk - station_m) * mk * xi_ddot[k]
                + mk * ev.axial_specific_force_m_s2 * ev.elastic.xi[k];
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flight::{Model, ModelOptions, StateLayout};
    use crate::vehicle::Vehicle;
    use crate::wind::{ProfileMetadata, WindMode, WindProfile};

    /// The moment at every edge by the definition (the module's sum, term by term over every
    /// segment and concentrated load forward of the edge) from the evaluation's segment and
    /// concentrated loads.
    fn moment_by_definition(ev: &Evaluation) -> Vec<f64> {
        let g = &ev.vehicle_at.vehicle.grid;
        let n = g.len();
        let fld = Field::of(ev);
        let mut seg = SegmentLoads::default();
        seg.resize(n);
        extra_angles(ev, &mut seg.extra_alpha);
        segment_loads(ev, &fld, &mut seg);
        edge_deflections(ev, &mut seg);
        let mut items = Vec::new();
        concentrated_loads(ev, &fld, &mut items);
        (0..=n)
            .map(|e| {
                let (sb, ub) = (g.edges[e], seg.edge_deflection[e]);
                let segments: f64 = (e..n)
                    .map(|j| {
                        (g.mids[j] - sb) * seg.force[j] + seg.axial[j] * (seg.deflection[j] - ub)
                    })
                    .sum();
                let concentrated: f64 = (items.iter().filter(|it| it.station > sb))
                    .map(|it| {
                        (it.station - sb) * it.lateral + it.couple + it.axial * (it.offset - ub)
                    })
                    .sum();
                segments + concentrated
            })
            .collect()
    }

    /// A wind that turns with altitude (east and north components, m/s).
    fn turning_wind() -> WindProfile {
        let alt = vec![0.0, 6000.0, 12000.0];
        let (east, north) = (vec![0.0, 30.0, 45.0], vec![0.0, 20.0, -15.0]);
        WindProfile::from_components(ProfileMetadata::default(), alt, east, north).unwrap()
    }

    /// A state of `model` in flight, loaded in both planes where it has two: pitched over,
    /// yawed, every mode and slosh mass displaced and moving.
    fn loaded_state(model: &Model) -> Vec<f64> {
        let lay = model.layout;
        let mut x = model.initial_state();
        for (i, value) in [
            (StateLayout::Z, 8000.0),
            (StateLayout::U, 300.0),
            (StateLayout::V, 4.0),
            (StateLayout::THETA, 1.2),
            (StateLayout::THETA_DOT, 0.01),
        ] {
            x[i] = value;
        }
        for i in 0..lay.modes {
            let s = 1.0 + i as f64;
            (x[lay.q(i)], x[lay.q_dot(i)]) = (0.01 / s, 0.05 / s);
        }
        for k in 0..lay.slosh {
            x[lay.xi(k)] = 0.02;
        }
        if lay.yaw {
            for (i, value) in [(lay.w(), -3.0), (lay.psi(), 0.02), (lay.psi_dot(), -0.004)] {
                x[i] = value;
            }
            for i in 0..lay.modes {
                let s = 1.0 + i as f64;
                (x[lay.r(i)], x[lay.r_dot(i)]) = (-0.008 / s, 0.03 / s);
            }
            for k in 0..lay.slosh {
                x[lay.eta(k)] = -0.015;
            }
        }
        x
    }

    #[test]
    fn the_angles_an_evaluation_keeps_are_the_ones_its_loads_take() {
        // the samples' loads read the extra angles of penetration the evaluation's own pass
        // took: they must be the angles the loads would take themselves, to the bit, in the
        // pitch plane alone and in both planes, and so must the loads
        let v = Vehicle::default_booster();
        let profile = turning_wind();
        for mode in [
            WindMode::Azimuth { azimuth_deg: 90.0 },
            WindMode::Vector { azimuth_deg: 90.0 },
        ] {
            let options = ModelOptions {
                wind_mode: mode,
                ..ModelOptions::default()
            };
            let model = Model::new(&v, Some(&profile), options);
            let x = loaded_state(&model);
            let mut dx = vec![0.0; x.len()];
            let mut kept = Vec::new();
            let ev = model.evaluate_keeping_angles(60.0, &x, &mut dx, Some(&mut kept));
            let n = v.grid.len();
            assert_eq!(kept.len(), n, "{mode:?}: an angle per segment");
            let mut own = vec![0.0; n];
            extra_angles(&ev, &mut own);
            // the wind differs along the body at most stations (the extra angles of the
            // order of 1e-4 rad here)
            let differs = |a: &[f64]| {
                a.iter().filter(|a| **a != 0.0).count() > n / 2 && a.iter().any(|a| a.abs() > 1e-5)
            };
            assert!(differs(&own), "{mode:?}");
            let bits = |a: &[f64]| a.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            let lane = |p: usize| kept.iter().map(|k| [k.0, k.1][p]).collect::<Vec<_>>();
            assert_eq!(bits(&lane(0)), bits(&own), "{mode:?}: the pitch plane's");
            let station = v.load_station_m;
            match ev.yaw_view() {
                None => {
                    assert!(lane(1).iter().all(|a| *a == 0.0));
                    assert_eq!(
                        sample_loads_kept(&ev, station, Some(&kept)),
                        sample_loads(&ev, station)
                    );
                }
                Some(yaw) => {
                    extra_angles(&yaw, &mut own);
                    assert!(differs(&own), "the yaw plane");
                    assert_eq!(bits(&lane(1)), bits(&own), "the yaw plane's");
                    assert_eq!(
                        sample_loads_in_planes((&ev, &yaw), station, Some(&kept)),
                        sample_loads_in_planes((&ev, &yaw), station, None)
                    );
                }
            }
        }
    }

    #[test]
    fn the_sweep_of_one_plane_and_of_both_side_by_side_is_the_moments_definition() {
        // a state in flight, loaded in both planes, under a wind that turns with altitude
        let v = Vehicle::default_booster();
        let profile = turning_wind();
        let options = ModelOptions {
            wind_mode: WindMode::Vector { azimuth_deg: 90.0 },
            ..ModelOptions::default()
        };
        let model = Model::new(&v, Some(&profile), options);
        let x = loaded_state(&model);
        let mut dx = vec![0.0; x.len()];
        let ev = model.evaluate(60.0, &x, &mut dx);
        let yaw = ev.yaw_view().expect("flown in both planes");
        assert!(!v.point_masses.is_empty() && !v.tanks.is_empty());
        let station = v.load_station_m;
        let (pitch, yaw_loads) = sample_loads_in_planes((&ev, &yaw), station, None);
        let apart = [sample_loads(&ev, station), sample_loads(&yaw, station)];
        for (plane, (e, swept)) in [
            (&ev, &pitch.distribution_n_m),
            (&yaw, &yaw_loads.distribution_n_m),
        ]
        .into_iter()
        .enumerate()
        {
            let defined = moment_by_definition(e);
            let one = &bending_moments(e).force_summation_n_m;
            let peak = defined.iter().fold(0.0f64, |a, m| a.max(m.abs()));
            assert!(peak > 1e5, "plane {plane}: loaded ({peak:.3e} N m)");
            for (k, d) in defined.iter().enumerate() {
                for (how, m) in [("alone", one[k]), ("side by side", swept[k])] {
                    assert!(
                        (m - d).abs() <= 1e-12 * peak,
                        "plane {plane}, edge {k}, swept {how}: {m} against {d} by the definition"
                    );
                }
            }
            // side by side, each plane's sweep is its own alone, to the bit
            assert_eq!(swept, &apart[plane].distribution_n_m, "plane {plane}");
        }
        assert_eq!(pitch, apart[0]);
        let y = &apart[1];
        assert_eq!(yaw_loads.at_station_n_m, y.at_station_n_m);
        assert_eq!(yaw_loads.modal_at_station_n_m, y.modal_at_station_n_m);
        // the resultant's largest along the body and where it is, against hypot's
        let resultant: Vec<f64> = (pitch.distribution_n_m.iter().zip(&y.distribution_n_m))
            .map(|(a, b)| a.hypot(*b))
            .collect();
        let (at, largest) =
            (resultant.iter().enumerate()).fold(
                (0, 0.0f64),
                |(k, m), (e, r)| if *r > m { (e, *r) } else { (k, m) },
            );
        assert!((yaw_loads.peak_resultant_n_m - largest).abs() <= 1e-15 * largest);
        assert_eq!(yaw_loads.peak_resultant_station_m, v.grid.edges[at]);
    }
}
