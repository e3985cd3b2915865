//! URScript programs built from typed values only. Every number is a finite `f64` formatted
//! by us and every name is one of ours, so no input can inject script.

use std::fmt::{self, Write as _};

use thiserror::Error;

/// Why a script value was refused.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum ScriptValueError {
    /// NaN or infinite.
    #[error("{what} is not finite ({value})")]
    NotFinite {
        /// Which value.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// A speed or acceleration that is not positive.
    #[error("{what} must be positive, got {value}")]
    NotPositive {
        /// Which value.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// An output integer register outside 24–47 (0–23 belong to fieldbuses).
    #[error("output integer register {0} is outside 24-47")]
    Register(u8),
    /// A program name that is not a lowercase identifier.
    #[error("program name {0:?} is not [a-z][a-z0-9_]*, at most 31 characters")]
    Name(String),
}

/// A finite number.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Finite(f64);

impl Finite {
    /// `value` if it is finite.
    pub fn new(what: &'static str, value: f64) -> Result<Self, ScriptValueError> {
        if value.is_finite() {
            Ok(Finite(value))
        } else {
            Err(ScriptValueError::NotFinite { what, value })
        }
    }

    /// `value` if it is finite and positive.
    pub fn positive(what: &'static str, value: f64) -> Result<Self, ScriptValueError> {
        let v = Finite::new(what, value)?;
        if value > 0.0 {
            Ok(v)
        } else {
            Err(ScriptValueError::NotPositive { what, value })
        }
    }

    /// The number.
    pub fn get(self) -> f64 {
        self.0
    }
}

impl fmt::Display for Finite {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // Rust prints the shortest decimal that reads back exactly, never in exponent form.
        write!(f, "{}", self.0)
    }
}

/// A URScript pose `p[x, y, z, rx, ry, rz]`: metres and an axis-angle rotation vector (rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScriptPose([Finite; 6]);

impl ScriptPose {
    /// A pose from `[x, y, z, rx, ry, rz]` if every number is finite.
    pub fn new(values: [f64; 6]) -> Result<Self, ScriptValueError> {
        let mut out = [Finite(0.0); 6];
        for (o, v) in out.iter_mut().zip(values) {
            *o = Finite::new("pose component", v)?;
        }
        Ok(ScriptPose(out))
    }

    /// `[x, y, z, rx, ry, rz]`.
    pub fn values(&self) -> [f64; 6] {
        self.0.map(Finite::get)
    }
}

/// Six joint positions, rad.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointPositions([Finite; 6]);

impl JointPositions {
    /// Joint positions if every number is finite.
    pub fn new(values: [f64; 6]) -> Result<Self, ScriptValueError> {
        let mut out = [Finite(0.0); 6];
        for (o, v) in out.iter_mut().zip(values) {
            *o = Finite::new("joint position", v)?;
        }
        Ok(JointPositions(out))
    }

    /// The positions, rad.
    pub fn values(&self) -> [f64; 6] {
        self.0.map(Finite::get)
    }
}

/// An output integer register free for programs (24–47).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OutputIntRegister(u8);

impl OutputIntRegister {
    /// The register if it is in 24–47.
    pub fn new(n: u8) -> Result<Self, ScriptValueError> {
        if (24..=47).contains(&n) {
            Ok(OutputIntRegister(n))
        } else {
            Err(ScriptValueError::Register(n))
        }
    }

    /// Its number.
    pub fn number(self) -> u8 {
        self.0
    }

    /// The RTDE output variable that shows it.
    pub fn rtde_name(self) -> String {
        format!("output_int_register_{}", self.0)
    }
}

/// One statement of a program.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Command {
    /// `movej(q, a, v)`: joint move (rad, rad/s², rad/s).
    MoveJ {
        /// Target joints.
        q: JointPositions,
        /// Joint acceleration, rad/s².
        acceleration: Finite,
        /// Joint speed, rad/s.
        velocity: Finite,
    },
    /// `movel(pose, a, v)`: linear move of the TCP in the base frame (m, m/s², m/s).
    MoveL {
        /// Target TCP pose.
        pose: ScriptPose,
        /// Tool acceleration, m/s².
        acceleration: Finite,
        /// Tool speed, m/s.
        velocity: Finite,
    },
    /// `movel(pose_trans(get_actual_tcp_pose(), offset), a, v)`: a linear move relative to
    /// the current TCP, in the tool frame (pouring rotates about the tool tip this way).
    MoveLTool {
        /// The motion in the tool frame.
        offset: ScriptPose,
        /// Tool acceleration, m/s².
        acceleration: Finite,
        /// Tool speed, m/s.
        velocity: Finite,
    },
    /// `stopl(a)`: decelerate the tool to a stop, m/s².
    StopL {
        /// Deceleration, m/s².
        deceleration: Finite,
    },
    /// `stopj(a)`: decelerate the joints to a stop, rad/s².
    StopJ {
        /// Deceleration, rad/s².
        deceleration: Finite,
    },
    /// `set_tcp(pose)`: the TCP offset from the flange.
    SetTcp {
        /// The offset.
        offset: ScriptPose,
    },
    /// `write_output_integer_register(n, v)`: signals progress to RTDE.
    WriteOutputIntRegister {
        /// The register.
        register: OutputIntRegister,
        /// The value.
        value: i32,
    },
}

impl Command {
    /// A `movej` with positive acceleration and speed.
    pub fn move_j(
        q: JointPositions,
        acceleration: f64,
        velocity: f64,
    ) -> Result<Self, ScriptValueError> {
        Ok(Command::MoveJ {
            q,
            acceleration: Finite::positive("joint acceleration", acceleration)?,
            velocity: Finite::positive("joint speed", velocity)?,
        })
    }

