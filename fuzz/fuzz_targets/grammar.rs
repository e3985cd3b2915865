#![no_main]
//! Coverage-guided: the property of tests/fuzz/grammar.rs on libFuzzer's inputs.

#[path = "../../tests/fuzz/grammar.rs"]
mod checks;
#[path = "../../tests/fuzz/mod.rs"]
mod shared;

libfuzzer_sys::fuzz_target!(|data: &[u8]| checks::check(data.to_vec()));
