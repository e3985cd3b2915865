//! The simulated eye tracker: 60 Hz gaze samples on the scene image of the glasses, with a
//! constant per-subject angular bias, sample noise, extra error when looking up, blinks and
//! low-confidence samples.

use nalgebra::Vector3;
use rand::RngExt;
use rand_pcg::Pcg64;

use super::noise::{Noise, chance, gaussian};
use crate::perception::camera::CameraModel;
use crate::perception::eyetracker::GazeSample;
use crate::perception::frames::{Base, Camera, Isometry, Point3};
use crate::perception::scene::ScenePixel;

/// Sampling rate, hertz (SMI ETG 2W).
pub const RATE_HZ: f64 = 60.0;
/// How long a blink lasts, seconds.
const BLINK_S: f64 = 0.15;

/// One subject's eyes behind the tracker.
#[derive(Clone, Debug)]
pub struct SimEyeTracker {
    noise: Noise,
    camera: CameraModel,
    rng: Pcg64,
    bias_rad: [f64; 2],
    next_blink_s: f64,
    last: ScenePixel,
}

impl SimEyeTracker {
    /// A tracker for one subject; the subject's bias is drawn from `rng`'s stream.
    pub fn new(noise: Noise, camera: CameraModel, mut rng: Pcg64) -> Self {
        let bias_rad = [
            gaussian(&mut rng, noise.gaze_bias_rad),
            gaussian(&mut rng, noise.gaze_bias_rad),
        ];
        let next_blink_s = next_blink(&mut rng, &noise, 0.0);
        let k = camera.intrinsics();
        SimEyeTracker {
            noise,
            camera,
            rng,
            bias_rad,
            next_blink_s,
            last: ScenePixel::new(k.ppx + 0.5, k.ppy + 0.5),
        }
    }

    /// The subject's constant angular error (horizontal, vertical), radians.
    pub fn bias_rad(&self) -> [f64; 2] {
        self.bias_rad
    }

    /// The sample at `time_s` of the user fixating `target` with the camera at `camera`.
    pub fn sample(
        &mut self,
        time_s: f64,
        target: &Point3<Base>,
        camera: &Isometry<Camera, Base>,
    ) -> GazeSample {
        if time_s >= self.next_blink_s {
            if time_s < self.next_blink_s + BLINK_S {
                return GazeSample {
                    time_s,
                    pixel: self.last,
                    confidence: 0.0,
                };
            }
            self.next_blink_s = next_blink(&mut self.rng, &self.noise, time_s);
        }
        let p: Vector3<f64> = camera.inverse().transform(target).coords;
        let z = p.z.max(1e-6);
        let (mut ax, mut ay) = ((p.x / z).atan(), (p.y / z).atan());
        let up = (-ay).max(0.0);
        let n = &self.noise;
        let jitter_v = n.gaze_jitter_rad * (1.0 + 10.0 * n.gaze_upward_gain * up);
        ax += self.bias_rad[0] + gaussian(&mut self.rng, n.gaze_jitter_rad);
        ay += self.bias_rad[1] + n.gaze_upward_gain * up + gaussian(&mut self.rng, jitter_v);
        let mut confidence = 0.95;
        if chance(&mut self.rng, n.low_confidence_rate) {
            confidence = 0.3;
            ax += gaussian(&mut self.rng, 2_f64.to_radians());
            ay += gaussian(&mut self.rng, 2_f64.to_radians());
        }
        let k = self.camera.intrinsics();
        let pixel = ScenePixel::new(k.ppx + 0.5 + k.fx * ax.tan(), k.ppy + 0.5 + k.fy * ay.tan());
        self.last = pixel;
        GazeSample {
            time_s,
            pixel,
            confidence,
        }
    }
}

fn next_blink(rng: &mut Pcg64, noise: &Noise, now_s: f64) -> f64 {
    if noise.blink_interval_s <= 0.0 {
        return f64::INFINITY;
    }
    now_s + noise.blink_interval_s * rng.random_range(0.5..1.5)
}
