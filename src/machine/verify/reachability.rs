//! Unreachable states (E040), states with no way back to the initial state (E041) and
//! entry-transition cycles (E050).

use crate::grammar::Diagnostic;
use crate::machine::codes;
use crate::machine::model::StateId;

use super::domain::Domain;
use super::explore::Space;
use super::state_name_span;

/// Runs the reachability checks.
pub fn check(domain: &Domain, space: &Space, diags: &mut Vec<Diagnostic>) {
    let machine = domain.machine;
    let initial = &machine.states[machine.initial.0].name;
    let n = machine.states.len();
    // The first (closest) configuration of each state, and the first that cannot get back.
    let mut first = vec![None; n];
    let mut stuck = vec![None; n];
    let back = space.can_reach(|c| c.state == machine.initial);
    for (c, config) in space.configs.iter().enumerate() {
        first[config.state.0].get_or_insert(c);
        if !back[c] {
            stuck[config.state.0].get_or_insert(c);
        }
    }
    for s in 0..n {
        let state = StateId(s);
        let name = &machine.states[s].name;
        if first[s].is_none() {
            diags.push(
                Diagnostic::error(
                    codes::UNREACHABLE_STATE,
                    state_name_span(machine, state),
                    format!("state `{name}` is unreachable from the initial state `{initial}`"),
                )
                .with_primary_label("no run enters this state")
                .with_help(format!(
                    "add a transition to `{name}` from a reachable state, or delete it"
                )),
            );
        } else if let Some(c) = stuck[s] {
            let config = space.configs[c];
            diags.push(
                Diagnostic::error(
                    codes::NO_WAY_BACK,
                    state_name_span(machine, state),
                    format!(
                        "from state `{name}` there is no way back to the initial state `{initial}`"
                    ),
                )
                .with_primary_label(format!(
                    "in {}, no stimulus sequence leads to `{initial}`",
                    domain.describe_config(config.state, config.held, config.flags)
                ))
                .with_help(format!(
                    "add a transition from `{name}` (or a state it leads to) toward `{initial}`; \
                     the trace shows how `{name}` is reached"
                ))
                .with_trace(space.trace_to(domain, c)),
            );
        }
    }
    entry_cycles(domain, diags);
}

/// Entry chains that come back to a state they passed: the machine would loop forever.
fn entry_cycles(domain: &Domain, diags: &mut Vec<Diagnostic>) {
    let machine = domain.machine;
    let n = machine.states.len();
    // 0 unvisited, 1 on the current chain, 2 done.
    let mut mark = vec![0u8; n];
    for s in 0..n {
        let mut chain = Vec::new();
        let mut at = StateId(s);
        while mark[at.0] == 0 {
            mark[at.0] = 1;
            chain.push(at);
            match domain.entry(at) {
                Some(t) => at = machine.transitions[t.0].to,
                None => break,
            }
        }
        if mark[at.0] == 1 && domain.entry(at).is_some() {
            let start = chain.iter().position(|&c| c == at).unwrap_or(0);
            let cycle = &chain[start..];
            let names: Vec<String> = cycle
                .iter()
                .map(|c| machine.states[c.0].name.clone())
                .chain(std::iter::once(machine.states[at.0].name.clone()))
                .collect();
            let mut diag = Diagnostic::error(
                codes::ENTRY_CYCLE,
                state_name_span(machine, at),
                format!("entry transitions loop forever: {}", names.join(" -> ")),
            )
            .with_primary_label("entered, left at once, and entered again")
            .with_help("make one state of the cycle wait for a stimulus (remove or guard its entry transition)");
            for c in cycle {
                if let Some(t) = domain.entry(*c) {
                    diag = diag.with_label(machine.transitions[t.0].span.clone(), "runs at once");
                }
            }
            diags.push(diag);
        }
        for c in chain {
            mark[c.0] = 2;
        }
    }
}
