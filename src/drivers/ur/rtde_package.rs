//! RTDE packages (protocol version 2) as values, their encoding, and the framing of a byte
//! stream into packages. Pure: no sockets.
//!
//! Every package is `u16 size` (including the 3 header bytes), `u8 type`, payload, all
//! big-endian. The same type byte carries a different payload in each direction, so there is
//! one enum per direction.

use thiserror::Error;

use super::rtde_value::RtdeType;

/// The protocol version this crate speaks.
pub const PROTOCOL_VERSION: u16 = 2;
/// Bytes of the package header (`u16 size`, `u8 type`).
pub const HEADER_SIZE: usize = 3;
/// The largest package the `u16` size field allows.
pub const MAX_PACKAGE_SIZE: usize = u16::MAX as usize;

/// The package type byte.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PackageKind {
    /// `V` (86): request protocol version.
    RequestProtocolVersion,
    /// `v` (118): get controller version.
    GetControllerVersion,
    /// `M` (77): text message.
    TextMessage,
    /// `U` (85): data package.
    DataPackage,
    /// `O` (79): set up outputs.
    SetupOutputs,
    /// `I` (73): set up inputs.
    SetupInputs,
    /// `S` (83): start.
    Start,
    /// `P` (80): pause.
    Pause,
}

impl PackageKind {
    /// The type byte on the wire.
    pub fn byte(self) -> u8 {
        match self {
            PackageKind::RequestProtocolVersion => b'V',
            PackageKind::GetControllerVersion => b'v',
            PackageKind::TextMessage => b'M',
            PackageKind::DataPackage => b'U',
            PackageKind::SetupOutputs => b'O',
            PackageKind::SetupInputs => b'I',
            PackageKind::Start => b'S',
            PackageKind::Pause => b'P',
        }
    }

    /// The kind of a type byte, if it is one.
    pub fn from_byte(byte: u8) -> Option<Self> {
        Some(match byte {
            b'V' => PackageKind::RequestProtocolVersion,
            b'v' => PackageKind::GetControllerVersion,
            b'M' => PackageKind::TextMessage,
            b'U' => PackageKind::DataPackage,
            b'O' => PackageKind::SetupOutputs,
            b'I' => PackageKind::SetupInputs,
            b'S' => PackageKind::Start,
            b'P' => PackageKind::Pause,
            _ => return None,
        })
    }
}

/// Why bytes are not a valid package.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum PackageError {
    /// The size field is smaller than the header.
    #[error("package size {0} is smaller than the 3-byte header")]
    BadSize(u16),
    /// The type byte is not an RTDE package type.
    #[error("unknown package type byte {0:#04x}")]
    UnknownType(u8),
    /// The payload is shorter than its type needs.
    #[error("{kind:?} payload truncated: {len} bytes")]
    Truncated {
        /// The package kind.
        kind: PackageKind,
        /// Payload length received.
        len: usize,
    },
    /// The payload is longer than its type allows.
    #[error("{kind:?} payload has {extra} trailing bytes")]
    TrailingBytes {
        /// The package kind.
        kind: PackageKind,
        /// Bytes past the end of the content.
        extra: usize,
    },
    /// A text field is not UTF-8.
    #[error("{kind:?} payload text is not UTF-8")]
    NotUtf8 {
        /// The package kind.
        kind: PackageKind,
    },
    /// A setup reply names a type that does not exist.
    #[error("setup reply names unknown type {0:?}")]
    UnknownTypeName(String),
    /// The package would not fit in the `u16` size field (or a text in its `u8` length).
    #[error("package of {0} bytes is too large to encode")]
    TooLarge(usize),
    /// A text message level other than 0–3.
    #[error("text message level {0} is not 0-3")]
    BadLevel(u8),
}

/// The severity of a text message.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MessageLevel {
    /// 0: exception.
    Exception,
    /// 1: error.
    Error,
    /// 2: warning.
    Warning,
    /// 3: info.
    Info,
}

impl MessageLevel {
    fn byte(self) -> u8 {
        match self {
            MessageLevel::Exception => 0,
            MessageLevel::Error => 1,
            MessageLevel::Warning => 2,
            MessageLevel::Info => 3,
        }
    }

