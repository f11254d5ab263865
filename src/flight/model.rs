//! The equations of motion of the pitch-plane flexible vehicle, as one pure derivative
//! function: time and state in, rates (and every derived quantity) out.
//!
//! Degrees of freedom: the reference point P (the neutral whole-vehicle CG) moving with
//! body-axis velocity (u, v), pitch theta, n free-free bending modes q_i, m slosh
//! displacements xi_k measured from the deformed centreline, and the controller states.
//! The accelerations (u', v', theta'', q_i'', xi_k'') couple through one symmetric mass
//! matrix. [`Model::evaluate`] composes the terms, each in its own file of this module:
//!
//! | term | file |
//! |---|---|
//! | air data: atmosphere, wind, airspeed, angle of attack | `air.rs` |
//! | autopilot: sensors and law | `autopilot.rs` |
//! | thrust and gimbal | `thrust.rs` |
//! | aerodynamics (the normal-force formula), drag | `aerodynamics.rs` |
//! | gust penetration: the wind at each segment's altitude | `penetration.rs` |
//! | P-delta: geometric stiffness, drag moment | `pdelta.rs` |
//! | mass matrix and its solution | `mass_matrix.rs` |
//! | rigid-body equations | `rigid_body.rs` |
//! | bending-mode equations | `bending.rs` |
//! | slosh equations | `slosh.rs` |
//! | kinematics | `kinematics.rs` |
//! | loads along the body | `loads.rs` |
//!
//! `docs/equations.md` derives every term. The terms in S1, J2 and theta'^2 are the exact
//! rotational kinematics of the modelled points: with them, total momentum and energy are
//! conserved to round-off when the external forces are off (verification case 5); in flight
//! they are negligible, and the equations reduce to those of the seed paper's method
//! (MODEL.md).

use super::state::{ElasticState, RigidState, StateLayout, MAX_DOF};
use super::terms::aerodynamics::{aero_loads, AeroLoads};
use super::terms::air::{air_data, AirData};
use super::terms::forces::Forces;
use super::terms::penetration::Penetration;
use super::terms::{
    autopilot, bending, kinematics, mass_matrix, pdelta, rigid_body, slosh, thrust,
};
use crate::control::{ControlOutput, CONTROL_STATES};
use crate::vehicle::VehicleAt;
use crate::vehicle::{Vehicle, MAX_MODES, MAX_TANKS};
use crate::wind::WindProfile;

pub use crate::flight::ModelOptions;

/// Everything the derivative computes at one (t, x), for outputs and loads.
#[derive(Debug, Clone, Copy)]
pub struct Evaluation<'v> {
    /// Time t (s).
    pub time_s: f64,
    /// The vehicle at the time its properties were taken.
    pub vehicle_at: VehicleAt<'v>,
    /// The rigid-body velocities and attitude.
    pub rigid: RigidState,
    /// The elastic state.
    pub elastic: ElasticState,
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
    /// sin and cos of the attitude theta.
    pub sin_cos_theta: (f64, f64),
    /// Control outputs.
    pub control: ControlOutput,
    /// Accelerations [u', v', theta'', q_i'', xi_k''] (unused entries zero), laid out by
    /// [`super::state::AccelerationLayout`].
    pub accel: [f64; MAX_DOF],
    /// Slosh displacement y_k = sum phi_ik q_i + xi_k (m).
    pub slosh_lateral_m: [f64; MAX_TANKS],
    /// What the extra local angles of gust penetration need (None: none, every segment at
    /// the reference point's wind), for the loads to take the angles the forces took.
    pub(crate) penetration: Option<Penetration<'v>>,
}

