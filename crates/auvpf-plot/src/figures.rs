//! Figures of run and compare directories: which signals go in which panel.

use std::collections::BTreeMap;
use std::f64::consts::PI;

use crate::catalogue::*;
use crate::data::Run;
use crate::decimate::decimate;
use crate::fullrate::{Envelope, FullRate, ENVELOPE_BUCKETS};
use crate::model::{
    run_style, Figure, Note, Panel, Series, Style, Tone, GREY, REFERENCE, REFERENCE_LAYER,
};
use plotters::style::RGBColor;

/// Colour of the start markers of the path figure.
const START: RGBColor = RGBColor(0, 0, 0);
use crate::render::tick;

/// What the figure titles name, which samples are drawn and how many points a series may have.
pub(crate) struct Ctx<'a> {
    /// Scenario name.
    pub scenario: &'a str,
    /// Controller name, or `"comparison"`.
    pub who: &'a str,
    /// Decimation bound per series.
    pub max_points: usize,
    /// Only samples with t0 ≤ t ≤ t1 are drawn (all when `None`).
    pub window: Option<(f64, f64)>,
    /// Full-rate envelopes, used instead of `trajectory.csv` when there is no window.
    pub full: Option<&'a FullRate>,
}

impl Ctx<'_> {
    /// `"<scenario> — <who>: <what>"`, plus `" (t = t0–t1 s)"` with a time window.
    pub(crate) fn title(&self, what: &str) -> String {
        format!(
            "{} — {}: {what}{}",
            self.scenario,
            self.who,
            self.window_note()
        )
    }

    /// `" (t = t0–t1 s)"` with a time window, else empty.
    fn window_note(&self) -> String {
        self.window
            .map(|w| format!(" ({})", window_text(w)))
            .unwrap_or_default()
    }

    /// The samples (xs[i], ys[i]) whose time t[i] lies in the window (all without one).
    fn windowed<'s>(
        &self,
        t: &'s [f64],
        xs: &'s [f64],
        ys: &'s [f64],
    ) -> impl Iterator<Item = (f64, f64)> + 's {
        let window = self.window;
        t.iter()
            .zip(xs.iter().zip(ys))
            .filter(move |(t, _)| window.is_none_or(|(t0, t1)| (t0..=t1).contains(*t)))
            .map(|(_, (&x, &y))| (x, y))
    }

    /// The windowed samples (see [`Ctx::windowed`]), decimated to at most `max_points`.
    pub(crate) fn points(&self, t: &[f64], xs: &[f64], ys: &[f64]) -> Vec<(f64, f64)> {
        if self.window.is_none() {
            return decimate(xs, ys, self.max_points);
        }
        let (wx, wy): (Vec<f64>, Vec<f64>) = self.windowed(t, xs, ys).unzip();
        decimate(&wx, &wy, self.max_points)
    }

    /// The envelope of `run` when full-rate data is to be drawn.
    fn envelope(&self, run: &Run, single: bool) -> Option<&Envelope> {
        self.full
            .filter(|_| self.window.is_none())
            .and_then(|f| f.get(&run.controller, single))
    }

    /// The points of signal pair (x, y) of `run`: from its full-rate envelope if there is
    /// one, else from `trajectory.csv` by `csv`.
    fn run_points(
        &self,
        run: &Run,
        single: bool,
        (x, y): (Signal, Signal),
        csv: impl FnOnce() -> Vec<(f64, f64)>,
    ) -> Vec<(f64, f64)> {
        match self.envelope(run, single).and_then(|e| e.points(x, y)) {
            Some(points) => points,
            None => csv(),
        }
    }

    /// The first windowed sample with finite coordinates.
    pub(crate) fn first_point(&self, t: &[f64], xs: &[f64], ys: &[f64]) -> Option<(f64, f64)> {
        self.windowed(t, xs, ys)
            .find(|(x, y)| x.is_finite() && y.is_finite())
    }
}

/// `"t = t0–t1 s"`.
pub(crate) fn window_text((t0, t1): (f64, f64)) -> String {
    format!("t = {}–{} s", tick(t0), tick(t1))
}

/// Whether some sample time lies in the window.
pub(crate) fn has_sample_in(t: &[f64], (t0, t1): (f64, f64)) -> bool {
    t.iter().any(|t| (t0..=t1).contains(t))
}

