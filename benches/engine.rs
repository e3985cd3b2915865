//! The engine's per-observation cost on the paper's grammar with the simulated devices:
//! idle (looking at nothing), dwelling on an object's intent region, and while a plan runs
//! (dwelling, and an intent that is ignored as busy). Also, for reference, one control tick
//! while a plan runs (it polls the simulated UR10: inverse kinematics per tick).
//!
//! Run: `cargo bench --bench engine -- --warm-up-time 1 --measurement-time 3`

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use gazegrammar::catalog::Catalog;
use gazegrammar::drivers::sim::{SimArm, SimArmConfig, SimGlove, SimGloveConfig};
use gazegrammar::engine::{Engine, EngineConfig, Event, Input, SafetyLimits};
use gazegrammar::machine::{Acceptance, GrammarFiles, load};
use gazegrammar::perception::frames::Point3;
use gazegrammar::perception::{GazedObject, Observation, Region};

type SimEngine = Engine<SimArm, SimGlove>;

fn engine() -> (SimEngine, Catalog) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let files = GrammarFiles {
        grammar: root.join("grammars/assist.grammar"),
        objects: root.join("objects.yaml"),
        actions: root.join("actions"),
    };
    let verified = load(&files, &Acceptance::default()).unwrap();
    let catalog = verified.catalog().clone();
    // The demo's configuration without keep-outs, planes or a body: the bare engine.
    let demo = EngineConfig::default();
    let config = EngineConfig {
        safety: SafetyLimits {
            keep_outs: Vec::new(),
            planes: Vec::new(),
            body: None,
            ..demo.safety.clone()
        },
        ..demo
    };
    let arm = SimArm::new(SimArmConfig::default());
    let glove = SimGlove::new(SimGloveConfig::default());
    let engine = Engine::new(verified, config, arm, glove).unwrap();
    (engine, catalog)
}

fn gazed(catalog: &Catalog, class: &str, x: f64, y: f64) -> GazedObject {
    let class = catalog.objects.class_by_name(class).unwrap();
    GazedObject {
        track_id: 1,
        class,
        affordances: catalog.objects.class(class).unwrap().affordances,
        region: Region::Right,
        target: Some(Point3::new(x, y, 0.05)),
    }
}

/// Feeds `observation` again and again at 200 Hz sample times, clearing the events.
fn feed(
    c: &mut Criterion,
    name: &str,
    engine: &mut SimEngine,
    start_s: f64,
    observation: Observation,
) {
    let mut events: Vec<Event> = Vec::with_capacity(64);
    let mut t = start_s;
    c.bench_function(name, |b| {
        b.iter(|| {
            t += 0.005;
            let input = Input::Observation(Observation {
                time_s: t,
                ..observation
            });
            engine.handle(black_box(&input), &mut events).unwrap();
            events.clear();
        })
    });
}

fn per_observation(c: &mut Criterion) {
    let (mut idle, catalog) = engine();
    let nothing = Observation {
        time_s: 0.0,
        gazed: None,
        intent: false,
        dwell: 0.0,
    };
    feed(c, "observation/idle", &mut idle, 0.0, nothing);

    let (mut dwelling, _) = engine();
    let cup = gazed(&catalog, "cup", 0.7, 0.2);
    let dwell = Observation {
        time_s: 0.0,
        gazed: Some(cup),
        intent: false,
        dwell: 0.5,
    };
    feed(c, "observation/dwelling", &mut dwelling, 0.0, dwell);

    // Start a plan (an intent at the cup); without ticks it stays at its first step.
    let (mut busy, _) = engine();
    let mut events = Vec::new();
    let intent = Observation {
        time_s: 0.0,
        gazed: Some(cup),
        intent: true,
        dwell: 1.0,
    };
    busy.handle(&Input::Observation(intent), &mut events)
        .unwrap();
    assert!(busy.is_busy());
    feed(
        c,
        "observation/plan_running_dwelling",
        &mut busy,
        0.0,
        dwell,
    );
    let bowl = Observation {
        gazed: Some(gazed(&catalog, "bowl", 0.7, -0.2)),
        ..intent
    };
    feed(
        c,
        "observation/plan_running_intent_ignored",
        &mut busy,
        1e6,
        bowl,
    );

    let (mut ticking, _) = engine();
    ticking
        .handle(&Input::Observation(intent), &mut events)
        .unwrap();
    let mut t = 0.0;
    c.bench_function("tick/plan_running", |b| {
        b.iter(|| {
            // Small steps, so the reach stays in progress for the whole measurement.
            t += 1e-7;
            ticking
                .handle(black_box(&Input::Tick { time_s: t }), &mut events)
                .unwrap();
            events.clear();
        })
    });
}

criterion_group!(benches, per_observation);
criterion_main!(benches);
