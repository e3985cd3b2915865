//! One RTDE client of the simulated controller, without sockets: client packages in, server
//! packages out, and the data packages due at a given time. The controller is reached through
//! [`ControllerAccess`] only for what a package needs of it, briefly: recipes are read and
//! data packages built outside the controller's lock, from an [`OutputState`] copy, so one
//! client's large recipes cannot stall the others.

use std::sync::Mutex;

use crate::drivers::ur::rtde_package::{
    ClientPackage, MessageLevel, PROTOCOL_VERSION, ServerPackage, SetupType, TextMessage,
};
use crate::drivers::ur::rtde_recipe::Recipe;
use crate::drivers::ur::rtde_value::RtdeType;
use crate::drivers::ur::rtde_variables::{Direction, lookup};

use super::controller::{Controller, ControllerVersion, OutputState};
use super::outputs::output_value;

/// The longest list of names one setup package may carry, bytes (the real controller's
/// limit).
pub const MAX_NAMES_BYTES: usize = 2048;
/// Recipes (outputs and inputs together) one client may set up (`ursim`'s limit).
pub const MAX_RECIPES: usize = 16;

/// The controller, behind whatever lock the server keeps it in.
pub trait ControllerAccess {
    /// Runs `f` on the controller (advanced to now).
    fn with_controller<R>(&self, f: impl FnOnce(&mut Controller) -> R) -> R;
}

impl ControllerAccess for Mutex<Controller> {
    fn with_controller<R>(&self, f: impl FnOnce(&mut Controller) -> R) -> R {
        f(&mut self.lock().unwrap_or_else(|poisoned| poisoned.into_inner()))
    }
}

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
    version: ControllerVersion,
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

/// The types of `names`, when every one is known in `direction`.
fn known_types(types: &[SetupType]) -> Option<Vec<RtdeType>> {
    types
        .iter()
        .map(|t| match t {
            SetupType::Known(ty) => Some(*ty),
            _ => None,
        })
        .collect()
}

fn names_bytes(names: &[String]) -> usize {
    names
        .iter()
        .map(|n| n.len() + 1)
        .sum::<usize>()
        .saturating_sub(1)
}

impl RtdeSession {
    /// A new connection with a server-wide unique client number, to a controller of `version`.
    pub fn new(client: u64, version: ControllerVersion) -> Self {
        RtdeSession {
            client,
            version,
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

    /// Why a new recipe of `names` is refused, if it is.
    fn recipe_refusal(&self, names: &[String]) -> Option<String> {
        if self.started {
            return Some("recipes cannot be set up while streaming; pause first".into());
        }
        if names_bytes(names) > MAX_NAMES_BYTES {
            return Some(format!(
                "the names take {} bytes, more than {MAX_NAMES_BYTES}",
                names_bytes(names)
            ));
        }
        if self.outputs.len() + self.inputs.len() >= MAX_RECIPES {
            return Some(format!("more than {MAX_RECIPES} recipes for one client"));
        }
        None
    }

    /// Handles one client package; returns the replies.
    pub fn handle(
        &mut self,
        package: ClientPackage,
        controller: &impl ControllerAccess,
    ) -> Vec<ServerPackage> {
        match package {
            ClientPackage::RequestProtocolVersion { version } => {
                vec![ServerPackage::ProtocolVersion {
                    accepted: version == PROTOCOL_VERSION,
                }]
            }
            ClientPackage::GetControllerVersion => {
                let v = self.version;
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
            } => self.setup_outputs(frequency_hz, names),
            ClientPackage::SetupInputs { names } => self.setup_inputs(names, controller),
            ClientPackage::Start => {
                self.started = true;
                let now_s = controller.with_controller(|c| c.time_s());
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
                        controller.with_controller(|c| {
                            for (name, value) in recipe.names().iter().zip(values) {
                                c.set_input(name, value);
                            }
                        });
                        Vec::new()
                    }
                    Err(e) => vec![error_text(format!("input data package: {e}"))],
                }
            }
            ClientPackage::Text(_) => Vec::new(),
        }
    }

    fn setup_outputs(&mut self, frequency_hz: f64, names: Vec<String>) -> Vec<ServerPackage> {
        let max = self.version.max_frequency_hz();
        let mut replies = Vec::new();
        let valid_frequency = frequency_hz > 0.0 && frequency_hz <= max;
        if !valid_frequency {
            replies.push(error_text(format!(
                "output frequency {frequency_hz} Hz is not in (0, {max}]"
            )));
        }
        if let Some(why) = self.recipe_refusal(&names) {
            replies.push(error_text(why));
            replies.push(ServerPackage::OutputsSetup {
                recipe_id: 0,
                types: Vec::new(),
            });
            return replies;
        }
        let types: Vec<SetupType> = names
            .iter()
            .map(|n| lookup(n, Direction::Output).map_or(SetupType::NotFound, SetupType::Known))
            .collect();
        let known = known_types(&types).filter(|_| valid_frequency && !names.is_empty());
        let recipe_id = if known.is_some() { self.take_id() } else { 0 };
        if let Some(known) = known {
            self.outputs.push(Output {
                recipe: Recipe::new(recipe_id, names, known),
                period_s: 1.0 / frequency_hz,
                next_s: 0.0,
            });
        }
        replies.push(ServerPackage::OutputsSetup { recipe_id, types });
        replies
    }

    fn setup_inputs(
        &mut self,
        names: Vec<String>,
        controller: &impl ControllerAccess,
    ) -> Vec<ServerPackage> {
        if let Some(why) = self.recipe_refusal(&names) {
            return vec![
                error_text(why),
                ServerPackage::InputsSetup {
                    recipe_id: 0,
                    types: Vec::new(),
                },
            ];
        }
        let mut types: Vec<SetupType> = names
            .iter()
            .map(|n| lookup(n, Direction::Input).map_or(SetupType::NotFound, SetupType::Known))
            .collect();
        controller.with_controller(|c| {
            for (name, ty) in names.iter().zip(types.iter_mut()) {
                if matches!(ty, SetupType::Known(_)) && !c.claim_input(name, self.client) {
                    *ty = SetupType::InUse;
                }
            }
        });
        let known = known_types(&types).filter(|_| !names.is_empty());
        let recipe_id = if known.is_some() { self.take_id() } else { 0 };
        if let Some(known) = known {
            self.inputs.push(Recipe::new(recipe_id, names, known));
        }
        vec![ServerPackage::InputsSetup { recipe_id, types }]
    }

    /// When the next data package is due, controller time (none while not streaming).
    pub fn next_due(&self) -> Option<f64> {
        if !self.started {
            return None;
        }
        self.outputs.iter().map(|o| o.next_s).reduce(f64::min)
    }

    /// Data packages due at the time of `state`, and when the next one is due.
    pub fn due(&mut self, state: &OutputState) -> (Vec<ServerPackage>, Option<f64>) {
        let now_s = state.time_s;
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
                    .map(|(name, ty)| output_value(state, name, *ty))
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
        (out, self.next_due())
    }
}
