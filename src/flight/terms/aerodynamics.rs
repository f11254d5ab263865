//! Quasi-steady aerodynamics: the normal force along the body, its resultant, moment and
//! generalized forces, and the drag.
//!
//! The normal force per unit length is n(s) = q S C_N_alpha w(s) alpha(s), with w(s) the
//! share of the cone's or the cylinder's slope per unit length and the local angle of attack
//!
//!   alpha(s) = alpha_t - theta' (s - x_cg) / V + sum_i (phi_i'(s) q_i - phi_i(s) q_i' / V)
//!              + Delta alpha(s)
//!
//! ([`local_angle_of_attack`]): the wind's and the rigid body's angle at the reference point,
//! the pitch rate's induced angle, the structure's local slope and lateral velocity, and
//! with gust penetration the extra angle of the wind at the station's own altitude
//! (`penetration.rs`; zero where the wind is that at P). The derivative needs only its
//! integrals, N = int n ds, M = int (s - x_cg) n ds and Q_i = int phi_i n ds, which are the
//! same formula summed over the segments: all but Delta alpha through the influence
//! coefficients ([`crate::vehicle::AeroCoefficients`], sums of w s^k phi phi' fixed per
//! snapshot), Delta alpha by its own sums over the segments where it is not zero,
//! sum w_j Delta alpha_j (1, s_j - x_cg, phi_i(s_j)); the loads ([`crate::flight::loads`])
//! sum it segment by segment. The drag D = q S C_A acts along the axis, on the nose cone.

use super::air::AirData;
use super::penetration::{Penetration, CHUNK};
use crate::flight::ElasticState;
use crate::numerics::{Lane, Pair};
use crate::vehicle::VehicleAt;
use crate::vehicle::{SegmentPhis, MAX_MODES};

/// The aerodynamic forces at one evaluation.
#[derive(Debug, Clone, Copy, Default)]
pub struct AeroLoads {
    /// C_N_alpha of the cone and the cylinder at this Mach (1/rad).
    pub normal_force_slopes: [f64; 2],
    /// Drag D (N).
    pub drag_n: f64,
    /// Total normal force N (N, along +y).
    pub normal_n: f64,
    /// Pitching moment about the CG (N m).
    pub moment_n_m: f64,
    /// Generalized force of each mode Q_i (N).
    pub generalized_n: [f64; MAX_MODES],
}

/// The local angle of attack alpha(s) (rad) at a station `lever_m` = s - x_cg from the CG
/// where the first `modes` modes have shapes `phi` and slopes `slope`, at pitch rate
/// `theta_dot` and 1/V `inv_airspeed`, with the modal coordinates and rates `(q, q_dot)`.
#[inline(always)]
pub fn local_angle_of_attack(
    (alpha_total_rad, theta_dot, inv_airspeed): (f64, f64, f64),
    lever_m: f64,
    (phi, slope): (&[f64; MAX_MODES], &[f64; MAX_MODES]),
    (q, q_dot): (&[f64; MAX_MODES], &[f64; MAX_MODES]),
    modes: usize,
) -> f64 {
    let mut alpha = alpha_total_rad - theta_dot * lever_m * inv_airspeed;
    for i in 0..modes {
        alpha += slope[i] * q[i] - phi[i] * q_dot[i] * inv_airspeed;
    }
    alpha
}

/// 1 / V as the aerodynamics use it, for the airspeed `airspeed_m_s` (V held at 1 m/s or
/// more).
#[inline]
pub fn inverse_airspeed_of(airspeed_m_s: f64) -> f64 {
    1.0 / airspeed_m_s.max(1.0)
}

/// The sums of the extra local angles of gust penetration over the segments, for each
/// component c (0 the cone, 1 the cylinder) of weights w_c,j: sum w Delta alpha,
/// sum w (s - x_cg) Delta alpha and sum w phi_i Delta alpha (rad).
#[derive(Debug, Clone, Copy, Default)]
pub struct PenetrationSums {
    normal: [f64; 2],
    moment: [f64; 2],
    generalized: [[f64; MAX_MODES]; 2],
}

