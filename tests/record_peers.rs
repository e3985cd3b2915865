//! Our recordings read by independent readers: PyPI `mcap` with `mcap-ros2-support`'s decoder
//! and `rosbags`' AnyReader decode every message of every channel, and the values they see are
//! the values we wrote (the optional depth images too).
#![cfg(feature = "mcap")]

mod common;

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufReader;
use std::path::Path;
use std::process::Command;

use serde_json::Value;

use common::peers;
use common::recording::{record_depth_images, record_with_stop};
use gazegrammar::record::topics::{DEPTH_CAMERA_INFO, DEPTH_IMAGE};
use gazegrammar::record::{Item, RecordingReader};
use gazegrammar::ros2msg::{Message, decode};

/// A payload decoded by our types, as JSON values.
fn ours(schema: &str, data: &[u8]) -> Value {
    fn json<M: Message>(data: &[u8]) -> Value {
        serde_json::to_value(decode::<M>(data).expect("our payloads decode")).unwrap()
    }
    macro_rules! by_type {
        ($($ty:ty),*) => {
            $( if schema == <$ty as Message>::TYPE_NAME { return json::<$ty>(data); } )*
        };
    }
    gazegrammar::with_recorded_types!(by_type);
    panic!("no type for schema {schema}");
}

/// The sum of every number, bool and string length, in field order (the peers' digest).
fn digest(v: &Value) -> f64 {
    match v {
        Value::Bool(b) => f64::from(u8::from(*b)),
        Value::Number(n) => n.as_f64().unwrap(),
        Value::String(s) => s.len() as f64,
        Value::Array(a) => a.iter().map(digest).sum(),
        Value::Object(o) => o.values().map(digest).sum(),
        Value::Null => 0.0,
    }
}

/// Equal as values; numbers within the precision of a `float32`.
fn same(a: &Value, b: &Value, path: &str) {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!(
                (x - y).abs() <= 1e-6 * x.abs().max(1.0),
                "{path}: {x} vs {y}"
            );
        }
        (Value::Object(x), Value::Object(y)) => {
            let keys: Vec<_> = x.keys().collect();
            assert_eq!(keys, y.keys().collect::<Vec<_>>(), "{path}: fields");
            for k in keys {
                same(&x[k], &y[k], &format!("{path}.{k}"));
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{path}: length");
            for (i, (x, y)) in x.iter().zip(y).enumerate() {
                same(x, y, &format!("{path}[{i}]"));
            }
        }
        _ => assert_eq!(a, b, "{path}"),
    }
}

struct Topic {
    schema: String,
    count: u64,
    first: Value,
    last: Value,
    digest: f64,
}

/// Reads `file` with our reader and with both peers, checks that they see every channel with
/// the same messages, and returns our topics and attachments.
fn read_by_everyone(file: &Path) -> (BTreeMap<String, Topic>, Value) {
    let python = peers::python(&["mcap", "mcap_ros2", "rosbags"]);
    let out = Command::new(python)
        .arg(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/peers/read_mcap.py"
        ))
        .arg(file)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let peers: Value = serde_json::from_slice(&out.stdout).unwrap();

    let mut topics: BTreeMap<String, Topic> = BTreeMap::new();
    let mut reader = RecordingReader::new(BufReader::new(File::open(file).unwrap()));
    while let Some(item) = reader.next_item() {
        if let Item::Message { channel, data, .. } = item.unwrap() {
            let value = ours(&channel.schema, data);
            let d = digest(&value);
            let t = topics
                .entry(channel.topic.to_string())
                .or_insert_with(|| Topic {
                    schema: channel.schema.to_string(),
                    count: 0,
                    first: value.clone(),
                    last: Value::Null,
                    digest: 0.0,
                });
            t.count += 1;
            t.digest += d;
            t.last = value;
        }
    }
    for reader in ["mcap", "rosbags"] {
        let theirs = peers[reader]["topics"].as_object().unwrap();
        assert_eq!(theirs.len(), topics.len(), "{reader}: channels");
        for (topic, t) in &topics {
            let p = &theirs[topic];
            assert_eq!(p["schema"], t.schema.as_str(), "{reader} {topic}");
            assert_eq!(p["count"], t.count, "{reader} {topic}: messages");
            same(&t.first, &p["first"], &format!("{reader} {topic} first"));
            same(&t.last, &p["last"], &format!("{reader} {topic} last"));
            let d = p["digest"].as_f64().unwrap();
            assert!(
                (d - t.digest).abs() <= 1e-9 * t.digest.abs().max(1.0),
                "{reader} {topic}: digest of every message {d} vs ours {}",
                t.digest
            );
        }
    }
    (topics, peers)
}

#[test]
fn mcap_and_rosbags_decode_every_channel_to_the_values_we_wrote() {
    // Every channel has messages in it, the emergency stop and the reset too.
    let file = record_with_stop(&format!("peers-{}", std::process::id()));
    let (topics, peers) = read_by_everyone(&file);
    assert_eq!(
        topics.len(),
        gazegrammar::record::topics::ALL.len() - gazegrammar::record::topics::ON_DEMAND.len(),
        "every channel but the depth images has messages"
    );

    let mut attachments = BTreeMap::new();
    let mut reader = RecordingReader::new(BufReader::new(File::open(&file).unwrap()));
    while let Some(item) = reader.next_item() {
        if let Item::Attachment { name, data } = item.unwrap() {
            attachments.insert(name, String::from_utf8(data).unwrap());
        }
    }
    let mcap = &peers["mcap"];
    assert_eq!(mcap["profile"], "ros2");
    assert_eq!(mcap["library"], gazegrammar::record::LIBRARY);
    assert_eq!(mcap["chunk_compressions"], serde_json::json!(["zstd"]));
    assert_eq!(mcap["message_encodings"], serde_json::json!(["cdr"]));
    assert_eq!(mcap["schema_encodings"], serde_json::json!(["ros2msg"]));
    assert!(mcap["metadata"]["session"].is_object());
    let stored: BTreeMap<String, String> =
        serde_json::from_value(mcap["attachments"].clone()).unwrap();
    assert_eq!(stored, attachments);
    assert_eq!(
        attachments["grammar/grammars/assist.grammar"],
        std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/grammars/assist.grammar"
        ))
        .unwrap()
    );
}

#[test]
fn mcap_and_rosbags_decode_the_depth_images_and_their_camera_info() {
    let run = record_depth_images(&format!("peers-depth-{}", std::process::id()), 4, 5.0);
    let (topics, peers) = read_by_everyone(&run.path);
    for (topic, schema) in [
        (DEPTH_IMAGE, "sensor_msgs/msg/Image"),
        (DEPTH_CAMERA_INFO, "sensor_msgs/msg/CameraInfo"),
    ] {
        assert_eq!(topics[topic].schema, schema);
        assert_eq!(topics[topic].count, 15, "{topic}: 5 Hz for 3 s");
    }
    // 320×180 16UC1: the peers saw the whole image (its bytes are in the digest too).
    let last = &peers["rosbags"]["topics"][DEPTH_IMAGE]["last"];
    assert_eq!(
        (last["width"].as_u64(), last["height"].as_u64()),
        (Some(320), Some(180))
    );
    assert_eq!(last["encoding"], "16UC1");
    assert_eq!(last["data"].as_array().map(Vec::len), Some(320 * 180 * 2));
}
