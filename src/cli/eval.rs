//! `gazegrammar eval gaze|tasks`: the paper's two experiments on the simulated scene.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Subcommand, ValueEnum};

use gazegrammar::eval::{gaze, tasks};
use gazegrammar::sim::Noise;
use gazegrammar::sim::setup::load;

/// Arguments of `gazegrammar eval`.
#[derive(Args, Debug)]
#[command(after_help = "Examples:\n  \
    gazegrammar eval gaze --svg gaze.svg\n  \
    gazegrammar eval tasks --format json > tasks.json\n  \
    gazegrammar eval tasks --subjects 2 --repeats 2 --no-noise")]
pub struct EvalArgs {
    #[command(subcommand)]
    experiment: Experiment,
    /// The grammar to run.
    #[arg(long, global = true, default_value = "grammars/assist.grammar")]
    grammar: PathBuf,
    /// `objects.yaml`.
    #[arg(long, global = true, default_value = "objects.yaml")]
    objects: PathBuf,
    /// The actions directory.
    #[arg(long, global = true, default_value = "actions")]
    actions: PathBuf,
    /// Seed of every random stream.
    #[arg(long, global = true, default_value_t = 1)]
    seed: u64,
    /// Output format on stdout.
    #[arg(long, global = true, value_enum, default_value_t = Format::Table)]
    format: Format,
    /// Also write the chart as SVG to this file.
    #[arg(long, global = true, value_name = "FILE")]
    svg: Option<PathBuf>,
    /// Ideal devices and a perfect hand.
    #[arg(long, global = true)]
    no_noise: bool,
}

#[derive(Subcommand, Debug)]
enum Experiment {
    /// 3D gaze accuracy: subjects x targets held by the robot, pinhole and paper-fov methods.
    Gaze {
        /// Subjects (the paper: 8).
        #[arg(long, default_value_t = 8)]
        subjects: usize,
        /// Targets per subject (the paper: 10).
        #[arg(long, default_value_t = 10)]
        targets: usize,
    },
    /// The integrated system: participants x repeats x {PP, PPP}.
    Tasks {
        /// Participants (the paper: 5).
        #[arg(long, default_value_t = 5)]
        subjects: usize,
        /// Repeats of each task (the paper: 5).
        #[arg(long, default_value_t = 5)]
        repeats: usize,
    },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Format {
    /// A table for people.
    Table,
    /// One JSON object.
    Json,
    /// CSV rows.
    Csv,
}

/// Runs the command.
pub fn run(args: &EvalArgs) -> ExitCode {
    let (machine, catalog) = match load(&args.grammar, &args.objects, &args.actions) {
        Ok(loaded) => loaded,
        Err(e) => {
            eprint!("{e}");
            return ExitCode::from(2);
        }
    };
    let noise = if args.no_noise {
        Noise::off()
    } else {
        Noise::default()
    };
    let (text, svg) = match args.experiment {
        Experiment::Gaze { subjects, targets } => {
            let experiment = gaze::GazeExperiment {
                subjects,
                targets,
                seed: args.seed,
                noise,
                ..Default::default()
            };
            let report = match gaze::run(&experiment, &machine, &catalog) {
                Ok(r) => r,
                Err(e) => return fail(&e),
            };
            let text = match args.format {
                Format::Table => gaze::table(&report),
                Format::Json => json(&report),
                Format::Csv => gaze::csv(&report),
            };
            (text, gaze::chart(&report).to_svg())
        }
        Experiment::Tasks { subjects, repeats } => {
            let experiment = tasks::TaskExperiment {
                subjects,
                repeats,
                seed: args.seed,
                noise,
            };
            let show = std::io::stderr().is_terminal();
            let mut progress = |done: usize, total: usize| {
                if show {
                    eprint!("\r{done}/{total} trials");
                    if done == total {
                        eprintln!();
                    }
                }
            };
            let report = match tasks::run(&experiment, &machine, &catalog, &mut progress) {
                Ok(r) => r,
                Err(e) => return fail(&e),
            };
            let text = match args.format {
                Format::Table => report.table(),
                Format::Json => json(&report),
                Format::Csv => report.csv(),
            };
            (text, report.chart().to_svg())
        }
    };
    print!("{text}");
    if let Some(path) = &args.svg
        && let Err(e) = std::fs::write(path, svg)
    {
        eprintln!("error: {}: {e}", path.display());
        return ExitCode::from(2);
    }
    ExitCode::SUCCESS
}

fn json(value: &impl serde::Serialize) -> String {
    serde_json::to_string_pretty(value)
        .map_or_else(|e| format!("{{\"error\": \"{e}\"}}"), |s| s + "\n")
}

fn fail(e: &dyn std::fmt::Display) -> ExitCode {
    eprintln!("error: {e}");
    ExitCode::from(1)
}
