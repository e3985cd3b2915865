//! The properties of the fuzz targets, shared by the proptest targets (`tests/fuzz_*.rs`) and
//! the coverage-guided ones (`fuzz/fuzz_targets/*.rs`, cargo-fuzz): each `check` takes one
//! input, may panic only on a broken property, and needs nothing from the test harness.
#![allow(dead_code)]

use std::path::PathBuf;

/// The repository's root, from the test crate (`.`) or the fuzz crate (`fuzz/`).
pub fn root() -> PathBuf {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    if here.join("objects.yaml").is_file() {
        here
    } else {
        here.join("..")
    }
}
