//! Graphviz DOT: states as rounded boxes labelled with their name and the paper's code
//! (`idle\n001`), the initial state pointed at from a dot, transitions as edges labelled
//! `event [kind] / actions`; entry transitions and their transient states dashed, `ignore`s as
//! dotted grey self-loops.

use std::fmt::Write as _;

use super::{transition_label, trigger_label};
use crate::machine::model::{Machine, StateId, TransitionId, Trigger};

/// The machine as a DOT `digraph`, ready for `dot -Tsvg`.
pub fn to_dot(machine: &Machine) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "// gazegrammar graph of `{}` ({}).\n\
         // States: name and the paper's code (grip bit, then one per affordance bit).\n\
         // Edges: `event [kind] / actions`; entry transitions dashed, `ignore`s dotted.",
        machine.name,
        machine.source.path().display()
    );
    let _ = writeln!(out, "digraph {} {{", quote(&machine.name));
    out.push_str("  rankdir=LR;\n");
    out.push_str("  node [shape=box, style=rounded, fontname=\"Helvetica\"];\n");
    out.push_str("  edge [fontname=\"Helvetica\", fontsize=10];\n");
    out.push_str("  \"__start\" [shape=point, width=0.15, label=\"\"];\n");
    for (i, state) in machine.states.iter().enumerate() {
        let id = StateId(i);
        let mut attributes = format!(
            "label={}",
            quote(&format!("{}\n{}", state.name, machine.state_code(id)))
        );
        if id == machine.initial {
            attributes.push_str(", peripheries=2");
        }
        if machine.is_transient(id) {
            attributes.push_str(", style=\"rounded,dashed\"");
        }
        let _ = writeln!(out, "  {} [{attributes}];", quote(&state.name));
    }
    let _ = writeln!(
        out,
        "  \"__start\" -> {};",
        quote(&machine.states[machine.initial.0].name)
    );
    for (i, t) in machine.transitions.iter().enumerate() {
        let label = quote(&transition_label(machine, TransitionId(i)));
        let style = if t.trigger == Trigger::Entry {
            ", style=dashed"
        } else {
            ""
        };
        for from in &t.from {
            let _ = writeln!(
                out,
                "  {} -> {} [label={label}{style}];",
                quote(&machine.states[from.0].name),
                quote(&machine.states[t.to.0].name)
            );
        }
    }
    for ignore in &machine.ignores {
        let label = quote(&format!(
            "ignore {}",
            trigger_label(machine, &ignore.trigger, ignore.guard.as_ref())
        ));
        for from in &ignore.from {
            let name = quote(&machine.states[from.0].name);
            let _ = writeln!(
                out,
                "  {name} -> {name} [label={label}, style=dotted, color=gray50, \
                 fontcolor=gray50, arrowhead=none];"
            );
        }
    }
    out.push_str("}\n");
    out
}

/// A DOT quoted string (`\n` stays a line break; quotes and backslashes are escaped).
fn quote(text: &str) -> String {
    let mut quoted = String::with_capacity(text.len() + 2);
    quoted.push('"');
    for c in text.chars() {
        match c {
            '"' => quoted.push_str("\\\""),
            '\\' => quoted.push_str("\\\\"),
            '\n' => quoted.push_str("\\n"),
            c => quoted.push(c),
        }
    }
    quoted.push('"');
    quoted
}
