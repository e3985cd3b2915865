//! The arm as the engine sees it: a small, poll-driven trait that drivers, the simulated twin
//! and the safety layer implement. Time is passed in; no call blocks.

use nalgebra::{Unit, Vector3};
use thiserror::Error;

use super::kinematics::Joints;
use super::motion::Motion;
use super::pose::Pose;
use super::twin::ArmModel;
use super::violation::SafetyViolation;

/// Speed and acceleration limits of a straight-line tool move.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearLimits {
    /// Largest TCP speed, m/s.
    pub speed_m_s: f64,
    /// Largest TCP acceleration, m/s².
    pub acceleration_m_s2: f64,
}

/// Speed and acceleration limits of a tool rotation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AngularLimits {
    /// Largest angular speed, rad/s.
    pub speed_rad_s: f64,
    /// Largest angular acceleration, rad/s².
    pub acceleration_rad_s2: f64,
}

/// A rotation of the tool about an axis through a point fixed to the tool (pouring about the
/// rim of a held cup).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToolRotation {
    /// The point the axis passes through, tool frame, metres from the TCP.
    pub pivot_m: Vector3<f64>,
    /// The axis direction, tool frame.
    pub axis: Unit<Vector3<f64>>,
    /// The angle, radians (right hand about `axis`).
    pub angle_rad: f64,
}

impl ToolRotation {
    /// Whether the pivot, the axis and the angle are all finite (no NaN, no infinity).
    pub fn is_finite(&self) -> bool {
        self.angle_rad.is_finite()
            && self.pivot_m.iter().all(|c| c.is_finite())
            && self.axis.iter().all(|c| c.is_finite())
    }

    /// The tool pose after this rotation, starting from `start`.
    pub fn end_pose(&self, start: &Pose) -> Pose {
        start.rotated_about(&self.pivot_m, &self.axis, self.angle_rad)
    }

    /// The tool pose a fraction `u` (0..=1) of the way through the rotation.
    pub fn pose_at(&self, start: &Pose, u: f64) -> Pose {
        start.rotated_about(&self.pivot_m, &self.axis, self.angle_rad * u)
    }
}

/// Why an arm stopped on its own and will not move until the fault is cleared.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ArmFault {
    /// The controller's protective stop (collision, force limit, safety limit).
    ProtectiveStop,
    /// The emergency stop button.
    EmergencyStop,
    /// A joint reached its position limit during a motion.
    JointLimit,
    /// A joint would have exceeded its speed limit.
    JointSpeedLimit,
    /// The motion passed a singularity or left the reachable space.
    Singularity,
    /// The connection to the controller was lost.
    ConnectionLost,
    /// The program on the controller stopped the arm itself: the driver's heartbeat stopped
    /// (the driver, its computer or the network froze or died).
    Watchdog,
    /// Any other controller fault.
    Controller,
}

/// What the arm is doing.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ArmStatus {
    /// At rest, accepting commands.
    Steady,
    /// Executing a motion.
    Moving,
    /// Stopped by a fault; commands are refused until `clear_fault`.
    Fault(ArmFault),
}

/// Why a pose cannot be reached.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Unreachable {
    /// No joint configuration puts the tool there (too far, too close to the base axis).
    NoSolution,
    /// Every solution lies outside the joint limits.
    JointLimits,
    /// The straight path passes a singularity or a configuration change.
    PathSingular,
    /// Following the path at the commanded speed would exceed a joint speed limit.
    JointSpeed,
}

/// A refused or failed arm command.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum ArmError {
    /// The safety layer refused the command; nothing reached the driver.
    #[error("refused by the safety layer: {0}")]
    Refused(#[from] SafetyViolation),
    /// The target or the path to it cannot be reached.
    #[error("unreachable: {0}")]
    Unreachable(Unreachable),
    /// The arm is faulted and refuses motion until the fault is cleared.
    #[error("arm is faulted: {0}")]
    Faulted(ArmFault),
    /// A motion is running; stop it first.
    #[error("arm is busy with a motion")]
    Busy,
    /// A command argument is invalid (not finite, zero axis, non-positive limit).
    #[error("invalid command: {0}")]
    InvalidCommand(&'static str),
    /// The driver cannot talk to the controller.
    #[error("connection to the arm: {0}")]
    Connection(String),
}

/// An arm that moves the tool (the TCP) of the user's wrist. Commands start a motion and return
/// at once; `poll` advances the driver to the given time and reports the status.
///
/// The engine's completion rule: a move or a turn is done when `poll` has reported
/// [`ArmStatus::Steady`] with [`Arm::pose`] within
/// [`EngineConfig::position_tolerance_m`](super::EngineConfig::position_tolerance_m) and
/// [`angle_tolerance_rad`](super::EngineConfig::angle_tolerance_rad) of the step's target; a
/// step not done within its nominal duration plus
/// [`step_timeout_margin_s`](super::EngineConfig::step_timeout_margin_s) fails and the arm is
/// stopped. Every command the engine gives has passed the safety layer and
/// [`Arm::check_reachable`]. `examples/embed.rs` implements one.
pub trait Arm {
    /// Starts a straight-line move of the TCP to `target` (base frame) within `limits`.
    fn move_linear(
        &mut self,
        now_s: f64,
        target: &Pose,
        limits: &LinearLimits,
    ) -> Result<(), ArmError>;

    /// Starts a rotation of the tool about an axis through a tool-fixed point.
    fn rotate_tool(
        &mut self,
        now_s: f64,
        rotation: &ToolRotation,
        limits: &AngularLimits,
    ) -> Result<(), ArmError>;

    /// Brings any motion to a stop (decelerating); allowed in every status.
    fn stop(&mut self, now_s: f64) -> Result<(), ArmError>;

    /// Advances the driver to `now_s` (non-decreasing) and returns the status.
    fn poll(&mut self, now_s: f64) -> Result<ArmStatus, ArmError>;

    /// The TCP pose at the last poll.
    fn pose(&self) -> Pose;

    /// The status at the last poll.
    fn status(&self) -> ArmStatus;

    /// The arm's kinematic twin: geometry, joint limits and the TCP it moves.
    fn model(&self) -> ArmModel;

    /// The joint angles at the last poll, radians (an arm that does not report them gives the
    /// twin's solution for its pose).
    fn joints(&self) -> Joints;

    /// Whether `motion` can be followed from its start pose (a pose the arm will be at, such
    /// as the end of an earlier step of a plan), by the kinematic twin solved nearest the
    /// arm's joints now: reach, joint limits, singularities; wrappers add their own limits.
    /// Moves nothing.
    fn check_reachable(&self, motion: &Motion) -> Result<(), ArmError> {
        self.model().check(&self.joints(), motion).map(|_| ())
    }

    /// Clears a latched fault (for example unlocks a protective stop) so the arm accepts
    /// commands again. An emergency stop is cleared only where the hardware allows it.
    fn clear_fault(&mut self, now_s: f64) -> Result<(), ArmError>;
}
