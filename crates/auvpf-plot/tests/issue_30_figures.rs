//! Issue 30, item 6: the figures as a newcomer opened them. The last time tick was 140 on
//! a 150 s run; the 2.4 mm steady error was invisible beside the 3.5 m transient; peak
//! labels had no unit, mixed number formats, stacked over the traces with half-clipped
//! triangles; the REMUS propeller axis spanned ±n_max around a 100–230 rad/s signal, δ had
//! no degrees, and the four commands were all near-black; Fig. 22 drew the same true signal
//! twice over the narrow observer's estimate; the path's depth axis could end short of the
//! reference's start; a tune's objective axis was set by two outliers. Each test checks the
//! drawn SVG for the property that was missing.

use crate::common;

use std::fmt::Write as _;
use std::fs;
use std::path::Path;

use auvpf_plot::{plot_dir, Format, PlotOptions};
use auvpf_sim::Scenario;

fn svg() -> PlotOptions {
    PlotOptions {
        format: Format::Svg,
        ..PlotOptions::default()
    }
}

/// A built-in scenario with overrides.
fn scenario(name: &str, set: &[&str]) -> Scenario {
    let source = auvpf_sim::builtin::resolve(name).unwrap();
    let set: Vec<String> = set.iter().map(|s| (*s).to_owned()).collect();
    Scenario::load(&source, &set).unwrap().0
}

/// A run directory of `name` (with overrides) in `dir`, its figures drawn as SVG.
fn run_dir(dir: &Path, name: &str, set: &[&str]) {
    auvpf_campaign::output::run_to_dir(&scenario(name, set), dir, 10).unwrap();
    plot_dir(dir, &svg()).unwrap();
}

/// A comparison of `controllers` on `name` in `dir`, its figures drawn as SVG.
fn compare_dir(dir: &Path, name: &str, controllers: &[&str]) {
    let base = scenario(name, &[]);
    let runs: Vec<(String, Scenario)> = controllers
        .iter()
        .map(|c| {
            let kind = format!("controller.kind=\"{c}\"");
            ((*c).to_owned(), scenario(name, &[kind.as_str()]))
        })
        .collect();
    auvpf_campaign::compare::compare_variants(&base.name, &runs, dir, 10).unwrap();
    plot_dir(dir, &svg()).unwrap();
}

fn read(dir: &Path, figure: &str) -> String {
    fs::read_to_string(dir.join("plots").join(format!("{figure}.svg"))).unwrap()
}

/// x of the vertical grid lines of an SVG (light and bold mesh lines).
fn vertical_grid(svg: &str) -> Vec<f64> {
    common::elements(svg, "line")
        .into_iter()
        .filter(|l| {
            let s = common::attr(l, "stroke");
            s == "#EEEEEE" || s == "#D7D7D7"
        })
        .filter(|l| common::attr(l, "x1") == common::attr(l, "x2"))
        .map(|l| common::attr(l, "x1").parse().unwrap())
        .collect()
}

/// The left and right ends of the plot areas: the outermost vertical grid lines (time axes
/// start and end on ticks).
fn plot_left_right(svg: &str) -> (f64, f64) {
    let xs = vertical_grid(svg);
    let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (lo, hi)
}

/// The numbers of the lowest row of numeric labels: the bottom panel's time ticks.
fn bottom_ticks(svg: &str) -> Vec<f64> {
    let numbers: Vec<(f64, f64)> = common::texts_at(svg)
        .into_iter()
        .filter_map(|(t, _, y)| Some((t.parse::<f64>().ok()?, y)))
        .collect();
    let bottom = numbers
        .iter()
        .map(|n| n.1)
        .fold(f64::NEG_INFINITY, f64::max);
    numbers
        .into_iter()
        .filter(|n| n.1 == bottom)
        .map(|n| n.0)
        .collect()
}

#[test]
fn time_axes_end_where_the_data_end() {
    let tmp = tempfile::tempdir().unwrap();
    for (duration, set) in [(150.0, "duration=150"), (137.0, "duration=137")] {
        let dir = tmp.path().join(format!("run-{duration}"));
        run_dir(&dir, "uncertain", &[set]);
        for figure in ["errors", "inputs", "velocities", "uncertainties"] {
            let ticks = bottom_ticks(&read(&dir, figure));
            let last = ticks.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            assert!(
                last >= 0.95 * duration && last <= 1.1 * duration,
                "{figure} of a {duration} s run: time ticks {ticks:?}"
            );
        }
    }
}

