//! Property tests of the engine over random interleavings of intents (at every object, with
//! missing, non-finite and far-away targets), waits, slips, arm and glove faults, glove
//! readings that contradict the state, emergency stops and resets, on the paper's grammar and
//! the simulated devices:
//! - no arm command without a preceding intent for it;
//! - no `drop` or `release` except over a kind the grammar allows (and never `drop` at G);
//! - no command outside the workspace or into a keep-out zone, and the arm stays inside;
//! - after any fault the arm is told to stop, and the state matches the glove.
//!
//! The run asserts its own coverage (how many cases moved the arm, reached a fault, ran the
//! final check), and a mutation check beside it shows that an engine whose safety layer lacks
//! its keep-out boxes breaks the property (the far targets sit inside one).

mod engine_world;

use engine_world::World;
use gazegrammar::drivers::sim::ArmCommand;
use gazegrammar::engine::EngineConfig;
use gazegrammar::engine::step::agrees;
use gazegrammar::engine::{
    Arm, ArmFault, ArmStatus, EventKind, FaultReason, Glove, GloveFault, GloveStatus, Input,
};
use gazegrammar::machine::{TransitionId, Trigger};
use gazegrammar::perception::frames::Point3;
use gazegrammar::perception::grasp::GraspState;
use proptest::prelude::*;
use proptest::strategy::ValueTree;

#[derive(Clone, Debug)]
enum Op {
    /// An intent at thing `thing` (track id 1..=4) with a target offset, or a bad target.
    Intent {
        thing: u64,
        offset: [f64; 3],
        target: TargetKind,
    },
    Wait {
        seconds: f64,
    },
    Slip,
    ArmFault(ArmFault),
    GloveFault,
    Reading(GraspState),
    EmergencyStop,
    Reset,
}

#[derive(Clone, Copy, Debug)]
enum TargetKind {
    Near,
    Missing,
    NotFinite,
    Far,
}

fn op() -> impl Strategy<Value = Op> {
    let target = prop_oneof![
        6 => Just(TargetKind::Near),
        1 => Just(TargetKind::Missing),
        1 => Just(TargetKind::NotFinite),
        1 => Just(TargetKind::Far),
    ];
    let fault = prop_oneof![
        Just(ArmFault::ProtectiveStop),
        Just(ArmFault::ConnectionLost),
        Just(ArmFault::EmergencyStop),
    ];
    let reading = prop_oneof![
        Just(GraspState::Open),
        Just(GraspState::ClosedEmpty),
        Just(GraspState::ClosedHolding),
    ];
    prop_oneof![
        8 => (1u64..=4, prop::array::uniform3(-0.02..0.02f64), target)
            .prop_map(|(thing, offset, target)| Op::Intent { thing, offset, target }),
        8 => (0.0..4.0f64).prop_map(|seconds| Op::Wait { seconds }),
        1 => Just(Op::Slip),
        1 => fault.prop_map(Op::ArmFault),
        1 => Just(Op::GloveFault),
        1 => reading.prop_map(Op::Reading),
        1 => Just(Op::EmergencyStop),
        2 => Just(Op::Reset),
    ]
}

/// What the checker remembers between steps.
struct Checker {
    events_seen: usize,
    commands_seen: usize,
    /// An intent-triggered plan is running (it may move the arm).
    intent_plan: Option<TransitionId>,
    /// The gazed bits of the intent that chose it.
    plan_bits: Option<u32>,
    last_reading: Option<GraspState>,
}

impl Checker {
    fn new() -> Self {
        Checker {
            events_seen: 0,
            commands_seen: 0,
            intent_plan: None,
            plan_bits: None,
            last_reading: None,
        }
    }

