//! Engine events, transitions, plan steps and the devices' state.

use super::super::gazegrammar_msgs as gg;
use super::super::geometry_msgs::Pose as PoseMsg;
use super::super::std_msgs::Header;
use super::ConvertError;
use super::frames;
use super::perception::{point, quaternion};
use serde_json::{Value, json};

use crate::engine::{
    ArmFault, ArmStatus, DeviceFault, Event, EventKind, FaultReason, GloveFault, GloveStatus,
    GloveStop, IgnoreReason, Input, Pose, Primitive, StepFailure, StopCause,
};
use crate::machine::{Machine, StateId, TransitionId, Trigger};
use crate::perception::grasp::GloveReading;
use crate::perception::grasp::GraspState;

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

/// An event; `state` is the machine's state after it. `text` is the event's `Display`,
/// `detail` its fields as one JSON object (ids resolved to names, reasons and faults by a
/// `snake_case` tag).
pub fn engine_event(event: &Event, machine: &Machine, state: StateId) -> gg::EngineEvent {
    gg::EngineEvent {
        header: Header::at(event.time_s, frames::BASE),
        kind: kind_name(&event.kind).to_string(),
        state: state_name(machine, state),
        text: event.display(machine).to_string(),
        detail: detail(&event.kind, machine).to_string(),
    }
}

/// An event's fields as JSON: names for ids, tags for reasons and faults.
pub fn detail(kind: &EventKind, machine: &Machine) -> Value {
    let name = |s: StateId| state_name(machine, s);
    let actions = |t: TransitionId| -> Vec<String> {
        machine
            .transitions
            .get(t.0)
            .map(|t| t.actions.iter().map(|a| a.name.clone()).collect())
            .unwrap_or_default()
    };
    let line = |t: TransitionId| {
        machine
            .transitions
            .get(t.0)
            .map(|t| t.span.start_line_col().0)
    };
    match kind {
        EventKind::Dwell {
            track_id,
            class,
            progress,
        } => json!({
            "track_id": track_id,
            "class": machine.classes.get(class.0).map(|c| c.name.as_str()),
            "progress": progress,
        }),
        EventKind::TransitionChosen {
            transition,
            from,
            to,
            ..
        } => json!({
            "transition": transition.0, "line": line(*transition), "from": name(*from),
            "to": name(*to), "actions": actions(*transition),
        }),
        EventKind::Slowed {
            index,
            link,
            requested,
            speed,
        } => json!({ "index": index, "link": link, "requested": requested, "speed": speed }),
        EventKind::PlanStarted { transition, steps } => {
            json!({ "transition": transition.0, "steps": steps })
        }
        EventKind::StepStarted {
            index,
            action,
            primitive,
        } => json!({ "index": index, "action": action, "primitive": primitive_name(primitive) }),
        EventKind::StepFinished { index } => json!({ "index": index }),
        EventKind::PlanFinished { transition, state } => {
            json!({ "transition": transition.0, "state": name(*state) })
        }
        EventKind::Entered { state } => json!({ "state": name(*state) }),
        EventKind::IntentIgnored { reason } => {
            let mut v = json!({ "reason": ignore_tag(reason) });
            if let IgnoreReason::NoTransition { state, declared } = reason {
                v["state"] = json!(name(*state));
                v["declared"] = json!(declared);
            }
            if let IgnoreReason::DeviceFault(fault) = reason {
                v["fault"] = json!(device_fault_name(fault));
            }
            v
        }
        EventKind::Fault { reason } => fault_detail(reason, machine),
        EventKind::Recovery { transition, .. } => json!({
            "transition": transition.0, "line": line(*transition),
            "to": machine.transitions.get(transition.0).map(|t| name(t.to)),
            "actions": actions(*transition),
        }),
        EventKind::StateReconciled { from, to, observed } => json!({
            "from": name(*from), "to": name(*to), "observed": grasp_name(*observed),
        }),
        EventKind::GloveStopped { how, cause } => json!({
            "how": match how { GloveStop::Hold => "hold", GloveStop::Open => "open" },
            "cause": match cause {
                StopCause::EmergencyStop => "emergency_stop",
                StopCause::Fault => "fault",
            },
        }),
        EventKind::GraspLostDuringPlan { transition, index } => {
            json!({ "transition": transition.0, "index": index })
        }
        EventKind::Halted | EventKind::Reset => json!({}),
    }
}

fn fault_detail(reason: &FaultReason, machine: &Machine) -> Value {
    let name = |s: StateId| state_name(machine, s);
    match reason {
        FaultReason::Step {
            transition,
            index,
            failure,
        } => {
            let mut v = json!({
                "reason": "step", "transition": transition.0, "index": index,
                "failure": failure_tag(failure),
            });
            match failure {
                StepFailure::ArmFault(f) => v["fault"] = json!(arm_fault_name(*f)),
                StepFailure::GloveFault(f) => v["fault"] = json!(glove_fault_name(*f)),
                _ => {}
            }
            v
        }
        FaultReason::Arm(f) => json!({ "reason": "arm", "fault": arm_fault_name(*f) }),
        FaultReason::ArmDriver(_) => json!({ "reason": "arm_driver" }),
        FaultReason::Glove(f) => json!({ "reason": "glove", "fault": glove_fault_name(*f) }),
        FaultReason::GloveContradicts { state, observed } => json!({
            "reason": "glove_contradicts", "state": name(*state), "observed": grasp_name(*observed),
        }),
        FaultReason::NoMatchingState(observed) => {
            json!({ "reason": "no_matching_state", "observed": grasp_name(*observed) })
        }
        FaultReason::AutomaticLoop(state) => {
            json!({ "reason": "automatic_loop", "state": name(*state) })
        }
        FaultReason::External(text) => json!({ "reason": "external", "external": text }),
    }
}

