//! Runs a parsed [`Program`] as a controller does: the main thread and the threads it starts
//! take turns every controller step; each runs until it calls `sync()`, sleeps, or waits for
//! a motion or a stop to end. Every call is checked before anything runs; a runtime error
//! aborts the program with its line.

use std::collections::HashMap;
use std::sync::Arc;

use super::ast::{BinaryOp, Call, Expr, Program, UnaryOp};
use super::lower::{Builtin, Code, Op, lower};
use super::{ScriptError, snippet};
use crate::ursim::pose::{iso_to_vector, pose_to_iso};

/// Threads a program may run at once, the main thread included.
pub const MAX_THREADS: usize = 16;
/// Variables a thread (or the program's globals) may hold.
const MAX_VARIABLES: usize = 256;
/// Statements a thread may execute in one step before it is an infinite loop.
const STEP_BUDGET: usize = 1000;
/// The longest list value.
const MAX_LIST: usize = 64;
/// The longest `textmsg` text, characters.
const MAX_TEXT: usize = 256;

/// A motion a program asks for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MotionRequest {
    /// `movej`: joints, rad; speed rad/s; acceleration rad/s².
    Joint {
        /// Target joints.
        q: [f64; 6],
        /// Speed.
        speed: f64,
        /// Acceleration.
        acceleration: f64,
    },
    /// `movel`: TCP pose in the base frame; speed m/s; acceleration m/s².
    Linear {
        /// Target pose.
        pose: [f64; 6],
        /// Speed.
        speed: f64,
        /// Acceleration.
        acceleration: f64,
    },
}

/// What a program can see and do on the controller.
pub trait Robot {
    /// The controller's step, seconds (`get_steptime()`).
    fn step_s(&self) -> f64;
    /// Controller time, seconds.
    fn time_s(&self) -> f64;
    /// Input integer register `n` (0–47) as the RTDE clients wrote it.
    fn input_int(&self, n: usize) -> i32;
    /// Writes output integer register `n` (0–47).
    fn write_output_int(&mut self, n: usize, value: i32);
    /// The TCP pose in the base frame.
    fn tcp_pose(&self) -> [f64; 6];
    /// Sets the TCP offset from the flange.
    fn set_tcp(&mut self, offset: [f64; 6]);
    /// True while the arm moves (a motion or a deceleration is in progress).
    fn is_moving(&self) -> bool;
    /// The thread whose motion is in progress (`None` also when nobody owns it).
    fn motion_owner(&self) -> Option<u32>;
    /// Starts a motion owned by `thread` (the arm is still); `Err` with the reason when the
    /// controller refuses it.
    fn start_motion(&mut self, thread: u32, motion: MotionRequest) -> Result<(), String>;
    /// Decelerates the motion in progress at `rate`; `thread` owns it from now on.
    fn stop_motion(&mut self, thread: u32, rate: f64);
    /// The motion in progress no longer belongs to a thread (its thread was killed).
    fn orphan_motion(&mut self);
    /// A `textmsg` for the log.
    fn text(&mut self, text: String);
}

/// A value of the program.
#[derive(Clone, Debug, PartialEq)]
enum Value {
    Number(f64),
    Bool(bool),
    Str(String),
    Pose([f64; 6]),
    List(Vec<f64>),
    Thread(u32),
}

impl Value {
    fn kind(&self) -> &'static str {
        match self {
            Value::Number(_) => "a number",
            Value::Bool(_) => "a boolean",
            Value::Str(_) => "a string",
            Value::Pose(_) => "a pose",
            Value::List(_) => "a list",
            Value::Thread(_) => "a thread",
        }
    }

    fn text(&self) -> String {
        match self {
            Value::Number(v) => v.to_string(),
            Value::Bool(b) => if *b { "True" } else { "False" }.to_string(),
            Value::Str(s) => s.clone(),
            Value::Pose(p) => format!("p{p:?}"),
            Value::List(l) => format!("{l:?}"),
            Value::Thread(t) => format!("thread {t}"),
        }
    }
}

/// What a thread waits for.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Wait {
    /// Runs at its next turn.
    Ready,
    /// Called `sync()`: runs again at the next step.
    Sync,
    /// Until controller time reaches this.
    Sleep(f64),
    /// Until its motion ends.
    Motion,
    /// Until the arm is still (after `stopl`/`stopj`).
    Still,
}

