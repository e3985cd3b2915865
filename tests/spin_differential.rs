//! Differential test against SPIN: for hundreds of generated grammars (well-formed or with
//! deliberate mistakes), SPIN's verdict on each property of the exported Promela model equals
//! the verifier's. Debian's `spin` and a C compiler are required; missing, the test fails.

mod common;

use std::path::PathBuf;

use gazegrammar::grammar;
use gazegrammar::machine::export::{PromelaOptions, to_promela};
use gazegrammar::machine::generate::{Options, generate};
use gazegrammar::machine::{self, VerifyOptions};

/// Grammars per run: enough for hundreds of property verdicts, about a minute on 2 cores.
const GRAMMARS: u64 = 200;

/// Per property, (the verifier's verdict, SPIN's); or why SPIN could not decide.
type Comparison = Result<Vec<(bool, bool)>, String>;

/// The verdicts on one generated grammar.
fn compare(seed: u64) -> Comparison {
    let size = 6 + (seed % 5) as usize * 5;
    // Three seeds in four declare flags (1 to 3), so SPIN decides grammars with task memory.
    let options = Options::new(seed, size)
        .with_violations(0.3)
        .with_flags((seed % 4) as usize);
    let all_affordances = seed % 4 == 3;
    let g = generate(&options);
    let ast = grammar::parse(&g.grammar).map_err(|d| format!("{d:?}"))?;
    let m = machine::compile(&ast, &g.catalog).map_err(|d| format!("{d:?}"))?;
    let verification = machine::verify(&m, &g.catalog, &VerifyOptions { all_affordances });
    let model = to_promela(&m, &g.catalog, &PromelaOptions { all_affordances });
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("spin-differential/{seed}"));
    let run = common::spin::check(&dir, &model.text, "-O0", 18)?;
    let spin = model
        .verdicts(&m, &run.output)
        .map_err(|e| format!("{}: {e}\n{}", g.name, run.output))?;
    std::fs::remove_dir_all(&dir).map_err(|e| e.to_string())?;
    Ok(verification
        .properties
        .iter()
        .map(|p| p.holds)
        .zip(spin)
        .collect())
}

#[test]
fn spin_agrees_with_the_verifier_on_every_property() {
    common::peers::spin();
    let workers = 2;
    let results: Vec<(u64, Comparison)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..workers)
            .map(|w| {
                scope.spawn(move || {
                    (0..GRAMMARS)
                        .filter(|seed| seed % workers == w)
                        .map(|seed| (seed, compare(seed)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap_or_default())
            .collect()
    });
    assert_eq!(results.len(), GRAMMARS as usize, "a worker panicked");
    let (mut holds, mut fails) = (0, 0);
    for (seed, result) in results {
        let verdicts = result.unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        for (property, (verifier, spin)) in verdicts.iter().enumerate() {
            assert_eq!(
                verifier, spin,
                "seed {seed}, property {property}: verifier says holds={verifier}, SPIN {spin}"
            );
            if *verifier {
                holds += 1;
            } else {
                fails += 1;
            }
        }
    }
    assert!(holds > 100 && fails > 100, "{holds} hold, {fails} fail");
}
