//! Streaming a recording: records in file order (which our writer keeps in log-time order),
//! with memory bounded by one chunk, never the file. A truncated or corrupt file yields
//! everything before the damage, then one typed error. A chunk is decompressed whole, in one
//! call, and its records are read in place: messages are lent, not copied out, each valid
//! until the next call. (Damage is found a chunk at a time: a chunk that is cut short, does
//! not decompress, fails its CRC or holds a record that runs past its end yields none of its
//! records.)
//!
//! Every check the file allows is made: the CRC of each chunk's records, of each attachment,
//! of the data section (at its end) and of the summary; a record that cannot be where it is
//! — the reserved opcode `0x00` (what a zeroed stretch reads as), an opcode MCAP does not
//! define (a flipped opcode, which would otherwise skip a whole chunk unnoticed), a summary
//! record in the data section or a data record in the summary, a message index that follows
//! no chunk — is damage; and the summary's statistics must count the messages (per channel),
//! chunks, attachments and metadata records that were read. The files this reads are ours and
//! the ROS tools', which use only the records MCAP defines.

use std::collections::BTreeMap;
use std::io::{self, Read};
use std::ops::Range;
use std::sync::Arc;

use mcap::records::{Record, op};
use mcap::sans_io::linear_reader::{LinearReadEvent, LinearReader, LinearReaderOptions};
use thiserror::Error;

/// Channel id, sequence, log time and publish time.
const MESSAGE_HEADER_LEN: usize = 2 + 4 + 8 + 8;

/// A record's opcode and length.
const RECORD_HEADER_LEN: usize = 1 + 8;

/// The largest record, and the largest decompressed chunk, we accept, bytes (a corrupt length
/// cannot make us allocate more).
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
    /// A chunk compressed other than with zstd (or not at all).
    #[error("chunk compression {0:?} is not supported")]
    Compression(String),
    /// A chunk that does not decompress to its stated size (or states more than
    /// [`RECORD_LIMIT`]).
    #[error("a chunk does not decompress to its {size} bytes: {reason}")]
    Chunk {
        /// The size it states.
        size: u64,
        /// What went wrong.
        reason: String,
    },
    /// A record inside a chunk that runs past the chunk's end.
    #[error("a record at byte {0} of its chunk runs past the chunk's end")]
    ChunkRecord(usize),
    /// A chunk whose records do not have the CRC its header states.
    #[error("a chunk's records fail their CRC (stated {saved:#010x}, computed {calculated:#010x})")]
    ChunkCrc {
        /// The CRC in the chunk's header.
        saved: u32,
        /// The CRC of the records read.
        calculated: u32,
    },
    /// A record with the reserved opcode 0 (a stretch of zeros, for instance).
    #[error("a record with the reserved opcode 0x00 (zeroed or overwritten bytes)")]
    ReservedOpcode,
    /// A record that cannot be where it is (or that MCAP does not define).
    #[error("a record of opcode {opcode:#04x} {where_}, where it cannot be")]
    Misplaced {
        /// Its opcode.
        opcode: u8,
        /// Where it was found.
        where_: &'static str,
    },
    /// The summary's statistics disagree with what the file holds.
    #[error("the summary counts {stated} {what} but the file holds {read}")]
    Statistics {
        /// What is counted (`messages`, `messages on /topic`, `chunks`, ...).
        what: String,
        /// The count in the statistics record.
        stated: u64,
        /// The count read.
        read: u64,
    },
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

