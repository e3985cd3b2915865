//! What the commands read: a grammar and its catalogue (found as `check` finds it, or named by
//! flags), loaded through `gazegrammar::machine::load`; and what loading found, printed as
//! `check` prints it, for every command that refuses a grammar.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Args;

use gazegrammar::grammar::{Diagnostic, SourceFile, render};
use gazegrammar::machine::load::{Compiled, compile_files};
use gazegrammar::machine::{Acceptance, GrammarFiles, LoadError, Verified, load};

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

impl CatalogArgs {
    /// `grammar` with the catalogue named by the flags, or found from the repository layout
    /// beside it (see [`find_objects`]).
    pub fn files(&self, grammar: &Path) -> Result<GrammarFiles, LoadError> {
        let objects = match &self.objects {
            Some(objects) => objects.clone(),
            None => find_objects(grammar).ok_or_else(|| {
                let empty = SourceFile::new("objects.yaml", "");
                let missing = Diagnostic::error(
                    "E029",
                    empty.span(0, 0),
                    "cannot find `objects.yaml` beside the grammar's directory or in the \
                     current directory or above",
                )
                .with_help("pass `--objects FILE` (and `--actions DIR`)");
                LoadError::catalog(grammar, vec![missing])
            })?,
        };
        let actions = match &self.actions {
            Some(actions) => actions.clone(),
            None => objects
                .parent()
                .map_or_else(|| PathBuf::from("actions"), |dir| dir.join("actions")),
        };
        Ok(GrammarFiles {
            grammar: grammar.to_path_buf(),
            objects,
            actions,
        })
    }
}

/// `objects.yaml` in the grammar's directory's parent, else in the current directory or the
/// nearest ancestor that has one.
fn find_objects(grammar: &Path) -> Option<PathBuf> {
    let beside = grammar
        .parent()
        .and_then(Path::parent)
        .map(|dir| dir.join("objects.yaml"));
    if let Some(beside) = beside.filter(|p| p.is_file()) {
        return Some(beside);
    }
    let cwd = std::env::current_dir().ok()?;
    cwd.ancestors()
        .map(|dir| dir.join("objects.yaml"))
        .find(|p| p.is_file())
}

/// Reads and compiles `grammar` without verifying it (to draw or export it). On failure
/// prints the diagnostics on stderr and returns the exit status: 2 for syntax, catalogue or
/// I/O errors, 1 for name errors.
pub fn compile(grammar: &Path, catalog: &CatalogArgs) -> Result<Compiled, u8> {
    catalog
        .files(grammar)
        .and_then(|files| compile_files(&files))
        .map_err(|e| {
            eout!("{}", render::human_all(e.diagnostics()));
            status(&e)
        })
}

/// Loads and verifies `grammar` against `objects` and `actions`, as everything that runs a
/// grammar must; a refused grammar is reported as `check` reports it ([`refused`]).
pub fn load_verified(grammar: &Path, objects: &Path, actions: &Path) -> Result<Verified, ExitCode> {
    let files = GrammarFiles {
        grammar: grammar.to_path_buf(),
        objects: objects.to_path_buf(),
        actions: actions.to_path_buf(),
    };
    load(&files, &Acceptance::default()).map_err(|e| refused(&e))
}

/// Prints a grammar that cannot run as `check` prints it (every diagnostic, then the summary,
/// on stderr) and returns `check`'s exit status: 1 refused, 2 unreadable.
pub fn refused(error: &LoadError) -> ExitCode {
    Outcome::of(&Err(error)).print_human();
    ExitCode::from(status(error))
}

/// `check`'s exit status for a grammar that cannot run.
fn status(error: &LoadError) -> u8 {
    if error.is_input() { 2 } else { 1 }
}

/// What loading a grammar found, before printing.
pub struct Outcome {
    /// The grammar file as given.
    pub grammar: PathBuf,
    /// The grammar's name once parsed.
    pub name: Option<String>,
    /// State and transition counts once compiled.
    pub size: Option<(usize, usize)>,
    /// Properties declared and violated, once verified.
    pub properties: Option<(usize, usize)>,
    /// Every diagnostic, errors and warnings.
    pub diagnostics: Vec<Diagnostic>,
    /// True when the grammar or catalogue could not be read or parsed.
    pub input_failed: bool,
}

impl Outcome {
    /// What `loaded` says.
    pub fn of(loaded: &Result<&Verified, &LoadError>) -> Outcome {
        match loaded {
            Ok(verified) => {
                let machine = verified.machine();
                let verification = verified.verification();
                Outcome {
                    grammar: machine.source.path().to_path_buf(),
                    name: Some(machine.name.clone()),
                    size: Some((machine.states.len(), machine.transitions.len())),
                    properties: Some(property_counts(verification)),
                    diagnostics: verification.diagnostics.clone(),
                    input_failed: false,
                }
            }
            Err(e) => Outcome {
                grammar: e.grammar().to_path_buf(),
                name: e.name().map(str::to_string),
                size: e.machine().map(|m| (m.states.len(), m.transitions.len())),
                properties: e.verification().map(property_counts),
                diagnostics: e.diagnostics().to_vec(),
                input_failed: e.is_input(),
            },
        }
    }

    /// The number of errors.
    pub fn errors(&self) -> usize {
        self.diagnostics.iter().filter(|d| d.is_error()).count()
    }

    /// The number of warnings.
    pub fn warnings(&self) -> usize {
        self.diagnostics.len() - self.errors()
    }

    /// Every diagnostic rendered, then [`Outcome::summary`], on stderr.
    pub fn print_human(&self) {
        let mut renderer = render::Renderer::new();
        for d in &self.diagnostics {
            eoutln!("{}", renderer.render(d));
        }
        eoutln!("{}", self.summary());
    }

    /// `assist: 4 states, 9 transitions, 3 properties verified`, or what failed.
    pub fn summary(&self) -> String {
        let (errors, warnings) = (self.errors(), self.warnings());
        let name = self
            .name
            .clone()
            .unwrap_or_else(|| self.grammar.display().to_string());
        let mut parts = Vec::new();
        if let Some((states, transitions)) = self.size {
            parts.push(count(states, "state"));
            parts.push(count(transitions, "transition"));
        }
        match self.properties {
            Some((declared, 0)) if errors == 0 && declared > 0 => {
                parts.push(format!("{} verified", count(declared, "property")));
            }
            Some((declared, violated)) if violated > 0 => {
                parts.push(format!(
                    "{violated} of {} violated",
                    count(declared, "property")
                ));
            }
            _ => {}
        }
        if errors > 0 {
            parts.push(count(errors, "error"));
        }
        if warnings > 0 {
            parts.push(count(warnings, "warning"));
        }
        if self.input_failed {
            parts.push("not checked".to_string());
        }
        format!("{name}: {}", parts.join(", "))
    }
}

/// Properties declared and violated.
fn property_counts(verification: &gazegrammar::machine::Verification) -> (usize, usize) {
    let violated = verification.properties.iter().filter(|p| !p.holds).count();
    (verification.properties.len(), violated)
}

fn count(n: usize, what: &str) -> String {
    match (n, what) {
        (1, _) => format!("1 {what}"),
        (_, "property") => format!("{n} properties"),
        _ => format!("{n} {what}s"),
    }
}
