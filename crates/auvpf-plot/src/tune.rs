//! Figures of a tune directory (`tune.csv`): the objective against the evaluation index with
//! the best so far, and each tuned parameter against the evaluation index. One point per
//! evaluation (its first row: in robust mode every row of an evaluation carries the same
//! aggregate objective). Evaluations that scored +∞ are triangles at the top edge.

use crate::data::Tune;
use crate::metric::{format_value, unit};
use crate::model::{darken, lighten, palette, Figure, Note, Panel, Scale, Series, Style};
use crate::sweep::{axis_for, Axis};
use crate::AxisChoice;
use auvpf_campaign::tune::{Objective, ParamSpec};

/// (evaluation, objective) points.
type Points = Vec<(f64, f64)>;

/// Colour of the +∞ markers and of the best point.
const FAILED: plotters::style::RGBColor = plotters::style::RGBColor(200, 30, 30);

fn panel(caption: String, y_label: String, series: Vec<Series>) -> Panel {
    Panel {
        caption,
        x_label: "evaluation".to_owned(),
        y_label,
        series,
        y_down: false,
        tight_x: false,
        max_exaggeration: None,
        y_range: None,
        x_scale: Scale::Linear,
        y_scale: Scale::Linear,
        notes: Vec::new(),
        y2: None,
    }
}

/// The first row of each evaluation, in order: (evaluation, row).
fn evaluations(t: &Tune, ev: usize) -> Vec<(f64, &Vec<String>)> {
    let mut out: Vec<(f64, &Vec<String>)> = Vec::new();
    for row in &t.rows {
        let Ok(e) = row[ev].trim().parse::<f64>() else {
            continue;
        };
        if out.last().is_none_or(|(last, _)| *last != e) {
            out.push((e, row));
        }
    }
    out
}

/// The tuned parameters (key and log scale) from `tune.toml`, else every column between
/// `replicate` and `objective`.
fn parameters(t: &Tune) -> Vec<(String, bool)> {
    let from_def: Option<Vec<(String, bool)>> = t
        .def
        .as_ref()
        .and_then(|d| d.get("params"))
        .and_then(toml::Value::as_array)
        .map(|ps| {
            ps.iter()
                .filter_map(|p| ParamSpec::parse(p.as_str()?).ok())
                .map(|p| (p.key, p.log))
                .collect()
        });
    from_def.unwrap_or_else(|| {
        let first = t
            .header
            .iter()
            .position(|h| h == "replicate")
            .map_or(1, |i| i + 1);
        let last = t
            .header
            .iter()
            .position(|h| h == "objective")
            .unwrap_or(t.header.len());
        t.header[first.min(last)..last]
            .iter()
            .map(|h| (h.clone(), false))
            .collect()
    })
}

/// The best-so-far line: on top of the evaluations, thick and dark.
fn best_so_far(points: Vec<(f64, f64)>) -> Series {
    Series {
        label: Some("best so far".to_owned()),
        color: darken(palette(1), 0.15),
        width: 3,
        style: Style::Line,
        points,
        layer: 3,
    }
}

/// The unit of an objective: that of its first metric (`z_e.iae`: m·s), which the weights
/// of the other terms convert to (the default's W is in m·s per N·m); empty if unknown.
fn objective_unit(objective: &str) -> &'static str {
    Objective::parse(objective)
        .ok()
        .and_then(|o| o.metrics().first().and_then(|m| unit(m)))
        .unwrap_or("")
}

/// `" in m·s (the unit of z_e.iae)"` for the caption, or nothing.
fn unit_text(objective: &str, unit: &str) -> String {
    let first = Objective::parse(objective)
        .ok()
        .and_then(|o| o.metrics().first().map(|m| (*m).to_owned()));
    match first {
        Some(m) if !unit.is_empty() => format!(", in {unit} (the unit of {m})"),
        _ => String::new(),
    }
}

/// `" (m·s)"`, or nothing.
fn paren(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" ({unit})")
    }
}

/// `" m·s"`, or nothing.
fn spaced(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}

