//! Properties of context + intent on random scenes: flickering, jittering detections at
//! 30 Hz, gaze at 60 or 200 Hz that wanders, dwells and blinks, random configurations.
//!
//! - gaze that never enters an intent region never yields an intent;
//! - an intent always needs the configured dwell;
//! - a single dwell yields at most one intent.

use gazegrammar::catalog::{AffordanceSet, ObjectClass, Objects, Shape};
use gazegrammar::grammar::span::SourceFile;
use gazegrammar::perception::Observation;
use gazegrammar::perception::context::ContextConfig;
use gazegrammar::perception::detections::{Detection, DetectionFrame, LabelMap};
use gazegrammar::perception::eyetracker::GazeSample;
use gazegrammar::perception::fixation::{IvtConfig, PixelAngle};
use gazegrammar::perception::intent::{Dwell, IntentConfig};
use gazegrammar::perception::observer::{NoDepth, Observer, ObserverConfig};
use gazegrammar::perception::regions::RegionLayout;
use gazegrammar::perception::scene::{PixelBox, ScenePixel};
use gazegrammar::perception::{GazedObject, Region};
use proptest::prelude::*;

const LABELS: [&str; 4] = ["cup", "apple", "bowl", "spoon"];
const DETECTOR_HZ: f64 = 30.0;
/// Where gaze is put when it must stay off every intent region: beside the image.
const OFF_IMAGE: ScenePixel = ScenePixel {
    x_px: -500.0,
    y_px: -500.0,
};

fn labels() -> LabelMap {
    // "spoon" is not in the catalogue: detections of it are reported, never tracked.
    let class = |name: &str, bits| ObjectClass {
        name: name.into(),
        affordances: AffordanceSet(bits),
        labels: vec![name.into()],
        shape: Shape::Sphere { radius_m: 0.04 },
        mass_kg: 0.2,
        span: SourceFile::new("objects.yaml", "").span(0, 0),
    };
    LabelMap::from_objects(&Objects {
        bits: Vec::new(),
        classes: vec![
            class("cup", 0b11),
            class("apple", 0b10),
            class("bowl", 0b00),
        ],
        empty_hand: AffordanceSet(0b01),
    })
    .unwrap()
}

#[derive(Clone, Debug)]
struct SceneObject {
    label: usize,
    x: f64,
    y: f64,
    w: f64,
    h: f64,
}

#[derive(Clone, Debug)]
struct Segment {
    /// Index of the object looked at; past the objects' end: anywhere.
    target: usize,
    fx: f64,
    fy: f64,
    len: usize,
    blink: bool,
}

#[derive(Clone, Debug)]
struct Case {
    objects: Vec<SceneObject>,
    presence: Vec<Vec<bool>>,
    segments: Vec<Segment>,
    rate_hz: f64,
    config: ObserverConfig,
}

fn object() -> impl Strategy<Value = SceneObject> {
    (
        0..LABELS.len(),
        0.0..900.0,
        0.0..600.0,
        20.0..200.0,
        20.0..150.0,
    )
        .prop_map(|(label, x, y, w, h)| SceneObject { label, x, y, w, h })
}

fn segment() -> impl Strategy<Value = Segment> {
    (
        0usize..7,
        -0.05..1.05,
        -0.05..1.05,
        1usize..60,
        prop::bool::weighted(0.1),
    )
        .prop_map(|(target, fx, fy, len, blink)| Segment {
            target,
            fx,
            fy,
            len,
            blink,
        })
}

fn config() -> impl Strategy<Value = ObserverConfig> {
    let dwell = prop_oneof![
        (1u32..30).prop_map(Dwell::Samples),
        (0.02..0.5).prop_map(Dwell::DurationS)
    ];
    let region = prop_oneof![
        Just(Region::Left),
        Just(Region::Middle),
        Just(Region::Right)
    ];
    let layout = (0.0..0.5, 0.0..0.5, region)
        .prop_map(|(a, extra, intent)| RegionLayout::new(a, a + extra, intent).unwrap());
    let ivt = prop::option::of((10.0..100.0).prop_map(|threshold_deg_s| IvtConfig {
        threshold_deg_s,
        pixel_angle: PixelAngle::Uniform { deg_per_px: 0.08 },
    }));
    (dwell, layout, ivt, 0.0..0.3, 0.0..1.0, 0.0..15.0).prop_map(
        |(dwell, regions, fixation, max_gap_s, refractory_s, margin_px)| ObserverConfig {
            context: ContextConfig {
                regions,
                margin_px,
                ..ContextConfig::default()
            },
            intent: IntentConfig {
                dwell,
                max_gap_s,
                refractory_s,
                fixation,
                ..IntentConfig::default()
            },
        },
    )
}

