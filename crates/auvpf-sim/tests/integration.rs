//! The integration tests of auvpf-sim, one module per file of this directory, linked into
//! one test binary: the simulator's generic code instantiated and linked once instead of
//! once per file (32 binaries were an eighth of the workspace's test build). Run one file's tests with
//! `cargo test -p auvpf-sim --test integration FILE::` (e.g. `three_d_supervision::`).
//! A file that needs a process of its own (a counting global allocator, the source-tree
//! check) is its own `[[test]]` in Cargo.toml; `every_test_file_is_built` checks that no
//! file of this directory is left out of both.

mod common;
mod support;

mod at_sea;
mod batch;
mod every_controller;
mod external;
mod external3d;
mod fused_loop;
mod fuzz_overrides;
mod guidance_laws;
mod issue_8_metric_overflow;
mod issue_9_steady_window;
mod navigation;
mod navigation3d;
mod navigation_inertial;
mod navigation_truth;
mod navigation_waves;
mod paper_comparisons;
mod paper_scenarios;
mod param_keys;
mod remus6dof_reference;
mod remus_plant;
mod remus_reference;
mod sea_complete;
mod six_dof_plant;
mod spec_reference;
mod supervision;
mod three_d_closed_loop;
mod three_d_disturbance_float;
mod three_d_scenarios;
mod three_d_sea;
mod three_d_supervision;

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
