//! The equations of motion of the pitch-plane flexible vehicle, as one pure derivative
//! function: time and state in, rates (and every derived quantity) out.
//!
//! Degrees of freedom: the reference point P (the neutral whole-vehicle CG) moving with
//! body-axis velocity (u, v), pitch theta, n free-free bending modes q_i, m slosh
//! displacements xi_k measured from the deformed centreline, and the controller states.
//! The accelerations (u', v', theta'', q_i'', xi_k'') couple through one symmetric mass
//! matrix, the Hessian of the kinetic energy, solved by Cholesky factorization each
//! evaluation. `docs/equations.md` derives every term; in short, with
//! y_k = sum phi_i(s_k) q_i + xi_k, S1 = sum m_k y_k, J2 = sum M_i q_i^2 + sum m_k y_k^2:
//!
//! - axial:  m u' - S1 theta'' = F_x + m theta' v + 2 theta' S1'
//! - lateral: m v' + sum m_k y_k'' = F_y - theta' (m u - theta' S1)
//! - pitch: (I + J2) theta'' + sum m_k d_k y_k'' - S1 u' = M_P - theta' J2' - theta' S1 v
//! - mode i: M_i (q_i'' + 2 z_i w_i q_i' + w_i^2 q_i) + sum m_k phi_ik (v' + d_k theta'' + y_k'')
//!   = Q_i - u theta' sum m_k phi_ik + theta'^2 (M_i q_i + sum m_k phi_ik y_k)
//! - slosh k: m_k (v' + d_k theta'' + y_k'') + c_k xi_k' + k_k xi_k
//!   = -m_k g cos(theta) - m_k u theta' + theta'^2 m_k y_k + m_k a_x sum phi_i'(s_k) q_i
//!
//! With `ModelOptions::p_delta` (on by default) the modes also carry the geometric stiffness
//! of the axial compression, + sum_l G_il q_l (`pdelta`), the slosh couple takes xi_k for
//! y_k, and the pitch equation the drag's moment D u_D at the cone's deflection: the modal
//! form of the P-delta moments that `loads` sums.
//!
//! The terms in S1, J2 and theta'^2 are the exact rotational kinematics of the modelled
//! points: with them, total momentum and energy are conserved to round-off when the
//! external forces are off (verification case 5); in flight they are negligible, and the
//! equations reduce to those of the seed paper's method (MODEL.md).

use crate::atmosphere;
use crate::control::{self, ControlOutput, CONTROL_STATES};
use crate::vehicle::mass::Snapshot;
use crate::vehicle::{Vehicle, MAX_MODES, MAX_TANKS};
use crate::wind::{WindMode, WindProfile};
use nalgebra::{SMatrix, SVector};

/// Largest number of acceleration unknowns: u', v', theta'', modes, slosh.
pub const MAX_DOF: usize = 3 + MAX_MODES + MAX_TANKS;
type Mat = SMatrix<f64, MAX_DOF, MAX_DOF>;
type Vect = SVector<f64, MAX_DOF>;

/// Solves the leading `dim` x `dim` block of the symmetric positive-definite system
/// `a x = rhs` by Cholesky factorization (nalgebra) at the smallest fixed size that holds
/// it, so that a rigid or a three-mode vehicle does not pay for the largest one. A matrix
/// that is not positive definite (it cannot be, physically) gives NaN accelerations, which
/// the integrator reports.
fn solve_mass_matrix(a: &Mat, rhs: &Vect, dim: usize) -> [f64; MAX_DOF] {
    fn solve<const N: usize>(a: &Mat, rhs: &Vect) -> [f64; MAX_DOF] {
        let m: SMatrix<f64, N, N> = a.fixed_view::<N, N>(0, 0).into_owned();
        let b: SVector<f64, N> = rhs.fixed_rows::<N>(0).into_owned();
        let mut out = [0.0; MAX_DOF];
        match m.cholesky() {
            Some(ch) => {
                let x = ch.solve(&b);
                out[..N].copy_from_slice(x.as_slice());
            }
            None => out[..N].fill(f64::NAN),
        }
        out
    }
    match dim {
        3 => solve::<3>(a, rhs),
        4 => solve::<4>(a, rhs),
        5 => solve::<5>(a, rhs),
        6 => solve::<6>(a, rhs),
        7 => solve::<7>(a, rhs),
        8 => solve::<8>(a, rhs),
        9 => solve::<9>(a, rhs),
        10 => solve::<10>(a, rhs),
        11 => solve::<11>(a, rhs),
        _ => solve::<MAX_DOF>(a, rhs),
    }
}

