//! `gazegrammar demo`: the paper's two tasks in the simulated scene, narrated as they happen.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use clap::{Args, ValueEnum};

use gazegrammar::sim::depth::ImageMode;
use gazegrammar::sim::{Line, Noise, SimConfig, Task, World, calibrate};

/// Arguments of `gazegrammar demo`.
#[derive(Args, Debug)]
#[command(after_help = "Examples:\n  \
    gazegrammar demo\n  \
    gazegrammar demo --task ppp --seed 7\n  \
    gazegrammar demo --realtime\n  \
    gazegrammar demo --record depth.mcap --depth-images --depth-image-rate 15\n\n\
    The grammar is verified first, as `check` does; one that fails is refused before \
    anything moves.\n\n\
    Exit status: 0 every task succeeded and the machine ended in its initial state, \
    1 a task failed or the grammar fails verification, 2 the grammar or catalogue cannot be \
    read or parsed, or the recording not made.")]
pub struct DemoArgs {
    /// The grammar to run.
    #[arg(long, default_value = "grammars/assist.grammar")]
    grammar: PathBuf,
    /// `objects.yaml`.
    #[arg(long, default_value = "objects.yaml")]
    objects: PathBuf,
    /// The actions directory.
    #[arg(long, default_value = "actions")]
    actions: PathBuf,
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
    let verified = match super::input::load_verified(&args.grammar, &args.objects, &args.actions) {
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
            eprintln!("error: {e}");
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
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
        settings.push(("depth_images", format!("{mode:?}")));
    }
    let recorder = match super::record::create(
        &args.record,
        [&args.grammar, &args.objects, &args.actions],
        &settings,
        &verified,
        &config,
    ) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let boxed = Box::new(recorder.clone());
    let mut world = match World::with_recorder(verified, &["cup", "bowl"], &config, boxed) {
        Ok(w) => w,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    if let Some(mode) = &images
        && let Err(e) = world.record_depth_images(mode)
    {
        eprintln!("error: {e}");
        return ExitCode::from(2);
    }
    let tasks: &[Task] = match args.task {
        TaskChoice::Pp => &[Task::PickPlace],
        TaskChoice::Ppp => &[Task::PickPourPlace],
        TaskChoice::Both => &[Task::PickPlace, Task::PickPourPlace],
    };
    let started = Instant::now();
    let realtime = args.realtime;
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
                eprintln!("error: {e}");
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
    eprintln!("{simulated:.1} s simulated in {wall:.2} s");
    if let Err(e) = recorder.borrow_mut().finish() {
        eprintln!("error: recording {}: {e}", args.record.display());
        return ExitCode::from(2);
    }
    eprintln!("recorded to {}", args.record.display());
    if all_ok && world.engine().state() == world.machine().initial {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}
