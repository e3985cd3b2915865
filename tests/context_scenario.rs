//! Context + intent end to end with the paper's defaults: a detector at 30 Hz that drops
//! frames, gaze at 60 Hz, 3D targets from the gaze point or the depth fallback.

use gazegrammar::catalog::{AffordanceSet, ClassId, ObjectClass, Objects, Shape};
use gazegrammar::grammar::span::SourceFile;
use gazegrammar::perception::detections::{Detection, DetectionFrame, LabelMap};
use gazegrammar::perception::eyetracker::GazeSample;
use gazegrammar::perception::fixation::{IvtConfig, PixelAngle};
use gazegrammar::perception::frames::{Base, Point3};
use gazegrammar::perception::intent::IntentConfig;
use gazegrammar::perception::observer::{NoDepth, Observer, ObserverConfig};
use gazegrammar::perception::scene::{PixelBox, ScenePixel};
use gazegrammar::perception::tracking::Track;
use gazegrammar::perception::{Observation, Region};

const CUP: ClassId = ClassId(0);

fn labels() -> LabelMap {
    let class = |name: &str, bits, labels: &[&str]| ObjectClass {
        name: name.into(),
        affordances: AffordanceSet(bits),
        labels: labels.iter().map(|l| l.to_string()).collect(),
        shape: Shape::Cylinder {
            radius_m: 0.04,
            height_m: 0.1,
        },
        mass_kg: 0.3,
        span: SourceFile::new("objects.yaml", "").span(0, 0),
    };
    LabelMap::from_objects(&Objects {
        bits: Vec::new(),
        classes: vec![
            class("cup", 0b11, &["cup", "mug"]),
            class("bowl", 0b00, &["bowl"]),
        ],
        empty_hand: AffordanceSet(0b01),
    })
    .unwrap()
}

/// The cup at x 400..460 (right third from 440) unless the detector missed it, the bowl at
/// 600..760, and a plate that the catalogue does not know.
fn frame(k: usize, cup_missed: bool) -> DetectionFrame {
    let d = |label: &str, x0, x1| Detection {
        bbox: PixelBox::new(x0, 300.0, x1, 400.0).unwrap(),
        label: label.into(),
        confidence: 0.9,
    };
    DetectionFrame {
        time_s: k as f64 / 30.0,
        detections: [
            d("mug", 400.0, 460.0),
            d("bowl", 600.0, 760.0),
            d("plate", 0.0, 50.0),
        ]
        .into_iter()
        .filter(|d| !(cup_missed && d.label == "mug"))
        .collect(),
    }
}

/// Runs gaze at 60 Hz at the points `gaze(i)`, detector frames at 30 Hz; the frames in
/// `cup_missed` lack the cup.
fn run(
    observer: &mut Observer,
    samples: usize,
    cup_missed: &[usize],
    gaze: impl Fn(usize) -> (ScenePixel, f64),
    target: impl Fn(usize) -> Option<Point3<Base>>,
) -> Vec<Observation> {
    let mut next_frame = 0;
    (0..samples)
        .map(|i| {
            let time_s = i as f64 / 60.0;
            while next_frame as f64 / 30.0 <= time_s {
                let missed = cup_missed.contains(&next_frame);
                let classified = observer.on_detections(&frame(next_frame, missed)).unwrap();
                assert_eq!(classified.unknown_labels(), vec!["plate"]);
                next_frame += 1;
            }
            let (pixel, confidence) = gaze(i);
            let sample = GazeSample {
                time_s,
                pixel,
                confidence,
            };
            let depth = |_t: f64, track: &Track| {
                Some(Point3::<Base>::new(
                    track.bbox.centre().x_px / 1000.0,
                    0.0,
                    0.5,
                ))
            };
            observer.on_gaze(&sample, target(i), &depth)
        })
        .collect()
}

fn intents(observations: &[Observation]) -> Vec<usize> {
    (0..observations.len())
        .filter(|&i| observations[i].intent)
        .collect()
}

fn paper() -> Observer {
    Observer::new(&ObserverConfig::default(), labels()).unwrap()
}

