//! The whole arm and the user's body: a plan whose tool path is clear is still refused, with
//! the link named, when the elbow would cross a keep-out or the user's head; a reach toward the
//! mouth is slowed in the face zone, not refused; a stale head pose stops everything; safety
//! planes, the strapped arm's range of motion and the tool-point speed of a turn are held.

mod engine_world;

use engine_world::World;
use gazegrammar::drivers::sim::{ArmCommand, SimArm, SimArmConfig};
use gazegrammar::engine::links::Link;
use gazegrammar::engine::{
    Aabb, AngularLimits, Arm, ArmError, EventKind, HeadPose, IgnoreReason, KeepOut, LinearLimits,
    Motion, PlaneRestricts, Pose, SafeArm, SafetyLimits, SafetyPlane, SafetyViolation,
    ToolRotation,
};
use gazegrammar::perception::frames::{Base, Head, Isometry, Point3};
use nalgebra::{Isometry3, Translation3, Vector3};

fn limits() -> SafetyLimits {
    engine_world::config().safety
}

fn arm_with(limits: SafetyLimits, head: Isometry<Head, Base>) -> SafeArm<SimArm> {
    let mut arm = SafeArm::new(SimArm::new(SimArmConfig::default()), limits).unwrap();
    arm.set_head_pose(HeadPose {
        time_s: 0.0,
        pose: head,
    });
    arm
}

const SLOW: LinearLimits = LinearLimits {
    speed_m_s: 0.1,
    acceleration_m_s2: 1.0,
};

/// The elbow housing's middle at the joints the twin takes at `pose` (from the start pose).
fn elbow_at(arm: &SafeArm<SimArm>, pose: &Pose) -> Vector3<f64> {
    let model = arm.model();
    let joints = model.solve_near(pose, &arm.joints()).unwrap();
    let frames = model.geometry.frames(&joints);
    let capsules = gazegrammar::engine::links::capsules(&model.geometry, &frames, &model.tcp);
    let elbow = capsules[Link::ALL.iter().position(|l| *l == Link::Elbow).unwrap()];
    (elbow.a + elbow.b) / 2.0
}

/// A reach whose tool path is clear of a keep-out box that sits on the elbow's way: refused
/// before the transition is chosen, with the link named, and nothing reaches the arm.
#[test]
fn an_elbow_that_would_cross_a_keep_out_is_refused_with_the_link_named() {
    let cup_at = Point3::new(0.6, 0.2, 0.05);
    let probe = arm_with(limits(), engine_world::head_pose());
    let start = probe.pose();
    // Where the reach's first step ends: 10 cm above the cup, the TCP 12 cm above the palm.
    let above = start.with_position(Point3::new(cup_at.x(), cup_at.y(), cup_at.z() + 0.22));
    let elbow = elbow_at(&probe, &above);
    let zone = Aabb::new(
        Point3::from_vector(elbow - Vector3::repeat(0.03)),
        Point3::from_vector(elbow + Vector3::repeat(0.03)),
    );
    let mut config = engine_world::config();
    config.safety.keep_outs.push(KeepOut {
        name: "lamp".to_string(),
        zone,
    });
    // The tool's own path is clear of it: only the whole-arm check can see the lamp.
    let tool_only = Motion::Linear {
        from: start,
        to: above,
    };
    assert_eq!(config.safety.check_tool_path(&tool_only), Ok(()));
    let mut world = World::assist_with(config);
    world.place("cup", 1, cup_at);
    world.tick();
    world.intent_at(1);
    world.run_for(0.5);
    let refusal = world.kinds().into_iter().find_map(|k| match k {
        EventKind::IntentIgnored {
            reason: IgnoreReason::Unsafe(v),
        } => Some(v),
        _ => None,
    });
    match refusal {
        Some(SafetyViolation::TooClose { link, hazard, .. }) => {
            assert!(
                ["upper arm", "elbow", "forearm"].contains(link),
                "named {link}"
            );
            assert_eq!(hazard, "the keep-out zone `lamp`");
        }
        other => panic!("not refused for the elbow: {other:?}"),
    }
    assert!(
        !world
            .kinds()
            .iter()
            .any(|k| matches!(k, EventKind::TransitionChosen { .. }))
    );
    assert!(world.arm_commands().is_empty());
}

