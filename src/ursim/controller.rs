//! The simulated UR controller's state and behaviour, without sockets: robot and safety
//! modes, the program runner on the kinematic UR10 twin, the registers, the dashboard
//! commands, and the injected faults. Time is passed in (`advance_to`); motion is integrated
//! in fixed 2 ms steps, so a run is deterministic.

use std::collections::{HashMap, VecDeque};
use std::f64::consts::FRAC_PI_2;

use nalgebra::Isometry3;

use crate::drivers::ur::dashboard::DashboardCommand;
use crate::drivers::ur::modes::{RobotMode, RuntimeState, SafetyMode};
use crate::drivers::ur::robot_state::RobotMessage;
use crate::drivers::ur::rtde_value::RtdeValue;
use crate::engine::kinematics::{Joints, UR10, UR10_LIMITS};

use super::motion::{Motion, Path, PathPoint};
pub use super::pose::iso_to_vector;
use super::pose::pose_to_iso;
use super::script::runtime::{MotionRequest, Outcome, Robot, ScriptRun};
use super::script::{ScriptError, parse_script};

/// The controller's integration step, seconds (500 Hz).
pub const STEP_S: f64 = 0.002;
/// Deceleration of a dashboard `stop` or `pause`, and of an aborted program, rad/s² or m/s².
const STOP_DECELERATION: f64 = 4.0;
/// Messages the controller keeps for the script ports; older ones are dropped.
pub const MAX_MESSAGES: usize = 256;
/// The longest message text kept, characters.
pub const MAX_MESSAGE_TEXT: usize = 256;
/// The joints of the arm at start-up: upright elbow, tool pointing down.
pub const HOME_Q: Joints = [0.0, -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2, 0.0];

/// The controller software version `ursim` reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ControllerVersion {
    /// Major (3 = CB3: RTDE up to 125 Hz; 5 = e-Series: up to 500 Hz).
    pub major: u32,
    /// Minor.
    pub minor: u32,
    /// Bug fix.
    pub bugfix: u32,
    /// Build.
    pub build: u32,
}

impl ControllerVersion {
    /// CB3 software 3.15.7.
    pub const CB3: ControllerVersion = ControllerVersion {
        major: 3,
        minor: 15,
        bugfix: 7,
        build: 106331,
    };
    /// e-Series software 5.11.
    pub const E_SERIES: ControllerVersion = ControllerVersion {
        major: 5,
        minor: 11,
        bugfix: 0,
        build: 108249,
    };

    /// The highest RTDE output frequency, Hz.
    pub fn max_frequency_hz(&self) -> f64 {
        if self.major >= 5 { 500.0 } else { 125.0 }
    }
}

/// How a simulated controller starts.
#[derive(Clone, Debug, PartialEq)]
pub struct ControllerConfig {
    /// Reported software version.
    pub version: ControllerVersion,
    /// Joints at start-up, rad.
    pub initial_q: Joints,
    /// Whether the arm starts powered with brakes released (robot mode RUNNING).
    pub start_running: bool,
    /// How long after a protective stop it may be unlocked, seconds (5 on the robot).
    pub unlock_delay_s: f64,
}

impl ControllerConfig {
    /// Checks the values: a finite, non-negative unlock delay; finite joints within the
    /// UR10's limits.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.unlock_delay_s.is_finite() && self.unlock_delay_s >= 0.0) {
            return Err(format!(
                "the unlock delay must be a finite number of seconds, not negative: {}",
                self.unlock_delay_s
            ));
        }
        if !self.initial_q.iter().all(|q| q.is_finite()) || !UR10_LIMITS.contains(&self.initial_q) {
            return Err("the initial joints must be finite and within the joint limits".into());
        }
        Ok(())
    }
}

impl Default for ControllerConfig {
    fn default() -> Self {
        ControllerConfig {
            version: ControllerVersion::CB3,
            initial_q: HOME_Q,
            start_running: false,
            unlock_delay_s: 5.0,
        }
    }
}

