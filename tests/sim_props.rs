//! Properties of the simulated world: a seed fixes the run byte for byte; sensor garbage
//! never moves the arm without an intent; the user's glances at left and middle parts never
//! trigger anything; with the noise off every task succeeds.

use std::path::Path;

use gazegrammar::engine::EventKind;
use gazegrammar::sim::setup::load_assist;
use gazegrammar::sim::task::{Part, part_point};
use gazegrammar::sim::{Noise, SimConfig, Task, TaskOutcome, World};
use proptest::prelude::*;

fn world(seed: u64, subject: u64, noise: Noise) -> World {
    World::new(
        load_assist(Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap(),
        &["cup", "bowl"],
        &SimConfig::new(seed, subject, noise),
    )
    .unwrap()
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
        ..Noise::default()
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

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// The user looks about (left and middle parts of the objects, bare table) through
    /// garbage sensors and never means to act: the arm is never commanded at all. An intent
    /// the garbage makes up does not excuse a motion (it would be a false activation).
    #[test]
    fn sensor_garbage_never_moves_the_arm_without_intent(
        seed in 0u64..1_000_000,
        blink_s in 0.3f64..2.0,
        low in 0.0f64..0.5,
        miss in 0.0f64..0.5,
        label in 0.0f64..0.3,
        looks in prop::collection::vec((0usize..3, 0usize..2, 0.1f64..0.8), 4..10),
    ) {
        let mut w = world(seed, 1, garbage(blink_s, low, miss, label));
        let mut false_intents = 0;
        for (thing, part, duration_s) in looks {
            let aim = match thing {
                2 => gazegrammar::perception::frames::Point3::new(0.58, 0.3, 0.0),
                i => part_point(
                    &w.scene.things[i].solid,
                    if part == 0 { Part::Left } else { Part::Middle },
                ),
            };
            w.aim_head(&aim, 637.5);
            let end = w.now_s() + duration_s;
            while w.now_s() < end {
                w.step(&aim, &mut |_| {}).unwrap();
                false_intents += usize::from(w.last_observation.is_some_and(|o| o.intent));
                let moved = !w.engine().arm().inner().commands().is_empty();
                prop_assert!(!moved, "the arm moved though the user never meant it ({false_intents} false intents)");
            }
        }
    }

    /// Glances at the left and middle parts of the cup and the bowl, with the default
    /// noise: no intent, no transition, no arm command.
    #[test]
    fn glances_at_left_and_middle_parts_trigger_nothing(
        seed in 0u64..1_000_000,
        subject in 0u64..8,
        order in prop::collection::vec(0usize..2, 2..6),
    ) {
        let mut w = world(seed, subject, Noise::default());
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
