//! Context: which tracked object, and which part of it, a gaze sample is on.
//!
//! Detections arrive per camera frame (about 30 Hz), gaze much faster (60–200 Hz), each with
//! its own timestamps; a gaze sample is matched to the tracked frame nearest in time, within
//! `max_skew_s`. A box counts as gazed when the gaze lies in it or within `margin_px` of it
//! (gaze noise); a box that contains the gaze beats one whose margin only does, then
//! overlaps are resolved by the configured rule (smallest box, or nearest box centre), with
//! a tolerance so that float rounding decides nothing (see [`OVERLAP_TOLERANCE`]).

use std::cmp::Ordering;
use std::collections::VecDeque;

use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::detections::{Classified, DetectionFrame, LabelMap, classify};
use super::observation::Region;
use super::regions::RegionLayout;
use super::scene::ScenePixel;
use super::tracking::{Track, Tracker, TrackerConfig, TrackingError};

/// Two areas, or two centre distances, closer than this fraction of the larger are equal in
/// the overlap rule (boxes of one size placed apart differ in their computed areas by float
/// rounding only), so the next criterion decides.
pub const OVERLAP_TOLERANCE: f64 = 1e-6;

/// The order of two boxes under the gaze `p`, the gazed one first: a box containing the gaze
/// before one whose margin only does; then by the rule (the smaller area, or the nearer
/// centre), then by the other measure, each equal within [`OVERLAP_TOLERANCE`]; then the
/// older track (the lower id).
fn overlap_order(rule: OverlapRule, p: ScenePixel, a: &Track, b: &Track) -> Ordering {
    let area = (a.bbox.area(), b.bbox.area());
    let distance = (a.bbox.centre().distance(p), b.bbox.centre().distance(p));
    let (first, second) = match rule {
        OverlapRule::Smallest => (area, distance),
        OverlapRule::Nearest => (distance, area),
    };
    let tolerant = |x: f64, y: f64| {
        if (x - y).abs() <= OVERLAP_TOLERANCE * x.abs().max(y.abs()) {
            Ordering::Equal
        } else {
            x.total_cmp(&y)
        }
    };
    (!a.bbox.contains(p))
        .cmp(&!b.bbox.contains(p))
        .then_with(|| tolerant(first.0, first.1))
        .then_with(|| tolerant(second.0, second.1))
        .then_with(|| a.id.cmp(&b.id))
}

/// How many tracked frames are kept for matching gaze by time.
const FRAME_HISTORY: usize = 8;

/// Which of several boxes under the gaze is the gazed one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum OverlapRule {
    /// The box with the smallest area (a cup on the table: the cup).
    #[default]
    Smallest,
    /// The box whose centre is nearest the gaze.
    Nearest,
}

/// How gaze is put in context.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct ContextConfig {
    /// Detections below this detector confidence are ignored, 0..=1.
    pub min_detection_confidence: f64,
    /// Gaze up to this far outside a box still counts as on it, pixels.
    pub margin_px: f64,
    /// How overlapping boxes are resolved.
    pub overlap: OverlapRule,
    /// How a box is cut into parts, and which is the intent region.
    pub regions: RegionLayout,
    /// The largest time between a gaze sample and the detection frame it is matched to, s.
    pub max_skew_s: f64,
    /// Identity across frames.
    pub tracker: TrackerConfig,
}

impl Default for ContextConfig {
    fn default() -> Self {
        ContextConfig {
            min_detection_confidence: 0.5,
            margin_px: 8.0,
            overlap: OverlapRule::Smallest,
            regions: RegionLayout::default(),
            max_skew_s: 0.1,
            tracker: TrackerConfig::default(),
        }
    }
}

