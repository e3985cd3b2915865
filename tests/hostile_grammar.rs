//! Issue 17's hostile grammars: `fmt` on oversized names and lines and on many comments,
//! E042 on duplicated transitions, rendering of many diagnostics on one long line, invalid
//! UTF-8. Each test fails on the code before the fix (the figures are in the test's doc).

mod common;

use common::hostile;
use gazegrammar::grammar::{self, SourceFile};

fn parse(text: &str) -> grammar::ast::Grammar {
    grammar::parse(&SourceFile::new("hostile.grammar", text)).expect("it parses")
}

/// Formats `text`, checks idempotence and that the meaning is kept.
fn formats(text: &str) -> String {
    let tree = parse(text);
    let once = grammar::format(&tree);
    let again = grammar::format(&parse(&once));
    assert_eq!(once, again, "formatting is idempotent");
    assert!(tree.same_as(&parse(&once)), "formatting keeps the meaning");
    once
}

/// Before: `fmt` panicked ("Formatting argument out of range") on a name of 65 536
/// characters or more, with or without a trailing comment on its line.
#[test]
fn fmt_takes_names_and_lines_past_65535_characters() {
    for len in [65_535, 65_536, 200_000] {
        let out = formats(&hostile::long_kind_name(len));
        let long = out
            .lines()
            .find(|l| l.starts_with("kind k"))
            .expect("the kind");
        assert!(
            long.contains(" = G P ") && long.ends_with("# long"),
            "{}",
            &long[long.len() - 20..]
        );
        let transition = out
            .lines()
            .find(|l| l.starts_with("on intent at k"))
            .unwrap();
        assert!(transition.ends_with("# long"));
    }
}

/// Before: 80 000 comment lines took 48 s (before the header) and 14 s (after the code) in
/// a release build: each comment scanned back over the ones before it. Now linear.
#[test]
fn fmt_is_linear_in_comment_lines() {
    for before in [true, false] {
        let out = formats(&hostile::many_comments(80_000, before));
        assert_eq!(out.lines().filter(|l| *l == "# a comment").count(), 80_000);
    }
}

fn catalog() -> gazegrammar::catalog::Catalog {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    gazegrammar::catalog::Catalog::load(&root.join("objects.yaml"), &root.join("actions"))
        .expect("the shipped catalogue loads")
}

fn verify(text: &str) -> Vec<grammar::Diagnostic> {
    let catalog = catalog();
    let machine = gazegrammar::machine::compile(&parse(text), &catalog).expect("it compiles");
    gazegrammar::machine::verify(&machine, &catalog, &Default::default()).diagnostics
}

/// Before: N copies of one transition gave N²/2 E042 diagnostics (1 000 copies: 500 500
/// diagnostics, 261 MB of stderr, 363 MB of memory, 13.5 s; 4 000: 5.7 GB). Now the copies
/// are one conflict group, reported once with every member.
#[test]
fn duplicate_transitions_are_one_conflict_group() {
    let n = 1_000;
    let diagnostics = verify(&hostile::duplicate_transitions(n));
    let e042: Vec<_> = diagnostics.iter().filter(|d| d.code == "E042").collect();
    assert_eq!(e042.len(), 1, "{e042:#?}");
    let group = e042[0];
    // The original transition and its n copies: the primary is the second, the rest labels.
    assert_eq!(group.labels.len(), n);
    assert!(
        group
            .message
            .contains(&format!("fires {} transitions", n + 1)),
        "{}",
        group.message
    );
    let rendered = grammar::render::human(group);
    assert!(rendered.contains("and 990 more places"), "{rendered}");
    assert!(rendered.len() < 5_000, "{} bytes", rendered.len());
}

/// A pair that conflicts on several stimuli is one diagnostic that counts the other cases.
#[test]
fn a_conflict_on_many_stimuli_is_reported_once() {
    let text = hostile::assist().replace(
        "ignore intent at container, surface from idle",
        "on intent at any from idle to idle\non intent at any from idle to idle",
    );
    let e042: Vec<_> = verify(&text)
        .into_iter()
        .filter(|d| d.code == "E042")
        .collect();
    // In idle the groups are {any, any} on the classes that are neither fruit nor cup, and
    // {fruit, any, any} and {cup, any, any}: each once, whatever the number of its classes.
    assert_eq!(e042.len(), 3, "{e042:#?}");
    let pair = e042.iter().find(|d| d.labels.len() == 1).expect("the pair");
    assert!(
        pair.message
            .contains("fires two transitions (and so they do in "),
        "{}",
        pair.message
    );
    assert!(e042.iter().filter(|d| d.labels.len() == 2).count() == 2);
}

/// Diagnostics are capped per code: the first hundred, then one that counts the rest.
#[test]
fn diagnostics_are_capped_per_code() {
    let catalog = catalog();
    let n = 2_000;
    let errors = gazegrammar::machine::compile(&parse(&hostile::duplicate_parameters(n)), &catalog)
        .expect_err("repeated parameters are E036");
    assert_eq!(errors.len(), grammar::MAX_PER_CODE + 1);
    let last = errors.last().unwrap();
    assert_eq!(last.code, "E036");
    assert!(
        last.message.starts_with(&format!(
            "{} more E036 diagnostics not shown",
            n - 1 - grammar::MAX_PER_CODE
        )),
        "{}",
        last.message
    );
}