/// The extra local angles of gust penetration a pass along the body took at every segment
/// midpoint, kept for the loads of the same evaluation: (Delta alpha_j, Delta beta_j) (rad;
/// the pitch plane's and the yaw plane's, the second zero in a flight in the pitch plane
/// alone), appended chunk by chunk (so that the list is whole only when the pass was made).
pub type KeptAngles = Vec<(f64, f64)>;

/// `$call` with the constant `$m` the number of modes `$modes` (0 to 4, else
/// [`MAX_MODES`]), so that the loops over the modes are unrolled for the vehicle's
/// ([`crate::numerics::with_const`]; the sums here and the loads' segments).
macro_rules! with_modes {
    ($modes:expr, $m:ident => $call:expr) => {
        $crate::numerics::with_const!($modes, $m in [0 1 2 3 4] else MAX_MODES => $call)
    };
}
pub(crate) use with_modes;

/// [`PenetrationSums`] of the vehicle at `at` with the first `modes` modes, over the
/// segments where `pen` gives an extra angle; None where it gives none. With `keep`, the
/// angles of a pitch plane flown alone are appended to it ([`KeptAngles`]). Out of line: inlined
/// into [`aero_loads`] its loop kept fewer sums in registers (the pitch-plane flight took 1.7 %
/// more instructions).
#[inline(never)]
pub fn penetration_sums(
    at: &VehicleAt,
    modes: usize,
    pen: &Penetration,
    keep: Option<&mut KeptAngles>,
) -> Option<PenetrationSums> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor has AVX2, checked just above.
        return unsafe { penetration_sums_avx2(at, modes, pen, keep) };
    }
    penetration_sums_any(at, modes, pen, keep)
}

/// [`penetration_sums`] compiled for AVX2 (the same operations in the same order: AVX2's
/// encodings, its broadcasts and three-operand forms, fewer instructions).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn penetration_sums_avx2(
    at: &VehicleAt,
    modes: usize,
    pen: &Penetration,
    keep: Option<&mut KeptAngles>,
) -> Option<PenetrationSums> {
    penetration_sums_any(at, modes, pen, keep)
}

/// [`penetration_sums`] for any processor.
#[inline(always)]
fn penetration_sums_any(
    at: &VehicleAt,
    modes: usize,
    pen: &Penetration,
    mut keep: Option<&mut KeptAngles>,
) -> Option<PenetrationSums> {
    let g = &at.vehicle.grid;
    let mut sums = LaneSums::<1>::default();
    let mut any = false;
    // phi_i(s_j) at the time, as the loads take it
    let phis = at.segment_phis();
    if pen.has_planes() {
        // flown in both planes: this plane's angles of the joint pass
        pen.for_each(&g.mids, at.cg_m, |j, d| {
            any = true;
            sums.add(at, modes, j, [d], &phis.at(j));
        });
    } else {
        pen.chunks(&g.mids, at.cg_m, |first, dw, angle| {
            any |= dw.iter().any(|&d| d != 0.0);
            if let Some(k) = keep.as_deref_mut() {
                k.extend(angle.iter().map(|&a| (a, 0.0)));
            }
            with_modes!(modes, M => sums.add_chunk::<M>(at, first, [angle], &phis));
        });
    }
    any.then(|| sums.lane(0))
}

/// [`PenetrationSums`] of `N` planes side by side, [plane] in each entry, so that one pass
/// along the body adds them all (adding a zero angle leaves a sum as it is).
#[derive(Debug, Clone, Copy)]
struct LaneSums<const N: usize> {
    normal: [[f64; N]; 2],
    moment: [[f64; N]; 2],
    generalized: [[[f64; N]; MAX_MODES]; 2],
}

impl<const N: usize> Default for LaneSums<N> {
    fn default() -> Self {
        LaneSums {
            normal: [[0.0; N]; 2],
            moment: [[0.0; N]; 2],
            generalized: [[[0.0; N]; MAX_MODES]; 2],
        }
    }
}

