//! Failures and recovery: every fault stops the arm and the glove; the state is set to what
//! the glove reads; the grammar's failure transitions fire; the emergency stop halts until a
//! reset. A grasp lost while a plan carries an object stops the plan at once.

use super::{Engine, Mode};
use crate::catalog::ClassId;
use crate::engine::arm::{Arm, ArmError, ArmStatus};
use crate::engine::event::{Event, EventKind, FaultReason, StopCause};
use crate::engine::glove::{Glove, GloveStatus, GloveStop};
use crate::engine::step;
use crate::machine::{StateId, Stimulus, TransitionId};
use crate::perception::grasp::GraspState;

impl<A: Arm, G: Glove> Engine<A, G> {
    /// Drops any running plan, tells the arm and the glove to stop and reports the fault:
    /// every fault event comes with a stop of both.
    pub(super) fn report_fault(&mut self, now: f64, reason: FaultReason, events: &mut Vec<Event>) {
        // Best effort: the fault is reported whether or not the arm accepts the stop.
        let _ = self.executor.cancel(now, &mut self.arm);
        Self::push(events, now, EventKind::Fault { reason });
        self.stop_glove(now, StopCause::Fault, events);
    }

    /// Tells the glove to hold where it is, or to open, as configured. Best effort: a glove
    /// that cannot be reached stops on its own (its watchdog hears nothing from the host).
    pub(super) fn stop_glove(&mut self, now: f64, cause: StopCause, events: &mut Vec<Event>) {
        let how = self.config.glove_on_stop;
        let _ = match how {
            GloveStop::Hold => self.glove.hold(now),
            GloveStop::Open => self.glove.open(now),
        };
        Self::push(events, now, EventKind::GloveStopped { how, cause });
    }

    /// Reports a glove fault that happens while no plan runs, once.
    pub(super) fn watch_glove(&mut self, now: f64, events: &mut Vec<Event>) {
        if self.is_busy() {
            return;
        }
        match self.glove.status() {
            GloveStatus::Fault(f) if !self.glove_fault_reported => {
                self.glove_fault_reported = true;
                self.fail(now, FaultReason::Glove(f), events);
            }
            GloveStatus::Fault(_) => {}
            _ => self.glove_fault_reported = false,
        }
    }

    /// Reports an arm fault or a failed arm poll that happens while no plan runs, once.
    pub(super) fn watch_arm(
        &mut self,
        now: f64,
        polled: Result<(), ArmError>,
        events: &mut Vec<Event>,
    ) {
        if self.is_busy() {
            return;
        }
        let reason = match (polled, self.arm.status()) {
            (Err(e), _) => FaultReason::ArmDriver(e),
            (Ok(()), ArmStatus::Fault(f)) => FaultReason::Arm(f),
            (Ok(()), _) => {
                self.arm_fault_reported = false;
                return;
            }
        };
        if !self.arm_fault_reported {
            self.arm_fault_reported = true;
            self.fail(now, reason, events);
        }
    }

    /// A failure: stop the arm, report, set the state that matches the glove, fire the
    /// grammar's `action_failed` transition if it has one, run entry transitions.
    pub(super) fn fail(&mut self, now: f64, reason: FaultReason, events: &mut Vec<Event>) {
        self.fail_and_recover(now, reason, true, events);
    }

    /// As [`fail`](Self::fail); without `recover` (a recovery plan itself failed) the state is
    /// reconciled and nothing more starts.
    pub(super) fn fail_and_recover(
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
        if let GloveStatus::Fault(_) = self.glove.status() {
            self.glove_fault_reported = true;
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

    pub(super) fn recover(&mut self, now: f64, t: TransitionId, events: &mut Vec<Event>) {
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
    pub(super) fn reconcile(&mut self, now: f64, events: &mut Vec<Event>) {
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

    /// A glove reading, classified as it arrives: between plans it is checked against the
    /// state; during a plan, an object the plan carries that is no longer held stops it.
    pub(super) fn grasp_read(&mut self, now: f64, observed: GraspState, events: &mut Vec<Event>) {
        self.grasp = Some(observed);
        match self.mode {
            Mode::Ready => self.check_grasp(now, events),
            Mode::Running {
                transition,
                to,
                gazed,
                ..
            } if observed == GraspState::ClosedEmpty => {
                self.check_grasp_during_plan(now, transition, to, gazed, events);
            }
            Mode::Running { .. } | Mode::Halted => {}
        }
    }

    /// The glove reads closed and empty during a plan: when the plan has the hand hold an
    /// object at this step, the arm stops, the plan is dropped and the grasp is checked as
    /// between plans (in the plan's target state when the plan itself closed the hand).
    fn check_grasp_during_plan(
        &mut self,
        now: f64,
        transition: TransitionId,
        to: StateId,
        gazed: Option<ClassId>,
        events: &mut Vec<Event>,
    ) {
        let Some((plan, index)) = self.executor.current() else {
            return;
        };
        let holds_at_start = step::holds_object(&self.machine.states[self.state.0]);
        if step::expects_holding(plan, index, holds_at_start) != Some(true) {
            return;
        }
        let closed_by_plan = step::glove_step_before(plan, index);
        let _ = self.executor.cancel(now, &mut self.arm);
        self.mode = Mode::Ready;
        Self::push(
            events,
            now,
            EventKind::GraspLostDuringPlan { transition, index },
        );
        if closed_by_plan {
            self.apply_changes(transition, gazed);
            if to != self.state {
                self.state = to;
                Self::push(events, now, EventKind::Entered { state: to });
            }
        }
        self.check_grasp(now, events);
    }

    /// Compares the last glove reading with the state: `grasp_lost` when an object is lost,
    /// a fault and a reconciled state when the reading contradicts the state.
    pub(super) fn check_grasp(&mut self, now: f64, events: &mut Vec<Event>) {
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

    pub(super) fn emergency_stop(&mut self, now: f64, events: &mut Vec<Event>) {
        let _ = self.executor.cancel(now, &mut self.arm);
        self.mode = Mode::Halted;
        Self::push(events, now, EventKind::Halted);
        self.stop_glove(now, StopCause::EmergencyStop, events);
    }

    /// An explicit reset: clears a latched arm fault, lifts the halt, sets the state that
    /// matches the glove. Ignored while a plan runs.
    pub(super) fn reset(&mut self, now: f64, events: &mut Vec<Event>) {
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
