//! `eval tasks` with the fitted gaze budget: each participant's TCP offset calibration first,
//! as in the paper, gives Reach1 at least 96%; without it the figures drop, and the README
//! states both (its table is computed here). Failures are told apart by origin: put in by
//! the hand's failure model, or produced by the simulation.

mod common;

use std::path::Path;

use gazegrammar::eval::tasks::{TaskExperiment, TaskReport, run};
use gazegrammar::sim::setup::load_assist;
use gazegrammar::sim::{Action, Origin, Task};

fn experiment(tcp_calibration: bool) -> TaskReport {
    let verified = load_assist(Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap();
    let experiment = TaskExperiment {
        tcp_calibration,
        ..TaskExperiment::default()
    };
    run(&experiment, &verified, &mut |_, _| {}).unwrap()
}

/// Successes and attempts of `action` over both tasks and all participants.
fn action(report: &TaskReport, action: Action) -> (usize, usize) {
    report
        .counts()
        .values()
        .filter_map(|row| row.get(&action))
        .fold((0, 0), |(a, b), (ok, n)| (a + ok, b + n))
}

fn percent((ok, n): (usize, usize)) -> String {
    format!("{:.0}%", 100.0 * ok as f64 / n.max(1) as f64)
}

/// The README's row of one run: Reach1, PP, PPP, failures assumed and simulated.
fn row(name: &str, report: &TaskReport) -> String {
    let (assumed, simulated) = report
        .failures
        .iter()
        .fold((0, 0), |(a, s), c| (a + c.assumed, s + c.simulated));
    format!(
        "| {name} | {} | {} | {} | {assumed} | {simulated} |\n",
        percent(action(report, Action::Reach1)),
        percent(report.overall(Task::PickPlace)),
        percent(report.overall(Task::PickPourPlace)),
    )
}

#[test]
fn with_the_tcp_offset_calibration_reach1_is_at_least_96_percent_and_the_readme_says_without() {
    let calibrated = experiment(true);
    let (ok, n) = action(&calibrated, Action::Reach1);
    assert_eq!(n, 50, "every trial attempts Reach1");
    assert!(
        ok * 100 >= 96 * n,
        "Reach1 {ok}/{n}\n{}",
        calibrated.table()
    );
    assert_eq!(
        calibrated.calibrations.len(),
        5,
        "one calibration per participant"
    );
    let uncalibrated = experiment(false);
    assert!(uncalibrated.calibrations.is_empty());
    let table = String::from(
        "| seed 1, 5 × 5 × {PP, PPP} | Reach1 | PP | PPP | failed: assumed | failed: simulated |\n|---|---:|---:|---:|---:|---:|\n",
    ) + &row("with the TCP offset calibration", &calibrated)
        + &row("without it", &uncalibrated);
    common::doc::assert_table("README.md", "tasks", &table);
}

#[test]
fn each_failure_has_its_origin_in_every_output() {
    let report = experiment(true);
    for t in &report.trials {
        assert_eq!(t.origin, t.outcome.failure.as_ref().map(|f| f.origin()));
    }
    let failed = report.trials.iter().filter(|t| t.origin.is_some()).count();
    let counted: usize = report
        .failures
        .iter()
        .map(|c| c.assumed + c.simulated)
        .sum();
    assert_eq!(failed, counted, "each failed trial counted once");
    let assumed = report
        .trials
        .iter()
        .filter(|t| t.origin == Some(Origin::Assumed))
        .count();
    assert_eq!(
        assumed,
        report.failures.iter().map(|c| c.assumed).sum::<usize>()
    );
    // The CSV's two columns add up to the same counts.
    let csv = report.csv();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("task,participant,action,successes,attempts,failures_assumed,failures_simulated")
    );
    let (a, s) = lines.fold((0, 0), |(a, s), line| {
        let f: Vec<&str> = line.split(',').collect();
        (
            a + f[5].parse::<usize>().unwrap(),
            s + f[6].parse::<usize>().unwrap(),
        )
    });
    assert_eq!(a + s, failed);
    let table = report.table();
    assert!(
        table.contains("assumed") && table.contains("simulated"),
        "{table}"
    );
    let json = serde_json::to_value(&report).unwrap();
    assert!(json["failures"].is_array() && json["trials"][0].get("origin").is_some());
}