impl<const N: usize> LaneSums<N> {
    /// Adds segment `j`'s extra angles `d` (rad, one per plane) with the mode shapes `phi`
    /// there.
    #[inline(always)]
    fn add(&mut self, at: &VehicleAt, modes: usize, j: usize, d: [f64; N], phi: &[f64; MAX_MODES]) {
        let g = &at.vehicle.grid;
        let lever = g.mids[j] - at.cg_m;
        for (c, w) in [g.cone_weight[j], g.cylinder_weight[j]]
            .into_iter()
            .enumerate()
        {
            if w == 0.0 {
                continue;
            }
            let wd = d.map(|x| w * x);
            for k in 0..N {
                self.normal[c][k] += wd[k];
                self.moment[c][k] += wd[k] * lever;
            }
            for i in 0..modes {
                for k in 0..N {
                    self.generalized[c][i][k] += wd[k] * phi[i];
                }
            }
        }
    }

    /// Adds the extra angles `angles[k][m]` (rad, plane k) of the segments `first + m` of
    /// one chunk (at most [`CHUNK`] segments; zero where there is none) with the first `M`
    /// mode shapes `phis`: [`LaneSums::add`] of each segment in order, the zero angles added
    /// (x + 0 = x exactly), each component's sums carried in registers along the chunk.
    #[inline(always)]
    fn add_chunk<const M: usize>(
        &mut self,
        at: &VehicleAt,
        first: usize,
        angles: [&[f64]; N],
        phis: &SegmentPhis,
    ) {
        let g = &at.vehicle.grid;
        let n = angles.iter().map(|a| a.len()).min().unwrap_or(0);
        let mids = &g.mids[first..first + n];
        // the chunk's mode shapes, mode by mode
        let mut phi = [[0.0; CHUNK]; M];
        for (i, p) in phi.iter_mut().enumerate() {
            phis.write_mode(i, first, &mut p[..n]);
        }
        for (c, weights) in [&g.cone_weight, &g.cylinder_weight].into_iter().enumerate() {
            let weights = &weights[first..first + n];
            let (mut normal, mut moment) = (self.normal[c], self.moment[c]);
            let mut generalized: [[f64; N]; M] = std::array::from_fn(|i| self.generalized[c][i]);
            for m in 0..n {
                let w = weights[m];
                if w == 0.0 {
                    continue;
                }
                let lever = mids[m] - at.cg_m;
                let wd: [f64; N] = std::array::from_fn(|k| w * angles[k][m]);
                for k in 0..N {
                    normal[k] += wd[k];
                    moment[k] += wd[k] * lever;
                }
                for i in 0..M {
                    for k in 0..N {
                        generalized[i][k] += wd[k] * phi[i][m];
                    }
                }
            }
            (self.normal[c], self.moment[c]) = (normal, moment);
            for (g, s) in generalized.into_iter().zip(self.generalized[c].iter_mut()) {
                *s = g;
            }
        }
    }

    /// The sums of plane `k`.
    fn lane(&self, k: usize) -> PenetrationSums {
        PenetrationSums {
            normal: [self.normal[0][k], self.normal[1][k]],
            moment: [self.moment[0][k], self.moment[1][k]],
            generalized: std::array::from_fn(|c| {
                std::array::from_fn(|i| self.generalized[c][i][k])
            }),
        }
    }
}

