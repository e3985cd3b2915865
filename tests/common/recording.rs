//! Recordings of the demo for the tests of recording and replay (`gazegrammar demo --record`).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// The `gazegrammar` binary.
pub fn gazegrammar() -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_gazegrammar"));
    command.current_dir(env!("CARGO_MANIFEST_DIR"));
    command
}

/// Records the demo (both tasks) with `seed` to `<test tmp>/<name>.mcap`.
pub fn record_demo(name: &str, seed: u64) -> PathBuf {
    record_demo_task(name, seed, "both")
}

/// Records the demo's `task` (`pp`, `ppp`, `both`) with `seed` to `<test tmp>/<name>.mcap`.
pub fn record_demo_task(name: &str, seed: u64, task: &str) -> PathBuf {
    record_demo_with(name, seed, task, &[])
}

/// [`record_demo_task`] with more arguments of `gazegrammar demo`.
pub fn record_demo_with(name: &str, seed: u64, task: &str, more: &[&str]) -> PathBuf {
    let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("{name}.mcap"));
    let out = gazegrammar()
        .args([
            "demo",
            "--task",
            task,
            "--seed",
            &seed.to_string(),
            "--record",
        ])
        .arg(&path)
        .args(more)
        .output()
        .expect("gazegrammar runs");
    assert!(
        out.status.success(),
        "demo failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    path
}

/// The demo with seed 1, recorded once per test binary.
pub fn demo() -> &'static Path {
    static DEMO: OnceLock<PathBuf> = OnceLock::new();
    DEMO.get_or_init(|| record_demo(&format!("demo-{}", std::process::id()), 1))
}

/// The shared recorder of a simulated session.
pub type SharedRecorder = std::rc::Rc<
    std::cell::RefCell<gazegrammar::record::McapRecorder<std::io::BufWriter<std::fs::File>>>,
>;

/// A world of the paper's set-up (seed 3, cup and bowl) with `noise`, recording through the
/// library to `<test tmp>/<name>.mcap`: the world, the recorder (to finish) and the path.
pub fn recorded_world(
    name: &str,
    noise: gazegrammar::sim::Noise,
) -> (gazegrammar::sim::World, SharedRecorder, PathBuf) {
    recorded_world_storing(name, noise, "grammars/assist.grammar")
}

/// [`recorded_world`] whose file stores `grammar` (a path relative to the package root) as
/// the grammar it ran, though the world runs the paper's.
pub fn recorded_world_storing(
    name: &str,
    noise: gazegrammar::sim::Noise,
    grammar: &str,
) -> (gazegrammar::sim::World, SharedRecorder, PathBuf) {
    use gazegrammar::record::Provenance;
    use gazegrammar::record::writer::create_file;
    use gazegrammar::sim::setup::load_assist;
    use gazegrammar::sim::world::setup;
    use gazegrammar::sim::{SimConfig, World};

    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let verified = load_assist(root).unwrap();
    // Tests run in the package's directory: the attachments are named by relative paths.
    let provenance = Provenance::read(
        Path::new(grammar),
        Path::new("objects.yaml"),
        Path::new("actions"),
        Default::default(),
    )
    .unwrap();
    let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("{name}.mcap"));
    let (machine, objects) = (verified.machine(), &verified.catalog().objects);
    let recorder = create_file(&path, machine, objects, &setup(), &provenance).unwrap();
    let shared = std::rc::Rc::new(std::cell::RefCell::new(recorder));
    let config = SimConfig::new(3, 0, noise);
    let world = World::with_recorder(
        verified,
        &["cup", "bowl"],
        &config,
        Box::new(shared.clone()),
    )
    .unwrap();
    (world, shared, path)
}

/// Records pick and place, an emergency stop, two seconds halted, a reset and pick and place
/// again (seed 3) to `<test tmp>/<name>.mcap`, through the library.
pub fn record_with_stop(name: &str) -> PathBuf {
    use gazegrammar::engine::{EventKind, Input};
    use gazegrammar::sim::{Noise, Task};

    let (mut world, shared, path) = recorded_world(name, Noise::default());
    let mut events = Vec::new();
    world.run_task(Task::PickPlace, &mut |_| {}).unwrap();
    let now = world.now_s();
    world
        .session
        .handle(&Input::EmergencyStop { time_s: now }, &mut events)
        .unwrap();
    // Two seconds of looking at the hand while halted.
    world
        .run_until(2.0, |w| w.palm(), |_, _| false, &mut |_| {})
        .unwrap();
    let now = world.now_s();
    world
        .session
        .handle(&Input::Reset { time_s: now }, &mut events)
        .unwrap();
    world.run_task(Task::PickPlace, &mut |_| {}).unwrap();
    shared.borrow_mut().finish().unwrap();
    assert!(events.iter().any(|e| e.kind == EventKind::Halted));
    assert!(events.iter().any(|e| e.kind == EventKind::Reset));
    path
}

/// A recording with whole depth images and what the world was at its first image.
pub struct DepthRecording {
    /// The file.
    pub path: PathBuf,
    /// The time of the first image, seconds.
    pub first_s: f64,
    /// The true camera pose at the first image.
    pub pose: gazegrammar::perception::frames::Isometry<
        gazegrammar::perception::frames::Camera,
        gazegrammar::perception::frames::Base,
    >,
    /// The scene at the first image.
    pub scene: gazegrammar::sim::scene::Scene,
}

/// Records three seconds of a user without noise (seed 3) whose gaze sweeps over the cup,
/// with depth images every `decimation`-th pixel at `rate_hz`, to `<test tmp>/<name>.mcap`,
/// through the library.
pub fn record_depth_images(name: &str, decimation: u32, rate_hz: f64) -> DepthRecording {
    use gazegrammar::perception::frames::Point3;
    use gazegrammar::sim::Noise;
    use gazegrammar::sim::depth::ImageMode;
    use gazegrammar::sim::eye::RATE_HZ;

    let (mut world, shared, path) = recorded_world(name, Noise::off());
    let mode = ImageMode {
        decimation,
        rate_hz,
    };
    world.record_depth_images(&mode).unwrap();
    let cup = world.scene.things[0].solid.centre();
    let gaze = |t: f64| {
        Point3::new(
            cup.x + 0.12 * (3.0 * t).sin(),
            cup.y + 0.08 * (2.0 * t).cos(),
            cup.z,
        )
    };
    for _ in 0..mode.period(RATE_HZ).unwrap() {
        world.step(&gaze(world.now_s()), &mut |_| {}).unwrap();
    }
    let (first_s, pose, scene) = (world.now_s(), world.camera_pose(), world.scene.clone());
    while world.now_s() < 3.0 {
        world.step(&gaze(world.now_s()), &mut |_| {}).unwrap();
    }
    shared.borrow_mut().finish().unwrap();
    DepthRecording {
        path,
        first_s,
        pose,
        scene,
    }
}
