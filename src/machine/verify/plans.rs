//! Action/state consistency (E044 an action's `requires` fails, E045 the plan does not land
//! in the target state) for every source state, concrete held value and firing stimulus;
//! and executive control (E046: a transition that moves the arm is triggered by intent).

use crate::grammar::Diagnostic;
use crate::machine::codes;
use crate::machine::model::{Flags, Held, StateId, Transition, TransitionId, Trigger};

use super::domain::{Domain, HeldValue};
use super::plan::{UserState, describe_user_state};

/// Runs the plan checks.
pub fn check(domain: &Domain, diags: &mut Vec<Diagnostic>) {
    for (t, transition) in domain.machine.transitions.iter().enumerate() {
        arm_needs_intent(transition, diags);
        consistency(domain, TransitionId(t), diags);
    }
}

/// Applies the plan of transition `id` from every source state, concrete held value and
/// stimulus that fires it; reports at most one E044 and one E045 (the first witness in
/// source-state, held-value and stimulus order).
fn consistency(domain: &Domain, id: TransitionId, diags: &mut Vec<Diagnostic>) {
    let machine = domain.machine;
    let transition = &machine.transitions[id.0];
    let mut unmet_reported = false;
    let mut target_reported = false;
    for &from in &transition.from {
        let stimuli = firing_stimuli(domain, from, id);
        for &held in domain.held_values(from) {
            let start = domain.user_state(from, held);
            for &k in &stimuli {
                if unmet_reported && target_reported {
                    return;
                }
                let stimulus = k.map(|k| &domain.stimuli[k]);
                let (end, unmet) = domain.plans[id.0].apply(start, stimulus);
                let witness = || witness(domain, from, held, k);
                if let Some(unmet) = unmet.filter(|_| !unmet_reported) {
                    unmet_reported = true;
                    let call = &transition.actions[unmet.action];
                    let (required, found) = unmet.describe(machine);
                    let witness = witness();
                    diags.push(
                        Diagnostic::error(
                            codes::REQUIREMENT_FAILS,
                            call.span.clone(),
                            format!(
                                "`{}` requires {required}, but {witness} it finds {found}",
                                call.name
                            ),
                        )
                        .with_primary_label(format!("requires {required}"))
                        .with_label(transition.span.clone(), "in this transition")
                        .with_help(
                            "reorder or change the actions, or the source states, so each \
                             action finds what it requires",
                        ),
                    );
                }
                if !target_reported && !matches_target(domain, transition.to, end) {
                    target_reported = true;
                    let target = &machine.states[transition.to.0];
                    diags.push(
                        Diagnostic::error(
                            codes::WRONG_TARGET,
                            transition.span.clone(),
                            format!(
                                "{} the plan ends in {}, which the target `{}` does not match",
                                witness(),
                                describe_user_state(machine, end),
                                target.name
                            ),
                        )
                        .with_primary_label(format!(
                            "`{}` is {}",
                            target.name,
                            describe_state(domain, transition.to)
                        ))
                        .with_label(target.span.clone(), "the target state")
                        .with_help(
                            "change the target state or the actions so the plan lands exactly in it",
                        ),
                    );
                }
            }
        }
    }
}

/// The stimuli on which transition `id` fires in `from` (`None`: on entry).
fn firing_stimuli(domain: &Domain, from: StateId, id: TransitionId) -> Vec<Option<usize>> {
    if domain.is_transient(from) {
        return if domain.entries(from).contains(&id) {
            vec![None]
        } else {
            Vec::new()
        };
    }
    (0..domain.stimuli.len())
        .filter(|&k| domain.firing(from, k).contains(&id))
        .map(Some)
        .collect()
}

fn arm_needs_intent(transition: &Transition, diags: &mut Vec<Diagnostic>) {
    if matches!(transition.trigger, Trigger::Intent { .. }) {
        return;
    }
    let Some(call) = transition.actions.iter().find(|a| a.moves_arm) else {
        return;
    };
    let event = match transition.trigger {
        Trigger::GraspLost => "grasp_lost",
        Trigger::ActionFailed => "action_failed",
        Trigger::Entry | Trigger::Intent { .. } | Trigger::OtherIntent => "entry",
    };
    diags.push(
        Diagnostic::error(
            codes::ARM_WITHOUT_INTENT,
            call.span.clone(),
            format!(
                "`{}` moves the arm, but this transition is triggered by {event}, not by the user's intent",
                call.name
            ),
        )
        .with_primary_label("runs an arm.* step")
        .with_label(transition.span.clone(), "in this transition")
        .with_help("only an `intent` transition may move the arm; looking around must never move the robot"),
    );
}

/// `in `vessel` holding an object (G P), on intent at bowl (!G !P),`
fn witness(domain: &Domain, from: StateId, held: HeldValue, k: Option<usize>) -> String {
    let config = domain.describe_config(from, held, Flags::NONE);
    match k {
        Some(k) => format!(
            "from {config} on {},",
            domain.stimuli[k].describe(domain.machine)
        ),
        None => format!("on entering {config},"),
    }
}

fn matches_target(domain: &Domain, target: StateId, end: UserState) -> bool {
    let state = &domain.machine.states[target.0];
    state.grip == end.grip
        && match (state.held, end.held) {
            (Held::Nothing, None) => true,
            (Held::Object(p), Some(bits)) => p.matches(bits),
            _ => false,
        }
}

fn describe_state(domain: &Domain, state: StateId) -> String {
    let s = &domain.machine.states[state.0];
    let grip = super::plan::describe_grip(s.grip);
    match s.held {
        Held::Nothing => format!("{grip}, holding nothing"),
        Held::Object(p) => format!(
            "{grip}, holding an object matching `{}`",
            domain.machine.describe_pattern(p)
        ),
    }
}
