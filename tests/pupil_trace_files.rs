//! Recorded traces written by Python's csv and json modules (`tests/peers/pupil_trace_writer.py`)
//! read back sample by sample, the broken record skipped with its line number.

mod common;

use std::path::PathBuf;
use std::process::Command;

use gazegrammar::perception::eyetracker::trace::{TraceError, TraceSource};
use gazegrammar::perception::eyetracker::{GazeSample, GazeSource, SourceError};

const SAMPLES: usize = 40;
const BROKEN: usize = 7;

fn write_traces() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("pupil_trace_files");
    std::fs::create_dir_all(&dir).unwrap();
    let python = common::peers::python(&["csv", "json"]);
    let script = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/peers/pupil_trace_writer.py"
    );
    let status = Command::new(python).arg(script).arg(&dir).status().unwrap();
    assert!(status.success());
    dir
}

fn expected(i: usize) -> GazeSample {
    let i_f = i as f64;
    GazeSample {
        time_s: i_f / 200.0,
        pixel: gazegrammar::perception::scene::ScenePixel::new(100.0 + i_f / 4.0, 50.0 + i_f / 2.0),
        confidence: (i % 10) as f64 / 10.0,
    }
}

fn read(path: PathBuf) -> (Vec<GazeSample>, Vec<TraceError>) {
    let mut source = TraceSource::open(&path).unwrap();
    let (mut samples, mut errors) = (Vec::new(), Vec::new());
    loop {
        match source.next_sample() {
            Ok(Some(s)) => samples.push(s),
            Ok(None) => return (samples, errors),
            Err(e) => {
                assert!(e.is_recoverable(), "{e}");
                errors.push(e);
            }
        }
    }
}

#[test]
fn python_written_traces_read_back_exactly() {
    let dir = write_traces();
    for file in ["trace.csv", "trace.jsonl"] {
        let (samples, errors) = read(dir.join(file));
        let want: Vec<GazeSample> = (0..SAMPLES)
            .filter(|&i| i != BROKEN)
            .map(expected)
            .collect();
        assert_eq!(samples, want, "{file}");
        assert_eq!(errors.len(), 1, "{file}: {errors:?}");
        // The CSV has a header line: sample 7 is on line 9; the JSON lines file has none.
        let line = if file.ends_with(".csv") { 9 } else { 8 };
        assert!(
            matches!(errors[0], TraceError::Record { line: l, .. } if l == line),
            "{file}: {}",
            errors[0]
        );
    }
}

#[test]
fn a_missing_file_or_unknown_extension_is_a_clear_error() {
    let missing = TraceSource::open(std::path::Path::new("/nonexistent/trace.csv"));
    assert!(matches!(missing, Err(TraceError::Io(_))));
    let unknown = TraceSource::open(std::path::Path::new("trace.txt"));
    assert!(matches!(unknown, Err(TraceError::UnknownFormat(_))));
}

mod parsing_any_input {
    use gazegrammar::perception::eyetracker::trace::{TraceFormat, TraceSource};
    use gazegrammar::perception::eyetracker::{GazeSource, SourceError};
    use proptest::prelude::*;

    /// Reads everything; every sample is well formed and strictly later than the one before,
    /// and every error is a typed one. Bounded: each call consumes at least one line.
    fn drain(bytes: &[u8], format: TraceFormat) -> Result<(), TestCaseError> {
        let Ok(mut source) = TraceSource::new(bytes, format) else {
            return Ok(());
        };
        let mut previous = f64::NEG_INFINITY;
        for _ in 0..=bytes.len() + 1 {
            match source.next_sample() {
                Ok(Some(s)) => {
                    prop_assert!(s.is_well_formed());
                    prop_assert!(s.time_s > previous);
                    previous = s.time_s;
                }
                Ok(None) => return Ok(()),
                Err(e) if e.is_recoverable() => {}
                Err(_) => return Ok(()),
            }
        }
        prop_assert!(false, "the source did not end");
        Ok(())
    }

    /// Lines that look like trace records, with garbage mixed in.
    fn lines() -> impl Strategy<Value = String> {
        let field = prop_oneof![
            "-?[0-9]{1,3}(\\.[0-9]{0,3})?",
            Just("nan".to_string()),
            Just("inf".to_string()),
            Just("".to_string()),
            "\\PC{0,4}",
        ];
        prop::collection::vec(prop::collection::vec(field, 0..6), 0..12).prop_map(|rows| {
            let mut text = String::from("time_s,x_px,y_px,confidence\n");
            for row in rows {
                text.push_str(&row.join(","));
                text.push('\n');
            }
            text
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        #[test]
        fn csv_traces_never_panic(text in lines()) {
            drain(text.as_bytes(), TraceFormat::Csv)?;
        }

        #[test]
        fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..256)) {
            drain(&bytes, TraceFormat::Csv)?;
            drain(&bytes, TraceFormat::JsonLines)?;
        }

        #[test]
        fn json_lines_never_panic(values in prop::collection::vec(
            (any::<f64>(), any::<f64>(), any::<f64>(), any::<f64>()), 0..10)) {
            let text: String = values
                .iter()
                .map(|(t, x, y, c)| format!(
                    "{{\"time_s\": {t:?}, \"x_px\": {x:?}, \"y_px\": {y:?}, \"confidence\": {c:?}}}\n"
                ))
                .collect();
            drain(text.as_bytes(), TraceFormat::JsonLines)?;
        }
    }
}
