//! Every state holding an object has a grasp-failure path (E047): `grasp_lost` fires a
//! transition that leads, possibly through entry transitions, to the initial state.

use crate::grammar::Diagnostic;
use crate::machine::codes;
use crate::machine::model::{Held, StateId, Stimulus};

use super::domain::Domain;
use super::explore::Space;
use super::state_name_span;

/// Runs the grasp-failure check on every state that holds an object and waits for stimuli.
pub fn check(domain: &Domain, space: &Space, diags: &mut Vec<Diagnostic>) {
    let machine = domain.machine;
    let initial = machine.initial;
    let initial_name = &machine.states[initial.0].name;
    let Some(lost) = domain
        .stimuli
        .iter()
        .position(|s| *s == Stimulus::GraspLost)
    else {
        return;
    };
    for (s, state) in machine.states.iter().enumerate() {
        let id = StateId(s);
        if !matches!(state.held, Held::Object(_)) || domain.is_transient(id) {
            continue;
        }
        let name = &state.name;
        let diag = |label: String| {
            Diagnostic::error(
                codes::NO_GRASP_FAILURE_PATH,
                state_name_span(machine, id),
                format!("state `{name}` holds an object but has no grasp-failure path to `{initial_name}`"),
            )
            .with_primary_label(label)
        };
        // The first set of flags the state is reached with whose grasp_lost goes nowhere, or
        // else the first whose failure path goes wrong.
        let fired: Vec<_> = space
            .valuations(id)
            .iter()
            .map(|&flags| (flags, domain.fire(id, lost, flags)))
            .collect();
        if let Some(&(flags, _)) = fired.iter().find(|(_, t)| t.is_none()) {
            let why = if domain.ignored(id, lost, flags).next().is_none() {
                "grasp_lost is not handled here"
            } else {
                "grasp_lost is ignored here"
            };
            diags.push(diag(why.to_string()).with_help(format!(
                "add `on grasp_lost from {name} to ...` leading (through entry transitions) to `{initial_name}`"
            )));
            continue;
        }
        // Follow the entry chain from each failure transition's target.
        let mut transitions: Vec<_> = fired.iter().filter_map(|(_, t)| *t).collect();
        transitions.dedup();
        let stops = transitions.into_iter().find_map(|first| {
            let mut at = machine.transitions[first.0].to;
            let mut seen = vec![false; machine.states.len()];
            while at != initial && !seen[at.0] {
                seen[at.0] = true;
                match domain.entry(at) {
                    Some(t) => at = machine.transitions[t.0].to,
                    None => break,
                }
            }
            (at != initial).then_some((first, at))
        });
        if let Some((first, at)) = stops {
            let target = &machine.states[machine.transitions[first.0].to.0].name;
            let end = &machine.states[at.0].name;
            diags.push(
                diag(format!("on grasp_lost it goes to `{target}`, which stops in `{end}`"))
                    .with_label(
                        machine.transitions[first.0].span.clone(),
                        "the grasp-failure transition",
                    )
                    .with_help(format!(
                        "lead grasp_lost (e.g. through an entry transition that releases) to `{initial_name}`"
                    )),
            );
        }
    }
}
