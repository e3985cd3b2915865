//! The simulated depth camera: depth by casting rays onto the scene's shapes, z-depth
//! noise growing with the square of the distance, holes at depth edges, 1 mm units.

use nalgebra::Vector3;
use rand_pcg::Pcg64;

use super::noise::{Noise, chance, gaussian};
use super::scene::Scene;
use crate::perception::camera::{CameraModel, Pixel};
use crate::perception::frames::{Base, Camera, Isometry};
use crate::session::DepthRoi;

/// Side of the region streamed around the gaze pixel, pixels.
pub const ROI_SIDE: u32 = 5;
/// A depth jump between neighbours above this is an edge, metres.
const EDGE_M: f64 = 0.03;
/// Metres per depth count (RealSense default).
const UNIT_M: f64 = 0.001;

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

    /// The region of the depth image around `pixel` (clipped to the image).
    pub fn roi(&mut self, scene: &Scene, pose: &Isometry<Camera, Base>, pixel: Pixel) -> DepthRoi {
        let k = *self.camera.intrinsics();
        let half = (ROI_SIDE / 2) as i64;
        let clamp = |c: f64, n: u32| {
            (c.round() as i64 - half).clamp(0, i64::from(n) - i64::from(ROI_SIDE)) as u32
        };
        let (left, top) = (clamp(pixel.u, k.width), clamp(pixel.v, k.height));
        // One ring more than the region, to find the edges.
        let side = ROI_SIDE as usize + 2;
        let truth: Vec<Option<f64>> = (0..side * side)
            .map(|i| {
                let (c, r) = ((i % side) as f64 - 1.0, (i / side) as f64 - 1.0);
                self.true_depth(scene, pose, f64::from(left) + c, f64::from(top) + r)
            })
            .collect();
        let mut data = Vec::with_capacity((ROI_SIDE * ROI_SIDE) as usize);
        for r in 1..side - 1 {
            for c in 1..side - 1 {
                let here = truth[r * side + c];
                let edge = [(0, 1), (2, 1), (1, 0), (1, 2)].iter().any(|&(dr, dc)| {
                    match (here, truth[(r + dr - 1) * side + c + dc - 1]) {
                        (Some(a), Some(b)) => (a - b).abs() > EDGE_M,
                        (a, b) => a.is_some() != b.is_some(),
                    }
                });
                let value = match here {
                    Some(_) if edge && chance(&mut self.rng, self.noise.depth_edge_hole_rate) => 0,
                    Some(z) => {
                        let noisy =
                            z + gaussian(&mut self.rng, self.noise.depth_rms_per_m2 * z * z);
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
            width: ROI_SIDE,
            height: ROI_SIDE,
            data,
            unit_m: UNIT_M,
        }
    }
}
