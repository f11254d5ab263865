//! The coupling of the two planes (a flight in both planes; docs/equations.md, "The yaw
//! plane"): the terms a 3-D derivation adds to each plane's own equations, and the body
//! frame they are written in.
//!
//! The body frame (x_b, n_p, n_y) does not roll (roll held: the body's roll rate is zero),
//! so that it turns with the rates Omega_p and Omega_y alone: x_b' = Omega_p n_p +
//! Omega_y n_y, n_p' = -Omega_p x_b, n_y' = -Omega_y x_b. A point at station s with the
//! deflections y (pitch) and z (yaw) then has the body-axis velocity
//! (u - Omega_p y - Omega_y z, v + y' + s Omega_p, w + z' + s Omega_y), and its acceleration
//! adds to each plane's own terms (the pitch plane's; the yaw plane's by symmetry):
//!
//! - lateral: -Omega_p Omega_y z, so the lateral equation gains Omega_p Omega_y S1_y, each
//!   mode's Omega_p Omega_y (M_i r_i + sum m_k phi_ik z_k), each slosh mass's
//!   Omega_p Omega_y m_k z_k;
//! - rotation (about P): the mass-matrix entry J2_py Omega_y' (J2_py = sum M_i q_i r_i +
//!   sum m_k y_k z_k, [`super::mass_matrix::solve_two_plane`]) and the right-hand side
//!   -2 Omega_y sum m y z' - Omega_y w S1_p - Omega_y^2 D_p + Omega_p Omega_y D_y
//!   (D = sum m_k d_k y_k, the slosh masses' moment about P);
//! - axial: the yaw plane's share Omega_y (m w + 2 S1_y') (in the model).
//!
//! The Euler frame of the attitudes (theta about the horizontal normal, then psi) rolls at
//! theta' sin(psi) against the body: the body frame is the Euler frame rolled through phi,
//! phi' = -theta' sin(psi) ([`body_rolled`]), and (theta' cos(psi), psi') is the body rates
//! rolled back ([`euler_rates`]).

use crate::flight::{ElasticState, RigidState};
use crate::vehicle::VehicleAt;

/// The vector (a, b) of the Euler frame's (n_p, n_y) components in the body frame rolled
/// through phi from it: (cos(phi) a + sin(phi) b, -sin(phi) a + cos(phi) b), `sc_phi` =
/// (sin(phi), cos(phi)).
#[inline(always)]
pub fn body_rolled((a, b): (f64, f64), (sph, cph): (f64, f64)) -> (f64, f64) {
    (cph * a + sph * b, cph * b - sph * a)
}

/// The Euler angles' rates (theta', psi', phi') of the body rates (Omega_p, Omega_y) with the
/// attitudes psi and phi: (theta' cos(psi), psi') is (Omega_p, Omega_y) rolled through -phi,
/// and phi' = -theta' sin(psi) keeps the body from rolling.
#[inline(always)]
pub fn euler_rates(
    (omega_p, omega_y): (f64, f64),
    (sps, cps): (f64, f64),
    (sph, cph): (f64, f64),
) -> (f64, f64, f64) {
    let (pitch, yaw) = body_rolled((omega_p, omega_y), (-sph, cph));
    let theta_dot = pitch / cps;
    (theta_dot, yaw, -(theta_dot * sps))
}

/// The attitude errors (e_p, e_y) (rad) of the body axis against the commanded one: the
/// rotation that turns x_b onto the command x_c as a vector, resolved on the body's pitch
/// and yaw axes (its angle acos(x_b . x_c), its direction that of x_c's component across
/// the body). The command lies in the pitch plane at `theta_c`; with psi = phi = 0 the
/// pitch error is theta_c - theta (to round-off) and the yaw error zero (exactly). A
/// rotation of the flight about the vertical turns the errors with it, as it turns the
/// body rates the gyros see.
#[inline(always)]
pub fn attitude_errors(
    theta_c: f64,
    theta: f64,
    (sps, cps): (f64, f64),
    sc_phi: (f64, f64),
) -> (f64, f64) {
    let (sd, cd) = (theta_c - theta).sin_cos();
    // x_c in the Euler frame: (x_b, n_p, n_y) components
    let along = cps * cd;
    let (a, b) = body_rolled((sd, -(sps * cd)), sc_phi);
    let across = crate::numerics::norm2(a, b);
    if across == 0.0 {
        return (0.0, 0.0);
    }
    let angle = across.atan2(along);
    (angle * (a / across), angle * (b / across))
}

