//! I-VT fixation filter: a sample whose angular gaze velocity exceeds a threshold is part of
//! a saccade and does not count toward a dwell.
//!
//! Angles between scene pixels come from the scene camera's model: a uniform angular
//! resolution (degrees per pixel) or a pinhole (focal lengths and principal point, pixels).

use std::cmp::Ordering;

use serde::{Deserialize, Serialize};

use super::scene::ScenePixel;

/// Angle between two scene pixels as seen from the scene camera; written with a `model`
/// key, e.g. `{model: uniform, deg_per_px: 0.08}`.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, Serialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum PixelAngle {
    /// The same angular size for every pixel.
    Uniform {
        /// Angular resolution, degrees per pixel.
        deg_per_px: f64,
    },
    /// A pinhole camera: the angle between the two pixels' rays.
    Pinhole {
        /// Horizontal focal length, pixels.
        fx_px: f64,
        /// Vertical focal length, pixels.
        fy_px: f64,
        /// Principal point x, pixels (same convention as [`ScenePixel`]).
        cx_px: f64,
        /// Principal point y, pixels.
        cy_px: f64,
    },
}

impl PixelAngle {
    /// The angle between the directions to `a` and `b`, radians.
    pub fn between(&self, a: ScenePixel, b: ScenePixel) -> f64 {
        match *self {
            PixelAngle::Uniform { deg_per_px } => deg_per_px.to_radians() * a.distance(b),
            PixelAngle::Pinhole {
                fx_px,
                fy_px,
                cx_px,
                cy_px,
            } => {
                let ray = |p: ScenePixel| {
                    nalgebra::Vector3::new((p.x_px - cx_px) / fx_px, (p.y_px - cy_px) / fy_px, 1.0)
                };
                let (ra, rb) = (ray(a), ray(b));
                ra.cross(&rb).norm().atan2(ra.dot(&rb))
            }
        }
    }
}

/// The I-VT filter's configuration.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct IvtConfig {
    /// Velocity above which a sample is a saccade, degrees per second (typically 30).
    pub threshold_deg_s: f64,
    /// How pixels map to angles.
    pub pixel_angle: PixelAngle,
}

/// What the eye is doing at a sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EyeMovement {
    /// Slow enough to be a fixation (or no velocity yet).
    Fixation,
    /// Faster than the threshold.
    Saccade,
}

/// Classifies valid gaze samples by their angular velocity from the previous valid sample.
#[derive(Clone, Debug)]
pub struct IvtFilter {
    threshold_rad_s: f64,
    pixel_angle: PixelAngle,
    previous: Option<(f64, ScenePixel)>,
}

impl IvtFilter {
    /// A filter with no history.
    pub fn new(config: &IvtConfig) -> Self {
        IvtFilter {
            threshold_rad_s: config.threshold_deg_s.to_radians(),
            pixel_angle: config.pixel_angle,
            previous: None,
        }
    }

    /// Classifies the sample at `time_s` at `p` by its velocity from the previous sample.
    ///
    /// The first sample is a fixation; a sample not after the previous one is a fixation and
    /// is not remembered.
    pub fn classify(&mut self, time_s: f64, p: ScenePixel) -> EyeMovement {
        let movement = match self.previous {
            Some((t0, _)) if time_s.partial_cmp(&t0) != Some(Ordering::Greater) => {
                return EyeMovement::Fixation;
            }
            Some((t0, p0)) => {
                let velocity_rad_s = self.pixel_angle.between(p0, p) / (time_s - t0);
                // A NaN velocity (garbage camera model) is not a fixation.
                if velocity_rad_s <= self.threshold_rad_s {
                    EyeMovement::Fixation
                } else {
                    EyeMovement::Saccade
                }
            }
            None => EyeMovement::Fixation,
        };
        self.previous = Some((time_s, p));
        movement
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_resolution_scales_pixel_distance() {
        let angle = PixelAngle::Uniform { deg_per_px: 0.1 };
        let a = angle.between(ScenePixel::new(0.0, 0.0), ScenePixel::new(30.0, 40.0));
        assert!((a - 5.0f64.to_radians()).abs() < 1e-12);
    }

    #[test]
    fn pinhole_angle_matches_the_rays() {
        let angle = PixelAngle::Pinhole {
            fx_px: 500.0,
            fy_px: 500.0,
            cx_px: 480.0,
            cy_px: 360.0,
        };
        // From the principal point to a pixel fx to the right: 45 degrees.
        let a = angle.between(ScenePixel::new(480.0, 360.0), ScenePixel::new(980.0, 360.0));
        assert!((a - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
        // Symmetric about the axis: 90 degrees between the two.
        let b = angle.between(ScenePixel::new(-20.0, 360.0), ScenePixel::new(980.0, 360.0));
        assert!((b - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }

    #[test]
    fn ivt_separates_saccades_from_fixations() {
        // 0.1 deg/px at 100 Hz: 30 deg/s = 3 px per sample.
        let mut ivt = IvtFilter::new(&IvtConfig {
            threshold_deg_s: 30.0,
            pixel_angle: PixelAngle::Uniform { deg_per_px: 0.1 },
        });
        let mut x = 100.0;
        let mut at = |t: f64, dx: f64| {
            x += dx;
            ivt.classify(t, ScenePixel::new(x, 50.0))
        };
        assert_eq!(at(0.00, 0.0), EyeMovement::Fixation);
        assert_eq!(at(0.01, 1.0), EyeMovement::Fixation);
        assert_eq!(at(0.02, 2.9), EyeMovement::Fixation);
        assert_eq!(at(0.03, 20.0), EyeMovement::Saccade);
        assert_eq!(at(0.04, 3.1), EyeMovement::Saccade);
        assert_eq!(at(0.05, 0.5), EyeMovement::Fixation);
        // Same displacement over a longer interval is slow again.
        assert_eq!(at(0.15, 20.0), EyeMovement::Fixation);
        // A sample back in time is not remembered: the next velocity is from 0.15 s.
        assert_eq!(at(0.10, 0.0), EyeMovement::Fixation);
        assert_eq!(at(0.16, 2.0), EyeMovement::Fixation);
    }

    #[test]
    fn config_reads_from_yaml() {
        let config: IvtConfig = serde_yaml::from_str(
            "threshold_deg_s: 30\npixel_angle: {model: pinhole, fx_px: 600, fy_px: 600, cx_px: 480, cy_px: 360}\n",
        )
        .unwrap();
        assert_eq!(config.threshold_deg_s, 30.0);
        assert!(matches!(config.pixel_angle, PixelAngle::Pinhole { .. }));
        let bad = "threshold_deg_s: 30\npixel_angle: {model: uniform, deg_per_px: 1, fx_px: 3}\n";
        assert!(serde_yaml::from_str::<IvtConfig>(bad).is_err());
    }
}
