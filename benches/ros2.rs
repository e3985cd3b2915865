//! Latency of the ROS 2 node from a gaze sample to its 3D gaze point, on loopback.
//! Run: `cargo bench --features ros2 --bench ros2` (about 10 s; `ROS2_BENCH_SAMPLES` sets
//! the count, default 2000).
//!
//! Two figures:
//! - round trip over DDS: a second participant in this process (pinned to 127.0.0.1 like
//!   the node) publishes the head pose, camera info and depth of a sample, then the gaze
//!   sample, and waits for the node's `PointStamped`; the time from publishing the gaze
//!   sample to receiving the point is two loopback DDS hops plus the node's work;
//! - the node's own work per gaze sample without DDS: `Bridge::on_gaze` on the same
//!   messages (3D gaze point, observation, engine, tick, events, markers, tf), the
//!   detections kept fresh so the observation reaches the engine.
//!
//! Wall-clock times; medians and 99th percentiles.

use std::time::{Duration, Instant};

use gazegrammar::ros2::bridge::RecorderFactory;
use gazegrammar::ros2::config::{GloveDriver, NodeConfig, Reliability};
use gazegrammar::ros2::node::{RosNode, qos, topic_name};
use gazegrammar::ros2::{Bridge, Output};
use gazegrammar::ros2msg::gazegrammar_msgs::GazeSample;
use gazegrammar::ros2msg::geometry_msgs::{Point, Pose, PoseStamped, Quaternion};
use gazegrammar::ros2msg::sensor_msgs::{CameraInfo, Image, RegionOfInterest};
use gazegrammar::ros2msg::std_msgs::Header;
use gazegrammar::ros2msg::vision_msgs::Detection2DArray;
use gazegrammar::ros2msg::{Message, geometry_msgs::PointStamped};
use gazegrammar::session::NoRecorder;
use ros2_client::dds::rustdds::DomainParticipantBuilder;
use ros2_client::{Context, MessageTypeName, Name, Node, NodeName, NodeOptions};

const GAZE_PX: (f64, f64) = (640.0, 360.0);
const ROI: u32 = 11;

fn config() -> NodeConfig {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("config/ros2.yaml");
    let mut config = NodeConfig::load(&path).expect("config/ros2.yaml");
    for (_, topic) in config.topics.all_mut() {
        topic.reliability = Reliability::Reliable;
        topic.depth = 100;
    }
    config.devices.glove = GloveDriver::Sim;
    config
}

fn no_recorder() -> RecorderFactory<NoRecorder> {
    Box::new(|_, _, _| Ok(NoRecorder))
}

/// The inputs of sample `i`: head pose, camera info (placing the depth region), depth, gaze.
fn inputs(i: u64) -> (PoseStamped, CameraInfo, Image, GazeSample) {
    let t = i as f64 / 60.0;
    let header = |frame: &str| Header::at(t, frame);
    // Stamped a little before the sample (stamps are whole nanoseconds).
    let pose = PoseStamped {
        header: Header::at(t - 0.001, "world"),
        pose: Pose {
            position: Point {
                x: 1.0,
                y: 0.5,
                z: 1.2,
            },
            orientation: Quaternion {
                x: 0.0,
                y: 0.0,
                z: 0.0,
                w: 1.0,
            },
        },
    };
    let (left, top) = (GAZE_PX.0 as u32 - ROI / 2, GAZE_PX.1 as u32 - ROI / 2);
    let info = CameraInfo {
        header: header("scene_camera"),
        width: 1280,
        height: 720,
        distortion_model: "plumb_bob".to_string(),
        d: vec![0.0; 5],
        k: [645.0, 0.0, 637.5, 0.0, 645.0, 359.5, 0.0, 0.0, 1.0],
        roi: RegionOfInterest {
            x_offset: left,
            y_offset: top,
            width: ROI,
            height: ROI,
            do_rectify: false,
        },
        ..Default::default()
    };
    let depth = Image {
        header: header("scene_camera"),
        width: ROI,
        height: ROI,
        encoding: "16UC1".to_string(),
        is_bigendian: 0,
        step: ROI * 2,
        data: (0..ROI * ROI).flat_map(|_| 1000u16.to_le_bytes()).collect(),
    };
    let gaze = GazeSample {
        header: header("scene_camera"),
        time_s: t,
        x_px: GAZE_PX.0,
        y_px: GAZE_PX.1,
        confidence: 1.0,
    };
    (pose, info, depth, gaze)
}

/// An empty detector frame just before sample `i` (keeps the detections fresh, so the
/// observation reaches the engine).
fn detections(i: u64) -> Detection2DArray {
    Detection2DArray {
        header: Header::at(i as f64 / 60.0 - 0.001, "scene_camera"),
        detections: Vec::new(),
    }
}

fn percentiles(mut v: Vec<Duration>) -> (Duration, Duration) {
    v.sort();
    (v[v.len() / 2], v[(v.len() * 99 / 100).min(v.len() - 1)])
}

