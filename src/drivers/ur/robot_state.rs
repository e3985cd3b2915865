//! Robot-state packages streamed on the script ports (30001 primary, 30002 secondary), CB3
//! 3.x layout: `i32 length` (including the 5-byte header), `u8 type`; type 16 is robot
//! state (a sequence of sub-packages, each `i32 length, u8 type`), type 20 a robot message.
//! Pure: no sockets.

use thiserror::Error;

/// Bytes of a package or sub-package header (`i32 length`, `u8 type`).
pub const HEADER_SIZE: usize = 5;
/// The largest package accepted; real packages are a few kilobytes.
pub const MAX_PACKAGE_SIZE: usize = 1 << 16;
/// Package type: robot state.
pub const ROBOT_STATE: u8 = 16;
/// Package type: robot message.
pub const ROBOT_MESSAGE: u8 = 20;
const SUB_ROBOT_MODE: u8 = 0;
const SUB_JOINT: u8 = 1;
const SUB_CARTESIAN: u8 = 4;
const ROBOT_MODE_SIZE: usize = 47;
const JOINT_SIZE: usize = 41;
const JOINT_DATA_SIZE: usize = HEADER_SIZE + 6 * JOINT_SIZE;
const CARTESIAN_SIZE: usize = HEADER_SIZE + 12 * 8;
const MESSAGE_TEXT: u8 = 0;
const MESSAGE_VERSION: u8 = 3;
const MESSAGE_RUNTIME_EXCEPTION: u8 = 10;

/// Why bytes are not a valid robot-state package.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum RobotStateError {
    /// A length field outside `5..=MAX_PACKAGE_SIZE`.
    #[error("package length {0} outside 5..=65536")]
    BadLength(i64),
    /// A sub-package runs past the end of its package.
    #[error("sub-package type {kind} of length {len} overruns its package")]
    Overrun {
        /// Sub-package type.
        kind: u8,
        /// Its declared length.
        len: i64,
    },
    /// A known sub-package with a length other than its layout's.
    #[error("sub-package type {kind} has length {len}, expected {expected}")]
    WrongSubLength {
        /// Sub-package type.
        kind: u8,
        /// Its declared length.
        len: usize,
        /// The layout's length.
        expected: usize,
    },
    /// A message package too short for its fields.
    #[error("robot message truncated")]
    TruncatedMessage,
    /// A boolean byte other than 0 or 1.
    #[error("boolean byte {0} is neither 0 nor 1")]
    BadBool(u8),
}

/// Sub-package 0: robot mode data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotModeData {
    /// Controller time, µs since boot.
    pub timestamp_us: u64,
    /// A real robot (not the simulator) is connected.
    pub real_robot_connected: bool,
    /// The real robot is enabled.
    pub real_robot_enabled: bool,
    /// Arm power is on.
    pub power_on: bool,
    /// Emergency stop is active.
    pub emergency_stopped: bool,
    /// Protective stop is active.
    pub protective_stopped: bool,
    /// A program runs.
    pub program_running: bool,
    /// The program is paused.
    pub program_paused: bool,
    /// Robot mode (same numbers as RTDE `robot_mode`).
    pub robot_mode: u8,
    /// Control mode (0 position, 1 teach, 2 force, 3 torque).
    pub control_mode: u8,
    /// Target speed fraction 0..1.
    pub target_speed_fraction: f64,
    /// Speed scaling 0..1.
    pub speed_scaling: f64,
    /// Target speed fraction limit 0..1.
    pub target_speed_fraction_limit: f64,
}

/// One joint of sub-package 1.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct JointState {
    /// Actual position, rad.
    pub q_actual: f64,
    /// Target position, rad.
    pub q_target: f64,
    /// Actual velocity, rad/s.
    pub qd_actual: f64,
    /// Actual current, A.
    pub current_a: f32,
    /// Voltage, V.
    pub voltage_v: f32,
    /// Motor temperature, °C.
    pub motor_temperature_c: f32,
    /// Micro-controller temperature (deprecated), °C.
    pub micro_temperature_c: f32,
    /// Joint mode.
    pub joint_mode: u8,
}

/// Sub-package 4: the TCP pose and the TCP offset, both `[x, y, z, rx, ry, rz]` (m, rad).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct CartesianInfo {
    /// TCP pose in the base frame.
    pub tcp_pose: [f64; 6],
    /// TCP offset in the flange frame.
    pub tcp_offset: [f64; 6],
}

