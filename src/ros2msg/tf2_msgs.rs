//! `tf2_msgs`: the frame tree.

use serde::{Deserialize, Serialize};

use super::geometry_msgs::TransformStamped;
use super::message;

/// Transforms between frames (the `/tf` and `/tf_static` topics).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TFMessage {
    /// The transforms.
    pub transforms: Vec<TransformStamped>,
}
message!(
    TFMessage,
    "tf2_msgs" / "TFMessage",
    "geometry_msgs" / "TransformStamped",
    "std_msgs" / "Header",
    "builtin_interfaces" / "Time",
    "geometry_msgs" / "Transform",
    "geometry_msgs" / "Vector3",
    "geometry_msgs" / "Quaternion"
);
