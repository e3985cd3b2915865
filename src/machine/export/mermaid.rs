//! Mermaid `stateDiagram-v2`, for a Markdown page: each state with the paper's code as its
//! description, `[*]` pointing at the initial state, transitions labelled
//! `event [kind] / actions`, transient states (left by an entry transition) dashed, and each
//! state's `ignore`s as a note.

use std::fmt::Write as _;

use super::{transition_label, trigger_label};
use crate::machine::model::{Machine, StateId, TransitionId};

/// The machine as a Mermaid state diagram.
pub fn to_mermaid(machine: &Machine) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "---\ntitle: {}\n---", machine.name);
    out.push_str("stateDiagram-v2\n    direction LR\n");
    let id = |s: StateId| state_id(&machine.states[s.0].name);
    let _ = writeln!(out, "    [*] --> {}", id(machine.initial));
    for (i, state) in machine.states.iter().enumerate() {
        let s = StateId(i);
        let _ = writeln!(out, "    state \"{}\" as {}", state.name, id(s));
        let _ = writeln!(out, "    {} : {}", id(s), machine.state_code(s));
    }
    for (i, t) in machine.transitions.iter().enumerate() {
        let label = transition_label(machine, TransitionId(i));
        for from in &t.from {
            let _ = writeln!(out, "    {} --> {} : {label}", id(*from), id(t.to));
        }
    }
    for (i, _) in machine.states.iter().enumerate() {
        let s = StateId(i);
        let ignored: Vec<String> = machine
            .ignores
            .iter()
            .filter(|ignore| ignore.from.contains(&s))
            .map(|ignore| trigger_label(machine, &ignore.trigger, ignore.guard.as_ref()))
            .collect();
        if !ignored.is_empty() {
            let _ = writeln!(
                out,
                "    note right of {}\n        ignores {}\n    end note",
                id(s),
                ignored.join("<br/>ignores ")
            );
        }
    }
    let transient: Vec<String> = (0..machine.states.len())
        .map(StateId)
        .filter(|&s| machine.is_transient(s))
        .map(id)
        .collect();
    if !transient.is_empty() {
        out.push_str("    classDef transient stroke-dasharray: 5 5\n");
        let _ = writeln!(out, "    class {} transient", transient.join(", "));
    }
    out
}

/// A state's Mermaid id: its name with a prefix, so that no name can collide with a Mermaid
/// keyword (`end`, `note`, `state`, ...).
fn state_id(name: &str) -> String {
    format!("s_{name}")
}
