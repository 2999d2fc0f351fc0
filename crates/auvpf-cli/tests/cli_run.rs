//! `auvpf run` and `auvpf scenarios` end to end: outputs, round trips, and every class
//! of bad input refused with the key named, exit code 2 and no files.

use auvpf_testkit::auvpf;
use std::path::{Path, PathBuf};
use std::process::Output;

/// A fresh directory under the target dir, removed first if a previous run left it.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("cli_run-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Runs with `args`, expects exit 2, an error mentioning every `needles`, and no output dir.
fn refused(name: &str, args: &[&str], needles: &[&str]) {
    let dir = scratch(name);
    let out = dir.join("out");
    let mut all = vec!["run"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--out", out.to_str().unwrap()]);
    let o = auvpf!(&all);
    let err = stderr(&o);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{name}: expected exit 2, got {:?}; stderr: {err}",
        o.status
    );
    for n in needles {
        assert!(
            err.contains(n),
            "{name}: stderr does not mention `{n}`:\n{err}"
        );
    }
    assert!(!err.contains("panicked"), "{name} panicked: {err}");
    assert!(!out.exists(), "{name}: output directory was created");
}

fn write(dir: &Path, file: &str, text: &str) -> String {
    let p = dir.join(file);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn unknown_table_is_refused() {
    let d = scratch("typo-file");
    let f = write(&d, "s.toml", "name = \"t\"\n[controler]\nk1 = 2.0\n");
    refused("typo-table", &[&f], &["controler"]);
}

#[test]
fn unknown_keys_are_refused() {
    refused(
        "unknown-key",
        &["uncertain", "--set", "controller.k5=1"],
        &["k5", "controller"],
    );
    refused(
        "unknown-nested",
        &["uncertain", "--set", "controller.eso.omega9=1"],
        &["omega9"],
    );
    refused(
        "unknown-path-param",
        &["uncertain", "--set", "path.radius=3"],
        &["radius"],
    );
}

#[test]
fn wrong_types_are_refused() {
    refused(
        "type-float",
        &["uncertain", "--set", "duration=abc"],
        &["duration", "expected a number", "abc"],
    );
    refused(
        "type-table",
        &["uncertain", "--set", "controller=3"],
        &["controller"],
    );
    refused(
        "type-kind",
        &["uncertain", "--set", "disturbance.kind=storm"],
        &["disturbance.kind", "storm"],
    );
    refused(
        "type-int",
        &["uncertain", "--set", "rk4_substeps=1.5"],
        &["rk4_substeps"],
    );
}

#[test]
fn malformed_toml_reports_line_and_column() {
    let d = scratch("malformed-file");
    let f = write(&d, "bad.toml", "name = \"x\"\nduration = = 3\n");
    refused("malformed", &[&f], &["line 2", "column"]);
}

#[test]
fn unknown_scenario_lists_the_valid_ones() {
    refused(
        "unknown-scenario",
        &["nominl"],
        &[
            "nominl",
            "nominal",
            "uncertain",
            "case1",
            "case2",
            "high-bandwidth",
        ],
    );
    refused(
        "missing-file",
        &["does/not/exist.toml"],
        &["does/not/exist.toml"],
    );
}

#[test]
fn non_finite_numbers_are_refused() {
    refused(
        "nan",
        &["uncertain", "--set", "controller.k1=nan"],
        &["controller.k1", "finite"],
    );
    refused(
        "inf",
        &["uncertain", "--set", "initial.z=inf"],
        &["initial.z", "finite"],
    );
    let d = scratch("inf-input");
    let f = write(&d, "s.toml", "[vehicle]\nm22 = -inf\n");
    refused("inf-file", &[&f], &["vehicle.m22", "finite"]);
}

#[test]
fn physically_impossible_values_are_refused() {
    let cases: &[(&str, &[&str])] = &[
        ("controller.delta=0", &["controller.delta", "> 0"]),
        ("sample_time=0", &["sample_time", "> 0"]),
        ("duration=-1", &["duration", "> 0"]),
        ("vehicle.m11=0", &["vehicle.m11", "> 0"]),
        ("vehicle.m33=-4061", &["vehicle.m33"]),
        ("vehicle.d22=-1", &["vehicle.d22", ">= 0"]),
        ("vehicle.dw3=-0.5", &["vehicle.dw3"]),
        ("vehicle.limits.F_u=0", &["vehicle.limits.F_u"]),
        ("vehicle.limits.F_q=-5", &["vehicle.limits.F_q"]),
        ("controller.ntd.r=0", &["controller.ntd.r"]),
        ("controller.ntd.h=-0.01", &["controller.ntd.h"]),
        ("controller.eso.omega2=0", &["controller.eso.omega2"]),
        ("controller.eso.omega4=-1", &["controller.eso.omega4"]),
        ("plant.scale.m22=0", &["plant.scale.m22"]),
        ("rk4_substeps=0", &["rk4_substeps"]),
    ];
    for (i, (set, needles)) in cases.iter().enumerate() {
        refused(
            &format!("impossible-{i}"),
            &["uncertain", "--set", set],
            needles,
        );
    }
}

#[test]
fn unstable_forward_euler_observer_is_refused_with_the_reason() {
    refused(
        "eso-diverge",
        &["uncertain", "--set", "controller.eso.omega1=2000"],
        &["controller.eso.omega1", "diverge"],
    );
    // At a coarser sample period the same bandwidth becomes unstable.
    refused(
        "eso-diverge-T",
        &["high-bandwidth", "--set", "sample_time=0.005"],
        &["controller.eso.omega1", "diverge"],
    );
}

#[test]
fn bad_flags_are_refused() {
    refused("every-zero", &["uncertain", "--every", "0"], &["--every"]);
    refused(
        "bad-controller",
        &["uncertain", "--controller", "pid"],
        &["pid", "eso-ntd-backstepping", "fuzzy-smc"],
    );
    refused(
        "bad-set",
        &["uncertain", "--set", "novalue"],
        &["novalue", "KEY=VALUE"],
    );
}

#[test]
fn stability_violations_are_warned_but_run() {
    let d = scratch("warn");
    let out = d.join("out");
    let o = auvpf!(&[
        "run",
        "uncertain",
        "--set",
        "controller.k1=0.3",
        "--set",
        "duration=1",
        "-q",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("controller.k1") && stderr(&o).contains("1/2"),
        "{}",
        stderr(&o)
    );
    assert!(out.join("summary.json").exists());
}

#[test]
fn divergence_stops_writes_failed_summary_and_exits_1() {
    let d = scratch("diverge");
    let out = d.join("out");
    let o = auvpf!(&[
        "run",
        "uncertain",
        "--set",
        "plant.scale.m11=1e-12",
        "--set",
        "duration=5",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("non-finite at t ="), "{}", stderr(&o));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "failed");
    let error = summary["error"].as_str().unwrap();
    assert!(
        error.contains("u") && error.contains("t = 0.002"),
        "{error}"
    );
    // What it had is written, complete and parseable.
    let traj = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    assert!(traj.starts_with("t,x,z,theta"));
    assert!(!traj.contains("panicked"));
}

#[test]
fn run_writes_complete_outputs_and_round_trips() {
    let d = scratch("roundtrip");
    let (a, b) = (d.join("a"), d.join("b"));
    let o = auvpf!(&[
        "run",
        "case2",
        "--set",
        "duration=3",
        "--every",
        "7",
        "--out",
        a.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("z_e [m]") && stdout.contains("settling time"),
        "{stdout}"
    );
    let traj = std::fs::read_to_string(a.join("trajectory.csv")).unwrap();
    let mut lines = traj.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let expected = "t,x,z,theta,u,w,q,x_F,z_F,x_e,z_e,v_e,v_los,F_u_cmd,F_q_cmd,F_u,F_q,q_d,omega,\
                    d_u_hat,d_w_hat,d_q_hat,d_v_hat,q_c,q_c_dot,d_u,d_w,d_q,d_v";
    assert_eq!(header.join(","), expected);
    // 3001 samples, every 7th: k = 0, 7, …, 2996 → 429 rows.
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 429);
    assert!(rows.iter().all(|r| r.len() == header.len()));
    assert!((rows[1][0] - 0.007).abs() < 1e-12);
    // No temporary files are left behind.
    for e in std::fs::read_dir(&a).unwrap() {
        let name = e.unwrap().file_name().into_string().unwrap();
        assert!(!name.ends_with(".tmp"), "left {name}");
    }
    // The resolved scenario reproduces the run exactly.
    let resolved = a.join("scenario.toml");
    let o = auvpf!(&[
        "run",
        resolved.to_str().unwrap(),
        "--every",
        "7",
        "--out",
        b.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read(a.join("trajectory.csv")).unwrap(),
        std::fs::read(b.join("trajectory.csv")).unwrap()
    );
    assert_eq!(
        std::fs::read(a.join("summary.json")).unwrap(),
        std::fs::read(b.join("summary.json")).unwrap()
    );
    let text = std::fs::read_to_string(&resolved).unwrap();
    for key in [
        "rk4_substeps",
        "[vehicle.limits]",
        "[plant.scale]",
        "[controller.smc]",
        "seed = 1",
    ] {
        assert!(text.contains(key), "resolved scenario lacks {key}");
    }
}

#[test]
fn baseline_trajectory_has_no_observer_columns() {
    let d = scratch("baseline");
    let out = d.join("out");
    let o = auvpf!(&[
        "run",
        "nominal",
        "--controller",
        "backstepping",
        "--set",
        "duration=1",
        "-q",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let traj = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let header = traj.lines().next().unwrap();
    let columns: Vec<&str> = header.split(',').collect();
    for absent in ["d_u_hat", "d_w_hat", "d_q_hat", "d_v_hat", "q_c", "q_c_dot"] {
        assert!(!columns.contains(&absent), "{header}");
    }
    assert!(header.ends_with("omega,d_u,d_w,d_q,d_v"));
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(summary.contains("\"controller\": \"backstepping\"") && !summary.contains("eso_rms"));
}

#[test]
fn scenarios_lists_and_shows_editable_files() {
    let o = auvpf!(&["scenarios"]);
    assert!(o.status.success());
    let list = String::from_utf8_lossy(&o.stdout);
    let names = [
        "nominal",
        "uncertain",
        "case1",
        "case2",
        "high-bandwidth",
        "remus-zigzag",
        "remus-tanh",
        "ocean",
        "ocean-nav",
        "ocean-current",
        "ocean-waves",
        "ocean-sensors",
        "ocean-actuators",
        "fault-paper-current-step",
        "fault-remus-current-step",
        "fault-paper-dvl-bottom-lock-lost",
        "fault-paper-fin-jam",
        "fault-paper-fin-loss",
        "fault-paper-sensor-dropout",
        "fault-paper-sensor-freeze",
        "fault-paper-sensor-spike",
        "fault-paper-thrust-loss",
        "fault-remus-dvl-bottom-lock-lost",
        "fault-remus-fin-jam",
        "fault-remus-fin-loss",
        "fault-remus-sensor-dropout",
        "fault-remus-sensor-freeze",
        "fault-remus-sensor-spike",
        "fault-remus-thrust-loss",
        "remus-helix",
        "remus-lawnmower",
        "remus-mss-waypoints",
        "remus-lawnmower-sea",
        "remus-lawnmower-nav",
        "fault-remus3d-rudder-jam",
        "fault-remus3d-stern-jam",
        "fault-remus3d-dvl-bottom-lock-lost",
        "fault-remus3d-heading-dropout",
    ];
    assert_eq!(list.lines().count(), names.len(), "{list}");
    for name in names {
        assert!(list.lines().any(|l| l.starts_with(name)), "{name} missing");
        let shown = auvpf!(&["scenarios", "show", name]);
        assert!(shown.status.success());
        let text = String::from_utf8_lossy(&shown.stdout);
        assert!(text.contains(&format!("name = \"{name}\"")));
        // A user can save it and run it as a file.
        let d = scratch(&format!("show-{name}"));
        let f = write(&d, "copy.toml", &text);
        let o = auvpf!(&[
            "run",
            &f,
            "--set",
            "duration=0.5",
            "-q",
            "--out",
            d.join("out").to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        // And `scenarios show` takes the saved file's path as well as the name.
        let again = auvpf!(&["scenarios", "show", &f]);
        assert!(again.status.success(), "{}", stderr(&again));
        assert_eq!(again.stdout, shown.stdout);
    }
    let o = auvpf!(&["scenarios", "show", "nope"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("nominal"));
}

#[test]
fn a_surfacing_after_the_supervisors_abort_is_said_to_be_its_ascent() {
    let dir = scratch("abort-ascent");
    let out = dir.join("out");
    let o = auvpf!(&[
        "run",
        "fault-remus-sensor-dropout",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("\naborted: the supervisor aborted at t = ")
            && e.contains(" (stale_z) and its emergency ascent reached the surface (surfaced: "),
        "{e}"
    );
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(summary.contains("\"status\": \"surfaced\""), "{summary}");
    // A surfacing without an abort stays an error.
    let o = auvpf!(&[
        "run",
        "ocean-waves",
        "--set",
        "duration=110",
        "--out",
        dir.join("waves").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("error: surfaced: "), "{}", stderr(&o));
}
