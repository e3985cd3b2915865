//! What RViz and Foxglove show: a `MarkerArray` (the gaze point, the tool and the grammar
//! state as text) and the `/tf` tree (world → base, world → head, base → tool).

use crate::engine::Pose;
use crate::perception::frames::{Base, Isometry, Point3, World};
use crate::perception::head_pose::PoseSample;
use crate::ros2msg::convert::engine::pose;
use crate::ros2msg::convert::perception::point;
use crate::ros2msg::geometry_msgs::{
    Pose as PoseMsg, Quaternion, Transform, TransformStamped, Vector3,
};
use crate::ros2msg::std_msgs::{ColorRGBA, Header};
use crate::ros2msg::tf2_msgs::TFMessage;
use crate::ros2msg::visualization_msgs::{Marker, MarkerArray};

use super::config::FrameNames;

fn marker(time_s: f64, frame: &str, id: i32, kind: i32, at: PoseMsg, size_m: f64) -> Marker {
    Marker {
        header: Header::at(time_s, frame),
        ns: "gazegrammar".to_string(),
        id,
        kind,
        action: Marker::ADD,
        pose: at,
        scale: Vector3 {
            x: size_m,
            y: size_m,
            z: size_m,
        },
        ..Default::default()
    }
}

fn colour(r: f32, g: f32, b: f32) -> ColorRGBA {
    ColorRGBA { r, g, b, a: 1.0 }
}

/// The markers at `time_s`: the gaze point (deleted when there is none), the tool, and the
/// state's name above the tool.
pub fn markers(
    time_s: f64,
    frames: &FrameNames,
    gaze: Option<&Point3<Base>>,
    tool: &Pose,
    state: &str,
) -> MarkerArray {
    let base = frames.base.as_str();
    let gaze_marker = match gaze {
        Some(p) => Marker {
            color: colour(1.0, 0.2, 0.2),
            ..marker(
                time_s,
                base,
                0,
                Marker::SPHERE,
                PoseMsg {
                    position: point(p),
                    orientation: Quaternion {
                        w: 1.0,
                        ..Default::default()
                    },
                },
                0.03,
            )
        },
        None => Marker {
            action: Marker::DELETE,
            ..marker(time_s, base, 0, Marker::SPHERE, PoseMsg::default(), 0.03)
        },
    };
    let tool_pose = pose(tool);
    let mut label_pose = tool_pose;
    label_pose.position.z += 0.15;
    MarkerArray {
        markers: vec![
            gaze_marker,
            Marker {
                color: colour(0.2, 0.5, 1.0),
                ..marker(time_s, base, 1, Marker::CUBE, tool_pose, 0.05)
            },
            Marker {
                color: colour(1.0, 1.0, 1.0),
                text: state.to_string(),
                ..marker(time_s, base, 2, Marker::TEXT_VIEW_FACING, label_pose, 0.06)
            },
        ],
    }
}

fn transform(time_s: f64, parent: &str, child: &str, at: PoseMsg) -> TransformStamped {
    TransformStamped {
        header: Header::at(time_s, parent),
        child_frame_id: child.to_string(),
        transform: Transform {
            translation: Vector3 {
                x: at.position.x,
                y: at.position.y,
                z: at.position.z,
            },
            rotation: at.orientation,
        },
    }
}

/// The frame tree at `time_s`.
pub fn tf(
    time_s: f64,
    frames: &FrameNames,
    world_to_base: &Isometry<World, Base>,
    head: Option<&PoseSample>,
    tool: &Pose,
) -> TFMessage {
    let base_in_world = world_to_base.inverse();
    let base_pose = Pose {
        position: Point3::from_vector(base_in_world.translation()),
        rotation: base_in_world.rotation(),
    };
    let mut transforms = vec![
        transform(time_s, &frames.world, &frames.base, pose(&base_pose)),
        transform(time_s, &frames.base, "tool", pose(tool)),
    ];
    if let Some(h) = head {
        transforms.push(transform(
            h.time_s,
            &frames.world,
            &frames.head,
            PoseMsg {
                position: crate::ros2msg::geometry_msgs::Point {
                    x: h.position_m.x,
                    y: h.position_m.y,
                    z: h.position_m.z,
                },
                orientation: Quaternion {
                    x: h.orientation.i,
                    y: h.orientation.j,
                    z: h.orientation.k,
                    w: h.orientation.w,
                },
            },
        ));
    }
    TFMessage { transforms }
}
