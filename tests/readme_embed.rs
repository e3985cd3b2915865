//! The README's embedding snippet is the loop of `examples/embed.rs` (which the compiler
//! checks and `scripts/test-all` runs), word for word.

use std::path::Path;

fn read(name: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(name)).unwrap()
}

#[test]
fn the_readme_snippet_is_the_example() {
    let example = read("examples/embed.rs");
    let start = "// ANCHOR: controller\n";
    let from = example.find(start).expect("the example's anchor") + start.len();
    let to = example.find("// ANCHOR_END: controller").expect("its end");
    let lines = &example[from..to];
    let readme = read("README.md");
    let section = &readme[readme.find("## Embedding the engine").expect("the section")..];
    let block = section.find("```rust\n").expect("a rust block") + "```rust\n".len();
    let snippet = &section[block..block + section[block..].find("```").expect("its end")];
    assert_eq!(
        snippet, lines,
        "README.md's snippet differs from examples/embed.rs"
    );
}