/// The attitudes (theta_p, theta_y) (rad) the two autopilots see, theta_c - e_p and -e_y of
/// [`attitude_errors`]: with psi = phi = 0 exactly (no yaw motion yet) theta itself and psi,
/// the same angles without the round-off of the general expression (so that a flight in
/// both planes with no crosswind is the pitch plane's flight to the bit).
#[inline(always)]
pub fn sensed_attitudes(
    theta_c: f64,
    (theta, psi): (f64, f64),
    sc_psi: (f64, f64),
    sc_phi: (f64, f64),
) -> (f64, f64) {
    if sc_psi.0 == 0.0 && sc_phi.0 == 0.0 {
        return (theta, psi);
    }
    let (e_p, e_y) = attitude_errors(theta_c, theta, sc_psi, sc_phi);
    (theta_c - e_p, -e_y)
}

/// The terms one plane's equations gain from the other plane: the lateral, rotation, mode
/// and slosh right-hand sides (added to the plane's own) and the product of inertia J2_py.
#[derive(Debug, Clone, Copy)]
pub struct CrossTerms {
    /// Added to the lateral equation (N).
    pub lateral_n: f64,
    /// Added to the rotation equation about P (N m).
    pub rotation_n_m: f64,
    /// Added to each mode's equation (N).
    pub modes_n: [f64; crate::vehicle::MAX_MODES],
    /// Added to each free slosh mass's equation (N).
    pub slosh_n: [f64; crate::vehicle::MAX_TANKS],
}

/// The sums of the two planes' deflections that the coupling needs.
struct Sums {
    /// J2_py = sum M_i q_i r_i + sum m_k y_k z_k (kg m^2).
    cross_inertia: f64,
    /// sum m y z' (the pitch deflection times the yaw rate) (kg m^2/s).
    pitch_yaw_rate: f64,
    /// sum m z y' (kg m^2/s).
    yaw_pitch_rate: f64,
    /// S1 of each plane (kg m).
    first_moment: (f64, f64),
    /// D = sum m_k d_k y_k of each plane (kg m^2).
    moment_about_p: (f64, f64),
}

fn sums(at: &VehicleAt, p: &ElasticState, y: &ElasticState) -> Sums {
    let mut s = Sums {
        cross_inertia: 0.0,
        pitch_yaw_rate: 0.0,
        yaw_pitch_rate: 0.0,
        first_moment: (0.0, 0.0),
        moment_about_p: (0.0, 0.0),
    };
    for i in 0..p.modes {
        let mi = at.gen_mass[i];
        s.cross_inertia += mi * p.q[i] * y.q[i];
        s.pitch_yaw_rate += mi * p.q[i] * y.q_dot[i];
        s.yaw_pitch_rate += mi * y.q[i] * p.q_dot[i];
    }
    for k in 0..p.riding {
        let mk = at.slosh_mass[k];
        let dk = at.slosh_station[k] - at.cg_m;
        s.cross_inertia += mk * p.y[k] * y.y[k];
        s.pitch_yaw_rate += mk * p.y[k] * y.y_dot[k];
        s.yaw_pitch_rate += mk * y.y[k] * p.y_dot[k];
        s.first_moment.0 += mk * p.y[k];
        s.first_moment.1 += mk * y.y[k];
        s.moment_about_p.0 += mk * dk * p.y[k];
        s.moment_about_p.1 += mk * dk * y.y[k];
    }
    s
}

/// The terms of one plane (its rate `omega`, its lateral velocity `lateral_m_s`, its moment
/// D and first moment S1) from the other (`other`: its elastic state, rate, D, S1) and the
/// sum m (own deflection) (other's deflection rate).
#[allow(clippy::too_many_arguments)]
fn plane_terms(
    at: &VehicleAt,
    other: &ElasticState,
    (omega, omega_other): (f64, f64),
    other_lateral_m_s: f64,
    (own_s1, own_d): (f64, f64),
    (other_s1, other_d): (f64, f64),
    own_other_rate: f64,
    slosh: usize,
) -> CrossTerms {
    let both = omega * omega_other;
    let mut t = CrossTerms {
        lateral_n: both * other_s1,
        rotation_n_m: -2.0 * omega_other * own_other_rate
            - omega_other * other_lateral_m_s * own_s1
            - omega_other * omega_other * own_d
            + both * other_d,
        modes_n: [0.0; crate::vehicle::MAX_MODES],
        slosh_n: [0.0; crate::vehicle::MAX_TANKS],
    };
    for i in 0..other.modes {
        let mut s = at.gen_mass[i] * other.q[i];
        for k in 0..other.riding {
            s += at.slosh_mass[k] * at.slosh_phi[k][i] * other.y[k];
        }
        t.modes_n[i] = both * s;
    }
    for k in 0..slosh {
        t.slosh_n[k] = both * at.slosh_mass[k] * other.y[k];
    }
    t
}

