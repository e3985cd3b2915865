//! Pupil Labs Core gaze messages, without I/O: a message of two frames, the topic (e.g.
//! `gaze.3d.01.`) and a msgpack map with at least `norm_pos` (two numbers 0..1, origin at
//! the bottom left of the scene image), `confidence` (0..1) and `timestamp` (seconds on
//! Pupil's clock). Other keys (`gaze_point_3d`, `base_data`, ...) are ignored.

use serde::Deserialize;
use thiserror::Error;

use super::sample::GazeSample;
use crate::perception::scene::{ScenePixel, SceneSize};

/// The topic prefix of gaze data.
pub const GAZE_TOPIC: &str = "gaze.";

/// A Pupil message that is not a usable gaze sample.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum DatumError {
    /// Gaze messages have exactly two frames.
    #[error("expected 2 frames (topic, payload), got {0}")]
    FrameCount(usize),
    /// The topic is not UTF-8 or not a gaze topic.
    #[error("not a gaze topic: {0:?}")]
    Topic(String),
    /// The payload is not a msgpack map with the gaze fields.
    #[error("bad gaze payload: {0}")]
    Payload(String),
    /// A number is NaN or infinite.
    #[error("gaze datum has a non-finite number")]
    NotFinite,
    /// The confidence is outside 0..=1.
    #[error("gaze confidence {0} is outside 0..=1")]
    Confidence(f64),
}

#[derive(Deserialize)]
struct Datum {
    norm_pos: (f64, f64),
    confidence: f64,
    timestamp: f64,
}

/// How Pupil's normalised positions and clock map to scene pixels and the session clock.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PupilMapping {
    /// The scene camera's image size.
    pub scene: SceneSize,
    /// Session time minus Pupil time, seconds.
    pub clock_offset_s: f64,
}

impl PupilMapping {
    /// Scene pixel of a normalised position (0..1, origin bottom left, y up).
    pub fn pixel(&self, norm_x: f64, norm_y: f64) -> ScenePixel {
        ScenePixel::new(
            norm_x * self.scene.width_px,
            (1.0 - norm_y) * self.scene.height_px,
        )
    }

    /// The gaze sample of one message (`frames` = topic, payload).
    pub fn parse(&self, frames: &[Vec<u8>]) -> Result<GazeSample, DatumError> {
        let [topic, payload] = frames else {
            return Err(DatumError::FrameCount(frames.len()));
        };
        match std::str::from_utf8(topic) {
            Ok(t) if t.starts_with(GAZE_TOPIC) => {}
            _ => {
                return Err(DatumError::Topic(
                    String::from_utf8_lossy(topic).into_owned(),
                ));
            }
        }
        let datum: Datum =
            rmp_serde::from_slice(payload).map_err(|e| DatumError::Payload(e.to_string()))?;
        let (x, y) = datum.norm_pos;
        if ![x, y, datum.confidence, datum.timestamp]
            .iter()
            .all(|v| v.is_finite())
        {
            return Err(DatumError::NotFinite);
        }
        if !(0.0..=1.0).contains(&datum.confidence) {
            return Err(DatumError::Confidence(datum.confidence));
        }
        let sample = GazeSample {
            time_s: datum.timestamp + self.clock_offset_s,
            pixel: self.pixel(x, y),
            confidence: datum.confidence,
        };
        if !sample.is_well_formed() {
            return Err(DatumError::NotFinite);
        }
        Ok(sample)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Serialize;

    fn mapping() -> PupilMapping {
        PupilMapping {
            scene: SceneSize {
                width_px: 1280.0,
                height_px: 720.0,
            },
            clock_offset_s: -100.0,
        }
    }

    #[derive(Serialize)]
    struct Full {
        topic: &'static str,
        norm_pos: [f64; 2],
        confidence: f64,
        timestamp: f64,
        gaze_point_3d: [f64; 3],
    }

    fn message(topic: &str, payload: Vec<u8>) -> Vec<Vec<u8>> {
        vec![topic.as_bytes().to_vec(), payload]
    }

    #[test]
    fn a_documented_datum_maps_to_scene_pixels() {
        let payload = rmp_serde::to_vec_named(&Full {
            topic: "gaze.3d.01.",
            norm_pos: [0.25, 0.75],
            confidence: 0.9,
            timestamp: 123.5,
            gaze_point_3d: [10.0, 20.0, 500.0],
        })
        .unwrap();
        let s = mapping().parse(&message("gaze.3d.01.", payload)).unwrap();
        assert_eq!(s.pixel, ScenePixel::new(320.0, 180.0));
        assert_eq!(s.confidence, 0.9);
        assert_eq!(s.time_s, 23.5);
    }

    #[test]
    fn bad_messages_are_typed_errors() {
        let good = rmp_serde::to_vec_named(&Full {
            topic: "gaze.2d.0.",
            norm_pos: [0.5, 0.5],
            confidence: 0.9,
            timestamp: 1.0,
            gaze_point_3d: [0.0; 3],
        })
        .unwrap();
        let m = mapping();
        assert_eq!(
            m.parse(std::slice::from_ref(&good)),
            Err(DatumError::FrameCount(1))
        );
        assert!(matches!(
            m.parse(&message("pupil.0.", good.clone())),
            Err(DatumError::Topic(_))
        ));
        assert!(matches!(
            m.parse(&message("gaze.", good[..good.len() / 2].to_vec())),
            Err(DatumError::Payload(_))
        ));
        assert!(matches!(
            m.parse(&message("gaze.", b"\xc1garbage".to_vec())),
            Err(DatumError::Payload(_))
        ));
        let nan = rmp_serde::to_vec_named(&Full {
            topic: "gaze.",
            norm_pos: [f64::NAN, 0.5],
            confidence: 0.9,
            timestamp: 1.0,
            gaze_point_3d: [0.0; 3],
        })
        .unwrap();
        assert_eq!(m.parse(&message("gaze.", nan)), Err(DatumError::NotFinite));
        let sure = rmp_serde::to_vec_named(&Full {
            topic: "gaze.",
            norm_pos: [0.5, 0.5],
            confidence: 1.5,
            timestamp: 1.0,
            gaze_point_3d: [0.0; 3],
        })
        .unwrap();
        assert_eq!(
            m.parse(&message("gaze.", sure)),
            Err(DatumError::Confidence(1.5))
        );
    }
}
