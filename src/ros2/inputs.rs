//! Incoming ROS messages the recorder's conversions do not cover: the depth camera's
//! `sensor_msgs/CameraInfo` as a camera model, and a `sensor_msgs/Image` of depth placed in
//! the full image by the camera info's `roi` (all zero = the whole image, as
//! `realsense2_camera` publishes it). Bad messages are typed errors; nothing panics.

use thiserror::Error;

use crate::perception::camera::{CameraModel, Distortion, Intrinsics};
use crate::ros2msg::sensor_msgs::{CameraInfo, Image};
use crate::session::DepthRoi;

/// Metres per count of a `16UC1` depth image (RealSense's default depth unit).
pub const DEPTH_UNIT_M: f64 = 0.001;

/// An input message that cannot be used.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum InputError {
    /// The camera info's intrinsics or distortion cannot be used.
    #[error("camera_info: {0}")]
    CameraInfo(String),
    /// The depth image is malformed or does not fit the camera.
    #[error("depth image: {0}")]
    Depth(String),
    /// A depth image arrived before any camera info.
    #[error("depth image before any camera_info")]
    NoCameraInfo,
}

/// The camera model of a camera info: `K`'s focal lengths and principal point, and
/// `plumb_bob` / `rational_polynomial` (first five coefficients, the rest zero) or
/// `equidistant` distortion.
pub fn camera_model(info: &CameraInfo) -> Result<CameraModel, InputError> {
    let bad = |why: String| InputError::CameraInfo(why);
    let k = &info.k;
    let intrinsics = Intrinsics {
        width: info.width,
        height: info.height,
        fx: k[0],
        fy: k[4],
        ppx: k[2],
        ppy: k[5],
    };
    let d = |i: usize| info.d.get(i).copied().unwrap_or(0.0);
    let distortion = match info.distortion_model.as_str() {
        "" => Distortion::None,
        "plumb_bob" => Distortion::BrownConrady([d(0), d(1), d(2), d(3), d(4)]),
        "rational_polynomial" if info.d.iter().skip(5).all(|c| *c == 0.0) => {
            Distortion::BrownConrady([d(0), d(1), d(2), d(3), d(4)])
        }
        "equidistant" => Distortion::KannalaBrandt4([d(0), d(1), d(2), d(3)]),
        other => return Err(bad(format!("distortion model `{other}` is not supported"))),
    };
    if info.d.iter().any(|c| !c.is_finite()) {
        return Err(bad("a distortion coefficient is not finite".to_string()));
    }
    CameraModel::new(intrinsics, distortion.simplified()).map_err(|e| bad(e.to_string()))
}

/// The depth of `image` as a region of the full image, placed by `info.roi`.
pub fn depth_roi(image: &Image, info: &CameraInfo) -> Result<DepthRoi, InputError> {
    let bad = |why: String| Err(InputError::Depth(why));
    if image.encoding != "16UC1" && image.encoding != "mono16" {
        return bad(format!("encoding `{}`, expected 16UC1", image.encoding));
    }
    let (width, height) = (u64::from(image.width), u64::from(image.height));
    if width == 0 || height == 0 {
        return bad("the image is empty".to_string());
    }
    if u64::from(image.step) < width * 2 {
        return bad(format!(
            "step {} is shorter than {width} pixels",
            image.step
        ));
    }
    if image.data.len() as u64 != u64::from(image.step) * height {
        return bad(format!(
            "{} bytes for {height} rows of {} bytes",
            image.data.len(),
            image.step
        ));
    }
    let roi = &info.roi;
    let (left, top) = if roi.width == 0 && roi.height == 0 {
        (0, 0)
    } else {
        if (roi.width, roi.height) != (image.width, image.height) {
            return bad(format!(
                "{}×{} image for a {}×{} roi",
                image.width, image.height, roi.width, roi.height
            ));
        }
        (roi.x_offset, roi.y_offset)
    };
    if u64::from(left) + width > u64::from(info.width)
        || u64::from(top) + height > u64::from(info.height)
    {
        return bad(format!(
            "{width}×{height} at ({left}, {top}) does not fit the {}×{} camera",
            info.width, info.height
        ));
    }
    let step = image.step as usize;
    let data = image
        .data
        .chunks_exact(step)
        .flat_map(|row| row[..image.width as usize * 2].chunks_exact(2))
        .map(|b| {
            if image.is_bigendian == 0 {
                u16::from_le_bytes([b[0], b[1]])
            } else {
                u16::from_be_bytes([b[0], b[1]])
            }
        })
        .collect();
    Ok(DepthRoi {
        left,
        top,
        width: image.width,
        height: image.height,
        data,
        unit_m: DEPTH_UNIT_M,
    })
}
