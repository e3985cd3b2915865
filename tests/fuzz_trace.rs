//! Fuzz target: recorded eye-tracker traces (`TraceSource`, CSV with a header and JSON
//! lines). Inputs: valid traces mutated byte by byte, records with extreme numbers, long
//! lines, invalid UTF-8, random bytes, in both formats. No panic; every sample given is
//! finite, with a confidence in 0..=1 and a time that never goes back; a bad record is a typed
//! error. `GAZEGRAMMAR_FUZZ_CASES` sets the count.

mod common;

#[path = "fuzz/trace.rs"]
mod checks;
#[path = "fuzz/mod.rs"]
mod shared;

use common::fuzz;
use proptest::prelude::*;

/// Twenty samples at 60 Hz, each written by `record(time, x, y)`, after `header`.
fn trace(header: &str, record: impl Fn(f64, i32, i32) -> String) -> Vec<u8> {
    let mut text = String::from(header);
    for i in 0..20 {
        text.push_str(&record(f64::from(i) / 60.0, 600 + i, 300 - i));
    }
    text.into_bytes()
}

fn csv() -> Vec<u8> {
    trace("time_s,x_px,y_px,confidence\n", |t, x, y| {
        format!("{t},{x},{y},0.9\n")
    })
}

fn json_lines() -> Vec<u8> {
    trace("", |t, x, y| {
        format!("{{\"time_s\": {t}, \"x_px\": {x}, \"y_px\": {y}, \"confidence\": 0.9}}\n")
    })
}

fn input() -> impl Strategy<Value = Vec<u8>> {
    prop_oneof![
        6 => fuzz::mutated(vec![csv(), json_lines()]),
        1 => (0usize..5_000).prop_map(|n| format!("time_s,x_px,y_px,confidence\n1,2,{},1\n", "3".repeat(n)).into_bytes()),
        1 => fuzz::invalid_utf8(String::from_utf8(csv()).unwrap()),
        1 => fuzz::invalid_utf8(String::from_utf8(json_lines()).unwrap()),
        1 => fuzz::bytes(300),
    ]
}

proptest! {
    #![proptest_config(fuzz::config(1000))]

    #[test]
    fn any_trace(bytes in input(), json in any::<bool>()) {
        checks::check(&bytes, json);
    }
}
