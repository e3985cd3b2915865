//! `ursim` on sockets: listeners for RTDE, the dashboard and the script ports, one thread per
//! connection (at most [`UrsimConfig::max_connections`] per port; idle ones are closed), all
//! sharing one [`Controller`] that a clock thread advances to the wall clock every step (and
//! any connection that looks at it too). Binds 127.0.0.1 by default; port 0 picks a free port.

use std::io::{self, ErrorKind, Read, Write};
use std::net::{IpAddr, Ipv4Addr, Shutdown, SocketAddr, TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::thread::{self, JoinHandle};
use std::time::{Duration, Instant};

use crate::drivers::ur::dashboard::{GREETING, MAX_LINE};
use crate::drivers::ur::modes::{RobotMode, RuntimeState, SafetyMode};
use crate::drivers::ur::robot_state::{
    CartesianInfo, JointState, RobotMessage, RobotModeData, RobotState, encode_message,
    encode_state,
};
use crate::drivers::ur::rtde_package::{ClientPackage, Framer, PackageError, ServerPackage};

use super::controller::{Controller, ControllerConfig, STEP_S, iso_to_vector};
use super::rtde_session::{ControllerAccess, RtdeSession};
use super::script::MAX_SCRIPT;

/// Where `ursim` listens.
#[derive(Clone, Debug, PartialEq)]
pub struct UrsimConfig {
    /// The address to bind (127.0.0.1 unless told otherwise).
    pub bind: IpAddr,
    /// RTDE port (30004; 0 = any free port).
    pub rtde_port: u16,
    /// Dashboard port (29999).
    pub dashboard_port: u16,
    /// Primary script port (30001).
    pub primary_port: u16,
    /// Secondary script port (30002).
    pub secondary_port: u16,
    /// Real-time script port (30003).
    pub realtime_port: u16,
    /// The simulated controller.
    pub controller: ControllerConfig,
    /// Connections one port serves at once; more are closed at once.
    pub max_connections: usize,
    /// A dashboard connection without a command, or an RTDE connection that does not stream
    /// and sends nothing, for this long is closed.
    pub idle_timeout: Duration,
    /// A second RTDE port that injected faults never touch, for an observer that watches the
    /// arm the way the controller itself sees it (none by default).
    pub observer_rtde_port: Option<u16>,
}

impl Default for UrsimConfig {
    fn default() -> Self {
        UrsimConfig {
            bind: IpAddr::V4(Ipv4Addr::LOCALHOST),
            rtde_port: 30004,
            dashboard_port: 29999,
            primary_port: 30001,
            secondary_port: 30002,
            realtime_port: 30003,
            controller: ControllerConfig::default(),
            max_connections: 16,
            idle_timeout: Duration::from_secs(60),
            observer_rtde_port: None,
        }
    }
}

impl UrsimConfig {
    /// Every port 0 (free ports chosen by the system) on 127.0.0.1, for tests.
    pub fn ephemeral() -> Self {
        UrsimConfig {
            rtde_port: 0,
            dashboard_port: 0,
            primary_port: 0,
            secondary_port: 0,
            realtime_port: 0,
            ..UrsimConfig::default()
        }
    }
}

/// The addresses `ursim` actually listens on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UrsimAddrs {
    /// RTDE.
    pub rtde: SocketAddr,
    /// Dashboard.
    pub dashboard: SocketAddr,
    /// Primary script port.
    pub primary: SocketAddr,
    /// Secondary script port.
    pub secondary: SocketAddr,
    /// Real-time script port.
    pub realtime: SocketAddr,
    /// The observers' RTDE port, untouched by injected faults.
    pub observer_rtde: Option<SocketAddr>,
}

/// The warning for a bind address that is not loopback: every port is unauthenticated, as on
/// a real UR.
pub fn bind_warning(bind: IpAddr) -> Option<String> {
    (!bind.is_loopback()).then(|| {
        format!(
            "warning: ursim binds {bind}, not loopback: its RTDE, script and dashboard ports are \
             unauthenticated, as on a real UR, so anyone who can reach this address can move the \
             simulated arm"
        )
    })
}