#[test]
fn the_steady_error_shows_beside_the_transient_on_a_log_panel() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    run_dir(&dir, "uncertain", &[]);
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let steady = summary["metrics"]["z_e"]["steady_max_abs"]
        .as_f64()
        .unwrap();
    let peak = summary["metrics"]["z_e"]["max_abs"].as_f64().unwrap();
    assert!(steady < 0.01 && peak > 3.0, "{steady} {peak}");
    let s = read(&dir, "errors");
    let texts = common::texts(&s);
    let a = texts
        .iter()
        .position(|t| t.starts_with("cross-track error magnitude |z_e|, log scale"))
        .expect("a log |z_e| panel");
    let b = texts
        .iter()
        .position(|t| t.starts_with("course error"))
        .unwrap();
    let panel = &texts[a..b];
    assert!(panel.iter().any(|t| t == "|z_e| (m)"), "{panel:?}");
    // The legend gives the steady max with its unit; the axis reaches below it and above
    // the transient, so that both read off it.
    let legend = format!(
        "|z_e| (steady max {} m)",
        auvpf_campaign::compare::format_value(steady)
    );
    assert!(panel.contains(&legend), "{legend} in {panel:?}");
    let ticks: Vec<f64> = panel.iter().filter_map(|t| t.parse().ok()).collect();
    let y_ticks: Vec<f64> = ticks
        .iter()
        .copied()
        .filter(|v| *v > 0.0 && *v < 10.0)
        .collect();
    assert!(
        y_ticks.iter().any(|v| *v <= steady) && y_ticks.iter().any(|v| *v >= 1.0),
        "{y_ticks:?}"
    );
}

#[test]
fn peak_labels_carry_units_in_one_notation_in_a_row_inside_the_plot() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("cmp");
    compare_dir(
        &dir,
        "uncertain",
        &["eso-ntd-backstepping", "backstepping", "fuzzy-smc"],
    );
    let s = read(&dir, "inputs");
    let (left, right) = plot_left_right(&s);
    // Each label is a white box followed by its text.
    let mut boxes: Vec<(f64, f64, String)> = Vec::new();
    for chunk in s.split("<rect").skip(1) {
        let (tag, rest) = chunk.split_at(chunk.find('>').unwrap());
        let next = rest[1..].trim_start();
        let Some(text) = next.strip_prefix("<text") else {
            continue;
        };
        let body = text[text.find('>').unwrap() + 1..].trim_start();
        if !body.starts_with("peak") {
            continue;
        }
        let label = body[..body.find("</text>").unwrap()].trim().to_owned();
        let x: f64 = common::attr(tag, "x").parse().unwrap();
        let w: f64 = common::attr(tag, "width").parse().unwrap();
        boxes.push((x, x + w, label));
    }
    assert_eq!(
        boxes.len(),
        3,
        "one start-up peak per controller: {boxes:?}"
    );
    for (_, _, label) in &boxes {
        let number = label
            .strip_prefix("peak ")
            .and_then(|l| l.strip_suffix(" kN·m"))
            .unwrap_or_else(|| panic!("{label}: not `peak <number> kN·m`"));
        assert!(
            !number.contains('e') && number.parse::<f64>().is_ok_and(|v| v > 2.0),
            "{label}"
        );
    }
    boxes.sort_by(|a, b| a.0.total_cmp(&b.0));
    for w in boxes.windows(2) {
        assert!(w[0].1 <= w[1].0, "overlapping labels {w:?}");
    }
    assert!(
        boxes[0].0 >= left && boxes[2].1 <= right,
        "{boxes:?} in {left}–{right}"
    );
    // The triangles are whole: inside the plot, the one at t ≈ 0 too. (The legend's
    // triangle is in the column right of the plots.)
    let xs = |t: &str| -> Vec<f64> {
        common::attr(t, "points")
            .split_whitespace()
            .map(|p| p.split(',').next().unwrap().parse().unwrap())
            .collect()
    };
    let triangles: Vec<Vec<f64>> = common::elements(&s, "polygon")
        .into_iter()
        .map(xs)
        .filter(|x| x.iter().copied().fold(f64::INFINITY, f64::min) < right + 10.0)
        .collect();
    assert!(triangles.len() >= 3, "{triangles:?}");
    for t in triangles {
        assert!(
            t.iter().all(|x| (left..=right).contains(x)),
            "triangle at {t:?} outside {left}–{right}"
        );
    }
}

