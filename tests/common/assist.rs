//! The paper's grammar, compiled against the repository's catalogue.

use std::path::Path;

use gazegrammar::catalog::Catalog;
use gazegrammar::grammar::{self, SourceFile};
use gazegrammar::machine::{self, Machine};

/// `grammars/assist.grammar` compiled against `objects.yaml` and `actions/`, read with paths
/// relative to the repository root (as the CLI prints them).
pub fn assist() -> (Machine, Catalog) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("grammars/assist.grammar"))
        .expect("grammars/assist.grammar is readable");
    let file = SourceFile::new("grammars/assist.grammar", text);
    let ast = grammar::parse(&file).expect("assist.grammar parses");
    let catalog = Catalog::load(&root.join("objects.yaml"), &root.join("actions"))
        .expect("the catalogue loads");
    let m = machine::compile(&ast, &catalog).expect("assist.grammar compiles");
    (m, catalog)
}