/// A type-16 robot-state package: the sub-packages we decode, and the types of those we skip.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct RobotState {
    /// Robot mode data, if present.
    pub mode: Option<RobotModeData>,
    /// Joint data, if present.
    pub joints: Option<[JointState; 6]>,
    /// Cartesian info, if present.
    pub cartesian: Option<CartesianInfo>,
    /// Types of sub-packages present but not decoded.
    pub skipped: Vec<u8>,
}

/// A type-20 robot message.
#[derive(Clone, Debug, PartialEq)]
pub enum RobotMessage {
    /// Version message (sent first on connect).
    Version {
        /// Project name.
        project: String,
        /// Major version.
        major: u8,
        /// Minor version.
        minor: u8,
        /// Bug-fix version.
        bugfix: i32,
        /// Build number.
        build: i32,
        /// Build date.
        build_date: String,
    },
    /// A text message.
    Text(String),
    /// A script runtime exception (also compile errors), with its position.
    RuntimeException {
        /// Script line.
        line: i32,
        /// Script column.
        column: i32,
        /// The message.
        text: String,
    },
    /// A message type we do not decode.
    Other {
        /// The robot message type.
        kind: u8,
    },
}

/// A package on the script ports.
#[derive(Clone, Debug, PartialEq)]
pub enum PrimaryPackage {
    /// Type 16.
    State(Box<RobotState>),
    /// Type 20.
    Message {
        /// Controller time, µs.
        timestamp_us: u64,
        /// Message source.
        source: i8,
        /// The message.
        message: RobotMessage,
    },
    /// Any other package type (skipped).
    Other {
        /// Package type.
        kind: u8,
    },
}

struct Cursor<'a>(&'a [u8]);

impl<'a> Cursor<'a> {
    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let (head, rest) = self.0.split_at_checked(n)?;
        self.0 = rest;
        Some(head)
    }
    fn u8(&mut self) -> Option<u8> {
        Some(self.take(1)?[0])
    }
    fn i32(&mut self) -> Option<i32> {
        Some(i32::from_be_bytes(self.take(4)?.try_into().ok()?))
    }
    fn u64(&mut self) -> Option<u64> {
        Some(u64::from_be_bytes(self.take(8)?.try_into().ok()?))
    }
    fn f64(&mut self) -> Option<f64> {
        Some(f64::from_be_bytes(self.take(8)?.try_into().ok()?))
    }
    fn f32(&mut self) -> Option<f32> {
        Some(f32::from_be_bytes(self.take(4)?.try_into().ok()?))
    }
    fn rest_text(&mut self) -> String {
        String::from_utf8_lossy(std::mem::take(&mut self.0)).into_owned()
    }
}

fn boolean(byte: u8) -> Result<bool, RobotStateError> {
    match byte {
        0 => Ok(false),
        1 => Ok(true),
        other => Err(RobotStateError::BadBool(other)),
    }
}

fn decode_mode(body: &[u8]) -> Result<RobotModeData, RobotStateError> {
    let mut c = Cursor(body);
    let short = RobotStateError::WrongSubLength {
        kind: SUB_ROBOT_MODE,
        len: body.len() + HEADER_SIZE,
        expected: ROBOT_MODE_SIZE,
    };
    let timestamp_us = c.u64().ok_or(short.clone())?;
    let flags = c.take(7).ok_or(short.clone())?;
    let b = |i: usize| boolean(flags[i]);
    Ok(RobotModeData {
        timestamp_us,
        real_robot_connected: b(0)?,
        real_robot_enabled: b(1)?,
        power_on: b(2)?,
        emergency_stopped: b(3)?,
        protective_stopped: b(4)?,
        program_running: b(5)?,
        program_paused: b(6)?,
        robot_mode: c.u8().ok_or(short.clone())?,
        control_mode: c.u8().ok_or(short.clone())?,
        target_speed_fraction: c.f64().ok_or(short.clone())?,
        speed_scaling: c.f64().ok_or(short.clone())?,
        target_speed_fraction_limit: c.f64().ok_or(short)?,
    })
}

fn decode_joints(body: &[u8]) -> Option<[JointState; 6]> {
    let mut c = Cursor(body);
    let mut joints = [JointState::default(); 6];
    for joint in &mut joints {
        *joint = JointState {
            q_actual: c.f64()?,
            q_target: c.f64()?,
            qd_actual: c.f64()?,
            current_a: c.f32()?,
            voltage_v: c.f32()?,
            motor_temperature_c: c.f32()?,
            micro_temperature_c: c.f32()?,
            joint_mode: c.u8()?,
        };
    }
    Some(joints)
}

