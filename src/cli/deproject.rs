//! `gazegrammar deproject`: batch conversion of `u,v,depth` rows (pixels, pixels, metres) to
//! `x,y,z` camera-frame points (metres). All rows are checked before any is written, so a
//! bad row loses nothing silently: every bad row is reported with its line number and
//! nothing is printed on stdout.

use std::io::{BufRead, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use gazegrammar::perception::camera::{CameraModel, Method, Pixel, load_camera};

/// Deprojects `u,v,depth` CSV rows on stdin to `x,y,z` rows on stdout.
#[derive(Args, Debug)]
#[command(after_help = "Example:\n  printf 'u,v,depth\\n640,360,1.5\\n' | \
gazegrammar deproject --camera config/cameras/d435-depth-1280x720.yaml\n\n\
u, v: pixel column and row ((0,0) = centre of the top-left pixel); depth: the z distance in \
metres (paper-fov: the range along the ray). A header line `u,v,depth` is copied as \
`x,y,z`. Exit code 0 on success, 2 on a bad camera file or any bad row.")]
pub struct DeprojectArgs {
    /// Camera YAML (RealSense intrinsics or ROS CameraInfo fields).
    #[arg(long, value_name = "FILE")]
    camera: PathBuf,
    /// `pinhole` (the calibrated model, depth = z) or `paper-fov` (the paper's angle method).
    #[arg(long, default_value = "pinhole")]
    method: Method,
}

/// Runs `deproject` on stdin and stdout.
pub fn run(args: DeprojectArgs) -> ExitCode {
    let camera = match load_camera(&args.camera) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let stdin = std::io::stdin();
    match convert(&camera, args.method, stdin.lock()) {
        Ok(text) => {
            let mut out = std::io::stdout().lock();
            if out
                .write_all(text.as_bytes())
                .and_then(|_| out.flush())
                .is_err()
            {
                return ExitCode::from(2);
            }
            ExitCode::SUCCESS
        }
        Err(errors) => {
            for e in errors {
                eprintln!("error: {e}");
            }
            ExitCode::from(2)
        }
    }
}

/// Converts every row, or returns one message per bad row (`stdin:LINE: ...`).
fn convert(
    camera: &CameraModel,
    method: Method,
    input: impl BufRead,
) -> Result<String, Vec<String>> {
    let mut out = String::new();
    let mut errors = Vec::new();
    let mut first = true;
    for (index, line) in input.lines().enumerate() {
        let number = index + 1;
        let line = match line {
            Ok(l) => l,
            Err(e) => {
                errors.push(format!("stdin:{number}: cannot read: {e}"));
                break;
            }
        };
        let row = line.trim();
        if row.is_empty() {
            continue;
        }
        if std::mem::take(&mut first) && is_header(row) {
            out.push_str("x,y,z\n");
            continue;
        }
        match parse_row(row).and_then(|(pixel, depth)| {
            camera
                .deproject_with(method, pixel, depth)
                .map_err(|e| e.to_string())
        }) {
            Ok(p) => out.push_str(&format!("{},{},{}\n", p.x(), p.y(), p.z())),
            Err(e) => errors.push(format!("stdin:{number}: {e}")),
        }
    }
    if errors.is_empty() {
        Ok(out)
    } else {
        Err(errors)
    }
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
    use gazegrammar::perception::camera::{Distortion, Intrinsics};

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

    #[test]
    fn converts_rows_and_copies_the_header() {
        let out = convert(
            &camera(),
            Method::Pinhole,
            "u,v,depth\n320,240,2\n\n820,240, 1\n".as_bytes(),
        );
        assert_eq!(out, Err(vec!["stdin:4: pixel (820, 240) is outside the 640x480 image (columns -0.5..639.5, rows -0.5..479.5)".to_string()]));
        let out = convert(
            &camera(),
            Method::Pinhole,
            "u,v,depth\n320,240,2\n370,240, 1\n".as_bytes(),
        );
        assert_eq!(out, Ok("x,y,z\n0,0,2\n0.1,0,1\n".to_string()));
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]

        /// Any input: no panic; either one output row per data row, or one error per bad row.
        #[test]
        fn any_input_converts_or_reports(text in "(([-0-9.eE]{0,6}|nan|inf|x)(,[-0-9.eE]{0,6}){0,3}\\n){0,8}") {
            let data_rows = text.lines().filter(|l| !l.trim().is_empty()).count();
            match convert(&camera(), Method::Pinhole, text.as_bytes()) {
                Ok(out) => proptest::prop_assert_eq!(out.lines().count(), data_rows),
                Err(errors) => proptest::prop_assert!(!errors.is_empty() && errors.len() <= data_rows),
            }
        }
    }

    #[test]
    fn reports_every_bad_row_with_its_line() {
        let out = convert(
            &camera(),
            Method::Pinhole,
            "1,2\n1,2,x\n1,2,0\nnan,2,1\n".as_bytes(),
        );
        assert_eq!(
            out,
            Err(vec![
                "stdin:1: expected 3 fields `u,v,depth`, found 2: `1,2`".to_string(),
                "stdin:2: depth `x` is not a number".to_string(),
                "stdin:3: depth is 0 (no data from the depth sensor at this pixel)".to_string(),
                "stdin:4: pixel (NaN, 2) is not finite: check the eye tracker's output".to_string(),
            ])
        );
    }
}
