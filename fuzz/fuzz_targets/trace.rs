#![no_main]
//! Coverage-guided: the property of tests/fuzz/trace.rs on libFuzzer's inputs.

#[path = "../../tests/fuzz/trace.rs"]
mod checks;
#[path = "../../tests/fuzz/mod.rs"]
mod shared;

/// The first byte chooses the format (odd: JSON lines), the rest is the trace.
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let [format, rest @ ..] = data {
        checks::check(rest, format % 2 == 1);
    }
});
