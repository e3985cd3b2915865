//! ZMTP 3.0 (the ZeroMQ wire protocol) without I/O: the greeting, the NULL mechanism's
//! READY handshake, and frames. Enough for a REQ and a SUB socket talking to libzmq.
//!
//! - Greeting, 64 bytes: signature `FF 00*8 7F`, version `03 00`, mechanism `NULL` padded
//!   with zeros to 20 bytes, as-server `00`, 31 bytes of filler.
//! - Frame: flags (bit 0 MORE, bit 1 LONG, bit 2 COMMAND), size (1 byte, or 8 bytes
//!   big-endian when LONG), body.
//! - READY command body: `05 "READY"` then properties, each a name (1-byte length) and a
//!   value (4-byte big-endian length), at least `Socket-Type`.
//! - A SUB subscribes with a message frame `01` + topic prefix.

use thiserror::Error;

/// Length of a ZMTP 3 greeting.
pub const GREETING_LEN: usize = 64;

const FLAG_MORE: u8 = 0x01;
const FLAG_LONG: u8 = 0x02;
const FLAG_COMMAND: u8 = 0x04;

/// A ZeroMQ socket type (the ones this crate speaks or meets).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SocketType {
    /// Request (client side of Pupil Remote).
    Req,
    /// Reply (Pupil Remote itself).
    Rep,
    /// Subscriber.
    Sub,
    /// Publisher.
    Pub,
    /// Extended publisher (Pupil's IPC backbone).
    XPub,
    /// Router (may answer a REQ).
    Router,
}

impl SocketType {
    /// Its name in the READY command.
    pub fn name(self) -> &'static str {
        match self {
            SocketType::Req => "REQ",
            SocketType::Rep => "REP",
            SocketType::Sub => "SUB",
            SocketType::Pub => "PUB",
            SocketType::XPub => "XPUB",
            SocketType::Router => "ROUTER",
        }
    }

    /// Whether a peer of type `peer` may talk to this type.
    pub fn accepts(self, peer: &str) -> bool {
        let allowed: &[&str] = match self {
            SocketType::Req => &["REP", "ROUTER"],
            SocketType::Sub => &["PUB", "XPUB"],
            SocketType::Rep => &["REQ", "DEALER"],
            SocketType::Pub | SocketType::XPub => &["SUB", "XSUB"],
            SocketType::Router => &["REQ", "DEALER", "ROUTER"],
        };
        allowed.contains(&peer)
    }
}

/// A violation of ZMTP by the peer.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum ZmtpError {
    /// The greeting's signature is wrong: not a ZMTP peer.
    #[error("the peer's greeting has no ZMTP signature")]
    Signature,
    /// The peer speaks ZMTP below 3.0.
    #[error("the peer speaks ZMTP {0}.x; 3.0 or later is needed")]
    Version(u8),
    /// The peer wants a security mechanism other than NULL.
    #[error("the peer asks for security mechanism {0:?}; only NULL is supported")]
    Mechanism(String),
    /// Reserved flag bits are set, or a command frame claims MORE.
    #[error("bad frame flags {0:#04x}")]
    Flags(u8),
    /// A frame is larger than the configured limit.
    #[error("frame of {size} bytes exceeds the limit of {limit} bytes")]
    FrameTooLarge {
        /// Its announced size.
        size: u64,
        /// The limit.
        limit: usize,
    },
    /// A command body does not follow the command grammar.
    #[error("malformed command: {0}")]
    Command(&'static str),
    /// The first command is not READY.
    #[error("expected READY, got command {0:?}")]
    NotReady(String),
    /// The peer's socket type cannot talk to ours.
    #[error("a {ours} socket cannot talk to a {peer:?} socket")]
    SocketType {
        /// Our type.
        ours: &'static str,
        /// Theirs, as announced.
        peer: String,
    },
    /// The peer sent an ERROR command.
    #[error("the peer reported an error: {0}")]
    Peer(String),
}

