//! Layer 5: run a compiled [`Machine`](crate::machine::Machine) on observations, execute the
//! chosen plans through the [`Arm`] and [`Glove`] traits, and keep every arm command inside
//! the safety layer. Time is always passed in; nothing here reads a clock.

pub mod arm;
pub mod config;
pub mod event;
pub mod executor;
pub mod glove;
pub mod input;
pub mod plan;
pub mod pose;
pub mod runner;
pub mod safety;
pub mod step;
pub mod zone;

pub use arm::{
    AngularLimits, Arm, ArmError, ArmFault, ArmStatus, LinearLimits, ToolRotation, Unreachable,
};
pub use config::{ConfigError, EngineConfig};
pub use event::{DeviceFault, Event, EventKind, FaultReason, IgnoreReason};
pub use executor::{Executor, ExecutorConfig, Progress, StepFailure};
pub use glove::{Glove, GloveError, GloveFault, GloveStatus};
pub use input::{Input, InputError};
pub use plan::{Plan, PlanError, PlanStep, Primitive};
pub use pose::Pose;
pub use runner::{Engine, EngineError};
pub use safety::{KeepOut, SafeArm, SafetyLimits, SafetyViolation};
pub use zone::Aabb;
