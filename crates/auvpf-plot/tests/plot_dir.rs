//! `plot_dir` on synthetic run, compare, baseline and sweep directories.

use crate::common;

use std::collections::HashSet;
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

/// File names (without directory) of the written files.
fn names(written: &[std::path::PathBuf]) -> Vec<String> {
    written
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect()
}

/// SVG options.
fn svg() -> PlotOptions {
    PlotOptions {
        format: Format::Svg,
        ..PlotOptions::default()
    }
}

#[test]
fn run_dir_png_figures_are_valid_and_not_blank() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    common::write_run(&dir, "eso-ntd-backstepping", 1.0, true);
    let report = plot_dir(&dir, &PlotOptions::default()).unwrap();
    let expected: Vec<String> = RUN_FIGURES.iter().map(|n| format!("{n}.png")).collect();
    assert_eq!(names(&report.written), expected);
    assert!(report.skipped.is_empty(), "{:?}", report.skipped);
    for path in &report.written {
        assert_eq!(path.parent().unwrap(), dir.join("plots"));
        let (w, h, ch, px) = common::read_png(path);
        assert_eq!((w, h), (1200, 800), "{}", path.display());
        // Plot area: below the title, right of the y labels.
        let (colours, ink) = common::pixel_stats((w, ch, &px), (120, 60, 1180, 780));
        assert!(colours > 20, "{}: only {colours} colours", path.display());
        assert!(
            ink > 20_000,
            "{}: only {ink} non-white pixels",
            path.display()
        );
        // Title strip: glyphs of the embedded font.
        let (_, title_ink) = common::pixel_stats((w, ch, &px), (0, 0, 1200, 40));
        assert!(title_ink > 500, "{}: title not rendered", path.display());
    }
}

#[test]
fn svg_series_have_the_decimated_number_of_points() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    common::write_run(&dir, "eso-ntd-backstepping", 1.0, true);
    let out = tmp.path().join("figs");
    let opts = PlotOptions {
        out_dir: Some(out.clone()),
        ..svg()
    };
    let report = plot_dir(&dir, &opts).unwrap();
    assert_eq!(report.written.len(), RUN_FIGURES.len());
    for p in &report.written {
        let s = fs::read_to_string(p).unwrap();
        assert!(s.trim_start().starts_with("<svg") && s.trim_end().ends_with("</svg>"));
        assert!(s.contains("viewBox=\"0 0 1200 800\""));
        assert!(
            !common::polylines(&s).is_empty(),
            "{}: no polyline",
            p.display()
        );
    }
    let (t, z_e) = (
        common::read_column(&dir, "t"),
        common::read_column(&dir, "z_e"),
    );
    assert_eq!(t.len(), common::SAMPLES);
    let expected = decimate(&t, &z_e, DEFAULT_MAX_POINTS).len();
    assert!(expected <= DEFAULT_MAX_POINTS && expected > DEFAULT_MAX_POINTS / 2);
    let errors = fs::read_to_string(out.join("errors.svg")).unwrap();
    let lines = common::polylines(&errors);
    let long: Vec<usize> = lines.iter().map(|l| l.1).filter(|&n| n > 100).collect();
    assert_eq!(long.len(), 4, "x_e, z_e, |z_e|, v_e − v_LOS: {long:?}");
    assert!(long.contains(&expected), "{long:?} vs {expected}");
    // |z_e| is its upper envelope: at most one point per time column (1000).
    assert!(long[2] <= 1000 && long[2] > 500, "{long:?}");
    let texts = common::texts(&errors);
    for label in [
        "t (s)",
        "x_e (m)",
        "z_e (m)",
        "|z_e| (m)",
        "v_e − v_LOS (rad)",
    ] {
        assert!(
            texts.iter().any(|t| t == label),
            "axis label {label} in {texts:?}"
        );
    }
    assert!(texts
        .iter()
        .any(|t| t.contains("synthetic &lt;sine&gt; &amp; co")));
}

