//! `gazegrammar eval gaze|tasks`: the paper's two experiments on the simulated scene.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use gazegrammar::eval::svg::Chart;
use gazegrammar::eval::{budget, fit, gaze, tasks};
use gazegrammar::machine::Verified;
use gazegrammar::session::Recorder;
use gazegrammar::sim::Noise;

use super::shipped::Sources;

/// Arguments of `gazegrammar eval`.
#[derive(Args, Debug)]
#[command(after_help = "Examples:\n  \
    gazegrammar eval gaze --svg gaze.svg\n  \
    gazegrammar eval gaze --method paper-fov\n  \
    gazegrammar eval gaze --budget --svg budget.svg\n  \
    gazegrammar eval fit --evaluations 600\n  \
    gazegrammar eval tasks --no-tcp-calibration\n  \
    gazegrammar eval tasks --format json > tasks.json\n  \
    gazegrammar eval tasks --subjects 2 --repeats 2 --no-noise\n  \
    gazegrammar eval tasks --record target/trials   # one MCAP file per trial")]
pub struct EvalArgs {
    #[command(subcommand)]
    experiment: Experiment,
    #[command(flatten)]
    sources: Sources,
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
        /// Which deprojection method(s) to report.
        #[arg(long, value_enum, default_value_t = MethodChoice::Both)]
        method: MethodChoice,
        /// The error budget instead: the experiment with each source of 3D gaze error alone
        /// and with each removed, for both methods.
        #[arg(long)]
        budget: bool,
    },
    /// Fit the gaze budget's unknowns to the paper's accuracy figures (a seeded search; the
    /// objective is written in `eval::fit`); prints the best unknowns and their score.
    Fit {
        /// The experiment's seeds the objective averages over.
        #[arg(long, value_delimiter = ',', default_values_t = [1u64, 2, 3, 4, 5])]
        seeds: Vec<u64>,
        /// Random points before the pattern search (`--seed` seeds them).
        #[arg(long, default_value_t = fit::FitConfig::default().samples)]
        samples: usize,
        /// Evaluations in all (each runs the experiment once per seed).
        #[arg(long, default_value_t = fit::FitConfig::default().evaluations)]
        evaluations: usize,
    },
    /// The integrated system: participants x repeats x {PP, PPP}.
    Tasks {
        /// Participants (the paper: 5).
        #[arg(long, default_value_t = 5)]
        subjects: usize,
        /// Repeats of each task (the paper: 5).
        #[arg(long, default_value_t = 5)]
        repeats: usize,
        /// Record every trial to `DIR/s<subject>-<task>-r<repeat>.mcap` (`gazegrammar
        /// replay` and Foxglove read them).
        #[arg(long, value_name = "DIR")]
        record: Option<PathBuf>,
        /// Skip each participant's TCP offset calibration (every reach then uses the nominal
        /// palm offset), to see what the calibration buys.
        #[arg(long)]
        no_tcp_calibration: bool,
    },
}

/// The deprojection methods to report.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum MethodChoice {
    /// Both, side by side.
    Both,
    /// The calibrated pinhole model.
    Pinhole,
    /// The paper's field-of-view method.
    PaperFov,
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
    let verified = match args.sources.load_verified() {
        Ok(verified) => verified,
        Err(status) => return status,
    };
    let noise = if args.no_noise {
        Noise::off()
    } else {
        Noise::default()
    };
    let (text, svg) = match args.experiment {
        Experiment::Gaze {
            subjects,
            targets,
            method,
            budget,
        } => {
            let experiment = gaze::GazeExperiment {
                subjects,
                targets,
                seed: args.seed,
                noise,
                ..Default::default()
            };
            let out = if budget {
                gaze_budget(&experiment, &verified, method, args.format)
            } else {
                gaze_accuracy(&experiment, &verified, method, args.format)
            };
            match out {
                Ok(out) => out,
                Err(status) => return status,
            }
        }
        Experiment::Fit {
            ref seeds,
            samples,
            evaluations,
        } => {
            let config = fit::FitConfig {
                seeds: seeds.clone(),
                seed: args.seed,
                samples,
                evaluations,
                threads: std::thread::available_parallelism().map_or(1, |n| n.get()),
            };
            let base = gaze::GazeExperiment {
                noise,
                ..Default::default()
            };
            let start = fit::start();
            let bar = Progress::new("evaluations");
            let found = fit::search(&start, &base, &config, &verified, &mut |d, best| {
                bar.set(d, evaluations);
                bar.0.set_message(format!("{:.3}", best.total));
            });
            let found = match found {
                Ok(f) => f,
                Err(e) => return fail(&e),
            };
            let text = match args.format {
                Format::Table | Format::Csv => fit::table(&found),
                Format::Json => json(&found),
            };
            print!("{text}");
            return ExitCode::SUCCESS;
        }
        Experiment::Tasks {
            subjects,
            repeats,
            ref record,
            no_tcp_calibration,
        } => {
            let experiment = tasks::TaskExperiment {
                subjects,
                repeats,
                seed: args.seed,
                noise,
                tcp_calibration: !no_tcp_calibration,
            };
            let bar = Progress::new("trials");
            let progress = &mut |d, n| bar.set(d, n);
            let report = match record {
                None => tasks::run(&experiment, &verified, progress),
                Some(dir) => {
                    if let Err(e) = std::fs::create_dir_all(dir) {
                        eoutln!("error: {}: {e}", dir.display());
                        return ExitCode::from(2);
                    }
                    let mut trials = TrialFiles {
                        dir,
                        sources: &args.sources,
                        verified: &verified,
                        experiment: &experiment,
                        open: None,
                    };
                    tasks::run_recorded(&experiment, &verified, progress, &mut trials)
                }
            };
            let report = match report {
                Ok(r) => r,
                Err(e) => return fail(&e),
            };
            let text = match args.format {
                Format::Table => report.table(),
                Format::Json => json(&report),
                Format::Csv => report.csv(),
            };
            (text, report.chart())
        }
    };
    out!("{text}");
    if let Some(path) = &args.svg {
        let written = svg
            .to_svg()
            .map_err(|e| e.to_string())
            .and_then(|svg| std::fs::write(path, svg).map_err(|e| e.to_string()));
        if let Err(e) = written {
            eoutln!("error: {}: {e}", path.display());
            return ExitCode::from(2);
        }
    }
    ExitCode::SUCCESS
}

