//! The engine: a compiled machine run on timestamped inputs, its plans executed through the
//! safety layer on an arm and a glove. Same inputs, same devices -> same events.

use thiserror::Error;

use super::arm::{Arm, ArmStatus};
use super::config::{ConfigError, EngineConfig};
use super::event::{DeviceFault, Event, EventKind, FaultReason, IgnoreReason};
use super::executor::{Executor, ExecutorConfig, Progress};
use super::glove::{Glove, GloveStatus};
use super::input::{Input, InputError};
use super::plan::{self, Plan, PlanContext, PlanError, Primitive};
use super::safety::SafeArm;
use super::step;
use crate::catalog::{Catalog, ClassId, HoldsChange};
use crate::grammar::span::Span;
use crate::machine::{Machine, StateId, Stimulus, TransitionId, Trigger};
use crate::perception::grasp::GraspState;
use crate::perception::{GazedObject, Observation};

/// Why an engine cannot be built from a machine, a catalogue and a configuration.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum EngineError {
    /// The configuration is invalid.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The machine's initial state does not exist.
    #[error("the machine has no initial state")]
    NoInitialState,
    /// The grammar calls an action the catalogue lacks.
    #[error("{span:?}: no action `{action}` in the catalogue")]
    UnknownAction {
        /// The action.
        action: String,
        /// The call.
        span: Span,
    },
    /// A transition not triggered by an intent would move the arm.
    #[error("{span:?}: a transition that moves the arm must be triggered by an intent")]
    MovesWithoutIntent {
        /// The transition.
        span: Span,
    },
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Mode {
    /// Waiting for an intent.
    Ready,
    /// A plan runs for `transition`, leading to `to`; `automatic` when the transition was
    /// not triggered by an intent (entry, grasp_lost, action_failed).
    Running {
        transition: TransitionId,
        to: StateId,
        gazed: Option<ClassId>,
        automatic: bool,
    },
    /// Emergency stop until reset.
    Halted,
}

/// Automatic transitions (entry, grasp_lost, action_failed) one input may take before the
/// engine calls it a loop.
const AUTOMATIC_BUDGET: usize = 64;

/// The runtime engine.
#[derive(Debug)]
pub struct Engine<A: Arm, G: Glove> {
    machine: Machine,
    catalog: Catalog,
    config: EngineConfig,
    arm: SafeArm<A>,
    glove: G,
    executor: Executor,
    state: StateId,
    held: Option<ClassId>,
    mode: Mode,
    last_time_s: f64,
    started: bool,
    grasp: Option<GraspState>,
    arm_fault_reported: bool,
    automatic_budget: usize,
    progress: Vec<Progress>,
}

impl<A: Arm, G: Glove> Engine<A, G> {
    /// An engine in the machine's initial state, driving `arm` (behind the safety layer built
    /// from `config.safety`) and `glove`.
    pub fn new(
        machine: Machine,
        catalog: Catalog,
        config: EngineConfig,
        arm: A,
        glove: G,
    ) -> Result<Self, EngineError> {
        config.validate()?;
        if machine.states.get(machine.initial.0).is_none() {
            return Err(EngineError::NoInitialState);
        }
        for t in &machine.transitions {
            let mut moves = false;
            for call in &t.actions {
                let action =
                    catalog
                        .action(&call.name)
                        .ok_or_else(|| EngineError::UnknownAction {
                            action: call.name.clone(),
                            span: call.span.clone(),
                        })?;
                moves |= action.moves_arm() || call.moves_arm;
            }
            if moves && !matches!(t.trigger, Trigger::Intent { .. }) {
                return Err(EngineError::MovesWithoutIntent {
                    span: t.span.clone(),
                });
            }
        }
        let arm = SafeArm::new(arm, config.safety.clone()).map_err(ConfigError::from)?;
        let executor = Executor::new(ExecutorConfig {
            step_timeout_margin_s: config.step_timeout_margin_s,
            position_tolerance_m: config.position_tolerance_m,
            angle_tolerance_rad: config.angle_tolerance_rad,
        });
        Ok(Engine {
            state: machine.initial,
            machine,
            catalog,
            config,
            arm,
            glove,
            executor,
            held: None,
            mode: Mode::Ready,
            last_time_s: f64::NEG_INFINITY,
            started: false,
            grasp: None,
            arm_fault_reported: false,
            automatic_budget: AUTOMATIC_BUDGET,
            progress: Vec::new(),
        })
    }

