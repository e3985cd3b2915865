//! The engine's runtime semantics on the paper's grammar: busy, refusals before a moving
//! transition, grasp failure and slip, action failures reconciled with the glove, e-stop
//! until reset, determinism.

mod engine_world;

use engine_world::World;
use gazegrammar::drivers::sim::ArmCommand;
use gazegrammar::engine::GloveCommand;
use gazegrammar::engine::{
    ArmError, ArmFault, DeviceFault, EventKind, FaultReason, GloveFault, IgnoreReason, Input,
    PlanError, SafetyViolation, StepFailure, Unreachable,
};
use gazegrammar::perception::frames::Point3;
use gazegrammar::perception::grasp::GraspState;

fn ignored(world: &World) -> Vec<IgnoreReason> {
    world
        .events
        .iter()
        .filter_map(|e| match &e.kind {
            EventKind::IntentIgnored { reason } => Some(reason.clone()),
            _ => None,
        })
        .collect()
}

fn faults(world: &World) -> Vec<FaultReason> {
    world
        .events
        .iter()
        .filter_map(|e| match &e.kind {
            EventKind::Fault { reason } => Some(reason.clone()),
            _ => None,
        })
        .collect()
}

#[test]
fn intents_are_ignored_while_a_plan_runs() {
    let mut world = World::paper();
    world.tick();
    world.intent_at(1);
    world.run_for(0.5);
    world.intent_at(2);
    world.intent_at(3);
    assert_eq!(ignored(&world), [IgnoreReason::Busy, IgnoreReason::Busy]);
    world.settle(20.0);
    assert_eq!(world.engine.state(), world.state("vessel"));
}

#[test]
fn an_intent_without_a_transition_changes_nothing() {
    let mut world = World::paper();
    world.tick();
    world.intent_at(2); // the bowl, from idle: declared `ignore`
    world.settle(1.0);
    let idle = world.state("idle");
    assert_eq!(
        ignored(&world),
        [IgnoreReason::NoTransition {
            state: idle,
            declared: true
        }]
    );
    assert_eq!(world.engine.state(), idle);
    assert!(world.arm_commands().is_empty() && world.glove_commands().is_empty());
}

#[test]
fn targets_missing_or_not_finite_move_nothing() {
    let mut world = World::paper();
    world.tick();
    world.intent_at_point(1, None);
    world.intent_at_point(1, Some(Point3::new(f64::NAN, 0.2, 0.05)));
    world.intent_at_point(1, Some(Point3::new(0.7, f64::INFINITY, 0.05)));
    world.settle(1.0);
    let reasons = ignored(&world);
    assert!(matches!(
        reasons[0],
        IgnoreReason::TargetMissing(PlanError::TargetMissing { .. })
    ));
    assert_eq!(
        reasons[1],
        IgnoreReason::TargetMissing(PlanError::TargetNotFinite)
    );
    assert_eq!(
        reasons[2],
        IgnoreReason::TargetMissing(PlanError::TargetNotFinite)
    );
    assert!(world.arm_commands().is_empty() && world.glove_commands().is_empty());
    assert_eq!(world.engine.state(), world.state("idle"));
}

#[test]
fn targets_outside_the_workspace_are_refused_before_the_transition() {
    let mut world = World::paper();
    world.place("cup", 9, Point3::new(1.4, 0.0, 0.05));
    world.place("apple", 10, Point3::new(0.4, 0.7, 0.05)); // in the user's body zone
    world.tick();
    world.intent_at(9);
    world.intent_at(10);
    world.settle(1.0);
    let reasons = ignored(&world);
    assert!(
        matches!(
            reasons[0],
            IgnoreReason::Unsafe(SafetyViolation::OutsideWorkspace { .. })
        ),
        "{reasons:?}"
    );
    assert!(matches!(reasons[1], IgnoreReason::Unsafe(_)), "{reasons:?}");
    assert!(
        !world
            .kinds()
            .iter()
            .any(|k| matches!(k, EventKind::TransitionChosen { .. }))
    );
    assert!(world.arm_commands().is_empty());
}

