//! The simulator's speed against real time: the demo's two tasks, and one trial of each
//! task as in `eval tasks`. Report the simulated seconds over the median wall time.

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use gazegrammar::sim::setup::load_assist;
use gazegrammar::sim::{Noise, SimConfig, Task, World};

fn demo(c: &mut Criterion) {
    let (machine, catalog) = load_assist(Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap();
    let mut group = c.benchmark_group("sim");
    group.sample_size(10);
    group.bench_function("demo_pp_then_ppp", |b| {
        b.iter(|| {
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
        })
    });
    group.finish();
}

criterion_group!(benches, demo);
criterion_main!(benches);
