//! Recorded gaze traces: CSV with a header, or JSON lines, one sample per record with the
//! fields `time_s`, `x_px`, `y_px` (scene pixels) and `confidence` (further fields ignored).
//!
//! ```text
//! time_s,x_px,y_px,confidence
//! 0.000,512.5,300.0,0.98
//! ```
//! ```text
//! {"time_s": 0.0, "x_px": 512.5, "y_px": 300.0, "confidence": 0.98}
//! ```
//! A bad record is skipped with its line number; the trace goes on.

use std::fs::File;
use std::io::{self, BufRead, BufReader, Lines};
use std::path::Path;

use serde::Deserialize;
use thiserror::Error;

use super::sample::{GazeSample, GazeSource, SourceError};
use crate::perception::scene::ScenePixel;

/// The columns a trace must have.
const COLUMNS: [&str; 4] = ["time_s", "x_px", "y_px", "confidence"];

/// How a trace is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TraceFormat {
    /// Comma-separated values with a header line.
    Csv,
    /// One JSON object per line.
    JsonLines,
}

impl TraceFormat {
    /// The format a file name's extension says: `.csv`, `.jsonl` or `.ndjson`.
    pub fn from_path(path: &Path) -> Option<Self> {
        match path.extension()?.to_str()? {
            "csv" => Some(TraceFormat::Csv),
            "jsonl" | "ndjson" => Some(TraceFormat::JsonLines),
            _ => None,
        }
    }
}