    fn from_byte(byte: u8) -> Result<Self, PackageError> {
        Ok(match byte {
            0 => MessageLevel::Exception,
            1 => MessageLevel::Error,
            2 => MessageLevel::Warning,
            3 => MessageLevel::Info,
            other => return Err(PackageError::BadLevel(other)),
        })
    }
}

/// A text message (`M`), the same in both directions.
#[derive(Clone, Debug, PartialEq)]
pub struct TextMessage {
    /// The message (at most 255 bytes).
    pub message: String,
    /// Who sent it (at most 255 bytes).
    pub source: String,
    /// Its severity.
    pub level: MessageLevel,
}

/// One entry of a setup reply.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SetupType {
    /// The variable exists and has this type.
    Known(RtdeType),
    /// `NOT_FOUND`: no such variable.
    NotFound,
    /// `IN_USE`: another client already writes this input.
    InUse,
}

impl SetupType {
    fn name(self) -> &'static str {
        match self {
            SetupType::Known(ty) => ty.name(),
            SetupType::NotFound => "NOT_FOUND",
            SetupType::InUse => "IN_USE",
        }
    }

    fn parse(name: &str) -> Result<Self, PackageError> {
        Ok(match name {
            "NOT_FOUND" => SetupType::NotFound,
            "IN_USE" => SetupType::InUse,
            other => SetupType::Known(
                other
                    .parse()
                    .map_err(|_| PackageError::UnknownTypeName(other.to_string()))?,
            ),
        })
    }
}

/// A package from a client to the controller.
#[derive(Clone, Debug, PartialEq)]
pub enum ClientPackage {
    /// `V`: the protocol version the client wants.
    RequestProtocolVersion {
        /// Requested version (2).
        version: u16,
    },
    /// `v`: ask for the controller version.
    GetControllerVersion,
    /// `O`: subscribe to outputs at a frequency.
    SetupOutputs {
        /// Update frequency, Hz.
        frequency_hz: f64,
        /// Variable names, in recipe order.
        names: Vec<String>,
    },
    /// `I`: claim inputs.
    SetupInputs {
        /// Variable names, in recipe order.
        names: Vec<String>,
    },
    /// `S`: start streaming.
    Start,
    /// `P`: pause streaming.
    Pause,
    /// `U`: input values for a recipe (fields decoded with the recipe).
    Data {
        /// The input recipe.
        recipe_id: u8,
        /// The encoded fields.
        fields: Vec<u8>,
    },
    /// `M`: a text message for the controller's log.
    Text(TextMessage),
}

/// A package from the controller to a client.
#[derive(Clone, Debug, PartialEq)]
pub enum ServerPackage {
    /// `V`: whether the requested version was accepted.
    ProtocolVersion {
        /// True when accepted.
        accepted: bool,
    },
    /// `v`: the controller version.
    ControllerVersion {
        /// Major version (3 on CB3, 5 on e-Series).
        major: u32,
        /// Minor version.
        minor: u32,
        /// Bug-fix version.
        bugfix: u32,
        /// Build number.
        build: u32,
    },
    /// `O`: the output recipe's id and types (id 0 when any name failed).
    OutputsSetup {
        /// Recipe id.
        recipe_id: u8,
        /// One entry per requested name.
        types: Vec<SetupType>,
    },
    /// `I`: the input recipe's id and types (id 0 when any name failed).
    InputsSetup {
        /// Recipe id.
        recipe_id: u8,
        /// One entry per requested name.
        types: Vec<SetupType>,
    },
    /// `S`: whether streaming started.
    Started {
        /// True on success.
        success: bool,
    },
    /// `P`: whether streaming paused.
    Paused {
        /// True on success.
        success: bool,
    },
    /// `U`: output values for a recipe (fields decoded with the recipe).
    Data {
        /// The output recipe.
        recipe_id: u8,
        /// The encoded fields.
        fields: Vec<u8>,
    },
    /// `M`: a text message.
    Text(TextMessage),
}

/// Reads the front of a payload, with typed errors.
struct Reader<'a> {
    kind: PackageKind,
    bytes: &'a [u8],
}

impl<'a> Reader<'a> {
    fn new(kind: PackageKind, bytes: &'a [u8]) -> Self {
        Reader { kind, bytes }
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8], PackageError> {
        let (head, rest) = self
            .bytes
            .split_at_checked(n)
            .ok_or(PackageError::Truncated {
                kind: self.kind,
                len: self.bytes.len(),
            })?;
        self.bytes = rest;
        Ok(head)
    }

