//! The state vector's layout, the layout of the accelerations the mass matrix solves for,
//! and the elastic state read out of the state vector at one evaluation.

use crate::control::CONTROL_STATES;
use crate::vehicle::VehicleAt;
use crate::vehicle::{MAX_MODES, MAX_TANKS};

/// Largest number of acceleration unknowns: u', v', theta'', modes, slosh.
pub const MAX_DOF: usize = 3 + MAX_MODES + MAX_TANKS;

/// The longest state vector of the pitch plane (every mode, every slosh mass, the
/// controller).
pub const MAX_PITCH_STATE: usize = 6 + 2 * (MAX_MODES + MAX_TANKS) + CONTROL_STATES;

/// The longest yaw-plane block ([`StateLayout::yaw`]): crossrange, w, psi, Omega_y, the yaw
/// modes and slosh, the yaw controller, the body's roll phi.
pub const MAX_YAW_STATE: usize = 5 + 2 * (MAX_MODES + MAX_TANKS) + CONTROL_STATES;

/// The longest state vector (both planes).
pub const MAX_STATE: usize = MAX_PITCH_STATE + MAX_YAW_STATE;

/// Where each quantity lives in the state vector.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StateLayout {
    /// Number of bending modes in the state.
    pub modes: usize,
    /// Number of slosh masses in the state.
    pub slosh: usize,
    /// Whether the yaw plane is flown (the vector wind): its block follows the pitch plane's
    /// controller, [crossrange Y, w, psi, Omega_y, r_i, r_i', eta_k, eta_k', yaw controller,
    /// phi], with the same modes and slosh masses as the pitch plane. Flown in both planes,
    /// the rates at [`StateLayout::THETA_DOT`] and [`StateLayout::psi_dot`] are the body's
    /// (Omega_p, Omega_y) and theta, psi, phi the Euler angles of its attitude
    /// (docs/equations.md, "The yaw plane").
    pub yaw: bool,
}

impl StateLayout {
    /// A pitch-plane layout with `modes` modes and `slosh` slosh masses.
    pub fn pitch(modes: usize, slosh: usize) -> StateLayout {
        StateLayout {
            modes,
            slosh,
            yaw: false,
        }
    }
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
    /// Pitch rate theta' (rad/s; flown in both planes the body's pitch rate Omega_p, theta'
    /// cos(psi) rolled through phi with psi').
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
    /// Length of the pitch plane's part of the state vector (all of it without yaw).
    pub fn pitch_len(&self) -> usize {
        self.control() + CONTROL_STATES
    }
    /// Length of the state vector.
    pub fn len(&self) -> usize {
        if self.yaw {
            self.roll() + 1
        } else {
            self.pitch_len()
        }
    }
    /// Index of the crossrange position Y (m, to the left of the flight azimuth).
    pub fn crossrange(&self) -> usize {
        self.pitch_len()
    }
    /// Index of the yaw-normal body velocity w (m/s).
    pub fn w(&self) -> usize {
        self.pitch_len() + 1
    }
    /// Index of the yaw attitude psi (rad, the body axis turned toward -Y).
    pub fn psi(&self) -> usize {
        self.pitch_len() + 2
    }
    /// Index of the body's yaw rate Omega_y (rad/s; psi' when the body has not rolled
    /// from the Euler frame and does not pitch).
    pub fn psi_dot(&self) -> usize {
        self.pitch_len() + 3
    }
    /// Index of the yaw-plane modal coordinate r_i (m).
    pub fn r(&self, i: usize) -> usize {
        self.pitch_len() + 4 + i
    }
    /// Index of r_i' (m/s).
    pub fn r_dot(&self, i: usize) -> usize {
        self.pitch_len() + 4 + self.modes + i
    }
    /// Index of the yaw-plane slosh displacement eta_k (m).
    pub fn eta(&self, k: usize) -> usize {
        self.pitch_len() + 4 + 2 * self.modes + k
    }
    /// Index of eta_k' (m/s).
    pub fn eta_dot(&self, k: usize) -> usize {
        self.pitch_len() + 4 + 2 * self.modes + self.slosh + k
    }
    /// Index of the first yaw controller state.
    pub fn yaw_control(&self) -> usize {
        self.pitch_len() + 4 + 2 * self.modes + 2 * self.slosh
    }
    /// Index of the body's roll phi from the Euler frame of theta and psi (rad): the body
    /// frame does not roll, and the Euler frame rolls at theta' sin(psi) against it.
    pub fn roll(&self) -> usize {
        self.yaw_control() + CONTROL_STATES
    }
    /// The indices of the rigid-body and controller states (everything but the elastic
    /// coordinates and their rates), in order.
    pub fn rigid_and_control(&self) -> Vec<usize> {
        let mut out: Vec<usize> = (0..6).collect();
        out.extend(self.control()..self.pitch_len());
        if self.yaw {
            out.extend(self.crossrange()..self.r(0));
            out.extend(self.yaw_control()..self.len());
        }
        out
    }
    /// The index of the `j`-th elastic coordinate: the pitch modes q_i, the pitch slosh
    /// xi_k, then with yaw the yaw modes r_i and the yaw slosh eta_k.
    pub fn elastic_index(&self, j: usize) -> usize {
        let per_plane = self.modes + self.slosh;
        let (plane, j) = (j / per_plane.max(1), j % per_plane.max(1));
        match (plane, j < self.modes) {
            (0, true) => self.q(j),
            (0, false) => self.xi(j - self.modes),
            (_, true) => self.r(j),
            (_, false) => self.eta(j - self.modes),
        }
    }
    /// The pairs (pitch index, yaw index) of the states that are the same quantity in the
    /// two planes (downrange and crossrange, v and w, the attitudes, the rates, each mode,
    /// each slosh mass, each controller state): the integrator's error norm takes each pair
    /// as one vector. Empty without yaw.
    pub fn plane_pairs(&self) -> Vec<(usize, usize)> {
        if !self.yaw {
            return Vec::new();
        }
        let mut out = vec![
            (Self::X, self.crossrange()),
            (Self::V, self.w()),
            (Self::THETA, self.psi()),
            (Self::THETA_DOT, self.psi_dot()),
        ];
        for i in 0..self.modes {
            out.push((self.q(i), self.r(i)));
            out.push((self.q_dot(i), self.r_dot(i)));
        }
        for k in 0..self.slosh {
            out.push((self.xi(k), self.eta(k)));
            out.push((self.xi_dot(k), self.eta_dot(k)));
        }
        for c in 0..CONTROL_STATES {
            out.push((self.control() + c, self.yaw_control() + c));
        }
        out
    }
    /// The attitude pair's first component and the body's roll, measured with the pair in
    /// the integrator's error norm ([`crate::numerics::Integrator::with_third`]); None
    /// without yaw.
    pub fn roll_with_attitudes(&self) -> Option<(usize, usize)> {
        self.yaw.then(|| (Self::THETA, self.roll()))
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

/// Where the elastic coordinates of one plane live in the state vector.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plane {
    /// The pitch plane (the seed paper's): q_i, xi_k.
    Pitch,
    /// The yaw plane: r_i, eta_k.
    Yaw,
}

impl Plane {
    /// The symbol of this plane's modal coordinates, as its time series and warnings name
    /// them: q (q_i) in pitch, r (r_i) in yaw.
    pub fn modal_symbol(self) -> &'static str {
        match self {
            Plane::Pitch => "q",
            Plane::Yaw => "r",
        }
    }