/// All figures of a run (one element in `runs`) or a comparison (several).
pub(crate) fn run_figures(ctx: &Ctx, runs: &[Run], notes: &mut Vec<String>) -> Vec<Figure> {
    if runs.is_empty() {
        notes.push("no run with a trajectory.csv; no figures".to_owned());
        return Vec::new();
    }
    if let Some(w) = ctx.window {
        for run in runs {
            let t = run.traj.col("t").unwrap_or_default();
            if !has_sample_in(t, w) {
                notes.push(format!(
                    "{}: no samples in the window {}; not drawn",
                    run.controller,
                    window_text(w)
                ));
            }
        }
    }
    let mut figs: Vec<Figure> = path_figure(ctx, runs, notes).into_iter().collect();
    figs.extend(maps_3d(ctx, runs, notes));
    for spec in specs() {
        figs.extend(time_figure(ctx, &spec, runs, notes));
    }
    let footer = sampling_note(ctx, runs);
    for f in &mut figs {
        f.footer.clone_from(&footer);
    }
    figs
}

/// How the figures' samples relate to the simulation's, for the figure footers: drawn from
/// every sample (full-rate envelopes, or a CSV recorded at every sample), or from
/// decimated records, with how to get full rate.
fn sampling_note(ctx: &Ctx, runs: &[Run]) -> String {
    let single = runs.len() == 1;
    let full: Vec<&Envelope> = runs
        .iter()
        .filter_map(|r| ctx.envelope(r, single))
        .collect();
    let ms = |t: f64| format!("{} ms", tick(1e3 * t));
    if full.len() == runs.len() {
        let period = full
            .iter()
            .find_map(|e| e.period())
            .map_or(String::new(), |t| format!(", T = {}", ms(t)));
        return format!(
            "Every simulated sample{period}: min/max envelope in {ENVELOPE_BUCKETS} time \
             columns, so sample-rate chatter is visible."
        );
    }
    // Recording step of each run from trajectory.csv, as a multiple of T when known.
    let mut coarsest: Option<(f64, Option<f64>)> = None;
    for r in runs {
        let Some(t) = r.traj.col("t") else { continue };
        let Some(step) = t.get(1).map(|t1| t1 - t[0]).filter(|s| *s > 0.0) else {
            continue;
        };
        if coarsest.is_none_or(|c| step > c.0) {
            coarsest = Some((step, r.scenario.sample_time));
        }
    }
    let Some((step, period)) = coarsest else {
        return String::new();
    };
    let every = period.map(|p| (step / p).round()).filter(|n| *n >= 1.0);
    match every {
        Some(n) if n <= 1.0 => format!(
            "Every simulated sample (trajectory.csv recorded at T = {}), as a min/max \
             envelope where samples outnumber pixels.",
            ms(step)
        ),
        Some(n) => format!(
            "Decimated: every {n}th sample ({} Hz) of trajectory.csv; sample-rate chatter is \
             not visible. Full rate: run/compare --plot, or --every 1.",
            tick(1.0 / step)
        ),
        None => format!(
            "Decimated: one sample every {} from trajectory.csv. Full rate: run/compare \
             --plot, or --every 1.",
            ms(step)
        ),
    }
}

/// Builds one time-series figure, or None (with a notice) when nothing can be drawn.
fn time_figure(ctx: &Ctx, spec: &FigSpec, runs: &[Run], notes: &mut Vec<String>) -> Option<Figure> {
    if let Some(c) = spec.vehicle_has {
        if !runs.iter().any(|r| r.traj.has(c)) {
            return None;
        }
    }
    if let Some(c) = spec
        .requires
        .filter(|c| !runs.iter().any(|r| r.traj.has(c)))
    {
        notes.push(format!("{}: skipped, no run has a {c} column", spec.stem));
        return None;
    }
    let mut missing: BTreeMap<usize, Vec<&str>> = BTreeMap::new();
    let mut panels = Vec::new();
    for ps in &spec.panels {
        let (p, has_data) = time_panel(ctx, ps, runs, &mut missing);
        if has_data {
            panels.push(p);
        } else {
            notes.push(format!(
                "{}: panel \"{}\" skipped, no data",
                spec.stem, ps.caption
            ));
        }
    }
    for (ri, cols) in missing {
        notes.push(format!(
            "{}: {} has no {}; not drawn",
            spec.stem,
            runs[ri].controller,
            cols.join(", ")
        ));
    }
    if panels.is_empty() {
        notes.push(format!("{}: skipped, no data", spec.stem));
        return None;
    }
    Some(Figure {
        stem: spec.stem.to_owned(),
        title: ctx.title(spec.title),
        caption: spec.caption.to_owned(),
        footer: String::new(),
        panels,
    })
}

