//! Nondeterminism (E042: two or more transitions can fire on one state and stimulus, or on
//! entering one state) and ignore conflicts (E043: a transition fires where an `ignore` says
//! nothing happens).
//!
//! The transitions that fire together on one (state, stimulus) are a conflict group; each
//! group is reported once, with its first witness and all its members (the first is the one
//! taken), however many states and stimuli it fires on. Groups are the domain's firing lists,
//! so the memory is linear in the domain's index, never in pairs of transitions.

use std::collections::hash_map::Entry;
use std::collections::{HashMap, HashSet};

use foldhash::fast::FixedState;

use crate::grammar::Diagnostic;
use crate::machine::codes;
use crate::machine::model::{StateId, TransitionId};

use super::domain::Domain;

/// Where a conflict group was first seen, and on how many more (state, stimulus) it fires.
struct Group {
    witness: String,
    more: usize,
}

/// The conflict groups found, keyed by their members (in declaration order, as the domain
/// lists them), and the order they were found in.
#[derive(Default)]
struct Groups<'d> {
    groups: HashMap<&'d [TransitionId], Group, FixedState>,
    order: Vec<&'d [TransitionId]>,
}

impl<'d> Groups<'d> {
    fn see(&mut self, members: &'d [TransitionId], witness: impl FnOnce() -> String) {
        match self.groups.entry(members) {
            Entry::Occupied(mut group) => group.get_mut().more += 1,
            Entry::Vacant(slot) => {
                self.order.push(members);
                slot.insert(Group {
                    witness: witness(),
                    more: 0,
                });
            }
        }
    }
}

/// Runs the determinism checks.
pub fn check(domain: &Domain, diags: &mut Vec<Diagnostic>) {
    let machine = domain.machine;
    let mut groups = Groups::default();
    let mut conflicts: HashSet<(TransitionId, usize), FixedState> = HashSet::default();
    for s in 0..machine.states.len() {
        let state = StateId(s);
        let name = &machine.states[s].name;
        let entries = domain.entries(state);
        if entries.len() > 1 {
            groups.see(entries, || format!("on entering `{name}`"));
        }
        if !entries.is_empty() {
            // A transient state takes no stimulus; its other transitions are dead (W005).
            continue;
        }
        for k in 0..domain.stimuli.len() {
            let firing = domain.firing(state, k);
            let observation = || domain.stimuli[k].describe(machine);
            if firing.len() > 1 {
                groups.see(firing, || format!("in `{name}`, {}", observation()));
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
    for members in &groups.order {
        diags.extend(group(domain, members, &groups.groups[members]));
    }
}

/// The diagnostic of one conflict group: at its second member (the first that never fires
/// there), with the first member (the one taken) and every other one as labels.
fn group(domain: &Domain, members: &[TransitionId], group: &Group) -> Option<Diagnostic> {
    let machine = domain.machine;
    let span = |t: TransitionId| machine.transitions[t.0].span.clone();
    let [first, second, rest @ ..] = members else {
        return None;
    };
    let mut message = format!("{} fires ", group.witness);
    message.push_str(&match members.len() {
        2 => "two transitions".to_string(),
        n => format!("{n} transitions"),
    });
    if group.more > 0 {
        let other = if group.more == 1 { "case" } else { "cases" };
        message.push_str(&format!(
            " (and so they do in {} other {other})",
            group.more
        ));
    }
    let mut diagnostic = Diagnostic::error(codes::NONDETERMINISM, span(*second), message)
        .with_primary_label("this transition fires")
        .with_label(span(*first), "and so does this one");
    for &t in rest {
        diagnostic = diagnostic.with_label(span(t), "and this one");
    }
    Some(diagnostic.with_help(
        "make their `at` patterns or guards disjoint (e.g. `when class ...`), or merge them",
    ))
}
