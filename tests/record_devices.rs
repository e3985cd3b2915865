//! What the simulated devices put in a recording: glove readings at the glove's own 50 Hz, and
//! (as an option) whole depth images with their camera info that agree with the depth at the
//! gaze point and with the scene.
#![cfg(feature = "mcap")]

mod common;

use std::fs::File;
use std::io::BufReader;

use nalgebra::Vector3;

use common::recording::{
    demo, gazegrammar, record_demo_task, record_demo_with, record_depth_images,
};
use gazegrammar::record::info::info;
use gazegrammar::record::{Item, RecordingReader, topics};
use gazegrammar::ros2msg::decode;
use gazegrammar::ros2msg::gazegrammar_msgs as gg;
use gazegrammar::ros2msg::sensor_msgs::{CameraInfo, Image};
use gazegrammar::ros2msg::tf2_msgs::TFMessage;
use gazegrammar::sim::scene::Solid;

/// Every message of `topics` in file order: topic, payload.
fn messages(path: &std::path::Path, topics: &[&str]) -> Vec<(String, Vec<u8>)> {
    let mut reader = RecordingReader::new(BufReader::new(File::open(path).unwrap()));
    let mut found = Vec::new();
    while let Some(item) = reader.next_item() {
        if let Item::Message { channel, data, .. } = item.unwrap()
            && topics.contains(&&*channel.topic)
        {
            found.push((channel.topic.to_string(), data.to_vec()));
        }
    }
    found
}

fn depths(image: &Image) -> Vec<u16> {
    assert_eq!((image.encoding.as_str(), image.is_bigendian), ("16UC1", 0));
    assert_eq!(image.step, image.width * 2);
    image
        .data
        .chunks_exact(2)
        .map(|b| u16::from_le_bytes([b[0], b[1]]))
        .collect()
}

#[test]
fn the_glove_is_read_at_its_own_50_hz() {
    let summary = info(BufReader::new(File::open(demo()).unwrap()));
    let duration = summary.end_s - summary.start_s;
    let readings = messages(demo(), &[topics::GLOVE_READING]);
    let times: Vec<f64> = readings
        .iter()
        .map(|(_, data)| decode::<gg::GloveReading>(data).unwrap().time_s)
        .collect();
    // One reading per glove sample (k / 50 s), each classified once, while the session ticks
    // at 60 Hz.
    assert!(
        (times.len() as f64 - duration * 50.0).abs() <= 2.0,
        "{}",
        times.len()
    );
    let ticks = summary.channels[topics::ROBOT_STATE].messages as f64;
    assert!((ticks - duration * 60.0).abs() <= 2.0, "{ticks}");
    assert_eq!(
        summary.channels[topics::GRASP_STATE].messages,
        times.len() as u64
    );
    for pair in times.windows(2) {
        let k = pair[1] * 50.0;
        assert!((k - k.round()).abs() < 1e-6, "a reading at {} s", pair[1]);
        assert!((pair[1] - pair[0] - 0.02).abs() < 1e-9, "{pair:?}");
    }
}

#[test]
fn without_the_option_a_recording_has_no_depth_images() {
    let summary = info(BufReader::new(File::open(demo()).unwrap()));
    for topic in topics::ON_DEMAND {
        assert!(!summary.channels.contains_key(topic), "{topic}");
    }
    assert_eq!(
        summary.channels.len(),
        topics::ALL.len() - topics::ON_DEMAND.len()
    );
}