/// A second panel zoomed on the best so far, when its improvement spans less than a fifth
/// of the first panel's axis (22.00 → 21.93 beside evaluations up to 25): the y axis
/// spans the best-so-far line, with the evaluations that fall in it.
fn best_zoom(
    all: &Panel,
    finite: &[(f64, f64)],
    best_line: &[(f64, f64)],
    unit: &str,
) -> Option<Panel> {
    let (first, last) = (best_line.first()?.1, best_line.last()?.1);
    let shown = all
        .series
        .iter()
        .filter(|s| s.style != Style::Beyond(7))
        .flat_map(|s| s.points.iter().map(|p| p.1));
    let (lo, hi) = shown.fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| {
        (a.0.min(v), a.1.max(v))
    });
    let improvement = first - last;
    // The share of the axis the improvement spans (in decades on a log axis).
    let share = if all.y_scale == Scale::Log && lo > 0.0 && last > 0.0 {
        (first / last).log10() / (hi / lo).log10()
    } else {
        improvement / (hi - lo)
    };
    (improvement > 0.0 && share < 0.2).then(|| zoom_panel(finite, best_line, (first, last), unit))
}

/// The zoomed best-so-far panel over J from `last` to `first`.
fn zoom_panel(
    finite: &[(f64, f64)],
    best_line: &[(f64, f64)],
    (first, last): (f64, f64),
    unit: &str,
) -> Panel {
    let pad = 0.1 * (first - last);
    let (lo, hi) = (last - pad, first + pad);
    let inside: Vec<(f64, f64)> = finite
        .iter()
        .copied()
        .filter(|p| (lo..=hi).contains(&p.1))
        .collect();
    let series = vec![
        Series {
            label: Some("evaluations in this range".to_owned()),
            color: lighten(palette(0), 0.35),
            width: 1,
            style: Style::Markers(3),
            points: inside,
            layer: 0,
        },
        best_so_far(best_line.to_vec()),
    ];
    let change = 100.0 * (last - first) / first.abs();
    let mut p = panel(
        format!(
            "best so far, zoomed: {} → {}{} ({}{:.2} %)",
            format_value(first),
            format_value(last),
            spaced(unit),
            if change < 0.0 { "−" } else { "+" },
            change.abs()
        ),
        format!("J{}", paren(unit)),
        series,
    );
    p.y_range = Some((lo, hi));
    p
}

