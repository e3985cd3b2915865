//! Shared by the UR tests: a `ursim` on free loopback ports, a UR10 driver connected to it,
//! and polling with the wall clock until a condition holds.
#![allow(dead_code)]

use std::net::{IpAddr, Ipv4Addr};
use std::sync::atomic::{AtomicU32, Ordering};
use std::time::{Duration, Instant};

use std::io::{Read, Write};
use std::net::TcpStream;

use gazegrammar::drivers::ur::arm::{UrArm, UrArmConfig};
use gazegrammar::drivers::ur::rtde_client::RtdeClient;
use gazegrammar::drivers::ur::rtde_package::ClientPackage;
use gazegrammar::engine::{Arm, ArmStatus, LinearLimits, Pose};
use gazegrammar::ursim::controller::ControllerConfig;
use gazegrammar::ursim::{Ursim, UrsimConfig};

/// Fast but gentle limits for test moves.
pub const LIMITS: LinearLimits = LinearLimits {
    speed_m_s: 0.5,
    acceleration_m_s2: 2.0,
};

/// A ursim on free ports of 127.0.0.1, powered and running, unlock delay `unlock_delay_s`.
pub fn ursim(unlock_delay_s: f64) -> Ursim {
    Ursim::start(UrsimConfig {
        controller: ControllerConfig {
            start_running: true,
            unlock_delay_s,
            ..ControllerConfig::default()
        },
        ..UrsimConfig::ephemeral()
    })
    .expect("ursim binds free loopback ports")
}

/// A ursim whose RTDE port is 30004 (what `ur_rtde`'s receive interface always dials) on its
/// own loopback address 127.x.y.z, so tests run in parallel; other ports free.
pub fn ursim_on_30004() -> (Ursim, IpAddr) {
    ursim_on_30004_with(ControllerConfig {
        unlock_delay_s: 1.0,
        ..ControllerConfig::default()
    })
}

/// [`ursim_on_30004`] with this controller.
pub fn ursim_on_30004_with(controller: ControllerConfig) -> (Ursim, IpAddr) {
    ursim_on_own_address(|ip| UrsimConfig {
        bind: ip,
        rtde_port: 30004,
        controller: controller.clone(),
        ..UrsimConfig::ephemeral()
    })
}

/// A ursim on its own loopback address 127.x.y.z, configured by `config` for that address.
pub fn ursim_on_own_address(config: impl Fn(IpAddr) -> UrsimConfig) -> (Ursim, IpAddr) {
    static NEXT: AtomicU32 = AtomicU32::new(0);
    for _ in 0..64 {
        let n = std::process::id() % 200 * 256 + NEXT.fetch_add(1, Ordering::SeqCst) % 256;
        let ip = IpAddr::V4(Ipv4Addr::new(
            127,
            10 + (n >> 16) as u8,
            (n >> 8) as u8,
            (n as u8).max(2),
        ));
        if let Ok(ursim) = Ursim::start(config(ip)) {
            return (ursim, ip);
        }
    }
    panic!("no free loopback address for port 30004");
}

/// Driver configuration for a ursim.
pub fn driver_config(ursim: &Ursim) -> UrArmConfig {
    let a = ursim.addrs();
    UrArmConfig {
        rtde: a.rtde,
        secondary: a.secondary,
        dashboard: a.dashboard,
        ..UrArmConfig::standard(a.rtde.ip())
    }
}

/// The test's clock: seconds since `start`.
pub fn now(start: Instant) -> f64 {
    start.elapsed().as_secs_f64()
}

