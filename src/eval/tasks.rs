//! The integrated system experiment (paper, "Evaluation of the integrated robotic system"):
//! subjects × repeats × {PP, PPP} in freshly randomised scenes, three attempts for the first
//! reach; success per action per task and participant, overall success, each failure with
//! its cause.

use std::collections::BTreeMap;

use serde::Serialize;
use thiserror::Error;

use crate::machine::Verified;
use crate::session::{NoRecorder, Recorder};
use crate::sim::{Action, Noise, SimConfig, Task, TaskOutcome, World, WorldError};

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
}

impl Default for TaskExperiment {
    /// The paper's size with the default noise, seed 1.
    fn default() -> Self {
        TaskExperiment {
            subjects: 5,
            repeats: 5,
            seed: 1,
            noise: Noise::default(),
        }
    }
}

/// Successes and attempts per action, for each (task code, participant).
pub type Counts = BTreeMap<(&'static str, usize), BTreeMap<Action, (usize, usize)>>;

/// One trial.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TrialRecord {
    /// Participant, from 1.
    pub subject: usize,
    /// Repeat, from 1.
    pub repeat: usize,
    /// What happened.
    pub outcome: TaskOutcome,
}

/// The experiment's result.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TaskReport {
    /// Every trial.
    pub trials: Vec<TrialRecord>,
    /// Simulated seconds in all.
    pub simulated_s: f64,
}

/// One trial's place in the experiment.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TrialId {
    /// Participant, from 1.
    pub subject: usize,
    /// The task.
    pub task: Task,
    /// Repeat, from 1.
    pub repeat: usize,
    /// The trial's own seed (what `gazegrammar demo --seed` would take).
    pub seed: u64,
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
        trial: TrialId,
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
    let mut simulated_s = 0.0;
    for subject in 1..=experiment.subjects {
        for task in [Task::PickPourPlace, Task::PickPlace] {
            for repeat in 1..=experiment.repeats {
                let trial = TrialId {
                    subject,
                    task,
                    repeat,
                    seed: experiment
                        .seed
                        .wrapping_mul(1_000_003)
                        .wrapping_add((repeat as u64) << 8 | u64::from(task == Task::PickPlace)),
                };
                let config = SimConfig {
                    seed: trial.seed,
                    subject: subject as u64,
                    noise: experiment.noise,
                };
                let failed = |reason| TaskError::Record { trial, reason };
                let recorder = recorders.start(&trial).map_err(failed)?;
                let mut world =
                    World::with_recorder(verified.clone(), &["cup", "bowl"], &config, recorder)?;
                let outcome = world.run_task(task, &mut |_| {})?;
                simulated_s += world.now_s();
                drop(world);
                recorders.finish(&trial).map_err(failed)?;
                trials.push(TrialRecord {
                    subject,
                    repeat,
                    outcome,
                });
                progress(trials.len(), total);
            }
        }
    }
    Ok(TaskReport {
        trials,
        simulated_s,
    })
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
                "{} overall: {}/{} = {:.0}%\n\n",
                task.code(),
                ok,
                n,
                100.0 * ok as f64 / n.max(1) as f64
            );
        }
        out += "failures:\n";
        for t in self.trials.iter().filter(|t| !t.outcome.success()) {
            if let Some(f) = &t.outcome.failure {
                out += &format!(
                    "  P{} {} repeat {}: {}\n",
                    t.subject,
                    t.outcome.task.code(),
                    t.repeat,
                    f.cause()
                );
            }
        }
        out
    }

    /// One CSV row per task, participant and action.
    pub fn csv(&self) -> String {
        let rows = self
            .counts()
            .into_iter()
            .flat_map(|((code, subject), row)| {
                row.into_iter().map(move |(action, (ok, n))| {
                    vec![
                        code.to_string(),
                        format!("P{subject}"),
                        action.name().to_string(),
                        ok.to_string(),
                        n.to_string(),
                    ]
                })
            });
        super::csv_table(
            &["task", "participant", "action", "successes", "attempts"],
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
