//! Camera YAML files, in either of two vocabularies:
//! - RealSense intrinsics: `width, height, fx, fy, ppx, ppy, model, coeffs`;
//! - ROS `sensor_msgs/CameraInfo`: `width, height, distortion_model, d, k` (also `D`, `K`,
//!   and the `camera_calibration_parsers` spelling `image_width, image_height,
//!   camera_matrix.data, distortion_coefficients.data`).
//!
//! Optional `fov_deg: [horizontal, vertical]` sets the nominal field of view for the
//! paper's method.

use std::path::Path;

use serde::Deserialize;
use thiserror::Error;

use super::{
    CameraModel, CameraModelError, Distortion, FieldOfView, Intrinsics, MAX_FIELD_OF_VIEW_DEG,
};
use crate::perception::yaml::{YamlError, from_yaml};

/// Why a camera file cannot be used.
#[derive(Debug, Error)]
pub enum CameraFileError {
    /// The file cannot be read.
    #[error("{path}: cannot read the camera file: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The YAML is malformed or has a field of the wrong type or name.
    #[error(transparent)]
    Yaml(#[from] YamlError),
    /// The fields are well-formed but do not describe a camera.
    #[error("{path}: {message}")]
    Invalid {
        /// The file.
        path: String,
        /// What is wrong and how to fix it.
        message: String,
    },
    /// The parameters are out of range.
    #[error("{path}: {source}")]
    Model {
        /// The file.
        path: String,
        /// The rejected parameter.
        source: CameraModelError,
    },
}

#[derive(Deserialize)]
#[serde(rename_all = "snake_case")]
enum RealSenseModel {
    None,
    BrownConrady,
    InverseBrownConrady,
    KannalaBrandt4,
}

#[derive(Deserialize)]
enum RosModel {
    #[serde(rename = "plumb_bob")]
    PlumbBob,
    #[serde(rename = "equidistant")]
    Equidistant,
    #[serde(rename = "none", alias = "")]
    None,
}

/// A `camera_calibration_parsers` matrix; `rows` and `cols` are implied by the use.
#[derive(Deserialize)]
struct Matrix {
    data: Vec<f64>,
}

// The `IgnoredAny` fields are ROS fields that are accepted so that a CameraInfo dump loads,
// and are not needed.
#[allow(dead_code)]
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraFile {
    #[serde(alias = "image_width")]
    width: Option<u32>,
    #[serde(alias = "image_height")]
    height: Option<u32>,
    fx: Option<f64>,
    fy: Option<f64>,
    ppx: Option<f64>,
    ppy: Option<f64>,
    model: Option<RealSenseModel>,
    coeffs: Option<Vec<f64>>,
    distortion_model: Option<RosModel>,
    #[serde(alias = "K")]
    k: Option<Vec<f64>>,
    #[serde(alias = "D")]
    d: Option<Vec<f64>>,
    camera_matrix: Option<Matrix>,
    distortion_coefficients: Option<Matrix>,
    fov_deg: Option<[f64; 2]>,
    // ROS fields we accept and do not need.
    #[serde(default)]
    camera_name: serde::de::IgnoredAny,
    #[serde(default)]
    header: serde::de::IgnoredAny,
    #[serde(default, alias = "R")]
    r: serde::de::IgnoredAny,
    #[serde(default, alias = "P")]
    p: serde::de::IgnoredAny,
    #[serde(default)]
    rectification_matrix: serde::de::IgnoredAny,
    #[serde(default)]
    projection_matrix: serde::de::IgnoredAny,
    #[serde(default)]
    binning_x: serde::de::IgnoredAny,
    #[serde(default)]
    binning_y: serde::de::IgnoredAny,
    #[serde(default)]
    roi: serde::de::IgnoredAny,
}

/// Reads and checks a camera file.
pub fn load_camera(path: &Path) -> Result<CameraModel, CameraFileError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| CameraFileError::Io {
        path: name.clone(),
        source,
    })?;
    parse_camera(&text, &name)
}