/// The coupling terms of both planes (pitch, yaw) and J2_py, of the rigid states `pitch`
/// (u, v, theta, Omega_p) and `yaw` (u, w, psi, Omega_y) with the elastic states `el` and
/// `el_yaw`, on the vehicle at `at`.
#[inline(always)]
pub fn cross_terms(
    at: &VehicleAt,
    (pitch, yaw): (&RigidState, &RigidState),
    (el, el_yaw): (&ElasticState, &ElasticState),
) -> (CrossTerms, CrossTerms, f64) {
    let s = sums(at, el, el_yaw);
    let rates = (pitch.theta_dot, yaw.theta_dot);
    let (s1, d) = (s.first_moment, s.moment_about_p);
    let p = plane_terms(
        at,
        el_yaw,
        rates,
        yaw.v,
        (s1.0, d.0),
        (s1.1, d.1),
        s.pitch_yaw_rate,
        el.slosh,
    );
    let y = plane_terms(
        at,
        el,
        (rates.1, rates.0),
        pitch.v,
        (s1.1, d.1),
        (s1.0, d.0),
        s.yaw_pitch_rate,
        el.slosh,
    );
    (p, y, s.cross_inertia)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_euler_rates_turn_the_body_axis_as_the_body_rates_do() {
        // x_b = cos(psi) e_theta - sin(psi) Y; its rate from the Euler rates against
        // Omega_p n_p^B + Omega_y n_y^B, by finite differences of the Euler angles
        let (theta, psi, phi) = (1.1f64, 0.3f64, -0.4f64);
        let (op, oy) = (0.02, -0.013);
        let (td, pd, _) = euler_rates((op, oy), psi.sin_cos(), phi.sin_cos());
        let xb = |t: f64, p: f64| {
            let (st, ct) = t.sin_cos();
            let (sp, cp) = p.sin_cos();
            [cp * ct, -sp, cp * st]
        };
        let h = 1e-6;
        let a = xb(theta + td * h, psi + pd * h);
        let b = xb(theta - td * h, psi - pd * h);
        let rate: Vec<f64> = (0..3).map(|d| (a[d] - b[d]) / (2.0 * h)).collect();
        let (st, ct) = theta.sin_cos();
        let (sp, cp) = psi.sin_cos();
        let np = [-st, 0.0, ct];
        let ny = [-sp * ct, -cp, -sp * st];
        let (sf, cf) = phi.sin_cos();
        for d in 0..3 {
            let npb = cf * np[d] + sf * ny[d];
            let nyb = cf * ny[d] - sf * np[d];
            let want = op * npb + oy * nyb;
            assert!((rate[d] - want).abs() < 1e-9, "{d}: {} {want}", rate[d]);
        }
    }

    #[test]
    fn the_attitude_errors_are_the_rotation_vector_onto_the_command() {
        // pitch alone: theta_c - theta; a yaw alone: -psi; in general the angle between the
        // axes is the errors' magnitude
        let (ep, ey) = attitude_errors(1.2, 1.1, (0.0, 1.0), (0.0, 1.0));
        assert!((ep - 0.1).abs() < 1e-15 && ey == 0.0);
        let (ep, ey) = attitude_errors(1.2, 1.2, 0.05f64.sin_cos(), (0.0, 1.0));
        assert!(ep.abs() < 1e-15 && (ey + 0.05).abs() < 1e-15);
        let (tc, t, psi, phi) = (1.3f64, 1.1f64, 0.2f64, 0.7f64);
        let (ep, ey) = attitude_errors(tc, t, psi.sin_cos(), phi.sin_cos());
        let cos_angle = psi.cos() * (tc - t).cos();
        assert!((ep.hypot(ey) - cos_angle.acos()).abs() < 1e-14);
    }
}