/// A fault to inject.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fault {
    /// Close every open connection (the listeners stay up).
    DropConnections,
    /// Close the script-port connections only (programs keep running, as on a real
    /// controller).
    DropScriptLinks,
    /// Close the dashboard connections only.
    DropDashboard,
    /// Send one malformed data package on every streaming RTDE connection.
    GarbageRtde,
    /// Send no RTDE data packages for a while (connections stay open).
    StallStream(Duration),
    /// Latch a protective stop now.
    ProtectiveStop,
    /// Latch a protective stop when the next move is this fraction (0..1) done.
    ProtectiveStopMidMove(f64),
    /// Press the emergency stop.
    EmergencyStop,
    /// Release the emergency stop.
    ReleaseEmergencyStop,
}

struct Shared {
    controller: Mutex<Controller>,
    clock: Instant,
    stop: AtomicBool,
    /// Bumped to close connections: every port, the script ports, the dashboard.
    drop_generation: [AtomicU64; 3],
    garbage_generation: AtomicU64,
    stall_until: Mutex<Option<Instant>>,
    next_client: AtomicU64,
    max_connections: usize,
    idle_timeout: Duration,
}

impl ControllerAccess for Shared {
    fn with_controller<R>(&self, f: impl FnOnce(&mut Controller) -> R) -> R {
        f(&mut self.controller())
    }
}

impl Shared {
    /// The controller, advanced to now.
    fn controller(&self) -> MutexGuard<'_, Controller> {
        let mut c = self
            .controller
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        c.advance_to(self.clock.elapsed().as_secs_f64());
        c
    }

    fn stalled(&self) -> bool {
        let guard = self
            .stall_until
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        guard.is_some_and(|until| Instant::now() < until)
    }
}

/// A running simulated controller. Dropping it stops every thread.
pub struct Ursim {
    shared: Arc<Shared>,
    addrs: UrsimAddrs,
    threads: Vec<JoinHandle<()>>,
}

#[derive(Clone, Copy)]
enum Port {
    /// RTDE; `faults`: injected faults reach its connections.
    Rtde {
        faults: bool,
    },
    Dashboard,
    Script {
        greet: bool,
        period: Duration,
    },
}

impl Port {
    /// The drop generations the connections of this port follow: every port's, and its own.
    fn generations(self) -> &'static [usize] {
        match self {
            Port::Script { .. } => &[0, 1],
            Port::Dashboard => &[0, 2],
            Port::Rtde { faults: true } => &[0],
            Port::Rtde { faults: false } => &[],
        }
    }
}

