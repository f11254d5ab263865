//! The rigid-body equations: axial, lateral and pitch, about the reference point P.
//!
//! - axial:  m u' - S1 theta'' = F_x + m theta' v + 2 theta' S1'
//! - lateral: m v' + sum m_k y_k'' = F_y - theta' (m u - theta' S1)
//! - pitch: (I + J2) theta'' + sum m_k d_k y_k'' - S1 u' = M_P - theta' J2' - theta' S1 v
//!
//! with F_x = T cos(psi) - D - m g sin(theta), F_y = -T sin(psi) + N - m g cos(theta) and
//! M_P = M_aero + M_T + g sin(theta) S1 (+ the drag's P-delta moment). The terms in S1, J2
//! and theta'^2 are the exact rotational kinematics of the modelled points (docs/equations.md).

use super::forces::Forces;
use super::mass_matrix::InertiaSums;
use crate::flight::RigidState;
use crate::vehicle::VehicleAt;

/// The right-hand sides of the axial, lateral and pitch equations.
pub fn right_hand_side(
    at: &VehicleAt,
    rigid: &RigidState,
    sums: &InertiaSums,
    f: &Forces,
) -> [f64; 3] {
    let (m, g) = (at.mass_kg, f.gravity_m_s2);
    let (sth, cth) = f.sin_cos_theta;
    let (u, vv, thd) = (rigid.u, rigid.v, rigid.theta_dot);
    let (thrust, cps) = (f.thrust.thrust_n, f.thrust.cos_angle);
    let fx = thrust * cps - f.aero.drag_n - m * g * sth;
    let fy = f.thrust.lateral_n + f.aero.normal_n - m * g * cth;
    [
        fx + m * thd * vv + 2.0 * thd * sums.s1_dot,
        fy - thd * (m * u - thd * sums.s1),
        f.aero.moment_n_m + f.thrust.moment_n_m + g * sth * sums.s1
            - thd * sums.j2_dot
            - thd * sums.s1 * vv
            + f.drag_moment_n_m,
    ]
}
