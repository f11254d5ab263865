//! The free-free bending modes' equations:
//!
//!   M_i (q_i'' + 2 z_i w_i q_i' + w_i^2 q_i) + sum m_k phi_ik (v' + d_k theta'' + y_k'')
//!     = Q_i + F_T phi_i(0) + sum_k phi_i'(s_k) m_k a_x y_k - g cos(theta) sum m_k phi_ik
//!       - u theta' sum m_k phi_ik + theta'^2 (M_i q_i + sum m_k phi_ik y_k)
//!
//! with Q_i the aerodynamic generalized force, F_T the lateral thrust at the gimbal, and the
//! slosh masses' axial couples m_k a_x y_k. With P-delta the compression adds the geometric
//! stiffness sum_l G_il q_l ([`super::pdelta`]), and the slosh couples are taken at the
//! masses' offsets xi_k from the deflected tank (their part at the tank's deflection is in the
//! compression).
//!
//! Flown in both planes the two planes' equations are computed side by side
//! ([`right_hand_side_in_planes`]: the two lanes of a [`Pair`]), each plane's to the bit
//! its own [`right_hand_side`].

use super::forces::Forces;
use crate::flight::{ElasticState, RigidState};
use crate::numerics::{Lane, Pair};
use crate::vehicle::{VehicleAt, MAX_MODES, MAX_TANKS};

/// What the modal equations take of one plane (T = f64) or of both side by side (T =
/// [`Pair`], the pitch plane in lane 0): everything but the vehicle, the axial velocity u,
/// gravity g and the geometric stiffness, which the planes share.
#[derive(Debug, Clone, Copy)]
struct PlaneTerms<T> {
    /// q_i (m) and q_i' (m/s).
    q: [T; MAX_MODES],
    q_dot: [T; MAX_MODES],
    /// y_k (m).
    y: [T; MAX_TANKS],
    /// theta' (rad/s), the normal direction cosine of gravity cos(theta), a_x (m/s^2).
    theta_dot: T,
    cos_theta: T,
    axial: T,
    /// Q_i (N) and F_T (N).
    generalized: [T; MAX_MODES],
    lateral_thrust: T,
}

impl PlaneTerms<f64> {
    /// One plane's terms.
    #[inline(always)]
    fn of(rigid: &RigidState, el: &ElasticState, f: &Forces) -> PlaneTerms<f64> {
        PlaneTerms {
            q: el.q,
            q_dot: el.q_dot,
            y: el.y,
            theta_dot: rigid.theta_dot,
            cos_theta: f.sin_cos_theta.1,
            axial: f.axial_specific_force_m_s2,
            generalized: f.aero.generalized_n,
            lateral_thrust: f.thrust.lateral_n,
        }
    }

    /// Two planes' terms side by side, `self` in lane 0.
    #[inline(always)]
    fn with(&self, b: &PlaneTerms<f64>) -> PlaneTerms<Pair> {
        let a = self;
        PlaneTerms {
            q: Pair::zip(&a.q, &b.q),
            q_dot: Pair::zip(&a.q_dot, &b.q_dot),
            y: Pair::zip(&a.y, &b.y),
            theta_dot: Pair::new(a.theta_dot, b.theta_dot),
            cos_theta: Pair::new(a.cos_theta, b.cos_theta),
            axial: Pair::new(a.axial, b.axial),
            generalized: Pair::zip(&a.generalized, &b.generalized),
            lateral_thrust: Pair::new(a.lateral_thrust, b.lateral_thrust),
        }
    }
}

/// Writes the right-hand side of each free mode's equation into `rhs[i]`.
#[inline(always)]
pub fn right_hand_side(
    at: &VehicleAt,
    rigid: &RigidState,
    el: &ElasticState,
    f: &Forces,
    rhs: &mut [f64],
) {
    let rows = modal_rows(at, el, (rigid.u, f), &PlaneTerms::of(rigid, el, f));
    rhs[..el.modes].copy_from_slice(&rows[..el.modes]);
}

/// [`right_hand_side`] of the pitch plane (`rigid`, `el`, `f`) into `rhs` and of the yaw
/// plane (`yaw`, `el_yaw`, `f_yaw`, in the pitch plane's terms) into `rhs_yaw`, side by
/// side: each to the bit its own call's. The planes share the vehicle, the axial velocity,
/// gravity and the geometric stiffness (the pitch plane's are read).
#[inline(always)]
pub fn right_hand_side_in_planes(
    at: &VehicleAt,
    (rigid, yaw): (&RigidState, &RigidState),
    (el, el_yaw): (&ElasticState, &ElasticState),
    (f, f_yaw): (&Forces, &Forces),
    (rhs, rhs_yaw): (&mut [f64], &mut [f64]),
) {
    let terms = PlaneTerms::of(rigid, el, f).with(&PlaneTerms::of(yaw, el_yaw, f_yaw));
    let rows = modal_rows(at, el, (rigid.u, f), &terms);
    for i in 0..el.modes {
        [rhs[i], rhs_yaw[i]] = rows[i].lanes();
    }
}