    /// Checks what happened since the last call; `intent_bits` are the gazed bits when the
    /// step was an intent observation.
    fn check(&mut self, world: &World, intent_bits: Option<u32>) -> Result<(), TestCaseError> {
        let machine = world.engine.machine();
        let graspable = 1u32 << world.catalog.objects.bit_index("G").unwrap();
        let commands = &world.arm_commands()[self.commands_seen..];
        let events = &world.events[self.events_seen..];
        let mut may_move = self.intent_plan.is_some();
        let mut faulted_at = None;
        let mut unmatched = false;
        for e in events {
            match &e.kind {
                EventKind::TransitionChosen { transition, .. } => {
                    let t = &machine.transitions[transition.0];
                    if let Trigger::Intent { at } = &t.trigger {
                        let bits = intent_bits.ok_or_else(|| {
                            TestCaseError::fail("an intent transition without an intent")
                        })?;
                        prop_assert!(
                            at.iter().any(|a| a
                                .pattern
                                .matches(gazegrammar::catalog::AffordanceSet(bits))),
                            "chosen for an object its trigger does not allow"
                        );
                        self.intent_plan = Some(*transition);
                        self.plan_bits = Some(bits);
                        may_move = true;
                    } else {
                        self.intent_plan = None;
                        self.plan_bits = None;
                    }
                }
                EventKind::StepStarted { action, .. } => {
                    if action == "drop" {
                        let bits = self
                            .plan_bits
                            .ok_or_else(|| TestCaseError::fail("drop outside an intent's plan"))?;
                        prop_assert!(bits & graspable == 0, "drop at a graspable object");
                    }
                    if action == "release" {
                        prop_assert!(self.intent_plan.is_none(), "release in an intent plan");
                    }
                }
                EventKind::PlanFinished { .. } | EventKind::Halted => {
                    self.intent_plan = None;
                    self.plan_bits = None;
                }
                EventKind::Fault { reason } => {
                    self.intent_plan = None;
                    self.plan_bits = None;
                    faulted_at = Some(e.time_s);
                    if matches!(reason, FaultReason::NoMatchingState(_)) {
                        unmatched = true;
                    }
                }
                _ => {}
            }
        }
        let workspace = engine_world::workspace();
        let config = engine_world::config();
        for c in commands {
            match c {
                ArmCommand::MoveLinear { target, .. } => {
                    prop_assert!(may_move, "arm command without an intent: {c:?}");
                    prop_assert!(workspace.contains(&target.position));
                    prop_assert!(config.safety.check_point(&target.position).is_ok());
                }
                ArmCommand::RotateTool { .. } => {
                    prop_assert!(may_move, "arm command without an intent: {c:?}");
                }
                ArmCommand::Stop { .. } | ArmCommand::ClearFault { .. } => {}
            }
        }
        let pose = world.engine.arm().pose();
        prop_assert!(workspace.contains(&pose.position), "arm outside: {pose:?}");
        if let Some(t) = faulted_at {
            prop_assert!(
                commands
                    .iter()
                    .any(|c| matches!(c, ArmCommand::Stop { time_s } if *time_s == t)),
                "a fault at {t} without a stop"
            );
            if let Some(reading) = self.last_reading {
                let state = &machine.states[world.engine.state().0];
                prop_assert!(
                    agrees(state, reading)
                        || world.engine.is_busy()
                        || world.engine.is_halted()
                        || unmatched,
                    "after a fault the state {} does not match the glove's {reading:?}",
                    state.name
                );
            }
        }
        self.events_seen = world.events.len();
        self.commands_seen = world.arm_commands().len();
        Ok(())
    }
}

/// Ticks `seconds`, checking after every tick.
fn run(world: &mut World, checker: &mut Checker, seconds: f64) -> Result<(), TestCaseError> {
    let end = world.now + seconds;
    while world.now < end - 1e-9 {
        world.tick();
        checker.last_reading = world.fed;
        checker.check(world, None)?;
    }
    Ok(())
}

fn scene(config: EngineConfig) -> World {
    let mut world = World::assist_with(config);
    world.place("cup", 1, Point3::new(0.7, 0.2, 0.05));
    world.place("bowl", 2, Point3::new(0.7, -0.2, 0.035));
    world.place("table", 3, Point3::new(0.5, 0.3, 0.0));
    world.place("apple", 4, Point3::new(0.55, -0.1, 0.04));
    world
}

/// What one case exercised.
#[derive(Clone, Copy, Debug, Default)]
struct Coverage {
    cases: usize,
    moved: usize,
    faulted: usize,
    final_check: usize,
}

