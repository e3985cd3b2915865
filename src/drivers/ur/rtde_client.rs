//! An RTDE client on a socket: version negotiation, recipes, start/pause, data packages.
//! Every read has a timeout; `poll_latest` never blocks.

use std::io::{self, ErrorKind, Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::Duration;

use thiserror::Error;

use super::rtde_package::{
    ClientPackage, Framer, PROTOCOL_VERSION, PackageError, PackageKind, ServerPackage, TextMessage,
};
use super::rtde_recipe::{Recipe, RecipeError, official_types};
use super::rtde_value::RtdeValue;
use super::rtde_variables::Direction;

/// Why the RTDE link failed.
#[derive(Debug, Error)]
pub enum RtdeError {
    /// Socket error (connect, read, write).
    #[error("RTDE socket: {0}")]
    Io(#[from] io::Error),
    /// No reply within the timeout.
    #[error("RTDE: no reply within {0:?}")]
    Timeout(Duration),
    /// The controller closed the connection.
    #[error("RTDE: connection closed by the controller")]
    Closed,
    /// A malformed package.
    #[error("RTDE: {0}")]
    Package(#[from] PackageError),
    /// A recipe problem (NOT_FOUND, IN_USE, wrong types, wrong data package).
    #[error("RTDE: {0}")]
    Recipe(#[from] RecipeError),
    /// The controller does not speak protocol version 2.
    #[error("RTDE: controller refused protocol version 2")]
    VersionRefused,
    /// A reply of the wrong kind arrived (out of order).
    #[error("RTDE: expected a {expected:?} reply, got {got:?}")]
    Unexpected {
        /// The kind awaited.
        expected: PackageKind,
        /// The kind received.
        got: PackageKind,
    },
    /// Start or pause was refused.
    #[error("RTDE: controller refused {0:?}")]
    Refused(PackageKind),
    /// A data package for a recipe this client did not set up.
    #[error("RTDE: data package for unknown recipe {0}")]
    UnknownRecipe(u8),
}

/// The controller version reported by `v`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ControllerInfo {
    /// Major version.
    pub major: u32,
    /// Minor version.
    pub minor: u32,
    /// Bug-fix version.
    pub bugfix: u32,
    /// Build.
    pub build: u32,
}

/// One decoded output data package.
#[derive(Clone, Debug, PartialEq)]
pub struct OutputSample {
    /// Values in output-recipe order.
    pub values: Vec<RtdeValue>,
}

/// A connected RTDE client.
#[derive(Debug)]
pub struct RtdeClient {
    stream: TcpStream,
    framer: Framer,
    timeout: Duration,
    controller: ControllerInfo,
    output: Option<Recipe>,
    inputs: Vec<Recipe>,
    messages: Vec<TextMessage>,
}

impl RtdeClient {
    /// Connects, negotiates protocol version 2 and reads the controller version; every step
    /// bounded by `timeout`.
    pub fn connect(addr: SocketAddr, timeout: Duration) -> Result<Self, RtdeError> {
        let stream = TcpStream::connect_timeout(&addr, timeout)?;
        stream.set_nodelay(true)?;
        stream.set_write_timeout(Some(timeout))?;
        let mut client = RtdeClient {
            stream,
            framer: Framer::new(),
            timeout,
            controller: ControllerInfo {
                major: 0,
                minor: 0,
                bugfix: 0,
                build: 0,
            },
            output: None,
            inputs: Vec::new(),
            messages: Vec::new(),
        };
        match client.request(ClientPackage::RequestProtocolVersion {
            version: PROTOCOL_VERSION,
        })? {
            ServerPackage::ProtocolVersion { accepted: true } => {}
            _ => return Err(RtdeError::VersionRefused),
        }
        if let ServerPackage::ControllerVersion {
            major,
            minor,
            bugfix,
            build,
        } = client.request(ClientPackage::GetControllerVersion)?
        {
            client.controller = ControllerInfo {
                major,
                minor,
                bugfix,
                build,
            };
        }
        Ok(client)
    }

    /// The controller version.
    pub fn controller(&self) -> ControllerInfo {
        self.controller
    }

    /// Text messages received so far (drained).
    pub fn take_messages(&mut self) -> Vec<TextMessage> {
        std::mem::take(&mut self.messages)
    }

    fn send(&mut self, package: &ClientPackage) -> Result<(), RtdeError> {
        let bytes = package.encode()?;
        // Polls leave the socket non-blocking; a write waits (up to the write timeout).
        self.stream.set_nonblocking(false)?;
        self.stream.write_all(&bytes)?;
        Ok(())
    }

    /// Reads once into the framer: `Ok(false)` on timeout.
    fn fill(&mut self, timeout: Option<Duration>) -> Result<bool, RtdeError> {
        let mut buf = [0u8; 8192];
        match timeout {
            Some(t) => {
                self.stream.set_nonblocking(false)?;
                self.stream.set_read_timeout(Some(t))?;
            }
            None => self.stream.set_nonblocking(true)?,
        }
        match self.stream.read(&mut buf) {
            Ok(0) => Err(RtdeError::Closed),
            Ok(n) => {
                self.framer.push(&buf[..n]);
                Ok(true)
            }
            Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => Ok(false),
            Err(e) if e.kind() == ErrorKind::Interrupted => Ok(false),
            Err(e) => Err(e.into()),
        }
    }

    fn next_server_package(&mut self) -> Result<Option<ServerPackage>, RtdeError> {
        match self.framer.next_package()? {
            None => Ok(None),
            Some(raw) => Ok(Some(ServerPackage::decode(raw.kind, &raw.payload)?)),
        }
    }

    /// Sends a request and waits for the reply of the same kind; text messages are kept,
    /// data packages in between are skipped, any other kind is out of order.
    fn request(&mut self, package: ClientPackage) -> Result<ServerPackage, RtdeError> {
        let expected = package.kind();
        self.send(&package)?;
        loop {
            while let Some(reply) = self.next_server_package()? {
                match reply {
                    ServerPackage::Text(text) => self.messages.push(text),
                    ServerPackage::Data { .. } => {}
                    other if other.kind() == expected => return Ok(other),
                    other => {
                        return Err(RtdeError::Unexpected {
                            expected,
                            got: other.kind(),
                        });
                    }
                }
            }
            if !self.fill(Some(self.timeout))? {
                return Err(RtdeError::Timeout(self.timeout));
            }
        }
    }

    /// Sets up the output recipe (names checked against the official table first).
    pub fn setup_outputs(
        &mut self,
        names: &[String],
        frequency_hz: f64,
    ) -> Result<&Recipe, RtdeError> {
        official_types(names, Direction::Output)?;
        let reply = self.request(ClientPackage::SetupOutputs {
            frequency_hz,
            names: names.to_vec(),
        })?;
        let ServerPackage::OutputsSetup { recipe_id, types } = reply else {
            return Err(RtdeError::Unexpected {
                expected: PackageKind::SetupOutputs,
                got: reply.kind(),
            });
        };
        let recipe = Recipe::from_reply(names, Direction::Output, recipe_id, &types)?;
        Ok(self.output.insert(recipe))
    }

    /// Sets up an input recipe; returns it for [`RtdeClient::send_inputs`].
    pub fn setup_inputs(&mut self, names: &[String]) -> Result<Recipe, RtdeError> {
        official_types(names, Direction::Input)?;
        let reply = self.request(ClientPackage::SetupInputs {
            names: names.to_vec(),
        })?;
        let ServerPackage::InputsSetup { recipe_id, types } = reply else {
            return Err(RtdeError::Unexpected {
                expected: PackageKind::SetupInputs,
                got: reply.kind(),
            });
        };
        let recipe = Recipe::from_reply(names, Direction::Input, recipe_id, &types)?;
        self.inputs.push(recipe.clone());
        Ok(recipe)
    }

    /// Writes input values for a recipe from [`RtdeClient::setup_inputs`].
    pub fn send_inputs(&mut self, recipe: &Recipe, values: &[RtdeValue]) -> Result<(), RtdeError> {
        let fields = recipe.encode(values)?;
        self.send(&ClientPackage::Data {
            recipe_id: recipe.id(),
            fields,
        })
    }

    /// Starts the data stream.
    pub fn start(&mut self) -> Result<(), RtdeError> {
        match self.request(ClientPackage::Start)? {
            ServerPackage::Started { success: true } => Ok(()),
            _ => Err(RtdeError::Refused(PackageKind::Start)),
        }
    }

    /// Pauses the data stream.
    pub fn pause(&mut self) -> Result<(), RtdeError> {
        match self.request(ClientPackage::Pause)? {
            ServerPackage::Paused { success: true } => Ok(()),
            _ => Err(RtdeError::Refused(PackageKind::Pause)),
        }
    }

    /// The output recipe.
    pub fn output_recipe(&self) -> Option<&Recipe> {
        self.output.as_ref()
    }

    fn decode_data(&self, recipe_id: u8, fields: &[u8]) -> Result<OutputSample, RtdeError> {
        let recipe = self
            .output
            .as_ref()
            .filter(|r| r.id() == recipe_id)
            .ok_or(RtdeError::UnknownRecipe(recipe_id))?;
        Ok(OutputSample {
            values: recipe.decode(recipe_id, fields)?,
        })
    }

    /// Reads what has arrived without blocking; returns the newest data package, if any.
    pub fn poll_latest(&mut self) -> Result<Option<OutputSample>, RtdeError> {
        while self.fill(None)? {}
        let mut latest = None;
        while let Some(package) = self.next_server_package()? {
            match package {
                ServerPackage::Data { recipe_id, fields } => {
                    latest = Some(self.decode_data(recipe_id, &fields)?)
                }
                ServerPackage::Text(text) => self.messages.push(text),
                other => {
                    return Err(RtdeError::Unexpected {
                        expected: PackageKind::DataPackage,
                        got: other.kind(),
                    });
                }
            }
        }
        Ok(latest)
    }

    /// Waits up to the timeout for the next data package.
    pub fn receive(&mut self) -> Result<OutputSample, RtdeError> {
        loop {
            while let Some(package) = self.next_server_package()? {
                match package {
                    ServerPackage::Data { recipe_id, fields } => {
                        return self.decode_data(recipe_id, &fields);
                    }
                    ServerPackage::Text(text) => self.messages.push(text),
                    other => {
                        return Err(RtdeError::Unexpected {
                            expected: PackageKind::DataPackage,
                            got: other.kind(),
                        });
                    }
                }
            }
            if !self.fill(Some(self.timeout))? {
                return Err(RtdeError::Timeout(self.timeout));
            }
        }
    }
}
