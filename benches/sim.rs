//! The simulator's speed against real time: the demo's two tasks, and a full `eval tasks`
//! (the paper's 5 participants × 5 repeats × {PP, PPP}). The ratio to real time is the
//! simulated seconds (printed once per benchmark) over the median wall time. Also one whole
//! depth image in the default mode (640×360), rendered and CDR-encoded, and one accuracy
//! experiment at the paper's size (8 × 10 targets), in thread CPU time; and the whole gaze
//! error budget (`eval gaze --budget`: 24 such experiments, both methods) in wall time on
//! two threads, as the CLI runs it on a 2-core machine.

mod common;

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use gazegrammar::eval::budget;
use gazegrammar::eval::gaze::{self, GazeExperiment};
use gazegrammar::eval::tasks::{self, TaskExperiment};
use gazegrammar::ros2msg::convert::perception::depth_image;
use gazegrammar::ros2msg::encode;
use gazegrammar::sim::depth::{ImageMode, SimDepthCamera};
use gazegrammar::sim::setup::load_assist;
use gazegrammar::sim::{Noise, SimConfig, Task, World, calibrate};
use rand::SeedableRng;

fn demo(c: &mut Criterion) {
    let verified = load_assist(Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap();
    let run = || {
        let config = SimConfig::new(1, 0, Noise::default());
        let config = calibrate::calibrated(&verified, &config).unwrap();
        let mut world = World::new(verified.clone(), &["cup", "bowl"], &config).unwrap();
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
    let verified = load_assist(Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap();
    let experiment = TaskExperiment::default();
    let run = || {
        tasks::run(&experiment, &verified, &mut |_, _| {})
            .unwrap()
            .simulated_s
    };
    println!("eval tasks: {:.1} s simulated per run", run());
    let mut group = c.benchmark_group("sim");
    group.sample_size(10);
    group.bench_function("eval_tasks_paper_size", |b| b.iter(run));
    group.finish();
}

fn depth_images(c: &mut Criterion) {
    let verified = load_assist(Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap();
    let config = SimConfig::new(1, 0, Noise::default());
    let world = World::new(verified, &["cup", "bowl"], &config).unwrap();
    let model = ImageMode::default()
        .camera(&gazegrammar::sim::rig::camera())
        .unwrap();
    let mut camera = SimDepthCamera::new(config.noise, model, rand_pcg::Pcg64::seed_from_u64(8));
    let pose = world.camera_pose();
    let mut group = c.benchmark_group("sim");
    group.bench_function("depth_image_640x360_render", |b| {
        b.iter_custom(|n| common::cpu_time(n, || camera.image(&world.scene, &pose)))
    });
    let image = camera.image(&world.scene, &pose);
    group.bench_function("depth_image_640x360_cdr", |b| {
        b.iter_custom(|n| common::cpu_time(n, || encode(&depth_image(0.0, &image)).unwrap()))
    });
    group.finish();
}

fn eval_gaze(c: &mut Criterion) {
    let verified = load_assist(Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap();
    let experiment = GazeExperiment::default();
    let mut group = c.benchmark_group("sim");
    group.sample_size(10);
    group.bench_function("eval_gaze_paper_size/cpu", |b| {
        b.iter_custom(|n| {
            common::cpu_time(n, || {
                gaze::run(&experiment, &verified, &mut |_, _| {}).unwrap()
            })
        })
    });
    group.bench_function("eval_gaze_budget_2_threads/wall", |b| {
        b.iter(|| budget::run(&experiment, &verified, 2).unwrap())
    });
    group.finish();
}

criterion_group!(benches, demo, eval_tasks, depth_images, eval_gaze);
criterion_main!(benches);
