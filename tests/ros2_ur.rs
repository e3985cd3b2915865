//! The node's logic with `devices.arm: ur`: the built-in UR10 driver on the simulated
//! controller `ursim` (RTDE, URScript and dashboard on 127.0.0.1). The simulated world's
//! pick-and-place is played into the bridge as ROS messages in real time (ursim runs on the
//! wall clock), each phase held until the node's engine has done its part; a glove node is
//! played by the test. The grasp and the drop complete, and after every move the ursim arm
//! stands at that step's target.
#![cfg(feature = "ros2")]

mod ros2_support;
mod ur_support;

use std::path::Path;
use std::time::{Duration, Instant};

use serde_json::Value;

use gazegrammar::engine::{Pose, Primitive};
use gazegrammar::ros2::bridge::RecorderFactory;
use gazegrammar::ros2::{Bridge, NodeConfig, Output};
use gazegrammar::ros2msg::gazegrammar_msgs::{ActionCommand, GloveReading, GloveState};
use gazegrammar::ros2msg::std_msgs::Header;
use gazegrammar::session::NoRecorder;
use gazegrammar::ursim::{Ursim, UrsimConfig};

use ros2_support::{record_pick_and_place, step_messages};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A glove node: after a command it moves for `MOVE_S`, then holds the reading of a closed
/// or an open glove.
struct GloveNode {
    open: Value,
    closed: Value,
    command: Option<(f64, bool)>,
}

const MOVE_S: f64 = 0.3;

impl GloveNode {
    fn state(&self, t_s: f64) -> GloveState {
        let (status, reading) = match self.command {
            None => (GloveState::STILL, &self.open),
            Some((at, close)) => (
                if t_s < at + MOVE_S {
                    GloveState::MOVING
                } else {
                    GloveState::STILL
                },
                if close && t_s >= at + MOVE_S {
                    &self.closed
                } else {
                    &self.open
                },
            ),
        };
        let f = |k: &str| reading[k].as_f64().unwrap();
        let forces = &reading["forces"];
        GloveState {
            header: Header::at(t_s, "tool"),
            status,
            reading: GloveReading {
                header: Header::at(t_s, "tool"),
                time_s: t_s,
                tendon_tension_n: f("tension"),
                motor_voltage_v: f("voltage"),
                fingertip_force_n: [0, 1, 2].map(|i| forces[i].as_f64().unwrap()),
            },
        }
    }

    fn command(&mut self, command: &ActionCommand) {
        let close = command.primitive == ActionCommand::PRIMITIVE_GLOVE_CLOSE;
        self.command = Some((command.header.stamp.seconds(), close));
    }
}

fn ursim() -> Ursim {
    Ursim::start(UrsimConfig {
        // Where the node's kinematic twin starts, so moves are as long as in process.
        controller: ur_support::demo_controller(true),
        ..UrsimConfig::ephemeral()
    })
    .expect("ursim binds free loopback ports")
}

fn node_config(sim: &Ursim) -> NodeConfig {
    let a = sim.addrs();
    let text = std::fs::read_to_string(root().join("config/ros2.yaml"))
        .unwrap()
        .replace(
            "devices: {arm: sim, glove: topics}",
            &format!(
                "devices: {{arm: ur, glove: topics}}\nur: {{host: 127.0.0.1, rtde_port: {}, \
                 secondary_port: {}, dashboard_port: {}}}",
                a.rtde.port(),
                a.secondary.port(),
                a.dashboard.port()
            ),
        );
    NodeConfig::from_yaml(&text, &root().join("config/ros2.yaml")).unwrap()
}

#[test]
fn the_ur_section_is_required_and_checked() {
    let text = std::fs::read_to_string(root().join("config/ros2.yaml")).unwrap();
    let ur = text.replace("devices: {arm: sim,", "devices: {arm: ur,");
    let err = NodeConfig::from_yaml(&ur, Path::new("c.yaml")).unwrap_err();
    assert!(err.to_string().contains("`ur`"), "{err}");
    let bad = format!("{ur}\nur: {{host: 127.0.0.1, frequency_hz: 200}}\n");
    let err = NodeConfig::from_yaml(&bad, Path::new("c.yaml")).unwrap_err();
    assert!(err.to_string().contains("ur.frequency_hz"), "{err}");
    let typo = format!("{ur}\nur: {{host: 127.0.0.1, rtde: 1}}\n");
    let err = NodeConfig::from_yaml(&typo, Path::new("c.yaml")).unwrap_err();
    assert!(err.to_string().contains("c.yaml:"), "located: {err}");
    // Nobody listens on this port: the node does not start.
    let closed = format!("{ur}\nur: {{host: 127.0.0.1, rtde_port: 9, io_timeout_ms: 200}}\n");
    let config = NodeConfig::from_yaml(&closed, &root().join("config/ros2.yaml")).unwrap();
    let factory: RecorderFactory<NoRecorder> = Box::new(|_, _, _| Ok(NoRecorder));
    let err = Bridge::new(config, factory).err().expect("no controller");
    assert!(err.to_string().starts_with("arm: UR controller"), "{err}");
}

