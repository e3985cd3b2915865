//! The dashboard server's line protocol (port 29999): commands, their replies, and the
//! parsing of both. Pure: no sockets. One line per command and per reply, `\n` terminated.

use thiserror::Error;

use super::modes::{RobotMode, RuntimeState, SafetyMode};

/// The greeting the server sends on connect.
pub const GREETING: &str = "Connected: Universal Robots Dashboard Server";
/// The longest reply line accepted, bytes.
pub const MAX_LINE: usize = 4096;

/// A dashboard command.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DashboardCommand {
    /// `power on`.
    PowerOn,
    /// `power off`.
    PowerOff,
    /// `brake release`.
    BrakeRelease,
    /// `play`.
    Play,
    /// `stop`.
    Stop,
    /// `pause`.
    Pause,
    /// `unlock protective stop`.
    UnlockProtectiveStop,
    /// `close safety popup`.
    CloseSafetyPopup,
    /// `close popup`.
    ClosePopup,
    /// `robotmode`.
    RobotMode,
    /// `safetymode`.
    SafetyMode,
    /// `programState`.
    ProgramState,
    /// `running`.
    Running,
    /// `PolyscopeVersion`.
    PolyscopeVersion,
    /// `get robot model`.
    GetRobotModel,
    /// `quit`.
    Quit,
}

impl DashboardCommand {
    /// Every command.
    pub const ALL: [DashboardCommand; 16] = [
        DashboardCommand::PowerOn,
        DashboardCommand::PowerOff,
        DashboardCommand::BrakeRelease,
        DashboardCommand::Play,
        DashboardCommand::Stop,
        DashboardCommand::Pause,
        DashboardCommand::UnlockProtectiveStop,
        DashboardCommand::CloseSafetyPopup,
        DashboardCommand::ClosePopup,
        DashboardCommand::RobotMode,
        DashboardCommand::SafetyMode,
        DashboardCommand::ProgramState,
        DashboardCommand::Running,
        DashboardCommand::PolyscopeVersion,
        DashboardCommand::GetRobotModel,
        DashboardCommand::Quit,
    ];

    /// The command text, without the newline.
    pub fn text(self) -> &'static str {
        match self {
            DashboardCommand::PowerOn => "power on",
            DashboardCommand::PowerOff => "power off",
            DashboardCommand::BrakeRelease => "brake release",
            DashboardCommand::Play => "play",
            DashboardCommand::Stop => "stop",
            DashboardCommand::Pause => "pause",
            DashboardCommand::UnlockProtectiveStop => "unlock protective stop",
            DashboardCommand::CloseSafetyPopup => "close safety popup",
            DashboardCommand::ClosePopup => "close popup",
            DashboardCommand::RobotMode => "robotmode",
            DashboardCommand::SafetyMode => "safetymode",
            DashboardCommand::ProgramState => "programState",
            DashboardCommand::Running => "running",
            DashboardCommand::PolyscopeVersion => "PolyscopeVersion",
            DashboardCommand::GetRobotModel => "get robot model",
            DashboardCommand::Quit => "quit",
        }
    }

    /// The command a received line names (server side; surrounding whitespace ignored).
    pub fn parse(line: &str) -> Option<Self> {
        let line = line.trim();
        DashboardCommand::ALL.into_iter().find(|c| c.text() == line)
    }

    /// The reply that means success, for action commands.
    pub fn success_reply(self) -> Option<&'static str> {
        Some(match self {
            DashboardCommand::PowerOn => "Powering on",
            DashboardCommand::PowerOff => "Powering off",
            DashboardCommand::BrakeRelease => "Brake releasing",
            DashboardCommand::Play => "Starting program",
            DashboardCommand::Stop => "Stopped",
            DashboardCommand::Pause => "Pausing program",
            DashboardCommand::UnlockProtectiveStop => "Protective stop releasing",
            DashboardCommand::CloseSafetyPopup => "closing safety popup",
            DashboardCommand::ClosePopup => "closing popup",
            DashboardCommand::Quit => "Disconnected",
            _ => return None,
        })
    }
}

