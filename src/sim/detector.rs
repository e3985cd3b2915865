//! The simulated object detector on the scene image: each object's bounding box projected
//! into the camera, the table's visible extent, edge jitter, misses and rare label errors,
//! at about 10 Hz (the paper's pipeline rate).

use rand::RngExt;
use rand_pcg::Pcg64;

use super::noise::{Noise, chance, gaussian};
use super::scene::{Scene, Solid, Thing};
use crate::perception::camera::CameraModel;
use crate::perception::detections::{Detection, DetectionFrame};
use crate::perception::frames::{Base, Camera, Isometry, Point3};
use crate::perception::scene::PixelBox;

/// Frame rate, hertz.
pub const RATE_HZ: f64 = 10.0;
/// Pixels between the rays that find the table's extent.
const TABLE_STEP_PX: f64 = 32.0;

/// The detector.
#[derive(Clone, Debug)]
pub struct SimDetector {
    noise: Noise,
    camera: CameraModel,
    rng: Pcg64,
}

impl SimDetector {
    /// A detector with its own noise stream.
    pub fn new(noise: Noise, camera: CameraModel, rng: Pcg64) -> Self {
        SimDetector { noise, camera, rng }
    }

    /// The frame captured at `time_s` with the camera at `pose`.
    pub fn frame(
        &mut self,
        time_s: f64,
        scene: &Scene,
        pose: &Isometry<Camera, Base>,
    ) -> DetectionFrame {
        let labels: Vec<&str> = scene.things.iter().map(|t| t.label.as_str()).collect();
        let mut detections = Vec::new();
        let boxes = scene
            .things
            .iter()
            .map(|t| outline_box(&self.camera, &t.solid, pose))
            .chain(std::iter::once(self.table_box(scene, pose)));
        let things: Vec<&Thing> = scene
            .things
            .iter()
            .chain(std::iter::once(&scene.table))
            .collect();
        for (thing, bbox) in things.iter().zip(boxes.collect::<Vec<_>>()) {
            let Some([x0, y0, x1, y1]) = bbox else {
                continue;
            };
            if chance(&mut self.rng, self.noise.miss_rate) {
                continue;
            }
            let j = self.noise.box_jitter_px;
            let jittered = [x0, y0, x1, y1].map(|c| c + gaussian(&mut self.rng, j));
            let Ok(bbox) = self.clip(jittered) else {
                continue;
            };
            let mut label = thing.label.clone();
            if !labels.is_empty() && chance(&mut self.rng, self.noise.label_error_rate) {
                label = labels[self.rng.random_range(0..labels.len())].to_string();
            }
            let confidence = 0.9 - self.rng.random_range(0.0..0.15) * f64::from(u8::from(j > 0.0));
            detections.push(Detection {
                bbox,
                label,
                confidence,
            });
        }
        DetectionFrame { time_s, detections }
    }

    fn clip(
        &self,
        [x0, y0, x1, y1]: [f64; 4],
    ) -> Result<PixelBox, crate::perception::scene::BoxError> {
        let k = self.camera.intrinsics();
        let (w, h) = (f64::from(k.width), f64::from(k.height));
        PixelBox::new(
            x0.clamp(0.0, w),
            y0.clamp(0.0, h),
            x1.clamp(0.0, w),
            y1.clamp(0.0, h),
        )
    }

    /// The extent of the image where rays meet the table top.
    fn table_box(&self, scene: &Scene, pose: &Isometry<Camera, Base>) -> Option<[f64; 4]> {
        let k = self.camera.intrinsics();
        let mut b = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        let (cols, rows) = (
            (f64::from(k.width) / TABLE_STEP_PX) as u32,
            (f64::from(k.height) / TABLE_STEP_PX) as u32,
        );
        for r in 0..=rows {
            for c in 0..=cols {
                let (x, y) = (f64::from(c) * TABLE_STEP_PX, f64::from(r) * TABLE_STEP_PX);
                let ray =
                    nalgebra::Vector3::new((x - 0.5 - k.ppx) / k.fx, (y - 0.5 - k.ppy) / k.fy, 1.0)
                        .normalize();
                if scene
                    .table
                    .solid
                    .hit(&pose.translation(), &(pose.rotation() * ray))
                    .is_some()
                {
                    b = [b[0].min(x), b[1].min(y), b[2].max(x), b[3].max(y)];
                }
            }
        }
        b[0].is_finite().then_some(b)
    }
}

/// The box around a solid's outline in the scene image (scene coordinates, before clipping),
/// if every outline point is in front of the camera.
pub fn outline_box(
    camera: &CameraModel,
    solid: &Solid,
    pose: &Isometry<Camera, Base>,
) -> Option<[f64; 4]> {
    let to_camera = pose.inverse();
    let mut b = [
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    ];
    for point in solid.outline(&pose.translation()) {
        let p = to_camera.transform(&Point3::<Base>::from_vector(point));
        let px = camera.project(&p).ok()?;
        b = [
            b[0].min(px.u + 0.5),
            b[1].min(px.v + 0.5),
            b[2].max(px.u + 0.5),
            b[3].max(px.v + 0.5),
        ];
    }
    Some(b)
}