/// What ends each phase of the recorded stream (see `Recorded::stream`).
fn phase_done(phase: u64, kinds: &[String]) -> bool {
    let count = |k: &str| kinds.iter().filter(|x| *x == k).count();
    match phase {
        1 => count("TransitionChosen") >= 1,
        2 => count("PlanFinished") >= 1,
        3 => count("TransitionChosen") >= 2,
        4 => count("PlanFinished") >= 2,
        _ => false,
    }
}

#[test]
fn a_pick_and_place_moves_the_ursim_arm_to_every_target() {
    let recorded = record_pick_and_place();
    let sim = ursim();
    let factory: RecorderFactory<NoRecorder> = Box::new(|_, _, _| Ok(NoRecorder));
    let mut bridge = Bridge::new(node_config(&sim), factory).unwrap();
    let stream = &recorded.stream;
    let steps = stream["steps"].as_array().unwrap();
    // The glove samples of the stream (not every step has one).
    let samples: Vec<&Value> = steps.iter().filter_map(|s| s.get("glove")).collect();
    let tension = |g: &&Value| g["tension"].as_f64().unwrap();
    let mut glove = GloveNode {
        open: samples[0].clone(),
        closed: (*samples
            .iter()
            .max_by(|a, b| tension(a).total_cmp(&tension(b)))
            .unwrap())
        .clone(),
        command: None,
    };
    let t0 = steps[0]["t"].as_f64().unwrap();
    let mut start = Instant::now();
    let mut t_s = t0;
    let mut kinds: Vec<String> = Vec::new();
    let mut faults = Vec::new();
    let mut moves: Vec<Pose> = Vec::new();
    let mut reached: Vec<(Pose, f64)> = Vec::new();
    let mut last_detections = None;
    let mut out = Vec::new();
    for phase in 0..6 {
        let of_phase: Vec<&Value> = steps.iter().filter(|s| s["phase"] == phase).collect();
        let mut i = 0;
        loop {
            let replayed = i < of_phase.len();
            if !replayed && (phase_done(phase, &kinds) || matches!(phase, 0 | 5)) {
                break;
            }
            assert!(
                i < of_phase.len() + 60 * 20,
                "phase {phase} never ended: {kinds:?}"
            );
            if replayed && phase_done(phase, &kinds) && matches!(phase, 1 | 3) {
                break;
            }
            let step = of_phase[i.min(of_phase.len() - 1)];
            i += 1;
            // Stamps advance at most at wall-clock pace (the driver's watchdog counts stamp
            // time between controller packets): when this thread falls behind, on a loaded
            // machine, the stamps are delayed instead of sent in a burst.
            let due = start + Duration::from_secs_f64(t_s - t0);
            let now = Instant::now();
            if now > due {
                start += now - due;
            } else {
                std::thread::sleep(due - now);
            }
            let m = step_messages(&stream["camera"], step, t_s);
            if m.detections.is_some() {
                last_detections = m.detections.clone();
            }
            bridge.on_glove_state(&glove.state(t_s), &mut out);
            bridge.on_camera_info(m.camera_info, &mut out);
            bridge.on_depth(m.depth, &mut out);
            bridge.on_head_pose(&m.head_pose, &mut out);
            let every_sixth = i % 6 == 0;
            match (&m.detections, &last_detections) {
                (Some(d), _) => bridge.on_detections(d, &mut out),
                (None, Some(d)) if !replayed && every_sixth => {
                    let mut d = d.clone();
                    d.header.stamp = Header::at(t_s, "").stamp;
                    bridge.on_detections(&d, &mut out);
                }
                _ => {}
            }
            bridge.on_gaze(&m.gaze, &mut out);
            for o in out.drain(..) {
                match o {
                    Output::GloveCommand(c) => glove.command(&c),
                    Output::Event(e) => {
                        if e.kind == "StepStarted" || e.kind == "StepFinished" {
                            let engine = bridge.session().unwrap().engine();
                            if let Some((plan, index)) = engine.plan()
                                && let Primitive::MoveLinear { target, .. } =
                                    plan.steps[index].primitive
                                && e.kind == "StepStarted"
                            {
                                moves.push(target);
                            }
                        }
                        if e.kind == "StepFinished" && moves.len() > reached.len() {
                            let tcp = sim.with_controller(|c| c.tcp_pose());
                            let target = moves[reached.len()];
                            let d = (tcp.translation.vector - target.position.coords).norm();
                            reached.push((target, d));
                        }
                        if e.kind == "Fault" {
                            faults.push(e.text.clone());
                        }
                        kinds.push(e.kind);
                    }
                    _ => {}
                }
            }
            t_s += 1.0 / 60.0;
        }
    }
    assert!(faults.is_empty(), "{faults:?}");
    let chosen = kinds.iter().filter(|k| *k == "TransitionChosen").count();
    let finished = kinds.iter().filter(|k| *k == "PlanFinished").count();
    assert_eq!((chosen, finished), (2, 2), "grasp and drop: {kinds:?}");
    assert!(moves.len() >= 6, "moves in both plans: {}", moves.len());
    assert_eq!(reached.len(), moves.len(), "every move finished");
    for (target, d) in &reached {
        assert!(d < &2e-3, "ursim TCP {d} m from the target {target:?}");
    }
    let state = bridge.session().unwrap().engine().state();
    let machine = bridge.machine().unwrap();
    assert_eq!(machine.states[state.0].name, "idle");
}
