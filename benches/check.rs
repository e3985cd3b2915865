//! `check` on generated grammars of 10, 100, 1 000 and 10 000 transitions (the benchmark
//! models, `generate::Options::bench`), per size:
//! - `pest`: pest's own pass over the grammar text (`grammar.pest` to pairs), the part of
//!   `parse` before the pairs are walked into the tree;
//! - `parse`: grammar text to syntax tree;
//! - `compile_verify`: syntax tree + catalogue to verdicts;
//! - `check`: the whole `gazegrammar check` minus printing — read the grammar file, parse,
//!   load `objects.yaml` and `actions/` from disk, compile, verify.
//!
//! Times are the benchmark thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`), so other work on a
//! shared machine inflates them less than wall time would. Before measuring, the size of each
//! model and of its explored state space is printed, for growth per explored edge.
//!
//! `cargo bench --bench check -- --warm-up-time 1 --measurement-time 3`

mod common;

use std::path::{Path, PathBuf};

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use pest::Parser as _;
use pest_derive::Parser;

use gazegrammar::catalog::Catalog;
use gazegrammar::grammar::{self, SourceFile};
use gazegrammar::machine::generate::{BENCH_SIZES, Generated, Options, generate};
use gazegrammar::machine::{self, Verification, VerifyOptions};

use common::cpu_time;

/// The parser pest generates from the language's grammar, as `grammar::parse` uses it.
#[derive(Parser)]
#[grammar = "grammar/grammar.pest"]
struct GrammarParser;

/// A benchmark model written to disk, as `gazegrammar check` reads it.
struct Model {
    generated: Generated,
    grammar: PathBuf,
    objects: PathBuf,
    actions: PathBuf,
}

impl Model {
    fn new(size: usize) -> Model {
        let generated = generate(&Options::bench(size));
        let dir = std::env::temp_dir().join(format!("gazegrammar-bench-check-{size}"));
        let files = std::iter::once(&generated.grammar)
            .chain(std::iter::once(&generated.objects))
            .chain(&generated.actions);
        for file in files {
            write_under(&dir, file);
        }
        let grammar_file = generated.grammar.path().strip_prefix("generated").ok();
        Model {
            grammar: dir.join(grammar_file.unwrap_or(generated.grammar.path())),
            objects: dir.join("objects.yaml"),
            actions: dir.join("actions"),
            generated,
        }
    }

    /// `gazegrammar check` without the printing.
    fn check(&self) -> Verification {
        let source = SourceFile::load(&self.grammar).expect("benchmark grammar reads");
        let ast = grammar::parse(&source).expect("benchmark grammars parse");
        let catalog = Catalog::load(&self.objects, &self.actions).expect("catalogue loads");
        let m = machine::compile(&ast, &catalog).expect("benchmark grammars compile");
        machine::verify(&m, &catalog, &VerifyOptions::default())
    }
}

/// Writes `file` under `dir`, dropping the leading `generated/` of its path.
fn write_under(dir: &Path, file: &SourceFile) {
    let relative = file.path().strip_prefix("generated").unwrap_or(file.path());
    let path = dir.join(relative);
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).expect("temporary directory is writable");
    }
    std::fs::write(path, file.text()).expect("temporary directory is writable");
}

fn check(c: &mut Criterion) {
    let models: Vec<Model> = BENCH_SIZES.into_iter().map(Model::new).collect();
    println!("model: transitions, states, bytes, stimuli; explored configurations, edges");
    for model in &models {
        let g = &model.generated;
        let ast = grammar::parse(&g.grammar).expect("benchmark grammars parse");
        let m = machine::compile(&ast, &g.catalog).expect("benchmark grammars compile");
        let explored = model.check().explored;
        println!(
            "{}: {}, {}, {}, {}; {}, {}",
            g.name,
            m.transitions.len(),
            m.states.len(),
            g.grammar.text().len(),
            m.stimuli(false).len(),
            explored.configurations,
            explored.edges
        );
    }

    let mut pest = c.benchmark_group("pest");
    pest.sample_size(10);
    for model in &models {
        let g = &model.generated;
        pest.throughput(Throughput::Elements(g.transitions as u64));
        pest.bench_function(BenchmarkId::from_parameter(g.transitions), |b| {
            b.iter_custom(|iters| {
                cpu_time(iters, || {
                    GrammarParser::parse(Rule::file, g.grammar.text()).ok()
                })
            })
        });
    }
    pest.finish();

    let mut parse = c.benchmark_group("parse");
    parse.sample_size(10);
    for model in &models {
        let g = &model.generated;
        parse.throughput(Throughput::Elements(g.transitions as u64));
        parse.bench_function(BenchmarkId::from_parameter(g.transitions), |b| {
            b.iter_custom(|iters| cpu_time(iters, || grammar::parse(&g.grammar).ok()))
        });
    }
    parse.finish();

    let mut verify = c.benchmark_group("compile_verify");
    verify.sample_size(10);
    for model in &models {
        let g = &model.generated;
        let ast = grammar::parse(&g.grammar).expect("benchmark grammars parse");
        verify.throughput(Throughput::Elements(g.transitions as u64));
        verify.bench_function(BenchmarkId::from_parameter(g.transitions), |b| {
            b.iter_custom(|iters| {
                cpu_time(iters, || {
                    let m = machine::compile(&ast, &g.catalog).expect("benchmark grammars compile");
                    machine::verify(&m, &g.catalog, &VerifyOptions::default())
                })
            })
        });
    }
    verify.finish();

    let mut whole = c.benchmark_group("check");
    whole.sample_size(10);
    for model in &models {
        let transitions = model.generated.transitions;
        whole.throughput(Throughput::Elements(transitions as u64));
        whole.bench_function(BenchmarkId::from_parameter(transitions), |b| {
            b.iter_custom(|iters| cpu_time(iters, || model.check()))
        });
    }
    whole.finish();
}

criterion_group!(benches, check);
criterion_main!(benches);
