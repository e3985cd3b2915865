#![no_main]
//! Coverage-guided: the property of tests/fuzz/configs.rs on libFuzzer's inputs.

#[path = "../../tests/fuzz/configs.rs"]
mod checks;
#[path = "../../tests/fuzz/mod.rs"]
mod shared;

libfuzzer_sys::fuzz_target!(|data: &[u8]| checks::check(&String::from_utf8_lossy(data)));
