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
    /// An integer register outside 24–47 (0–23 belong to fieldbuses).
    #[error("integer register {0} is outside 24-47")]
    Register(u8),
    /// A watchdog whose stop is not `stopl` or `stopj`.
    #[error("a watchdog stops the arm with stopl or stopj")]
    WatchdogStop,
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

/// An integer register free for programs (24–47; 0–23 belong to fieldbuses), with the RTDE
/// variable that reads or writes it.
macro_rules! program_register {
    ($(#[$doc:meta])* $name:ident, $prefix:literal, $what:literal) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub struct $name(u8);

        impl $name {
            /// The register if it is in 24–47.
            pub fn new(n: u8) -> Result<Self, ScriptValueError> {
                if (24..=47).contains(&n) {
                    Ok($name(n))
                } else {
                    Err(ScriptValueError::Register(n))
                }
            }

            /// Its number.
            pub fn number(self) -> u8 {
                self.0
            }

            #[doc = $what]
            pub fn rtde_name(self) -> String {
                format!(concat!($prefix, "{}"), self.0)
            }
        }
    };
}

program_register!(
    /// An output integer register free for programs (24–47): a program writes it, RTDE shows
    /// it.
    OutputIntRegister,
    "output_int_register_",
    "The RTDE output variable that shows it."
);

program_register!(
    /// An input integer register free for programs (24–47): the driver writes it over RTDE, a
    /// program reads it with `read_input_integer_register`.
    InputIntRegister,
    "input_int_register_",
    "The RTDE input variable that writes it."
);

/// How a program on the controller watches the driver (as UR's own external-control programs
/// do): the program's commands run in a thread while another thread reads the heartbeat the
/// driver writes every cycle; when the beat has not changed for longer than `max_age_s`, the
/// main thread kills the commands' thread, stops the arm with `stop` and writes `-id` to the
/// progress register. The arm stops even when the driver, its PC or the network does not.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Watchdog {
    /// The register the driver's heartbeat counter is written to.
    pub heartbeat: InputIntRegister,
    /// The oldest heartbeat accepted, seconds.
    max_age_s: Finite,
    /// `stopl` or `stopj`, with a deceleration within the safety limits.
    stop: Command,
    /// The register a finished move writes `id` to (`-id` when the watchdog stopped it).
    pub progress: OutputIntRegister,
    /// The move's id (positive).
    pub id: i32,
}

impl Watchdog {
    /// A watchdog; `stop` must be `stopl` or `stopj`, `max_age_s` positive.
    pub fn new(
        heartbeat: InputIntRegister,
        max_age_s: f64,
        stop: Command,
        progress: OutputIntRegister,
        id: i32,
    ) -> Result<Self, ScriptValueError> {
        if !matches!(stop, Command::StopL { .. } | Command::StopJ { .. }) {
            return Err(ScriptValueError::WatchdogStop);
        }
        Ok(Watchdog {
            heartbeat,
            max_age_s: Finite::positive("heartbeat age", max_age_s)?,
            stop,
            progress,
            id,
        })
    }

