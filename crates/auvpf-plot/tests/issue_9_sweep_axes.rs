//! Issue 9, item 1: with one plant that never settles among 1000, the histogram of
//! `z_e.steady_max_abs` was one bar at 0 and every scatter a flat line. Each metric's axis
//! is now chosen from its values: log for more than two decades, else clipped to a robust
//! range with the outliers drawn at the edge and counted; `--log` / `--linear` override.

use crate::common;

use std::fmt::Write as _;
use std::fs;
use std::path::Path;

use auvpf_plot::{plot_dir, write_report, AxisChoice, Format, PlotOptions};

/// 200 runs: z_e.steady_max_abs ≈ 2 mm with one planted outlier of 4.3 m (run 7), and
/// u_err.rms that is 0 for some runs (so no log axis) with one outlier of 50; run 3 failed.
fn write_sweep(dir: &Path) {
    fs::create_dir_all(dir).unwrap();
    let mut s = String::from("index,plant.scale.m11,status,error,z_e.steady_max_abs,u_err.rms\n");
    for i in 0..200 {
        let m11 = 0.7 + 0.003 * f64::from(i);
        if i == 3 {
            let _ = writeln!(s, "{i},{m11},failed,diverged,,");
            continue;
        }
        let z = if i == 7 {
            4.3
        } else {
            0.002 + 1e-5 * f64::from(i % 17)
        };
        let u = match i {
            11 => 50.0,
            _ if i % 5 == 0 => 0.0,
            _ => 0.01 + 1e-4 * f64::from(i % 13),
        };
        let _ = writeln!(s, "{i},{m11},ok,,{z},{u}");
    }
    fs::write(dir.join("runs.csv"), s).unwrap();
}

fn svg(dir: &Path, out: &str, scale: AxisChoice) -> impl Fn(&str) -> String {
    let out = dir.join(out);
    let opts = PlotOptions {
        format: Format::Svg,
        out_dir: Some(out.clone()),
        scale,
        ..PlotOptions::default()
    };
    plot_dir(dir, &opts).unwrap();
    move |f: &str| fs::read_to_string(out.join(f)).unwrap()
}

#[test]
fn a_planted_outlier_gets_a_log_axis() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("sweep");
    write_sweep(&dir);
    let read = svg(&dir, "auto", AxisChoice::Auto);
    for f in [
        "hist_z_e_steady_max_abs.svg",
        "scatter_z_e_steady_max_abs_vs_plant_scale_m11.svg",
    ] {
        let texts = common::texts(&read(f));
        assert!(
            texts
                .iter()
                .any(|t| t == "z_e.steady_max_abs (m, log scale)"),
            "{f}: {texts:?}"
        );
        // Decade tick labels, and the footer counts the failed run.
        for tick in ["0.01", "0.1", "1"] {
            assert!(
                texts.iter().any(|t| t == tick),
                "{f}: tick {tick} in {texts:?}"
            );
        }
        assert!(
            texts
                .iter()
                .any(|t| t.contains("1 failed run(s) not shown")),
            "{f}"
        );
    }
    // The lone outlier's bar is labelled with its count.
    let hist = common::texts(&read("hist_z_e_steady_max_abs.svg"));
    assert!(hist.iter().any(|t| t == "1"), "{hist:?}");
    // --linear: the old axis, no log.
    let read = svg(&dir, "linear", AxisChoice::Linear);
    let texts = common::texts(&read("hist_z_e_steady_max_abs.svg"));
    assert!(
        texts.iter().any(|t| t == "z_e.steady_max_abs (m)"),
        "{texts:?}"
    );
}

#[test]
fn outliers_among_zeros_are_clipped_marked_and_counted() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("sweep");
    write_sweep(&dir);
    let read = svg(&dir, "auto", AxisChoice::Auto);
    let scatter = read("scatter_u_err_rms_vs_plant_scale_m11.svg");
    let texts = common::texts(&scatter);
    assert!(
        texts.iter().any(|t| t == "u_err.rms (m/s)"),
        "linear: {texts:?}"
    );
    assert!(
        texts
            .iter()
            .any(|t| t == "runs: 1 outlier(s) beyond the axis"),
        "{texts:?}"
    );
    // 198 in-range markers + the legend's circle; one triangle (+ its legend symbol).
    assert_eq!(scatter.matches("<circle").count(), 198 + 1);
    assert_eq!(scatter.matches("<polygon").count(), 1 + 1);
    // The y ticks stay near the bulk (≤ 0.02), not up to 50: every number drawn is an
    // x tick (m11 in [0.7, 1.297]) or a y tick ≤ 0.02, and there are y ticks. (It said
    // `≤ 1.3 || == 0`, which a y axis up to 1.3 also passed: issue 20, item 9.)
    let numbers: Vec<f64> = texts.iter().filter_map(|t| t.parse().ok()).collect();
    let x_tick = |v: f64| (0.7..=1.3).contains(&v);
    assert!(
        numbers.iter().all(|&v| x_tick(v) || v <= 0.02),
        "{numbers:?}"
    );
    assert!(
        numbers.iter().any(|&v| v > 0.0 && v <= 0.02),
        "no y ticks: {numbers:?}"
    );
    let hist = common::texts(&read("hist_u_err_rms.svg"));
    assert!(hist.iter().any(|t| t == "1 above"), "{hist:?}");
    // The report's captions count outliers and failed runs.
    let html = fs::read_to_string(write_report(&dir).unwrap()).unwrap();
    assert!(
        html.contains("Outliers: 1 above the axis (max 50.00)."),
        "caption"
    );
    assert!(html.contains("1 failed run is not shown."));
    assert!(html.contains("Logarithmic axis: the values span more than two decades."));
}
