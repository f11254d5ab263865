//! The equations of motion of the pitch-plane flexible vehicle, as one pure derivative
//! function: time and state in, rates (and every derived quantity) out. Flown in both
//! planes (the vector wind, [`Model::evaluate`] on a layout with yaw) the yaw plane adds the
//! same terms with its own state (docs/equations.md, "The yaw plane").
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
//! | the two planes' coupling and the body frame (flown in both planes) | `cross_plane.rs` |
//! | loads along the body | `loads.rs` |
//!
//! `docs/equations.md` derives every term. The terms in S1, J2 and theta'^2 are the exact
//! rotational kinematics of the modelled points: with them, total momentum and energy are
//! conserved to round-off when the external forces are off (verification case 5); in flight
//! they are negligible, and the equations reduce to those of the seed paper's method
//! (MODEL.md).

use super::state::{ElasticState, Plane, RigidState, StateLayout, MAX_DOF};
use super::terms::aerodynamics::{
    aero_loads, aero_loads_in_planes, penetration_sums_in_planes, AeroLoads, KeptAngles,
};
use super::terms::air::{air_data, air_data_in_planes, AirData};
use super::terms::cross_plane;
use super::terms::forces::Forces;
use super::terms::penetration::Penetration;
use super::terms::{
    autopilot, bending, kinematics, mass_matrix, pdelta, rigid_body, slosh, thrust,
};
use crate::control::{ControlOutput, CONTROL_STATES};
use crate::vehicle::VehicleAt;
use crate::vehicle::{Vehicle, MAX_MODES, MAX_TANKS};
use crate::wind::{WindAxes, WindMode, WindProfile};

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
    /// sin and cos of the attitude theta: gravity's axial and normal direction cosines in
    /// the plane's terms (sin(theta) cos(psi) and cos(theta) flown in both planes; see
    /// [`YawPlane::gravity_direction`] for the yaw plane's).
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
    /// The other plane's share of the axial acceleration of the body, psi' w in the pitch
    /// plane's evaluation (theta' v in the yaw plane's view; zero flown in one plane): the
    /// axial acceleration of a point of the axis is u' - theta' v - psi' w + g sin(theta)
    /// cos(psi), which the loads' axial field takes.
    pub other_plane_axial_m_s2: f64,
    /// The total angle of attack of both planes alpha_T = atan2(|(v_a, w_a)|, u_a) (rad,
    /// never negative; |alpha_t| flown in the pitch plane alone).
    pub total_angle_of_attack_rad: f64,
    /// The yaw plane (None: flown in the pitch plane alone).
    pub yaw: Option<YawPlane<'v>>,
}