/// A progress bar on stderr, drawn only when stderr is a terminal (indicatif hides it
/// otherwise), cleared when done so that only the results remain.
struct Progress(ProgressBar);

impl Progress {
    fn new(unit: &str) -> Self {
        let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
        let template =
            format!("{{bar:40}} {{pos}}/{{len}} {unit}, {{elapsed}} (eta {{eta}}) {{msg}}");
        if let Ok(style) = ProgressStyle::with_template(&template) {
            bar.set_style(style);
        }
        Progress(bar)
    }

    fn set(&self, done: usize, total: usize) {
        self.0.set_length(total as u64);
        self.0.set_position(done as u64);
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.0.finish_and_clear();
    }
}

fn json(value: &impl serde::Serialize) -> String {
    serde_json::to_string_pretty(value)
        .map_or_else(|e| format!("{{\"error\": \"{e}\"}}"), |s| s + "\n")
}

/// One MCAP file per trial, in `dir`.
struct TrialFiles<'a> {
    dir: &'a Path,
    sources: &'a Sources,
    verified: &'a Verified,
    experiment: &'a tasks::TaskExperiment,
    open: Option<super::record::Shared>,
}

impl tasks::TrialRecorders for TrialFiles<'_> {
    fn start(&mut self, trial: &tasks::TrialId) -> Result<Box<dyn Recorder>, String> {
        let name = format!(
            "s{}-{}-r{}.mcap",
            trial.subject,
            trial.task.code().to_lowercase(),
            trial.repeat
        );
        let settings = [
            ("experiment", "tasks".to_string()),
            ("experiment_seed", self.experiment.seed.to_string()),
            ("seed", trial.config.seed.to_string()),
            ("subject", trial.subject.to_string()),
            ("task", trial.task.code().to_string()),
            ("repeat", trial.repeat.to_string()),
            ("noise", (self.experiment.noise != Noise::off()).to_string()),
        ];
        let path = self.dir.join(name);
        let shared = super::record::create(
            &path,
            self.sources,
            &settings,
            self.verified,
            &gazegrammar::sim::world::setup_for(&trial.config),
        )
        .map_err(|e| format!("{}: {e}", path.display()))?;
        self.open = Some(shared.clone());
        Ok(Box::new(shared))
    }

    fn finish(&mut self, _: &tasks::TrialId) -> Result<(), String> {
        match self.open.take() {
            Some(shared) => shared.borrow_mut().finish().map_err(|e| e.to_string()),
            None => Ok(()),
        }
    }
}

/// `eval gaze`: the accuracy experiment, for `method`.
fn gaze_accuracy(
    experiment: &gaze::GazeExperiment,
    verified: &Verified,
    method: MethodChoice,
    format: Format,
) -> Result<(String, Chart), ExitCode> {
    let bar = Progress::new("targets");
    let mut report =
        gaze::run(experiment, verified, &mut |d, n| bar.set(d, n)).map_err(|e| fail(&e))?;
    let keep = match method {
        MethodChoice::Both => None,
        MethodChoice::Pinhole => Some("pinhole"),
        MethodChoice::PaperFov => Some("paper-fov"),
    };
    report
        .methods
        .retain(|m| keep.is_none_or(|k| m.method == k));
    let text = match format {
        Format::Table => gaze::table(&report),
        Format::Json => json(&report),
        Format::Csv => gaze::csv(&report),
    };
    Ok((text, gaze::chart(&report)))
}

/// `eval gaze --budget`: the experiment with each source alone and removed, both methods, on
/// every core.
fn gaze_budget(
    experiment: &gaze::GazeExperiment,
    verified: &Verified,
    method: MethodChoice,
    format: Format,
) -> Result<(String, Chart), ExitCode> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let report = budget::run(experiment, verified, threads).map_err(|e| fail(&e))?;
    if method != MethodChoice::Both {
        eoutln!("note: --budget reports both methods");
    }
    let text = match format {
        Format::Table => budget::table(&report),
        Format::Json => json(&report),
        Format::Csv => budget::csv(&report),
    };
    Ok((text, budget::chart(&report)))
}

fn fail(e: &dyn std::fmt::Display) -> ExitCode {
    eoutln!("error: {e}");
    ExitCode::from(1)
}
