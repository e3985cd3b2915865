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

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use serde_json::{Value, json};

use gazegrammar::engine::{Event, EventKind, Glove, GloveStatus};
use gazegrammar::perception::frames::{Base, Point3};
use gazegrammar::sim::scene::{self, box_centre};
use gazegrammar::sim::setup::load_assist;
use gazegrammar::sim::task::{Part, part_point};
use gazegrammar::sim::{Noise, SimConfig, World, rig};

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

/// One step of the recorded session, and what the in-process session made of it.
struct Recorded {
    stream: Value,
    gaze_points: Vec<(f64, [f64; 3])>,
    events: Vec<Event>,
    world: World,
}

/// A noise-free pick and place in the simulated world, each step's inputs recorded.
fn record_pick_and_place() -> Recorded {
    let (machine, catalog) = load_assist(root()).unwrap();
    let config = SimConfig {
        seed: 3,
        subject: 0,
        noise: Noise::off(),
    };
    let mut world = World::new(machine, catalog, &["cup", "bowl"], &config).unwrap();
    let camera = rig::camera();
    let mut steps = Vec::new();
    let mut gaze_points = Vec::new();
    let mut glove_s = None;
    let ppx = camera.intrinsics().ppx;
    let mut run = |world: &mut World,
                   max_s: f64,
                   aim: &dyn Fn(&World) -> Point3<Base>,
                   until: &dyn Fn(&World, &[Event]) -> bool| {
        let end = world.now_s() + max_s;
        let first = world.events.len();
        while world.now_s() < end {
            let g = aim(world);
            world.step(&g, &mut |_| {}).unwrap();
            let t = world.now_s();
            let (sample, roi) = world.last_input.clone().unwrap();
            let camera_pose = world.camera_pose();
            let head = rig::base_to_world() * camera_pose * rig::camera_to_head().inverse();
            let q = head.rotation();
            let mut step = json!({
                "t": t,
                "gaze": [sample.pixel.x_px, sample.pixel.y_px, sample.confidence],
                "roi": {"left": roi.left, "top": roi.top, "width": roi.width,
                        "height": roi.height, "data": roi.data},
                "pose": {"position": head.translation().as_slice(),
                         "xyzw": [q.i, q.j, q.k, q.w]},
            });
            // The frame the in-process session saw at this step, if it had one.
            if let Some(frame) = world.last_detections.as_ref().filter(|f| f.time_s == t) {
                step["detections"] = frame
                    .detections
                    .iter()
                    .map(|d| {
                        json!({"label": d.label, "score": d.confidence,
                               "x_min": d.bbox.x_min(), "y_min": d.bbox.y_min(),
                               "x_max": d.bbox.x_max(), "y_max": d.bbox.y_max()})
                    })
                    .collect();
            }
            // The glove node publishes each sample once (50 Hz), stamped when it was taken.
            let glove = world.engine().glove();
            let r = glove.reading();
            if glove_s != Some(r.time_s) {
                glove_s = Some(r.time_s);
                step["glove"] = json!({
                    "status": match glove.status() {
                        GloveStatus::Still => 0,
                        GloveStatus::Moving => 1,
                        GloveStatus::Fault(_) => 2,
                    },
                    "time_s": r.time_s,
                    "tension": r.tendon_tension, "voltage": r.motor_voltage,
                    "forces": r.fingertip_force,
                });
            }
            if let Ok(p) = world.session.gaze_point(&sample, &roi) {
                gaze_points.push((t, [p.x(), p.y(), p.z()]));
            }
            steps.push(step);
            if until(world, &world.events[first..]) {
                return true;
            }
        }
        false
    };
    let chosen = |_: &World, e: &[Event]| World::chosen(e);
    let done = |w: &World, _: &[Event]| !w.engine().is_busy();
    let cup = |w: &World| part_point(&w.scene.things[0].solid, Part::Right(0.6));
    let cup_middle = |w: &World| part_point(&w.scene.things[0].solid, Part::Middle);
    let rest = Point3::new(scene::GRID_CENTRE[0], scene::GRID_CENTRE[1] + 0.3, 0.0);
    let never = |_: &World, _: &[Event]| false;
    world.aim_head(&rest, ppx);
    run(&mut world, 0.5, &|_| rest, &never);
    world.aim_head(&cup(&world), ppx);
    assert!(run(&mut world, 5.0, &cup, &chosen), "no grasp chosen");
    assert!(
        run(&mut world, 15.0, &cup_middle, &done),
        "the grasp did not end"
    );
    // A free box of the grid, the farthest from the held cup (which must not hide it).
    let held = world.scene.things[0].solid.centre();
    let away = |b: &Point3<Base>| (b.x() - held.x).hypot(b.y() - held.y);
    let place = (0..9)
        .map(box_centre)
        .filter(|b| {
            world.scene.things.iter().all(|t| {
                let c = t.solid.centre();
                (c.x - b.x()).hypot(c.y - b.y()) > 0.15
            })
        })
        .max_by(|a, b| away(a).total_cmp(&away(b)))
        .unwrap();
    world.aim_head(&place, 1030.0);
    assert!(run(&mut world, 5.0, &|_| place, &chosen), "no drop chosen");
    assert!(
        run(&mut world, 15.0, &|_| place, &done),
        "the drop did not end"
    );
    run(&mut world, 0.5, &|_| rest, &never);
    let events = world.events.clone();
    let i = camera.intrinsics();
    Recorded {
        stream: json!({
            "camera": {"width": i.width, "height": i.height, "fx": i.fx, "fy": i.fy,
                       "ppx": i.ppx, "ppy": i.ppy},
            "topics": {},
            "steps": steps,
        }),
        gaze_points,
        events,
        world,
    }
}

