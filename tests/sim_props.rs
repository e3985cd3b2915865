//! Properties of the simulated world: a seed fixes the run byte for byte; sensor garbage
//! never moves the arm without an intent; the user's glances at left and middle parts never
//! trigger anything; with the noise off every task succeeds.

use std::path::Path;

use gazegrammar::engine::EventKind;
use gazegrammar::perception::frames::Point3;
use gazegrammar::sim::budget::Source;
use gazegrammar::sim::setup::load_assist;
use gazegrammar::sim::task::Part;
use gazegrammar::sim::{Noise, SimConfig, Task, TaskOutcome, World, calibrate};
use nalgebra::Vector3;
use proptest::prelude::*;
use proptest::strategy::ValueTree;

/// The world of participant `subject`, who first calibrated their TCP offset as every user
/// does (the demo's, `eval tasks`'): the constant part of their gaze error (the lab's
/// calibrations, their tracker bias) is taken off. The calibration ran on the default
/// sensors with `noise`'s gaze budget; then the sensors have `noise`. (Uncalibrated, the
/// fitted budget's 4.7 cm puts a glance at a middle part on the right part: an intent, not
/// garbage.)
fn world(seed: u64, subject: u64, noise: Noise) -> World {
    let verified = load_assist(Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap();
    let sensors = Noise {
        gaze: noise.gaze,
        ..Noise::default()
    };
    let calibrated = calibrate::calibrated(&verified, &SimConfig::new(seed, subject, sensors))
        .unwrap()
        .tcp_offset_m;
    let config = SimConfig {
        tcp_offset_m: calibrated,
        ..SimConfig::new(seed, subject, noise)
    };
    World::new(verified, &["cup", "bowl"], &config).unwrap()
}

/// Both tasks: the narration, the outcomes and the engine's events.
fn run(seed: u64, noise: Noise) -> (Vec<String>, Vec<TaskOutcome>, String) {
    let mut w = world(seed, 0, noise);
    let mut lines = Vec::new();
    let outcomes = [Task::PickPlace, Task::PickPourPlace]
        .iter()
        .map(|task| {
            w.run_task(*task, &mut |l| lines.push(l.to_string()))
                .unwrap()
        })
        .collect();
    (lines, outcomes, format!("{:?}", w.events))
}

/// The default noise without the lab's calibration errors in the gaze budget (rigid body,
/// world-to-robot, scene-to-depth, three-point); the eye tracker's own terms, the devices'
/// noise and the head's stay. After the TCP offset calibration the lab's errors still move
/// where a glance lands by up to a few centimetres across the table (the README's budget),
/// so a glance at a middle part beside another object can land in that object's intent
/// region: a gaze error the engine cannot tell from a look, not sensor garbage, and not
/// what these properties are about.
fn without_lab_errors() -> Noise {
    let mut noise = Noise::default();
    for source in [
        Source::RigidBody,
        Source::WorldToRobot,
        Source::SceneToDepth,
        Source::ThreePoint,
    ] {
        noise.gaze = noise.gaze.without(source);
    }
    noise
}

/// [`without_lab_errors`] and without the eye tracker's constant errors (each subject's
/// accuracy and the vertical degradation): the TCP offset calibration corrects 3D points,
/// never the gaze pixel, so those 0.5° (about 9 px, near the sight's clearance
/// `sim::sight::CLEAR_PX`) can put a glance at a middle part into the neighbouring object's
/// right part for a whole glance (seed 930315, subject 5, after main's merge): a gaze error
/// the engine cannot tell from a look (issue 23's finding for the safety case), not what
/// the glance property is about. The tracker's precision and outliers stay.
fn without_constant_gaze_errors() -> Noise {
    let mut noise = without_lab_errors();
    for source in [Source::EyeAccuracy, Source::EyeVertical] {
        noise.gaze = noise.gaze.without(source);
    }
    noise
}

/// Sensor garbage far beyond the defaults: frequent blinks, many low-confidence samples,
/// depth holes at every edge, missed and mislabelled detections, jittery boxes.
fn garbage(blink_s: f64, low: f64, miss: f64, label: f64) -> Noise {
    Noise {
        blink_interval_s: blink_s,
        low_confidence_rate: low,
        depth_edge_hole_rate: 1.0,
        miss_rate: miss,
        label_error_rate: label,
        box_jitter_px: 6.0,
        ..without_lab_errors()
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(6))]

    #[test]
    fn a_seed_fixes_the_run(seed in 0u64..1_000_000) {
        let a = run(seed, Noise::default());
        let b = run(seed, Noise::default());
        prop_assert_eq!(&a, &b);
        let c = run(seed + 1, Noise::default());
        prop_assert_ne!(a.0, c.0, "another seed gives another run");
    }

    #[test]
    fn without_noise_every_task_succeeds(seed in 0u64..1_000_000) {
        let (lines, outcomes, _) = run(seed, Noise::off());
        for o in &outcomes {
            prop_assert!(o.success(), "{:?}\n{}", o, lines.join("\n"));
        }
    }
}

/// One look: at thing 0 (cup) or 1 (bowl), or 2 (the bare table); at the left (0) or
/// middle (1) part; for this long, seconds.
type Look = (usize, usize, f64);

/// What the garbage cases exercised.
#[derive(Debug, Default)]
struct Coverage {
    cases: usize,
    /// Looks at a left or middle part in clear view.
    part_looks: usize,
    /// Samples with a gazed object on a part look.
    on_part: usize,
    /// Samples the garbage left without a gazed object on a part look.
    lost: usize,
}

