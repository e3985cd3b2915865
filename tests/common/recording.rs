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

/// Records pick and place, an emergency stop, two seconds halted, a reset and pick and place
/// again (seed 3) to `<test tmp>/<name>.mcap`, through the library.
pub fn record_with_stop(name: &str) -> PathBuf {
    use std::cell::RefCell;
    use std::rc::Rc;

    use gazegrammar::engine::{EventKind, Input};
    use gazegrammar::record::Provenance;
    use gazegrammar::record::writer::create_file;
    use gazegrammar::sim::setup::load_assist;
    use gazegrammar::sim::world::setup;
    use gazegrammar::sim::{Noise, SimConfig, Task, World};

    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let (machine, catalog) = load_assist(root).unwrap();
    // Tests run in the package's directory: the attachments are named by relative paths.
    let provenance = Provenance::read(
        Path::new("grammars/assist.grammar"),
        Path::new("objects.yaml"),
        Path::new("actions"),
        Default::default(),
    )
    .unwrap();
    let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("{name}.mcap"));
    let recorder = create_file(&path, &machine, &catalog.objects, &setup(), &provenance).unwrap();
    let shared = Rc::new(RefCell::new(recorder));
    let config = SimConfig {
        seed: 3,
        subject: 0,
        noise: Noise::default(),
    };
    let mut world = World::with_recorder(
        machine,
        catalog,
        &["cup", "bowl"],
        &config,
        Box::new(shared.clone()),
    )
    .unwrap();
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
