//! The shipped set-up `config/setup.yaml`: it is the simulated rig of `gazegrammar demo`, its
//! engine section is `EngineConfig::default()`, a session built from it runs the paper's PP
//! task, and a broken copy is refused with its file, line and column.

use std::path::{Path, PathBuf};

use gazegrammar::drivers::sim::{SimArm, SimArmConfig};
use gazegrammar::engine::EngineConfig;
use gazegrammar::session::{NoRecorder, Setup, SetupError};
use gazegrammar::sim::setup::load_assist;
use gazegrammar::sim::{Noise, SimConfig, Task, World, world};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn shipped() -> PathBuf {
    root().join("config/setup.yaml")
}

#[test]
fn the_shipped_setup_is_the_simulated_rig() {
    let simulated = world::setup().to_yaml();
    let mut read = Setup::read(&shipped())
        .unwrap_or_else(|e| panic!("{e}; the simulated set-up reads:\n{simulated}"));
    let sim = world::setup();
    // The arm's start is the forward kinematics of its joints: equal to the last rounding
    // of the kinematics, not bit for bit.
    let (file, fk) = (&read.arm.initial_tool, &sim.arm.initial_tool);
    let near = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(a, b)| (a - b).abs() < 1e-9);
    assert!(
        near(&file.translation_m, &fk.translation_m)
            && near(&file.rotation_xyzw, &fk.rotation_xyzw),
        "config/setup.yaml's arm.initial_tool {file:?} is not the simulated arm's {fk:?}"
    );
    read.arm.initial_tool = *fk;
    assert_eq!(
        read, sim,
        "config/setup.yaml is not the simulated set-up, which reads:\n{simulated}"
    );
    assert_eq!(read.engine.engine_config(), EngineConfig::default());
}

#[test]
fn a_session_from_the_shipped_setup_runs_pick_and_place() {
    let setup = Setup::read(&shipped()).unwrap_or_else(|e| panic!("{e}"));
    let config = SimConfig::new(1, 0, Noise::default());
    let verified = load_assist(root()).unwrap_or_else(|e| panic!("{e}"));
    let mut world = World::with_setup(
        verified,
        &setup,
        &["cup", "bowl"],
        &config,
        Box::new(NoRecorder),
        SimArm::new(SimArmConfig::default()),
    )
    .unwrap();
    let mut lines = Vec::new();
    let outcome = world
        .run_task(Task::PickPlace, &mut |l| lines.push(l.to_string()))
        .unwrap();
    assert!(outcome.success(), "{}", lines.join("\n"));
}

#[test]
fn a_broken_setup_file_names_its_file_line_and_column() {
    let text = std::fs::read_to_string(shipped()).unwrap();
    let broken = text.replacen("window_px:", "window_pixels:", 1);
    let line = broken
        .lines()
        .position(|l| l.contains("window_pixels"))
        .unwrap()
        + 1;
    let dir = std::env::temp_dir().join(format!("gazegrammar-setup-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("setup.yaml");
    std::fs::write(&path, broken).unwrap();
    let error = Setup::read(&path).unwrap_err();
    let message = error.to_string();
    std::fs::remove_dir_all(&dir).unwrap();
    let SetupError::Yaml(located) = &error else {
        panic!("not a YAML error: {message}");
    };
    assert_eq!(located.path, path.display().to_string());
    assert_eq!(located.line, line, "{message}");
    assert!(
        message.starts_with(&path.display().to_string()),
        "{message}"
    );
    assert!(message.contains("window_pixels"), "{message}");
}

#[test]
fn a_missing_setup_file_is_a_read_error() {
    let error = Setup::read(&root().join("config/no-such-setup.yaml")).unwrap_err();
    assert!(matches!(error, SetupError::Read { .. }), "{error}");
}
