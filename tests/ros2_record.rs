//! The node's recording (the bridge without DDS): a grammar reload is recorded (the new
//! grammar as an attachment at its time), later messages carry the new machine's state names,
//! and the recording replays with every decision identical across the reload; with
//! `record_depth_images` every depth image received is recorded whole.
#![cfg(feature = "ros2")]

mod ros2_support;

use std::cell::RefCell;
use std::collections::BTreeSet;
use std::fs::File;
use std::io::{BufReader, BufWriter};
use std::path::{Path, PathBuf};
use std::rc::Rc;

use gazegrammar::record::replay::replay;
use gazegrammar::record::writer::create_file;
use gazegrammar::record::{Item, McapRecorder, Provenance, RecordingReader, topics};
use gazegrammar::ros2::bridge::RecorderFactory;
use gazegrammar::ros2::{Bridge, NodeConfig, Output};
use gazegrammar::ros2msg::decode;
use gazegrammar::ros2msg::gazegrammar_msgs::RobotState;
use gazegrammar::ros2msg::sensor_msgs::{CameraInfo, Image};
use ros2_support::{record_pick_and_place, step_messages};

type Shared = Rc<RefCell<McapRecorder<BufWriter<File>>>>;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A bridge recording to `<tmp>/<name>` through the CLI's recorder: the bridge, the slot
/// the recorder lands in when the session starts, and the file.
fn recording_bridge(
    config: NodeConfig,
    dir: &Path,
    name: &str,
) -> (Bridge<Shared>, Rc<RefCell<Option<Shared>>>, PathBuf) {
    let slot: Rc<RefCell<Option<Shared>>> = Rc::default();
    let files = config.grammar.clone();
    let into = slot.clone();
    let file = dir.join(name);
    let path = file.clone();
    let factory: RecorderFactory<Shared> = Box::new(move |machine, catalog, setup| {
        let provenance = Provenance::read(
            &files.grammar,
            &files.objects,
            &files.actions,
            Default::default(),
        )
        .map_err(|e| e.to_string())?;
        let recorder = create_file(&path, machine, &catalog.objects, setup, &provenance)
            .map_err(|e| e.to_string())?;
        let shared = Rc::new(RefCell::new(recorder));
        *into.borrow_mut() = Some(shared.clone());
        Ok(shared)
    });
    (Bridge::new(config, factory).unwrap(), slot, file)
}

/// Closes the recording of `slot` (after the bridge is gone).
fn finish(slot: &Rc<RefCell<Option<Shared>>>) {
    let shared = slot.borrow_mut().take().expect("a recorder was made");
    shared.borrow_mut().finish().unwrap();
}

/// The shipped configuration with the simulated glove.
fn sim_config() -> NodeConfig {
    let text = std::fs::read_to_string(root().join("config/ros2.yaml"))
        .unwrap()
        .replace(
            "devices: {arm: sim, glove: topics}",
            "devices: {arm: sim, glove: sim}",
        );
    NodeConfig::from_yaml(&text, &root().join("config/ros2.yaml")).unwrap()
}