/// Before: 2 000 repeated parameters on one line printed that 25 kB line under each of the
/// 1 999 E036 diagnostics: 121 MB of stderr. Now the line is shown a few times, each time
/// as a window of at most 120 columns around the mistake.
#[test]
fn human_output_caps_snippet_width_and_repeats() {
    let catalog = catalog();
    let errors =
        gazegrammar::machine::compile(&parse(&hostile::duplicate_parameters(2_000)), &catalog)
            .expect_err("repeated parameters are E036");
    let text = grammar::render::human_all(&errors);
    assert!(text.len() < 64_000, "{} bytes", text.len());
    let widest = text.lines().map(|l| l.chars().count()).max().unwrap();
    assert!(widest < 200, "a line of {widest} columns");
    // Each E036 shows the line twice (where set again, where first set).
    let line = errors[0].span.start_line_col().0;
    let snippets = text
        .lines()
        .filter(|l| l.starts_with(&format!("{line} | ")))
        .count();
    assert_eq!(snippets, 2 * grammar::render::MAX_LINE_REPEATS);
    // The window shows the mistake with its underline beneath it.
    let first = errors[0].span.start_line_col();
    assert!(text.contains(&format!(":{}:{}", first.0, first.1)));
    let shown = text
        .lines()
        .find(|l| l.contains("pour(hold_s = 1"))
        .unwrap();
    assert!(
        shown.starts_with(&format!("{line} | …")) && shown.ends_with('…'),
        "{shown}"
    );
}

/// Before: any file that is not UTF-8 was `E002` at 1:1 ("it is not valid UTF-8 text"), and a
/// catalogue file E029 with "check the path". Now the first bad byte is placed and named.
#[test]
fn invalid_utf8_is_placed_at_its_first_bad_byte() {
    let text = hostile::assist();
    let at = text.find("state empty").unwrap() + "state ".len();
    let (line, column) = SourceFile::new("t", text.as_str()).line_col(at);
    for bad in hostile::INVALID_UTF8 {
        let bytes = hostile::with_bytes(&text, at, bad);
        let error = SourceFile::from_bytes("bad.grammar", bytes).expect_err("not UTF-8");
        let grammar::ReadError::NotUtf8 {
            line: l,
            column: c,
            problem,
            ..
        } = &error
        else {
            panic!("{error}");
        };
        assert_eq!((*l, *c), (line, column), "{bad:x?}");
        assert!(problem.contains("0x"), "{problem}");
        let diagnostic = grammar::Diagnostic::unreadable("bad.grammar".as_ref(), &error);
        assert_eq!(diagnostic.span.start_line_col(), (line, column));
        let rendered = grammar::render::human(&diagnostic);
        assert!(
            rendered.contains(&format!("bad.grammar:{line}:{column}")),
            "{rendered}"
        );
        assert!(rendered.contains("state \u{fffd}"), "{rendered}");
    }
    // The end of the file inside a character.
    let error = SourceFile::from_bytes("t", b"grammar x\n\xe2\x82".to_vec()).unwrap_err();
    assert!(
        error
            .to_string()
            .contains("at line 2, column 1, the file ends inside a character"),
        "{error}"
    );
}

/// A catalogue file that is not UTF-8: E029 at its first bad byte, and no "check the path".
#[test]
fn a_catalogue_file_that_is_not_utf8_is_placed_too() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("hostile-utf8-catalogue");
    std::fs::create_dir_all(dir.join("actions")).unwrap();
    let objects = hostile::shipped("objects.yaml");
    let at = objects.find("classes:").unwrap();
    std::fs::write(
        dir.join("objects.yaml"),
        hostile::with_bytes(&objects, at, b"\xff"),
    )
    .unwrap();
    std::fs::write(
        dir.join("actions/reach.yaml"),
        hostile::shipped("actions/reach.yaml"),
    )
    .unwrap();
    let errors =
        gazegrammar::catalog::Catalog::load(&dir.join("objects.yaml"), &dir.join("actions"))
            .expect_err("not UTF-8");
    let e029 = errors.iter().find(|d| d.code == "E029").expect("E029");
    let (line, column) = SourceFile::new("t", objects.as_str()).line_col(at);
    assert_eq!(e029.span.start_line_col(), (line, column));
    assert!(
        e029.message.contains("never appears in UTF-8"),
        "{}",
        e029.message
    );
    assert!(
        !e029
            .help
            .as_deref()
            .unwrap_or("")
            .contains("check the path")
    );
}

/// Before: every class's span re-parsed the whole `objects.yaml` (1 000 classes: 4.9 s,
/// 2 000: 22 s in a release build, quadratic). Now the file is parsed once and its spans
/// indexed, so 5 000 classes load at once, each placed at its key.
#[test]
fn check_is_linear_in_the_catalogue() {
    let n = 5_000;
    let objects = SourceFile::new("objects.yaml", hostile::objects_with_classes(n));
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let reach = SourceFile::read(root.join("actions/reach.yaml")).unwrap();
    let catalog =
        gazegrammar::catalog::Catalog::from_sources(objects, vec![reach]).expect("it loads");
    assert_eq!(catalog.objects.classes.len(), n);
    let last = catalog.objects.classes.last().unwrap();
    assert_eq!(last.span.text(), format!("c{}", n - 1));
    assert_eq!(last.span.start_line_col(), (6 + 5 * (n - 1), 3));
}
