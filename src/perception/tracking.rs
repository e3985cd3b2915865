//! Object identity across detector frames: greedy IoU association with a short memory.
//!
//! A box that the detector drops for a frame or two keeps its track (at its last position)
//! for `memory_s`, so the user's dwell on it is not reset by a flickering detector.

use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::detections::{ClassInfo, ClassifiedDetection};
use super::scene::PixelBox;

/// How detections are associated with tracks.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrackerConfig {
    /// Smallest IoU for a detection to continue a track of the same class.
    pub iou_threshold: f64,
    /// How long a track outlives its last detection, seconds.
    pub memory_s: f64,
}

impl Default for TrackerConfig {
    fn default() -> Self {
        TrackerConfig {
            iou_threshold: 0.3,
            memory_s: 0.1,
        }
    }
}

/// A tracked object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Track {
    /// Stable identity, unique for the tracker's life (counts from 1).
    pub id: u64,
    /// Its class.
    pub class: ClassInfo,
    /// Its latest box.
    pub bbox: PixelBox,
    /// Time of the frame that last detected it, seconds.
    pub last_seen_s: f64,
}

/// A frame the tracker cannot use.
#[derive(Clone, Copy, Debug, PartialEq, Error)]
pub enum TrackingError {
    /// The frame time is NaN or infinite.
    #[error("detection frame time {0} s is not finite")]
    TimeNotFinite(f64),
    /// The frame is older than the last one.
    #[error("detection frame at {time_s} s is older than the previous frame at {previous_s} s")]
    OutOfOrder {
        /// This frame's time.
        time_s: f64,
        /// The previous frame's time.
        previous_s: f64,
    },
}

/// Keeps object identities across frames.
#[derive(Clone, Debug)]
pub struct Tracker {
    config: TrackerConfig,
    tracks: Vec<Track>,
    next_id: u64,
    last_time_s: Option<f64>,
    /// Scratch, kept to avoid reallocating: candidate (iou, track, detection) pairs and
    /// which tracks and detections are matched.
    pairs: Vec<(f64, usize, usize)>,
    track_taken: Vec<bool>,
    detection_taken: Vec<bool>,
}

impl Tracker {
    /// A tracker with no tracks.
    pub fn new(config: TrackerConfig) -> Self {
        Tracker {
            config,
            tracks: Vec::new(),
            next_id: 1,
            last_time_s: None,
            pairs: Vec::new(),
            track_taken: Vec::new(),
            detection_taken: Vec::new(),
        }
    }

    /// The live tracks (detected now or within the memory).
    pub fn tracks(&self) -> &[Track] {
        &self.tracks
    }