/// Our greeting: ZMTP 3.0, NULL mechanism, client side.
pub fn greeting() -> [u8; GREETING_LEN] {
    let mut g = [0u8; GREETING_LEN];
    g[0] = 0xFF;
    g[9] = 0x7F;
    g[10] = 3;
    g[11] = 0;
    g[12..16].copy_from_slice(b"NULL");
    g
}

/// Checks the peer's greeting; returns its (major, minor) version.
pub fn check_greeting(g: &[u8; GREETING_LEN]) -> Result<(u8, u8), ZmtpError> {
    if g[0] != 0xFF || g[9] != 0x7F {
        return Err(ZmtpError::Signature);
    }
    if g[10] < 3 {
        return Err(ZmtpError::Version(g[10]));
    }
    let mechanism = &g[12..32];
    let name_len = mechanism
        .iter()
        .position(|&b| b == 0)
        .unwrap_or(mechanism.len());
    if &mechanism[..name_len] != b"NULL" || mechanism[name_len..].iter().any(|&b| b != 0) {
        return Err(ZmtpError::Mechanism(
            String::from_utf8_lossy(&mechanism[..name_len]).into_owned(),
        ));
    }
    Ok((g[10], g[11]))
}

/// One frame off the wire.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Frame {
    /// More frames of the same message follow.
    pub more: bool,
    /// A command frame rather than a message frame.
    pub command: bool,
    /// The body.
    pub body: Vec<u8>,
}

/// Encodes one frame.
pub fn encode_frame(out: &mut Vec<u8>, body: &[u8], more: bool, command: bool) {
    let mut flags = 0;
    if more {
        flags |= FLAG_MORE;
    }
    if command {
        flags |= FLAG_COMMAND;
    }
    if body.len() > 255 {
        out.push(flags | FLAG_LONG);
        out.extend_from_slice(&(body.len() as u64).to_be_bytes());
    } else {
        out.push(flags);
        out.push(body.len() as u8);
    }
    out.extend_from_slice(body);
}

/// Encodes a message of several parts (MORE on all but the last).
pub fn encode_message(parts: &[&[u8]]) -> Vec<u8> {
    let mut out = Vec::new();
    for (i, part) in parts.iter().enumerate() {
        encode_frame(&mut out, part, i + 1 < parts.len(), false);
    }
    out
}

/// The READY command frame for our socket type.
pub fn ready(socket_type: SocketType) -> Vec<u8> {
    let mut body = Vec::new();
    body.push(5);
    body.extend_from_slice(b"READY");
    let name = b"Socket-Type";
    body.push(name.len() as u8);
    body.extend_from_slice(name);
    let value = socket_type.name().as_bytes();
    body.extend_from_slice(&(value.len() as u32).to_be_bytes());
    body.extend_from_slice(value);
    let mut out = Vec::new();
    encode_frame(&mut out, &body, false, true);
    out
}

/// The subscription message a SUB sends for a topic prefix.
pub fn subscription(prefix: &[u8]) -> Vec<u8> {
    let mut body = Vec::with_capacity(prefix.len() + 1);
    body.push(1);
    body.extend_from_slice(prefix);
    let mut out = Vec::new();
    encode_frame(&mut out, &body, false, false);
    out
}

/// Splits a command body into its name and data.
pub fn split_command(body: &[u8]) -> Result<(&[u8], &[u8]), ZmtpError> {
    let (&len, rest) = body.split_first().ok_or(ZmtpError::Command("empty"))?;
    if rest.len() < len as usize {
        return Err(ZmtpError::Command("name runs past the end"));
    }
    Ok(rest.split_at(len as usize))
}

