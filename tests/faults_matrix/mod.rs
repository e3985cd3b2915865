//! The faults matrix, shared by `tests/ur_faults.rs` (every row once, with its checks) and
//! `benches/ur_faults.rs` (every row many times, timed): a session of the assist grammar on
//! the UR driver (to `ursim`) and the glove driver (to the simulated glove), recording to
//! MCAP, reaches for a cup; during the reach one fault is injected. PyPI `ur-rtde`'s
//! `RTDEReceiveInterface`, an observer we did not write, reads the arm's speed from the
//! controller throughout, and tells when the arm came to rest.
//!
//! The frozen and the killed driver run the same session in a child process (this binary
//! again, see [`CHILD`]), which the parent stops with SIGSTOP or SIGKILL.
#![allow(dead_code)]

#[path = "../ur_support/mod.rs"]
pub mod ur_support;

use std::cell::RefCell;
use std::fs::File;
use std::io::{BufRead, BufReader};
use std::net::{IpAddr, SocketAddr};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdout, Command, Stdio};
use std::rc::Rc;
use std::time::{Duration, Instant};

use gazegrammar::drivers::glove::driver::GloveDriver;
use gazegrammar::drivers::glove::sim_server::{GloveSim, GloveSimFault};
use gazegrammar::drivers::glove::transport::TcpTransport;
use gazegrammar::drivers::ur::arm::{UrArm, UrArmConfig};
use gazegrammar::engine::{Arm, Event, EventKind, Input, Primitive};
use gazegrammar::perception::frames::{Base, Point3};
use gazegrammar::perception::head_pose::PoseSample;
use gazegrammar::perception::{GazedObject, Observation, Region};
use gazegrammar::record::reader::{Item, RecordingReader};
use gazegrammar::record::writer::create_file;
use gazegrammar::record::{McapRecorder, Provenance, topics};
use gazegrammar::ros2msg::cdr::decode;
use gazegrammar::ros2msg::convert::engine::kind_name;
use gazegrammar::ros2msg::gazegrammar_msgs as gg;
use gazegrammar::session::setup::{ArmKind, ArmSetup, GloveKind, Transform};
use gazegrammar::session::{Session, Setup};
use gazegrammar::sim::setup::load_assist;
use gazegrammar::ursim::{Fault, Ursim, UrsimConfig};

/// The environment variable that makes this binary the child that runs the driver: the
/// controller's and the glove's addresses and the recording's path, separated by spaces.
pub const CHILD: &str = "GAZEGRAMMAR_FAULTS_CHILD";
/// The controller-side watchdog time and the driver's stop deceleration (`UrArmConfig`).
pub const WATCHDOG_S: f64 = 0.1;
/// The deceleration of the driver's `stopl`, m/s².
pub const STOP_DECELERATION: f64 = 2.0;
/// Allowed on top of the watchdog time and the stopping time: the RTDE period (8 ms), the
/// session's tick (4 ms) and the scheduling of a loaded test machine.
pub const SLACK_S: f64 = 0.15;
/// Below this tool speed the arm is at rest, m/s.
const REST_M_S: f64 = 1e-4;
/// How long the observer watches, seconds.
const OBSERVE_S: f64 = 6.0;

/// A fault of the matrix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Row {
    /// The RTDE stream stalls (connections stay open).
    RtdeStall,
    /// Every connection to the controller drops.
    Drop,
    /// A malformed RTDE package.
    Garbage,
    /// The controller's protective stop.
    ProtectiveStop,
    /// The script link drops (the program keeps running on the controller).
    ScriptLinkLost,
    /// The dashboard connection drops.
    DashboardLost,
    /// The driver's process is stopped (SIGSTOP).
    DriverFrozen,
    /// The driver's process is killed (SIGKILL).
    DriverKilled,
    /// The glove's link drops.
    GloveLinkLost,
    /// The glove sends garbage.
    GloveGarbage,
    /// The head pose stops arriving.
    StaleHeadPose,
}

impl Row {
    /// Every row.
    pub const ALL: [Row; 11] = [
        Row::RtdeStall,
        Row::Drop,
        Row::Garbage,
        Row::ProtectiveStop,
        Row::ScriptLinkLost,
        Row::DashboardLost,
        Row::DriverFrozen,
        Row::DriverKilled,
        Row::GloveLinkLost,
        Row::GloveGarbage,
        Row::StaleHeadPose,
    ];