    /// The symbol of this plane's slosh displacements: xi (xi_k) in pitch, eta (eta_k) in yaw.
    pub fn slosh_symbol(self) -> &'static str {
        match self {
            Plane::Pitch => "xi",
            Plane::Yaw => "eta",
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

impl RigidState {
    /// The pitch plane's (u, v, theta, theta') of the state `x`.
    #[inline(always)]
    pub fn pitch(x: &[f64]) -> RigidState {
        RigidState {
            u: x[StateLayout::U],
            v: x[StateLayout::V],
            theta: x[StateLayout::THETA],
            theta_dot: x[StateLayout::THETA_DOT],
        }
    }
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
    /// The pitch plane's elastic state of `x` (laid out by `lay`) on the vehicle at `at`.
    pub fn new(lay: &StateLayout, at: &VehicleAt, x: &[f64]) -> ElasticState {
        ElasticState::of_plane(Plane::Pitch, lay, at, x)
    }

    /// The elastic state of `plane` in `x` (laid out by `lay`) on the vehicle at `at`: the
    /// yaw plane's modes r_i and slosh eta_k in the fields of the pitch plane's (the yaw
    /// plane takes the same mode shapes, frequencies and slosh analogs; all zero when `lay`
    /// has no yaw).
    #[inline(always)]
    pub fn of_plane(plane: Plane, lay: &StateLayout, at: &VehicleAt, x: &[f64]) -> ElasticState {
        let (n, ns) = (lay.modes, lay.slosh);
        let yaw = plane == Plane::Yaw;
        if yaw && !lay.yaw {
            return ElasticState {
                modes: n,
                slosh: ns,
                riding: if n > 0 { at.riding_tanks } else { ns },
                ..ElasticState::default()
            };
        }
        let (q, qd, xi, xid) = if yaw {
            (lay.r(0), lay.r_dot(0), lay.eta(0), lay.eta_dot(0))
        } else {
            (lay.q(0), lay.q_dot(0), lay.xi(0), lay.xi_dot(0))
        };
        let mut e = ElasticState {
            modes: n,
            slosh: ns,
            riding: if n > 0 { at.riding_tanks } else { ns },
            ..ElasticState::default()
        };
        e.q[..n].copy_from_slice(&x[q..q + n]);
        e.q_dot[..n].copy_from_slice(&x[qd..qd + n]);
        for i in 0..n {
            e.gimbal_deflection_m += at.gimbal[i][0] * e.q[i];
            e.gimbal_slope_rad += at.gimbal[i][1] * e.q[i];
        }
        for k in 0..e.riding {
            if k < ns {
                e.xi[k] = x[xi + k];
                e.xi_dot[k] = x[xid + k];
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
