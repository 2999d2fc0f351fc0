//! One test binary per crate: the files of `tests/` are modules of `tests/integration.rs`
//! (`autotests = false` in the crate's Cargo.toml), so the crate's code is instantiated and
//! linked once rather than once per file. The price is that Cargo builds only what the
//! manifest declares: a new file in `tests/` that is neither a module of `integration.rs`
//! nor a `[[test]]` of its own would silently never run. [`unbuilt_test_files`] finds
//! such files; each merged crate's `every_test_file_is_built` asserts there are none.

use std::path::Path;

/// The `.rs` files of `tests_dir` that `integration_rs` (the text of
/// `tests/integration.rs`) does not declare as `mod <stem>;` on a line of its own and
/// `manifest` (the text of the crate's Cargo.toml) does not build as
/// `path = "tests/<file>"`, sorted. Directories (a module's support files) are not test
/// files. `integration.rs` itself is built.
pub fn unbuilt_test_files(tests_dir: &Path, integration_rs: &str, manifest: &str) -> Vec<String> {
    let entries = std::fs::read_dir(tests_dir)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", tests_dir.display()));
    let mut missing: Vec<String> = entries
        .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|name| {
            let Some(stem) = name.strip_suffix(".rs") else {
                return false;
            };
            let as_module = integration_rs
                .lines()
                .any(|line| line.trim() == format!("mod {stem};"));
            let as_target = manifest.contains(&format!("path = \"tests/{name}\""));
            stem != "integration" && !as_module && !as_target
        })
        .collect();
    missing.sort();
    missing
}

/// Panics naming every file [`unbuilt_test_files`] finds.
pub fn assert_every_test_file_is_built(tests_dir: &str, integration_rs: &str, manifest: &str) {
    let missing = unbuilt_test_files(Path::new(tests_dir), integration_rs, manifest);
    assert!(
        missing.is_empty(),
        "{tests_dir}/{missing:?}: neither a module of integration.rs nor a [[test]] in Cargo.toml"
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh directory of empty files (and one subdirectory), removed on drop.
    struct Dir(std::path::PathBuf);

    impl Dir {
        fn with(files: &[&str]) -> Self {
            static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
            let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let dir = std::env::temp_dir()
                .join(format!("auvpf-testkit-merged-{}-{n}", std::process::id()));
            std::fs::create_dir_all(dir.join("support")).unwrap();
            std::fs::write(dir.join("support/helpers.rs"), "").unwrap();
            for f in files {
                std::fs::write(dir.join(f), "").unwrap();
            }
            Dir(dir)
        }
    }

    impl Drop for Dir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    const FILES: [&str; 5] = ["integration.rs", "a.rs", "b.rs", "alone.rs", "notes.md"];
    const MANIFEST: &str = "[[test]]\nname = \"alone\"\npath = \"tests/alone.rs\"\n";

    #[test]
    fn modules_and_targets_are_built_and_the_rest_is_named() {
        let dir = Dir::with(&FILES);
        assert!(unbuilt_test_files(&dir.0, "mod a;\nmod b;\n", MANIFEST).is_empty());
        // b is missing; the manifest's target and integration.rs itself are not.
        assert_eq!(unbuilt_test_files(&dir.0, "mod a;\n", MANIFEST), ["b.rs"]);
        assert_eq!(
            unbuilt_test_files(&dir.0, "mod a;\nmod b;\n", ""),
            ["alone.rs"]
        );
        assert_eq!(
            unbuilt_test_files(&dir.0, "", ""),
            ["a.rs", "alone.rs", "b.rs"]
        );
    }

    /// A module is declared by a whole line: a prefix, a comment or another module's
    /// name that contains the stem do not count.
    #[test]
    fn only_a_declaration_of_the_stem_counts() {
        let dir = Dir::with(&["integration.rs", "a.rs"]);
        for text in ["mod ab;\n", "// mod a;\n", "mod a_b;\n", "pub fn a() {}\n"] {
            assert_eq!(unbuilt_test_files(&dir.0, text, ""), ["a.rs"], "{text:?}");
        }
        assert!(unbuilt_test_files(&dir.0, "mod common;\n    mod a;\n", "").is_empty());
    }

    #[test]
    #[should_panic(expected = "[\"b.rs\"]: neither a module of integration.rs nor a [[test]]")]
    fn the_assertion_names_the_file() {
        let dir = Dir::with(&FILES);
        assert_every_test_file_is_built(dir.0.to_str().unwrap(), "mod a;\n", MANIFEST);
    }
}
