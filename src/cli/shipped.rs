//! The shipped grammar and catalogue (objects, actions, places), built into the program: what `demo` and `eval` run
//! when no file is given, and the catalogue `check`, `graph` and `export` use when none is
//! found beside the grammar, so that they work from any folder (as after `cargo install`).
//! A file given on the command line wins: the grammar on its own, the catalogue as a whole
//! (`--objects` alone takes the `actions/` beside it, as `check` does; `--actions` alone
//! takes `objects.yaml` in the current folder).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Args;
use gazegrammar::catalog::Catalog;
use gazegrammar::grammar::{Diagnostic, SourceFile};
use gazegrammar::machine::load::{LoadError, compile_with, read};
use gazegrammar::machine::{Acceptance, Verified};
use gazegrammar::record::Provenance;
use gazegrammar::record::attachment;

/// A shipped file: its path in the repository and its text.
type Shipped = (&'static str, &'static str);

/// `grammars/assist.grammar`, the paper's grammar.
const GRAMMAR: Shipped = (
    "grammars/assist.grammar",
    include_str!("../../grammars/assist.grammar"),
);

/// `objects.yaml`.
const OBJECTS: Shipped = ("objects.yaml", include_str!("../../objects.yaml"));

/// `places.yaml`, the named targets beside `objects.yaml`.
const PLACES: Shipped = ("places.yaml", include_str!("../../places.yaml"));

/// Every `actions/*.yaml`, by name (`tests/cli_shipped.rs` keeps the list equal to the folder).
pub const ACTIONS: [Shipped; 7] = [
    ("actions/drop.yaml", include_str!("../../actions/drop.yaml")),
    (
        "actions/grasp.yaml",
        include_str!("../../actions/grasp.yaml"),
    ),
    (
        "actions/hand_over.yaml",
        include_str!("../../actions/hand_over.yaml"),
    ),
    (
        "actions/place.yaml",
        include_str!("../../actions/place.yaml"),
    ),
    ("actions/pour.yaml", include_str!("../../actions/pour.yaml")),
    (
        "actions/reach.yaml",
        include_str!("../../actions/reach.yaml"),
    ),
    (
        "actions/release.yaml",
        include_str!("../../actions/release.yaml"),
    ),
];

/// The shipped catalogue, built from the files built in.
pub fn catalog() -> Result<Catalog, Vec<Diagnostic>> {
    let actions = ACTIONS.iter().map(|(n, t)| SourceFile::new(*n, *t));
    Catalog::from_sources(SourceFile::new(OBJECTS.0, OBJECTS.1), actions.collect())?
        .with_places(&SourceFile::new(PLACES.0, PLACES.1))
}

/// The grammar and catalogue a session runs: files given, or the shipped ones.
#[derive(Args, Clone, Debug)]
pub struct Sources {
    /// The grammar to run (default: the shipped `grammars/assist.grammar`, built in).
    #[arg(long, global = true, value_name = "FILE")]
    grammar: Option<PathBuf>,
    /// `objects.yaml` (default: the shipped catalogue, built in; `objects.yaml` here when
    /// only `--actions` is given).
    #[arg(long, global = true, value_name = "FILE")]
    objects: Option<PathBuf>,
    /// The actions directory (default: the shipped actions, built in; the `actions/` beside
    /// `--objects` when only that is given).
    #[arg(long, global = true, value_name = "DIR")]
    actions: Option<PathBuf>,
}

impl Sources {
    /// The catalogue's files, when the command line names either.
    fn catalog_files(&self) -> Option<(PathBuf, PathBuf)> {
        if self.objects.is_none() && self.actions.is_none() {
            return None;
        }
        let objects = self
            .objects
            .clone()
            .unwrap_or_else(|| "objects.yaml".into());
        let actions = self.actions.clone().unwrap_or_else(|| {
            let beside = objects.parent().unwrap_or(Path::new(""));
            beside.join("actions")
        });
        Some((objects, actions))
    }

    /// Loads and verifies the grammar against the catalogue, as `check` does; a refused
    /// grammar is reported as `check` reports it.
    pub fn load_verified(&self) -> Result<Verified, ExitCode> {
        self.load().map_err(|e| super::input::refused(&e))
    }

    fn load(&self) -> Result<Verified, LoadError> {
        let grammar = match &self.grammar {
            Some(path) => read(path)?,
            None => SourceFile::new(GRAMMAR.0, GRAMMAR.1),
        };
        let catalog = || match self.catalog_files() {
            Some((objects, actions)) => Catalog::load(&objects, &actions),
            None => catalog(),
        };
        compile_with(&grammar, catalog)?.certify(&Acceptance::default())
    }

    /// The files a recording stores (attachments), read again or built in, with `metadata`.
    pub fn provenance(
        &self,
        metadata: std::collections::BTreeMap<String, String>,
    ) -> std::io::Result<Provenance> {
        let mut provenance = Provenance {
            files: Vec::new(),
            metadata,
        };
        match &self.grammar {
            Some(path) => provenance.push_file(attachment::GRAMMAR, path)?,
            None => provenance.push_text(attachment::GRAMMAR, GRAMMAR.0, GRAMMAR.1),
        }
        match self.catalog_files() {
            Some((objects, actions)) => provenance.push_catalog(&objects, &actions)?,
            None => {
                provenance.push_text(attachment::OBJECTS, OBJECTS.0, OBJECTS.1);
                for (name, text) in ACTIONS {
                    provenance.push_text(attachment::ACTIONS, name, text);
                }
                provenance.push_text(attachment::PLACES, PLACES.0, PLACES.1);
            }
        }
        Ok(provenance)
    }
}
