//! The safety layer's path checks of a typical 0.5 m reach on the simulated set-up: today's
//! tool-point check (the TCP's segment against the workspace and keep-outs) next to the
//! whole-arm check (the kinematic twin sampled along the path, every link's capsule against
//! the keep-outs, the safety planes and the user's body, the rotation and range-of-motion
//! limits, the face zone). Thread CPU time (`CLOCK_THREAD_CPUTIME_ID`).

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use gazegrammar::drivers::sim::{SimArm, SimArmConfig};
use gazegrammar::engine::{Arm, EngineConfig, HeadPose, LinearLimits, Motion, Pace, SafeArm};
use gazegrammar::perception::frames::Point3;
use gazegrammar::sim::rig;

fn paths(c: &mut Criterion) {
    let mut arm = SafeArm::new(
        SimArm::new(SimArmConfig::default()),
        EngineConfig::default().safety,
    )
    .unwrap();
    arm.set_head_pose(HeadPose {
        time_s: 0.0,
        pose: rig::head_at_rest(),
    });
    let start = arm.pose();
    let to = start.with_position(Point3::new(0.2, 0.3, 0.32));
    assert!((start.distance(&to) - 0.5).abs() < 0.01, "a 0.5 m reach");
    let motion = Motion::Linear { from: start, to };
    let pace = Pace::Linear(LinearLimits {
        speed_m_s: 0.25,
        acceleration_m_s2: 1.0,
    });
    let limits = arm.limits().clone();
    let state = arm.state();
    let body = arm.body_at(0.0).unwrap();
    let check = arm.path_check(body.as_ref());
    check
        .check(&state, &motion, Some(&pace))
        .expect("the reach is safe");
    c.bench_function("safety/tool_point_0.5m", |b| {
        b.iter_custom(|n| common::cpu_time(n, || limits.check_tool_path(&motion)))
    });
    c.bench_function("safety/whole_arm_0.5m", |b| {
        b.iter_custom(|n| common::cpu_time(n, || check.check(&state, &motion, Some(&pace))))
    });
    let samples = check.samples(&state, &motion).unwrap();
    println!("whole-arm samples of the reach: {}", samples.len());
}

criterion_group!(benches, paths);
criterion_main!(benches);
