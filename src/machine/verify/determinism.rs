//! Nondeterminism (E042: two transitions can fire on one state and stimulus, or two entry
//! transitions on entering one state) and ignore conflicts (E043: a transition fires where an
//! `ignore` says nothing happens). Each pair is reported once, with its first witness.

use std::collections::HashSet;

use foldhash::fast::FixedState;

use crate::grammar::Diagnostic;
use crate::machine::codes;
use crate::machine::model::{StateId, TransitionId};

use super::domain::Domain;

/// Runs the determinism checks.
pub fn check(domain: &Domain, diags: &mut Vec<Diagnostic>) {
    let machine = domain.machine;
    let mut pairs: HashSet<(TransitionId, TransitionId), FixedState> = HashSet::default();
    let mut conflicts: HashSet<(TransitionId, usize), FixedState> = HashSet::default();
    for s in 0..machine.states.len() {
        let state = StateId(s);
        let name = &machine.states[s].name;
        if let [first, rest @ ..] = domain.entries(state) {
            for second in rest {
                if pairs.insert((*first, *second)) {
                    let witness = format!("on entering `{name}`");
                    diags.push(both(domain, *first, *second, &witness));
                }
            }
            // A transient state takes no stimulus; its other transitions are dead (W005).
            continue;
        }
        for k in 0..domain.stimuli.len() {
            let firing = domain.firing(state, k);
            let observation = || domain.stimuli[k].describe(machine);
            for (i, a) in firing.iter().enumerate() {
                for b in &firing[i + 1..] {
                    if pairs.insert((*a, *b)) {
                        let witness = format!("in `{name}`, {}", observation());
                        diags.push(both(domain, *a, *b, &witness));
                    }
                }
            }
            let Some(&fired) = firing.first() else {
                continue;
            };
            for &ignore in domain.ignored(state, k) {
                if conflicts.insert((fired, ignore)) {
                    diags.push(
                        Diagnostic::error(
                            codes::IGNORE_CONFLICT,
                            machine.ignores[ignore].span.clone(),
                            format!(
                                "in `{name}`, {} is ignored here but fires a transition",
                                observation()
                            ),
                        )
                        .with_primary_label("says this stimulus changes nothing")
                        .with_label(
                            machine.transitions[fired.0].span.clone(),
                            "but this transition fires",
                        )
                        .with_help(
                            "narrow the `ignore` (or the transition) so they do not overlap",
                        ),
                    );
                }
            }
        }
    }
}

fn both(domain: &Domain, a: TransitionId, b: TransitionId, witness: &str) -> Diagnostic {
    let machine = domain.machine;
    Diagnostic::error(
        codes::NONDETERMINISM,
        machine.transitions[b.0].span.clone(),
        format!("{witness} fires two transitions"),
    )
    .with_primary_label("this transition fires")
    .with_label(
        machine.transitions[a.0].span.clone(),
        "and so does this one",
    )
    .with_help("make their `at` patterns or guards disjoint (e.g. `when class ...`), or merge them")
}