    /// What the event (or, for a killed driver, the controller's log) must say.
    pub fn cause(self) -> &'static str {
        match self {
            Row::RtdeStall => "RTDE silent",
            Row::Drop => "closed",
            Row::Garbage => "RTDE",
            Row::ProtectiveStop => "ProtectiveStop",
            Row::ScriptLinkLost => "script port",
            Row::DashboardLost => "dashboard",
            Row::DriverFrozen => "Watchdog",
            Row::DriverKilled => "no heartbeat",
            Row::GloveLinkLost => "glove",
            Row::GloveGarbage => "no valid sample",
            Row::StaleHeadPose => "head pose",
        }
    }

    fn in_child(self) -> bool {
        matches!(self, Row::DriverFrozen | Row::DriverKilled)
    }
}

/// What one run of a row gave.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The row.
    pub row: Row,
    /// Controller time of the fault, seconds.
    pub fault_s: f64,
    /// Tool speed when the fault came, m/s (the observer's).
    pub speed_m_s: f64,
    /// Controller time from which the arm stayed at rest, seconds (the observer's).
    pub rest_s: Option<f64>,
    /// The fault's description: the engine's fault event, or the controller's log.
    pub cause: String,
    /// The engine's events (empty for a killed driver).
    pub events: Vec<String>,
    /// The event kinds read back from the recording (none for a killed driver).
    pub recorded: Option<Vec<String>>,
    /// The engine ended idle, agreeing with the glove.
    pub reconciled: bool,
    /// The glove was told to stop (an event) and its fingers do not move.
    pub glove_stopped: bool,
    /// Where the reach was going, base frame, metres.
    pub reach_target: Point3<Base>,
    /// How far the controller's TCP ended from the reach's target, metres.
    pub short_of_target_m: f64,
}

impl Outcome {
    /// Fault to rest, seconds.
    pub fn to_rest_s(&self) -> Option<f64> {
        self.rest_s.map(|r| (r - self.fault_s).max(0.0))
    }

    /// The time allowed: the watchdog time plus the stopping time from the speed at the
    /// fault, plus [`SLACK_S`].
    pub fn bound_s(&self) -> f64 {
        WATCHDOG_S + self.speed_m_s / STOP_DECELERATION + SLACK_S
    }
}

/// The observer: `tests/peers/ur_rtde_observer.py` on the controller's address.
struct Observer {
    child: Child,
    stdout: BufReader<ChildStdout>,
}

impl Observer {
    fn start(python: &Path, host: IpAddr) -> Observer {
        let script = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/peers/ur_rtde_observer.py"
        );
        let mut child = Command::new(python)
            .arg(script)
            .arg(host.to_string())
            .arg(OBSERVE_S.to_string())
            .stdout(Stdio::piped())
            .spawn()
            .expect("python runs");
        let mut stdout = BufReader::new(child.stdout.take().unwrap());
        let mut line = String::new();
        stdout.read_line(&mut line).unwrap();
        assert_eq!(line.trim(), "ready", "the ur-rtde observer connected");
        Observer { child, stdout }
    }

    /// The samples `[controller time s, speed m/s]`.
    fn finish(mut self) -> Vec<(f64, f64)> {
        let mut line = String::new();
        self.stdout.read_line(&mut line).unwrap();
        assert!(self.child.wait().unwrap().success(), "the observer ran");
        let samples: Vec<[f64; 2]> = serde_json::from_str(&line).expect("the observer's JSON");
        samples.into_iter().map(|[t, v]| (t, v)).collect()
    }
}

/// The speed at the fault and the time from which the arm stayed at rest.
fn rest_after(samples: &[(f64, f64)], fault_s: f64) -> (f64, Option<f64>) {
    let speed = samples
        .iter()
        .rev()
        .find(|(t, _)| *t <= fault_s)
        .map_or(0.0, |(_, v)| *v);
    let after: Vec<&(f64, f64)> = samples.iter().filter(|(t, _)| *t >= fault_s).collect();
    let moving_last = after.iter().rposition(|(_, v)| *v >= REST_M_S);
    let rest = match moving_last {
        None => after.first().map(|(t, _)| *t),
        Some(i) => after.get(i + 1).map(|(t, _)| *t),
    };
    (speed, rest)
}

/// The controller of a row: on its own loopback address, powered, at the simulated demo's
/// start pose; the observer reads it on 30004, a port the injected faults do not touch (the
/// controller's own view of the arm), the driver on the other ports.
fn controller() -> (Ursim, IpAddr) {
    ur_support::ursim_on_own_address(|ip| UrsimConfig {
        bind: ip,
        observer_rtde_port: Some(30004),
        controller: ur_support::demo_controller(true),
        ..UrsimConfig::ephemeral()
    })
}

type Shared = Rc<RefCell<McapRecorder<std::io::BufWriter<File>>>>;

