//! The YAML catalogue through `Catalog::from_sources`.

use gazegrammar::catalog::Catalog;
use gazegrammar::grammar::{Diagnostic, SourceFile, render};

/// The shipped action files (name, contents), sorted.
pub fn shipped_actions() -> Vec<(String, Vec<u8>)> {
    let dir = super::shared::root().join("actions");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("actions/")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    files.sort();
    files
        .iter()
        .map(|p| {
            let name = format!("actions/{}", p.file_name().unwrap().to_string_lossy());
            (name, std::fs::read(p).expect("readable"))
        })
        .collect()
}

fn placed(d: &Diagnostic) {
    let len = d.span.file.text().len();
    assert!(d.span.start <= d.span.end && d.span.end <= len, "{d:?}");
    let number: Option<u32> = d.code.get(1..).and_then(|n| n.parse().ok());
    assert!(
        d.code.starts_with('E') && number.is_some_and(|n| (10..=29).contains(&n)),
        "{d:?}"
    );
    let _ = render::json(d);
}

#[allow(clippy::result_large_err)] // the library's error value, see `grammar`
fn source(path: &str, bytes: Vec<u8>) -> Result<SourceFile, Diagnostic> {
    SourceFile::from_bytes(path, bytes).map_err(|e| Diagnostic::unreadable(path.as_ref(), &e))
}

/// No panic; every diagnostic is a catalogue code with a span in its file, and so is every
/// class's span of a catalogue that loads.
pub fn check(objects: Vec<u8>, actions: Vec<(String, Vec<u8>)>) {
    let objects = match source("objects.yaml", objects) {
        Ok(file) => file,
        Err(d) => {
            render::human(&d);
            return;
        }
    };
    let actions: Vec<SourceFile> = actions
        .into_iter()
        .filter_map(|(name, bytes)| source(&name, bytes).ok())
        .collect();
    match Catalog::from_sources(objects, actions) {
        Ok(catalog) => {
            for class in &catalog.objects.classes {
                assert!(class.span.end <= class.span.file.text().len());
            }
        }
        Err(diagnostics) => {
            diagnostics.iter().for_each(placed);
            render::human_all(&diagnostics);
        }
    }
}
