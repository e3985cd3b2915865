//! Fuzz target: dashboard lines, both ways: replies read by the client (`parse_reply` for
//! every command) and commands answered by `ursim` (`Controller::dashboard`). Inputs: random
//! lines, real replies and commands mutated byte by byte. No panic; a reply never repeats a
//! long input whole. `GAZEGRAMMAR_FUZZ_CASES` sets the count.

mod common;

use common::fuzz;
use gazegrammar::drivers::ur::dashboard::{DashboardCommand, parse_reply};
use gazegrammar::ursim::controller::{Controller, ControllerConfig};
use proptest::prelude::*;

fn lines() -> Vec<Vec<u8>> {
    let mut out: Vec<Vec<u8>> = DashboardCommand::ALL
        .iter()
        .map(|c| c.text().as_bytes().to_vec())
        .collect();
    out.extend(
        [
            "Robotmode: RUNNING",
            "Safetymode: PROTECTIVE_STOP",
            "STOPPED gg_move_1",
            "Program running: false",
            "URSoftware 3.15.7.106331 (Sep 14 2022)",
            "UR10",
            "Failed to execute: play",
        ]
        .map(|s| s.as_bytes().to_vec()),
    );
    out
}

fn check(bytes: &[u8]) -> Result<(), TestCaseError> {
    let line = String::from_utf8_lossy(bytes);
    for command in DashboardCommand::ALL {
        let _ = parse_reply(command, &line);
    }
    let mut c = Controller::new(ControllerConfig::default());
    let answer = c.dashboard(&line);
    prop_assert!(answer.reply.len() <= 200, "{}", answer.reply.len());
    Ok(())
}

proptest! {
    #![proptest_config(fuzz::config(256))]

    #[test]
    fn random_lines_never_panic(bytes in fuzz::bytes(300)) {
        check(&bytes)?;
    }

    #[test]
    fn real_lines_mutated_never_panic(bytes in fuzz::mutated(lines())) {
        check(&bytes)?;
    }
}