    /// Associates one frame's detections with the tracks and returns the live tracks. Time
    /// never goes back: an older frame is refused and changes nothing; a frame stamped like
    /// the last one is associated after it (the newest word about that instant).
    ///
    /// Pairs of the same class are matched greedily by descending IoU (ties by order);
    /// unmatched detections start new tracks; unmatched tracks survive for `memory_s`.
    pub fn update(
        &mut self,
        time_s: f64,
        detections: &[ClassifiedDetection],
    ) -> Result<&[Track], TrackingError> {
        if !time_s.is_finite() {
            return Err(TrackingError::TimeNotFinite(time_s));
        }
        if let Some(previous_s) = self.last_time_s
            && time_s < previous_s
        {
            return Err(TrackingError::OutOfOrder { time_s, previous_s });
        }
        self.last_time_s = Some(time_s);

        self.pairs.clear();
        for (t, track) in self.tracks.iter().enumerate() {
            for (d, det) in detections.iter().enumerate() {
                if det.class != track.class {
                    continue;
                }
                let iou = track.bbox.iou(&det.bbox);
                if iou >= self.config.iou_threshold && iou > 0.0 {
                    self.pairs.push((iou, t, d));
                }
            }
        }
        self.pairs
            .sort_unstable_by(|a, b| b.0.total_cmp(&a.0).then((a.1, a.2).cmp(&(b.1, b.2))));

        self.track_taken.clear();
        self.track_taken.resize(self.tracks.len(), false);
        self.detection_taken.clear();
        self.detection_taken.resize(detections.len(), false);
        for &(_, t, d) in &self.pairs {
            if self.track_taken[t] || self.detection_taken[d] {
                continue;
            }
            self.track_taken[t] = true;
            self.detection_taken[d] = true;
            self.tracks[t].bbox = detections[d].bbox;
            self.tracks[t].last_seen_s = time_s;
        }

        let memory_s = self.config.memory_s;
        self.tracks
            .retain(|track| time_s - track.last_seen_s <= memory_s);
        for (d, det) in detections.iter().enumerate() {
            if !self.detection_taken[d] {
                self.tracks.push(Track {
                    id: self.next_id,
                    class: det.class,
                    bbox: det.bbox,
                    last_seen_s: time_s,
                });
                self.next_id += 1;
            }
        }
        Ok(&self.tracks)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog::{AffordanceSet, ClassId};

    const CUP: ClassInfo = ClassInfo {
        class: ClassId(0),
        affordances: AffordanceSet(0b11),
    };
    const APPLE: ClassInfo = ClassInfo {
        class: ClassId(1),
        affordances: AffordanceSet(0b10),
    };

    fn det(class: ClassInfo, x: f64) -> ClassifiedDetection {
        ClassifiedDetection {
            bbox: PixelBox::new(x, 100.0, x + 60.0, 180.0).unwrap(),
            class,
            confidence: 0.9,
        }
    }

    fn ids(tracks: &[Track]) -> Vec<u64> {
        tracks.iter().map(|t| t.id).collect()
    }

    #[test]
    fn moving_boxes_keep_their_identity() {
        let mut tracker = Tracker::new(TrackerConfig::default());
        assert_eq!(
            ids(tracker
                .update(0.0, &[det(CUP, 0.0), det(CUP, 200.0)])
                .unwrap()),
            [1, 2]
        );
        // Both move right by 10 px and come in the other order.
        let tracks = tracker
            .update(0.033, &[det(CUP, 210.0), det(CUP, 10.0)])
            .unwrap();
        assert_eq!(ids(tracks), [1, 2]);
        assert_eq!(tracks[0].bbox.x_min(), 10.0);
        assert_eq!(tracks[1].bbox.x_min(), 210.0);
    }

    #[test]
    fn a_dropped_box_survives_the_memory_then_dies() {
        let mut tracker = Tracker::new(TrackerConfig {
            memory_s: 0.07,
            ..TrackerConfig::default()
        });
        tracker.update(0.0, &[det(CUP, 0.0)]).unwrap();
        assert_eq!(ids(tracker.update(0.033, &[]).unwrap()), [1]);
        assert_eq!(ids(tracker.update(0.066, &[]).unwrap()), [1]);
        // Back within the memory: same identity.
        assert_eq!(ids(tracker.update(0.1, &[det(CUP, 5.0)]).unwrap()), [1]);
        tracker.update(0.133, &[]).unwrap();
        assert_eq!(ids(tracker.update(0.2, &[]).unwrap()), Vec::<u64>::new());
        // Gone for longer than the memory: a new identity.
        assert_eq!(ids(tracker.update(0.233, &[det(CUP, 5.0)]).unwrap()), [2]);
    }

    #[test]
    fn classes_never_swap_and_low_iou_starts_a_new_track() {
        let mut tracker = Tracker::new(TrackerConfig::default());
        tracker.update(0.0, &[det(CUP, 0.0)]).unwrap();
        // Same place, other class: a new track; the cup is remembered.
        assert_eq!(
            ids(tracker.update(0.033, &[det(APPLE, 0.0)]).unwrap()),
            [1, 2]
        );
        // The cup jumped far (IoU 0): a new track, the old one remembered a while.
        let tracks = tracker.update(0.066, &[det(CUP, 300.0)]).unwrap();
        assert_eq!(ids(tracks), [1, 2, 3]);
    }

    #[test]
    fn the_best_overlap_wins_a_contested_track() {
        let mut tracker = Tracker::new(TrackerConfig::default());
        tracker.update(0.0, &[det(CUP, 0.0)]).unwrap();
        let tracks = tracker
            .update(0.033, &[det(CUP, 25.0), det(CUP, 5.0)])
            .unwrap();
        assert_eq!(tracks[0].bbox.x_min(), 5.0);
        assert_eq!(tracks[1].id, 2);
        assert_eq!(tracks[1].bbox.x_min(), 25.0);
    }

    #[test]
    fn frames_never_go_back_in_time() {
        let mut tracker = Tracker::new(TrackerConfig::default());
        tracker.update(1.0, &[]).unwrap();
        tracker.update(1.0, &[]).unwrap();
        assert!(matches!(
            tracker.update(0.9, &[]),
            Err(TrackingError::OutOfOrder { .. })
        ));
        assert!(matches!(
            tracker.update(f64::NAN, &[]),
            Err(TrackingError::TimeNotFinite(_))
        ));
    }
}