impl LaneSums<2> {
    /// [`LaneSums::add_chunk`] of the two planes' angles `(alpha, beta)`, in one pass along
    /// the chunk that carries both components' sums of both planes side by side in four
    /// lanes, (cone, cylinder) x (pitch, yaw): each lane's sums to the bit the scalar ones
    /// (the same products and sums in the same order; a segment without a component's
    /// weight adds w Delta alpha = 0 to its lanes, which leaves them as they are). In AVX2's
    /// four lanes where the processor has it (written out: the closure that calls this is
    /// not compiled for AVX2 with the function that holds it, and the compiler, left to
    /// itself, vectorizes the loop across the modes instead, at twice the instructions).
    #[inline(always)]
    fn add_chunk_pair<const M: usize>(
        &mut self,
        at: &VehicleAt,
        first: usize,
        angles: (&[f64], &[f64]),
        phis: &SegmentPhis,
    ) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor has AVX2, checked just above.
            return unsafe { self.add_chunk_pair_avx2::<M>(at, first, angles, phis) };
        }
        self.add_chunk_pair_any::<M>(at, first, angles, phis)
    }

    /// [`LaneSums::add_chunk_pair`] for any processor: the lanes one after the other.
    #[inline(always)]
    fn add_chunk_pair_any<const M: usize>(
        &mut self,
        at: &VehicleAt,
        first: usize,
        (alpha, beta): (&[f64], &[f64]),
        phis: &SegmentPhis,
    ) {
        let n = alpha.len().min(beta.len()).min(CHUNK);
        let (mut lever, mut phi) = ([0.0; CHUNK], [[0.0; CHUNK]; M]);
        let weights = chunk_terms(at, (first, n), phis, &mut lever, &mut phi);
        // [component][plane], as the sums are laid out
        let (mut normal, mut moment) = (self.normal, self.moment);
        let mut generalized: [[[f64; 2]; 2]; M] =
            std::array::from_fn(|i| [self.generalized[0][i], self.generalized[1][i]]);
        for m in 0..n {
            let (w, a) = (weights[m], [alpha[m], beta[m]]);
            for c in 0..2 {
                for p in 0..2 {
                    let wd = w[c] * a[p];
                    normal[c][p] += wd;
                    moment[c][p] += wd * lever[m];
                    for (s, f) in generalized.iter_mut().zip(&phi) {
                        s[c][p] += wd * f[m];
                    }
                }
            }
        }
        (self.normal, self.moment) = (normal, moment);
        for (i, [cone, cylinder]) in generalized.into_iter().enumerate() {
            (self.generalized[0][i], self.generalized[1][i]) = (cone, cylinder);
        }
    }

    /// [`LaneSums::add_chunk_pair`] in AVX2's four lanes, [cone pitch, cylinder pitch, cone
    /// yaw, cylinder yaw]: each a multiplication and an addition (no fused multiply-add), in
    /// the order of [`LaneSums::add_chunk_pair_any`].
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn add_chunk_pair_avx2<const M: usize>(
        &mut self,
        at: &VehicleAt,
        first: usize,
        (alpha, beta): (&[f64], &[f64]),
        phis: &SegmentPhis,
    ) {
        use std::arch::x86_64::{
            __m256d, _mm256_add_pd, _mm256_mul_pd, _mm256_set1_pd, _mm256_setr_pd,
        };
        let n = alpha.len().min(beta.len()).min(CHUNK);
        let (mut lever, mut phi) = ([0.0; CHUNK], [[0.0; CHUNK]; M]);
        let weights = chunk_terms(at, (first, n), phis, &mut lever, &mut phi);
        let quad = |[[a, b], [c, d]]: [[f64; 2]; 2]| _mm256_setr_pd(a, c, b, d);
        let split = |v: __m256d| {
            // SAFETY: __m256d and [f64; 4] are both 32 bytes of four f64, lane 0 first.
            let [a, c, b, d] = unsafe { std::mem::transmute::<__m256d, [f64; 4]>(v) };
            [[a, b], [c, d]]
        };
        let (add, mul) = (_mm256_add_pd, _mm256_mul_pd);
        let mut normal = quad(self.normal);
        let mut moment = quad(self.moment);
        let mut generalized: [__m256d; M] =
            std::array::from_fn(|i| quad([self.generalized[0][i], self.generalized[1][i]]));
        let (alpha, beta) = (&alpha[..n], &beta[..n]);
        for m in 0..n {
            let [wc, wy] = weights[m];
            let wd = mul(
                _mm256_setr_pd(wc, wy, wc, wy),
                _mm256_setr_pd(alpha[m], alpha[m], beta[m], beta[m]),
            );
            normal = add(normal, wd);
            moment = add(moment, mul(wd, _mm256_set1_pd(lever[m])));
            for (s, f) in generalized.iter_mut().zip(&phi) {
                *s = add(*s, mul(wd, _mm256_set1_pd(f[m])));
            }
        }
        (self.normal, self.moment) = (split(normal), split(moment));
        for (i, s) in generalized.into_iter().enumerate() {
            [self.generalized[0][i], self.generalized[1][i]] = split(s);
        }
    }
}

