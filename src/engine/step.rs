//! The pure part of the engine's step: which transition an intent fires, whether a glove
//! reading agrees with a state, which state matches a reading, where a held object's tip is.
//! No devices, no clock.

use nalgebra::Vector3;

use super::event::IgnoreReason;
use super::plan::{Plan, Primitive};
use crate::catalog::{AffordanceSet, ObjectClass, Shape};
use crate::grammar::ast::Grip;
use crate::machine::{Held, Machine, State, StateId, Stimulus, TransitionId};
use crate::perception::GazedObject;
use crate::perception::grasp::GraspState;

/// The stimulus of an intent at `gazed`.
pub fn intent_stimulus(gazed: &GazedObject) -> Stimulus {
    Stimulus::Intent {
        affordances: gazed.affordances,
        class: Some(gazed.class),
    }
}

/// The transition an intent fires in `state`, or why none does.
pub fn choose(
    machine: &Machine,
    state: StateId,
    stimulus: &Stimulus,
) -> Result<TransitionId, IgnoreReason> {
    machine
        .fire(state, stimulus)
        .ok_or_else(|| IgnoreReason::NoTransition {
            state,
            declared: machine.is_ignored(state, stimulus),
        })
}

/// True when a state can be what the glove reads.
pub fn agrees(state: &State, observed: GraspState) -> bool {
    matches!(
        (state.grip, state.held, observed),
        (Grip::Open, Held::Nothing, GraspState::Open)
            | (Grip::Closed, Held::Nothing, GraspState::ClosedEmpty)
            | (Grip::Closed, Held::Object(_), GraspState::ClosedHolding)
    )
}

/// True when a state holds an object.
pub fn holds_object(state: &State) -> bool {
    matches!(state.held, Held::Object(_))
}

/// The state that matches what the glove reads: `current` if it agrees, else the first state
/// in declaration order that does (for a held object, one whose pattern matches the object's
/// bits, when they are known). `None` when no state matches.
pub fn matching_state(
    machine: &Machine,
    current: StateId,
    observed: GraspState,
    held: Option<AffordanceSet>,
) -> Option<StateId> {
    let fits = |s: &State| {
        agrees(s, observed)
            && match (s.held, held) {
                (Held::Object(pattern), Some(bits)) => pattern.matches(bits),
                (Held::Object(_), None) => false,
                (Held::Nothing, _) => true,
            }
    };
    if machine
        .states
        .get(current.0)
        .is_some_and(|s| agrees(s, observed))
    {
        return Some(current);
    }
    machine.states.iter().position(fits).map(StateId)
}

fn is_glove_step(primitive: &Primitive) -> bool {
    matches!(
        primitive,
        Primitive::GloveClose { .. } | Primitive::GloveOpen
    )
}

/// Whether a glove step of `plan` comes before step `index`.
pub fn glove_step_before(plan: &Plan, index: usize) -> bool {
    plan.steps
        .iter()
        .take(index)
        .any(|s| is_glove_step(&s.primitive))
}

/// Whether the hand holds an object during step `index` of `plan`, starting from a state that
/// holds one (`holds_at_start`): each glove close makes it hold, each open lets go. `None`
/// while the grip changes (a glove step, or the wait right after one, while it settles).
pub fn expects_holding(plan: &Plan, index: usize, holds_at_start: bool) -> Option<bool> {
    let current = &plan.steps.get(index)?.primitive;
    let settling = matches!(current, Primitive::Wait { .. })
        && index
            .checked_sub(1)
            .and_then(|i| plan.steps.get(i))
            .is_some_and(|s| is_glove_step(&s.primitive));
    if is_glove_step(current) || settling {
        return None;
    }
    let holding = plan
        .steps
        .iter()
        .take(index)
        .fold(holds_at_start, |holding, s| match s.primitive {
            Primitive::GloveClose { .. } => true,
            Primitive::GloveOpen => false,
            _ => holding,
        });
    Some(holding)
}

/// Height of an object's top above where the hand holds it (its middle), metres.
pub fn top_above_grasp_m(class: &ObjectClass) -> f64 {
    match class.shape {
        Shape::Cylinder { height_m, .. } => height_m / 2.0,
        Shape::Sphere { radius_m } => radius_m,
        Shape::Box { size_m } => size_m[2] / 2.0,
    }
}

/// The held object's tip (the top of the object in the user's hand) relative to the TCP,
/// base frame: the grasp offset plus the object's top above the grasp point.
pub fn tip_offset_base(grasp_offset_m: &Vector3<f64>, held: Option<&ObjectClass>) -> Vector3<f64> {
    grasp_offset_m + Vector3::new(0.0, 0.0, held.map_or(0.0, top_above_grasp_m))
}
