//! Streaming a recording: records in file order (which our writer keeps in log-time order),
//! with memory bounded by one chunk, never the file. A truncated or corrupt file yields
//! everything before the damage, then one typed error. Messages are lent, not copied out:
//! each is valid until the next call.

use std::collections::{BTreeMap, BTreeSet};
use std::io::{self, Read};
use std::sync::Arc;

use mcap::records::{Record, op};
use mcap::sans_io::linear_reader::{LinearReadEvent, LinearReader, LinearReaderOptions};
use thiserror::Error;

/// Channel id, sequence, log time and publish time.
const MESSAGE_HEADER_LEN: usize = 2 + 4 + 8 + 8;

/// The largest record we accept, bytes (a corrupt length cannot make us allocate more).
pub const RECORD_LIMIT: usize = 64 << 20;

/// A file that cannot be read further.
#[derive(Debug, Error)]
pub enum ReadError {
    /// The file could not be read.
    #[error("reading the file: {0}")]
    Io(#[from] io::Error),
    /// The bytes are not (any more) a valid MCAP file: truncated, corrupt, or not MCAP.
    #[error("not a valid MCAP file from here on: {0}")]
    Mcap(#[from] mcap::McapError),
    /// A message on a channel that was never declared.
    #[error("message on undeclared channel {0}")]
    UnknownChannel(u16),
    /// A message record too short for its header.
    #[error("message record of {0} bytes, shorter than its header")]
    ShortMessage(usize),
}

/// A channel of the file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Channel {
    /// Its topic.
    pub topic: Arc<str>,
    /// Its schema's name (the ROS 2 type), empty when it has none.
    pub schema: Arc<str>,
    /// Its message encoding (`cdr`).
    pub encoding: Arc<str>,
}

/// One record of interest; a message's channel and payload are lent by the reader.
#[derive(Clone, Debug, PartialEq)]
pub enum Item<'a> {
    /// A channel is declared (before its first message).
    Channel(Channel),
    /// A message.
    Message {
        /// Its channel.
        channel: &'a Channel,
        /// Log time, nanoseconds.
        log_time_ns: u64,
        /// The payload.
        data: &'a [u8],
    },
    /// An attachment.
    Attachment {
        /// Its name.
        name: String,
        /// Its bytes.
        data: Vec<u8>,
    },
    /// A metadata record.
    Metadata {
        /// Its name.
        name: String,
        /// Its entries.
        entries: BTreeMap<String, String>,
    },
}

/// What the reader found: a message (channel id, log time; its payload in `payload`) or
/// another item.
enum Found {
    Message(u16, u64),
    Other(Item<'static>),
}

/// Reads a recording's records one by one.
pub struct RecordingReader<R: Read> {
    source: R,
    reader: LinearReader,
    schemas: BTreeMap<u16, Arc<str>>,
    channels: BTreeMap<u16, Channel>,
    /// Topics whose messages are returned (all when `None`).
    only: Option<Vec<String>>,
    /// Channels whose messages are skipped without a copy.
    skipped: BTreeSet<u16>,
    /// The payload of the message last returned (reused: no allocation per message).
    payload: Vec<u8>,
    done: bool,
}

impl<R: Read> RecordingReader<R> {
    /// A reader of `source` (the whole file from its first byte).
    pub fn new(source: R) -> Self {
        let options = LinearReaderOptions::default().with_record_length_limit(RECORD_LIMIT);
        RecordingReader {
            source,
            reader: LinearReader::new_with_options(options),
            schemas: BTreeMap::new(),
            channels: BTreeMap::new(),
            only: None,
            skipped: BTreeSet::new(),
            payload: Vec::new(),
            done: false,
        }
    }

    /// Returns only the messages of these topics (the others are not even copied out of
    /// their chunk); channel declarations, attachments and metadata still come.
    pub fn only(mut self, topics: &[&str]) -> Self {
        self.only = Some(topics.iter().map(|t| t.to_string()).collect());
        self
    }

    /// The next item; `None` at the end of the file or after an error.
    pub fn next_item(&mut self) -> Option<Result<Item<'_>, ReadError>> {
        if self.done {
            return None;
        }
        let found = self.advance();
        if !matches!(found, Some(Ok(_))) {
            self.done = true;
        }
        Some(match found? {
            Ok(Found::Message(channel_id, log_time_ns)) => match self.channels.get(&channel_id) {
                Some(channel) => Ok(Item::Message {
                    channel,
                    log_time_ns,
                    data: &self.payload,
                }),
                None => {
                    self.done = true;
                    Err(ReadError::UnknownChannel(channel_id))
                }
            },
            Ok(Found::Other(item)) => Ok(item),
            Err(e) => Err(e),
        })
    }

    fn advance(&mut self) -> Option<Result<Found, ReadError>> {
        while let Some(event) = self.reader.next_event() {
            let record = match event {
                Ok(LinearReadEvent::ReadRequest(need)) => {
                    let read = loop {
                        match self.source.read(self.reader.insert(need)) {
                            Ok(n) => break n,
                            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                            Err(e) => return Some(Err(e.into())),
                        }
                    };
                    self.reader.notify_read(read);
                    continue;
                }
                Ok(LinearReadEvent::Record { data, opcode }) if opcode == op::MESSAGE => {
                    // The hot path, read by hand: channel id u16, sequence u32, log time u64,
                    // publish time u64 (little-endian), then the payload.
                    let Some((head, payload)) = data.split_at_checked(MESSAGE_HEADER_LEN) else {
                        return Some(Err(ReadError::ShortMessage(data.len())));
                    };
                    let channel_id = u16::from_le_bytes([head[0], head[1]]);
                    if self.skipped.contains(&channel_id) {
                        continue;
                    }
                    let mut time = [0; 8];
                    time.copy_from_slice(&head[6..14]);
                    self.payload.clear();
                    self.payload.extend_from_slice(payload);
                    return Some(Ok(Found::Message(channel_id, u64::from_le_bytes(time))));
                }
                Ok(LinearReadEvent::Record { data, opcode }) => mcap::parse_record(opcode, data),
                Err(e) => return Some(Err(e.into())),
            };
            match record {
                Err(e) => return Some(Err(e.into())),
                Ok(Record::Schema { header, .. }) => {
                    self.schemas.insert(header.id, header.name.into());
                }
                Ok(Record::Channel(c)) => {
                    let schema = self
                        .schemas
                        .get(&c.schema_id)
                        .cloned()
                        .unwrap_or_else(|| "".into());
                    let channel = Channel {
                        topic: c.topic.into(),
                        schema,
                        encoding: c.message_encoding.into(),
                    };
                    // Chunks and the summary declare a channel again.
                    if self.channels.get(&c.id) != Some(&channel) {
                        let wanted = self
                            .only
                            .as_ref()
                            .is_none_or(|only| only.iter().any(|t| **t == *channel.topic));
                        if wanted {
                            self.skipped.remove(&c.id);
                        } else {
                            self.skipped.insert(c.id);
                        }
                        self.channels.insert(c.id, channel.clone());
                        return Some(Ok(Found::Other(Item::Channel(channel))));
                    }
                }
                Ok(Record::Attachment { header, data, .. }) => {
                    return Some(Ok(Found::Other(Item::Attachment {
                        name: header.name,
                        data: data.into_owned(),
                    })));
                }
                Ok(Record::Metadata(m)) => {
                    return Some(Ok(Found::Other(Item::Metadata {
                        name: m.name,
                        entries: m.metadata,
                    })));
                }
                Ok(_) => {}
            }
        }
        None
    }
}
