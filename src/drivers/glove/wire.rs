//! The glove's line-based wire format (ours: the Carbonhand has no public protocol). ASCII,
//! one message per `\n`-terminated line, fields separated by single spaces, SI units.
//!
//! Host to glove: `CLOSE <force 0..1>`, `OPEN`, `HOLD` (stop where the fingers are), `ALIVE`
//! (the host's keep-alive: the host sends a line at least every [`HOST_SILENCE_MS`] / 2).
//! Glove to host: `S <time_ms> <moving 0|1> <tension_N> <voltage_V> <thumb_N> <middle_N> <ring_N>`,
//! `ACK <CLOSE|OPEN|HOLD>`, `FAULT <text>`, `WATCHDOG` (no line from the host for
//! [`HOST_SILENCE_MS`]: the glove has stopped its fingers where they are, and keeps them there
//! until the next `CLOSE` or `OPEN`).

use thiserror::Error;

/// The longest line accepted, bytes.
pub const MAX_LINE: usize = 256;
/// How long the glove waits for a line from the host before it stops on its own, ms.
pub const HOST_SILENCE_MS: u64 = 100;

/// A command to the glove.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GloveCommand {
    /// Close with a force level in `0..=1`.
    Close(f64),
    /// Open.
    Open,
    /// Stop the fingers where they are.
    Hold,
    /// The host's keep-alive (changes nothing).
    Alive,
}

/// One sensor sample from the glove.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GloveSample {
    /// Glove clock, milliseconds.
    pub time_ms: u64,
    /// The fingers are moving.
    pub moving: bool,
    /// Tendon tension, N.
    pub tension_n: f64,
    /// Motor voltage, V.
    pub voltage_v: f64,
    /// Fingertip forces, N: thumb, middle, ring.
    pub forces_n: [f64; 3],
}

/// A line from the glove.
#[derive(Clone, Debug, PartialEq)]
pub enum GloveLine {
    /// A sensor sample.
    Sample(GloveSample),
    /// A command was accepted.
    Ack(String),
    /// The glove faulted.
    Fault(String),
    /// The host fell silent: the glove stopped its fingers on its own.
    Watchdog,
}

/// A line that is not valid.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum WireError {
    /// Longer than [`MAX_LINE`].
    #[error("line longer than {MAX_LINE} bytes")]
    TooLong,
    /// An unknown first word.
    #[error("unknown message {0:?}")]
    UnknownMessage(String),
    /// Wrong number of fields.
    #[error("{message} needs {expected} fields, got {got}")]
    FieldCount {
        /// The message word.
        message: &'static str,
        /// Fields expected.
        expected: usize,
        /// Fields received.
        got: usize,
    },
    /// A field that is not a finite number of the right kind.
    #[error("field {index} {text:?} is not a valid {what}")]
    BadField {
        /// Zero-based field index.
        index: usize,
        /// The field.
        text: String,
        /// What it should be.
        what: &'static str,
    },
}

impl GloveCommand {
    /// The line to send, with its newline. The force is clamped to `0..=1` and printed by us.
    pub fn line(&self) -> String {
        match self {
            GloveCommand::Close(force) => format!("CLOSE {}\n", force.clamp(0.0, 1.0)),
            GloveCommand::Open => "OPEN\n".to_string(),
            GloveCommand::Hold => "HOLD\n".to_string(),
            GloveCommand::Alive => "ALIVE\n".to_string(),
        }
    }

    /// Parses a command line (the glove side).
    pub fn parse(line: &str) -> Result<Self, WireError> {
        if line.len() > MAX_LINE {
            return Err(WireError::TooLong);
        }
        let fields: Vec<&str> = line.trim_end_matches(['\r', '\n']).split(' ').collect();
        match fields.as_slice() {
            ["OPEN"] => Ok(GloveCommand::Open),
            ["HOLD"] => Ok(GloveCommand::Hold),
            ["ALIVE"] => Ok(GloveCommand::Alive),
            ["CLOSE", force] => {
                let f = number(force, 1)?;
                if (0.0..=1.0).contains(&f) {
                    Ok(GloveCommand::Close(f))
                } else {
                    Err(bad(1, force, "force in 0..=1"))
                }
            }
            ["CLOSE", ..] => Err(WireError::FieldCount {
                message: "CLOSE",
                expected: 1,
                got: fields.len() - 1,
            }),
            [other, ..] => Err(WireError::UnknownMessage(other.chars().take(32).collect())),
            [] => Err(WireError::UnknownMessage(String::new())),
        }
    }
}

fn bad(index: usize, text: &str, what: &'static str) -> WireError {
    WireError::BadField {
        index,
        text: text.chars().take(32).collect(),
        what,
    }
}

fn number(text: &str, index: usize) -> Result<f64, WireError> {
    text.parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| bad(index, text, "finite number"))
}

impl GloveLine {
    /// The line, with its newline.
    pub fn line(&self) -> String {
        match self {
            GloveLine::Sample(s) => format!(
                "S {} {} {} {} {} {} {}\n",
                s.time_ms,
                u8::from(s.moving),
                s.tension_n,
                s.voltage_v,
                s.forces_n[0],
                s.forces_n[1],
                s.forces_n[2]
            ),
            GloveLine::Ack(what) => format!("ACK {what}\n"),
            GloveLine::Fault(text) => format!("FAULT {text}\n"),
            GloveLine::Watchdog => "WATCHDOG\n".to_string(),
        }
    }

    /// Parses a line from the glove (without or with its newline).
    pub fn parse(line: &str) -> Result<Self, WireError> {
        if line.len() > MAX_LINE {
            return Err(WireError::TooLong);
        }
        let line = line.trim_end_matches(['\r', '\n']);
        let (word, rest) = line.split_once(' ').unwrap_or((line, ""));
        match word {
            "S" => {
                let f: Vec<&str> = rest.split(' ').collect();
                if f.len() != 7 {
                    return Err(WireError::FieldCount {
                        message: "S",
                        expected: 7,
                        got: f.len(),
                    });
                }
                let time_ms = f[0]
                    .parse()
                    .map_err(|_| bad(1, f[0], "millisecond count"))?;
                let moving = match f[1] {
                    "0" => false,
                    "1" => true,
                    other => return Err(bad(2, other, "0 or 1")),
                };
                Ok(GloveLine::Sample(GloveSample {
                    time_ms,
                    moving,
                    tension_n: number(f[2], 3)?,
                    voltage_v: number(f[3], 4)?,
                    forces_n: [number(f[4], 5)?, number(f[5], 6)?, number(f[6], 7)?],
                }))
            }
            "ACK" => Ok(GloveLine::Ack(rest.to_string())),
            "FAULT" => Ok(GloveLine::Fault(rest.to_string())),
            "WATCHDOG" if rest.is_empty() => Ok(GloveLine::Watchdog),
            other => Err(WireError::UnknownMessage(other.chars().take(32).collect())),
        }
    }
}
