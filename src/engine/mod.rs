//! Layer 5: run a compiled [`Machine`](crate::machine::Machine) on observations, execute the
//! chosen plans through the [`Arm`] and [`Glove`] traits, and keep every arm command inside
//! the safety layer. Time is always passed in; nothing here reads a clock.

pub mod arm;
pub mod glove;
pub mod pose;
pub mod safety;
pub mod zone;

pub use arm::{
    AngularLimits, Arm, ArmError, ArmFault, ArmStatus, LinearLimits, ToolRotation, Unreachable,
};
pub use glove::{Glove, GloveError, GloveFault, GloveStatus};
pub use pose::Pose;
pub use safety::{KeepOut, SafeArm, SafetyLimits, SafetyViolation};
pub use zone::Aabb;
