//! The ROS 2 node against an independent DDS implementation, Cyclone DDS from PyPI, on
//! loopback only.
//!
//! The simulated world (`src/sim`, no noise) plays a pick-and-place; every step's gaze
//! sample, depth region, head pose, detector frame and glove state is written to a file that
//! `tests/peers/ros2_peer.py` publishes in ROS 2 wire types. The node (`gazegrammar ros2`)
//! and the peer run inside a network namespace this test creates: `lo` plus a veth pair
//! with an address and a default route, like a LAN. Both are pinned to loopback; the test
//! asserts the veth's transmit counter did not move while they talked, and a control shows
//! that an unpinned Cyclone participant does move it. The node's 3D gaze points, events and
//! states are compared with what the same session computed in process.
#![cfg(feature = "ros2")]

mod common;
mod ros2_support;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use serde_json::{Value, json};

use gazegrammar::drivers::sim::{SimArm, SimArmConfig};
use gazegrammar::engine::{Arm, EventKind};
use gazegrammar::perception::frames::{Base, Point3};
use gazegrammar::ros2::NodeConfig;

use ros2_support::{Recorded, record_pick_and_place};

/// A network namespace with `lo` up and a veth pair (both ends inside it) carrying an
/// address and the default route; deleted on drop, also when the test fails.
struct Netns {
    name: String,
}

const VETH: &str = "ggveth0";

fn ip(args: &[&str]) {
    let status = Command::new("ip").args(args).status();
    assert!(
        status.is_ok_and(|s| s.success()),
        "`ip {}` failed (the test needs root and iproute2)",
        args.join(" ")
    );
}

impl Netns {
    fn new(tag: &str) -> Netns {
        static COUNT: AtomicUsize = AtomicUsize::new(0);
        let name = format!(
            "gg-{tag}-{}-{}",
            std::process::id(),
            COUNT.fetch_add(1, Ordering::Relaxed)
        );
        ip(&["netns", "add", &name]);
        let ns = Netns { name };
        let n = ns.name.as_str();
        ip(&["-n", n, "link", "set", "lo", "up"]);
        // No IPv6 on the veth: its automatic router solicitations would move the counter.
        let sysctl = ns
            .command("sysctl")
            .args([
                "-qw",
                "net.ipv6.conf.all.disable_ipv6=1",
                "net.ipv6.conf.default.disable_ipv6=1",
            ])
            .status();
        assert!(sysctl.is_ok_and(|s| s.success()), "sysctl in {n}");
        ip(&[
            "-n", n, "link", "add", VETH, "type", "veth", "peer", "name", "ggveth1",
        ]);
        ip(&["-n", n, "addr", "add", "192.0.2.1/24", "dev", VETH]);
        ip(&["-n", n, "link", "set", VETH, "up"]);
        ip(&["-n", n, "link", "set", "ggveth1", "up"]);
        ip(&["-n", n, "route", "add", "default", "dev", VETH]);
        ns
    }

    /// A command run inside the namespace.
    fn command(&self, program: impl AsRef<std::ffi::OsStr>) -> Command {
        let mut c = Command::new("ip");
        c.args(["netns", "exec", &self.name]).arg(program);
        c
    }

    /// Packets sent on the veth so far.
    fn veth_tx_packets(&self) -> u64 {
        let out = self
            .command("cat")
            .arg(format!("/sys/class/net/{VETH}/statistics/tx_packets"))
            .output()
            .expect("read the veth counter");
        String::from_utf8_lossy(&out.stdout)
            .trim()
            .parse()
            .expect("a packet count")
    }
}

impl Drop for Netns {
    fn drop(&mut self) {
        let _ = Command::new("ip")
            .args(["netns", "del", &self.name])
            .status();
    }
}

/// Kills a child process if the test ends before it does.
struct Guard(Option<Child>);