pub use crate::gravity::{Gravity, EARTH_RADIUS_M};

/// Which physics the derivative includes.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ModelOptions {
    /// How the profile's vector wind becomes the in-plane wind.
    pub wind_mode: WindMode,
    /// Factor on the in-plane wind (1 as measured, -1 as a headwind, 0 calm).
    pub wind_scale: f64,
    /// Bending modes and slosh free (true) or frozen (the rigid comparison).
    pub flexible: bool,
    /// With `flexible`: the bending modes free (false freezes them alone).
    pub bending: bool,
    /// With `flexible`: the slosh masses free (false freezes them alone, at their neutral
    /// positions).
    pub slosh: bool,
    /// With `flexible`: the static-aeroelastic reference. The free bending modes and slosh
    /// masses are held in static equilibrium at every instant under the instantaneous
    /// loads (modal inertia and damping dropped, K q = Q(q) solved each evaluation) instead
    /// of integrated; see [`crate::static_elastic`]. [`crate::flight::fly`] honours it;
    /// [`Model::evaluate`] itself always evaluates the dynamic equations.
    pub static_aeroelastic: bool,
    /// Gravity model.
    pub gravity: Gravity,
    /// Aerodynamic forces on.
    pub aerodynamics: bool,
    /// Thrust on (and propellant flowing).
    pub thrust: bool,
    /// Autopilot on (off: the gimbal command is zero).
    pub control: bool,
    /// Fly in a vacuum: zero ambient pressure and density (for verification).
    pub vacuum: bool,
    /// Axial specific force used for the slosh springs when thrust is off (m/s^2); `None`
    /// uses the actual one. For verification only.
    pub slosh_accel_override: Option<f64>,
    /// The atmosphere: US76, or the profile's measured air (`--atmosphere sounding`; a
    /// profile without measured air flies through US76, which the commands refuse).
    pub atmosphere: crate::wind::readers::air::AtmosphereModel,
    /// P-delta: the axial loads (axial inertia of every mass, drag on the nose cone) acting
    /// at the elastic deflection, in the pitch and modal equations: the drag's moment
    /// D u_D about the CG, and the geometric stiffness G_il = int P phi_i' phi_l' ds of
    /// the compression P(s) on the modes (`pdelta`), with the slosh masses' axial loads
    /// taken at their offset xi_k from the deflected tank. Off: the modal equations carry
    /// only the thrust at the gimbal and the couples m_k a_x y_k, as before.
    pub p_delta: bool,
}

impl Default for ModelOptions {
    fn default() -> Self {
        ModelOptions {
            wind_mode: WindMode::Magnitude,
            wind_scale: 1.0,
            flexible: true,
            bending: true,
            slosh: true,
            static_aeroelastic: false,
            gravity: Gravity::InverseSquare,
            aerodynamics: true,
            thrust: true,
            control: true,
            vacuum: false,
            slosh_accel_override: None,
            atmosphere: crate::wind::readers::air::AtmosphereModel::Standard,
            p_delta: true,
        }
    }
}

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
}

/// Vehicle properties interpolated to one time.
#[derive(Debug, Clone, Copy)]
pub struct Properties {
    /// Mass m (kg).
    pub mass_kg: f64,
    /// CG station x_cg (m).
    pub cg_m: f64,
    /// Pitch inertia about the CG (kg m^2).
    pub inertia_kg_m2: f64,
    /// Bending frequency w_i (rad/s).
    pub omega: [f64; MAX_MODES],
    /// Generalized mass M_i (kg).
    pub gen_mass: [f64; MAX_MODES],
    /// Modal damping z_i.
    pub zeta: [f64; MAX_MODES],
    /// phi_i(0), phi_i'(0).
    pub gimbal: [[f64; 2]; MAX_MODES],
    /// phi_i'(x_theta).
    pub slope_att: [f64; MAX_MODES],
    /// phi_i'(x_rate).
    pub slope_rate: [f64; MAX_MODES],
    /// Slosh mass m_k (kg).
    pub slosh_mass: [f64; MAX_TANKS],
    /// Slosh station s_k (m).
    pub slosh_station: [f64; MAX_TANKS],
    /// w_k^2 per unit axial specific force (1/m).
    pub slosh_fsq: [f64; MAX_TANKS],
    /// Slosh damping z_k.
    pub slosh_zeta: [f64; MAX_TANKS],
    /// phi_i(s_k) [k][i].
    pub slosh_phi: [[f64; MAX_MODES]; MAX_TANKS],
    /// phi_i'(s_k) [k][i].
    pub slosh_slope: [[f64; MAX_MODES]; MAX_TANKS],
    /// Interpolation: the two snapshots' indices and the weight of the second.
    pub weight: f64,
    /// Number of tanks (slosh masses), free or frozen.
    pub riding_tanks: usize,
}

