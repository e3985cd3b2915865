//! Camera models: pinhole intrinsics with a lens distortion, deprojection of a pixel with its
//! depth to a 3D point in the camera frame, and projection back. Conventions are
//! librealsense's: pixel (0, 0) is the centre of the top-left pixel, depth is the z
//! coordinate (not the range along the ray), x right, y down, z forward.

mod distortion;
mod file;
mod paper_fov;
pub mod rows;

pub use distortion::Distortion;
pub use file::{CameraFileError, load_camera, parse_camera};
pub use paper_fov::{FieldOfView, MAX_FIELD_OF_VIEW_DEG, deproject_paper_fov};

use thiserror::Error;

use super::frames::{Camera, Frame, Point3};

/// A position on the image in pixels; (0, 0) is the centre of the top-left pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pixel {
    /// Column, pixels, growing to the right.
    pub u: f64,
    /// Row, pixels, growing downward.
    pub v: f64,
}

impl Pixel {
    /// A pixel position.
    pub fn new(u: f64, v: f64) -> Self {
        Pixel { u, v }
    }
}

/// Focal lengths and principal point, in pixels, and the image size.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Intrinsics {
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// Horizontal focal length, pixels.
    pub fx: f64,
    /// Vertical focal length, pixels.
    pub fy: f64,
    /// Principal point column, pixels.
    pub ppx: f64,
    /// Principal point row, pixels.
    pub ppy: f64,
}

/// The largest distance, in pixels, between a pixel and its deprojected ray projected back
/// that deprojection accepts.
pub const MAX_INVERSION_RESIDUAL_PX: f64 = 1e-3;

/// How many samples [`CameraModel::deproject_batch`] computes together.
pub const BATCH_LANES: usize = 4;

/// Which deprojection to use (written `pinhole` or `paper-fov`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// The calibrated camera model (intrinsics + distortion), depth as z. The default.
    #[default]
    Pinhole,
    /// The paper's angle / field-of-view method, depth as the range along the ray.
    PaperFov,
}

impl std::str::FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "pinhole" => Ok(Method::Pinhole),
            "paper-fov" => Ok(Method::PaperFov),
            other => Err(format!(
                "unknown method `{other}`: use `pinhole` or `paper-fov`"
            )),
        }
    }
}

impl std::fmt::Display for Method {
    /// As written: `pinhole` or `paper-fov`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Method::Pinhole => "pinhole",
            Method::PaperFov => "paper-fov",
        })
    }
}

/// Why a camera model cannot be built from the given parameters.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CameraModelError {
    /// Width or height is zero.
    #[error("image size {width}x{height} is empty: width and height must be at least 1 pixel")]
    EmptyImage {
        /// Width, pixels.
        width: u32,
        /// Height, pixels.
        height: u32,
    },
    /// A focal length is zero, negative or not finite.
    #[error("focal length {name} = {value} must be a finite positive number of pixels")]
    BadFocalLength {
        /// `fx` or `fy`.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A principal point coordinate or a coefficient is not finite.
    #[error("{name} = {value} is not a finite number")]
    NotFinite {
        /// Which parameter.
        name: &'static str,
        /// The value given.
        value: f64,
    },
}

