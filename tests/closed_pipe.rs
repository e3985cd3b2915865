//! Every command that prints, with its stdout a pipe whose reader is gone
//! (`gazegrammar replay F | head` once `head` has quit): no panic (before: exit 101 with
//! "failed printing to stdout: Broken pipe"), nothing on stderr, and the status the command
//! has with an open stdout.
#![cfg(feature = "cli")]

mod common;

use std::os::fd::{FromRawFd, OwnedFd};
use std::process::Stdio;

/// A pipe's write end whose read end is already closed: every write fails with EPIPE.
fn closed_pipe() -> Stdio {
    let mut fds = [0; 2];
    // SAFETY: `pipe` fills two new descriptors, each owned once below.
    assert_eq!(unsafe { libc::pipe(fds.as_mut_ptr()) }, 0, "pipe");
    // SAFETY: both descriptors were just created and are not used elsewhere.
    let (read, write) = unsafe { (OwnedFd::from_raw_fd(fds[0]), OwnedFd::from_raw_fd(fds[1])) };
    drop(read);
    Stdio::from(write)
}

/// Runs `gazegrammar args` twice, with stdout closed and open; checks the first is quiet and
/// exits as the second does.
fn quietly(args: &[&str]) {
    let run = |stdout: Stdio| {
        common::recording::gazegrammar()
            .args(args)
            .stdout(stdout)
            .stderr(Stdio::piped())
            .output()
            .expect("gazegrammar runs")
    };
    let open = run(Stdio::piped());
    assert!(!open.stdout.is_empty(), "{args:?} prints something");
    let closed = run(closed_pipe());
    let stderr = String::from_utf8_lossy(&closed.stderr);
    assert_eq!(
        closed.status.code(),
        open.status.code(),
        "{args:?}: {stderr}"
    );
    assert_eq!(
        stderr,
        String::from_utf8_lossy(&open.stderr),
        "{args:?}: the same on stderr, no complaint about the pipe"
    );
    assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
}

#[test]
fn a_closed_stdout_ends_every_command_quietly() {
    let recording = common::recording::record_demo_task("closed-pipe", 3, "pp");
    let recording = recording.to_str().expect("a UTF-8 path");
    quietly(&["info", recording]);
    quietly(&["info", "--json", recording]);
    quietly(&["replay", recording]);
    quietly(&["replay", "--format", "json", recording]);
    quietly(&["graph", "grammars/assist.grammar"]);
    quietly(&["export", "grammars/assist.grammar", "--format", "promela"]);
    quietly(&["fmt", "grammars/assist.grammar"]);
    quietly(&["check", "grammars/assist.grammar", "--format", "json"]);
    quietly(&["check", "--explain", "E042"]);
    quietly(&["eval", "gaze", "--subjects", "1", "--targets", "2"]);
    quietly(&[
        "eval",
        "tasks",
        "--subjects",
        "1",
        "--repeats",
        "1",
        "--format",
        "csv",
    ]);
}
