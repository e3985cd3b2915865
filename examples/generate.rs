//! Writes a generated grammar and its catalogue to a directory, for trying the checker, the
//! exporters or a runtime on material of any size:
//!
//! ```sh
//! cargo run --example generate -- OUT_DIR [TRANSITIONS [SEED [VIOLATION_RATE]]]
//! cargo run --example generate -- target/gen 1000 7 0.1
//! gazegrammar check target/gen/gen_s7_t1000.grammar \
//!     --objects target/gen/objects.yaml --actions target/gen/actions
//! ```

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use gazegrammar::grammar::SourceFile;
use gazegrammar::machine::generate::{Options, generate};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(out) = args.first().map(PathBuf::from) else {
        eprintln!("usage: generate OUT_DIR [TRANSITIONS [SEED [VIOLATION_RATE]]]");
        return ExitCode::from(2);
    };
    let number = |i: usize, default: f64| -> Option<f64> {
        args.get(i).map_or(Some(default), |s| s.parse().ok())
    };
    let (Some(transitions), Some(seed), Some(rate)) =
        (number(1, 100.0), number(2, 1.0), number(3, 0.0))
    else {
        eprintln!("generate: TRANSITIONS, SEED and VIOLATION_RATE must be numbers");
        return ExitCode::from(2);
    };
    let g = generate(&Options::new(seed as u64, transitions as usize).with_violations(rate));
    let files = std::iter::once(&g.grammar)
        .chain(std::iter::once(&g.objects))
        .chain(&g.actions);
    for file in files {
        if let Err(e) = write_under(&out, file) {
            eprintln!("generate: {e}");
            return ExitCode::from(2);
        }
    }
    for i in &g.injected {
        println!("line {}: {:?}", i.line, i.violation);
    }
    println!(
        "wrote {} ({} transitions) to {}",
        g.name,
        g.transitions,
        out.display()
    );
    ExitCode::SUCCESS
}

/// Writes `file` under `out`, dropping the leading `generated/` of its path.
fn write_under(out: &Path, file: &SourceFile) -> std::io::Result<()> {
    let relative = file.path().strip_prefix("generated").unwrap_or(file.path());
    let path = out.join(relative);
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(path, file.text())
}
