//! Failures and recovery: every fault stops the arm; the state is set to what the glove
//! reads; the grammar's failure transitions fire; the emergency stop halts until a reset.

use super::{Engine, Mode};
use crate::engine::arm::{Arm, ArmError, ArmStatus};
use crate::engine::event::{Event, EventKind, FaultReason};
use crate::engine::glove::Glove;
use crate::engine::step;
use crate::machine::{Stimulus, TransitionId};
use crate::perception::grasp::GraspState;

impl<A: Arm, G: Glove> Engine<A, G> {
    /// Drops any running plan, tells the arm to stop and reports the fault: every fault
    /// event comes with a stop.
    pub(super) fn report_fault(&mut self, now: f64, reason: FaultReason, events: &mut Vec<Event>) {
        // Best effort: the fault is reported whether or not the arm accepts the stop.
        let _ = self.executor.cancel(now, &mut self.arm);
        Self::push(events, now, EventKind::Fault { reason });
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

    pub(super) fn grasp_read(&mut self, now: f64, observed: GraspState, events: &mut Vec<Event>) {
        self.grasp = Some(observed);
        if self.mode == Mode::Ready {
            self.check_grasp(now, events);
        }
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