/// A context configuration with a number out of range.
#[derive(Clone, Copy, Debug, PartialEq, Error)]
#[error("`{0}` must be a finite number in range")]
pub struct ContextConfigError(pub &'static str);

impl ContextConfig {
    /// Checks that every number is usable.
    pub fn validate(&self) -> Result<(), ContextConfigError> {
        let non_negative = |v: f64| v >= 0.0 && v.is_finite();
        let checks = [
            (
                (0.0..=1.0).contains(&self.min_detection_confidence),
                "min_detection_confidence",
            ),
            (non_negative(self.margin_px), "margin_px"),
            (non_negative(self.max_skew_s), "max_skew_s"),
            (
                self.tracker.iou_threshold > 0.0 && self.tracker.iou_threshold <= 1.0,
                "tracker.iou_threshold",
            ),
            (non_negative(self.tracker.memory_s), "tracker.memory_s"),
        ];
        match checks.into_iter().find(|(ok, _)| !ok) {
            Some((_, name)) => Err(ContextConfigError(name)),
            None => Ok(()),
        }
    }
}

/// The object a gaze sample is on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GazeHit {
    /// The tracked object.
    pub track: Track,
    /// The part of its box.
    pub region: Region,
    /// True when that part is the intent region.
    pub on_intent: bool,
}

#[derive(Clone, Debug)]
struct TrackedFrame {
    time_s: f64,
    tracks: Vec<Track>,
}

/// Detections -> tracked objects, and gaze -> the object and part it is on.
#[derive(Clone, Debug)]
pub struct Context {
    config: ContextConfig,
    labels: LabelMap,
    tracker: Tracker,
    frames: VecDeque<TrackedFrame>,
}

impl Context {
    /// A context with no detections yet.
    pub fn new(config: ContextConfig, labels: LabelMap) -> Self {
        Context {
            config,
            labels,
            tracker: Tracker::new(config.tracker),
            frames: VecDeque::with_capacity(FRAME_HISTORY),
        }
    }

    /// The configuration.
    pub fn config(&self) -> &ContextConfig {
        &self.config
    }

    /// Takes one detector frame: classifies its labels, tracks the objects, and returns what
    /// was used and what was skipped (unknown labels, low confidence).
    pub fn on_detections(&mut self, frame: &DetectionFrame) -> Result<Classified, TrackingError> {
        let classified = classify(frame, &self.labels, self.config.min_detection_confidence);
        let tracks = self.tracker.update(frame.time_s, &classified.detections)?;
        // A frame stamped like the last one replaces it.
        let same_time = self.frames.back().is_some_and(|f| f.time_s == frame.time_s);
        let mut reused = if same_time {
            self.frames.pop_back().map(|f| f.tracks).unwrap_or_default()
        } else if self.frames.len() == FRAME_HISTORY {
            self.frames
                .pop_front()
                .map(|f| f.tracks)
                .unwrap_or_default()
        } else {
            Vec::new()
        };
        reused.clear();
        reused.extend_from_slice(tracks);
        self.frames.push_back(TrackedFrame {
            time_s: frame.time_s,
            tracks: reused,
        });
        Ok(classified)
    }

    /// The tracked objects of the frame nearest `time_s`, if one is within `max_skew_s`.
    pub fn tracks_at(&self, time_s: f64) -> Option<&[Track]> {
        let mut best: Option<(f64, &TrackedFrame)> = None;
        for frame in self.frames.iter().rev() {
            let skew = (frame.time_s - time_s).abs();
            match best {
                Some((best_skew, _)) if skew >= best_skew => break,
                _ => best = Some((skew, frame)),
            }
        }
        best.filter(|(skew, _)| *skew <= self.config.max_skew_s)
            .map(|(_, frame)| frame.tracks.as_slice())
    }

