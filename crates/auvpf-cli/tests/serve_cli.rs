//! `auvpf serve` end to end: its run directory is `auvpf run`'s byte for byte, the timing
//! is reported, refused privileges are warnings (exit 0), bad options exit 2.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_auvpf");

fn auvpf(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().expect("binary runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("serve_cli-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Runs `args --out OUT`, expects success, returns stdout.
fn ok(args: &[&str], out: &Path) -> String {
    let mut all = args.to_vec();
    all.extend(["--out", out.to_str().unwrap()]);
    let o = auvpf(&all);
    assert!(o.status.success(), "{all:?}: {}", text(&o.stderr));
    text(&o.stdout)
}

/// Each of `files` is the same bytes (and not empty) in directories `a` and `b`.
fn same_files(a: &Path, b: &Path, files: &[&str]) {
    for f in files {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(x.len() > 100, "{f}");
        assert!(
            x == y,
            "{f} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

#[test]
fn the_served_run_directory_is_auvpf_runs_byte_for_byte() {
    let dir = scratch("same");
    let (a, b) = (dir.join("served"), dir.join("run"));
    let common = ["ocean", "--set", "duration=0.4", "--every", "1"];
    let stdout = ok(
        &[&["serve"], &common[..], &["--rate", "20000"]].concat(),
        &a,
    );
    assert!(
        stdout.starts_with(
            "ocean with eso-ntd-backstepping: ok, 401 ticks at 20000 Hz (period 50.00 µs)"
        ),
        "{stdout}"
    );
    assert!(stdout.contains("\nwake latency "), "{stdout}");
    assert!(stdout.contains("\ndeadline misses: "), "{stdout}");
    ok(&[&["run"], &common[..], &["--quiet"]].concat(), &b);
    same_files(&a, &b, &["trajectory.csv", "summary.json", "scenario.toml"]);
    let timing: serde_json::Value =
        serde_json::from_slice(&std::fs::read(a.join("timing.json")).unwrap()).unwrap();
    let t = &timing["timing"];
    assert_eq!(timing["scenario"], "ocean");
    assert_eq!(t["ticks"], 401);
    assert_eq!(t["latency"]["count"], 401);
    assert_eq!(t["period_ns"], 50_000);
    let (p50, p99, max) = (
        t["latency"]["p50_ns"].as_i64().unwrap(),
        t["latency"]["p99_ns"].as_i64().unwrap(),
        t["latency"]["max_ns"].as_i64().unwrap(),
    );
    assert!(0 <= p50 && p50 <= p99 && p99 <= max, "{t}");
}

#[test]
fn duration_shortens_the_scenario_and_its_toml_reruns_it() {
    let dir = scratch("duration");
    let (a, b) = (dir.join("served"), dir.join("again"));
    let args = [
        "serve",
        "case2",
        "--rate",
        "10000",
        "--duration",
        "0.0205",
        "--every",
        "1",
    ];
    let stdout = ok(&args, &a);
    // ⌈0.0205 · 10 000⌉ = 205 ticks: duration = 204 samples of 1 ms.
    assert!(stdout.contains(": ok, 205 ticks at 10000 Hz"), "{stdout}");
    let toml = a.join("scenario.toml");
    ok(
        &["run", toml.to_str().unwrap(), "--every", "1", "--quiet"],
        &b,
    );
    same_files(&a, &b, &["trajectory.csv", "summary.json"]);
}

/// Whether this process runs as root (`id -u`).
fn root() -> bool {
    let o = Command::new("id").arg("-u").output().expect("id runs");
    text(&o.stdout).trim() == "0"
}

#[test]
fn refused_privileges_are_warnings_and_the_loop_runs() {
    // Unprivileged for real: as root, drop to `nobody` with no locked-memory allowance
    // (prlimit, setpriv: util-linux); otherwise this user already is unprivileged.
    let args = [
        "serve",
        "uncertain",
        "--duration",
        "0.05",
        "--fifo",
        "10",
        "--mlock",
    ];
    let o = if root() {
        Command::new("prlimit")
            .args([
                "--memlock=0:0",
                "setpriv",
                "--reuid=65534",
                "--regid=65534",
                "--clear-groups",
            ])
            .arg(BIN)
            .args(args)
            .output()
            .expect("prlimit and setpriv run")
    } else {
        Command::new("prlimit")
            .arg("--memlock=0:0")
            .arg(BIN)
            .args(args)
            .output()
            .expect("prlimit runs")
    };
    let (out, err) = (text(&o.stdout), text(&o.stderr));
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(
        err.contains(
            "warning: sched_setscheduler(SCHED_FIFO, 10) refused: Operation not permitted \
             (os error 1) (SCHED_FIFO needs root or CAP_SYS_NICE); running under the normal \
             scheduler\n"
        ),
        "{err}"
    );
    assert!(
        err.contains(
            "warning: mlockall(MCL_CURRENT | MCL_FUTURE) refused: Operation not permitted"
        ),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        out.starts_with(
            "uncertain with eso-ntd-backstepping: ok, 50 ticks at 1000 Hz (period 1000.00 µs), \
             normal scheduler, memory not locked\n"
        ),
        "{out}"
    );
}

#[test]
fn bad_options_exit_2_naming_the_option() {
    for (args, needle) in [
        (
            vec!["--rate", "0"],
            "--rate: 0 Hz is not a rate in (0, 100000] Hz",
        ),
        (vec!["--rate", "1e6"], "--rate: 1000000 Hz"),
        (
            vec!["--duration=-2"],
            "--duration: -2 s is not a positive duration",
        ),
        (
            vec!["--duration", "0"],
            "--duration: 0 s is not a positive duration",
        ),
        (vec!["--fifo", "0"], "'--fifo <PRIO>': 0 is not in 1..=99"),
        (
            vec!["--fifo", "100"],
            "'--fifo <PRIO>': 100 is not in 1..=99",
        ),
    ] {
        let mut all = vec!["serve", "uncertain"];
        all.extend(args);
        let o = auvpf(&all);
        assert_eq!(o.status.code(), Some(2), "{all:?}");
        assert!(
            text(&o.stderr).contains(needle),
            "{all:?}: {}",
            text(&o.stderr)
        );
    }
}