impl Ursim {
    /// Binds every port and starts serving (refused when the controller's configuration is
    /// not valid).
    pub fn start(config: UrsimConfig) -> io::Result<Ursim> {
        config
            .controller
            .validate()
            .map_err(|e| io::Error::new(ErrorKind::InvalidInput, e))?;
        let shared = Arc::new(Shared {
            controller: Mutex::new(Controller::new(config.controller.clone())),
            clock: Instant::now(),
            stop: AtomicBool::new(false),
            drop_generation: std::array::from_fn(|_| AtomicU64::new(0)),
            garbage_generation: AtomicU64::new(0),
            stall_until: Mutex::new(None),
            next_client: AtomicU64::new(1),
            max_connections: config.max_connections.max(1),
            idle_timeout: config.idle_timeout,
        });
        let bind = |port: u16| -> io::Result<TcpListener> {
            let listener = TcpListener::bind(SocketAddr::new(config.bind, port))?;
            listener.set_nonblocking(true)?;
            Ok(listener)
        };
        let mut listeners = vec![
            (bind(config.rtde_port)?, Port::Rtde { faults: true }),
            (bind(config.dashboard_port)?, Port::Dashboard),
            (
                bind(config.primary_port)?,
                Port::Script {
                    greet: true,
                    period: Duration::from_millis(100),
                },
            ),
            (
                bind(config.secondary_port)?,
                Port::Script {
                    greet: false,
                    period: Duration::from_millis(100),
                },
            ),
            (
                bind(config.realtime_port)?,
                Port::Script {
                    greet: false,
                    period: Duration::from_millis(8),
                },
            ),
        ];
        if let Some(port) = config.observer_rtde_port {
            listeners.push((bind(port)?, Port::Rtde { faults: false }));
        }
        let addr = |i: usize| listeners[i].0.local_addr();
        let addrs = UrsimAddrs {
            rtde: addr(0)?,
            dashboard: addr(1)?,
            primary: addr(2)?,
            secondary: addr(3)?,
            realtime: addr(4)?,
            observer_rtde: listeners.get(5).map(|_| addr(5)).transpose()?,
        };
        let mut threads: Vec<JoinHandle<()>> = listeners
            .into_iter()
            .map(|(listener, port)| {
                let shared = Arc::clone(&shared);
                thread::spawn(move || accept_loop(&shared, &listener, port))
            })
            .collect();
        let clock = Arc::clone(&shared);
        threads.push(thread::spawn(move || {
            // The controller runs on its own, as a real one does, whoever is connected.
            while !clock.stop.load(Ordering::SeqCst) {
                drop(clock.controller());
                thread::sleep(Duration::from_secs_f64(STEP_S));
            }
        }));
        Ok(Ursim {
            shared,
            addrs,
            threads,
        })
    }

    /// The bound addresses.
    pub fn addrs(&self) -> UrsimAddrs {
        self.addrs
    }

    /// Runs `f` on the controller, advanced to now.
    pub fn with_controller<R>(&self, f: impl FnOnce(&mut Controller) -> R) -> R {
        f(&mut self.shared.controller())
    }

    /// Injects a fault.
    pub fn inject(&self, fault: Fault) {
        match fault {
            Fault::DropConnections => {
                self.shared.drop_generation[0].fetch_add(1, Ordering::SeqCst);
            }
            Fault::DropScriptLinks => {
                self.shared.drop_generation[1].fetch_add(1, Ordering::SeqCst);
            }
            Fault::DropDashboard => {
                self.shared.drop_generation[2].fetch_add(1, Ordering::SeqCst);
            }
            Fault::GarbageRtde => {
                self.shared
                    .garbage_generation
                    .fetch_add(1, Ordering::SeqCst);
            }
            Fault::StallStream(duration) => {
                let mut guard = self
                    .shared
                    .stall_until
                    .lock()
                    .unwrap_or_else(|poisoned| poisoned.into_inner());
                *guard = Some(Instant::now() + duration);
            }
            Fault::ProtectiveStop => self.with_controller(|c| c.protective_stop("injected")),
            Fault::ProtectiveStopMidMove(fraction) => {
                self.with_controller(|c| c.protective_stop_during_next_move(fraction))
            }
            Fault::EmergencyStop => self.with_controller(Controller::emergency_stop),
            Fault::ReleaseEmergencyStop => self.with_controller(Controller::release_emergency_stop),
        }
    }

    /// Blocks until stopped from another thread (for the CLI).
    pub fn wait(mut self) {
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
    }
}

impl Drop for Ursim {
    fn drop(&mut self) {
        self.shared.stop.store(true, Ordering::SeqCst);
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
    }
}

