//! Control: the pitch program (guidance) and the attitude-and-rate autopilot with its shaping
//! network and gimbal actuator (the control law).

mod guidance;
mod law;

pub use guidance::{zero_lift_pitch_program, PitchProgramInput};
pub use law::{actuator_derivatives, ControlOutput, ControlParams, CONTROL_STATES};