/// One time-series panel and whether it has data (not only reference lines); records
/// missing columns per run in `missing`.
///
/// The legend lists the series run by run; the k-th signal of every run is drawn in layer
/// k + 1, references (reference signals and lines) in [`REFERENCE_LAYER`], so that a
/// reference is never hidden under the signal that follows it, and a later signal (an
/// estimate) never under an earlier one of another run. A reference that is the same in
/// every run of a comparison (Fig. 22's true uncertainty, with only the observer changed)
/// is drawn once, near-black, as the reference path is. Series without a sample to draw
/// are left out.
fn time_panel(
    ctx: &Ctx,
    ps: &PanelSpec,
    runs: &[Run],
    missing: &mut BTreeMap<usize, Vec<&'static str>>,
) -> (Panel, bool) {
    let mut p = Panel::time(ps.caption, ps.y_label);
    p.y_scale = ps.y_scale;
    p.y2 = ps.y2.map(|(desc, factor)| (desc.to_owned(), factor));
    let single = runs.len() == 1;
    let unit = unit_of(ps.y_label);
    for (ri, run) in runs.iter().enumerate() {
        let t = run.traj.col("t").unwrap_or_default();
        for (k, sig) in ps.sigs.iter().enumerate() {
            let Some(y) = sig.signal.eval(&run.traj) else {
                let cols = sig.signal.columns().into_iter();
                missing
                    .entry(ri)
                    .or_default()
                    .extend(cols.filter(|c| !run.traj.has(c)));
                continue;
            };
            let common = !single && sig.tone == Tone::Reference && same_in_every_run(sig, runs);
            if common && ri > 0 {
                continue;
            }
            let mut label = match (single, ps.sigs.len()) {
                (true, _) => sig.label.to_owned(),
                _ if common && runs.len() == 2 => format!("{} (both runs)", sig.label),
                _ if common => format!("{} (every run)", sig.label),
                (false, 1) => run.controller.clone(),
                (false, _) => format!("{} {}", run.controller, sig.label),
            };
            if let Some((path, text)) = ps.legend_metric {
                if let Some(v) = summary_metric(run, path) {
                    let v = crate::metric::format_value(v);
                    label.push_str(&format!(" ({text} {v}{})", spaced(unit)));
                }
            }
            let pair = (Signal::Col("t"), sig.signal);
            let mut points = ctx.run_points(run, single, pair, || ctx.points(t, t, &y));
            if ps.upper_envelope {
                points = upper_envelope(&points, ENVELOPE_BUCKETS / 2);
            }
            if points.is_empty() {
                continue;
            }
            let (mut color, width) = run_style(ri, runs.len(), sig.variant, sig.tone);
            if common {
                color = REFERENCE;
            }
            let (style, layer) = if sig.tone == Tone::Reference {
                (Style::Dashed, REFERENCE_LAYER)
            } else {
                (Style::Line, u8::try_from(k + 1).unwrap_or(u8::MAX))
            };
            p.series.push(Series {
                label: Some(label),
                color,
                width,
                style,
                points,
                layer,
            });
        }
    }
    let has_data = !p.series.is_empty();
    add_refs(&mut p, &ps.refs, runs, ps.fit_to_applied);
    if ps.fit_to_applied {
        fit_to_applied(&mut p, unit);
    }
    (p, has_data)
}

/// The unit in a label's last parentheses: `"F_q (N·m)"` → `"N·m"`; empty without one.
fn unit_of(label: &str) -> &str {
    match (label.rfind('('), label.rfind(')')) {
        (Some(a), Some(b)) if a < b => &label[a + 1..b],
        _ => "",
    }
}

/// `" unit"`, or nothing for no unit.
fn spaced(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}

/// How much a reference may differ between runs, as a share of its range, and still be
/// drawn once: half a pixel of a 100 px panel.
const SAME_REFERENCE: f64 = 5e-3;

