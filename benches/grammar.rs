//! Parsing and formatting speed, in the benchmark thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`):
//! `shipped/NAME` parses each grammar of `grammars/` (each should take well under 1 ms);
//! `grammar/parse/N` and `grammar/format/N` a generated grammar of N states, kinds and
//! transitions, 10 to 10 000.
//!
//! `cargo bench --bench grammar -- --warm-up-time 1 --measurement-time 3`

mod common;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use gazegrammar::grammar::{SourceFile, format, parse};

use common::cpu_time;

/// The grammars the project ships.
const SHIPPED: [(&str, &str); 2] = [
    ("assist", include_str!("../grammars/assist.grammar")),
    ("kitchen", include_str!("../grammars/kitchen.grammar")),
];

/// A grammar with `n` states, `n` kinds and `n` transitions, with comments, like a real one.
fn generated(n: usize) -> String {
    let mut text = String::from("# generated\ngrammar big\n\n");
    for i in 0..n {
        text.push_str(&format!(
            "state s{i} = grip closed, holds G !P  # state {i}\n"
        ));
    }
    text.push_str("\ninitial s0\n\n");
    for i in 0..n {
        text.push_str(&format!("kind k{i} = G P\n"));
    }
    text.push('\n');
    for i in 0..n {
        let next = (i + 1) % n;
        text.push_str(&format!(
            "on intent at k{i}, !G when not class cup from s{i} to s{next} do reach(gaze), pour(hold_s = 3.5)\n"
        ));
    }
    text.push_str("property never pour at G unless holds P\nproperty always reaches s0\n");
    text
}

fn bench(c: &mut Criterion) {
    let mut shipped = c.benchmark_group("shipped");
    for (name, text) in SHIPPED {
        let file = SourceFile::new(format!("{name}.grammar"), text);
        shipped.throughput(Throughput::Bytes(text.len() as u64));
        shipped.bench_with_input(BenchmarkId::from_parameter(name), &file, |b, file| {
            b.iter_custom(|iters| cpu_time(iters, || parse(file).expect("shipped grammars parse")))
        });
    }
    shipped.finish();

    let mut group = c.benchmark_group("grammar");
    for n in [10, 100, 1_000, 10_000] {
        let text = generated(n);
        let file = SourceFile::new("big.grammar", text.as_str());
        group.throughput(Throughput::Bytes(text.len() as u64));
        group.bench_with_input(BenchmarkId::new("parse", n), &file, |b, file| {
            b.iter_custom(|iters| {
                cpu_time(iters, || parse(file).expect("the generated grammar parses"))
            })
        });
        let tree = parse(&file).expect("the generated grammar parses");
        group.bench_with_input(BenchmarkId::new("format", n), &tree, |b, tree| {
            b.iter_custom(|iters| cpu_time(iters, || format(tree)))
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