/// Why the controller refused a program.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ProgramRefused {
    /// The script does not parse.
    #[error("script error: {0}")]
    Script(#[from] ScriptError),
    /// The robot is not in a mode that runs programs.
    #[error("robot is not ready to run programs: robot mode {robot:?}, safety mode {safety:?}")]
    NotReady {
        /// Robot mode.
        robot: RobotMode,
        /// Safety mode.
        safety: SafetyMode,
    },
}

/// A dashboard reply and whether the server closes the connection after it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DashboardAnswer {
    /// The reply line, without the newline.
    pub reply: String,
    /// True after `quit`.
    pub close: bool,
}

/// What the RTDE outputs read, copied from the controller in one go (so that the data
/// packages of every client are built outside the controller's lock).
#[derive(Clone, Debug, PartialEq)]
pub struct OutputState {
    /// Controller time, seconds.
    pub time_s: f64,
    /// Joints, rad.
    pub q: Joints,
    /// Joint speeds, rad/s.
    pub qd: Joints,
    /// TCP pose `[x, y, z, rx, ry, rz]`.
    pub tcp_pose: [f64; 6],
    /// TCP speed.
    pub tcp_speed: [f64; 6],
    /// TCP offset from the flange.
    pub tcp_offset: [f64; 6],
    /// Robot mode.
    pub robot_mode: RobotMode,
    /// Safety mode.
    pub safety_mode: SafetyMode,
    /// Runtime state.
    pub runtime_state: RuntimeState,
    /// Output integer registers.
    pub output_int: [i32; 48],
    /// Output double registers.
    pub output_double: [f64; 48],
    /// The inputs clients wrote.
    pub inputs: HashMap<String, RtdeValue>,
}

/// The simulated controller.
#[derive(Clone, Debug)]
pub struct Controller {
    config: ControllerConfig,
    time_s: f64,
    robot_mode: RobotMode,
    safety_mode: SafetyMode,
    protective_stop_at_s: Option<f64>,
    q: Joints,
    qd: Joints,
    tcp_offset: Isometry3<f64>,
    tcp_speed: [f64; 6],
    run: Option<ScriptRun>,
    motion: Option<Motion>,
    /// The program thread whose motion is in progress.
    motion_owner: Option<u32>,
    program_name: String,
    output_int: [i32; 48],
    output_double: [f64; 48],
    input_int: [i32; 48],
    inputs: HashMap<String, RtdeValue>,
    messages: VecDeque<RobotMessage>,
    /// The sequence number of `messages[0]`.
    first_message: u64,
    protective_stop_at_fraction: Option<f64>,
    input_owners: HashMap<String, u64>,
}

/// A text cut to [`MAX_MESSAGE_TEXT`] characters.
fn bounded(text: &str) -> String {
    text.chars().take(MAX_MESSAGE_TEXT).collect()
}

impl Controller {
    /// A controller at time 0.
    pub fn new(config: ControllerConfig) -> Self {
        let robot_mode = if config.start_running {
            RobotMode::Running
        } else {
            RobotMode::PowerOff
        };
        Controller {
            q: config.initial_q,
            config,
            time_s: 0.0,
            robot_mode,
            safety_mode: SafetyMode::Normal,
            protective_stop_at_s: None,
            qd: [0.0; 6],
            tcp_offset: Isometry3::identity(),
            tcp_speed: [0.0; 6],
            run: None,
            motion: None,
            motion_owner: None,
            program_name: "<unnamed>".into(),
            output_int: [0; 48],
            output_double: [0.0; 48],
            input_int: [0; 48],
            inputs: HashMap::new(),
            messages: VecDeque::new(),
            first_message: 0,
            protective_stop_at_fraction: None,
            input_owners: HashMap::new(),
        }
    }

    /// The configuration.
    pub fn config(&self) -> &ControllerConfig {
        &self.config
    }

    /// Controller time, seconds since start.
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// Robot mode.
    pub fn robot_mode(&self) -> RobotMode {
        self.robot_mode
    }

    /// Safety mode.
    pub fn safety_mode(&self) -> SafetyMode {
        self.safety_mode
    }

    /// Runtime state of the program.
    pub fn runtime_state(&self) -> RuntimeState {
        match &self.run {
            None if self.motion.is_some() => RuntimeState::Stopping,
            None => RuntimeState::Stopped,
            Some(run) if run.is_paused() && self.motion.is_some() => RuntimeState::Pausing,
            Some(run) if run.is_paused() => RuntimeState::Paused,
            Some(_) => RuntimeState::Playing,
        }
    }

