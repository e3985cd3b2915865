//! The UR10 driver against `ursim` over real loopback sockets: moves complete by register,
//! runtime state and steady TCP; rotation about the tool tip; faults stop the arm and latch.

mod ur_support;

use std::io::Write;
use std::net::TcpStream;
use std::time::{Duration, Instant};

use gazegrammar::drivers::ur::arm::UrArm;
use gazegrammar::drivers::ur::urscript::{Command, Program, ProgramName, ScriptPose};
use gazegrammar::engine::{
    AngularLimits, Arm, ArmError, ArmFault, ArmStatus, Motion, Pose, ToolRotation, Unreachable,
};
use gazegrammar::ursim::Fault;
use nalgebra::{Point3, Vector3};

use ur_support::*;

#[test]
fn a_linear_move_completes_at_the_target() {
    let sim = ursim(0.2);
    let start = Instant::now();
    let mut arm = UrArm::connect(driver_config(&sim), now(start)).unwrap();
    let home = arm.pose();
    let target = offset(&home, 0.10, 0.05, -0.08);
    arm.move_linear(now(start), &target, &LIMITS).unwrap();
    assert_eq!(arm.status(), ArmStatus::Moving);
    assert!(matches!(
        arm.move_linear(now(start), &target, &LIMITS),
        Err(ArmError::Busy)
    ));
    let status = poll_until(&mut arm, start, Duration::from_secs(5), |s| {
        s != ArmStatus::Moving
    });
    assert_eq!(status, ArmStatus::Steady, "{:?}", arm.last_error());
    assert!(
        arm.pose().distance(&target) < 1e-3,
        "{:?} vs {:?}",
        arm.pose(),
        target
    );
    let sim_tcp = sim.with_controller(|c| c.tcp_pose());
    assert!((sim_tcp.translation.vector - target.position.coords).norm() < 1e-3);
    assert_eq!(sim.with_controller(|c| c.output_int(24)), Some(1));
}

#[test]
fn a_pour_rotates_about_the_tool_tip() {
    let sim = ursim(0.2);
    let start = Instant::now();
    let mut arm = UrArm::connect(driver_config(&sim), now(start)).unwrap();
    let before = arm.pose();
    let pivot = Vector3::new(0.0, 0.0, 0.12);
    let tip = |pose: &gazegrammar::engine::Pose| pose.to_nalgebra() * Point3::from(pivot);
    let rotation = ToolRotation {
        pivot_m: pivot,
        axis: Vector3::x_axis(),
        angle_rad: 0.6,
    };
    let limits = AngularLimits {
        speed_rad_s: 1.0,
        acceleration_rad_s2: 3.0,
    };
    arm.rotate_tool(now(start), &rotation, &limits).unwrap();
    let status = poll_until(&mut arm, start, Duration::from_secs(5), |s| {
        s != ArmStatus::Moving
    });
    assert_eq!(status, ArmStatus::Steady, "{:?}", arm.last_error());
    let after = arm.pose();
    assert!((tip(&before) - tip(&after)).norm() < 1e-3, "the tip moved");
    assert!((before.angle_to(&after) - 0.6).abs() < 5e-3);
    // The TCP offset is restored after the pour.
    let offset = sim.with_controller(|c| c.tcp_offset());
    assert!(offset.translation.vector.norm() < 1e-9);
}

#[test]
fn a_protective_stop_mid_move_is_a_latched_fault_until_recovered() {
    let sim = ursim(0.3);
    let start = Instant::now();
    let mut arm = UrArm::connect(driver_config(&sim), now(start)).unwrap();
    let target = offset(&arm.pose(), 0.2, 0.0, 0.0);
    sim.inject(Fault::ProtectiveStopMidMove(0.4));
    arm.move_linear(now(start), &target, &LIMITS).unwrap();
    let status = poll_until(&mut arm, start, Duration::from_secs(5), |s| {
        s != ArmStatus::Moving
    });
    assert_eq!(status, ArmStatus::Fault(ArmFault::ProtectiveStop));
    assert!(
        arm.pose().distance(&target) > 0.05,
        "stopped short of the target"
    );
    assert!(!sim.with_controller(|c| c.is_moving()));
    assert!(matches!(
        arm.move_linear(now(start), &target, &LIMITS),
        Err(ArmError::Faulted(ArmFault::ProtectiveStop))
    ));
    // Too early: the controller refuses to unlock within its delay.
    assert!(arm.clear_fault(now(start)).is_err());
    std::thread::sleep(Duration::from_millis(350));
    arm.clear_fault(now(start)).unwrap();
    poll_until(&mut arm, start, Duration::from_millis(100), |_| false);
    assert_moves_to(&mut arm, start, &target);
}

