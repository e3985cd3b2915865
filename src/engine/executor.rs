//! The executor: runs a [`Plan`] on an arm and a glove, one primitive at a time, each with a
//! timeout, cancellable. Poll-driven: every `poll(now)` advances the devices and the plan and
//! reports what happened as [`Progress`] values.

use thiserror::Error;

use super::arm::{Arm, ArmError, ArmFault, ArmStatus};
use super::glove::{Glove, GloveError, GloveFault, GloveStatus};
use super::plan::{Plan, PlanStep, Primitive};

/// Why a step failed.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum StepFailure {
    /// The arm refused or failed a command (including refusals of the safety layer).
    #[error("arm: {0}")]
    Arm(#[from] ArmError),
    /// The glove refused or failed a command.
    #[error("glove: {0}")]
    Glove(#[from] GloveError),
    /// The arm reported a fault.
    #[error("arm fault: {0}")]
    ArmFault(ArmFault),
    /// The glove reported a fault.
    #[error("glove fault: {0}")]
    GloveFault(GloveFault),
    /// The step ran longer than its nominal time plus the margin.
    #[error("the step did not finish within {limit_s:.3} s")]
    Timeout {
        /// The time allowed, seconds.
        limit_s: f64,
    },
}

/// What a poll of the executor reports.
#[derive(Clone, Debug, PartialEq)]
pub enum Progress {
    /// Step `index` of the plan was issued (with what it is, since a plan that finishes in
    /// the same poll is gone by the time the progress is read).
    StepStarted {
        /// The step's index in the plan.
        index: usize,
        /// Index of its action in the transition's plan.
        action: usize,
        /// The call.
        primitive: Primitive,
    },
    /// Step `index` finished.
    StepFinished {
        /// The step's index in the plan.
        index: usize,
    },
    /// The last step finished.
    PlanFinished,
    /// Step `index` failed; the arm was told to stop and the plan was dropped.
    PlanFailed {
        /// The step's index in the plan.
        index: usize,
        /// Why.
        failure: StepFailure,
    },
}

/// How the executor judges that a step is done.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExecutorConfig {
    /// How much longer than its nominal duration a step may run, seconds.
    pub step_timeout_margin_s: f64,
    /// How close to its target the TCP must come, metres.
    pub position_tolerance_m: f64,
    /// How close to its target orientation the tool must come, radians.
    pub angle_tolerance_rad: f64,
}

#[derive(Clone, Debug)]
struct Running {
    plan: Plan,
    index: usize,
    /// When the current step was issued, if it was.
    issued_s: Option<f64>,
}

/// Runs one plan at a time.
#[derive(Clone, Debug)]
pub struct Executor {
    config: ExecutorConfig,
    running: Option<Running>,
}

/// The executor already runs a plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Error)]
#[error("a plan is already running")]
pub struct Busy;

impl Executor {
    /// An idle executor.
    pub fn new(config: ExecutorConfig) -> Self {
        Executor {
            config,
            running: None,
        }
    }

    /// True while a plan runs.
    pub fn is_running(&self) -> bool {
        self.running.is_some()
    }

    /// The running plan and the index of its current step.
    pub fn current(&self) -> Option<(&Plan, usize)> {
        self.running.as_ref().map(|r| (&r.plan, r.index))
    }

    /// Accepts a plan; its first step is issued at the next poll.
    pub fn start(&mut self, plan: Plan) -> Result<(), Busy> {
        if self.running.is_some() {
            return Err(Busy);
        }
        self.running = Some(Running {
            plan,
            index: 0,
            issued_s: None,
        });
        Ok(())
    }

    /// Drops the running plan, if any, and tells the arm to stop.
    pub fn cancel(&mut self, now_s: f64, arm: &mut dyn Arm) -> Result<(), ArmError> {
        self.running = None;
        arm.stop(now_s)
    }