/// What the reader found: a message (channel id, log time, its payload's bytes in `records`)
/// or another item.
enum Found {
    Message(u16, u64, Range<usize>),
    Other(Item<'static>),
}

/// The schemas and channels declared so far, which channels are wanted, and what was read.
#[derive(Default)]
struct Channels {
    schemas: BTreeMap<u16, Arc<str>>,
    /// Each channel and whether its messages are returned.
    channels: BTreeMap<u16, (Channel, bool)>,
    /// Topics whose messages are returned (all when `None`).
    only: Option<Vec<String>>,
    /// What was read, for the statistics record.
    counts: Counts,
}

/// The records read so far, as the statistics record counts them.
#[derive(Default)]
struct Counts {
    /// Messages per channel id.
    messages: BTreeMap<u16, u64>,
    chunks: u64,
    attachments: u64,
    metadata: u64,
}

impl Counts {
    /// Compares the counts with the summary's statistics.
    fn check(
        &self,
        stats: &mcap::records::Statistics,
        channels: &Channels,
    ) -> Result<(), ReadError> {
        let mismatch = |what: String, stated: u64, read: u64| {
            (stated != read).then_some(ReadError::Statistics { what, stated, read })
        };
        let total: u64 = self.messages.values().sum();
        let topic = |id: &u16| {
            channels
                .channels
                .get(id)
                .map_or_else(|| format!("channel {id}"), |(c, _)| c.topic.to_string())
        };
        let per_channel = stats
            .channel_message_counts
            .keys()
            .chain(self.messages.keys())
            .find_map(|id| {
                let stated = stats.channel_message_counts.get(id).copied().unwrap_or(0);
                let read = self.messages.get(id).copied().unwrap_or(0);
                mismatch(format!("messages on {}", topic(id)), stated, read)
            });
        let found = mismatch("messages".into(), stats.message_count, total)
            .or(per_channel)
            .or_else(|| mismatch("chunks".into(), stats.chunk_count.into(), self.chunks))
            .or_else(|| {
                let stated = stats.attachment_count.into();
                mismatch("attachments".into(), stated, self.attachments)
            })
            .or_else(|| {
                let stated = stats.metadata_count.into();
                mismatch("metadata records".into(), stated, self.metadata)
            });
        found.map_or(Ok(()), Err)
    }
}

impl Channels {
    /// Reads the record `opcode` with `body`, found at `offset` of the records buffer; `None`
    /// for a record of no interest (or a message of a channel not wanted).
    fn record(
        &mut self,
        opcode: u8,
        body: &[u8],
        offset: usize,
    ) -> Result<Option<Found>, ReadError> {
        match opcode {
            op::MESSAGE => {
                // The hot path, read by hand: channel id u16, sequence u32, log time u64,
                // publish time u64 (little-endian), then the payload.
                let Some(head) = body.get(..MESSAGE_HEADER_LEN) else {
                    return Err(ReadError::ShortMessage(body.len()));
                };
                let channel_id = u16::from_le_bytes([head[0], head[1]]);
                *self.counts.messages.entry(channel_id).or_default() += 1;
                match self.channels.get(&channel_id) {
                    None => Err(ReadError::UnknownChannel(channel_id)),
                    Some((_, false)) => Ok(None),
                    Some((_, true)) => {
                        let mut time = [0; 8];
                        time.copy_from_slice(&head[6..14]);
                        let payload = offset + MESSAGE_HEADER_LEN..offset + body.len();
                        Ok(Some(Found::Message(
                            channel_id,
                            u64::from_le_bytes(time),
                            payload,
                        )))
                    }
                }
            }
            op::SCHEMA | op::CHANNEL | op::ATTACHMENT | op::METADATA => {
                // Parsing an attachment checks its CRC.
                Ok(self.declaration(mcap::parse_record(opcode, body)?))
            }
            op::STATISTICS => match mcap::parse_record(opcode, body)? {
                Record::Statistics(stats) => self.counts.check(&stats, self).map(|()| None),
                _ => Ok(None),
            },
            _ => Ok(None),
        }
    }

