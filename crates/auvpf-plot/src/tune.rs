//! Figures of a tune directory (`tune.csv`): the objective against the evaluation index with
//! the best so far, and each tuned parameter against the evaluation index. One point per
//! evaluation (its first row: in robust mode every row of an evaluation carries the same
//! aggregate objective). Evaluations that scored +∞ are triangles at the top edge.

use crate::data::Tune;
use crate::model::{palette, Figure, Note, Panel, Scale, Series, Style};
use auvpf_campaign::tune::ParamSpec;

/// Colour of the +∞ markers and of the best point.
const FAILED: plotters::style::RGBColor = plotters::style::RGBColor(200, 30, 30);

/// A log axis when every value is positive and they span more than two decades.
fn log_axis(values: &[f64]) -> bool {
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    let (lo, hi) = finite
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, &v| {
            (a.0.min(v), a.1.max(v))
        });
    !finite.is_empty() && lo > 0.0 && hi / lo > 100.0
}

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
    let top = finite.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
    let mut series = vec![Series {
        label: Some(format!("evaluations (N = {})", js.len())),
        color: palette(0),
        width: 1,
        style: Style::Markers(3),
        points: finite.clone(),
        layer: 0,
    }];
    series.push(Series {
        label: Some("best so far".to_owned()),
        color: palette(1),
        width: 2,
        style: Style::Line,
        points: best_line,
        layer: 1,
    });
    if failed > 0 && top.is_finite() {
        series.push(Series {
            label: Some(format!("{failed} scored +inf (failed), at the top edge")),
            color: FAILED,
            width: 1,
            style: Style::Beyond(7),
            points: xs
                .iter()
                .zip(&js)
                .filter(|(_, j)| !j.is_finite())
                .map(|(x, _)| (*x, top))
                .collect(),
            layer: 2,
        });
    }
    let log = log_axis(&js);
    let mut p = panel(
        format!("objective of each evaluation: {objective_text}"),
        if log {
            "objective (log scale)".to_owned()
        } else {
            "objective".to_owned()
        },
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
    let failed_text = match failed {
        0 => String::new(),
        n => format!(" {n} evaluation(s) scored +inf (drawn at the top edge)."),
    };
    let mut figs = vec![Figure {
        stem: "objective".to_owned(),
        title: format!("{scenario} — tune: objective vs evaluation"),
        caption: format!(
            "Objective {objective_text} of each of the {} evaluations (evaluation 0 is the \
             start), and the best so far.{failed_text}",
            js.len()
        ),
        footer: if log {
            "log axis (values span > 2 decades)".to_owned()
        } else {
            String::new()
        },
        panels: vec![p],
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
