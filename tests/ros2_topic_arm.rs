//! The node's logic with `devices.arm: topics`: the test plays the arm driver node. A grasp
//! chosen from the simulated world's gaze goes out as arm commands; an arm that faults, or
//! that goes silent for longer than `staleness_ms.arm`, during the move stops the plan (a
//! `Fault` event and an arm stop command), and a silent arm holds new plans.
#![cfg(feature = "ros2")]

mod ros2_support;

use std::path::Path;

use gazegrammar::drivers::sim::{SimArm, SimArmConfig};
use gazegrammar::engine::Arm;
use gazegrammar::ros2::bridge::RecorderFactory;
use gazegrammar::ros2::{Bridge, NodeConfig, Output};
use gazegrammar::ros2msg::convert::engine::pose;
use gazegrammar::ros2msg::gazegrammar_msgs::{ActionCommand, ArmState, EngineEvent};
use gazegrammar::ros2msg::std_msgs::Header;
use gazegrammar::session::NoRecorder;

use ros2_support::{record_pick_and_place, step_messages};

/// What the played arm driver does once it has taken the first command.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Then {
    /// Reports a protective stop after `after_s`.
    Faults { after_s: f64 },
    /// Publishes nothing more.
    FallsSilent,
}

struct Run {
    events: Vec<EngineEvent>,
    commands: Vec<ActionCommand>,
}

fn run(then: Then) -> Run {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("config/ros2.yaml"))
        .unwrap()
        .replace(
            "devices: {arm: sim, glove: topics}",
            "devices: {arm: topics, glove: sim}",
        );
    let config = NodeConfig::from_yaml(&text, &root.join("config/ros2.yaml")).unwrap();
    let factory: RecorderFactory<NoRecorder> = Box::new(|_, _, _| Ok(NoRecorder));
    let mut bridge = Bridge::new(config, factory).unwrap();
    let recorded = record_pick_and_place();
    let stream = &recorded.stream;
    let home = SimArm::new(SimArmConfig::default()).pose();
    let state = |t: f64, status: u8, fault: &str, step: u32| ArmState {
        header: Header::at(t, "base"),
        tool: pose(&home),
        status,
        fault: fault.to_string(),
        step_index: step,
    };
    let mut out = Vec::new();
    let mut run = Run {
        events: Vec::new(),
        commands: Vec::new(),
    };
    let mut taken: Option<(f64, u32)> = None;
    // The rest, the look at the cup until a grasp is chosen, and on looking at it.
    let steps = stream["steps"].as_array().unwrap();
    for step in steps
        .iter()
        .filter(|s| s["phase"].as_u64() <= Some(2))
        .take(400)
    {
        let t = step["t"].as_f64().unwrap();
        let m = step_messages(&stream["camera"], step, t);
        match (taken, then) {
            (None, _) => bridge.on_arm_state(&state(t, ArmState::STEADY, "", 0), &mut out),
            (Some((at, n)), Then::Faults { after_s }) if t >= at + after_s => {
                let s = state(t, ArmState::FAULT, "protective_stop", n);
                bridge.on_arm_state(&s, &mut out);
            }
            (Some((_, n)), Then::Faults { .. }) => {
                bridge.on_arm_state(&state(t, ArmState::MOVING, "", n), &mut out);
            }
            (Some(_), Then::FallsSilent) => {}
        }
        bridge.on_camera_info(m.camera_info, &mut out);
        bridge.on_depth(m.depth, &mut out);
        bridge.on_head_pose(&m.head_pose, &mut out);
        if let Some(d) = &m.detections {
            bridge.on_detections(d, &mut out);
        }
        bridge.on_gaze(&m.gaze, &mut out);
        for o in out.drain(..) {
            match o {
                Output::ArmCommand(c) => {
                    if c.primitive == ActionCommand::PRIMITIVE_MOVE_LINEAR {
                        taken = taken.or(Some((t, c.step_index)));
                    }
                    run.commands.push(c);
                }
                Output::Event(e) => run.events.push(e),
                _ => {}
            }
        }
    }
    run
}

fn kinds(run: &Run) -> Vec<&str> {
    run.events.iter().map(|e| e.kind.as_str()).collect()
}

#[test]
fn an_arm_fault_during_the_move_stops_the_plan() {
    let run = run(Then::Faults { after_s: 0.3 });
    let k = kinds(&run);
    assert_eq!(k.iter().filter(|k| **k == "Fault").count(), 1, "{k:?}");
    let started = k.iter().position(|k| *k == "StepStarted").expect("a move");
    let fault = k.iter().position(|k| *k == "Fault").expect("a fault");
    assert!(started < fault, "{k:?}");
    assert!(
        run.events[fault].detail.contains("ProtectiveStop"),
        "{:?}",
        run.events[fault]
    );
    assert!(!k.contains(&"PlanFinished"), "{k:?}");
    let primitives: Vec<u8> = run.commands.iter().map(|c| c.primitive).collect();
    assert_eq!(primitives[0], ActionCommand::PRIMITIVE_MOVE_LINEAR);
    assert!(
        primitives.contains(&ActionCommand::PRIMITIVE_ARM_STOP),
        "the arm is told to stop: {primitives:?}"
    );
}

#[test]
fn a_silent_arm_during_the_move_stops_the_plan_and_holds_new_ones() {
    let run = run(Then::FallsSilent);
    let k = kinds(&run);
    let started = run
        .events
        .iter()
        .find(|e| e.kind == "StepStarted")
        .expect("a move");
    let fault = run
        .events
        .iter()
        .find(|e| e.kind == "Fault")
        .expect("a fault");
    assert!(fault.detail.contains("ConnectionLost"), "{fault:?}");
    let age = fault.header.stamp.seconds() - started.header.stamp.seconds();
    assert!(
        (0.1..0.15).contains(&age),
        "lost after staleness_ms.arm (100 ms): {age}"
    );
    assert!(
        run.events
            .iter()
            .any(|e| e.kind == "PlansHeld" && e.text.contains("no arm state for")),
        "{k:?}"
    );
    assert_eq!(
        run.commands.last().map(|c| c.primitive),
        Some(ActionCommand::PRIMITIVE_ARM_STOP)
    );
}