fn decode_cartesian(body: &[u8]) -> Option<CartesianInfo> {
    let mut c = Cursor(body);
    let mut six = || -> Option<[f64; 6]> {
        let mut v = [0.0; 6];
        for x in &mut v {
            *x = c.f64()?;
        }
        Some(v)
    };
    Some(CartesianInfo {
        tcp_pose: six()?,
        tcp_offset: six()?,
    })
}

fn check_sub_length(kind: u8, len: usize, expected: usize) -> Result<(), RobotStateError> {
    if len == expected || (kind == SUB_ROBOT_MODE && len == expected - 1) {
        Ok(())
    } else {
        Err(RobotStateError::WrongSubLength {
            kind,
            len,
            expected,
        })
    }
}

fn decode_state(mut body: &[u8]) -> Result<RobotState, RobotStateError> {
    let mut state = RobotState::default();
    while !body.is_empty() {
        let overrun = |len: i64| RobotStateError::Overrun {
            kind: body.get(4).copied().unwrap_or(0),
            len,
        };
        let header = body.get(..HEADER_SIZE).ok_or(overrun(body.len() as i64))?;
        let len = i32::from_be_bytes([header[0], header[1], header[2], header[3]]);
        let kind = header[4];
        let len_usize = usize::try_from(len)
            .ok()
            .filter(|l| *l >= HEADER_SIZE && *l <= body.len())
            .ok_or(overrun(i64::from(len)))?;
        let sub = &body[HEADER_SIZE..len_usize];
        match kind {
            SUB_ROBOT_MODE => {
                check_sub_length(kind, len_usize, ROBOT_MODE_SIZE)?;
                state.mode = Some(decode_mode(sub)?);
            }
            SUB_JOINT => {
                check_sub_length(kind, len_usize, JOINT_DATA_SIZE)?;
                state.joints = decode_joints(sub);
            }
            SUB_CARTESIAN => {
                check_sub_length(kind, len_usize, CARTESIAN_SIZE)?;
                state.cartesian = decode_cartesian(sub);
            }
            other => state.skipped.push(other),
        }
        body = &body[len_usize..];
    }
    Ok(state)
}

fn decode_message(body: &[u8]) -> Result<PrimaryPackage, RobotStateError> {
    let mut c = Cursor(body);
    let t = RobotStateError::TruncatedMessage;
    let timestamp_us = c.u64().ok_or(t.clone())?;
    let source = i8::from_be_bytes([c.u8().ok_or(t.clone())?]);
    let kind = c.u8().ok_or(t.clone())?;
    let message = match kind {
        MESSAGE_TEXT => RobotMessage::Text(c.rest_text()),
        MESSAGE_VERSION => {
            let name_len = usize::from(c.u8().ok_or(t.clone())?);
            let project = String::from_utf8_lossy(c.take(name_len).ok_or(t.clone())?).into_owned();
            RobotMessage::Version {
                project,
                major: c.u8().ok_or(t.clone())?,
                minor: c.u8().ok_or(t.clone())?,
                bugfix: c.i32().ok_or(t.clone())?,
                build: c.i32().ok_or(t)?,
                build_date: c.rest_text(),
            }
        }
        MESSAGE_RUNTIME_EXCEPTION => RobotMessage::RuntimeException {
            line: c.i32().ok_or(t.clone())?,
            column: c.i32().ok_or(t)?,
            text: c.rest_text(),
        },
        other => RobotMessage::Other { kind: other },
    };
    Ok(PrimaryPackage::Message {
        timestamp_us,
        source,
        message,
    })
}

/// Decodes one package from its type and body (the bytes after the 5-byte header).
pub fn decode(kind: u8, body: &[u8]) -> Result<PrimaryPackage, RobotStateError> {
    match kind {
        ROBOT_STATE => decode_state(body).map(|s| PrimaryPackage::State(Box::new(s))),
        ROBOT_MESSAGE => decode_message(body),
        other => Ok(PrimaryPackage::Other { kind: other }),
    }
}

fn sub_package(kind: u8, body: &[u8], out: &mut Vec<u8>) {
    let len = (body.len() + HEADER_SIZE) as i32;
    out.extend_from_slice(&len.to_be_bytes());
    out.push(kind);
    out.extend_from_slice(body);
}

fn package(kind: u8, body: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(body.len() + HEADER_SIZE);
    sub_package(kind, body, &mut out);
    out
}

