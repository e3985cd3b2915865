//! The secondary script port (30002) on a socket: sends URScript programs and keeps reading
//! the robot-state stream the controller sends back (a client that stops reading is dropped),
//! collecting runtime exceptions. Reads never block.

use std::io::{ErrorKind, Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::Duration;

use thiserror::Error;

use super::robot_state::{
    PrimaryFramer, PrimaryPackage, RobotMessage, RobotState, RobotStateError,
};
use super::urscript::Program;

/// Why the script link failed.
#[derive(Debug, Error)]
pub enum ScriptLinkError {
    /// Socket problem.
    #[error("script port: {0}")]
    Io(#[from] std::io::Error),
    /// The controller closed the connection.
    #[error("script port closed by the controller")]
    Closed,
    /// The stream does not frame.
    #[error("script port: {0}")]
    Stream(#[from] RobotStateError),
}

/// A connected script-port client.
#[derive(Debug)]
pub struct ScriptClient {
    stream: TcpStream,
    framer: PrimaryFramer,
    latest: Option<RobotState>,
    messages: Vec<RobotMessage>,
}

impl ScriptClient {
    /// Connects within `timeout`.
    pub fn connect(addr: SocketAddr, timeout: Duration) -> Result<Self, ScriptLinkError> {
        let stream = TcpStream::connect_timeout(&addr, timeout)?;
        stream.set_nodelay(true)?;
        stream.set_write_timeout(Some(timeout))?;
        stream.set_nonblocking(true)?;
        Ok(ScriptClient {
            stream,
            framer: PrimaryFramer::new(),
            latest: None,
            messages: Vec::new(),
        })
    }

    /// Sends a program (it replaces any running one). What has arrived is read first, so a
    /// link the controller closed is an error here, not a write that vanishes.
    pub fn send(&mut self, program: &Program) -> Result<(), ScriptLinkError> {
        self.poll()?;
        self.stream.set_nonblocking(false)?;
        let result = self.stream.write_all(program.to_script().as_bytes());
        self.stream.set_nonblocking(true)?;
        Ok(result?)
    }

    /// Reads whatever has arrived and decodes it.
    pub fn poll(&mut self) -> Result<(), ScriptLinkError> {
        let mut buf = [0u8; 8192];
        loop {
            match self.stream.read(&mut buf) {
                Ok(0) => return Err(ScriptLinkError::Closed),
                Ok(n) => self.framer.push(&buf[..n]),
                Err(e) if e.kind() == ErrorKind::WouldBlock => break,
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(e) => return Err(e.into()),
            }
        }
        while let Some(package) = self.framer.next_package()? {
            match package {
                PrimaryPackage::State(state) => self.latest = Some(*state),
                PrimaryPackage::Message { message, .. } => self.messages.push(message),
                PrimaryPackage::Other { .. } => {}
            }
        }
        Ok(())
    }

    /// The newest robot-state package.
    pub fn latest(&self) -> Option<&RobotState> {
        self.latest.as_ref()
    }

    /// Messages received so far (drained).
    pub fn take_messages(&mut self) -> Vec<RobotMessage> {
        std::mem::take(&mut self.messages)
    }
}