fn scratch() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gg-ros2-record-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn a_reload_is_recorded_with_the_new_state_names_and_replays() {
    // The same grammar with its initial state renamed: the state ids stay, the names change.
    let assist = std::fs::read_to_string(root().join("grammars/assist.grammar")).unwrap();
    let renamed = assist.replace("idle", "resting");
    let dir = scratch();
    let renamed_path = dir.join("assist_renamed.grammar");
    std::fs::write(&renamed_path, &renamed).unwrap();

    let (mut bridge, slot, file) = recording_bridge(sim_config(), &dir, "reload.mcap");

    let recorded = record_pick_and_place();
    let stream = &recorded.stream;
    let mut out = Vec::new();
    let mut reload_s = None;
    let mut reloaded = Vec::new();
    let mut last_s = f64::NEG_INFINITY;
    for step in stream["steps"].as_array().unwrap() {
        let t_s = step["t"].as_f64().unwrap();
        if reload_s.is_none() && step["phase"] != 0 {
            bridge.on_reload(renamed_path.to_str().unwrap(), &mut out);
            // At the newest stamp seen.
            reload_s = Some(last_s);
            reloaded.extend(out.iter().filter_map(|o| match o {
                Output::Event(e) => Some(e.kind.clone()),
                _ => None,
            }));
        }
        let m = step_messages(&stream["camera"], step, t_s);
        bridge.on_camera_info(m.camera_info, &mut out);
        bridge.on_depth(m.depth, &mut out);
        bridge.on_head_pose(&m.head_pose, &mut out);
        if let Some(d) = &m.detections {
            bridge.on_detections(d, &mut out);
        }
        bridge.on_gaze(&m.gaze, &mut out);
        out.clear();
        last_s = t_s;
    }
    assert_eq!(reloaded, ["Reloaded"], "the reload was refused");
    let reload_s = reload_s.unwrap();
    drop(bridge);
    finish(&slot);
    let open = || BufReader::new(File::open(&file).unwrap());

    // The state names of `/robot/state` before and after the reload.
    let (mut before, mut after) = (BTreeSet::new(), BTreeSet::new());
    let mut reader = RecordingReader::new(open());
    while let Some(item) = reader.next_item() {
        if let Item::Message { channel, data, .. } = item.unwrap()
            && *channel.topic == *topics::ROBOT_STATE
        {
            let m: RobotState = decode(data).unwrap();
            if m.time_s <= reload_s {
                before.insert(m.machine_state);
            } else {
                after.insert(m.machine_state);
            }
        }
    }
    assert!(before.contains("idle"), "{before:?}");
    assert!(after.contains("resting"), "{after:?}");
    assert!(
        !after.contains("idle"),
        "old names after the reload: {after:?}"
    );

    let report = replay(open(), None).unwrap();
    assert!(report.damage.is_none(), "{:?}", report.damage);
    assert!(report.divergence.is_none(), "{:?}", report.divergence);
    assert_eq!(report.reloads.len(), 1, "{:?}", report.reloads);
    assert!(report.matched > 10, "{} events matched", report.matched);
}

#[test]
fn every_depth_image_received_is_recorded_whole() {
    let (mut bridge, slot, file) = recording_bridge(sim_config(), &scratch(), "images.mcap");
    bridge.record_depth_images(true);
    let recorded = record_pick_and_place();
    let stream = &recorded.stream;
    let steps = &stream["steps"].as_array().unwrap()[..120];
    let mut sent = Vec::new();
    let mut out = Vec::new();
    for step in steps {
        let t_s = step["t"].as_f64().unwrap();
        let m = step_messages(&stream["camera"], step, t_s);
        bridge.on_camera_info(m.camera_info.clone(), &mut out);
        sent.push((m.depth.clone(), m.camera_info));
        bridge.on_depth(m.depth, &mut out);
        bridge.on_head_pose(&m.head_pose, &mut out);
        bridge.on_gaze(&m.gaze, &mut out);
        out.clear();
    }
    drop(bridge);
    finish(&slot);
    let (mut images, mut infos) = (Vec::new(), Vec::new());
    let mut reader = RecordingReader::new(BufReader::new(File::open(&file).unwrap()));
    while let Some(item) = reader.next_item() {
        if let Item::Message { channel, data, .. } = item.unwrap() {
            match &*channel.topic {
                topics::DEPTH_IMAGE => images.push(decode::<Image>(data).unwrap()),
                topics::DEPTH_CAMERA_INFO => infos.push(decode::<CameraInfo>(data).unwrap()),
                _ => {}
            }
        }
    }
    assert_eq!(images.len(), sent.len());
    assert_eq!(infos.len(), images.len());
    for ((image, info), (depth, camera)) in images.iter().zip(&infos).zip(&sent) {
        assert_eq!(image.header.stamp, depth.header.stamp);
        assert_eq!((image.width, image.height), (depth.width, depth.height));
        assert_eq!(image.encoding, "16UC1");
        assert_eq!(image.data, depth.data, "the image as received");
        assert_eq!(info.k, camera.k);
    }
}