#[derive(Clone, Debug)]
struct Thread {
    id: u32,
    code: Code,
    pc: usize,
    locals: HashMap<String, Value>,
    wait: Wait,
    /// The op that started the motion it waits for (run again after a pause).
    motion_op: Option<usize>,
}

/// How a step left the program.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// It goes on.
    Running,
    /// The main thread ended (or `halt`): the program is over.
    Finished,
    /// A runtime error aborted it.
    Failed(ScriptError),
}

/// A running program.
#[derive(Clone, Debug)]
pub struct ScriptRun {
    name: String,
    thread_code: Vec<Code>,
    threads: Vec<Thread>,
    globals: HashMap<String, Value>,
    next_id: u32,
    paused: bool,
}

fn finite_positive(line: usize, what: &str, v: f64) -> Result<f64, ScriptError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(ScriptError::new(
            line,
            1,
            format!("{what} must be finite and positive, got {v}"),
        ))
    }
}

impl ScriptRun {
    /// Checks every call of `program` and prepares its main thread; nothing runs yet.
    pub fn new(program: &Program) -> Result<Self, ScriptError> {
        let names: Vec<String> = program.threads.iter().map(|t| t.name.clone()).collect();
        let thread_code = program
            .threads
            .iter()
            .map(|t| lower(&t.body, &names))
            .collect::<Result<Vec<_>, _>>()?;
        let main = lower(&program.body, &names)?;
        Ok(ScriptRun {
            name: program.name.clone(),
            thread_code,
            threads: vec![Thread {
                id: 0,
                code: main,
                pc: 0,
                locals: HashMap::new(),
                wait: Wait::Ready,
                motion_op: None,
            }],
            globals: HashMap::new(),
            next_id: 1,
            paused: false,
        })
    }

    /// The program's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// True while paused.
    pub fn is_paused(&self) -> bool {
        self.paused
    }

    /// True when the main thread's next statement is `stopl` or `stopj` (a stop program: it
    /// takes over the motion in progress instead of cutting it).
    pub fn starts_with_stop(&self) -> bool {
        matches!(
            self.threads[0].code.first(),
            Some((_, Op::Builtin(Builtin::StopL | Builtin::StopJ, _)))
        )
    }

    /// Pauses every thread; a thread waiting for its motion runs that motion again on resume.
    pub fn pause(&mut self) {
        self.paused = true;
        for t in &mut self.threads {
            if let (Wait::Motion, Some(op)) = (t.wait, t.motion_op.take()) {
                t.pc = op;
                t.wait = Wait::Ready;
            }
        }
    }

    /// Resumes after a pause.
    pub fn resume(&mut self) {
        self.paused = false;
    }

    /// One controller step: every thread in turn, until each blocks.
    pub fn step(&mut self, robot: &mut dyn Robot) -> Outcome {
        if self.paused {
            return Outcome::Running;
        }
        // Threads started during this step take their first turn at the next one.
        let ids: Vec<u32> = self.threads.iter().map(|t| t.id).collect();
        for id in ids {
            let Some(i) = self.threads.iter().position(|t| t.id == id) else {
                continue; // killed by a thread that ran before it
            };
            match self.run_thread(i, robot) {
                Ok(Turn::Blocked) => {}
                Ok(Turn::Ended) if id == 0 => return Outcome::Finished,
                Ok(Turn::Ended) => {
                    self.threads.retain(|t| t.id != id);
                }
                Ok(Turn::Halt) => return Outcome::Finished,
                Err(e) => return Outcome::Failed(e),
            }
        }
        Outcome::Running
    }

    fn index_of(&self, id: u32) -> Option<usize> {
        self.threads.iter().position(|t| t.id == id)
    }

