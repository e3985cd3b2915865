//! Declarations that are probably mistakes: a kind nobody names (W003) and two states that
//! one concrete user state matches (W004).

use std::collections::{HashMap, HashSet};

use crate::grammar::Diagnostic;
use crate::machine::codes;
use crate::machine::model::StateId;

use super::domain::Domain;
use super::plan::describe_user_state;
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
    // Bucket states by the concrete user states they match: linear in states × objects.
    let mut buckets: HashMap<_, Vec<StateId>> = HashMap::new();
    for s in 0..machine.states.len() {
        for held in domain.held_values(StateId(s)) {
            buckets
                .entry(domain.user_state(StateId(s), held))
                .or_default()
                .push(StateId(s));
        }
    }
    let mut buckets: Vec<_> = buckets.into_iter().filter(|(_, s)| s.len() > 1).collect();
    buckets.sort_by_key(|(_, states)| states[0]);
    let mut reported = HashSet::new();
    for (user, states) in buckets {
        let first = states[0];
        for &other in &states[1..] {
            if !reported.insert((first, other)) {
                continue;
            }
            diags.push(
                Diagnostic::warning(
                    codes::OVERLAPPING_STATES,
                    state_name_span(machine, other),
                    format!(
                        "states `{}` and `{}` both match {}",
                        machine.states[first.0].name,
                        machine.states[other.0].name,
                        describe_user_state(machine, user)
                    ),
                )
                .with_primary_label("this state")
                .with_label(state_name_span(machine, first), "and this one")
                .with_help(
                    "make their grip or held patterns disjoint, so an observed hand names one state",
                ),
            );
        }
    }
}
