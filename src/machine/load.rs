//! The one way in: a grammar and its catalogue read, parsed, compiled and verified, as
//! `gazegrammar check` does, giving a [`Verified`] machine or every diagnostic. The
//! command-line tool, the ROS 2 node, the simulator, replay and embedders all load through
//! here.

use std::path::{Path, PathBuf};

use serde::Deserialize;
use thiserror::Error;

use crate::catalog::Catalog;
use crate::grammar::{Diagnostic, SourceFile, parse, render};
use crate::machine::compile::compile;
use crate::machine::model::Machine;
use crate::machine::verify::{Acceptance, Refused, Verification, Verified, certify};

/// The grammar and catalogue files.
#[derive(Clone, Debug, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GrammarFiles {
    /// The grammar.
    pub grammar: PathBuf,
    /// `objects.yaml`.
    pub objects: PathBuf,
    /// The actions directory.
    pub actions: PathBuf,
}

/// A grammar compiled against its catalogue, not verified: enough to draw or export it,
/// not to run it (see [`Compiled::certify`]).
#[derive(Clone, Debug)]
pub struct Compiled {
    /// The machine.
    pub machine: Machine,
    /// The catalogue it was compiled against.
    pub catalog: Catalog,
}

/// Why a grammar cannot run. Every diagnostic carries its source file, so it renders
/// (`grammar::render`) without the files at hand; [`LoadError::is_input`] tells what could
/// not be read from what was read and refused.
#[derive(Debug, Error)]
pub enum LoadError {
    /// A file cannot be read, the grammar does not parse, or the catalogue is invalid.
    #[error("{}", rendered(diagnostics))]
    Input {
        /// The grammar file, as given.
        grammar: PathBuf,
        /// The grammar's name, once it parsed.
        name: Option<String>,
        /// Every mistake found.
        diagnostics: Vec<Diagnostic>,
    },
    /// The grammar names what it or the catalogue does not declare (or calls an action
    /// with wrong arguments).
    #[error("{}", rendered(diagnostics))]
    Compile {
        /// The grammar file, as given.
        grammar: PathBuf,
        /// The grammar's name.
        name: String,
        /// Every mistake found.
        diagnostics: Vec<Diagnostic>,
    },
    /// The machine fails verification (or has warnings the caller denies).
    #[error("{}", rendered(&.0.verification.diagnostics))]
    Refused(Box<Refused>),
}

impl LoadError {
    /// The diagnostics of a catalogue that does not load, for the grammar `grammar`.
    pub fn catalog(grammar: &Path, diagnostics: Vec<Diagnostic>) -> LoadError {
        LoadError::Input {
            grammar: grammar.to_path_buf(),
            name: None,
            diagnostics,
        }
    }

    /// True when something could not be read, parsed or built (`check` exits 2), false when
    /// the grammar was read and refused (`check` exits 1).
    pub fn is_input(&self) -> bool {
        matches!(self, LoadError::Input { .. })
    }

    /// Every diagnostic, errors and warnings, in order.
    pub fn diagnostics(&self) -> &[Diagnostic] {
        match self {
            LoadError::Input { diagnostics, .. } | LoadError::Compile { diagnostics, .. } => {
                diagnostics
            }
            LoadError::Refused(refused) => &refused.verification.diagnostics,
        }
    }

    /// The grammar file, as given.
    pub fn grammar(&self) -> &Path {
        match self {
            LoadError::Input { grammar, .. } | LoadError::Compile { grammar, .. } => grammar,
            LoadError::Refused(refused) => refused.machine.source.path(),
        }
    }

    /// The grammar's name, once it parsed.
    pub fn name(&self) -> Option<&str> {
        match self {
            LoadError::Input { name, .. } => name.as_deref(),
            LoadError::Compile { name, .. } => Some(name),
            LoadError::Refused(refused) => Some(&refused.machine.name),
        }
    }

    /// The machine, once compiled.
    pub fn machine(&self) -> Option<&Machine> {
        match self {
            LoadError::Refused(refused) => Some(&refused.machine),
            _ => None,
        }
    }

    /// What the verifier found, once it ran.
    pub fn verification(&self) -> Option<&Verification> {
        match self {
            LoadError::Refused(refused) => Some(&refused.verification),
            _ => None,
        }
    }
}

/// The diagnostics as `gazegrammar check` prints them, each followed by a blank line.
fn rendered(diagnostics: &[Diagnostic]) -> String {
    diagnostics
        .iter()
        .map(|d| render::human(d) + "\n")
        .collect()
}

/// Reads the grammar and catalogue of `files`, compiles and verifies the grammar: the
/// machine to run, or every diagnostic.
pub fn load(files: &GrammarFiles, acceptance: &Acceptance) -> Result<Verified, LoadError> {
    compile_files(files)?.certify(acceptance)
}

/// Reads the grammar and catalogue of `files` and compiles the grammar, without verifying.
pub fn compile_files(files: &GrammarFiles) -> Result<Compiled, LoadError> {
    compile_with(&read(&files.grammar)?, || {
        Catalog::load(&files.objects, &files.actions)
    })
}

/// Parses `grammar`, then compiles it against the catalogue `catalog` makes (a catalogue that
/// does not load is refused under the grammar's name, as [`compile_files`] refuses it).
pub fn compile_with(
    grammar: &SourceFile,
    catalog: impl FnOnce() -> Result<Catalog, Vec<Diagnostic>>,
) -> Result<Compiled, LoadError> {
    let ast = parse(grammar).map_err(|d| unparsed(grammar, d))?;
    let catalog = catalog().map_err(|diagnostics| LoadError::Input {
        grammar: grammar.path().to_path_buf(),
        name: Some(ast.name.name.clone()),
        diagnostics,
    })?;
    compiled(grammar, &ast, catalog)
}

/// Reads a grammar file; an unreadable one is refused as [`load`] refuses it.
pub fn read(grammar: &Path) -> Result<SourceFile, LoadError> {
    SourceFile::load(grammar).map_err(|d| LoadError::Input {
        grammar: grammar.to_path_buf(),
        name: None,
        diagnostics: vec![d],
    })
}

/// Parses `grammar` (already read, e.g. from a recording) and compiles it against `catalog`.
pub fn compile_source(grammar: &SourceFile, catalog: Catalog) -> Result<Compiled, LoadError> {
    let ast = parse(grammar).map_err(|d| unparsed(grammar, d))?;
    compiled(grammar, &ast, catalog)
}

fn unparsed(grammar: &SourceFile, syntax_error: Diagnostic) -> LoadError {
    LoadError::Input {
        grammar: grammar.path().to_path_buf(),
        name: None,
        diagnostics: vec![syntax_error],
    }
}

fn compiled(
    source: &SourceFile,
    ast: &crate::grammar::ast::Grammar,
    catalog: Catalog,
) -> Result<Compiled, LoadError> {
    let machine = compile(ast, &catalog).map_err(|diagnostics| LoadError::Compile {
        grammar: source.path().to_path_buf(),
        name: ast.name.name.clone(),
        diagnostics,
    })?;
    Ok(Compiled { machine, catalog })
}

impl Compiled {
    /// Verifies the machine: [`Verified`] when [`certify`] accepts it.
    pub fn certify(self, acceptance: &Acceptance) -> Result<Verified, LoadError> {
        certify(self.machine, self.catalog, acceptance).map_err(LoadError::Refused)
    }
}