    /// A `movel` with positive acceleration and speed.
    pub fn move_l(
        pose: ScriptPose,
        acceleration: f64,
        velocity: f64,
    ) -> Result<Self, ScriptValueError> {
        Ok(Command::MoveL {
            pose,
            acceleration: Finite::positive("tool acceleration", acceleration)?,
            velocity: Finite::positive("tool speed", velocity)?,
        })
    }

    /// A tool-frame relative `movel` with positive acceleration and speed.
    pub fn move_l_tool(
        offset: ScriptPose,
        acceleration: f64,
        velocity: f64,
    ) -> Result<Self, ScriptValueError> {
        Ok(Command::MoveLTool {
            offset,
            acceleration: Finite::positive("tool acceleration", acceleration)?,
            velocity: Finite::positive("tool speed", velocity)?,
        })
    }

    /// A `stopl` with a positive deceleration.
    pub fn stop_l(deceleration: f64) -> Result<Self, ScriptValueError> {
        Ok(Command::StopL {
            deceleration: Finite::positive("tool deceleration", deceleration)?,
        })
    }

    /// A `stopj` with a positive deceleration.
    pub fn stop_j(deceleration: f64) -> Result<Self, ScriptValueError> {
        Ok(Command::StopJ {
            deceleration: Finite::positive("joint deceleration", deceleration)?,
        })
    }

    fn render(&self, out: &mut String) -> fmt::Result {
        match self {
            Command::MoveJ {
                q,
                acceleration,
                velocity,
            } => write!(out, "movej({}, a={acceleration}, v={velocity})", list(&q.0)),
            Command::MoveL {
                pose,
                acceleration,
                velocity,
            } => write!(
                out,
                "movel(p{}, a={acceleration}, v={velocity})",
                list(&pose.0)
            ),
            Command::MoveLTool {
                offset,
                acceleration,
                velocity,
            } => write!(
                out,
                "movel(pose_trans(get_actual_tcp_pose(), p{}), a={acceleration}, v={velocity})",
                list(&offset.0)
            ),
            Command::StopL { deceleration } => write!(out, "stopl({deceleration})"),
            Command::StopJ { deceleration } => write!(out, "stopj({deceleration})"),
            Command::SetTcp { offset } => write!(out, "set_tcp(p{})", list(&offset.0)),
            Command::WriteOutputIntRegister { register, value } => {
                write!(
                    out,
                    "write_output_integer_register({}, {value})",
                    register.0
                )
            }
        }
    }
}

fn list(values: &[Finite]) -> String {
    let parts: Vec<String> = values.iter().map(Finite::to_string).collect();
    format!("[{}]", parts.join(", "))
}

/// A program name: a lowercase identifier.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ProgramName(String);

impl ProgramName {
    /// The name if it is `[a-z][a-z0-9_]*`, at most 31 characters.
    pub fn new(name: &str) -> Result<Self, ScriptValueError> {
        let mut chars = name.chars();
        let ok = name.len() <= 31
            && chars.next().is_some_and(|c| c.is_ascii_lowercase())
            && chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
        if ok {
            Ok(ProgramName(name.to_string()))
        } else {
            Err(ScriptValueError::Name(name.to_string()))
        }
    }

    /// The name.
    pub fn as_str(&self) -> &str {
        &self.0
    }
}

/// A program: `def name():`, one command per line, `end`.
#[derive(Clone, Debug, PartialEq)]
pub struct Program {
    /// Its name.
    pub name: ProgramName,
    /// Its body, in order.
    pub commands: Vec<Command>,
}

impl Program {
    /// The program's text, ending in a newline.
    pub fn to_script(&self) -> String {
        let mut out = format!("def {}():\n", self.name.0);
        for command in &self.commands {
            out.push_str("  ");
            // Writing into a String cannot fail.
            let _ = command.render(&mut out);
            out.push('\n');
        }
        out.push_str("end\n");
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_move_program_reads_as_urscript() {
        let program = Program {
            name: ProgramName::new("gg_move_3").unwrap(),
            commands: vec![
                Command::SetTcp {
                    offset: ScriptPose::new([0.0, 0.0, 0.15, 0.0, 0.0, 0.0]).unwrap(),
                },
                Command::move_l(
                    ScriptPose::new([0.5, -0.2, 0.3, 0.0, 3.1, 0.0]).unwrap(),
                    1.2,
                    0.25,
                )
                .unwrap(),
                Command::WriteOutputIntRegister {
                    register: OutputIntRegister::new(24).unwrap(),
                    value: 3,
                },
            ],
        };
        assert_eq!(
            program.to_script(),
            "def gg_move_3():\n  set_tcp(p[0, 0, 0.15, 0, 0, 0])\n  movel(p[0.5, -0.2, 0.3, 0, 3.1, 0], a=1.2, v=0.25)\n  write_output_integer_register(24, 3)\nend\n"
        );
    }

    #[test]
    fn non_finite_values_and_foreign_names_are_refused() {
        assert!(ScriptPose::new([f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0]).is_err());
        assert!(Command::stop_l(f64::INFINITY).is_err());
        assert!(Command::stop_l(0.0).is_err());
        assert!(ProgramName::new("x():\n  popup(1)\nend\ndef y").is_err());
        assert!(OutputIntRegister::new(23).is_err());
        assert!(OutputIntRegister::new(48).is_err());
    }
}