    fn declaration(&mut self, record: Record<'_>) -> Option<Found> {
        match record {
            Record::Schema { header, .. } => {
                self.schemas.insert(header.id, header.name.into());
                None
            }
            Record::Channel(c) => {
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
                if self.channels.get(&c.id).map(|(c, _)| c) == Some(&channel) {
                    return None;
                }
                let wanted = self
                    .only
                    .as_ref()
                    .is_none_or(|only| only.iter().any(|t| **t == *channel.topic));
                self.channels.insert(c.id, (channel.clone(), wanted));
                Some(Found::Other(Item::Channel(channel)))
            }
            Record::Attachment { header, data, .. } => {
                self.counts.attachments += 1;
                Some(Found::Other(Item::Attachment {
                    name: header.name,
                    data: data.into_owned(),
                }))
            }
            Record::Metadata(m) => {
                self.counts.metadata += 1;
                Some(Found::Other(Item::Metadata {
                    name: m.name,
                    entries: m.metadata,
                }))
            }
            _ => None,
        }
    }
}

/// The opcode and body of the record at the start of `bytes`; `None` when it runs past the
/// end.
fn split_record(bytes: &[u8]) -> Option<(u8, &[u8])> {
    let (head, rest) = bytes.split_at_checked(RECORD_HEADER_LEN)?;
    let mut len = [0; 8];
    len.copy_from_slice(&head[1..]);
    let len = usize::try_from(u64::from_le_bytes(len)).ok()?;
    Some((head[0], rest.get(..len)?))
}

/// Reads a recording's records one by one.
pub struct RecordingReader<R: Read> {
    source: R,
    reader: LinearReader,
    channels: Channels,
    /// The records of the chunk being read, decompressed (or the last message found outside
    /// any chunk); reused, so that reading allocates nothing per chunk or message.
    records: Vec<u8>,
    /// Where the next record of `records` starts.
    at: usize,
    zstd: Option<zstd::bulk::Decompressor<'static>>,
    done: bool,
    /// Where in the file the last record was, to check that each record may be there.
    place: Place,
}

/// Which records may come next.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Place {
    /// In the data section, after a record that is not a chunk.
    Data,
    /// Right after a chunk or its message indexes.
    AfterChunk,
    /// In the summary (after the data end record).
    Summary,
}

impl Place {
    /// The place after a record of `opcode` found here; an error if it cannot be here.
    fn next(self, opcode: u8) -> Result<Place, ReadError> {
        let misplaced = |where_| Err(ReadError::Misplaced { opcode, where_ });
        match (self, opcode) {
            (_, 0) => Err(ReadError::ReservedOpcode),
            (
                Place::Summary,
                op::SCHEMA
                | op::CHANNEL
                | op::CHUNK_INDEX
                | op::ATTACHMENT_INDEX
                | op::STATISTICS
                | op::METADATA_INDEX
                | op::SUMMARY_OFFSET
                | op::FOOTER,
            ) => Ok(Place::Summary),
            (Place::Summary, _) => misplaced("in the summary"),
            (_, op::CHUNK) => Ok(Place::AfterChunk),
            (Place::AfterChunk, op::MESSAGE_INDEX) => Ok(Place::AfterChunk),
            (_, op::MESSAGE_INDEX) => misplaced("that follows no chunk"),
            (_, op::DATA_END) => Ok(Place::Summary),
            (
                _,
                op::HEADER | op::SCHEMA | op::CHANNEL | op::MESSAGE | op::ATTACHMENT | op::METADATA,
            ) => Ok(Place::Data),
            // A footer without a data end: a file without one (MCAP allows it).
            (_, op::FOOTER) => Ok(Place::Summary),
            _ => misplaced("in the data section"),
        }
    }
}

impl<R: Read> RecordingReader<R> {
    /// A reader of `source` (the whole file from its first byte).
    pub fn new(source: R) -> Self {
        let options = LinearReaderOptions::default()
            .with_record_length_limit(RECORD_LIMIT)
            .with_emit_chunks(true)
            .with_validate_data_section_crc(true)
            .with_validate_summary_section_crc(true);
        RecordingReader {
            source,
            reader: LinearReader::new_with_options(options),
            channels: Channels::default(),
            records: Vec::new(),
            at: 0,
            zstd: None,
            done: false,
            place: Place::Data,
        }
    }