/// The same move with the user's head (placed by the head pose) where the elbow passes.
#[test]
fn an_elbow_that_would_hit_the_users_head_is_refused_with_the_link_named() {
    let probe = arm_with(limits(), engine_world::head_pose());
    let start = probe.pose();
    let to = start.with_position(Point3::new(0.6, 0.2, 0.27));
    let elbow = elbow_at(&probe, &to);
    // A head 12 cm from the elbow's housing (its ball has a 12 cm radius), torso and neck
    // out of the way: only the head can refuse the move.
    let mut limits = limits();
    let body = limits.body.as_mut().unwrap();
    body.neck_radius_m = 0.001;
    body.torso = gazegrammar::engine::capsule::Capsule::new(
        Vector3::new(-3.0, 3.0, -1.0),
        Vector3::new(-3.0, 3.0, -0.5),
        0.1,
    );
    let head_centre = elbow + Vector3::new(0.0, 0.0, 0.16);
    let head: Isometry<Head, Base> = Isometry::from_isometry(Isometry3::from_parts(
        Translation3::from(head_centre - body.head.centre_m),
        nalgebra::UnitQuaternion::identity(),
    ));
    let mut arm = arm_with(limits, head);
    let motion = Motion::Linear { from: start, to };
    assert_eq!(arm.limits().check_tool_path(&motion), Ok(()));
    match arm.move_linear(0.0, &to, &SLOW) {
        Err(ArmError::Refused(SafetyViolation::TooClose { link, hazard, .. })) => {
            assert!(["upper arm", "elbow", "forearm"].contains(&link), "{link}");
            assert_eq!(hazard, "the user's head");
        }
        other => panic!("not refused for the head: {other:?}"),
    }
    assert!(arm.inner().commands().is_empty());
}

/// A world where the tool may come to the face: no keep-out boxes (the body model guards the
/// user), a workspace that reaches the head.
fn face_world() -> World {
    World::assist_with(engine_world::face_config())
}

/// The user's mouth in the base frame (the face zone's centre).
fn mouth() -> Vector3<f64> {
    let arm = arm_with(limits(), engine_world::head_pose());
    arm.body_at(0.0).unwrap().unwrap().face
}

#[test]
fn a_reach_toward_the_mouth_is_slowed_in_the_face_zone_not_refused() {
    let mut world = face_world();
    // Something held up 25 cm from the mouth (to the user's right, in front): the palm goes
    // there, the wrist 12 cm above it.
    let palm = mouth() + Vector3::new(-0.15, -0.2, -0.12);
    world.place("cup", 1, Point3::from_vector(palm));
    world.tick();
    world.intent_at(1);
    world.settle(60.0);
    let kinds = world.kinds();
    assert!(
        kinds
            .iter()
            .any(|k| matches!(k, EventKind::TransitionChosen { .. })),
        "{kinds:?}"
    );
    let slowed: Vec<_> = kinds
        .iter()
        .filter_map(|k| match k {
            EventKind::Slowed {
                speed, requested, ..
            } => Some((*speed, *requested)),
            _ => None,
        })
        .collect();
    let limit = world.engine.arm().limits().face_speed_m_s().unwrap();
    assert!(!slowed.is_empty(), "nothing slowed: {kinds:?}");
    for (speed, requested) in &slowed {
        assert!(*speed <= limit && speed < requested, "{speed} {requested}");
    }
    // Every move the arm was given that ends within the zone is at the zone's speed.
    let l = world.engine.arm().limits();
    let zone = l.body.unwrap().face_zone.radius_m + l.margins.position_m;
    let mut inside = 0;
    for c in world.arm_commands() {
        if let ArmCommand::MoveLinear { target, limits, .. } = c
            && (target.position.coords - mouth()).norm() < zone
        {
            inside += 1;
            assert!(limits.speed_m_s <= limit, "{c:?}");
        }
    }
    assert!(inside >= 1, "no move ended in the zone");
    // The plan ran to its end: the reach and the grasp's lift.
    assert!(
        kinds
            .iter()
            .any(|k| matches!(k, EventKind::PlanFinished { .. })),
        "{kinds:?}"
    );
}

#[test]
fn a_direct_command_into_the_face_zone_above_its_speed_is_refused() {
    let mut l = limits();
    l.keep_outs.clear();
    l.workspace = Aabb::new(Point3::new(-1.5, -1.5, 0.05), Point3::new(1.5, 1.5, 1.5));
    let mut arm = arm_with(l, engine_world::head_pose());
    let to = arm.pose().with_position(Point3::from_vector(
        mouth() + Vector3::new(-0.15, -0.2, 0.0),
    ));
    let fast = LinearLimits {
        speed_m_s: 0.25,
        acceleration_m_s2: 1.0,
    };
    assert!(matches!(
        arm.move_linear(0.0, &to, &fast),
        Err(ArmError::Refused(SafetyViolation::FaceZoneSpeed { .. }))
    ));
    assert!(arm.inner().commands().is_empty());
}