#[test]
fn inputs_show_saturation_limits() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    common::write_run(&dir, "eso-ntd-backstepping", 1.0, true);
    plot_dir(&dir, &svg()).unwrap();
    let s = fs::read_to_string(dir.join("plots/inputs.svg")).unwrap();
    let texts = common::texts(&s);
    assert!(texts.iter().any(|t| t == "limit ±2000 N"), "{texts:?}");
    assert!(texts.iter().any(|t| t == "limit ±2000 N·m"));
    for label in ["applied", "commanded"] {
        assert_eq!(texts.iter().filter(|t| *t == label).count(), 2);
    }
    let velocities = fs::read_to_string(dir.join("plots/velocities.svg")).unwrap();
    assert!(common::texts(&velocities)
        .iter()
        .any(|t| t == "u_d = 2 m/s"));
}

#[test]
fn comparison_overlays_one_colour_per_controller() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("cmp");
    common::write_compare(&dir);
    let report = plot_dir(&dir, &svg()).unwrap();
    let expected: Vec<String> = RUN_FIGURES.iter().map(|n| format!("{n}.svg")).collect();
    assert_eq!(names(&report.written), expected);
    let s = fs::read_to_string(dir.join("plots/errors.svg")).unwrap();
    let long: Vec<(String, usize)> = common::polylines(&s)
        .into_iter()
        .filter(|l| l.1 > 100)
        .collect();
    assert_eq!(long.len(), 12, "4 panels × 3 controllers");
    let strokes: HashSet<&str> = long.iter().map(|l| l.0.as_str()).collect();
    assert_eq!(strokes.len(), 3, "{strokes:?}");
    let texts = common::texts(&s);
    for (name, _, _) in common::CONTROLLERS {
        assert_eq!(
            texts.iter().filter(|t| *t == name).count(),
            3,
            "legend entries of {name}"
        );
    }
    assert!(texts.iter().any(|t| t.contains("comparison")));
    // Controllers without an ESO: true uncertainties drawn, estimates noted as missing.
    let unc = fs::read_to_string(dir.join("plots/uncertainties.svg")).unwrap();
    let unc_texts = common::texts(&unc);
    // The synthetic true uncertainties are the same in every run: drawn once.
    assert_eq!(
        unc_texts
            .iter()
            .filter(|t| *t == "true (every run)")
            .count(),
        4,
        "{unc_texts:?}"
    );
    assert!(!unc_texts.iter().any(|t| t == "backstepping true"));
    assert!(unc_texts
        .iter()
        .any(|t| t == "eso-ntd-backstepping estimate"));
    assert!(!unc_texts.iter().any(|t| t == "backstepping estimate"));
    for name in ["backstepping", "fuzzy-smc"] {
        let note = format!("uncertainties: {name} has no d_u_hat, d_w_hat, d_q_hat, d_v_hat");
        assert!(
            report.skipped.iter().any(|n| n.starts_with(&note)),
            "{:?}",
            report.skipped
        );
    }
}

#[test]
fn comparison_png_has_controller_colours() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("cmp");
    common::write_compare(&dir);
    let report = plot_dir(&dir, &PlotOptions::default()).unwrap();
    assert_eq!(report.written.len(), RUN_FIGURES.len());
    let (w, _, ch, px) = common::read_png(&dir.join("plots/errors.png"));
    // The three series colours of the palette must all appear.
    for rgb in [(0u8, 114u8, 178u8), (213, 94, 0), (0, 158, 115)] {
        let found = px.chunks(ch).any(|p| (p[0], p[1], p[2]) == rgb);
        assert!(found, "colour {rgb:?} missing (width {w})");
    }
}

