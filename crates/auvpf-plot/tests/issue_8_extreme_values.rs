//! Issue 8, item 6: `plot` and `report` on a run whose signals reach ±1e308 (a failed run
//! writes such rows) spun forever inside plotters' tick search, whose loop never ends on an
//! infinite axis span; a far-off point also made its rasteriser walk billions of pixels.
//! Axis ranges are now bounded before they reach plotters and lines are clipped to the
//! plot area. Each case must finish in seconds, with every figure written.

use crate::common;

use std::fmt::Write as _;
use std::fs;
use std::path::Path;
use std::sync::mpsc;
use std::thread;
use std::time::{Duration, Instant};

use auvpf_plot::{plot_dir, write_report, Format, PlotOptions};

/// Generous bound for one plot + report of a small directory (normally well under 1 s).
const LIMIT: Duration = Duration::from_secs(30);

/// Runs `f` on a thread and fails the test if it does not finish within [`LIMIT`] (the
/// hung thread is left behind; the test fails either way).
fn within_limit<T: Send + 'static>(what: &str, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    let start = Instant::now();
    thread::spawn(move || {
        let _ = tx.send(f());
    });
    let v = rx
        .recv_timeout(LIMIT)
        .unwrap_or_else(|_| panic!("{what}: still running after {LIMIT:?} (hang)"));
    eprintln!("{what}: {:?}", start.elapsed());
    v
}

/// A run directory whose every column is `value` from row `from` on (rows before are the
/// ordinary synthetic run), with `t` kept increasing.
fn write_extreme_run(dir: &Path, from: usize, value: &str) {
    common::write_run(dir, "eso-ntd-backstepping", 1.0, true);
    let text = fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let mut out = String::new();
    for (i, line) in text.lines().enumerate().take(from + 40) {
        if i == 0 || i <= from {
            let _ = writeln!(out, "{line}");
            continue;
        }
        let mut cells: Vec<String> = line.split(',').map(str::to_owned).collect();
        for c in cells.iter_mut().skip(1) {
            c.clone_from(&value.to_owned());
        }
        let _ = writeln!(out, "{}", cells.join(","));
    }
    fs::write(dir.join("trajectory.csv"), out).unwrap();
}

/// Plots and reports `dir` within the time limit; `figures` is how many figures must be
/// written (8 with drawable data; 0 when no value but t is finite: then every figure is
/// skipped with a notice).
fn plot_and_report(dir: &Path, figures: usize) {
    for format in [Format::Png, Format::Svg] {
        let opts = PlotOptions {
            format,
            ..PlotOptions::default()
        };
        let d = dir.to_path_buf();
        let r = within_limit(&format!("{} {format:?}", dir.display()), move || {
            plot_dir(&d, &opts)
        })
        .unwrap();
        assert_eq!(r.written.len(), figures, "{:?} {:?}", r.written, r.skipped);
        if figures < 8 {
            assert!(r.skipped.iter().any(|n| n.contains("skipped, no data")));
        }
    }
    let d = dir.to_path_buf();
    let html = within_limit(&format!("{} report", dir.display()), move || {
        write_report(&d)
    })
    .unwrap();
    assert!(fs::read_to_string(html).unwrap().contains("</html>"));
}

#[test]
fn plus_minus_1e308_cells_plot_in_seconds() {
    let tmp = tempfile::tempdir().unwrap();
    for (name, v) in [
        ("max", "1e308"),
        ("min", "-1e308"),
        ("fmax", "1.7976931348623157e308"),
    ] {
        let dir = tmp.path().join(name);
        write_extreme_run(&dir, 2, v);
        plot_and_report(&dir, 8);
        // Mixed signs in one column: the span 2e308 is not even representable.
        let dir = tmp.path().join(format!("{name}-mixed"));
        write_extreme_run(&dir, 2, v);
        let text = fs::read_to_string(dir.join("trajectory.csv")).unwrap();
        let flipped = text.replacen(&format!(",{v}"), &format!(",-{v}").replace("--", ""), 40);
        fs::write(dir.join("trajectory.csv"), flipped).unwrap();
        plot_and_report(&dir, 8);
    }
}

#[test]
fn subnormal_nan_and_infinite_cells_plot_in_seconds() {
    let tmp = tempfile::tempdir().unwrap();
    for (name, v) in [
        ("subnormal", "5e-324"),
        ("tiny", "2.2250738585072014e-308"),
        ("nan", "NaN"),
        ("inf", "inf"),
        ("neg-inf", "-inf"),
        ("empty", ""),
    ] {
        let dir = tmp.path().join(name);
        // From row 0: every value but t is extreme, so no finite data is left for some
        // figures; from row 100: extreme values follow ordinary ones.
        let finite = v.parse::<f64>().is_ok_and(f64::is_finite);
        for from in [0, 100] {
            write_extreme_run(&dir, from, v);
            // atan2(±inf, inf) is finite: α is the one drawable signal of an all-inf run.
            let figures = match (from, finite) {
                (0, false) if v.ends_with("inf") => 1,
                (0, false) => 0,
                _ => 8,
            };
            plot_and_report(&dir, figures);
        }
    }
}

#[test]
fn a_sweep_with_extreme_metrics_plots_in_seconds() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("sweep");
    fs::create_dir_all(&dir).unwrap();
    let mut csv = String::from("index,plant.scale.m33,status,error,z_e.rms,z_e.steady_max_abs\n");
    for (i, (p, a, b)) in [
        ("1.0", "1e308", "-1e308"),
        ("1e308", "5e-324", "0.1"),
        ("-1e308", "NaN", "inf"),
        ("1.1", "0.2", "5e-324"),
        ("1.2", "-1e308", "1e-300"),
    ]
    .iter()
    .enumerate()
    {
        let _ = writeln!(csv, "{i},{p},ok,,{a},{b}");
    }
    fs::write(dir.join("runs.csv"), csv).unwrap();
    let d = dir.clone();
    let r = within_limit("sweep png", move || plot_dir(&d, &PlotOptions::default())).unwrap();
    assert_eq!(r.written.len(), 4, "{:?}", r.written);
    let d = dir.clone();
    within_limit("sweep report", move || write_report(&d)).unwrap();
}
