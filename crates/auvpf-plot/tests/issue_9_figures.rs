//! Issue 9, items 2 and 3: references (reference path, true uncertainties, q_d, commands)
//! vanished under the signals that follow them, and the F_q axis was stretched by a 12 kN·m
//! start-up command spike. References are now dashed, darker, 1 px and drawn last; the
//! estimation errors have their own panels; the inputs axis spans the applied inputs and
//! the limits, with the clipped command marked at the edge with its peak.

use crate::common;

use std::fs;
use std::path::Path;

use auvpf_plot::{plot_dir, Format, PlotOptions};

/// Colour of a single run's references (model::REFERENCE).
const REFERENCE: (u8, u8, u8) = (25, 25, 45);
const REFERENCE_HEX: &str = "#19192D";
/// The first palette colour: a single run's main signal.
const MAIN_HEX: &str = "#0072B2";

fn svg() -> PlotOptions {
    PlotOptions {
        format: Format::Svg,
        ..PlotOptions::default()
    }
}

/// The strokes of an SVG's polylines in drawing order, main signal lines (> 100 points)
/// as 'M' and reference dashes as 'R', repeated letters collapsed.
fn draw_sequence(svg: &str) -> String {
    let mut seq = String::new();
    for (stroke, n) in common::polylines(svg) {
        let c = match stroke.as_str() {
            MAIN_HEX if n > 100 => 'M',
            REFERENCE_HEX => 'R',
            _ => continue,
        };
        if !seq.ends_with(c) {
            seq.push(c);
        }
    }
    seq
}

#[test]
fn references_are_drawn_after_their_signals_and_their_colour_is_in_the_image() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    common::write_run(&dir, "eso-ntd-backstepping", 1.0, true);
    plot_dir(&dir, &svg()).unwrap();
    let read = |f: &str| fs::read_to_string(dir.join("plots").join(f)).unwrap();
    // Each of the 4 panels: the estimate, then the true value on top (its legend entry
    // follows, in the reference colour too).
    assert_eq!(draw_sequence(&read("uncertainties.svg")), "MRMRMRMR");
    // q_c, then q_d on top; the second panel (q_c_dot) has no reference.
    assert_eq!(draw_sequence(&read("ntd.svg")), "MRM");
    // The track, then the reference path; the start marker after both.
    let path = read("path.svg");
    assert_eq!(draw_sequence(&path), "MR");
    let last_dash = path.rfind(REFERENCE_HEX).unwrap();
    let marker = path.find("<circle").unwrap();
    assert!(marker > path.find(MAIN_HEX).unwrap() && path[marker..].contains("<circle"));
    assert!(last_dash < path.len());
    // Commands are dashed over the solid applied input (a line style, not just a shade).
    assert_eq!(draw_sequence(&read("inputs.svg")), "MRMR");

    // PNG: the reference colour is drawn (exact pixels; anti-aliased text is grey).
    let png = tmp.path().join("png");
    plot_dir(
        &dir,
        &PlotOptions {
            out_dir: Some(png.clone()),
            ..PlotOptions::default()
        },
    )
    .unwrap();
    for f in ["uncertainties", "ntd", "path", "inputs", "velocities"] {
        let (_, _, ch, px) = common::read_png(&png.join(format!("{f}.png")));
        let n = px
            .chunks(ch)
            .filter(|p| (p[0], p[1], p[2]) == REFERENCE)
            .count();
        assert!(n > 300, "{f}: {n} pixels of the reference colour");
    }
}

#[test]
fn estimation_error_panels_exist() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    common::write_run(&dir, "eso-ntd-backstepping", 1.0, true);
    plot_dir(&dir, &svg()).unwrap();
    let s = fs::read_to_string(dir.join("plots/estimation_errors.svg")).unwrap();
    let texts = common::texts(&s);
    for caption in [
        "surge: d_u − d̂_u",
        "heave: d_w − d̂_w",
        "pitch: d_q − d̂_q",
        "attack-angle rate: d_v − d̂_v",
    ] {
        assert!(texts.iter().any(|t| t == caption), "{caption} in {texts:?}");
    }
    // The legend carries summary.json's eso_rms of each channel, with its unit.
    assert!(
        texts
            .iter()
            .any(|t| t == "true − estimate (RMS 0.001500 m/s²)"),
        "{texts:?}"
    );
    assert!(texts
        .iter()
        .any(|t| t == "true − estimate (RMS 7.200e-4 rad/s²)"));
    // One long error line per panel.
    let long = common::polylines(&s)
        .into_iter()
        .filter(|l| l.1 > 100)
        .count();
    assert_eq!(long, 4);
}

