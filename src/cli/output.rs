//! The commands' standard output and error. A closed pipe (`gazegrammar replay F | head`) is
//! not an error: what it cannot take is dropped, silently, and the command finishes its work
//! (a recording is still written whole) and exits with the status it would have had, so a
//! failure is never read as success nor the reverse. Any other failure to write stdout (a
//! full disk) is reported once at the end, with exit status 2. Use [`out!`], [`outln!`],
//! [`eout!`] and [`eoutln!`] instead of `print!` and its kin, which panic on a closed pipe.

use std::fmt;
use std::io::{self, Write};
use std::process::ExitCode;
use std::sync::Mutex;

/// The first error writing stdout other than a closed pipe.
static STDOUT_ERROR: Mutex<Option<String>> = Mutex::new(None);

/// Writes to stdout (see the module's doc).
pub fn stdout(text: fmt::Arguments<'_>) {
    if let Err(e) = io::stdout().lock().write_fmt(text)
        && e.kind() != io::ErrorKind::BrokenPipe
        && let Ok(mut first) = STDOUT_ERROR.lock()
    {
        first.get_or_insert_with(|| e.to_string());
    }
}

/// Writes to stderr; a closed stderr takes nothing (there is nowhere left to say so).
pub fn stderr(text: fmt::Arguments<'_>) {
    let _ = io::stderr().lock().write_fmt(text);
}

/// `status`, or 2 (with a message) when writing stdout failed other than by a closed pipe.
pub fn finish(status: ExitCode) -> ExitCode {
    let flushed = io::stdout().lock().flush();
    let error = match (STDOUT_ERROR.lock().ok().and_then(|mut e| e.take()), flushed) {
        (Some(e), _) => e,
        (None, Err(e)) if e.kind() != io::ErrorKind::BrokenPipe => e.to_string(),
        _ => return status,
    };
    stderr(format_args!("error: cannot write the output: {error}\n"));
    ExitCode::from(2)
}

/// `print!` that drops what a closed stdout cannot take.
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::cli::output::stdout(format_args!($($arg)*))
    };
}

/// `println!` that drops what a closed stdout cannot take.
macro_rules! outln {
    () => {
        $crate::cli::output::stdout(format_args!("\n"))
    };
    ($($arg:tt)*) => {
        $crate::cli::output::stdout(format_args!("{}\n", format_args!($($arg)*)))
    };
}

/// `eprint!` that never panics.
macro_rules! eout {
    ($($arg:tt)*) => {
        $crate::cli::output::stderr(format_args!($($arg)*))
    };
}

/// `eprintln!` that never panics.
macro_rules! eoutln {
    () => {
        $crate::cli::output::stderr(format_args!("\n"))
    };
    ($($arg:tt)*) => {
        $crate::cli::output::stderr(format_args!("{}\n", format_args!($($arg)*)))
    };
}
