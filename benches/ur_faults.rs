//! The faults matrix run as a benchmark: for every row of `tests/ur_faults.rs` (the same
//! code), the time from the fault to the arm at rest, in controller time as PyPI `ur-rtde`'s
//! `RTDEReceiveInterface` sees it: median and worst over `GAZEGRAMMAR_FAULT_RUNS` runs
//! (default 5). This is a latency, not a CPU cost: the figures include the watchdog time,
//! the stopping time from the reach's speed and the scheduling of the machine.
//!
//! `cargo bench --bench ur_faults` (the Python peers installed by `scripts/test-all`).

#[path = "../tests/faults_matrix/mod.rs"]
mod faults_matrix;
#[path = "../tests/common/peers.rs"]
#[allow(dead_code)]
mod peers;

use faults_matrix::{CHILD, Row, run_row};

fn main() {
    if std::env::var_os(CHILD).is_some() {
        faults_matrix::child_main();
        return;
    }
    let runs: usize = std::env::var("GAZEGRAMMAR_FAULT_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(5);
    let python = peers::python(&["rtde_receive"]);
    println!(
        "{:<16} {:>6} {:>10} {:>10} {:>10}",
        "row", "runs", "median ms", "worst ms", "bound ms"
    );
    for row in Row::ALL {
        let mut times = Vec::new();
        let mut bound: f64 = 0.0;
        for run in 0..runs {
            let o = run_row(&python, row, run);
            bound = bound.max(o.bound_s());
            match o.to_rest_s() {
                Some(t) => times.push(t),
                None => println!("{row:?}: run {run} never came to rest"),
            }
        }
        times.sort_by(f64::total_cmp);
        let median = times.get(times.len() / 2).copied().unwrap_or(f64::NAN);
        let worst = times.last().copied().unwrap_or(f64::NAN);
        println!(
            "{:<16} {:>6} {:>10.1} {:>10.1} {:>10.1}",
            format!("{row:?}"),
            times.len(),
            median * 1e3,
            worst * 1e3,
            bound * 1e3
        );
    }
    if let Ok(load) = std::fs::read_to_string("/proc/loadavg") {
        println!("load average: {}", load.trim());
    }
}