/// The lever arms s_j - x_cg (m) and the mode shapes phi_i(s_j) (`[i][j]`) of the segments
/// `first..first + n` of the vehicle at `at` (n at most [`CHUNK`]), as [`LaneSums::add`]
/// takes them, into `lever` and `phi`, with the mode shapes `phis`; and the segments'
/// (cone, cylinder) weights. Written in place (returned, the arrays would be copied).
#[inline(always)]
fn chunk_terms<'a, const M: usize>(
    at: &'a VehicleAt,
    (first, n): (usize, usize),
    phis: &SegmentPhis,
    lever: &mut [f64; CHUNK],
    phi: &mut [[f64; CHUNK]; M],
) -> &'a [[f64; 2]] {
    let g = &at.vehicle.grid;
    for (i, p) in phi.iter_mut().enumerate() {
        phis.write_mode(i, first, &mut p[..n]);
    }
    for (l, &s) in lever[..n].iter_mut().zip(&g.mids[first..first + n]) {
        *l = s - at.cg_m;
    }
    &g.weights[first..first + n]
}

/// [`penetration_sums`] of the pitch plane (`pitch`) and of the yaw plane (`yaw`) of a
/// flight in both planes, in one pass along the body
/// ([`super::penetration::chunks_in_planes`]); each plane's the same to the bit. With
/// `keep`, the pass's angles are appended to it ([`KeptAngles`]).
pub fn penetration_sums_in_planes(
    at: &VehicleAt,
    modes: usize,
    planes: (Option<&Penetration>, Option<&Penetration>),
    keep: Option<&mut KeptAngles>,
) -> (Option<PenetrationSums>, Option<PenetrationSums>) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor has AVX2, checked just above.
        return unsafe { penetration_sums_in_planes_avx2(at, modes, planes, keep) };
    }
    penetration_sums_in_planes_any(at, modes, planes, keep)
}

/// [`penetration_sums_in_planes`] compiled for AVX2, as [`penetration_sums_avx2`].
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn penetration_sums_in_planes_avx2(
    at: &VehicleAt,
    modes: usize,
    planes: (Option<&Penetration>, Option<&Penetration>),
    keep: Option<&mut KeptAngles>,
) -> (Option<PenetrationSums>, Option<PenetrationSums>) {
    penetration_sums_in_planes_any(at, modes, planes, keep)
}

/// [`penetration_sums_in_planes`] for any processor.
#[inline(always)]
fn penetration_sums_in_planes_any(
    at: &VehicleAt,
    modes: usize,
    (pitch, yaw): (Option<&Penetration>, Option<&Penetration>),
    mut keep: Option<&mut KeptAngles>,
) -> (Option<PenetrationSums>, Option<PenetrationSums>) {
    let (Some(pitch), Some(_)) = (pitch, yaw) else {
        return (None, None);
    };
    let g = &at.vehicle.grid;
    let mut sums = LaneSums::<2>::default();
    let mut any = false;
    let phis = at.segment_phis();
    super::penetration::chunks_in_planes(
        pitch,
        &g.mids,
        at.cg_m,
        |first, (dw, dwc), (alpha, beta)| {
            // either wind's difference gives both planes an extra angle (the body yawed)
            any |= dw.iter().zip(dwc).any(|(&d, &dc)| d != 0.0 || dc != 0.0);
            if let Some(k) = keep.as_deref_mut() {
                k.extend(alpha.iter().copied().zip(beta.iter().copied()));
            }
            with_modes!(modes, M => sums.add_chunk_pair::<M>(at, first, (alpha, beta), &phis));
        },
    );
    (any.then(|| sums.lane(0)), any.then(|| sums.lane(1)))
}

/// The moments sum w (s - x)^k (k = 0, 1, 2) of a component's weights (its influence
/// coefficients `k`) about the station `x` (m): the CG's lever arms.
#[inline(always)]
fn moments_about(k: &crate::vehicle::AeroAt, x: f64) -> (f64, f64, f64) {
    let (a0, a1, a2) = (k.a(0), k.a(1), k.a(2));
    (a0, a1 - x * a0, a2 - 2.0 * x * a1 + x * x * a0)
}