    /// Actual joints, rad.
    pub fn q(&self) -> Joints {
        self.q
    }

    /// Actual joint speeds, rad/s.
    pub fn qd(&self) -> Joints {
        self.qd
    }

    /// The TCP offset from the flange.
    pub fn tcp_offset(&self) -> Isometry3<f64> {
        self.tcp_offset
    }

    /// The TCP pose in the base frame.
    pub fn tcp_pose(&self) -> Isometry3<f64> {
        UR10.forward(&self.q) * self.tcp_offset
    }

    /// TCP speed `[vx, vy, vz, wx, wy, wz]`, m/s and rad/s.
    pub fn tcp_speed(&self) -> [f64; 6] {
        self.tcp_speed
    }

    /// Output integer register `n` (0–47).
    pub fn output_int(&self, n: usize) -> Option<i32> {
        self.output_int.get(n).copied()
    }

    /// Output double register `n` (0–47).
    pub fn output_double(&self, n: usize) -> Option<f64> {
        self.output_double.get(n).copied()
    }

    /// The last value a client wrote to input `name`.
    pub fn input(&self, name: &str) -> Option<RtdeValue> {
        self.inputs.get(name).copied()
    }

    /// Records an input written by an RTDE client.
    pub fn set_input(&mut self, name: &str, value: RtdeValue) {
        if let (Some(n), RtdeValue::Int32(v)) = (
            name.strip_prefix("input_int_register_")
                .and_then(|n| n.parse::<usize>().ok()),
            value,
        ) && n < self.input_int.len()
        {
            self.input_int[n] = v;
        }
        self.inputs.insert(name.to_string(), value);
    }

    /// Claims input `name` for RTDE client `client`; false when another client holds it.
    pub fn claim_input(&mut self, name: &str, client: u64) -> bool {
        *self.input_owners.entry(name.to_string()).or_insert(client) == client
    }

    /// Releases every input held by `client` (on disconnect).
    pub fn release_inputs(&mut self, client: u64) {
        self.input_owners.retain(|_, owner| *owner != client);
    }

    /// The last [`MAX_MESSAGES`] messages for the script ports, oldest first.
    pub fn messages(&self) -> &VecDeque<RobotMessage> {
        &self.messages
    }

    /// The sequence number the next message will get.
    pub fn next_message(&self) -> u64 {
        self.first_message + self.messages.len() as u64
    }

    /// The messages from sequence number `seq` on (those still kept), and the number to ask
    /// from next time: each script-port client keeps its own position.
    pub fn messages_since(&self, seq: u64) -> (Vec<RobotMessage>, u64) {
        let skip = seq.saturating_sub(self.first_message) as usize;
        let out = self.messages.iter().skip(skip).cloned().collect();
        (out, self.next_message())
    }

    /// Whether the arm is moving.
    pub fn is_moving(&self) -> bool {
        self.motion.is_some()
    }

    /// The RTDE outputs' values now.
    pub fn outputs(&self) -> OutputState {
        OutputState {
            time_s: self.time_s,
            q: self.q,
            qd: self.qd,
            tcp_pose: iso_to_vector(&self.tcp_pose()),
            tcp_speed: self.tcp_speed,
            tcp_offset: iso_to_vector(&self.tcp_offset),
            robot_mode: self.robot_mode,
            safety_mode: self.safety_mode,
            runtime_state: self.runtime_state(),
            output_int: self.output_int,
            output_double: self.output_double,
            inputs: self.inputs.clone(),
        }
    }

    fn push_message(&mut self, message: RobotMessage) {
        if self.messages.len() == MAX_MESSAGES {
            self.messages.pop_front();
            self.first_message += 1;
        }
        self.messages.push_back(message);
    }

    fn message(&mut self, text: impl AsRef<str>) {
        self.push_message(RobotMessage::Text(bounded(text.as_ref())));
    }

    fn exception(&mut self, line: usize, column: usize, text: &str) {
        self.push_message(RobotMessage::RuntimeException {
            line: i32::try_from(line).unwrap_or(i32::MAX),
            column: i32::try_from(column).unwrap_or(i32::MAX),
            text: bounded(text),
        });
    }