#[test]
fn a_stalled_stream_trips_the_watchdog_and_stops_the_arm() {
    let sim = ursim(0.2);
    let start = Instant::now();
    let mut arm = UrArm::connect(driver_config(&sim), now(start)).unwrap();
    let target = offset(&arm.pose(), -0.3, 0.0, 0.0);
    arm.move_linear(now(start), &target, &LIMITS).unwrap();
    poll_until(&mut arm, start, Duration::from_millis(200), |_| false);
    sim.inject(Fault::StallStream(Duration::from_secs(2)));
    let tripped = Instant::now();
    let status = poll_until(&mut arm, start, Duration::from_secs(2), |s| {
        s != ArmStatus::Moving
    });
    assert_eq!(status, ArmStatus::Fault(ArmFault::ConnectionLost));
    let after = tripped.elapsed();
    assert!(
        after < Duration::from_millis(300),
        "watchdog took {after:?}"
    );
    std::thread::sleep(Duration::from_millis(400));
    assert!(
        !sim.with_controller(|c| c.is_moving()),
        "the arm was stopped"
    );
    let tcp = sim.with_controller(|c| c.tcp_pose());
    assert!((tcp.translation.vector - target.position.coords).norm() > 0.02);
}

#[test]
fn a_dropped_connection_faults_then_the_driver_reconnects() {
    let sim = ursim(0.2);
    let start = Instant::now();
    let mut arm = UrArm::connect(driver_config(&sim), now(start)).unwrap();
    let target = offset(&arm.pose(), 0.0, 0.15, 0.0);
    arm.move_linear(now(start), &target, &LIMITS).unwrap();
    poll_until(&mut arm, start, Duration::from_millis(100), |_| false);
    sim.inject(Fault::DropConnections);
    let status = poll_until(&mut arm, start, Duration::from_secs(2), |s| {
        s != ArmStatus::Moving
    });
    assert_eq!(status, ArmStatus::Fault(ArmFault::ConnectionLost));
    // Stopped, not left to run to its end.
    assert_stopped_short(&sim, &target, "after the drop");
    poll_until(&mut arm, start, Duration::from_secs(2), |_| false);
    assert!(arm.is_connected(), "reconnected: {:?}", arm.last_error());
    assert_eq!(
        arm.status(),
        ArmStatus::Fault(ArmFault::ConnectionLost),
        "still latched"
    );
    arm.clear_fault(now(start)).unwrap();
    let target = offset(&arm.pose(), 0.0, -0.05, 0.0);
    assert_moves_to(&mut arm, start, &target);
}

#[test]
fn an_emergency_stop_stays_until_released() {
    let sim = ursim(0.2);
    let start = Instant::now();
    let mut arm = UrArm::connect(driver_config(&sim), now(start)).unwrap();
    let target = offset(&arm.pose(), 0.1, 0.0, 0.0);
    arm.move_linear(now(start), &target, &LIMITS).unwrap();
    poll_until(&mut arm, start, Duration::from_millis(100), |_| false);
    sim.inject(Fault::EmergencyStop);
    let status = poll_until(&mut arm, start, Duration::from_secs(2), |s| {
        s != ArmStatus::Moving
    });
    assert_eq!(status, ArmStatus::Fault(ArmFault::EmergencyStop));
    assert!(arm.clear_fault(now(start)).is_err());
    sim.inject(Fault::ReleaseEmergencyStop);
    arm.clear_fault(now(start)).unwrap();
    poll_until(&mut arm, start, Duration::from_millis(100), |_| false);
    assert_moves_to(&mut arm, start, &target);
}

#[test]
fn unreachable_and_non_finite_targets_never_move() {
    let sim = ursim(0.2);
    let start = Instant::now();
    let mut arm = UrArm::connect(driver_config(&sim), now(start)).unwrap();
    let far = offset(&arm.pose(), 3.0, 0.0, 0.0);
    assert!(matches!(
        arm.move_linear(now(start), &far, &LIMITS),
        Err(ArmError::Unreachable(_))
    ));
    let nan = offset(&arm.pose(), f64::NAN, 0.0, 0.0);
    assert!(matches!(
        arm.move_linear(now(start), &nan, &LIMITS),
        Err(ArmError::InvalidCommand(_))
    ));
    poll_until(&mut arm, start, Duration::from_millis(100), |_| false);
    assert!(!sim.with_controller(|c| c.is_moving()));
    assert_eq!(sim.with_controller(|c| c.output_int(24)), Some(0));
}

#[test]
fn the_controller_stops_the_arm_when_the_heartbeat_stops() {
    let (sim, start, mut arm, target) = moving(-0.3, 0.0, 0.0, Duration::from_millis(150));
    assert!(sim.with_controller(|c| c.is_moving()));
    // The driver freezes: no poll, no heartbeat, links open. The program on the controller
    // stops the arm itself, well short of the 0.3 m move's end; how soon is
    // measured by `benches/ur_faults.rs`, not asserted.
    let rest = until_at_rest(&sim, Duration::from_secs(2)).expect("the arm stopped");
    assert!(distance_to(&sim, &target) > 0.05);
    eprintln!("at rest {rest:?} after the driver froze");
    // The program writes minus its id once the arm is still.
    std::thread::sleep(Duration::from_millis(20));
    assert_eq!(sim.with_controller(|c| c.output_int(24)), Some(-1));
    // Back from the freeze, the driver reads why.
    let status = poll_until(&mut arm, start, Duration::from_secs(1), |s| {
        s != ArmStatus::Moving
    });
    assert_eq!(status, ArmStatus::Fault(ArmFault::Watchdog));
    arm.clear_fault(now(start)).unwrap();
    let next = offset(&arm.pose(), 0.0, 0.05, 0.0);
    assert_moves_to(&mut arm, start, &next);
}