    fn u8(&mut self) -> Result<u8, PackageError> {
        Ok(self.take(1)?[0])
    }

    fn u16(&mut self) -> Result<u16, PackageError> {
        let b = self.take(2)?;
        Ok(u16::from_be_bytes([b[0], b[1]]))
    }

    fn u32(&mut self) -> Result<u32, PackageError> {
        let b = self.take(4)?;
        Ok(u32::from_be_bytes([b[0], b[1], b[2], b[3]]))
    }

    fn f64(&mut self) -> Result<f64, PackageError> {
        let b = self.take(8)?;
        Ok(f64::from_be_bytes(std::array::from_fn(|i| b[i])))
    }

    fn rest(&mut self) -> &'a [u8] {
        std::mem::take(&mut self.bytes)
    }

    fn text(&mut self, bytes: &[u8]) -> Result<String, PackageError> {
        String::from_utf8(bytes.to_vec()).map_err(|_| PackageError::NotUtf8 { kind: self.kind })
    }

    fn short_text(&mut self) -> Result<String, PackageError> {
        let len = usize::from(self.u8()?);
        let bytes = self.take(len)?;
        self.text(bytes)
    }

    fn finish(self) -> Result<(), PackageError> {
        if self.bytes.is_empty() {
            Ok(())
        } else {
            Err(PackageError::TrailingBytes {
                kind: self.kind,
                extra: self.bytes.len(),
            })
        }
    }
}

/// Splits a comma-separated list; one trailing comma is tolerated (the `ur_rtde` client
/// sends one).
fn split_names(text: &str) -> Vec<String> {
    let text = text.strip_suffix(',').unwrap_or(text);
    if text.is_empty() {
        return Vec::new();
    }
    text.split(',').map(str::to_string).collect()
}

fn decode_text(r: &mut Reader<'_>) -> Result<TextMessage, PackageError> {
    let message = r.short_text()?;
    let source = r.short_text()?;
    let level = MessageLevel::from_byte(r.u8()?)?;
    Ok(TextMessage {
        message,
        source,
        level,
    })
}

fn encode_text(text: &TextMessage, out: &mut Vec<u8>) -> Result<(), PackageError> {
    for part in [&text.message, &text.source] {
        let len = u8::try_from(part.len()).map_err(|_| PackageError::TooLarge(part.len()))?;
        out.push(len);
        out.extend_from_slice(part.as_bytes());
    }
    out.push(text.level.byte());
    Ok(())
}

fn decode_setup_types(r: &mut Reader<'_>) -> Result<(u8, Vec<SetupType>), PackageError> {
    let recipe_id = r.u8()?;
    let rest = r.rest();
    let text = r.text(rest)?;
    let types = split_names(&text)
        .iter()
        .map(|name| SetupType::parse(name))
        .collect::<Result<_, _>>()?;
    Ok((recipe_id, types))
}

fn encode_setup_types(recipe_id: u8, types: &[SetupType], out: &mut Vec<u8>) {
    out.push(recipe_id);
    let names: Vec<&str> = types.iter().map(|t| t.name()).collect();
    out.extend_from_slice(names.join(",").as_bytes());
}

/// Frames a payload: prepends size and type; fails when it would not fit.
fn frame(kind: PackageKind, payload: &[u8]) -> Result<Vec<u8>, PackageError> {
    let size = payload.len() + HEADER_SIZE;
    let size16 = u16::try_from(size).map_err(|_| PackageError::TooLarge(size))?;
    let mut out = Vec::with_capacity(size);
    out.extend_from_slice(&size16.to_be_bytes());
    out.push(kind.byte());
    out.extend_from_slice(payload);
    Ok(out)
}

impl ClientPackage {
    /// The package's kind.
    pub fn kind(&self) -> PackageKind {
        match self {
            ClientPackage::RequestProtocolVersion { .. } => PackageKind::RequestProtocolVersion,
            ClientPackage::GetControllerVersion => PackageKind::GetControllerVersion,
            ClientPackage::SetupOutputs { .. } => PackageKind::SetupOutputs,
            ClientPackage::SetupInputs { .. } => PackageKind::SetupInputs,
            ClientPackage::Start => PackageKind::Start,
            ClientPackage::Pause => PackageKind::Pause,
            ClientPackage::Data { .. } => PackageKind::DataPackage,
            ClientPackage::Text(_) => PackageKind::TextMessage,
        }
    }

