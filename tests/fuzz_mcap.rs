//! Fuzz target: recordings — the MCAP reader (`RecordingReader`), the CDR decoding of every
//! message to its type, and `replay` on the whole file. Inputs: a short recorded session
//! mutated byte by byte (bit flips, overwrites, insertions, deletions, duplicated stretches,
//! truncation) and message payloads mutated alone, or random bytes. No panic; the messages
//! read before any damage are exactly the recorded ones; a payload decodes or is a typed
//! error. `GAZEGRAMMAR_FUZZ_CASES` sets the count.
#![cfg(feature = "mcap")]

mod common;

#[path = "fuzz/mcap.rs"]
mod checks;
#[path = "fuzz/mod.rs"]
mod shared;

use std::sync::OnceLock;

use common::{fuzz, hostile};
use proptest::prelude::*;

/// A 1.5 s session (seed 3), recorded through the library.
fn recording() -> &'static [u8] {
    static BYTES: OnceLock<Vec<u8>> = OnceLock::new();
    BYTES.get_or_init(|| {
        let name = format!("fuzz-mcap-{}", std::process::id());
        let (mut world, shared, path) =
            common::recording::recorded_world(&name, gazegrammar::sim::Noise::default());
        world
            .run_until(1.5, |w| w.palm(), |_, _| false, &mut |_| {})
            .expect("the session runs");
        drop(world);
        shared.borrow_mut().finish().expect("the file is finished");
        std::fs::read(path).expect("the recording")
    })
}

fn original() -> &'static [checks::Read] {
    static MESSAGES: OnceLock<Vec<checks::Read>> = OnceLock::new();
    MESSAGES.get_or_init(|| {
        let (messages, damaged) = checks::read(recording());
        assert!(
            !damaged && messages.len() > 100,
            "{} messages",
            messages.len()
        );
        messages
    })
}

proptest! {
    #![proptest_config(fuzz::config(300))]

    #[test]
    fn any_recording(edits in fuzz::mutations(4), replay in 0u8..20) {
        let bytes = hostile::mutate(recording(), &edits);
        checks::check(&bytes, original(), replay == 0);
    }

    #[test]
    fn any_payload(pick in any::<usize>(), edits in fuzz::mutations(6), random in fuzz::bytes(200), raw in any::<bool>()) {
        let (schema, _, payload) = &original()[pick % original().len()];
        let bytes = if raw { random } else { hostile::mutate(payload, &edits) };
        checks::decoder(schema)(&bytes);
    }
}