#[test]
fn a_stale_or_missing_head_pose_refuses_motion_and_stops_a_running_one() {
    let l = limits();
    let max_age = l.body.unwrap().head_pose_max_age_s;
    let mut arm = SafeArm::new(SimArm::new(SimArmConfig::default()), l).unwrap();
    let to = arm.pose().with_position(Point3::new(0.6, 0.1, 0.35));
    assert_eq!(
        arm.move_linear(0.0, &to, &SLOW),
        Err(ArmError::Refused(SafetyViolation::NoHeadPose))
    );
    arm.set_head_pose(HeadPose {
        time_s: 0.0,
        pose: engine_world::head_pose(),
    });
    assert!(matches!(
        arm.move_linear(max_age * 2.0, &to, &SLOW),
        Err(ArmError::Refused(SafetyViolation::HeadPoseStale { .. }))
    ));
    assert!(arm.inner().commands().is_empty());
    // Fresh: it moves; then the head track goes quiet and the next poll stops the arm.
    arm.move_linear(0.0, &to, &SLOW).unwrap();
    assert_eq!(
        arm.poll(max_age / 2.0).unwrap(),
        gazegrammar::engine::ArmStatus::Moving
    );
    assert!(matches!(
        arm.poll(max_age * 1.5),
        Err(ArmError::Refused(SafetyViolation::HeadPoseStale { .. }))
    ));
    assert!(matches!(
        arm.inner().commands().last(),
        Some(ArmCommand::Stop { .. })
    ));
}

#[test]
fn the_tool_and_elbow_stay_behind_safety_planes() {
    let mut l = limits();
    // A wall 0.45 m along x: the tool may not go past it.
    l.planes.push(SafetyPlane {
        name: "wall".to_string(),
        point: Point3::new(0.75, 0.0, 0.0),
        normal: -Vector3::x_axis(),
        restricts: PlaneRestricts::Tool,
    });
    let mut arm = arm_with(l.clone(), engine_world::head_pose());
    let past = arm.pose().with_position(Point3::new(0.72, 0.0, 0.35));
    assert_eq!(
        arm.move_linear(0.0, &past, &SLOW),
        Err(ArmError::Refused(SafetyViolation::BeyondPlane {
            link: "cuff",
            plane: "wall".to_string()
        }))
    );
    // A ceiling over the elbow (at start it is 0.74 m up): tool-only planes do not see it,
    // tool-and-elbow planes do.
    for (restricts, refused) in [
        (PlaneRestricts::Tool, false),
        (PlaneRestricts::ToolAndElbow, true),
    ] {
        let mut l = limits();
        l.planes.push(SafetyPlane {
            name: "ceiling".to_string(),
            point: Point3::new(0.0, 0.0, 0.80),
            normal: -Vector3::z_axis(),
            restricts,
        });
        let mut arm = arm_with(l, engine_world::head_pose());
        let to = arm.pose().with_position(Point3::new(0.6, 0.1, 0.35));
        let result = arm.move_linear(0.0, &to, &SLOW);
        assert_eq!(
            matches!(
                result,
                Err(ArmError::Refused(SafetyViolation::BeyondPlane {
                    link: "elbow",
                    ..
                }))
            ),
            refused,
            "{restricts:?}: {result:?}"
        );
    }
}

#[test]
fn the_strapped_arm_stays_within_its_range_of_motion() {
    let mut l = limits();
    let body = l.body.as_mut().unwrap();
    body.arm.lean_m = 0.0;
    let [_, reach] = body.arm.reach_m();
    let shoulder = body.arm.shoulder;
    let mut arm = arm_with(l, engine_world::head_pose());
    // Straight out from the shoulder, 5 cm beyond the arm's reach.
    let start = arm.pose().position;
    let away = (start.coords - shoulder.coords).normalize();
    let far = arm
        .pose()
        .with_position(Point3::from_vector(shoulder.coords + away * (reach + 0.05)));
    assert!(matches!(
        arm.move_linear(0.0, &far, &SLOW),
        Err(ArmError::Refused(SafetyViolation::UserElbow { .. }))
    ));
    // The forearm turned past its range (pronation beyond 2.45 rad): the turn is refused
    // before the tilt limit (raised here) would be.
    let mut l = limits();
    l.rotation.max_tilt_rad = 3.0;
    let mut arm = arm_with(l, engine_world::head_pose());
    let turn = ToolRotation {
        pivot_m: Vector3::zeros(),
        axis: Vector3::x_axis(),
        angle_rad: 2.6,
    };
    let slow = AngularLimits {
        speed_rad_s: 0.5,
        acceleration_rad_s2: 1.0,
    };
    assert!(matches!(
        arm.rotate_tool(0.0, &turn, &slow),
        Err(ArmError::Refused(SafetyViolation::ForearmRotation { .. }))
    ));
    assert!(arm.inner().commands().is_empty());
}