/// `objective` and `parameters` figures of a tune.
pub(crate) fn tune_figures(t: &Tune, scenario: &str, notes: &mut Vec<String>) -> Vec<Figure> {
    let col = |name: &str| t.header.iter().position(|h| h == name);
    let (Some(ev), Some(obj)) = (col("evaluation"), col("objective")) else {
        notes.push("tune: tune.csv has no evaluation or objective column".to_owned());
        return Vec::new();
    };
    let evals = evaluations(t, ev);
    if evals.is_empty() {
        notes.push("tune: no evaluation in tune.csv; no figures".to_owned());
        return Vec::new();
    }
    let objective_text = t
        .def
        .as_ref()
        .and_then(|d| d.get("objective"))
        .and_then(toml::Value::as_str)
        .unwrap_or("objective")
        .to_owned();
    let xs: Vec<f64> = evals.iter().map(|(e, _)| *e).collect();
    let js: Vec<f64> = evals
        .iter()
        .map(|(_, r)| r[obj].trim().parse::<f64>().unwrap_or(f64::INFINITY))
        .collect();
    let finite: Vec<(f64, f64)> = xs
        .iter()
        .zip(&js)
        .filter(|(_, j)| j.is_finite())
        .map(|(x, j)| (*x, *j))
        .collect();
    let failed = js.len() - finite.len();
    let mut best_line = Vec::new();
    let mut best: Option<(f64, f64, usize)> = None;
    for (i, (x, j)) in xs.iter().zip(&js).enumerate() {
        if j.is_finite() && best.is_none_or(|b| *j < b.1) {
            best = Some((*x, *j, i));
        }
        if let Some(b) = best {
            best_line.push((*x, b.1));
        }
    }
    let unit = objective_unit(&objective_text);
    let values: Vec<f64> = finite.iter().map(|p| p.1).collect();
    let axis = axis_for(&values, AxisChoice::Auto);
    let (shown, outside): (Points, Points) = finite.iter().partition(|(_, j)| match axis {
        Axis::Clipped(lo, hi) => (lo..=hi).contains(j),
        Axis::Log => *j > 0.0,
        Axis::Linear => true,
    });
    let mut series = vec![Series {
        label: Some(format!("evaluations (N = {})", js.len())),
        color: lighten(palette(0), 0.35),
        width: 1,
        style: Style::Markers(3),
        points: shown,
        layer: 0,
    }];
    series.push(best_so_far(best_line.clone()));
    if !outside.is_empty() {
        let edge = |j: f64| match axis {
            Axis::Clipped(_, hi) if j > hi => f64::INFINITY,
            _ => f64::NEG_INFINITY,
        };
        let above = outside.iter().filter(|p| edge(p.1) > 0.0).count();
        let extreme = outside
            .iter()
            .map(|p| p.1)
            .fold(f64::NEG_INFINITY, f64::max);
        series.push(Series {
            label: Some(if above == outside.len() {
                format!(
                    "{above} above the axis (max {}{})",
                    format_value(extreme),
                    spaced(unit)
                )
            } else {
                format!("{} beyond the axis", outside.len())
            }),
            color: palette(0),
            width: 1,
            style: Style::Beyond(7),
            points: outside.iter().map(|&(x, j)| (x, edge(j))).collect(),
            layer: 2,
        });
    }
    if failed > 0 {
        series.push(Series {
            label: Some(format!("{failed} scored +inf (failed), at the top edge")),
            color: FAILED,
            width: 1,
            style: Style::Beyond(7),
            points: xs
                .iter()
                .zip(&js)
                .filter(|(_, j)| !j.is_finite())
                .map(|(x, _)| (*x, f64::INFINITY))
                .collect(),
            layer: 2,
        });
    }
    let log = axis == Axis::Log;
    let mut p = panel(
        format!("objective of each evaluation: {objective_text}"),
        format!("J{}{}", paren(unit), if log { ", log scale" } else { "" }),
        series,
    );
    if log {
        p.y_scale = Scale::Log;
    }
    if let Some((x, j, _)) = best {
        p.notes.push(Note {
            at: (x, j),
            text: format!("best: evaluation {x}"),
            color: FAILED,
            row: 0,
        });
    }
    let mut panels = vec![p];
    panels.extend(best_zoom(&panels[0], &finite, &best_line, unit));
    let failed_text = match failed {
        0 => String::new(),
        n => format!(" {n} evaluation(s) scored +inf (drawn at the top edge)."),
    };
    let axis_text = match axis {
        Axis::Log => " Log axis: the values span more than two decades.".to_owned(),
        Axis::Clipped(lo, hi) => format!(
            " Axis clipped to {}…{} (the values within 3 widths of the 1st–99th percentile \
             range); {} evaluation(s) beyond it are triangles at its edge.",
            format_value(lo),
            format_value(hi),
            outside.len()
        ),
        Axis::Linear => String::new(),
    };
    let zoom_text = if panels.len() > 1 {
        " The lower panel zooms on the best so far."
    } else {
        ""
    };
    let mut figs = vec![Figure {
        stem: "objective".to_owned(),
        title: format!("{scenario} — tune: objective vs evaluation"),
        caption: format!(
            "Objective J = {objective_text}{} of each of the {} evaluations (evaluation 0 is \
             the start), and the best so far.{axis_text}{failed_text}{zoom_text}",
            unit_text(&objective_text, unit),
            js.len()
        ),
        footer: String::new(),
        panels,
    }];
    let params = parameters(t);
    let mut panels = Vec::new();
    for (i, (key, is_log)) in params.iter().enumerate() {
        let Some(c) = col(key) else {
            notes.push(format!("tune: no column {key} in tune.csv"));
            continue;
        };
        let pts: Vec<(f64, f64)> = evals
            .iter()
            .filter_map(|(x, r)| Some((*x, r[c].trim().parse::<f64>().ok()?)))
            .collect();
        let mut s = vec![Series {
            label: Some(key.clone()),
            color: palette(i),
            width: 1,
            style: Style::Markers(3),
            points: pts.clone(),
            layer: 0,
        }];
        if let Some(&(x, y)) = best.and_then(|b| pts.get(b.2)) {
            s.push(Series {
                label: Some("best".to_owned()),
                color: FAILED,
                width: 1,
                style: Style::Markers(6),
                points: vec![(x, y)],
                layer: 1,
            });
        }
        let mut p = panel(format!("{key} of each evaluation"), key.clone(), s);
        if *is_log {
            p.y_scale = Scale::Log;
        }
        panels.push(p);
    }
    if !panels.is_empty() {
        figs.push(Figure {
            stem: "parameters".to_owned(),
            title: format!("{scenario} — tune: parameters vs evaluation"),
            caption: "Each tuned parameter of each evaluation (log-scaled parameters on log \
                      axes); the best evaluation in red."
                .to_owned(),
            footer: String::new(),
            panels,
        });
    }
    figs
}
