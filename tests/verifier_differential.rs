//! Differential tests on hundreds of generated grammars (`machine::generate`, seeded, with
//! and without deliberate mistakes, both observation domains): for every property the
//! verifier's verdict and the length of its shortest counterexample equal a brute-force
//! exploration by the independent reference in `tests/reference/`; so do the unreachable
//! states, the presence of nondeterminism, and `Machine::fire` / `Machine::entry` on every
//! (state, observation).

mod reference;

use std::collections::HashSet;

use gazegrammar::grammar;
use gazegrammar::machine::generate::{Options, generate};
use gazegrammar::machine::{self, StateId, TransitionId, VerifyOptions, codes};

use reference::Reference;

const GRAMMARS: u64 = 300;

#[test]
fn verdicts_equal_brute_force_on_generated_grammars() {
    let mut violated = 0;
    let mut held = 0;
    let mut flagged = 0;
    for seed in 0..GRAMMARS {
        let rate = [0.0, 0.15, 0.4][(seed % 3) as usize];
        let all = seed % 2 == 1;
        let transitions = 4 + (seed as usize * 7) % 70;
        let flags = (seed % 4) as usize;
        let g = generate(
            &Options::new(seed, transitions)
                .with_violations(rate)
                .with_flags(flags),
        );
        let ast = grammar::parse(&g.grammar).expect("generated grammars parse");
        let m = machine::compile(&ast, &g.catalog)
            .unwrap_or_else(|d| panic!("seed {seed}: generated grammar does not compile: {d:?}"));
        let v = machine::verify(
            &m,
            &g.catalog,
            &VerifyOptions {
                all_affordances: all,
            },
        );
        let r = Reference::new(&ast, &g.catalog);
        let context = format!(
            "seed {seed}, {transitions} transitions, rate {rate}, all {all}, {flags} flags"
        );

        assert_eq!(v.properties.len(), r.properties.len(), "{context}");
        for (p, verdict) in v.properties.iter().enumerate() {
            let (holds, shortest) = r.verdict(p, all);
            assert_eq!(verdict.holds, holds, "{context}: property {p}");
            if holds {
                held += 1;
                assert!(verdict.counterexample.is_empty(), "{context}: property {p}");
            } else {
                violated += 1;
                assert_eq!(
                    Some(verdict.counterexample.len()),
                    shortest,
                    "{context}: property {p}"
                );
            }
        }

        let obs = r.observations(all);
        let distances = r.distances(&obs);
        let reachable: HashSet<usize> = distances.keys().map(|c| c.0).collect();
        let unreachable: HashSet<String> = (0..r.states.len())
            .filter(|s| !reachable.contains(s))
            .map(|s| r.states[s].name.clone())
            .collect();
        let reported: HashSet<String> = v
            .diagnostics
            .iter()
            .filter(|d| d.code == codes::UNREACHABLE_STATE)
            .map(|d| d.span.text().to_string())
            .collect();
        assert_eq!(reported, unreachable, "{context}: unreachable states");

        let mut nondeterministic = false;
        for s in 0..r.states.len() {
            assert_eq!(
                m.entry(StateId(s)),
                r.entry(s).map(TransitionId),
                "{context}: entry of {}",
                r.states[s].name
            );
            if r.entry(s).is_some() {
                nondeterministic |= r.entries(s).len() > 1;
                continue;
            }
            // The flags the state is reached with (none set for an unreachable state).
            let mut valuations: Vec<_> = distances
                .keys()
                .filter(|c| c.0 == s)
                .map(|c| c.2.clone())
                .collect();
            valuations.sort();
            valuations.dedup();
            if valuations.is_empty() {
                valuations.push(Vec::new());
            }
            for flags in &valuations {
                flagged += usize::from(!flags.is_empty());
                for o in &obs {
                    let candidates = r.candidates(s, o, flags);
                    nondeterministic |= candidates.len() > 1;
                    assert_eq!(
                        m.fire(
                            StateId(s),
                            reference::machine_flags(&m, flags),
                            &o.stimulus(&g.catalog)
                        ),
                        candidates.first().map(|&t| TransitionId(t)),
                        "{context}: fire in {} with {flags:?} on {o:?}",
                        r.states[s].name
                    );
                }
            }
        }
        let reported = v
            .diagnostics
            .iter()
            .any(|d| d.code == codes::NONDETERMINISM);
        assert_eq!(reported, nondeterministic, "{context}: nondeterminism");
    }
    // The run must exercise both verdicts, or it compares nothing.
    eprintln!(
        "{GRAMMARS} grammars: {held} properties hold, {violated} violated; {flagged} reached (state, flags) with a flag set"
    );
    assert!(
        held > 100 && violated > 20,
        "held {held}, violated {violated}"
    );
    assert!(flagged > 100, "flags were reached only {flagged} times");
}