#[test]
fn every_point_of_the_tool_is_held_to_the_linear_limit_while_it_turns() {
    let l = limits();
    let mut arm = arm_with(l.clone(), engine_world::head_pose());
    // Pivot 0.2 m below the TCP, tool reach 0.2 m: points up to 0.4 m from the axis. At
    // 1.4 rad/s (within the angular limit of 1.5) they would move at 0.56 m/s > 0.5.
    let turn = ToolRotation {
        pivot_m: Vector3::new(0.0, 0.0, 0.2),
        axis: Vector3::x_axis(),
        angle_rad: 0.3,
    };
    let fast = AngularLimits {
        speed_rad_s: 1.4,
        acceleration_rad_s2: 1.0,
    };
    assert!(fast.speed_rad_s <= l.max_angular_speed_rad_s);
    match arm.rotate_tool(0.0, &turn, &fast) {
        Err(ArmError::Refused(SafetyViolation::ToolPointSpeed {
            speed_m_s,
            limit_m_s,
        })) => {
            assert!((speed_m_s - 0.56).abs() < 1e-9 && limit_m_s == 0.5);
        }
        other => panic!("{other:?}"),
    }
    let ok = AngularLimits {
        speed_rad_s: 1.2,
        ..fast
    };
    arm.rotate_tool(0.0, &turn, &ok).unwrap();
}

/// An action of three `arm.rotate_tool` steps of 3 rad each never runs: the grammar that
/// calls it is refused by verification (E051, E052), so no engine is built from it; and the
/// engine refuses a plan that breaks its set-up's rotation limits before the transition is
/// chosen (the pour's 1.57 rad against a 1.2 rad tilt limit), with nothing sent to the arm.
#[test]
fn three_turns_of_three_radians_are_refused_before_the_transition() {
    let root = engine_world::root();
    let objects = gazegrammar::grammar::SourceFile::read(root.join("objects.yaml")).unwrap();
    let mut actions: Vec<_> = ["drop", "grasp", "pour", "release", "reach"]
        .iter()
        .map(|n| {
            gazegrammar::grammar::SourceFile::read(root.join("actions").join(format!("{n}.yaml")))
                .unwrap()
        })
        .collect();
    let turn = "  - arm.rotate_tool: { axis: [1, 0, 0], angle_rad: 3.0, speed_rad_s: 0.5 }\n";
    actions.push(gazegrammar::grammar::SourceFile::new(
        "twist.yaml",
        format!(
            "summary: Three turns of the wrist.\nsteps:\n{turn}{turn}{turn}requires: {{}}\nchanges: {{}}\n"
        ),
    ));
    let catalog = gazegrammar::catalog::Catalog::from_sources(objects, actions).unwrap();
    let text = std::fs::read_to_string(root.join("grammars/assist.grammar"))
        .unwrap()
        .replace("do reach(gaze), pour", "do reach(gaze), twist");
    let refused = engine_world::verified_from(&text, &catalog)
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(
        refused.contains("E051") && refused.contains("E052"),
        "{refused}"
    );

    let mut config = engine_world::config();
    config.safety.rotation.max_tilt_rad = 1.2;
    let mut world = World::assist_with(config);
    world.place("cup", 1, Point3::new(0.6, 0.15, 0.05));
    world.place("bowl", 2, Point3::new(0.6, -0.15, 0.035));
    world.tick();
    world.intent_at(1);
    world.settle(20.0);
    let commands = world.arm_commands().len();
    let chosen = |w: &World| {
        w.kinds()
            .iter()
            .filter(|k| matches!(k, EventKind::TransitionChosen { .. }))
            .count()
    };
    assert_eq!(chosen(&world), 1, "the grasp runs");
    world.intent_at(2);
    world.settle(20.0);
    assert_eq!(
        chosen(&world),
        1,
        "the pour is not chosen: {:?}",
        world.kinds()
    );
    assert!(
        world.kinds().iter().any(|k| matches!(
            k,
            EventKind::IntentIgnored {
                reason: IgnoreReason::Unsafe(SafetyViolation::ToolTilt { .. })
            }
        )),
        "{:?}",
        world.kinds()
    );
    assert_eq!(
        world.arm_commands().len(),
        commands,
        "nothing more reached the arm"
    );
}
