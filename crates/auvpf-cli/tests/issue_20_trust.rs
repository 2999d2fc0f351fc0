//! Issue 20 ("Trust, round 2") and issue 30 item 2, through the command line: each test
//! reproduces what the issue found and failed before the fix.

use auvpf_testkit::auvpf;
use auvpf_testkit::cli::{scratch, stderr};
use auvpf_testkit::csv::Table;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn dir(name: &str) -> PathBuf {
    scratch(env!("CARGO_TARGET_TMPDIR"), &format!("issue_20-{name}"))
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

/// Item 1: `sensors.z.quantum = 1e-320` made every row 29 cells under a 35-column header
/// (exit 0, "ok"). Now a grid finer than the doubles leaves the reading as it is, every
/// row has the header's cells, and the measured columns are there and finite.
#[test]
fn a_sub_resolution_quantum_gives_whole_rows_and_finite_measurements() {
    let d = dir("quantum");
    let o = auvpf!(&[
        "run",
        "uncertain",
        "--set",
        "sensors.z.quantum=1e-320",
        "--set",
        "duration=10",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let t = Table::read(&d.join("trajectory.csv")); // panics on a short row
    assert_eq!(t.header.len(), 35);
    assert!(t.column("z_meas").iter().all(|v| v.is_finite()));
    assert!(t.column("q_c").iter().all(|v| v.is_finite()));
    assert_eq!(summary(&d)["status"], "ok");
}

/// Item 1: `sensors.noise_scale = 1e308` with the typical sensors did the same. The
/// measurement is now one the controller refuses: the run fails, names the time and what
/// was refused, exits 1, and its rows are still whole.
#[test]
fn a_noise_the_controller_cannot_use_fails_the_run_never_ok() {
    let d = dir("noise");
    let o = auvpf!(&[
        "run",
        "uncertain",
        "--set",
        "sensors.preset=typical",
        "--set",
        "sensors.noise_scale=1e308",
        "--set",
        "duration=10",
        "--out",
        d.to_str().unwrap(),
    ]);
    let err = stderr(&o);
    match o.status.code() {
        Some(1) => {
            let s = summary(&d);
            assert_eq!(s["status"], "failed", "{s}");
            let why = s["error"].as_str().unwrap();
            assert!(why.contains("refused") && why.contains("t = "), "{why}");
            assert!(err.contains("refused"), "{err}");
            Table::read(&d.join("trajectory.csv"));
        }
        // Refused before the run, naming the key, is as good.
        Some(2) => assert!(err.contains("sensors."), "{err}"),
        other => panic!("exit {other:?}: {err}"),
    }
}

/// Item 4: finite parameters that give a non-finite command at t = 0 ran ("diverged at
/// t = 0 s", or "ok" for k1 = 1e300). Now each is bad input: exit 2, its key named,
/// nothing written.
#[test]
fn parameters_that_break_the_first_command_are_bad_input() {
    for (set, key) in [
        ("vehicle.m11=5e-324", "vehicle.m11"),
        ("controller.k1=1e300", "controller.k1"),
        ("controller.ntd.r=1e300", "controller.ntd.r"),
        ("controller.ntd.h=1e-300", "controller.ntd.h"),
        ("initial.z=1e300", "initial.z"),
    ] {
        let d = dir("domains");
        let out = d.join("out");
        let o = auvpf!(&[
            "run",
            "uncertain",
            "--set",
            set,
            "--out",
            out.to_str().unwrap()
        ]);
        assert_eq!(o.status.code(), Some(2), "{set}: {}", stderr(&o));
        assert!(
            stderr(&o).contains(&format!("`{key}`")),
            "{set}: {}",
            stderr(&o)
        );
        assert!(!out.exists(), "{set}: something was written");
    }
}

/// Item 2: any failed write to stderr panicked (exit 101). Now a diagnostic that cannot
/// be written is dropped and the exit code is what it would have been.
#[test]
fn a_full_or_closed_stderr_never_changes_the_exit_code() {
    let d = dir("stderr");
    let full = || fs::File::create("/dev/full").unwrap();
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_auvpf"))
            .args(args)
            .stdout(Stdio::null())
            .stderr(full())
            .status()
            .unwrap()
            .code()
    };
    let out = d.join("run");
    // A warning (steady_after >= duration) on stderr; success otherwise.
    let args = [
        "run",
        "uncertain",
        "--set",
        "duration=1",
        "--out",
        out.to_str().unwrap(),
    ];
    assert_eq!(run(&args), Some(0));
    assert_eq!(run(&["run", "nosuch"]), Some(2));
    assert_eq!(run(&["run", "uncertain", "--nosuch-flag"]), Some(2));
    // A diverging run's error message: exit 1.
    let failed = d.join("failed");
    let args = [
        "run",
        "uncertain",
        "--set",
        "sensors.preset=typical",
        "--set",
        "sensors.noise_scale=1e308",
        "--set",
        "duration=1",
        "--out",
        failed.to_str().unwrap(),
    ];
    let code = run(&args);
    assert!(matches!(code, Some(1) | Some(2)), "{code:?}");
    // `sweep … 2>&1 | head -1`: stderr is a pipe whose reader has gone.
    let sweep = d.join("sweep");
    let mut child = Command::new(env!("CARGO_BIN_EXE_auvpf"))
        .args([
            "sweep",
            "nominal",
            "--runs",
            "4",
            "--set",
            "duration=0.2",
            "--out",
            sweep.to_str().unwrap(),
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stderr.take());
    assert_eq!(child.wait().unwrap().code(), Some(0));
    assert!(sweep.join("runs.csv").exists());
}

/// Item 5: two sweeps into one directory: one said "wrote" over the other's rows. Now
/// the second writer is refused at once (exit 1, a clear message) while the first
/// finishes with its own rows; the other writing commands are refused likewise.
#[test]
fn a_second_writer_is_refused_at_once() {
    let d = dir("lock");
    let out = d.join("sweep");
    let o = out.to_str().unwrap();
    let first = Command::new(env!("CARGO_BIN_EXE_auvpf"))
        .args([
            "sweep",
            "nominal",
            "--runs",
            "40",
            "--set",
            "duration=30",
            "--threads",
            "1",
            "--vary",
            "controller.k1=uniform:1:2",
            "--out",
            o,
            "-q",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until the first sweep has started writing (its manifest says so).
    let t0 = Instant::now();
    while !out.join("manifest.json").exists() {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "the first sweep never started"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let seconds = [
        vec![
            "sweep",
            "nominal",
            "--runs",
            "3",
            "--set",
            "duration=0.2",
            "--out",
            o,
        ],
        vec!["run", "nominal", "--set", "duration=0.2", "--out", o],
        vec!["compare", "nominal", "--set", "duration=0.2", "--out", o],
        vec![
            "tune",
            "nominal",
            "--controller",
            "backstepping",
            "--param",
            "controller.k1=1:3",
            "--budget",
            "4",
            "--set",
            "duration=0.2",
            "--out",
            o,
        ],
    ];
    for args in &seconds {
        let start = Instant::now();
        let second = auvpf!(args);
        assert_eq!(
            second.status.code(),
            Some(1),
            "{args:?}: {}",
            stderr(&second)
        );
        assert!(
            stderr(&second).contains("another auvpf process is writing into this directory"),
            "{args:?}: {}",
            stderr(&second)
        );
        assert!(
            start.elapsed() < Duration::from_secs(5),
            "{args:?} was not refused at once"
        );
    }
    let done = first.wait_with_output().unwrap();
    assert!(
        done.status.success(),
        "{}",
        String::from_utf8_lossy(&done.stderr)
    );
    let rows = Table::read(&out.join("runs.csv"));
    assert_eq!(rows.rows.len(), 40, "the first sweep's own rows");
    // Once it is done, the directory can be written again.
    let again = auvpf!(&[
        "sweep",
        "nominal",
        "--runs",
        "3",
        "--set",
        "duration=0.2",
        "--out",
        o
    ]);
    assert!(again.status.success(), "{}", stderr(&again));
}

/// Item 8: `--out` naming an existing file failed only after the simulation ran; now it
/// is bad input before anything runs.
#[test]
fn an_out_that_is_a_file_is_refused_before_anything_runs() {
    let d = dir("outfile");
    let file = d.join("taken");
    fs::write(&file, "mine").unwrap();
    for args in [
        vec!["run", "uncertain", "--out"],
        vec![
            "sweep",
            "nominal",
            "--runs",
            "2",
            "--set",
            "duration=0.2",
            "--out",
        ],
        vec!["compare", "nominal", "--set", "duration=0.2", "--out"],
    ] {
        let mut args = args.clone();
        args.push(file.to_str().unwrap());
        let start = Instant::now();
        let o = auvpf!(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("not a directory"), "{}", stderr(&o));
        assert!(
            start.elapsed() < Duration::from_secs(5),
            "{args:?} ran first"
        );
        assert_eq!(fs::read_to_string(&file).unwrap(), "mine");
    }
}

fn sweep_shard(d: &Path, name: &str) -> PathBuf {
    let out = d.join(name);
    let o = auvpf!(&[
        "sweep",
        "nominal",
        "--runs",
        "3",
        "--set",
        "duration=0.2",
        "--shard",
        "1/1",
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    out
}

/// Item 6: `merge … --out <existing run dir>` left the old `trajectory.csv`, and `plot`
/// then drew the old run under the sweep's manifest. Now the writer removes the files of
/// the kinds it owns that its manifest does not list, and readers read listed files only.
#[test]
fn a_writer_removes_what_its_manifest_does_not_list() {
    let d = dir("merge");
    let run = d.join("run");
    let r = run.to_str().unwrap();
    assert!(
        auvpf!(&["run", "nominal", "--set", "duration=1", "--out", r])
            .status
            .success()
    );
    let shard = sweep_shard(&d, "shard");
    let o = auvpf!(&["merge", shard.to_str().unwrap(), "--out", r]);
    assert!(o.status.success(), "{}", stderr(&o));
    for old in ["trajectory.csv", "summary.json", "scenario.toml"] {
        assert!(
            !run.join(old).exists(),
            "{old} of the old run is still there"
        );
    }
    let plots = d.join("plots");
    let o = auvpf!(&["plot", r, "--out", plots.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let drawn: Vec<String> = fs::read_dir(&plots)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(
        !drawn.iter().any(|f| f.starts_with("path")),
        "a run's figure: {drawn:?}"
    );
}

/// Item 6: a manifest with `"files": []`, or without its kind's main file, was accepted.
#[test]
fn a_manifest_that_lists_nothing_or_not_its_main_file_is_refused() {
    let d = dir("manifest");
    let run = d.join("run");
    let r = run.to_str().unwrap();
    assert!(
        auvpf!(&["run", "nominal", "--set", "duration=1", "--out", r])
            .status
            .success()
    );
    let path = run.join("manifest.json");
    let m: serde_json::Value = serde_json::from_str(&fs::read_to_string(&path).unwrap()).unwrap();
    let mut empty = m.clone();
    empty["files"] = serde_json::json!([]);
    let mut no_summary = m.clone();
    no_summary["files"] = serde_json::Value::Array(
        m["files"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|f| f["path"] != "summary.json")
            .cloned()
            .collect(),
    );
    for bad in [empty, no_summary] {
        fs::write(&path, serde_json::to_string(&bad).unwrap()).unwrap();
        for cmd in ["plot", "report"] {
            let o = auvpf!(&[cmd, r]);
            assert!(!o.status.success(), "{cmd} accepted {bad}");
            assert!(stderr(&o).contains("does not list"), "{}", stderr(&o));
        }
    }
}

/// Runs `args` and gives up after `limit`: Some(exit code), or None if it hung.
fn within(args: &[&str], limit: Duration) -> Option<i32> {
    let mut child = Command::new(env!("CARGO_BIN_EXE_auvpf"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        if let Some(s) = child.try_wait().unwrap() {
            return s.code();
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            return None;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Item 7: a `trajectory.csv` that is a symlink to `/dev/zero`, or a FIFO given as the
/// scenario file, read forever. Non-regular files are refused.
#[test]
fn non_regular_files_are_refused_not_read_forever() {
    let d = dir("hang");
    let run = d.join("run");
    let r = run.to_str().unwrap();
    assert!(
        auvpf!(&["run", "nominal", "--set", "duration=1", "--out", r])
            .status
            .success()
    );
    fs::remove_file(run.join("trajectory.csv")).unwrap();
    std::os::unix::fs::symlink("/dev/zero", run.join("trajectory.csv")).unwrap();
    let limit = Duration::from_secs(20);
    assert_eq!(within(&["plot", r], limit), Some(1), "plot of /dev/zero");
    assert_eq!(
        within(&["report", r], limit),
        Some(1),
        "report of /dev/zero"
    );
    // The same in a directory without a manifest (read as it is, but still bounded).
    fs::remove_file(run.join("manifest.json")).unwrap();
    assert!(
        within(&["plot", r], limit).is_some(),
        "unmanaged plot of /dev/zero hung"
    );
    let fifo = d.join("scenario.toml");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    assert_eq!(
        within(&["run", fifo.to_str().unwrap()], limit),
        Some(2),
        "a FIFO scenario"
    );
}

/// Issue 30, item 2: `auvpf run uncertain --plot`, then a re-run into the same
/// directory, left the old `plots/*.png` beside the new data. The writer now removes
/// the figures of the data it replaces.
#[test]
fn a_re_run_removes_the_figures_of_the_old_data() {
    let d = dir("figures");
    let run = d.join("run");
    let r = run.to_str().unwrap();
    let o = auvpf!(&[
        "run",
        "nominal",
        "--set",
        "duration=2",
        "--plot",
        "--out",
        r
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let figures = |dir: &Path| fs::read_dir(dir.join("plots")).map_or(0, |it| it.count());
    assert!(figures(&run) > 0, "--plot drew nothing");
    let o = auvpf!(&[
        "run",
        "nominal",
        "--set",
        "duration=2",
        "--set",
        "controller.k1=2",
        "--out",
        r
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(figures(&run), 0, "figures of the old data remain");
    assert!(!run.join("report.html").exists());
}