#[test]
fn unreachable_targets_are_refused_before_the_transition() {
    let catalog = engine_world::catalog();
    let verified = engine_world::assist(&catalog);
    let mut config = engine_world::config();
    config.safety.workspace =
        gazegrammar::engine::Aabb::new(Point3::new(-3.0, -3.0, -1.0), Point3::new(3.0, 3.0, 3.0));
    config.safety.keep_outs.clear();
    let arm = gazegrammar::drivers::sim::SimArm::new(Default::default());
    let glove = gazegrammar::drivers::sim::SimGlove::new(Default::default());
    let mut engine = gazegrammar::engine::Engine::new(verified, config, arm, glove).unwrap();
    engine.head_pose(gazegrammar::engine::HeadPose {
        time_s: 0.0,
        pose: engine_world::head_pose(),
    });
    let cup = catalog.objects.class_by_name("cup").unwrap();
    let observation = gazegrammar::perception::Observation {
        time_s: 0.0,
        gazed: Some(gazegrammar::perception::GazedObject {
            track_id: 1,
            class: cup,
            affordances: catalog.objects.class(cup).unwrap().affordances,
            region: gazegrammar::perception::Region::Right,
            target: Some(Point3::new(1.8, 0.0, 0.1)),
        }),
        intent: true,
        dwell: 1.0,
    };
    let mut events = Vec::new();
    engine
        .handle(&Input::Observation(observation), &mut events)
        .unwrap();
    assert!(
        events.iter().any(|e| e.kind
            == EventKind::IntentIgnored {
                reason: IgnoreReason::Unreachable(ArmError::Unreachable(Unreachable::NoSolution))
            }),
        "{events:?}"
    );
    assert!(engine.arm().inner().commands().is_empty());
}

#[test]
fn closing_on_nothing_fires_the_failure_transition_and_releases() {
    let mut world = World::paper();
    world.tick();
    // The user looks 10 cm beside the cup: the hand closes on nothing.
    world.intent_at_point(1, Some(Point3::new(0.7, 0.3, 0.05)));
    world.settle(20.0);
    assert_eq!(
        world.engine.state(),
        world.state("idle"),
        "{:#?}",
        world.kinds()
    );
    let kinds = world.kinds();
    let recovery = kinds
        .iter()
        .position(|k| matches!(k, EventKind::Recovery { .. }))
        .unwrap();
    let entered_empty = kinds
        .iter()
        .position(|k| {
            **k == EventKind::Entered {
                state: world.state("empty"),
            }
        })
        .unwrap();
    assert!(recovery < entered_empty);
    assert!(matches!(
        world.glove_commands(),
        [GloveCommand::Close { .. }, GloveCommand::Open { .. }]
    ));
    // The release moves no arm: only the three moves of reach and grasp.
    assert_eq!(world.motions(), 3);
}

#[test]
fn a_slip_while_holding_releases_without_moving_the_arm() {
    let mut world = World::paper();
    world.tick();
    world.intent_at(1);
    world.settle(20.0);
    assert_eq!(world.engine.state(), world.state("vessel"));
    let moves = world.motions();
    world.slip();
    world.settle(5.0);
    assert_eq!(world.engine.state(), world.state("idle"));
    assert_eq!(world.motions(), moves);
    assert!(matches!(
        world.glove_commands().last(),
        Some(GloveCommand::Open { .. })
    ));
    assert_eq!(world.engine.glove().truth(), GraspState::Open);
}

#[test]
fn a_protective_stop_mid_reach_stops_and_reconciles() {
    let mut world = World::paper();
    world.tick();
    world.intent_at(1);
    world.run_for(0.6);
    world.arm_faults.trip(ArmFault::ProtectiveStop);
    world.run_for(0.5);
    assert!(!world.engine.is_busy());
    assert!(matches!(
        faults(&world)[..],
        [FaultReason::Step {
            failure: StepFailure::ArmFault(ArmFault::ProtectiveStop),
            ..
        }]
    ));
    assert!(matches!(
        world.arm_commands().last(),
        Some(ArmCommand::Stop { .. })
    ));
    assert_eq!(world.engine.state(), world.state("idle"));
    // The arm stays faulted until an explicit reset: an intent now is refused.
    world.intent_at(1);
    world.run_for(0.1);
    assert_eq!(
        ignored(&world),
        [IgnoreReason::DeviceFault(DeviceFault::Arm(
            ArmFault::ProtectiveStop
        ))]
    );
    assert_eq!(faults(&world).len(), 1);
    world.handle(Input::Reset { time_s: world.now });
    world.intent_at(1);
    world.settle(20.0);
    assert_eq!(world.engine.state(), world.state("vessel"));
}

