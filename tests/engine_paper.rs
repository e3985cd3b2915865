//! The paper's two tasks through engine + executor + simulated UR10 and glove, with
//! grammars/assist.grammar, objects.yaml and actions/: pick and place (PP) and pick, pour
//! and place (PPP). Each ends in the expected state with the expected primitive calls.

mod engine_world;

use engine_world::World;
use gazegrammar::drivers::sim::ArmCommand;
use gazegrammar::engine::EventKind;
use gazegrammar::engine::GloveCommand;

/// What each primitive call was, in order, without its values.
fn arm_call_names(world: &World) -> Vec<&'static str> {
    world
        .arm_commands()
        .iter()
        .map(|c| match c {
            ArmCommand::MoveLinear { .. } => "move_linear",
            ArmCommand::RotateTool { .. } => "rotate_tool",
            ArmCommand::Stop { .. } => "stop",
            ArmCommand::ClearFault { .. } => "clear_fault",
        })
        .collect()
}

fn step_actions(world: &World) -> Vec<String> {
    world
        .events
        .iter()
        .filter_map(|e| match &e.kind {
            EventKind::StepStarted { action, .. } => Some(action.clone()),
            _ => None,
        })
        .collect()
}

fn pick_cup(world: &mut World) {
    world.run_for(0.1);
    world.intent_at(1);
    world.settle(20.0);
    assert_eq!(
        world.engine.state(),
        world.state("vessel"),
        "{:#?}",
        world.events
    );
    assert!(world.thing(1).held, "the cup is in the hand");
    assert_eq!(world.engine.held(), Some(world.class("cup")));
}

#[test]
fn pick_and_place() {
    let mut world = World::paper();
    pick_cup(&mut world);
    world.intent_at(3);
    world.settle(20.0);
    assert_eq!(
        world.engine.state(),
        world.state("idle"),
        "{:#?}",
        world.events
    );
    let cup = world.thing(1).clone();
    assert!(!cup.held);
    // Put down at the gazed point on the table, where the palm was when the hand opened.
    assert!(
        (cup.at.coords - nalgebra::Vector3::new(0.5, 0.3, 0.0)).norm() < 1e-3,
        "{:?}",
        cup.at
    );
    assert_eq!(
        arm_call_names(&world),
        ["move_linear"; 6],
        "{:#?}",
        world.arm_commands()
    );
    assert!(matches!(
        world.glove_commands(),
        [GloveCommand::Close { force, .. }, GloveCommand::Open { .. }] if (*force - 0.6).abs() < 1e-12
    ));
    assert_eq!(
        step_actions(&world),
        [
            "reach", "reach", "grasp", "grasp", "grasp", "reach", "reach", "drop", "drop", "drop"
        ]
    );
    // The reach ends with the palm on the target; the approach is 10 cm above it.
    let ArmCommand::MoveLinear { target, .. } = &world.arm_commands()[0] else {
        unreachable!()
    };
    assert!(
        (target.position.coords - nalgebra::Vector3::new(0.7, 0.2, 0.05 + 0.12 + 0.10)).norm()
            < 1e-9
    );
    assert!(world.arm_steady());
}

#[test]
fn pick_pour_place() {
    let mut world = World::paper();
    pick_cup(&mut world);
    world.intent_at(2);
    world.settle(30.0);
    assert_eq!(
        world.engine.state(),
        world.state("vessel"),
        "{:#?}",
        world.events
    );
    assert!(world.thing(1).held);
    world.intent_at(3);
    world.settle(20.0);
    assert_eq!(world.engine.state(), world.state("idle"));
    assert_eq!(
        arm_call_names(&world),
        [
            "move_linear",
            "move_linear",
            "move_linear",
            "move_linear",
            "move_linear",
            "rotate_tool",
            "rotate_tool",
            "move_linear",
            "move_linear",
            "move_linear"
        ]
    );
    let rotations: Vec<_> = world
        .arm_commands()
        .iter()
        .filter_map(|c| match c {
            ArmCommand::RotateTool { rotation, .. } => Some(*rotation),
            _ => None,
        })
        .collect();
    let pour = world.catalog.action("pour").unwrap();
    let tilt = pour.parameters["tilt_rad"].default;
    let tilt_speed = pour.parameters["tilt_speed_rad_s"].default;
    assert_eq!(rotations[0].angle_rad, tilt);
    assert_eq!(
        rotations[0].axis.into_inner(),
        nalgebra::Vector3::new(1.0, 0.0, 0.0)
    );
    assert_eq!(
        rotations[1].axis.into_inner(),
        nalgebra::Vector3::new(-1.0, 0.0, 0.0)
    );
    // The pour held the tilt for 3 s: the two rotations are at least 3 s apart.
    let times: Vec<f64> = world
        .arm_commands()
        .iter()
        .filter_map(|c| match c {
            ArmCommand::RotateTool { time_s, .. } => Some(*time_s),
            _ => None,
        })
        .collect();
    assert!(times[1] - times[0] >= 3.0 + tilt / tilt_speed);
    assert_eq!(world.glove_commands().len(), 2);
    let chosen: Vec<_> = world
        .events
        .iter()
        .filter_map(|e| match &e.kind {
            EventKind::TransitionChosen { span, .. } => Some(span.start_line_col().0),
            _ => None,
        })
        .collect();
    // The grammar lines of the three transitions: grasp a cup, pour, put down.
    assert_eq!(chosen.len(), 3);
    assert!(chosen[0] < chosen[1] && chosen[1] < chosen[2], "{chosen:?}");
}
