//! `visualization_msgs` (ROS 2 Humble): markers for viewers such as Foxglove and RViz.

use serde::{Deserialize, Serialize};

use super::builtin_interfaces::Duration;
use super::geometry_msgs::{Point, Pose, Vector3};
use super::message;
use super::sensor_msgs::CompressedImage;
use super::std_msgs::{ColorRGBA, Header};

/// A shape to draw.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Marker {
    /// Time and frame.
    pub header: Header,
    /// Namespace (with `id`, the marker's identity).
    pub ns: String,
    /// Identity within the namespace.
    pub id: i32,
    /// [`Marker::ARROW`], [`Marker::SPHERE`], ...
    #[serde(rename = "type")]
    pub kind: i32,
    /// [`Marker::ADD`], [`Marker::DELETE`], [`Marker::DELETEALL`].
    pub action: i32,
    /// Where, in the header's frame.
    pub pose: Pose,
    /// Size, metres.
    pub scale: Vector3,
    /// Colour.
    pub color: ColorRGBA,
    /// How long it stays (0 = until replaced).
    pub lifetime: Duration,
    /// Whether it moves with its frame.
    pub frame_locked: bool,
    /// Points of lines and point lists.
    pub points: Vec<Point>,
    /// Per-point colours.
    pub colors: Vec<ColorRGBA>,
    /// Texture resource name.
    pub texture_resource: String,
    /// Texture image.
    pub texture: CompressedImage,
    /// Texture coordinates.
    pub uv_coordinates: Vec<UVCoordinate>,
    /// Text of a text marker.
    pub text: String,
    /// Mesh resource name.
    pub mesh_resource: String,
    /// Embedded mesh.
    pub mesh_file: MeshFile,
    /// Whether the mesh's own materials are used.
    pub mesh_use_embedded_materials: bool,
}
message!(
    Marker,
    "visualization_msgs" / "Marker",
    "std_msgs" / "Header",
    "builtin_interfaces" / "Time",
    "geometry_msgs" / "Pose",
    "geometry_msgs" / "Point",
    "geometry_msgs" / "Quaternion",
    "geometry_msgs" / "Vector3",
    "std_msgs" / "ColorRGBA",
    "builtin_interfaces" / "Duration",
    "sensor_msgs" / "CompressedImage",
    "visualization_msgs" / "UVCoordinate",
    "visualization_msgs" / "MeshFile"
);

impl Marker {
    /// An arrow.
    pub const ARROW: i32 = 0;
    /// A box.
    pub const CUBE: i32 = 1;
    /// A ball.
    pub const SPHERE: i32 = 2;
    /// A cylinder.
    pub const CYLINDER: i32 = 3;
    /// A polyline through `points`.
    pub const LINE_STRIP: i32 = 4;
    /// Text facing the viewer.
    pub const TEXT_VIEW_FACING: i32 = 9;
    /// Add or replace.
    pub const ADD: i32 = 0;
    /// Remove this marker.
    pub const DELETE: i32 = 2;
    /// Remove every marker of the namespace.
    pub const DELETEALL: i32 = 3;
}

/// Texture coordinates.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct UVCoordinate {
    /// u.
    pub u: f32,
    /// v.
    pub v: f32,
}
message!(UVCoordinate, "visualization_msgs" / "UVCoordinate");

/// An embedded mesh file.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MeshFile {
    /// Its name.
    pub filename: String,
    /// Its bytes.
    pub data: Vec<u8>,
}
message!(MeshFile, "visualization_msgs" / "MeshFile");

/// Several markers at once.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MarkerArray {
    /// The markers.
    pub markers: Vec<Marker>,
}
message!(
    MarkerArray,
    "visualization_msgs" / "MarkerArray",
    "visualization_msgs" / "Marker",
    "std_msgs" / "Header",
    "builtin_interfaces" / "Time",
    "geometry_msgs" / "Pose",
    "geometry_msgs" / "Point",
    "geometry_msgs" / "Quaternion",
    "geometry_msgs" / "Vector3",
    "std_msgs" / "ColorRGBA",
    "builtin_interfaces" / "Duration",
    "sensor_msgs" / "CompressedImage",
    "visualization_msgs" / "UVCoordinate",
    "visualization_msgs" / "MeshFile"
);
