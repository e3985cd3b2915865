//! `gazegrammar demo`: the paper's two tasks in the simulated scene, narrated as they happen;
//! with `--arm ur`, the arm commands go through the UR driver to a controller (ursim, URSim
//! or a UR10), paced at real time, and the simulated hand follows the tool pose it reports.

use std::io::Write;
use std::net::{IpAddr, SocketAddr};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use clap::{Args, ValueEnum};

use gazegrammar::drivers::sim::SimArmConfig;
use gazegrammar::drivers::ur::arm::{UrArm, UrArmConfig};
use gazegrammar::drivers::ur::modes::RobotMode;
use gazegrammar::engine::Arm;
use gazegrammar::session::setup::{ArmKind, ArmSetup, Transform};
use gazegrammar::session::{Recorder, Setup};
use gazegrammar::sim::depth::ImageMode;
use gazegrammar::sim::world::setup_for;
use gazegrammar::sim::{Line, Noise, SimConfig, Task, World, calibrate};

use super::shipped::Sources;

/// Arguments of `gazegrammar demo`.
#[derive(Args, Debug)]
#[command(after_help = "Examples:\n  \
    gazegrammar demo\n  \
    gazegrammar demo --task ppp --seed 7\n  \
    gazegrammar demo --realtime\n  \
    gazegrammar demo --record depth.mcap --depth-images --depth-image-rate 15\n  \
    gazegrammar demo --arm ur --ur-host 127.0.0.1   # with `gazegrammar ursim --running`\n\n\
    The grammar is verified first, as `check` does; one that fails is refused before \
    anything moves.\n\n\
    Exit status: 0 every task succeeded and the machine ended in its initial state, \
    1 a task failed or the grammar fails verification, 2 the grammar or catalogue cannot be \
    read or parsed, or the recording not made.")]
pub struct DemoArgs {
    #[command(flatten)]
    sources: Sources,
    /// Seed of every random stream (same seed, same run).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Which task(s) to run.
    #[arg(long, value_enum, default_value_t = TaskChoice::Both)]
    task: TaskChoice,
    /// Pace the narration at the simulated clock's speed.
    #[arg(long)]
    realtime: bool,
    /// Ideal devices and a perfect hand.
    #[arg(long)]
    no_noise: bool,
    /// Where to record the session (MCAP; `gazegrammar replay` and Foxglove read it).
    #[arg(long, default_value = "target/demo.mcap")]
    record: PathBuf,
    /// Also record whole depth images (`sensor_msgs/Image` 16UC1 mm on
    /// `/camera/depth/image_rect_raw`, with `/camera/depth/camera_info`).
    #[arg(long)]
    depth_images: bool,
    /// Depth images per second (with `--depth-images`; at most the gaze's 60 Hz).
    #[arg(long, default_value_t = ImageMode::default().rate_hz, requires = "depth_images")]
    depth_image_rate: f64,
    /// Keep every N-th depth pixel in both directions: 1 (1280×720), 2 (640×360), 4, 8, 16.
    #[arg(long, default_value_t = ImageMode::default().decimation, requires = "depth_images")]
    depth_image_decimation: u32,
    /// The arm: the in-process UR10 twin, or the UR driver on the controller at `--ur-host`
    /// (the run is then paced at real time).
    #[arg(long, value_enum, default_value_t = ArmChoice::Sim)]
    arm: ArmChoice,
    /// The UR controller's address (ursim, URSim or a UR10), powered with brakes released.
    #[arg(long, required_if_eq("arm", "ur"))]
    ur_host: Option<IpAddr>,
    /// The controller's RTDE port.
    #[arg(long, default_value_t = 30004, requires = "ur_host")]
    ur_rtde_port: u16,
    /// The controller's secondary script port.
    #[arg(long, default_value_t = 30002, requires = "ur_host")]
    ur_secondary_port: u16,
    /// The controller's dashboard port.
    #[arg(long, default_value_t = 29999, requires = "ur_host")]
    ur_dashboard_port: u16,
}

/// Which arm the demo drives.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum ArmChoice {
    /// The in-process UR10 twin on the simulated clock.
    Sim,
    /// The UR driver on a controller, at real time.
    Ur,
}

/// The tasks to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum TaskChoice {
    /// Pick and place.
    Pp,
    /// Pick, pour and place.
    Ppp,
    /// Pick and place, then pick, pour and place.
    Both,
}

