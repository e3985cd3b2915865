//! One RTDE client of the simulated controller, without sockets: client packages in, server
//! packages out, and the data packages due at a given time.

use crate::drivers::ur::rtde_package::{
    ClientPackage, MessageLevel, PROTOCOL_VERSION, ServerPackage, SetupType, TextMessage,
};
use crate::drivers::ur::rtde_recipe::Recipe;
use crate::drivers::ur::rtde_variables::{Direction, lookup};

use super::controller::Controller;
use super::outputs::output_value;

/// An output recipe and its schedule.
#[derive(Clone, Debug)]
struct Output {
    recipe: Recipe,
    period_s: f64,
    next_s: f64,
}

/// The state of one RTDE connection.
#[derive(Clone, Debug)]
pub struct RtdeSession {
    client: u64,
    outputs: Vec<Output>,
    inputs: Vec<Recipe>,
    started: bool,
    next_id: u8,
}

fn error_text(message: String) -> ServerPackage {
    let mut message = message;
    message.truncate(255);
    ServerPackage::Text(TextMessage {
        message,
        source: "RTDE".into(),
        level: MessageLevel::Error,
    })
}

impl RtdeSession {
    /// A new connection with a server-wide unique client number.
    pub fn new(client: u64) -> Self {
        RtdeSession {
            client,
            outputs: Vec::new(),
            inputs: Vec::new(),
            started: false,
            next_id: 1,
        }
    }

    /// The client number.
    pub fn client(&self) -> u64 {
        self.client
    }

    /// True while streaming.
    pub fn started(&self) -> bool {
        self.started
    }

    fn take_id(&mut self) -> u8 {
        let id = self.next_id;
        self.next_id = self.next_id.checked_add(1).unwrap_or(1);
        id
    }

    /// Handles one client package at controller time `now_s`; returns the replies.
    pub fn handle(&mut self, package: ClientPackage, c: &mut Controller) -> Vec<ServerPackage> {
        let now_s = c.time_s();
        match package {
            ClientPackage::RequestProtocolVersion { version } => {
                vec![ServerPackage::ProtocolVersion {
                    accepted: version == PROTOCOL_VERSION,
                }]
            }
            ClientPackage::GetControllerVersion => {
                let v = c.config().version;
                vec![ServerPackage::ControllerVersion {
                    major: v.major,
                    minor: v.minor,
                    bugfix: v.bugfix,
                    build: v.build,
                }]
            }
            ClientPackage::SetupOutputs {
                frequency_hz,
                names,
            } => {
                let types: Vec<SetupType> = names
                    .iter()
                    .map(|n| {
                        lookup(n, Direction::Output).map_or(SetupType::NotFound, SetupType::Known)
                    })
                    .collect();
                let max = c.config().version.max_frequency_hz();
                let mut replies = Vec::new();
                let valid_frequency = frequency_hz > 0.0 && frequency_hz <= max;
                if !valid_frequency {
                    replies.push(error_text(format!(
                        "output frequency {frequency_hz} Hz is not in (0, {max}]"
                    )));
                }
                if self.started {
                    replies.push(error_text(
                        "outputs cannot be set up while streaming; pause first".into(),
                    ));
                }
                let ok = valid_frequency
                    && !self.started
                    && !names.is_empty()
                    && types.iter().all(|t| matches!(t, SetupType::Known(_)));
                let recipe_id = if ok { self.take_id() } else { 0 };
                if ok {
                    let known = types
                        .iter()
                        .filter_map(|t| match t {
                            SetupType::Known(ty) => Some(*ty),
                            _ => None,
                        })
                        .collect();
                    self.outputs.push(Output {
                        recipe: Recipe::new(recipe_id, names, known),
                        period_s: 1.0 / frequency_hz,
                        next_s: now_s,
                    });
                }
                replies.push(ServerPackage::OutputsSetup { recipe_id, types });
                replies
            }
            ClientPackage::SetupInputs { names } => {
                let mut types: Vec<SetupType> = names
                    .iter()
                    .map(|n| {
                        lookup(n, Direction::Input).map_or(SetupType::NotFound, SetupType::Known)
                    })
                    .collect();
                for (name, ty) in names.iter().zip(types.iter_mut()) {
                    if matches!(ty, SetupType::Known(_)) && !c.claim_input(name, self.client) {
                        *ty = SetupType::InUse;
                    }
                }
                let ok = !self.started
                    && !names.is_empty()
                    && types.iter().all(|t| matches!(t, SetupType::Known(_)));
                let recipe_id = if ok { self.take_id() } else { 0 };
                if ok {
                    let known = types
                        .iter()
                        .filter_map(|t| match t {
                            SetupType::Known(ty) => Some(*ty),
                            _ => None,
                        })
                        .collect();
                    self.inputs.push(Recipe::new(recipe_id, names, known));
                }
                vec![ServerPackage::InputsSetup { recipe_id, types }]
            }
            ClientPackage::Start => {
                self.started = true;
                for output in &mut self.outputs {
                    output.next_s = now_s;
                }
                vec![ServerPackage::Started { success: true }]
            }
            ClientPackage::Pause => {
                self.started = false;
                vec![ServerPackage::Paused { success: true }]
            }
            ClientPackage::Data { recipe_id, fields } => {
                let Some(recipe) = self.inputs.iter().find(|r| r.id() == recipe_id) else {
                    return vec![error_text(format!("unknown input recipe id {recipe_id}"))];
                };
                match recipe.decode(recipe_id, &fields) {
                    Ok(values) => {
                        for (name, value) in recipe.names().iter().zip(values) {
                            c.set_input(name, value);
                        }
                        Vec::new()
                    }
                    Err(e) => vec![error_text(format!("input data package: {e}"))],
                }
            }
            ClientPackage::Text(_) => Vec::new(),
        }
    }

    /// Data packages due at controller time `c.time_s()`, and when the next one is due.
    pub fn due(&mut self, c: &Controller) -> (Vec<ServerPackage>, Option<f64>) {
        let now_s = c.time_s();
        let mut out = Vec::new();
        if !self.started {
            return (out, None);
        }
        for output in &mut self.outputs {
            if output.next_s <= now_s + 1e-9 {
                let values: Vec<_> = output
                    .recipe
                    .names()
                    .iter()
                    .zip(output.recipe.types())
                    .map(|(name, ty)| output_value(c, name, *ty))
                    .collect();
                if let Ok(fields) = output.recipe.encode(&values) {
                    out.push(ServerPackage::Data {
                        recipe_id: output.recipe.id(),
                        fields,
                    });
                }
                let next = output.next_s + output.period_s;
                // A client that fell behind gets the next package one period from now, not a burst.
                output.next_s = if next < now_s {
                    now_s + output.period_s
                } else {
                    next
                };
            }
        }
        let next = self.outputs.iter().map(|o| o.next_s).reduce(f64::min);
        (out, next)
    }
}
