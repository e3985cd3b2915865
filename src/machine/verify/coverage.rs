//! What a state leaves unhandled: intents at objects of the domain (W001) and `grasp_lost`
//! while holding an object (W002), unless `ignore`d; and transitions that can never fire
//! (W005).

use crate::grammar::Diagnostic;
use crate::machine::codes;
use crate::machine::model::{Held, StateId, Stimulus, Trigger};

use super::domain::Domain;
use super::{join, state_name_span};

/// Runs the coverage checks.
pub fn check(domain: &Domain, diags: &mut Vec<Diagnostic>) {
    let machine = domain.machine;
    let mut fires = vec![false; machine.transitions.len()];
    for s in 0..machine.states.len() {
        let state = StateId(s);
        if domain.is_transient(state) {
            for entry in domain.entries(state) {
                fires[entry.0] = true;
            }
            continue;
        }
        let name = &machine.states[s].name;
        let mut unhandled = Vec::new();
        for (k, stimulus) in domain.stimuli.iter().enumerate() {
            let firing = domain.firing(state, k);
            for t in firing {
                fires[t.0] = true;
            }
            let handled = !firing.is_empty() || !domain.ignored(state, k).is_empty();
            match stimulus {
                Stimulus::Intent { .. } if !handled => unhandled.push(*stimulus),
                Stimulus::GraspLost
                    if !handled && matches!(machine.states[s].held, Held::Object(_)) =>
                {
                    diags.push(
                        Diagnostic::warning(
                            codes::UNHANDLED_GRASP_LOST,
                            state_name_span(machine, state),
                            format!(
                                "state `{name}` holds an object but does not handle grasp_lost"
                            ),
                        )
                        .with_primary_label("the object may slip out of the hand here")
                        .with_help(format!(
                            "add `on grasp_lost from {name} to ...` leading back to `{}`",
                            machine.states[machine.initial.0].name
                        )),
                    );
                }
                _ => {}
            }
        }
        if !unhandled.is_empty() {
            let objects = join(unhandled.iter().map(|o| {
                match o.class() {
                    Some(class) => format!(
                        "`{}` ({})",
                        machine.classes[class.0].name,
                        o.gazed()
                            .map_or_else(String::new, |b| machine.describe_bits(b))
                    ),
                    None => o
                        .describe(machine)
                        .trim_start_matches("intent at ")
                        .to_string(),
                }
            }));
            let mut bits: Vec<_> = unhandled.iter().filter_map(Stimulus::gazed).collect();
            bits.sort_unstable();
            bits.dedup();
            let patterns: Vec<String> =
                bits.into_iter().map(|b| machine.describe_bits(b)).collect();
            diags.push(
                Diagnostic::warning(
                    codes::UNHANDLED_INTENT,
                    state_name_span(machine, state),
                    format!("in state `{name}`, an intent at {objects} is not handled"),
                )
                .with_primary_label("nothing happens here when the user shows this intent")
                .with_help(format!(
                    "add a transition, or say so: `ignore intent at {} from {name}`",
                    patterns.join(", ")
                )),
            );
        }
    }
    for (t, transition) in machine.transitions.iter().enumerate() {
        if fires[t] {
            continue;
        }
        let why = match transition.trigger {
            Trigger::Entry => "its guard never holds with no gazed object",
            Trigger::Intent { .. } => {
                "no object of the domain matches it in a state that waits for the user"
            }
            Trigger::GraspLost | Trigger::ActionFailed => {
                "its guard never holds, or every source state is left at once on entry"
            }
        };
        diags.push(
            Diagnostic::warning(
                codes::DEAD_TRANSITION,
                transition.span.clone(),
                "this transition can never fire",
            )
            .with_primary_label(why)
            .with_help("fix its event, guard or source states, or delete it"),
        );
    }
}