fn accept_loop(shared: &Arc<Shared>, listener: &TcpListener, port: Port) {
    let mut connections: Vec<JoinHandle<()>> = Vec::new();
    while !shared.stop.load(Ordering::SeqCst) {
        connections.retain(|c| !c.is_finished());
        match listener.accept() {
            Ok((stream, _)) if connections.len() >= shared.max_connections => {
                // Over the cap: closed at once, no thread.
                let _ = stream.shutdown(Shutdown::Both);
            }
            Ok((stream, _)) => {
                let _ = stream.set_nonblocking(false);
                let shared = Arc::clone(shared);
                connections.push(thread::spawn(move || {
                    let generation = port
                        .generations()
                        .iter()
                        .map(|g| shared.drop_generation[*g].load(Ordering::SeqCst));
                    let generation = generation.collect();
                    let _ = stream.set_nodelay(true);
                    let _ = stream.set_write_timeout(Some(Duration::from_secs(2)));
                    let conn = Connection {
                        shared: &shared,
                        port,
                        generation,
                    };
                    let _ = match port {
                        Port::Rtde { .. } => conn.serve_rtde(stream),
                        Port::Dashboard => conn.serve_dashboard(stream),
                        Port::Script { greet, period } => conn.serve_script(stream, greet, period),
                    };
                }));
            }
            Err(e) if e.kind() == ErrorKind::WouldBlock => thread::sleep(Duration::from_millis(10)),
            Err(_) => thread::sleep(Duration::from_millis(10)),
        }
    }
    for c in connections {
        let _ = c.join();
    }
}

struct Connection<'a> {
    shared: &'a Shared,
    port: Port,
    generation: Vec<u64>,
}

/// What a read with a timeout gave.
enum Read_ {
    Bytes(usize),
    Nothing,
    Closed,
}

