//! The simulated world end to end: the demo's two tasks under the default seed (after the
//! user's TCP offset calibration, as the demo does it), determinism, a noise-free world where
//! everything succeeds, and `gazegrammar demo` refusing every grammar `check` refuses before
//! anything moves.

mod common;

use std::path::Path;

use common::refusal::{self, POURS_A_FRUIT, assert_refused_as_check};

use gazegrammar::sim::setup::load_assist;
use gazegrammar::sim::{Noise, SimConfig, Task, World, calibrate};

fn world(seed: u64, noise: Noise) -> World {
    let verified = load_assist(Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap();
    let config = calibrate::calibrated(&verified, &SimConfig::new(seed, 0, noise)).unwrap();
    World::new(verified, &["cup", "bowl"], &config).unwrap()
}

fn run(seed: u64, noise: Noise) -> (Vec<String>, Vec<bool>, World) {
    let mut w = world(seed, noise);
    let mut lines = Vec::new();
    let mut ok = Vec::new();
    for task in [Task::PickPlace, Task::PickPourPlace] {
        let outcome = w
            .run_task(task, &mut |l| lines.push(l.to_string()))
            .unwrap();
        ok.push(outcome.success());
    }
    (lines, ok, w)
}

#[test]
fn demo_tasks_succeed_without_noise() {
    let (lines, ok, w) = run(1, Noise::off());
    assert_eq!(ok, [true, true], "{}", lines.join("\n"));
    assert_eq!(w.engine().state(), w.machine().initial);
}

#[test]
fn demo_tasks_succeed_with_default_seed() {
    let (lines, ok, w) = run(1, Noise::default());
    println!("{}", lines.join("\n"));
    assert_eq!(ok, [true, true], "{}", lines.join("\n"));
    assert_eq!(w.engine().state(), w.machine().initial);
}

#[test]
fn the_narration_names_states_transitions_and_steps_without_debug_text() {
    let (lines, _, _) = run(1, Noise::default());
    let all = lines.join("\n");
    for words in [
        "state idle (001)",
        "transition idle (001) -> vessel (111) do reach(gaze), grasp (line ",
        "  step 1: reach: arm.move_linear to (",
        "plan done, now vessel (111)",
        "intent at cup #",
    ] {
        assert!(all.contains(words), "`{words}` missing from:\n{all}");
    }
    for line in &lines {
        for debug in ["Id(", "{", "}", "Some(", "::"] {
            assert!(!line.contains(debug), "debug text in `{line}`");
        }
    }
}

#[test]
fn same_seed_same_narration() {
    let (a, _, _) = run(3, Noise::default());
    let (b, _, _) = run(3, Noise::default());
    assert_eq!(a, b);
    let (c, _, _) = run(4, Noise::default());
    assert_ne!(a, c, "another seed gives another run");
}

#[test]
fn the_demo_refuses_every_grammar_check_refuses_before_anything_moves() {
    let record = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("refused-demo-{}.mcap", std::process::id()));
    let record = record.to_str().unwrap();
    for case in refusal::corpus() {
        let mut args = vec!["demo", "--grammar", &case.grammar];
        args.extend(case.catalog_args());
        args.extend(["--record", record]);
        let refused = refusal::run(&args);
        assert_refused_as_check(&case, &refused);
        assert!(
            !Path::new(record).exists(),
            "{case:?}: a recording was made"
        );
        if case.grammar == POURS_A_FRUIT {
            // The grammar the issue found: it pours a fruit; the demo poured and exited 0.
            assert_eq!(refused.status, 1);
            assert!(
                refused
                    .stderr
                    .contains("error[E048]: property `never pour unless holds P`"),
                "{}",
                refused.stderr
            );
        }
    }
}
