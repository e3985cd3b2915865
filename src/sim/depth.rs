//! The simulated depth camera: depth by casting rays onto the scene's shapes, z-depth
//! noise growing with the square of the distance, holes at depth edges, 1 mm units. It
//! streams the region around the gaze pixel and, as an option, whole images ([`ImageMode`]).

use nalgebra::Vector3;
use rand_pcg::Pcg64;

use super::noise::{Noise, chance, gaussian};
use super::scene::Scene;
use crate::perception::camera::{CameraModel, Distortion, Intrinsics, Pixel};
use crate::perception::frames::{Base, Camera, Isometry};
use crate::session::DepthRoi;

/// Side of the region streamed around the gaze pixel, pixels.
pub const ROI_SIDE: u32 = 5;
/// A depth jump between neighbours above this is an edge, metres.
const EDGE_M: f64 = 0.03;
/// Metres per depth count (RealSense default).
const UNIT_M: f64 = 0.001;

/// Whole depth images: every `decimation`-th pixel of the depth camera in both directions
/// (intrinsics divided by it, so image pixel (i, j) is the camera's pixel (d·i, d·j)), at
/// `rate_hz`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageMode {
    /// 1, 2, 4, 8 or 16: 1280×720, 640×360 (the default), 320×180, ...
    pub decimation: u32,
    /// Frames per second; rounded to a whole number of gaze samples between frames.
    pub rate_hz: f64,
}

impl Default for ImageMode {
    /// 640×360 at 6 Hz (a RealSense D435 depth mode).
    fn default() -> Self {
        ImageMode {
            decimation: 2,
            rate_hz: 6.0,
        }
    }
}

/// Why an [`ImageMode`] does not fit the camera.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ImageModeError {
    /// Not a power of two that divides the image's width and height.
    #[error("decimation {decimation}: expected a power of two dividing {width}×{height}")]
    Decimation {
        /// The decimation asked for.
        decimation: u32,
        /// The camera's width, pixels.
        width: u32,
        /// The camera's height, pixels.
        height: u32,
    },
    /// Not a rate in (0, `max_hz`].
    #[error("depth image rate {rate_hz} Hz: expected more than 0 and at most {max_hz} Hz")]
    Rate {
        /// The rate asked for.
        rate_hz: f64,
        /// The fastest rate (the gaze samples').
        max_hz: f64,
    },
}

impl ImageMode {
    /// The camera of the images: `camera` decimated (distortion-free, as the simulated one).
    pub fn camera(&self, camera: &CameraModel) -> Result<CameraModel, ImageModeError> {
        let k = camera.intrinsics();
        let d = self.decimation;
        if !d.is_power_of_two() || !k.width.is_multiple_of(d) || !k.height.is_multiple_of(d) {
            return Err(ImageModeError::Decimation {
                decimation: d,
                width: k.width,
                height: k.height,
            });
        }
        // Dividing by a power of two is exact: the rays are the camera's own, bit for bit.
        let f = f64::from(d);
        let intrinsics = Intrinsics {
            width: k.width / d,
            height: k.height / d,
            fx: k.fx / f,
            fy: k.fy / f,
            ppx: k.ppx / f,
            ppy: k.ppy / f,
        };
        CameraModel::new(intrinsics, Distortion::None).map_err(|_| ImageModeError::Decimation {
            decimation: d,
            width: k.width,
            height: k.height,
        })
    }

    /// Whether the mode fits the simulated glasses (their depth camera, the gaze's 60 Hz).
    pub fn check(&self) -> Result<(), ImageModeError> {
        self.camera(&super::rig::camera())?;
        self.period(super::eye::RATE_HZ).map(|_| ())
    }

    /// Gaze samples from one frame to the next, for samples at `sample_hz`.
    pub fn period(&self, sample_hz: f64) -> Result<u64, ImageModeError> {
        if !(self.rate_hz > 0.0 && self.rate_hz <= sample_hz) {
            return Err(ImageModeError::Rate {
                rate_hz: self.rate_hz,
                max_hz: sample_hz,
            });
        }
        Ok((sample_hz / self.rate_hz).round() as u64)
    }
}

/// The depth camera on the glasses.
#[derive(Clone, Debug)]
pub struct SimDepthCamera {
    noise: Noise,
    camera: CameraModel,
    rng: Pcg64,
}

impl SimDepthCamera {
    /// A camera with its own noise stream.
    pub fn new(noise: Noise, camera: CameraModel, rng: Pcg64) -> Self {
        SimDepthCamera { noise, camera, rng }
    }

