//! Reading `\n`-terminated lines from a socket with a timeout and a length limit.

use std::io::{self, ErrorKind, Read};
use std::net::TcpStream;
use std::time::Duration;

/// Why no line was read.
#[derive(Debug, thiserror::Error)]
pub enum LineError {
    /// Socket error.
    #[error("socket: {0}")]
    Io(#[from] io::Error),
    /// Nothing complete within the timeout.
    #[error("no line within {0:?}")]
    Timeout(Duration),
    /// The peer closed the connection.
    #[error("connection closed")]
    Closed,
    /// A line longer than the limit.
    #[error("line longer than {0} bytes")]
    TooLong(usize),
}

/// Buffers bytes from a stream and hands out whole lines.
#[derive(Debug, Default)]
pub struct LineReader {
    pending: Vec<u8>,
    max: usize,
}

impl LineReader {
    /// A reader that refuses lines longer than `max` bytes.
    pub fn new(max: usize) -> Self {
        LineReader {
            pending: Vec::new(),
            max,
        }
    }

    /// The next line without its terminator (`\r\n` or `\n`), waiting at most `timeout` for
    /// each read. Invalid UTF-8 is replaced, never an error.
    pub fn read_line(
        &mut self,
        stream: &mut TcpStream,
        timeout: Duration,
    ) -> Result<String, LineError> {
        stream.set_read_timeout(Some(timeout))?;
        loop {
            if let Some(end) = self.pending.iter().position(|b| *b == b'\n') {
                let line: Vec<u8> = self.pending.drain(..=end).collect();
                let text = String::from_utf8_lossy(&line[..end]);
                return Ok(text.trim_end_matches('\r').to_string());
            }
            if self.pending.len() > self.max {
                self.pending.clear();
                return Err(LineError::TooLong(self.max));
            }
            let mut buf = [0u8; 1024];
            match stream.read(&mut buf) {
                Ok(0) => return Err(LineError::Closed),
                Ok(n) => self.pending.extend_from_slice(&buf[..n]),
                Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => {
                    return Err(LineError::Timeout(timeout));
                }
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(e) => return Err(e.into()),
            }
        }
    }
}
