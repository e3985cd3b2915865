//! The simulated world end to end: the demo's two tasks under the default seed, determinism,
//! and a noise-free world where everything succeeds.

use std::path::Path;

use gazegrammar::sim::setup::load_assist;
use gazegrammar::sim::{Noise, SimConfig, Task, World};

fn world(seed: u64, noise: Noise) -> World {
    let (machine, catalog) = load_assist(Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap();
    World::new(
        machine,
        catalog,
        &["cup", "bowl"],
        &SimConfig {
            seed,
            subject: 0,
            noise,
        },
    )
    .unwrap()
}

fn run(seed: u64, noise: Noise) -> (Vec<String>, Vec<bool>, World) {
    let mut w = world(seed, noise);
    let mut lines = Vec::new();
    let mut ok = Vec::new();
    for task in [Task::PickPlace, Task::PickPourPlace] {
        let outcome = w
            .run_task(task, &mut |l| lines.push(l.to_string()))
            .unwrap();
        ok.push(outcome.success());
    }
    (lines, ok, w)
}

#[test]
fn demo_tasks_succeed_without_noise() {
    let (lines, ok, w) = run(1, Noise::off());
    assert_eq!(ok, [true, true], "{}", lines.join("\n"));
    assert_eq!(w.engine().state(), w.machine().initial);
}

#[test]
fn demo_tasks_succeed_with_default_seed() {
    let (lines, ok, w) = run(1, Noise::default());
    println!("{}", lines.join("\n"));
    assert_eq!(ok, [true, true], "{}", lines.join("\n"));
    assert_eq!(w.engine().state(), w.machine().initial);
}

#[test]
fn same_seed_same_narration() {
    let (a, _, _) = run(3, Noise::default());
    let (b, _, _) = run(3, Noise::default());
    assert_eq!(a, b);
    let (c, _, _) = run(4, Noise::default());
    assert_ne!(a, c, "another seed gives another run");
}
