//! The machine in other people's formats: Graphviz DOT and Mermaid `stateDiagram-v2` for
//! people, Promela for the SPIN model checker.
//!
//! All exports are pure functions of the [`Machine`]: the same machine gives the same text,
//! byte for byte.

pub mod dot;
pub mod mermaid;
pub mod promela;

use crate::machine::model::{
    Flags, Guard, Held, Machine, PlannedAction, PlannedArg, PropertyKind, Transition, TransitionId,
    Trigger,
};

pub use dot::to_dot;
pub use mermaid::to_mermaid;
pub use promela::{Marker, Promela, PromelaOptions, to_promela};

/// How a trigger and its guard read on an edge: `intent [cup]`, `intent [G !P, surface]
/// when class bottle`, `grasp_lost`, `entry`.
pub fn trigger_label(machine: &Machine, trigger: &Trigger, guard: Option<&Guard>) -> String {
    let mut label = match trigger {
        Trigger::Intent { at } => {
            let targets: Vec<String> = at
                .iter()
                .map(|t| match &t.kind {
                    Some(kind) => kind.clone(),
                    None => machine.describe_pattern(t.pattern),
                })
                .collect();
            format!("intent [{}]", targets.join(", "))
        }
        Trigger::GraspLost => "grasp_lost".to_string(),
        Trigger::ActionFailed => "action_failed".to_string(),
        Trigger::Entry => "entry".to_string(),
        Trigger::OtherIntent => "any other intent".to_string(),
    };
    if let Some(guard) = guard {
        label.push_str(" when ");
        label.push_str(&guard_text(machine, guard, Precedence::Or));
    }
    label
}

/// An edge's label: `event [kind] / actions`, e.g. `intent [cup] / reach(gaze), grasp`,
/// with the flags it changes (`/ drop set served`).
pub fn transition_label(machine: &Machine, id: TransitionId) -> String {
    let t: &Transition = &machine.transitions[id.0];
    let mut label = trigger_label(machine, &t.trigger, t.guard.as_ref());
    if !t.actions.is_empty() || t.set != Flags::NONE || t.clear != Flags::NONE {
        label.push_str(" /");
    }
    if !t.actions.is_empty() {
        label.push(' ');
        label.push_str(&actions_text(&t.actions));
    }
    for (keyword, flags) in [("set", t.set), ("clear", t.clear)] {
        if flags != Flags::NONE {
            label.push_str(&format!(" {keyword} {}", machine.describe_flags(flags)));
        }
    }
    label
}

/// A plan in canonical form: `reach(gaze), pour(hold_s = 5), drop`.
pub fn actions_text(actions: &[PlannedAction]) -> String {
    actions
        .iter()
        .map(|a| {
            if a.args.is_empty() {
                return a.name.clone();
            }
            let args: Vec<String> = a
                .args
                .iter()
                .map(|arg| match arg {
                    PlannedArg::Gaze => "gaze".to_string(),
                    PlannedArg::Place(place) => format!("place {place}"),
                    PlannedArg::Param { name, value } => format!("{name} = {value}"),
                })
                .collect();
            format!("{}({})", a.name, args.join(", "))
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// A property in canonical form: `never pour unless holds P`, `always reaches idle`.
pub fn property_text(machine: &Machine, kind: &PropertyKind) -> String {
    match kind {
        PropertyKind::Never {
            action,
            at,
            unless_holds,
        } => {
            let mut text = format!("never {action}");
            if let Some(p) = at {
                text.push_str(&format!(" at {}", machine.describe_pattern(*p)));
            }
            match unless_holds {
                Some(Held::Nothing) => text.push_str(" unless holds nothing"),
                Some(Held::Object(q)) => {
                    text.push_str(&format!(" unless holds {}", machine.describe_pattern(*q)));
                }
                None => {}
            }
            text
        }
        PropertyKind::AlwaysReaches { state } => {
            let name = machine.states.get(state.0).map_or("?", |s| s.name.as_str());
            format!("always reaches {name}")
        }
    }
}

/// Binding strength, loosest first, for parenthesising guards as the DSL reads them.
#[derive(Clone, Copy, PartialEq, PartialOrd)]
enum Precedence {
    Or,
    And,
    Not,
}

/// A guard in the DSL's syntax: `class cup or not class bowl`.
fn guard_text(machine: &Machine, guard: &Guard, context: Precedence) -> String {
    let (text, own) = match guard {
        Guard::Class(c) => {
            let name = machine
                .classes
                .get(c.0)
                .map_or("?", |info| info.name.as_str());
            (format!("class {name}"), Precedence::Not)
        }
        Guard::Flag(f) => (
            machine
                .flags
                .get(f.0)
                .map_or_else(|| "?".to_string(), |flag| flag.name.clone()),
            Precedence::Not,
        ),
        Guard::Not(inner) => (
            format!("not {}", guard_text(machine, inner, Precedence::Not)),
            Precedence::Not,
        ),
        Guard::All(gs) => (
            join_guards(machine, gs, " and ", Precedence::And),
            Precedence::And,
        ),
        Guard::Any(gs) => (
            join_guards(machine, gs, " or ", Precedence::Or),
            Precedence::Or,
        ),
    };
    if own < context {
        format!("({text})")
    } else {
        text
    }
}

fn join_guards(machine: &Machine, gs: &[Guard], sep: &str, context: Precedence) -> String {
    let inner = if context == Precedence::Or {
        Precedence::And
    } else {
        Precedence::Not
    };
    gs.iter()
        .map(|g| guard_text(machine, g, inner))
        .collect::<Vec<_>>()
        .join(sep)
}