/// An RGB colour from `#RRGGBB`.
fn rgb(hex: &str) -> [f64; 3] {
    let c = |i: usize| f64::from(u8::from_str_radix(&hex[i..i + 2], 16).unwrap());
    [c(1), c(3), c(5)]
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

#[test]
fn remus_commands_keep_their_controllers_colours_and_the_axes_fit_the_signals() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("remus");
    let controllers = [
        "eso-ntd-backstepping",
        "backstepping",
        "fuzzy-smc",
        "pid-depth",
    ];
    compare_dir(&dir, "remus-tanh", &controllers);
    let s = read(&dir, "actuators");
    // Signals are long 2 px polylines; commands 1 px dashes, many per line (the legend's
    // symbols and the axes are a few 1 px lines).
    let lines = common::elements(&s, "polyline");
    let stroke = |l: &&str| common::attr(l, "stroke");
    let width = |l: &&str| common::attr(l, "stroke-width");
    let points = |l: &&str| common::attr(l, "points").split_whitespace().count();
    let mut solid: Vec<String> = lines
        .iter()
        .filter(|l| points(l) > 100 && width(l) == "2")
        .map(stroke)
        .collect();
    solid.sort();
    solid.dedup();
    let mut counts: std::collections::BTreeMap<String, usize> = Default::default();
    for l in lines.iter().filter(|l| width(l) == "1") {
        *counts.entry(stroke(l)).or_default() += 1;
    }
    let dashed: Vec<String> = counts
        .into_iter()
        .filter(|(c, n)| c != "#000000" && *n >= 20)
        .map(|(c, _)| c)
        .collect();
    assert_eq!(solid.len(), 4, "{solid:?}");
    assert_eq!(
        dashed.len(),
        4,
        "one command colour per controller: {dashed:?}"
    );
    let mut matched = Vec::new();
    for d in &dashed {
        let c = rgb(d);
        // (At the old shade, 0.55 toward black, Controller 1's was (0, 51, 80).)
        assert!(
            c.iter().copied().fold(0.0, f64::max) >= 95.0,
            "{d} is near-black"
        );
        // Its controller's colour is the nearest signal colour, and it is darker.
        let nearest = solid
            .iter()
            .min_by(|a, b| distance(rgb(a), c).total_cmp(&distance(rgb(b), c)))
            .unwrap();
        assert!(
            rgb(nearest).iter().sum::<f64>() > c.iter().sum::<f64>(),
            "{d} vs {nearest}"
        );
        matched.push(nearest.clone());
    }
    matched.sort();
    matched.dedup();
    assert_eq!(
        matched.len(),
        4,
        "each command next to its own controller: {dashed:?}"
    );
    for (i, a) in dashed.iter().enumerate() {
        for b in &dashed[i + 1..] {
            assert!(distance(rgb(a), rgb(b)) > 40.0, "{a} and {b} look alike");
        }
    }

    // The n axis follows the propeller speed (about 10–205 rad/s), not ±n_max.
    let texts = common::texts(&s);
    assert!(
        texts
            .iter()
            .any(|t| t == "propeller speed n — limit ±261.8 rad/s off-scale"),
        "{texts:?}"
    );
    let (a, b) = (
        texts.iter().position(|t| t == "n (rad/s)").unwrap(),
        texts
            .iter()
            .position(|t| t.starts_with("stern plane δ"))
            .unwrap(),
    );
    let n_ticks: Vec<f64> = texts[a..b]
        .iter()
        .filter_map(|t| t.parse().ok())
        .filter(|v| *v < -1.0 || *v > 100.0 || *v == 0.0)
        .collect();
    let n = controllers
        .iter()
        .flat_map(|c| common::read_column(&dir.join(c), "n"));
    let (lo, hi) = n.fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| {
        (a.0.min(v), a.1.max(v))
    });
    let top = n_ticks.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let bottom = n_ticks.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(
        top < 261.8 && bottom > -261.8 && top - bottom <= 1.5 * (hi - lo),
        "n ticks {n_ticks:?} for n in {lo}–{hi}"
    );
    // δ has a second axis in degrees: the ±15° stops on its ticks.
    let d = texts
        .iter()
        .position(|t| t == "δ (°)")
        .expect("a degree axis");
    let degrees: Vec<f64> = texts[d..].iter().filter_map(|t| t.parse().ok()).collect();
    assert!(
        degrees.contains(&15.0) && degrees.contains(&-15.0),
        "{degrees:?}"
    );
    assert!(texts.iter().any(|t| t == "limit ±0.2618 rad (±15.00°)"));
}

