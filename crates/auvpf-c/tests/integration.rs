//! The integration tests of the C ABI, one module per file of this directory, linked into
//! one test binary: the library and the test support instantiated and linked once instead
//! of once per file. Each module that calls the C entry points allows `unsafe_code` for
//! itself. Run one file's tests with `cargo test -p auvpf-c --test integration FILE::`
//! (regenerate the header: `AUVPF_BLESS=1 cargo test -p auvpf-c --test integration
//! header::`). `no_alloc.rs` is its own `[[test]]` in Cargo.toml (a process with a
//! counting global allocator); `every_test_file_is_built` checks that no file of this
//! directory is left out of both.

mod common;

mod api;
mod boundary;
mod header;
mod issue_20_trust;
mod keys;
mod navigator;
mod supervisor;
mod supervisor3d;
mod three_d;
mod v2;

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
