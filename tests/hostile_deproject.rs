//! Issue 17's `deproject` inputs: intrinsics that give no finite point with the paper's
//! method, and millions of rows. Nothing non-finite is ever printed with exit 0, and memory
//! stays bounded while the all-or-nothing promise holds.
#![cfg(feature = "cli")]

mod common;

use std::io::Write;
use std::path::PathBuf;
use std::process::{Output, Stdio};

fn camera(name: &str, text: &str) -> PathBuf {
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("{name}-{}.yaml", std::process::id()));
    std::fs::write(&path, text).unwrap();
    path
}

/// `gazegrammar deproject` started with every stream piped.
fn spawn(camera: &std::path::Path, method: &str) -> std::process::Child {
    common::recording::gazegrammar()
        .args(["deproject", "--method", method, "--camera"])
        .arg(camera)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("gazegrammar runs")
}

fn deproject(camera: &std::path::Path, method: &str, input: &[u8]) -> Output {
    let mut child = spawn(camera, method);
    let mut stdin = child.stdin.take().unwrap();
    let input = input.to_vec();
    let writer = std::thread::spawn(move || {
        let _ = stdin.write_all(&input);
    });
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap();
    out
}

/// Before: `--method paper-fov` with `fx: 1e-10` (which passes validation) printed
/// `NaN,NaN,0` with exit 0.
#[test]
fn intrinsics_without_a_finite_point_are_refused() {
    let tiny = camera(
        "tiny-focal",
        "width: 1280\nheight: 720\nfx: 1e-10\nfy: 1e-10\nppx: 637.5\nppy: 359.5\nmodel: none\ncoeffs: [0, 0, 0, 0, 0]\n",
    );
    let out = deproject(&tiny, "paper-fov", b"u,v,depth\n1000,700,2\n");
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("field of view"), "{stderr}");
    // The pinhole model with the same file still works: its points are finite.
    let out = deproject(&tiny, "pinhole", b"637.5,359.5,2\n");
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(String::from_utf8_lossy(&out.stdout), "0,0,2\n");
    // A nominal field of view of 180° is refused where the file is read.
    let wide = camera(
        "wide-fov",
        "width: 1280\nheight: 720\nfx: 645\nfy: 645\nppx: 637.5\nppy: 359.5\nfov_deg: [179.9, 58]\n",
    );
    let out = deproject(&wide, "paper-fov", b"1,1,1\n");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("fov_deg"));
}

/// What a `deproject` run of `rows` generated rows gave: its exit code, the bytes on stdout,
/// the lines on stderr and the last of them, and its peak resident memory in bytes. Nothing
/// is held in this process, so the child's memory is its own.
// The child is reaped by `wait4`, which also gives its resource usage.
#[allow(clippy::zombie_processes)]
fn streamed(
    row: impl Fn(usize) -> String + Send + 'static,
    rows: usize,
) -> (i32, usize, usize, String, u64) {
    use std::io::{BufRead, BufReader, Read};
    let d435 = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("config/cameras/d435-depth-1280x720.yaml");
    let mut child = spawn(&d435, "pinhole");
    let mut stdin = std::io::BufWriter::new(child.stdin.take().unwrap());
    let writer = std::thread::spawn(move || {
        for i in 0..rows {
            if stdin.write_all(row(i).as_bytes()).is_err() {
                break;
            }
        }
    });
    let mut stdout = child.stdout.take().unwrap();
    let counter = std::thread::spawn(move || {
        let mut buffer = [0; 1 << 16];
        let mut total = 0;
        while let Ok(n) = stdout.read(&mut buffer) {
            if n == 0 {
                break;
            }
            total += n;
        }
        total
    });
    let (mut lines, mut last) = (0, String::new());
    for line in BufReader::new(child.stderr.take().unwrap()).lines() {
        lines += 1;
        last = line.unwrap();
    }
    writer.join().unwrap();
    let out = counter.join().unwrap();
    let mut status = 0;
    // SAFETY: `wait4` fills the status and the struct it is given, for our own child.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let pid = child.id() as libc::pid_t;
    assert_eq!(unsafe { libc::wait4(pid, &mut status, 0, &mut usage) }, pid);
    let code = if libc::WIFEXITED(status) {
        libc::WEXITSTATUS(status)
    } else {
        -1
    };
    (code, out, lines, last, usage.ru_maxrss as u64 * 1024)
}

/// Before: every row was held before any was written: 2 M bad rows took 207 MB (1 M: 106
/// MB). Now the rows wait in a temporary file: a million rows, good or bad, take a few
/// megabytes, and a bad row anywhere still means nothing on stdout.
#[test]
fn a_million_rows_take_bounded_memory_and_stay_all_or_nothing() {
    let rows = 1_000_000;
    let limit = 40 << 20;
    let (code, out, _, _, peak) = streamed(|_| "637.5,359.5,2\n".to_string(), rows);
    assert_eq!((code, out), (0, "0,0,2\n".len() * rows));
    assert!(peak < limit, "good rows: peak RSS {} MB", peak >> 20);
    let (code, out, lines, _, peak) = streamed(|_| "637.5,359.5,0\n".to_string(), rows);
    assert_eq!((code, out, lines), (2, 0, rows));
    assert!(peak < limit, "bad rows: peak RSS {} MB", peak >> 20);
    // One bad row after a million good ones.
    let bad = move |i| {
        if i < rows {
            "637.5,359.5,2\n".to_string()
        } else {
            "1,1,x\n".to_string()
        }
    };
    let (code, out, lines, last, _) = streamed(bad, rows + 1);
    assert_eq!((code, out, lines), (2, 0, 1));
    assert_eq!(
        last,
        format!("error: stdin:{}: depth `x` is not a number", rows + 1)
    );
}
