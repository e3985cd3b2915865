//! Fuzz target: the glove's wire format, both ways (`GloveLine::parse` on the host,
//! `GloveCommand::parse` on the glove), and the driver reading a stream of such lines. Inputs:
//! random lines, valid lines mutated byte by byte. No panic; a line that parses as a sample
//! has finite fields; garbage never becomes a reading. `GAZEGRAMMAR_FUZZ_CASES` sets the
//! count.

mod common;

use std::io;

use common::fuzz;
use gazegrammar::drivers::glove::driver::GloveDriver;
use gazegrammar::drivers::glove::transport::GloveTransport;
use gazegrammar::drivers::glove::wire::{GloveCommand, GloveLine, GloveSample};
use gazegrammar::engine::Glove;
use proptest::prelude::*;

fn lines() -> Vec<Vec<u8>> {
    let sample = GloveLine::Sample(GloveSample {
        time_ms: 120,
        moving: true,
        tension_n: 3.5,
        voltage_v: 4.0,
        forces_n: [1.0, 0.5, 0.25],
    });
    [
        sample.line(),
        GloveLine::Ack("CLOSE 0.6".into()).line(),
        GloveLine::Fault("motor".into()).line(),
        GloveLine::Watchdog.line(),
        GloveCommand::Close(0.6).line(),
        GloveCommand::Open.line(),
        GloveCommand::Hold.line(),
        GloveCommand::Alive.line(),
    ]
    .map(String::into_bytes)
    .to_vec()
}

/// A transport that hands the driver given lines, once.
struct Lines(Vec<String>);

impl GloveTransport for Lines {
    fn send_line(&mut self, _line: &str) -> io::Result<()> {
        Ok(())
    }
    fn read_lines(&mut self) -> io::Result<Vec<String>> {
        Ok(std::mem::take(&mut self.0))
    }
}

fn check(bytes: &[u8]) -> Result<(), TestCaseError> {
    let text = String::from_utf8_lossy(bytes);
    let lines: Vec<String> = text.split('\n').map(str::to_string).collect();
    let mut valid = 0;
    for line in &lines {
        if let Ok(GloveLine::Sample(s)) = GloveLine::parse(line) {
            valid += 1;
            prop_assert!(s.tension_n.is_finite() && s.voltage_v.is_finite());
            prop_assert!(s.forces_n.iter().all(|f| f.is_finite()));
        }
        let _ = GloveCommand::parse(line);
    }
    let mut driver = GloveDriver::new(Lines(lines));
    let _ = driver.poll(0.0);
    if valid == 0 {
        prop_assert_eq!(
            driver.reading().tendon_tension,
            0.0,
            "garbage is not a reading"
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(fuzz::config(256))]

    #[test]
    fn random_lines_never_panic(bytes in fuzz::bytes(400)) {
        check(&bytes)?;
    }

    #[test]
    fn valid_lines_mutated_never_panic(bytes in fuzz::mutated(lines())) {
        check(&bytes)?;
    }
}
