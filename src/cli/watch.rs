//! `--watch`: run a command, then run it again whenever one of the files it reads changes.
//! Files are polled (their modification time and length, and a directory's listing), which
//! needs no platform notification API and sees a file replaced by an editor's rename too.

use std::path::{Path, PathBuf};
use std::thread::sleep;
use std::time::{Duration, SystemTime};

/// How often the files are looked at.
const POLL: Duration = Duration::from_millis(200);

/// What a file looked like: missing, or its modification time and length.
type Stamp = Option<(SystemTime, u64)>;

/// Runs `run`, then waits until a file that `inputs` names changes and runs it again, for
/// ever (until the process is interrupted). The files are looked at before each run, so a
/// save during a run is seen. `before_rerun` runs before every run but the first (to clear
/// the screen).
pub fn forever(
    mut run: impl FnMut(),
    inputs: impl Fn() -> Vec<PathBuf>,
    before_rerun: impl Fn(),
) -> ! {
    let mut seen = snapshot(&inputs());
    run();
    loop {
        let now = loop {
            let now = snapshot(&inputs());
            if now != seen {
                break now;
            }
            sleep(POLL);
        };
        seen = now;
        before_rerun();
        run();
    }
}

/// The stamp of every file, and of every entry of every directory, in `paths`.
fn snapshot(paths: &[PathBuf]) -> Vec<(PathBuf, Stamp)> {
    let mut stamps = Vec::new();
    for path in paths {
        stamps.push((path.clone(), stamp(path)));
        if path.is_dir() {
            let mut entries: Vec<PathBuf> = std::fs::read_dir(path)
                .into_iter()
                .flatten()
                .filter_map(|entry| entry.ok().map(|e| e.path()))
                .collect();
            entries.sort();
            stamps.extend(entries.into_iter().map(|e| {
                let s = stamp(&e);
                (e, s)
            }));
        }
    }
    stamps
}

fn stamp(path: &Path) -> Stamp {
    let meta = std::fs::metadata(path).ok()?;
    Some((meta.modified().ok()?, meta.len()))
}
