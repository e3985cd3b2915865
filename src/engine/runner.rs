//! The engine: a compiled machine run on timestamped inputs, its plans executed through the
//! safety layer on an arm and a glove. Same inputs, same devices -> same events.

use thiserror::Error;

mod recovery;
mod take;

use super::arm::Arm;
use super::body::HeadPose;
use super::config::{ConfigError, EngineConfig};
use super::event::{Event, EventKind, FaultReason, IgnoreReason};
use super::executor::{Executor, ExecutorConfig, Progress};
use super::glove::Glove;
use super::input::{Input, InputError};
use super::plan::Plan;
use super::safety::SafeArm;
use super::step;
use crate::catalog::{Catalog, ClassId};
use crate::grammar::span::Span;
use crate::machine::{Machine, StateId, TransitionId, Trigger, Verified};
use crate::perception::Observation;
use crate::perception::grasp::GraspState;

/// Why an engine cannot be built from a verified machine and a configuration. The machine's
/// own faults below are refused by the verifier first (E037, E035, E046) and checked again
/// here.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum EngineError {
    /// The configuration is invalid.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The machine's initial state does not exist.
    #[error("the machine has no initial state")]
    NoInitialState,
    /// The grammar calls an action the catalogue lacks.
    #[error("{span}: no action `{action}` in the catalogue")]
    UnknownAction {
        /// The action.
        action: String,
        /// The call.
        span: Span,
    },
    /// A transition not triggered by an intent would move the arm.
    #[error("{span}: a transition that moves the arm must be triggered by an intent")]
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
    glove_fault_reported: bool,
    automatic_budget: usize,
    progress: Vec<Progress>,
}

impl<A: Arm, G: Glove> Engine<A, G> {
    /// An engine in the verified machine's initial state, driving `arm` (behind the safety
    /// layer built from `config.safety`) and `glove`.
    pub fn new(
        verified: Verified,
        config: EngineConfig,
        arm: A,
        glove: G,
    ) -> Result<Self, EngineError> {
        config.validate()?;
        let (machine, catalog) = verified.into_parts();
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
            glove_fault_reported: false,
            automatic_budget: AUTOMATIC_BUDGET,
            progress: Vec::new(),
        })
    }

    /// The arm (without its safety layer) and the glove, ending the engine (to run another
    /// machine on the same devices).
    pub fn into_devices(self) -> (A, G) {
        (self.arm.into_inner(), self.glove)
    }

    /// The current state (while a plan runs: the state it started from).
    pub fn state(&self) -> StateId {
        self.state
    }

    /// The machine.
    pub fn machine(&self) -> &Machine {
        &self.machine
    }

    /// The catalogue the machine was verified against.
    pub fn catalog(&self) -> &Catalog {
        &self.catalog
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

    /// The user's head pose from the head track, in the base frame: the safety layer keeps
    /// the arm from the head, neck and face where they are now, and no motion starts while
    /// the newest pose is older than the body model allows. Poses come at their own rate, so
    /// they are not inputs in time order: an older one than the newest is ignored, as is one
    /// whose time is not finite.
    pub fn head_pose(&mut self, head: HeadPose) {
        if head.time_s.is_finite() {
            self.arm.set_head_pose(head);
        }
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
        let polled = self
            .executor
            .poll(now, &mut self.arm, &mut self.glove, &mut progress);
        for p in progress.drain(..) {
            self.on_progress(now, p, events);
        }
        self.progress = progress;
        self.watch_arm(now, polled, events);
        self.watch_glove(now, events);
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
            Progress::StepStarted {
                index,
                action,
                primitive,
            } => {
                let action = self.machine.transitions[transition.0].actions[action]
                    .name
                    .clone();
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
}
