//! The node's logic without DDS: its configuration file, the grammar check at start (a grammar
//! that fails is refused before anything starts, as `check` refuses it) and on reload (a failing
//! grammar is refused and the running one stays), pause and staleness on the event topic,
//! the pairing of gaze samples with the depth image of their stamp (independent of arrival
//! order), and the input parsers on arbitrary messages (no panic).
#![cfg(feature = "ros2")]

mod common;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use common::refusal::{Case, POURS_A_FRUIT, Run, assert_refused_as_check};
use gazegrammar::ros2::NodeError;

use proptest::prelude::*;

use gazegrammar::ros2::bridge::RecorderFactory;
use gazegrammar::ros2::config::{ConfigError, NodeConfig};
use gazegrammar::ros2::inputs::{camera_model, depth_roi};
use gazegrammar::ros2::pairing::{Paired, Pairing, Unpaired};
use gazegrammar::ros2::{Bridge, Output};
use gazegrammar::ros2msg::gazegrammar_msgs::{EngineEvent, GazeSample};
use gazegrammar::ros2msg::geometry_msgs::{Point, Pose, PoseStamped, Quaternion};
use gazegrammar::ros2msg::sensor_msgs::{CameraInfo, Image, RegionOfInterest};
use gazegrammar::ros2msg::std_msgs::Header;
use gazegrammar::session::NoRecorder;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn config_text() -> String {
    std::fs::read_to_string(root().join("config/ros2.yaml")).unwrap()
}

fn config() -> NodeConfig {
    NodeConfig::load(&root().join("config/ros2.yaml")).unwrap()
}

fn bridge() -> Bridge<NoRecorder> {
    let factory: RecorderFactory<NoRecorder> = Box::new(|_, _, _| Ok(NoRecorder));
    Bridge::new(config(), factory).unwrap()
}

fn events(out: &[Output]) -> Vec<EngineEvent> {
    out.iter()
        .filter_map(|o| match o {
            Output::Event(e) => Some(e.clone()),
            _ => None,
        })
        .collect()
}

fn camera_info() -> CameraInfo {
    CameraInfo {
        header: Header::at(0.0, "scene_camera"),
        width: 1280,
        height: 720,
        distortion_model: "plumb_bob".to_string(),
        d: vec![0.0; 5],
        k: [645.0, 0.0, 637.5, 0.0, 645.0, 359.5, 0.0, 0.0, 1.0],
        ..Default::default()
    }
}

fn depth(width: u32, height: u32) -> Image {
    Image {
        header: Header::at(0.0, "scene_camera"),
        width,
        height,
        encoding: "16UC1".to_string(),
        is_bigendian: 0,
        step: width * 2,
        data: (0..width * height)
            .flat_map(|_| 900u16.to_le_bytes())
            .collect(),
    }
}

#[test]
fn the_shipped_configuration_loads_and_is_loopback_only() {
    let c = config();
    assert_eq!(c.dds.networks, [std::net::IpAddr::from([127, 0, 0, 1])]);
    assert!(c.grammar.grammar.is_file());
}

#[test]
fn configuration_errors_name_file_line_and_column() {
    let text = config_text().replace("staleness_ms:", "staleness:");
    let err = NodeConfig::from_yaml(&text, Path::new("lab/ros2.yaml")).unwrap_err();
    let ConfigError::Yaml(e) = &err else {
        panic!("{err}")
    };
    assert_eq!(e.path, "lab/ros2.yaml");
    let line = text
        .lines()
        .position(|l| l.starts_with("staleness:"))
        .unwrap()
        + 1;
    assert_eq!((e.line, e.column), (line, 1), "{err}");

    let twice = config_text().replace(
        "glove_state: {name: /glove/state}",
        "glove_state: {name: /gaze}",
    );
    let err = NodeConfig::from_yaml(&twice, Path::new("c.yaml")).unwrap_err();
    assert!(err.to_string().contains("`/gaze` is also used"), "{err}");

    let none = config_text().replace("networks: [127.0.0.1]", "networks: []");
    let err = NodeConfig::from_yaml(&none, Path::new("c.yaml")).unwrap_err();
    assert!(err.to_string().contains("dds.networks"), "{err}");
}

