//! Declarations that are probably mistakes: a kind nobody names (W003) and two states that
//! one concrete user state matches (W004).

use std::collections::HashMap;

use foldhash::fast::FixedState;

use crate::grammar::Diagnostic;
use crate::grammar::ast::Grip;
use crate::machine::codes;
use crate::machine::model::{Flags, StateId, Stimulus, Trigger};

use super::domain::Domain;
use super::plan::{UserState, describe_user_state};
use super::state_name_span;

/// Runs the lints.
pub fn check(domain: &Domain, diags: &mut Vec<Diagnostic>) {
    let machine = domain.machine;
    for kind in &machine.kinds {
        if kind.references.is_empty() {
            diags.push(
                Diagnostic::warning(
                    codes::UNUSED_KIND,
                    kind.span.clone(),
                    format!("kind `{}` is never used", kind.name),
                )
                .with_primary_label("no pattern names this kind")
                .with_help("use it in an `intent at` or `holds` pattern, or delete it"),
            );
        }
    }
    // Bucket states by the concrete user states they match (linear in states × objects);
    // each state is reported once, against the first earlier state it shares a bucket with.
    unused_flags(domain, diags);
    failure_opens_hand(domain, diags);
    let mut buckets: HashMap<UserState, StateId, FixedState> = HashMap::default();
    for s in 0..machine.states.len() {
        let state = StateId(s);
        let mut overlap = None;
        for &held in domain.held_values(state) {
            let user = domain.user_state(state, held);
            let first = *buckets.entry(user).or_insert(state);
            let acknowledged = machine.states[s].overlaps.contains(&first)
                || machine.states[first.0].overlaps.contains(&state);
            if first != state && overlap.is_none() && !acknowledged {
                overlap = Some((first, user));
            }
        }
        let Some((first, user)) = overlap else {
            continue;
        };
        diags.push(
            Diagnostic::warning(
                codes::OVERLAPPING_STATES,
                state_name_span(machine, state),
                format!(
                    "states `{}` and `{}` both match {}",
                    machine.states[first.0].name,
                    machine.states[s].name,
                    describe_user_state(machine, user)
                ),
            )
            .with_primary_label("this state")
            .with_label(state_name_span(machine, first), "and this one")
            .with_help(format!(
                "make their grip or held patterns disjoint, so an observed hand names one state, or, if the overlap is meant (a stage of the task the glove cannot see), say so: `..., overlaps {}`",
                machine.states[first.0].name
            )),
        );
    }
}

/// W010: a flag no condition tests, or one no transition sets.
fn unused_flags(domain: &Domain, diags: &mut Vec<Diagnostic>) {
    let machine = domain.machine;
    let guards = machine
        .transitions
        .iter()
        .filter_map(|t| t.guard.as_ref())
        .chain(machine.ignores.iter().filter_map(|i| i.guard.as_ref()));
    let tested = guards.fold(0, |acc, g| acc | g.flags().0);
    let set = machine.transitions.iter().fold(0, |acc, t| acc | t.set.0);
    for (i, flag) in machine.flags.iter().enumerate() {
        let bit = 1u32 << i;
        let (label, help) = if tested & bit == 0 {
            (
                "no condition tests this flag",
                "test it in a `when` condition, or delete it",
            )
        } else if set & bit == 0 {
            (
                "no transition sets this flag, so a condition on it never holds",
                "add `set` to the transition that completes this step of the task",
            )
        } else {
            continue;
        };
        diags.push(
            Diagnostic::warning(
                codes::UNUSED_FLAG,
                flag.span.clone(),
                format!("flag `{}` changes nothing", flag.name),
            )
            .with_primary_label(label)
            .with_help(help),
        );
    }
}

/// W011: an `action_failed` transition whose plan opens the hand from a configuration that
/// holds an object (the arm stopped somewhere unplanned; the object would fall there).
fn failure_opens_hand(domain: &Domain, diags: &mut Vec<Diagnostic>) {
    let machine = domain.machine;
    let Some(failed) = domain
        .stimuli
        .iter()
        .position(|s| *s == Stimulus::ActionFailed)
    else {
        return;
    };
    for (t, transition) in machine.transitions.iter().enumerate() {
        if transition.trigger != Trigger::ActionFailed {
            continue;
        }
        let opens = transition.from.iter().find_map(|&from| {
            domain.held_values(from).iter().find_map(|&held| {
                let start = domain.user_state(from, held);
                let (end, _) = domain.plans[t].apply(start, Some(&domain.stimuli[failed]));
                (held.is_some() && end.grip == Grip::Open).then_some((from, held))
            })
        });
        let Some((from, held)) = opens else {
            continue;
        };
        diags.push(
            Diagnostic::warning(
                codes::FAILURE_OPENS_HAND,
                transition.span.clone(),
                format!(
                    "on action_failed in {}, this transition opens the hand",
                    domain.describe_config(from, held, Flags::NONE)
                ),
            )
            .with_primary_label("drops the object wherever the arm stopped")
            .with_help(
                "keep the grip closed (lead to a state that holds the object) and let the user choose where to put it down",
            ),
        );
    }
}
