//! `gazegrammar check`: load a grammar and its catalogue through `machine::load` (parse,
//! compile, verify); print the diagnostics (human on stderr, or one JSON object on stdout)
//! and exit 0, 1 or 2.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, ValueEnum};

use serde::Serialize;
use serde_json::Value;

use super::input::{CatalogArgs, Outcome};
use gazegrammar::grammar;
use gazegrammar::machine::{self, Acceptance, VerifyOptions, codes};

/// Arguments of `gazegrammar check`.
#[derive(Args, Debug)]
#[command(after_help = "Examples:\n  \
    gazegrammar check grammars/assist.grammar\n  \
    gazegrammar check grammars/kitchen.grammar --format json --deny-warnings\n  \
    gazegrammar check my.grammar --objects lab/objects.yaml --actions lab/actions --all-affordances\n  \
    gazegrammar check --explain E042\n\n\
    Exit status: 0 verified, 1 verification errors (or warnings with --deny-warnings), \
    2 syntax, catalogue or I/O errors.")]
pub struct CheckArgs {
    /// The grammar file to check.
    #[arg(required_unless_present = "explain")]
    grammar: Option<PathBuf>,
    #[command(flatten)]
    catalog: CatalogArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Human)]
    format: Format,
    /// Fail (exit 1) on warnings too.
    #[arg(long)]
    deny_warnings: bool,
    /// Also verify intents at uncatalogued objects with every combination of affordance bits.
    #[arg(long)]
    all_affordances: bool,
    /// Print what a diagnostic code means and exit.
    #[arg(long, value_name = "CODE")]
    explain: Option<String>,
}

/// How diagnostics are printed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Format {
    /// Rendered with source snippets on stderr, then a one-line summary.
    Human,
    /// One JSON object on stdout.
    Json,
}

/// The JSON report, fields in this order.
#[derive(Serialize)]
struct Report {
    /// True when the exit status is 0.
    ok: bool,
    /// The grammar file as given.
    grammar: String,
    /// Number of states, once compiled.
    states: Option<usize>,
    /// Number of transitions (`on` declarations), once compiled.
    transitions: Option<usize>,
    /// Every diagnostic, as `grammar::render::json` writes it.
    diagnostics: Vec<Value>,
}

/// Runs `gazegrammar check`.
pub fn run(args: CheckArgs) -> ExitCode {
    if let Some(code) = &args.explain {
        return explain(code);
    }
    let Some(path) = args.grammar.clone() else {
        return ExitCode::from(2);
    };
    let acceptance = Acceptance {
        verify: VerifyOptions {
            all_affordances: args.all_affordances,
        },
        deny_warnings: args.deny_warnings,
    };
    let loaded = args
        .catalog
        .files(&path)
        .and_then(|files| machine::load(&files, &acceptance));
    let outcome = Outcome::of(&loaded.as_ref());
    let status: u8 = match &loaded {
        Ok(_) => 0,
        Err(e) if e.is_input() => 2,
        Err(_) => 1,
    };
    match args.format {
        Format::Human => outcome.print_human(),
        Format::Json => {
            let report = Report {
                ok: status == 0,
                grammar: outcome.grammar.display().to_string(),
                states: outcome.size.map(|s| s.0),
                transitions: outcome.size.map(|s| s.1),
                diagnostics: outcome
                    .diagnostics
                    .iter()
                    .map(grammar::render::json)
                    .collect(),
            };
            match serde_json::to_string(&report) {
                Ok(text) => outln!("{text}"),
                Err(e) => {
                    eoutln!("error: cannot write the JSON report: {e}");
                    return ExitCode::from(2);
                }
            }
        }
    }
    ExitCode::from(status)
}

fn explain(code: &str) -> ExitCode {
    match codes::explain(code) {
        Some(info) => {
            outln!(
                "{} ({}): {}\n{}",
                info.code,
                info.severity.as_str(),
                info.title,
                info.explanation
            );
            ExitCode::SUCCESS
        }
        None => {
            eoutln!(
                "error: `{code}` is not a verification code (E030-E099, W001-W099); see README.md"
            );
            ExitCode::from(2)
        }
    }
}
