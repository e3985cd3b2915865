//! Shared by the ROS 2 node tests: a noise-free pick-and-place in the simulated world, every
//! step's inputs recorded in the stream format of `tests/peers/ros2_peer.py`.
#![allow(dead_code)]

use std::path::Path;

use serde_json::{Value, json};

use gazegrammar::engine::{Event, Glove, GloveStatus};
use gazegrammar::perception::frames::{Base, Point3};
use gazegrammar::sim::scene::{self, box_centre};
use gazegrammar::sim::setup::load_assist;
use gazegrammar::sim::task::{Part, part_point};
use gazegrammar::sim::{Noise, SimConfig, World, rig};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A recorded session, and what the in-process session made of it.
pub struct Recorded {
    /// `{camera, topics, steps}` as `tests/peers/ros2_peer.py` reads it; each step has its
    /// `phase` (0 rest, 1 look at the cup until a grasp is chosen, 2 until it ends, 3 look at
    /// the free box until a drop is chosen, 4 until it ends, 5 rest).
    pub stream: Value,
    /// The in-process 3D gaze points, with their stamps.
    pub gaze_points: Vec<(f64, [f64; 3])>,
    /// The in-process engine events.
    pub events: Vec<Event>,
    /// The world at the end.
    pub world: World,
}

/// A noise-free pick and place in the simulated world, each step's inputs recorded.
pub fn record_pick_and_place() -> Recorded {
    let verified = load_assist(root()).unwrap();
    let config = SimConfig::new(3, 0, Noise::off());
    let mut world = World::new(verified, &["cup", "bowl"], &config).unwrap();
    let camera = rig::camera();
    let mut steps = Vec::new();
    let mut gaze_points = Vec::new();
    let mut glove_s = None;
    let mut phases = 0u64;
    let ppx = camera.intrinsics().ppx;
    let mut run = |world: &mut World,
                   max_s: f64,
                   aim: &dyn Fn(&World) -> Point3<Base>,
                   until: &dyn Fn(&World, &[Event]) -> bool| {
        let end = world.now_s() + max_s;
        let first = world.events.len();
        let phase = phases;
        phases += 1;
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
                "phase": phase,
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

/// One step of a stream as the node's input messages, stamped `t_s`.
#[cfg(feature = "ros2")]
pub struct StepMessages {
    /// The depth camera's info (its `roi` places the depth image).
    pub camera_info: gazegrammar::ros2msg::sensor_msgs::CameraInfo,
    /// The depth region.
    pub depth: gazegrammar::ros2msg::sensor_msgs::Image,
    /// The head pose.
    pub head_pose: gazegrammar::ros2msg::geometry_msgs::PoseStamped,
    /// The detector frame, at the detector's rate.
    pub detections: Option<gazegrammar::ros2msg::vision_msgs::Detection2DArray>,
    /// The gaze sample.
    pub gaze: gazegrammar::ros2msg::gazegrammar_msgs::GazeSample,
}

/// The messages of `step` of a stream with camera `camera`, stamped `t_s` (as the peer
/// publishes them).
#[cfg(feature = "ros2")]
pub fn step_messages(camera: &Value, step: &Value, t_s: f64) -> StepMessages {
    use gazegrammar::ros2msg::gazegrammar_msgs::GazeSample;
    use gazegrammar::ros2msg::geometry_msgs::{Point, Pose, PoseStamped, Quaternion};
    use gazegrammar::ros2msg::sensor_msgs::{CameraInfo, Image, RegionOfInterest};
    use gazegrammar::ros2msg::std_msgs::Header;
    use gazegrammar::ros2msg::vision_msgs::{
        BoundingBox2D, Detection2D, Detection2DArray, ObjectHypothesis, ObjectHypothesisWithPose,
        Point2D, Pose2D,
    };
    let f = |v: &Value| v.as_f64().unwrap();
    let u = |v: &Value| v.as_u64().unwrap() as u32;
    let roi = &step["roi"];
    let (width, height) = (u(&roi["width"]), u(&roi["height"]));
    let camera_info = CameraInfo {
        header: Header::at(t_s, "scene_camera"),
        width: u(&camera["width"]),
        height: u(&camera["height"]),
        distortion_model: "plumb_bob".to_string(),
        d: vec![0.0; 5],
        k: [
            f(&camera["fx"]),
            0.0,
            f(&camera["ppx"]),
            0.0,
            f(&camera["fy"]),
            f(&camera["ppy"]),
            0.0,
            0.0,
            1.0,
        ],
        roi: RegionOfInterest {
            x_offset: u(&roi["left"]),
            y_offset: u(&roi["top"]),
            width,
            height,
            do_rectify: false,
        },
        ..Default::default()
    };
    let depth = Image {
        header: Header::at(t_s, "scene_camera"),
        width,
        height,
        encoding: "16UC1".to_string(),
        is_bigendian: 0,
        step: width * 2,
        data: roi["data"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|d| (d.as_u64().unwrap() as u16).to_le_bytes())
            .collect(),
    };
    let p = &step["pose"]["position"];
    let q = &step["pose"]["xyzw"];
    let head_pose = PoseStamped {
        header: Header::at(t_s, "world"),
        pose: Pose {
            position: Point {
                x: f(&p[0]),
                y: f(&p[1]),
                z: f(&p[2]),
            },
            orientation: Quaternion {
                x: f(&q[0]),
                y: f(&q[1]),
                z: f(&q[2]),
                w: f(&q[3]),
            },
        },
    };
    let detections = step.get("detections").map(|frame| {
        let header = Header::at(t_s, "scene_camera");
        let detections = frame
            .as_array()
            .unwrap()
            .iter()
            .map(|d| Detection2D {
                header: header.clone(),
                results: vec![ObjectHypothesisWithPose {
                    hypothesis: ObjectHypothesis {
                        class_id: d["label"].as_str().unwrap().to_string(),
                        score: f(&d["score"]),
                    },
                    ..Default::default()
                }],
                bbox: BoundingBox2D {
                    center: Pose2D {
                        position: Point2D {
                            x: (f(&d["x_min"]) + f(&d["x_max"])) / 2.0,
                            y: (f(&d["y_min"]) + f(&d["y_max"])) / 2.0,
                        },
                        theta: 0.0,
                    },
                    size_x: f(&d["x_max"]) - f(&d["x_min"]),
                    size_y: f(&d["y_max"]) - f(&d["y_min"]),
                },
                id: String::new(),
            })
            .collect();
        Detection2DArray { header, detections }
    });
    let g = &step["gaze"];
    let gaze = GazeSample {
        header: Header::at(t_s, "scene_camera"),
        time_s: t_s,
        x_px: f(&g[0]),
        y_px: f(&g[1]),
        confidence: f(&g[2]),
    };
    StepMessages {
        camera_info,
        depth,
        head_pose,
        detections,
        gaze,
    }
}
