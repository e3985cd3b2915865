//! Engine events, transitions, plan steps and the devices' state.

use super::super::gazegrammar_msgs as gg;
use super::super::geometry_msgs::Pose as PoseMsg;
use super::super::std_msgs::Header;
use super::ConvertError;
use super::frames;
use super::perception::{point, quaternion};
use crate::engine::{
    ArmStatus, Event, EventKind, FaultReason, GloveStatus, Input, Pose, Primitive,
};
use crate::machine::{Flags, Machine, StateId, Trigger};
use crate::perception::grasp::GloveReading;

/// A tool pose.
pub fn pose(p: &Pose) -> PoseMsg {
    PoseMsg {
        position: point(&p.position),
        orientation: quaternion(&p.rotation),
    }
}

/// The name of an event's kind, e.g. `TransitionChosen`.
pub fn kind_name(kind: &EventKind) -> &'static str {
    match kind {
        EventKind::Dwell { .. } => "Dwell",
        EventKind::TransitionChosen { .. } => "TransitionChosen",
        EventKind::Slowed { .. } => "Slowed",
        EventKind::PlanStarted { .. } => "PlanStarted",
        EventKind::StepStarted { .. } => "StepStarted",
        EventKind::StepFinished { .. } => "StepFinished",
        EventKind::PlanFinished { .. } => "PlanFinished",
        EventKind::Entered { .. } => "Entered",
        EventKind::IntentIgnored { .. } => "IntentIgnored",
        EventKind::Fault { .. } => "Fault",
        EventKind::Recovery { .. } => "Recovery",
        EventKind::StateReconciled { .. } => "StateReconciled",
        EventKind::GloveStopped { .. } => "GloveStopped",
        EventKind::GraspLostDuringPlan { .. } => "GraspLostDuringPlan",
        EventKind::Halted => "Halted",
        EventKind::Reset => "Reset",
    }
}

/// A state's name (`?` for an id the machine lacks).
pub fn state_name(machine: &Machine, state: StateId) -> String {
    machine
        .states
        .get(state.0)
        .map_or_else(|| "?".to_string(), |s| s.name.clone())
}

/// An event; `state` and `flags` are the machine's after it (the state is written with its
/// flags, `idle [served]`).
pub fn engine_event(
    event: &Event,
    machine: &Machine,
    state: StateId,
    flags: Flags,
) -> gg::EngineEvent {
    gg::EngineEvent {
        header: Header::at(event.time_s, frames::BASE),
        kind: kind_name(&event.kind).to_string(),
        state: machine.describe_state(state, flags),
        text: describe(&event.kind, machine),
        detail: format!("{:?}", event.kind),
    }
}

/// An event in a grammar author's words.
pub fn describe(kind: &EventKind, machine: &Machine) -> String {
    let name = |s: StateId| state_name(machine, s);
    match kind {
        EventKind::Dwell {
            track_id, progress, ..
        } => format!("dwell on #{track_id}: {:.0}%", progress * 100.0),
        EventKind::TransitionChosen {
            transition,
            from,
            to,
            ..
        } => {
            let actions: Vec<&str> = machine
                .transitions
                .get(transition.0)
                .map(|t| t.actions.iter().map(|a| a.name.as_str()).collect())
                .unwrap_or_default();
            if actions.is_empty() {
                format!("transition {} -> {}", name(*from), name(*to))
            } else {
                format!(
                    "transition {} -> {} do {}",
                    name(*from),
                    name(*to),
                    actions.join(", ")
                )
            }
        }
        EventKind::Slowed {
            index,
            link,
            requested,
            speed,
        } => format!(
            "step {index} slowed near the face to {speed:.3} (asked {requested:.3}; the {link} nearest)"
        ),
        EventKind::PlanStarted { steps, .. } => format!("plan of {steps} steps"),
        EventKind::StepStarted { index, action, .. } => format!("step {index} ({action})"),
        EventKind::StepFinished { index } => format!("step {index} done"),
        EventKind::PlanFinished { state, flags, .. } => {
            format!("plan done in {}", machine.describe_state(*state, *flags))
        }
        EventKind::Entered { state, flags } => {
            format!("entered {}", machine.describe_state(*state, *flags))
        }
        EventKind::IntentIgnored { reason } => format!("intent ignored: {reason:?}"),
        EventKind::Fault { reason } => format!("fault: {reason:?}"),
        EventKind::Recovery { transition, .. } => match machine.transitions.get(transition.0) {
            Some(t) => format!("recovery to {}", name(t.to)),
            None => "recovery".to_string(),
        },
        EventKind::StateReconciled { from, to, .. } => {
            format!("state {} reconciled to {}", name(*from), name(*to))
        }
        EventKind::GloveStopped { how, cause } => format!("glove {how:?} on {cause:?}"),
        EventKind::GraspLostDuringPlan { index, .. } => {
            format!("grasp lost at step {index}: plan stopped")
        }
        EventKind::Halted => "halted".to_string(),
        EventKind::Reset => "reset".to_string(),
    }
}