fn case() -> impl Strategy<Value = Case> {
    (
        prop::collection::vec(object(), 1..5),
        prop::collection::vec(prop::collection::vec(prop::bool::weighted(0.8), 5), 1..40),
        prop::collection::vec(segment(), 1..25),
        prop_oneof![Just(60.0), Just(200.0)],
        config(),
    )
        .prop_map(|(objects, presence, segments, rate_hz, config)| Case {
            objects,
            presence,
            segments,
            rate_hz,
            config,
        })
}

impl Case {
    /// Detector frame `k`: the present objects, jittered by a few pixels.
    fn frame(&self, k: usize) -> DetectionFrame {
        let present = &self.presence[k % self.presence.len()];
        let detections = self
            .objects
            .iter()
            .enumerate()
            .filter(|(i, _)| present[*i])
            .map(|(i, o)| {
                let jitter = 3.0 * ((k as f64) * 1.7 + i as f64).sin();
                Detection {
                    bbox: PixelBox::new(o.x + jitter, o.y, o.x + o.w + jitter, o.y + o.h).unwrap(),
                    label: LABELS[o.label].into(),
                    confidence: 0.9,
                }
            })
            .collect();
        DetectionFrame {
            time_s: k as f64 / DETECTOR_HZ,
            detections,
        }
    }

    fn samples(&self) -> usize {
        self.segments.iter().map(|s| s.len).sum()
    }

    fn frame_count(&self) -> usize {
        (self.samples() as f64 / self.rate_hz * DETECTOR_HZ).ceil() as usize + 2
    }

    /// The gaze samples, with a small deterministic tremor.
    fn gaze(&self) -> Vec<GazeSample> {
        let mut out = Vec::new();
        for seg in &self.segments {
            for _ in 0..seg.len {
                let i = out.len();
                let tremor = ((i as f64) * 2.3).sin() * 0.01;
                let pixel = match self.objects.get(seg.target) {
                    Some(o) => ScenePixel::new(
                        o.x + (seg.fx + tremor) * o.w,
                        o.y + (seg.fy - tremor) * o.h,
                    ),
                    None => ScenePixel::new(seg.fx * 960.0, seg.fy * 720.0),
                };
                out.push(GazeSample {
                    time_s: i as f64 / self.rate_hz,
                    pixel,
                    confidence: if seg.blink { 0.1 } else { 0.95 },
                });
            }
        }
        out
    }

    /// Every box of every frame.
    fn all_boxes(&self) -> Vec<PixelBox> {
        (0..self.frame_count())
            .flat_map(|k| self.frame(k).detections.into_iter().map(|d| d.bbox))
            .collect()
    }

    /// True when `p` is on the intent region of one of `boxes` (a conservative reference
    /// written apart from the implementation).
    fn in_an_intent_region(&self, boxes: &[PixelBox], p: ScenePixel) -> bool {
        let layout = self.config.context.regions;
        let m = self.config.context.margin_px;
        let eps = 1e-6;
        boxes.iter().any(|b| {
            let inside = p.x_px >= b.x_min() - m - eps
                && p.x_px <= b.x_max() + m + eps
                && p.y_px >= b.y_min() - m - eps
                && p.y_px <= b.y_max() + m + eps;
            let left_end = b.x_min() + layout.left_end() * b.width();
            let right_start = b.x_min() + layout.right_start() * b.width();
            let band = match layout.intent() {
                Region::Left => p.x_px <= left_end + eps,
                Region::Middle => p.x_px >= left_end - eps && p.x_px <= right_start + eps,
                Region::Right => p.x_px >= right_start - eps,
            };
            inside && band
        })
    }

    /// Runs the observer over the merged detector and gaze streams.
    fn run(&self, gaze: &[GazeSample]) -> Vec<Observation> {
        let mut observer = Observer::new(&self.config, labels()).unwrap();
        let mut next_frame = 0;
        gaze.iter()
            .map(|s| {
                while next_frame as f64 / DETECTOR_HZ <= s.time_s {
                    observer.on_detections(&self.frame(next_frame)).unwrap();
                    next_frame += 1;
                }
                observer.on_gaze(s, None, &NoDepth)
            })
            .collect()
    }
}

fn on_intent(o: &Observation, layout: &RegionLayout) -> Option<u64> {
    match o.gazed {
        Some(GazedObject {
            track_id, region, ..
        }) if region == layout.intent() => Some(track_id),
        _ => None,
    }
}

fn valid(s: &GazeSample, config: &ObserverConfig) -> bool {
    s.confidence >= config.intent.min_confidence
}