#[test]
fn a_failure_while_holding_keeps_what_the_glove_holds() {
    let mut world = World::paper();
    world.tick();
    world.intent_at(1);
    // Into the lift of the grasp: the hand holds the cup.
    world.tick_until_step(4);
    world.tick();
    world.arm_faults.trip(ArmFault::ProtectiveStop);
    world.run_for(0.5);
    assert_eq!(faults(&world).len(), 1);
    // The plan failed, the glove holds the cup: the state that matches is `vessel`.
    assert_eq!(
        world.engine.state(),
        world.state("vessel"),
        "{:#?}",
        world.kinds()
    );
    assert_eq!(world.engine.held(), Some(world.class("cup")));
}

#[test]
fn a_glove_fault_mid_close_fails_the_plan_and_stops_the_arm() {
    let mut world = World::paper();
    world.tick();
    world.intent_at(1);
    world.tick_until_step(2);
    world.glove_faults.trip(GloveFault::Actuator);
    world.run_for(1.0);
    let f = faults(&world);
    assert!(
        matches!(
            f[..],
            [FaultReason::Step {
                failure: StepFailure::GloveFault(GloveFault::Actuator),
                ..
            }]
        ),
        "{f:?}"
    );
    assert!(matches!(
        world.arm_commands().last(),
        Some(ArmCommand::Stop { .. })
    ));
    assert!(world.arm_steady());
    world.intent_at(3);
    assert_eq!(
        ignored(&world),
        [IgnoreReason::DeviceFault(DeviceFault::Glove(
            GloveFault::Actuator
        ))]
    );
}

#[test]
fn emergency_stop_halts_until_reset() {
    let mut world = World::paper();
    world.tick();
    world.intent_at(1);
    world.run_for(0.5);
    world.handle(Input::EmergencyStop { time_s: world.now });
    assert!(world.engine.is_halted());
    assert!(matches!(
        world.arm_commands().last(),
        Some(ArmCommand::Stop { .. })
    ));
    let commands = world.arm_commands().len();
    world.run_for(2.0);
    world.intent_at(1);
    world.run_for(2.0);
    assert_eq!(world.arm_commands().len(), commands);
    assert!(world.arm_steady());
    assert_eq!(ignored(&world), [IgnoreReason::Halted]);
    world.handle(Input::Reset { time_s: world.now });
    assert!(!world.engine.is_halted());
    world.intent_at(1);
    world.settle(20.0);
    assert_eq!(world.engine.state(), world.state("vessel"));
}

#[test]
fn same_inputs_same_events() {
    let run = || {
        let mut world = World::paper();
        world.tick();
        world.intent_at(1);
        world.settle(20.0);
        world.intent_at(2);
        world.run_for(2.0);
        world.arm_faults.trip(ArmFault::ProtectiveStop);
        world.run_for(1.0);
        world.handle(Input::Reset { time_s: world.now });
        world.intent_at(3);
        world.settle(20.0);
        (
            world.events.clone(),
            world.arm_commands().to_vec(),
            world.glove_commands().to_vec(),
        )
    };
    let a = run();
    let b = run();
    assert!(a.0.len() > 20);
    assert_eq!(a, b);
}

#[test]
fn dwelling_is_reported_before_the_intent() {
    let mut world = World::paper();
    world.tick();
    let cup = world.class("cup");
    let affordances = world.catalog.objects.class(cup).unwrap().affordances;
    let dwell = gazegrammar::perception::Observation {
        time_s: world.now,
        gazed: Some(gazegrammar::perception::GazedObject {
            track_id: 1,
            class: cup,
            affordances,
            region: gazegrammar::perception::Region::Right,
            target: Some(Point3::new(0.7, 0.2, 0.05)),
        }),
        intent: false,
        dwell: 0.4,
    };
    world.handle(Input::Observation(dwell));
    assert_eq!(
        world.kinds(),
        [&EventKind::Dwell {
            track_id: 1,
            class: cup,
            progress: 0.4
        }]
    );
    assert!(world.arm_commands().is_empty());
}

