//! Fuzz target: the YAML catalogue (`objects.yaml` and `actions/*.yaml` through
//! `Catalog::from_sources`). Inputs: the shipped and test catalogue files mutated byte by
//! byte, large valid catalogues, invalid UTF-8, random bytes. No panic; every diagnostic is a
//! catalogue code (E010–E029) with a span in its file, and so is every span of a catalogue
//! that loads. `GAZEGRAMMAR_FUZZ_CASES` sets the case count.

mod common;

#[path = "fuzz/catalog.rs"]
mod checks;
#[path = "fuzz/mod.rs"]
mod shared;

use common::{fuzz, hostile};
use proptest::prelude::*;

fn objects_files() -> Vec<Vec<u8>> {
    let mut files = vec![hostile::shipped("objects.yaml").into_bytes()];
    let root = shared::root().join("tests/catalog");
    let mut dirs: Vec<_> = std::fs::read_dir(root)
        .expect("tests/catalog")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    dirs.sort();
    files.extend(
        dirs.iter()
            .filter_map(|d| std::fs::read(d.join("objects.yaml")).ok()),
    );
    files
}

fn objects() -> impl Strategy<Value = Vec<u8>> {
    prop_oneof![
        6 => fuzz::mutated(objects_files()),
        1 => (0usize..300).prop_map(|n| hostile::objects_with_classes(n).into_bytes()),
        1 => fuzz::invalid_utf8(hostile::shipped("objects.yaml")),
        1 => fuzz::bytes(300),
    ]
}

/// The shipped actions with one of them mutated.
fn actions() -> impl Strategy<Value = Vec<(String, Vec<u8>)>> {
    let files = checks::shipped_actions();
    let n = files.len();
    let contents: Vec<Vec<u8>> = files.iter().map(|(_, b)| b.clone()).collect();
    (fuzz::mutated(contents), 0..n).prop_map(move |(mutated, which)| {
        let mut all = files.clone();
        all[which].1 = mutated;
        all
    })
}

proptest! {
    #![proptest_config(fuzz::config(400))]

    #[test]
    fn any_catalogue(objects in objects(), actions in actions()) {
        checks::check(objects, actions);
    }
}