    /// The current state (while a plan runs: the state it started from).
    pub fn state(&self) -> StateId {
        self.state
    }

    /// The machine.
    pub fn machine(&self) -> &Machine {
        &self.machine
    }

    /// True while a plan runs.
    pub fn is_busy(&self) -> bool {
        matches!(self.mode, Mode::Running { .. })
    }

    /// True after an emergency stop, until a reset.
    pub fn is_halted(&self) -> bool {
        self.mode == Mode::Halted
    }

    /// The class of the object the hand holds, as far as the engine knows.
    pub fn held(&self) -> Option<ClassId> {
        self.held
    }

    /// The running plan and its current step.
    pub fn plan(&self) -> Option<(&Plan, usize)> {
        self.executor.current()
    }

    /// The arm behind its safety layer (read-only).
    pub fn arm(&self) -> &SafeArm<A> {
        &self.arm
    }

    /// The glove (read-only).
    pub fn glove(&self) -> &G {
        &self.glove
    }

    /// Handles one input and appends the events it caused to `events`. Inputs must come in
    /// time order; an input that is not is refused and changes nothing.
    pub fn handle(&mut self, input: &Input, events: &mut Vec<Event>) -> Result<(), InputError> {
        let now = input.time_s();
        if !now.is_finite() {
            return Err(InputError::TimeNotFinite(now));
        }
        if now < self.last_time_s {
            return Err(InputError::OutOfOrder {
                time_s: now,
                last_s: self.last_time_s,
            });
        }
        if let Input::Observation(o) = input
            && o.dwell.is_nan()
        {
            return Err(InputError::DwellNotANumber);
        }
        self.last_time_s = now;
        self.automatic_budget = AUTOMATIC_BUDGET;
        if !self.started {
            self.started = true;
            self.enter(now, self.state, true, events);
        }
        match input {
            Input::Observation(o) => self.observe(o, events),
            Input::Grasp { state, .. } => self.grasp_read(now, *state, events),
            Input::Tick { .. } => self.tick(now, events),
            Input::Fault { reason, .. } => {
                self.fail(now, FaultReason::External(reason.clone()), events)
            }
            Input::EmergencyStop { .. } => self.emergency_stop(now, events),
            Input::Reset { .. } => self.reset(now, events),
        }
        Ok(())
    }

    fn push(events: &mut Vec<Event>, time_s: f64, kind: EventKind) {
        events.push(Event { time_s, kind });
    }

    /// Drops any running plan, tells the arm to stop and reports the fault: every fault
    /// event comes with a stop.
    fn report_fault(&mut self, now: f64, reason: FaultReason, events: &mut Vec<Event>) {
        // Best effort: the fault is reported whether or not the arm accepts the stop.
        let _ = self.executor.cancel(now, &mut self.arm);
        Self::push(events, now, EventKind::Fault { reason });
    }

    fn observe(&mut self, o: &Observation, events: &mut Vec<Event>) {
        let now = o.time_s;
        if let (Some(g), true) = (&o.gazed, o.dwell > 0.0) {
            Self::push(
                events,
                now,
                EventKind::Dwell {
                    track_id: g.track_id,
                    class: g.class,
                    progress: o.dwell.min(1.0),
                },
            );
        }
        if !o.intent {
            return;
        }
        let ignored = match (&self.mode, &o.gazed) {
            (Mode::Halted, _) => Some(IgnoreReason::Halted),
            (Mode::Running { .. }, _) => Some(IgnoreReason::Busy),
            (Mode::Ready, None) => Some(IgnoreReason::NoObject),
            (Mode::Ready, Some(_)) => self.device_fault().map(IgnoreReason::DeviceFault),
        };
        if let Some(reason) = ignored {
            Self::push(events, now, EventKind::IntentIgnored { reason });
            return;
        }
        let Some(gazed) = o.gazed else { return };
        match step::choose(&self.machine, self.state, &step::intent_stimulus(&gazed)) {
            Ok(t) => self.take(now, t, Some(&gazed), events),
            Err(reason) => Self::push(events, now, EventKind::IntentIgnored { reason }),
        }
    }

