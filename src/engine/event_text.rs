//! Events in words. An event carries ids (states, transitions, object classes); its text
//! resolves them through the machine that produced it: a state as `idle (001)` (its name and
//! the paper's code), a transition by its states and its plan as written (`do reach(gaze),
//! grasp`), an object by its class. Source lines are left out, so that the same decision made
//! by another grammar (a replay's what-if) reads the same. `event.display(&machine)` is what the demo's narration,
//! the ROS 2 topics and embedders print; no event reaches a user as Rust debug text.

use std::fmt::{self, Display, Formatter};

use super::arm::{ArmFault, Unreachable};
use super::event::{DeviceFault, Event, EventKind, FaultReason, IgnoreReason, StopCause};
use super::glove::{GloveFault, GloveStatus, GloveStop};
use super::plan::Primitive;
use crate::catalog::ClassId;
use crate::machine::{Machine, StateId, TransitionId};

impl Event {
    /// The event in words, its ids resolved through `machine` (the one it came from).
    pub fn display<'a>(&'a self, machine: &'a Machine) -> EventText<'a> {
        self.kind.display(machine)
    }
}

impl EventKind {
    /// What happened in words, its ids resolved through `machine`.
    pub fn display<'a>(&'a self, machine: &'a Machine) -> EventText<'a> {
        EventText {
            kind: self,
            machine,
        }
    }
}

impl IgnoreReason {
    /// Why an intent was ignored, in words.
    pub fn display<'a>(&'a self, machine: &'a Machine) -> impl Display + 'a {
        Words(move |f: &mut Formatter<'_>| match self {
            IgnoreReason::Busy => f.write_str("a plan is running"),
            IgnoreReason::Halted => f.write_str("halted by the emergency stop until a reset"),
            IgnoreReason::NoObject => f.write_str("the gaze is on no object"),
            IgnoreReason::NoTransition {
                state,
                declared: true,
            } => write!(
                f,
                "the grammar ignores this object in {}",
                StateName(machine, *state)
            ),
            IgnoreReason::NoTransition {
                state,
                declared: false,
            } => write!(
                f,
                "no transition from {} on this object",
                StateName(machine, *state)
            ),
            IgnoreReason::TargetMissing(e) | IgnoreReason::InvalidPlan(e) => write!(f, "{e}"),
            IgnoreReason::Unsafe(v) => write!(f, "unsafe: {v}"),
            IgnoreReason::Unreachable(e) => write!(f, "{e}"),
            IgnoreReason::DeviceFault(d) => write!(f, "{d}; a reset is needed"),
        })
    }
}

impl FaultReason {
    /// What failed, in words.
    pub fn display<'a>(&'a self, machine: &'a Machine) -> impl Display + 'a {
        Words(move |f: &mut Formatter<'_>| match self {
            FaultReason::Step {
                transition,
                index,
                failure,
            } => {
                write!(f, "step {} of the plan", index + 1)?;
                if let Some(t) = machine.transitions.get(transition.0) {
                    write!(f, " to {}", StateName(machine, t.to))?;
                }
                write!(f, " failed: {failure}")
            }
            FaultReason::Arm(fault) => write!(f, "arm fault: {fault}"),
            FaultReason::ArmDriver(e) => write!(f, "arm driver: {e}"),
            FaultReason::Glove(fault) => write!(f, "glove fault: {fault}"),
            FaultReason::GloveContradicts { state, observed } => write!(
                f,
                "the glove reads {observed}, which {} cannot be",
                StateName(machine, *state)
            ),
            FaultReason::NoMatchingState(observed) => {
                write!(f, "no state matches what the glove reads ({observed})")
            }
            FaultReason::AutomaticLoop(state) => write!(
                f,
                "automatic transitions loop; the machine stays in {}",
                StateName(machine, *state)
            ),
            FaultReason::External(reason) => write!(f, "the controller reports: {reason}"),
        })
    }
}

/// An event in words (see [`Event::display`]).
pub struct EventText<'a> {
    kind: &'a EventKind,
    machine: &'a Machine,
}