/// A session of the assist grammar on the UR driver and the glove driver, recording to
/// `path`, with its clock.
struct Run {
    session: Session<UrArm, GloveDriver<TcpTransport>, Shared>,
    recorder: Shared,
    events: Vec<Event>,
    start: Instant,
    head: bool,
}

impl Run {
    fn new(arm: UrArmConfig, glove: SocketAddr, path: &Path) -> Run {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let verified = load_assist(root).unwrap();
        let start = Instant::now();
        let arm = UrArm::connect(arm, 0.0).expect("the driver connects");
        let glove = GloveDriver::new(TcpTransport::connect(glove, Duration::from_secs(1)).unwrap());
        let setup = Setup {
            arm: ArmSetup {
                kind: ArmKind::Ur10,
                initial_tool: Transform::of_pose(&arm.pose()),
                initial_joints: Some(arm.joints()),
            },
            glove: GloveKind::Wire,
            ..gazegrammar::sim::world::setup()
        };
        let provenance = Provenance::read(
            &root.join("grammars/assist.grammar"),
            &root.join("objects.yaml"),
            &root.join("actions"),
            Default::default(),
        )
        .unwrap();
        let recorder = create_file(
            path,
            verified.machine(),
            &verified.catalog().objects,
            &setup,
            &provenance,
        )
        .unwrap();
        let recorder = Rc::new(RefCell::new(recorder));
        let session = setup
            .session(verified, arm, glove, recorder.clone())
            .unwrap();
        Run {
            session,
            recorder,
            events: Vec::new(),
            start,
            head: true,
        }
    }

    fn now(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }

    /// One 4 ms tick: a head pose (while it flows) and the session's tick.
    fn tick(&mut self) {
        let t = self.now();
        if self.head {
            let _ = self.session.on_head_pose(PoseSample {
                time_s: t,
                position_m: nalgebra::Vector3::new(0.0, 0.6, 0.5),
                orientation: nalgebra::Quaternion::identity(),
                tracked: true,
            });
        }
        self.session.tick(t, &mut self.events).unwrap();
        std::thread::sleep(Duration::from_millis(4));
    }

    /// The user's intent to grasp the cup 0.25 m from the tool.
    fn intent(&mut self) {
        let catalog = gazegrammar::catalog::Catalog::load(
            &Path::new(env!("CARGO_MANIFEST_DIR")).join("objects.yaml"),
            &Path::new(env!("CARGO_MANIFEST_DIR")).join("actions"),
        )
        .unwrap();
        let cup = catalog.objects.class_by_name("cup").unwrap();
        let tool = self.session.engine().arm().pose().position;
        let observation = Observation {
            time_s: self.now(),
            gazed: Some(GazedObject {
                track_id: 1,
                class: cup,
                affordances: catalog.objects.class(cup).unwrap().affordances,
                region: Region::Right,
                target: Some(Point3::new(
                    tool.x() + 0.15,
                    tool.y() - 0.15,
                    tool.z() - 0.25,
                )),
            }),
            intent: true,
            dwell: 1.0,
        };
        self.session
            .handle(&Input::Observation(observation), &mut self.events)
            .unwrap();
    }

    /// Ticks until the first reach has moved the arm for `after`.
    fn until_reaching(&mut self, after: Duration) {
        let deadline = Instant::now() + Duration::from_secs(5);
        let mut since = None::<Instant>;
        while Instant::now() < deadline {
            self.tick();
            let reaching = self.events.iter().any(|e| {
                matches!(
                    e.kind,
                    EventKind::StepStarted {
                        primitive: Primitive::MoveLinear { .. },
                        ..
                    }
                )
            });
            if reaching && since.is_none() {
                since = Some(Instant::now());
            }
            if since.is_some_and(|s| s.elapsed() >= after) {
                return;
            }
        }
        panic!("no reach started: {:?}", self.kinds());
    }

    /// Ticks for `duration`.
    fn run_for(&mut self, duration: Duration) {
        let end = Instant::now() + duration;
        while Instant::now() < end {
            self.tick();
        }
    }

    /// The target of the first reach.
    fn reach_target(&self) -> Point3<Base> {
        self.events
            .iter()
            .find_map(|e| match &e.kind {
                EventKind::StepStarted {
                    primitive: Primitive::MoveLinear { target, .. },
                    ..
                } => Some(target.position),
                _ => None,
            })
            .expect("a reach started")
    }

    fn kinds(&self) -> Vec<String> {
        self.events
            .iter()
            .map(|e| kind_name(&e.kind).to_string())
            .collect()
    }

