//! The fit of the gaze budget (`eval::fit`): the defaults it produced score far better on
//! its objective than the search's start and have every one of the paper's verdicts on each
//! of seeds 1–5; the search is seeded (the same settings, the same result) and never ends
//! worse than where it started.

use std::path::Path;

use gazegrammar::eval::fit::{self, Candidate, FitConfig};
use gazegrammar::eval::gaze::{self, GazeExperiment};
use gazegrammar::machine::Verified;
use gazegrammar::sim::budget::GazeBudget;
use gazegrammar::sim::setup::load_assist;

fn assist() -> Verified {
    load_assist(Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap()
}

#[test]
fn the_defaults_score_better_than_the_start_with_every_verdict_on_each_seed() {
    let verified = assist();
    let config = FitConfig {
        threads: 2,
        ..FitConfig::default()
    };
    let base = GazeExperiment::default();
    let defaults = Candidate {
        budget: GazeBudget::paper(),
        head_share: gaze::HEAD_SHARE,
    };
    let fitted = fit::score(&defaults, &base, &config, &verified).unwrap();
    let start = fit::score(&fit::start(), &base, &config, &verified).unwrap();
    assert_eq!(fitted.verdicts_match, config.seeds.len(), "{fitted:?}");
    assert!(
        fitted.total * 4.0 < start.total,
        "fitted {fitted:?}\nstart {start:?}"
    );
}

#[test]
fn the_search_is_seeded_and_never_worse_than_its_start() {
    let verified = assist();
    // A small experiment and a short search: what is checked is the search, not the fit.
    let base = GazeExperiment {
        subjects: 3,
        targets: 4,
        ..GazeExperiment::default()
    };
    let config = FitConfig {
        seeds: vec![1],
        samples: 3,
        evaluations: 8,
        threads: 2,
        ..FitConfig::default()
    };
    let run = || {
        let mut seen = 0;
        let fit = fit::search(&fit::start(), &base, &config, &verified, &mut |n, _| {
            seen = n
        })
        .unwrap();
        (fit, seen)
    };
    let (a, seen) = run();
    let (b, _) = run();
    assert_eq!(a, b);
    assert_eq!((a.evaluations, seen), (8, 8));
    let start = fit::score(&fit::start(), &base, &config, &verified).unwrap();
    assert!(a.score.total <= start.total, "{a:?}\nstart {start:?}");
}