#[test]
fn a_grammar_that_moves_the_arm_without_an_intent_never_reaches_an_engine() {
    // The engine takes only a verified machine, and the verifier refuses this one (E046).
    let catalog = engine_world::catalog();
    let text = std::fs::read_to_string(engine_world::root().join("grammars/assist.grammar"))
        .unwrap()
        .replace(
            "on grasp_lost from solid, vessel to empty",
            "on grasp_lost from solid, vessel to idle do drop",
        );
    let refused = engine_world::verified_from(&text, &catalog).unwrap_err();
    assert!(!refused.is_input());
    let codes: Vec<&str> = refused.diagnostics().iter().map(|d| d.code).collect();
    assert!(codes.contains(&"E046"), "{refused}");
}

#[test]
fn a_plan_that_finishes_within_one_tick_reports_every_step() {
    // `release(settle_s = 0)`: the glove opens, then a wait of 0 s ends in the same poll as
    // the open and the plan with it; step 2 was once lost with the finished plan.
    let catalog = engine_world::catalog();
    let text = std::fs::read_to_string(engine_world::root().join("grammars/assist.grammar"))
        .unwrap()
        .replace("do release", "do release(settle_s = 0)");
    assert!(text.contains("release(settle_s = 0)"));
    let verified = engine_world::verified_from(&text, &catalog).unwrap();
    let mut world = World::new(verified);
    world.place("cup", 1, Point3::new(0.7, 0.2, 0.05));
    world.tick();
    // The hand closes on nothing beside the cup: the release plan runs.
    world.intent_at_point(1, Some(Point3::new(0.7, 0.3, 0.05)));
    world.settle(20.0);
    let kinds = world.kinds();
    let recovery = kinds
        .iter()
        .position(|k| matches!(k, EventKind::Recovery { .. }))
        .expect("the grasp failure's recovery");
    let done = recovery
        + kinds[recovery..]
            .iter()
            .position(|k| matches!(k, EventKind::PlanFinished { .. }))
            .expect("the release plan finishes");
    let release = &kinds[recovery..done];
    let steps: Vec<(usize, &str)> = release
        .iter()
        .filter_map(|k| match k {
            EventKind::StepStarted { index, action, .. } => Some((*index, action.as_str())),
            _ => None,
        })
        .collect();
    assert_eq!(steps, [(0, "release"), (1, "release")], "{kinds:#?}");
    let finished: Vec<usize> = release
        .iter()
        .filter_map(|k| match k {
            EventKind::StepFinished { index } => Some(*index),
            _ => None,
        })
        .collect();
    assert_eq!(finished, [0, 1]);
    // As the narration and the ROS topics word them.
    let machine = world.engine.machine();
    let words: Vec<String> = release
        .iter()
        .filter(|k| matches!(k, EventKind::StepStarted { .. }))
        .map(|k| k.display(machine).to_string())
        .collect();
    assert_eq!(
        words,
        [
            "step 1: release: glove.open",
            "step 2: release: wait 0.00 s"
        ]
    );
}

#[test]
fn events_are_worded_with_the_names_of_their_states_transitions_and_classes() {
    let mut world = World::paper();
    world.tick();
    world.intent_at(1);
    world.settle(20.0);
    world.intent_at(3); // the table: the cup is put down
    world.settle(20.0);
    world.handle(Input::EmergencyStop { time_s: world.now });
    world.intent_at(1);
    let machine = world.engine.machine();
    let words: Vec<String> = world
        .events
        .iter()
        .map(|e| e.display(machine).to_string())
        .collect();
    let all = words.join("\n");
    assert!(
        all.contains("transition idle (001) -> vessel (111) do reach(gaze), grasp"),
        "{all}"
    );
    assert!(all.contains("dwell on cup #1: 100%"), "{all}");
    assert!(all.contains("step 1: reach: arm.move_linear to ("), "{all}");
    assert!(all.contains("plan done, now vessel (111)"), "{all}");
    assert!(
        all.contains("intent ignored: halted by the emergency stop until a reset"),
        "{all}"
    );
    for text in &words {
        for debug in ["Id(", "{", "}", "Some(", "::"] {
            assert!(!text.contains(debug), "debug text in `{text}`");
        }
    }
}