fn node_config(dir: &Path) -> (PathBuf, Value) {
    let topics = json!({
        "gaze": "/gaze", "depth": "/camera/depth/image_rect_raw",
        "camera_info": "/camera/depth/camera_info", "head_pose": "/head/pose",
        "detections": "/detections", "glove_state": "/glove/state",
        "reset": "/gazegrammar/reset", "pause": "/gazegrammar/pause",
        "reload": "/gazegrammar/reload", "emergency_stop": "/gazegrammar/emergency_stop",
        "gaze_point": "/gazegrammar/gaze_point", "observation": "/gazegrammar/observation",
        "intent": "/gazegrammar/intent", "state": "/gazegrammar/state",
        "events": "/gazegrammar/events", "markers": "/gazegrammar/markers", "tf": "/tf",
        "glove_command": "/glove/command",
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

#[test]
fn pick_and_place_over_dds_with_cyclone_on_loopback_only() {
    let python = common::peers::python(&["cyclonedds", "mcap_ros2"]);
    let dir = scratch("pp");
    let mut recorded = record_pick_and_place();
    let (config, topics) = node_config(&dir);
    recorded.stream["topics"] = topics;
    // Operator controls during the first second: pause and resume, and a reload of a grammar
    // that fails the check (refused; the running grammar goes on to do the task).
    let bad = dir.join("broken.grammar");
    std::fs::write(
        &bad,
        "grammar broken\nstate idle = grip open, holds nothing\ninitial nowhere\n",
    )
    .unwrap();
    let steps = recorded.stream["steps"].as_array_mut().unwrap();
    steps[10]["controls"] = json!([{"pause": true}]);
    steps[14]["controls"] = json!([{"pause": false}, {"reload": bad.display().to_string()}]);
    let stream_path = dir.join("stream.json");
    std::fs::write(&stream_path, recorded.stream.to_string()).unwrap();
    let result_path = dir.join("result.json");

    let ns = Netns::new("pp");
    let before = ns.veth_tx_packets();
    let mut node = Guard(Some(
        ns.command(env!("CARGO_BIN_EXE_gazegrammar"))
            .arg("ros2")
            .arg("--config")
            .arg(&config)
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

    let result: Value =
        serde_json::from_str(&std::fs::read_to_string(&result_path).unwrap()).unwrap();
    check_gaze_points(&recorded, &result);
    check_events(&recorded, &result);
    check_recording(&python, &dir.join("node.mcap"));
    let _ = std::fs::remove_dir_all(&dir);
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
    // Reliable DDS retransmits a lost datagram later, so under load a gaze sample can meet
    // the previous depth image: allow 2% of the points to differ, none by more than 5 cm.
    let mut differ = 0;
    for ((t, p), (rt, rp)) in received.iter().zip(&reference[offset..]) {
        assert!((t - rt).abs() < 1e-6, "stamp {t} vs {rt}");
        let d = (0..3).map(|i| (p[i] - rp[i]).powi(2)).sum::<f64>().sqrt();
        assert!(d < 0.05, "gaze point at {t}: {p:?} vs in-process {rp:?}");
        differ += usize::from(d >= 1e-6);
    }
    assert!(
        differ * 50 <= received.len(),
        "{differ} of {} gaze points differ from the in-process ones",
        received.len()
    );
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

fn check_events(recorded: &Recorded, result: &Value) {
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
    // later.
    let mut late = 0;
    for (a, b) in engine_events.iter().zip(&in_process) {
        assert_eq!(a.0, b.0, "{a:?} vs {b:?}");
        let d = a.1 - b.1;
        assert!(
            d.abs() < 1e-6 || (d > 0.0 && d < 1.0 / 60.0 + 1e-6),
            "{a:?} vs {b:?}"
        );
        late += usize::from(d.abs() >= 1e-6);
    }
    assert!(late <= 8, "{late} events a sample late");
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
