//! # auvpf-testkit
//!
//! What auvpf's tests share, in one place (it was copied: the counting allocator three
//! times, `fn auvpf` in seven CLI test files, the "tool missing" policy five ways with
//! four meanings of CI). A dev-dependency only (`publish = false`), never a dependency of
//! a library.
//!
//! - [`alloc`]: a per-thread counting allocator for "a step allocates nothing" tests;
//! - [`require_tool!`] / [`tool`]: the one missing-tool policy: with `CI=true` a missing
//!   tool fails the test; otherwise the test prints a visible
//!   `SKIPPED: <what> (needs <tool>)` line (to the process's stderr, which libtest does
//!   not capture) and returns, and `scripts/test-all.sh` counts those lines in its last
//!   line;
//! - [`auvpf!`] / [`cli`]: run the `auvpf` binary of the calling package's tests;
//! - [`csv`]: a small CSV reader for the files the CLI writes;
//! - [`merged`]: the check that a crate's one merged test binary leaves no test file out.

pub mod alloc;
pub mod cli;
pub mod csv;
pub mod merged;

use std::io::Write;

/// Whether `CI` is `true`, the one value under which a missing tool fails. (Any other
/// value, or none, is a developer's machine: the test skips visibly.)
pub fn under_ci() -> bool {
    std::env::var("CI").as_deref() == Ok("true")
}

/// The skip line's prefix, as `scripts/test-all.sh` counts it.
pub const SKIPPED: &str = "SKIPPED: ";

/// The missing-tool policy: `available` is whether `tool` can be used. Returns whether
/// the test should go on. When the tool is missing: under `CI=true` panics ("`what`
/// needs `tool`"), elsewhere writes `SKIPPED: <what> (needs <tool>)` to standard error
/// (not captured by libtest, so plain `cargo test` shows it) and returns false.
pub fn tool(what: &str, tool: &str, available: bool) -> bool {
    if available {
        return true;
    }
    assert!(
        !under_ci(),
        "{what} needs {tool}; CI=true: a missing tool is a failure"
    );
    let _ = writeln!(std::io::stderr(), "{SKIPPED}{what} (needs {tool})");
    false
}

/// `require_tool!(what, tool, available)`: returns from the calling test when the tool
/// is missing (see [`tool`]); `what` names the check, `tool` how to get it.
///
/// ```
/// # fn main() {
/// let python = auvpf_testkit::runs("python3", &["--version"]);
/// auvpf_testkit::require_tool!("the reference check", "python3 (apt-get install python3)", python);
/// // ... the check, with python3 ...
/// # }
/// ```
#[macro_export]
macro_rules! require_tool {
    ($what:expr, $tool:expr, $available:expr) => {
        if !$crate::tool($what, $tool, $available) {
            return;
        }
    };
}

/// Whether `program` runs with `args` and exits 0 (a quick probe for [`tool`]).
pub fn runs(program: &str, args: &[&str]) -> bool {
    std::process::Command::new(program)
        .args(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// The name libtest gives the test function `f` of the calling module, for `--exact`: its
/// module path without the crate (`spec_reference::f` in a file that is a module of a
/// merged `tests/integration.rs`, `f` in a test file built alone).
#[macro_export]
macro_rules! test_name {
    ($f:expr) => {
        $crate::test_name_in(module_path!(), $f)
    };
}

/// [`test_name!`]'s work: `module` is the caller's `module_path!()`.
pub fn test_name_in(module: &str, f: &str) -> String {
    match module.split_once("::") {
        Some((_, path)) => format!("{path}::{f}"),
        None => f.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use std::process::Command;

    #[test]
    fn test_names_drop_the_crate_only() {
        assert_eq!(test_name!("f"), "tests::f");
        assert_eq!(super::test_name_in("integration", "f"), "f");
        assert_eq!(super::test_name_in("integration::a::b", "f"), "a::b::f");
    }

    /// Not a check of its own: the child that [`one_meaning_of_ci`] runs.
    #[test]
    fn probe_a_missing_tool() {
        if std::env::var_os("AUVPF_TESTKIT_PROBE").is_none() {
            return;
        }
        require_tool!("the probe", "a tool that does not exist", false);
        panic!("went on without the tool");
    }

    fn probe(ci: Option<&str>) -> std::process::Output {
        let mut cmd = Command::new(std::env::current_exe().unwrap());
        cmd.args(["--exact", "tests::probe_a_missing_tool", "--test-threads=1"])
            .env("AUVPF_TESTKIT_PROBE", "1")
            .env_remove("CI");
        if let Some(v) = ci {
            cmd.env("CI", v);
        }
        cmd.output().unwrap()
    }

    /// CI=true fails the test; every other value (and none) skips it with a visible
    /// `SKIPPED:` line on stderr without `--nocapture`.
    #[test]
    fn one_meaning_of_ci() {
        let ci = probe(Some("true"));
        assert!(!ci.status.success(), "CI=true with a missing tool passed");
        assert!(
            String::from_utf8_lossy(&ci.stdout).contains("CI=true: a missing tool is a failure")
        );
        for v in [None, Some("false"), Some("1"), Some("")] {
            let o = probe(v);
            let err = String::from_utf8_lossy(&o.stderr);
            assert!(
                o.status.success(),
                "CI={v:?}: {}",
                String::from_utf8_lossy(&o.stdout)
            );
            assert!(
                err.lines()
                    .any(|l| l == "SKIPPED: the probe (needs a tool that does not exist)"),
                "CI={v:?}: no visible skip line in {err:?}"
            );
        }
    }
}