    fn fault_text(&self) -> String {
        self.events
            .iter()
            .filter(|e| matches!(e.kind, EventKind::Fault { .. }))
            .map(|e| format!("{:?}", e.kind))
            .collect::<Vec<_>>()
            .join("; ")
    }

    fn reconciled(&self) -> bool {
        let engine = self.session.engine();
        !engine.is_busy() && engine.state() == engine.machine().initial
    }

    fn glove_told_to_stop(&self) -> bool {
        self.events
            .iter()
            .any(|e| matches!(e.kind, EventKind::GloveStopped { .. }))
    }

    /// Finishes the recording; the event kinds read back from it.
    fn finish(self, path: &Path) -> (Vec<String>, Vec<String>) {
        self.recorder.borrow_mut().finish().unwrap();
        (self.kinds(), recorded_kinds(path))
    }
}

/// The engine events of a recording, in order.
fn recorded_kinds(path: &Path) -> Vec<String> {
    let mut reader =
        RecordingReader::new(BufReader::new(File::open(path).unwrap())).only(&[topics::EVENT]);
    let mut kinds = Vec::new();
    while let Some(item) = reader.next_item() {
        if let Item::Message { data, .. } = item.expect("the recording reads back whole") {
            let m: gg::EngineEvent = decode(data).unwrap();
            kinds.push(m.kind);
        }
    }
    kinds
}

fn recording_path(row: Row, run: usize) -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("faults-{row:?}-{}-{run}.mcap", std::process::id()))
}

/// Runs `row` once (in this process, or with the driver in a child); `run` numbers the
/// recording.
pub fn run_row(python: &Path, row: Row, run: usize) -> Outcome {
    let (sim, ip) = controller();
    let glove_sim = GloveSim::start("127.0.0.1:0".parse().unwrap()).unwrap();
    let observer = Observer::start(python, ip);
    let path = recording_path(row, run);
    let mut outcome = if row.in_child() {
        child_row(&sim, &glove_sim, row, &path)
    } else {
        local_row(&sim, &glove_sim, row, &path)
    };
    let (speed, rest) = rest_after(&observer.finish(), outcome.fault_s);
    outcome.speed_m_s = speed;
    outcome.rest_s = rest;
    outcome.glove_stopped &= !glove_sim.model().moving();
    let tcp = sim.with_controller(|c| c.tcp_pose()).translation.vector;
    outcome.short_of_target_m = (tcp - outcome.reach_target.coords).norm();
    let _ = std::fs::remove_file(&path);
    outcome
}

fn driver_config(sim: &Ursim) -> UrArmConfig {
    ur_support::driver_config(sim)
}

fn local_row(sim: &Ursim, glove_sim: &GloveSim, row: Row, path: &Path) -> Outcome {
    let mut run = Run::new(driver_config(sim), glove_sim.addr(), path);
    run.run_for(Duration::from_millis(100));
    run.intent();
    run.until_reaching(Duration::from_millis(250));
    let fault_s = sim.with_controller(|c| c.time_s());
    let reach_target = run.reach_target();
    match row {
        Row::RtdeStall => sim.inject(Fault::StallStream(Duration::from_secs(3))),
        Row::Drop => sim.inject(Fault::DropConnections),
        Row::Garbage => sim.inject(Fault::GarbageRtde),
        Row::ProtectiveStop => sim.inject(Fault::ProtectiveStop),
        Row::ScriptLinkLost => sim.inject(Fault::DropScriptLinks),
        Row::DashboardLost => sim.inject(Fault::DropDashboard),
        Row::GloveLinkLost => glove_sim.inject(GloveSimFault::Drop),
        Row::GloveGarbage => glove_sim.inject(GloveSimFault::Garbage(Duration::from_secs(3))),
        Row::StaleHeadPose => run.head = false,
        Row::DriverFrozen | Row::DriverKilled => unreachable!("run in a child"),
    }
    run.run_for(Duration::from_millis(1500));
    let cause = run.fault_text();
    let reconciled = run.reconciled();
    let glove_stopped = run.glove_told_to_stop();
    let (events, recorded) = run.finish(path);
    Outcome {
        row,
        fault_s,
        speed_m_s: 0.0,
        rest_s: None,
        cause,
        events,
        recorded: Some(recorded),
        reconciled,
        glove_stopped,
        reach_target,
        short_of_target_m: 0.0,
    }
}

