//! A dashboard client on a socket (port 29999): one command, one reply line, each read
//! bounded by a timeout; the headless recovery from a protective stop; and, for a driver that
//! keeps the connection as its fallback way to stop the arm, a check that never blocks and a
//! keep-alive whose reply is skipped later.

use std::io::Write;
use std::net::{SocketAddr, TcpStream};
use std::time::Duration;

use thiserror::Error;

use super::dashboard::{
    DashboardCommand, DashboardError, DashboardReply, GREETING, MAX_LINE, parse_reply,
};
use super::line_reader::{LineError, LineReader};
use super::modes::{RobotMode, SafetyMode};

/// Why a dashboard exchange failed.
#[derive(Debug, Error)]
pub enum DashboardClientError {
    /// Socket problem.
    #[error("dashboard: {0}")]
    Line(#[from] LineError),
    /// Connect or write failed.
    #[error("dashboard socket: {0}")]
    Io(#[from] std::io::Error),
    /// The first line was not the dashboard greeting.
    #[error("dashboard: unexpected greeting {0:?}")]
    Greeting(String),
    /// A refused command or an unexpected reply.
    #[error(transparent)]
    Reply(#[from] DashboardError),
}

/// A connected dashboard client.
#[derive(Debug)]
pub struct DashboardClient {
    stream: TcpStream,
    reader: LineReader,
    timeout: Duration,
    /// Keep-alive commands whose replies have not been read yet.
    unanswered: usize,
}

impl DashboardClient {
    /// Connects and checks the greeting, within `timeout`.
    pub fn connect(addr: SocketAddr, timeout: Duration) -> Result<Self, DashboardClientError> {
        let stream = TcpStream::connect_timeout(&addr, timeout)?;
        stream.set_write_timeout(Some(timeout))?;
        let mut client = DashboardClient {
            stream,
            reader: LineReader::new(MAX_LINE),
            timeout,
            unanswered: 0,
        };
        let greeting = client.reader.read_line(&mut client.stream, timeout)?;
        if !greeting.starts_with(GREETING) {
            return Err(DashboardClientError::Greeting(greeting));
        }
        Ok(client)
    }

    /// Sends one command and parses its reply.
    pub fn command(
        &mut self,
        command: DashboardCommand,
    ) -> Result<DashboardReply, DashboardClientError> {
        self.stream
            .write_all(format!("{}\n", command.text()).as_bytes())?;
        for _ in 0..std::mem::take(&mut self.unanswered) {
            self.reader.read_line(&mut self.stream, self.timeout)?;
        }
        let line = self.reader.read_line(&mut self.stream, self.timeout)?;
        Ok(parse_reply(command, &line)?)
    }

    /// Sends `robotmode` without waiting for the reply (the next command skips it), so that
    /// the server does not close an idle connection.
    pub fn keep_alive(&mut self) -> Result<(), DashboardClientError> {
        self.stream.write_all(b"robotmode\n")?;
        self.unanswered += 1;
        Ok(())
    }

    /// Whether the server has closed the connection; never blocks. Replies to keep-alives
    /// that have arrived are read and dropped.
    pub fn is_closed(&mut self) -> bool {
        use std::io::{ErrorKind, Read};
        if self.stream.set_nonblocking(true).is_err() {
            return true;
        }
        let mut buf = [0u8; 512];
        let closed = loop {
            match self.stream.read(&mut buf) {
                Ok(0) => break true,
                Ok(n) => {
                    let lines = buf[..n].iter().filter(|b| **b == b'\n').count();
                    self.unanswered = self.unanswered.saturating_sub(lines);
                }
                Err(e) if e.kind() == ErrorKind::WouldBlock => break false,
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(_) => break true,
            }
        };
        closed || self.stream.set_nonblocking(false).is_err()
    }

    /// The robot mode.
    pub fn robot_mode(&mut self) -> Result<RobotMode, DashboardClientError> {
        match self.command(DashboardCommand::RobotMode)? {
            DashboardReply::RobotMode(mode) => Ok(mode),
            other => Err(unexpected(DashboardCommand::RobotMode, &other)),
        }
    }

    /// The safety mode.
    pub fn safety_mode(&mut self) -> Result<SafetyMode, DashboardClientError> {
        match self.command(DashboardCommand::SafetyMode)? {
            DashboardReply::SafetyMode(mode) => Ok(mode),
            other => Err(unexpected(DashboardCommand::SafetyMode, &other)),
        }
    }

    /// Powers the arm on and releases the brakes (robot mode RUNNING).
    pub fn power_up(&mut self) -> Result<(), DashboardClientError> {
        self.command(DashboardCommand::PowerOn)?;
        self.command(DashboardCommand::BrakeRelease)?;
        Ok(())
    }

    /// Recovers from a protective stop headless: unlock it and close the safety popup. The
    /// interrupted program is deliberately not played again: the arm moves only on a new
    /// command.
    pub fn recover_protective_stop(&mut self) -> Result<(), DashboardClientError> {
        self.command(DashboardCommand::UnlockProtectiveStop)?;
        self.command(DashboardCommand::CloseSafetyPopup)?;
        Ok(())
    }
}

fn unexpected(command: DashboardCommand, reply: &DashboardReply) -> DashboardClientError {
    DashboardClientError::Reply(DashboardError::Unexpected {
        command: command.text(),
        reply: format!("{reply:?}"),
    })
}
