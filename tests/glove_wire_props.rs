//! Property tests of the glove wire format: arbitrary lines give a value or a typed error,
//! never a panic; what we write reads back exactly.

use gazegrammar::drivers::glove::wire::{GloveCommand, GloveLine, GloveSample};
use proptest::prelude::*;

fn finite() -> impl Strategy<Value = f64> {
    -1e6f64..1e6
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_lines_never_panic(line in "\\PC{0,300}") {
        let _ = GloveLine::parse(&line);
        let _ = GloveCommand::parse(&line);
        let _ = GloveLine::parse(&format!("S {line}"));
    }

    #[test]
    fn samples_round_trip(time_ms in any::<u64>(), moving in any::<bool>(), t in finite(), v in finite(), f in [finite(), finite(), finite()]) {
        let line = GloveLine::Sample(GloveSample { time_ms, moving, tension_n: t, voltage_v: v, forces_n: f });
        prop_assert_eq!(GloveLine::parse(&line.line()).unwrap(), line);
    }

    #[test]
    fn commands_round_trip(force in 0.0f64..=1.0) {
        let c = GloveCommand::Close(force);
        prop_assert_eq!(GloveCommand::parse(&c.line()).unwrap(), c);
    }
}

#[test]
fn bad_values_are_typed_errors() {
    assert!(GloveLine::parse("S 1 0 nan 1 1 1 1").is_err());
    assert!(GloveLine::parse("S 1 2 1 1 1 1 1").is_err());
    assert!(GloveLine::parse("S 1 0 1 1 1 1").is_err());
    assert!(GloveCommand::parse("CLOSE 1.5").is_err());
    assert!(GloveCommand::parse("CLOSE inf").is_err());
    assert!(GloveLine::parse(&"S".repeat(300)).is_err());
}