/// The aerodynamic forces on the vehicle at `at` in the air `air` at pitch rate
/// `theta_dot`, with the extra local angles of gust penetration `penetration` (None: the
/// wind at the reference point's altitude along the whole body); zero with
/// `aerodynamics_on` false or no airspeed.
#[inline(always)]
pub fn aero_loads(
    at: &VehicleAt,
    air: &AirData,
    theta_dot: f64,
    el: &ElasticState,
    aerodynamics_on: bool,
    (penetration, keep): (Option<&Penetration>, Option<&mut KeptAngles>),
) -> AeroLoads {
    if !(aerodynamics_on && air.airspeed_m_s > 1e-6) {
        return AeroLoads::default();
    }
    let pen = penetration.and_then(|p| penetration_sums(at, el.modes, p, keep));
    aero_loads_with(at, air, theta_dot, el, aerodynamics_on, pen.as_ref())
}

/// [`aero_loads`] with the penetration's sums over the segments already taken (None: no
/// extra angle anywhere).
#[inline(always)]
pub fn aero_loads_with(
    at: &VehicleAt,
    air: &AirData,
    theta_dot: f64,
    el: &ElasticState,
    aerodynamics_on: bool,
    pen: Option<&PenetrationSums>,
) -> AeroLoads {
    if !(aerodynamics_on && air.airspeed_m_s > 1e-6) {
        return AeroLoads::default();
    }
    let [out] = aero_loads_in_lanes(
        at,
        air,
        (air.alpha_total_rad, theta_dot),
        (&el.q, &el.q_dot, el.modes),
        at.vehicle.aero.coefficients(air.mach),
        [pen],
    );
    out
}

/// The aerodynamic forces of both planes of a flight in both planes: [`aero_loads_with`] of
/// the pitch plane in `air` and of the yaw plane in `yaw_air` (the same Mach number), each
/// plane's to the bit, with the force coefficients taken once.
#[inline(always)]
pub fn aero_loads_in_planes(
    at: &VehicleAt,
    (air, yaw_air): (&AirData, &AirData),
    (theta_dot, yaw_rate): (f64, f64),
    (el, el_y): (&ElasticState, &ElasticState),
    aerodynamics_on: bool,
    (pen, pen_y): (Option<&PenetrationSums>, Option<&PenetrationSums>),
) -> (AeroLoads, AeroLoads) {
    if !(aerodynamics_on && air.airspeed_m_s > 1e-6) {
        return (AeroLoads::default(), AeroLoads::default());
    }
    debug_assert_eq!(el.modes, el_y.modes, "the planes have the same modes");
    let [pitch, yaw] = aero_loads_in_lanes(
        at,
        air,
        (
            Pair::new(air.alpha_total_rad, yaw_air.alpha_total_rad),
            Pair::new(theta_dot, yaw_rate),
        ),
        (
            &Pair::zip(&el.q, &el_y.q),
            &Pair::zip(&el.q_dot, &el_y.q_dot),
            el.modes,
        ),
        at.vehicle.aero.coefficients(air.mach),
        [pen, pen_y],
    );
    (pitch, yaw)
}

