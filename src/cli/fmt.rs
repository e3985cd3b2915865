//! `gazegrammar fmt`: print the canonical form of a grammar, or check files are in it.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Args;
use gazegrammar::grammar::{self, Diagnostic, SourceFile, render};

/// Print the canonical form of a grammar file, or check that files are already in it.
#[derive(Args, Debug)]
#[command(after_help = "\
Examples:
  gazegrammar fmt grammars/assist.grammar           print the canonical form
  gazegrammar fmt --check grammars/*.grammar        exit 1 if any file would change

Exit status: 0 done (or every file canonical), 1 some file would change (--check),
2 a syntax or I/O error (reported on stderr).")]
pub struct FmtArgs {
    /// Grammar files; give one to print it, or several with --check.
    #[arg(required = true, value_name = "FILE")]
    files: Vec<PathBuf>,
    /// Print nothing for canonical files; name each file that would change on stderr and
    /// exit 1.
    #[arg(long)]
    check: bool,
}

/// Runs `gazegrammar fmt`.
pub fn run(args: &FmtArgs) -> ExitCode {
    if !args.check && args.files.len() > 1 {
        eoutln!("error: `gazegrammar fmt` prints one file; use --check for several");
        return ExitCode::from(2);
    }
    let mut worst = 0;
    for path in &args.files {
        let code = match canonical(path) {
            Err(diagnostic) => {
                eout!("{}", render::human(&diagnostic));
                2
            }
            Ok((_, formatted)) if !args.check => {
                out!("{formatted}");
                0
            }
            Ok((file, formatted)) if formatted != file.text() => {
                eoutln!("{}: would be reformatted", path.display());
                1
            }
            Ok(_) => 0,
        };
        worst = worst.max(code);
    }
    ExitCode::from(worst)
}

/// The file and its canonical text.
#[allow(clippy::result_large_err)] // the library's error value, see `grammar`
fn canonical(path: &Path) -> Result<(SourceFile, String), Diagnostic> {
    let file = SourceFile::load(path)?;
    let tree = grammar::parse(&file)?;
    Ok((file, grammar::format(&tree)))
}
