//! Issue 9, item 4: figures were drawn from the recorded samples (100 Hz by default), so
//! the 1 kHz chatter of Case 2 was invisible and nothing said so. Figures drawn from an
//! [`Envelope`] of every sample show sample-rate behaviour; figures drawn from a decimated
//! `trajectory.csv` say so in their footer and caption, with how to get full rate.

use crate::common;

use std::fmt::Write as _;
use std::fs;
use std::path::Path;

use auvpf_plot::{
    plot_dir, plot_dir_full_rate, write_report, Envelope, Format, FullRate, PlotOptions,
};

/// Columns of the synthetic chattering run.
const COLS: [&str; 5] = ["t", "x_e", "z_e", "v_e", "v_los"];

/// Sample k of a run at T = 1 ms whose z_e chatters: +0.1 on even samples, −0.1 on odd
/// ones, on top of a slow decay. Every 10th sample (k even) only ever sees +0.1.
fn row(k: u32) -> [f64; 5] {
    let t = f64::from(k) * 1e-3;
    let chatter = if k.is_multiple_of(2) { 0.1 } else { -0.1 };
    [t, 0.0, (-t).exp() + chatter, 0.0, 0.0]
}

/// A run directory recording every 10th of 5001 samples, T = 1 ms.
fn write_decimated_run(dir: &Path) {
    fs::create_dir_all(dir).unwrap();
    let mut csv = COLS.join(",") + "\n";
    for k in (0..=5000).step_by(10) {
        let r = row(k);
        let cells: Vec<String> = r.iter().map(|v| format!("{v}")).collect();
        let _ = writeln!(csv, "{}", cells.join(","));
    }
    fs::write(dir.join("trajectory.csv"), csv).unwrap();
    fs::write(
        dir.join("scenario.toml"),
        "name = \"chatter\"\nsample_time = 0.001\nduration = 5.0\n",
    )
    .unwrap();
}

/// The y pixel extent of the z_e panel's data polyline(s) in an errors.svg.
fn z_e_pixel_span(svg: &str) -> f64 {
    let lines: Vec<&str> = svg.split("<polyline").skip(1).collect();
    // errors: x_e, z_e, |z_e| and course error panels; the z_e line is the second long one.
    let long: Vec<&&str> = lines
        .iter()
        .filter(|l| l[..l.find("/>").unwrap()].matches(',').count() > 200)
        .collect();
    let tag = long[1];
    let pts = tag.split("points=\"").nth(1).unwrap();
    let pts = &pts[..pts.find('"').unwrap()];
    let ys: Vec<f64> = pts
        .split_whitespace()
        .map(|p| p.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    // The spread in the last fifth, where the decay is flat and only chatter is left.
    let tail = &ys[ys.len() * 4 / 5..];
    let (lo, hi) = tail
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, &y| {
            (a.0.min(y), a.1.max(y))
        });
    hi - lo
}

#[test]
fn full_rate_envelopes_show_chatter_that_decimation_hides() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    write_decimated_run(&dir);
    let opts = |out: &str| PlotOptions {
        format: Format::Svg,
        out_dir: Some(tmp.path().join(out)),
        ..PlotOptions::default()
    };

    plot_dir(&dir, &opts("csv")).unwrap();
    let decimated = fs::read_to_string(tmp.path().join("csv/errors.svg")).unwrap();
    let texts = common::texts(&decimated);
    assert!(
        texts.iter().any(|t| t
            .starts_with("Decimated: every 10th sample (100 Hz) of trajectory.csv")
            && t.contains("--plot")),
        "{texts:?}"
    );

    let mut env = Envelope::new(&COLS, 5.0).unwrap();
    for k in 0..=5000 {
        env.push(&row(k));
    }
    let mut full = FullRate::new();
    full.insert("anything", env);
    plot_dir_full_rate(&dir, &opts("full"), &full).unwrap();
    let drawn = fs::read_to_string(tmp.path().join("full/errors.svg")).unwrap();
    let texts = common::texts(&drawn);
    assert!(
        texts
            .iter()
            .any(|t| t.starts_with("Every simulated sample, T = 1 ms: min/max envelope")),
        "{texts:?}"
    );
    // The chatter (±0.1 on a panel of ~1.3 units and ~110 px, one of four) spans ~17
    // pixels at full rate and nothing in the decimated record.
    let (d, f) = (z_e_pixel_span(&decimated), z_e_pixel_span(&drawn));
    assert!(d < 3.0, "decimated tail spread {d} px");
    assert!(f > 12.0, "full-rate tail spread {f} px");

    // The report (always from trajectory.csv) states the decimation in its captions.
    let html = fs::read_to_string(write_report(&dir).unwrap()).unwrap();
    assert!(html.contains("Decimated: every 10th sample (100 Hz) of trajectory.csv"));
}