    /// The oldest heartbeat accepted, seconds.
    pub fn max_age_s(&self) -> f64 {
        self.max_age_s.get()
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

/// A program: `def name():`, its commands, `end`; with a [`Watchdog`], the commands run in a
/// thread that the watchdog stops.
#[derive(Clone, Debug, PartialEq)]
pub struct Program {
    /// Its name.
    pub name: ProgramName,
    /// Its body, in order.
    pub commands: Vec<Command>,
    /// The heartbeat watchdog around the commands, if any.
    pub watchdog: Option<Watchdog>,
}

/// Appends `line` indented by `depth` levels.
fn push_line(out: &mut String, depth: usize, line: &str) {
    for _ in 0..depth {
        out.push_str("  ");
    }
    out.push_str(line);
    out.push('\n');
}

fn push_command(out: &mut String, depth: usize, command: &Command) {
    let mut line = String::new();
    // Writing into a String cannot fail.
    let _ = command.render(&mut line);
    push_line(out, depth, &line);
}

impl Program {
    /// A program without a watchdog.
    pub fn plain(name: ProgramName, commands: Vec<Command>) -> Self {
        Program {
            name,
            commands,
            watchdog: None,
        }
    }

    /// The program's text, ending in a newline.
    pub fn to_script(&self) -> String {
        let mut out = format!("def {}():\n", self.name.0);
        match &self.watchdog {
            None => {
                for command in &self.commands {
                    push_command(&mut out, 1, command);
                }
            }
            Some(w) => self.watched(&mut out, w),
        }
        out.push_str("end\n");
        out
    }

    fn watched(&self, out: &mut String, w: &Watchdog) {
        let beat = format!("read_input_integer_register({})", w.heartbeat.0);
        let lines: [(usize, String); 16] = [
            (1, "global gg_state = 0".into()),
            (1, "thread gg_watchdog():".into()),
            (2, format!("gg_beat = {beat}")),
            (2, "gg_age = 0".into()),
            (2, "while gg_state == 0:".into()),
            (3, "sync()".into()),
            (3, format!("gg_now = {beat}")),
            (3, "if gg_now == gg_beat:".into()),
            (4, "gg_age = gg_age + get_steptime()".into()),
            (3, "else:".into()),
            (4, "gg_beat = gg_now".into()),
            (4, "gg_age = 0".into()),
            (3, "end".into()),
            (3, format!("if gg_age > {}:", w.max_age_s)),
            (4, "global gg_state = 2".into()),
            (3, "end".into()),
        ];
        for (depth, line) in &lines {
            push_line(out, *depth, line);
        }
        push_line(out, 2, "end");
        push_line(out, 1, "end");
        push_line(out, 1, "thread gg_motion():");
        for command in &self.commands {
            push_command(out, 2, command);
        }
        push_command(
            out,
            2,
            &Command::WriteOutputIntRegister {
                register: w.progress,
                value: w.id,
            },
        );
        push_line(out, 2, "global gg_state = 1");
        push_line(out, 1, "end");
        push_line(out, 1, "gg_watch = run gg_watchdog()");
        push_line(out, 1, "gg_work = run gg_motion()");
        push_line(out, 1, "while gg_state == 0:");
        push_line(out, 2, "sync()");
        push_line(out, 1, "end");
        push_line(out, 1, "if gg_state == 2:");
        push_line(out, 2, "kill gg_work");
        push_command(out, 2, &w.stop);
        push_command(
            out,
            2,
            &Command::WriteOutputIntRegister {
                register: w.progress,
                value: w.id.saturating_neg(),
            },
        );
        push_line(
            out,
            2,
            &format!(
                "textmsg(\"{}: no heartbeat for {} s, arm stopped\")",
                self.name.0, w.max_age_s
            ),
        );
        push_line(out, 1, "end");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_move_program_reads_as_urscript() {
        let program = Program {
            watchdog: None,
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
    fn a_watched_program_runs_its_commands_in_a_thread_the_heartbeat_stops() {
        let stop = Command::stop_l(2.0).unwrap();
        let w = Watchdog::new(
            InputIntRegister::new(24).unwrap(),
            0.1,
            stop,
            OutputIntRegister::new(25).unwrap(),
            7,
        )
        .unwrap();
        let program = Program {
            name: ProgramName::new("gg_move_7").unwrap(),
            commands: vec![Command::SetTcp {
                offset: ScriptPose::new([0.0; 6]).unwrap(),
            }],
            watchdog: Some(w),
        };
        let text = program.to_script();
        for expected in [
            "  thread gg_watchdog():\n",
            "    gg_beat = read_input_integer_register(24)\n",
            "      if gg_age > 0.1:\n",
            "    set_tcp(p[0, 0, 0, 0, 0, 0])\n    write_output_integer_register(25, 7)\n",
            "    kill gg_work\n    stopl(2)\n    write_output_integer_register(25, -7)\n",
        ] {
            assert!(text.contains(expected), "{expected:?} in\n{text}");
        }
        assert!(Watchdog::new(w.heartbeat, 0.1, program.commands[0], w.progress, 7).is_err());
        assert!(Watchdog::new(w.heartbeat, f64::NAN, stop, w.progress, 7).is_err());
    }

    #[test]
    fn non_finite_values_and_foreign_names_are_refused() {
        assert!(ScriptPose::new([f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0]).is_err());
        assert!(Command::stop_l(f64::INFINITY).is_err());
        assert!(Command::stop_l(0.0).is_err());
        assert!(ProgramName::new("x():\n  popup(1)\nend\ndef y").is_err());
        assert!(OutputIntRegister::new(23).is_err());
        assert!(OutputIntRegister::new(48).is_err());
        assert!(InputIntRegister::new(23).is_err());
    }
}