/// A comparison of two runs whose true d_u is the same noisy signal: `narrow` estimates it
/// smoothly, `wide` follows the noise; `shift` offsets the second run's true d_u.
fn write_observer_pair(dir: &Path, shift: f64) {
    let mut entries = Vec::new();
    for (k, name) in ["narrow", "wide"].iter().enumerate() {
        let run = dir.join(name);
        fs::create_dir_all(&run).unwrap();
        let mut csv = String::from("t,x,z,x_F,z_F,x_e,z_e,v_e,v_los,u,w,q,d_u_hat,d_u\n");
        for i in 0..=6000u32 {
            let t = f64::from(i) * 0.01;
            let slow = 0.1 * (0.2 * t).sin();
            // Deterministic "noise": a fast pseudo-random sequence.
            let noise = 0.02 * ((f64::from(i) * 12.9898).sin() * 43758.5453).fract();
            let d = slow + noise + if k == 1 { shift } else { 0.0 };
            let estimate = if k == 0 { slow } else { slow + 0.9 * noise };
            let _ = writeln!(csv, "{t},{t},1,{t},1,0,0,0,0,1,0,0,{estimate},{d}");
        }
        fs::write(run.join("trajectory.csv"), csv).unwrap();
        let m = common::metrics(1.0, true);
        let summary = serde_json::json!({"scenario": "pair", "controller": "eso-ntd-backstepping",
            "status": "ok", "error": null, "metrics": m});
        fs::write(run.join("summary.json"), summary.to_string()).unwrap();
        fs::write(
            run.join("scenario.toml"),
            format!("name = \"{name}\"\nduration = 60.0\n"),
        )
        .unwrap();
        entries.push(serde_json::json!({"name": name, "status": "ok", "metrics": m}));
    }
    let json = serde_json::json!({"scenario": "narrow vs wide", "controllers": entries});
    fs::write(dir.join("comparison.json"), json.to_string()).unwrap();
}

#[test]
fn a_true_signal_common_to_every_run_is_drawn_once_and_under_the_smooth_estimate() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("pair");
    write_observer_pair(&dir, 0.0);
    plot_dir(&dir, &svg()).unwrap();
    let s = read(&dir, "uncertainties");
    let texts = common::texts(&s);
    assert_eq!(
        texts.iter().filter(|t| *t == "true (both runs)").count(),
        1,
        "{texts:?}"
    );
    assert!(!texts.iter().any(|t| t == "narrow true" || t == "wide true"));
    // Drawing order: the noisy wide estimate, the translucent true signal over it, the
    // narrow (smooth) estimate last, on top.
    let lines = common::elements(&s, "polyline");
    let last = |stroke: &str, long: bool| {
        lines
            .iter()
            .rposition(|l| {
                common::attr(l, "stroke") == stroke
                    && (common::attr(l, "points").split_whitespace().count() > 100) == long
            })
            .unwrap_or_else(|| panic!("no {stroke} line"))
    };
    let (narrow, wide) = (last("#0072B2", true), last("#D55E00", true));
    let truth: Vec<usize> = (0..lines.len())
        .filter(|&i| common::attr(lines[i], "stroke") == "#19192D")
        .collect();
    assert!(truth.len() > 20, "{} dashes", truth.len());
    // (The legend's dashed symbol, two dashes, comes last of all.)
    let data_dashes = &truth[..truth.len() - 2];
    assert!(
        wide < data_dashes[0] && *data_dashes.last().unwrap() < narrow,
        "wide {wide}, true {}–{}, narrow {narrow}",
        data_dashes[0],
        data_dashes.last().unwrap()
    );

    // A true signal that differs between the runs is drawn for each.
    let other = tmp.path().join("shifted");
    write_observer_pair(&other, 0.01);
    plot_dir(&other, &svg()).unwrap();
    let texts = common::texts(&read(&other, "uncertainties"));
    assert!(
        texts.iter().any(|t| t == "narrow true") && texts.iter().any(|t| t == "wide true"),
        "{texts:?}"
    );
}

#[test]
fn the_depth_axis_has_a_labelled_tick_beyond_each_end_of_the_path() {
    let tmp = tempfile::tempdir().unwrap();
    for name in ["uncertain", "remus-tanh"] {
        let dir = tmp.path().join(name);
        run_dir(&dir, name, &[]);
        let s = read(&dir, "path");
        let (left, _) = plot_left_right(&s);
        let depth_ticks: Vec<f64> = common::texts_at(&s)
            .into_iter()
            .filter(|(_, x, _)| *x < left)
            .filter_map(|(t, _, _)| t.parse().ok())
            .collect();
        let z = common::read_column(&dir, "z")
            .into_iter()
            .chain(common::read_column(&dir, "z_F"));
        let (lo, hi) = z.fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| {
            (a.0.min(v), a.1.max(v))
        });
        let first = depth_ticks.iter().copied().fold(f64::INFINITY, f64::min);
        let last = depth_ticks
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        // (To a micrometre: the path's 12.5 m ends at 12.500000003 m.)
        assert!(
            first <= lo + 1e-6 && last >= hi - 1e-6,
            "{name}: depth ticks {depth_ticks:?} for z in {lo}–{hi}"
        );
    }
}