/// Samples that cannot count toward a dwell: invalid ones, and with an I-VT filter those
/// at or near its threshold from the previous valid sample (a reference of our own).
fn gaps(gaze: &[GazeSample], config: &ObserverConfig) -> Vec<bool> {
    let mut previous: Option<&GazeSample> = None;
    gaze.iter()
        .map(|s| {
            if !valid(s, config) {
                return true;
            }
            let saccade = match (config.intent.fixation, previous) {
                (Some(ivt), Some(p)) => {
                    let PixelAngle::Uniform { deg_per_px } = ivt.pixel_angle else {
                        unreachable!("the cases use a uniform resolution")
                    };
                    let deg_s = deg_per_px * s.pixel.distance(p.pixel) / (s.time_s - p.time_s);
                    deg_s >= ivt.threshold_deg_s * (1.0 - 1e-9)
                }
                _ => false,
            };
            previous = Some(s);
            saccade
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn gaze_that_never_enters_an_intent_region_never_yields_an_intent(case in case()) {
        let boxes = case.all_boxes();
        let gaze: Vec<GazeSample> = case
            .gaze()
            .into_iter()
            .map(|mut s| {
                if case.in_an_intent_region(&boxes, s.pixel) {
                    s.pixel = OFF_IMAGE;
                }
                s
            })
            .collect();
        let observations = case.run(&gaze);
        for o in &observations {
            prop_assert!(!o.intent, "intent at {} s", o.time_s);
            prop_assert!((0.0..=1.0).contains(&o.dwell));
        }
    }

    #[test]
    fn an_intent_always_needs_the_configured_dwell(case in case()) {
        let gaze = case.gaze();
        let observations = case.run(&gaze);
        let layout = case.config.context.regions;
        let gap = gaps(&gaze, &case.config);
        for (i, o) in observations.iter().enumerate() {
            prop_assert!((0.0..=1.0).contains(&o.dwell));
            if !o.intent {
                continue;
            }
            let track = on_intent(o, &layout);
            prop_assert!(track.is_some(), "an intent off the intent region");
            prop_assert!(valid(&gaze[i], &case.config));
            // Walk back over the dwell: samples on this track's intent region count, gaps are
            // skipped, any other sample ends it.
            let mut counted = 0u32;
            let mut first = i;
            for j in (0..=i).rev() {
                if gap[j] {
                    continue;
                }
                if on_intent(&observations[j], &layout) != track {
                    break;
                }
                counted += 1;
                first = j;
            }
            match case.config.intent.dwell {
                Dwell::Samples(n) => prop_assert!(counted >= n, "{counted} < {n} samples"),
                Dwell::DurationS(d) => {
                    let start = if first == 0 { gaze[0].time_s } else { gaze[first - 1].time_s };
                    let span = gaze[i].time_s - start;
                    prop_assert!(span >= d - 1e-6, "dwell of {span} s < {d} s");
                }
            }
        }
    }

    #[test]
    fn a_single_dwell_yields_at_most_one_intent(case in case()) {
        let gaze = case.gaze();
        let observations = case.run(&gaze);
        let layout = case.config.context.regions;
        let max_gap_s = case.config.intent.max_gap_s;
        let gap = gaps(&gaze, &case.config);
        let intents: Vec<usize> = (0..observations.len()).filter(|&i| observations[i].intent).collect();
        for pair in intents.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            let track = on_intent(&observations[a], &layout);
            if on_intent(&observations[b], &layout) != track {
                continue;
            }
            // The same object: the dwell must have been broken in between, by a valid sample
            // elsewhere or by a gap longer than the limit.
            let mut last_on = gaze[a].time_s;
            let mut broken = false;
            for j in a + 1..=b {
                if gaze[j].time_s - last_on > max_gap_s {
                    broken = true;
                    break;
                }
                if gap[j] {
                    continue;
                }
                if on_intent(&observations[j], &layout) != track {
                    broken = true;
                    break;
                }
                last_on = gaze[j].time_s;
            }
            prop_assert!(broken, "two intents at samples {a} and {b} in one dwell");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Any text is a configuration or a located error, never a panic; a configuration that
    /// loads also builds an observer.
    #[test]
    fn any_configuration_text_loads_or_is_refused(text in "(context|intent|dwell|samples|duration_s|margin_px|regions|left_end|right_start|fixation|model|uniform|[:{}, \\n0-9.-]){0,40}") {
        if let Ok(config) = ObserverConfig::from_yaml(&text, std::path::Path::new("session.yaml")) {
            prop_assert!(Observer::new(&config, labels()).is_ok());
        }
    }
}