/// The modal equations' right-hand sides of the plane or planes `p`, the counts of `el`,
/// the axial velocity u and the shared forces (gravity, the geometric stiffness) of `f`.
#[inline(always)]
fn modal_rows<T: Lane>(
    at: &VehicleAt,
    el: &ElasticState,
    (u, f): (f64, &Forces),
    p: &PlaneTerms<T>,
) -> [T; MAX_MODES] {
    let (n, nt) = (el.modes, el.riding);
    let g = f.gravity_m_s2;
    let (thd, ax, y) = (p.theta_dot, p.axial, &p.y);
    let zero = T::splat(0.0);
    // with P-delta, each riding mass's deflection at its tank u_k = sum phi_kl q_l
    let mut deflection = [zero; MAX_TANKS];
    if f.p_delta {
        for (k, uk) in deflection.iter_mut().enumerate().take(nt) {
            for l in 0..n {
                *uk += T::splat(at.slosh_phi[k][l]) * p.q[l];
            }
        }
    }
    let mut rows = [zero; MAX_MODES];
    for i in 0..n {
        let (wi, zi, mi) = (at.omega[i], at.zeta[i], at.gen_mass[i]);
        let mut sum_phi = 0.0;
        let mut sum_phi_y = zero;
        let mut couple = zero;
        for k in 0..nt {
            let mk = at.slosh_mass[k];
            sum_phi += mk * at.slosh_phi[k][i];
            sum_phi_y += T::splat(mk * at.slosh_phi[k][i]) * y[k];
            couple += T::splat(at.slosh_slope[k][i] * mk) * ax * y[k];
        }
        let (q, qd) = (p.q[i], p.q_dot[i]);
        let mut r = p.generalized[i] + p.lateral_thrust * T::splat(at.gimbal[i][0]) + couple
            - T::splat(g) * p.cos_theta * T::splat(sum_phi)
            - T::splat(mi) * (T::splat(2.0 * zi * wi) * qd + T::splat(wi * wi) * q)
            - T::splat(u) * thd * T::splat(sum_phi)
            + thd * thd * (T::splat(mi) * q + sum_phi_y);
        if f.p_delta {
            for l in 0..n {
                r += T::splat(f.geometric_stiffness[i][l]) * p.q[l];
            }
            // (the frozen masses that ride with the structure too: at xi_k = 0 their whole
            // couple is in the compression)
            for (k, &uk) in deflection.iter().enumerate().take(nt) {
                r = r - T::splat(at.slosh_slope[k][i] * at.slosh_mass[k]) * ax * uk;
            }
        }
        rows[i] = r;
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flight::terms::aerodynamics::AeroLoads;
    use crate::flight::terms::thrust::ThrustAt;
    use crate::flight::{Plane, StateLayout};
    use crate::vehicle::Vehicle;

    #[test]
    fn each_planes_rows_side_by_side_are_its_own_to_the_bit() {
        let v = Vehicle::default_booster();
        let mut seed = 3u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        // the flexible flight's layout, and the bending free with the slosh frozen (the
        // masses ride with the structure)
        for (slosh, p_delta) in [(2, true), (0, true), (2, false)] {
            let lay = StateLayout {
                yaw: true,
                modes: 3,
                slosh,
            };
            let at = v.at(47.0);
            let x: Vec<f64> = (0..lay.len()).map(|_| 0.2 * next()).collect();
            let els = [Plane::Pitch, Plane::Yaw].map(|p| ElasticState::of_plane(p, &lay, &at, &x));
            let mut stiffness = [[0.0; MAX_MODES]; MAX_MODES];
            for g in stiffness.iter_mut().flatten() {
                *g = 1e5 * next();
            }
            let mut forces = [0, 1].map(|_| Forces {
                thrust: ThrustAt {
                    thrust_n: 7e6,
                    angle_rad: 0.01 * next(),
                    cos_angle: 1.0,
                    lateral_n: 1e5 * next(),
                    moment_n_m: 0.0,
                },
                aero: AeroLoads {
                    generalized_n: std::array::from_fn(|_| 1e4 * next()),
                    ..AeroLoads::default()
                },
                axial_specific_force_m_s2: 20.0 + next(),
                slosh_specific_force_m_s2: 20.0,
                gravity_m_s2: 9.7,
                sin_cos_theta: (0.8, 0.6 + 0.1 * next()),
                geometric_stiffness: stiffness,
                drag_moment_n_m: 0.0,
                p_delta,
            });
            forces[1].gravity_m_s2 = forces[0].gravity_m_s2;
            let rigid = [0, 1].map(|_| RigidState {
                u: 400.0,
                v: next(),
                theta: next(),
                theta_dot: 0.1 * next(),
            });
            let rigid = [
                rigid[0],
                RigidState {
                    u: 400.0,
                    ..rigid[1]
                },
            ];
            let (mut alone, mut paired) = ([[0.0; MAX_MODES]; 2], [[0.0; MAX_MODES]; 2]);
            for p in 0..2 {
                right_hand_side(&at, &rigid[p], &els[p], &forces[p], &mut alone[p]);
            }
            let [pitch, yaw] = &mut paired;
            right_hand_side_in_planes(
                &at,
                (&rigid[0], &rigid[1]),
                (&els[0], &els[1]),
                (&forces[0], &forces[1]),
                (pitch, yaw),
            );
            assert_ne!(alone[0], alone[1]);
            for p in 0..2 {
                assert_eq!(
                    paired[p].map(f64::to_bits),
                    alone[p].map(f64::to_bits),
                    "slosh {slosh}, P-delta {p_delta}, plane {p}"
                );
            }
        }
    }
}