#[test]
fn baseline_run_skips_estimates_and_ntd_with_notices() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("bs");
    common::write_run(&dir, "backstepping", 1.0, false);
    let report = plot_dir(&dir, &PlotOptions::default()).unwrap();
    let written = names(&report.written);
    assert!(written.contains(&"uncertainties.png".to_owned()));
    assert!(!written.contains(&"ntd.png".to_owned()));
    assert!(!written.contains(&"estimation_errors.png".to_owned()));
    assert_eq!(written.len(), RUN_FIGURES.len() - 2);
    assert!(!dir.join("plots/ntd.png").exists());
    let notes = report.skipped.join("\n");
    assert!(
        notes.contains("ntd: skipped, no run has a q_c column"),
        "{notes}"
    );
    assert!(
        notes.contains("estimation_errors: skipped, no run has a d_u_hat column"),
        "{notes}"
    );
    assert!(
        notes.contains("uncertainties: backstepping has no d_u_hat"),
        "{notes}"
    );
    assert!(
        report.skipped.iter().all(|n| !n.contains('\n')),
        "one line each"
    );
}

#[test]
fn sweep_dir_gives_histograms_and_scatters() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("sweep");
    common::write_sweep(&dir, 40);
    let report = plot_dir(&dir, &PlotOptions::default()).unwrap();
    let written: HashSet<String> = names(&report.written).into_iter().collect();
    let metrics = ["z_e_steady_max_abs", "z_e_rms", "u_err_rms", "effort_F_q"];
    for m in metrics {
        assert!(written.contains(&format!("hist_{m}.png")), "{written:?}");
        for p in ["plant_scale_m33", "plant_scale_d33"] {
            assert!(
                written.contains(&format!("scatter_{m}_vs_{p}.png")),
                "{written:?}"
            );
        }
    }
    assert_eq!(written.len(), 4 + 8);
    for p in &report.written {
        let (w, h, ch, px) = common::read_png(p);
        assert_eq!((w, h), (1200, 800));
        let (colours, ink) = common::pixel_stats((w, ch, &px), (120, 60, 1180, 780));
        assert!(
            colours > 10 && ink > 5_000,
            "{}: {colours} colours, {ink} ink",
            p.display()
        );
    }
    assert!(report
        .skipped
        .iter()
        .any(|n| n.contains("1 of 40 runs not ok")));
}

#[test]
fn sweep_scatter_has_one_marker_per_successful_run() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("sweep");
    common::write_sweep(&dir, 25);
    plot_dir(&dir, &svg()).unwrap();
    let s = fs::read_to_string(dir.join("plots/scatter_z_e_rms_vs_plant_scale_m33.svg")).unwrap();
    // 24 data markers plus the legend's marker.
    assert_eq!(s.matches("<circle").count(), 24 + 1);
    assert!(common::texts(&s)
        .iter()
        .any(|t| t == "plant.scale.m33 (factor)"));
}

#[test]
fn sweep_without_key_metrics_plots_every_numeric_metric() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("sweep");
    fs::create_dir_all(&dir).unwrap();
    let csv = "index,controller.k1,status,error,x_e.rms,note,tv_F_u\n\
               0,1,ok,,0.1,a,5\n1,2,ok,,0.2,b,6\n2,3,ok,,0.15,c,7\n";
    fs::write(dir.join("runs.csv"), csv).unwrap();
    let report = plot_dir(&dir, &PlotOptions::default()).unwrap();
    let mut written = names(&report.written);
    written.sort();
    assert_eq!(
        written,
        [
            "hist_tv_F_u.png",
            "hist_x_e_rms.png",
            "scatter_tv_F_u_vs_controller_k1.png",
            "scatter_x_e_rms_vs_controller_k1.png"
        ]
    );
    assert!(report.skipped.iter().any(|n| n.contains("no stats.json")));
}

