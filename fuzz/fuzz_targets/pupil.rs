#![no_main]
//! Coverage-guided: the property of tests/fuzz/pupil.rs on libFuzzer's inputs.

#[path = "../../tests/fuzz/pupil.rs"]
mod checks;
#[path = "../../tests/fuzz/mod.rs"]
mod shared;

/// The first byte chooses: 0, the rest is a gaze datum's payload; else the rest is a ZMTP
/// stream arriving in pieces of that many bytes.
libfuzzer_sys::fuzz_target!(|data: &[u8]| match data {
    [0, payload @ ..] => checks::check_message(&[checks::TOPIC.to_vec(), payload.to_vec()]),
    [piece, stream @ ..] => checks::check_stream(stream, usize::from(*piece)),
    [] => {}
});
