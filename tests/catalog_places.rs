//! `places.yaml` beside `objects.yaml`: read with the catalogue, its mistakes placed by file,
//! line and column; no file, no places.

use std::path::{Path, PathBuf};

use gazegrammar::catalog::{Catalog, PlaceFrame};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A catalogue folder with the repository's `objects.yaml` and, if given, a `places.yaml`.
fn folder(name: &str, places: Option<&str>) -> PathBuf {
    let dir = root().join("target/catalog-places").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("target is writable");
    std::fs::copy(root().join("objects.yaml"), dir.join("objects.yaml")).expect("copy");
    if let Some(text) = places {
        std::fs::write(dir.join("places.yaml"), text).expect("write");
    }
    dir
}

fn load(dir: &Path) -> Result<Catalog, Vec<gazegrammar::grammar::Diagnostic>> {
    Catalog::load(&dir.join("objects.yaml"), &root().join("actions"))
}

#[test]
fn the_repositorys_places_load() {
    let catalog = Catalog::load(&root().join("objects.yaml"), &root().join("actions")).unwrap();
    let mouth = catalog.place("mouth").expect("mouth");
    assert_eq!(mouth.frame, PlaceFrame::Head);
    let approach = mouth.approach.expect("an approach");
    let norm = approach.direction.iter().map(|c| c * c).sum::<f64>().sqrt();
    assert!(
        (norm - 1.0).abs() < 1e-12,
        "the direction is made unit length"
    );
    assert_eq!(catalog.place("mat").expect("mat").frame, PlaceFrame::Base);
}

#[test]
fn without_a_places_file_there_are_no_places() {
    let dir = folder("none", None);
    assert!(load(&dir).unwrap().places.is_empty());
}

#[test]
fn mistakes_are_placed_in_the_places_file() {
    let text = "places:\n  mat:\n    frame: table\n    position_m: [0, 0, 0]\n  \
                mouth:\n    frame: head\n    position_m: [0, 0, 0]\n    \
                approach: { direction: [0, 0, 0], distance_m: -1 }\n  \
                gaze:\n    frame: base\n    position_m: [0, 0, 0]\n";
    // One mistake at a time: serde stops at the first schema error.
    let dir = folder("frame", Some(text));
    let errors = load(&dir).unwrap_err();
    let (code, line) = first(&errors);
    assert_eq!((code, line), ("E014", 3), "{errors:#?}");

    let fixed = text.replace("frame: table", "frame: base");
    let dir = folder("values", Some(&fixed));
    let errors = load(&dir).unwrap_err();
    let found: Vec<(&str, usize)> = errors
        .iter()
        .map(|d| (d.code, d.span.file.line_col(d.span.start).0))
        .collect();
    assert_eq!(
        found,
        [("E027", 8), ("E027", 8), ("E026", 9)],
        "{errors:#?}"
    );
    for d in &errors {
        assert!(d.span.file.path().ends_with("places.yaml"));
    }

    let dir = folder(
        "unknown-field",
        Some("places:\n  mat:\n    frame: base\n    position: [0, 0, 0]\n"),
    );
    let errors = load(&dir).unwrap_err();
    assert_eq!(first(&errors), ("E011", 4), "{errors:#?}");
}

fn first(errors: &[gazegrammar::grammar::Diagnostic]) -> (&'static str, usize) {
    let d = &errors[0];
    (d.code, d.span.file.line_col(d.span.start).0)
}