/// Whether a reference signal is the same in every run: the runs sample the same times and
/// its values differ nowhere by more than [`SAME_REFERENCE`] of its range in the first run,
/// so drawing it once shows all of them.
fn same_in_every_run(sig: &Sig, runs: &[Run]) -> bool {
    let first = (runs[0].traj.col("t"), sig.signal.eval(&runs[0].traj));
    let (Some(t0), Some(y0)) = first else {
        return false;
    };
    let (lo, hi) = y0
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, &v| {
            (a.0.min(v), a.1.max(v))
        });
    let tol = SAME_REFERENCE * (hi - lo).max(0.0);
    runs[1..].iter().all(|r| {
        let (Some(t), Some(y)) = (r.traj.col("t"), sig.signal.eval(&r.traj)) else {
            return false;
        };
        t == t0
            && y.len() == y0.len()
            && y.iter()
                .zip(&y0)
                .all(|(a, b)| (a - b).abs() <= tol || a.to_bits() == b.to_bits())
    })
}

/// The largest-y point of each of `columns` equal time columns over the points' span, in
/// time order: the upper envelope of a magnitude.
fn upper_envelope(points: &[(f64, f64)], columns: usize) -> Vec<(f64, f64)> {
    let (t0, t1) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
            (a.0.min(p.0), a.1.max(p.0))
        });
    if t1.partial_cmp(&t0) != Some(std::cmp::Ordering::Greater) || columns == 0 {
        return points.to_vec();
    }
    let mut best: Vec<Option<(f64, f64)>> = vec![None; columns];
    for &(t, y) in points {
        let c = (((t - t0) / (t1 - t0) * columns as f64) as usize).min(columns - 1);
        if best[c].is_none_or(|b| y > b.1) {
            best[c] = Some((t, y));
        }
    }
    best.into_iter().flatten().collect()
}

/// A number at `metrics.<path[0]>.<path[1]>` of a run's summary.json.
fn summary_metric(run: &Run, path: [&str; 2]) -> Option<f64> {
    run.summary
        .as_ref()?
        .get("metrics")?
        .get(path[0])?
        .get(path[1])?
        .as_f64()
}

/// Labels of the peaks beyond an axis, all in one notation: three significant digits, in
/// kilo (mega) units when the largest is at least 10⁴ (10⁷): `peak 8.01 kN·m`,
/// `peak 12.0 kN·m`; `peak -60.2 rad/s`.
fn peak_labels(peaks: &[f64], unit: &str) -> Vec<String> {
    let largest = peaks.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let (scale, prefix) = match largest {
        m if m >= 1e7 => (1e6, "M"),
        m if m >= 1e4 => (1e3, "k"),
        _ => (1.0, ""),
    };
    peaks
        .iter()
        .map(|&v| {
            let m = v / scale;
            let digits = if m == 0.0 {
                0
            } else {
                (2 - m.abs().log10().floor() as i32).max(0) as usize
            };
            // ASCII '-', as the tick labels beside it.
            let number = format!("{m:.digits$}");
            let unit = if unit.is_empty() {
                String::new()
            } else {
                format!(" {prefix}{unit}")
            };
            format!("peak {number}{unit}")
        })
        .collect()
}