/// Polls the arm every 2 ms until `done(status)` or `timeout`; returns the last status. A
/// poll that reports a failure (a lost link names its cause once) gives the status after it.
pub fn poll_until(
    arm: &mut UrArm,
    start: Instant,
    timeout: Duration,
    done: impl Fn(ArmStatus) -> bool,
) -> ArmStatus {
    let deadline = Instant::now() + timeout;
    loop {
        let status = arm.poll(now(start)).unwrap_or_else(|_| arm.status());
        if done(status) || Instant::now() > deadline {
            return status;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
}

/// Waits until the simulated arm is at rest, up to `timeout`; how long it took.
pub fn until_at_rest(sim: &Ursim, timeout: Duration) -> Option<Duration> {
    let start = Instant::now();
    while start.elapsed() < timeout {
        if !sim.with_controller(|c| c.is_moving()) {
            return Some(start.elapsed());
        }
        std::thread::sleep(Duration::from_millis(1));
    }
    None
}

/// A driver on a fresh ursim moving the tool by `(dx, dy, dz)`, polled for `polled`: the
/// controller, the test's clock, the driver and the move's target.
pub fn moving(dx: f64, dy: f64, dz: f64, polled: Duration) -> (Ursim, Instant, UrArm, Pose) {
    let sim = ursim(0.2);
    let start = Instant::now();
    let mut arm = UrArm::connect(driver_config(&sim), now(start)).unwrap();
    let target = offset(&arm.pose(), dx, dy, dz);
    arm.move_linear(now(start), &target, &LIMITS).unwrap();
    poll_until(&mut arm, start, polled, |_| false);
    (sim, start, arm, target)
}

/// The distance from the simulated TCP to `target`, metres.
pub fn distance_to(sim: &Ursim, target: &Pose) -> f64 {
    let tcp = sim.with_controller(|c| c.tcp_pose());
    (tcp.translation.vector - target.position.coords).norm()
}

/// The arm of `sim` comes to rest (within 600 ms) short of `target`.
pub fn assert_stopped_short(sim: &Ursim, target: &Pose, what: &str) {
    assert!(
        until_at_rest(sim, Duration::from_millis(600)).is_some(),
        "{what}: at rest"
    );
    assert!(distance_to(sim, target) > 0.02, "{what}: stopped short");
}

/// The controller the simulated demo's arm matches: powered, at the twin's start joints,
/// unlockable after 0.2 s.
pub fn demo_controller(running: bool) -> ControllerConfig {
    ControllerConfig {
        start_running: running,
        initial_q: gazegrammar::drivers::sim::SimArmConfig::default().initial_joints,
        unlock_delay_s: 0.2,
        ..ControllerConfig::default()
    }
}

/// A pose `dx, dy, dz` metres from `pose`, same orientation.
/// Moves to `target` and waits (up to 5 s) until the arm is steady there.
pub fn assert_moves_to(arm: &mut UrArm, start: Instant, target: &Pose) {
    arm.move_linear(now(start), target, &LIMITS).unwrap();
    let status = poll_until(arm, start, Duration::from_secs(5), |s| {
        s != ArmStatus::Moving
    });
    assert_eq!(status, ArmStatus::Steady, "{:?}", arm.last_error());
}

pub fn offset(pose: &Pose, dx: f64, dy: f64, dz: f64) -> Pose {
    let p = pose.position;
    pose.with_position(gazegrammar::perception::frames::Point3::new(
        p.x() + dx,
        p.y() + dy,
        p.z() + dz,
    ))
}

/// What a legit 125 Hz RTDE client saw while another client flooded huge recipes.
pub struct FloodGaps {
    /// The time between consecutive data packages of the legit client.
    pub gaps: Vec<Duration>,
    /// How many refusals the flooding client got.
    pub refusals: usize,
}

/// A 125 Hz client streaming `timestamp` from `sim` for `duration` while another client sets
/// up recipes of 4,094 names as fast as it can.
pub fn stream_gaps_during_flood(sim: &Ursim, duration: Duration) -> FloodGaps {
    let addr = sim.addrs().rtde;
    let flood = std::thread::spawn(move || flood_recipes(addr, duration));
    let gaps = stream_gaps(sim, duration);
    FloodGaps {
        gaps,
        refusals: flood.join().unwrap(),
    }
}

/// The time between consecutive data packages of a 125 Hz client streaming `timestamp` from
/// `sim` for `duration`.
pub fn stream_gaps(sim: &Ursim, duration: Duration) -> Vec<Duration> {
    let mut client = RtdeClient::connect(sim.addrs().rtde, Duration::from_secs(1)).unwrap();
    client
        .setup_outputs(&["timestamp".to_string()], 125.0)
        .unwrap();
    client.start().unwrap();
    client.receive().unwrap();
    let start = Instant::now();
    let mut last = Instant::now();
    let mut gaps = Vec::new();
    while start.elapsed() < duration {
        client.receive().unwrap();
        gaps.push(last.elapsed());
        last = Instant::now();
    }
    gaps
}

/// A client that sets up huge recipes as fast as it can for `duration`; how many refusals it
/// got.
pub fn flood_recipes(addr: std::net::SocketAddr, duration: Duration) -> usize {
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_millis(200)))
        .unwrap();
    let names: Vec<String> = (0..4094).map(|_| "actual_q".to_string()).collect();
    let setup = ClientPackage::SetupOutputs {
        frequency_hz: 125.0,
        names,
    }
    .encode()
    .unwrap();
    let end = Instant::now() + duration;
    let mut buf = vec![0u8; 1 << 16];
    let mut refusals = 0;
    while Instant::now() < end {
        for _ in 0..100 {
            s.write_all(&setup).unwrap();
        }
        if let Ok(n) = s.read(&mut buf) {
            refusals += buf[..n].windows(3).filter(|w| *w == [0u8, 4, b'O']).count();
        }
    }
    refusals
}
