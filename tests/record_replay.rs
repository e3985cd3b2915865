//! Recording the demo and replaying it: the same decisions, the same bytes for the same seed,
//! a what-if with a grammar that never pours, `info`, damaged files, and grammars that fail
//! verification refused (given for a what-if, or stored in the file) as `check` refuses them.
#![cfg(feature = "mcap")]

mod common;

use std::fs::File;
use std::io::BufReader;

use proptest::prelude::*;

use common::recording::{
    demo, gazegrammar, record_demo, record_with_stop, recorded_world, recorded_world_storing,
};
use common::refusal::{self, Case, POURS_A_FRUIT, assert_refused_as_check};
use gazegrammar::grammar::SourceFile;
use gazegrammar::machine::load::compile_source;
use gazegrammar::record::info::info;
use gazegrammar::record::replay::{ReplayError, replay};
use gazegrammar::session::{Record, Recorder};
use gazegrammar::sim::{Noise, Task};

#[test]
fn the_demo_replays_with_the_recorded_decisions() {
    let out = gazegrammar()
        .arg("replay")
        .arg(demo())
        .args(["--format", "json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["divergence"], serde_json::Value::Null);
    assert_eq!(report["damage"], serde_json::Value::Null);
    assert_eq!(report["what_if"], false);
    // Every recorded engine event was made again (the demo has a few hundred).
    let recorded =
        info(BufReader::new(File::open(demo()).unwrap())).channels["/engine/event"].messages;
    assert!(recorded > 100);
    assert_eq!(report["matched"], recorded);
}

#[test]
fn one_seed_gives_the_same_bytes_and_another_seed_other_bytes() {
    let again = record_demo(&format!("again-{}", std::process::id()), 1);
    let other = record_demo(&format!("other-{}", std::process::id()), 3);
    let first = std::fs::read(demo()).unwrap();
    assert!(
        first == std::fs::read(&again).unwrap(),
        "same seed, different bytes"
    );
    assert!(first != std::fs::read(&other).unwrap());
}

#[test]
fn a_grammar_that_never_pours_reports_the_pour_it_would_not_do() {
    let out = gazegrammar()
        .arg("replay")
        .arg(demo())
        .args([
            "--grammar",
            "tests/record/no_pour.grammar",
            "--format",
            "json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["what_if"], true);
    assert_eq!(report["grammar"], "assist_no_pour");
    let differences = report["differences"].as_array().unwrap();
    let pour = differences
        .iter()
        .find(|d| {
            d["recorded"]["text"]
                .as_str()
                .is_some_and(|t| t.contains("pour"))
        })
        .expect("the recorded pour is a difference");
    assert_eq!(pour["recorded"]["kind"], "TransitionChosen");
    assert_eq!(pour["replayed"]["kind"], "IntentIgnored");
    // The human form names it too.
    let human = gazegrammar()
        .arg("replay")
        .arg(demo())
        .args(["--grammar", "tests/record/no_pour.grammar"])
        .output()
        .unwrap();
    let text = String::from_utf8(human.stdout).unwrap();
    assert!(
        text.contains(
            "TransitionChosen: transition vessel (111) -> vessel (111) do reach(gaze), pour"
        ),
        "{text}"
    );
}

#[test]
fn the_recorded_grammar_given_again_is_no_what_if() {
    let grammar = SourceFile::read("grammars/assist.grammar").unwrap();
    let report = replay(BufReader::new(File::open(demo()).unwrap()), Some(&grammar)).unwrap();
    assert!(!report.what_if);
    assert!(report.divergence.is_none());
}

#[test]
fn info_names_the_channels_the_counts_and_the_grammar() {
    let out = gazegrammar().arg("info").arg(demo()).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("grammar:    assist (grammars/assist.grammar)"),
        "{text}"
    );
    for topic in [
        "/gaze/sample",
        "/head/pose",
        "/detections",
        "/robot/state",
        "/scene/markers",
    ] {
        assert!(text.contains(topic), "{topic} in {text}");
    }
    let summary = info(BufReader::new(File::open(demo()).unwrap()));
    assert!(summary.damage.is_none());
    // The eye tracker at 60 Hz, the head at 120 Hz, the detector at 10 Hz.
    let count = |t: &str| summary.channels[t].messages as f64;
    assert_eq!(count("/head/pose"), 2.0 * count("/gaze/sample"));
    assert!((count("/gaze/sample") / count("/detections") - 6.0).abs() < 0.1);
    assert!((summary.duration_s() - count("/gaze/sample") / 60.0).abs() < 0.1);
}

#[test]
fn a_truncated_file_replays_what_came_before_and_says_so() {
    let bytes = std::fs::read(demo()).unwrap();
    let cut = &bytes[..bytes.len() / 2];
    let report = replay(cut, None).unwrap();
    assert!(report.damage.is_some());
    assert!(report.divergence.is_none(), "{:?}", report.divergence);
    assert!(report.matched > 0 && report.duration_s > 1.0);
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("half-{}.mcap", std::process::id()));
    std::fs::write(&path, cut).unwrap();
    let out = gazegrammar().arg("replay").arg(&path).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(stderr.contains("damaged after"), "{stderr}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn truncated_or_corrupted_files_never_panic(
        cut in 0.0f64..1.0,
        flip in proptest::option::of((0.0f64..1.0, any::<u8>())),
    ) {
        let mut bytes = std::fs::read(demo()).unwrap();
        bytes.truncate((bytes.len() as f64 * cut) as usize);
        if let Some((at, xor)) = flip && !bytes.is_empty() {
            let i = ((bytes.len() - 1) as f64 * at) as usize;
            bytes[i] ^= xor.max(1);
        }
        // Either an error or a report; a cut file is always reported damaged.
        if let Ok(report) = replay(bytes.as_slice(), None) {
            prop_assert!(report.damage.is_some() || flip.is_some());
        }
        let _ = info(bytes.as_slice());
    }
}

#[test]
fn an_emergency_stop_and_a_reset_are_recorded_and_replayed() {
    let path = record_with_stop(&format!("estop-{}", std::process::id()));
    let report = replay(BufReader::new(File::open(&path).unwrap()), None).unwrap();
    assert!(report.divergence.is_none(), "{:?}", report.divergence);
    assert!(report.damage.is_none());
    let summary = info(BufReader::new(File::open(&path).unwrap()));
    assert_eq!(summary.channels["/session/input"].messages, 2);
    assert_eq!(report.matched, summary.channels["/engine/event"].messages);
}

#[test]
fn a_what_if_with_a_grammar_check_refuses_is_refused_before_it_runs() {
    let demo = demo().to_str().unwrap();
    for case in refusal::sample() {
        let refused = refusal::run(&["replay", demo, "--grammar", &case.grammar]);
        assert_refused_as_check(&case, &refused);
    }
}

#[test]
fn a_recording_whose_grammar_fails_verification_is_refused_before_it_replays() {
    // The paper's session in a file that stores the grammar that pours a fruit as the one it
    // ran: a replay runs the stored grammar, so it verifies it first.
    let name = format!("stored-refused-{}", std::process::id());
    let (mut world, shared, path) = recorded_world_storing(&name, Noise::off(), POURS_A_FRUIT);
    world.run_task(Task::PickPlace, &mut |_| {}).unwrap();
    shared.borrow_mut().finish().unwrap();
    refused_for_pouring_a_fruit(&path);
    // A what-if runs another grammar instead: only the grammar that runs must verify.
    let paper = SourceFile::read("grammars/assist.grammar").unwrap();
    let what_if = replay(BufReader::new(File::open(&path).unwrap()), Some(&paper)).unwrap();
    assert!(what_if.what_if);
    assert_eq!(what_if.recorded_grammar, "pours_a_fruit");
    assert!(what_if.matched > 0, "{what_if:?}");
}

#[test]
fn a_reload_in_the_file_to_a_grammar_that_fails_verification_is_refused() {
    // Pick and place, then a reload to the grammar that pours a fruit recorded (as no node
    // would: it refuses that reload), then pick and place again.
    let name = format!("reload-refused-{}", std::process::id());
    let (mut world, shared, path) = recorded_world(&name, Noise::off());
    world.run_task(Task::PickPlace, &mut |_| {}).unwrap();
    let grammar = SourceFile::read(POURS_A_FRUIT).unwrap();
    let pours = compile_source(&grammar, world.catalog().clone()).unwrap();
    shared.borrow_mut().record(Record::GrammarReloaded {
        time_s: world.now_s(),
        machine: &pours.machine,
        grammar: &grammar,
    });
    world.run_task(Task::PickPlace, &mut |_| {}).unwrap();
    shared.borrow_mut().finish().unwrap();
    refused_for_pouring_a_fruit(&path);
}

/// Asserts that the replay of `path`, through the library and the command, refuses the grammar
/// that pours a fruit as `check` does.
fn refused_for_pouring_a_fruit(path: &std::path::Path) {
    let Err(ReplayError::Grammar(refused)) =
        replay(BufReader::new(File::open(path).unwrap()), None)
    else {
        panic!("the grammar was not refused");
    };
    assert!(!refused.is_input());
    assert!(
        refused.diagnostics().iter().any(|d| d.code == "E048"),
        "{refused}"
    );
    let file = path.to_str().unwrap();
    assert_refused_as_check(&Case::new(POURS_A_FRUIT), &refusal::run(&["replay", file]));
}