    /// The fault the arm or the glove reports, if any.
    fn device_fault(&self) -> Option<DeviceFault> {
        if let ArmStatus::Fault(f) = self.arm.status() {
            return Some(DeviceFault::Arm(f));
        }
        if let GloveStatus::Fault(f) = self.glove.status() {
            return Some(DeviceFault::Glove(f));
        }
        None
    }

    /// Checks and starts a transition. Moving plans are checked against the safety limits
    /// and the arm's reach before anything is reported as chosen.
    fn take(
        &mut self,
        now: f64,
        id: TransitionId,
        gazed: Option<&GazedObject>,
        events: &mut Vec<Event>,
    ) {
        let Some(transition) = self.machine.transitions.get(id.0) else {
            return;
        };
        if !matches!(transition.trigger, Trigger::Intent { .. }) {
            if self.automatic_budget == 0 {
                self.report_fault(now, FaultReason::AutomaticLoop(self.state), events);
                return;
            }
            self.automatic_budget -= 1;
        }
        let plan = match self.build_plan(id, gazed) {
            Ok(plan) => plan,
            Err(e) => {
                let reason = match e {
                    PlanError::TargetMissing { .. } | PlanError::TargetNotFinite => {
                        IgnoreReason::TargetMissing(e)
                    }
                    _ => IgnoreReason::InvalidPlan(e),
                };
                Self::push(events, now, EventKind::IntentIgnored { reason });
                return;
            }
        };
        if let Err(reason) = self.check_plan(&plan) {
            Self::push(events, now, EventKind::IntentIgnored { reason });
            return;
        }
        let to = transition.to;
        Self::push(
            events,
            now,
            EventKind::TransitionChosen {
                transition: id,
                from: self.state,
                to,
                span: transition.span.clone(),
            },
        );
        if plan.steps.is_empty() {
            self.apply_changes(id, gazed.map(|g| g.class));
            self.enter(now, to, true, events);
            return;
        }
        let steps = plan.steps.len();
        if self.executor.start(plan).is_err() {
            Self::push(
                events,
                now,
                EventKind::IntentIgnored {
                    reason: IgnoreReason::Busy,
                },
            );
            return;
        }
        let automatic = !matches!(transition.trigger, Trigger::Intent { .. });
        self.mode = Mode::Running {
            transition: id,
            to,
            gazed: gazed.map(|g| g.class),
            automatic,
        };
        Self::push(
            events,
            now,
            EventKind::PlanStarted {
                transition: id,
                steps,
            },
        );
        // An intent's plan starts at once; an automatic one at the next tick, so a failing
        // recovery cannot recurse into another.
        if !automatic {
            self.tick(now, events);
        }
    }

    fn build_plan(&self, id: TransitionId, gazed: Option<&GazedObject>) -> Result<Plan, PlanError> {
        let start = self.arm.pose();
        let held = self.held.and_then(|c| self.catalog.objects.class(c));
        let tip_base = step::tip_offset_base(&self.config.grasp_offset_m, held);
        let ctx = PlanContext {
            catalog: &self.catalog,
            config: &self.config,
            start,
            gaze: gazed.and_then(|g| g.target),
            tip_m: start.rotation.inverse() * tip_base,
        };
        let actions = self
            .machine
            .transitions
            .get(id.0)
            .map_or(&[][..], |t| &t.actions[..]);
        plan::build(id, actions, &ctx)
    }

    /// Every arm step of the plan within the safety limits and reachable.
    fn check_plan(&self, plan: &Plan) -> Result<(), IgnoreReason> {
        let limits = self.arm.limits();
        for s in &plan.steps {
            match &s.primitive {
                Primitive::MoveLinear { target, limits: l } => {
                    limits
                        .check_segment(&s.start, target)
                        .map_err(IgnoreReason::Unsafe)?;
                    check_speed(l.speed_m_s, limits.max_speed_m_s, "speed (m/s)")?;
                    self.arm
                        .inner()
                        .check_reachable(target)
                        .map_err(IgnoreReason::Unreachable)?;
                }
                Primitive::RotateTool {
                    rotation,
                    limits: l,
                    target,
                } => {
                    limits
                        .check_rotation(&s.start, rotation)
                        .map_err(IgnoreReason::Unsafe)?;
                    check_speed(
                        l.speed_rad_s,
                        limits.max_angular_speed_rad_s,
                        "angular speed (rad/s)",
                    )?;
                    self.arm
                        .inner()
                        .check_reachable(target)
                        .map_err(IgnoreReason::Unreachable)?;
                }
                Primitive::GloveClose { .. } | Primitive::GloveOpen | Primitive::Wait { .. } => {}
            }
        }
        Ok(())
    }

