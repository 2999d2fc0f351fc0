//! The integration tests of auvpf-plot, one module per file of this directory, linked into
//! one test binary: the plotting and report code instantiated and linked once instead of
//! once per file. Run one file's tests with `cargo test -p auvpf-plot --test integration
//! FILE::`. A file that needs a process of its own is its own `[[test]]` in Cargo.toml;
//! `every_test_file_is_built` checks that no file of this directory is left out of both.

mod common;

mod chromium;
mod issue_30_figures;
mod issue_8_extreme_values;
mod issue_9_figures;
mod issue_9_full_rate;
mod issue_9_sweep_axes;
mod plot_dir;
mod report;
mod three_d_figures;
mod tune_plot;
mod window;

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
