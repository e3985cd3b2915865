//! What a viewer draws (Foxglove, RViz): the frame tree and markers for the objects seen, the
//! gaze ray and point, and the tool — all built from what the session saw, never from a
//! simulator's ground truth.

use std::collections::BTreeMap;

use nalgebra::Isometry3;

use crate::engine::Pose;
use crate::perception::frames::{Base, Point3};
use crate::perception::gaze3d::GazeRig;
use crate::ros2msg::builtin_interfaces::Duration;
use crate::ros2msg::convert::engine::pose;
use crate::ros2msg::convert::frames;
use crate::ros2msg::convert::perception::point;
use crate::ros2msg::geometry_msgs::{
    Point, Pose as PoseMsg, Quaternion, Transform, TransformStamped, Vector3,
};
use crate::ros2msg::std_msgs::{ColorRGBA, Header};
use crate::ros2msg::tf2_msgs::TFMessage;
use crate::ros2msg::visualization_msgs::{Marker, MarkerArray};

/// A transform stamped at `time_s` from `parent` to `child` (the child's pose in the parent).
pub fn transform(time_s: f64, parent: &str, child: &str, iso: &Isometry3<f64>) -> TransformStamped {
    let t = iso.translation.vector;
    let q = iso.rotation;
    TransformStamped {
        header: Header::at(time_s, parent),
        child_frame_id: child.to_string(),
        transform: Transform {
            translation: Vector3 {
                x: t.x,
                y: t.y,
                z: t.z,
            },
            rotation: Quaternion {
                x: q.i,
                y: q.j,
                z: q.k,
                w: q.w,
            },
        },
    }
}

/// The fixed frames: `world` → `base` and `head` → `scene_camera`.
pub fn static_frames(rig: &GazeRig) -> TFMessage {
    TFMessage {
        transforms: vec![
            transform(
                0.0,
                frames::WORLD,
                frames::BASE,
                &rig.world_to_base.inverse().iso,
            ),
            transform(
                0.0,
                frames::HEAD,
                frames::SCENE_CAMERA,
                &rig.camera_to_head.iso,
            ),
        ],
    }
}

/// The markers of the scene as the session last saw it.
#[derive(Clone, Debug)]
pub struct SceneMarkers {
    rig: GazeRig,
    /// Objects by track: class name, where and when they were last gazed at.
    objects: BTreeMap<u64, (String, Point, f64)>,
    gaze: Option<Point>,
    /// The latest head pose in the world and its time.
    head: Option<(f64, Isometry3<f64>)>,
}

/// An object not gazed at for this long leaves the scene, seconds.
pub const OBJECT_MEMORY_S: f64 = 5.0;

const OBJECTS: &str = "objects";
const LABELS: &str = "labels";
const GAZE: &str = "gaze";
const TOOL: &str = "tool";

fn color(r: f32, g: f32, b: f32, a: f32) -> ColorRGBA {
    ColorRGBA { r, g, b, a }
}

impl SceneMarkers {
    /// Nothing seen yet.
    pub fn new(rig: GazeRig) -> Self {
        SceneMarkers {
            rig,
            objects: BTreeMap::new(),
            gaze: None,
            head: None,
        }
    }

    /// An object gazed at, at `target` (base frame), at `time_s`.
    pub fn object(&mut self, track_id: u64, class: &str, target: &Point3<Base>, time_s: f64) {
        self.objects
            .insert(track_id, (class.to_string(), point(target), time_s));
    }

    /// The latest 3D gaze point (`None` when the sample had none).
    pub fn gaze(&mut self, p: Option<&Point3<Base>>) {
        self.gaze = p.map(point);
    }

    /// The latest head pose in the world, at `time_s`.
    pub fn head(&mut self, time_s: f64, head_to_world: Isometry3<f64>) {
        self.head = Some((time_s, head_to_world));
    }

    /// The latest head pose and its time.
    pub fn head_pose(&self) -> Option<(f64, Isometry3<f64>)> {
        self.head
    }

    /// Every marker at `time_s`, the tool at `tool`; objects not gazed at for
    /// [`OBJECT_MEMORY_S`] are deleted.
    pub fn markers(&mut self, time_s: f64, tool: &Pose) -> MarkerArray {
        let header = Header::at(time_s, frames::BASE);
        let marker = |ns: &str, id: i32, kind: i32| Marker {
            header: header.clone(),
            ns: ns.to_string(),
            id,
            kind,
            action: Marker::ADD,
            lifetime: Duration::default(),
            ..Marker::default()
        };
        let mut markers = vec![];
        let id_of = |track: u64| i32::try_from(track).unwrap_or(i32::MAX);
        let expired: Vec<u64> = self
            .objects
            .iter()
            .filter(|(_, (_, _, seen_s))| time_s - seen_s > OBJECT_MEMORY_S)
            .map(|(&track, _)| track)
            .collect();
        for track in expired {
            self.objects.remove(&track);
            for ns in [OBJECTS, LABELS] {
                markers.push(Marker {
                    action: Marker::DELETE,
                    ..marker(ns, id_of(track), Marker::CYLINDER)
                });
            }
        }
        for (&track, (class, at, _)) in &self.objects {
            let id = id_of(track);
            markers.push(Marker {
                pose: PoseMsg {
                    position: *at,
                    orientation: Quaternion::default(),
                },
                scale: Vector3 {
                    x: 0.08,
                    y: 0.08,
                    z: 0.1,
                },
                color: color(0.2, 0.6, 1.0, 0.6),
                ..marker(OBJECTS, id, Marker::CYLINDER)
            });
            markers.push(Marker {
                pose: PoseMsg {
                    position: Point {
                        z: at.z + 0.1,
                        ..*at
                    },
                    orientation: Quaternion::default(),
                },
                scale: Vector3 {
                    x: 0.0,
                    y: 0.0,
                    z: 0.04,
                },
                color: color(1.0, 1.0, 1.0, 1.0),
                text: format!("{class} #{track}"),
                ..marker(LABELS, id, Marker::TEXT_VIEW_FACING)
            });
        }
        match (&self.gaze, &self.head) {
            (Some(at), Some((_, head))) => {
                let camera = self.rig.world_to_base.iso * head * self.rig.camera_to_head.iso;
                let eye = camera.translation.vector;
                markers.push(Marker {
                    pose: PoseMsg::default(),
                    scale: Vector3 {
                        x: 0.005,
                        ..Vector3::default()
                    },
                    color: color(1.0, 0.8, 0.0, 0.8),
                    points: vec![
                        Point {
                            x: eye.x,
                            y: eye.y,
                            z: eye.z,
                        },
                        *at,
                    ],
                    ..marker(GAZE, 0, Marker::LINE_STRIP)
                });
                markers.push(Marker {
                    pose: PoseMsg {
                        position: *at,
                        orientation: Quaternion::default(),
                    },
                    scale: Vector3 {
                        x: 0.02,
                        y: 0.02,
                        z: 0.02,
                    },
                    color: color(1.0, 0.2, 0.2, 1.0),
                    ..marker(GAZE, 1, Marker::SPHERE)
                });
            }
            _ => markers.push(Marker {
                action: Marker::DELETEALL,
                ..marker(GAZE, 0, Marker::SPHERE)
            }),
        }
        markers.push(Marker {
            pose: pose(tool),
            scale: Vector3 {
                x: 0.12,
                y: 0.02,
                z: 0.02,
            },
            color: color(0.3, 1.0, 0.3, 1.0),
            ..marker(TOOL, 0, Marker::ARROW)
        });
        MarkerArray { markers }
    }
}