    /// Records what the transition's actions change in what the hand holds.
    fn apply_changes(&mut self, id: TransitionId, gazed: Option<ClassId>) {
        let Some(t) = self.machine.transitions.get(id.0) else {
            return;
        };
        for call in &t.actions {
            match self
                .catalog
                .action(&call.name)
                .and_then(|a| a.changes.holds)
            {
                Some(HoldsChange::Gazed) => self.held = gazed,
                Some(HoldsChange::Nothing) => self.held = None,
                None => {}
            }
        }
    }

    /// Enters `state`: runs its entry transition at once, or else (with `check_glove`) checks
    /// the last glove reading against it.
    fn enter(&mut self, now: f64, state: StateId, check_glove: bool, events: &mut Vec<Event>) {
        if state != self.state {
            self.state = state;
            Self::push(events, now, EventKind::Entered { state });
        }
        if !step::holds_object(&self.machine.states[state.0]) {
            self.held = None;
        }
        if self.device_fault().is_some() {
            return;
        }
        if let Some(entry) = self.machine.entry(state) {
            self.take(now, entry, None, events);
        } else if check_glove && self.mode == Mode::Ready {
            self.check_grasp(now, events);
        }
    }

    fn tick(&mut self, now: f64, events: &mut Vec<Event>) {
        let mut progress = std::mem::take(&mut self.progress);
        progress.clear();
        self.executor
            .poll(now, &mut self.arm, &mut self.glove, &mut progress);
        for p in progress.drain(..) {
            self.on_progress(now, p, events);
        }
        self.progress = progress;
        self.watch_arm(now, events);
    }

    fn on_progress(&mut self, now: f64, p: Progress, events: &mut Vec<Event>) {
        let Mode::Running {
            transition,
            to,
            gazed,
            automatic,
        } = self.mode
        else {
            return;
        };
        match p {
            Progress::StepStarted { index } => {
                let Some((plan, _)) = self.executor.current() else {
                    return;
                };
                let Some(step) = plan.steps.get(index) else {
                    return;
                };
                let action = self.machine.transitions[transition.0].actions[step.action]
                    .name
                    .clone();
                let primitive = step.primitive;
                Self::push(
                    events,
                    now,
                    EventKind::StepStarted {
                        index,
                        action,
                        primitive,
                    },
                );
            }
            Progress::StepFinished { index } => {
                Self::push(events, now, EventKind::StepFinished { index });
            }
            Progress::PlanFinished => {
                self.mode = Mode::Ready;
                self.apply_changes(transition, gazed);
                Self::push(
                    events,
                    now,
                    EventKind::PlanFinished {
                        transition,
                        state: to,
                    },
                );
                self.enter(now, to, true, events);
            }
            Progress::PlanFailed { index, failure } => {
                self.mode = Mode::Ready;
                // What the failed plan may have grasped, for reconciling.
                self.apply_changes(transition, gazed);
                let reason = FaultReason::Step {
                    transition,
                    index,
                    failure,
                };
                self.fail_and_recover(now, reason, !automatic, events);
            }
        }
    }

    /// Reports an arm fault that happens while no plan runs, once.
    fn watch_arm(&mut self, now: f64, events: &mut Vec<Event>) {
        match self.arm.status() {
            ArmStatus::Fault(f) if !self.is_busy() => {
                if !self.arm_fault_reported {
                    self.arm_fault_reported = true;
                    self.fail(now, FaultReason::Arm(f), events);
                }
            }
            ArmStatus::Fault(_) => {}
            _ => self.arm_fault_reported = false,
        }
    }

    /// A failure: stop the arm, report, set the state that matches the glove, fire the
    /// grammar's `action_failed` transition if it has one, run entry transitions.
    fn fail(&mut self, now: f64, reason: FaultReason, events: &mut Vec<Event>) {
        self.fail_and_recover(now, reason, true, events);
    }

