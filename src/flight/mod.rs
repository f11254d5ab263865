//! The flight: integrate the equations of motion from lift-off to a stop condition and
//! return a [`Trajectory`], a plain list of samples at a fixed rate. Nothing is printed or
//! logged from inside the loop; everything else consumes the trajectory.

mod fly;
pub mod loads;
pub mod model;
mod options;
pub mod state;
pub mod system;
pub mod terms;
mod trajectory;

pub use fly::fly;
pub use model::{Evaluation, Gravity, Model, EARTH_RADIUS_M};
pub use options::{Freedoms, ModelOptions, Response};
pub use state::{AccelerationLayout, StateLayout, MAX_DOF, MAX_STATE};
pub use trajectory::{
    sample, AboveProfileTop, FlightError, FlightOptions, Sample, StopReason, Trajectory,
};
