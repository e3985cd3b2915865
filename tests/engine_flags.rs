//! Task memory at run time, on `grammars/fruit_bowl.grammar`: a cup is refused until the
//! fruit is in the bowl (the catch-all says so), the flag is set when the drop completes and
//! cleared when the cup is put down, and events and recorded messages name the state with its
//! flags.

mod engine_world;

use engine_world::{World, catalog, root, verified_from};
use gazegrammar::engine::{EventKind, IgnoreReason};
use gazegrammar::machine::{FlagId, Flags};
use gazegrammar::perception::frames::Point3;
use gazegrammar::ros2msg::convert::engine::engine_event;

fn fruit_bowl() -> World {
    let text = std::fs::read_to_string(root().join("grammars/fruit_bowl.grammar"))
        .expect("grammars/fruit_bowl.grammar is readable");
    let verified = verified_from(&text, &catalog()).expect("fruit_bowl verifies");
    let mut world = World::new(verified);
    world.place("cup", 1, Point3::new(0.7, 0.2, 0.05));
    world.place("bowl", 2, Point3::new(0.7, -0.2, 0.035));
    world.place("table", 3, Point3::new(0.5, 0.3, 0.0));
    world.place("apple", 4, Point3::new(0.6, 0.0, 0.04));
    world
}

fn in_bowl() -> Flags {
    Flags(1 << FlagId(0).0)
}

#[test]
fn the_cup_waits_until_the_fruit_is_in_the_bowl() {
    let mut world = fruit_bowl();
    let idle = world.state("idle");
    world.tick();
    world.intent_at(1); // the cup, before the fruit is in: `ignore any other intent`
    world.settle(1.0);
    assert_eq!(
        world.events.iter().find_map(|e| match &e.kind {
            EventKind::IntentIgnored { reason } => Some(reason.clone()),
            _ => None,
        }),
        Some(IgnoreReason::NoTransition {
            state: idle,
            declared: true
        })
    );
    assert_eq!(world.engine.state(), idle);
    assert_eq!(world.engine.flags(), Flags::NONE);

    world.intent_at(4); // the apple
    world.settle(20.0);
    assert_eq!(world.engine.state(), world.state("solid"));
    assert_eq!(
        world.engine.flags(),
        Flags::NONE,
        "set only when the drop completes"
    );
    world.intent_at(2); // into the bowl
    world.settle(20.0);
    assert_eq!(world.engine.state(), idle);
    assert_eq!(world.engine.flags(), in_bowl());
    let machine = world.engine.machine();
    let entered = world
        .events
        .iter()
        .rev()
        .find(|e| matches!(e.kind, EventKind::PlanFinished { .. }))
        .expect("the drop finished");
    assert!(
        matches!(entered.kind, EventKind::PlanFinished { state, flags, .. } if state == idle && flags == in_bowl()),
        "{entered:?}"
    );
    // Recorded messages name the state with its flags.
    let message = engine_event(entered, machine, idle, in_bowl());
    assert_eq!(message.state, "idle [fruit_in_bowl]");
    assert!(
        message.text.ends_with("idle (001) [fruit_in_bowl]"),
        "{}",
        message.text
    );

    world.intent_at(1); // now the cup
    world.settle(20.0);
    assert_eq!(world.engine.state(), world.state("vessel"));
    world.intent_at(3); // put it down on the table: the task starts over
    world.settle(20.0);
    assert_eq!(world.engine.state(), idle);
    assert_eq!(world.engine.flags(), Flags::NONE);
    let last = world
        .events
        .iter()
        .rev()
        .find(|e| matches!(e.kind, EventKind::PlanFinished { .. }));
    assert!(
        last.is_some_and(|e| matches!(e.kind, EventKind::PlanFinished { state, flags, .. } if state == idle && flags == Flags::NONE)),
        "{last:?}"
    );
}
