//! `geometry_msgs`: points, rotations, poses and transforms (metres).

use serde::{Deserialize, Serialize};

use super::message;
use super::std_msgs::Header;

/// A position, metres.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}
message!(Point, "geometry_msgs" / "Point");

/// A rotation as a unit quaternion (x, y, z, w).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}
message!(Quaternion, "geometry_msgs" / "Quaternion");

impl Default for Quaternion {
    /// The identity.
    fn default() -> Self {
        Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        }
    }
}

/// A position and an orientation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Where.
    pub position: Point,
    /// Which way.
    pub orientation: Quaternion,
}
message!(
    Pose,
    "geometry_msgs" / "Pose",
    "geometry_msgs" / "Point",
    "geometry_msgs" / "Quaternion"
);

/// A pose with its frame and time.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PoseStamped {
    /// Time and frame.
    pub header: Header,
    /// The pose.
    pub pose: Pose,
}
message!(
    PoseStamped,
    "geometry_msgs" / "PoseStamped",
    "std_msgs" / "Header",
    "builtin_interfaces" / "Time",
    "geometry_msgs" / "Pose",
    "geometry_msgs" / "Point",
    "geometry_msgs" / "Quaternion"
);

/// A point with its frame and time.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PointStamped {
    /// Time and frame.
    pub header: Header,
    /// The point.
    pub point: Point,
}
message!(
    PointStamped,
    "geometry_msgs" / "PointStamped",
    "std_msgs" / "Header",
    "builtin_interfaces" / "Time",
    "geometry_msgs" / "Point"
);

/// A direction or displacement.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Vector3 {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}
message!(Vector3, "geometry_msgs" / "Vector3");

/// A rigid transform: translation, then rotation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Transform {
    /// Translation, metres.
    pub translation: Vector3,
    /// Rotation.
    pub rotation: Quaternion,
}
message!(
    Transform,
    "geometry_msgs" / "Transform",
    "geometry_msgs" / "Vector3",
    "geometry_msgs" / "Quaternion"
);

/// The transform from the header's frame to a child frame (the child's pose in the parent).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TransformStamped {
    /// Time and parent frame.
    pub header: Header,
    /// The child frame.
    pub child_frame_id: String,
    /// The child's pose in the parent frame.
    pub transform: Transform,
}
message!(
    TransformStamped,
    "geometry_msgs" / "TransformStamped",
    "std_msgs" / "Header",
    "builtin_interfaces" / "Time",
    "geometry_msgs" / "Transform",
    "geometry_msgs" / "Vector3",
    "geometry_msgs" / "Quaternion"
);

/// A pose with its 6×6 covariance (row-major; x, y, z, rotations about x, y, z).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PoseWithCovariance {
    /// The pose.
    pub pose: Pose,
    /// Covariance, row-major.
    #[serde(with = "super::cdr::fixed_array")]
    pub covariance: [f64; 36],
}
message!(
    PoseWithCovariance,
    "geometry_msgs" / "PoseWithCovariance",
    "geometry_msgs" / "Pose",
    "geometry_msgs" / "Point",
    "geometry_msgs" / "Quaternion"
);

impl Default for PoseWithCovariance {
    fn default() -> Self {
        PoseWithCovariance {
            pose: Pose::default(),
            covariance: [0.0; 36],
        }
    }
}
