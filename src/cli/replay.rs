//! `gazegrammar replay`: a recording through perception and the engine again.

use std::fs::File;
use std::io::BufReader;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, ValueEnum};

use gazegrammar::record::replay::{Difference, ReplayError, ReplayReport, replay};

/// Arguments of `gazegrammar replay`.
#[derive(Args, Debug)]
#[command(after_help = "Examples:\n  \
    gazegrammar replay target/demo.mcap\n  \
    gazegrammar replay target/demo.mcap --grammar my.grammar\n\n\
    The grammar that runs (the recorded one, each one reloaded in the file, or the one given) \
    is verified first, as `check` does; one that fails is refused before it runs.\n\n\
    Exit status: 0 the replay made the recorded decisions (or, with --grammar, the what-if \
    ran), 1 it diverged or the grammar fails verification, 2 the file is unreadable or \
    damaged (anywhere, even past a divergence; what came before the damage is replayed \
    first), or its grammar or catalogue cannot be read or parsed.")]
pub struct ReplayArgs {
    /// The recording (MCAP).
    file: PathBuf,
    /// Replay with this grammar instead of the recorded one: what would it have done?
    #[arg(long)]
    grammar: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Human)]
    format: Format,
}

/// Output formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Format {
    /// Lines for people.
    Human,
    /// One JSON object.
    Json,
}

/// Runs the command.
pub fn run(args: &ReplayArgs) -> ExitCode {
    let grammar = match &args.grammar {
        Some(path) => match gazegrammar::machine::load::read(path) {
            Ok(f) => Some(f),
            Err(e) => return super::input::refused(&e),
        },
        None => None,
    };
    let file = match File::open(&args.file) {
        Ok(f) => f,
        Err(e) => {
            eoutln!("error: {}: {e}", args.file.display());
            return ExitCode::from(2);
        }
    };
    let report = match replay(BufReader::new(file), grammar.as_ref()) {
        Ok(r) => r,
        Err(ReplayError::Grammar(e)) => return super::input::refused(&e),
        Err(e) => {
            eoutln!("error: {}: {e}", args.file.display());
            return ExitCode::from(2);
        }
    };
    match args.format {
        Format::Json => match serde_json::to_string_pretty(&report) {
            Ok(text) => outln!("{text}"),
            Err(e) => {
                eoutln!("error: {e}");
                return ExitCode::from(2);
            }
        },
        Format::Human => print_human(&report),
    }
    if let Some(damage) = &report.damage {
        let file = args.file.display();
        if report.divergence.is_some() {
            eoutln!("error: {file}: damaged, further on than the divergence: {damage}");
        } else {
            eoutln!(
                "error: {file}: damaged after {} messages ({:.3} s replayed): {damage}",
                report.messages,
                report.duration_s
            );
        }
        return ExitCode::from(2);
    }
    if report.divergence.is_some() {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}

fn side(d: &Option<gazegrammar::record::replay::Decision>) -> String {
    d.as_ref()
        .map_or_else(|| "(nothing)".to_string(), ToString::to_string)
}

fn print_difference(d: &Difference) {
    outln!("  recorded: {}", side(&d.recorded));
    outln!("  replayed: {}", side(&d.replayed));
}

fn print_human(r: &ReplayReport) {
    outln!(
        "replayed {} messages, {:.3} s of session with grammar {} (recorded with {})",
        r.messages,
        r.duration_s,
        r.grammar,
        r.recorded_grammar
    );
    outln!("set-up {}; arm {}", r.setup, r.arm);
    for t in &r.reloads {
        outln!("grammar reloaded at {t:.3} s");
    }
    if let Some(d) = &r.divergence {
        outln!("diverged after {} equal events:", r.matched);
        print_difference(d);
    } else if r.what_if {
        outln!(
            "what-if: {} decisions differ ({} equal){}",
            r.differing,
            r.matched,
            if r.differing as usize > r.differences.len() {
                format!("; the first {} follow", r.differences.len())
            } else {
                String::new()
            }
        );
        for d in &r.differences {
            outln!("difference:");
            print_difference(d);
        }
    } else {
        outln!(
            "identical: {} engine events and {} commands as recorded",
            r.matched,
            r.commands
        );
    }
}
