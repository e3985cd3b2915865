//! The UR10 as an [`Arm`]: URScript programs on the secondary port start motions, RTDE
//! reports progress and faults, the dashboard recovers protective stops. Poll-driven with time
//! passed in; network reads never block longer than the configured timeout; a lost link is a
//! fault, and the driver reconnects with backoff.
//!
//! Stopping does not depend on this process: every move runs inside a program that watches
//! the heartbeat the driver writes over RTDE at each poll and stops the arm itself when it is
//! older than [`UrArmConfig::watchdog_s`] (see [`Watchdog`]). The driver stops the arm too,
//! by the first path left (a `stopl` program on the script link, else the dashboard's
//! `stop`), whenever a link drops, sends garbage or goes silent during a motion.

use std::net::SocketAddr;
use std::time::Duration;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::engine::kinematics::Joints;
use crate::engine::{
    AngularLimits, Arm, ArmError, ArmFault, ArmModel, ArmStatus, LinearLimits, Motion, Pose,
    ToolRotation,
};

use super::backoff::Backoff;
use super::dashboard::DashboardCommand;
use super::dashboard_client::{DashboardClient, DashboardClientError};
use super::modes::{RobotMode, RuntimeState, SafetyMode};
use super::motion_monitor::{ArmSample, MotionMonitor, MoveEvent, Tolerances};
use super::robot_state::RobotMessage;
use super::rtde_client::{OutputSample, RtdeClient};
use super::rtde_recipe::Recipe;
use super::rtde_value::RtdeValue;
use super::script_client::ScriptClient;
use super::urscript::{
    Command, InputIntRegister, OutputIntRegister, Program, ProgramName, ScriptPose, Watchdog,
};

/// Where the controller is and how to talk to it.
#[derive(Clone, Debug, PartialEq)]
pub struct UrArmConfig {
    /// RTDE (30004).
    pub rtde: SocketAddr,
    /// Secondary script port (30002).
    pub secondary: SocketAddr,
    /// Dashboard (29999).
    pub dashboard: SocketAddr,
    /// RTDE output frequency: 125 (CB3) or 500 (e-Series) Hz.
    pub frequency_hz: f64,
    /// The TCP offset from the flange `[x, y, z, rx, ry, rz]` (m, rad), set before each move.
    pub tcp_offset: [f64; 6],
    /// The output integer register the programs write their move id to (24–47).
    pub progress_register: u8,
    /// The input integer register the driver writes its heartbeat to at every poll (24–47).
    pub heartbeat_register: u8,
    /// The oldest heartbeat a program on the controller accepts before it stops the arm,
    /// seconds.
    pub watchdog_s: f64,
    /// Deceleration of `stop`, m/s².
    pub stop_deceleration_m_s2: f64,
    /// Timeout of every connect and blocking read.
    pub io_timeout: Duration,
    /// Completion and watchdog thresholds.
    pub tolerances: Tolerances,
    /// First reconnect delay and its ceiling.
    pub reconnect: (Duration, Duration),
}

impl UrArmConfig {
    /// The standard ports of a controller at `host`.
    pub fn standard(host: std::net::IpAddr) -> Self {
        UrArmConfig {
            rtde: SocketAddr::new(host, 30004),
            secondary: SocketAddr::new(host, 30002),
            dashboard: SocketAddr::new(host, 29999),
            frequency_hz: 125.0,
            tcp_offset: [0.0; 6],
            progress_register: 24,
            heartbeat_register: 24,
            watchdog_s: 0.1,
            stop_deceleration_m_s2: 2.0,
            io_timeout: Duration::from_millis(500),
            tolerances: Tolerances::default(),
            reconnect: (Duration::from_millis(50), Duration::from_secs(2)),
        }
    }
}

/// The RTDE outputs the driver reads, in recipe order.
const OUTPUTS: [&str; 8] = [
    "actual_q",
    "actual_TCP_pose",
    "actual_TCP_speed",
    "tcp_offset",
    "robot_mode",
    "safety_mode",
    "runtime_state",
    "PROGRESS_REGISTER",
];

