//! The integration tests of auvpf-core, one module per file of this directory, linked into
//! one test binary: the core's generic code instantiated and linked once instead of once
//! per file. Run one file's tests with `cargo test -p auvpf-core --test integration
//! FILE::`. A file that needs a process of its own is its own `[[test]]` in Cargo.toml
//! (`no_alloc.rs`: a counting global allocator; `navigation_waves.rs`: the `waves`
//! feature); `every_test_file_is_built` checks that no file of this directory is left out
//! of both.

mod domains;
mod navigation;
mod navigation_inertial;
mod navigation_strided;
mod no_nan;
mod rejection;
mod sin_cos_bits;

/// Cargo builds only what Cargo.toml declares (`autotests = false`): a new file in tests/
/// must be a module above or a `[[test]]` of its own, or it would silently never run.
#[test]
fn every_test_file_is_built() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests");
    let here = include_str!("integration.rs");
    let manifest = include_str!("../Cargo.toml");
    let mut missing = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        let Some(stem) = name.strip_suffix(".rs") else {
            continue;
        };
        let as_module = format!("\nmod {stem};\n");
        let as_target = format!("path = \"tests/{name}\"");
        if stem != "integration" && !here.contains(&as_module) && !manifest.contains(&as_target) {
            missing.push(name);
        }
    }
    assert!(
        missing.is_empty(),
        "tests/{missing:?}: neither a module of integration.rs nor a [[test]] in Cargo.toml"
    );
}