fn ignore_tag(reason: &IgnoreReason) -> &'static str {
    match reason {
        IgnoreReason::Busy => "busy",
        IgnoreReason::Halted => "halted",
        IgnoreReason::NoObject => "no_object",
        IgnoreReason::NoTransition { .. } => "no_transition",
        IgnoreReason::TargetMissing(_) => "target_missing",
        IgnoreReason::InvalidPlan(_) => "invalid_plan",
        IgnoreReason::Unsafe(_) => "unsafe",
        IgnoreReason::Unreachable(_) => "unreachable",
        IgnoreReason::DeviceFault(_) => "device_fault",
    }
}

fn failure_tag(failure: &StepFailure) -> &'static str {
    match failure {
        StepFailure::Arm(_) => "arm",
        StepFailure::Glove(_) => "glove",
        StepFailure::ArmFault(_) => "arm_fault",
        StepFailure::GloveFault(_) => "glove_fault",
        StepFailure::Timeout { .. } => "timeout",
    }
}

fn primitive_name(p: &Primitive) -> &'static str {
    match p {
        Primitive::MoveLinear { .. } => "arm.move_linear",
        Primitive::RotateTool { .. } => "arm.rotate_tool",
        Primitive::GloveClose { .. } => "glove.close",
        Primitive::GloveOpen => "glove.open",
        Primitive::Wait { .. } => "wait",
    }
}

fn grasp_name(g: GraspState) -> &'static str {
    match g {
        GraspState::Open => "open",
        GraspState::ClosedHolding => "closed_holding",
        GraspState::ClosedEmpty => "closed_empty",
    }
}

fn device_fault_name(fault: &DeviceFault) -> &'static str {
    match fault {
        DeviceFault::Arm(f) => arm_fault_name(*f),
        DeviceFault::Glove(f) => glove_fault_name(*f),
    }
}

/// Every arm fault with a name of its own on the wire (any other name is `Controller`).
const ARM_FAULTS: [ArmFault; 7] = [
    ArmFault::ProtectiveStop,
    ArmFault::EmergencyStop,
    ArmFault::JointLimit,
    ArmFault::JointSpeedLimit,
    ArmFault::Singularity,
    ArmFault::ConnectionLost,
    ArmFault::Watchdog,
];

/// An arm fault's name in `RobotState.arm_fault` and in an event's detail.
pub fn arm_fault_name(fault: ArmFault) -> &'static str {
    match fault {
        ArmFault::ProtectiveStop => "ProtectiveStop",
        ArmFault::EmergencyStop => "EmergencyStop",
        ArmFault::JointLimit => "JointLimit",
        ArmFault::JointSpeedLimit => "JointSpeedLimit",
        ArmFault::Singularity => "Singularity",
        ArmFault::ConnectionLost => "ConnectionLost",
        ArmFault::Watchdog => "Watchdog",
        ArmFault::Controller => "Controller",
    }
}

/// A glove fault's name in `RobotState.glove_fault` and in an event's detail.
pub fn glove_fault_name(fault: GloveFault) -> &'static str {
    match fault {
        GloveFault::Actuator => "Actuator",
        GloveFault::ConnectionLost => "ConnectionLost",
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
            Trigger::Entry => "entry",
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
        } => (*index, Some(failure.to_string())),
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

/// The devices and the machine's state at `time_s`.
pub fn robot_state(
    time_s: f64,
    devices: &Devices,
    machine: &Machine,
    state: StateId,
) -> gg::RobotState {
    let (arm_status, arm_fault) = match devices.arm {
        ArmStatus::Steady => (gg::RobotState::ARM_STEADY, String::new()),
        ArmStatus::Moving => (gg::RobotState::ARM_MOVING, String::new()),
        ArmStatus::Fault(f) => (gg::RobotState::ARM_FAULT, arm_fault_name(f).to_string()),
    };
    let (glove_status, glove_fault) = match devices.glove {
        GloveStatus::Still => (gg::RobotState::GLOVE_STILL, String::new()),
        GloveStatus::Moving => (gg::RobotState::GLOVE_MOVING, String::new()),
        GloveStatus::Fault(f) => (gg::RobotState::GLOVE_FAULT, glove_fault_name(f).to_string()),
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
        machine_state: state_name(machine, state),
        machine_code: machine.state_code(state),
    }
}

/// The arm's status in a robot state (a fault by its name, e.g. `ProtectiveStop`; an unknown
/// name is a controller fault).
pub fn arm_status(m: &gg::RobotState) -> Result<ArmStatus, ConvertError> {
    match m.arm_status {
        gg::RobotState::ARM_STEADY => Ok(ArmStatus::Steady),
        gg::RobotState::ARM_MOVING => Ok(ArmStatus::Moving),
        gg::RobotState::ARM_FAULT => Ok(ArmStatus::Fault(
            ARM_FAULTS
                .into_iter()
                .find(|f| m.arm_fault == arm_fault_name(*f))
                .unwrap_or(ArmFault::Controller),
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
    match m.glove_status {
        gg::RobotState::GLOVE_STILL => Ok(GloveStatus::Still),
        gg::RobotState::GLOVE_MOVING => Ok(GloveStatus::Moving),
        gg::RobotState::GLOVE_FAULT => Ok(GloveStatus::Fault(
            if m.glove_fault == glove_fault_name(GloveFault::Actuator) {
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
