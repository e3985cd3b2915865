//! Places on the simulated arm: `grammars/drink.grammar` grasps a cup, then a look at the cup
//! in the hand brings it to `mouth` (a place of `places.yaml` fixed to the tracked head): the
//! arm stops at the place's approach distance in front of the mouth, slowed in the face zone;
//! the place moves with the head; without a head pose the reach is refused before it starts.

mod engine_world;

use engine_world::{World, catalog, face_config, grasp_offset, head_pose, root, verified_from};
use gazegrammar::catalog::PlaceFrame;
use gazegrammar::drivers::sim::{ArmCommand, SimArmConfig, SimGloveConfig};
use gazegrammar::engine::{Arm, EventKind};
use gazegrammar::perception::frames::{Base, Head, Isometry, Point3};
use nalgebra::{Translation3, Vector3};

/// The drinking grammar on an engine whose tool may come to the face.
fn drink() -> World {
    let text = std::fs::read_to_string(root().join("grammars/drink.grammar")).unwrap();
    let verified = verified_from(&text, &catalog()).unwrap_or_else(|e| panic!("{e}"));
    World::with_config(
        verified,
        face_config(),
        SimArmConfig::default(),
        SimGloveConfig::default(),
    )
}

/// The mouth and the point the arm is sent to (short of it), base frame, with `head`.
fn mouth_and_stop(world: &World, head: &Isometry<Head, Base>) -> (Vector3<f64>, Vector3<f64>) {
    let mouth = world
        .catalog
        .place("mouth")
        .expect("places.yaml has the mouth");
    assert_eq!(mouth.frame, PlaceFrame::Head);
    let [x, y, z] = mouth.position_m;
    let [sx, sy, sz] = mouth.target_m();
    (
        head.transform(&Point3::<Head>::new(x, y, z)).coords,
        head.transform(&Point3::<Head>::new(sx, sy, sz)).coords,
    )
}

/// A cup in front of the user, grasped: the machine holds it in `vessel`.
fn holding_a_cup(world: &mut World) {
    world.place("cup", 1, Point3::new(0.55, 0.05, 0.10));
    world.tick();
    world.intent_at(1);
    world.settle(60.0);
    assert_eq!(
        world.engine.state(),
        world.state("vessel"),
        "{:?}",
        world.kinds()
    );
}

#[test]
fn a_held_cup_is_brought_to_the_mouth_and_stops_at_the_approach_distance() {
    let mut world = drink();
    holding_a_cup(&mut world);
    let before = world.events.len();
    world.intent_at(1);
    world.settle(60.0);
    let kinds: Vec<&EventKind> = world.events[before..].iter().map(|e| &e.kind).collect();
    assert!(
        kinds
            .iter()
            .any(|k| matches!(k, EventKind::PlanFinished { .. })),
        "{kinds:?}"
    );
    assert_eq!(world.engine.state(), world.state("vessel"));

    // Where the palm (and so the cup) ended: the place's stop point, its approach distance in
    // front of the mouth, along the approach direction.
    let (mouth, stop) = mouth_and_stop(&world, &head_pose());
    let palm = world.engine.arm().pose().position.coords + grasp_offset();
    assert!((palm - stop).norm() < 2e-3, "palm {palm:?}, stop {stop:?}");
    let approach = world.catalog.place("mouth").unwrap().approach.unwrap();
    assert!(((palm - mouth).norm() - approach.distance_m).abs() < 2e-3);
    // Come from the place's approach direction (head frame, turned into the base frame).
    let direction = head_pose().rotation() * Vector3::from(approach.direction);
    assert!((mouth - palm).normalize().dot(&direction) > 0.999);

    // The face zone's speed held near the face: slowed, and every move that ends in the zone
    // at the zone's speed.
    let limit = world.engine.arm().limits().face_speed_m_s().unwrap();
    let slowed = kinds
        .iter()
        .filter(|k| matches!(k, EventKind::Slowed { .. }))
        .count();
    assert!(slowed >= 1, "not slowed near the face: {kinds:?}");
    let l = world.engine.arm().limits();
    let zone = l.body.unwrap().face_zone.radius_m + l.margins.position_m;
    let body = world.engine.arm().body_at(world.now).unwrap().unwrap();
    // (A move that goes nowhere, as `reach`'s descent with `approach_m = 0`, is no motion.)
    let mut inside = 0;
    let mut last = None;
    for c in world.arm_commands() {
        if let ArmCommand::MoveLinear { target, limits, .. } = c {
            let to = target.position.coords;
            let moves = last.is_none_or(|from: Vector3<f64>| (to - from).norm() > 1e-9);
            if moves && (to - body.face).norm() < zone {
                inside += 1;
                assert!(limits.speed_m_s <= limit, "{c:?}");
            }
            last = Some(to);
        }
    }
    assert!(inside >= 1, "no move ended in the face zone");
}

#[test]
fn the_mouth_moves_with_the_head() {
    let mut world = drink();
    holding_a_cup(&mut world);
    // The user leans 5 cm to their left (base +y) before looking at the cup.
    let moved = Translation3::new(0.0, 0.05, 0.0);
    let head = Isometry::from_isometry(moved * head_pose().iso);
    world.head = Some(head);
    world.intent_at(1);
    world.settle(60.0);
    let (_, stop) = mouth_and_stop(&world, &head);
    let palm = world.engine.arm().pose().position.coords + grasp_offset();
    assert!((palm - stop).norm() < 2e-3, "palm {palm:?}, stop {stop:?}");
}

#[test]
fn without_a_head_pose_the_reach_to_the_mouth_is_refused_before_it_starts() {
    let mut world = drink();
    holding_a_cup(&mut world);
    let commands = world.arm_commands().len();
    world.head = None;
    // Long enough for the last head pose to be stale.
    world.run_for(2.0);
    let before = world.events.len();
    world.intent_at(1);
    world.run_for(1.0);
    let kinds: Vec<&EventKind> = world.events[before..].iter().map(|e| &e.kind).collect();
    assert!(
        kinds
            .iter()
            .any(|k| matches!(k, EventKind::IntentIgnored { .. })),
        "{kinds:?}"
    );
    assert!(
        !kinds
            .iter()
            .any(|k| matches!(k, EventKind::TransitionChosen { .. })),
        "{kinds:?}"
    );
    assert_eq!(world.arm_commands().len(), commands, "the arm moved");
}
