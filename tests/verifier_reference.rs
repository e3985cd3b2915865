//! Random observation sequences (seeded, thousands of steps) run on the paper's grammar (and
//! the kitchen) by the independent reference interpreter in `tests/reference/`: every step
//! agrees with `Machine::fire` / `Machine::entry`, is deterministic, legal and lands in its
//! target, never moves the arm without intent, and never violates a declared property.

mod reference;

use std::collections::{HashSet, VecDeque};
use std::path::Path;

use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

use gazegrammar::catalog::Catalog;
use gazegrammar::grammar::{self, SourceFile};
use gazegrammar::machine::{self, Machine, StateId, TransitionId};

use reference::{Conf, Obs, RProperty, Reference};

const STEPS: usize = 5_000;

fn load(grammar: &str) -> (grammar::ast::Grammar, Catalog) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let catalog = Catalog::load(&root.join("objects.yaml"), &root.join("actions"))
        .expect("the repository's catalogue loads");
    let source = SourceFile::read(root.join(grammar)).expect("grammar is readable");
    (grammar::parse(&source).expect("grammar parses"), catalog)
}

/// True when `target` can be reached from `conf` (breadth-first, by the reference).
fn can_reach(r: &Reference, conf: Conf, target: usize, obs: &[Obs]) -> bool {
    let mut seen = HashSet::from([conf.clone()]);
    let mut queue = VecDeque::from([conf]);
    while let Some(c) = queue.pop_front() {
        if c.0 == target {
            return true;
        }
        for (_, _, next) in r.successors(c, obs) {
            if seen.insert(next.clone()) {
                queue.push_back(next);
            }
        }
    }
    false
}

fn run(grammar: &str, seed: u64, all_affordances: bool) {
    let (ast, catalog) = load(grammar);
    let machine: Machine = machine::compile(&ast, &catalog).expect("grammar compiles");
    let r = Reference::new(&ast, &catalog);
    let obs = r.observations(all_affordances);
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut conf: Conf = (r.initial, None, Vec::new());
    assert_eq!(machine.initial, StateId(r.initial));
    let mut fired = HashSet::new();
    for step in 0..STEPS {
        let (state, held, flags) = conf.clone();
        let grip = r.states[state].grip;
        let (cause, t) = if let Some(t) = r.entry(state) {
            assert_eq!(
                machine.entry(StateId(state)),
                Some(TransitionId(t)),
                "step {step}"
            );
            (None, t)
        } else {
            assert_eq!(machine.entry(StateId(state)), None, "step {step}");
            let o = &obs[rng.random_range(0..obs.len())];
            let candidates = r.candidates(state, o, &flags);
            assert!(
                candidates.len() <= 1,
                "step {step}: {o:?} fires {candidates:?}"
            );
            let fire = machine.fire(
                StateId(state),
                reference::machine_flags(&machine, &flags),
                &o.stimulus(&catalog),
            );
            assert_eq!(
                fire,
                candidates.first().map(|&t| TransitionId(t)),
                "step {step}: {o:?}"
            );
            match candidates.first() {
                Some(&t) => (Some(o), t),
                None => continue,
            }
        };
        fired.insert(t);
        let transition = &r.transitions[t];
        let moves_arm = transition
            .actions
            .iter()
            .any(|a| catalog.actions[a].steps.iter().any(|s| s.moves_arm()));
        let intent = matches!(cause, Some(Obs::Intent { .. }));
        assert!(
            !moves_arm || intent,
            "step {step}: transition {t} moves the arm without intent"
        );
        for property in &r.properties {
            if let RProperty::Never { action, at, unless } = property {
                let gazed = match cause {
                    Some(Obs::Intent { bits, .. }) => Some(*bits),
                    _ => None,
                };
                let violated = transition.actions.contains(action)
                    && at.is_none_or(|p| gazed.is_some_and(|b| p.matches(b)))
                    && !unless.is_some_and(|q| reference::excused(q, held));
                assert!(
                    !violated,
                    "step {step}: `never {action}` violated in {conf:?}"
                );
            }
        }
        let (end_grip, end_held, legal) = r.run_plan(t, grip, held, cause);
        assert!(
            legal,
            "step {step}: transition {t} breaks a `requires` from {conf:?}"
        );
        assert!(
            r.state_matches(transition.to, end_grip, end_held),
            "step {step}: transition {t} does not land in its target"
        );
        conf = (transition.to, end_held, r.flags_after(t, &flags));
        for property in &r.properties {
            if let RProperty::AlwaysReaches(target) = property {
                assert!(
                    can_reach(&r, conf.clone(), *target, &obs),
                    "step {step}: {conf:?} is a dead end"
                );
            }
        }
    }
    let on_declarations = r.transitions.len();
    assert!(
        fired.len() == on_declarations,
        "{grammar}: only {} of {on_declarations} transitions fired in {STEPS} steps",
        fired.len()
    );
}

#[test]
fn random_runs_on_the_papers_grammar_keep_its_properties() {
    for seed in 0..4 {
        run("grammars/assist.grammar", seed, seed % 2 == 1);
    }
}

#[test]
fn random_runs_on_the_kitchen_grammar_keep_its_properties() {
    for seed in 10..12 {
        run("grammars/kitchen.grammar", seed, seed % 2 == 1);
    }
}

#[test]
fn state_codes_and_names_are_the_papers() {
    let (ast, catalog) = load("grammars/assist.grammar");
    let machine = machine::compile(&ast, &catalog).expect("compiles");
    for (name, code) in [
        ("idle", "001"),
        ("empty", "101"),
        ("solid", "110"),
        ("vessel", "111"),
    ] {
        let state = machine.state_by_name(name).expect("declared");
        assert_eq!(machine.state_code(state), code, "{name}");
    }
    assert_eq!(machine.state_by_name("nowhere"), None);
}