impl Guard {
    fn wait(&mut self, limit: Duration) -> Option<std::process::ExitStatus> {
        let child = self.0.as_mut()?;
        let end = Instant::now() + limit;
        while Instant::now() < end {
            if let Ok(Some(status)) = child.try_wait() {
                return Some(status);
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        let _ = child.kill();
        let _ = child.wait();
        None
    }
}

impl Drop for Guard {
    fn drop(&mut self) {
        if let Some(child) = &mut self.0 {
            let _ = child.kill();
            let _ = child.wait();
        }
    }
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn loopback_xml() -> String {
    format!(
        "file://{}",
        root().join("tests/peers/ros2_loopback.xml").display()
    )
}

fn scratch(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gg-ros2-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn the_counter_moves_for_an_unpinned_participant() {
    let python = common::peers::python(&["cyclonedds"]);
    let ns = Netns::new("ctl");
    let before = ns.veth_tx_packets();
    let status = ns
        .command(&python)
        .args([
            "-c",
            "import time\nfrom cyclonedds.domain import DomainParticipant\n\
             dp = DomainParticipant(0)\ntime.sleep(2.5)",
        ])
        .env_remove("CYCLONEDDS_URI")
        .status()
        .unwrap();
    assert!(status.success());
    let after = ns.veth_tx_packets();
    assert!(
        after > before,
        "an unpinned participant announces itself on the veth ({before} -> {after})"
    );
}

fn node_config(dir: &Path, arm: &str) -> (PathBuf, Value) {
    let topics = json!({
        "gaze": "/gaze", "depth": "/camera/depth/image_rect_raw",
        "camera_info": "/camera/depth/camera_info", "head_pose": "/head/pose",
        "detections": "/detections", "glove_state": "/glove/state",
        "reset": "/gazegrammar/reset", "pause": "/gazegrammar/pause",
        "reload": "/gazegrammar/reload", "emergency_stop": "/gazegrammar/emergency_stop",
        "gaze_point": "/gazegrammar/gaze_point", "observation": "/gazegrammar/observation",
        "intent": "/gazegrammar/intent", "state": "/gazegrammar/state",
        "events": "/gazegrammar/events", "markers": "/gazegrammar/markers", "tf": "/tf",
        "glove_command": "/glove/command", "arm_state": "/arm/state",
        "arm_command": "/arm/command",
    });
    let base = std::fs::read_to_string(root().join("config/ros2.yaml")).unwrap();
    let mut config: serde_yaml::Value = serde_yaml::from_str(&base).unwrap();
    let mut yaml_topics = serde_yaml::Mapping::new();
    for (field, name) in topics.as_object().unwrap() {
        let topic: serde_yaml::Value = serde_yaml::from_str(&format!(
            "{{name: {}, reliability: reliable, depth: 1000}}",
            name.as_str().unwrap()
        ))
        .unwrap();
        yaml_topics.insert(field.as_str().into(), topic);
    }
    config["topics"] = serde_yaml::Value::Mapping(yaml_topics);
    config["devices"]["arm"] = arm.into();
    // The peer plays four times real time: a depth image DDS retransmits is waited for up to
    // a second of stamp time.
    config["depth"]["wait_ms"] = 1000.into();
    for (key, file) in [
        ("grammar", "grammars/assist.grammar"),
        ("objects", "objects.yaml"),
        ("actions", "actions"),
    ] {
        config["grammar"][key] = root().join(file).display().to_string().into();
    }
    let path = dir.join("ros2.yaml");
    std::fs::write(&path, serde_yaml::to_string(&config).unwrap()).unwrap();
    (path, topics)
}

/// Runs the node (with `config`) and the Cyclone peer (on `stream`, with `peer_args`) in a
/// network namespace; checks that both stopped cleanly and that no packet left loopback;
/// returns what the peer received.
fn run_in_netns(tag: &str, dir: &Path, config: &Path, stream: &Value, peer_args: &[&str]) -> Value {
    let python = common::peers::python(&["cyclonedds", "mcap_ros2"]);
    let stream_path = dir.join("stream.json");
    std::fs::write(&stream_path, stream.to_string()).unwrap();
    let result_path = dir.join("result.json");
    let ns = Netns::new(tag);
    let before = ns.veth_tx_packets();
    let mut node = Guard(Some(
        ns.command(env!("CARGO_BIN_EXE_gazegrammar"))
            .arg("ros2")
            .arg("--config")
            .arg(config)
            .args(["--exit-after-idle", "3"])
            .arg("--record")
            .arg(dir.join("node.mcap"))
            .stderr(Stdio::piped())
            .spawn()
            .unwrap(),
    ));
    let mut peer = Guard(Some(
        ns.command(&python)
            .arg(root().join("tests/peers/ros2_peer.py"))
            .arg(&stream_path)
            .arg(&result_path)
            .args(["--rate", "4"])
            .args(peer_args)
            .env("CYCLONEDDS_URI", loopback_xml())
            .spawn()
            .unwrap(),
    ));
    let peer_status = peer.wait(Duration::from_secs(180));
    let node_status = node.wait(Duration::from_secs(30));
    let after = ns.veth_tx_packets();
    let node_log = node
        .0
        .take()
        .and_then(|c| c.wait_with_output().ok())
        .map(|o| String::from_utf8_lossy(&o.stderr).into_owned())
        .unwrap_or_default();
    assert!(
        peer_status.is_some_and(|s| s.success()),
        "the Cyclone peer failed: {peer_status:?}; node: {node_log}"
    );
    assert!(
        node_status.is_some_and(|s| s.success()),
        "the node did not stop cleanly: {node_status:?}; {node_log}"
    );
    assert_eq!(
        after, before,
        "packets left the namespace's loopback on the veth"
    );
    serde_json::from_str(&std::fs::read_to_string(&result_path).unwrap()).unwrap()
}

/// Operator controls during the first second: pause and resume, and a reload of a grammar
/// that fails the check (refused; the running grammar goes on to do the task).
fn add_controls(stream: &mut Value, dir: &Path) {
    let bad = dir.join("broken.grammar");
    std::fs::write(
        &bad,
        "grammar broken\nstate idle = grip open, holds nothing\ninitial nowhere\n",
    )
    .unwrap();
    let steps = stream["steps"].as_array_mut().unwrap();
    steps[10]["controls"] = json!([{"pause": true}]);
    steps[14]["controls"] = json!([{"pause": false}, {"reload": bad.display().to_string()}]);
}

#[test]
fn pick_and_place_over_dds_with_cyclone_on_loopback_only() {
    let python = common::peers::python(&["cyclonedds", "mcap_ros2"]);
    let dir = scratch("pp");
    let mut recorded = record_pick_and_place();
    let (config, topics) = node_config(&dir, "sim");
    recorded.stream["topics"] = topics;
    add_controls(&mut recorded.stream, &dir);
    let result = run_in_netns("pp", &dir, &config, &recorded.stream, &[]);
    check_gaze_points(&recorded, &result);
    check_events(
        &recorded,
        &result,
        Slack {
            off: 8,
            early: false,
        },
    );
    check_recording(&python, &dir.join("node.mcap"));
    check_replay(&dir.join("node.mcap"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn pick_and_place_with_the_arm_driver_node_over_topics() {
    let dir = scratch("arm");
    let mut recorded = record_pick_and_place();
    let (config, topics) = node_config(&dir, "topics");
    recorded.stream["topics"] = topics;
    let home = SimArm::new(SimArmConfig::default()).pose();
    let q = home.rotation;
    recorded.stream["arm_home"] = json!({
        "position": home.position.coords.as_slice(),
        "xyzw": [q.i, q.j, q.k, q.w],
    });
    add_controls(&mut recorded.stream, &dir);
    let result = run_in_netns("arm", &dir, &config, &recorded.stream, &["--arm"]);
    check_gaze_points(&recorded, &result);
    // The peer's arm moves on the twin's profiles from the command stamps, on nanosecond
    // stamps: a move whose end falls right at a sample is seen a sample before or after.
    check_events(
        &recorded,
        &result,
        Slack {
            off: 16,
            early: true,
        },
    );
    check_arm(&result);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every command the arm driver node received is inside the configured limits, and the arm
/// moved and came to rest as the node's robot states say.
fn check_arm(result: &Value) {
    let config = NodeConfig::load(&root().join("config/ros2.yaml")).unwrap();
    let safety = config.engine.engine_config().safety;
    let commands = result["arm_command"].as_array().unwrap();
    let moves: Vec<&Value> = commands.iter().filter(|c| c["primitive"] == 0).collect();
    assert!(moves.len() >= 6, "the moves of both plans: {commands:?}");
    for (i, c) in commands.iter().enumerate() {
        assert_eq!(
            c["step"].as_u64(),
            Some(i as u64 + 1),
            "sequence numbers: {c}"
        );
        assert!(
            c["primitive"] == 0 || c["primitive"] == 5,
            "only moves and stops: {c}"
        );
    }
    for c in &moves {
        let p = c["p"].as_array().unwrap();
        let p = Point3::<Base>::new(
            p[0].as_f64().unwrap(),
            p[1].as_f64().unwrap(),
            p[2].as_f64().unwrap(),
        );
        assert!(
            safety.check_point(&p).is_ok(),
            "target outside the limits: {c}"
        );
        let speed = c["speed"].as_f64().unwrap();
        let acceleration = c["acceleration"].as_f64().unwrap();
        assert!(speed > 0.0 && speed <= safety.max_speed_m_s, "{c}");
        assert!(
            acceleration > 0.0 && acceleration <= safety.max_acceleration_m_s2,
            "{c}"
        );
    }
    let arm: Vec<u64> = result["arm_state"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["status"].as_u64().unwrap())
        .collect();
    assert!(!arm.contains(&2), "the arm never faulted: {arm:?}");
    assert!(arm.iter().filter(|s| **s == 1).count() >= 6, "{arm:?}");
    let node_arm: Vec<u64> = result["state"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["arm"].as_u64().unwrap())
        .collect();
    assert!(
        node_arm.contains(&1),
        "the node saw the arm move: {node_arm:?}"
    );
    assert_eq!(node_arm.last(), Some(&0), "and come to rest: {node_arm:?}");
}

fn check_gaze_points(recorded: &Recorded, result: &Value) {
    let received: Vec<(f64, [f64; 3])> = result["gaze_point"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| {
            assert_eq!(g["frame"], "base");
            let p = g["p"].as_array().unwrap();
            (
                g["t"].as_f64().unwrap(),
                [0, 1, 2].map(|i| p[i].as_f64().unwrap()),
            )
        })
        .collect();
    // The first sample may lack a point: its head pose's stamp is rounded to the nanosecond
    // and can fall after the sample.
    let reference = &recorded.gaze_points;
    assert!(
        received.len() + 1 >= reference.len() && received.len() <= reference.len(),
        "one 3D gaze point per gaze sample with depth: {} of {}",
        received.len(),
        reference.len()
    );
    let offset = reference.len() - received.len();
    // Each gaze sample meets the depth image of its own stamp, however late DDS delivers it:
    // every point is the in-process one (to a micrometre: the head poses travel with
    // nanosecond stamps).
    for ((t, p), (rt, rp)) in received.iter().zip(&reference[offset..]) {
        assert!((t - rt).abs() < 1e-6, "stamp {t} vs {rt}");
        let d = (0..3).map(|i| (p[i] - rp[i]).powi(2)).sum::<f64>().sqrt();
        assert!(d < 1e-6, "gaze point at {t}: {p:?} vs in-process {rp:?}");
    }
}

fn check_recording(python: &Path, file: &Path) {
    let script = "import sys\nfrom mcap_ros2.reader import read_ros2_messages\n\
        t = [f'{m.ros_msg.from_state}->{m.ros_msg.to_state}' for m in \
        read_ros2_messages(sys.argv[1], topics=['/engine/transition'])]\n\
        g = sum(1 for _ in read_ros2_messages(sys.argv[1], topics=['/gaze/point']))\n\
        print(','.join(t), g)";
    let out = Command::new(python)
        .args(["-c", script])
        .arg(file)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let (transitions, points) = text.trim().split_once(' ').unwrap();
    assert_eq!(transitions, "idle->vessel,vessel->idle");
    assert!(points.parse::<usize>().unwrap() > 500, "{text}");
}

/// The node's recording replays from its stored set-up with every decision as it was made.
fn check_replay(file: &Path) {
    let out = Command::new(env!("CARGO_BIN_EXE_gazegrammar"))
        .arg("replay")
        .arg(file)
        .args(["--format", "json"])
        .output()
        .unwrap();
    let report: Value = serde_json::from_slice(&out.stdout).unwrap_or_default();
    assert!(
        out.status.success(),
        "{report}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(report["setup"], "recorded (ros2)");
    assert!(report["matched"].as_u64().unwrap_or(0) > 10, "{report}");
    assert!(report["commands"].as_u64().unwrap_or(0) > 0, "{report}");
}

/// The node's own notices on the event topic.
const NOTICES: [&str; 8] = [
    "Started",
    "PlansHeld",
    "InputsFresh",
    "Paused",
    "Resumed",
    "ReloadRefused",
    "Reloaded",
    "InputRefused",
];

/// How far the node's engine events may be from the in-process ones: how many may be a
/// sample off, and whether also a sample early.
struct Slack {
    off: usize,
    early: bool,
}

fn check_events(recorded: &Recorded, result: &Value, slack: Slack) {
    let machine = recorded.world.machine();
    let name = |s: gazegrammar::machine::StateId| machine.states[s.0].name.clone();
    let expected: Vec<String> = recorded
        .events
        .iter()
        .filter_map(|e| match &e.kind {
            EventKind::TransitionChosen { from, to, .. } => {
                Some(format!("{} -> {}", name(*from), name(*to)))
            }
            _ => None,
        })
        .collect();
    assert_eq!(expected, ["idle -> vessel", "vessel -> idle"]);
    let events = result["events"].as_array().unwrap();
    let kinds: Vec<&str> = events.iter().map(|e| e["kind"].as_str().unwrap()).collect();
    let chosen: Vec<&str> = events
        .iter()
        .filter(|e| e["kind"] == "TransitionChosen")
        .map(|e| e["text"].as_str().unwrap())
        .collect();
    assert_eq!(chosen.len(), 2, "two transitions chosen: {kinds:?}");
    assert!(kinds.contains(&"InputsFresh"), "{kinds:?}");
    assert_eq!(kinds.iter().filter(|k| **k == "PlanFinished").count(), 2);
    // The node's engine events are the in-process session's, kind by kind and stamp by stamp.
    let engine_events: Vec<(String, f64)> = events
        .iter()
        .filter(|e| !NOTICES.contains(&e["kind"].as_str().unwrap()))
        .map(|e| {
            (
                e["kind"].as_str().unwrap().to_string(),
                e["t"].as_f64().unwrap(),
            )
        })
        .collect();
    let in_process: Vec<(String, f64)> = recorded
        .events
        .iter()
        .map(|e| {
            (
                gazegrammar::ros2msg::convert::engine::kind_name(&e.kind).to_string(),
                e.time_s,
            )
        })
        .collect();
    assert_eq!(engine_events.len(), in_process.len(), "{engine_events:?}");
    // Head poses travel with nanosecond stamps, so targets differ from the in-process ones
    // in the last bits, and a move whose end falls right at a sample may finish one sample
    // later (after an event of another kind stamped within that sample): the events are
    // compared kind by kind, each kind's stamps in order.
    let by_kind = |events: &[(String, f64)]| {
        let mut kinds: std::collections::BTreeMap<String, Vec<f64>> = Default::default();
        for (kind, t) in events {
            kinds.entry(kind.clone()).or_default().push(*t);
        }
        kinds
    };
    let (node_kinds, in_process_kinds) = (by_kind(&engine_events), by_kind(&in_process));
    let node_keys: Vec<&String> = node_kinds.keys().collect();
    assert_eq!(node_keys, in_process_kinds.keys().collect::<Vec<_>>());
    let pairs: Vec<(&str, f64, f64)> = node_kinds
        .iter()
        .zip(in_process_kinds.values())
        .flat_map(|((kind, ts), us)| {
            assert_eq!(ts.len(), us.len(), "{kind}: {ts:?} vs {us:?}");
            ts.iter().zip(us).map(move |(t, u)| (kind.as_str(), *t, *u))
        })
        .collect();
    let mut late = 0;
    for (kind, t, u) in &pairs {
        let d = t - u;
        assert!(
            d.abs() < 1e-6 || ((d > 0.0 || slack.early) && d.abs() < 1.0 / 60.0 + 1e-6),
            "{kind} at {t} vs {u}"
        );
        late += usize::from(d.abs() >= 1e-6);
    }
    assert!(late <= slack.off, "{late} events a sample off");
    let mut notices: Vec<&str> = kinds
        .iter()
        .copied()
        .filter(|k| NOTICES.contains(k))
        .collect();
    // A change of the reasons (one input back, others still missing) is said again.
    notices.dedup_by(|a, b| a == b && *a == "PlansHeld");
    assert_eq!(
        notices,
        [
            "Started",
            "PlansHeld",
            "InputsFresh",
            "Paused",
            "PlansHeld",
            "Resumed",
            "ReloadRefused",
            "InputsFresh"
        ],
        "{kinds:?}"
    );
    let states: Vec<&str> = result["state"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["state"].as_str().unwrap())
        .collect();
    assert_eq!(states.last(), Some(&"idle"), "{states:?}");
    assert!(states.contains(&"vessel"), "{states:?}");
    let primitives: Vec<u64> = result["glove_command"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["primitive"].as_u64().unwrap())
        .collect();
    assert_eq!(primitives, [2, 3], "glove closed, then opened");
    assert!(
        result["intent"].as_array().unwrap().len() >= 2,
        "the intents were published"
    );
}