    /// As [`fail`](Self::fail); without `recover` (a recovery plan itself failed) the state is
    /// reconciled and nothing more starts.
    fn fail_and_recover(
        &mut self,
        now: f64,
        reason: FaultReason,
        recover: bool,
        events: &mut Vec<Event>,
    ) {
        let halted = self.mode == Mode::Halted;
        if !halted {
            self.mode = Mode::Ready;
        }
        if let ArmStatus::Fault(_) = self.arm.status() {
            self.arm_fault_reported = true;
        }
        self.report_fault(now, reason, events);
        if halted {
            return;
        }
        self.reconcile(now, events);
        if !recover {
            return;
        }
        if let Some(t) = self.machine.fire(self.state, &Stimulus::ActionFailed) {
            self.recover(now, t, events);
        } else {
            let state = self.state;
            self.enter(now, state, false, events);
        }
    }

    fn recover(&mut self, now: f64, t: TransitionId, events: &mut Vec<Event>) {
        let span = self.machine.transitions[t.0].span.clone();
        Self::push(
            events,
            now,
            EventKind::Recovery {
                transition: t,
                span,
            },
        );
        self.take(now, t, None, events);
    }

    /// Sets the state that matches the last glove reading.
    fn reconcile(&mut self, now: f64, events: &mut Vec<Event>) {
        let Some(observed) = self.grasp else {
            return;
        };
        let held_bits = self
            .held
            .and_then(|c| self.catalog.objects.class(c))
            .map(|c| c.affordances);
        match step::matching_state(&self.machine, self.state, observed, held_bits) {
            Some(to) if to != self.state => {
                let from = self.state;
                Self::push(
                    events,
                    now,
                    EventKind::StateReconciled { from, to, observed },
                );
                self.state = to;
                if !step::holds_object(&self.machine.states[to.0]) {
                    self.held = None;
                }
            }
            Some(_) => {}
            None => self.report_fault(now, FaultReason::NoMatchingState(observed), events),
        }
    }

    fn grasp_read(&mut self, now: f64, observed: GraspState, events: &mut Vec<Event>) {
        self.grasp = Some(observed);
        if self.mode == Mode::Ready {
            self.check_grasp(now, events);
        }
    }

    /// Compares the last glove reading with the state: `grasp_lost` when an object is lost,
    /// a fault and a reconciled state when the reading contradicts the state.
    fn check_grasp(&mut self, now: f64, events: &mut Vec<Event>) {
        let Some(observed) = self.grasp else {
            return;
        };
        let state = &self.machine.states[self.state.0];
        if step::agrees(state, observed) {
            return;
        }
        if step::holds_object(state)
            && observed == GraspState::ClosedEmpty
            && let Some(t) = self.machine.fire(self.state, &Stimulus::GraspLost)
        {
            self.recover(now, t, events);
            return;
        }
        let reason = FaultReason::GloveContradicts {
            state: self.state,
            observed,
        };
        self.fail(now, reason, events);
    }

    fn emergency_stop(&mut self, now: f64, events: &mut Vec<Event>) {
        let _ = self.executor.cancel(now, &mut self.arm);
        self.mode = Mode::Halted;
        Self::push(events, now, EventKind::Halted);
    }

    /// An explicit reset: clears a latched arm fault, lifts the halt, sets the state that
    /// matches the glove. Ignored while a plan runs.
    fn reset(&mut self, now: f64, events: &mut Vec<Event>) {
        if self.is_busy() {
            return;
        }
        if let Err(e) = self.arm.clear_fault(now) {
            self.report_fault(now, FaultReason::ArmDriver(e), events);
            return;
        }
        self.arm_fault_reported = false;
        self.mode = Mode::Ready;
        Self::push(events, now, EventKind::Reset);
        self.reconcile(now, events);
        let state = self.state;
        self.enter(now, state, false, events);
    }
}

fn check_speed(requested: f64, limit: f64, quantity: &'static str) -> Result<(), IgnoreReason> {
    if requested.is_finite() && requested > 0.0 && requested <= limit {
        Ok(())
    } else {
        Err(IgnoreReason::Unsafe(
            super::safety::SafetyViolation::AboveLimit {
                quantity,
                requested,
                limit,
            },
        ))
    }
}
