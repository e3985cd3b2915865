//! `gazegrammar export`: the machine as a model for another tool, on stdout.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, ValueEnum};

use gazegrammar::machine::export::{PromelaOptions, to_promela};

use super::input::{CatalogArgs, compile};

/// Print the machine as a model for a model checker.
#[derive(Args, Debug)]
#[command(after_help = "\
Examples:
  gazegrammar export grammars/assist.grammar --format promela > assist.pml
  spin -o3 -a assist.pml && cc -O2 -DSAFETY -DBFS -o pan pan.c && ./pan -A

The comment at the top of the model explains the encoding and how to read pan's report.
Exit status: 0 printed, 1 name errors in the grammar, 2 syntax, catalogue or I/O errors.")]
pub struct ExportArgs {
    /// The grammar file.
    grammar: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ExportFormat::Promela)]
    format: ExportFormat,
    /// Also offer intents at uncatalogued objects with every combination of affordance bits.
    #[arg(long)]
    all_affordances: bool,
    #[command(flatten)]
    catalog: CatalogArgs,
}

/// Model formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum ExportFormat {
    /// Promela, for the SPIN model checker.
    Promela,
}

/// Runs `gazegrammar export`.
pub fn run(args: &ExportArgs) -> ExitCode {
    match compile(&args.grammar, &args.catalog) {
        Ok(compiled) => {
            let options = PromelaOptions {
                all_affordances: args.all_affordances,
            };
            match args.format {
                ExportFormat::Promela => {
                    out!(
                        "{}",
                        to_promela(&compiled.machine, &compiled.catalog, &options).text
                    );
                }
            }
            ExitCode::SUCCESS
        }
        Err(status) => ExitCode::from(status),
    }
}
