//! Issue 8, item 6: `auvpf run uncertain --set initial.z=1e308 --plot` never finished: the
//! failed run's rows reach ±1e308 and plotting them spun forever in plotters' tick search.
//! The run, its figures and `auvpf report` on it must now finish in seconds.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Runs `auvpf ARGS`, killing it after `limit`; returns the exit code.
fn auvpf_within(args: &[&str], limit: Duration) -> Option<i32> {
    let mut child = Command::new(env!("CARGO_BIN_EXE_auvpf"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("binary runs");
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            return status.code();
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!("auvpf {args:?} still running after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn plotting_a_run_that_reached_1e308_finishes() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("issue_8_plot_hang");
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.to_str().unwrap();
    let limit = Duration::from_secs(60);
    let run = [
        "run",
        "uncertain",
        "--set",
        // 1e308 is now refused before the run (issue 20, item 4: the controller cannot
        // use it at t = 0); 1e150 m below the path is a start it can use, and the run's
        // values (z, z_e ~ 1e150) are as extreme for the figures.
        "initial.z=1e150",
        "--plot",
        "-q",
        "--out",
        d,
    ];
    assert_eq!(auvpf_within(&run, limit), Some(0), "the run finishes");
    assert!(dir.join("plots/errors.png").is_file());
    assert_eq!(
        auvpf_within(&["plot", d, "--format", "svg"], limit),
        Some(0)
    );
    assert_eq!(auvpf_within(&["report", d], limit), Some(0));
    assert!(dir.join("report.html").is_file());
}