fn in_process(samples: u64) -> (Duration, Duration) {
    let mut bridge = Bridge::new(config(), no_recorder()).expect("bridge");
    let mut out = Vec::new();
    let mut times = Vec::new();
    for i in 1..=samples {
        let (pose, info, depth, gaze) = inputs(i);
        bridge.on_camera_info(info, &mut out);
        bridge.on_depth(depth, &mut out);
        bridge.on_head_pose(&pose, &mut out);
        bridge.on_detections(&detections(i), &mut out);
        out.clear();
        let start = Instant::now();
        bridge.on_gaze(&gaze, &mut out);
        times.push(start.elapsed());
        assert!(out.iter().any(|o| matches!(o, Output::GazePoint(_))));
    }
    percentiles(times)
}

fn topic<M: Message>(node: &mut Node, name: &str) -> ros2_client::dds::rustdds::Topic {
    let config = config();
    let (_, topic) = config
        .topics
        .all()
        .into_iter()
        .find(|(_, t)| topic_name(&t.name, "/gazegrammar") == name)
        .expect("a configured topic");
    let mut parts = M::TYPE_NAME.split('/');
    let (package, _, ty) = (parts.next().unwrap(), parts.next(), parts.next().unwrap());
    node.create_topic(
        &Name::parse(name).unwrap(),
        MessageTypeName::new(package, ty),
        &qos(topic),
    )
    .unwrap()
}

fn over_dds(samples: u64) -> (Duration, Duration) {
    let node_thread = std::thread::spawn(|| {
        let config = config();
        let bridge = Bridge::new(config.clone(), no_recorder()).expect("bridge");
        let mut node = RosNode::new(&config, bridge).expect("node");
        let start = Instant::now();
        let mut last = Instant::now();
        while last.elapsed() < Duration::from_secs(3) && start.elapsed() < Duration::from_secs(600)
        {
            if node.spin_once(Duration::from_millis(20)).expect("spin") > 0 {
                last = Instant::now();
            }
        }
    });
    let participant = DomainParticipantBuilder::new(0)
        .with_only_networks([std::net::IpAddr::from([127, 0, 0, 1])])
        .build()
        .unwrap();
    let context = Context::from_domain_participant(participant).unwrap();
    let mut node = context
        .new_node(
            NodeName::new("/", "bench").unwrap(),
            NodeOptions::new()
                .enable_rosout(false)
                .start_parameter_services(false),
        )
        .unwrap();
    let t = topic::<PoseStamped>(&mut node, "/head/pose");
    let pose_pub = node.create_publisher::<PoseStamped>(&t, None).unwrap();
    let t = topic::<CameraInfo>(&mut node, "/camera/depth/camera_info");
    let info_pub = node.create_publisher::<CameraInfo>(&t, None).unwrap();
    let t = topic::<Image>(&mut node, "/camera/depth/image_rect_raw");
    let depth_pub = node.create_publisher::<Image>(&t, None).unwrap();
    let t = topic::<Detection2DArray>(&mut node, "/detections");
    let detections_pub = node.create_publisher::<Detection2DArray>(&t, None).unwrap();
    let t = topic::<GazeSample>(&mut node, "/gaze");
    let gaze_pub = node.create_publisher::<GazeSample>(&t, None).unwrap();
    let t = topic::<PointStamped>(&mut node, "/gazegrammar/gaze_point");
    let points = node.create_subscription::<PointStamped>(&t, None).unwrap();
    let mut times = Vec::new();
    let mut i = 0;
    let mut warm = 0;
    while times.len() < samples as usize {
        i += 1;
        let (pose, info, depth, gaze) = inputs(i);
        pose_pub.publish(pose).unwrap();
        info_pub.publish(info).unwrap();
        depth_pub.publish(depth).unwrap();
        detections_pub.publish(detections(i)).unwrap();
        std::thread::sleep(Duration::from_millis(1));
        let start = Instant::now();
        gaze_pub.publish(gaze.clone()).unwrap();
        let limit = Duration::from_millis(if warm < 20 { 200 } else { 1000 });
        let mut got = false;
        while start.elapsed() < limit {
            if let Ok(Some((p, _))) = points.take()
                && p.header.stamp == gaze.header.stamp
            {
                got = true;
                break;
            }
            std::hint::spin_loop();
        }
        let elapsed = start.elapsed();
        if !got {
            assert!(warm < 200, "the node does not answer");
            warm += 1;
            continue;
        }
        if warm < 20 {
            // Discovery and the first samples; not measured.
            warm += 1;
            continue;
        }
        times.push(elapsed);
    }
    drop(node);
    node_thread.join().unwrap();
    percentiles(times)
}

fn main() {
    if std::env::args().any(|a| a == "--list") {
        println!("ros2: bench");
        return;
    }
    let samples = std::env::var("ROS2_BENCH_SAMPLES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2000);
    let (median, p99) = in_process(samples);
    println!("node work per gaze sample (Bridge::on_gaze, no DDS): median {median:?}, p99 {p99:?}");
    let (median, p99) = over_dds(samples);
    println!(
        "gaze sample published -> 3D gaze point received over loopback DDS: median {median:?}, p99 {p99:?}"
    );
}
