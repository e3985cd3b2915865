//! `gazegrammar demo --arm ur --ur-host HOST`: the demo's user and scene with the arm commands
//! going through the UR driver to a `ursim` on 127.0.0.1, paced at real time. The
//! pick-and-place succeeds, the simulated arm ends where the controller's does, and the
//! recording stores the UR10 as the arm that ran. A controller that is not powered is refused
//! before anything moves.

mod common;
mod ur_support;

use std::path::Path;

use gazegrammar::session::Setup;
use gazegrammar::session::setup::ArmKind;
use gazegrammar::ursim::{Ursim, UrsimConfig};

fn ursim(running: bool) -> Ursim {
    Ursim::start(UrsimConfig {
        controller: ur_support::demo_controller(running),
        ..UrsimConfig::ephemeral()
    })
    .expect("ursim binds free loopback ports")
}

fn demo(sim: &Ursim, record: &Path) -> std::process::Output {
    let a = sim.addrs();
    common::recording::gazegrammar()
        .args(["demo", "--task", "pp", "--seed", "1", "--arm", "ur"])
        .args(["--ur-host", "127.0.0.1"])
        .args(["--ur-rtde-port", &a.rtde.port().to_string()])
        .args(["--ur-secondary-port", &a.secondary.port().to_string()])
        .args(["--ur-dashboard-port", &a.dashboard.port().to_string()])
        .arg("--record")
        .arg(record)
        .output()
        .expect("gazegrammar runs")
}

/// The set-up stored in a recording.
fn recorded_setup(path: &Path) -> Setup {
    use gazegrammar::record::reader::{Item, RecordingReader};
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let mut reader = RecordingReader::new(file);
    while let Some(item) = reader.next_item() {
        if let Item::Attachment { name, data } = item.unwrap()
            && name == "setup.yaml"
        {
            return Setup::from_yaml(std::str::from_utf8(&data).unwrap()).unwrap();
        }
    }
    panic!("no set-up in {}", path.display());
}

#[test]
fn the_pick_and_place_runs_on_the_controller_in_real_time() {
    let sim = ursim(true);
    let record = Path::new(env!("CARGO_TARGET_TMPDIR")).join("demo-ur.mcap");
    let started = std::time::Instant::now();
    let out = demo(&sim, &record);
    let narration = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{narration}\n{stderr}");
    assert!(narration.contains("task PP succeeded"), "{narration}");
    assert!(
        narration.contains("the hand closes on the cup"),
        "{narration}"
    );
    // Paced at real time: the wall clock took at least the simulated time.
    let simulated: f64 = stderr
        .split_whitespace()
        .next()
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("{stderr}"));
    assert!(started.elapsed().as_secs_f64() >= simulated, "{stderr}");
    // The moves ran on the controller: its program wrote their ids.
    let moves = sim.with_controller(|c| c.output_int(24)).unwrap();
    assert!(moves >= 6, "{moves} moves");
    let setup = recorded_setup(&record);
    assert_eq!(setup.arm.kind, ArmKind::Ur10);
    let _ = std::fs::remove_file(&record);
}

#[test]
fn a_controller_that_is_not_powered_is_refused_before_anything_moves() {
    let sim = ursim(false);
    let record = Path::new(env!("CARGO_TARGET_TMPDIR")).join("demo-ur-off.mcap");
    let out = demo(&sim, &record);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("POWER_OFF"), "{stderr}");
    assert!(!sim.with_controller(|c| c.is_moving()));
    // Without a host there is no UR arm.
    let out = common::recording::gazegrammar()
        .args(["demo", "--arm", "ur"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--ur-host"));
}
