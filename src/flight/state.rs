//! The state vector's layout, the layout of the accelerations the mass matrix solves for,
//! and the elastic state read out of the state vector at one evaluation.

use crate::control::CONTROL_STATES;
use crate::vehicle::VehicleAt;
use crate::vehicle::{MAX_MODES, MAX_TANKS};

/// Largest number of acceleration unknowns: u', v', theta'', modes, slosh.
pub const MAX_DOF: usize = 3 + MAX_MODES + MAX_TANKS;

/// The longest state vector (every mode, every slosh mass, the controller).
pub const MAX_STATE: usize = 6 + 2 * (MAX_MODES + MAX_TANKS) + CONTROL_STATES;

/// Where each quantity lives in the state vector.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StateLayout {
    /// Number of bending modes in the state.
    pub modes: usize,
    /// Number of slosh masses in the state.
    pub slosh: usize,
}

impl StateLayout {
    /// Downrange position X (m).
    pub const X: usize = 0;
    /// Altitude Z (m).
    pub const Z: usize = 1;
    /// Axial body velocity u (m/s).
    pub const U: usize = 2;
    /// Normal body velocity v (m/s).
    pub const V: usize = 3;
    /// Pitch attitude theta (rad from the horizontal).
    pub const THETA: usize = 4;
    /// Pitch rate theta' (rad/s).
    pub const THETA_DOT: usize = 5;
    /// Index of q_i (m).
    pub fn q(&self, i: usize) -> usize {
        6 + i
    }
    /// Index of q_i' (m/s).
    pub fn q_dot(&self, i: usize) -> usize {
        6 + self.modes + i
    }
    /// Index of xi_k (m).
    pub fn xi(&self, k: usize) -> usize {
        6 + 2 * self.modes + k
    }
    /// Index of xi_k' (m/s).
    pub fn xi_dot(&self, k: usize) -> usize {
        6 + 2 * self.modes + self.slosh + k
    }
    /// Index of the first controller state.
    pub fn control(&self) -> usize {
        6 + 2 * self.modes + 2 * self.slosh
    }
    /// Length of the state vector.
    pub fn len(&self) -> usize {
        self.control() + CONTROL_STATES
    }
    /// Never empty.
    pub fn is_empty(&self) -> bool {
        false
    }
    /// The layout of the accelerations solved for with this state.
    pub fn accelerations(&self) -> AccelerationLayout {
        AccelerationLayout {
            modes: self.modes,
            slosh: self.slosh,
        }
    }
}

/// Where each acceleration lives in [`crate::flight::Evaluation::accel`]:
/// [u', v', theta'', q_1''..q_n'', xi_1''..xi_m''].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AccelerationLayout {
    /// Number of bending modes.
    pub modes: usize,
    /// Number of free slosh masses.
    pub slosh: usize,
}

impl AccelerationLayout {
    /// Axial acceleration u' (m/s^2).
    pub const U: usize = 0;
    /// Normal acceleration v' (m/s^2).
    pub const V: usize = 1;
    /// Pitch acceleration theta'' (rad/s^2).
    pub const THETA: usize = 2;
    /// Index of q_i'' (m/s^2).
    pub fn q(&self, i: usize) -> usize {
        3 + i
    }
    /// Index of xi_k'' (m/s^2).
    pub fn xi(&self, k: usize) -> usize {
        3 + self.modes + k
    }
    /// Number of unknowns.
    pub fn len(&self) -> usize {
        3 + self.modes + self.slosh
    }
    /// Never empty.
    pub fn is_empty(&self) -> bool {
        false
    }
}

/// The rigid-body velocities and attitude at one evaluation.
#[derive(Debug, Clone, Copy, Default)]
pub struct RigidState {
    /// Axial body velocity u (m/s).
    pub u: f64,
    /// Normal body velocity v (m/s).
    pub v: f64,
    /// Pitch attitude theta (rad from the horizontal).
    pub theta: f64,
    /// Pitch rate theta' (rad/s).
    pub theta_dot: f64,
}

/// The elastic state at one evaluation: modal coordinates, slosh displacements and the
/// deflections they make where the forces act.
#[derive(Debug, Clone, Copy, Default)]
pub struct ElasticState {
    /// Number of free bending modes n.
    pub modes: usize,
    /// Number of free slosh masses.
    pub slosh: usize,
    /// Number of slosh masses that move with the modes: the free ones, and with the bending
    /// free and the slosh frozen, the frozen ones riding with the structure (xi_k = 0).
    pub riding: usize,
    /// Modal coordinates q_i (m).
    pub q: [f64; MAX_MODES],
    /// Modal velocities q_i' (m/s).
    pub q_dot: [f64; MAX_MODES],
    /// Slosh displacements from the deformed centreline xi_k (m).
    pub xi: [f64; MAX_TANKS],
    /// Slosh velocities xi_k' (m/s).
    pub xi_dot: [f64; MAX_TANKS],
    /// Lateral position of each slosh mass y_k = sum phi_i(s_k) q_i + xi_k (m).
    pub y: [f64; MAX_TANKS],
    /// Its rate y_k' (m/s).
    pub y_dot: [f64; MAX_TANKS],
    /// Elastic deflection at the gimbal u_g = sum phi_i(0) q_i (m).
    pub gimbal_deflection_m: f64,
    /// Elastic slope at the gimbal sigma_g = sum phi_i'(0) q_i (rad).
    pub gimbal_slope_rad: f64,
}

impl ElasticState {
    /// The elastic state of `x` (laid out by `lay`) on the vehicle at `at`.
    pub fn new(lay: &StateLayout, at: &VehicleAt, x: &[f64]) -> ElasticState {
        let (n, ns) = (lay.modes, lay.slosh);
        let mut e = ElasticState {
            modes: n,
            slosh: ns,
            riding: if n > 0 { at.riding_tanks } else { ns },
            ..ElasticState::default()
        };
        for i in 0..n {
            e.q[i] = x[lay.q(i)];
            e.q_dot[i] = x[lay.q_dot(i)];
            e.gimbal_deflection_m += at.gimbal[i][0] * e.q[i];
            e.gimbal_slope_rad += at.gimbal[i][1] * e.q[i];
        }
        for k in 0..e.riding {
            if k < ns {
                e.xi[k] = x[lay.xi(k)];
                e.xi_dot[k] = x[lay.xi_dot(k)];
                e.y[k] = e.xi[k];
                e.y_dot[k] = e.xi_dot[k];
            }
            for i in 0..n {
                e.y[k] += at.slosh_phi[k][i] * e.q[i];
                e.y_dot[k] += at.slosh_phi[k][i] * e.q_dot[i];
            }
        }
        e
    }

    /// sum_i c_i q_i over the free modes.
    #[inline]
    pub fn modal_sum(&self, c: &[f64; MAX_MODES]) -> f64 {
        let mut s = 0.0;
        for i in 0..self.modes {
            s += c[i] * self.q[i];
        }
        s
    }
}
