//! The faults matrix (issue 16): during a reach on `ursim`, each fault — an RTDE stall, a
//! dropped link, garbage, a protective stop, a lost script link, a lost dashboard, the driver
//! frozen (SIGSTOP) or killed (SIGKILL), the glove's link lost or garbled, the head pose gone
//! stale — brings the arm to rest (as PyPI `ur-rtde`'s `RTDEReceiveInterface` sees it) short
//! of where it was going, stops the glove, leaves the engine idle and
//! agreeing with the glove, names the cause in an event (for a killed driver: in the
//! controller's log), and loses nothing of the recording.

mod common;
mod faults_matrix;

use faults_matrix::{Row, run_row};

fn check(row: Row) {
    let python = common::peers::python(&["rtde_receive"]);
    let o = run_row(&python, row, 0);
    let to_rest = o
        .to_rest_s()
        .unwrap_or_else(|| panic!("{row:?}: the arm never came to rest: {o:?}"));
    // How soon is a figure, printed here and measured by `benches/ur_faults.rs`; the test
    // asserts that the arm came to rest well short of where it was going.
    eprintln!(
        "{row:?}: {:.3} m/s at the fault, at rest {to_rest:.3} s later (bound {:.3} s), \
         {:.3} m short of the reach's target",
        o.speed_m_s,
        o.bound_s(),
        o.short_of_target_m
    );
    assert!(
        o.speed_m_s > 0.02,
        "{row:?}: the arm was moving at the fault: {o:?}"
    );
    assert!(
        o.short_of_target_m > 0.05,
        "{row:?}: the arm stopped short of the reach's target: {o:?}"
    );
    assert!(
        o.cause.contains(row.cause()),
        "{row:?}: the cause {:?} is named: {}",
        row.cause(),
        o.cause
    );
    assert!(
        o.reconciled,
        "{row:?}: idle and agreeing with the glove: {:?}",
        o.events
    );
    assert!(
        o.glove_stopped,
        "{row:?}: the glove stopped: {:?}",
        o.events
    );
    if let Some(recorded) = &o.recorded {
        assert_eq!(
            recorded, &o.events,
            "{row:?}: every event is in the recording"
        );
        assert!(
            recorded.iter().any(|k| k == "Fault"),
            "{row:?}: {recorded:?}"
        );
    }
}

/// The child process of the frozen and killed rows (a no-op unless the parent started it).
#[test]
fn the_driver_process_for_the_frozen_and_killed_rows() {
    faults_matrix::child_main();
}

#[test]
fn rtde_stall() {
    check(Row::RtdeStall);
}

#[test]
fn dropped_connections() {
    check(Row::Drop);
}

#[test]
fn rtde_garbage() {
    check(Row::Garbage);
}

#[test]
fn protective_stop_mid_move() {
    check(Row::ProtectiveStop);
}

#[test]
fn script_link_lost() {
    check(Row::ScriptLinkLost);
}

#[test]
fn dashboard_lost() {
    check(Row::DashboardLost);
}

#[test]
fn driver_frozen() {
    check(Row::DriverFrozen);
}

#[test]
fn driver_killed() {
    check(Row::DriverKilled);
}

#[test]
fn glove_link_lost() {
    check(Row::GloveLinkLost);
}

#[test]
fn glove_garbage() {
    check(Row::GloveGarbage);
}

#[test]
fn stale_head_pose_mid_plan() {
    check(Row::StaleHeadPose);
}