/// How often the dashboard connection is kept alive, seconds.
const DASHBOARD_KEEP_ALIVE_S: f64 = 10.0;

/// The connections to the controller, opened and lost together.
struct Link {
    rtde: RtdeClient,
    heartbeat: Recipe,
    script: ScriptClient,
    dashboard: DashboardClient,
    dashboard_kept_s: f64,
}

/// The part of the link that failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Part {
    Rtde,
    Script,
    Dashboard,
}

/// The UR10 driver.
pub struct UrArm {
    config: UrArmConfig,
    register: OutputIntRegister,
    heartbeat: InputIntRegister,
    beat: i32,
    tcp: Isometry3<f64>,
    link: Option<Link>,
    monitor: MotionMonitor,
    backoff: Backoff,
    next_attempt_s: f64,
    pose: Pose,
    q: Joints,
    status: ArmStatus,
    safety: Option<SafetyMode>,
    robot: Option<RobotMode>,
    next_move_id: i32,
    last_error: Option<String>,
}

fn six_to_iso(v: &[f64; 6]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(v[0], v[1], v[2]),
        UnitQuaternion::from_scaled_axis(Vector3::new(v[3], v[4], v[5])),
    )
}

fn iso_to_six(iso: &Isometry3<f64>) -> [f64; 6] {
    let t = iso.translation.vector;
    let r = iso.rotation.scaled_axis();
    [t.x, t.y, t.z, r.x, r.y, r.z]
}

fn connection(e: impl std::fmt::Display) -> ArmError {
    ArmError::Connection(e.to_string())
}

fn invalid(e: impl std::fmt::Display) -> ArmError {
    ArmError::InvalidCommand(if e.to_string().contains("finite") {
        "a value is not finite"
    } else {
        "a value is out of range"
    })
}

impl UrArm {
    /// Connects to the controller (RTDE and the secondary port) and reads the arm's state.
    pub fn connect(config: UrArmConfig, now_s: f64) -> Result<Self, ArmError> {
        let register = OutputIntRegister::new(config.progress_register).map_err(invalid)?;
        let heartbeat = InputIntRegister::new(config.heartbeat_register).map_err(invalid)?;
        let tcp_pose = ScriptPose::new(config.tcp_offset).map_err(invalid)?;
        if !(config.watchdog_s.is_finite() && config.watchdog_s > 0.0) {
            return Err(ArmError::InvalidCommand(
                "the watchdog time must be positive",
            ));
        }
        let mut arm = UrArm {
            monitor: MotionMonitor::new(config.tolerances),
            backoff: Backoff::new(config.reconnect.0, config.reconnect.1),
            tcp: six_to_iso(&tcp_pose.values()),
            register,
            heartbeat,
            beat: 0,
            config,
            link: None,
            next_attempt_s: now_s,
            pose: Pose::from_nalgebra(&Isometry3::identity()),
            q: [0.0; 6],
            status: ArmStatus::Steady,
            safety: None,
            robot: None,
            next_move_id: 1,
            last_error: None,
        };
        arm.link = Some(arm.open_link(now_s)?);
        let sample = arm
            .link
            .as_mut()
            .map(|l| l.rtde.receive())
            .transpose()
            .map_err(connection)?;
        if let Some(sample) = sample {
            arm.read_sample(&sample, now_s);
        }
        Ok(arm)
    }

