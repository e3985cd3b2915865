//! `vision_msgs` (4.x, as in ROS 2 Humble): 2D detections.

use serde::{Deserialize, Serialize};

use super::geometry_msgs::PoseWithCovariance;
use super::message;
use super::std_msgs::Header;

/// A point on an image, pixels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Point2D {
    /// Column.
    pub x: f64,
    /// Row.
    pub y: f64,
}
message!(Point2D, "vision_msgs" / "Point2D");

/// A point and an angle on an image.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose2D {
    /// Where, pixels.
    pub position: Point2D,
    /// Rotation, radians.
    pub theta: f64,
}
message!(Pose2D, "vision_msgs" / "Pose2D", "vision_msgs" / "Point2D");

/// A box on an image: its centre and size, pixels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BoundingBox2D {
    /// The centre.
    pub center: Pose2D,
    /// Width.
    pub size_x: f64,
    /// Height.
    pub size_y: f64,
}
message!(
    BoundingBox2D,
    "vision_msgs" / "BoundingBox2D",
    "vision_msgs" / "Pose2D",
    "vision_msgs" / "Point2D"
);

/// A class and its score.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ObjectHypothesis {
    /// The detector's label.
    pub class_id: String,
    /// Its confidence.
    pub score: f64,
}
message!(ObjectHypothesis, "vision_msgs" / "ObjectHypothesis");

/// A class hypothesis with a pose.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ObjectHypothesisWithPose {
    /// The class.
    pub hypothesis: ObjectHypothesis,
    /// Where (unused by a 2D detector: identity, zero covariance).
    pub pose: PoseWithCovariance,
}
message!(
    ObjectHypothesisWithPose,
    "vision_msgs" / "ObjectHypothesisWithPose",
    "vision_msgs" / "ObjectHypothesis",
    "geometry_msgs" / "PoseWithCovariance",
    "geometry_msgs" / "Pose",
    "geometry_msgs" / "Point",
    "geometry_msgs" / "Quaternion"
);

/// One detected object.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Detection2D {
    /// Time and the camera frame.
    pub header: Header,
    /// Class hypotheses.
    pub results: Vec<ObjectHypothesisWithPose>,
    /// Where on the image.
    pub bbox: BoundingBox2D,
    /// A tracking id (empty when none).
    pub id: String,
}
message!(
    Detection2D,
    "vision_msgs" / "Detection2D",
    "std_msgs" / "Header",
    "builtin_interfaces" / "Time",
    "vision_msgs" / "ObjectHypothesisWithPose",
    "vision_msgs" / "ObjectHypothesis",
    "geometry_msgs" / "PoseWithCovariance",
    "geometry_msgs" / "Pose",
    "geometry_msgs" / "Point",
    "geometry_msgs" / "Quaternion",
    "vision_msgs" / "BoundingBox2D",
    "vision_msgs" / "Pose2D",
    "vision_msgs" / "Point2D"
);

/// All detections of one camera frame.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Detection2DArray {
    /// Time and the camera frame.
    pub header: Header,
    /// The detections.
    pub detections: Vec<Detection2D>,
}
message!(
    Detection2DArray,
    "vision_msgs" / "Detection2DArray",
    "std_msgs" / "Header",
    "builtin_interfaces" / "Time",
    "vision_msgs" / "Detection2D",
    "vision_msgs" / "ObjectHypothesisWithPose",
    "vision_msgs" / "ObjectHypothesis",
    "geometry_msgs" / "PoseWithCovariance",
    "geometry_msgs" / "Pose",
    "geometry_msgs" / "Point",
    "geometry_msgs" / "Quaternion",
    "vision_msgs" / "BoundingBox2D",
    "vision_msgs" / "Pose2D",
    "vision_msgs" / "Point2D"
);
