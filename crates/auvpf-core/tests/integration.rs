//! The integration tests of auvpf-core, one module per file of this directory, linked into
//! one test binary: the core's generic code instantiated and linked once instead of once
//! per file. Run one file's tests with `cargo test -p auvpf-core --test integration
//! FILE::`. A file that needs a process of its own is its own `[[test]]` in Cargo.toml
//! (`no_alloc.rs`: a counting global allocator; `navigation_waves.rs`: the `waves`
//! feature); `every_test_file_is_built` checks that no file of this directory is left out
//! of both.

mod domains;
mod navigation;
// The inertial prediction exists with the feature `inertial` only.
#[cfg(feature = "inertial")]
mod navigation_inertial;
mod navigation_strided;
mod no_nan;
mod rejection;
mod sin_cos_bits;

/// Cargo builds only what Cargo.toml declares (`autotests = false`): a new file in tests/
/// must be a module above or a `[[test]]` of its own, or it would silently never run.
#[test]
fn every_test_file_is_built() {
    auvpf_testkit::merged::assert_every_test_file_is_built(
        concat!(env!("CARGO_MANIFEST_DIR"), "/tests"),
        include_str!("integration.rs"),
        include_str!("../Cargo.toml"),
    );
}
