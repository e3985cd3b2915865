#![no_main]
//! Coverage-guided: the property of tests/fuzz/catalog.rs on libFuzzer's inputs.

#[path = "../../tests/fuzz/catalog.rs"]
mod checks;
#[path = "../../tests/fuzz/mod.rs"]
mod shared;

use std::sync::OnceLock;

/// The first byte chooses: even, the rest is `objects.yaml`; odd, the next byte picks an
/// action file that the rest replaces.
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    static SHIPPED: OnceLock<(Vec<u8>, Vec<(String, Vec<u8>)>)> = OnceLock::new();
    let (objects, actions) = SHIPPED.get_or_init(|| {
        let objects = std::fs::read(shared::root().join("objects.yaml")).expect("objects.yaml");
        (objects, checks::shipped_actions())
    });
    match data {
        [mode, which, rest @ ..] if mode % 2 == 1 && !actions.is_empty() => {
            let mut actions = actions.clone();
            let i = usize::from(*which) % actions.len();
            actions[i].1 = rest.to_vec();
            checks::check(objects.clone(), actions);
        }
        [_, rest @ ..] => checks::check(rest.to_vec(), actions.clone()),
        [] => {}
    }
});
