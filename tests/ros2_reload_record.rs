//! A grammar reload in the node's recording: the node records the reload (the new grammar
//! as an attachment at its time), later messages carry the new machine's state names, and
//! the recording replays with every decision identical across the reload.
#![cfg(feature = "ros2")]

mod ros2_support;

use std::cell::RefCell;
use std::collections::BTreeSet;
use std::fs::File;
use std::io::{BufReader, BufWriter};
use std::path::Path;
use std::rc::Rc;

use gazegrammar::record::replay::replay;
use gazegrammar::record::writer::create_file;
use gazegrammar::record::{Item, McapRecorder, Provenance, RecordingReader, topics};
use gazegrammar::ros2::bridge::RecorderFactory;
use gazegrammar::ros2::{Bridge, NodeConfig, Output};
use gazegrammar::ros2msg::decode;
use gazegrammar::ros2msg::gazegrammar_msgs::RobotState;
use ros2_support::{record_pick_and_place, step_messages};

type Shared = Rc<RefCell<McapRecorder<BufWriter<File>>>>;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn a_reload_is_recorded_with_the_new_state_names_and_replays() {
    let text = std::fs::read_to_string(root().join("config/ros2.yaml"))
        .unwrap()
        .replace(
            "devices: {arm: sim, glove: topics}",
            "devices: {arm: sim, glove: sim}",
        );
    let config = NodeConfig::from_yaml(&text, &root().join("config/ros2.yaml")).unwrap();
    // The same grammar with its initial state renamed: the state ids stay, the names change.
    let assist = std::fs::read_to_string(root().join("grammars/assist.grammar")).unwrap();
    let renamed = assist.replace("idle", "resting");
    let dir = std::env::temp_dir().join(format!("gg-ros2-reload-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let renamed_path = dir.join("assist_renamed.grammar");
    std::fs::write(&renamed_path, &renamed).unwrap();

    let slot: Rc<RefCell<Option<Shared>>> = Rc::default();
    let files = config.grammar.clone();
    let into = slot.clone();
    let file = dir.join("node.mcap");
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
    let mut bridge = Bridge::new(config, factory).unwrap();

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
    let shared = slot.borrow_mut().take().expect("a recorder was made");
    shared.borrow_mut().finish().unwrap();
    drop(shared);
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
