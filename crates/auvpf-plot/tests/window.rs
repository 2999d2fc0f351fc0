//! `PlotOptions::window`: windowed figures and refused windows.

use crate::common;

use std::fs;
use std::path::Path;

use auvpf_plot::{decimate, plot_dir, Format, PlotError, PlotOptions, DEFAULT_MAX_POINTS};

/// The run/compare figure names, in order.
const RUN_FIGURES: [&str; 8] = [
    "path",
    "errors",
    "velocities",
    "inputs",
    "uncertainties",
    "estimation_errors",
    "ntd",
    "attack",
];

/// SVG options with a time window, written to `out`.
fn windowed(out: &Path, window: (f64, f64)) -> PlotOptions {
    PlotOptions {
        format: Format::Svg,
        out_dir: Some(out.to_path_buf()),
        window: Some(window),
        ..PlotOptions::default()
    }
}

/// `(xs[i], ys[i])` for the samples with t0 ≤ t[i] ≤ t1, decimated as `plot_dir` does.
fn expected_count(t: &[f64], xs: &[f64], ys: &[f64], (t0, t1): (f64, f64)) -> usize {
    let (wx, wy): (Vec<f64>, Vec<f64>) = t
        .iter()
        .zip(xs.iter().zip(ys))
        .filter(|(t, _)| (t0..=t1).contains(*t))
        .map(|(_, (&x, &y))| (x, y))
        .unzip();
    decimate(&wx, &wy, DEFAULT_MAX_POINTS).len()
}

/// Point counts of the polylines with more than `min` points.
fn long_lines(svg: &str, min: usize) -> Vec<usize> {
    common::polylines(svg)
        .into_iter()
        .map(|l| l.1)
        .filter(|&n| n > min)
        .collect()
}

#[test]
fn windowed_svg_polylines_have_the_decimated_count_of_the_windowed_data() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    common::write_run(&dir, "eso-ntd-backstepping", 1.0, true);
    let col = |name| common::read_column(&dir, name);
    let (t, x_e, z_e, x, z, x_f, z_f) = (
        col("t"),
        col("x_e"),
        col("z_e"),
        col("x"),
        col("z"),
        col("x_F"),
        col("z_F"),
    );
    // A short window (every sample drawn) and a long one (decimated).
    for (window, title) in [
        ((20.0, 25.0), "(t = 20–25 s)"),
        ((5.0, 45.5), "(t = 5–45.5 s)"),
    ] {
        let out = tmp.path().join(format!("w{}", window.0));
        let report = plot_dir(&dir, &windowed(&out, window)).unwrap();
        let names: Vec<String> = report
            .written
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        let expected: Vec<String> = RUN_FIGURES.iter().map(|n| format!("{n}.svg")).collect();
        assert_eq!(names, expected, "file names do not change");
        for p in &report.written {
            let s = fs::read_to_string(p).unwrap();
            let texts = common::texts(&s);
            assert!(
                texts.iter().any(|t| t.ends_with(title)),
                "{}: no title with {title}",
                p.display()
            );
        }

        let n_x_e = expected_count(&t, &t, &x_e, window);
        let n_z_e = expected_count(&t, &t, &z_e, window);
        let in_window = t
            .iter()
            .filter(|t| (window.0..=window.1).contains(*t))
            .count();
        assert!(n_z_e < t.len() && n_z_e <= in_window);
        let errors = fs::read_to_string(out.join("errors.svg")).unwrap();
        let lines = long_lines(&errors, 100);
        assert_eq!(lines.len(), 4, "x_e, z_e, |z_e|, v_e − v_LOS: {lines:?}");
        assert_eq!(lines[0], n_x_e, "x_e panel");
        assert_eq!(lines[1], n_z_e, "z_e panel");

        let path = fs::read_to_string(out.join("path.svg")).unwrap();
        let lines = long_lines(&path, 100);
        let (n_ref, n_track) = (
            expected_count(&t, &x_f, &z_f, window),
            expected_count(&t, &x, &z, window),
        );
        assert_eq!(lines, [n_track], "track (the reference path is dashed)");
        // The dashed reference path: many 2-point dashes, spread over the windowed x range.
        let dashes: Vec<_> = common::polylines(&path)
            .into_iter()
            .filter(|l| l.0 == "#19192D")
            .collect();
        assert!(dashes.len() > 20 && n_ref > 100, "{} dashes", dashes.len());
        assert!(common::texts(&path).iter().any(|t| t == "window start"));
    }
    // The short window is drawn at full resolution.
    let short = fs::read_to_string(tmp.path().join("w20/errors.svg")).unwrap();
    assert_eq!(long_lines(&short, 100), [501, 501, 501, 501]);
}

#[test]
fn windowed_compare_has_every_controller() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("cmp");
    common::write_compare(&dir);
    let out = tmp.path().join("figs");
    let report = plot_dir(&dir, &windowed(&out, (10.0, 12.0))).unwrap();
    assert_eq!(report.written.len(), RUN_FIGURES.len());
    let errors = fs::read_to_string(out.join("errors.svg")).unwrap();
    assert_eq!(long_lines(&errors, 100), vec![201; 12], "4 panels × 3 runs");
}

#[test]
fn bad_windows_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    common::write_run(&dir, "eso-ntd-backstepping", 1.0, true);
    let last = (common::SAMPLES - 1) as f64 * common::DT;
    for w in [
        (f64::NAN, 10.0),
        (0.0, f64::INFINITY),
        (f64::NEG_INFINITY, 3.0),
        (5.0, 5.0),
        (10.0, 2.0),
        (last + 1.0, last + 100.0),
        (-20.0, -1.0),
        (1.001, 1.009), // between two samples
    ] {
        let opts = PlotOptions {
            window: Some(w),
            ..PlotOptions::default()
        };
        match plot_dir(&dir, &opts) {
            Err(PlotError::Options { reason }) => {
                assert!(reason.contains("window"), "{w:?}: {reason}");
            }
            other => panic!("{w:?}: {other:?}"),
        }
    }
    assert!(!dir.join("plots").exists(), "nothing written");
    // Partly outside the data is fine.
    let opts = PlotOptions {
        window: Some((last - 1.0, last + 100.0)),
        ..PlotOptions::default()
    };
    assert_eq!(
        plot_dir(&dir, &opts).unwrap().written.len(),
        RUN_FIGURES.len()
    );
}

#[test]
fn window_is_ignored_with_a_notice_for_sweeps() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("sweep");
    common::write_sweep(&dir, 10);
    let opts = PlotOptions {
        window: Some((1.0, 2.0)),
        ..PlotOptions::default()
    };
    let report = plot_dir(&dir, &opts).unwrap();
    assert!(!report.written.is_empty());
    assert!(
        report
            .skipped
            .iter()
            .any(|n| n.contains("window t = 1–2 s ignored")),
        "{:?}",
        report.skipped
    );
}