    /// Advances controller time to `now_s` in fixed steps.
    pub fn advance_to(&mut self, now_s: f64) {
        while self.time_s + STEP_S <= now_s + 1e-12 {
            self.step();
        }
    }

    fn step(&mut self) {
        let before_q = self.q;
        let before_tcp = self.tcp_pose();
        self.time_s += STEP_S;
        if self.safety_mode.allows_motion() && self.robot_mode == RobotMode::Running {
            self.run_threads();
            self.advance_motion();
        }
        self.qd = std::array::from_fn(|i| (self.q[i] - before_q[i]) / STEP_S);
        let after = self.tcp_pose();
        let v = (after.translation.vector - before_tcp.translation.vector) / STEP_S;
        let w = (after.rotation * before_tcp.rotation.inverse()).scaled_axis() / STEP_S;
        self.tcp_speed = [v.x, v.y, v.z, w.x, w.y, w.z];
    }

    /// Gives every program thread its turn.
    fn run_threads(&mut self) {
        let Some(mut run) = self.run.take() else {
            return;
        };
        match run.step(self) {
            Outcome::Running => self.run = Some(run),
            Outcome::Finished => self.end_program(),
            Outcome::Failed(e) => {
                self.exception(e.line, e.column, &e.message);
                self.end_program();
            }
        }
    }

    /// The program is over: a motion it left behind decelerates to rest.
    fn end_program(&mut self) {
        self.run = None;
        self.motion_owner = None;
        if let Some(motion) = &mut self.motion {
            motion.stop(STOP_DECELERATION);
        }
    }

    /// One step of the motion in progress.
    fn advance_motion(&mut self) {
        let Some(mut motion) = self.motion.take() else {
            return;
        };
        let point = motion.advance(STEP_S);
        if !self.go_to(point) {
            return;
        }
        if let Some(fraction) = self.protective_stop_at_fraction
            && !motion.is_stopping()
            && self.path_fraction(&motion) >= fraction
        {
            self.protective_stop_at_fraction = None;
            self.protective_stop("injected protective stop during a move");
            return;
        }
        if motion.done() {
            self.motion_owner = None;
        } else {
            self.motion = Some(motion);
        }
    }

    fn path_fraction(&self, motion: &Motion) -> f64 {
        let length = motion.path().length();
        let done = match motion.path() {
            Path::Joint { from, .. } => (0..6)
                .map(|i| (self.q[i] - from[i]).abs())
                .fold(0.0, f64::max),
            Path::Linear { from, .. } => {
                let tcp = self.tcp_pose();
                let travel = (tcp.translation.vector - from.translation.vector).norm();
                if length > 1e-6 && travel > 0.0 {
                    travel
                } else {
                    from.rotation.angle_to(&tcp.rotation)
                }
            }
        };
        if length > 1e-9 { done / length } else { 1.0 }
    }

    /// Moves the arm to a path point; false (and a protective stop) when it cannot follow.
    fn go_to(&mut self, point: PathPoint) -> bool {
        let q = match point {
            PathPoint::Joints(q) => Some(q),
            PathPoint::Tcp(tcp) => UR10
                .inverse(&(tcp * self.tcp_offset.inverse()))
                .ok()
                .and_then(|s| UR10_LIMITS.nearest(&s, &self.q).ok()),
        };
        let Some(q) = q else {
            self.protective_stop("inverse kinematics failed along the path");
            return false;
        };
        let too_fast = (0..6)
            .any(|i| (q[i] - self.q[i]).abs() / STEP_S > UR10_LIMITS.max_speed_rad_s[i] * 1.05);
        if too_fast || !UR10_LIMITS.contains(&q) {
            self.protective_stop("joint speed or position limit along the path");
            return false;
        }
        self.q = q;
        true
    }

    /// Reports a script that could not even be read (as a runtime exception message).
    pub fn report_script_error(&mut self, text: &str) {
        self.exception(0, 0, text);
    }

