//! What the equations of a flight include: the elastic response and each physics term.

use crate::environment::Gravity;
use crate::wind::WindMode;

/// Which elastic freedoms of the vehicle are free: the bending modes, the slosh masses, or
/// both (the others frozen, the slosh masses at their neutral positions).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Freedoms {
    /// The bending modes and the slosh masses.
    BendingAndSlosh,
    /// The bending modes alone (slosh frozen).
    Bending,
    /// The slosh masses alone (bending frozen).
    Slosh,
}

/// What the structure does in a flight: the one switch of the elastic response.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Response {
    /// Rigid: the bending modes and the slosh masses frozen (the rigid comparison).
    Rigid,
    /// The free elastic freedoms integrated in time with their inertia and damping (the
    /// flexible flight).
    Dynamic(Freedoms),
    /// The static-aeroelastic reference: the free freedoms held in static equilibrium at
    /// every instant under the instantaneous loads (modal inertia and damping dropped,
    /// K q = Q(q) solved each evaluation) instead of integrated; see
    /// [`crate::flight::FlightSystem`]. [`crate::flight::fly`] honours it; [`Model::evaluate`]
    /// itself always evaluates the dynamic equations.
    ///
    /// [`Model::evaluate`]: crate::flight::Model::evaluate
    StaticElastic(Freedoms),
}

impl Response {
    /// The flexible flight: bending and slosh free, integrated (the default).
    pub const FLEXIBLE: Response = Response::Dynamic(Freedoms::BendingAndSlosh);

    /// The dynamic response with the bending modes free when `bending` and the slosh
    /// masses free when `slosh`; rigid when neither is.
    pub fn dynamic(bending: bool, slosh: bool) -> Response {
        match (bending, slosh) {
            (true, true) => Response::Dynamic(Freedoms::BendingAndSlosh),
            (true, false) => Response::Dynamic(Freedoms::Bending),
            (false, true) => Response::Dynamic(Freedoms::Slosh),
            (false, false) => Response::Rigid,
        }
    }

    /// The free freedoms; None when rigid.
    pub fn freedoms(self) -> Option<Freedoms> {
        match self {
            Response::Rigid => None,
            Response::Dynamic(f) | Response::StaticElastic(f) => Some(f),
        }
    }

    /// Whether the bending modes are free.
    pub fn bending(self) -> bool {
        matches!(
            self.freedoms(),
            Some(Freedoms::BendingAndSlosh | Freedoms::Bending)
        )
    }

    /// Whether the slosh masses are free.
    pub fn slosh(self) -> bool {
        matches!(
            self.freedoms(),
            Some(Freedoms::BendingAndSlosh | Freedoms::Slosh)
        )
    }

    /// Whether the free freedoms are held in static equilibrium.
    pub fn is_static_elastic(self) -> bool {
        matches!(self, Response::StaticElastic(_))
    }

    /// The static-aeroelastic reference of a flight with this response: the same free
    /// freedoms held in static equilibrium (both, for a rigid flight).
    pub fn static_elastic_reference(self) -> Response {
        Response::StaticElastic(self.freedoms().unwrap_or(Freedoms::BendingAndSlosh))
    }

    /// The response in words, as `lvwind compare` prints it.
    pub fn describe(self) -> &'static str {
        match self {
            Response::Rigid => "rigid",
            Response::StaticElastic(_) => "static-aeroelastic",
            Response::Dynamic(Freedoms::BendingAndSlosh) => "flexible",
            Response::Dynamic(Freedoms::Bending) => "flexible, slosh frozen",
            Response::Dynamic(Freedoms::Slosh) => "bending frozen",
        }
    }
}

/// Which physics the derivative includes.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ModelOptions {
    /// How the profile's vector wind becomes the in-plane wind.
    pub wind_mode: WindMode,
    /// Factor on the in-plane wind (1 as measured, -1 as a headwind, 0 calm).
    pub wind_scale: f64,
    /// What the structure does: rigid, the elastic freedoms integrated, or held in static
    /// equilibrium ([`Response`]).
    pub response: Response,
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
    pub atmosphere: crate::environment::AtmosphereModel,
    /// P-delta: the axial loads (axial inertia of every mass, drag on the nose cone) acting
    /// at the elastic deflection, in the pitch and modal equations: the drag's moment
    /// D u_D about the CG, and the geometric stiffness G_il = int P phi_i' phi_l' ds of
    /// the compression P(s) on the modes (`pdelta`), with the slosh masses' axial loads
    /// taken at their offset xi_k from the deflected tank. Off: the modal equations carry
    /// only the thrust at the gimbal and the couples m_k a_x y_k, as before.
    pub p_delta: bool,
    /// Gust penetration: each segment's local angle of attack takes the wind at its own
    /// altitude h + (s - x_cg) sin(theta) (the extra angle Delta alpha(s), `penetration.rs`
    /// of the terms), so that a gust front sweeps along the body from the nose to the tail.
    /// Off: every segment takes the wind at the reference point's altitude, the seed
    /// paper's assumption.
    pub gust_penetration: bool,
}

impl Default for ModelOptions {
    fn default() -> Self {
        ModelOptions {
            wind_mode: WindMode::Magnitude,
            wind_scale: 1.0,
            response: Response::FLEXIBLE,
            gravity: Gravity::InverseSquare,
            aerodynamics: true,
            thrust: true,
            control: true,
            vacuum: false,
            slosh_accel_override: None,
            atmosphere: crate::environment::AtmosphereModel::Standard,
            p_delta: true,
            gust_penetration: true,
        }
    }
}