    fn run_thread(&mut self, i: usize, robot: &mut dyn Robot) -> Result<Turn, ScriptError> {
        let t = &mut self.threads[i];
        let id = t.id;
        match t.wait {
            Wait::Sync => t.wait = Wait::Ready,
            Wait::Sleep(until) if robot.time_s() + 1e-9 >= until => t.wait = Wait::Ready,
            Wait::Motion if robot.motion_owner() != Some(id) => {
                t.wait = Wait::Ready;
                t.motion_op = None;
            }
            Wait::Still if !robot.is_moving() => t.wait = Wait::Ready,
            Wait::Ready => {}
            Wait::Sleep(_) | Wait::Motion | Wait::Still => return Ok(Turn::Blocked),
        }
        for _ in 0..STEP_BUDGET {
            // A `kill` may have moved this thread in the list.
            let Some(i) = self.index_of(id) else {
                return Ok(Turn::Blocked);
            };
            let t = &self.threads[i];
            let Some((line, op)) = t.code.get(t.pc).cloned() else {
                return Ok(Turn::Ended);
            };
            let flow = self.exec(i, line, &op, robot)?;
            let Some(i) = self.index_of(id) else {
                return Ok(Turn::Blocked); // it killed itself
            };
            let t = &mut self.threads[i];
            match flow {
                Flow::Next => t.pc += 1,
                Flow::Jump(to) => t.pc = to,
                Flow::Block(wait) => {
                    if wait == Wait::Motion {
                        t.motion_op = Some(t.pc);
                    }
                    t.pc += 1;
                    t.wait = wait;
                    return Ok(Turn::Blocked);
                }
                // The statement runs again at the next step (the arm is not free yet).
                Flow::Retry => return Ok(Turn::Blocked),
                Flow::Halt => return Ok(Turn::Halt),
            }
        }
        let line = self
            .index_of(id)
            .and_then(|i| {
                self.threads[i]
                    .code
                    .get(self.threads[i].pc)
                    .map(|(l, _)| *l)
            })
            .unwrap_or(0);
        Err(ScriptError::new(
            line,
            1,
            format!("{STEP_BUDGET} statements in one step without sync(): an infinite loop"),
        ))
    }

    fn exec(
        &mut self,
        i: usize,
        line: usize,
        op: &Op,
        robot: &mut dyn Robot,
    ) -> Result<Flow, ScriptError> {
        match op {
            Op::Assign {
                global,
                name,
                value,
            } => {
                let v = self.eval(i, line, value, robot)?;
                self.assign(i, line, *global, name, v)?;
                Ok(Flow::Next)
            }
            Op::JumpUnless { cond, to } => match self.eval(i, line, cond, robot)? {
                Value::Bool(true) => Ok(Flow::Next),
                Value::Bool(false) => Ok(Flow::Jump(*to)),
                other => Err(ScriptError::new(
                    line,
                    1,
                    format!("a condition must be a boolean, not {}", other.kind()),
                )),
            },
            Op::Jump(to) => Ok(Flow::Jump(*to)),
            Op::Halt => Ok(Flow::Halt),
            Op::Run { handle, thread } => {
                if self.threads.len() >= MAX_THREADS {
                    return Err(ScriptError::new(
                        line,
                        1,
                        format!("more than {MAX_THREADS} threads"),
                    ));
                }
                let id = self.next_id;
                self.next_id += 1;
                self.threads.push(Thread {
                    id,
                    code: Arc::clone(&self.thread_code[*thread]),
                    pc: 0,
                    locals: HashMap::new(),
                    wait: Wait::Ready,
                    motion_op: None,
                });
                if let Some(h) = handle {
                    self.assign(i, line, false, h, Value::Thread(id))?;
                }
                Ok(Flow::Next)
            }
            Op::Kill(handle) => {
                let Value::Thread(id) = self.lookup(i, line, handle)? else {
                    return Err(ScriptError::new(
                        line,
                        1,
                        format!("{} is not a thread", snippet(handle)),
                    ));
                };
                if robot.motion_owner() == Some(id) {
                    robot.orphan_motion();
                }
                if id != 0 {
                    self.threads.retain(|t| t.id != id);
                }
                Ok(Flow::Next)
            }
            Op::Builtin(b, args) => self.builtin(i, line, *b, args, robot),
        }
    }

