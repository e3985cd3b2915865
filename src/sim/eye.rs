//! The simulated eye tracker: 60 Hz gaze samples already mapped to the depth image, as the
//! paper's calibration maps them. The gaze ray starts at the tracker's origin (not the depth
//! camera's lens), carries the participant's constant angular error, sample noise, extra
//! error when the eyes look up, low-confidence outliers and blinks; the map to the depth
//! image is exact on the calibration board's plane (parallax elsewhere) and carries the
//! participant's three-point calibration error.

use nalgebra::Vector3;
use rand::RngExt;
use rand_pcg::Pcg64;

use super::budget::{BOARD_DISTANCE_M, Participant};
use super::noise::{Noise, chance, gaussian};
use crate::perception::camera::{CameraModel, Pixel};
use crate::perception::eyetracker::GazeSample;
use crate::perception::frames::{Base, Camera, Isometry, Point3};
use crate::perception::scene::ScenePixel;

/// Sampling rate, hertz (SMI ETG 2W).
pub const RATE_HZ: f64 = 60.0;
/// How long a blink lasts, seconds.
const BLINK_S: f64 = 0.15;
/// The confidence of a good sample and of a low-confidence one.
const CONFIDENCE: [f64; 2] = [0.95, 0.3];

/// One subject's eyes behind the tracker.
#[derive(Clone, Debug)]
pub struct SimEyeTracker {
    noise: Noise,
    camera: CameraModel,
    participant: Participant,
    rng: Pcg64,
    next_blink_s: f64,
    last: ScenePixel,
}

impl SimEyeTracker {
    /// A tracker for `participant`, its sample noise drawn from `rng`'s stream.
    pub fn new(
        noise: Noise,
        camera: CameraModel,
        participant: Participant,
        mut rng: Pcg64,
    ) -> Self {
        let next_blink_s = next_blink(&mut rng, &noise, 0.0);
        let k = camera.intrinsics();
        SimEyeTracker {
            noise,
            camera,
            participant,
            rng,
            next_blink_s,
            last: ScenePixel::new(k.ppx + 0.5, k.ppy + 0.5),
        }
    }

    /// The participant's constant angular error (horizontal, vertical), radians.
    pub fn bias_rad(&self) -> [f64; 2] {
        self.participant.bias_rad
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
        let b = &self.noise.gaze;
        let origin = Vector3::from(b.gaze_origin_m);
        let ray: Vector3<f64> = camera.inverse().transform(target).coords - origin;
        let z = ray.z.max(1e-6);
        let (mut ax, mut ay) = ((ray.x / z).atan(), (ray.y / z).atan());
        let up = (-ay).max(0.0);
        let jitter_v = b.eye_jitter_rad * (1.0 + 10.0 * b.eye_upward_gain * up);
        let [bias_x, bias_y] = self.participant.bias_rad;
        ax += bias_x + gaussian(&mut self.rng, b.eye_jitter_rad);
        ay += bias_y + b.eye_upward_gain * up + gaussian(&mut self.rng, jitter_v);
        let low = chance(&mut self.rng, self.noise.low_confidence_rate);
        if low {
            ax += gaussian(&mut self.rng, b.eye_outlier_rad);
            ay += gaussian(&mut self.rng, b.eye_outlier_rad);
        }
        // The map was calibrated on the board: it sends the measured ray to where its point
        // at the board's distance appears in the depth image.
        let measured = Vector3::new(ax.tan(), ay.tan(), 1.0);
        let on_board = origin + measured * (BOARD_DISTANCE_M - origin.z);
        let k = self.camera.intrinsics();
        let mapped = Pixel::new(
            k.ppx + k.fx * on_board.x / on_board.z,
            k.ppy + k.fy * on_board.y / on_board.z,
        );
        let pixel = self.participant.calibration.apply(mapped).unwrap_or(mapped);
        self.last = ScenePixel::new(pixel.u + 0.5, pixel.v + 0.5);
        GazeSample {
            time_s,
            pixel: self.last,
            confidence: CONFIDENCE[usize::from(low)],
        }
    }
}

fn next_blink(rng: &mut Pcg64, noise: &Noise, now_s: f64) -> f64 {
    if noise.blink_interval_s <= 0.0 {
        return f64::INFINITY;
    }
    now_s + noise.blink_interval_s * rng.random_range(0.5..1.5)
}
