//! A dashboard client on a socket (port 29999): one command, one reply line, each read
//! bounded by a timeout; and the headless recovery from a protective stop.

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
        let line = self.reader.read_line(&mut self.stream, self.timeout)?;
        Ok(parse_reply(command, &line)?)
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
