#![no_main]
//! Coverage-guided: the property of tests/fuzz/mcap.rs on libFuzzer's inputs.

#[path = "../../tests/fuzz/mcap.rs"]
mod checks;
#[path = "../../tests/fuzz/mod.rs"]
mod shared;

/// A whole file: read, every message decoded to its type (no original to compare with here:
/// the proptest target checks that the messages before damage are the recorded ones).
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let _ = checks::read(data);
});
