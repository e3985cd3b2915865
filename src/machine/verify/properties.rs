//! Declared properties over the explored configurations: `never` (E048) and
//! `always reaches` (E049), each with the shortest counterexample from the initial state.

use crate::grammar::Diagnostic;
use crate::machine::codes;
use crate::machine::model::{Held, Property, PropertyKind};

use super::PropertyVerdict;
use super::domain::Domain;
use super::explore::{Cause, Edge, Space};

/// Decides every property; reports each violated one.
pub fn check(domain: &Domain, space: &Space, diags: &mut Vec<Diagnostic>) -> Vec<PropertyVerdict> {
    domain
        .machine
        .properties
        .iter()
        .enumerate()
        .map(|(i, property)| {
            let counterexample = match &property.kind {
                PropertyKind::Never { .. } => never(domain, space, property),
                PropertyKind::AlwaysReaches { state } => {
                    always_reaches(domain, space, property, *state)
                }
            };
            let holds = counterexample.is_none();
            let counterexample = counterexample.map(|d| {
                let trace = d.trace.clone();
                diags.push(d);
                trace
            });
            PropertyVerdict {
                property: i,
                holds,
                counterexample: counterexample.unwrap_or_default(),
            }
        })
        .collect()
}

/// True when `edge` runs the action (`runs[transition]`) at a gazed object matching `at`
/// while the configuration it leaves does not hold an object matching `unless_holds`.
fn violates(
    domain: &Domain,
    space: &Space,
    edge: &Edge,
    runs: &[bool],
    kind: &PropertyKind,
) -> bool {
    let PropertyKind::Never {
        at, unless_holds, ..
    } = kind
    else {
        return false;
    };
    if !runs[edge.transition.0] {
        return false;
    }
    let gazed = match edge.cause {
        Cause::Stimulus(k) => domain.stimuli[k].gazed(),
        Cause::Entry => None,
    };
    let at_matches = at.is_none_or(|p| gazed.is_some_and(|bits| p.matches(bits)));
    let held = space.configs[edge.from].held;
    let excused = unless_holds.is_some_and(|q| match (q, held) {
        (Held::Nothing, None) => true,
        (Held::Object(q), Some(bits)) => q.matches(bits),
        _ => false,
    });
    at_matches && !excused
}

fn never(domain: &Domain, space: &Space, property: &Property) -> Option<Diagnostic> {
    let PropertyKind::Never { action, .. } = &property.kind else {
        return None;
    };
    let runs: Vec<bool> = domain
        .machine
        .transitions
        .iter()
        .map(|t| t.actions.iter().any(|a| &a.name == action))
        .collect();
    // Edges are grouped by source in breadth-first order: the first violation is shortest.
    let edge = space.edges.iter().find(|e| {
        property.covers(space.configs[e.from].state)
            && violates(domain, space, e, &runs, &property.kind)
    })?;
    let mut trace = space.trace_to(domain, edge.from);
    trace.push(space.step(domain, edge));
    let machine = domain.machine;
    let config = space.configs[edge.from];
    let observation = match edge.cause {
        Cause::Stimulus(k) => domain.stimuli[k].describe(machine),
        Cause::Entry => "entry".to_string(),
    };
    Some(
        Diagnostic::error(
            codes::NEVER_VIOLATED,
            property.span.clone(),
            format!(
                "property `{}` is violated: in {}, {observation} runs `{action}`",
                written(property),
                domain.describe_config(config.state, config.held, config.flags)
            ),
        )
        .with_primary_label(format!("violated after {} step(s)", trace.len()))
        .with_label(
            machine.transitions[edge.transition.0].span.clone(),
            format!("runs `{action}` here"),
        )
        .with_help("the trace is the shortest run from the initial state to the violation")
        .with_trace(trace),
    )
}

fn always_reaches(
    domain: &Domain,
    space: &Space,
    property: &Property,
    target: crate::machine::model::StateId,
) -> Option<Diagnostic> {
    let reaches = space.can_reach(|c| c.state == target);
    let stuck = reaches
        .iter()
        .enumerate()
        .position(|(c, r)| !r && property.covers(space.configs[c].state))?;
    let machine = domain.machine;
    let config = space.configs[stuck];
    let name = &machine.states[target.0].name;
    let trace = space.trace_to(domain, stuck);
    Some(
        Diagnostic::error(
            codes::ALWAYS_REACHES_VIOLATED,
            property.span.clone(),
            format!(
                "property `{}` is violated: from {}, `{name}` can no longer be reached",
                written(property),
                domain.describe_config(config.state, config.held, config.flags)
            ),
        )
        .with_primary_label(format!("violated after {} step(s)", trace.len()))
        .with_label(machine.states[target.0].span.clone(), "the state to reach")
        .with_help("the trace is the shortest run from the initial state into the dead end")
        .with_trace(trace),
    )
}

/// The property as written after the keyword, e.g. `never drop at G`.
fn written(property: &Property) -> String {
    let text = property.span.text();
    let text = text.strip_prefix("property").unwrap_or(text);
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}