/// The transition of a `TransitionChosen` or `Recovery` event.
pub fn transition(event: &Event, machine: &Machine) -> Option<gg::Transition> {
    let (kind, id, from) = match &event.kind {
        EventKind::TransitionChosen {
            transition, from, ..
        } => (gg::Transition::KIND_CHOSEN, *transition, Some(*from)),
        EventKind::Recovery { transition, .. } => {
            (gg::Transition::KIND_RECOVERY, *transition, None)
        }
        _ => return None,
    };
    let t = machine.transitions.get(id.0)?;
    let from = from.or_else(|| t.from.first().copied())?;
    let (line, column) = t.span.file.line_col(t.span.start);
    Some(gg::Transition {
        header: Header::at(event.time_s, frames::BASE),
        kind,
        transition_id: id.0 as u32,
        from_state: state_name(machine, from),
        to_state: state_name(machine, t.to),
        from_code: machine.state_code(from),
        to_code: machine.state_code(t.to),
        trigger: match t.trigger {
            Trigger::Intent { .. } => "intent",
            Trigger::GraspLost => "grasp_lost",
            Trigger::ActionFailed => "action_failed",
            Trigger::Entry | Trigger::OtherIntent => "entry",
        }
        .to_string(),
        actions: t.actions.iter().map(|a| a.name.clone()).collect(),
        source: format!("{}:{line}:{column}", t.span.file.path().display()),
    })
}

/// The command of a `StepStarted` event.
pub fn action_command(event: &Event) -> Option<gg::ActionCommand> {
    let EventKind::StepStarted {
        index,
        action,
        primitive,
    } = &event.kind
    else {
        return None;
    };
    let mut m = gg::ActionCommand {
        header: Header::at(event.time_s, frames::BASE),
        step_index: *index as u32,
        action: action.clone(),
        ..Default::default()
    };
    match primitive {
        Primitive::MoveLinear { target, limits } => {
            m.primitive = gg::ActionCommand::PRIMITIVE_MOVE_LINEAR;
            m.target = pose(target);
            m.speed = limits.speed_m_s;
            m.acceleration = limits.acceleration_m_s2;
        }
        Primitive::RotateTool { limits, target, .. } => {
            m.primitive = gg::ActionCommand::PRIMITIVE_ROTATE_TOOL;
            m.target = pose(target);
            m.speed = limits.speed_rad_s;
            m.acceleration = limits.acceleration_rad_s2;
        }
        Primitive::GloveClose { force } => {
            m.primitive = gg::ActionCommand::PRIMITIVE_GLOVE_CLOSE;
            m.force = *force;
        }
        Primitive::GloveOpen => m.primitive = gg::ActionCommand::PRIMITIVE_GLOVE_OPEN,
        Primitive::Wait { duration_s } => {
            m.primitive = gg::ActionCommand::PRIMITIVE_WAIT;
            m.duration_s = *duration_s;
        }
    }
    Some(m)
}

/// The result of a `StepFinished` event or of a failed step (`Fault` of a step).
pub fn action_result(event: &Event) -> Option<gg::ActionResult> {
    let (index, failure) = match &event.kind {
        EventKind::StepFinished { index } => (*index, None),
        EventKind::Fault {
            reason: FaultReason::Step { index, failure, .. },
        } => (*index, Some(format!("{failure:?}"))),
        _ => return None,
    };
    Some(gg::ActionResult {
        header: Header::at(event.time_s, frames::BASE),
        step_index: index as u32,
        success: failure.is_none(),
        failure: failure.unwrap_or_default(),
    })
}

/// What the devices are doing after a tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Devices {
    /// The TCP pose.
    pub tool: Pose,
    /// The arm's status.
    pub arm: ArmStatus,
    /// The glove's status.
    pub glove: GloveStatus,
    /// The glove's reading at the tick's poll.
    pub reading: GloveReading,
}

/// The devices and the machine's state (written with its flags) at `time_s`.
pub fn robot_state(
    time_s: f64,
    devices: &Devices,
    machine: &Machine,
    state: StateId,
    flags: Flags,
) -> gg::RobotState {
    let (arm_status, arm_fault) = match devices.arm {
        ArmStatus::Steady => (gg::RobotState::ARM_STEADY, String::new()),
        ArmStatus::Moving => (gg::RobotState::ARM_MOVING, String::new()),
        ArmStatus::Fault(f) => (gg::RobotState::ARM_FAULT, format!("{f:?}")),
    };
    let (glove_status, glove_fault) = match devices.glove {
        GloveStatus::Still => (gg::RobotState::GLOVE_STILL, String::new()),
        GloveStatus::Moving => (gg::RobotState::GLOVE_MOVING, String::new()),
        GloveStatus::Fault(f) => (gg::RobotState::GLOVE_FAULT, format!("{f:?}")),
    };
    gg::RobotState {
        header: Header::at(time_s, frames::BASE),
        time_s,
        tool: pose(&devices.tool),
        arm_status,
        arm_fault,
        glove_status,
        glove_fault,
        glove: (&devices.reading).into(),
        machine_state: machine.describe_state(state, flags),
        machine_code: machine.state_code(state),
    }
}

