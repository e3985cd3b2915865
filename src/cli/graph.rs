//! `gazegrammar graph`: the machine as a Graphviz or Mermaid diagram on stdout.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, ValueEnum};

use gazegrammar::machine::export::{to_dot, to_mermaid};

use super::input::{CatalogArgs, compile};

/// Print the machine as a diagram: states with the paper's codes, edges `event [kind] /
/// actions`.
#[derive(Args, Debug)]
#[command(after_help = "\
Examples:
  gazegrammar graph grammars/assist.grammar | dot -Tsvg > assist.svg
  gazegrammar graph grammars/assist.grammar --format mermaid >> docs/assist.md

Exit status: 0 printed, 1 name errors in the grammar, 2 syntax, catalogue or I/O errors.")]
pub struct GraphArgs {
    /// The grammar file.
    grammar: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value_t = GraphFormat::Dot)]
    format: GraphFormat,
    #[command(flatten)]
    catalog: CatalogArgs,
}

/// Diagram formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum GraphFormat {
    /// Graphviz DOT (`dot -Tsvg`).
    Dot,
    /// Mermaid `stateDiagram-v2`, for Markdown pages.
    Mermaid,
}

/// Runs `gazegrammar graph`.
pub fn run(args: &GraphArgs) -> ExitCode {
    match compile(&args.grammar, &args.catalog) {
        Ok(compiled) => {
            let text = match args.format {
                GraphFormat::Dot => to_dot(&compiled.machine),
                GraphFormat::Mermaid => to_mermaid(&compiled.machine),
            };
            out!("{text}");
            ExitCode::SUCCESS
        }
        Err(status) => ExitCode::from(status),
    }
}
