//! The repository's grammars verify against the repository's catalogue without a warning,
//! over the catalogued classes and over every combination of bits: `kitchen.grammar` (the
//! task written by editing data files only) and the paper's `assist.grammar`.

use std::path::Path;

use gazegrammar::catalog::Catalog;
use gazegrammar::grammar::{self, SourceFile, render};
use gazegrammar::machine::{self, VerifyOptions};

fn verify(grammar: &str) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let catalog = Catalog::load(&root.join("objects.yaml"), &root.join("actions"))
        .unwrap_or_else(|ds| panic!("{}", ds.iter().map(render::human).collect::<String>()));
    let file = SourceFile::read(root.join(grammar)).expect("grammar file");
    let parsed = grammar::parse(&file).unwrap_or_else(|d| panic!("{}", render::human(&d)));
    let compiled = machine::compile(&parsed, &catalog)
        .unwrap_or_else(|ds| panic!("{}", ds.iter().map(render::human).collect::<String>()));
    for all_affordances in [false, true] {
        let verification = machine::verify(&compiled, &catalog, &VerifyOptions { all_affordances });
        let shown: String = verification.diagnostics.iter().map(render::human).collect();
        assert!(verification.diagnostics.is_empty(), "{grammar}:\n{shown}");
        assert!(!verification.properties.is_empty());
        assert!(verification.properties.iter().all(|p| p.holds), "{grammar}");
    }
}

#[test]
fn kitchen_verifies_cleanly() {
    verify("grammars/kitchen.grammar");
}

#[test]
fn assist_verifies_cleanly_with_the_kitchen_classes_added() {
    verify("grammars/assist.grammar");
}