/// The yaw plane of an evaluation of a flight in both planes, in the pitch plane's terms
/// ([`Evaluation::yaw_view`] makes of it an evaluation the loads read as they read the
/// pitch plane's). The yaw plane is the pitch plane turned 90 degrees about the vertical
/// (in vertical flight a crosswind along +Y loads it exactly as a tailwind along +X loads
/// the pitch plane): w the yaw-normal body velocity, psi the yaw attitude (the body axis
/// turned toward -Y), r_i its modal coordinates, eta_k its slosh displacements.
#[derive(Debug, Clone, Copy)]
pub struct YawPlane<'v> {
    /// (u, w, psi, psi') in the fields (u, v, theta, theta_dot).
    pub rigid: RigidState,
    /// The yaw plane's modes r_i and slosh eta_k.
    pub elastic: ElasticState,
    /// Crosswind W_c at the vehicle (m/s, along +Y).
    pub crosswind_m_s: f64,
    /// Air-relative velocity along the yaw-normal axis w_a (m/s).
    pub air_velocity_m_s: f64,
    /// The sideslip beta (rad): the yaw plane's angle of the air.
    pub sideslip_rad: f64,
    /// The yaw plane's aerodynamic normal force, moment about the CG and generalized forces.
    pub aero: AeroLoads,
    /// The yaw plane's thrust angle psi_y = delta_y - sigma_gy (rad), lateral thrust (N) and
    /// its moment about the CG (N m).
    pub thrust: thrust::ThrustAt,
    /// (sin theta cos psi, -sin psi sin theta): gravity's axial and (negated) yaw-normal
    /// direction cosines, in the place of the pitch plane's (sin theta, cos theta).
    pub gravity_direction: (f64, f64),
    /// The yaw autopilot's outputs (its attitude command zero).
    pub control: ControlOutput,
    /// [u', w', psi'', r_i'', eta_k''], laid out as [`Evaluation::accel`].
    pub accel: [f64; MAX_DOF],
    /// The yaw plane's gust penetration.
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
    /// A crosswind added to the profile's at every altitude (m/s, along +Y): the yaw
    /// plane's wind input of the linear analysis ([`crate::linear`]), the counterpart of
    /// [`Model::wind_offset_m_s`]. Zero in flight; used only flown in both planes.
    pub crosswind_offset_m_s: f64,
    /// The yaw loop opened at its actuator input: when set, the yaw plane's shaping filter
    /// is driven by this command (rad) instead of the yaw autopilot's, which is still
    /// computed and returned in [`YawPlane::control`] ([`crate::linear`]), the counterpart
    /// of [`Model::actuator_input_rad`]. `None` in flight; used only flown in both planes.
    pub yaw_actuator_input_rad: Option<f64>,
    /// The axes of the wind mode the model was made with ([`Model::wind_axes`]).
    axes: (WindMode, WindAxes),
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
            layout: StateLayout {
                modes,
                slosh,
                yaw: options.wind_mode.is_two_plane(),
            },
            wind_offset_m_s: 0.0,
            actuator_input_rad: None,
            crosswind_offset_m_s: 0.0,
            yaw_actuator_input_rad: None,
            axes: (options.wind_mode, options.wind_mode.axes()),
        }
    }

    /// The axes of the options' wind mode ([`WindMode::axes`]): taken once when the model
    /// is made (again if the options' mode has changed since).
    #[inline]
    pub fn wind_axes(&self) -> WindAxes {
        match self.axes {
            (mode, axes) if mode == self.options.wind_mode => axes,
            _ => self.options.wind_mode.axes(),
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
            Some(w) => self.options.wind_scale * self.wind_axes().in_plane(w.sample(h)),
            None => 0.0,
        }
    }

    /// The in-plane wind and the crosswind (m/s) at altitude `h`, from one look-up of the
    /// profile: ([`Model::wind_at`], [`Model::crosswind_at`]) to the bit.
    pub fn winds_at(&self, h: f64) -> (f64, f64) {
        match self.wind {
            Some(p) => {
                let (s, axes) = (p.sample(h), self.wind_axes());
                let scale = self.options.wind_scale;
                (scale * axes.in_plane(s), scale * axes.crosswind(s))
            }
            None => (0.0, 0.0),
        }
    }

    /// The crosswind W_c (m/s, along +Y) at altitude `h`: zero unless the wind mode flies
    /// both planes.
    pub fn crosswind_at(&self, h: f64) -> f64 {
        match self.wind {
            Some(w) => self.options.wind_scale * self.wind_axes().crosswind(w.sample(h)),
            None => 0.0,
        }
    }

    /// Evaluates the equations at (t, x): fills `dx` with the state derivative and returns
    /// every derived quantity. Pure: no state is kept between calls.
    #[inline]
    pub fn evaluate(&self, t: f64, x: &[f64], dx: &mut [f64]) -> Evaluation<'a> {
        self.evaluate_keeping_angles(t, x, dx, None)
    }

    /// [`Model::evaluate`], the extra local angles of gust penetration its pass along the
    /// body took appended to `keep` where given ([`KeptAngles`]: one per segment midpoint
    /// where the pass was made, none where there was no pass), so that the loads of the same
    /// evaluation need not take them again ([`super::loads::sample_loads`] would find the
    /// same, to the bit).
    #[inline]
    pub fn evaluate_keeping_angles(
        &self,
        t: f64,
        x: &[f64],
        dx: &mut [f64],
        keep: Option<&mut KeptAngles>,
    ) -> Evaluation<'a> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor has AVX2, checked just above.
            return unsafe { self.evaluate_avx2(t, x, dx, keep) };
        }
        self.evaluate_inline(t, x, dx, keep)
    }

    /// [`Model::evaluate`] compiled for AVX2, as [`Model::rates_avx2`].
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn evaluate_avx2(
        &self,
        t: f64,
        x: &[f64],
        dx: &mut [f64],
        keep: Option<&mut KeptAngles>,
    ) -> Evaluation<'a> {
        self.evaluate_inline(t, x, dx, keep)
    }

    /// The state derivative at (t, x) alone, into `dx`: [`Model::evaluate`] without the
    /// record of the derived quantities (the integrator's call, made about 25,000 times a
    /// flight; what only the record needs is then not computed).
    #[inline]
    pub fn rates(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor has AVX2, checked just above.
            unsafe { self.rates_avx2(t, x, dx) };
            return;
        }
        self.evaluate_inline(t, x, dx, None);
    }

    /// [`Model::rates`] compiled for AVX2: the same operations in the same order (no fused
    /// multiply-add), in AVX2's encodings (its broadcasts and three-operand forms, fewer
    /// instructions).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn rates_avx2(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.evaluate_inline(t, x, dx, None);
    }

    /// [`Model::evaluate`], inlined where it is called, its angles of penetration kept in
    /// `keep` where given ([`Model::evaluate_keeping_angles`]).
    #[inline(always)]
    fn evaluate_inline(
        &self,
        t: f64,
        x: &[f64],
        dx: &mut [f64],
        keep: Option<&mut KeptAngles>,
    ) -> Evaluation<'a> {
        if self.layout.yaw {
            return self.evaluate_two_plane(t, x, dx, keep);
        }
        let (o, lay) = (&self.options, self.layout);
        let at = self.vehicle.at(self.property_time(t));
        let rigid = RigidState::pitch(x);
        let sc = rigid.theta.sin_cos();
        let el = ElasticState::new(&lay, &at, x);
        let wind = |h: f64| self.wind_at(h) + self.wind_offset_m_s;
        let air = air_data(&self.options, self.wind, wind, x, sc);
        let offset = self.wind_offset_m_s;
        let pen = Penetration::new(o, (self.wind, self.wind_axes()), offset, &air, sc);
        let control = (o.control, self.actuator_input_rad);
        let theta_c = self.vehicle.pitch_program.eval(t);
        let ap = autopilot::autopilot(&at, theta_c, &rigid, &el, lay.control(), x, dx, control);
        let th = thrust::thrust_and_gimbal(&at, t, air.pressure_pa, ap.gimbal_rad, &el, o.thrust);
        let aero = aero_loads(
            &at,
            &air,
            rigid.theta_dot,
            &el,
            o.aerodynamics,
            (pen.as_ref(), keep),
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

    /// [`Model::evaluate`] of a flight in both planes (docs/equations.md, "The yaw plane"):
    /// the yaw plane is the pitch plane's equations with its own state (w, psi, Omega_y, r_i,
    /// eta_k, its controller), the crosswind, the sideslip, its gravity and no pitch
    /// program, all on the axes of the non-rolling body (the Euler frame of theta and psi
    /// rolled through phi); the planes share the axial velocity u, the airspeed, the dynamic
    /// pressure and the Mach number, and couple through the exact rotating-frame terms
    /// (`cross_plane.rs`: the axial equation, the lateral products of the two rates, the
    /// deflections' product of inertia), the attitude errors and the engine's two axes.
    #[inline(always)]
    fn evaluate_two_plane(
        &self,
        t: f64,
        x: &[f64],
        dx: &mut [f64],
        keep: Option<&mut KeptAngles>,
    ) -> Evaluation<'a> {
        let (o, lay) = (&self.options, self.layout);
        let at = self.vehicle.at(self.property_time(t));
        let rigid = RigidState::pitch(x);
        let yaw = RigidState {
            u: rigid.u,
            v: x[lay.w()],
            theta: x[lay.psi()],
            theta_dot: x[lay.psi_dot()],
        };
        let (sth, cth) = rigid.theta.sin_cos();
        let (sps, cps) = yaw.theta.sin_cos();
        let sc_phi = x[lay.roll()].sin_cos();
        let el = ElasticState::new(&lay, &at, x);
        let el_y = ElasticState::of_plane(Plane::Yaw, &lay, &at, x);
        // both components from one look-up of the profile at the altitude air_data takes
        let (w, wc) = self.winds_at(x[StateLayout::Z]);
        let wind = |_: f64| w + self.wind_offset_m_s;
        let crosswind = |_: f64| wc + self.crosswind_offset_m_s;
        let air = air_data_in_planes(
            o,
            self.wind,
            (wind, Some(crosswind)),
            x,
            (sth, cth),
            Some((yaw.v, (sps, cps), sc_phi)),
        );
        let offsets = (self.wind_offset_m_s, self.crosswind_offset_m_s);
        let profile = (self.wind, self.wind_axes());
        let (pen, pen_y) =
            Penetration::in_planes(o, profile, offsets, &air, (sth, cth), (sps, cps), sc_phi);
        // the autopilots see the body's attitude errors and rates (cross_plane.rs)
        let theta_c = self.vehicle.pitch_program.eval(t);
        let attitudes = (rigid.theta, yaw.theta);
        let (th_p, th_y) = cross_plane::sensed_attitudes(theta_c, attitudes, (sps, cps), sc_phi);
        let sensed = RigidState {
            theta: th_p,
            ..rigid
        };
        let sensed_y = RigidState { theta: th_y, ..yaw };
        let control = (o.control, self.actuator_input_rad);
        let ap = autopilot::autopilot(&at, theta_c, &sensed, &el, lay.control(), x, dx, control);
        let c_y = lay.yaw_control();
        let control_y = (o.control, self.yaw_actuator_input_rad);
        let ap_y = autopilot::autopilot(&at, 0.0, &sensed_y, &el_y, c_y, x, dx, control_y);
        let gimbal = (ap.gimbal_rad, ap_y.gimbal_rad);
        let p = air.pressure_pa;
        let (th, th_y) = thrust::thrust_on_two_axes(&at, t, p, gimbal, (&el, &el_y), o.thrust);
        let sums = if o.aerodynamics && air.airspeed_m_s > 1e-6 {
            penetration_sums_in_planes(&at, lay.modes, (pen.as_ref(), pen_y.as_ref()), keep)
        } else {
            (None, None)
        };
        let yaw_air = air.yaw_view();
        let (aero, aero_y) = aero_loads_in_planes(
            &at,
            (&air, &yaw_air),
            (rigid.theta_dot, yaw.theta_dot),
            (&el, &el_y),
            o.aerodynamics,
            (sums.0.as_ref(), sums.1.as_ref()),
        );
        // gravity's (axial, normal) direction cosines in each plane's terms: the Euler
        // frame's normal cosines (cos(theta), -sin(psi) sin(theta)) rolled to the body's
        let (gp, gy) = cross_plane::body_rolled((cth, -(sps * sth)), sc_phi);
        let (pitch_g, yaw_g) = ((sth * cps, gp), (sth * cps, gy));
        let forces = self.forces(&at, &el, &air, th, aero, pitch_g);
        let stiffness = Some(&forces.geometric_stiffness);
        let forces_y = self.forces_with(&at, &el_y, &air, (th_y, aero_y), yaw_g, stiffness);
        let (sums, sums_y) = (
            mass_matrix::inertia_sums(&at, &el),
            mass_matrix::inertia_sums(&at, &el_y),
        );
        let a = mass_matrix::mass_matrix_parts(&at, &el, &sums);
        let yaw_rows_m = a.other_plane_rows(&at, &sums_y);
        let n = lay.modes;
        let (cross, cross_y, cross_inertia) =
            cross_plane::cross_terms(&at, (&rigid, &yaw), (&el, &el_y));
        let mut rhs = mass_matrix::DofVector::zeros();
        rhs.as_mut_slice()[..3]
            .copy_from_slice(&rigid_body::right_hand_side(&at, &rigid, &sums, &forces));
        // the yaw plane's share of the axial equation: m Omega_y w + 2 Omega_y S1_y'
        rhs[0] += at.mass_kg * yaw.theta_dot * yaw.v + 2.0 * yaw.theta_dot * sums_y.s1_dot;
        slosh::right_hand_side(&at, &rigid, &el, &forces, &mut rhs.as_mut_slice()[3 + n..]);
        let mut rhs_y = mass_matrix::DofVector::zeros();
        let yaw_rows = rigid_body::right_hand_side(&at, &yaw, &sums_y, &forces_y);
        rhs_y.as_mut_slice()[1..3].copy_from_slice(&yaw_rows[1..3]);
        bending::right_hand_side_in_planes(
            &at,
            (&rigid, &yaw),
            (&el, &el_y),
            (&forces, &forces_y),
            (
                &mut rhs.as_mut_slice()[3..3 + n],
                &mut rhs_y.as_mut_slice()[3..3 + n],
            ),
        );
        slosh::right_hand_side(
            &at,
            &yaw,
            &el_y,
            &forces_y,
            &mut rhs_y.as_mut_slice()[3 + n..],
        );
        for (r, c) in [(&mut rhs, &cross), (&mut rhs_y, &cross_y)] {
            r[1] += c.lateral_n;
            r[2] += c.rotation_n_m;
            for i in 0..n {
                r[3 + i] += c.modes_n[i];
            }
            for k in 0..lay.slosh {
                r[3 + n + k] += c.slosh_n[k];
            }
        }
        let (accel, accel_y) =
            mass_matrix::solve_two_plane(&a, rhs, yaw_rows_m, rhs_y, cross_inertia);
        let accels = (&accel, &accel_y);
        kinematics::state_derivative_two_plane(
            &lay,
            &rigid,
            &yaw,
            (sth, cth),
            (sps, cps),
            sc_phi,
            x,
            accels,
            dx,
        );
        let mut ev = Evaluation::new(t, at, rigid, el, &air, &forces, ap, accel, pen);
        ev.other_plane_axial_m_s2 = yaw.theta_dot * yaw.v;
        ev.yaw = Some(YawPlane {
            rigid: yaw,
            elastic: el_y,
            crosswind_m_s: air.crosswind_m_s,
            air_velocity_m_s: air.air_velocity_yaw_m_s,
            sideslip_rad: air.sideslip_rad,
            aero: forces_y.aero,
            thrust: forces_y.thrust,
            gravity_direction: yaw_g,
            control: ap_y,
            accel: accel_y,
            penetration: pen_y,
        });
        ev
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
        self.forces_with(at, el, air, (th, aero), sin_cos_theta, None)
    }

    /// [`Model::forces`] with the geometric stiffness `geometric` when it is known already
    /// (the yaw plane's is the pitch plane's: it depends on the axial specific force and the
    /// drag alone, which the planes share).
    fn forces_with(
        &self,
        at: &VehicleAt,
        el: &ElasticState,
        air: &AirData,
        (th, aero): (thrust::ThrustAt, AeroLoads),
        sin_cos_theta: (f64, f64),
        geometric: Option<&[[f64; MAX_MODES]; MAX_MODES]>,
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
            geometric_stiffness: if let Some(g) = geometric.filter(|_| p_delta) {
                *g
            } else if p_delta {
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
        if lay.yaw {
            // each yaw state the size of its pitch partner (the error norm takes the pair
            // as one vector, with the pitch partner's tolerance)
            for (p, y) in lay.plane_pairs() {
                s[y] = s[p];
            }
        }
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
            other_plane_axial_m_s2: 0.0,
            total_angle_of_attack_rad: air.total_angle_of_attack_rad,
            yaw: None,
        }
    }

    /// The yaw plane of a flight in both planes as an evaluation of its own, read as the
    /// pitch plane's is (the loads along the body, the elastic accelerations): its state,
    /// forces and accelerations in the pitch plane's fields (the crosswind as the wind, the
    /// sideslip as the angle of the air, gravity's yaw-plane direction cosines); None
    /// flown in the pitch plane alone. Its bending moment is about the axis normal to the
    /// yaw plane, positive as the pitch plane's is in the pitch plane turned 90 degrees
    /// about the vertical.
    pub fn yaw_view(&self) -> Option<Evaluation<'v>> {
        let y = self.yaw.as_ref()?;
        Some(Evaluation {
            rigid: y.rigid,
            elastic: y.elastic,
            wind_m_s: y.crosswind_m_s,
            air_velocity_m_s: [self.air_velocity_m_s[0], y.air_velocity_m_s],
            alpha_total_rad: y.sideslip_rad,
            normal_force_n: y.aero.normal_n,
            aerodynamic_moment_n_m: y.aero.moment_n_m,
            aerodynamic_generalized_force_n: y.aero.generalized_n,
            thrust_angle_rad: y.thrust.angle_rad,
            thrust_lateral_n: y.thrust.lateral_n,
            thrust_moment_n_m: y.thrust.moment_n_m,
            sin_cos_theta: y.gravity_direction,
            control: y.control,
            accel: y.accel,
            slosh_lateral_m: y.elastic.y,
            penetration: y.penetration,
            other_plane_axial_m_s2: self.rigid.theta_dot * self.rigid.v,
            yaw: None,
            ..*self
        })
    }
}