impl Connection<'_> {
    fn alive(&self) -> bool {
        let current = self
            .port
            .generations()
            .iter()
            .map(|g| self.shared.drop_generation[*g].load(Ordering::SeqCst));
        !self.shared.stop.load(Ordering::SeqCst) && current.eq(self.generation.iter().copied())
    }

    /// Whether injected faults reach this connection.
    fn faulty(&self) -> bool {
        !matches!(self.port, Port::Rtde { faults: false })
    }

    fn read(stream: &mut TcpStream, buf: &mut [u8], timeout: Duration) -> io::Result<Read_> {
        stream.set_read_timeout(Some(timeout.max(Duration::from_micros(500))))?;
        match stream.read(buf) {
            Ok(0) => Ok(Read_::Closed),
            Ok(n) => Ok(Read_::Bytes(n)),
            Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => {
                Ok(Read_::Nothing)
            }
            Err(e) if e.kind() == ErrorKind::Interrupted => Ok(Read_::Nothing),
            Err(e) => Err(e),
        }
    }

    fn send_all(stream: &mut TcpStream, packages: &[ServerPackage]) -> io::Result<()> {
        for p in packages {
            let bytes = p
                .encode()
                .map_err(|e| io::Error::new(ErrorKind::InvalidData, e))?;
            stream.write_all(&bytes)?;
        }
        Ok(())
    }

    fn serve_rtde(&self, mut stream: TcpStream) -> io::Result<()> {
        let client = self.shared.next_client.fetch_add(1, Ordering::SeqCst);
        let version = self.shared.controller().config().version;
        let result = self.rtde_loop(&mut stream, &mut RtdeSession::new(client, version));
        self.shared.controller().release_inputs(client);
        let _ = stream.shutdown(Shutdown::Both);
        result
    }

    fn rtde_loop(&self, stream: &mut TcpStream, session: &mut RtdeSession) -> io::Result<()> {
        let mut framer = Framer::new();
        let mut buf = [0u8; 4096];
        let mut garbage = self.shared.garbage_generation.load(Ordering::SeqCst);
        let mut heard = Instant::now();
        while self.alive() {
            let now = self.shared.clock.elapsed().as_secs_f64();
            let stalled = self.faulty() && self.shared.stalled();
            let wait = match session.next_due() {
                Some(due) if !stalled => (due - now).clamp(0.0, 0.02),
                _ => 0.02,
            };
            match Self::read(stream, &mut buf, Duration::from_secs_f64(wait))? {
                Read_::Closed => return Ok(()),
                Read_::Nothing
                    if !session.started() && heard.elapsed() > self.shared.idle_timeout =>
                {
                    return Ok(());
                }
                Read_::Nothing => {}
                Read_::Bytes(n) => {
                    heard = Instant::now();
                    framer.push(&buf[..n]);
                }
            }
            loop {
                match framer.next_package() {
                    Ok(None) => break,
                    Ok(Some(raw)) => {
                        let replies = match ClientPackage::decode(raw.kind, &raw.payload) {
                            Ok(package) => session.handle(package, self.shared),
                            Err(e) => vec![bad_package(&e)],
                        };
                        Self::send_all(stream, &replies)?;
                    }
                    Err(e @ PackageError::BadSize(_)) => {
                        // The stream cannot be resynchronised: tell the client and drop it.
                        let _ = Self::send_all(stream, &[bad_package(&e)]);
                        return Ok(());
                    }
                    Err(e) => Self::send_all(stream, &[bad_package(&e)])?,
                }
            }
            let injected = self.shared.garbage_generation.load(Ordering::SeqCst);
            if injected != garbage && session.started() && self.faulty() {
                garbage = injected;
                // A data package of recipe 1 three bytes long: no recipe is that short.
                stream.write_all(&[0, 6, b'U', 1, 0xde, 0xad])?;
            }
            if stalled {
                continue;
            }
            let due = session
                .next_due()
                .is_some_and(|d| d <= self.shared.clock.elapsed().as_secs_f64());
            if due {
                // The controller's state is copied under its lock; the packages are built
                // from the copy, outside it.
                let state = self.shared.controller().outputs();
                let (data, _) = session.due(&state);
                Self::send_all(stream, &data)?;
            }
        }
        Ok(())
    }

    fn serve_dashboard(&self, mut stream: TcpStream) -> io::Result<()> {
        stream.write_all(format!("{GREETING}\n").as_bytes())?;
        let mut pending: Vec<u8> = Vec::new();
        let mut buf = [0u8; 1024];
        let mut heard = Instant::now();
        while self.alive() {
            match Self::read(&mut stream, &mut buf, Duration::from_millis(20))? {
                Read_::Closed => break,
                Read_::Nothing if heard.elapsed() > self.shared.idle_timeout => break,
                Read_::Nothing => continue,
                Read_::Bytes(n) => {
                    heard = Instant::now();
                    pending.extend_from_slice(&buf[..n]);
                }
            }
            while let Some(end) = pending.iter().position(|b| *b == b'\n') {
                let line: Vec<u8> = pending.drain(..=end).collect();
                let text = String::from_utf8_lossy(&line[..end]).into_owned();
                let answer = self.shared.controller().dashboard(&text);
                stream.write_all(format!("{}\n", answer.reply).as_bytes())?;
                if answer.close {
                    let _ = stream.shutdown(Shutdown::Both);
                    return Ok(());
                }
            }
            if pending.len() > MAX_LINE {
                stream.write_all(b"could not understand: line too long\n")?;
                break;
            }
        }
        let _ = stream.shutdown(Shutdown::Both);
        Ok(())
    }

    fn serve_script(&self, mut stream: TcpStream, greet: bool, period: Duration) -> io::Result<()> {
        let mut seen_messages = self.shared.controller().next_message();
        if greet {
            let version = self.shared.controller().config().version;
            let message = RobotMessage::Version {
                project: "URControl".into(),
                major: version.major as u8,
                minor: version.minor as u8,
                bugfix: version.bugfix as i32,
                build: version.build as i32,
                build_date: "gazegrammar ursim".into(),
            };
            stream.write_all(&encode_message(self.timestamp_us(), -2, &message))?;
        }
        let mut pending = String::new();
        let mut raw: Vec<u8> = Vec::new();
        let mut buf = [0u8; 4096];
        let mut next_state = Instant::now();
        while self.alive() {
            // Short reads, so that a dropped connection closes soon.
            let wait = next_state
                .saturating_duration_since(Instant::now())
                .min(Duration::from_millis(20));
            match Self::read(&mut stream, &mut buf, wait)? {
                Read_::Closed => break,
                Read_::Nothing => {}
                Read_::Bytes(n) => raw.extend_from_slice(&buf[..n]),
            }
            // Keep any incomplete UTF-8 sequence for the next read.
            let valid = match std::str::from_utf8(&raw) {
                Ok(s) => s.len(),
                Err(e) if e.error_len().is_none() => e.valid_up_to(),
                Err(_) => raw.len(),
            };
            pending.push_str(&String::from_utf8_lossy(&raw[..valid]));
            raw.drain(..valid);
            while let Some(script) = take_script(&mut pending) {
                let _ = self.shared.controller().run_script(&script);
            }
            if pending.len() > MAX_SCRIPT {
                pending.clear();
                self.shared
                    .controller()
                    .report_script_error("script longer than 1 MiB without `end`; discarded");
            }
            if Instant::now() >= next_state {
                next_state += period;
                let (state, messages) = {
                    let c = self.shared.controller();
                    let (messages, next) = c.messages_since(seen_messages);
                    seen_messages = next;
                    (robot_state(&c), messages)
                };
                stream.write_all(&encode_state(&state))?;
                for m in &messages {
                    stream.write_all(&encode_message(self.timestamp_us(), -2, m))?;
                }
            }
        }
        let _ = stream.shutdown(Shutdown::Both);
        Ok(())
    }

    fn timestamp_us(&self) -> u64 {
        self.shared.clock.elapsed().as_micros() as u64
    }
}