/// Why a pixel and depth cannot be deprojected, or a point projected.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DeprojectError {
    /// The pixel has a NaN or infinite coordinate.
    #[error("pixel ({u}, {v}) is not finite: check the eye tracker's output")]
    PixelNotFinite {
        /// Column.
        u: f64,
        /// Row.
        v: f64,
    },
    /// The pixel lies outside the image.
    #[error(
        "pixel ({u}, {v}) is outside the {width}x{height} image (columns -0.5..{max_u}, rows -0.5..{max_v})",
        max_u = *width as f64 - 0.5,
        max_v = *height as f64 - 0.5
    )]
    PixelOutsideImage {
        /// Column.
        u: f64,
        /// Row.
        v: f64,
        /// Image width.
        width: u32,
        /// Image height.
        height: u32,
    },
    /// The depth is NaN, infinite, negative or beyond [`MAX_DEPTH_M`].
    #[error("depth {depth_m} m is not a distance between 0 and {MAX_DEPTH_M} m")]
    BadDepth {
        /// The depth given, metres.
        depth_m: f64,
    },
    /// The depth is zero: the sensor had no data there.
    #[error("depth is 0 (no data from the depth sensor at this pixel)")]
    NoDepth,
    /// The lens model cannot be inverted at this pixel: librealsense's fixed iteration count
    /// did not converge (strong distortion near the image edge) or the ray is 90° or more
    /// off axis.
    #[error(
        "the {model} distortion cannot be inverted at pixel ({u}, {v}): re-projecting the ray misses the pixel by {residual_px} px; check the coefficients, or keep gaze away from the image edge"
    )]
    NotInvertible {
        /// Column.
        u: f64,
        /// Row.
        v: f64,
        /// The distortion model.
        model: &'static str,
        /// How far the re-projected ray lands from the pixel, pixels.
        residual_px: f64,
    },
    /// The point to project is not finite.
    #[error("point ({x}, {y}, {z}) is not finite")]
    PointNotFinite {
        /// x, metres.
        x: f64,
        /// y, metres.
        y: f64,
        /// z, metres.
        z: f64,
    },
    /// The point projects to no finite pixel (it is nearly in the camera's plane).
    #[error("point ({x}, {y}, {z}) projects to no finite pixel")]
    NoPixel {
        /// x, metres.
        x: f64,
        /// y, metres.
        y: f64,
        /// z, metres.
        z: f64,
    },
    /// The field of view is too wide (or not positive) for the paper's method.
    #[error(
        "the field of view {horizontal_deg}° x {vertical_deg}° is not between 0 and {MAX_FIELD_OF_VIEW_DEG}° in both directions, as the paper-fov method needs (focal lengths this small for the image give it)"
    )]
    FieldOfView {
        /// Horizontal, degrees.
        horizontal_deg: f64,
        /// Vertical, degrees.
        vertical_deg: f64,
    },
    /// The computation gave no finite point (intrinsics far outside any real camera's).
    #[error(
        "pixel ({u}, {v}) at depth {depth_m} m gives no finite point: check the camera's intrinsics"
    )]
    NoPoint {
        /// Column.
        u: f64,
        /// Row.
        v: f64,
        /// The depth given, metres.
        depth_m: f64,
    },
    /// The point to project is not in front of the camera.
    #[error("point with z = {z} m is not in front of the camera (z must be > 0)")]
    PointBehindCamera {
        /// z, metres.
        z: f64,
    },
}

/// A calibrated camera: intrinsics and distortion, optionally the nominal field of view
/// used by the paper's method.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraModel {
    intrinsics: Intrinsics,
    distortion: Distortion,
    fov: Option<FieldOfView>,
}