    /// Runs a script: replaces any running program (a program whose first statement is
    /// `stopl`/`stopj` decelerates the current motion, any other cuts it). Every call of the
    /// program is checked before anything runs.
    pub fn run_script(&mut self, text: &str) -> Result<(), ProgramRefused> {
        let run = parse_script(text)
            .and_then(|program| ScriptRun::new(&program))
            .inspect_err(|e| self.exception(e.line, e.column, &e.message))?;
        if self.robot_mode != RobotMode::Running || !self.safety_mode.allows_motion() {
            let refused = ProgramRefused::NotReady {
                robot: self.robot_mode,
                safety: self.safety_mode,
            };
            self.message(refused.to_string());
            return Err(refused);
        }
        if !run.starts_with_stop() {
            self.motion = None;
        }
        self.motion_owner = None;
        self.program_name = run.name().to_string();
        self.run = Some(run);
        Ok(())
    }

    /// Latches a protective stop: the arm halts, the program is aborted.
    pub fn protective_stop(&mut self, reason: &str) {
        self.safety_mode = SafetyMode::ProtectiveStop;
        self.protective_stop_at_s = Some(self.time_s);
        self.run = None;
        self.motion = None;
        self.motion_owner = None;
        self.message(format!("protective stop: {reason}"));
    }

    /// Arms a protective stop that fires when the next move is `fraction` (0..1) done.
    pub fn protective_stop_during_next_move(&mut self, fraction: f64) {
        self.protective_stop_at_fraction = Some(fraction.clamp(0.0, 1.0));
    }

    /// Presses the emergency stop: everything halts, arm power is cut.
    pub fn emergency_stop(&mut self) {
        self.safety_mode = SafetyMode::RobotEmergencyStop;
        self.robot_mode = RobotMode::PowerOff;
        self.run = None;
        self.motion = None;
        self.motion_owner = None;
        self.message("emergency stop");
    }

    /// Releases the emergency stop button (the arm stays powered off).
    pub fn release_emergency_stop(&mut self) {
        if self.safety_mode.is_emergency_stop() {
            self.safety_mode = SafetyMode::Normal;
        }
    }

    /// Stops any program and decelerates the arm to rest (dashboard `stop`).
    fn stop_program(&mut self) {
        self.end_program();
    }
}

impl Robot for Controller {
    fn step_s(&self) -> f64 {
        STEP_S
    }

    fn time_s(&self) -> f64 {
        self.time_s
    }

    fn input_int(&self, n: usize) -> i32 {
        self.input_int.get(n).copied().unwrap_or(0)
    }

    fn write_output_int(&mut self, n: usize, value: i32) {
        if let Some(r) = self.output_int.get_mut(n) {
            *r = value;
        }
    }

    fn tcp_pose(&self) -> [f64; 6] {
        iso_to_vector(&Controller::tcp_pose(self))
    }

    fn set_tcp(&mut self, offset: [f64; 6]) {
        self.tcp_offset = pose_to_iso(&offset);
    }

    fn is_moving(&self) -> bool {
        self.motion.is_some()
    }

    fn motion_owner(&self) -> Option<u32> {
        self.motion.and(self.motion_owner)
    }

    fn start_motion(&mut self, thread: u32, motion: MotionRequest) -> Result<(), String> {
        let motion = match motion {
            MotionRequest::Joint {
                q,
                speed,
                acceleration,
            } => {
                if !UR10_LIMITS.contains(&q) {
                    return Err("movej: target outside the joint limits".into());
                }
                let path = Path::Joint {
                    from: self.q,
                    to: q,
                };
                Motion::new(path, speed, acceleration)
            }
            MotionRequest::Linear {
                pose,
                speed,
                acceleration,
            } => {
                let target = pose_to_iso(&pose);
                let flange = target * self.tcp_offset.inverse();
                let reachable = UR10
                    .inverse(&flange)
                    .ok()
                    .and_then(|s| UR10_LIMITS.nearest(&s, &self.q).ok());
                if reachable.is_none() {
                    return Err("movel: inverse kinematics failed, target out of reach".into());
                }
                let path = Path::Linear {
                    from: Controller::tcp_pose(self),
                    to: target,
                };
                Motion::new(path, speed, acceleration)
            }
        };
        self.motion = Some(motion);
        self.motion_owner = Some(thread);
        Ok(())
    }

