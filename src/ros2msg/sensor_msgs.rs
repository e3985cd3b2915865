//! `sensor_msgs`: images and camera calibration.

use serde::{Deserialize, Serialize};

use super::message;
use super::std_msgs::Header;

/// An uncompressed image.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Image {
    /// Capture time and the camera's optical frame.
    pub header: Header,
    /// Rows.
    pub height: u32,
    /// Columns.
    pub width: u32,
    /// Pixel encoding, e.g. `16UC1` for raw depth counts.
    pub encoding: String,
    /// 1 when multi-byte pixels are big-endian.
    pub is_bigendian: u8,
    /// Bytes per row.
    pub step: u32,
    /// Row-major pixel bytes.
    pub data: Vec<u8>,
}
message!(
    Image,
    "sensor_msgs" / "Image",
    "std_msgs" / "Header",
    "builtin_interfaces" / "Time"
);

/// A rectangle of an image.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct RegionOfInterest {
    /// Left column.
    pub x_offset: u32,
    /// Top row.
    pub y_offset: u32,
    /// Rows.
    pub height: u32,
    /// Columns.
    pub width: u32,
    /// Whether the region is of the rectified image.
    pub do_rectify: bool,
}
message!(RegionOfInterest, "sensor_msgs" / "RegionOfInterest");

/// A camera's calibration.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CameraInfo {
    /// Time and the camera's optical frame.
    pub header: Header,
    /// Image rows.
    pub height: u32,
    /// Image columns.
    pub width: u32,
    /// `plumb_bob`, `rational_polynomial`, ...
    pub distortion_model: String,
    /// Distortion coefficients.
    pub d: Vec<f64>,
    /// Intrinsic matrix, row-major.
    pub k: [f64; 9],
    /// Rectification rotation, row-major.
    pub r: [f64; 9],
    /// Projection matrix, row-major.
    pub p: [f64; 12],
    /// Horizontal binning.
    pub binning_x: u32,
    /// Vertical binning.
    pub binning_y: u32,
    /// The region of interest.
    pub roi: RegionOfInterest,
}
message!(
    CameraInfo,
    "sensor_msgs" / "CameraInfo",
    "std_msgs" / "Header",
    "builtin_interfaces" / "Time",
    "sensor_msgs" / "RegionOfInterest"
);

/// A compressed image (only as part of a marker's texture here).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CompressedImage {
    /// Time and frame.
    pub header: Header,
    /// `jpeg`, `png`, ...
    pub format: String,
    /// The compressed bytes.
    pub data: Vec<u8>,
}
message!(
    CompressedImage,
    "sensor_msgs" / "CompressedImage",
    "std_msgs" / "Header",
    "builtin_interfaces" / "Time"
);