    /// The true z-depth at a depth pixel, metres, if any surface is hit.
    pub fn true_depth(
        &self,
        scene: &Scene,
        pose: &Isometry<Camera, Base>,
        u: f64,
        v: f64,
    ) -> Option<f64> {
        let k = self.camera.intrinsics();
        let ray = Vector3::new((u - k.ppx) / k.fx, (v - k.ppy) / k.fy, 1.0);
        let length = ray.norm();
        let dir = pose.rotation() * (ray / length);
        scene
            .cast(&pose.translation(), &dir)
            .map(|(_, t)| t / length)
    }

    /// The camera model.
    pub fn model(&self) -> &CameraModel {
        &self.camera
    }

    /// The region of the depth image around `pixel` (clipped to the image).
    pub fn roi(&mut self, scene: &Scene, pose: &Isometry<Camera, Base>, pixel: Pixel) -> DepthRoi {
        let k = *self.camera.intrinsics();
        let half = (ROI_SIDE / 2) as i64;
        let clamp = |c: f64, n: u32| {
            (c.round() as i64 - half).clamp(0, i64::from(n) - i64::from(ROI_SIDE)) as u32
        };
        let (left, top) = (clamp(pixel.u, k.width), clamp(pixel.v, k.height));
        self.render(scene, pose, left, top, ROI_SIDE, ROI_SIDE)
    }

    /// The whole depth image.
    pub fn image(&mut self, scene: &Scene, pose: &Isometry<Camera, Base>) -> DepthRoi {
        let k = *self.camera.intrinsics();
        self.render(scene, pose, 0, 0, k.width, k.height)
    }

    /// The `width`×`height` region whose top-left pixel is (`left`, `top`).
    fn render(
        &mut self,
        scene: &Scene,
        pose: &Isometry<Camera, Base>,
        left: u32,
        top: u32,
        width: u32,
        height: u32,
    ) -> DepthRoi {
        // One ring more than the region, to find the edges.
        let (cols, rows) = (width as usize + 2, height as usize + 2);
        let truth: Vec<Option<f64>> = (0..cols * rows)
            .map(|i| {
                let (c, r) = ((i % cols) as f64 - 1.0, (i / cols) as f64 - 1.0);
                self.true_depth(scene, pose, f64::from(left) + c, f64::from(top) + r)
            })
            .collect();
        let mut data = Vec::with_capacity(width as usize * height as usize);
        for r in 1..rows - 1 {
            for c in 1..cols - 1 {
                let here = truth[r * cols + c];
                let edge = [(0, 1), (2, 1), (1, 0), (1, 2)].iter().any(|&(dr, dc)| {
                    match (here, truth[(r + dr - 1) * cols + c + dc - 1]) {
                        (Some(a), Some(b)) => (a - b).abs() > EDGE_M,
                        (a, b) => a.is_some() != b.is_some(),
                    }
                });
                let value = match here {
                    Some(_) if edge && chance(&mut self.rng, self.noise.depth_edge_hole_rate) => 0,
                    Some(z) => {
                        let noisy =
                            z + gaussian(&mut self.rng, self.noise.gaze.depth_rms_per_m2 * z * z);
                        (noisy / UNIT_M).round().clamp(0.0, f64::from(u16::MAX)) as u16
                    }
                    None => 0,
                };
                data.push(value);
            }
        }
        DepthRoi {
            left,
            top,
            width,
            height,
            data,
            unit_m: UNIT_M,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::{eye, rig};

    #[test]
    fn the_default_mode_is_640_by_360_every_tenth_gaze_sample() {
        let mode = ImageMode::default();
        let camera = mode.camera(&rig::camera()).unwrap();
        let k = camera.intrinsics();
        assert_eq!((k.width, k.height, k.fx, k.ppx), (640, 360, 322.5, 318.75));
        assert_eq!(mode.period(eye::RATE_HZ), Ok(10));
    }

    #[test]
    fn modes_that_do_not_fit_are_refused() {
        for decimation in [0, 3, 32, 1024] {
            let mode = ImageMode {
                decimation,
                rate_hz: 6.0,
            };
            assert!(
                matches!(mode.check(), Err(ImageModeError::Decimation { .. })),
                "{decimation}"
            );
        }
        for rate_hz in [0.0, -1.0, 61.0, f64::NAN, f64::INFINITY] {
            let mode = ImageMode {
                decimation: 2,
                rate_hz,
            };
            assert!(
                matches!(mode.check(), Err(ImageModeError::Rate { .. })),
                "{rate_hz}"
            );
        }
    }
}
