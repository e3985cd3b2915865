//! `gazegrammar deproject`: batch conversion of `u,v,depth` rows (pixels, pixels, metres) to
//! `x,y,z` camera-frame points (metres). All rows are checked before any is written, so a
//! bad row loses nothing silently: every bad row is reported with its line number and
//! nothing is printed on stdout. The converted rows wait in an anonymous temporary file
//! (deleted when the command ends), so memory stays bounded whatever the input's size.

use std::io::{self, BufWriter, Seek, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use gazegrammar::perception::camera::{Method, load_camera, rows};

/// Deprojects `u,v,depth` CSV rows on stdin to `x,y,z` rows on stdout.
#[derive(Args, Debug)]
#[command(after_help = "Example:\n  printf 'u,v,depth\\n640,360,1.5\\n' | \
gazegrammar deproject --camera config/cameras/d435-depth-1280x720.yaml\n\n\
u, v: pixel column and row ((0,0) = centre of the top-left pixel); depth: the z distance in \
metres (paper-fov: the range along the ray). A header line `u,v,depth` is copied as \
`x,y,z`. Exit code 0 on success, 2 on a bad camera file (or one the method cannot use) or \
any bad row, with nothing on stdout.")]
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
            eoutln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    if let Err(e) = camera.check_method(args.method) {
        eoutln!("error: {}: {e}", args.camera.display());
        return ExitCode::from(2);
    }
    let spool = match tempfile::tempfile() {
        Ok(file) => file,
        Err(e) => {
            eoutln!("error: cannot make a temporary file for the rows: {e}");
            return ExitCode::from(2);
        }
    };
    let mut spool = BufWriter::new(spool);
    let mut stderr = io::stderr().lock();
    let report = |message: String| {
        let _ = writeln!(stderr, "error: {message}");
    };
    let bad = match rows::convert(&camera, args.method, io::stdin().lock(), &mut spool, report) {
        Ok(bad) => bad,
        Err(e) => {
            eoutln!("error: cannot write the temporary file of the rows: {e}");
            return ExitCode::from(2);
        }
    };
    if bad > 0 {
        return ExitCode::from(2);
    }
    let copied = spool
        .into_inner()
        .map_err(io::IntoInnerError::into_error)
        .and_then(|mut file| {
            file.rewind()?;
            let mut stdout = io::stdout().lock();
            io::copy(&mut file, &mut stdout)?;
            stdout.flush()
        });
    match copied {
        Ok(()) => ExitCode::SUCCESS,
        // A closed pipe: the reader wanted no more.
        Err(e) if e.kind() == io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            eoutln!("error: cannot write the rows: {e}");
            ExitCode::from(2)
        }
    }
}
