//! `gazegrammar fmt`: print the canonical form of a grammar, check files are in it, or
//! rewrite them in place.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Args;
use gazegrammar::grammar::{self, Diagnostic, SourceFile, render};

/// Print the canonical form of a grammar file, check that files are already in it, or
/// rewrite them in place.
#[derive(Args, Debug)]
#[command(after_help = "\
Examples:
  gazegrammar fmt grammars/assist.grammar           print the canonical form
  gazegrammar fmt --check grammars/*.grammar        exit 1 if any file would change
  gazegrammar fmt -w grammars/*.grammar             rewrite the files that would change

Exit status: 0 done (or every file canonical), 1 some file would change (--check),
2 a syntax or I/O error (reported on stderr; with -w that file is left as it was).")]
pub struct FmtArgs {
    /// Grammar files; give one to print it, or several with --check or -w.
    #[arg(required = true, value_name = "FILE")]
    files: Vec<PathBuf>,
    /// Print nothing for canonical files; name each file that would change on stderr and
    /// exit 1.
    #[arg(long, conflicts_with = "write")]
    check: bool,
    /// Rewrite each file that is not canonical in place (named on stderr); a file that does
    /// not parse is left untouched, with its error.
    #[arg(short = 'w', long)]
    write: bool,
}

/// Runs `gazegrammar fmt`.
pub fn run(args: &FmtArgs) -> ExitCode {
    if !args.check && !args.write && args.files.len() > 1 {
        eoutln!("error: `gazegrammar fmt` prints one file; use --check or -w for several");
        return ExitCode::from(2);
    }
    let mut worst = 0;
    for path in &args.files {
        let code = match canonical(path) {
            Err(diagnostic) => {
                eout!("{}", render::human(&diagnostic));
                2
            }
            Ok((file, formatted)) if args.write => {
                if formatted == file.text() {
                    0
                } else if let Err(e) = rewrite(path, &formatted) {
                    eoutln!(
                        "error[{}]: cannot rewrite {}: {e}",
                        grammar::READ_ERROR,
                        path.display()
                    );
                    2
                } else {
                    eoutln!("{}: reformatted", path.display());
                    0
                }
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

/// Replaces `path`'s contents with `text` at once: written beside it, then renamed over it
/// (with the file's permissions; a symbolic link's target is rewritten, the link kept), so an
/// interrupted write never leaves half a grammar.
fn rewrite(path: &Path, text: &str) -> std::io::Result<()> {
    let target = std::fs::canonicalize(path)?;
    let dir = target.parent().unwrap_or(Path::new("/"));
    let permissions = std::fs::metadata(&target)?.permissions();
    let mut temporary = tempfile::NamedTempFile::new_in(dir)?;
    temporary.write_all(text.as_bytes())?;
    temporary.as_file().set_permissions(permissions)?;
    temporary.persist(&target).map_err(|e| e.error)?;
    Ok(())
}
