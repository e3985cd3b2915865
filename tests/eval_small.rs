//! Small runs of both experiments: plausible figures with the default noise, and with the
//! noise off the pipeline adds no error and every task succeeds.

use std::path::Path;

use gazegrammar::eval::{gaze, tasks};
use gazegrammar::perception::accuracy::Protocol;
use gazegrammar::sim::Noise;
use gazegrammar::sim::setup::load_assist;

fn assist() -> (gazegrammar::machine::Machine, gazegrammar::catalog::Catalog) {
    load_assist(Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap()
}

fn small_gaze(noise: Noise) -> gaze::GazeReport {
    let (m, c) = assist();
    let experiment = gaze::GazeExperiment {
        subjects: 2,
        targets: 5,
        protocol: Protocol::default(),
        seed: 1,
        noise,
    };
    gaze::run(&experiment, &m, &c).unwrap()
}

#[test]
fn gaze_error_is_in_a_plausible_band() {
    let report = small_gaze(Noise::default());
    let pinhole = &report.methods[0];
    assert_eq!(pinhole.method, "pinhole");
    let e = pinhole.euclidean_m.mean;
    assert!((0.001..0.05).contains(&e), "{e}");
    assert!(gaze::table(&report).contains("Euclidean"));
    assert!(gaze::chart(&report).to_svg().starts_with("<svg"));
}

#[test]
fn without_noise_the_pinhole_gaze_error_is_below_a_millimetre() {
    let report = small_gaze(Noise::off());
    let pinhole = &report.methods[0];
    for (_, e) in &pinhole.trials {
        assert!(*e < 0.001, "{e}");
    }
}

#[test]
fn without_noise_every_task_succeeds() {
    let (m, c) = assist();
    let experiment = tasks::TaskExperiment {
        subjects: 1,
        repeats: 2,
        seed: 1,
        noise: Noise::off(),
    };
    let report = tasks::run(&experiment, &m, &c, &mut |_, _| {}).unwrap();
    for t in &report.trials {
        assert!(t.outcome.success(), "{:?}", t.outcome);
    }
}