impl CameraModel {
    /// A camera model, checked: non-empty image, positive finite focal lengths, finite
    /// principal point and coefficients. A model whose coefficients are all zero (as the
    /// D435 reports for its depth stream) is stored as [`Distortion::None`].
    pub fn new(intrinsics: Intrinsics, distortion: Distortion) -> Result<Self, CameraModelError> {
        let Intrinsics {
            width,
            height,
            fx,
            fy,
            ppx,
            ppy,
        } = intrinsics;
        if width == 0 || height == 0 {
            return Err(CameraModelError::EmptyImage { width, height });
        }
        for (name, value) in [("fx", fx), ("fy", fy)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(CameraModelError::BadFocalLength { name, value });
            }
        }
        for (name, value) in [("ppx", ppx), ("ppy", ppy)] {
            if !value.is_finite() {
                return Err(CameraModelError::NotFinite { name, value });
            }
        }
        if let Some(&value) = distortion.coefficients().iter().find(|c| !c.is_finite()) {
            return Err(CameraModelError::NotFinite {
                name: "a distortion coefficient",
                value,
            });
        }
        Ok(CameraModel {
            intrinsics,
            distortion: distortion.simplified(),
            fov: None,
        })
    }

    /// The same model with a nominal field of view for [`Method::PaperFov`].
    pub fn with_fov(mut self, fov: FieldOfView) -> Self {
        self.fov = Some(fov);
        self
    }

    /// The intrinsics.
    pub fn intrinsics(&self) -> &Intrinsics {
        &self.intrinsics
    }

    /// The distortion model.
    pub fn distortion(&self) -> &Distortion {
        &self.distortion
    }

    /// The field of view for the paper's method: the configured one, else the one the
    /// focal lengths imply (`2 atan((W/2)/fx)`, `2 atan((H/2)/fy)`).
    pub fn fov(&self) -> FieldOfView {
        self.fov
            .unwrap_or_else(|| FieldOfView::from_intrinsics(&self.intrinsics))
    }

    /// Checks that a pixel is finite and inside the image.
    pub fn check_pixel(&self, pixel: Pixel) -> Result<(), DeprojectError> {
        let Pixel { u, v } = pixel;
        if !(u.is_finite() && v.is_finite()) {
            return Err(DeprojectError::PixelNotFinite { u, v });
        }
        let (width, height) = (self.intrinsics.width, self.intrinsics.height);
        if u < -0.5 || v < -0.5 || u > width as f64 - 0.5 || v > height as f64 - 0.5 {
            return Err(DeprojectError::PixelOutsideImage {
                u,
                v,
                width,
                height,
            });
        }
        Ok(())
    }

    /// The 3D point (camera frame, metres) seen at `pixel` with depth `depth_z_m` (the z
    /// coordinate), as librealsense's `rs2_deproject_pixel_to_point`.
    pub fn deproject(
        &self,
        pixel: Pixel,
        depth_z_m: f64,
    ) -> Result<Point3<Camera>, DeprojectError> {
        self.check_pixel(pixel)?;
        check_depth(depth_z_m)?;
        let (x, y) = self.ray(pixel)?;
        Ok(Point3::new(depth_z_m * x, depth_z_m * y, depth_z_m))
    }

    /// The undistorted ray through a checked pixel as `(X/Z, Y/Z)`; an error where the
    /// distortion cannot be inverted (the re-projected ray misses the pixel by more than
    /// [`MAX_INVERSION_RESIDUAL_PX`]).
    #[inline]
    pub fn ray(&self, pixel: Pixel) -> Result<(f64, f64), DeprojectError> {
        let [ray] = self.rays([pixel]);
        ray
    }

    /// [`CameraModel::ray`] for `N` checked pixels at once (the undistortion runs in lanes).
    #[inline]
    pub fn rays<const N: usize>(
        &self,
        pixels: [Pixel; N],
    ) -> [Result<(f64, f64), DeprojectError>; N] {
        let k = &self.intrinsics;
        let x0 = pixels.map(|p| (p.u - k.ppx) / k.fx);
        let y0 = pixels.map(|p| (p.v - k.ppy) / k.fy);
        if self.distortion == Distortion::None {
            return std::array::from_fn(|i| Ok((x0[i], y0[i])));
        }
        let (x, y) = self.distortion.undistort_lanes(x0, y0);
        std::array::from_fn(|i| {
            let (xd, yd) = self.distortion.distort(x[i], y[i]);
            let residual2 = ((xd - x0[i]) * k.fx).powi(2) + ((yd - y0[i]) * k.fy).powi(2);
            // Also rejects a NaN residual.
            if residual2.is_nan()
                || residual2 > MAX_INVERSION_RESIDUAL_PX * MAX_INVERSION_RESIDUAL_PX
            {
                return Err(DeprojectError::NotInvertible {
                    u: pixels[i].u,
                    v: pixels[i].v,
                    model: self.distortion.name(),
                    residual_px: residual2.sqrt(),
                });
            }
            Ok((x[i], y[i]))
        })
    }

    /// [`CameraModel::deproject`] for many (pixel, depth z) samples, appended to `out` in
    /// order; the same results, computed [`BATCH_LANES`] at a time.
    pub fn deproject_batch(
        &self,
        samples: &[(Pixel, f64)],
        out: &mut Vec<Result<Point3<Camera>, DeprojectError>>,
    ) {
        let k = &self.intrinsics;
        let mut chunks = samples.chunks_exact(BATCH_LANES);
        for chunk in &mut chunks {
            let checked: [Result<(), DeprojectError>; BATCH_LANES] = std::array::from_fn(|i| {
                self.check_pixel(chunk[i].0)
                    .and_then(|_| check_depth(chunk[i].1))
            });
            // A rejected sample is computed at the principal point and then dropped.
            let pixels: [Pixel; BATCH_LANES] = std::array::from_fn(|i| match checked[i] {
                Ok(()) => chunk[i].0,
                Err(_) => Pixel::new(k.ppx, k.ppy),
            });
            for ((checked, ray), &(_, z)) in checked.into_iter().zip(self.rays(pixels)).zip(chunk) {
                out.push(checked.and(ray).map(|(x, y)| Point3::new(z * x, z * y, z)));
            }
        }
        for &(pixel, z) in chunks.remainder() {
            out.push(self.deproject(pixel, z));
        }
    }

    /// Checks that this model can deproject with `method`: the paper's method needs a field
    /// of view below [`MAX_FIELD_OF_VIEW_DEG`].
    pub fn check_method(&self, method: Method) -> Result<(), DeprojectError> {
        match method {
            Method::Pinhole => Ok(()),
            Method::PaperFov => self.fov().check(),
        }
    }

    /// Deprojects with the chosen method (see [`Method`]); the point is always finite.
    pub fn deproject_with(
        &self,
        method: Method,
        pixel: Pixel,
        depth_m: f64,
    ) -> Result<Point3<Camera>, DeprojectError> {
        let point = match method {
            Method::Pinhole => self.deproject(pixel, depth_m)?,
            Method::PaperFov => {
                // The input first, as for the pinhole: a pixel that is not finite is that.
                self.check_pixel(pixel)?;
                check_depth(depth_m)?;
                self.check_method(method)?;
                deproject_paper_fov(&self.intrinsics, &self.fov(), pixel, depth_m)
            }
        };
        if !point.is_finite() {
            return Err(DeprojectError::NoPoint {
                u: pixel.u,
                v: pixel.v,
                depth_m,
            });
        }
        Ok(point)
    }

    /// The pixel where a camera-frame point appears, as librealsense's
    /// `rs2_project_point_to_pixel`. The pixel may lie outside the image.
    pub fn project<F: Frame + IsCamera>(&self, point: &Point3<F>) -> Result<Pixel, DeprojectError> {
        let (x, y, z) = (point.x(), point.y(), point.z());
        if !point.is_finite() {
            return Err(DeprojectError::PointNotFinite { x, y, z });
        }
        if z <= 0.0 {
            return Err(DeprojectError::PointBehindCamera { z });
        }
        let (xd, yd) = self.distortion.distort(x / z, y / z);
        let k = &self.intrinsics;
        let pixel = Pixel::new(xd * k.fx + k.ppx, yd * k.fy + k.ppy);
        if !(pixel.u.is_finite() && pixel.v.is_finite()) {
            return Err(DeprojectError::NoPixel { x, y, z });
        }
        Ok(pixel)
    }
}

/// Frames that are the optical frame of some camera (the depth camera or the scene camera).
pub trait IsCamera {}
impl IsCamera for Camera {}
impl IsCamera for super::frames::Scene {}

/// The farthest depth accepted, metres (far beyond any depth sensor's range).
pub const MAX_DEPTH_M: f64 = 1000.0;

/// Checks a depth value: finite, not negative, not zero (no data), at most [`MAX_DEPTH_M`].
pub fn check_depth(depth_m: f64) -> Result<(), DeprojectError> {
    if !(depth_m.is_finite() && (0.0..=MAX_DEPTH_M).contains(&depth_m)) {
        return Err(DeprojectError::BadDepth { depth_m });
    }
    if depth_m == 0.0 {
        return Err(DeprojectError::NoDepth);
    }
    Ok(())
}