/// Parses and checks camera YAML; `name` labels errors.
pub fn parse_camera(text: &str, name: &str) -> Result<CameraModel, CameraFileError> {
    let file: CameraFile = from_yaml(text, name)?;
    let invalid = |message: String| CameraFileError::Invalid {
        path: name.to_string(),
        message,
    };
    let (width, height) = match (file.width, file.height) {
        (Some(w), Some(h)) => (w, h),
        _ => return Err(invalid("`width` and `height` (pixels) are required".into())),
    };
    let realsense = file.fx.is_some() || file.model.is_some() || file.coeffs.is_some();
    let k = file.k.or(file.camera_matrix.map(|m| m.data));
    let d = file.d.or(file.distortion_coefficients.map(|m| m.data));
    let ros = k.is_some() || d.is_some() || file.distortion_model.is_some();
    let (intrinsics, distortion) = match (realsense, ros) {
        (true, true) => {
            return Err(invalid(
                "mixes RealSense fields (fx, model, coeffs) with ROS CameraInfo fields (k, d, distortion_model): use one set".into(),
            ));
        }
        (true, false) => {
            let get = |v: Option<f64>, n: &str| {
                v.ok_or_else(|| invalid(format!("RealSense intrinsics need `{n}`")))
            };
            let intrinsics = Intrinsics {
                width,
                height,
                fx: get(file.fx, "fx")?,
                fy: get(file.fy, "fy")?,
                ppx: get(file.ppx, "ppx")?,
                ppy: get(file.ppy, "ppy")?,
            };
            let coeffs = file.coeffs.unwrap_or_default();
            let distortion = match file.model.unwrap_or(RealSenseModel::None) {
                RealSenseModel::None => none_if_zero(&coeffs, "coeffs", "none").map_err(invalid)?,
                RealSenseModel::BrownConrady => Distortion::BrownConrady(
                    exactly(&coeffs, "coeffs", "brown_conrady").map_err(invalid)?,
                ),
                RealSenseModel::InverseBrownConrady => Distortion::InverseBrownConrady(
                    exactly(&coeffs, "coeffs", "inverse_brown_conrady").map_err(invalid)?,
                ),
                RealSenseModel::KannalaBrandt4 => Distortion::KannalaBrandt4(
                    first_four(&coeffs, "coeffs", "kannala_brandt4").map_err(invalid)?,
                ),
            };
            (intrinsics, distortion)
        }
        (false, true) => {
            let k =
                k.ok_or_else(|| invalid("ROS CameraInfo needs `k` (9 numbers, row-major)".into()))?;
            let [fx, skew, ppx, zero1, fy, ppy, zero2, zero3, one]: [f64; 9] =
                k.as_slice().try_into().map_err(|_| {
                    invalid(format!(
                        "`k` has {} numbers; CameraInfo's K is 3x3 (9 numbers)",
                        k.len()
                    ))
                })?;
            if skew != 0.0 || zero1 != 0.0 || zero2 != 0.0 || zero3 != 0.0 || one != 1.0 {
                return Err(invalid(
                    "`k` must be [fx, 0, cx, 0, fy, cy, 0, 0, 1]: skew and a non-unit last row are not supported".into(),
                ));
            }
            let d = d.unwrap_or_default();
            let distortion = match file.distortion_model.unwrap_or(RosModel::None) {
                RosModel::None => none_if_zero(&d, "d", "none").map_err(invalid)?,
                RosModel::PlumbBob => {
                    Distortion::BrownConrady(exactly(&d, "d", "plumb_bob").map_err(invalid)?)
                }
                RosModel::Equidistant => {
                    Distortion::KannalaBrandt4(first_four(&d, "d", "equidistant").map_err(invalid)?)
                }
            };
            (
                Intrinsics {
                    width,
                    height,
                    fx,
                    fy,
                    ppx,
                    ppy,
                },
                distortion,
            )
        }
        (false, false) => {
            return Err(invalid(
                "no intrinsics: give RealSense `fx, fy, ppx, ppy` or ROS CameraInfo `k`".into(),
            ));
        }
    };
    let model =
        CameraModel::new(intrinsics, distortion).map_err(|source| CameraFileError::Model {
            path: name.to_string(),
            source,
        })?;
    match file.fov_deg {
        None => Ok(model),
        Some([h, v]) => {
            let fov = FieldOfView {
                horizontal_rad: h.to_radians(),
                vertical_rad: v.to_radians(),
            };
            match fov.check() {
                Ok(()) => Ok(model.with_fov(fov)),
                Err(_) => Err(invalid(format!(
                    "`fov_deg: [{h}, {v}]` must be two angles above 0 and at most \
                     {MAX_FIELD_OF_VIEW_DEG} degrees"
                ))),
            }
        }
    }
}

fn exactly(c: &[f64], field: &str, model: &str) -> Result<[f64; 5], String> {
    c.try_into().map_err(|_| {
        format!(
            "`{field}` has {} coefficients; {model} needs 5: [k1, k2, p1, p2, k3]",
            c.len()
        )
    })
}

/// Kannala-Brandt takes four; RealSense files carry a fifth that must be zero.
fn first_four(c: &[f64], field: &str, model: &str) -> Result<[f64; 4], String> {
    match c {
        [a, b, d, e] | [a, b, d, e, 0.0] => Ok([*a, *b, *d, *e]),
        _ => Err(format!(
            "`{field}` has {} coefficients; {model} needs 4: [k1, k2, k3, k4] (a fifth, if present, must be 0)",
            c.len()
        )),
    }
}

fn none_if_zero(c: &[f64], field: &str, model: &str) -> Result<Distortion, String> {
    if c.iter().all(|&x| x == 0.0) {
        Ok(Distortion::None)
    } else {
        Err(format!(
            "distortion model `{model}` but `{field}` has non-zero coefficients: name the model (brown_conrady / plumb_bob, ...)"
        ))
    }
}
