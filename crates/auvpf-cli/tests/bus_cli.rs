//! `auvpf ros2` and `auvpf sim-serve` as two processes on the loopback (feature `ros2`):
//! lock-stepped, the run directory is `auvpf run`'s byte for byte; bad options exit 2
//! naming the option; a plant with no controller on the bus fails (exit 1) naming what
//! it waited for.
#![cfg(feature = "ros2")]

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_auvpf");

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("bus_cli-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn auvpf(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().expect("binary runs")
}

/// A namespace of this test process alone.
fn namespace(test: &str) -> String {
    format!("/bus_cli_{}_{test}", std::process::id())
}

#[test]
fn two_processes_lock_stepped_write_auvpf_runs_directory_byte_for_byte() {
    let dir = scratch("same");
    for (scenario, input) in [
        ("remus-tanh", "state"),
        ("fault-paper-sensor-spike", "state"),
        // 3-D (SPEC §17): the 6-DOF REMUS 100 on its helix, the twelve states on the bus.
        ("remus-helix", "state"),
    ] {
        let ns = namespace(&scenario.replace('-', "_"));
        let common = [scenario, "--set", "duration=1.5", "--namespace", &ns];
        // The node under SCHED_FIFO (granted as root; else a warning): the same run.
        let node = Command::new(BIN)
            .args(["ros2", "--input", input, "--fifo", "10"])
            .args(common)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let bus = dir.join(format!("{scenario}-bus"));
        let o = auvpf(
            &[
                &["sim-serve"][..],
                &common,
                &["--every", "1", "--out", bus.to_str().unwrap()],
            ]
            .concat(),
        );
        let node = node.wait_with_output().unwrap();
        assert!(o.status.success(), "sim-serve: {}", text(&o.stderr));
        assert!(node.status.success(), "node: {}", text(&node.stderr));
        let stdout = text(&o.stdout);
        assert!(
            stdout.contains("over the bus (lock-step, normal scheduler): ok, 1501 samples"),
            "{stdout}"
        );
        let (out, err) = (text(&node.stdout), text(&node.stderr));
        assert!(out.contains("answered 1501 states"), "{out}");
        assert!(
            out.contains("(SCHED_FIFO 10)")
                || err.contains("warning: sched_setscheduler(SCHED_FIFO, 10)"),
            "{out}{err}"
        );
        let reference = dir.join(format!("{scenario}-run"));
        let r = auvpf(&[
            "run",
            scenario,
            "--set",
            "duration=1.5",
            "--every",
            "1",
            "--quiet",
            "--out",
            reference.to_str().unwrap(),
        ]);
        assert!(r.status.success(), "{}", text(&r.stderr));
        for f in ["trajectory.csv", "summary.json", "scenario.toml"] {
            let (a, b) = (
                std::fs::read(bus.join(f)).unwrap(),
                std::fs::read(reference.join(f)).unwrap(),
            );
            assert!(a.len() > 100 && a == b, "{scenario}: {f} differs");
        }
        let timing: serde_json::Value =
            serde_json::from_slice(&std::fs::read(bus.join("bus.json")).unwrap()).unwrap();
        assert_eq!(timing["bus"]["mode"], "lock-step");
        assert_eq!(timing["bus"]["samples"], 1501);
        assert!(timing["bus"]["round_trip"]["p50_ns"].as_i64().unwrap() > 0);
    }
}

#[test]
fn bad_bus_options_are_refused_naming_the_option() {
    for (args, needles) in [
        (
            &["ros2", "uncertain", "--input", "imu"][..],
            &["--input imu", "odometry", "state"][..],
        ),
        (
            &["ros2", "uncertain", "--idle-timeout", "0"],
            &["--idle-timeout"],
        ),
        (
            &["sim-serve", "uncertain", "--timeout=-1"],
            &["--timeout", "-1 s"],
        ),
        (
            &["sim-serve", "uncertain", "--real-time", "--rate", "0"],
            &["--rate", "0 Hz"],
        ),
        (
            &["sim-serve", "uncertain", "--rate", "100"],
            &["--real-time"],
        ),
        (
            &["sim-serve", "uncertain", "--domain", "300"],
            &["--domain 300", "0-232"],
        ),
        (
            &["ros2", "uncertain", "--namespace", "/bad-name"],
            &["--namespace /bad-name"],
        ),
    ] {
        let o = auvpf(args);
        let err = text(&o.stderr);
        assert!(!o.status.success(), "{args:?} succeeded");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        for n in needles {
            assert!(err.contains(n), "{args:?}: no {n:?} in {err}");
        }
    }
    // Refused before any bus exists: exit 2 (the namespace is the bus's, exit 1).
    let o = auvpf(&["ros2", "uncertain", "--input", "imu"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn a_plant_with_no_controller_on_the_bus_fails_naming_the_sample() {
    let ns = namespace("alone");
    let o = auvpf(&[
        "sim-serve",
        "uncertain",
        "--set",
        "duration=1",
        "--namespace",
        &ns,
        "--timeout",
        "1",
    ]);
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("no command for sample 0") && err.contains("auvpf ros2"),
        "{err}"
    );
}