    /// The complete package bytes, header included.
    pub fn encode(&self) -> Result<Vec<u8>, PackageError> {
        let mut p = Vec::new();
        match self {
            ClientPackage::RequestProtocolVersion { version } => {
                p.extend_from_slice(&version.to_be_bytes())
            }
            ClientPackage::GetControllerVersion | ClientPackage::Start | ClientPackage::Pause => {}
            ClientPackage::SetupOutputs {
                frequency_hz,
                names,
            } => {
                p.extend_from_slice(&frequency_hz.to_be_bytes());
                p.extend_from_slice(names.join(",").as_bytes());
            }
            ClientPackage::SetupInputs { names } => p.extend_from_slice(names.join(",").as_bytes()),
            ClientPackage::Data { recipe_id, fields } => {
                p.push(*recipe_id);
                p.extend_from_slice(fields);
            }
            ClientPackage::Text(text) => encode_text(text, &mut p)?,
        }
        frame(self.kind(), &p)
    }

    /// Decodes the payload of a client package of `kind`.
    pub fn decode(kind: PackageKind, payload: &[u8]) -> Result<Self, PackageError> {
        let mut r = Reader::new(kind, payload);
        let package = match kind {
            PackageKind::RequestProtocolVersion => {
                ClientPackage::RequestProtocolVersion { version: r.u16()? }
            }
            PackageKind::GetControllerVersion => ClientPackage::GetControllerVersion,
            PackageKind::Start => ClientPackage::Start,
            PackageKind::Pause => ClientPackage::Pause,
            PackageKind::SetupOutputs => {
                let frequency_hz = r.f64()?;
                let rest = r.rest();
                let names = split_names(&r.text(rest)?);
                ClientPackage::SetupOutputs {
                    frequency_hz,
                    names,
                }
            }
            PackageKind::SetupInputs => {
                let rest = r.rest();
                ClientPackage::SetupInputs {
                    names: split_names(&r.text(rest)?),
                }
            }
            PackageKind::DataPackage => ClientPackage::Data {
                recipe_id: r.u8()?,
                fields: r.rest().to_vec(),
            },
            PackageKind::TextMessage => ClientPackage::Text(decode_text(&mut r)?),
        };
        r.finish()?;
        Ok(package)
    }
}

impl ServerPackage {
    /// The package's kind.
    pub fn kind(&self) -> PackageKind {
        match self {
            ServerPackage::ProtocolVersion { .. } => PackageKind::RequestProtocolVersion,
            ServerPackage::ControllerVersion { .. } => PackageKind::GetControllerVersion,
            ServerPackage::OutputsSetup { .. } => PackageKind::SetupOutputs,
            ServerPackage::InputsSetup { .. } => PackageKind::SetupInputs,
            ServerPackage::Started { .. } => PackageKind::Start,
            ServerPackage::Paused { .. } => PackageKind::Pause,
            ServerPackage::Data { .. } => PackageKind::DataPackage,
            ServerPackage::Text(_) => PackageKind::TextMessage,
        }
    }

    /// The complete package bytes, header included.
    pub fn encode(&self) -> Result<Vec<u8>, PackageError> {
        let mut p = Vec::new();
        match self {
            ServerPackage::ProtocolVersion { accepted } => p.push(u8::from(*accepted)),
            ServerPackage::ControllerVersion {
                major,
                minor,
                bugfix,
                build,
            } => {
                for v in [major, minor, bugfix, build] {
                    p.extend_from_slice(&v.to_be_bytes());
                }
            }
            ServerPackage::OutputsSetup { recipe_id, types }
            | ServerPackage::InputsSetup { recipe_id, types } => {
                encode_setup_types(*recipe_id, types, &mut p)
            }
            ServerPackage::Started { success } | ServerPackage::Paused { success } => {
                p.push(u8::from(*success))
            }
            ServerPackage::Data { recipe_id, fields } => {
                p.push(*recipe_id);
                p.extend_from_slice(fields);
            }
            ServerPackage::Text(text) => encode_text(text, &mut p)?,
        }
        frame(self.kind(), &p)
    }