/// Checks the peer's first command: READY with a socket type that `ours` accepts.
/// An ERROR command is reported as [`ZmtpError::Peer`].
pub fn check_ready(ours: SocketType, body: &[u8]) -> Result<String, ZmtpError> {
    let (name, mut data) = split_command(body)?;
    if name == b"ERROR" {
        let reason = split_command(data).map_or(String::new(), |(r, _)| {
            String::from_utf8_lossy(r).into_owned()
        });
        return Err(ZmtpError::Peer(reason));
    }
    if name != b"READY" {
        return Err(ZmtpError::NotReady(
            String::from_utf8_lossy(name).into_owned(),
        ));
    }
    let mut peer_type = None;
    while !data.is_empty() {
        let (prop, rest) = split_command(data)?;
        if rest.len() < 4 {
            return Err(ZmtpError::Command(
                "property value length runs past the end",
            ));
        }
        let (len, rest) = rest.split_at(4);
        let len = u32::from_be_bytes([len[0], len[1], len[2], len[3]]) as usize;
        if rest.len() < len {
            return Err(ZmtpError::Command("property value runs past the end"));
        }
        let (value, rest) = rest.split_at(len);
        if prop.eq_ignore_ascii_case(b"Socket-Type") {
            peer_type = Some(String::from_utf8_lossy(value).into_owned());
        }
        data = rest;
    }
    let peer = peer_type.ok_or(ZmtpError::Command("READY without Socket-Type"))?;
    if !ours.accepts(&peer) {
        return Err(ZmtpError::SocketType {
            ours: ours.name(),
            peer,
        });
    }
    Ok(peer)
}

/// Reassembles frames from a byte stream that arrives in arbitrary pieces.
#[derive(Clone, Debug)]
pub struct FrameDecoder {
    buffer: Vec<u8>,
    start: usize,
    max_frame: usize,
}

impl FrameDecoder {
    /// A decoder that refuses frames larger than `max_frame` bytes.
    pub fn new(max_frame: usize) -> Self {
        FrameDecoder {
            buffer: Vec::new(),
            start: 0,
            max_frame,
        }
    }

    /// Appends bytes read from the peer.
    pub fn push(&mut self, bytes: &[u8]) {
        if self.start > 0 && self.start == self.buffer.len() {
            self.buffer.clear();
            self.start = 0;
        }
        self.buffer.extend_from_slice(bytes);
    }

    /// Bytes received and not yet decoded.
    pub fn pending(&self) -> usize {
        self.buffer.len() - self.start
    }

    /// The next complete frame, `Ok(None)` when more bytes are needed.
    pub fn next_frame(&mut self) -> Result<Option<Frame>, ZmtpError> {
        let data = &self.buffer[self.start..];
        let Some(&flags) = data.first() else {
            return Ok(None);
        };
        let command = flags & FLAG_COMMAND != 0;
        let more = flags & FLAG_MORE != 0;
        if flags & !(FLAG_MORE | FLAG_LONG | FLAG_COMMAND) != 0 || (command && more) {
            return Err(ZmtpError::Flags(flags));
        }
        let (size, header) = if flags & FLAG_LONG != 0 {
            let Some(bytes) = data.get(1..9) else {
                return Ok(None);
            };
            let mut be = [0u8; 8];
            be.copy_from_slice(bytes);
            (u64::from_be_bytes(be), 9)
        } else {
            let Some(&size) = data.get(1) else {
                return Ok(None);
            };
            (u64::from(size), 2)
        };
        if size > self.max_frame as u64 {
            return Err(ZmtpError::FrameTooLarge {
                size,
                limit: self.max_frame,
            });
        }
        let end = header + size as usize;
        let Some(body) = data.get(header..end) else {
            return Ok(None);
        };
        let frame = Frame {
            more,
            command,
            body: body.to_vec(),
        };
        self.start += end;
        if self.start > 4096 && self.start * 2 > self.buffer.len() {
            self.buffer.drain(..self.start);
            self.start = 0;
        }
        Ok(Some(frame))
    }
}

/// Collects message frames into whole messages.
#[derive(Clone, Debug, Default)]
pub struct MessageAssembler {
    parts: Vec<Vec<u8>>,
}

impl MessageAssembler {
    /// Adds a message frame; returns the message when it was the last part.
    pub fn push(&mut self, frame: Frame) -> Option<Vec<Vec<u8>>> {
        self.parts.push(frame.body);
        if frame.more {
            None
        } else {
            Some(std::mem::take(&mut self.parts))
        }
    }

