//! Taking a transition: build its plan, slow its steps near the face, check every arm step
//! against the safety limits and the arm's reach, then report it as chosen and start it.

use super::{Engine, Mode};
use crate::catalog::{ClassId, HoldsChange};
use crate::engine::arm::{Arm, ArmStatus};
use crate::engine::event::{DeviceFault, Event, EventKind, FaultReason, IgnoreReason};
use crate::engine::face_pace::{refusal, slow_near_face};
use crate::engine::glove::{Glove, GloveStatus};
use crate::engine::motion::Motion;
use crate::engine::plan::{self, Plan, PlanContext, PlanError, Primitive};
use crate::engine::safety::Pace;
use crate::engine::step;
use crate::machine::{TransitionId, Trigger};
use crate::perception::GazedObject;

impl<A: Arm, G: Glove> Engine<A, G> {
    /// The fault the arm or the glove reports, if any.
    pub(super) fn device_fault(&self) -> Option<DeviceFault> {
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
    pub(super) fn take(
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
        let checked = slow_near_face(&self.arm, now, plan)
            .and_then(|(plan, slowed)| self.check_plan(now, &plan).map(|()| (plan, slowed)));
        let (plan, slowed) = match checked {
            Ok(checked) => checked,
            Err(reason) => {
                Self::push(events, now, EventKind::IntentIgnored { reason });
                return;
            }
        };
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
        for s in slowed {
            Self::push(
                events,
                now,
                EventKind::Slowed {
                    index: s.index,
                    link: s.link,
                    requested: s.requested,
                    speed: s.speed,
                },
            );
        }
        if plan.steps.is_empty() {
            self.apply_changes(id, gazed.map(|g| g.class));
            self.apply_flags(id);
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

    pub(super) fn build_plan(
        &self,
        id: TransitionId,
        gazed: Option<&GazedObject>,
    ) -> Result<Plan, PlanError> {
        let start = self.arm.pose();
        let held = self.held.and_then(|c| self.catalog.objects.class(c));
        let tip_base = step::tip_offset_base(&self.config.grasp_offset_m, held);
        let ctx = PlanContext {
            catalog: &self.catalog,
            config: &self.config,
            start,
            gaze: gazed.and_then(|g| g.target),
            head: self.arm.head_pose().map(|h| h.pose),
            tip_m: start.rotation.inverse() * tip_base,
        };
        let actions = self
            .machine
            .transitions
            .get(id.0)
            .map_or(&[][..], |t| &t.actions[..]);
        plan::build(id, actions, &ctx)
    }

    /// Every arm step of the plan within the safety limits and reachable, from where the
    /// step before leaves the arm: the tool's path, the commanded speeds, the reach, the whole
    /// arm with the body at `now`, the rotation limits over the whole plan.
    pub(super) fn check_plan(&self, now: f64, plan: &Plan) -> Result<(), IgnoreReason> {
        let mut at = self.arm.state();
        for s in &plan.steps {
            let (motion, pace) = match &s.primitive {
                Primitive::MoveLinear { target, limits } => (
                    Motion::Linear {
                        from: s.start,
                        to: *target,
                    },
                    Pace::Linear(*limits),
                ),
                Primitive::RotateTool {
                    rotation, limits, ..
                } => (
                    Motion::Turn {
                        from: s.start,
                        rotation: *rotation,
                    },
                    Pace::Turn(*limits),
                ),
                Primitive::GloveClose { .. } | Primitive::GloveOpen | Primitive::Wait { .. } => {
                    continue;
                }
            };
            at = self
                .arm
                .check_planned(now, &at, &motion, &pace)
                .map_err(refusal)?;
        }
        Ok(())
    }

    /// Records what the transition's actions change in what the hand holds.
    /// Sets and clears the flags of a transition that completed (a failed plan changes none).
    pub(super) fn apply_flags(&mut self, id: TransitionId) {
        if let Some(t) = self.machine.transitions.get(id.0) {
            self.flags = self.flags.updated(t.set, t.clear);
        }
    }

    pub(super) fn apply_changes(&mut self, id: TransitionId, gazed: Option<ClassId>) {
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
}
