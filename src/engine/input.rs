//! What the engine is fed: timestamped inputs, in time order.

use thiserror::Error;

use crate::perception::Observation;
use crate::perception::grasp::GraspState;

/// One input to the engine.
#[derive(Clone, Debug, PartialEq)]
pub enum Input {
    /// A gaze sample's observation.
    Observation(Observation),
    /// The grasp state the glove's classifier reads.
    Grasp {
        /// Seconds on the session clock.
        time_s: f64,
        /// What it reads.
        state: GraspState,
    },
    /// A control-loop tick: poll the devices and advance the running plan.
    Tick {
        /// Seconds on the session clock.
        time_s: f64,
    },
    /// A fault the controller detected itself (a lost connection, a detached wrist).
    Fault {
        /// Seconds on the session clock.
        time_s: f64,
        /// What happened, for the report.
        reason: String,
    },
    /// The emergency stop: halt until [`Input::Reset`].
    EmergencyStop {
        /// Seconds on the session clock.
        time_s: f64,
    },
    /// An explicit reset by the operator: clears a latched arm fault and lifts the emergency
    /// stop's halt (ignored while a plan runs).
    Reset {
        /// Seconds on the session clock.
        time_s: f64,
    },
}

impl Input {
    /// The input's time, seconds on the session clock.
    pub fn time_s(&self) -> f64 {
        match self {
            Input::Observation(o) => o.time_s,
            Input::Grasp { time_s, .. }
            | Input::Tick { time_s }
            | Input::Fault { time_s, .. }
            | Input::EmergencyStop { time_s }
            | Input::Reset { time_s } => *time_s,
        }
    }
}

/// An input the engine refuses; nothing changed.
#[derive(Clone, Copy, Debug, PartialEq, Error)]
pub enum InputError {
    /// The input's time is NaN or infinite.
    #[error("input time {0} is not finite")]
    TimeNotFinite(f64),
    /// The input is older than one already handled.
    #[error("input at {time_s} s is older than the last one at {last_s} s")]
    OutOfOrder {
        /// The input's time.
        time_s: f64,
        /// The latest time handled.
        last_s: f64,
    },
    /// The observation's dwell progress is NaN.
    #[error("dwell progress is not a number")]
    DwellNotANumber,
}
