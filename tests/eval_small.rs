//! Small runs of both experiments: plausible figures with the default noise, with the noise
//! off the pipeline adds no error and every task succeeds; a grammar `check` refuses is
//! refused by `eval` as `check` refuses it.

mod common;

use std::path::Path;

use common::refusal::{self, assert_refused_as_check};

use gazegrammar::eval::{gaze, tasks};
use gazegrammar::perception::accuracy::Protocol;
use gazegrammar::sim::setup::load_assist;
use gazegrammar::sim::{Action, Noise, Task};

fn assist() -> gazegrammar::machine::Verified {
    load_assist(Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap()
}

fn small_gaze(noise: Noise) -> gaze::GazeReport {
    let verified = assist();
    let experiment = gaze::GazeExperiment {
        subjects: 2,
        targets: 5,
        protocol: Protocol::default(),
        seed: 1,
        noise,
        ..Default::default()
    };
    gaze::run(&experiment, &verified, &mut |_, _| {}).unwrap()
}

#[test]
fn gaze_error_is_in_a_plausible_band() {
    let report = small_gaze(Noise::default());
    let pinhole = &report.methods[0];
    assert_eq!(pinhole.method, "pinhole");
    let e = pinhole.euclidean_m.mean;
    // The fitted budget gives the paper's few centimetres.
    assert!((0.02..0.08).contains(&e), "{e}");
    assert!(gaze::table(&report).contains("Euclidean"));
}

#[test]
fn without_noise_the_pinhole_gaze_error_is_below_a_millimetre() {
    let report = small_gaze(Noise::off());
    let pinhole = &report.methods[0];
    for t in &pinhole.trials {
        assert!(t.euclidean_m < 0.001, "{t:?}");
    }
}

#[test]
fn without_noise_every_task_succeeds() {
    let verified = assist();
    let experiment = tasks::TaskExperiment {
        subjects: 1,
        repeats: 2,
        seed: 1,
        noise: Noise::off(),
        tcp_calibration: true,
    };
    let report = tasks::run(&experiment, &verified, &mut |_, _| {}).unwrap();
    for t in &report.trials {
        assert!(t.outcome.success(), "{:?}", t.outcome);
    }
}

#[test]
fn with_default_noise_every_reach_succeeds_over_90_percent() {
    let verified = assist();
    let experiment = tasks::TaskExperiment {
        subjects: 3,
        repeats: 4,
        seed: 1,
        noise: Noise::default(),
        tcp_calibration: true,
    };
    let report = tasks::run(&experiment, &verified, &mut |_, _| {}).unwrap();
    let counts = report.counts();
    for task in [Task::PickPlace, Task::PickPourPlace] {
        for reach in [Action::Reach1, Action::Reach2, Action::Reach3] {
            if !task.actions().contains(&reach) {
                continue;
            }
            let (ok, n) = counts
                .iter()
                .filter(|((code, _), _)| *code == task.code())
                .filter_map(|(_, row)| row.get(&reach))
                .fold((0, 0), |(a, b), (o, m)| (a + o, b + m));
            assert!(n > 0, "{task:?} {reach:?} was never attempted");
            let rate = ok as f64 / n as f64;
            assert!(
                rate > 0.9,
                "{task:?} {reach:?}: {ok}/{n}\n{}",
                report.table()
            );
        }
    }
}

#[test]
fn eval_refuses_a_grammar_check_refuses_before_any_trial() {
    for case in refusal::sample() {
        for experiment in ["tasks", "gaze"] {
            let mut args = vec!["eval", experiment, "--grammar", &case.grammar];
            args.extend(case.catalog_args());
            args.extend(["--subjects", "1"]);
            assert_refused_as_check(&case, &refusal::run(&args));
        }
    }
}