/// The arm's status in a robot state (a fault by its name, e.g. `ProtectiveStop`; an unknown
/// name is a controller fault).
pub fn arm_status(m: &gg::RobotState) -> Result<ArmStatus, ConvertError> {
    use crate::engine::ArmFault::*;
    match m.arm_status {
        gg::RobotState::ARM_STEADY => Ok(ArmStatus::Steady),
        gg::RobotState::ARM_MOVING => Ok(ArmStatus::Moving),
        gg::RobotState::ARM_FAULT => Ok(ArmStatus::Fault(
            [
                ProtectiveStop,
                EmergencyStop,
                JointLimit,
                JointSpeedLimit,
                Singularity,
                ConnectionLost,
                Watchdog,
            ]
            .into_iter()
            .find(|f| m.arm_fault == format!("{f:?}"))
            .unwrap_or(Controller),
        )),
        value => Err(ConvertError::UnknownValue {
            field: "RobotState.arm_status",
            value,
        }),
    }
}

/// A tool pose from its message, components exactly as written (the quaternion must be a
/// unit one within 1e-6).
pub fn tool_pose(m: &PoseMsg, field: &'static str) -> Result<Pose, ConvertError> {
    let (p, q) = (m.position, m.orientation);
    let q = nalgebra::Quaternion::new(q.w, q.x, q.y, q.z);
    let finite = [p.x, p.y, p.z].iter().all(|v| v.is_finite());
    if !finite || !q.coords.iter().all(|v| v.is_finite()) || (q.norm() - 1.0).abs() > 1e-6 {
        return Err(ConvertError::BadPose(field));
    }
    Ok(Pose::new(
        crate::perception::frames::Point3::new(p.x, p.y, p.z),
        nalgebra::UnitQuaternion::new_unchecked(q),
    ))
}

/// The glove's status in a robot state (a fault by its name: `Actuator`, `ConnectionLost`).
pub fn glove_status(m: &gg::RobotState) -> Result<GloveStatus, ConvertError> {
    use crate::engine::GloveFault;
    match m.glove_status {
        gg::RobotState::GLOVE_STILL => Ok(GloveStatus::Still),
        gg::RobotState::GLOVE_MOVING => Ok(GloveStatus::Moving),
        gg::RobotState::GLOVE_FAULT => Ok(GloveStatus::Fault(
            if m.glove_fault == format!("{:?}", GloveFault::Actuator) {
                GloveFault::Actuator
            } else {
                GloveFault::ConnectionLost
            },
        )),
        value => Err(ConvertError::UnknownValue {
            field: "RobotState.glove_status",
            value,
        }),
    }
}

/// A fault, emergency stop or reset as a message; `None` for the other inputs (they are
/// recorded as what they come from: gaze samples, glove readings, ticks).
pub fn operator_input(input: &Input) -> Option<gg::OperatorInput> {
    let (time_s, kind, reason) = match input {
        Input::Fault { time_s, reason } => (*time_s, gg::OperatorInput::FAULT, reason.clone()),
        Input::EmergencyStop { time_s } => {
            (*time_s, gg::OperatorInput::EMERGENCY_STOP, String::new())
        }
        Input::Reset { time_s } => (*time_s, gg::OperatorInput::RESET, String::new()),
        Input::Observation(_) | Input::Grasp { .. } | Input::Tick { .. } => return None,
    };
    Some(gg::OperatorInput {
        header: Header::at(time_s, frames::BASE),
        time_s,
        kind,
        reason,
    })
}

impl TryFrom<&gg::OperatorInput> for Input {
    type Error = ConvertError;
    fn try_from(m: &gg::OperatorInput) -> Result<Self, ConvertError> {
        let time_s = m.time_s;
        match m.kind {
            gg::OperatorInput::FAULT => Ok(Input::Fault {
                time_s,
                reason: m.reason.clone(),
            }),
            gg::OperatorInput::EMERGENCY_STOP => Ok(Input::EmergencyStop { time_s }),
            gg::OperatorInput::RESET => Ok(Input::Reset { time_s }),
            value => Err(ConvertError::UnknownValue {
                field: "OperatorInput.kind",
                value,
            }),
        }
    }
}