    fn open_link(&self, now_s: f64) -> Result<Link, ArmError> {
        let timeout = self.config.io_timeout;
        let mut rtde = RtdeClient::connect(self.config.rtde, timeout).map_err(connection)?;
        let names: Vec<String> = OUTPUTS
            .iter()
            .map(|n| {
                if *n == "PROGRESS_REGISTER" {
                    self.register.rtde_name()
                } else {
                    n.to_string()
                }
            })
            .collect();
        rtde.setup_outputs(&names, self.config.frequency_hz)
            .map_err(connection)?;
        let heartbeat = rtde
            .setup_inputs(&[self.heartbeat.rtde_name()])
            .map_err(connection)?;
        rtde.start().map_err(connection)?;
        let script = ScriptClient::connect(self.config.secondary, timeout).map_err(connection)?;
        let dashboard =
            DashboardClient::connect(self.config.dashboard, timeout).map_err(connection)?;
        Ok(Link {
            rtde,
            heartbeat,
            script,
            dashboard,
            dashboard_kept_s: now_s,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &UrArmConfig {
        &self.config
    }

    /// The safety mode at the last poll.
    pub fn safety_mode(&self) -> Option<SafetyMode> {
        self.safety
    }

    /// The robot mode at the last poll (`Running`: powered, brakes released).
    pub fn robot_mode(&self) -> Option<RobotMode> {
        self.robot
    }

    /// Why the last link or program failed, for reports.
    pub fn last_error(&self) -> Option<&str> {
        self.last_error.as_deref()
    }

    /// True while connected.
    pub fn is_connected(&self) -> bool {
        self.link.is_some()
    }

    /// Powers the arm on and releases the brakes through the dashboard.
    pub fn power_up(&mut self) -> Result<(), ArmError> {
        self.with_dashboard(DashboardClient::power_up)
    }

    /// Runs `f` on the link's dashboard connection, or on a new one when there is no link.
    fn with_dashboard<R>(
        &mut self,
        f: impl FnOnce(&mut DashboardClient) -> Result<R, DashboardClientError>,
    ) -> Result<R, ArmError> {
        match &mut self.link {
            Some(link) => f(&mut link.dashboard).map_err(connection),
            None => {
                let mut d = DashboardClient::connect(self.config.dashboard, self.config.io_timeout)
                    .map_err(connection)?;
                f(&mut d).map_err(connection)
            }
        }
    }

    /// Turns one sample into pose, joints and monitor events.
    fn read_sample(&mut self, sample: &OutputSample, now_s: f64) -> Option<MoveEvent> {
        let v = &sample.values;
        let six = |i: usize| v.get(i).and_then(RtdeValue::as_vector6d);
        let int = |i: usize| v.get(i).and_then(RtdeValue::as_i64);
        let (Some(q), Some(tcp), Some(speed), Some(offset)) = (six(0), six(1), six(2), six(3))
        else {
            return None;
        };
        if ![q, tcp, speed, offset]
            .iter()
            .flatten()
            .all(|x| x.is_finite())
        {
            // Garbage from the controller never becomes a pose or a completion.
            self.last_error = Some("non-finite values in an RTDE data package".into());
            return None;
        }
        self.q = q;
        let flange = six_to_iso(&tcp) * six_to_iso(&offset).inverse();
        self.pose = Pose::from_nalgebra(&(flange * self.tcp));
        let safety = int(5)
            .and_then(|c| i32::try_from(c).ok())
            .and_then(SafetyMode::from_code);
        self.safety = safety;
        self.robot = int(4)
            .and_then(|c| i32::try_from(c).ok())
            .and_then(RobotMode::from_code);
        let runtime = int(6)
            .and_then(|c| u32::try_from(c).ok())
            .and_then(RuntimeState::from_code);
        let register = int(7)
            .and_then(|c| i32::try_from(c).ok())
            .unwrap_or(i32::MIN);
        let arm_sample = ArmSample {
            received_s: now_s,
            tcp: self.pose,
            speed_m_s: Vector3::new(speed[0], speed[1], speed[2]).norm(),
            speed_rad_s: Vector3::new(speed[3], speed[4], speed[5]).norm(),
            runtime,
            safety,
            register,
        };
        Some(self.monitor.observe(&arm_sample))
    }

    fn apply(&mut self, event: MoveEvent) {
        match (event, self.status) {
            (MoveEvent::Fault(fault), ArmStatus::Fault(_)) => self.status = ArmStatus::Fault(fault),
            (MoveEvent::Fault(fault), _) => self.status = ArmStatus::Fault(fault),
            (_, ArmStatus::Fault(_)) => {}
            (MoveEvent::Moving(_), _) => self.status = ArmStatus::Moving,
            (MoveEvent::Done, _) => self.status = ArmStatus::Steady,
            (MoveEvent::Idle, ArmStatus::Moving) => self.status = ArmStatus::Steady,
            (MoveEvent::Idle, _) => {}
        }
    }

    /// Drops the link after `part` failed; while the arm moves (or was told to), it is first
    /// stopped by the paths left. The driver faults with a lost connection; the error names
    /// the cause.
    fn lose_link(&mut self, now_s: f64, part: Part, why: String) -> ArmError {
        if self.status == ArmStatus::Moving || self.monitor.is_active() {
            let _ = self.stop_by_paths_left(part);
        }
        self.drop_link(now_s, why)
    }

    /// Drops the link (nothing is stopped); the error names the cause.
    fn drop_link(&mut self, now_s: f64, why: String) -> ArmError {
        self.link = None;
        self.last_error = Some(why.clone());
        self.monitor.clear();
        self.status = ArmStatus::Fault(ArmFault::ConnectionLost);
        self.next_attempt_s = now_s + self.backoff.next_delay().as_secs_f64();
        ArmError::Connection(why)
    }

    fn stop_program(&self) -> Result<Program, ArmError> {
        let stop = Command::stop_l(self.config.stop_deceleration_m_s2).map_err(invalid)?;
        Ok(Program::plain(
            ProgramName::new("gg_stop").map_err(invalid)?,
            vec![stop],
        ))
    }

    /// Stops the arm by the script link unless it is the part that failed, else by the
    /// dashboard (the link's connection, or a new one when that is the part that failed).
    fn stop_by_paths_left(&mut self, failed: Part) -> Result<(), ArmError> {
        let program = self.stop_program()?;
        if failed != Part::Script
            && let Some(link) = &mut self.link
            && link.script.send(&program).is_ok()
        {
            return Ok(());
        }
        if failed != Part::Dashboard
            && let Some(link) = &mut self.link
            && link.dashboard.command(DashboardCommand::Stop).is_ok()
        {
            return Ok(());
        }
        let mut d = DashboardClient::connect(self.config.dashboard, self.config.io_timeout)
            .map_err(connection)?;
        d.command(DashboardCommand::Stop)
            .map(|_| ())
            .map_err(connection)
    }

    fn send(&mut self, now_s: f64, program: &Program) -> Result<(), ArmError> {
        let Some(link) = &mut self.link else {
            return Err(ArmError::Faulted(ArmFault::ConnectionLost));
        };
        if let Err(e) = link.script.send(program) {
            return Err(self.lose_link(now_s, Part::Script, e.to_string()));
        }
        Ok(())
    }

    /// The watchdog a move program `id` runs under.
    fn watchdog(&self, id: i32) -> Result<Watchdog, ArmError> {
        let stop = Command::stop_l(self.config.stop_deceleration_m_s2).map_err(invalid)?;
        Watchdog::new(
            self.heartbeat,
            self.config.watchdog_s,
            stop,
            self.register,
            id,
        )
        .map_err(invalid)
    }

    /// Writes the next heartbeat, keeps the dashboard connection alive and checks it; the
    /// part that failed, if one did.
    fn keep_link(&mut self, now_s: f64) -> Result<(), (Part, String)> {
        let Some(link) = &mut self.link else {
            return Ok(());
        };
        self.beat = self.beat.wrapping_add(1);
        link.rtde
            .send_inputs(&link.heartbeat, &[RtdeValue::Int32(self.beat)])
            .map_err(|e| (Part::Rtde, e.to_string()))?;
        if link.dashboard.is_closed() {
            return Err((Part::Dashboard, "dashboard: connection closed".into()));
        }
        if now_s - link.dashboard_kept_s >= DASHBOARD_KEEP_ALIVE_S {
            link.dashboard_kept_s = now_s;
            link.dashboard
                .keep_alive()
                .map_err(|e| (Part::Dashboard, e.to_string()))?;
        }
        Ok(())
    }

    fn ready(&self) -> Result<(), ArmError> {
        match self.status {
            ArmStatus::Fault(f) => Err(ArmError::Faulted(f)),
            ArmStatus::Moving => Err(ArmError::Busy),
            ArmStatus::Steady if self.link.is_none() => {
                Err(ArmError::Faulted(ArmFault::ConnectionLost))
            }
            ArmStatus::Steady => Ok(()),
        }
    }

    /// A move program under the heartbeat watchdog; it writes its id to the progress
    /// register when done.
    fn program(&mut self, commands: Vec<Command>) -> Result<(i32, Program), ArmError> {
        let id = self.next_move_id;
        self.next_move_id = self.next_move_id.checked_add(1).unwrap_or(1);
        let name = ProgramName::new(&format!("gg_move_{id}")).map_err(invalid)?;
        let program = Program {
            name,
            commands,
            watchdog: Some(self.watchdog(id)?),
        };
        Ok((id, program))
    }

    fn tcp_command(offset: &Isometry3<f64>) -> Result<Command, ArmError> {
        Ok(Command::SetTcp {
            offset: ScriptPose::new(iso_to_six(offset)).map_err(invalid)?,
        })
    }

    /// Reads RTDE samples in order until one shows safety mode normal, so that samples sent
    /// before the recovery cannot fault the arm again; bounded by the I/O timeout.
    fn await_normal(&mut self, now_s: f64, fault: ArmFault) -> Result<(), ArmError> {
        let budget =
            (self.config.frequency_hz * self.config.io_timeout.as_secs_f64() * 2.0) as usize + 8;
        for _ in 0..budget {
            let Some(link) = &mut self.link else {
                return Err(ArmError::Faulted(ArmFault::ConnectionLost));
            };
            let sample = link.rtde.receive().map_err(connection)?;
            self.read_sample(&sample, now_s);
            if self.safety == Some(SafetyMode::Normal) {
                return Ok(());
            }
        }
        Err(ArmError::Faulted(fault))
    }
}

impl Arm for UrArm {
    fn move_linear(
        &mut self,
        now_s: f64,
        target: &Pose,
        limits: &LinearLimits,
    ) -> Result<(), ArmError> {
        if !target.is_finite() {
            return Err(ArmError::InvalidCommand("target is not finite"));
        }
        self.ready()?;
        self.check_reachable(&Motion::Linear {
            from: self.pose,
            to: *target,
        })?;
        let motion = Command::move_l(
            ScriptPose::new(iso_to_six(&target.to_nalgebra())).map_err(invalid)?,
            limits.acceleration_m_s2,
            limits.speed_m_s,
        )
        .map_err(invalid)?;
        let (id, program) = self.program(vec![Self::tcp_command(&self.tcp)?, motion])?;
        self.send(now_s, &program)?;
        self.monitor.start(id, self.pose, *target, now_s);
        self.status = ArmStatus::Moving;
        Ok(())
    }

    fn rotate_tool(
        &mut self,
        now_s: f64,
        rotation: &ToolRotation,
        limits: &AngularLimits,
    ) -> Result<(), ArmError> {
        if !rotation.is_finite() {
            return Err(ArmError::InvalidCommand("rotation is not finite"));
        }
        if rotation.angle_rad.abs() > std::f64::consts::PI {
            return Err(ArmError::InvalidCommand("rotation angle beyond pi"));
        }
        self.ready()?;
        let turn = Motion::Turn {
            from: self.pose,
            rotation: *rotation,
        };
        self.check_reachable(&turn)?;
        let target = turn.end();
        // Set the TCP to the pivot, turn about it in the tool frame, restore the TCP.
        let pivot = self.tcp * Translation3::from(rotation.pivot_m);
        let turn = rotation.axis.into_inner() * rotation.angle_rad;
        let motion = Command::move_l_tool(
            ScriptPose::new([0.0, 0.0, 0.0, turn.x, turn.y, turn.z]).map_err(invalid)?,
            limits.acceleration_rad_s2,
            limits.speed_rad_s,
        )
        .map_err(invalid)?;
        let commands = vec![
            Self::tcp_command(&pivot)?,
            motion,
            Self::tcp_command(&self.tcp)?,
        ];
        let (id, program) = self.program(commands)?;
        self.send(now_s, &program)?;
        self.monitor.start(id, self.pose, target, now_s);
        self.status = ArmStatus::Moving;
        Ok(())
    }

    fn stop(&mut self, now_s: f64) -> Result<(), ArmError> {
        let program = self.stop_program()?;
        if let Some(link) = &mut self.link {
            match link.script.send(&program) {
                Ok(()) => {
                    self.monitor.stopping();
                    return Ok(());
                }
                Err(e) => {
                    // The stop goes by the dashboard instead.
                    let stopped = self.stop_by_paths_left(Part::Script);
                    self.drop_link(now_s, e.to_string());
                    return stopped;
                }
            }
        }
        // Without the script link, ask the dashboard to stop the program.
        let mut d = DashboardClient::connect(self.config.dashboard, self.config.io_timeout)
            .map_err(connection)?;
        d.command(DashboardCommand::Stop)
            .map(|_| ())
            .map_err(connection)
    }

    fn poll(&mut self, now_s: f64) -> Result<ArmStatus, ArmError> {
        if self.link.is_none() {
            if now_s >= self.next_attempt_s {
                match self.open_link(now_s) {
                    Ok(link) => {
                        self.link = Some(link);
                        self.backoff.reset();
                    }
                    Err(e) => {
                        self.last_error = Some(e.to_string());
                        self.next_attempt_s = now_s + self.backoff.next_delay().as_secs_f64();
                    }
                }
            }
            return Ok(self.status);
        }
        if let Err((part, why)) = self.keep_link(now_s) {
            return Err(self.lose_link(now_s, part, why));
        }
        let polled = self
            .link
            .as_mut()
            .map(|l| (l.rtde.poll_latest(), l.script.poll()));
        if let Some((rtde, script)) = polled {
            match (rtde, script) {
                (Err(e), _) => return Err(self.lose_link(now_s, Part::Rtde, e.to_string())),
                (_, Err(e)) => return Err(self.lose_link(now_s, Part::Script, e.to_string())),
                (Ok(sample), Ok(())) => {
                    if let Some(event) = sample.and_then(|s| self.read_sample(&s, now_s)) {
                        self.apply(event);
                    }
                    let messages = self
                        .link
                        .as_mut()
                        .map(|l| l.script.take_messages())
                        .unwrap_or_default();
                    for m in messages {
                        if let RobotMessage::RuntimeException { text, .. } = m {
                            self.last_error = Some(text);
                        }
                    }
                }
            }
        }
        if self.monitor.watchdog(now_s).is_some() {
            // The stream went silent during a motion: stop the arm by every path left.
            let silence = self.monitor.tolerances().silence_s;
            let why = format!("RTDE silent for more than {silence} s during a motion");
            return Err(self.lose_link(now_s, Part::Rtde, why));
        }
        Ok(self.status)
    }

    fn pose(&self) -> Pose {
        self.pose
    }

    fn status(&self) -> ArmStatus {
        self.status
    }

    fn model(&self) -> ArmModel {
        ArmModel::ur10(self.tcp)
    }

    fn joints(&self) -> Joints {
        self.q
    }

    fn clear_fault(&mut self, now_s: f64) -> Result<(), ArmError> {
        let ArmStatus::Fault(fault) = self.status else {
            return Ok(());
        };
        match fault {
            ArmFault::ProtectiveStop => {
                self.with_dashboard(DashboardClient::recover_protective_stop)?;
                self.await_normal(now_s, fault)?;
            }
            ArmFault::EmergencyStop => {
                if self
                    .with_dashboard(DashboardClient::safety_mode)?
                    .is_emergency_stop()
                {
                    return Err(ArmError::Faulted(fault));
                }
                self.with_dashboard(DashboardClient::power_up)?;
                self.await_normal(now_s, fault)?;
            }
            ArmFault::ConnectionLost => {
                self.poll(now_s)?;
                if self.link.is_none() {
                    return Err(ArmError::Faulted(fault));
                }
            }
            _ => {}
        }
        self.monitor.clear();
        self.status = ArmStatus::Steady;
        Ok(())
    }
}