/// Replaces column `name` of `dir/trajectory.csv` by `f(t, old value)`.
fn edit_column(dir: &Path, name: &str, f: impl Fn(f64, f64) -> f64) {
    let text = fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let i = header.split(',').position(|c| c == name).unwrap();
    let mut out = format!("{header}\n");
    for l in lines {
        let mut cells: Vec<String> = l.split(',').map(str::to_owned).collect();
        let t: f64 = cells[0].parse().unwrap();
        cells[i] = format!("{}", f(t, cells[i].parse().unwrap()));
        out += &cells.join(",");
        out.push('\n');
    }
    fs::write(dir.join("trajectory.csv"), out).unwrap();
}

/// The numeric y tick labels of the panel whose axis description is `y_desc`, read from
/// the SVG: the tick texts between that panel's caption and the next.
fn numbers_between(svg: &str, from: &str, to: Option<&str>) -> Vec<f64> {
    let texts = common::texts(svg);
    let a = texts.iter().position(|t| t == from).unwrap();
    let b = to.map_or(texts.len(), |to| {
        texts.iter().position(|t| t == to).unwrap()
    });
    texts[a..b]
        .iter()
        .filter_map(|t| t.parse::<f64>().ok())
        .collect()
}

#[test]
fn inputs_axis_stays_near_the_limits_and_marks_the_command_spike() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    common::write_run(&dir, "eso-ntd-backstepping", 1.0, true);
    // A 12 kN·m command spike at t = 0.5 s (the applied input stays saturated).
    edit_column(&dir, "F_q_cmd", |t, v| {
        if (0.45..0.55).contains(&t) {
            12_000.0
        } else {
            v
        }
    });
    plot_dir(&dir, &svg()).unwrap();
    let s = fs::read_to_string(dir.join("plots/inputs.svg")).unwrap();
    // The F_q panel's tick labels (y ticks and the time axis, which ends at 60 s).
    let ticks = numbers_between(&s, "pitch moment F_q", None);
    let y_ticks: Vec<f64> = ticks.iter().copied().filter(|v| v.abs() >= 500.0).collect();
    let top = y_ticks.iter().copied().fold(0.0, f64::max);
    assert!(
        (2000.0..=2.0 * 2000.0).contains(&top),
        "largest tick {top} of {ticks:?}: the axis must stay within 2× the 2000 N·m limit"
    );
    let texts = common::texts(&s);
    assert!(texts.iter().any(|t| t == "peak 12.0 kN·m"), "{texts:?}");
    assert!(texts.iter().any(|t| t == "command beyond the axis"));
    // The triangle marker: a filled polygon in the command's (reference) colour.
    let polygon = s.split("<polygon").nth(1).expect("a triangle marker");
    assert!(
        polygon[..polygon.find("/>").unwrap()].contains(REFERENCE_HEX),
        "{polygon}"
    );
}

/// A REMUS 100 run: its inputs are a few N and N·m against the paper vehicle's ±2000
/// limits, so the limits are named off-scale instead of flattening the forces, and the
/// propeller and stern planes get a figure of their own with their real limits.
#[test]
fn remus_runs_draw_their_actuators_with_their_limits() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("remus");
    let source = auvpf_sim::builtin::resolve("remus-tanh").unwrap();
    let (s, _) = auvpf_sim::Scenario::load(&source, &["duration=20".into()]).unwrap();
    auvpf_campaign::output::run_to_dir(&s, &dir, 10).unwrap();
    plot_dir(&dir, &svg()).unwrap();
    let inputs = fs::read_to_string(dir.join("plots/inputs.svg")).unwrap();
    let texts = common::texts(&inputs);
    assert!(
        texts.iter().any(|t| t.contains("limit ±2000 N off-scale")),
        "{texts:?}"
    );
    assert!(!texts.iter().any(|t| t == "limit ±2000 N"), "{texts:?}");
    let a = texts
        .iter()
        .position(|t| t.starts_with("surge force F_u"))
        .unwrap();
    let b = texts
        .iter()
        .position(|t| t.starts_with("pitch moment F_q"))
        .unwrap();
    let forces: Vec<f64> = texts[a..b].iter().filter_map(|t| t.parse().ok()).collect();
    let top = forces.iter().copied().fold(0.0, f64::max);
    assert!(
        top < 500.0,
        "F_u ticks {forces:?}: the axis must follow the forces"
    );
    let act = fs::read_to_string(dir.join("plots/actuators.svg")).unwrap();
    let texts = common::texts(&act);
    // In its first 20 s the fin works against its lower stop only: that limit is drawn,
    // the upper one named off-scale; the propeller's ±n_max are far from its speed.
    for t in [
        "propeller speed n — limit ±261.8 rad/s off-scale",
        "actual",
        "commanded",
        "limit −0.2618 rad (−15.00°)",
        "stern plane δ (positive pitches the nose down) — limit +0.2618 rad (+15.00°) off-scale",
        "δ (°)",
    ] {
        assert!(texts.iter().any(|x| x == t), "{t} in {texts:?}");
    }
}
