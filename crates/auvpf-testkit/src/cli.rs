//! Running the `auvpf` binary from a test of the package that builds it.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs `bin` with `args`, capturing its output (see [`auvpf!`](crate::auvpf)).
pub fn run(bin: &str, args: &[&str]) -> Output {
    Command::new(bin)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("{bin} does not run: {e}"))
}

/// Runs `bin` with `args` in the directory `cwd`.
pub fn run_in(bin: &str, args: &[&str], cwd: &Path) -> Output {
    Command::new(bin)
        .args(args)
        .current_dir(cwd)
        .output()
        .unwrap_or_else(|e| panic!("{bin} does not run: {e}"))
}

/// `auvpf!(&["run", "uncertain"])`, or `auvpf!(&args, cwd)` in a directory: runs the
/// package's own `auvpf` binary (`CARGO_BIN_EXE_auvpf` of the calling test) and returns
/// its [`Output`].
#[macro_export]
macro_rules! auvpf {
    ($args:expr) => {
        $crate::cli::run(env!("CARGO_BIN_EXE_auvpf"), $args)
    };
    ($args:expr, $cwd:expr) => {
        $crate::cli::run_in(env!("CARGO_BIN_EXE_auvpf"), $args, $cwd)
    };
}

/// A fresh directory `<tmp>/<name>` (removed first if a previous run left it), for a
/// test's outputs; `tmp` is the calling test's `env!("CARGO_TARGET_TMPDIR")`.
pub fn scratch(tmp: &str, name: &str) -> PathBuf {
    let dir = Path::new(tmp).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A command's standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A command's standard output as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}
