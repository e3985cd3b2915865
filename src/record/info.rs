//! What a recording holds: its channels with message counts, the time span, the attachments,
//! the session's metadata (the grammar it was made with) and its set-up. Streams the file.

use std::collections::BTreeMap;
use std::io::Read;

use serde::Serialize;

use super::attachment;
use super::reader::{Item, RecordingReader};
use crate::session::Setup;

/// One channel's summary.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct ChannelInfo {
    /// Its ROS 2 type.
    pub schema: String,
    /// Its messages.
    pub messages: u64,
}

/// A recording's summary.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Info {
    /// Channels by topic.
    pub channels: BTreeMap<String, ChannelInfo>,
    /// Every message.
    pub messages: u64,
    /// First and last log time, seconds.
    pub start_s: f64,
    /// Last log time, seconds.
    pub end_s: f64,
    /// Attachments by name, with their size in bytes.
    pub attachments: BTreeMap<String, usize>,
    /// The session's metadata.
    pub metadata: BTreeMap<String, String>,
    /// The stored set-up, if the file has one.
    pub setup: Option<Setup>,
    /// Why the stored set-up does not load, if it does not.
    pub setup_error: Option<String>,
    /// The grammar's name (from the metadata) and its file.
    pub grammar: Option<String>,
    /// The damage that ended the file early, if any.
    pub damage: Option<String>,
}

impl Info {
    /// Seconds between the first and the last message.
    pub fn duration_s(&self) -> f64 {
        (self.end_s - self.start_s).max(0.0)
    }
}

/// Reads the summary of the recording in `source`.
pub fn info<R: Read>(source: R) -> Info {
    let mut info = Info::default();
    let mut first = true;
    let mut reader = RecordingReader::new(source);
    while let Some(item) = reader.next_item() {
        match item {
            Err(e) => info.damage = Some(e.to_string()),
            Ok(Item::Message {
                channel,
                log_time_ns,
                ..
            }) => {
                let t = log_time_ns as f64 * 1e-9;
                if first {
                    info.start_s = t;
                    first = false;
                }
                info.end_s = info.end_s.max(t);
                info.messages += 1;
                let c = info.channels.entry(channel.topic.to_string()).or_default();
                c.schema = channel.schema.to_string();
                c.messages += 1;
            }
            Ok(Item::Channel(channel)) => {
                let c = info.channels.entry(channel.topic.to_string()).or_default();
                c.schema = channel.schema.to_string();
            }
            Ok(Item::Attachment { name, data }) => {
                if let Some(path) = name.strip_prefix(attachment::GRAMMAR) {
                    // The first grammar made the file; later ones are reloads.
                    info.grammar.get_or_insert_with(|| path.to_string());
                } else if name == attachment::SETUP {
                    match Setup::from_yaml(&String::from_utf8_lossy(&data), attachment::SETUP) {
                        Ok(s) => info.setup = Some(s),
                        Err(e) => info.setup_error = Some(e.to_string()),
                    }
                }
                info.attachments.insert(name, data.len());
            }
            Ok(Item::Metadata { name, entries }) if name == attachment::SESSION_METADATA => {
                info.metadata = entries;
            }
            Ok(Item::Metadata { .. }) => {}
        }
    }
    info
}
