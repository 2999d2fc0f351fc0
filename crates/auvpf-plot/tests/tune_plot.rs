//! `auvpf plot DIR` and `auvpf report DIR` on a tune directory (issue 17, item 2): the
//! objective against the evaluation index with the best so far and the +∞ evaluations, and
//! each tuned parameter against the evaluation index.

use crate::common;

use auvpf_campaign::tune::{run_tune, TuneSpec};
use auvpf_plot::{plot_dir, write_report, Format, PlotOptions};
use std::fs;
use std::path::Path;

/// A small real tune: ω1 ≥ 2000 rad/s is invalid at T = 1 ms, and the start (1900 rad/s)
/// is close to it, so some evaluations score +∞.
fn write_tune(dir: &Path) -> (u64, u64, u64) {
    let spec = TuneSpec {
        scenario: "uncertain".into(),
        set: vec!["duration=1".into(), "controller.eso.omega1=1900".into()],
        params: vec![
            "controller.eso.omega1=1000:4000:log".into(),
            "controller.delta=3:30".into(),
        ],
        objective: Some("z_e.iae".into()),
        budget: 20,
        seed: 4,
        ..TuneSpec::default()
    };
    let (plan, _) = spec.resolve().unwrap();
    let r = run_tune(&plan, dir, &|_| {}).unwrap();
    let res = r.def.result.unwrap();
    (res.evaluations, res.failed, res.best_evaluation)
}

#[test]
fn tune_dir_draws_objective_and_parameters_against_evaluation() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("tune");
    let (n, failed, best) = write_tune(&dir);
    assert!(failed > 0 && failed < n, "{failed} of {n} failed");
    let report = plot_dir(&dir, &PlotOptions::default()).unwrap();
    let names: Vec<String> = report
        .written
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["objective.png", "parameters.png"]);
    for path in &report.written {
        let (w, h, ch, px) = common::read_png(path);
        assert_eq!((w, h), (1200, 800));
        let (colours, ink) = common::pixel_stats((w, ch, &px), (120, 60, 1180, 780));
        assert!(
            colours > 10 && ink > 5_000,
            "{}: {colours} colours, {ink} ink",
            path.display()
        );
    }
    let svg = PlotOptions {
        format: Format::Svg,
        out_dir: Some(tmp.path().join("svg")),
        ..PlotOptions::default()
    };
    plot_dir(&dir, &svg).unwrap();
    let text = fs::read_to_string(tmp.path().join("svg/objective.svg")).unwrap();
    let labels = common::texts(&text);
    assert!(
        labels
            .iter()
            .any(|t| *t == format!("best: evaluation {best}")),
        "{labels:?}"
    );
    assert!(
        labels
            .iter()
            .any(|t| t.starts_with(&format!("{failed} scored +inf"))),
        "{labels:?}"
    );
    // The best-so-far line has a point from the first finite evaluation on.
    let csv = fs::read_to_string(dir.join("tune.csv")).unwrap();
    let first_finite = csv
        .lines()
        .skip(1)
        .position(|l| l.split(',').nth(5) != Some("inf"))
        .unwrap() as u64;
    assert!(
        common::polylines(&text)
            .iter()
            .any(|(_, pts)| *pts as u64 == n - first_finite),
        "{:?}",
        common::polylines(&text)
    );
    let params = fs::read_to_string(tmp.path().join("svg/parameters.svg")).unwrap();
    let labels = common::texts(&params);
    for key in [
        "controller.eso.omega1 of each evaluation",
        "controller.delta of each evaluation",
    ] {
        assert!(labels.iter().any(|t| t == key), "{key}: {labels:?}");
    }
    let html = fs::read_to_string(write_report(&dir).unwrap()).unwrap();
    assert!(html.contains("fig-objective") && html.contains("best_objective"));
}