/// (1 - f) a + f b: the interpolation between snapshots.
pub(crate) fn lerp(a: f64, b: f64, f: f64) -> f64 {
    a + f * (b - a)
}

/// The vehicle's properties at time `t`, interpolated between snapshots.
pub fn properties(v: &Vehicle, t: f64) -> (Properties, &Snapshot, &Snapshot) {
    let (a, b, f) = v.snapshot_pair(t);
    let n = a.modes;
    let mut p = Properties {
        mass_kg: lerp(a.mass.mass_kg, b.mass.mass_kg, f),
        cg_m: lerp(a.mass.cg_station_m, b.mass.cg_station_m, f),
        inertia_kg_m2: lerp(a.mass.pitch_inertia_kg_m2, b.mass.pitch_inertia_kg_m2, f),
        omega: [0.0; MAX_MODES],
        gen_mass: [0.0; MAX_MODES],
        zeta: [0.0; MAX_MODES],
        gimbal: [[0.0; 2]; MAX_MODES],
        slope_att: [0.0; MAX_MODES],
        slope_rate: [0.0; MAX_MODES],
        slosh_mass: [0.0; MAX_TANKS],
        slosh_station: [0.0; MAX_TANKS],
        slosh_fsq: [0.0; MAX_TANKS],
        slosh_zeta: [0.0; MAX_TANKS],
        slosh_phi: [[0.0; MAX_MODES]; MAX_TANKS],
        slosh_slope: [[0.0; MAX_MODES]; MAX_TANKS],
        weight: f,
        riding_tanks: a.slosh.len(),
    };
    for i in 0..n {
        p.omega[i] = lerp(a.frequency_rad_s[i], b.frequency_rad_s[i], f);
        p.gen_mass[i] = lerp(a.generalized_mass_kg[i], b.generalized_mass_kg[i], f);
        p.zeta[i] = v.modal_damping[i];
        p.gimbal[i] = [
            lerp(a.gimbal[i][0], b.gimbal[i][0], f),
            lerp(a.gimbal[i][1], b.gimbal[i][1], f),
        ];
        p.slope_att[i] = lerp(a.slope_attitude_sensor[i], b.slope_attitude_sensor[i], f);
        p.slope_rate[i] = lerp(a.slope_rate_sensor[i], b.slope_rate_sensor[i], f);
    }
    for (k, (sa, sb)) in a.slosh.iter().zip(&b.slosh).enumerate() {
        p.slosh_mass[k] = lerp(sa.mass_kg, sb.mass_kg, f);
        p.slosh_station[k] = lerp(sa.station_m, sb.station_m, f);
        p.slosh_fsq[k] = lerp(
            sa.frequency_squared_per_accel,
            sb.frequency_squared_per_accel,
            f,
        );
        p.slosh_zeta[k] = sa.damping_ratio;
        for i in 0..n {
            p.slosh_phi[k][i] = lerp(sa.phi[i], sb.phi[i], f);
            p.slosh_slope[k][i] = lerp(sa.slope[i], sb.slope[i], f);
        }
    }
    (p, a, b)
}

