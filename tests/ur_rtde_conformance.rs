//! Conformance against programs we did not write: PyPI `ur-rtde`'s `RTDEReceiveInterface`
//! and `DashboardClient` read `ursim` after our Rust driver commanded a motion, and see the
//! pose, joints and modes the motion produced. A missing peer fails the test.

mod common;
mod ur_support;

use std::process::Command;
use std::time::{Duration, Instant};

use gazegrammar::drivers::ur::arm::UrArm;
use gazegrammar::drivers::ur::dashboard_client::DashboardClient;
use gazegrammar::engine::{Arm, ArmStatus};
use gazegrammar::ursim::Fault;
use serde_json::Value;

use ur_support::*;

fn peer(host: &str, dashboard_port: u16, extra: &[&str]) -> Value {
    let python = common::peers::python(&["rtde_receive", "dashboard_client"]);
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/peers/ur_rtde_peer.py");
    let out = Command::new(python)
        .arg(script)
        .arg(host)
        .arg(dashboard_port.to_string())
        .args(extra)
        .output()
        .expect("python runs");
    assert!(
        out.status.success(),
        "ur-rtde peer failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("peer prints JSON")
}

fn vector(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn ur_rtde_reads_the_motion_our_driver_commanded() {
    let (sim, ip) = ursim_on_30004();
    let host = ip.to_string();
    let dashboard_port = sim.addrs().dashboard.port();

    // Before: powered off, as a robot after boot.
    let before = peer(&host, dashboard_port, &[]);
    assert_eq!(before["connected"], true);
    assert_eq!(before["robot_mode"], 3, "POWER_OFF");
    assert_eq!(before["safety_mode"], 1, "NORMAL");
    assert_eq!(before["dashboard"]["robotmode"], "Robotmode: POWER_OFF");
    assert_eq!(before["dashboard"]["model"], "UR10");

    let start = Instant::now();
    let mut arm = UrArm::connect(driver_config(&sim), now(start)).unwrap();
    arm.power_up().unwrap();
    let target = offset(&arm.pose(), 0.12, -0.06, -0.1);
    arm.move_linear(now(start), &target, &LIMITS).unwrap();
    let status = poll_until(&mut arm, start, Duration::from_secs(5), |s| {
        s != ArmStatus::Moving
    });
    assert_eq!(status, ArmStatus::Steady, "{:?}", arm.last_error());

    let after = peer(&host, dashboard_port, &[]);
    let pose = vector(&after["actual_TCP_pose"]);
    let target_rv = target.rotation_vector();
    let expected = [
        target.position.x(),
        target.position.y(),
        target.position.z(),
        target_rv.x,
        target_rv.y,
        target_rv.z,
    ];
    for (got, want) in pose.iter().zip(expected) {
        assert!(
            (got - want).abs() < 1e-3,
            "actual_TCP_pose {pose:?} vs {expected:?}"
        );
    }
    let q = vector(&after["actual_q"]);
    for (got, want) in q.iter().zip(arm.joints()) {
        assert!(
            (got - want).abs() < 1e-6,
            "actual_q {q:?} vs {:?}",
            arm.joints()
        );
    }
    assert_eq!(after["robot_mode"], 7, "RUNNING");
    assert_eq!(after["safety_mode"], 1, "NORMAL");
    assert_eq!(after["runtime_state"], 1, "STOPPED");
    assert_eq!(after["dashboard"]["robotmode"], "Robotmode: RUNNING");
    assert_eq!(after["dashboard"]["programState"], "STOPPED gg_move_1");
    assert_eq!(after["dashboard"]["running"], false);
    assert_eq!(after["dashboard"]["polyscopeVersion"], "3.15.7.106331");

    // A protective stop as ur-rtde sees it, and its recovery through ur-rtde's dashboard.
    sim.inject(Fault::ProtectiveStop);
    let stopped = peer(&host, dashboard_port, &[]);
    assert_eq!(stopped["safety_mode"], 3, "PROTECTIVE_STOP");
    assert_eq!(stopped["protective_stopped"], true);
    assert_eq!(
        stopped["dashboard"]["safetymode"],
        "Safetymode: PROTECTIVE_STOP"
    );
    std::thread::sleep(Duration::from_millis(1100));
    let recovered = peer(&host, dashboard_port, &["unlock"]);
    assert_eq!(recovered["dashboard"]["after_unlock"], "Safetymode: NORMAL");
    let mut d = DashboardClient::connect(sim.addrs().dashboard, Duration::from_secs(1)).unwrap();
    assert_eq!(
        d.safety_mode().unwrap(),
        gazegrammar::drivers::ur::modes::SafetyMode::Normal
    );
}
