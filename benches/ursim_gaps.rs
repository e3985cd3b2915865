//! One client's huge recipes against another's stream (issue 17, ursim): the gaps between a
//! legit 125 Hz RTDE client's data packages on `ursim` while another client sets up recipes
//! of 4,094 names as fast as it can, and without it; median, 99th percentile and worst over
//! `GAZEGRAMMAR_GAP_RUNS` runs of 2 s (default 3). A latency on the wall clock, not a CPU
//! cost: the figures include the scheduling of the machine.
//!
//! `cargo bench --features ur --bench ursim_gaps`.

#[path = "../tests/ur_support/mod.rs"]
mod ur_support;

use std::time::Duration;

fn main() {
    let runs: usize = std::env::var("GAZEGRAMMAR_GAP_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3);
    println!(
        "{:<10} {:>6} {:>9} {:>10} {:>9} {:>9}",
        "flood", "runs", "packages", "median ms", "p99 ms", "worst ms"
    );
    for flood in [false, true] {
        let mut gaps = Vec::new();
        for _ in 0..runs {
            let sim = ur_support::ursim(0.2);
            if flood {
                gaps.extend(
                    ur_support::stream_gaps_during_flood(&sim, Duration::from_secs(2)).gaps,
                );
            } else {
                gaps.extend(ur_support::stream_gaps(&sim, Duration::from_secs(2)));
            }
        }
        gaps.sort();
        let at = |q: f64| gaps[((gaps.len() - 1) as f64 * q) as usize].as_secs_f64() * 1e3;
        println!(
            "{:<10} {:>6} {:>9} {:>10.2} {:>9.2} {:>9.2}",
            if flood { "yes" } else { "no" },
            runs,
            gaps.len(),
            at(0.5),
            at(0.99),
            at(1.0)
        );
    }
    if let Ok(load) = std::fs::read_to_string("/proc/loadavg") {
        println!("load average: {}", load.trim());
    }
}
