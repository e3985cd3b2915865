//! The Pupil Labs Core network API as a gaze source: ask Pupil Remote (REQ/REP, port 50020
//! by default) for `SUB_PORT`, then subscribe to `gaze.` on that port.

use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::time::Duration;

use thiserror::Error;

use super::pupil_datum::{DatumError, GAZE_TOPIC, PupilMapping};
use super::sample::{GazeSample, GazeSource, SourceError};
use super::zmtp::{SocketType, subscription};
use super::zmtp_socket::{ZmtpIoError, ZmtpSocket};
use crate::perception::scene::SceneSize;

/// Pupil Remote's default port.
pub const DEFAULT_REMOTE_PORT: u16 = 50020;

/// Where Pupil Capture runs and how its data maps to ours.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PupilConfig {
    /// The host running Pupil Capture (loopback by default).
    pub host: IpAddr,
    /// Pupil Remote's port.
    pub remote_port: u16,
    /// The scene camera's image size.
    pub scene: SceneSize,
    /// Session time minus Pupil time, seconds.
    pub clock_offset_s: f64,
    /// How long to wait for a connection or a message.
    pub timeout: Duration,
}

impl PupilConfig {
    /// Loopback, port 50020, a 1 s timeout, no clock offset.
    pub fn local(scene: SceneSize) -> Self {
        PupilConfig {
            host: IpAddr::V4(Ipv4Addr::LOCALHOST),
            remote_port: DEFAULT_REMOTE_PORT,
            scene,
            clock_offset_s: 0.0,
            timeout: Duration::from_secs(1),
        }
    }
}

/// What can go wrong with Pupil.
#[derive(Debug, Error)]
pub enum PupilError {
    /// The connection or the ZeroMQ protocol failed.
    #[error("Pupil connection: {0}")]
    Zmtp(#[from] ZmtpIoError),
    /// Pupil Remote's reply makes no sense.
    #[error("Pupil Remote replied {0:?}")]
    Reply(String),
    /// One published message was not a usable gaze datum; it was skipped.
    #[error(transparent)]
    Datum(#[from] DatumError),
}

impl SourceError for PupilError {
    fn is_recoverable(&self) -> bool {
        matches!(
            self,
            PupilError::Datum(_) | PupilError::Zmtp(ZmtpIoError::Timeout)
        )
    }
}

/// A REQ connection to Pupil Remote.
#[derive(Debug)]
pub struct PupilRemote {
    socket: ZmtpSocket,
}

impl PupilRemote {
    /// Connects to Pupil Remote at `addr`.
    pub fn connect(addr: SocketAddr, timeout: Duration) -> Result<Self, PupilError> {
        Ok(PupilRemote {
            socket: ZmtpSocket::connect(addr, SocketType::Req, timeout)?,
        })
    }

    /// Sends one command (e.g. `SUB_PORT`, `t`) and returns the reply.
    pub fn request(&mut self, command: &str) -> Result<String, PupilError> {
        self.socket.send(&[b"", command.as_bytes()])?;
        let reply = self.socket.recv()?;
        match reply.as_slice() {
            [delimiter, body] if delimiter.is_empty() => String::from_utf8(body.clone())
                .map_err(|e| PupilError::Reply(String::from_utf8_lossy(e.as_bytes()).into())),
            _ => Err(PupilError::Reply(format!("{} frames", reply.len()))),
        }
    }

    /// The port Pupil publishes on.
    pub fn sub_port(&mut self) -> Result<u16, PupilError> {
        let reply = self.request("SUB_PORT")?;
        reply.trim().parse().map_err(|_| PupilError::Reply(reply))
    }
}

/// Gaze samples from Pupil Capture over the network.
#[derive(Debug)]
pub struct PupilGazeSource {
    socket: ZmtpSocket,
    mapping: PupilMapping,
}

impl PupilGazeSource {
    /// Asks Pupil Remote for the publisher's port and subscribes to gaze there.
    pub fn connect(config: &PupilConfig) -> Result<Self, PupilError> {
        let remote_addr = SocketAddr::new(config.host, config.remote_port);
        let port = PupilRemote::connect(remote_addr, config.timeout)?.sub_port()?;
        let mut socket = ZmtpSocket::connect(
            SocketAddr::new(config.host, port),
            SocketType::Sub,
            config.timeout,
        )?;
        socket.send_raw(&subscription(GAZE_TOPIC.as_bytes()))?;
        Ok(PupilGazeSource {
            socket,
            mapping: PupilMapping {
                scene: config.scene,
                clock_offset_s: config.clock_offset_s,
            },
        })
    }
}

impl GazeSource for PupilGazeSource {
    type Error = PupilError;

    /// Waits up to the timeout for the next message; a closed connection is the end.
    fn next_sample(&mut self) -> Result<Option<GazeSample>, PupilError> {
        match self.socket.recv() {
            Ok(message) => Ok(Some(self.mapping.parse(&message)?)),
            Err(ZmtpIoError::Closed) => Ok(None),
            Err(e) => Err(e.into()),
        }
    }
}