/// Fixes the y axis of an inputs panel to the solid series (applied inputs) and the limit
/// lines, padded by 8 %, and marks the dashed series (commands) beyond it: one triangle per
/// excursion at the axis edge (excursions less than 1 % of the time span apart merge), the
/// largest four labelled with their peak values (in `unit`) in the row along that edge.
fn fit_to_applied(p: &mut Panel, unit: &str) {
    let kept = p
        .series
        .iter()
        .filter(|s| s.style != Style::Dashed)
        .flat_map(|s| &s.points);
    let (lo, hi, t0, t1) = kept.fold(
        (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ),
        |a, q| (a.0.min(q.1), a.1.max(q.1), a.2.min(q.0), a.3.max(q.0)),
    );
    if lo > hi || lo.is_nan() || hi.is_nan() {
        return;
    }
    let pad = 0.08 * (hi - lo).max(f64::MIN_POSITIVE);
    let (lo, hi) = (lo - pad, hi + pad);
    p.y_range = Some((lo, hi));
    let gap = 0.01 * (t1 - t0).max(0.0);
    let mut marks: Vec<(usize, (f64, f64))> = Vec::new();
    for (si, s) in p.series.iter().enumerate() {
        if s.style != Style::Dashed {
            continue;
        }
        let mut cluster: Option<(f64, f64, f64)> = None; // (last t, peak t, peak y)
        let mut flush = |c: Option<(f64, f64, f64)>| {
            if let Some((_, tp, yp)) = c {
                marks.push((si, (tp, yp)));
            }
        };
        for &(t, y) in &s.points {
            let beyond = y > hi || y < lo;
            match (&mut cluster, beyond) {
                (Some(c), true) if t - c.0 <= gap && (y > hi) == (c.2 > hi) => {
                    c.0 = t;
                    if y.abs() > c.2.abs() {
                        (c.1, c.2) = (t, y);
                    }
                }
                (_, true) => {
                    flush(cluster.take());
                    cluster = Some((t, t, y));
                }
                (Some(c), false) if t - c.0 > gap => flush(cluster.take()),
                _ => {}
            }
        }
        flush(cluster);
    }
    if marks.is_empty() {
        return;
    }
    let mut by_size: Vec<usize> = (0..marks.len()).collect();
    by_size.sort_by(|&a, &b| marks[b].1 .1.abs().total_cmp(&marks[a].1 .1.abs()));
    let labelled: Vec<usize> = by_size.iter().copied().take(4).collect();
    let texts = peak_labels(
        &labelled.iter().map(|&i| marks[i].1 .1).collect::<Vec<_>>(),
        unit,
    );
    let mut beyond: Vec<Series> = Vec::new();
    for (i, &(si, (t, y))) in marks.iter().enumerate() {
        // ±∞: at the axis edge, in the band the renderer keeps there for these marks.
        let edge = if y > hi {
            f64::INFINITY
        } else {
            f64::NEG_INFINITY
        };
        let color = p.series[si].color;
        if let Some(k) = labelled.iter().position(|&l| l == i) {
            p.notes.push(Note {
                at: (t, edge),
                text: texts[k].clone(),
                color,
                row: 0,
            });
        }
        match beyond.iter_mut().find(|b| b.color == color) {
            Some(b) => b.points.push((t, edge)),
            None => beyond.push(Series {
                label: None,
                color,
                width: 1,
                style: Style::Beyond(7),
                points: vec![(t, edge)],
                layer: REFERENCE_LAYER,
            }),
        }
    }
    if let Some(first) = beyond.first_mut() {
        first.label = Some("command beyond the axis".to_owned());
    }
    p.series.extend(beyond);
}

/// How near its applied input a limit must be to be drawn, in spans of the input's range.
const LIMIT_REACH: f64 = 0.25;

/// Adds the reference lines (u_d dashed near-black, limits dotted grey), drawn on top, that
/// are on-scale; the others are named in the caption as off-scale. u_d is on-scale within
/// 3 × the data's max |y|. A limit of a panel fitted to its applied input
/// (`fit_to_applied`) is on-scale where the input binds on it or nearly: within a quarter
/// of the input's own range beyond it ([`LIMIT_REACH`]; a limit far from the signal would
/// squeeze it: the REMUS 100's −n_max when the propeller never reverses, the paper
/// vehicle's ±2000 N when F_u stays near 300 N); else within 20 × the data's max |y|.
fn add_refs(p: &mut Panel, refs: &[RefLine], runs: &[Run], fit_to_applied: bool) {
    let data = p.series.iter().flat_map(|s| s.points.iter());
    let (t0, t1, m) = data.fold((f64::INFINITY, f64::NEG_INFINITY, 0.0f64), |a, q| {
        (a.0.min(q.0), a.1.max(q.0), a.2.max(q.1.abs()))
    });
    if t0 > t1 {
        return;
    }
    let applied = p
        .series
        .iter()
        .filter(|s| s.style == Style::Line)
        .flat_map(|s| s.points.iter().map(|q| q.1))
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| {
            (a.0.min(v), a.1.max(v))
        });
    let span = applied.1 - applied.0;
    let on_scale = |r: RefLine, v: f64| match r {
        RefLine::Ud => m <= 0.0 || v.abs() <= 3.0 * m,
        _ if fit_to_applied && span > 0.0 => {
            (applied.0 - LIMIT_REACH * span..=applied.1 + LIMIT_REACH * span).contains(&v)
        }
        _ => m <= 0.0 || v.abs() <= 20.0 * m,
    };
    let mut lines: Vec<Series> = Vec::new();
    for &r in refs {
        let mut values: Vec<f64> = runs.iter().flat_map(|run| r.values(run)).collect();
        values.sort_by(f64::total_cmp);
        values.dedup();
        let (shown, off): (Vec<f64>, Vec<f64>) =
            values.into_iter().rev().partition(|&v| on_scale(r, v));
        for (note, _) in r.labelled(&off) {
            let note = format!(" — {note} off-scale");
            if !p.caption.contains(&note) {
                p.caption.push_str(&note);
            }
        }
        let labels = r.labelled(&shown);
        for v in shown {
            let (color, style, width) = if matches!(r, RefLine::Ud) {
                (REFERENCE, Style::Dashed, 1)
            } else {
                (GREY, Style::Dotted, 2)
            };
            let label = labels
                .iter()
                .find(|(_, vs)| vs.contains(&v))
                .map(|(l, _)| l.clone());
            let first = label
                .as_ref()
                .is_some_and(|l| !lines.iter().any(|s| s.label.as_ref() == Some(l)));
            lines.push(Series {
                label: label.filter(|_| first),
                color,
                width,
                style,
                points: vec![(t0, v), (t1, v)],
                layer: REFERENCE_LAYER,
            });
        }
    }
    p.series.extend(lines);
}