/// The user makes `looks` through garbage sensors; the first arm command, if any, as an
/// error naming the look (the user means nothing unless `mean` is set: then the last look
/// is a dwell on the right part of the cup).
fn garbage_run(
    seed: u64,
    noise: Noise,
    looks: &[Look],
    mean: bool,
    coverage: &mut Coverage,
) -> Result<(), String> {
    let mut w = world(seed, 1, noise);
    coverage.cases += 1;
    let mut false_intents = 0;
    let mean_look = mean.then_some((0usize, 2usize, 1.5f64));
    for (i, &(thing, part, duration_s)) in looks.iter().chain(&mean_look).enumerate() {
        // The parts are looked at as the user would (in clear view: a left or middle part
        // that, seen from the eye, lies in another object's box is not glanced at); the
        // bare table straight on.
        let on_part = thing < 2 && part < 2;
        let aim = match (thing, part) {
            (2, _) => {
                let table = Point3::new(0.58, 0.3, 0.0);
                w.lean(Vector3::zeros());
                w.aim_head(&table, 637.5);
                table
            }
            (i, part) => {
                let part = match part {
                    0 => Part::Left,
                    1 => Part::Middle,
                    _ => Part::Right(0.7),
                };
                let Some(spot) = w.face_part(i, part) else {
                    continue;
                };
                coverage.part_looks += usize::from(on_part);
                spot
            }
        };
        let end = w.now_s() + duration_s;
        while w.now_s() < end {
            w.step(&aim, &mut |_| {}).map_err(|e| e.to_string())?;
            let observation = w.last_observation.ok_or("a step without an observation")?;
            false_intents += usize::from(observation.intent);
            if on_part {
                coverage.on_part += usize::from(observation.gazed.is_some());
                coverage.lost += usize::from(observation.gazed.is_none());
            }
            if !w.engine().arm().inner().commands().is_empty() {
                return Err(format!(
                    "the arm moved though the user never meant it: look {i} of {looks:?}, \
                     {false_intents} intents, seed {seed}"
                ));
            }
        }
    }
    Ok(())
}

/// Runs `cases` seeded random garbage cases; the first failure, if any, and the coverage.
fn garbage_cases(cases: u32, mean: bool) -> (Option<String>, Coverage) {
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let mut coverage = Coverage::default();
    let case = (
        0u64..1_000_000,
        0.3f64..2.0,
        0.0f64..0.5,
        0.0f64..0.5,
        0.0f64..0.3,
        prop::collection::vec((0usize..3, 0usize..2, 0.1f64..0.8), 4..10),
    );
    for _ in 0..cases {
        let (seed, blink_s, low, miss, label, looks) =
            case.new_tree(&mut runner).unwrap().current();
        let noise = garbage(blink_s, low, miss, label);
        if let Err(e) = garbage_run(seed, noise, &looks, mean, &mut coverage) {
            return (Some(e), coverage);
        }
    }
    (None, coverage)
}

/// The user looks about (left and middle parts of the objects, bare table) through garbage
/// sensors and never means to act: the arm is never commanded at all. An intent the garbage
/// makes up does not excuse a motion (it would be a false activation).
#[test]
fn sensor_garbage_never_moves_the_arm_without_intent() {
    let (failure, coverage) = garbage_cases(24, false);
    assert_eq!(failure, None);
    println!("{coverage:?}");
    // The cases reach what they claim to check: parts looked at, through garbage.
    assert!(coverage.part_looks >= coverage.cases * 2, "{coverage:?}");
    assert!(coverage.on_part >= coverage.lost, "{coverage:?}");
    assert!(coverage.lost * 10 >= coverage.on_part, "{coverage:?}");
}

/// The case CI found when the user looked at the bowl's middle where, seen from the eye, it
/// lies in the right part of the cup's box (the spot is not in clear view, so the user
/// leans or looks elsewhere).
#[test]
fn a_middle_behind_another_objects_intent_region_is_not_glanced_at() {
    let looks = [(1, 1, 0.68), (0, 0, 0.1), (0, 0, 0.1), (0, 0, 0.1)];
    let noise = garbage(0.3, 0.0, 0.335, 0.0);
    let run = garbage_run(728849, noise, &looks, false, &mut Coverage::default());
    assert_eq!(run, Ok(()));
}

/// The check is live: the same cases with the user meaning it at the end (a dwell on the
/// cup's right part) move the arm, and the property says so.
#[test]
fn the_garbage_property_sees_a_motion_the_user_means() {
    let (failure, _) = garbage_cases(24, true);
    assert!(failure.is_some(), "a meant dwell never moved the arm");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// Glances at the left and middle parts of the cup and the bowl, with the default
    /// noise but the constant gaze errors ([`without_constant_gaze_errors`]): no intent, no
    /// transition, no arm command.
    #[test]
    fn glances_at_left_and_middle_parts_trigger_nothing(
        seed in 0u64..1_000_000,
        subject in 0u64..8,
        order in prop::collection::vec(0usize..2, 2..6),
    ) {
        let mut w = world(seed, subject, without_constant_gaze_errors());
        let mut lines = Vec::new();
        for thing in order {
            w.inspect(thing, &mut |l| lines.push(l.to_string())).unwrap();
        }
        let triggered = w.events.iter().find(|e| {
            matches!(
                e.kind,
                EventKind::TransitionChosen { .. } | EventKind::IntentIgnored { .. }
            )
        });
        prop_assert!(triggered.is_none(), "{:?}\n{}", triggered, lines.join("\n"));
        prop_assert!(w.engine().arm().inner().commands().is_empty());
    }
}