#[test]
fn a_tune_objective_is_clipped_to_its_bulk_and_zoomed_on_the_improvement() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("tune");
    fs::create_dir_all(&dir).unwrap();
    let mut csv = String::from(
        "evaluation,generation,replicate,controller.k1,objective,run_objective,status,error\n",
    );
    for e in 0..200u32 {
        let x = f64::from(e);
        let j = match e {
            0 => 22.0,
            1 => 110.3,
            6 => 124.3,
            // The best improves by 0.07 while the bulk spreads over 3 units.
            _ => 21.93 + 0.07 * (-x / 10.0).exp() + 3.0 * (-x / 20.0).exp() * (x * 1.7).sin().abs(),
        };
        let _ = writeln!(csv, "{e},{},0,{},{j},{j},ok,", e / 6, 1.0 + 0.01 * x);
    }
    fs::write(dir.join("tune.csv"), csv).unwrap();
    fs::write(
        dir.join("tune.toml"),
        "name = \"remus-tanh\"\ncontroller = \"eso-ntd-backstepping\"\n\
         objective = \"z_e.iae + 0.138*tv_F_q\"\nparams = [\"controller.k1=0.2:20:log\"]\n",
    )
    .unwrap();
    plot_dir(&dir, &svg()).unwrap();
    let s = read(&dir, "objective");
    let texts = common::texts(&s);
    // The unit: that of the objective's first metric, z_e.iae.
    assert_eq!(
        texts.iter().filter(|t| *t == "J (m·s)").count(),
        2,
        "{texts:?}"
    );
    assert!(
        texts
            .iter()
            .any(|t| t == "2 above the axis (max 124.3 m·s)"),
        "{texts:?}"
    );
    let zoom = texts
        .iter()
        .position(|t| t.starts_with("best so far, zoomed: 22.00 → 21.93 m·s"))
        .expect("a zoom on the best so far");
    // The y tick labels (left of the plots) of each panel.
    let at = common::texts_at(&s);
    let left = vertical_grid(&s).into_iter().fold(f64::INFINITY, f64::min);
    let zoom_y = at[at.iter().position(|t| t.0 == texts[zoom]).unwrap()].2;
    let y_ticks = |upper: bool| -> Vec<f64> {
        at.iter()
            .filter(|(_, x, y)| *x < left && (*y < zoom_y) == upper)
            .filter_map(|(t, _, _)| t.parse().ok())
            .collect()
    };
    // The first panel's axis is the bulk's (about 21.9–25), not the outliers'.
    let first = y_ticks(true);
    assert!(
        first.iter().all(|v| (21.0..30.0).contains(v)) && first.len() >= 3,
        "{first:?}"
    );
    // The zoomed axis resolves the 0.07 improvement into several ticks.
    let zoomed = y_ticks(false);
    assert!(
        zoomed.len() >= 3 && zoomed.iter().all(|v| (21.9..22.02).contains(v)),
        "{zoomed:?}"
    );
    // The best-so-far line (3 px) is drawn after the evaluation markers (r = 3) of its
    // panel.
    let starts = |tag: &str| -> Vec<usize> { s.match_indices(tag).map(|(i, _)| i).collect() };
    let markers: Vec<usize> = starts("<circle ")
        .into_iter()
        .filter(|&i| common::attr(&s[i..i + s[i..].find('>').unwrap()], "r") == "3")
        .collect();
    // (Its legend symbols are 2-point lines of the same width.)
    let best: Vec<usize> = starts("<polyline ")
        .into_iter()
        .filter(|&i| {
            let tag = &s[i..i + s[i..].find('>').unwrap()];
            common::attr(tag, "stroke-width") == "3"
                && common::attr(tag, "points").split_whitespace().count() > 2
        })
        .collect();
    assert_eq!(best.len(), 2, "a best-so-far line per panel");
    let zoom_at = s.find("best so far, zoomed").unwrap();
    for (line, panel) in best.iter().zip([0..zoom_at, zoom_at..s.len()]) {
        let last_marker = markers.iter().filter(|m| panel.contains(m)).max().unwrap();
        assert!(line > last_marker, "the best-so-far line under the dots");
    }
}