/// The mutation check of the test above: the same move in a program without the watchdog
/// runs to its end while no heartbeat comes, so that test's "stopped short" can fail.
#[test]
fn without_the_programs_watchdog_a_frozen_drivers_move_runs_to_its_end() {
    let sim = ursim(0.2);
    let start = Instant::now();
    let arm = UrArm::connect(driver_config(&sim), now(start)).unwrap();
    let target = offset(&arm.pose(), -0.3, 0.0, 0.0);
    let tcp = target.to_nalgebra();
    let (t, r) = (tcp.translation.vector, tcp.rotation.scaled_axis());
    let pose = ScriptPose::new([t.x, t.y, t.z, r.x, r.y, r.z]).unwrap();
    let program = Program::plain(
        ProgramName::new("unwatched").unwrap(),
        vec![Command::move_l(pose, LIMITS.acceleration_m_s2, LIMITS.speed_m_s).unwrap()],
    );
    let mut script = TcpStream::connect(sim.addrs().secondary).unwrap();
    script.write_all(program.to_script().as_bytes()).unwrap();
    std::thread::sleep(Duration::from_millis(150));
    assert!(sim.with_controller(|c| c.is_moving()));
    // As frozen as the driver above: no poll, no heartbeat.
    until_at_rest(&sim, Duration::from_secs(3)).expect("the move ended");
    assert!(distance_to(&sim, &target) < 1e-3, "ran to its end");
}

#[test]
fn a_lost_script_link_or_dashboard_stops_the_arm_by_the_other_path() {
    for fault in [
        Fault::DropScriptLinks,
        Fault::DropDashboard,
        Fault::GarbageRtde,
    ] {
        let (sim, start, mut arm, target) = moving(-0.3, 0.0, 0.0, Duration::from_millis(150));
        sim.inject(fault);
        let status = poll_until(&mut arm, start, Duration::from_secs(2), |s| {
            s != ArmStatus::Moving
        });
        assert_eq!(
            status,
            ArmStatus::Fault(ArmFault::ConnectionLost),
            "{fault:?}"
        );
        assert_stopped_short(&sim, &target, &format!("{fault:?}"));
    }
}

#[test]
fn a_stop_after_the_script_link_is_gone_goes_by_the_dashboard() {
    let (sim, start, mut arm, target) = moving(-0.3, 0.0, 0.0, Duration::from_millis(150));
    sim.inject(Fault::DropScriptLinks);
    std::thread::sleep(Duration::from_millis(50));
    // No poll has seen the loss: the stop itself finds the script link closed.
    arm.stop(now(start)).unwrap();
    assert!(!arm.is_connected(), "the broken link was dropped");
    // The dashboard's `stop` ended the program at once (the heartbeat is 50 ms old: the
    // controller's own watchdog has not fired).
    assert_eq!(
        sim.with_controller(|c| c.runtime_state()),
        gazegrammar::drivers::ur::modes::RuntimeState::Stopping
    );
    assert_stopped_short(&sim, &target, "after the stop");
}

/// The UR10 driver's reachability is the kinematic twin's from the given start pose: a start
/// 3 m away or not finite is refused, whatever the arm's pose now; a reachable one is checked
/// from itself, not from the current pose.
#[test]
fn reachability_is_checked_from_the_given_start_and_refuses_an_unreachable_one() {
    let sim = ursim(0.2);
    let start = Instant::now();
    let arm = UrArm::connect(driver_config(&sim), now(start)).unwrap();
    let here = arm.pose();
    let near = offset(&here, 0.05, 0.0, 0.0);
    let line = |from: &Pose, to: &Pose| Motion::Linear {
        from: *from,
        to: *to,
    };
    assert_eq!(arm.check_reachable(&line(&here, &near)), Ok(()));
    let far = offset(&here, 3.0, 0.0, 0.0);
    assert_eq!(
        arm.check_reachable(&line(&far, &near)),
        Err(ArmError::Unreachable(Unreachable::NoSolution))
    );
    let nan = offset(&here, f64::NAN, 0.0, 0.0);
    assert!(matches!(
        arm.check_reachable(&line(&nan, &near)),
        Err(ArmError::InvalidCommand(_))
    ));
    // From a reachable start, a target beyond reach from there is refused too.
    assert!(matches!(
        arm.check_reachable(&line(&near, &far)),
        Err(ArmError::Unreachable(_))
    ));
}
