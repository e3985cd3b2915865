//! Object detections on the scene image and their classes in the catalogue.
//!
//! A detector reports, per camera frame, boxes with a label and a confidence. Labels map to
//! object classes (and so affordances) through `objects.yaml`; a label no class claims is
//! reported back, never guessed.

use std::collections::HashMap;

use thiserror::Error;

use crate::catalog::{AffordanceSet, ClassId, Objects};

use super::scene::PixelBox;

/// One box from the detector.
#[derive(Clone, Debug, PartialEq)]
pub struct Detection {
    /// Where the object is on the scene image.
    pub bbox: PixelBox,
    /// The detector's label, e.g. `cup`.
    pub label: String,
    /// The detector's confidence, 0..=1.
    pub confidence: f64,
}

/// All boxes the detector found on one camera frame.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct DetectionFrame {
    /// Capture time of the camera frame, seconds on the session clock.
    pub time_s: f64,
    /// The boxes.
    pub detections: Vec<Detection>,
}

/// An object class as the perception layer needs it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ClassInfo {
    /// Its index in the catalogue.
    pub class: ClassId,
    /// Its affordance bits.
    pub affordances: AffordanceSet,
}

/// A label claimed by two classes of the catalogue.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("detector label `{label}` is claimed by classes `{first}` and `{second}`")]
pub struct DuplicateLabel {
    /// The label.
    pub label: String,
    /// The first class that claims it.
    pub first: String,
    /// The second class that claims it.
    pub second: String,
}

/// Detector label -> object class, built from `objects.yaml`.
#[derive(Clone, Debug, Default)]
pub struct LabelMap {
    by_label: HashMap<String, ClassInfo>,
}

impl LabelMap {
    /// The map of every label of every class; a label claimed twice is an error.
    pub fn from_objects(objects: &Objects) -> Result<Self, DuplicateLabel> {
        let mut by_label = HashMap::new();
        for (index, class) in objects.classes.iter().enumerate() {
            let info = ClassInfo {
                class: ClassId(index),
                affordances: class.affordances,
            };
            for label in &class.labels {
                if let Some(previous) = by_label.insert(label.clone(), info) {
                    return Err(DuplicateLabel {
                        label: label.clone(),
                        first: objects.classes[previous.class.0].name.clone(),
                        second: class.name.clone(),
                    });
                }
            }
        }
        Ok(LabelMap { by_label })
    }

    /// The class of a detector label, if the catalogue declares it.
    pub fn class_of(&self, label: &str) -> Option<ClassInfo> {
        self.by_label.get(label).copied()
    }
}

/// A detection whose label is a known class.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClassifiedDetection {
    /// Where the object is.
    pub bbox: PixelBox,
    /// Its class.
    pub class: ClassInfo,
    /// The detector's confidence, 0..=1.
    pub confidence: f64,
}

/// Why a detection was left out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SkipReason {
    /// No class in `objects.yaml` has this label.
    UnknownLabel,
    /// The confidence is below the configured minimum.
    LowConfidence,
    /// The confidence is not a number in 0..=1.
    BadConfidence,
}

/// A detection that was left out, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct SkippedDetection {
    /// Its index in the frame.
    pub index: usize,
    /// Its label.
    pub label: String,
    /// Why it was left out.
    pub reason: SkipReason,
}

/// A frame's detections split into usable ones and skipped ones.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Classified {
    /// Detections with a known class and enough confidence, in frame order.
    pub detections: Vec<ClassifiedDetection>,
    /// Everything else, with the reason.
    pub skipped: Vec<SkippedDetection>,
}

impl Classified {
    /// Labels that no class declares, each once, in order of first appearance.
    pub fn unknown_labels(&self) -> Vec<&str> {
        let mut labels: Vec<&str> = Vec::new();
        for s in &self.skipped {
            if s.reason == SkipReason::UnknownLabel && !labels.contains(&s.label.as_str()) {
                labels.push(&s.label);
            }
        }
        labels
    }
}

/// Maps a frame's labels to classes, keeping detections at or above `min_confidence`.
pub fn classify(frame: &DetectionFrame, labels: &LabelMap, min_confidence: f64) -> Classified {
    let mut out = Classified::default();
    for (index, d) in frame.detections.iter().enumerate() {
        let skip = |reason| SkippedDetection {
            index,
            label: d.label.clone(),
            reason,
        };
        if !(0.0..=1.0).contains(&d.confidence) {
            out.skipped.push(skip(SkipReason::BadConfidence));
        } else if d.confidence < min_confidence {
            out.skipped.push(skip(SkipReason::LowConfidence));
        } else if let Some(class) = labels.class_of(&d.label) {
            out.detections.push(ClassifiedDetection {
                bbox: d.bbox,
                class,
                confidence: d.confidence,
            });
        } else {
            out.skipped.push(skip(SkipReason::UnknownLabel));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog::{ObjectClass, Shape};
    use crate::grammar::span::SourceFile;

    fn class(name: &str, bits: u32, labels: &[&str]) -> ObjectClass {
        ObjectClass {
            name: name.into(),
            affordances: AffordanceSet(bits),
            labels: labels.iter().map(|l| l.to_string()).collect(),
            shape: Shape::Sphere { radius_m: 0.04 },
            mass_kg: 0.1,
            span: SourceFile::new("objects.yaml", "").span(0, 0),
        }
    }

    fn objects(classes: Vec<ObjectClass>) -> Objects {
        Objects {
            bits: Vec::new(),
            classes,
            empty_hand: AffordanceSet(0),
        }
    }

    fn detection(label: &str, confidence: f64) -> Detection {
        Detection {
            bbox: PixelBox::new(0.0, 0.0, 10.0, 10.0).unwrap(),
            label: label.into(),
            confidence,
        }
    }

    #[test]
    fn labels_map_to_classes_and_unknown_ones_are_reported() {
        let map = LabelMap::from_objects(&objects(vec![
            class("cup", 0b11, &["cup", "mug"]),
            class("apple", 0b10, &["apple"]),
        ]))
        .unwrap();
        let frame = DetectionFrame {
            time_s: 1.0,
            detections: vec![
                detection("mug", 0.9),
                detection("pear", 0.9),
                detection("apple", 0.2),
                detection("apple", f64::NAN),
                detection("pear", 0.8),
                detection("apple", 0.7),
            ],
        };
        let c = classify(&frame, &map, 0.5);
        let classes: Vec<_> = c.detections.iter().map(|d| d.class.class).collect();
        assert_eq!(classes, vec![ClassId(0), ClassId(1)]);
        assert_eq!(c.detections[0].class.affordances, AffordanceSet(0b11));
        let reasons: Vec<_> = c.skipped.iter().map(|s| (s.index, s.reason)).collect();
        assert_eq!(
            reasons,
            vec![
                (1, SkipReason::UnknownLabel),
                (2, SkipReason::LowConfidence),
                (3, SkipReason::BadConfidence),
                (4, SkipReason::UnknownLabel),
            ]
        );
        assert_eq!(c.unknown_labels(), vec!["pear"]);
    }

    #[test]
    fn a_label_claimed_twice_is_an_error() {
        let err = LabelMap::from_objects(&objects(vec![
            class("cup", 0b11, &["cup"]),
            class("mug", 0b11, &["cup"]),
        ]))
        .unwrap_err();
        assert_eq!(err.label, "cup");
        assert_eq!((err.first.as_str(), err.second.as_str()), ("cup", "mug"));
    }
}
