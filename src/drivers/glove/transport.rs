//! How glove lines travel: a small trait, with a TCP implementation (a serial line would be
//! another implementation of the same trait).

use std::io::{self, ErrorKind, Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::Duration;

use super::wire::MAX_LINE;

/// A line transport to the glove. Reads never block.
pub trait GloveTransport {
    /// Sends one line (with its newline).
    fn send_line(&mut self, line: &str) -> io::Result<()>;
    /// The complete lines received since the last call (without newlines). Over-long lines
    /// are returned whole so the parser can refuse them.
    fn read_lines(&mut self) -> io::Result<Vec<String>>;
}

/// Glove lines over TCP.
#[derive(Debug)]
pub struct TcpTransport {
    stream: TcpStream,
    pending: Vec<u8>,
}

impl TcpTransport {
    /// Connects within `timeout`.
    pub fn connect(addr: SocketAddr, timeout: Duration) -> io::Result<Self> {
        let stream = TcpStream::connect_timeout(&addr, timeout)?;
        stream.set_nodelay(true)?;
        stream.set_write_timeout(Some(timeout))?;
        stream.set_nonblocking(true)?;
        Ok(TcpTransport {
            stream,
            pending: Vec::new(),
        })
    }
}

impl GloveTransport for TcpTransport {
    fn send_line(&mut self, line: &str) -> io::Result<()> {
        self.stream.set_nonblocking(false)?;
        let result = self.stream.write_all(line.as_bytes());
        self.stream.set_nonblocking(true)?;
        result
    }

    fn read_lines(&mut self) -> io::Result<Vec<String>> {
        let mut buf = [0u8; 4096];
        loop {
            match self.stream.read(&mut buf) {
                Ok(0) => return Err(io::Error::new(ErrorKind::UnexpectedEof, "glove closed")),
                Ok(n) => self.pending.extend_from_slice(&buf[..n]),
                Err(e) if e.kind() == ErrorKind::WouldBlock => break,
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(e) => return Err(e),
            }
        }
        let mut lines = Vec::new();
        while let Some(end) = self.pending.iter().position(|b| *b == b'\n') {
            let line: Vec<u8> = self.pending.drain(..=end).collect();
            lines.push(String::from_utf8_lossy(&line[..end]).into_owned());
        }
        if self.pending.len() > MAX_LINE {
            lines.push(String::from_utf8_lossy(&self.pending).into_owned());
            self.pending.clear();
        }
        Ok(lines)
    }
}