    /// Decodes the payload of a server package of `kind`.
    pub fn decode(kind: PackageKind, payload: &[u8]) -> Result<Self, PackageError> {
        let mut r = Reader::new(kind, payload);
        let package = match kind {
            PackageKind::RequestProtocolVersion => ServerPackage::ProtocolVersion {
                accepted: r.u8()? != 0,
            },
            PackageKind::GetControllerVersion => ServerPackage::ControllerVersion {
                major: r.u32()?,
                minor: r.u32()?,
                bugfix: r.u32()?,
                build: r.u32()?,
            },
            PackageKind::SetupOutputs => {
                let (recipe_id, types) = decode_setup_types(&mut r)?;
                ServerPackage::OutputsSetup { recipe_id, types }
            }
            PackageKind::SetupInputs => {
                let (recipe_id, types) = decode_setup_types(&mut r)?;
                ServerPackage::InputsSetup { recipe_id, types }
            }
            PackageKind::Start => ServerPackage::Started {
                success: r.u8()? != 0,
            },
            PackageKind::Pause => ServerPackage::Paused {
                success: r.u8()? != 0,
            },
            PackageKind::DataPackage => ServerPackage::Data {
                recipe_id: r.u8()?,
                fields: r.rest().to_vec(),
            },
            PackageKind::TextMessage => ServerPackage::Text(decode_text(&mut r)?),
        };
        r.finish()?;
        Ok(package)
    }
}

/// One framed package: its kind and payload, not yet decoded.
#[derive(Clone, Debug, PartialEq)]
pub struct RawPackage {
    /// The package kind.
    pub kind: PackageKind,
    /// The payload after the header.
    pub payload: Vec<u8>,
}

/// Accumulates stream bytes and cuts them into packages.
///
/// A package with an unknown type byte is consumed and reported as an error, so the stream
/// stays in step; a size field below the header size cannot be resynchronised and poisons the
/// buffer (the connection must be dropped).
#[derive(Debug, Default)]
pub struct Framer {
    buffer: Vec<u8>,
    poisoned: Option<u16>,
}

impl Framer {
    /// An empty framer.
    pub fn new() -> Self {
        Framer::default()
    }

    /// Appends received bytes.
    pub fn push(&mut self, bytes: &[u8]) {
        self.buffer.extend_from_slice(bytes);
    }

    /// Bytes received but not yet framed.
    pub fn buffered(&self) -> usize {
        self.buffer.len()
    }

    /// The next complete package, `Ok(None)` when more bytes are needed.
    pub fn next_package(&mut self) -> Result<Option<RawPackage>, PackageError> {
        if let Some(size) = self.poisoned {
            return Err(PackageError::BadSize(size));
        }
        if self.buffer.len() < HEADER_SIZE {
            return Ok(None);
        }
        let size = u16::from_be_bytes([self.buffer[0], self.buffer[1]]);
        if usize::from(size) < HEADER_SIZE {
            self.poisoned = Some(size);
            return Err(PackageError::BadSize(size));
        }
        let size = usize::from(size);
        if self.buffer.len() < size {
            return Ok(None);
        }
        let type_byte = self.buffer[2];
        let payload = self.buffer[HEADER_SIZE..size].to_vec();
        self.buffer.drain(..size);
        let kind = PackageKind::from_byte(type_byte).ok_or(PackageError::UnknownType(type_byte))?;
        Ok(Some(RawPackage { kind, payload }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_version_request_matches_the_documented_bytes() {
        let bytes = ClientPackage::RequestProtocolVersion { version: 2 }
            .encode()
            .unwrap();
        assert_eq!(bytes, [0x00, 0x05, 0x56, 0x00, 0x02]);
    }

    #[test]
    fn a_trailing_comma_in_a_name_list_is_tolerated() {
        let mut payload = 125.0f64.to_be_bytes().to_vec();
        payload.extend_from_slice(b"timestamp,actual_q,");
        let decoded = ClientPackage::decode(PackageKind::SetupOutputs, &payload).unwrap();
        assert_eq!(
            decoded,
            ClientPackage::SetupOutputs {
                frequency_hz: 125.0,
                names: vec!["timestamp".into(), "actual_q".into()]
            }
        );
    }

    #[test]
    fn a_size_below_the_header_poisons_the_framer() {
        let mut framer = Framer::new();
        framer.push(&[0, 2, b'V', 0, 5, b'V']);
        assert_eq!(framer.next_package(), Err(PackageError::BadSize(2)));
        assert_eq!(framer.next_package(), Err(PackageError::BadSize(2)));
    }
}