/// What can go wrong reading a trace.
#[derive(Debug, Error)]
pub enum TraceError {
    /// The file cannot be read.
    #[error("cannot read the trace: {0}")]
    Io(#[from] io::Error),
    /// The file name does not say which format it is.
    #[error("unknown trace format for `{0}` (expected .csv, .jsonl or .ndjson)")]
    UnknownFormat(String),
    /// The CSV header lacks columns.
    #[error("the trace header lacks the column(s) {0:?}")]
    MissingColumns(Vec<&'static str>),
    /// One record is malformed; it was skipped.
    #[error("line {line}: {reason}")]
    Record {
        /// 1-based line number (for CSV, the record's number with the header as line 1).
        line: u64,
        /// What is wrong with it.
        reason: String,
    },
    /// One record is not after the previous one; it was skipped.
    #[error("line {line}: time {time_s} s is not after the previous sample at {previous_s} s")]
    OutOfOrder {
        /// 1-based line number.
        line: u64,
        /// Its time.
        time_s: f64,
        /// The previous sample's time.
        previous_s: f64,
    },
}

impl SourceError for TraceError {
    fn is_recoverable(&self) -> bool {
        matches!(
            self,
            TraceError::Record { .. } | TraceError::OutOfOrder { .. }
        )
    }
}

#[derive(Deserialize)]
struct Record {
    time_s: f64,
    x_px: f64,
    y_px: f64,
    confidence: f64,
}

enum Reader<R: BufRead> {
    Csv {
        reader: csv::Reader<R>,
        headers: csv::StringRecord,
        record: csv::StringRecord,
    },
    JsonLines {
        lines: Lines<R>,
        line: u64,
    },
}

/// A recorded trace read sample by sample.
pub struct TraceSource<R: BufRead> {
    reader: Reader<R>,
    previous_s: Option<f64>,
}

impl TraceSource<BufReader<File>> {
    /// Opens a trace file, its format told by the extension.
    pub fn open(path: &Path) -> Result<Self, TraceError> {
        let format = TraceFormat::from_path(path)
            .ok_or_else(|| TraceError::UnknownFormat(path.display().to_string()))?;
        TraceSource::new(BufReader::new(File::open(path)?), format)
    }
}

impl<R: BufRead> TraceSource<R> {
    /// Reads a trace in `format` from `reader` (a CSV header is read and checked now).
    pub fn new(reader: R, format: TraceFormat) -> Result<Self, TraceError> {
        let reader = match format {
            TraceFormat::Csv => {
                let mut csv = csv::ReaderBuilder::new()
                    .trim(csv::Trim::All)
                    .from_reader(reader);
                let headers = csv.headers().map_err(csv_error)?.clone();
                let missing: Vec<_> = COLUMNS
                    .into_iter()
                    .filter(|c| !headers.iter().any(|h| h == *c))
                    .collect();
                if !missing.is_empty() {
                    return Err(TraceError::MissingColumns(missing));
                }
                Reader::Csv {
                    reader: csv,
                    headers,
                    record: csv::StringRecord::new(),
                }
            }
            TraceFormat::JsonLines => Reader::JsonLines {
                lines: reader.lines(),
                line: 0,
            },
        };
        Ok(TraceSource {
            reader,
            previous_s: None,
        })
    }

    /// The next record as (line, record), or the end.
    fn next_record(&mut self) -> Result<Option<(u64, Record)>, TraceError> {
        match &mut self.reader {
            Reader::Csv {
                reader,
                headers,
                record,
            } => {
                if !reader.read_record(record).map_err(csv_error)? {
                    return Ok(None);
                }
                let line = record.position().map_or(0, csv_line);
                let parsed = record.deserialize(Some(headers)).map_err(csv_error)?;
                Ok(Some((line, parsed)))
            }
            Reader::JsonLines { lines, line } => loop {
                let Some(text) = lines.next() else {
                    return Ok(None);
                };
                *line += 1;
                let text = text.map_err(|e| match e.kind() {
                    io::ErrorKind::InvalidData => TraceError::Record {
                        line: *line,
                        reason: "not UTF-8".into(),
                    },
                    _ => TraceError::Io(e),
                })?;
                if text.trim().is_empty() {
                    continue;
                }
                return serde_json::from_str(&text)
                    .map(|record| Some((*line, record)))
                    .map_err(|e| TraceError::Record {
                        line: *line,
                        reason: e.to_string(),
                    });
            },
        }
    }
}

/// The 1-based line of a CSV record, counting the header as line 1. The csv crate's own line
/// count lags by one on CRLF files (as Python's csv module writes them), so the record number
/// is used; it is the line number unless the file has blank lines or quoted line breaks.
fn csv_line(position: &csv::Position) -> u64 {
    position.record() + 1
}

fn csv_error(e: csv::Error) -> TraceError {
    let line = e.position().map_or(0, csv_line);
    let reason = e.to_string();
    match e.into_kind() {
        csv::ErrorKind::Io(io) => TraceError::Io(io),
        _ => TraceError::Record { line, reason },
    }
}

impl<R: BufRead> GazeSource for TraceSource<R> {
    type Error = TraceError;

    fn next_sample(&mut self) -> Result<Option<GazeSample>, TraceError> {
        let Some((line, record)) = self.next_record()? else {
            return Ok(None);
        };
        let sample = GazeSample {
            time_s: record.time_s,
            pixel: ScenePixel::new(record.x_px, record.y_px),
            confidence: record.confidence,
        };
        if !sample.is_well_formed() {
            return Err(TraceError::Record {
                line,
                reason: "a number is not finite or the confidence is outside 0..=1".into(),
            });
        }
        if let Some(previous_s) = self.previous_s
            && sample.time_s <= previous_s
        {
            return Err(TraceError::OutOfOrder {
                line,
                time_s: sample.time_s,
                previous_s,
            });
        }
        self.previous_s = Some(sample.time_s);
        Ok(Some(sample))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read_all(text: &str, format: TraceFormat) -> Vec<Result<f64, String>> {
        let mut source = TraceSource::new(text.as_bytes(), format).unwrap();
        let mut out = Vec::new();
        loop {
            match source.next_sample() {
                Ok(Some(s)) => out.push(Ok(s.time_s)),
                Ok(None) => return out,
                Err(e) => {
                    assert!(e.is_recoverable(), "{e}");
                    out.push(Err(e.to_string()));
                }
            }
        }
    }

    #[test]
    fn csv_with_bad_lines_skipped() {
        let text = "confidence,time_s,x_px,y_px,extra\n\
                    0.9,0.0,10,20,a\n\
                    0.9,0.01,nan,20,b\n\
                    0.9,0.02,oops,20,c\n\
                    0.9,0.03\n\
                    0.9,0.0,10,20,d\n\
                    1.5,0.04,10,20,e\n\
                    0.8, 0.05 ,11,21,f\n";
        let got = read_all(text, TraceFormat::Csv);
        assert_eq!(got.len(), 7, "{got:?}");
        assert_eq!(got[0], Ok(0.0));
        assert!(
            got[1].as_ref().unwrap_err().starts_with("line 3:"),
            "{got:?}"
        );
        assert!(
            got[2].as_ref().unwrap_err().starts_with("line 4:"),
            "{got:?}"
        );
        assert!(
            got[3].as_ref().unwrap_err().starts_with("line 5:"),
            "{got:?}"
        );
        assert!(
            got[4].as_ref().unwrap_err().contains("not after"),
            "{got:?}"
        );
        assert!(
            got[5].as_ref().unwrap_err().starts_with("line 7:"),
            "{got:?}"
        );
        assert_eq!(got[6], Ok(0.05));
    }

    #[test]
    fn csv_without_the_columns_is_refused() {
        let err = TraceSource::new("t,x,y_px,confidence\n".as_bytes(), TraceFormat::Csv)
            .err()
            .unwrap();
        assert!(matches!(err, TraceError::MissingColumns(ref m) if m == &["time_s", "x_px"]));
        assert!(!err.is_recoverable());
    }

    #[test]
    fn json_lines_with_bad_lines_skipped() {
        let text = "{\"time_s\": 0.0, \"x_px\": 1, \"y_px\": 2, \"confidence\": 1}\n\
                    \n\
                    {\"time_s\": 0.01, \"x_px\": 1}\n\
                    [1, 2, 3]\n\
                    {\"time_s\": 0.02, \"x_px\": 1, \"y_px\": 2, \"confidence\": 0.5, \"more\": {}}\n\
                    {\"time_s\": 0.03, \"x_px\"";
        let got = read_all(text, TraceFormat::JsonLines);
        assert_eq!(got[0], Ok(0.0));
        assert!(
            got[1].as_ref().unwrap_err().starts_with("line 3:"),
            "{got:?}"
        );
        assert!(
            got[2].as_ref().unwrap_err().starts_with("line 4:"),
            "{got:?}"
        );
        assert_eq!(got[3], Ok(0.02));
        assert!(
            got[4].as_ref().unwrap_err().starts_with("line 6:"),
            "{got:?}"
        );
        assert_eq!(got.len(), 5);
    }

    #[test]
    fn the_extension_tells_the_format() {
        assert_eq!(
            TraceFormat::from_path(Path::new("a.csv")),
            Some(TraceFormat::Csv)
        );
        assert_eq!(
            TraceFormat::from_path(Path::new("a.jsonl")),
            Some(TraceFormat::JsonLines)
        );
        assert_eq!(TraceFormat::from_path(Path::new("a.txt")), None);
    }
}
