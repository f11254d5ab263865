//! The flight: integrate the equations of motion from lift-off to a stop condition and
//! return a [`Trajectory`], a plain list of samples at a fixed rate. Nothing is printed or
//! logged from inside the loop; everything else consumes the trajectory.

mod fly;
mod loads;
mod model;
mod options;
mod state;
mod system;
pub(crate) mod terms;
mod trajectory;

pub use crate::environment::{Gravity, EARTH_RADIUS_M};
pub use fly::fly;
pub use loads::{
    at_station, bending_moments, local_angles_of_attack, sample_loads, slosh_relative_moment,
    BendingMoments, SampleLoads,
};
pub use model::{property_time, Evaluation, Model, YawPlane};
pub use options::{Freedoms, ModelOptions, Response};
pub use state::{
    AccelerationLayout, ElasticState, Plane, RigidState, StateLayout, MAX_DOF, MAX_STATE,
};
pub use system::{FlightSolver, FlightSystem, JACOBIAN_AGE_S, RELATIVE_TOLERANCE};
pub use terms::aerodynamics::KeptAngles;
pub use trajectory::{
    sample, AboveProfileTop, FlightError, FlightOptions, Sample, StaticOnTrajectory, StopReason,
    Trajectory, YawSample, AERODYNAMIC_FLIGHT_PA, STATIC_ON_TRAJECTORY_TOLERANCE,
};