    fn stop_motion(&mut self, thread: u32, rate: f64) {
        if let Some(motion) = &mut self.motion {
            motion.stop(rate);
            self.motion_owner = Some(thread);
        }
    }

    fn orphan_motion(&mut self) {
        self.motion_owner = None;
    }

    fn text(&mut self, text: String) {
        self.message(text);
    }
}

impl Controller {
    fn refuse(command: DashboardCommand) -> String {
        format!("Failed to execute: {}", command.text())
    }

    /// Answers one dashboard line.
    pub fn dashboard(&mut self, line: &str) -> DashboardAnswer {
        let Some(command) = DashboardCommand::parse(line) else {
            let trimmed = line.trim();
            let reply = match trimmed {
                "safetystatus" => format!("Safetystatus: {}", self.safety_mode.name()),
                "get serial number" => "20XX300000".to_string(),
                "is in remote control" => "true".to_string(),
                _ => format!("could not understand: {}", super::script::snippet(trimmed)),
            };
            return DashboardAnswer {
                reply,
                close: false,
            };
        };
        let success = || command.success_reply().unwrap_or_default().to_string();
        let reply = match command {
            DashboardCommand::PowerOn => {
                if self.safety_mode.is_emergency_stop() {
                    Self::refuse(command)
                } else {
                    if self.robot_mode == RobotMode::PowerOff {
                        self.robot_mode = RobotMode::Idle;
                    }
                    success()
                }
            }
            DashboardCommand::PowerOff => {
                self.robot_mode = RobotMode::PowerOff;
                self.run = None;
                self.motion = None;
                self.motion_owner = None;
                success()
            }
            DashboardCommand::BrakeRelease => {
                if self.robot_mode == RobotMode::Idle {
                    self.robot_mode = RobotMode::Running;
                }
                if self.robot_mode == RobotMode::Running {
                    success()
                } else {
                    Self::refuse(command)
                }
            }
            DashboardCommand::Play => match &mut self.run {
                // A paused move restarts from where the arm came to rest.
                Some(run) if run.is_paused() && self.safety_mode.allows_motion() => {
                    run.resume();
                    success()
                }
                _ => Self::refuse(command),
            },
            DashboardCommand::Stop => {
                // The arm decelerates to rest without a program (runtime state STOPPING).
                self.stop_program();
                success()
            }
            DashboardCommand::Pause => match &mut self.run {
                Some(run) => {
                    run.pause();
                    self.motion_owner = None;
                    if let Some(motion) = &mut self.motion {
                        motion.stop(STOP_DECELERATION);
                    }
                    success()
                }
                None => Self::refuse(command),
            },
            DashboardCommand::UnlockProtectiveStop => {
                match self.protective_stop_at_s {
                    Some(at) if self.time_s - at < self.config.unlock_delay_s => {
                        "Cannot unlock protective stop until 5s after occurrence. Always inspect cause of protective stop before unlocking".to_string()
                    }
                    _ => {
                        if self.safety_mode == SafetyMode::ProtectiveStop {
                            self.safety_mode = SafetyMode::Normal;
                            self.protective_stop_at_s = None;
                        }
                        success()
                    }
                }
            }
            DashboardCommand::CloseSafetyPopup | DashboardCommand::ClosePopup => success(),
            DashboardCommand::RobotMode => format!("Robotmode: {}", self.robot_mode.name()),
            DashboardCommand::SafetyMode => format!("Safetymode: {}", self.safety_mode.name()),
            DashboardCommand::ProgramState => {
                format!("{} {}", self.runtime_state().name(), self.program_name)
            }
            DashboardCommand::Running => {
                format!("Program running: {}", self.runtime_state() == RuntimeState::Playing)
            }
            DashboardCommand::PolyscopeVersion => {
                let v = self.config.version;
                format!("URSoftware {}.{}.{}.{} (gazegrammar ursim)", v.major, v.minor, v.bugfix, v.build)
            }
            DashboardCommand::GetRobotModel => "UR10".to_string(),
            DashboardCommand::Quit => {
                return DashboardAnswer {
                    reply: success(),
                    close: true,
                };
            }
        };
        DashboardAnswer {
            reply,
            close: false,
        }
    }
}
