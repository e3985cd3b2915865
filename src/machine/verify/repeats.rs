//! Declarations that say a thing twice or cannot be: a `property` declared again (W020), a
//! state listed twice in one `from` (W021), and a state whose open hand holds an object
//! (E070: the glove reads an open hand as holding nothing, so no observation ever matches it).

use crate::grammar::ast::Grip;
use crate::grammar::{Diagnostic, Span};
use crate::machine::codes;
use crate::machine::model::{Held, Machine, StateId};

use super::state_name_span;

/// Runs the checks.
pub fn check(machine: &Machine, diags: &mut Vec<Diagnostic>) {
    repeated_properties(machine, diags);
    for t in &machine.transitions {
        repeated_sources(machine, &t.from, &t.span, diags);
    }
    for i in &machine.ignores {
        repeated_sources(machine, &i.from, &i.span, diags);
    }
    open_hands_holding(machine, diags);
}

/// Each property that means what an earlier one means (the patterns compared as bit masks,
/// so `never drop at G P` repeats `never drop at P G`), reported against the first.
fn repeated_properties(machine: &Machine, diags: &mut Vec<Diagnostic>) {
    for (i, property) in machine.properties.iter().enumerate() {
        let Some(first) = machine.properties[..i]
            .iter()
            .find(|p| p.kind == property.kind)
        else {
            continue;
        };
        diags.push(
            Diagnostic::warning(
                codes::REPEATED_PROPERTY,
                property.span.clone(),
                format!(
                    "this property repeats the one on line {}",
                    first.span.file.line_col(first.span.start).0
                ),
            )
            .with_primary_label("declared again here")
            .with_label(first.span.clone(), "first declared here")
            .with_help("delete one of them: a property is checked once whatever its count"),
        );
    }
}

/// Each state named more than once in one declaration's `from`, once per state.
fn repeated_sources(
    machine: &Machine,
    from: &[StateId],
    declaration: &Span,
    diags: &mut Vec<Diagnostic>,
) {
    for (i, state) in from.iter().enumerate() {
        // At its second occurrence only.
        if from[..i].iter().filter(|s| *s == state).count() != 1 {
            continue;
        }
        let times = match from.iter().filter(|s| *s == state).count() {
            2 => "twice".to_string(),
            n => format!("{n} times"),
        };
        let name = &machine.states[state.0].name;
        diags.push(
            Diagnostic::warning(
                codes::REPEATED_SOURCE,
                declaration.clone(),
                format!("`{name}` is listed {times} after `from`"),
            )
            .with_primary_label(format!("`{name}` more than once in this `from`"))
            .with_help(format!(
                "list `{name}` once; perhaps another state was meant"
            )),
        );
    }
}

/// Each state declared `grip open` holding an object.
fn open_hands_holding(machine: &Machine, diags: &mut Vec<Diagnostic>) {
    for (s, state) in machine.states.iter().enumerate() {
        if state.grip != Grip::Open || !matches!(state.held, Held::Object(_)) {
            continue;
        }
        diags.push(
            Diagnostic::error(
                codes::OPEN_HAND_HOLDS,
                state_name_span(machine, StateId(s)),
                format!("state `{}` holds an object with the grip open", state.name),
            )
            .with_primary_label("`grip open`, yet it holds a pattern")
            .with_help(
                "an open hand holds nothing (the glove reads it so): write `grip closed`, or `holds nothing`",
            ),
        );
    }
}
