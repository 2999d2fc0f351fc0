//! The CLI's top-level error report: a message and an exit code.

use auvpf_sim::ScenarioError;
use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};

/// Set once stdout refused a write (closed pipe, full disk behind a redirect).
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// Writes to stdout; after the first failure (EPIPE when the reader has gone, as in
/// `auvpf scenarios | head -1`) every further write is skipped. Results on stdout are a
/// courtesy: the command's files and exit code do not depend on anyone reading them.
pub fn write_stdout(args: std::fmt::Arguments<'_>) {
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return;
    }
    let mut out = std::io::stdout().lock();
    if out.write_fmt(args).and_then(|_| out.flush()).is_err() {
        STDOUT_CLOSED.store(true, Ordering::Relaxed);
    }
}

/// Writes to stderr, ignoring a failed write (`2>/dev/full`, a closed pipe): a
/// diagnostic never changes what the command does or its exit code.
pub fn write_stderr(args: std::fmt::Arguments<'_>) {
    let mut err = std::io::stderr().lock();
    let _ = err.write_fmt(args).and_then(|_| err.flush());
}

/// Takes the lock of the output directory `dir` before any work (issue 20, item 5): a
/// second writer is refused at once (exit 1), and an `--out` that names an existing
/// file is bad input (exit 2) before anything runs. Keep the guard until the command
/// has written its files.
pub fn lock_out(dir: &std::path::Path) -> Result<auvpf_campaign::lock::DirLock, Report> {
    use auvpf_campaign::lock::{lock, LockError};
    lock(dir).map_err(|e| match &e {
        LockError::Io { source, .. } if source.kind() == std::io::ErrorKind::AlreadyExists => {
            Report::input(format!("--out {e}"))
        }
        _ => Report::failed(e),
    })
}

/// Exit code for bad input (config, flags): nothing was run, nothing written.
pub const EXIT_INPUT: u8 = 2;
/// Exit code for a run that failed or an I/O error while writing.
pub const EXIT_FAILED: u8 = 1;

/// What `main` prints and returns.
#[derive(Debug)]
pub struct Report {
    pub code: u8,
    pub message: String,
}

impl Report {
    pub fn input(message: impl std::fmt::Display) -> Self {
        Self {
            code: EXIT_INPUT,
            message: message.to_string(),
        }
    }

    pub fn failed(message: impl std::fmt::Display) -> Self {
        Self {
            code: EXIT_FAILED,
            message: message.to_string(),
        }
    }
}

impl From<ScenarioError> for Report {
    fn from(e: ScenarioError) -> Self {
        Report::input(e)
    }
}
