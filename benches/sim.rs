//! The simulator's speed against real time: the demo's two tasks, and a full `eval tasks`
//! (the paper's 5 participants × 5 repeats × {PP, PPP}). The ratio to real time is the
//! simulated seconds (printed once per benchmark) over the median wall time.

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use gazegrammar::eval::tasks::{self, TaskExperiment};
use gazegrammar::sim::setup::load_assist;
use gazegrammar::sim::{Noise, SimConfig, Task, World};

fn demo(c: &mut Criterion) {
    let (machine, catalog) = load_assist(Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap();
    let run = || {
        let config = SimConfig {
            seed: 1,
            subject: 0,
            noise: Noise::default(),
        };
        let mut world =
            World::new(machine.clone(), catalog.clone(), &["cup", "bowl"], &config).unwrap();
        for task in [Task::PickPlace, Task::PickPourPlace] {
            world.run_task(task, &mut |_| {}).unwrap();
        }
        world.now_s()
    };
    println!("demo: {:.1} s simulated per run", run());
    let mut group = c.benchmark_group("sim");
    group.sample_size(10);
    group.bench_function("demo_pp_then_ppp", |b| b.iter(run));
    group.finish();
}

fn eval_tasks(c: &mut Criterion) {
    let (machine, catalog) = load_assist(Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap();
    let experiment = TaskExperiment::default();
    let run = || {
        tasks::run(&experiment, &machine, &catalog, &mut |_, _| {})
            .unwrap()
            .simulated_s
    };
    println!("eval tasks: {:.1} s simulated per run", run());
    let mut group = c.benchmark_group("sim");
    group.sample_size(10);
    group.bench_function("eval_tasks_paper_size", |b| b.iter(run));
    group.finish();
}

criterion_group!(benches, demo, eval_tasks);
criterion_main!(benches);
