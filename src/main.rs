//! `gazegrammar`: the command-line tool. Thin: parse arguments, call the library, print.

mod cli;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    cli::run(args)
}