    fn builtin(
        &mut self,
        i: usize,
        line: usize,
        b: Builtin,
        args: &[Expr],
        robot: &mut dyn Robot,
    ) -> Result<Flow, ScriptError> {
        let id = self.threads[i].id;
        let mut values = Vec::with_capacity(args.len());
        for a in args {
            values.push(self.eval(i, line, a, robot)?);
        }
        let number = |k: usize, what: &str| -> Result<f64, ScriptError> {
            match &values[k] {
                Value::Number(v) => Ok(*v),
                other => Err(ScriptError::new(
                    line,
                    1,
                    format!("{what} must be a number, not {}", other.kind()),
                )),
            }
        };
        let pose = |k: usize, what: &str| -> Result<[f64; 6], ScriptError> {
            match &values[k] {
                Value::Pose(p) => Ok(*p),
                other => Err(ScriptError::new(
                    line,
                    1,
                    format!("{what} must be a pose p[...], not {}", other.kind()),
                )),
            }
        };
        match b {
            Builtin::MoveJ | Builtin::MoveL => {
                if robot.is_moving() {
                    return Ok(Flow::Retry);
                }
                let acceleration = finite_positive(line, "a", number(1, "a")?)?;
                let speed = finite_positive(line, "v", number(2, "v")?)?;
                let motion = if b == Builtin::MoveJ {
                    let q = match &values[0] {
                        Value::List(l) if l.len() == 6 => std::array::from_fn(|k| l[k]),
                        other => {
                            return Err(ScriptError::new(
                                line,
                                1,
                                format!(
                                    "movej: q must be a list of 6 numbers, not {}",
                                    other.kind()
                                ),
                            ));
                        }
                    };
                    MotionRequest::Joint {
                        q,
                        speed,
                        acceleration,
                    }
                } else {
                    MotionRequest::Linear {
                        pose: pose(0, "movel: pose")?,
                        speed,
                        acceleration,
                    }
                };
                robot
                    .start_motion(id, motion)
                    .map_err(|e| ScriptError::new(line, 1, e))?;
                Ok(Flow::Block(Wait::Motion))
            }
            Builtin::StopL | Builtin::StopJ => {
                let rate = finite_positive(line, "a", number(0, "a")?)?;
                if !robot.is_moving() {
                    return Ok(Flow::Next);
                }
                robot.stop_motion(id, rate);
                Ok(Flow::Block(Wait::Still))
            }
            Builtin::SetTcp => {
                robot.set_tcp(pose(0, "set_tcp: pose")?);
                Ok(Flow::Next)
            }
            Builtin::WriteOutputInt => {
                let n = register(line, number(0, "address")?)?;
                let v = number(1, "value")?;
                if v.fract() != 0.0 || v.abs() > f64::from(i32::MAX) {
                    return Err(ScriptError::new(line, 1, "value must be a 32-bit integer"));
                }
                robot.write_output_int(n, v as i32);
                Ok(Flow::Next)
            }
            Builtin::Sync => Ok(Flow::Block(Wait::Sync)),
            Builtin::Sleep => {
                let t = number(0, "t")?;
                if !(t.is_finite() && t >= 0.0) {
                    return Err(ScriptError::new(
                        line,
                        1,
                        "sleep: t must be finite and not negative",
                    ));
                }
                Ok(Flow::Block(Wait::Sleep(robot.time_s() + t)))
            }
            Builtin::TextMsg => {
                let text = values[0].text() + &values[1].text();
                robot.text(text.chars().take(MAX_TEXT).collect());
                Ok(Flow::Next)
            }
        }
    }

    fn lookup(&self, i: usize, line: usize, name: &str) -> Result<Value, ScriptError> {
        self.threads[i]
            .locals
            .get(name)
            .or_else(|| self.globals.get(name))
            .cloned()
            .ok_or_else(|| {
                ScriptError::new(
                    line,
                    1,
                    format!("variable {} is not defined", snippet(name)),
                )
            })
    }

    fn assign(
        &mut self,
        i: usize,
        line: usize,
        global: bool,
        name: &str,
        value: Value,
    ) -> Result<(), ScriptError> {
        // The main thread's plain variables are the program's; a thread's are its own.
        let map = if global || i == 0 {
            &mut self.globals
        } else {
            &mut self.threads[i].locals
        };
        if map.len() >= MAX_VARIABLES && !map.contains_key(name) {
            return Err(ScriptError::new(
                line,
                1,
                format!("more than {MAX_VARIABLES} variables"),
            ));
        }
        map.insert(name.to_string(), value);
        Ok(())
    }

