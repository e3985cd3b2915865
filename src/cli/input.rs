//! What `graph` and `export` read: a grammar, compiled against the catalogue found as
//! `check` finds it.

use std::path::{Path, PathBuf};

use clap::Args;

use gazegrammar::catalog::Catalog;
use gazegrammar::grammar::{self, Diagnostic, SourceFile, render};
use gazegrammar::machine::{self, Machine};

use super::check::find_objects;

/// Where the catalogue is.
#[derive(Args, Debug)]
pub struct CatalogArgs {
    /// `objects.yaml` (default: found from the grammar's directory's parent, then the current
    /// directory and its ancestors).
    #[arg(long, value_name = "FILE")]
    objects: Option<PathBuf>,
    /// The actions directory (default: `actions/` beside `objects.yaml`).
    #[arg(long, value_name = "DIR")]
    actions: Option<PathBuf>,
}

/// A compiled grammar and its catalogue.
pub struct Compiled {
    /// The machine.
    pub machine: Machine,
    /// The catalogue it was compiled against.
    pub catalog: Catalog,
}

/// Reads, parses and compiles `grammar`. On failure prints the diagnostics on stderr and
/// returns the exit status: 2 for syntax, catalogue or I/O errors, 1 for name errors.
pub fn compile(grammar: &Path, catalog: &CatalogArgs) -> Result<Compiled, u8> {
    let file = SourceFile::load(grammar).map_err(|d| report(&[d], 2))?;
    let parsed = grammar::parse(&file).map_err(|d| report(&[d], 2))?;
    let objects = match &catalog.objects {
        Some(objects) => objects.clone(),
        None => find_objects(grammar).ok_or_else(|| {
            eprintln!(
                "error: cannot find `objects.yaml` beside the grammar's directory or in the \
                 current directory or above; pass `--objects FILE` (and `--actions DIR`)"
            );
            2u8
        })?,
    };
    let actions = catalog.actions.clone().unwrap_or_else(|| {
        objects
            .parent()
            .map_or_else(|| PathBuf::from("actions"), |dir| dir.join("actions"))
    });
    let catalog = Catalog::load(&objects, &actions).map_err(|ds| report(&ds, 2))?;
    let machine = machine::compile(&parsed, &catalog).map_err(|ds| report(&ds, 1))?;
    Ok(Compiled { machine, catalog })
}

fn report(diagnostics: &[Diagnostic], status: u8) -> u8 {
    for d in diagnostics {
        eprint!("{}", render::human(d));
    }
    status
}
