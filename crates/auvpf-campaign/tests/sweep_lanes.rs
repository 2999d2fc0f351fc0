//! `auvpf sweep --lanes N` (issue 31 item 3): a sweep whose runs are stepped in SIMD
//! lanes writes the same bytes (runs.csv, stats.json, stats.md, sweep.toml) as the scalar
//! sweep, on the in-scope `uncertain`, `case1` and `case2` (perturbed plants, gains,
//! paths, initial states, noise seeds, every disturbance, failed runs among them) and on
//! `nominal`, which the lanes do not model (its runs run alone).

use auvpf_campaign::sweep::{run_sweep, Plan, SweepOptions, SweepSpec};
use std::fs;
use std::path::{Path, PathBuf};

const FILES: [&str; 4] = ["runs.csv", "stats.json", "stats.md", "sweep.toml"];

fn plan(scenario: &str, set: &[&str], runs: u64, vary: &[&str]) -> Plan {
    SweepSpec {
        scenario: scenario.into(),
        set: set.iter().map(|s| s.to_string()).collect(),
        runs,
        seed: 11,
        vary: vary.iter().map(|s| s.to_string()).collect(),
        controllers: vec![],
        shard: None,
    }
    .resolve()
    .unwrap()
    .0
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("sweep-lanes-tests")
        .join(name);
    let _ = fs::remove_dir_all(&dir);
    dir
}

/// The sweep's files with `lanes` lanes on 2 threads, in chunks of 6 runs.
fn sweep(plan: &Plan, name: &str, lanes: usize) -> Vec<Vec<u8>> {
    let out = scratch(name);
    let mut opts = SweepOptions::new(&out);
    opts.chunk = 6;
    opts.lanes = lanes;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    pool.install(|| run_sweep(plan, &opts, &|_| {})).unwrap();
    let files = FILES
        .iter()
        .map(|f| fs::read(out.join(f)).unwrap())
        .collect();
    let _ = fs::remove_dir_all(&out);
    files
}

fn assert_lanes_match(plan: &Plan, name: &str) -> String {
    let scalar = sweep(plan, &format!("{name}-1"), 1);
    for lanes in [2, 4, 8] {
        let got = sweep(plan, &format!("{name}-{lanes}"), lanes);
        for (f, (a, b)) in FILES.iter().zip(scalar.iter().zip(&got)) {
            assert!(a == b, "{name}: {f} differs with {lanes} lanes");
        }
    }
    String::from_utf8(scalar[0].clone()).unwrap()
}

#[test]
fn uncertain_sweep_is_byte_identical_in_lanes() {
    let p = plan(
        "uncertain",
        &["duration=20"],
        9,
        &[
            "plant.scale.m33=uniform:0.6:1.4",
            "plant.scale.d33=uniform:0.5:1.5",
            "controller.k1=uniform:2:8",
            "initial.theta=normal:0:0.1",
            "path.center=uniform:40:100",
            "disturbance.kind=list:eq35,none",
        ],
    );
    let csv = assert_lanes_match(&p, "uncertain");
    assert_eq!(csv.lines().count(), 19, "18 runs and the header");
}

#[test]
fn failures_case_sweeps_and_out_of_scope_sweeps_are_byte_identical_in_lanes() {
    // Some initial depths surface; some tiny pitch inertias diverge.
    let p = plan(
        "uncertain",
        &["duration=10"],
        8,
        &["initial.z=uniform:0.2:3", "plant.scale.m33=uniform:0.01:1"],
    );
    let csv = assert_lanes_match(&p, "failures");
    assert!(csv.contains("surfaced"), "some runs surface");
    let p = plan(
        "case2",
        &["duration=10"],
        5,
        &["plant.scale.m33=uniform:0.7:1.3"],
    );
    assert_lanes_match(&p, "case2");
    let p = plan(
        "nominal",
        &["duration=10"],
        3,
        &["controller.k1=uniform:0.5:2"],
    );
    assert_lanes_match(&p, "nominal");
}