#[test]
fn errors_name_the_file_and_reason() {
    let tmp = tempfile::tempdir().unwrap();
    let empty = tmp.path().join("empty");
    fs::create_dir_all(&empty).unwrap();
    let e = plot_dir(&empty, &PlotOptions::default()).unwrap_err();
    assert!(matches!(e, PlotError::UnknownDir { .. }), "{e}");

    let bad = tmp.path().join("bad");
    fs::create_dir_all(&bad).unwrap();
    fs::write(bad.join("trajectory.csv"), "t,x\n0,1\n0.1,2,3\n").unwrap();
    let e = plot_dir(&bad, &PlotOptions::default()).unwrap_err();
    assert!(matches!(e, PlotError::Csv { line: 3, .. }), "{e}");
    assert!(e.to_string().contains("trajectory.csv:3"), "{e}");

    fs::write(bad.join("trajectory.csv"), "time,x\n0,1\n").unwrap();
    let e = plot_dir(&bad, &PlotOptions::default()).unwrap_err();
    assert!(e.to_string().contains("no column named t"), "{e}");

    let small = PlotOptions {
        width: 10,
        ..PlotOptions::default()
    };
    assert!(matches!(
        plot_dir(&bad, &small),
        Err(PlotError::Options { .. })
    ));
    assert!(matches!(
        plot_dir(Path::new("/nonexistent/x"), &PlotOptions::default()),
        Err(PlotError::Io { .. })
    ));

    let cmp = tmp.path().join("cmp");
    fs::create_dir_all(&cmp).unwrap();
    fs::write(cmp.join("comparison.json"), "{not json").unwrap();
    let e = plot_dir(&cmp, &PlotOptions::default()).unwrap_err();
    assert!(matches!(e, PlotError::Json { .. }) && e.to_string().contains("comparison.json"));
}

#[test]
fn format_parses_from_cli_strings() {
    assert_eq!("PNG".parse::<Format>().unwrap(), Format::Png);
    assert_eq!("svg".parse::<Format>().unwrap().extension(), "svg");
    assert!("pdf".parse::<Format>().is_err());
}

#[test]
fn sweep_scatter_is_coloured_by_controller() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("sweep");
    fs::create_dir_all(&dir).unwrap();
    let csv = "index,controller,plant.scale.m33,status,error,z_e.rms\n\
               0,backstepping,0.9,ok,,0.5\n1,fuzzy-smc,0.9,ok,,0.4\n\
               2,backstepping,1.1,ok,,0.6\n3,fuzzy-smc,1.1,failed,\"x, y\",\n";
    fs::write(dir.join("runs.csv"), csv).unwrap();
    let report = plot_dir(&dir, &svg()).unwrap();
    assert_eq!(
        names(&report.written),
        ["hist_z_e_rms.svg", "scatter_z_e_rms_vs_plant_scale_m33.svg"]
    );
    assert!(!report.skipped.iter().any(|n| n.contains("not numeric")));
    let s = fs::read_to_string(&report.written[1]).unwrap();
    let texts = common::texts(&s);
    assert!(
        texts.iter().any(|t| t == "backstepping (N = 2)"),
        "{texts:?}"
    );
    assert!(texts.iter().any(|t| t == "fuzzy-smc (N = 1)"), "{texts:?}");
}

#[test]
fn start_markers_have_the_legend_colour() {
    // Issue 9, item 5: the legend's `start` dot had the first controller's colour while each
    // run's start was drawn in its own, so the legend named a colour not drawn.
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("cmp");
    common::write_compare(&dir);
    plot_dir(&dir, &svg()).unwrap();
    let s = fs::read_to_string(dir.join("plots/path.svg")).unwrap();
    let fills: Vec<&str> = s
        .split("<circle")
        .skip(1)
        .map(|c| {
            let f = &c[c.find("fill=\"").unwrap() + 6..];
            &f[..f.find('"').unwrap()]
        })
        .collect();
    // Three start markers and one legend symbol, all the same colour.
    assert_eq!(fills.len(), 4, "{fills:?}");
    assert!(fills.iter().all(|f| *f == fills[0]), "{fills:?}");
}
