//! The glove as the engine sees it: close with a force level, open, hold where it is, read the
//! sensors. Poll-driven with time passed in, like [`Arm`](super::arm::Arm).

use thiserror::Error;

use crate::perception::grasp::GloveReading;

/// Why a glove stopped working.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GloveFault {
    /// A motor or tendon fault reported by the glove.
    Actuator,
    /// The connection to the glove was lost.
    ConnectionLost,
}

/// What the glove is doing.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GloveStatus {
    /// The fingers are not moving (open, or closed on something or nothing).
    Still,
    /// The fingers are closing or opening.
    Moving,
    /// The glove is faulted.
    Fault(GloveFault),
}

/// A refused or failed glove command.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum GloveError {
    /// The force level is not in `0..=1`.
    #[error("force level {0} is not in 0..=1")]
    InvalidForce(f64),
    /// The glove is faulted.
    #[error("glove is faulted: {0}")]
    Faulted(GloveFault),
    /// The driver cannot talk to the glove.
    #[error("connection to the glove: {0}")]
    Connection(String),
}

/// A robotic glove that closes and opens the user's hand (thumb, middle and ring finger).
pub trait Glove {
    /// Starts closing the hand with a force level in `0..=1` (1 = the glove's maximum).
    fn close(&mut self, now_s: f64, force: f64) -> Result<(), GloveError>;

    /// Starts opening the hand.
    fn open(&mut self, now_s: f64) -> Result<(), GloveError>;

    /// Stops the fingers where they are (the glove's part of every stop). Allowed in every
    /// status: a faulted glove is told too, as far as it can be reached.
    fn hold(&mut self, now_s: f64) -> Result<(), GloveError>;

    /// Advances the driver to `now_s` (non-decreasing), samples the sensors and returns the
    /// status.
    fn poll(&mut self, now_s: f64) -> Result<GloveStatus, GloveError>;

    /// The sensor reading of the last poll: tendon tension, motor voltage, fingertip forces.
    fn reading(&self) -> GloveReading;

    /// The status at the last poll.
    fn status(&self) -> GloveStatus;
}

/// A command a glove was given, with the time it was given (the simulated glove and the
/// glove behind ROS topics keep them).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GloveCommand {
    /// `close` with a force level.
    Close {
        /// When.
        time_s: f64,
        /// Force level 0..=1.
        force: f64,
    },
    /// `open`.
    Open {
        /// When.
        time_s: f64,
    },
    /// `hold`.
    Hold {
        /// When.
        time_s: f64,
    },
}

/// What the engine does with the glove when it stops (an emergency stop, a fault, a lost
/// glove link).
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "snake_case")]
pub enum GloveStop {
    /// The fingers stay where they are: a held object stays held, a closing hand stops.
    #[default]
    Hold,
    /// The hand opens (what is held is let go).
    Open,
}

impl GloveStop {
    /// True for [`GloveStop::Hold`].
    pub fn is_hold(&self) -> bool {
        *self == GloveStop::Hold
    }
}