/// Encodes a robot-state package with the sub-packages present in `state`.
pub fn encode_state(state: &RobotState) -> Vec<u8> {
    let mut body = Vec::new();
    if let Some(m) = &state.mode {
        let mut b = m.timestamp_us.to_be_bytes().to_vec();
        b.extend(
            [
                m.real_robot_connected,
                m.real_robot_enabled,
                m.power_on,
                m.emergency_stopped,
                m.protective_stopped,
                m.program_running,
                m.program_paused,
            ]
            .map(u8::from),
        );
        b.extend([m.robot_mode, m.control_mode]);
        for v in [
            m.target_speed_fraction,
            m.speed_scaling,
            m.target_speed_fraction_limit,
        ] {
            b.extend(v.to_be_bytes());
        }
        b.push(0);
        sub_package(SUB_ROBOT_MODE, &b, &mut body);
    }
    if let Some(joints) = &state.joints {
        let mut b = Vec::with_capacity(6 * JOINT_SIZE);
        for j in joints {
            for v in [j.q_actual, j.q_target, j.qd_actual] {
                b.extend(v.to_be_bytes());
            }
            for v in [
                j.current_a,
                j.voltage_v,
                j.motor_temperature_c,
                j.micro_temperature_c,
            ] {
                b.extend(v.to_be_bytes());
            }
            b.push(j.joint_mode);
        }
        sub_package(SUB_JOINT, &b, &mut body);
    }
    if let Some(c) = &state.cartesian {
        let b: Vec<u8> = c
            .tcp_pose
            .iter()
            .chain(&c.tcp_offset)
            .flat_map(|v| v.to_be_bytes())
            .collect();
        sub_package(SUB_CARTESIAN, &b, &mut body);
    }
    package(ROBOT_STATE, &body)
}

/// Encodes a robot message package.
pub fn encode_message(timestamp_us: u64, source: i8, message: &RobotMessage) -> Vec<u8> {
    let mut b = timestamp_us.to_be_bytes().to_vec();
    b.extend(source.to_be_bytes());
    match message {
        RobotMessage::Text(text) => {
            b.push(MESSAGE_TEXT);
            b.extend_from_slice(text.as_bytes());
        }
        RobotMessage::Version {
            project,
            major,
            minor,
            bugfix,
            build,
            build_date,
        } => {
            b.push(MESSAGE_VERSION);
            let name = &project.as_bytes()[..project.len().min(255)];
            b.push(name.len() as u8);
            b.extend_from_slice(name);
            b.extend([*major, *minor]);
            b.extend(bugfix.to_be_bytes());
            b.extend(build.to_be_bytes());
            b.extend_from_slice(build_date.as_bytes());
        }
        RobotMessage::RuntimeException { line, column, text } => {
            b.push(MESSAGE_RUNTIME_EXCEPTION);
            b.extend(line.to_be_bytes());
            b.extend(column.to_be_bytes());
            b.extend_from_slice(text.as_bytes());
        }
        RobotMessage::Other { kind } => b.push(*kind),
    }
    package(ROBOT_MESSAGE, &b)
}

/// Accumulates stream bytes and cuts them into packages. A bad length field cannot be
/// resynchronised: it poisons the framer and the connection must be dropped.
#[derive(Debug, Default)]
pub struct PrimaryFramer {
    buffer: Vec<u8>,
    poisoned: Option<i64>,
}

impl PrimaryFramer {
    /// An empty framer.
    pub fn new() -> Self {
        PrimaryFramer::default()
    }

    /// Appends received bytes.
    pub fn push(&mut self, bytes: &[u8]) {
        self.buffer.extend_from_slice(bytes);
    }

    /// The next decoded package, `Ok(None)` when more bytes are needed.
    pub fn next_package(&mut self) -> Result<Option<PrimaryPackage>, RobotStateError> {
        if let Some(len) = self.poisoned {
            return Err(RobotStateError::BadLength(len));
        }
        if self.buffer.len() < HEADER_SIZE {
            return Ok(None);
        }
        let len = i32::from_be_bytes([
            self.buffer[0],
            self.buffer[1],
            self.buffer[2],
            self.buffer[3],
        ]);
        let Some(size) = usize::try_from(len)
            .ok()
            .filter(|s| (HEADER_SIZE..=MAX_PACKAGE_SIZE).contains(s))
        else {
            self.poisoned = Some(i64::from(len));
            return Err(RobotStateError::BadLength(i64::from(len)));
        };
        if self.buffer.len() < size {
            return Ok(None);
        }
        let kind = self.buffer[4];
        let result = decode(kind, &self.buffer[HEADER_SIZE..size]);
        self.buffer.drain(..size);
        result.map(Some)
    }
}