    fn eval(
        &self,
        i: usize,
        line: usize,
        e: &Expr,
        robot: &dyn Robot,
    ) -> Result<Value, ScriptError> {
        let err = |m: String| ScriptError::new(line, 1, m);
        Ok(match e {
            Expr::Number(v) => Value::Number(*v),
            Expr::Bool(b) => Value::Bool(*b),
            Expr::Str(s) => Value::Str(s.clone()),
            Expr::Name(n) => self.lookup(i, line, n)?,
            Expr::List { pose, items } => {
                if items.len() > MAX_LIST {
                    return Err(err(format!("a list of more than {MAX_LIST} items")));
                }
                let mut out = Vec::with_capacity(items.len());
                for item in items {
                    match self.eval(i, line, item, robot)? {
                        Value::Number(v) => out.push(v),
                        other => {
                            return Err(err(format!(
                                "a list item must be a number, not {}",
                                other.kind()
                            )));
                        }
                    }
                }
                if *pose {
                    if out.len() != 6 {
                        return Err(err(format!("a pose has 6 numbers, not {}", out.len())));
                    }
                    Value::Pose(std::array::from_fn(|k| out[k]))
                } else {
                    Value::List(out)
                }
            }
            Expr::Unary(op, inner) => match (op, self.eval(i, line, inner, robot)?) {
                (UnaryOp::Neg, Value::Number(v)) => Value::Number(-v),
                (UnaryOp::Not, Value::Bool(b)) => Value::Bool(!b),
                (_, other) => return Err(err(format!("cannot apply {op:?} to {}", other.kind()))),
            },
            Expr::Binary(op, a, b) => {
                let (a, b) = (self.eval(i, line, a, robot)?, self.eval(i, line, b, robot)?);
                binary(*op, a, b).map_err(err)?
            }
            Expr::Call(call) => self.function(i, line, call, robot)?,
        })
    }

    fn function(
        &self,
        i: usize,
        line: usize,
        call: &Call,
        robot: &dyn Robot,
    ) -> Result<Value, ScriptError> {
        let mut args = Vec::with_capacity(call.args.len());
        for a in &call.args {
            args.push(self.eval(i, line, &a.value, robot)?);
        }
        let err = |m: &str| ScriptError::new(line, 1, format!("{}: {m}", call.name));
        match call.name.as_str() {
            "read_input_integer_register" => match args.first() {
                Some(Value::Number(n)) => Ok(Value::Number(f64::from(
                    robot.input_int(register(line, *n)?),
                ))),
                _ => Err(err("the address must be a number")),
            },
            "get_steptime" => Ok(Value::Number(robot.step_s())),
            "get_actual_tcp_pose" => Ok(Value::Pose(robot.tcp_pose())),
            "pose_trans" => match (args.first(), args.get(1)) {
                (Some(Value::Pose(a)), Some(Value::Pose(b))) => Ok(Value::Pose(iso_to_vector(
                    &(pose_to_iso(a) * pose_to_iso(b)),
                ))),
                _ => Err(err("both arguments must be poses")),
            },
            // Checked when the program was loaded.
            _ => Err(err("unsupported function")),
        }
    }
}

fn register(line: usize, n: f64) -> Result<usize, ScriptError> {
    if n.fract() == 0.0 && (0.0..48.0).contains(&n) {
        Ok(n as usize)
    } else {
        Err(ScriptError::new(
            line,
            1,
            format!("register {n} is not in 0-47"),
        ))
    }
}

fn binary(op: BinaryOp, a: Value, b: Value) -> Result<Value, String> {
    use BinaryOp::*;
    Ok(match (op, &a, &b) {
        (Add, Value::Number(x), Value::Number(y)) => Value::Number(x + y),
        (Sub, Value::Number(x), Value::Number(y)) => Value::Number(x - y),
        (Mul, Value::Number(x), Value::Number(y)) => Value::Number(x * y),
        (Div, Value::Number(_), Value::Number(y)) if *y == 0.0 => {
            return Err("division by zero".into());
        }
        (Div, Value::Number(x), Value::Number(y)) => Value::Number(x / y),
        (Lt, Value::Number(x), Value::Number(y)) => Value::Bool(x < y),
        (Le, Value::Number(x), Value::Number(y)) => Value::Bool(x <= y),
        (Gt, Value::Number(x), Value::Number(y)) => Value::Bool(x > y),
        (Ge, Value::Number(x), Value::Number(y)) => Value::Bool(x >= y),
        (And, Value::Bool(x), Value::Bool(y)) => Value::Bool(*x && *y),
        (Or, Value::Bool(x), Value::Bool(y)) => Value::Bool(*x || *y),
        (Eq, _, _) if a.kind() == b.kind() => Value::Bool(a == b),
        (Ne, _, _) if a.kind() == b.kind() => Value::Bool(a != b),
        _ => {
            return Err(format!(
                "cannot apply {op:?} to {} and {}",
                a.kind(),
                b.kind()
            ));
        }
    })
    .and_then(|v| match v {
        Value::Number(x) if !x.is_finite() => Err("the result is not finite".to_string()),
        v => Ok(v),
    })
}

/// What a thread's turn ended with.
enum Turn {
    Blocked,
    Ended,
    Halt,
}

/// What one statement did to the thread's flow.
enum Flow {
    Next,
    Jump(usize),
    Block(Wait),
    Retry,
    Halt,
}
