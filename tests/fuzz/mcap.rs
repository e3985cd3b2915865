//! Recordings: the MCAP reader, the CDR decoding of every message to its type, `replay`.

use gazegrammar::record::reader::{Item, RecordingReader};
use gazegrammar::ros2msg::{Message, decode};

/// A message as read: schema, log time, payload.
pub type Read = (String, u64, Vec<u8>);

type Decoder = fn(&[u8]) -> bool;

/// Our CDR decoder of a schema (true when the payload decodes).
pub fn decoder(schema: &str) -> Decoder {
    fn ok<M: Message>(data: &[u8]) -> bool {
        decode::<M>(data).is_ok()
    }
    macro_rules! by_type {
        ($($ty:ty),*) => {
            $( if schema == <$ty as Message>::TYPE_NAME { return ok::<$ty>; } )*
        };
    }
    gazegrammar::with_recorded_types!(by_type);
    |_| false
}

/// Every message read (each decoded to its type), and whether the file ended in damage.
pub fn read(bytes: &[u8]) -> (Vec<Read>, bool) {
    let mut reader = RecordingReader::new(bytes);
    let mut messages = Vec::new();
    while let Some(item) = reader.next_item() {
        match item {
            Ok(Item::Message {
                channel,
                log_time_ns,
                data,
            }) => {
                decoder(&channel.schema)(data);
                messages.push((channel.schema.to_string(), log_time_ns, data.to_vec()));
            }
            Ok(_) => {}
            Err(e) => {
                let _ = e.to_string();
                return (messages, true);
            }
        }
    }
    (messages, false)
}

/// A damaged copy of a recording whose messages are `original`: no panic, the messages read
/// before the damage are exactly the recorded ones, and none is lost without damage. With
/// `replay`, the copy is also replayed (never a panic). True when the copy was found damaged.
pub fn check(bytes: &[u8], original: &[Read], replay: bool) -> bool {
    let (messages, damaged) = read(bytes);
    assert!(
        messages.len() <= original.len(),
        "more messages than recorded"
    );
    for (i, (got, want)) in messages.iter().zip(original).enumerate() {
        assert_eq!(got, want, "message {i} read back changed");
    }
    if !damaged {
        assert_eq!(
            messages.len(),
            original.len(),
            "messages lost without damage"
        );
    }
    if replay {
        let _ = gazegrammar::record::replay::replay(bytes, None);
    }
    damaged
}
