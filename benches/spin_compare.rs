//! SPIN's time on the benchmark models of `benches/check.rs`: the grammars that
//! `machine::generate` makes with `Options::bench(n)` (seed `BENCH_SEED`) for n = 10, 100,
//! 1 000 and 10 000 transitions, exported with `to_promela` and checked by
//! `spin -o3 -a`, `cc -O2` and `./pan -A`. Prints the median of each stage over a few runs
//! and the in-process verifier's median on the same model, for comparison.
//!
//! ```sh
//! cargo bench --bench spin_compare            # all sizes, 3 runs each
//! cargo bench --bench spin_compare -- 10 100  # some sizes
//! SPIN_RUNS=5 cargo bench --bench spin_compare
//! ```

#[path = "../tests/common/spin.rs"]
mod spin;

use std::path::PathBuf;
use std::time::{Duration, Instant};

use gazegrammar::grammar;
use gazegrammar::machine::export::{PromelaOptions, to_promela};
use gazegrammar::machine::generate::{BENCH_SIZES, Options, generate};
use gazegrammar::machine::{self, VerifyOptions};

fn median(mut samples: Vec<Duration>) -> Duration {
    samples.sort();
    samples[samples.len() / 2]
}

fn ms(d: Duration) -> String {
    format!("{:.1}", d.as_secs_f64() * 1e3)
}

/// pan's count of stored states.
fn stored(output: &str) -> String {
    output
        .lines()
        .find(|l| l.contains("states, stored"))
        .and_then(|l| l.split_whitespace().next())
        .unwrap_or("?")
        .to_string()
}

fn main() {
    let runs: usize = std::env::var("SPIN_RUNS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(3)
        .max(1);
    let chosen: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let sizes: Vec<usize> = BENCH_SIZES
        .into_iter()
        .filter(|s| chosen.is_empty() || chosen.contains(s))
        .collect();
    println!(
        "SPIN on the benchmark models (seed {}), median of {runs} run(s), times in ms",
        gazegrammar::machine::generate::BENCH_SEED
    );
    println!(
        "| transitions | states | model lines | spin -a | cc -O2 | pan -A | SPIN total | \
         pan states | verify (in process) | SPIN / verify | verdicts agree |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|:---:|");
    for size in sizes {
        let g = generate(&Options::bench(size));
        let ast = grammar::parse(&g.grammar).expect("benchmark grammars parse");
        let m = machine::compile(&ast, &g.catalog).expect("benchmark grammars compile");
        let options = VerifyOptions::default();
        let mut verify_times = Vec::new();
        let mut verification = None;
        for _ in 0..runs {
            let t = Instant::now();
            verification = Some(machine::verify(&m, &g.catalog, &options));
            verify_times.push(t.elapsed());
        }
        let model = to_promela(&m, &g.catalog, &PromelaOptions::default());
        let dir =
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("target/spin-bench/{size}"));
        let hash_bits = if size >= 1_000 { 24 } else { 18 };
        let (mut generate_t, mut compile_t, mut search_t) = (Vec::new(), Vec::new(), Vec::new());
        let mut output = String::new();
        for _ in 0..runs {
            let run = spin::check(&dir, &model.text, "-O2", hash_bits)
                .unwrap_or_else(|e| panic!("SPIN on {size} transitions: {e}"));
            generate_t.push(run.generate);
            compile_t.push(run.compile);
            search_t.push(run.search);
            output = run.output;
        }
        let agree = match (model.verdicts(&m, &output), &verification) {
            (Ok(spin), Some(v)) => spin == v.properties.iter().map(|p| p.holds).collect::<Vec<_>>(),
            _ => false,
        };
        let (spin_a, cc, pan) = (median(generate_t), median(compile_t), median(search_t));
        let verify = median(verify_times);
        let total = spin_a + cc + pan;
        println!(
            "| {size} | {} | {} | {} | {} | {} | {} | {} | {} | {:.0}x | {} |",
            m.states.len(),
            model.text.lines().count(),
            ms(spin_a),
            ms(cc),
            ms(pan),
            ms(total),
            stored(&output),
            ms(verify),
            total.as_secs_f64() / verify.as_secs_f64().max(1e-9),
            if agree { "yes" } else { "NO" }
        );
    }
}
