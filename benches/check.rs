//! `check` on generated grammars of 10, 100, 1 000 and 10 000 transitions (the export
//! helper's benchmark models, `generate::Options::bench`): compile + verify from the syntax
//! tree, and the whole check from text (parse + compile + verify).
//!
//! `cargo bench --bench check -- --warm-up-time 1 --measurement-time 3`

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

use gazegrammar::grammar;
use gazegrammar::machine::generate::{BENCH_SIZES, Options, generate};
use gazegrammar::machine::{self, VerifyOptions};

fn check(c: &mut Criterion) {
    let options = VerifyOptions::default();
    let mut verify = c.benchmark_group("compile_verify");
    verify.sample_size(10);
    for size in BENCH_SIZES {
        let g = generate(&Options::bench(size));
        let ast = grammar::parse(&g.grammar).expect("benchmark grammars parse");
        verify.throughput(Throughput::Elements(g.transitions as u64));
        verify.bench_with_input(BenchmarkId::from_parameter(size), &ast, |b, ast| {
            b.iter(|| {
                let m = machine::compile(ast, &g.catalog).expect("benchmark grammars compile");
                machine::verify(&m, &g.catalog, &options)
            })
        });
    }
    verify.finish();

    let mut whole = c.benchmark_group("parse_compile_verify");
    whole.sample_size(10);
    for size in BENCH_SIZES {
        let g = generate(&Options::bench(size));
        whole.throughput(Throughput::Elements(g.transitions as u64));
        whole.bench_with_input(BenchmarkId::from_parameter(size), &g.grammar, |b, text| {
            b.iter(|| {
                let ast = grammar::parse(text).expect("benchmark grammars parse");
                let m = machine::compile(&ast, &g.catalog).expect("benchmark grammars compile");
                machine::verify(&m, &g.catalog, &options)
            })
        });
    }
    whole.finish();
}

criterion_group!(benches, check);
criterion_main!(benches);
