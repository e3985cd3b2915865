//! The integrated system experiment (paper, "Evaluation of the integrated robotic system"):
//! each participant's TCP offset calibration first (as the paper's users did), then
//! subjects × repeats × {PP, PPP} in freshly randomised scenes, three attempts for the first
//! reach; success per action per task and participant, overall success, each failure with
//! its cause and its origin: put in by the hand's failure model (assumed, at the paper's
//! rates) or produced by the simulation on its own.

use std::collections::BTreeMap;

use serde::Serialize;
use thiserror::Error;

use crate::machine::Verified;
use crate::session::{NoRecorder, Recorder};
use crate::sim::{
    Action, Noise, Origin, SimConfig, Task, TaskOutcome, World, WorldError, calibrate,
};

/// The experiment's size and seed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskExperiment {
    /// Participants (the paper: 5).
    pub subjects: usize,
    /// Repeats of each task (the paper: 5).
    pub repeats: usize,
    /// Seed.
    pub seed: u64,
    /// Noise levels.
    pub noise: Noise,
    /// Whether each participant's TCP offset is calibrated before their trials (the paper:
    /// yes); without it every reach uses the nominal palm offset.
    pub tcp_calibration: bool,
}

impl Default for TaskExperiment {
    /// The paper's size with the default noise and the TCP offset calibration, seed 1.
    fn default() -> Self {
        TaskExperiment {
            subjects: 5,
            repeats: 5,
            seed: 1,
            noise: Noise::default(),
            tcp_calibration: true,
        }
    }
}

/// Successes and attempts per action, for each (task code, participant).
pub type Counts = BTreeMap<(&'static str, usize), BTreeMap<Action, (usize, usize)>>;

/// Failed trials by the action that failed and the failure's origin, for each (task code,
/// participant): (assumed, simulated).
pub type FailureCounts = BTreeMap<(&'static str, usize), BTreeMap<Action, (usize, usize)>>;

/// The failed trials of one task whose failure was in one action, by origin.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct OriginCount {
    /// The task's code.
    pub task: &'static str,
    /// The action that failed.
    pub action: Action,
    /// Put in by the hand's failure model (the paper's rates).
    pub assumed: usize,
    /// Produced by the simulation on its own (gaze, intent, reach, grasp geometry).
    pub simulated: usize,
}

/// One trial.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TrialRecord {
    /// Participant, from 1.
    pub subject: usize,
    /// Repeat, from 1.
    pub repeat: usize,
    /// What happened.
    pub outcome: TaskOutcome,
    /// Where its failure came from, if it failed.
    pub origin: Option<Origin>,
}

/// One participant's TCP offset calibration.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Calibration {
    /// Participant, from 1.
    pub subject: usize,
    /// The offset applied to their reaches (gaze point on the hand − TCP, base frame),
    /// metres.
    pub tcp_offset_m: [f64; 3],
}

/// The experiment's result.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TaskReport {
    /// Each participant's TCP offset calibration (empty without it).
    pub calibrations: Vec<Calibration>,
    /// Every trial.
    pub trials: Vec<TrialRecord>,
    /// Failed trials per task and failing action, assumed vs simulated.
    pub failures: Vec<OriginCount>,
    /// Simulated seconds in all.
    pub simulated_s: f64,
}

/// One trial's place in the experiment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrialId {
    /// Participant, from 1.
    pub subject: usize,
    /// The task.
    pub task: Task,
    /// Repeat, from 1.
    pub repeat: usize,
    /// What its world is made of: the trial's own seed (what `gazegrammar demo --seed` would
    /// take), the participant's calibrated TCP offset.
    pub config: SimConfig,
}

/// Where each trial is recorded (the CLI writes one MCAP file per trial).
pub trait TrialRecorders {
    /// The recorder of `trial`, before it runs.
    fn start(&mut self, trial: &TrialId) -> Result<Box<dyn Recorder>, String>;
    /// `trial` has ended: its recording can be closed.
    fn finish(&mut self, trial: &TrialId) -> Result<(), String>;
}

/// Trials recorded nowhere.
struct Unrecorded;

impl TrialRecorders for Unrecorded {
    fn start(&mut self, _: &TrialId) -> Result<Box<dyn Recorder>, String> {
        Ok(Box::new(NoRecorder))
    }
    fn finish(&mut self, _: &TrialId) -> Result<(), String> {
        Ok(())
    }
}