/// Everything the derivative computes at one (t, x), for outputs and loads.
#[derive(Debug, Clone, Copy)]
pub struct Evaluation {
    /// Time t (s).
    pub time_s: f64,
    /// Properties used.
    pub props: Properties,
    /// Altitude h (m).
    pub altitude_m: f64,
    /// In-plane wind W at the vehicle (m/s, tailwind positive, along +X).
    pub wind_m_s: f64,
    /// Air-relative velocity components at the CG in body axes (u_a, v_a) (m/s).
    pub air_velocity_m_s: [f64; 2],
    /// Airspeed V_a (m/s).
    pub airspeed_m_s: f64,
    /// Mach number M.
    pub mach: f64,
    /// Dynamic pressure q = rho V_a^2 / 2 (Pa).
    pub dynamic_pressure_pa: f64,
    /// Atmospheric density (kg/m^3).
    pub density_kg_m3: f64,
    /// Total angle of attack alpha_t = atan2(-v_a, u_a) (rad).
    pub alpha_total_rad: f64,
    /// Rigid angle of attack alpha = atan2(-v, u) (rad).
    pub alpha_rad: f64,
    /// C_N_alpha of the cone and the cylinder at this Mach (1/rad).
    pub normal_force_slopes: [f64; 2],
    /// Thrust T (N).
    pub thrust_n: f64,
    /// Axial force (drag) D (N).
    pub drag_n: f64,
    /// Total aerodynamic normal force N = int n ds (N, along +y).
    pub normal_force_n: f64,
    /// Aerodynamic pitching moment about the CG, int (s - x_cg) n ds (N m, nose up positive).
    pub aerodynamic_moment_n_m: f64,
    /// Generalized aerodynamic force of each mode, Q_i = int phi_i n ds (N).
    pub aerodynamic_generalized_force_n: [f64; MAX_MODES],
    /// Thrust direction angle psi = delta - sigma_g below the body axis (rad): the gimbal
    /// angle less the structure's slope at the gimbal.
    pub thrust_angle_rad: f64,
    /// Lateral thrust -T sin(psi) (N, along +y).
    pub thrust_lateral_n: f64,
    /// Pitching moment of the thrust about the CG, x_cg T sin(psi) - u_g T cos(psi) (N m).
    pub thrust_moment_n_m: f64,
    /// Axial specific force a_x = (T cos - D)/m (m/s^2).
    pub axial_specific_force_m_s2: f64,
    /// Gravity g (m/s^2).
    pub gravity_m_s2: f64,
    /// Control outputs.
    pub control: ControlOutput,
    /// Accelerations [u', v', theta'', q_i'', xi_k''] (unused entries zero).
    pub accel: [f64; MAX_DOF],
    /// Slosh displacement y_k = sum phi_ik q_i + xi_k (m).
    pub slosh_lateral_m: [f64; MAX_TANKS],
}

/// The equations of motion of one vehicle flying through one wind profile.
#[derive(Debug, Clone)]
pub struct Model<'a> {
    /// The vehicle.
    pub vehicle: &'a Vehicle,
    /// The wind profile (`None`: calm).
    pub wind: Option<&'a WindProfile>,
    /// Physics switches.
    pub options: ModelOptions,
    /// The state layout.
    pub layout: StateLayout,
    /// A wind added to the profile's at every altitude (m/s, tailwind positive): the wind
    /// input of the linear analysis ([`crate::linear`]). Zero in flight.
    pub wind_offset_m_s: f64,
    /// The loop opened at the actuator input: when set, the shaping filter is driven by
    /// this command (rad) instead of the autopilot's, which is still computed and returned
    /// in [`Evaluation::control`] ([`crate::linear`]). `None` in flight.
    pub actuator_input_rad: Option<f64>,
}

