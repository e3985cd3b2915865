//! The paper's angle / field-of-view deprojection (Shafti et al. 2019, eqs. 1–5), kept as an
//! option for comparison. It takes the gaze angles from the field of view,
//! `α = atan(P / (W/2) · tan(FOV/2))` with P measured from the image centre, treats the depth
//! value `d` as the range along the gaze ray, and solves
//! `sin²α_H d_H² + d_V² = d²`, `d_H² + sin²α_V d_V² = d²` for the projections `d_H`, `d_V`;
//! then `x = d_H sin α_H`, `y = d_V sin α_V`, `z = sqrt(d² − x² − y²)`.
//!
//! It equals the pinhole model only for an undistorted camera with `fx = (W/2)/tan(FOV/2)`,
//! the principal point at the centre, and `d` the range; a RealSense reports z instead, so
//! off axis it overestimates distance (see `docs/gaze3d-methods.md`).

use super::{DeprojectError, Intrinsics, Pixel};
use crate::perception::frames::{Camera, Point3};

/// Full horizontal and vertical field-of-view angles, radians.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FieldOfView {
    /// Full horizontal angle, radians.
    pub horizontal_rad: f64,
    /// Full vertical angle, radians.
    pub vertical_rad: f64,
}

/// The widest field of view the paper's method takes, degrees in each direction: at 180° the
/// gaze angles reach 90° and its equations divide zero by zero; below 179° they stay well
/// conditioned.
pub const MAX_FIELD_OF_VIEW_DEG: f64 = 179.0;

impl FieldOfView {
    /// Checks that both angles are above 0 and at most [`MAX_FIELD_OF_VIEW_DEG`].
    pub fn check(&self) -> Result<(), DeprojectError> {
        let max = MAX_FIELD_OF_VIEW_DEG.to_radians();
        let usable = |a: f64| a > 0.0 && a <= max;
        if usable(self.horizontal_rad) && usable(self.vertical_rad) {
            Ok(())
        } else {
            Err(DeprojectError::FieldOfView {
                horizontal_deg: self.horizontal_rad.to_degrees(),
                vertical_deg: self.vertical_rad.to_degrees(),
            })
        }
    }

    /// The field of view that the focal lengths imply: `2 atan((W/2)/fx)`, `2 atan((H/2)/fy)`.
    pub fn from_intrinsics(k: &Intrinsics) -> Self {
        FieldOfView {
            horizontal_rad: 2.0 * (k.width as f64 / 2.0 / k.fx).atan(),
            vertical_rad: 2.0 * (k.height as f64 / 2.0 / k.fy).atan(),
        }
    }
}

/// The paper's method for one pixel and depth value `d_m` (used as the range along the
/// ray). The pixel is measured from the image centre, `((W−1)/2, (H−1)/2)` in the
/// pixel-centre convention; inputs are assumed checked.
pub fn deproject_paper_fov(
    k: &Intrinsics,
    fov: &FieldOfView,
    pixel: Pixel,
    d_m: f64,
) -> Point3<Camera> {
    let (half_w, half_h) = (k.width as f64 / 2.0, k.height as f64 / 2.0);
    let p_x = pixel.u - (k.width as f64 - 1.0) / 2.0;
    let p_y = pixel.v - (k.height as f64 - 1.0) / 2.0;
    let alpha_h = (p_x / half_w * (fov.horizontal_rad / 2.0).tan()).atan();
    let alpha_v = (p_y / half_h * (fov.vertical_rad / 2.0).tan()).atan();
    let (sin_h, sin_v) = (alpha_h.sin(), alpha_v.sin());
    let (a, b) = (sin_h * sin_h, sin_v * sin_v);
    let d2 = d_m * d_m;
    let d_h = (d2 * (1.0 - b) / (1.0 - a * b)).sqrt();
    let d_v = (d2 * (1.0 - a) / (1.0 - a * b)).sqrt();
    let (x, y) = (d_h * sin_h, d_v * sin_v);
    Point3::new(x, y, (d2 - x * x - y * y).max(0.0).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equals_pinhole_when_depth_is_the_range_and_fx_matches_the_fov() {
        let k = Intrinsics {
            width: 1280,
            height: 720,
            fx: 640.0,
            fy: 600.0,
            ppx: 639.5,
            ppy: 359.5,
        };
        let fov = FieldOfView::from_intrinsics(&k);
        let pixel = Pixel::new(1000.0, 100.0);
        let (tx, ty) = ((pixel.u - k.ppx) / k.fx, (pixel.v - k.ppy) / k.fy);
        let z = 2.0;
        let range = z * (1.0 + tx * tx + ty * ty).sqrt();
        let p = deproject_paper_fov(&k, &fov, pixel, range);
        assert!((p.x() - z * tx).abs() < 1e-12);
        assert!((p.y() - z * ty).abs() < 1e-12);
        assert!((p.z() - z).abs() < 1e-12);
    }
}