/// `path`: the reference path and each vehicle track in the x–z plane, depth downward.
fn path_figure(ctx: &Ctx, runs: &[Run], notes: &mut Vec<String>) -> Option<Figure> {
    let mut p = Panel {
        caption: "reference path and vehicle track".to_owned(),
        x_label: "x (m)".to_owned(),
        y_label: "depth z (m), down".to_owned(),
        series: Vec::new(),
        y_down: true,
        tight_x: false,
        max_exaggeration: Some(10.0),
        y_range: None,
        x_scale: crate::model::Scale::Linear,
        y_scale: crate::model::Scale::Linear,
        notes: Vec::new(),
        y2: None,
    };
    let single = runs.len() == 1;
    let reference = runs.iter().find_map(|r| {
        let (t, x_f, z_f) = (r.traj.col("t")?, r.traj.col("x_F")?, r.traj.col("z_F")?);
        let pair = (Signal::Col("x_F"), Signal::Col("z_F"));
        let pts = ctx.run_points(r, single, pair, || ctx.points(t, x_f, z_f));
        Some(pts).filter(|p| !p.is_empty())
    });
    if let Some(points) = reference {
        p.series.push(Series {
            label: Some("reference path".to_owned()),
            color: REFERENCE,
            width: 1,
            style: Style::Dashed,
            points,
            layer: REFERENCE_LAYER,
        });
    } else if ctx.window.is_some() {
        notes.push(
            "path: no run has x_F and z_F samples in the window; reference path not drawn"
                .to_owned(),
        );
    } else {
        notes.push("path: no run has x_F and z_F columns; reference path not drawn".to_owned());
    }
    let starts: Vec<Series> = (0..runs.len())
        .filter_map(|ri| track(ctx, &mut p, ri, runs, notes))
        .collect();
    p.series.extend(starts);
    if !p
        .series
        .iter()
        .any(|s| matches!(s.style, Style::Line | Style::Dashed))
    {
        notes.push("path: skipped, no data".to_owned());
        return None;
    }
    let (portion, start) = match ctx.window {
        Some(w) => (format!(" within {}", window_text(w)), "the window's start"),
        None => (String::new(), "the start"),
    };
    Some(Figure {
        stem: "path".to_owned(),
        title: ctx.title("path"),
        caption: format!(
            "Reference path (x_F, z_F; dashed, drawn on top) and vehicle track (x, z){portion} \
             in the vertical plane, depth increasing downward; black circles mark {start}."
        ),
        footer: String::new(),
        panels: vec![p],
    })
}

