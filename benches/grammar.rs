//! Parsing and formatting speed on generated grammars of 10 to 10 000 transitions.
//!
//! `cargo bench --bench grammar -- --warm-up-time 1 --measurement-time 3`

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use gazegrammar::grammar::{SourceFile, format, parse};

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
    let mut group = c.benchmark_group("grammar");
    for n in [10, 100, 1_000, 10_000] {
        let text = generated(n);
        let file = SourceFile::new("big.grammar", text.as_str());
        group.throughput(Throughput::Bytes(text.len() as u64));
        group.bench_with_input(BenchmarkId::new("parse", n), &file, |b, file| {
            b.iter(|| parse(file).expect("the generated grammar parses"))
        });
        let tree = parse(&file).expect("the generated grammar parses");
        group.bench_with_input(BenchmarkId::new("format", n), &tree, |b, tree| {
            b.iter(|| format(tree))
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
