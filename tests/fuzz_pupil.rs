//! Fuzz target: Pupil's network messages — ZMTP 3.0 framing (`FrameDecoder` over a byte
//! stream cut into random pieces, `MessageAssembler`, greeting and READY checks) and the gaze
//! datum (`PupilMapping::parse`, msgpack). Inputs: valid sessions and messages mutated byte by
//! byte, oversized frame lengths, random bytes. No panic; frames stay within the decoder's
//! limit; a datum that parses is a well-formed sample. `GAZEGRAMMAR_FUZZ_CASES` sets the count.

mod common;

#[path = "fuzz/pupil.rs"]
mod checks;
#[path = "fuzz/mod.rs"]
mod shared;

use common::fuzz;
use gazegrammar::perception::eyetracker::zmtp::{SocketType, encode_message, greeting, ready};
use proptest::prelude::*;

/// A gaze datum as Pupil Capture publishes it (msgpack map).
fn datum(x: f64, y: f64, confidence: f64, t: f64) -> Vec<u8> {
    #[derive(serde::Serialize)]
    struct Datum {
        topic: &'static str,
        norm_pos: (f64, f64),
        confidence: f64,
        timestamp: f64,
    }
    rmp_serde::to_vec_named(&Datum {
        topic: "gaze.3d.01.",
        norm_pos: (x, y),
        confidence,
        timestamp: t,
    })
    .expect("msgpack")
}

/// A SUB session as the peer sends it: greeting, READY, then gaze messages.
fn session() -> Vec<u8> {
    let mut bytes = greeting().to_vec();
    bytes.extend(ready(SocketType::Pub));
    for i in 0..5 {
        let payload = datum(0.5, 0.5, 0.9, i as f64);
        bytes.extend(encode_message(&[checks::TOPIC, &payload]));
    }
    bytes
}

proptest! {
    #![proptest_config(fuzz::config(1000))]

    #[test]
    fn any_zmtp_stream(bytes in prop_oneof![4 => fuzz::mutated(vec![session()]), 1 => fuzz::bytes(600)],
                       piece in 1usize..97) {
        checks::check_stream(&bytes, piece);
    }

    #[test]
    fn any_gaze_datum(payload in prop_oneof![
        4 => fuzz::mutated(vec![datum(0.5, 0.25, 0.9, 12.5), datum(-1.0, 2.0, 1.0, -3.0)]),
        1 => (any::<f64>(), any::<f64>(), any::<f64>(), any::<f64>()).prop_map(|(x, y, c, t)| datum(x, y, c, t)),
        1 => fuzz::bytes(100),
    ]) {
        checks::check_message(&[checks::TOPIC.to_vec(), payload]);
    }
}
