//! Documents whose tables the tests compute: each table sits between a line
//! `<!-- table:NAME -->` and a line `<!-- end -->`, and a test fails when it is stale.

/// The text between `<!-- table:NAME -->` and `<!-- end -->` in `doc`.
pub fn section(doc: &str, name: &str) -> String {
    let begin = format!("<!-- table:{name} -->\n");
    let start = doc
        .find(&begin)
        .unwrap_or_else(|| panic!("no {begin:?} in the doc"))
        + begin.len();
    let end = start + doc[start..].find("<!-- end -->").expect("end marker");
    doc[start..end].to_string()
}

/// Asserts that table `name` of the file at `path` (from the repository's root) is
/// `expected`, printing the table it should be when it is not.
pub fn assert_table(path: &str, name: &str, expected: &str) {
    let doc = std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path))
        .unwrap_or_else(|e| panic!("{path}: {e}"));
    assert_eq!(
        section(&doc, name),
        expected,
        "table {name} in {path} is stale; expected:\n{expected}"
    );
}