#[test]
fn fifteen_samples_on_the_right_third_through_dropped_frames() {
    let mut observer = paper();
    // Look at the bowl for 10 samples, then at the cup's right third; the detector misses
    // the cup in frames 6 and 7 (the first ones while the cup is looked at).
    let obs = run(
        &mut observer,
        60,
        &[6, 7],
        |i| {
            let x = if i < 10 { 650.0 } else { 450.0 };
            (ScenePixel::new(x, 350.0), 0.95)
        },
        |_| None,
    );
    assert_eq!(intents(&obs), [24]);
    let gazed = obs[24].gazed.unwrap();
    assert_eq!((gazed.class, gazed.region), (CUP, Region::Right));
    assert_eq!(gazed.affordances, AffordanceSet(0b11));
    // The dwell rose steadily from the first sample on the cup.
    assert!((obs[10].dwell - 1.0 / 15.0).abs() < 1e-12);
    assert!((obs[23].dwell - 14.0 / 15.0).abs() < 1e-12);
    assert_eq!(obs[25].dwell, 0.0);
    // The same object all along, even through the dropped frames.
    let ids: Vec<u64> = obs[10..]
        .iter()
        .map(|o| o.gazed.unwrap().track_id)
        .collect();
    assert!(ids.iter().all(|&id| id == ids[0]));
    // No 3D gaze point: the depth fallback gave the box's target.
    assert_eq!(gazed.target, Some(Point3::new(0.43, 0.0, 0.5)));

    // Missed for longer than the tracker's memory (0.1 s): the dwell starts again on a
    // new track once the cup is back at frame 12 (sample 24).
    let obs = run(
        &mut paper(),
        60,
        &[6, 7, 8, 9, 10, 11],
        |i| {
            let x = if i < 10 { 650.0 } else { 450.0 };
            (ScenePixel::new(x, 350.0), 0.95)
        },
        |_| None,
    );
    assert_eq!(intents(&obs), [38]);
    assert_ne!(
        obs[10].gazed.unwrap().track_id,
        obs[38].gazed.unwrap().track_id
    );
}

#[test]
fn inspecting_the_left_and_middle_never_commands() {
    let mut observer = paper();
    let obs = run(
        &mut observer,
        300,
        &[],
        |i| {
            (
                ScenePixel::new(if i % 100 < 50 { 405.0 } else { 430.0 }, 350.0),
                0.95,
            )
        },
        |_| None,
    );
    assert!(intents(&obs).is_empty());
    assert!(obs.iter().all(|o| o.dwell == 0.0 && o.gazed.is_some()));
    assert_eq!(obs[0].gazed.unwrap().region, Region::Left);
    assert_eq!(obs[60].gazed.unwrap().region, Region::Middle);
}

#[test]
fn a_blink_inside_the_dwell_is_tolerated_and_does_not_count() {
    let mut observer = paper();
    // Samples 5..=9 are a blink (83 ms < the 200 ms gap limit).
    let obs = run(
        &mut observer,
        40,
        &[],
        |i| {
            (
                ScenePixel::new(450.0, 350.0),
                if (5..10).contains(&i) { 0.0 } else { 0.9 },
            )
        },
        |_| None,
    );
    assert_eq!(intents(&obs), [19]);
    assert!(obs[7].gazed.is_none());
}

#[test]
fn the_3d_gaze_point_is_the_target_when_there_is_one() {
    let mut observer = paper();
    let point = Point3::<Base>::new(0.3, -0.2, 0.1);
    let obs = run(
        &mut observer,
        20,
        &[],
        |_| (ScenePixel::new(450.0, 350.0), 0.95),
        |i| match i {
            0..5 => Some(point),
            5..10 => Some(Point3::new(f64::NAN, 0.0, 0.0)),
            _ => None,
        },
    );
    assert_eq!(obs[0].gazed.unwrap().target, Some(point));
    // A non-finite 3D point is not a target: the fallback is asked instead.
    assert_eq!(
        obs[7].gazed.unwrap().target,
        Some(Point3::new(0.43, 0.0, 0.5))
    );
    let mut observer = paper();
    let sample = GazeSample {
        time_s: 0.0,
        pixel: ScenePixel::new(450.0, 350.0),
        confidence: 1.0,
    };
    observer.on_detections(&frame(0, false)).unwrap();
    assert_eq!(
        observer
            .on_gaze(&sample, None, &NoDepth)
            .gazed
            .unwrap()
            .target,
        None
    );
}

#[test]
fn saccades_do_not_count_with_the_fixation_filter() {
    let config = ObserverConfig {
        intent: IntentConfig {
            fixation: Some(IvtConfig {
                threshold_deg_s: 30.0,
                pixel_angle: PixelAngle::Uniform { deg_per_px: 0.08 },
            }),
            ..IntentConfig::default()
        },
        ..ObserverConfig::default()
    };
    // Gaze sweeps across the cup's right third at 12 px a sample (57.6 deg/s at 60 Hz) and
    // back: every sample is on the intent region, none is a fixation, so no intent.
    let sweep = |i: usize| {
        let phase = (i % 2) as f64;
        (ScenePixel::new(442.0 + 12.0 * phase, 350.0), 0.95)
    };
    let mut with_filter = Observer::new(&config, labels()).unwrap();
    let obs = run(&mut with_filter, 60, &[], sweep, |_| None);
    assert!(intents(&obs).is_empty());
    assert!(obs.iter().all(|o| o.gazed.unwrap().region == Region::Right));
    // Without the filter the same gaze commands.
    let obs = run(&mut paper(), 60, &[], sweep, |_| None);
    assert_eq!(intents(&obs), [14]);
}