/// The aerodynamic forces of `L` planes (T = f64 and L = 1, or T = [`Pair`] and L = 2, plane
/// p in lane p) at the angles alpha_T and rates `(alpha_t, thd)`, with the first `n` modal
/// coordinates and rates `(q, qd)` and each plane's penetration sums `pens`, in the air `air`
/// the planes share (its dynamic pressure and airspeed) with the force coefficients
/// (C_N_alpha of the cone and of the cylinder, C_A) at its Mach number. Two planes side by
/// side, each plane's forces are its own to the bit (the same operations in the same order),
/// the influence coefficients interpolated once.
#[inline(always)]
fn aero_loads_in_lanes<T: Lane, const L: usize>(
    at: &VehicleAt,
    air: &AirData,
    (alpha_t, thd): (T, T),
    (q, qd, n): (&[T; MAX_MODES], &[T; MAX_MODES], usize),
    (c_cone, c_cyl, c_a): (f64, f64, f64),
    pens: [Option<&PenetrationSums>; L],
) -> [AeroLoads; L] {
    let mut out = [AeroLoads::default(); L];
    let v = at.vehicle;
    let xcg = at.cg_m;
    let qbar = air.dynamic_pressure_pa;
    for o in &mut out {
        o.normal_force_slopes = [c_cone, c_cyl];
        o.drag_n = qbar * v.reference_area_m2() * c_a;
    }
    let qs = qbar * v.reference_area_m2();
    let inv = T::splat(inverse_airspeed_of(air.airspeed_m_s));
    let s = T::splat;
    for (c, coef) in [c_cone, c_cyl].into_iter().enumerate() {
        if coef == 0.0 {
            continue;
        }
        let k = at.aero(c);
        let (a0, b1, b2) = moments_about(&k, xcg);
        let mut nn = alpha_t * s(a0) - thd * s(b1) * inv;
        let mut mm = alpha_t * s(b1) - thd * s(b2) * inv;
        let mut fk = [[0.0; 2]; MAX_MODES];
        for l in 0..n {
            fk[l] = [k.f(l, 0), k.f(l, 1)];
            let (gl, gsl, [fl, fsl]) = (k.g(l, 0), k.g(l, 1), fk[l]);
            nn += q[l] * s(gl) - qd[l] * s(fl) * inv;
            mm += q[l] * s(gsl - xcg * gl) - qd[l] * s(fsl - xcg * fl) * inv;
        }
        let mut qi = [s(0.0); MAX_MODES];
        for (i, qi) in qi.iter_mut().enumerate().take(n) {
            let [fi, fsi] = fk[i];
            let mut sum = alpha_t * s(fi) - thd * s(fsi - xcg * fi) * inv;
            for l in 0..n {
                sum += q[l] * s(k.fg(i, l)) - qd[l] * s(k.ff(i, l)) * inv;
            }
            *qi = sum;
        }
        for (p, (o, pen)) in out.iter_mut().zip(pens).enumerate() {
            let (mut nn, mut mm) = (nn.lane(p), mm.lane(p));
            if let Some(pen) = pen {
                nn += pen.normal[c];
                mm += pen.moment[c];
            }
            o.normal_n += qs * coef * nn;
            o.moment_n_m += qs * coef * mm;
            for (i, qi) in qi.iter().enumerate().take(n) {
                let mut qi = qi.lane(p);
                if let Some(pen) = pen {
                    qi += pen.generalized[c][i];
                }
                o.generalized_n[i] += qs * coef * qi;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flight::terms::penetration::Penetration;
    use crate::flight::ModelOptions;
    use crate::vehicle::Vehicle;
    use crate::wind::{ProfileMetadata, WindMode, WindProfile};

    #[test]
    fn the_four_lane_sums_of_both_planes_are_each_planes_segment_by_segment_to_the_bit() {
        // angles that round in their products and sums, zero at some segments and in one
        // plane at others, over the booster's 60 segments (both components' weights)
        let v = Vehicle::default_booster();
        let at = v.at(40.0);
        let g = &v.grid;
        let n = g.len();
        assert!(n <= CHUNK);
        let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut alpha: Vec<f64> = (0..n).map(|_| 0.03 * next()).collect();
        let mut beta: Vec<f64> = (0..n).map(|_| 0.03 * next()).collect();
        for j in (0..n).step_by(7) {
            alpha[j] = 0.0;
        }
        for j in (3..n).step_by(11) {
            (alpha[j], beta[j]) = (0.0, 0.0);
        }
        let phis = at.segment_phis();
        // the definition: each plane alone, segment by segment, a component only where it
        // has a weight
        let mut planes = [LaneSums::<1>::default(); 2];
        for j in 0..n {
            for (p, d) in [alpha[j], beta[j]].into_iter().enumerate() {
                planes[p].add(&at, 3, j, [d], &phis.at(j));
            }
        }
        let start = LaneSums::<2>::default();
        let mut paths = vec![start];
        paths[0].add_chunk_pair::<3>(&at, 0, (&alpha, &beta), &phis);
        let mut any = start;
        any.add_chunk_pair_any::<3>(&at, 0, (&alpha, &beta), &phis);
        paths.push(any);
        let bits = |s: PenetrationSums| {
            let mut b: Vec<u64> = s
                .normal
                .iter()
                .chain(&s.moment)
                .map(|x| x.to_bits())
                .collect();
            b.extend(s.generalized.iter().flatten().map(|x| x.to_bits()));
            b
        };
        for sums in paths {
            for (p, plane) in planes.iter().enumerate() {
                assert_eq!(bits(sums.lane(p)), bits(plane.lane(0)), "plane {p}");
            }
        }
        let cone = planes[0].lane(0).normal[0];
        assert!(cone != 0.0 && planes[1].lane(0).normal[1] != 0.0);
    }

    #[test]
    fn a_tailwind_shear_loads_the_yawed_bodys_yaw_plane_under_a_uniform_crosswind() {
        // a tailwind that grows with height under a crosswind the same at every altitude:
        // no crosswind difference anywhere along the body, but the body is yawed, so the
        // tailwind's difference turns the air at each station out of the pitch plane too
        let alt = vec![0.0, 3000.0, 6000.0];
        let (east, north) = (vec![0.0, 20.0, 50.0], vec![12.0; 3]);
        let profile =
            WindProfile::from_components(ProfileMetadata::default(), alt, east, north).unwrap();
        let mode = WindMode::Vector { azimuth_deg: 90.0 };
        let options = ModelOptions {
            wind_mode: mode,
            ..ModelOptions::default()
        };
        let v = Vehicle::default_booster();
        let at = v.at(40.0);
        let modes = 3;
        // P at 4 km, pitched over and yawed, with its winds from the profile
        let h = 4000.0;
        let (w, wc) = profile.vector_cursor(mode).unwrap().at(h);
        let ((sth, cth), (sps, cps)) = (1.2f64.sin_cos(), 0.03f64.sin_cos());
        let (ua, va, wa) = (300.0, 2.0, -1.5);
        let across = f64::hypot(va, wa);
        let air = AirData {
            altitude_m: h,
            gravity_m_s2: 9.8,
            pressure_pa: 6e4,
            density_kg_m3: 0.8,
            wind_m_s: w,
            air_velocity_m_s: [ua, va],
            airspeed_m_s: f64::hypot(ua, across),
            mach: 0.9,
            dynamic_pressure_pa: 3.6e4,
            alpha_total_rad: (-va).atan2(ua),
            crosswind_m_s: wc,
            air_velocity_yaw_m_s: wa,
            sideslip_rad: (-wa).atan2(ua),
            total_angle_of_attack_rad: across.atan2(ua),
        };
        let (pen, pen_y) = Penetration::in_planes(
            &options,
            (Some(&profile), options.wind_mode.axes()),
            (0.0, 0.0),
            &air,
            (sth, cth),
            (sps, cps),
            (0.0, 1.0),
        );
        let (pen, pen_y) = (pen.unwrap(), pen_y.unwrap());
        // the oracle: the yaw plane's extra angles station by station, summed here
        let g = &v.grid;
        let phis = at.segment_phis();
        let (mut normal, mut moment, mut generalized) = ([0.0; 2], [0.0; 2], [[0.0; MAX_MODES]; 2]);
        let mut stations = 0;
        pen_y.for_each(&g.mids, at.cg_m, |j, beta| {
            stations += usize::from(beta != 0.0);
            let phi = phis.at(j);
            for (c, w) in [g.cone_weight[j], g.cylinder_weight[j]]
                .into_iter()
                .enumerate()
            {
                normal[c] += w * beta;
                moment[c] += w * beta * (g.mids[j] - at.cg_m);
                for i in 0..modes {
                    generalized[c][i] += w * beta * phi[i];
                }
            }
        });
        assert!(stations > 10, "{stations} stations with a yaw-plane angle");
        let (_, yaw) = penetration_sums_in_planes(&at, modes, (Some(&pen), Some(&pen_y)), None);
        let yaw = yaw.expect("the yaw plane's sums, though no crosswind differs");
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1e-300);
        for c in 0..2 {
            assert!(
                close(yaw.normal[c], normal[c]),
                "{} {}",
                yaw.normal[c],
                normal[c]
            );
            assert!(
                close(yaw.moment[c], moment[c]),
                "{} {}",
                yaw.moment[c],
                moment[c]
            );
            for i in 0..modes {
                assert!(close(yaw.generalized[c][i], generalized[c][i]));
            }
        }
        assert!(normal[1] != 0.0);
    }
}
