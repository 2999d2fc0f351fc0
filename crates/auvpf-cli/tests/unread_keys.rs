//! Silent no-ops (issue 30, item 3): a `[controller]` key that the selected controller
//! never reads is refused when tuned (every evaluation would score the same) and named in
//! a warning when set or varied (the run is the same as without it); a key some selected
//! controller reads, or a key outside `[controller]`, passes without a word.

use std::path::Path;
use std::process::{Command, Output};

fn auvpf(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_auvpf"))
        .args(args)
        .current_dir(cwd)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const PID_READS: &str = "not read by pid-depth (it reads controller.kind, controller.u_d, ";

#[test]
fn tuning_a_key_the_controller_never_reads_is_refused_before_any_run() {
    let tmp = tempfile::tempdir().unwrap();
    let o = auvpf(
        &[
            "tune",
            "remus-tanh",
            "--controller",
            "pid-depth",
            "--param",
            "controller.k1=0.2:20:log",
            "--budget",
            "4",
            "--out",
            "t",
        ],
        tmp.path(),
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("--param controller.k1=0.2:20:log: "), "{e}");
    assert!(
        e.contains(PID_READS) && e.contains("so it changes nothing"),
        "{e}"
    );
    assert!(!tmp.path().join("t").exists(), "nothing is written");
}

#[test]
fn setting_an_unread_key_warns_and_changes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let plain = auvpf(
        &["run", "uncertain", "--set", "duration=2", "--out", "a"],
        tmp.path(),
    );
    assert!(plain.status.success(), "{}", stderr(&plain));
    assert!(
        !stderr(&plain).contains("not read by"),
        "{}",
        stderr(&plain)
    );
    let unread = auvpf(
        &[
            "run",
            "uncertain",
            "--set",
            "duration=2",
            "--set",
            "controller.pid.k_pz=7",
            "--out",
            "b",
        ],
        tmp.path(),
    );
    assert!(unread.status.success(), "{}", stderr(&unread));
    let e = stderr(&unread);
    assert!(
        e.contains("warning: --set controller.pid.k_pz: not read by eso-ntd-backstepping"),
        "{e}"
    );
    let a = std::fs::read(tmp.path().join("a/trajectory.csv")).unwrap();
    let b = std::fs::read(tmp.path().join("b/trajectory.csv")).unwrap();
    assert!(a == b, "the unread key changed the run");
    // A key the controller reads, and a key outside [controller], pass silently.
    let read = auvpf(
        &[
            "run",
            "uncertain",
            "--set",
            "duration=2",
            "--set",
            "controller.k1=2",
            "--set",
            "plant.scale.m11=0.9",
            "--out",
            "c",
        ],
        tmp.path(),
    );
    assert!(read.status.success(), "{}", stderr(&read));
    assert!(!stderr(&read).contains("not read by"), "{}", stderr(&read));
}

#[test]
fn a_varied_key_warns_only_when_no_swept_controller_reads_it() {
    let tmp = tempfile::tempdir().unwrap();
    let sweep = |controllers: &str, out: &str| {
        auvpf(
            &[
                "sweep",
                "uncertain",
                "--set",
                "duration=1",
                "--vary",
                "controller.eso.omega1=grid:10:20:2",
                "--controllers",
                controllers,
                "--out",
                out,
                "-q",
            ],
            tmp.path(),
        )
    };
    let o = sweep("pid-depth,fuzzy-smc", "s1");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(
            "warning: --vary controller.eso.omega1: not read by pid-depth, fuzzy-smc, so"
        ),
        "{}",
        stderr(&o)
    );
    let o = sweep("pid-depth,eso-ntd-backstepping", "s2");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stderr(&o).contains("not read by"), "{}", stderr(&o));
}

#[test]
fn compare_judges_a_set_key_by_every_compared_controller() {
    let tmp = tempfile::tempdir().unwrap();
    let compare = |key: &str, out: &str| {
        auvpf(
            &[
                "compare",
                "uncertain",
                "--set",
                "duration=1",
                "--set",
                key,
                "--out",
                out,
            ],
            tmp.path(),
        )
    };
    // k1 is Controller 1's and backstepping's: read by some compared controller.
    let o = compare("controller.k1=2", "c1");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stderr(&o).contains("not read by"), "{}", stderr(&o));
    // The PID gains are read by none of the paper's three.
    let o = compare("controller.pid.k_pz=2", "c2");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("warning: --set controller.pid.k_pz: not read by "),
        "{}",
        stderr(&o)
    );
}
