//! Grammar text through the public API: `SourceFile::from_bytes`, `grammar::parse`, `format`,
//! `machine::compile`/`verify` on the shipped catalogue, both renderings.

use std::sync::OnceLock;

use gazegrammar::catalog::Catalog;
use gazegrammar::grammar::{self, Diagnostic, SourceFile, render};

fn catalog() -> &'static Catalog {
    static CATALOG: OnceLock<Catalog> = OnceLock::new();
    CATALOG.get_or_init(|| {
        let root = super::shared::root();
        Catalog::load(&root.join("objects.yaml"), &root.join("actions")).expect("it loads")
    })
}

/// A diagnostic's span lies in its file.
fn placed(d: &Diagnostic) {
    let len = d.span.file.text().len();
    assert!(d.span.start <= d.span.end && d.span.end <= len, "{d:?}");
}

/// Renders diagnostics both ways; the human text is bounded by the report's size.
fn rendered(diagnostics: &[Diagnostic]) {
    for d in diagnostics {
        placed(d);
        let _ = render::json(d);
    }
    let text = render::human_all(diagnostics);
    let bound: usize = diagnostics
        .iter()
        .map(|d| {
            let words = d.message.len() + d.help.as_ref().map_or(0, String::len);
            let labels: usize = d
                .labels
                .iter()
                .take(render::MAX_LABELS)
                .map(|l| l.message.len())
                .sum();
            4_000 + 2 * words + labels + d.labels.len().min(render::MAX_LABELS) * 700
        })
        .sum();
    assert!(
        text.len() <= bound,
        "{} bytes for {} diagnostics",
        text.len(),
        diagnostics.len()
    );
}

/// No panic; errors point into the file; a parsed grammar formats to a text that parses to
/// the same grammar and formats to itself; compiling and verifying it never panics.
pub fn check(bytes: Vec<u8>) {
    let file = match SourceFile::from_bytes("fuzz.grammar", bytes) {
        Ok(file) => file,
        Err(e) => return rendered(&[Diagnostic::unreadable("fuzz.grammar".as_ref(), &e)]),
    };
    let tree = match grammar::parse(&file) {
        Ok(tree) => tree,
        Err(d) => return rendered(&[d]),
    };
    let formatted = grammar::format(&tree);
    let again = grammar::parse(&SourceFile::new("formatted.grammar", formatted.as_str()))
        .unwrap_or_else(|d| panic!("the formatted text does not parse: {d:?}\n{formatted}"));
    assert!(
        tree.same_as(&again),
        "formatting changed the grammar:\n{formatted}"
    );
    assert_eq!(
        grammar::format(&again),
        formatted,
        "formatting is not idempotent"
    );
    match gazegrammar::machine::compile(&tree, catalog()) {
        Err(ds) => rendered(&ds),
        Ok(machine) => {
            let verification =
                gazegrammar::machine::verify(&machine, catalog(), &Default::default());
            rendered(&verification.diagnostics);
        }
    }
}