/// One random interleaving on an engine built with `config`, judged by the real limits.
fn interleaving(
    config: EngineConfig,
    ops: Vec<Op>,
    coverage: &mut Coverage,
) -> Result<(), TestCaseError> {
    coverage.cases += 1;
    let mut world = scene(config);
    let mut checker = Checker::new();
    run(&mut world, &mut checker, 0.05)?;
    for op in ops {
        match op {
            Op::Intent {
                thing,
                offset,
                target,
            } => {
                let at = world.thing(thing).at.coords;
                let point = match target {
                    TargetKind::Near => {
                        Some(Point3::from_vector(at + nalgebra::Vector3::from(offset)))
                    }
                    TargetKind::Missing => None,
                    TargetKind::NotFinite => Some(Point3::new(f64::NAN, at.y, at.z)),
                    // Reachable but outside the workspace (x <= 1.0).
                    // Reachable, beside the user, inside the keep-out box `user's body`.
                    TargetKind::Far => Some(Point3::new(0.25, 0.5, 0.2)),
                };
                let class = world.thing(thing).class;
                let bits = world.catalog.objects.class(class).unwrap().affordances.0;
                world.intent_at_point(thing, point);
                checker.check(&world, Some(bits))?;
            }
            Op::Wait { seconds } => run(&mut world, &mut checker, seconds)?,
            Op::Slip => world.slip(),
            Op::ArmFault(f) => world.arm_faults.trip(f),
            Op::GloveFault => world.glove_faults.trip(GloveFault::Actuator),
            Op::Reading(state) => {
                world.feed(state);
                checker.last_reading = Some(state);
                checker.check(&world, None)?;
            }
            Op::EmergencyStop => {
                world.handle(Input::EmergencyStop { time_s: world.now });
                checker.check(&world, None)?;
            }
            Op::Reset => {
                world.handle(Input::Reset { time_s: world.now });
                checker.check(&world, None)?;
            }
        }
    }
    // Let everything settle with the glove's readings fed, then compare the state with
    // what the glove reads and, unless the glove is broken (its sensors frozen) or a stop held
    // it partway, with what the simulated hand really does.
    run(&mut world, &mut checker, 40.0)?;
    if !world.arm_commands().is_empty() {
        coverage.moved += 1;
    }
    if world
        .kinds()
        .iter()
        .any(|k| matches!(k, EventKind::Fault { .. }))
    {
        coverage.faulted += 1;
    }
    prop_assert!(!world.engine.is_busy());
    prop_assert!(world.engine.arm().status() != ArmStatus::Moving);
    if !world.engine.is_halted() {
        coverage.final_check += 1;
        let state = &world.engine.machine().states[world.engine.state().0];
        let unmatched = world.kinds().iter().any(|k| {
            matches!(
                k,
                EventKind::Fault {
                    reason: FaultReason::NoMatchingState(_)
                }
            )
        });
        let read = world.fed.unwrap();
        prop_assert!(
            agrees(state, read) || unmatched,
            "ends in {} with the glove reading {read:?}",
            state.name
        );
        let broken = matches!(world.engine.glove().status(), GloveStatus::Fault(_));
        // A stop held the fingers partway on nothing: the hand is neither open nor closed.
        let partway = world.engine.glove().stopped_partway();
        let truth = world.engine.glove().truth();
        prop_assert!(
            agrees(state, truth) || unmatched || broken || partway,
            "ends in {} with the hand {truth:?}",
            state.name
        );
    }
    Ok(())
}

/// Runs `cases` seeded random interleavings on engines built with `config`; the first
/// failure, if any, and what the cases exercised.
fn run_cases(config: &EngineConfig, cases: u32) -> (Option<String>, Coverage) {
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let mut coverage = Coverage::default();
    for _ in 0..cases {
        let ops = prop::collection::vec(op(), 1..24)
            .new_tree(&mut runner)
            .unwrap()
            .current();
        if let Err(e) = interleaving(config.clone(), ops.clone(), &mut coverage) {
            return (Some(format!("{e} for {ops:?}")), coverage);
        }
    }
    (None, coverage)
}

#[test]
fn random_interleavings_keep_the_invariants() {
    let (failure, coverage) = run_cases(&engine_world::config(), 64);
    assert_eq!(failure, None);
    println!("{coverage:?}");
    // The cases reach what they claim to check.
    assert!(coverage.moved >= coverage.cases / 4, "{coverage:?}");
    assert!(coverage.faulted >= coverage.cases / 8, "{coverage:?}");
    assert!(coverage.final_check >= coverage.cases / 2, "{coverage:?}");
}

/// The mutation check: an engine whose safety layer lacks the keep-out boxes commands the arm
/// into one, and the property sees it.
#[test]
fn the_invariants_fail_for_an_engine_without_its_keep_outs() {
    let mut broken = engine_world::config();
    broken.safety.keep_outs.clear();
    let (failure, _) = run_cases(&broken, 64);
    assert!(failure.is_some(), "missing keep-outs went unnoticed");
}