/// Runs the command.
pub fn run(args: &DemoArgs) -> ExitCode {
    let verified = match args.sources.load_verified() {
        Ok(verified) => verified,
        Err(status) => return status,
    };
    let noise = if args.no_noise {
        Noise::off()
    } else {
        Noise::default()
    };
    // The user's TCP offset calibration comes first, as for the paper's participants.
    let config = match calibrate::calibrated(&verified, &SimConfig::new(args.seed, 0, noise)) {
        Ok(c) => c,
        Err(e) => {
            eoutln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    let images = args.depth_images.then_some(ImageMode {
        decimation: args.depth_image_decimation,
        rate_hz: args.depth_image_rate,
    });
    let mut settings = vec![
        ("seed", args.seed.to_string()),
        ("noise", (!args.no_noise).to_string()),
    ];
    if let Some(mode) = &images {
        if let Err(e) = mode.check() {
            eoutln!("error: {e}");
            return ExitCode::from(2);
        }
        settings.push((
            "depth_images",
            format!("decimation {}, {} Hz", mode.decimation, mode.rate_hz),
        ));
    }
    // The controller is reached first: the recording stores the arm that runs.
    let ur = match (args.arm, args.ur_host) {
        (ArmChoice::Ur, Some(host)) => match ur_arm(args, host) {
            Ok(arm) => {
                settings.push(("arm", format!("ur {host}")));
                Some(arm)
            }
            Err(e) => {
                eoutln!("error: {e}");
                return ExitCode::from(2);
            }
        },
        _ => None,
    };
    let arm_setup = match &ur {
        Some(arm) => ArmSetup {
            kind: ArmKind::Ur10,
            initial_tool: Transform::of_pose(&arm.pose()),
            initial_joints: Some(arm.joints()),
        },
        None => ArmSetup::twin(SimArmConfig::default()),
    };
    // The set-up carries the user's calibrated TCP offset (in its rig).
    let session_setup = Setup {
        arm: arm_setup,
        ..setup_for(&config)
    };
    let recorder = match super::record::create(
        &args.record,
        &args.sources,
        &settings,
        &verified,
        &session_setup,
    ) {
        Ok(r) => r,
        Err(e) => {
            eoutln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let boxed: Box<dyn Recorder> = Box::new(recorder.clone());
    let classes = ["cup", "bowl"];
    let world = match ur {
        Some(arm) => {
            World::with_setup(verified, &session_setup, &classes, &config, boxed, arm).map(
                |mut w| {
                    // The controller runs on the wall clock: every step waits for it.
                    let start = Instant::now();
                    w.set_pacer(Box::new(move |t| {
                        let due = start + Duration::from_secs_f64(t);
                        if let Some(wait) = due.checked_duration_since(Instant::now()) {
                            std::thread::sleep(wait);
                        }
                    }));
                    Worlds::Ur(Box::new(w))
                },
            )
        }
        None => World::with_recorder(verified, &classes, &config, boxed)
            .map(|w| Worlds::Sim(Box::new(w))),
    };
    let code = match world {
        Ok(Worlds::Ur(w)) => run_tasks(args, &config, *w, images.as_ref(), false),
        Ok(Worlds::Sim(w)) => run_tasks(args, &config, *w, images.as_ref(), args.realtime),
        Err(e) => {
            eoutln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    match recorder.borrow_mut().finish() {
        Err(e) => {
            eoutln!("error: recording {}: {e}", args.record.display());
            ExitCode::from(2)
        }
        Ok(()) => {
            eoutln!("recorded to {}", args.record.display());
            code
        }
    }
}

/// The demo's world on either arm.
enum Worlds {
    Sim(Box<World>),
    Ur(Box<World<UrArm>>),
}

/// The UR driver connected to the controller of `--ur-host`, checked to be powered with its
/// brakes released (the demo never powers an arm up).
fn ur_arm(args: &DemoArgs, host: IpAddr) -> Result<UrArm, String> {
    let config = UrArmConfig {
        rtde: SocketAddr::new(host, args.ur_rtde_port),
        secondary: SocketAddr::new(host, args.ur_secondary_port),
        dashboard: SocketAddr::new(host, args.ur_dashboard_port),
        ..UrArmConfig::standard(host)
    };
    let arm =
        UrArm::connect(config, 0.0).map_err(|e| format!("the UR controller at {host}: {e}"))?;
    match arm.robot_mode() {
        Some(RobotMode::Running) => Ok(arm),
        mode => Err(format!(
            "the arm at {host} is not powered with its brakes released (robot mode {}): power it \
             up first (`gazegrammar ursim --running` starts so)",
            mode.map_or("unknown", RobotMode::name)
        )),
    }
}

/// Runs the chosen tasks on `world` (made with `config`), narrating; the exit code.
fn run_tasks<A: Arm>(
    args: &DemoArgs,
    config: &SimConfig,
    mut world: World<A>,
    images: Option<&ImageMode>,
    realtime: bool,
) -> ExitCode {
    if let Some(mode) = images
        && let Err(e) = world.record_depth_images(mode)
    {
        eoutln!("error: {e}");
        return ExitCode::from(2);
    }
    let tasks: &[Task] = match args.task {
        TaskChoice::Pp => &[Task::PickPlace],
        TaskChoice::Ppp => &[Task::PickPourPlace],
        TaskChoice::Both => &[Task::PickPlace, Task::PickPourPlace],
    };
    let started = Instant::now();
    let mut stdout = std::io::stdout().lock();
    let mut print = |line: Line| {
        if realtime {
            let due = Duration::from_secs_f64(line.time_s.max(0.0));
            if let Some(wait) = due.checked_sub(started.elapsed()) {
                std::thread::sleep(wait);
            }
        }
        // A closed stdout (a pipe into `head`) just ends the narration.
        let _ = writeln!(stdout, "{line}");
    };
    if let Some([x, y, z]) = config.tcp_offset_m {
        print(Line {
            time_s: 0.0,
            text: format!(
                "calibration: the user looked at a cup held at the hand; TCP offset ({:.1}, {:.1}, {:.1}) cm",
                x * 100.0,
                y * 100.0,
                z * 100.0
            ),
        });
    }
    let mut all_ok = true;
    for &task in tasks {
        print(Line {
            time_s: world.now_s(),
            text: format!("task {}: start", task.code()),
        });
        match world.run_task(task, &mut print) {
            Ok(outcome) => all_ok &= outcome.success(),
            Err(e) => {
                eoutln!("error: {e}");
                return ExitCode::from(1);
            }
        }
    }
    let state = gazegrammar::sim::narrate::state(world.machine(), world.engine().state());
    let simulated = world.now_s();
    let wall = started.elapsed().as_secs_f64();
    print(Line {
        time_s: simulated,
        text: format!("done: {state}"),
    });
    // On stderr, so the narration stays the same run to run.
    eoutln!("{simulated:.1} s simulated in {wall:.2} s");
    if all_ok && world.engine().state() == world.machine().initial {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}
