//! SPIN on the paper's exported model: every property holds, as the verifier says; and in
//! SPIN's classic mode (assertions on) a violated `never` property is an assertion failure.

mod common;

use std::path::PathBuf;

use gazegrammar::grammar;
use gazegrammar::machine::export::{PromelaOptions, to_promela};
use gazegrammar::machine::generate::{Options, generate};
use gazegrammar::machine::{self, PropertyKind, VerifyOptions};

fn work_dir(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name)
}

#[test]
fn the_paper_grammar_holds_in_spin() {
    common::peers::spin();
    let (m, catalog) = common::assist::assist();
    for all_affordances in [false, true] {
        let model = to_promela(&m, &catalog, &PromelaOptions { all_affordances });
        let dir = work_dir(&format!("spin-assist-{all_affordances}"));
        let run = common::spin::check(&dir, &model.text, "-O0", 18).expect("SPIN runs");
        let spin = model.verdicts(&m, &run.output).expect("pan decides");
        let verifier = machine::verify(&m, &catalog, &VerifyOptions { all_affordances });
        assert_eq!(spin, vec![true; m.properties.len()]);
        assert_eq!(
            spin,
            verifier
                .properties
                .iter()
                .map(|p| p.holds)
                .collect::<Vec<_>>()
        );
    }
}

#[test]
fn a_violated_never_property_fails_an_assertion() {
    common::peers::spin();
    // The first generated grammar whose verifier finds a violated `never` property.
    let (m, model) = (0..100)
        .find_map(|seed| {
            let g = generate(&Options::new(seed, 15).with_violations(0.5));
            let ast = grammar::parse(&g.grammar).ok()?;
            let m = machine::compile(&ast, &g.catalog).ok()?;
            let v = machine::verify(&m, &g.catalog, &VerifyOptions::default());
            let never_fails = v.properties.iter().any(|p| {
                !p.holds && matches!(m.properties[p.property].kind, PropertyKind::Never { .. })
            });
            never_fails.then(|| {
                let model = to_promela(&m, &g.catalog, &PromelaOptions::default());
                (m, model)
            })
        })
        .expect("some generated grammar violates a never property");
    let dir = work_dir("spin-assertion");
    let run = common::spin::check(&dir, &model.text, "-O0", 18).expect("SPIN runs");
    assert!(model.verdicts(&m, &run.output).is_ok());
    let pan = std::process::Command::new(dir.join("pan"))
        .current_dir(&dir)
        .output()
        .expect("pan runs");
    let out = String::from_utf8_lossy(&pan.stdout);
    assert!(out.contains("assertion violated"), "{out}");
    assert!(dir.join("model.pml.trail").is_file());
}
