//! Our CDR against `cdr-encoding`, the crate the ROS 2 node's DDS stack (RustDDS) encodes
//! with: every message of a recorded session (every channel, the emergency stop and reset
//! too) decodes to the same value through both, and both encode that value to the same bytes,
//! the payload as recorded. Bad bodies are typed errors, never a panic.
#![cfg(feature = "mcap")]

mod common;

use std::collections::BTreeSet;
use std::fs::File;
use std::io::BufReader;

use byteorder::LittleEndian;
use gazegrammar::record::{Item, RecordingReader};
use gazegrammar::ros2msg::cdr::HEADER;
use gazegrammar::ros2msg::{CdrError, Message, decode, encode};

use common::recording::record_with_stop;

/// Checks one payload of type `M` against `cdr-encoding`.
fn same_as_cdr_encoding<M: Message + PartialEq + std::fmt::Debug>(payload: &[u8]) {
    let ours: M = decode(payload).expect("our payloads decode");
    let (theirs, _) = cdr_encoding::from_bytes::<M, LittleEndian>(&payload[4..])
        .expect("cdr-encoding decodes our payloads");
    assert_eq!(ours, theirs, "{}", M::TYPE_NAME);
    let mut bytes = HEADER.to_vec();
    cdr_encoding::to_writer::<M, LittleEndian, _>(&mut bytes, &ours).unwrap();
    assert_eq!(bytes, payload, "{}: cdr-encoding's bytes", M::TYPE_NAME);
    assert_eq!(
        encode(&ours).unwrap(),
        payload,
        "{}: our bytes",
        M::TYPE_NAME
    );
}

/// The check of the schema's type.
fn check(schema: &str) -> fn(&[u8]) {
    macro_rules! by_type {
        ($($ty:ty),*) => {
            $( if schema == <$ty as Message>::TYPE_NAME { return same_as_cdr_encoding::<$ty>; } )*
        };
    }
    gazegrammar::with_recorded_types!(by_type);
    panic!("no type for schema {schema}");
}

#[test]
fn every_recorded_message_is_what_cdr_encoding_reads_and_writes() {
    let file = record_with_stop(&format!("cdr-{}", std::process::id()));
    let mut reader = RecordingReader::new(BufReader::new(File::open(&file).unwrap()));
    let mut topics = BTreeSet::new();
    while let Some(item) = reader.next_item() {
        if let Item::Message { channel, data, .. } = item.unwrap() {
            check(&channel.schema)(data);
            topics.insert(channel.topic.to_string());
        }
    }
    assert_eq!(topics.len(), 20, "every channel was checked");
}

#[test]
fn bad_bodies_are_typed_errors() {
    use gazegrammar::ros2msg::cdr::BodyError;
    use gazegrammar::ros2msg::std_msgs::{Bool, StringMsg};

    fn body<M: Message + std::fmt::Debug>(payload: &[u8]) -> BodyError {
        match decode::<M>(payload) {
            Err(CdrError::Body { source, .. }) => source,
            other => panic!("not a body error: {other:?}"),
        }
    }
    let text = encode(&StringMsg { data: "ab".into() }).unwrap();
    assert_eq!(text, [0, 1, 0, 0, 3, 0, 0, 0, b'a', b'b', 0]);
    for cut in 4..text.len() {
        assert!(matches!(
            body::<StringMsg>(&text[..cut]),
            BodyError::End { at: 0 | 4 }
        ));
    }
    let mut no_nul = text.clone();
    no_nul[10] = b'c';
    assert!(matches!(
        body::<StringMsg>(&no_nul),
        BodyError::Nul { at: 4 }
    ));
    let not_utf8 = [0, 1, 0, 0, 3, 0, 0, 0, 0xff, 0xfe, 0];
    assert!(matches!(
        body::<StringMsg>(&not_utf8),
        BodyError::Utf8 { at: 4 }
    ));
    // A length past the end, not an allocation.
    let huge = [0, 1, 0, 0, 0xff, 0xff, 0xff, 0xff, b'a', 0];
    assert!(matches!(body::<StringMsg>(&huge), BodyError::End { at: 4 }));
    assert!(matches!(body::<Bool>(&[0, 1, 0, 0, 2]), BodyError::Bool(2)));
}
