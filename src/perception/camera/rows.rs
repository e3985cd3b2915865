//! `u,v,depth` CSV rows (pixels, pixels, metres) to `x,y,z` camera-frame points (metres), as
//! `gazegrammar deproject` reads and writes them: a header line `u,v,depth` becomes `x,y,z`,
//! blank lines are skipped, every bad row is reported with its line number. Lines are read
//! with a bounded buffer, so no input makes it hold more than [`MAX_LINE_BYTES`].

use std::io::{self, BufRead, Write};

use super::{CameraModel, Method, Pixel};

/// The longest input line taken, bytes; a longer one is a bad row (and is not kept).
pub const MAX_LINE_BYTES: usize = 4096;

/// Converts every row to `out`, reporting each bad row (`stdin:LINE: ...`) as it is found;
/// returns the number of bad rows (the output is to be used only when there are none).
pub fn convert(
    camera: &CameraModel,
    method: Method,
    mut input: impl BufRead,
    out: &mut impl Write,
    mut report: impl FnMut(String),
) -> io::Result<usize> {
    let mut bad = 0;
    let mut first = true;
    let mut line = Vec::new();
    let mut number = 0;
    loop {
        number += 1;
        let row = match read_line(&mut input, &mut line) {
            Ok(Line::End) => break,
            Ok(Line::TooLong) => Err(format!("longer than {MAX_LINE_BYTES} bytes")),
            Ok(Line::Read) => std::str::from_utf8(&line)
                .map_err(|e| format!("not UTF-8 text (byte {} of the line)", e.valid_up_to() + 1)),
            Err(e) => {
                report(format!("stdin:{number}: cannot read: {e}"));
                bad += 1;
                break;
            }
        };
        let row = row.map(str::trim);
        if row.as_ref().is_ok_and(|r| r.is_empty()) {
            continue;
        }
        if std::mem::take(&mut first) && row.as_ref().is_ok_and(|r| is_header(r)) {
            out.write_all(b"x,y,z\n")?;
            continue;
        }
        let point = row.and_then(parse_row).and_then(|(pixel, depth)| {
            camera
                .deproject_with(method, pixel, depth)
                .map_err(|e| e.to_string())
        });
        match point {
            Ok(p) => writeln!(out, "{},{},{}", p.x(), p.y(), p.z())?,
            Err(e) => {
                report(format!("stdin:{number}: {e}"));
                bad += 1;
            }
        }
    }
    out.flush()?;
    Ok(bad)
}

/// What [`read_line`] found.
enum Line {
    /// A line, in the buffer without its line break.
    Read,
    /// A line longer than [`MAX_LINE_BYTES`], skipped to its end.
    TooLong,
    /// The end of the input.
    End,
}

/// Reads one line into `line`, keeping at most [`MAX_LINE_BYTES`] of it.
fn read_line(input: &mut impl BufRead, line: &mut Vec<u8>) -> io::Result<Line> {
    line.clear();
    let mut any = false;
    let mut too_long = false;
    loop {
        let chunk = match input.fill_buf() {
            Ok(chunk) => chunk,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        };
        if chunk.is_empty() {
            break;
        }
        any = true;
        let (part, ends) = match chunk.iter().position(|&b| b == b'\n') {
            Some(i) => (&chunk[..i], i + 1),
            None => (chunk, chunk.len()),
        };
        if !too_long && line.len() + part.len() <= MAX_LINE_BYTES {
            line.extend_from_slice(part);
        } else {
            too_long = true;
            line.clear();
        }
        let found = ends > part.len();
        input.consume(ends);
        if found {
            break;
        }
    }
    Ok(match (any, too_long) {
        (false, _) => Line::End,
        (true, true) => Line::TooLong,
        (true, false) => Line::Read,
    })
}

fn is_header(row: &str) -> bool {
    let names: Vec<String> = row.split(',').map(|f| f.trim().to_lowercase()).collect();
    names == ["u", "v", "depth"]
}

fn parse_row(row: &str) -> Result<(Pixel, f64), String> {
    let fields: Vec<&str> = row.split(',').map(str::trim).collect();
    let [u, v, depth] = fields.as_slice() else {
        return Err(format!(
            "expected 3 fields `u,v,depth`, found {}: `{row}`",
            fields.len()
        ));
    };
    let number = |name: &str, text: &str| {
        text.parse::<f64>()
            .map_err(|_| format!("{name} `{text}` is not a number"))
    };
    Ok((
        Pixel::new(number("u", u)?, number("v", v)?),
        number("depth", depth)?,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::perception::camera::{Distortion, Intrinsics};

    fn camera() -> CameraModel {
        let k = Intrinsics {
            width: 640,
            height: 480,
            fx: 500.0,
            fy: 500.0,
            ppx: 320.0,
            ppy: 240.0,
        };
        CameraModel::new(k, Distortion::None).unwrap()
    }

    /// The output, or every error.
    fn run(text: &[u8]) -> Result<String, Vec<String>> {
        let mut out = Vec::new();
        let mut errors = Vec::new();
        let bad = convert(&camera(), Method::Pinhole, text, &mut out, |e| {
            errors.push(e)
        })
        .expect("writes to memory");
        assert_eq!(bad, errors.len());
        if errors.is_empty() {
            Ok(String::from_utf8(out).expect("UTF-8 output"))
        } else {
            Err(errors)
        }
    }

    #[test]
    fn converts_rows_and_copies_the_header() {
        let out = run(b"u,v,depth\n320,240,2\n\n820,240, 1\n");
        assert_eq!(out, Err(vec!["stdin:4: pixel (820, 240) is outside the 640x480 image (columns -0.5..639.5, rows -0.5..479.5)".to_string()]));
        let out = run(b"u,v,depth\n320,240,2\n370,240, 1\n");
        assert_eq!(out, Ok("x,y,z\n0,0,2\n0.1,0,1\n".to_string()));
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]

        /// Any input: no panic; either one output row per data row, or one error per bad row.
        #[test]
        fn any_input_converts_or_reports(text in "(([-0-9.eE]{0,6}|nan|inf|x)(,[-0-9.eE]{0,6}){0,3}\\n){0,8}") {
            let data_rows = text.lines().filter(|l| !l.trim().is_empty()).count();
            match run(text.as_bytes()) {
                Ok(out) => proptest::prop_assert_eq!(out.lines().count(), data_rows),
                Err(errors) => proptest::prop_assert!(!errors.is_empty() && errors.len() <= data_rows),
            }
        }
    }

    #[test]
    fn reports_every_bad_row_with_its_line() {
        let long = format!("1,2,{}\n", "3".repeat(MAX_LINE_BYTES));
        let text = [
            b"1,2\n1,2,x\n1,2,0\nnan,2,1\n".as_slice(),
            long.as_bytes(),
            b"1,\xff,2\n",
        ]
        .concat();
        assert_eq!(
            run(&text),
            Err(vec![
                "stdin:1: expected 3 fields `u,v,depth`, found 2: `1,2`".to_string(),
                "stdin:2: depth `x` is not a number".to_string(),
                "stdin:3: depth is 0 (no data from the depth sensor at this pixel)".to_string(),
                "stdin:4: pixel (NaN, 2) is not finite: check the eye tracker's output".to_string(),
                "stdin:5: longer than 4096 bytes".to_string(),
                "stdin:6: not UTF-8 text (byte 3 of the line)".to_string(),
            ])
        );
    }
}
