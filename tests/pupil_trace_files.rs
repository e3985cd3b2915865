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