/// The child's side: the same session, driven until the parent stops or kills it; after a
/// SIGSTOP and SIGCONT it goes on, reports and finishes the recording. Reads [`CHILD`].
pub fn child_main() {
    let Ok(spec) = std::env::var(CHILD) else {
        return;
    };
    let parts: Vec<&str> = spec.split(' ').collect();
    let addr = |i: usize| -> SocketAddr { parts[i].parse().unwrap() };
    let arm = UrArmConfig {
        rtde: addr(0),
        secondary: addr(1),
        dashboard: addr(2),
        ..UrArmConfig::standard(addr(0).ip())
    };
    let path = PathBuf::from(parts[4]);
    let mut run = Run::new(arm, addr(3), &path);
    run.run_for(Duration::from_millis(100));
    run.intent();
    run.until_reaching(Duration::from_millis(250));
    let target = run.reach_target();
    println!("reaching {} {} {}", target.x(), target.y(), target.z());
    // Frozen here by the parent; then on until the fault is handled.
    let deadline = Instant::now() + Duration::from_secs(5);
    while Instant::now() < deadline && run.session.engine().is_busy() {
        run.tick();
    }
    run.run_for(Duration::from_millis(200));
    let summary = serde_json::json!({
        "cause": run.fault_text(),
        "reconciled": run.reconciled(),
        "glove_stopped": run.glove_told_to_stop(),
    });
    let (events, recorded) = run.finish(&path);
    let summary = serde_json::json!({
        "summary": summary,
        "events": events,
        "recorded": recorded,
    });
    println!("{summary}");
}

fn child_row(sim: &Ursim, glove_sim: &GloveSim, row: Row, path: &Path) -> Outcome {
    let a = sim.addrs();
    let spec = format!(
        "{} {} {} {} {}",
        a.rtde,
        a.secondary,
        a.dashboard,
        glove_sim.addr(),
        path.display()
    );
    let exe = std::env::current_exe().unwrap();
    let mut child = Command::new(exe)
        .args([
            "--exact",
            "the_driver_process_for_the_frozen_and_killed_rows",
            "--nocapture",
        ])
        .env(CHILD, spec)
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdout = BufReader::new(child.stdout.take().unwrap());
    let mut line = String::new();
    while !line.contains("reaching") {
        line.clear();
        assert!(
            stdout.read_line(&mut line).unwrap() > 0,
            "the child reaches"
        );
    }
    let fault_s = sim.with_controller(|c| c.time_s());
    let xyz: Vec<f64> = line
        .split_whitespace()
        .skip(1)
        .map(|v| v.parse().unwrap())
        .collect();
    let reach_target = Point3::new(xyz[0], xyz[1], xyz[2]);
    let pid = child.id() as libc::pid_t;
    let signal = if row == Row::DriverKilled {
        libc::SIGKILL
    } else {
        libc::SIGSTOP
    };
    // SAFETY: `pid` is our own child, alive (it is blocked writing or ticking).
    assert_eq!(unsafe { libc::kill(pid, signal) }, 0);
    std::thread::sleep(Duration::from_millis(1000));
    if row == Row::DriverKilled {
        let _ = child.wait();
        let cause = sim.with_controller(|c| {
            c.messages()
                .iter()
                .map(|m| format!("{m:?}"))
                .filter(|m| m.contains("heartbeat"))
                .collect::<Vec<_>>()
                .join("; ")
        });
        return Outcome {
            row,
            fault_s,
            speed_m_s: 0.0,
            rest_s: None,
            cause,
            events: Vec::new(),
            recorded: None,
            // Nothing runs the engine any more: the controller and the glove stopped alone
            // (the glove holds when its host's link closes).
            reconciled: true,
            glove_stopped: true,
            reach_target,
            short_of_target_m: 0.0,
        };
    }
    // SAFETY: as above; the child is stopped.
    assert_eq!(unsafe { libc::kill(pid, libc::SIGCONT) }, 0);
    let mut summary = None;
    loop {
        line.clear();
        if stdout.read_line(&mut line).unwrap() == 0 {
            break;
        }
        if let Ok(v) = serde_json::from_str::<serde_json::Value>(&line)
            && v.get("summary").is_some()
        {
            summary = Some(v);
        }
    }
    assert!(child.wait().unwrap().success(), "the child finished");
    let v = summary.expect("the child's summary");
    let strings = |key: &str| -> Vec<String> {
        v[key]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s.as_str().unwrap().to_string())
            .collect()
    };
    Outcome {
        row,
        fault_s,
        speed_m_s: 0.0,
        rest_s: None,
        cause: v["summary"]["cause"].as_str().unwrap().to_string(),
        events: strings("events"),
        recorded: Some(strings("recorded")),
        reconciled: v["summary"]["reconciled"].as_bool().unwrap(),
        glove_stopped: v["summary"]["glove_stopped"].as_bool().unwrap(),
        reach_target,
        short_of_target_m: 0.0,
    }
}
