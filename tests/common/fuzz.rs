//! The shared shape of the `tests/fuzz_<surface>.rs` targets: proptest with a case count from
//! `GAZEGRAMMAR_FUZZ_CASES` (a small default keeps CI quick; `scripts/fuzz` runs 10⁶) and a
//! seed from `GAZEGRAMMAR_FUZZ_SEED`, and generators of structured hostile input besides random
//! bytes.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

/// The seed of the fuzz targets' inputs when `GAZEGRAMMAR_FUZZ_SEED` is not set: CI runs the
/// same inputs every time; `scripts/fuzz` draws a new seed for each long run.
const DEFAULT_SEED: u64 = 17;

/// The configuration of a fuzz target: `GAZEGRAMMAR_FUZZ_CASES` cases (else `default`) drawn
/// from the seed `GAZEGRAMMAR_FUZZ_SEED` (else [`DEFAULT_SEED`]).
pub fn config(default: u32) -> Config {
    Config {
        cases: from_env("GAZEGRAMMAR_FUZZ_CASES").unwrap_or(default),
        rng_seed: RngSeed::Fixed(from_env("GAZEGRAMMAR_FUZZ_SEED").unwrap_or(DEFAULT_SEED)),
        // Long runs print their failures; they do not write regression files.
        failure_persistence: None,
        max_shrink_iters: 2_000,
        ..Config::default()
    }
}

/// The environment variable `name`, parsed.
fn from_env<T: std::str::FromStr>(name: &str) -> Option<T> {
    std::env::var(name).ok()?.parse().ok()
}

/// Edits for [`super::hostile::mutate`]: up to `n` of (position, kind, byte).
pub fn mutations(n: usize) -> impl Strategy<Value = Vec<(usize, u8, u8)>> {
    proptest::collection::vec((any::<usize>(), any::<u8>(), any::<u8>()), 0..=n)
}

/// One of `files` (contents), mutated.
pub fn mutated(files: Vec<Vec<u8>>) -> impl Strategy<Value = Vec<u8>> {
    (proptest::sample::select(files), mutations(8))
        .prop_map(|(bytes, edits)| super::hostile::mutate(&bytes, &edits))
}

/// Random bytes, mostly printable, with newlines.
pub fn bytes(max: usize) -> impl Strategy<Value = Vec<u8>> {
    proptest::collection::vec(
        prop_oneof![
            6 => 0x20u8..0x7f,
            1 => Just(b'\n'),
            1 => any::<u8>(),
        ],
        0..max,
    )
}

/// `text` with one of the invalid UTF-8 sequences inserted at a random place.
pub fn invalid_utf8(text: String) -> impl Strategy<Value = Vec<u8>> {
    (
        any::<usize>(),
        proptest::sample::select(super::hostile::INVALID_UTF8.to_vec()),
    )
        .prop_map(move |(at, bad)| super::hostile::with_bytes(&text, at % (text.len() + 1), bad))
}

/// The contents of the files under `dir` (relative to the crate root) ending in `ext`.
pub fn files(dir: &str, ext: &str) -> Vec<Vec<u8>> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut paths: Vec<_> = std::fs::read_dir(&root)
        .unwrap_or_else(|e| panic!("{dir}: {e}"))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == ext))
        .collect();
    paths.sort();
    paths
        .iter()
        .map(|p| std::fs::read(p).expect("readable"))
        .collect()
}

/// `bytes` cut into pieces of the sizes in `cuts` (cycled; at least one byte each), as a
/// stream arrives from a socket.
pub fn pieces<'a>(bytes: &'a [u8], cuts: &[usize]) -> Vec<&'a [u8]> {
    let mut out = Vec::new();
    let mut rest = bytes;
    let mut cuts = cuts.iter().cycle();
    while !rest.is_empty() {
        let n = cuts.next().copied().unwrap_or(1).clamp(1, rest.len());
        out.push(&rest[..n]);
        rest = &rest[n..];
    }
    out
}
