//! What a state leaves unhandled: intents at objects of the domain (W001) and `grasp_lost`
//! while holding an object (W002), unless `ignore`d; and transitions that can never fire
//! (W005).

use crate::catalog::AffordanceSet;
use crate::grammar::Diagnostic;
use crate::machine::codes;
use crate::machine::model::{Held, Kind, StateId, Stimulus, Trigger};

use super::domain::Domain;
use super::explore::Space;
use super::{join, state_name_span};

/// Runs the coverage checks.
pub fn check(domain: &Domain, space: &Space, diags: &mut Vec<Diagnostic>) {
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
        let valuations = space.valuations(state);
        let mut unhandled = Vec::new();
        for (k, stimulus) in domain.stimuli.iter().enumerate() {
            let each = if domain.depends_on_flags(state, k) {
                valuations
            } else {
                &valuations[..1]
            };
            let mut handled = true;
            for &flags in each {
                let mut fired = false;
                for t in domain.firing_with(state, k, flags) {
                    fires[t.0] = true;
                    fired = true;
                }
                handled &= fired || domain.ignored(state, k, flags).next().is_some();
            }
            match stimulus {
                Stimulus::Intent { .. } if !handled => unhandled.push(k),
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
            diags.push(unhandled_intent(domain, state, &unhandled));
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
            Trigger::GraspLost | Trigger::ActionFailed | Trigger::OtherIntent => {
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

/// W001 for the intents (stimulus indices) `state` leaves unhandled, with an `ignore` to
/// paste: by kind names where a kind covers only unhandled objects, else by bits, and the
/// catch-all that stays right when classes are added.
fn unhandled_intent(domain: &Domain, state: StateId, unhandled: &[usize]) -> Diagnostic {
    let machine = domain.machine;
    let name = &machine.states[state.0].name;
    let objects = join(unhandled.iter().map(|&k| {
        let o = &domain.stimuli[k];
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
    let mut bits: Vec<_> = unhandled
        .iter()
        .filter_map(|&k| domain.stimuli[k].gazed())
        .collect();
    bits.sort_unstable();
    bits.dedup();
    // A kind may be named when every object of the domain it matches is unhandled here.
    let intents: Vec<AffordanceSet> = domain.stimuli.iter().filter_map(Stimulus::gazed).collect();
    let kind_fits = |kind: &Kind| {
        intents
            .iter()
            .all(|b| !kind.pattern.matches(*b) || bits.binary_search(b).is_ok())
    };
    let mut targets: Vec<String> = Vec::new();
    for &b in &bits {
        let target = machine
            .kinds
            .iter()
            .find(|kind| kind.pattern.matches(b) && kind_fits(kind))
            .map_or_else(|| machine.describe_bits(b), |kind| kind.name.clone());
        if !targets.contains(&target) {
            targets.push(target);
        }
    }
    Diagnostic::warning(
        codes::UNHANDLED_INTENT,
        state_name_span(machine, state),
        format!("in state `{name}`, an intent at {objects} is not handled"),
    )
    .with_primary_label("nothing happens here when the user shows this intent")
    .with_help(format!(
        "add a transition, or say so: `ignore intent at {} from {name}` (or `ignore any other intent from {name}`, which stays right when classes are added)",
        targets.join(", ")
    ))
}