/// Why the experiment stopped.
#[derive(Debug, Error)]
pub enum TaskError {
    /// A trial's world failed.
    #[error(transparent)]
    World(#[from] WorldError),
    /// A trial's recording could not be made or closed.
    #[error("recording subject {} {} repeat {}: {reason}", .trial.subject, .trial.task.code(), .trial.repeat)]
    Record {
        /// The trial.
        trial: Box<TrialId>,
        /// Why.
        reason: String,
    },
}

/// Runs the experiment; `progress` is called after each trial with (done, total).
pub fn run(
    experiment: &TaskExperiment,
    verified: &Verified,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<TaskReport, TaskError> {
    run_recorded(experiment, verified, progress, &mut Unrecorded)
}

/// [`run`], each trial recorded by `recorders`.
pub fn run_recorded(
    experiment: &TaskExperiment,
    verified: &Verified,
    progress: &mut dyn FnMut(usize, usize),
    recorders: &mut dyn TrialRecorders,
) -> Result<TaskReport, TaskError> {
    let total = experiment.subjects * experiment.repeats * 2;
    let mut trials = Vec::with_capacity(total);
    let mut calibrations = Vec::new();
    let mut simulated_s = 0.0;
    for subject in 1..=experiment.subjects {
        let participant = SimConfig {
            cohort: experiment.seed,
            ..SimConfig::new(experiment.seed, subject as u64, experiment.noise)
        };
        let participant = if experiment.tcp_calibration {
            let calibrated = calibrate::calibrated(verified, &participant)?;
            calibrations.extend(calibrated.tcp_offset_m.map(|tcp_offset_m| Calibration {
                subject,
                tcp_offset_m,
            }));
            calibrated
        } else {
            participant
        };
        for task in [Task::PickPourPlace, Task::PickPlace] {
            for repeat in 1..=experiment.repeats {
                let seed = experiment
                    .seed
                    .wrapping_mul(1_000_003)
                    .wrapping_add((repeat as u64) << 8 | u64::from(task == Task::PickPlace));
                let trial = TrialId {
                    subject,
                    task,
                    repeat,
                    config: SimConfig {
                        seed,
                        ..participant
                    },
                };
                let failed = |reason| TaskError::Record {
                    trial: Box::new(trial),
                    reason,
                };
                let recorder = recorders.start(&trial).map_err(failed)?;
                let mut world = World::with_recorder(
                    verified.clone(),
                    &["cup", "bowl"],
                    &trial.config,
                    recorder,
                )?;
                let outcome = world.run_task(task, &mut |_| {})?;
                simulated_s += world.now_s();
                drop(world);
                recorders.finish(&trial).map_err(failed)?;
                trials.push(TrialRecord {
                    subject,
                    repeat,
                    origin: outcome.failure.as_ref().map(|f| f.origin()),
                    outcome,
                });
                progress(trials.len(), total);
            }
        }
    }
    let mut report = TaskReport {
        calibrations,
        trials,
        failures: Vec::new(),
        simulated_s,
    };
    report.failures = report.origin_counts();
    Ok(report)
}

impl TaskReport {
    /// Successes and attempts of each action per (task, subject); Reach1 counts a trial once
    /// (it succeeded if any of its attempts did).
    pub fn counts(&self) -> Counts {
        let mut table = Counts::new();
        for t in &self.trials {
            let row = table.entry((t.outcome.task.code(), t.subject)).or_default();
            let mut seen: BTreeMap<Action, bool> = BTreeMap::new();
            for (action, ok) in &t.outcome.actions {
                let e = seen.entry(*action).or_insert(false);
                *e |= *ok;
            }
            for (action, ok) in seen {
                let c = row.entry(action).or_insert((0, 0));
                c.0 += usize::from(ok);
                c.1 += 1;
            }
        }
        table
    }

    /// Each failed trial counted at the action that failed (its last unsuccessful one), by
    /// origin, per (task, participant).
    pub fn failure_counts(&self) -> FailureCounts {
        let mut table = FailureCounts::new();
        for t in &self.trials {
            let (Some(origin), Some((action, _))) =
                (t.origin, t.outcome.actions.iter().rev().find(|(_, ok)| !ok))
            else {
                continue;
            };
            let row = table.entry((t.outcome.task.code(), t.subject)).or_default();
            let c = row.entry(*action).or_insert((0, 0));
            match origin {
                Origin::Assumed => c.0 += 1,
                Origin::Simulated => c.1 += 1,
            }
        }
        table
    }

    /// [`TaskReport::failure_counts`] summed over the participants.
    fn origin_counts(&self) -> Vec<OriginCount> {
        let mut sums: BTreeMap<(&'static str, Action), (usize, usize)> = BTreeMap::new();
        for ((task, _), row) in self.failure_counts() {
            for (action, (a, s)) in row {
                let e = sums.entry((task, action)).or_insert((0, 0));
                e.0 += a;
                e.1 += s;
            }
        }
        sums.into_iter()
            .map(|((task, action), (assumed, simulated))| OriginCount {
                task,
                action,
                assumed,
                simulated,
            })
            .collect()
    }

    /// Overall success of a task: (successes, trials).
    pub fn overall(&self, task: Task) -> (usize, usize) {
        let of: Vec<_> = self
            .trials
            .iter()
            .filter(|t| t.outcome.task == task)
            .collect();
        (of.iter().filter(|t| t.outcome.success()).count(), of.len())
    }

    /// The paper's table, the overall rates and each failure.
    pub fn table(&self) -> String {
        let counts = self.counts();
        let mut out = String::new();
        for task in [Task::PickPourPlace, Task::PickPlace] {
            out += &format!("{:<4}{:<5}", "ID", "Task");
            for a in task.actions() {
                out += &format!("{:>8}", a.name());
            }
            out.push('\n');
            for ((code, subject), row) in counts.iter().filter(|((c, _), _)| *c == task.code()) {
                out += &format!("P{:<3}{:<5}", subject, code);
                for a in task.actions() {
                    out += &match row.get(a) {
                        Some((ok, n)) => format!("{:>7.0}%", 100.0 * *ok as f64 / *n as f64),
                        None => format!("{:>8}", "-"),
                    };
                }
                out.push('\n');
            }
            let (ok, n) = self.overall(task);
            out += &format!(
                "{} overall: {}/{} = {:.0}%\n",
                task.code(),
                ok,
                n,
                100.0 * ok as f64 / n.max(1) as f64
            );
            for origin in [Origin::Assumed, Origin::Simulated] {
                out += &format!("{:<9}", origin.name());
                for a in task.actions() {
                    let failed = self
                        .failures
                        .iter()
                        .filter(|c| c.task == task.code() && c.action == *a)
                        .map(|c| match origin {
                            Origin::Assumed => c.assumed,
                            Origin::Simulated => c.simulated,
                        })
                        .sum::<usize>();
                    out += &format!("{failed:>8}");
                }
                out.push('\n');
            }
            out.push('\n');
        }
        out += "failed trials by the action that failed: assumed = the hand's failure model \
                (rates from the paper's failure counts), simulated = produced by the simulation\n";
        if !self.calibrations.is_empty() {
            out += "TCP offset calibration (gaze point on the cup held at the hand − TCP), cm:\n";
            for c in &self.calibrations {
                let [x, y, z] = c.tcp_offset_m.map(|v| v * 100.0);
                out += &format!("  P{}: ({x:.1}, {y:.1}, {z:.1})\n", c.subject);
            }
        }
        out += "failures:\n";
        for t in self.trials.iter().filter(|t| !t.outcome.success()) {
            if let (Some(f), Some(origin)) = (&t.outcome.failure, t.origin) {
                out += &format!(
                    "  P{} {} repeat {}: {} ({})\n",
                    t.subject,
                    t.outcome.task.code(),
                    t.repeat,
                    f.cause(),
                    origin.name()
                );
            }
        }
        out
    }

    /// One CSV row per task, participant and action: successes, attempts, and the trials
    /// that failed there, assumed and simulated.
    pub fn csv(&self) -> String {
        let mut failures = self.failure_counts();
        let rows = self
            .counts()
            .into_iter()
            .flat_map(|((code, subject), row)| {
                let failures = failures.remove(&(code, subject)).unwrap_or_default();
                row.into_iter().map(move |(action, (ok, n))| {
                    let (assumed, simulated) = failures.get(&action).copied().unwrap_or((0, 0));
                    vec![
                        code.to_string(),
                        format!("P{subject}"),
                        action.name().to_string(),
                        ok.to_string(),
                        n.to_string(),
                        assumed.to_string(),
                        simulated.to_string(),
                    ]
                })
            });
        super::csv_table(
            &[
                "task",
                "participant",
                "action",
                "successes",
                "attempts",
                "failures_assumed",
                "failures_simulated",
            ],
            rows,
        )
    }

    /// Success per action per task over all participants, for the chart.
    pub fn chart(&self) -> super::svg::Chart {
        let counts = self.counts();
        let actions = [
            Action::Reach1,
            Action::Grasp,
            Action::Reach2,
            Action::Pour,
            Action::Reach3,
            Action::Drop,
        ];
        let groups = [Task::PickPlace, Task::PickPourPlace]
            .iter()
            .map(|task| {
                let bars = actions
                    .iter()
                    .map(|a| {
                        let (ok, n) = counts
                            .iter()
                            .filter(|((c, _), _)| *c == task.code())
                            .filter_map(|(_, row)| row.get(a))
                            .fold((0, 0), |(x, y), (o, m)| (x + o, y + m));
                        (n > 0).then(|| super::svg::Bar {
                            value: 100.0 * ok as f64 / n as f64,
                            error: 0.0,
                        })
                    })
                    .collect();
                (task.code().to_string(), bars)
            })
            .collect();
        super::svg::Chart {
            title: "Success per action (all participants)".to_string(),
            y_label: "success, %".to_string(),
            series: actions.iter().map(|a| a.name().to_string()).collect(),
            groups,
        }
    }
}