fn bad_package(e: &PackageError) -> ServerPackage {
    let mut message = format!("bad package: {e}");
    message.truncate(255);
    ServerPackage::Text(crate::drivers::ur::rtde_package::TextMessage {
        message,
        source: "RTDE".into(),
        level: crate::drivers::ur::rtde_package::MessageLevel::Error,
    })
}

/// Cuts the next complete script off the front of `pending`: a `def` program through its
/// `end` line, or one bare statement line.
fn take_script(pending: &mut String) -> Option<String> {
    loop {
        let first_end = pending.find('\n')?;
        let first = &pending[..first_end];
        if first.trim().is_empty() {
            pending.drain(..=first_end);
            continue;
        }
        if !first.starts_with("def ") {
            let script: String = pending.drain(..=first_end).collect();
            return Some(script);
        }
        let mut offset = first_end + 1;
        while let Some(len) = pending[offset..].find('\n') {
            let line = &pending[offset..offset + len];
            offset += len + 1;
            if line.trim_end() == "end" {
                let script: String = pending.drain(..offset).collect();
                return Some(script);
            }
        }
        return None;
    }
}

/// The robot-state package for the controller's current state.
fn robot_state(c: &Controller) -> RobotState {
    let q = c.q();
    let qd = c.qd();
    RobotState {
        mode: Some(RobotModeData {
            timestamp_us: (c.time_s() * 1e6) as u64,
            real_robot_connected: false,
            real_robot_enabled: false,
            power_on: !matches!(c.robot_mode(), RobotMode::PowerOff),
            emergency_stopped: c.safety_mode().is_emergency_stop(),
            protective_stopped: c.safety_mode() == SafetyMode::ProtectiveStop,
            program_running: c.runtime_state() == RuntimeState::Playing,
            program_paused: c.runtime_state() == RuntimeState::Paused,
            robot_mode: c.robot_mode().code().clamp(0, 255) as u8,
            control_mode: 0,
            target_speed_fraction: 1.0,
            speed_scaling: 1.0,
            target_speed_fraction_limit: 1.0,
        }),
        joints: Some(std::array::from_fn(|i| JointState {
            q_actual: q[i],
            q_target: q[i],
            qd_actual: qd[i],
            current_a: 0.0,
            voltage_v: 48.0,
            motor_temperature_c: 30.0,
            micro_temperature_c: 30.0,
            joint_mode: 253,
        })),
        cartesian: Some(CartesianInfo {
            tcp_pose: iso_to_vector(&c.tcp_pose()),
            tcp_offset: iso_to_vector(&c.tcp_offset()),
        }),
        skipped: Vec::new(),
    }
}
