//! The integration tests of the `auvpf` command, one module per file of this directory,
//! linked into one test binary: the test support and the libraries the tests read with
//! (campaign, parquet, toml) instantiated and linked once instead of once per file. Run
//! one file's tests with `cargo test -p auvpf-cli --test integration FILE::`.
//! `scripts/kill-stress.sh` runs two ignored tests of this binary (`outputs_trust::`,
//! `sweep_cli::`). A file that needs a process of its own is its own `[[test]]` in
//! Cargo.toml; `every_test_file_is_built` checks that no file of this directory is left
//! out of both.

mod broken_pipe;
mod bus_cli;
mod cli_run;
mod issue_20_trust;
mod issue_8_compare_tables;
mod issue_8_plot_hang;
mod issue_9_plot_full_rate;
mod messages;
mod outputs_trust;
mod part1_tables;
mod serve_cli;
mod serve_web;
mod sweep_cli;
mod tune_cli;
mod unread_keys;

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