/// The time at which a flight of `vehicle` with `options` takes the vehicle's properties at
/// time `t` (s): `t` until burnout and the burnout values after it; with the thrust off, the
/// lift-off values throughout.
pub fn property_time(vehicle: &Vehicle, options: &ModelOptions, t: f64) -> f64 {
    if options.thrust {
        t.min(vehicle.burn_time_s)
    } else {
        0.0
    }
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
        let modes = if options.response.bending() {
            vehicle.modal_damping.len()
        } else {
            0
        };
        let slosh = if options.response.slosh() {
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
    pub fn property_time(&self, t: f64) -> f64 {
        property_time(self.vehicle, &self.options, t)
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
    #[inline]
    pub fn evaluate(&self, t: f64, x: &[f64], dx: &mut [f64]) -> Evaluation<'a> {
        self.evaluate_inline(t, x, dx)
    }

    /// The state derivative at (t, x) alone, into `dx`: [`Model::evaluate`] without the
    /// record of the derived quantities (the integrator's call, made about 25,000 times a
    /// flight; what only the record needs is then not computed).
    #[inline]
    pub fn rates(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.evaluate_inline(t, x, dx);
    }

    /// [`Model::evaluate`], inlined where it is called.
    #[inline(always)]
    fn evaluate_inline(&self, t: f64, x: &[f64], dx: &mut [f64]) -> Evaluation<'a> {
        let (o, lay) = (&self.options, self.layout);
        let at = self.vehicle.at(self.property_time(t));
        let rigid = RigidState {
            u: x[StateLayout::U],
            v: x[StateLayout::V],
            theta: x[StateLayout::THETA],
            theta_dot: x[StateLayout::THETA_DOT],
        };
        let sc = rigid.theta.sin_cos();
        let el = ElasticState::new(&lay, &at, x);
        let wind = |h: f64| self.wind_at(h) + self.wind_offset_m_s;
        let air = air_data(&self.options, self.wind, wind, x, sc);
        let offset = self.wind_offset_m_s;
        let pen = Penetration::new(o, self.wind, offset, &air, sc);
        let control = (o.control, self.actuator_input_rad);
        let ap = autopilot::autopilot(&at, t, &rigid, &el, &lay, x, dx, control);
        let th = thrust::thrust_and_gimbal(&at, t, air.pressure_pa, ap.gimbal_rad, &el, o.thrust);
        let aero = aero_loads(
            &at,
            &air,
            rigid.theta_dot,
            &el,
            o.aerodynamics,
            pen.as_ref(),
        );
        let forces = self.forces(&at, &el, &air, th, aero, sc);
        let sums = mass_matrix::inertia_sums(&at, &el);
        let a = mass_matrix::mass_matrix_parts(&at, &el, &sums);
        let mut rhs = mass_matrix::DofVector::zeros();
        rhs.as_mut_slice()[..3]
            .copy_from_slice(&rigid_body::right_hand_side(&at, &rigid, &sums, &forces));
        let n = lay.modes;
        bending::right_hand_side(&at, &rigid, &el, &forces, &mut rhs.as_mut_slice()[3..3 + n]);
        slosh::right_hand_side(&at, &rigid, &el, &forces, &mut rhs.as_mut_slice()[3 + n..]);
        let accel = mass_matrix::solve_structured(&a, &rhs);
        kinematics::state_derivative(&lay, &rigid, sc, x, &accel, dx);
        Evaluation::new(t, at, rigid, el, &air, &forces, ap, accel, pen)
    }

    /// The forces on the vehicle at `at`: thrust `th`, aerodynamics `aero`, the axial
    /// specific force and, with P-delta, the geometric stiffness and the drag's moment.
    fn forces(
        &self,
        at: &VehicleAt,
        el: &ElasticState,
        air: &AirData,
        th: thrust::ThrustAt,
        aero: AeroLoads,
        sin_cos_theta: (f64, f64),
    ) -> Forces {
        let ax = (th.thrust_n * th.cos_angle - aero.drag_n) / at.mass_kg;
        let p_delta = self.options.p_delta && el.modes > 0;
        Forces {
            thrust: th,
            aero,
            axial_specific_force_m_s2: ax,
            slosh_specific_force_m_s2: self.options.slosh_accel_override.unwrap_or(ax),
            gravity_m_s2: air.gravity_m_s2,
            sin_cos_theta,
            geometric_stiffness: if p_delta {
                pdelta::geometric_stiffness(at, el.modes, (ax, aero.drag_n))
            } else {
                [[0.0; MAX_MODES]; MAX_MODES]
            },
            drag_moment_n_m: if p_delta {
                pdelta::drag_moment(at, aero.drag_n, el)
            } else {
                0.0
            },
            p_delta: self.options.p_delta,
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

impl crate::numerics::OdeSystem for Model<'_> {
    fn dimension(&self) -> usize {
        self.layout.len()
    }
    fn derivative(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.rates(t, x, dx);
    }
}

// The derivative's unit tests (the rigid-rotation oracle, the segment sums by hand, the
// slender-body values) are in tests/verification/oracles.rs, `mod derivative`, where the mutation run
// (scripts/mutants.sh, which builds only that test binary) sees them.

impl<'v> Evaluation<'v> {
    /// Rigid angle of attack alpha = atan2(-v, u) (rad), from the body velocity
    /// (`rigid_angle_of_attack` of the air term).
    pub fn alpha_rad(&self) -> f64 {
        super::terms::air::rigid_angle_of_attack(self.rigid.u, self.rigid.v)
    }

    /// The modal accelerations q_i'' and the free slosh masses' accelerations xi_k''.
    pub fn elastic_accelerations(&self) -> (&[f64], &[f64]) {
        let acc = super::state::AccelerationLayout {
            modes: self.elastic.modes,
            slosh: self.elastic.slosh,
        };
        (
            &self.accel[acc.q(0)..acc.q(0) + acc.modes],
            &self.accel[acc.xi(0)..acc.xi(0) + acc.slosh],
        )
    }

    /// The evaluation record of the terms computed at time `t`, with the gust penetration
    /// `penetration` the forces took.
    #[allow(clippy::too_many_arguments)]
    fn new(
        t: f64,
        at: VehicleAt<'v>,
        rigid: RigidState,
        el: ElasticState,
        air: &AirData,
        f: &Forces,
        control: ControlOutput,
        accel: [f64; MAX_DOF],
        penetration: Option<Penetration<'v>>,
    ) -> Evaluation<'v> {
        Evaluation {
            time_s: t,
            vehicle_at: at,
            rigid,
            elastic: el,
            altitude_m: air.altitude_m,
            wind_m_s: air.wind_m_s,
            air_velocity_m_s: air.air_velocity_m_s,
            airspeed_m_s: air.airspeed_m_s,
            mach: air.mach,
            dynamic_pressure_pa: air.dynamic_pressure_pa,
            density_kg_m3: air.density_kg_m3,
            alpha_total_rad: air.alpha_total_rad,
            normal_force_slopes: f.aero.normal_force_slopes,
            thrust_n: f.thrust.thrust_n,
            drag_n: f.aero.drag_n,
            normal_force_n: f.aero.normal_n,
            aerodynamic_moment_n_m: f.aero.moment_n_m,
            aerodynamic_generalized_force_n: f.aero.generalized_n,
            thrust_angle_rad: f.thrust.angle_rad,
            thrust_lateral_n: f.thrust.lateral_n,
            thrust_moment_n_m: f.thrust.moment_n_m,
            axial_specific_force_m_s2: f.axial_specific_force_m_s2,
            gravity_m_s2: f.gravity_m_s2,
            sin_cos_theta: f.sin_cos_theta,
            control,
            accel,
            slosh_lateral_m: el.y,
            penetration,
        }
    }
}
