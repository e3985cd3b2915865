//! Recorded eye-tracker traces (`TraceSource`, CSV and JSON lines).

use gazegrammar::perception::eyetracker::GazeSource;
use gazegrammar::perception::eyetracker::trace::{TraceFormat, TraceSource};

/// No panic; every sample given is finite, with a confidence in 0..=1 and a time after the
/// one before; a bad record is a typed error and reading goes on.
pub fn check(bytes: &[u8], json: bool) {
    let format = if json {
        TraceFormat::JsonLines
    } else {
        TraceFormat::Csv
    };
    let Ok(mut source) = TraceSource::new(bytes, format) else {
        return;
    };
    let mut previous = f64::NEG_INFINITY;
    // Each call consumes at least one line, so this ends.
    for _ in 0..=bytes.len() {
        match source.next_sample() {
            Ok(Some(sample)) => {
                assert!(sample.time_s.is_finite() && sample.time_s > previous);
                assert!(sample.pixel.x_px.is_finite() && sample.pixel.y_px.is_finite());
                assert!((0.0..=1.0).contains(&sample.confidence));
                previous = sample.time_s;
            }
            Ok(None) => break,
            Err(e) => {
                let _ = e.to_string();
            }
        }
    }
}