impl Display for EventText<'_> {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        let m = self.machine;
        match self.kind {
            EventKind::Dwell {
                track_id,
                class,
                progress,
            } => write!(
                f,
                "dwell on {} #{track_id}: {:.0}%",
                ClassName(m, *class),
                progress * 100.0
            ),
            EventKind::TransitionChosen {
                transition,
                from,
                to,
                ..
            } => write!(
                f,
                "transition {} -> {}{}",
                StateName(m, *from),
                StateName(m, *to),
                Plan(m, *transition)
            ),
            EventKind::Slowed {
                index,
                link,
                requested,
                speed,
            } => write!(
                f,
                "step {} slowed near the face: {speed:.3} instead of {requested:.3} (the {link} nearest)",
                index + 1
            ),
            EventKind::PlanStarted { steps, .. } => write!(f, "plan started, {steps} steps"),
            EventKind::StepStarted {
                index,
                action,
                primitive,
            } => write!(f, "step {}: {action}: {primitive}", index + 1),
            EventKind::StepFinished { index } => write!(f, "step {} done", index + 1),
            EventKind::PlanFinished { state, .. } => {
                write!(f, "plan done, now {}", StateName(m, *state))
            }
            EventKind::Entered { state } => write!(f, "state {}", StateName(m, *state)),
            EventKind::IntentIgnored { reason } => {
                write!(f, "intent ignored: {}", reason.display(m))
            }
            EventKind::Fault { reason } => write!(f, "fault: {}", reason.display(m)),
            EventKind::Recovery { transition, .. } => {
                f.write_str("recovery transition")?;
                if let Some(t) = m.transitions.get(transition.0) {
                    write!(f, " to {}", StateName(m, t.to))?;
                }
                write!(f, "{}", Plan(m, *transition))
            }
            EventKind::StateReconciled { from, to, observed } => write!(
                f,
                "state set from {} to {} (the glove reads {observed})",
                StateName(m, *from),
                StateName(m, *to)
            ),
            EventKind::GloveStopped { how, cause } => {
                let how = match how {
                    GloveStop::Hold => "glove held where it is",
                    GloveStop::Open => "glove opened",
                };
                let cause = match cause {
                    StopCause::EmergencyStop => "the emergency stop",
                    StopCause::Fault => "the fault",
                };
                write!(f, "{how} after {cause}")
            }
            EventKind::GraspLostDuringPlan { index, .. } => write!(
                f,
                "grasp lost at step {}: arm stopped, plan dropped",
                index + 1
            ),
            EventKind::Halted => f.write_str("halted by the emergency stop"),
            EventKind::Reset => f.write_str("reset"),
        }
    }
}

/// A closure that writes words.
struct Words<F>(F);

impl<F: Fn(&mut Formatter<'_>) -> fmt::Result> Display for Words<F> {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        (self.0)(f)
    }
}

/// A state as `name (code)`.
pub struct StateName<'a>(pub &'a Machine, pub StateId);

impl Display for StateName<'_> {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        match self.0.states.get(self.1.0) {
            Some(s) => write!(f, "{} ({})", s.name, self.0.state_code(self.1)),
            None => write!(f, "state #{}", self.1.0),
        }
    }
}

/// A transition's plan as written, ` do reach(gaze), grasp` (nothing for no actions).
struct Plan<'a>(&'a Machine, TransitionId);

impl Display for Plan<'_> {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        let Some(t) = self.0.transitions.get(self.1.0) else {
            return Ok(());
        };
        for (i, call) in t.actions.iter().enumerate() {
            let sep = if i == 0 { " do " } else { ", " };
            write!(f, "{sep}{}", call.span.text())?;
        }
        Ok(())
    }
}

/// An object class by its name.
struct ClassName<'a>(&'a Machine, ClassId);

impl Display for ClassName<'_> {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        match self.0.classes.get(self.1.0) {
            Some(c) => f.write_str(&c.name),
            None => write!(f, "class #{}", self.1.0),
        }
    }
}

impl Display for Primitive {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        match self {
            Primitive::MoveLinear { target, limits } => {
                let c = target.position.coords;
                write!(
                    f,
                    "arm.move_linear to ({:.3}, {:.3}, {:.3}) m at {:.2} m/s",
                    c.x, c.y, c.z, limits.speed_m_s
                )
            }
            Primitive::RotateTool { rotation, .. } => {
                write!(f, "arm.rotate_tool by {:.3} rad", rotation.angle_rad)
            }
            Primitive::GloveClose { force } => write!(f, "glove.close force {force:.2}"),
            Primitive::GloveOpen => f.write_str("glove.open"),
            Primitive::Wait { duration_s } => write!(f, "wait {duration_s:.2} s"),
        }
    }
}

impl Display for ArmFault {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            ArmFault::ProtectiveStop => "protective stop",
            ArmFault::EmergencyStop => "emergency stop",
            ArmFault::JointLimit => "a joint reached its limit",
            ArmFault::JointSpeedLimit => "a joint would exceed its speed limit",
            ArmFault::Singularity => "singularity or out of reach",
            ArmFault::ConnectionLost => "connection to the controller lost",
            ArmFault::Watchdog => "the controller's watchdog stopped the arm (no heartbeat)",
            ArmFault::Controller => "controller fault",
        })
    }
}

impl Display for Unreachable {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Unreachable::NoSolution => "no joint configuration puts the tool there",
            Unreachable::JointLimits => "every solution is outside the joint limits",
            Unreachable::PathSingular => "the straight path passes a singularity",
            Unreachable::JointSpeed => "the path would exceed a joint speed limit",
        })
    }
}

impl Display for GloveFault {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            GloveFault::Actuator => "actuator fault",
            GloveFault::ConnectionLost => "connection to the glove lost",
        })
    }
}

impl Display for GloveStatus {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        match self {
            GloveStatus::Still => f.write_str("still"),
            GloveStatus::Moving => f.write_str("moving"),
            GloveStatus::Fault(fault) => write!(f, "faulted: {fault}"),
        }
    }
}

impl Display for DeviceFault {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        match self {
            DeviceFault::Arm(fault) => write!(f, "the arm is faulted ({fault})"),
            DeviceFault::Glove(fault) => write!(f, "the glove is faulted ({fault})"),
        }
    }
}