fn write_grammar(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gg-ros2-bridge-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_reload_that_fails_the_check_is_refused_and_the_grammar_stays() {
    let mut b = bridge();
    let mut out = Vec::new();
    b.on_camera_info(camera_info(), &mut out);
    let before = b.machine().unwrap().name.clone();
    // Parses and compiles, but `idle` can never be left: verification errors.
    let bad = write_grammar(
        "stuck.grammar",
        "grammar stuck\nstate idle = grip open, holds nothing\n\
         state lost = grip closed, holds nothing\ninitial idle\n\
         on grasp_lost from lost to idle\n",
    );
    out.clear();
    b.on_reload(bad.to_str().unwrap(), &mut out);
    let e = events(&out);
    assert_eq!(e.len(), 1);
    assert_eq!(e[0].kind, "ReloadRefused");
    assert!(e[0].text.contains("fails the check"), "{}", e[0].text);
    assert!(e[0].text.contains("stuck.grammar"), "{}", e[0].text);
    assert_eq!(b.machine().unwrap().name, before);

    // A grammar whose property is violated: refused with the verifier's diagnostic, and the
    // session goes on with the verified machine it ran.
    out.clear();
    b.on_reload(root().join(POURS_A_FRUIT).to_str().unwrap(), &mut out);
    let e = events(&out);
    assert_eq!(e.len(), 1);
    assert_eq!(e[0].kind, "ReloadRefused");
    assert!(e[0].text.contains("error[E048]"), "{}", e[0].text);
    assert_eq!(b.session().unwrap().engine().machine().name, before);

    out.clear();
    b.on_reload(
        root().join("grammars/kitchen.grammar").to_str().unwrap(),
        &mut out,
    );
    let e = events(&out);
    assert_eq!(e[0].kind, "Reloaded", "{}", e[0].text);
    assert_ne!(b.machine().unwrap().name, before);
    assert!(b.session().is_some(), "the session runs the new grammar");
}

#[test]
fn stale_inputs_and_pause_hold_new_plans_and_say_so() {
    let mut b = bridge();
    let mut out = Vec::new();
    // The camera's info and depth image of stamp `t`.
    let frame = |b: &mut Bridge<NoRecorder>, t: f64, out: &mut Vec<Output>| {
        let mut info = camera_info();
        info.header.stamp = Header::at(t, "").stamp;
        let mut image = depth(1280, 720);
        image.header.stamp = info.header.stamp;
        b.on_camera_info(info, out);
        b.on_depth(image, out);
    };
    let pose = |t: f64| PoseStamped {
        header: Header::at(t, "world"),
        pose: Pose {
            position: Point {
                x: 1.0,
                y: 0.5,
                z: 1.2,
            },
            orientation: Quaternion {
                w: 1.0,
                ..Default::default()
            },
        },
    };
    let gaze = |t: f64| GazeSample {
        header: Header::at(t, "scene_camera"),
        time_s: t,
        x_px: 640.0,
        y_px: 360.0,
        confidence: 1.0,
    };
    frame(&mut b, 1.0, &mut out);
    b.on_head_pose(&pose(1.0), &mut out);
    out.clear();
    b.on_gaze(&gaze(1.0), &mut out);
    let e = events(&out);
    assert!(
        e.iter().any(|e| e.kind == "PlansHeld"
            && e.text == "no new plans: no detections yet, no glove state yet"),
        "{e:?}"
    );
    assert!(
        out.iter().any(|o| matches!(o, Output::GazePoint(_))),
        "gaze points go on while plans are held"
    );
    assert!(!out.iter().any(|o| matches!(o, Output::Observation(_))));
    // Said once, not at every sample.
    out.clear();
    b.on_head_pose(&pose(1.01), &mut out);
    frame(&mut b, 1.01, &mut out);
    b.on_gaze(&gaze(1.01), &mut out);
    assert!(!events(&out).iter().any(|e| e.kind == "PlansHeld"));
    // The head pose goes stale.
    frame(&mut b, 1.2, &mut out);
    out.clear();
    b.on_gaze(&gaze(1.2), &mut out);
    let e = events(&out);
    assert!(
        e.iter().any(|e| e.kind == "PlansHeld"
            && e.text.starts_with("no new plans: no head pose for 190 ms")),
        "{e:?}"
    );
    out.clear();
    b.on_pause(true, &mut out);
    assert_eq!(events(&out)[0].kind, "Paused");
}

#[test]
fn a_cropped_depth_image_is_placed_by_the_camera_info_roi() {
    let mut info = camera_info();
    info.roi = RegionOfInterest {
        x_offset: 600,
        y_offset: 300,
        width: 11,
        height: 7,
        do_rectify: false,
    };
    let roi = depth_roi(&depth(11, 7), &info).unwrap();
    assert_eq!(
        (roi.left, roi.top, roi.width, roi.height),
        (600, 300, 11, 7)
    );
    assert!(roi.data.iter().all(|&d| d == 900));
    assert!(
        depth_roi(&depth(12, 7), &info).is_err(),
        "size differs from roi"
    );
    info.roi.x_offset = 1275;
    assert!(
        depth_roi(&depth(11, 7), &info).is_err(),
        "outside the image"
    );
    let model = camera_model(&camera_info()).unwrap();
    assert_eq!(model.intrinsics().fx, 645.0);
    let mut unknown = camera_info();
    unknown.distortion_model = "fisheye_mystery".to_string();
    assert!(camera_model(&unknown).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn depth_and_camera_info_never_panic(
        width in 0u32..40, height in 0u32..40, step in 0u32..100,
        len in 0usize..4000, left in 0u32..2000, top in 0u32..2000,
        rw in 0u32..40, rh in 0u32..40, big in 0u8..2,
        encoding in prop::sample::select(vec!["16UC1", "mono16", "32FC1", ""]),
        k in prop::array::uniform9(-1e3f64..1e3),
        d in prop::collection::vec(prop::num::f64::ANY, 0..9),
        model in prop::sample::select(vec!["plumb_bob", "rational_polynomial", "equidistant", "", "x"]),
        cw in 0u32..2000, ch in 0u32..2000,
    ) {
        let image = Image {
            width, height, step, is_bigendian: big, encoding: encoding.to_string(),
            data: vec![7; len], ..Default::default()
        };
        let info = CameraInfo {
            width: cw, height: ch, k, d, distortion_model: model.to_string(),
            roi: RegionOfInterest { x_offset: left, y_offset: top, width: rw, height: rh, do_rectify: false },
            ..Default::default()
        };
        if let Ok(roi) = depth_roi(&image, &info) {
            prop_assert_eq!(roi.data.len(), (roi.width * roi.height) as usize);
            prop_assert!(roi.left + roi.width <= cw && roi.top + roi.height <= ch);
        }
        let _ = camera_model(&info);
    }

    #[test]
    fn the_configuration_parser_never_panics(cut in 0usize..4000, junk in "[ -~\n]{0,40}") {
        let text = config_text();
        let cut = cut.min(text.len());
        let cut = (0..=cut).rev().find(|&i| text.is_char_boundary(i)).unwrap_or(0);
        let mangled = format!("{}{junk}{}", &text[..cut], &text[cut..]);
        let _ = NodeConfig::from_yaml(&mangled, Path::new("config/ros2.yaml"));
    }
}

/// One input of the depth pairing.
#[derive(Clone, Debug)]
enum Arrival {
    Info(Box<CameraInfo>),
    Depth(Image),
    Gaze(GazeSample),
}

impl Arrival {
    fn stamp(&self) -> f64 {
        match self {
            Arrival::Info(m) => m.header.stamp.seconds(),
            Arrival::Depth(m) => m.header.stamp.seconds(),
            Arrival::Gaze(m) => m.header.stamp.seconds(),
        }
    }
    fn topic(&self) -> u8 {
        match self {
            Arrival::Info(_) => 0,
            Arrival::Depth(_) => 1,
            Arrival::Gaze(_) => 2,
        }
    }
}

/// Gaze samples at 60 Hz; depth images (2×2, placed at column `i` by their camera info and
/// filled with `i`, so a pair names its depth) at the steps `depth_at` keeps.
fn pairing_inputs(depth_at: &[bool]) -> Vec<Arrival> {
    let mut all = Vec::new();
    for (i, keep) in depth_at.iter().enumerate() {
        let t = 1.0 + i as f64 / 60.0;
        if *keep {
            let mut info = camera_info();
            info.header = Header::at(t, "scene_camera");
            info.roi = RegionOfInterest {
                x_offset: i as u32,
                y_offset: 0,
                width: 2,
                height: 2,
                do_rectify: false,
            };
            let mut image = depth(2, 2);
            image.header = info.header.clone();
            image.data = (0..4).flat_map(|_| (i as u16).to_le_bytes()).collect();
            all.push(Arrival::Info(Box::new(info)));
            all.push(Arrival::Depth(image));
        }
        all.push(Arrival::Gaze(GazeSample {
            header: Header::at(t, "scene_camera"),
            time_s: t,
            x_px: 640.0,
            y_px: 360.0,
            confidence: 1.0,
        }));
    }
    all
}

fn run_pairing(arrivals: &[Arrival], end_s: f64) -> Vec<Paired> {
    let mut pairing = Pairing::new(40.0, 100.0);
    let mut out = Vec::new();
    let flush = Arrival::Gaze(GazeSample {
        header: Header::at(end_s, "scene_camera"),
        ..Default::default()
    });
    for a in arrivals.iter().chain([&flush]) {
        match a.clone() {
            Arrival::Info(m) => pairing.camera_info(*m),
            Arrival::Depth(m) => pairing.depth(m),
            Arrival::Gaze(m) => pairing.gaze(m),
        }
        out.extend(pairing.ready());
    }
    out
}

#[test]
fn a_gaze_sample_takes_the_depth_of_its_stamp_or_the_nearest_before_within_the_tolerance() {
    // Depth at steps 0, 1 and 5: steps 2 and 3 (17 and 33 ms after step 1) take step 1's,
    // step 4 (50 ms, beyond the 40 ms tolerance) has none, step 5 its own.
    let inputs = pairing_inputs(&[true, true, false, false, false, true]);
    let paired = run_pairing(&inputs, 10.0);
    let column: Vec<Option<u32>> = paired[..6]
        .iter()
        .map(|p| p.depth.as_ref().ok().map(|d| d.left))
        .collect();
    assert_eq!(column, [Some(0), Some(1), Some(1), Some(1), None, Some(5)]);
    assert!(matches!(
        paired[4].depth,
        Err(Unpaired::NoDepth { tolerance_ms }) if tolerance_ms == 40.0
    ));
    // A gaze sample whose depth is late waits for it, within the wait: the first depth
    // image arrives after the first gaze sample and the second camera info.
    let mut late = inputs.clone();
    let depth = late
        .iter()
        .position(|a| matches!(a, Arrival::Depth(_)))
        .unwrap();
    let image = late.remove(depth);
    late.insert(depth + 2, image);
    assert!(matches!(late[1], Arrival::Gaze(_)));
    assert_eq!(run_pairing(&late, 10.0), paired);
    // Beyond the wait it goes without.
    let mut lost = inputs.clone();
    lost.remove(depth);
    assert!(run_pairing(&lost, 10.0)[0].depth.is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// However the topics interleave (each in stamp order, every message at most the wait
    /// late), the pairs are the same.
    #[test]
    fn pairs_depend_on_stamps_not_on_arrival_order(
        depth_at in prop::collection::vec(prop::bool::weighted(0.6), 1..40),
        delays in prop::collection::vec(0.0f64..0.0999, 120),
    ) {
        let inputs = pairing_inputs(&depth_at);
        let end_s = 2.0 + depth_at.len() as f64;
        let in_order = run_pairing(&inputs, end_s);
        // Arrive at stamp + delay; each topic keeps its own order.
        let mut keyed: Vec<(f64, usize)> = inputs
            .iter()
            .enumerate()
            .map(|(i, a)| (a.stamp() + delays[i % delays.len()], i))
            .collect();
        keyed.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut slots: Vec<Vec<usize>> = vec![Vec::new(); 3];
        for (slot, (_, i)) in keyed.iter().enumerate() {
            slots[inputs[*i].topic() as usize].push(slot);
        }
        let mut shuffled = vec![None; inputs.len()];
        for topic in 0..3u8 {
            let own = inputs.iter().filter(|a| a.topic() == topic);
            for (slot, a) in slots[topic as usize].iter().zip(own) {
                shuffled[*slot] = Some(a.clone());
            }
        }
        let shuffled: Vec<Arrival> = shuffled.into_iter().flatten().collect();
        prop_assert_eq!(run_pairing(&shuffled, end_s), in_order);
    }
}

#[test]
fn a_grammar_that_fails_the_check_is_refused_at_start() {
    let factory = || -> RecorderFactory<NoRecorder> { Box::new(|_, _, _| Ok(NoRecorder)) };
    let mut c = config();
    c.grammar.grammar = root().join(POURS_A_FRUIT);
    let Err(NodeError::Grammar(refused)) = Bridge::new(c, factory()) else {
        panic!("the node started a grammar that fails verification");
    };
    assert!(!refused.is_input());
    assert!(
        refused.diagnostics().iter().any(|d| d.code == "E048"),
        "{refused}"
    );
    let mut c = config();
    c.grammar.grammar = root().join("tests/syntax/bad-grip.grammar");
    let Err(NodeError::Grammar(unreadable)) = Bridge::new(c, factory()) else {
        panic!("the node started a grammar that does not parse");
    };
    assert!(unreadable.is_input());
}

#[test]
fn the_node_refuses_a_grammar_that_fails_the_check_as_check_does() {
    let absolute = |p: &str| root().join(p).display().to_string();
    let case = Case {
        grammar: absolute(POURS_A_FRUIT),
        objects: absolute("objects.yaml"),
        actions: absolute("actions"),
    };
    let text = config_text()
        .replace("../grammars/assist.grammar", &case.grammar)
        .replace("../objects.yaml", &case.objects)
        .replace("../actions", &case.actions);
    let config = write_grammar("refused-node.yaml", &text);
    // Refused before DDS starts; were it not, the node would wait for messages: stop it.
    let mut node = std::process::Command::new(env!("CARGO_BIN_EXE_gazegrammar"))
        .args(["ros2", "--config"])
        .arg(&config)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let started = Instant::now();
    while node.try_wait().unwrap().is_none() {
        if started.elapsed() > Duration::from_secs(60) {
            node.kill().unwrap();
            panic!("the node ran a grammar that fails verification");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let out = node.wait_with_output().unwrap();
    let refused = Run {
        stdout: String::from_utf8(out.stdout).unwrap(),
        stderr: String::from_utf8(out.stderr).unwrap(),
        status: out.status.code().unwrap(),
    };
    assert_eq!(refused.status, 1, "{}", refused.stderr);
    assert_refused_as_check(&case, &refused);
}

#[test]
fn a_detector_label_in_no_class_is_said_once() {
    use gazegrammar::perception::detections::{Detection, DetectionFrame};
    use gazegrammar::perception::scene::PixelBox;
    use gazegrammar::ros2msg::vision_msgs::Detection2DArray;
    let mut b = bridge();
    let mut out = Vec::new();
    b.on_camera_info(camera_info(), &mut out);
    let frame = |t: f64| {
        let box_ = PixelBox::new(100.0, 100.0, 200.0, 200.0).unwrap();
        let detection = |label: &str| Detection {
            bbox: box_,
            label: label.to_string(),
            confidence: 0.9,
        };
        Detection2DArray::from(&DetectionFrame {
            time_s: t,
            detections: vec![detection("cup"), detection("teapot")],
        })
    };
    out.clear();
    b.on_detections(&frame(1.0), &mut out);
    b.on_detections(&frame(1.1), &mut out);
    let said: Vec<String> = events(&out)
        .into_iter()
        .filter(|e| e.kind == "UnknownLabel")
        .map(|e| e.text)
        .collect();
    assert_eq!(said.len(), 1, "{said:?}");
    assert!(said[0].contains("`teapot`"), "{said:?}");
    let dropped = b.session().unwrap().dropped();
    assert_eq!(dropped.unknown_labels, 2);
}

/// The shipped node configuration protects the user as the simulated set-up does: the same
/// body model (head, neck, torso, face zone, strapped arm), safety planes and margins (to
/// the micrometre: the file writes decimals).
#[test]
fn the_shipped_node_config_models_the_users_body() {
    let node = config().engine.engine_config().safety;
    let sim = gazegrammar::engine::EngineConfig::default().safety;
    let rounded = |what: &dyn std::fmt::Debug| format!("{what:.6?}");
    let (Some(mut node_body), Some(sim_body)) = (node.body, sim.body) else {
        panic!("the node's config has no body model");
    };
    // A point prints at full precision: compared apart, to the micrometre.
    let (a, b) = (node_body.arm.shoulder, sim_body.arm.shoulder);
    let apart = (a.x() - b.x()).hypot(a.y() - b.y()).hypot(a.z() - b.z());
    assert!(apart < 1e-6, "shoulders {apart} m apart");
    node_body.arm.shoulder = sim_body.arm.shoulder;
    assert!(!node.planes.is_empty());
    assert_eq!(rounded(&node_body), rounded(&sim_body));
    assert_eq!(rounded(&node.planes), rounded(&sim.planes));
    assert_eq!(node.margins, sim.margins);
}