/// Adds run `ri`'s track to the path panel and returns its start marker (drawn after all
/// tracks, so that it stays visible and the legend lists it last).
fn track(
    ctx: &Ctx,
    p: &mut Panel,
    ri: usize,
    runs: &[Run],
    notes: &mut Vec<String>,
) -> Option<Series> {
    let run = &runs[ri];
    let (Some(x), Some(z)) = (run.traj.col("x"), run.traj.col("z")) else {
        notes.push(format!(
            "path: {} has no x or z column; track not drawn",
            run.controller
        ));
        return None;
    };
    let t = run.traj.col("t").unwrap_or_default();
    let pair = (Signal::Col("x"), Signal::Col("z"));
    let points = ctx.run_points(run, runs.len() == 1, pair, || ctx.points(t, x, z));
    if points.is_empty() {
        return None;
    }
    // Decimation keeps a bucket's first point only if it is an extreme, so the start is
    // looked up in the samples themselves.
    let start = ctx.first_point(t, x, z);
    let (color, width) = run_style(ri, runs.len(), 0, Tone::Primary);
    let label = if runs.len() == 1 {
        "vehicle track".to_owned()
    } else {
        run.controller.clone()
    };
    p.series.push(Series {
        label: Some(label),
        color,
        width,
        style: Style::Line,
        points,
        layer: 1,
    });
    let start_label = if ctx.window.is_some() {
        "window start"
    } else {
        "start"
    };
    // Every run's start gets the same neutral marker, so that the one legend entry shows
    // the colour actually drawn (the tracks' colours name the runs).
    Some(Series {
        label: (ri == 0).then(|| start_label.to_owned()),
        color: START,
        width: 1,
        style: Style::Markers(7),
        points: vec![start?],
        layer: u8::MAX,
    })
}

// The figures of a 3-D run (SPEC §17): the plan view x–y with the path, the depth along
// the path (z and z_F against ω) and a 3-D perspective of path and track (a cabinet
// projection: x to the right, y receding at 30° and half scale, depth down), each only
// for runs with the 3-D columns (`y`, `y_F`), so the vertical-plane figures are unchanged.

/// How a figure maps a run's columns to the panel's (x, y).
#[derive(Clone, Copy)]
enum View {
    /// (x, y), north up: the plan view.
    Plan,
    /// (ω, z) with the path's (ω, z_F): depth along the path.
    Depth,
    /// Cabinet projection of (x, y, z).
    Perspective,
}

impl View {
    /// The track's and the path's points of `run`, all samples (None without the columns).
    fn xy(self, run: &Run, of_path: bool) -> Option<(Vec<f64>, Vec<f64>)> {
        let c = |name: &str| run.traj.col(name);
        let (x, y, z) = if of_path {
            (c("x_F")?, c("y_F")?, c("z_F")?)
        } else {
            (c("x")?, c("y")?, c("z")?)
        };
        Some(match self {
            View::Plan => (y.to_vec(), x.to_vec()),
            View::Depth => (c("omega")?.to_vec(), z.to_vec()),
            View::Perspective => {
                let (s, k) = ((PI / 6.0).sin(), (PI / 6.0).cos());
                let px = x.iter().zip(y).map(|(x, y)| x + 0.5 * k * y).collect();
                let pz = z.iter().zip(y).map(|(z, y)| z - 0.5 * s * y).collect();
                (px, pz)
            }
        })
    }
}

/// The three map-like figures of a 3-D run (none for a vertical-plane one).
pub(crate) fn maps_3d(ctx: &Ctx, runs: &[Run], notes: &mut Vec<String>) -> Vec<Figure> {
    if !runs.iter().any(|r| r.traj.col("y_F").is_some()) {
        return Vec::new();
    }
    [
        (
            View::Plan,
            "plan",
            "plan view",
            "Plan view: the reference path (y_F, x_F; dashed, on top) and the vehicle track \
             (y, x) seen from above, north (x) up, east (y) to the right, equal scales; black \
             circles mark the start.",
            "y (m), east",
            "x (m), north",
            false,
        ),
        (
            View::Depth,
            "depth",
            "depth along the path",
            "Depth along the path: the path's depth z_F (dashed, on top) and the vehicle's \
             depth z against the path parameter ω (arc length, m), depth increasing downward.",
            "ω (m) along the path",
            "depth z (m), down",
            true,
        ),
        (
            View::Perspective,
            "perspective",
            "3-D perspective",
            "3-D perspective (cabinet projection): x to the right, y receding at 30° at half \
             scale, depth down; the reference path dashed, the vehicle track solid, black \
             circles at the start.",
            "x + 0.43 y (m)",
            "z − 0.25 y (m), down",
            true,
        ),
    ]
    .into_iter()
    .filter_map(|(view, stem, what, caption, xl, yl, y_down)| {
        map_figure(
            ctx,
            runs,
            notes,
            view,
            stem,
            what,
            caption,
            (xl, yl),
            y_down,
        )
    })
    .collect()
}

