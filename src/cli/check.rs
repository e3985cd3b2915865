//! `gazegrammar check`: load each grammar and its catalogue through `machine::load` (parse,
//! compile, verify); print the diagnostics (human on stderr, or one JSON object per grammar
//! and line on stdout) and exit with the worst status, 0, 1 or 2; `--watch` checks again on
//! every change; `--explain` says what a code means.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, ValueEnum};

use serde::Serialize;
use serde_json::Value;

use super::input::{CatalogArgs, Outcome};
use super::watch;
use gazegrammar::grammar;
use gazegrammar::machine::{Acceptance, VerifyOptions, codes};

/// Arguments of `gazegrammar check`.
#[derive(Args, Debug)]
#[command(after_help = "Examples:\n  \
    gazegrammar check grammars/assist.grammar\n  \
    gazegrammar check grammars/*.grammar --format json\n  \
    gazegrammar check --watch my.grammar\n  \
    gazegrammar check grammars/kitchen.grammar --format json --deny-warnings\n  \
    gazegrammar check my.grammar --objects lab/objects.yaml --actions lab/actions --all-affordances\n  \
    gazegrammar check --explain E042\n\n\
    Exit status (the worst of the grammars): 0 verified, 1 verification errors (or warnings \
    with --deny-warnings), 2 syntax, catalogue or I/O errors.")]
pub struct CheckArgs {
    /// The grammar files to check, each against the catalogue found beside it (or given).
    #[arg(required_unless_present = "explain", value_name = "GRAMMAR")]
    grammars: Vec<PathBuf>,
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
    #[arg(long, value_name = "CODE", conflicts_with = "watch")]
    explain: Option<String>,
    /// Check again whenever a grammar or its catalogue changes (until interrupted); human
    /// output clears the screen first.
    #[arg(long)]
    watch: bool,
}

/// How diagnostics are printed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Format {
    /// Rendered with source snippets on stderr, then a one-line summary.
    Human,
    /// One JSON object per grammar, each on one line, on stdout.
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
    if args.watch {
        watch::forever(
            || {
                check_all(&args);
            },
            || watched(&args),
            || {
                if args.format == Format::Human {
                    eout!("{CLEAR_SCREEN}");
                }
            },
        );
    }
    ExitCode::from(check_all(&args))
}

/// Clears the terminal and its scroll-back and puts the cursor at the top left (ANSI).
const CLEAR_SCREEN: &str = "\x1b[2J\x1b[3J\x1b[H";

/// Checks every grammar in turn; the worst exit status.
fn check_all(args: &CheckArgs) -> u8 {
    args.grammars
        .iter()
        .map(|path| check_one(args, path))
        .max()
        .unwrap_or(0)
}

/// The files `--watch` looks at: each grammar, its `objects.yaml` and its actions folder.
fn watched(args: &CheckArgs) -> Vec<PathBuf> {
    let mut paths = Vec::new();
    for grammar in &args.grammars {
        paths.push(grammar.clone());
        if let Some(files) = args.catalog.files(grammar) {
            paths.push(files.objects);
            paths.push(files.actions);
        }
    }
    paths.sort();
    paths.dedup();
    paths
}

/// Checks one grammar and prints what was found; its exit status.
fn check_one(args: &CheckArgs, path: &Path) -> u8 {
    let acceptance = Acceptance {
        verify: VerifyOptions {
            all_affordances: args.all_affordances,
        },
        deny_warnings: args.deny_warnings,
    };
    let loaded = args
        .catalog
        .compile(path)
        .and_then(|compiled| compiled.certify(&acceptance));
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
                    return 2;
                }
            }
        }
    }
    status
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
                "error: `{code}` is not a diagnostic code (E001-E099, W001-W099); see README.md"
            );
            ExitCode::from(2)
        }
    }
}
