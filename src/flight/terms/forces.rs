//! The forces of one evaluation, gathered for the equations of motion: what the
//! aerodynamics, the thrust, gravity and the P-delta terms give the rigid-body, modal and
//! slosh equations ([`super::rigid_body`], [`super::bending`], [`super::slosh`]).

use super::aerodynamics::AeroLoads;
use super::thrust::ThrustAt;
use crate::vehicle::ModalMatrix;

/// The external forces and the axial loading at one evaluation.
#[derive(Debug, Clone, Copy)]
pub struct Forces {
    /// The thrust and its direction.
    pub thrust: ThrustAt,
    /// The aerodynamic forces.
    pub aero: AeroLoads,
    /// Axial specific force a_x = (T cos psi - D)/m (m/s^2).
    pub axial_specific_force_m_s2: f64,
    /// The axial specific force the slosh springs see (a_x, or the verification override).
    pub slosh_specific_force_m_s2: f64,
    /// Gravity g (m/s^2).
    pub gravity_m_s2: f64,
    /// sin and cos of the attitude theta.
    pub sin_cos_theta: (f64, f64),
    /// With P-delta: the geometric stiffness G_il (N/m) (zero otherwise).
    pub geometric_stiffness: ModalMatrix,
    /// With P-delta: the drag's moment at the cone's deflection (N m) (zero otherwise).
    pub drag_moment_n_m: f64,
    /// Whether the P-delta terms are on.
    pub p_delta: bool,
}