impl<'a> Model<'a> {
    /// A model of `vehicle` in `wind` with `options`.
    pub fn new(
        vehicle: &'a Vehicle,
        wind: Option<&'a WindProfile>,
        options: ModelOptions,
    ) -> Model<'a> {
        let modes = if options.flexible && options.bending {
            vehicle.modal_damping.len()
        } else {
            0
        };
        let slosh = if options.flexible && options.slosh {
            vehicle.tanks.len()
        } else {
            0
        };
        Model {
            vehicle,
            wind,
            options,
            layout: StateLayout { modes, slosh },
            wind_offset_m_s: 0.0,
            actuator_input_rad: None,
        }
    }

    /// The state at lift-off: on the pad, vertical, at rest.
    pub fn initial_state(&self) -> Vec<f64> {
        let mut x = vec![0.0; self.layout.len()];
        x[StateLayout::THETA] = std::f64::consts::FRAC_PI_2;
        x
    }

    /// Time at which the vehicle properties are taken (frozen when thrust is off).
    fn property_time(&self, t: f64) -> f64 {
        if self.options.thrust {
            t.min(self.vehicle.burn_time_s)
        } else {
            0.0
        }
    }

    /// The in-plane wind (m/s) at altitude `h`.
    pub fn wind_at(&self, h: f64) -> f64 {
        match self.wind {
            Some(w) => self.options.wind_scale * w.in_plane(h, self.options.wind_mode),
            None => 0.0,
        }
    }

    /// Evaluates the equations at (t, x): fills `dx` with the state derivative and returns
    /// every derived quantity. Pure: no state is kept between calls.
    pub fn evaluate(&self, t: f64, x: &[f64], dx: &mut [f64]) -> Evaluation {
        let v = self.vehicle;
        let lay = self.layout;
        let (n, ns) = (lay.modes, lay.slosh);
        let (p, sa, sb) = properties(v, self.property_time(t));
        let f = p.weight;
        let (m, xcg, i0) = (p.mass_kg, p.cg_m, p.inertia_kg_m2);
        let (u, vv) = (x[StateLayout::U], x[StateLayout::V]);
        let th = x[StateLayout::THETA];
        let thd = x[StateLayout::THETA_DOT];
        let (sth, cth) = th.sin_cos();
        let q = |i: usize| x[lay.q(i)];
        let qd = |i: usize| x[lay.q_dot(i)];

        // atmosphere and wind at the reference point
        let h = x[StateLayout::Z];
        // a NaN altitude (a diverged state) is evaluated at the pad: the derivative comes
        // out NaN and the integrator stops the flight naming the freedom (no panic)
        let h_atm = if h.is_nan() { 0.0 } else { h };
        let mut atm = atmosphere::state(h_atm.clamp(0.0, atmosphere::TOP_GEOMETRIC_M))
            .unwrap_or_else(|_| atmosphere::state(0.0).expect("sea level is in the table"));
        if let Some(air) = crate::wind::readers::air::measured(self.options.atmosphere, self.wind) {
            atm = air.state(h_atm);
        }
        if self.options.vacuum {
            atm.pressure_pa = 0.0;
            atm.density_kg_m3 = 0.0;
        }
        let g = self.options.gravity.at(h);
        let w = self.wind_at(h) + self.wind_offset_m_s;
        let ua = u - w * cth;
        let va = vv + w * sth;
        let vair = ua.hypot(va);
        let mach = vair / atm.speed_of_sound_m_s;
        let qbar = 0.5 * atm.density_kg_m3 * vair * vair;
        let alpha_t = if vair > 1e-9 { (-va).atan2(ua) } else { 0.0 };
        let alpha = if u.hypot(vv) > 1e-9 {
            (-vv).atan2(u)
        } else {
            0.0
        };

        // elastic deflection and slope at the gimbal, slosh displacements
        let mut ug = 0.0;
        let mut sigma = 0.0;
        for i in 0..n {
            ug += p.gimbal[i][0] * q(i);
            sigma += p.gimbal[i][1] * q(i);
        }
        // the slosh masses that move with the modes: the free ones, and with the bending free
        // and the slosh frozen, the frozen ones riding with the structure (xi_k = 0)
        let nt = if n > 0 { p.riding_tanks } else { ns };
        let mut y = [0.0; MAX_TANKS];
        let mut yd = [0.0; MAX_TANKS];
        for k in 0..nt {
            if k < ns {
                y[k] = x[lay.xi(k)];
                yd[k] = x[lay.xi_dot(k)];
            }
            for i in 0..n {
                y[k] += p.slosh_phi[k][i] * q(i);
                yd[k] += p.slosh_phi[k][i] * qd(i);
            }
        }

        // control
        let c0 = lay.control();
        let theta_c = v.pitch_program.eval(t);
        let mut theta_f = th;
        let mut rate_f = thd;
        for i in 0..n {
            theta_f += p.slope_att[i] * q(i);
            rate_f += p.slope_rate[i] * qd(i);
        }
        let cp = &v.control;
        let beta_c = if self.options.control {
            cp.attitude_gain * (theta_c - theta_f) - cp.rate_gain_s * rate_f
        } else {
            0.0
        };
        let delta = control::actuator_derivatives(
            cp,
            &x[c0..c0 + CONTROL_STATES],
            self.actuator_input_rad.unwrap_or(beta_c),
            &mut dx[c0..c0 + CONTROL_STATES],
        );

        // thrust
        let thrust = if self.options.thrust && t <= v.burn_time_s {
            v.propulsion.thrust(atm.pressure_pa)
        } else {
            0.0
        };
        let psi = delta - sigma;
        let (sps, cps) = psi.sin_cos();
        // lateral thrust at the gimbal and its moment about the CG (the axial thrust acts at
        // the gimbal's elastic deflection u_g)
        let thrust_lateral = -thrust * sps;
        let thrust_moment = xcg * thrust * sps - ug * thrust * cps;

        // aerodynamics through the influence coefficients
        let (mut normal, mut moment, mut drag) = (0.0, 0.0, 0.0);
        let mut q_aero = [0.0; MAX_MODES];
        let mut slopes = [0.0; 2];
        if self.options.aerodynamics && vair > 1e-6 {
            let (c_cone, c_cyl, c_a) = v.aero.coefficients(mach);
            slopes = [c_cone, c_cyl];
            drag = qbar * v.reference_area_m2() * c_a;
            let qs = qbar * v.reference_area_m2();
            let inv_v = 1.0 / vair.max(1.0);
            for (c, coef) in [c_cone, c_cyl].into_iter().enumerate() {
                if coef == 0.0 {
                    continue;
                }
                let (ca, cb) = (&sa.aero[c], &sb.aero[c]);
                let a0 = lerp(ca.a[0], cb.a[0], f);
                let a1 = lerp(ca.a[1], cb.a[1], f);
                let a2 = lerp(ca.a[2], cb.a[2], f);
                // moments about the CG: sum w (s - x)^k
                let b1 = a1 - xcg * a0;
                let b2 = a2 - 2.0 * xcg * a1 + xcg * xcg * a0;
                let mut nn = alpha_t * a0 - thd * b1 * inv_v;
                let mut mm = alpha_t * b1 - thd * b2 * inv_v;
                for l in 0..n {
                    let gl = lerp(ca.g[l][0], cb.g[l][0], f);
                    let gsl = lerp(ca.g[l][1], cb.g[l][1], f);
                    let fl = lerp(ca.f[l][0], cb.f[l][0], f);
                    let fsl = lerp(ca.f[l][1], cb.f[l][1], f);
                    nn += q(l) * gl - qd(l) * fl * inv_v;
                    mm += q(l) * (gsl - xcg * gl) - qd(l) * (fsl - xcg * fl) * inv_v;
                }
                normal += qs * coef * nn;
                moment += qs * coef * mm;
                for i in 0..n {
                    let fi = lerp(ca.f[i][0], cb.f[i][0], f);
                    let fsi = lerp(ca.f[i][1], cb.f[i][1], f);
                    let mut qi = alpha_t * fi - thd * (fsi - xcg * fi) * inv_v;
                    for l in 0..n {
                        qi += q(l) * lerp(ca.fg[i][l], cb.fg[i][l], f)
                            - qd(l) * lerp(ca.ff[i][l], cb.ff[i][l], f) * inv_v;
                    }
                    q_aero[i] += qs * coef * qi;
                }
            }
        }
        let ax = (thrust * cps - drag) / m;
        let slosh_ax = self.options.slosh_accel_override.unwrap_or(ax);

        // mass matrix and right-hand side
        let dim = 3 + n + ns;
        let mut a = Mat::zeros();
        for r in dim..MAX_DOF {
            a[(r, r)] = 1.0;
        }
        let mut rhs = Vect::zeros();
        let s1: f64 = (0..nt).map(|k| p.slosh_mass[k] * y[k]).sum();
        let s1d: f64 = (0..nt).map(|k| p.slosh_mass[k] * yd[k]).sum();
        let mut j2: f64 = (0..nt).map(|k| p.slosh_mass[k] * y[k] * y[k]).sum();
        let mut j2d: f64 = (0..nt).map(|k| 2.0 * p.slosh_mass[k] * y[k] * yd[k]).sum();
        for i in 0..n {
            j2 += p.gen_mass[i] * q(i) * q(i);
            j2d += 2.0 * p.gen_mass[i] * q(i) * qd(i);
        }
        a[(0, 0)] = m;
        a[(0, 2)] = -s1;
        a[(2, 0)] = -s1;
        a[(1, 1)] = m;
        a[(2, 2)] = i0 + j2;
        for k in 0..nt {
            let mk = p.slosh_mass[k];
            let dk = p.slosh_station[k] - xcg;
            let r = 3 + n + k;
            let free = k < ns;
            if free {
                a[(1, r)] = mk;
                a[(r, 1)] = mk;
                a[(2, r)] = mk * dk;
                a[(r, 2)] = mk * dk;
                a[(r, r)] = mk.max(1e-9);
            }
            for i in 0..n {
                let ph = p.slosh_phi[k][i];
                a[(1, 3 + i)] += mk * ph;
                a[(3 + i, 1)] += mk * ph;
                a[(2, 3 + i)] += mk * dk * ph;
                a[(3 + i, 2)] += mk * dk * ph;
                if free {
                    a[(3 + i, r)] = mk * ph;
                    a[(r, 3 + i)] = mk * ph;
                }
                for l in 0..n {
                    a[(3 + i, 3 + l)] += mk * ph * p.slosh_phi[k][l];
                }
            }
        }
        for i in 0..n {
            a[(3 + i, 3 + i)] += p.gen_mass[i];
        }

        // P-delta: the drag at the cone's elastic deflection u_D, and the geometric stiffness
        let mut drag_moment = 0.0;
        let mut geometric = [[0.0; MAX_MODES]; MAX_MODES];
        if self.options.p_delta && n > 0 {
            for i in 0..n {
                drag_moment += drag * q(i) * lerp(sa.aero[0].f[i][0], sb.aero[0].f[i][0], f);
            }
            let mut slosh_loads = [(0.0, 0.0); MAX_TANKS];
            for k in 0..v.tanks.len() {
                slosh_loads[k] = (p.slosh_station[k], p.slosh_mass[k]);
            }
            geometric = crate::pdelta::geometric_stiffness(
                v,
                sa,
                sb,
                f,
                n,
                (ax, drag),
                &slosh_loads[..v.tanks.len()],
            );
        }

        let fx = thrust * cps - drag - m * g * sth;
        let fy = thrust_lateral + normal - m * g * cth;
        rhs[0] = fx + m * thd * vv + 2.0 * thd * s1d;
        rhs[1] = fy - thd * (m * u - thd * s1);
        rhs[2] = moment + thrust_moment + g * sth * s1 - thd * j2d - thd * s1 * vv + drag_moment;
        for i in 0..n {
            let (wi, zi, mi) = (p.omega[i], p.zeta[i], p.gen_mass[i]);
            let mut sum_phi = 0.0;
            let mut sum_phi_y = 0.0;
            let mut couple = 0.0;
            for k in 0..nt {
                let mk = p.slosh_mass[k];
                sum_phi += mk * p.slosh_phi[k][i];
                sum_phi_y += mk * p.slosh_phi[k][i] * y[k];
                couple += p.slosh_slope[k][i] * mk * ax * y[k];
            }
            rhs[3 + i] = q_aero[i] + thrust_lateral * p.gimbal[i][0] + couple
                - g * cth * sum_phi
                - mi * (2.0 * zi * wi * qd(i) + wi * wi * q(i))
                - u * thd * sum_phi
                + thd * thd * (mi * q(i) + sum_phi_y);
            if self.options.p_delta {
                // the compression through the bent beam; the slosh masses' axial loads at
                // their offset from the deflected tank, xi_k (not y_k): their part at the
                // tank's deflection is in the compression
                for l in 0..n {
                    rhs[3 + i] += geometric[i][l] * q(l);
                }
                // (the frozen masses that ride with the structure too: at xi_k = 0 their
                // whole couple is in the compression)
                for k in 0..nt {
                    let mut uk = 0.0;
                    for l in 0..n {
                        uk += p.slosh_phi[k][l] * q(l);
                    }
                    rhs[3 + i] -= p.slosh_slope[k][i] * p.slosh_mass[k] * ax * uk;
                }
            }
        }
        for k in 0..ns {
            let mk = p.slosh_mass[k];
            let wk2 = p.slosh_fsq[k] * slosh_ax.max(0.0);
            let wk = wk2.sqrt();
            let xi = x[lay.xi(k)];
            let xid = x[lay.xi_dot(k)];
            // the axial specific force's component along the tilted tank's lateral
            // direction, m_k a_x sigma_k: the reciprocal of the couple m_k a_x phi_i'(s_k) xi_k
            // on the modes (docs/equations.md, "Slosh coupling")
            let sigma_k: f64 = (0..n).map(|i| p.slosh_slope[k][i] * q(i)).sum();
            rhs[3 + n + k] = -2.0 * p.slosh_zeta[k] * wk * mk * xid + mk * ax * sigma_k
                - mk * wk2 * xi
                - mk * g * cth
                - mk * u * thd
                + thd * thd * mk * y[k];
        }
        let accel = solve_mass_matrix(&a, &rhs, dim);

        // kinematics
        dx[StateLayout::X] = u * cth - vv * sth;
        dx[StateLayout::Z] = u * sth + vv * cth;
        dx[StateLayout::U] = accel[0];
        dx[StateLayout::V] = accel[1];
        dx[StateLayout::THETA] = thd;
        dx[StateLayout::THETA_DOT] = accel[2];
        for i in 0..n {
            dx[lay.q(i)] = qd(i);
            dx[lay.q_dot(i)] = accel[3 + i];
        }
        for k in 0..ns {
            dx[lay.xi(k)] = x[lay.xi_dot(k)];
            dx[lay.xi_dot(k)] = accel[3 + n + k];
        }
        Evaluation {
            time_s: t,
            props: p,
            altitude_m: h,
            wind_m_s: w,
            air_velocity_m_s: [ua, va],
            airspeed_m_s: vair,
            mach,
            dynamic_pressure_pa: qbar,
            density_kg_m3: atm.density_kg_m3,
            alpha_total_rad: alpha_t,
            alpha_rad: alpha,
            normal_force_slopes: slopes,
            thrust_n: thrust,
            drag_n: drag,
            normal_force_n: normal,
            aerodynamic_moment_n_m: moment,
            aerodynamic_generalized_force_n: q_aero,
            thrust_angle_rad: psi,
            thrust_lateral_n: thrust_lateral,
            thrust_moment_n_m: thrust_moment,
            axial_specific_force_m_s2: ax,
            gravity_m_s2: g,
            control: ControlOutput {
                attitude_command_rad: theta_c,
                sensed_attitude_rad: theta_f,
                sensed_rate_rad_s: rate_f,
                gimbal_command_rad: beta_c,
                gimbal_rad: delta,
            },
            accel,
            slosh_lateral_m: y,
        }
    }

    /// Typical magnitudes of the state components, for the integrator's absolute tolerance.
    pub fn state_scales(&self) -> Vec<f64> {
        let lay = self.layout;
        let mut s = vec![1.0; lay.len()];
        s[StateLayout::X] = 1000.0;
        s[StateLayout::Z] = 1000.0;
        s[StateLayout::U] = 100.0;
        s[StateLayout::V] = 10.0;
        s[StateLayout::THETA] = 1.0;
        s[StateLayout::THETA_DOT] = 0.1;
        for i in 0..lay.modes {
            s[lay.q(i)] = 0.01;
            s[lay.q_dot(i)] = 0.1;
        }
        for k in 0..lay.slosh {
            s[lay.xi(k)] = 0.1;
            s[lay.xi_dot(k)] = 0.1;
        }
        for c in 0..CONTROL_STATES {
            s[lay.control() + c] = 0.01;
        }
        s[lay.control() + 1] = 0.1;
        s[lay.control() + 4] = 0.1;
        s
    }
}

impl crate::integrate::OdeSystem for Model<'_> {
    fn dimension(&self) -> usize {
        self.layout.len()
    }
    fn derivative(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.evaluate(t, x, dx);
    }
}

// The derivative's unit tests (the rigid-rotation oracle, the segment sums by hand, the
// slender-body values) are in tests/oracles.rs, `mod derivative`, where the mutation run
// (scripts/mutants.sh, which builds only that test binary) sees them.
