//! Loading the whole catalogue: `objects.yaml` and every `actions/NAME.yaml`, reporting the
//! mistakes of all files together.

use std::collections::BTreeMap;
use std::path::Path;

use super::model::{Action, Catalog, Objects};
use super::raw::{RawAction, RawObjects};
use super::{actions, codes, names, objects, yaml};
use crate::grammar::{Diagnostic, NOT_UTF8_HELP, ReadError, SourceFile};

impl Catalog {
    /// Reads `objects` and every `*.yaml` file in `actions_dir` (sorted by name), then builds
    /// the catalogue with [`Catalog::from_sources`]. Unreadable files are diagnostics too.
    pub fn load(objects: &Path, actions_dir: &Path) -> Result<Catalog, Vec<Diagnostic>> {
        let mut diagnostics = Vec::new();
        let objects_file = match SourceFile::read(objects) {
            Ok(file) => Some(file),
            Err(err) => {
                diagnostics.push(unreadable(objects, &err));
                None
            }
        };
        let mut action_files = Vec::new();
        match action_paths(actions_dir) {
            Ok(paths) if paths.is_empty() => diagnostics.push(no_actions(actions_dir)),
            Ok(paths) => {
                for path in paths {
                    match SourceFile::read(&path) {
                        Ok(file) => action_files.push(file),
                        Err(err) => diagnostics.push(unreadable(&path, &err)),
                    }
                }
            }
            Err(err) => diagnostics.push(unreadable(actions_dir, &ReadError::Io(err))),
        }
        match objects_file {
            Some(file) if action_files.is_empty() => {
                if let Err(more) = build_objects(&file) {
                    diagnostics.extend(more);
                }
                Err(diagnostics)
            }
            Some(file) => match Catalog::from_sources(file, action_files) {
                Ok(catalog) if diagnostics.is_empty() => Ok(catalog),
                Ok(_) => Err(diagnostics),
                Err(more) => {
                    diagnostics.extend(more);
                    Err(diagnostics)
                }
            },
            None => {
                // Still check the action files on their own, so that all mistakes show.
                for file in &action_files {
                    if let Err(more) = build_action(file, None) {
                        diagnostics.extend(more);
                    }
                }
                Err(diagnostics)
            }
        }
    }

    /// Builds the catalogue from `objects.yaml` and the action files; each action is named by
    /// its file's stem and the actions are sorted by name. Every mistake of every file is
    /// returned, in file order.
    pub fn from_sources(
        objects: SourceFile,
        actions: Vec<SourceFile>,
    ) -> Result<Catalog, Vec<Diagnostic>> {
        let mut diagnostics = Vec::new();
        let built_objects = match build_objects(&objects) {
            Ok(objects) => Some(objects),
            Err(more) => {
                diagnostics.extend(more);
                None
            }
        };
        let mut actions = actions;
        actions.sort_by(|a, b| a.path().file_stem().cmp(&b.path().file_stem()));
        let bits = built_objects.as_ref().map(|o| o.bits.as_slice());
        let mut built: BTreeMap<String, Action> = BTreeMap::new();
        for file in &actions {
            match build_action(file, bits) {
                Ok(action) => {
                    if let Some(first) = built.get(&action.name) {
                        diagnostics.push(
                            Diagnostic::error(
                                codes::DUPLICATE_NAME,
                                action.span.clone(),
                                format!("action `{}` is declared twice", action.name),
                            )
                            .with_label(first.span.clone(), "first declared here")
                            .with_help("an action is named by its file; keep one of the files"),
                        );
                    } else {
                        built.insert(action.name.clone(), action);
                    }
                }
                Err(more) => diagnostics.extend(more),
            }
        }
        if actions.is_empty() {
            diagnostics.push(no_actions(Path::new("actions")));
        }
        match built_objects {
            Some(objects) if diagnostics.is_empty() => Ok(Catalog {
                objects,
                actions: built,
            }),
            _ => Err(diagnostics),
        }
    }
}

/// The `*.yaml` files directly in `dir`, sorted.
fn action_paths(dir: &Path) -> std::io::Result<Vec<std::path::PathBuf>> {
    let mut paths = Vec::new();
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.is_file() && path.extension().is_some_and(|e| e == "yaml") {
            paths.push(path);
        }
    }
    paths.sort();
    Ok(paths)
}

fn unreadable(path: &Path, error: &ReadError) -> Diagnostic {
    match error {
        ReadError::NotUtf8 { .. } => Diagnostic::error(
            codes::UNREADABLE,
            error
                .span()
                .unwrap_or_else(|| SourceFile::new(path, "").span(0, 0)),
            format!("cannot read this catalogue file: {error}"),
        )
        .with_primary_label("not UTF-8")
        .with_help(NOT_UTF8_HELP),
        ReadError::Io(_) => Diagnostic::error(
            codes::UNREADABLE,
            SourceFile::new(path, "").span(0, 0),
            format!("cannot read this catalogue file or folder: {error}"),
        )
        .with_help("check the path (see `--objects` and `--actions`)"),
    }
}

fn no_actions(dir: &Path) -> Diagnostic {
    let file = SourceFile::new(dir, "");
    Diagnostic::error(
        codes::UNREADABLE,
        file.span(0, 0),
        "no action files: the catalogue needs at least one `NAME.yaml` in this folder",
    )
    .with_help("add the actions the grammars use, e.g. `reach.yaml`")
}

fn build_objects(file: &SourceFile) -> Result<Objects, Vec<Diagnostic>> {
    let raw: RawObjects = yaml::parse(file)?;
    objects::build(file, raw)
}

fn build_action(
    file: &SourceFile,
    bits: Option<&[super::model::Bit]>,
) -> Result<Action, Vec<Diagnostic>> {
    let stem = file
        .path()
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut diagnostics = Vec::new();
    if let Some(problem) = names::name_problem(&stem) {
        diagnostics.push(
            Diagnostic::error(
                codes::INVALID_NAME,
                file.span(0, 0),
                format!("invalid action name (the file name): {problem}"),
            )
            .with_help("rename the file; grammars call the action by its file name"),
        );
    }
    let raw: RawAction = match yaml::parse(file) {
        Ok(raw) => raw,
        Err(more) => {
            diagnostics.extend(more);
            return Err(diagnostics);
        }
    };
    match actions::build(file, &stem, raw, bits) {
        Ok(action) if diagnostics.is_empty() => Ok(action),
        Ok(_) => Err(diagnostics),
        Err(more) => {
            diagnostics.extend(more);
            Err(diagnostics)
        }
    }
}
