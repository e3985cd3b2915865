//! A ZMTP 3.0 connection over a TCP stream: the thin I/O layer over [`super::zmtp`].
//!
//! One connection, no reconnects: a lost connection is an error the caller sees.

use std::io::{self, Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::Duration;

use thiserror::Error;

use super::zmtp::{
    Frame, FrameDecoder, GREETING_LEN, MessageAssembler, SocketType, ZmtpError, check_greeting,
    check_ready, encode_message, greeting, ready, split_command,
};

/// The largest frame accepted from a peer, bytes.
const MAX_FRAME: usize = 1 << 20;

/// What can go wrong on a ZMTP connection.
#[derive(Debug, Error)]
pub enum ZmtpIoError {
    /// The socket failed or the peer closed it.
    #[error("connection: {0}")]
    Io(#[from] io::Error),
    /// The peer closed the connection between messages.
    #[error("the peer closed the connection")]
    Closed,
    /// The peer closed the connection in the middle of a frame or a message.
    #[error("the peer closed the connection in the middle of a message")]
    Truncated,
    /// Nothing complete arrived within the read timeout; the connection is still usable.
    #[error("timed out waiting for the peer")]
    Timeout,
    /// The peer broke the protocol.
    #[error(transparent)]
    Protocol(#[from] ZmtpError),
}

/// A connected, handshaken ZMTP socket.
#[derive(Debug)]
pub struct ZmtpSocket {
    stream: TcpStream,
    decoder: FrameDecoder,
    assembler: MessageAssembler,
    peer_type: String,
}

fn read_error(e: io::Error) -> ZmtpIoError {
    match e.kind() {
        io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut => ZmtpIoError::Timeout,
        io::ErrorKind::UnexpectedEof => ZmtpIoError::Closed,
        _ => ZmtpIoError::Io(e),
    }
}

impl ZmtpSocket {
    /// Connects to `addr` as a `socket_type` socket and completes the NULL handshake; reads
    /// time out after `timeout`.
    pub fn connect(
        addr: SocketAddr,
        socket_type: SocketType,
        timeout: Duration,
    ) -> Result<Self, ZmtpIoError> {
        let mut stream = TcpStream::connect_timeout(&addr, timeout)?;
        stream.set_nodelay(true)?;
        stream.set_read_timeout(Some(timeout))?;
        stream.set_write_timeout(Some(timeout))?;
        stream.write_all(&greeting())?;
        let mut theirs = [0u8; GREETING_LEN];
        stream.read_exact(&mut theirs).map_err(read_error)?;
        check_greeting(&theirs)?;
        stream.write_all(&ready(socket_type))?;
        let mut socket = ZmtpSocket {
            stream,
            decoder: FrameDecoder::new(MAX_FRAME),
            assembler: MessageAssembler::default(),
            peer_type: String::new(),
        };
        let first = socket.next_frame()?;
        if !first.command {
            return Err(ZmtpError::Command("the peer sent a message before READY").into());
        }
        socket.peer_type = check_ready(socket_type, &first.body)?;
        Ok(socket)
    }

    /// The peer's socket type, as it announced it.
    pub fn peer_type(&self) -> &str {
        &self.peer_type
    }

    /// Sends a message of one or more parts.
    pub fn send(&mut self, parts: &[&[u8]]) -> Result<(), ZmtpIoError> {
        self.stream.write_all(&encode_message(parts))?;
        Ok(())
    }

    /// Sends raw, already encoded frames (e.g. a subscription).
    pub fn send_raw(&mut self, bytes: &[u8]) -> Result<(), ZmtpIoError> {
        self.stream.write_all(bytes)?;
        Ok(())
    }

    /// The next whole message; commands other than ERROR are skipped. A timeout keeps any
    /// partial message for the next call.
    pub fn recv(&mut self) -> Result<Vec<Vec<u8>>, ZmtpIoError> {
        loop {
            let frame = self.next_frame()?;
            if frame.command {
                let (name, data) = split_command(&frame.body)?;
                if name == b"ERROR" {
                    let reason = split_command(data).map_or(String::new(), |(r, _)| {
                        String::from_utf8_lossy(r).into_owned()
                    });
                    return Err(ZmtpError::Peer(reason).into());
                }
                continue;
            }
            if let Some(message) = self.assembler.push(frame) {
                return Ok(message);
            }
        }
    }

    fn next_frame(&mut self) -> Result<Frame, ZmtpIoError> {
        let mut buf = [0u8; 8192];
        loop {
            if let Some(frame) = self.decoder.next_frame()? {
                return Ok(frame);
            }
            let n = self.stream.read(&mut buf).map_err(read_error)?;
            if n == 0 {
                return Err(
                    if self.decoder.pending() > 0 || self.assembler.is_partial() {
                        ZmtpIoError::Truncated
                    } else {
                        ZmtpIoError::Closed
                    },
                );
            }
            self.decoder.push(&buf[..n]);
        }
    }
}
