//! The slosh masses' equations (spring-mass analogs, measured from the deformed centreline):
//!
//!   m_k (v' + d_k theta'' + y_k'') + c_k xi_k' + k_k xi_k
//!     = m_k a_x sigma_k - m_k g cos(theta) - m_k u theta' + theta'^2 m_k y_k
//!
//! with the spring k_k = m_k w_k^2, w_k^2 = (w_k^2/a_x) a_x following the axial specific
//! force, the damping c_k = 2 z_k w_k m_k, and m_k a_x sigma_k (sigma_k = sum phi_i'(s_k) q_i
//! the tank's tilt) the axial specific force's component along the tilted tank's lateral
//! direction: the reciprocal of the couple m_k a_x phi_i'(s_k) xi_k on the modes
//! (docs/equations.md, "Slosh coupling").

use super::forces::Forces;
use crate::flight::{ElasticState, RigidState};
use crate::vehicle::VehicleAt;

/// Writes the right-hand side of each free slosh mass's equation into `rhs[k]`.
#[inline(always)]
pub fn right_hand_side(
    at: &VehicleAt,
    rigid: &RigidState,
    el: &ElasticState,
    f: &Forces,
    rhs: &mut [f64],
) {
    let (n, q) = (el.modes, &el.q);
    let (u, thd) = (rigid.u, rigid.theta_dot);
    let (g, ax) = (f.gravity_m_s2, f.axial_specific_force_m_s2);
    let cth = f.sin_cos_theta.1;
    for k in 0..el.slosh {
        let mk = at.slosh_mass[k];
        let wk2 = at.slosh_fsq[k] * f.slosh_specific_force_m_s2.max(0.0);
        let wk = wk2.sqrt();
        let (xi, xid) = (el.xi[k], el.xi_dot[k]);
        let sigma_k: f64 = (0..n).map(|i| at.slosh_slope[k][i] * q[i]).sum();
        rhs[k] = -2.0 * at.slosh_zeta[k] * wk * mk * xid + mk * ax * sigma_k
            - mk * wk2 * xi
            - mk * g * cth
            - mk * u * thd
            + thd * thd * mk * el.y[k];
    }
}