#[test]
fn depth_images_agree_with_the_gaze_depth_the_camera_info_and_the_table() {
    let run = record_depth_images(&format!("depth-{}", std::process::id()), 2, 10.0);
    let wanted = [
        topics::DEPTH_IMAGE,
        topics::DEPTH_CAMERA_INFO,
        topics::DEPTH,
        topics::TF_STATIC,
    ];
    let (mut image, mut info): (Option<Image>, Option<CameraInfo>) = (None, None);
    let (mut images, mut compared, mut centres) = (0, 0, 0);
    let mut static_frames = Vec::new();
    let mut first = None;
    for (topic, data) in messages(&run.path, &wanted) {
        match topic.as_str() {
            topics::DEPTH_IMAGE => {
                let i: Image = decode(&data).unwrap();
                assert_eq!((i.width, i.height), (640, 360));
                images += 1;
                if first.is_none() {
                    first = Some(i.clone());
                }
                image = Some(i);
            }
            topics::DEPTH_CAMERA_INFO => {
                let c: CameraInfo = decode(&data).unwrap();
                let (i, c_image) = (image.as_ref().unwrap(), &c);
                assert_eq!(c_image.header, i.header, "one camera info per image");
                assert_eq!((c.width, c.height), (i.width, i.height));
                assert_eq!(c.distortion_model, "plumb_bob");
                assert_eq!(c.d, vec![0.0; 5]);
                // The D435 stream's intrinsics, halved.
                assert_eq!(c.k, [322.5, 0.0, 318.75, 0.0, 322.5, 179.75, 0.0, 0.0, 1.0]);
                info = Some(c);
            }
            topics::DEPTH => {
                let roi: gg::DepthRoi = decode(&data).unwrap();
                let Some(i) = image
                    .as_ref()
                    .filter(|i| i.header.stamp == roi.header.stamp)
                else {
                    continue;
                };
                let (full, part) = (depths(i), depths(&roi.image));
                let w = roi.image.width;
                // Every pixel of the region on the image's grid has the image's depth.
                for (n, &d) in part.iter().enumerate() {
                    let (u, v) = (roi.x_offset + n as u32 % w, roi.y_offset + n as u32 / w);
                    if u % 2 == 0 && v % 2 == 0 {
                        let at = (v / 2 * i.width + u / 2) as usize;
                        assert_eq!(full[at], d, "pixel ({u}, {v}) at {:?}", i.header.stamp);
                        compared += 1;
                        if n == part.len() / 2 {
                            centres += 1;
                        }
                    }
                }
            }
            _ => static_frames.extend(
                decode::<TFMessage>(&data)
                    .unwrap()
                    .transforms
                    .into_iter()
                    .map(|t| t.child_frame_id),
            ),
        }
    }
    assert_eq!(images, 30, "10 Hz for 3 s");
    assert!(compared >= images && centres > 0, "{compared} {centres}");
    let first = first.unwrap();
    assert!(
        static_frames.contains(&first.header.frame_id),
        "{static_frames:?}"
    );
    assert!((first.header.stamp.seconds() - run.first_s).abs() < 1e-9);

    // The table's pixels have the table's distance: z-depth to the plane z = 0, in mm.
    let k = info.unwrap().k;
    let Solid::Cuboid { min, max } = run.scene.table.solid else {
        panic!("the table is a slab");
    };
    let (origin, rotation) = (run.pose.translation(), run.pose.rotation());
    let full = depths(&first);
    let mut table = 0;
    for v in (0..first.height).step_by(7) {
        for u in (0..first.width).step_by(7) {
            let ray = Vector3::new(
                (f64::from(u) - k[2]) / k[0],
                (f64::from(v) - k[5]) / k[4],
                1.0,
            );
            let dir = rotation * ray;
            let z = -origin.z / dir.z;
            let hit = origin + dir * z;
            let on_top =
                z > 0.0 && (min.x..=max.x).contains(&hit.x) && (min.y..=max.y).contains(&hit.y);
            let first_hit = run
                .scene
                .cast(&origin, &dir.normalize())
                .map(|(thing, _)| thing);
            if on_top && first_hit == Some(None) {
                let d = full[(v * first.width + u) as usize];
                assert_eq!(f64::from(d), (z * 1000.0).round(), "pixel ({u}, {v})");
                table += 1;
            }
        }
    }
    assert!(table > 500, "{table} table pixels");
}

#[test]
fn the_demo_records_depth_images_on_request() {
    let name = format!("demo-images-{}", std::process::id());
    let more = [
        "--depth-images",
        "--depth-image-decimation",
        "16",
        "--depth-image-rate",
        "2",
    ];
    let path = record_demo_with(&name, 1, "pp", &more);
    let summary = info(BufReader::new(File::open(&path).unwrap()));
    let ticks = summary.channels[topics::ROBOT_STATE].messages;
    for topic in topics::ON_DEMAND {
        let n = summary.channels[topic].messages;
        assert!(
            n.abs_diff(ticks / 30) <= 1,
            "{topic}: {n} for {ticks} ticks"
        );
    }
    assert_eq!(summary.channels.len(), topics::ALL.len());
    // The images change nothing else: the same session, message for message, and it replays.
    let without = record_demo_task(&format!("demo-no-images-{}", std::process::id()), 1, "pp");
    let others: Vec<&str> = topics::ALL
        .iter()
        .map(|c| c.0)
        .filter(|t| !topics::ON_DEMAND.contains(t))
        .collect();
    assert!(messages(&path, &others) == messages(&without, &others));
    let out = gazegrammar().arg("replay").arg(&path).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
}

#[test]
fn a_bad_depth_image_mode_is_refused_before_anything_is_recorded() {
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("bad-mode.mcap");
    let out = gazegrammar()
        .args([
            "demo",
            "--depth-images",
            "--depth-image-decimation",
            "3",
            "--record",
        ])
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("decimation 3"));
    assert!(!path.exists());
}