    /// Returns only the messages of these topics (the others are skipped in their chunk);
    /// channel declarations, attachments and metadata still come.
    pub fn only(mut self, topics: &[&str]) -> Self {
        self.channels.only = Some(topics.iter().map(|t| t.to_string()).collect());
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
            Ok(Found::Message(channel_id, log_time_ns, payload)) => Ok(Item::Message {
                // `Channels::record` found it declared.
                channel: self.channels.channels.get(&channel_id).map(|(c, _)| c)?,
                log_time_ns,
                data: &self.records[payload],
            }),
            Ok(Found::Other(item)) => Ok(item),
            Err(e) => Err(e),
        })
    }

    fn advance(&mut self) -> Option<Result<Found, ReadError>> {
        loop {
            // The records of the current chunk first.
            if self.at < self.records.len() {
                let start = self.at;
                let Some((opcode, body)) = split_record(&self.records[start..]) else {
                    return Some(Err(ReadError::ChunkRecord(start)));
                };
                self.at = start + RECORD_HEADER_LEN + body.len();
                match self
                    .channels
                    .record(opcode, body, start + RECORD_HEADER_LEN)
                {
                    Ok(None) => continue,
                    found => return found.transpose(),
                }
            }
            let event = self.reader.next_event()?;
            if let Ok(LinearReadEvent::Record { opcode, .. }) = &event {
                match self.place.next(*opcode) {
                    Ok(place) => self.place = place,
                    Err(e) => return Some(Err(e)),
                }
            }
            let found = match event {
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
                Ok(LinearReadEvent::Record { data, opcode }) if opcode == op::CHUNK => {
                    let result = mcap::parse_record(opcode, data)
                        .map_err(ReadError::from)
                        .and_then(|chunk| match chunk {
                            Record::Chunk { header, data } => {
                                self.channels.counts.chunks += 1;
                                decompress(&mut self.zstd, &header, &data, &mut self.records)
                                    .and_then(|()| check_records(&self.records))
                            }
                            _ => Ok(()),
                        });
                    if result.is_err() {
                        self.records.clear();
                    }
                    self.at = 0;
                    if let Err(e) = result {
                        return Some(Err(e));
                    }
                    continue;
                }
                Ok(LinearReadEvent::Record { data, opcode }) if opcode == op::MESSAGE => {
                    // Outside any chunk: copied to where chunk records are read.
                    self.records.clear();
                    self.records.extend_from_slice(data);
                    self.at = self.records.len();
                    self.channels.record(opcode, &self.records, 0)
                }
                Ok(LinearReadEvent::Record { data, opcode }) => {
                    self.channels.record(opcode, data, 0)
                }
                Err(e) => Err(e.into()),
            };
            match found {
                Ok(None) => {}
                found => return found.transpose(),
            }
        }
    }
}

/// Decompresses a chunk's records into `records`, in one call.
fn decompress(
    zstd: &mut Option<zstd::bulk::Decompressor<'static>>,
    header: &mcap::records::ChunkHeader,
    data: &[u8],
    records: &mut Vec<u8>,
) -> Result<(), ReadError> {
    let size = header.uncompressed_size;
    let failed = |reason: String| ReadError::Chunk { size, reason };
    let len = usize::try_from(size)
        .ok()
        .filter(|&n| n <= RECORD_LIMIT)
        .ok_or_else(|| failed(format!("more than {RECORD_LIMIT} bytes")))?;
    records.clear();
    match header.compression.as_str() {
        "zstd" => {
            records.reserve_exact(len);
            let decompressor = match zstd {
                Some(d) => d,
                None => zstd.insert(zstd::bulk::Decompressor::new()?),
            };
            decompressor
                .decompress_to_buffer(data, records)
                .map_err(|e| failed(e.to_string()))?;
        }
        "" => records.extend_from_slice(data),
        other => return Err(ReadError::Compression(other.to_string())),
    }
    if records.len() != len {
        return Err(failed(format!("{} bytes came out", records.len())));
    }
    // Zero: the writer computed none.
    let saved = header.uncompressed_crc;
    if saved != 0 {
        let calculated = crc32fast::hash(records);
        if calculated != saved {
            return Err(ReadError::ChunkCrc { saved, calculated });
        }
    }
    Ok(())
}

/// Checks that the records of a chunk follow each other to its end and are records a chunk
/// may hold (schemas, channels, messages), so that a chunk is refused whole rather than after
/// some of its records were returned.
fn check_records(records: &[u8]) -> Result<(), ReadError> {
    let mut at = 0;
    while at < records.len() {
        let Some((opcode, body)) = split_record(&records[at..]) else {
            return Err(ReadError::ChunkRecord(at));
        };
        match opcode {
            op::SCHEMA | op::CHANNEL | op::MESSAGE => {}
            0 => return Err(ReadError::ReservedOpcode),
            _ => {
                return Err(ReadError::Misplaced {
                    opcode,
                    where_: "in a chunk",
                });
            }
        }
        at += RECORD_HEADER_LEN + body.len();
    }
    Ok(())
}
