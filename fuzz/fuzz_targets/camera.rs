#![no_main]
//! Coverage-guided: the property of tests/fuzz/camera.rs on libFuzzer's inputs.

#[path = "../../tests/fuzz/camera.rs"]
mod checks;
#[path = "../../tests/fuzz/mod.rs"]
mod shared;

/// The first 24 bytes are the pixel and depth (little-endian `f64`s), the rest the file.
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let Some((numbers, text)) = data.split_at_checked(24) else {
        return;
    };
    let f = |i: usize| f64::from_le_bytes(numbers[i * 8..i * 8 + 8].try_into().unwrap());
    checks::check(&String::from_utf8_lossy(text), f(0), f(1), f(2));
});
