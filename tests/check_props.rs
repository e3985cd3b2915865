//! Property tests: the compiler and the verifier never panic, on arbitrary text, on soups of
//! the language's tokens, or on valid grammars with tokens deleted, repeated, swapped or
//! replaced by other names; every diagnostic they return has a machine-layer code and a span
//! inside the grammar file.

mod common;

use std::path::Path;
use std::sync::OnceLock;

use proptest::prelude::*;

use gazegrammar::catalog::Catalog;
use gazegrammar::grammar::{self, Diagnostic, SourceFile};
use gazegrammar::machine::{self, VerifyOptions, codes};

use common::tokens::{soup, token};

fn catalog() -> &'static Catalog {
    static CATALOG: OnceLock<Catalog> = OnceLock::new();
    CATALOG.get_or_init(|| {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        Catalog::load(&root.join("objects.yaml"), &root.join("actions"))
            .expect("the repository's catalogue loads")
    })
}

fn valid_grammars() -> &'static [String] {
    static TEXTS: OnceLock<Vec<String>> = OnceLock::new();
    TEXTS.get_or_init(|| {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        ["grammars/assist.grammar", "grammars/kitchen.grammar"]
            .iter()
            .map(|g| std::fs::read_to_string(root.join(g)).expect("grammar is readable"))
            .collect()
    })
}

/// Parses, compiles and verifies `text` in both domains; checks every diagnostic.
fn check_all(text: &str) {
    let source = SourceFile::new("prop.grammar", text);
    let Ok(ast) = grammar::parse(&source) else {
        return;
    };
    let machine = match machine::compile(&ast, catalog()) {
        Ok(machine) => machine,
        Err(diagnostics) => {
            assert!(!diagnostics.is_empty(), "compile failed without saying why");
            diagnostics.iter().for_each(|d| well_formed(d, &source));
            return;
        }
    };
    for all_affordances in [false, true] {
        let verification = machine::verify(&machine, catalog(), &VerifyOptions { all_affordances });
        verification
            .diagnostics
            .iter()
            .for_each(|d| well_formed(d, &source));
        assert_eq!(verification.properties.len(), machine.properties.len());
        for verdict in &verification.properties {
            assert!(!verdict.holds || verdict.counterexample.is_empty());
        }
        for s in 0..machine.states.len() {
            let state = machine::StateId(s);
            assert_eq!(machine.state_code(state).len(), 1 + machine.bits.len());
            for stimulus in machine.stimuli(all_affordances) {
                let _ = machine.fire(state, machine::Flags::NONE, &stimulus);
            }
            let _ = machine.entry(state);
        }
    }
}

fn well_formed(d: &Diagnostic, source: &SourceFile) {
    assert!(
        codes::explain(d.code).is_some(),
        "{} is not a machine code",
        d.code
    );
    assert!(d.span.file == *source, "{}: span in another file", d.code);
    assert!(d.span.start <= d.span.end && d.span.end <= source.text().len());
    assert!(!d.message.is_empty());
}

#[derive(Clone, Debug)]
enum Mutation {
    Delete(usize),
    Repeat(usize),
    Swap(usize, usize),
    Replace(usize, &'static str),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        any::<usize>().prop_map(Mutation::Delete),
        any::<usize>().prop_map(Mutation::Repeat),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::Swap(a, b)),
        (any::<usize>(), token()).prop_map(|(a, w)| Mutation::Replace(a, w)),
    ]
}

/// Applies mutations to the whitespace-separated tokens of `text`, keeping line breaks.
fn mutate(text: &str, mutations: &[Mutation]) -> String {
    let mut tokens: Vec<String> = text
        .split_inclusive(char::is_whitespace)
        .map(str::to_string)
        .collect();
    for m in mutations {
        if tokens.is_empty() {
            break;
        }
        let n = tokens.len();
        match *m {
            Mutation::Delete(i) => {
                tokens.remove(i % n);
            }
            Mutation::Repeat(i) => {
                let t = tokens[i % n].clone();
                tokens.insert(i % n, t);
            }
            Mutation::Swap(a, b) => tokens.swap(a % n, b % n),
            Mutation::Replace(i, w) => tokens[i % n] = format!("{w} "),
        }
    }
    tokens.concat()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn arbitrary_text_never_panics(text in any::<String>()) {
        check_all(&text);
    }

    #[test]
    fn token_soups_never_panic(text in soup(60)) {
        check_all(&text);
    }

    #[test]
    fn mutated_valid_grammars_never_panic(
        which in 0..2usize,
        mutations in proptest::collection::vec(mutation(), 1..5),
    ) {
        check_all(&mutate(&valid_grammars()[which], &mutations));
    }

    #[test]
    fn mutated_generated_grammars_never_panic(
        seed in 0..1000u64,
        mutations in proptest::collection::vec(mutation(), 1..4),
    ) {
        let g = machine::generate::generate(
            &machine::generate::Options::new(seed, 30).with_violations(0.2),
        );
        let text = mutate(g.grammar.text(), &mutations);
        let source = SourceFile::new("prop.grammar", text);
        if let Ok(ast) = grammar::parse(&source)
            && let Ok(m) = machine::compile(&ast, &g.catalog)
        {
            let v = machine::verify(&m, &g.catalog, &VerifyOptions { all_affordances: seed % 2 == 0 });
            v.diagnostics.iter().for_each(|d| well_formed(d, &source));
        }
    }
}
