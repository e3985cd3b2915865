//! The value of every RTDE output variable, read from a copy of the simulated controller's
//! state. Variables the twin does not model (currents, temperatures, analog I/O) read as
//! plausible constants or zero, always with their official type.

use crate::drivers::ur::modes::{RobotMode, RuntimeState, SafetyMode};
use crate::drivers::ur::rtde_value::{RtdeType, RtdeValue};

use super::controller::OutputState;

/// `robot_status_bits`: bit 0 power on, bit 1 program running.
fn robot_status_bits(c: &OutputState) -> u32 {
    let powered = matches!(
        c.robot_mode,
        RobotMode::PowerOn | RobotMode::Idle | RobotMode::Backdrive | RobotMode::Running
    );
    u32::from(powered) | (u32::from(c.runtime_state == RuntimeState::Playing) << 1)
}

/// `safety_status_bits`: bit 0 normal, 1 reduced, 2 protective stop, 3 recovery, 4 safeguard
/// stop, 5 system e-stop, 6 robot e-stop, 7 any e-stop, 8 violation, 9 fault.
fn safety_status_bits(mode: SafetyMode) -> u32 {
    let bit = match mode {
        SafetyMode::Normal => 0,
        SafetyMode::Reduced => 1,
        SafetyMode::ProtectiveStop => 2,
        SafetyMode::Recovery => 3,
        SafetyMode::SafeguardStop => 4,
        SafetyMode::SystemEmergencyStop => 5,
        SafetyMode::RobotEmergencyStop => 6,
        SafetyMode::Violation => 8,
        SafetyMode::Fault => 9,
    };
    let estop = if mode.is_emergency_stop() { 1 << 7 } else { 0 };
    (1 << bit) | estop
}

fn register(name: &str, prefix: &str) -> Option<usize> {
    name.strip_prefix(prefix)?.parse().ok()
}

/// The value of output `name` of type `ty` (the official type from the table).
pub fn output_value(c: &OutputState, name: &str, ty: RtdeType) -> RtdeValue {
    let value = match name {
        "timestamp" | "actual_execution_time" => Some(RtdeValue::Double(c.time_s)),
        "actual_q" | "target_q" => Some(RtdeValue::Vector6d(c.q)),
        "actual_qd" | "target_qd" => Some(RtdeValue::Vector6d(c.qd)),
        "actual_TCP_pose" | "target_TCP_pose" => Some(RtdeValue::Vector6d(c.tcp_pose)),
        "actual_TCP_speed" | "target_TCP_speed" => Some(RtdeValue::Vector6d(c.tcp_speed)),
        "tcp_offset" => Some(RtdeValue::Vector6d(c.tcp_offset)),
        "robot_mode" => Some(RtdeValue::Int32(c.robot_mode.code())),
        "safety_mode" | "safety_status" => Some(RtdeValue::Int32(c.safety_mode.code())),
        "runtime_state" => Some(RtdeValue::Uint32(c.runtime_state.code())),
        "robot_status_bits" => Some(RtdeValue::Uint32(robot_status_bits(c))),
        "safety_status_bits" => Some(RtdeValue::Uint32(safety_status_bits(c.safety_mode))),
        "speed_scaling" | "target_speed_fraction" => Some(RtdeValue::Double(1.0)),
        "joint_mode" => Some(RtdeValue::Vector6Int32([253; 6])),
        "joint_temperatures" => Some(RtdeValue::Vector6d([30.0; 6])),
        "actual_main_voltage" | "actual_robot_voltage" => Some(RtdeValue::Double(48.0)),
        "actual_joint_voltage" => Some(RtdeValue::Vector6d([48.0; 6])),
        _ => None,
    };
    let value = value.or_else(|| {
        if let Some(n) = register(name, "output_int_register_") {
            return c.output_int.get(n).copied().map(RtdeValue::Int32);
        }
        if let Some(n) = register(name, "output_double_register_") {
            return c.output_double.get(n).copied().map(RtdeValue::Double);
        }
        c.inputs.get(name).copied()
    });
    match value {
        Some(v) if v.ty() == ty => v,
        _ => ty.zero(),
    }
}