#[allow(clippy::too_many_arguments)]
fn map_figure(
    ctx: &Ctx,
    runs: &[Run],
    notes: &mut Vec<String>,
    view: View,
    stem: &str,
    what: &str,
    caption: &str,
    (x_label, y_label): (&str, &str),
    y_down: bool,
) -> Option<Figure> {
    let mut p = Panel {
        caption: what.to_owned(),
        x_label: x_label.to_owned(),
        y_label: y_label.to_owned(),
        series: Vec::new(),
        y_down,
        tight_x: false,
        max_exaggeration: match view {
            View::Depth => None,
            _ => Some(10.0),
        },
        y_range: None,
        x_scale: crate::model::Scale::Linear,
        y_scale: crate::model::Scale::Linear,
        notes: Vec::new(),
        y2: None,
    };
    if let Some(r) = runs.iter().find(|r| r.traj.col("y_F").is_some()) {
        let t = r.traj.col("t").unwrap_or_default();
        if let Some((xs, ys)) = view.xy(r, true) {
            p.series.push(Series {
                label: Some("reference path".to_owned()),
                color: REFERENCE,
                width: 1,
                style: Style::Dashed,
                points: ctx.points(t, &xs, &ys),
                layer: REFERENCE_LAYER,
            });
        }
    }
    let mut starts = Vec::new();
    for (ri, run) in runs.iter().enumerate() {
        let Some((xs, ys)) = view.xy(run, false) else {
            notes.push(format!(
                "{stem}: {} has no 3-D columns; track not drawn",
                run.controller
            ));
            continue;
        };
        let t = run.traj.col("t").unwrap_or_default();
        let (color, width) = run_style(ri, runs.len(), 0, Tone::Primary);
        p.series.push(Series {
            label: Some(if runs.len() == 1 {
                "vehicle track".to_owned()
            } else {
                run.controller.clone()
            }),
            color,
            width,
            style: Style::Line,
            points: ctx.points(t, &xs, &ys),
            layer: 1,
        });
        if let Some(start) = ctx.first_point(t, &xs, &ys) {
            starts.push(Series {
                label: (ri == 0).then(|| "start".to_owned()),
                color: START,
                width: 1,
                style: Style::Markers(7),
                points: vec![start],
                layer: u8::MAX,
            });
        }
    }
    p.series.extend(starts);
    if !p.series.iter().any(|s| !s.points.is_empty()) {
        return None;
    }
    Some(Figure {
        stem: stem.to_owned(),
        title: ctx.title(what),
        caption: caption.to_owned(),
        footer: String::new(),
        panels: vec![p],
    })
}

#[cfg(test)]
mod tests {
    use super::{peak_labels, upper_envelope, wrap_pi};
    use std::f64::consts::PI;

    #[test]
    fn peak_labels_share_one_notation_and_carry_the_unit() {
        assert_eq!(
            peak_labels(&[8008.0, 9952.0, 11960.0], "N·m"),
            ["peak 8.01 kN·m", "peak 9.95 kN·m", "peak 12.0 kN·m"]
        );
        assert_eq!(
            peak_labels(&[-60.24, 228.1], "rad/s"),
            ["peak -60.2 rad/s", "peak 228 rad/s"]
        );
        assert_eq!(
            peak_labels(&[0.3, -0.0571], "rad"),
            ["peak 0.300 rad", "peak -0.0571 rad"]
        );
    }

    #[test]
    fn the_upper_envelope_keeps_each_columns_largest_point() {
        let pts: Vec<(f64, f64)> = (0..100)
            .map(|i| (f64::from(i), f64::from(i % 10)))
            .collect();
        let env = upper_envelope(&pts, 10);
        assert_eq!(env.len(), 10);
        assert!(env.iter().all(|p| p.1 == 9.0), "{env:?}");
        assert!(env.windows(2).all(|w| w[0].0 < w[1].0));
    }

    #[test]
    fn wrap_into_half_open_interval() {
        assert_eq!(wrap_pi(PI), PI);
        assert!((wrap_pi(-PI) - PI).abs() < 1e-12);
        assert!((wrap_pi(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
        assert_eq!(wrap_pi(0.25), 0.25);
    }
}