    /// Polls the devices, then advances the plan: finishes the current step if it is done,
    /// issues the next one, fails the plan on an error, a fault or a timeout. With no plan
    /// running, returns the arm driver's poll error, if any (with a plan, it fails the plan).
    pub fn poll(
        &mut self,
        now_s: f64,
        arm: &mut dyn Arm,
        glove: &mut dyn Glove,
        progress: &mut Vec<Progress>,
    ) -> Result<(), ArmError> {
        let arm_polled = arm.poll(now_s);
        let glove_polled = glove.poll(now_s);
        let Some(running) = self.running.as_mut() else {
            return arm_polled.map(|_| ());
        };
        let outcome = advance(
            running,
            &self.config,
            now_s,
            arm,
            glove,
            progress,
            arm_polled,
            glove_polled,
        );
        match outcome {
            Ok(true) => {
                self.running = None;
                progress.push(Progress::PlanFinished);
            }
            Ok(false) => {}
            Err(failure) => {
                let index = running.index;
                self.running = None;
                // The stop is best effort: a faulted or disconnected arm may refuse it, and
                // the failure is reported either way.
                let _ = arm.stop(now_s);
                progress.push(Progress::PlanFailed { index, failure });
            }
        }
        Ok(())
    }
}

/// Advances the plan as far as it goes at `now_s`; `Ok(true)` when it finished.
#[allow(clippy::too_many_arguments)]
fn advance(
    running: &mut Running,
    config: &ExecutorConfig,
    now_s: f64,
    arm: &mut dyn Arm,
    glove: &mut dyn Glove,
    progress: &mut Vec<Progress>,
    arm_polled: Result<ArmStatus, ArmError>,
    glove_polled: Result<GloveStatus, GloveError>,
) -> Result<bool, StepFailure> {
    if let ArmStatus::Fault(f) = arm_polled? {
        return Err(StepFailure::ArmFault(f));
    }
    if let GloveStatus::Fault(f) = glove_polled? {
        return Err(StepFailure::GloveFault(f));
    }
    loop {
        let Some(step) = running.plan.steps.get(running.index) else {
            return Ok(true);
        };
        let issued_s = match running.issued_s {
            Some(t) => t,
            None => {
                issue(step, now_s, arm, glove)?;
                running.issued_s = Some(now_s);
                progress.push(Progress::StepStarted {
                    index: running.index,
                    action: step.action,
                    primitive: step.primitive,
                });
                now_s
            }
        };
        if !is_done(step, config, now_s, issued_s, arm, glove) {
            let limit_s = step.nominal_s + config.step_timeout_margin_s;
            if now_s - issued_s > limit_s {
                return Err(StepFailure::Timeout { limit_s });
            }
            return Ok(false);
        }
        progress.push(Progress::StepFinished {
            index: running.index,
        });
        running.index += 1;
        running.issued_s = None;
    }
}

fn issue(
    step: &PlanStep,
    now_s: f64,
    arm: &mut dyn Arm,
    glove: &mut dyn Glove,
) -> Result<(), StepFailure> {
    match &step.primitive {
        Primitive::MoveLinear { target, limits } => arm.move_linear(now_s, target, limits)?,
        Primitive::RotateTool {
            rotation, limits, ..
        } => arm.rotate_tool(now_s, rotation, limits)?,
        Primitive::GloveClose { force } => glove.close(now_s, *force)?,
        Primitive::GloveOpen => glove.open(now_s)?,
        Primitive::Wait { .. } => {}
    }
    Ok(())
}

fn is_done(
    step: &PlanStep,
    config: &ExecutorConfig,
    now_s: f64,
    issued_s: f64,
    arm: &dyn Arm,
    glove: &dyn Glove,
) -> bool {
    match &step.primitive {
        Primitive::MoveLinear { target, .. } | Primitive::RotateTool { target, .. } => {
            let pose = arm.pose();
            arm.status() == ArmStatus::Steady
                && pose.distance(target) <= config.position_tolerance_m
                && pose.angle_to(target) <= config.angle_tolerance_rad
        }
        // The glove's status is only trusted from a poll after the command.
        Primitive::GloveClose { .. } | Primitive::GloveOpen => {
            now_s > issued_s && glove.status() == GloveStatus::Still
        }
        Primitive::Wait { duration_s } => now_s - issued_s >= *duration_s,
    }
}