/// A parsed reply.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum DashboardReply {
    /// An action command succeeded.
    Done,
    /// `Robotmode: <MODE>`.
    RobotMode(RobotMode),
    /// `Safetymode: <MODE>`.
    SafetyMode(SafetyMode),
    /// `<STATE> <program name>`.
    ProgramState {
        /// Stopped, playing or paused.
        state: RuntimeState,
        /// The loaded program (may be empty).
        program: String,
    },
    /// `Program running: true|false`.
    Running(bool),
    /// `URSoftware <version> ...`.
    Version(String),
    /// The robot model, e.g. `UR10`.
    Model(String),
}

/// A reply that does not answer its command as expected.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum DashboardError {
    /// The controller refused the command (e.g. `Failed to execute: play`).
    #[error("dashboard refused `{command}`: {reply}")]
    Refused {
        /// The command.
        command: &'static str,
        /// The controller's reply.
        reply: String,
    },
    /// The reply is not a reply to this command (out of order, garbage).
    #[error("unexpected reply to `{command}`: {reply:?}")]
    Unexpected {
        /// The command.
        command: &'static str,
        /// The reply line.
        reply: String,
    },
}

/// Parses the reply line (without the newline) to `command`.
pub fn parse_reply(
    command: DashboardCommand,
    line: &str,
) -> Result<DashboardReply, DashboardError> {
    let line = line.trim_end_matches(['\r', '\n']);
    let unexpected = || DashboardError::Unexpected {
        command: command.text(),
        reply: line.to_string(),
    };
    if let Some(success) = command.success_reply() {
        if line.starts_with(success) {
            return Ok(DashboardReply::Done);
        }
        return Err(DashboardError::Refused {
            command: command.text(),
            reply: line.to_string(),
        });
    }
    match command {
        DashboardCommand::RobotMode => line
            .strip_prefix("Robotmode: ")
            .and_then(RobotMode::from_name)
            .map(DashboardReply::RobotMode)
            .ok_or_else(unexpected),
        DashboardCommand::SafetyMode => line
            .strip_prefix("Safetymode: ")
            .and_then(SafetyMode::from_name)
            .map(DashboardReply::SafetyMode)
            .ok_or_else(unexpected),
        DashboardCommand::ProgramState => {
            let (state, program) = line.split_once(' ').unwrap_or((line, ""));
            match RuntimeState::from_name(state) {
                Some(
                    state @ (RuntimeState::Stopped | RuntimeState::Playing | RuntimeState::Paused),
                ) => Ok(DashboardReply::ProgramState {
                    state,
                    program: program.to_string(),
                }),
                _ => Err(unexpected()),
            }
        }
        DashboardCommand::Running => match line.strip_prefix("Program running: ") {
            Some("true") => Ok(DashboardReply::Running(true)),
            Some("false") => Ok(DashboardReply::Running(false)),
            _ => Err(unexpected()),
        },
        DashboardCommand::PolyscopeVersion => line
            .strip_prefix("URSoftware ")
            .map(|v| DashboardReply::Version(v.to_string()))
            .ok_or_else(unexpected),
        DashboardCommand::GetRobotModel => {
            let model_like = line.starts_with("UR") && line.len() <= 8 && line.is_ascii();
            if model_like {
                Ok(DashboardReply::Model(line.to_string()))
            } else {
                Err(unexpected())
            }
        }
        _ => Err(unexpected()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replies_parse_and_refusals_are_typed() {
        use DashboardCommand as C;
        assert_eq!(
            parse_reply(C::PowerOn, "Powering on"),
            Ok(DashboardReply::Done)
        );
        assert_eq!(
            parse_reply(C::RobotMode, "Robotmode: RUNNING"),
            Ok(DashboardReply::RobotMode(RobotMode::Running))
        );
        assert_eq!(
            parse_reply(C::ProgramState, "STOPPED gg_move_1"),
            Ok(DashboardReply::ProgramState {
                state: RuntimeState::Stopped,
                program: "gg_move_1".into()
            })
        );
        assert!(matches!(
            parse_reply(C::Play, "Failed to execute: play"),
            Err(DashboardError::Refused { .. })
        ));
        // An out-of-order reply: the answer to `robotmode` arriving for `safetymode`.
        assert!(matches!(
            parse_reply(C::SafetyMode, "Robotmode: RUNNING"),
            Err(DashboardError::Unexpected { .. })
        ));
    }
}
