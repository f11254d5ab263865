//! Control: the pitch program (guidance) and the attitude-and-rate autopilot with its shaping
//! network and gimbal actuator (the control law).

pub mod guidance;
pub mod law;

pub use law::*;
