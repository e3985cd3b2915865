//! The glove in every stop and a grasp lost during a plan (issue 16, points 3 and 4), in the
//! engine on the simulated UR10 and glove: an emergency stop and a fault stop the glove where
//! it is (or open it, as configured) with an event naming why; a cup that slips while it is
//! carried or poured stops the plan at once, and `grasp_lost` fires as between plans.

mod engine_world;

use engine_world::World;
use gazegrammar::drivers::sim::ArmCommand;
use gazegrammar::engine::{
    ArmFault, EventKind, Glove, GloveCommand, GloveStatus, GloveStop, Input, Primitive, StopCause,
};

/// Picks the cup up (the state is `vessel`).
fn holding_the_cup() -> World {
    let mut world = World::paper();
    world.tick();
    world.intent_at(1);
    world.settle(20.0);
    assert_eq!(world.engine.state(), world.state("vessel"));
    world
}

fn started(world: &World, primitive: fn(&Primitive) -> bool) -> usize {
    world
        .kinds()
        .iter()
        .filter(|k| matches!(k, EventKind::StepStarted { primitive: p, .. } if primitive(p)))
        .count()
}

/// Ticks until a step of the running plan matching `primitive` has moved for `seconds`.
fn into_step(world: &mut World, primitive: fn(&Primitive) -> bool, seconds: f64) {
    let before = started(world, primitive);
    for _ in 0..2000 {
        world.tick();
        if started(world, primitive) > before {
            world.run_for(seconds);
            return;
        }
    }
    panic!("no such step: {:#?}", world.kinds());
}

/// A slip during the plan of an intent at `track_id`, in the first step matching `primitive`:
/// the plan stops at once, the arm with it, `grasp_lost` takes the hand to `idle`.
fn slip_during(track_id: u64, primitive: fn(&Primitive) -> bool) {
    let mut world = holding_the_cup();
    let first = world.events.len();
    world.intent_at(track_id);
    into_step(&mut world, primitive, 0.3);
    let commands = world.arm_commands().len();
    world.slip();
    world.run_for(0.3);
    let kinds: Vec<&EventKind> = world.events[first..].iter().map(|e| &e.kind).collect();
    let lost = kinds
        .iter()
        .position(|k| matches!(k, EventKind::GraspLostDuringPlan { .. }))
        .unwrap_or_else(|| panic!("the slip stopped the plan: {kinds:#?}"));
    assert!(
        matches!(kinds.get(lost + 1), Some(EventKind::Recovery { .. })),
        "grasp_lost fires next: {kinds:#?}"
    );
    assert!(
        world.arm_commands()[commands..]
            .iter()
            .any(|c| matches!(c, ArmCommand::Stop { .. })),
        "the arm was told to stop"
    );
    assert!(
        !kinds
            .iter()
            .any(|k| matches!(k, EventKind::PlanFinished { .. })),
        "the plan never finished: {kinds:#?}"
    );
    world.settle(5.0);
    assert!(world.arm_steady());
    assert_eq!(world.engine.state(), world.state("idle"));
    assert!(matches!(
        world.glove_commands().last(),
        Some(GloveCommand::Open { .. })
    ));
    // Nothing of the dropped plan moved the arm again.
    let moves_after = world.arm_commands()[commands..]
        .iter()
        .filter(|c| {
            matches!(
                c,
                ArmCommand::MoveLinear { .. } | ArmCommand::RotateTool { .. }
            )
        })
        .count();
    assert_eq!(moves_after, 0);
}

#[test]
fn a_cup_that_slips_while_carried_stops_the_plan_at_once() {
    // Towards the table to put it down: the reach carries the cup.
    slip_during(3, |p| matches!(p, Primitive::MoveLinear { .. }));
}

#[test]
fn a_cup_that_slips_while_poured_stops_the_pour_at_once() {
    slip_during(2, |p| matches!(p, Primitive::RotateTool { .. }));
}

#[test]
fn a_hand_closed_on_nothing_stops_the_lift() {
    let mut world = World::paper();
    world.tick();
    // Beside the cup: the glove closes on nothing, and the lift after it carries nothing.
    world.intent_at_point(
        1,
        Some(gazegrammar::perception::frames::Point3::new(0.7, 0.3, 0.05)),
    );
    world.settle(20.0);
    let kinds = world.kinds();
    let lost = kinds
        .iter()
        .position(|k| matches!(k, EventKind::GraspLostDuringPlan { index: 4, .. }))
        .unwrap_or_else(|| panic!("the lift was stopped: {kinds:#?}"));
    // As between plans: the plan's state first, then `grasp_lost` from it.
    assert_eq!(
        kinds[lost + 1],
        &EventKind::Entered {
            state: world.state("vessel")
        }
    );
    assert!(matches!(kinds[lost + 2], EventKind::Recovery { .. }));
    assert_eq!(world.engine.state(), world.state("idle"));
}

#[test]
fn an_emergency_stop_holds_a_closing_glove_where_it_is() {
    let mut world = World::paper();
    world.tick();
    world.intent_at(1);
    world.tick_until_step(2);
    world.run_for(0.1);
    assert_eq!(world.engine.glove().status(), GloveStatus::Moving);
    world.handle(Input::EmergencyStop { time_s: world.now });
    let kinds = world.kinds();
    let halted = kinds.iter().position(|k| **k == EventKind::Halted).unwrap();
    assert_eq!(
        kinds[halted + 1],
        &EventKind::GloveStopped {
            how: GloveStop::Hold,
            cause: StopCause::EmergencyStop
        }
    );
    assert!(matches!(
        world.glove_commands().last(),
        Some(GloveCommand::Hold { .. })
    ));
    world.run_for(0.3);
    assert_eq!(
        world.engine.glove().status(),
        GloveStatus::Still,
        "the fingers stopped"
    );
}

#[test]
fn a_fault_stops_the_glove_too_open_when_so_configured() {
    for how in [GloveStop::Hold, GloveStop::Open] {
        let mut world = World::paper_configured(|c| c.glove_on_stop = how);
        world.tick();
        world.intent_at(1);
        world.tick_until_step(2);
        world.run_for(0.1);
        world.arm_faults.trip(ArmFault::ProtectiveStop);
        world.run_for(0.1);
        let kinds = world.kinds();
        let fault = kinds
            .iter()
            .position(|k| matches!(k, EventKind::Fault { .. }))
            .unwrap();
        assert_eq!(
            kinds[fault + 1],
            &EventKind::GloveStopped {
                how,
                cause: StopCause::Fault
            }
        );
        let expected = match how {
            GloveStop::Hold => matches!(
                world.glove_commands().last(),
                Some(GloveCommand::Hold { .. })
            ),
            GloveStop::Open => matches!(
                world.glove_commands().last(),
                Some(GloveCommand::Open { .. })
            ),
        };
        assert!(expected, "{how:?}: {:?}", world.glove_commands());
    }
}