    /// The object and part that gaze at `p` at `time_s` is on, if any.
    pub fn look(&self, time_s: f64, p: ScenePixel) -> Option<GazeHit> {
        if !p.is_finite() {
            return None;
        }
        let tracks = self.tracks_at(time_s)?;
        let margin_px = self.config.margin_px;
        let rule = self.config.overlap;
        let track = tracks
            .iter()
            .filter(|t| t.bbox.contains_with_margin(p, margin_px))
            .min_by(|a, b| overlap_order(rule, p, a, b))?;
        let region = self.config.regions.region_of(&track.bbox, p);
        Some(GazeHit {
            track: *track,
            region,
            on_intent: region == self.config.regions.intent(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog::{AffordanceSet, ObjectClass, Objects, Shape};
    use crate::grammar::span::SourceFile;
    use crate::perception::detections::Detection;
    use crate::perception::scene::PixelBox;

    fn labels() -> LabelMap {
        let class = |name: &str, bits| ObjectClass {
            name: name.into(),
            affordances: AffordanceSet(bits),
            labels: vec![name.into()],
            shape: Shape::Sphere { radius_m: 0.05 },
            mass_kg: 0.1,
            span: SourceFile::new("objects.yaml", "").span(0, 0),
        };
        LabelMap::from_objects(&Objects {
            bits: Vec::new(),
            classes: vec![
                class("table", 0b01),
                class("cup", 0b11),
                class("bowl", 0b00),
            ],
            empty_hand: AffordanceSet(0b01),
        })
        .unwrap()
    }

    fn det(label: &str, x0: f64, y0: f64, x1: f64, y1: f64) -> Detection {
        Detection {
            bbox: PixelBox::new(x0, y0, x1, y1).unwrap(),
            label: label.into(),
            confidence: 0.9,
        }
    }

    fn frame(time_s: f64, detections: Vec<Detection>) -> DetectionFrame {
        DetectionFrame { time_s, detections }
    }

    fn scene(config: ContextConfig) -> Context {
        let mut c = Context::new(config, labels());
        c.on_detections(&frame(
            0.0,
            vec![
                det("table", 0.0, 300.0, 960.0, 720.0),
                det("cup", 400.0, 250.0, 460.0, 350.0),
                det("bowl", 440.0, 320.0, 600.0, 400.0),
            ],
        ))
        .unwrap();
        c
    }

    fn class_at(c: &Context, x: f64, y: f64) -> Option<(usize, Region)> {
        c.look(0.0, ScenePixel::new(x, y))
            .map(|h| (h.track.class.class.0, h.region))
    }

    #[test]
    fn the_smallest_box_wins_an_overlap() {
        let c = scene(ContextConfig::default());
        // Cup over table.
        assert_eq!(class_at(&c, 450.0, 340.0), Some((1, Region::Right)));
        // Cup (6000 px²) over bowl (12800 px²) over table.
        assert_eq!(class_at(&c, 445.0, 330.0), Some((1, Region::Right)));
        // Bowl over table.
        assert_eq!(class_at(&c, 590.0, 390.0), Some((2, Region::Right)));
        assert_eq!(class_at(&c, 100.0, 700.0), Some((0, Region::Left)));
        assert_eq!(class_at(&c, 100.0, 100.0), None);
    }

    #[test]
    fn the_nearest_centre_wins_when_configured() {
        let two = |overlap| {
            let mut c = Context::new(
                ContextConfig {
                    overlap,
                    ..ContextConfig::default()
                },
                labels(),
            );
            c.on_detections(&frame(
                0.0,
                vec![
                    det("cup", 0.0, 0.0, 100.0, 100.0),
                    det("bowl", 60.0, 0.0, 200.0, 100.0),
                ],
            ))
            .unwrap();
            c
        };
        let nearest = two(OverlapRule::Nearest);
        // Cup centre (50, 50), bowl centre (130, 50).
        assert_eq!(class_at(&nearest, 70.0, 50.0), Some((1, Region::Right)));
        assert_eq!(class_at(&nearest, 95.0, 50.0), Some((2, Region::Left)));
        let smallest = two(OverlapRule::Smallest);
        assert_eq!(class_at(&smallest, 95.0, 50.0), Some((1, Region::Right)));
    }

    #[test]
    fn boxes_of_one_size_are_not_told_apart_by_rounding() {
        let mut c = Context::new(ContextConfig::default(), labels());
        // Both 100 × 100 px; computed, the cup's area is 9999.999999999998 px², the bowl's
        // 10000. The gaze is nearer the bowl's centre: equal areas, the nearer centre wins.
        c.on_detections(&frame(
            0.0,
            vec![
                det("cup", 60.2, 0.0, 160.2, 100.0),
                det("bowl", 0.1, 0.0, 100.1, 100.0),
            ],
        ))
        .unwrap();
        let (cup, bowl) = (
            PixelBox::new(60.2, 0.0, 160.2, 100.0),
            PixelBox::new(0.1, 0.0, 100.1, 100.0),
        );
        assert!(cup.unwrap().area() < bowl.unwrap().area());
        assert_eq!(class_at(&c, 65.0, 50.0), Some((2, Region::Middle)));
        assert_eq!(class_at(&c, 95.0, 50.0), Some((1, Region::Middle)));
    }

    #[test]
    fn a_frame_stamped_like_the_last_is_taken_after_it() {
        let mut c = Context::new(ContextConfig::default(), labels());
        c.on_detections(&frame(1.0, vec![det("cup", 0.0, 0.0, 100.0, 100.0)]))
            .unwrap();
        c.on_detections(&frame(1.0, vec![det("cup", 20.0, 0.0, 120.0, 100.0)]))
            .unwrap();
        // The cup's box is the later frame's.
        let hit = c.look(1.0, ScenePixel::new(115.0, 50.0)).unwrap();
        assert_eq!(hit.track.bbox.x_min(), 20.0);
        assert!(c.on_detections(&frame(0.9, vec![])).is_err());
    }

    #[test]
    fn the_margin_catches_noisy_gaze_but_a_real_hit_beats_it() {
        let c = scene(ContextConfig::default());
        // 5 px right of the cup, above the table and bowl: the cup, its right part.
        assert_eq!(class_at(&c, 465.0, 260.0), Some((1, Region::Right)));
        // 9 px: outside the margin.
        assert_eq!(class_at(&c, 469.0, 260.0), None);
        // 5 px below the cup but inside the table: the table contains the gaze, it wins.
        assert_eq!(class_at(&c, 410.0, 355.0), Some((0, Region::Middle)));
    }

    #[test]
    fn gaze_is_matched_to_the_nearest_frame_in_time() {
        let mut c = Context::new(ContextConfig::default(), labels());
        c.on_detections(&frame(1.0, vec![det("cup", 0.0, 0.0, 30.0, 30.0)]))
            .unwrap();
        c.on_detections(&frame(1.033, vec![det("bowl", 100.0, 0.0, 130.0, 30.0)]))
            .unwrap();
        let at = |t| c.look(t, ScenePixel::new(25.0, 10.0)).map(|h| h.track.id);
        // Near the first frame: the cup; near the second: the cup is only remembered at its
        // old place, still the same track.
        assert_eq!(at(1.01), Some(1));
        assert_eq!(at(1.03), Some(1));
        // The bowl exists only from the second frame on.
        let bowl = |t| c.look(t, ScenePixel::new(125.0, 10.0)).map(|h| h.track.id);
        assert_eq!(bowl(1.01), None);
        assert_eq!(bowl(1.02), Some(2));
        // Too far from any frame: nothing.
        assert_eq!(bowl(1.2), None);
        assert_eq!(at(0.8), None);
    }

    #[test]
    fn unknown_labels_are_reported_not_tracked() {
        let mut c = Context::new(ContextConfig::default(), labels());
        let classified = c
            .on_detections(&frame(0.0, vec![det("spoon", 0.0, 0.0, 30.0, 30.0)]))
            .unwrap();
        assert_eq!(classified.unknown_labels(), vec!["spoon"]);
        assert_eq!(c.look(0.0, ScenePixel::new(10.0, 10.0)), None);
        assert_eq!(c.look(0.0, ScenePixel::new(f64::NAN, 10.0)), None);
    }
}
