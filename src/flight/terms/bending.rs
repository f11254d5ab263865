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

use super::forces::Forces;
use crate::flight::{ElasticState, RigidState};
use crate::vehicle::VehicleAt;

/// Writes the right-hand side of each free mode's equation into `rhs[i]`.
pub fn right_hand_side(
    at: &VehicleAt,
    rigid: &RigidState,
    el: &ElasticState,
    f: &Forces,
    rhs: &mut [f64],
) {
    let (n, nt, y) = (el.modes, el.riding, &el.y);
    let (u, thd) = (rigid.u, rigid.theta_dot);
    let (g, ax) = (f.gravity_m_s2, f.axial_specific_force_m_s2);
    let cth = f.sin_cos_theta.1;
    let (q, qd) = (&el.q, &el.q_dot);
    for i in 0..n {
        let (wi, zi, mi) = (at.omega[i], at.zeta[i], at.gen_mass[i]);
        let mut sum_phi = 0.0;
        let mut sum_phi_y = 0.0;
        let mut couple = 0.0;
        for k in 0..nt {
            let mk = at.slosh_mass[k];
            sum_phi += mk * at.slosh_phi[k][i];
            sum_phi_y += mk * at.slosh_phi[k][i] * y[k];
            couple += at.slosh_slope[k][i] * mk * ax * y[k];
        }
        rhs[i] = f.aero.generalized_n[i] + f.thrust.lateral_n * at.gimbal[i][0] + couple
            - g * cth * sum_phi
            - mi * (2.0 * zi * wi * qd[i] + wi * wi * q[i])
            - u * thd * sum_phi
            + thd * thd * (mi * q[i] + sum_phi_y);
        if f.p_delta {
            for l in 0..n {
                rhs[i] += f.geometric_stiffness[i][l] * q[l];
            }
            // (the frozen masses that ride with the structure too: at xi_k = 0 their whole
            // couple is in the compression)
            for k in 0..nt {
                let mut uk = 0.0;
                for l in 0..n {
                    uk += at.slosh_phi[k][l] * q[l];
                }
                rhs[i] -= at.slosh_slope[k][i] * at.slosh_mass[k] * ax * uk;
            }
        }
    }
}
