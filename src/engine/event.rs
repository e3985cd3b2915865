//! What the engine reports: typed, timestamped events for the user feedback, the recorder and
//! the tests.

use super::arm::{ArmError, ArmFault};
use super::executor::StepFailure;
use super::glove::{GloveFault, GloveStop};
use super::plan::{PlanError, Primitive};
use super::safety::SafetyViolation;
use crate::catalog::ClassId;
use crate::grammar::span::Span;
use crate::machine::{StateId, TransitionId};
use crate::perception::grasp::GraspState;

/// One event, at the time of the input that caused it.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// Seconds on the session clock.
    pub time_s: f64,
    /// What happened.
    pub kind: EventKind,
}

/// What happened.
#[derive(Clone, Debug, PartialEq)]
pub enum EventKind {
    /// The user dwells on the intent region of an object (feedback before an intent).
    Dwell {
        /// The object's track.
        track_id: u64,
        /// Its class.
        class: ClassId,
        /// Progress toward an intent, 0..=1.
        progress: f64,
    },
    /// A transition was chosen and its checks passed; its plan starts now.
    TransitionChosen {
        /// The transition.
        transition: TransitionId,
        /// The state it leaves.
        from: StateId,
        /// The state it leads to.
        to: StateId,
        /// Where the grammar declares it.
        span: Span,
    },
    /// A step of the chosen plan is slowed near the user's face (after `TransitionChosen`).
    Slowed {
        /// The step's index in the plan.
        index: usize,
        /// The part of the arm nearest the face.
        link: &'static str,
        /// The speed the action asked for (m/s, or rad/s for a turn).
        requested: f64,
        /// The speed commanded (m/s, or rad/s for a turn).
        speed: f64,
    },
    /// A plan was accepted by the executor.
    PlanStarted {
        /// The transition it carries out.
        transition: TransitionId,
        /// How many primitive steps it has.
        steps: usize,
    },
    /// A step was issued to the devices.
    StepStarted {
        /// Index in the plan.
        index: usize,
        /// The action it belongs to.
        action: String,
        /// The call.
        primitive: Primitive,
    },
    /// A step finished.
    StepFinished {
        /// Index in the plan.
        index: usize,
    },
    /// The plan finished; the machine is in `state`.
    PlanFinished {
        /// The transition it carried out.
        transition: TransitionId,
        /// The state now.
        state: StateId,
    },
    /// The machine entered a state.
    Entered {
        /// The state.
        state: StateId,
    },
    /// An intent was seen and nothing was done.
    IntentIgnored {
        /// Why.
        reason: IgnoreReason,
    },
    /// Something failed; the arm was told to stop.
    Fault {
        /// What.
        reason: FaultReason,
    },
    /// A failure transition of the grammar fired (`grasp_lost`, `action_failed`).
    Recovery {
        /// The transition.
        transition: TransitionId,
        /// Where the grammar declares it.
        span: Span,
    },
    /// The state was set to match what the glove reads.
    StateReconciled {
        /// The state before.
        from: StateId,
        /// The state now.
        to: StateId,
        /// What the glove read.
        observed: GraspState,
    },
    /// The glove was told to stop with the arm (hold where it is, or open, as configured).
    GloveStopped {
        /// What it was told.
        how: GloveStop,
        /// Why the engine stopped.
        cause: StopCause,
    },
    /// The glove read closed and empty while the running plan carried an object: the arm was
    /// stopped, the plan dropped, and the grammar's `grasp_lost` transition follows as if the
    /// object had been lost between plans.
    GraspLostDuringPlan {
        /// The plan's transition.
        transition: TransitionId,
        /// The step it was at.
        index: usize,
    },
    /// Emergency stop: everything halts until a reset.
    Halted,
    /// An explicit reset cleared the arm's latched fault and lifted any halt.
    Reset,
}

/// Why the engine stopped the devices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopCause {
    /// The emergency stop.
    EmergencyStop,
    /// A fault (the `Fault` event before this one says which).
    Fault,
}

/// Why an intent led to no action.
#[derive(Clone, Debug, PartialEq)]
pub enum IgnoreReason {
    /// A plan is running.
    Busy,
    /// The engine is halted by the emergency stop.
    Halted,
    /// The intent is at no object.
    NoObject,
    /// No transition fires in this state on this kind of object.
    NoTransition {
        /// The current state.
        state: StateId,
        /// True when an `ignore` declaration says so on purpose.
        declared: bool,
    },
    /// The plan needs a 3D target and the gaze has none, or one that is not finite.
    TargetMissing(PlanError),
    /// The plan cannot be built from the catalogue (a parameter out of range, ...).
    InvalidPlan(PlanError),
    /// A move of the plan would break a safety limit (the workspace, a keep-out, a safety
    /// plane, the user's body, a rotation or speed limit, a stale head pose).
    Unsafe(SafetyViolation),
    /// The arm cannot reach a target of the plan.
    Unreachable(ArmError),
    /// The arm or the glove is faulted; a reset is needed.
    DeviceFault(DeviceFault),
}

/// A device's latched fault.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DeviceFault {
    /// The arm's.
    Arm(ArmFault),
    /// The glove's.
    Glove(GloveFault),
}

/// What failed.
#[derive(Clone, Debug, PartialEq)]
pub enum FaultReason {
    /// A plan step failed.
    Step {
        /// The transition whose plan failed.
        transition: TransitionId,
        /// The step's index.
        index: usize,
        /// Why.
        failure: StepFailure,
    },
    /// The arm faulted while no plan ran.
    Arm(ArmFault),
    /// The arm driver failed while no plan ran.
    ArmDriver(ArmError),
    /// The glove faulted while no plan ran (a lost link, an actuator fault).
    Glove(GloveFault),
    /// The glove reads a grasp the machine's state cannot have.
    GloveContradicts {
        /// The state.
        state: StateId,
        /// What the glove read.
        observed: GraspState,
    },
    /// No state of the grammar matches what the glove reads; the state is kept.
    NoMatchingState(GraspState),
    /// Automatic transitions (entry, grasp_lost, action_failed) followed one another more than
    /// 64 times on one input: the grammar loops; the engine stays in this state.
    AutomaticLoop(StateId),
    /// The controller reported a fault (a lost connection, a detached wrist, ...).
    External(String),
}
