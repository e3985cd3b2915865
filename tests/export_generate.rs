//! The generator's promises, checked by the real parser, loader, compiler and verifier:
//! without violations a generated grammar verifies with no error and every property holds;
//! with violations, both verdicts occur.

use gazegrammar::grammar::{self, Diagnostic};
use gazegrammar::machine::generate::{Options, generate};
use gazegrammar::machine::{self, Verification, VerifyOptions};

fn check(options: &Options, all_affordances: bool) -> Verification {
    let g = generate(options);
    let ast = grammar::parse(&g.grammar).unwrap_or_else(|d| panic!("{}: {d:?}", g.name));
    let m = machine::compile(&ast, &g.catalog).unwrap_or_else(|d| panic!("{}: {d:?}", g.name));
    machine::verify(&m, &g.catalog, &VerifyOptions { all_affordances })
}

fn errors(v: &Verification) -> Vec<&Diagnostic> {
    v.diagnostics.iter().filter(|d| d.is_error()).collect()
}

#[test]
fn well_formed_grammars_verify() {
    for seed in 0..25 {
        for size in [10, 30, 100] {
            for all in [false, true] {
                let options = Options::new(seed, size);
                let v = check(&options, all);
                let errors = errors(&v);
                assert!(errors.is_empty(), "{options:?} all={all}: {errors:#?}");
                assert!(v.properties.iter().all(|p| p.holds), "{options:?}");
            }
        }
    }
}

#[test]
fn benchmark_grammars_verify() {
    for size in gazegrammar::machine::generate::BENCH_SIZES {
        let v = check(&Options::bench(size), false);
        assert!(errors(&v).is_empty(), "{size}: {:#?}", errors(&v));
    }
}

#[test]
fn violations_give_both_verdicts() {
    let (mut holds, mut fails, mut failing_grammars) = (0, 0, 0);
    for seed in 0..60 {
        let v = check(&Options::new(seed, 20).with_violations(0.3), false);
        holds += v.properties.iter().filter(|p| p.holds).count();
        fails += v.properties.iter().filter(|p| !p.holds).count();
        failing_grammars += usize::from(!v.is_ok());
    }
    assert!(holds > 30 && fails > 30, "{holds} hold, {fails} fail");
    assert!(
        failing_grammars > 30,
        "{failing_grammars} of 60 grammars fail"
    );
}