    /// True when some frames of a message arrived but not its last one.
    pub fn is_partial(&self) -> bool {
        !self.parts.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn our_greeting_is_valid_zmtp_3() {
        let g = greeting();
        assert_eq!(check_greeting(&g), Ok((3, 0)));
        let mut bad = g;
        bad[9] = 0;
        assert_eq!(check_greeting(&bad), Err(ZmtpError::Signature));
        let mut old = g;
        old[10] = 2;
        assert_eq!(check_greeting(&old), Err(ZmtpError::Version(2)));
        let mut curve = g;
        curve[12..17].copy_from_slice(b"CURVE");
        assert_eq!(
            check_greeting(&curve),
            Err(ZmtpError::Mechanism("CURVE".into()))
        );
    }

    #[test]
    fn frames_round_trip_in_any_chunking() {
        let long = vec![7u8; 300];
        let mut bytes = encode_message(&[b"", b"SUB_PORT"]);
        encode_frame(&mut bytes, &long, false, false);
        bytes.extend(ready(SocketType::Req));
        for chunk in 1..bytes.len() {
            let mut d = FrameDecoder::new(1 << 20);
            let mut frames = Vec::new();
            for piece in bytes.chunks(chunk) {
                d.push(piece);
                while let Some(f) = d.next_frame().unwrap() {
                    frames.push(f);
                }
            }
            assert_eq!(d.pending(), 0);
            assert_eq!(frames.len(), 4);
            assert!(frames[0].more && frames[0].body.is_empty());
            assert_eq!(frames[1].body, b"SUB_PORT");
            assert_eq!(frames[2].body, long);
            assert!(frames[3].command);
            assert_eq!(
                check_ready(SocketType::Rep, &frames[3].body),
                Ok("REQ".into())
            );
        }
    }

    #[test]
    fn peers_that_break_the_rules_are_refused() {
        let mut d = FrameDecoder::new(100);
        d.push(&[0x02, 0, 0, 0, 0, 0, 0, 1, 0]);
        assert_eq!(
            d.next_frame(),
            Err(ZmtpError::FrameTooLarge {
                size: 256,
                limit: 100
            })
        );
        let mut d = FrameDecoder::new(100);
        d.push(&[0x05, 0]);
        assert_eq!(d.next_frame(), Err(ZmtpError::Flags(0x05)));
        let mut d = FrameDecoder::new(100);
        d.push(&[0x80, 0]);
        assert_eq!(d.next_frame(), Err(ZmtpError::Flags(0x80)));
        let pubs = &ready(SocketType::Pub)[2..];
        assert!(matches!(
            check_ready(SocketType::Req, pubs),
            Err(ZmtpError::SocketType { .. })
        ));
        assert!(check_ready(SocketType::Sub, pubs).is_ok());
        assert!(matches!(
            check_ready(SocketType::Sub, b"\x05READY"),
            Err(ZmtpError::Command(_))
        ));
        assert!(matches!(
            check_ready(
                SocketType::Sub,
                b"\x05READY\x0bSocket-Type\x00\x00\x00\x09PUB"
            ),
            Err(ZmtpError::Command(_))
        ));
        assert_eq!(
            check_ready(SocketType::Sub, b"\x05ERROR\x04nope"),
            Err(ZmtpError::Peer("nope".into()))
        );
        assert!(matches!(
            check_ready(SocketType::Sub, b"\x09"),
            Err(ZmtpError::Command(_))
        ));
    }

    #[test]
    fn messages_are_assembled_from_their_frames() {
        let mut a = MessageAssembler::default();
        let frame = |body: &[u8], more| Frame {
            more,
            command: false,
            body: body.to_vec(),
        };
        assert_eq!(a.push(frame(b"gaze.", true)), None);
        assert_eq!(
            a.push(frame(b"payload", false)),
            Some(vec![b"gaze.".to_vec(), b"payload".to_vec()])
        );
        assert_eq!(a.push(frame(b"x", false)), Some(vec![b"x".to_vec()]));
    }
}
