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
