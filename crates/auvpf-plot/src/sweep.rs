//! Figures of a sweep directory (`runs.csv`): a histogram per key metric and a scatter plot
//! of each key metric against each varied parameter. Only runs with status `ok` are drawn;
//! the failed ones are counted in every caption.
//!
//! Each metric's axis is chosen from its values ([`axis_for`]): logarithmic when they are
//! all positive and span more than two decades; otherwise linear, clipped to a robust range
//! when a few outliers would squash the rest (they are then drawn as triangles at the axis
//! edge and counted in the caption). [`AxisChoice`] overrides the choice (`--log`,
//! `--linear`).

use crate::data::Sweep;
use crate::metric::{format_value, unit};
use crate::model::{palette, Figure, Note, Panel, Scale, Series, Style};
use crate::AxisChoice;

/// How one metric is drawn along its axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Axis {
    /// Linear over every value.
    Linear,
    /// Base-10 logarithmic over the positive values (the others are outliers at the low
    /// edge).
    Log,
    /// Linear over `lo..=hi`; values outside are outliers drawn at the edge.
    Clipped(f64, f64),
}

/// A value is an outlier when it lies further than this many times the width of the bulk
/// (1st to 99th percentile) beyond the bulk.
const FENCE: f64 = 3.0;
/// A log axis is chosen when the positive values span more than this ratio (two decades).
const LOG_RATIO: f64 = 100.0;
/// Outliers are clipped only when the full span exceeds the robust span this many times.
const CLIP_RATIO: f64 = 5.0;

/// The quantile `q` in [0, 1] of sorted values (linear interpolation, type 7).
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let h = q * (sorted.len() - 1) as f64;
    let (i, f) = (h.floor() as usize, h - h.floor());
    let next = sorted[(i + 1).min(sorted.len() - 1)];
    sorted[i] + f * (next - sorted[i])
}

/// The axis for a metric's finite `values` under `choice` (see the module docs): `Auto`
/// gives a log axis for all-positive values spanning more than two decades; else, with the
/// bulk B = [p1, p99] (1st and 99th percentiles) of width w > 0, the range of the values
/// within B ± 3w when some lie outside it and the whole span is more than 5 × that range;
/// else linear. Percentiles rather than quartiles keep a mode at zero (runs that never
/// saturate) inside the range. `Log` is log when some value is positive, `Linear` always
/// linear.
pub(crate) fn axis_for(values: &[f64], choice: AxisChoice) -> Axis {
    let mut v: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    if v.is_empty() {
        return Axis::Linear;
    }
    v.sort_by(f64::total_cmp);
    let (min, max) = (v[0], v[v.len() - 1]);
    match choice {
        AxisChoice::Linear => return Axis::Linear,
        AxisChoice::Log => return if max > 0.0 { Axis::Log } else { Axis::Linear },
        AxisChoice::Auto => {}
    }
    if min > 0.0 && max / min > LOG_RATIO {
        return Axis::Log;
    }
    let (p1, p99) = (quantile(&v, 0.01), quantile(&v, 0.99));
    // Halves keep the width finite for values near ±f64::MAX.
    let half_w = p99 / 2.0 - p1 / 2.0;
    if half_w <= 0.0 {
        return Axis::Linear;
    }
    let (fence_lo, fence_hi) = (p1 - 2.0 * FENCE * half_w, p99 + 2.0 * FENCE * half_w);
    let inliers: Vec<f64> = v
        .iter()
        .copied()
        .filter(|x| (fence_lo..=fence_hi).contains(x))
        .collect();
    let (Some(&lo), Some(&hi)) = (inliers.first(), inliers.last()) else {
        return Axis::Linear;
    };
    let robust = (hi - lo)
        .max(1e-12 * lo.abs().max(hi.abs()))
        .max(f64::MIN_POSITIVE);
    let outliers = inliers.len() < v.len();
    if outliers && (max / 2.0 - min / 2.0) > CLIP_RATIO * robust / 2.0 {
        Axis::Clipped(lo, hi)
    } else {
        Axis::Linear
    }
}

/// Text for an axis label and a caption describing the choice.
fn axis_text(axis: Axis) -> (&'static str, String) {
    match axis {
        Axis::Linear => ("", String::new()),
        Axis::Log => (
            ", log scale",
            " Logarithmic axis: the values span more than two decades.".to_owned(),
        ),
        Axis::Clipped(lo, hi) => (
            "",
            format!(
                " Axis clipped to {}…{} (the values within 3 widths of the 1st–99th \
                 percentile range); outliers are triangles at its edge.",
                format_value(lo),
                format_value(hi)
            ),
        ),
    }
}

/// Whether a value lies outside what `axis` shows.
fn is_outlier(axis: Axis, v: f64) -> bool {
    match axis {
        Axis::Linear => false,
        Axis::Log => v <= 0.0,
        Axis::Clipped(lo, hi) => !(lo..=hi).contains(&v),
    }
}

/// "; 3 outliers (2 above 0.5, max 4.35; 1 below 0.1, min 0.01)" or empty.
fn outlier_text(axis: Axis, values: &[f64]) -> String {
    let out: Vec<f64> = values
        .iter()
        .copied()
        .filter(|v| v.is_finite() && is_outlier(axis, *v))
        .collect();
    if out.is_empty() {
        return String::new();
    }
    match axis {
        Axis::Log => format!(
            " {} value(s) ≤ 0 cannot be shown on the log axis.",
            out.len()
        ),
        Axis::Clipped(lo, hi) => {
            let above: Vec<f64> = out.iter().copied().filter(|v| *v > hi).collect();
            let below: Vec<f64> = out.iter().copied().filter(|v| *v < lo).collect();
            let mut parts = Vec::new();
            if let Some(m) = above.iter().copied().reduce(f64::max) {
                parts.push(format!(
                    "{} above the axis (max {})",
                    above.len(),
                    format_value(m)
                ));
            }
            if let Some(m) = below.iter().copied().reduce(f64::min) {
                parts.push(format!(
                    "{} below it (min {})",
                    below.len(),
                    format_value(m)
                ));
            }
            format!(" Outliers: {}.", parts.join(", "))
        }
        Axis::Linear => String::new(),
    }
}

/// Metrics plotted when present; if none is, every numeric metric column is.
const KEY_METRICS: [&str; 4] = ["z_e.steady_max_abs", "z_e.rms", "u_err.rms", "effort_F_q"];

/// Which columns of `runs.csv` are parameters and which are metrics.
struct Layout {
    params: Vec<usize>,
    metrics: Vec<usize>,
    status: Option<usize>,
}

/// Splits the header: `index`, varied keys, `status`, `error`, metrics.
fn layout(header: &[String], notes: &mut Vec<String>) -> Layout {
    let first = usize::from(header.first().is_some_and(|h| h == "index"));
    let status = header.iter().position(|h| h == "status");
    let Some(s) = status else {
        notes.push(
            "sweep: runs.csv has no status column; cannot tell varied parameters from metrics, \
             so no scatter plots"
                .to_owned(),
        );
        return Layout {
            params: Vec::new(),
            metrics: (first..header.len()).collect(),
            status,
        };
    };
    Layout {
        params: (first..s).collect(),
        metrics: (s + 1..header.len())
            .filter(|&i| header[i] != "error")
            .collect(),
        status,
    }
}

/// The column `c` of the given rows as numbers (NaN where a cell is not a finite number).
fn numbers(rows: &[&Vec<String>], c: usize) -> Vec<f64> {
    rows.iter()
        .map(|r| {
            r[c].trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .unwrap_or(f64::NAN)
        })
        .collect()
}

/// A file-name-safe version of a column name.
pub(crate) fn sanitize(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Axis label: the column name with its unit if known, and "log scale" on a log axis.
fn axis_label(key: &str, axis: Axis) -> String {
    let (log, _) = axis_text(axis);
    match (unit(key), log) {
        (Some(u), _) => format!("{key} ({u}{log})"),
        (None, "") => key.to_owned(),
        (None, _) => format!("{key} (log scale)"),
    }
}

/// All sweep figures, each metric on the axis `choice` asks for.
pub(crate) fn sweep_figures(
    sw: &Sweep,
    scenario: &str,
    choice: AxisChoice,
    notes: &mut Vec<String>,
) -> Vec<Figure> {
    let lay = layout(&sw.header, notes);
    let ok = ok_rows(sw, &lay, notes);
    let failed = sw.rows.len() - ok.len();
    let ctx = SweepCtx {
        scenario,
        failed,
        choice,
    };
    if ok.is_empty() {
        notes.push("sweep: no successful run; no figures".to_owned());
        return Vec::new();
    }
    let numeric = |c: &usize| numbers(&ok, *c).iter().any(|v| v.is_finite());
    let key = key_metrics(sw, &lay, &numeric);
    let mut figs: Vec<Figure> = key
        .iter()
        .map(|&m| histogram(&ctx, &sw.header[m], &numbers(&ok, m)))
        .collect();
    let group_col = lay
        .params
        .iter()
        .copied()
        .find(|&p| sw.header[p] == GROUP_COLUMN && !numeric(&p));
    let groups: Option<Vec<&str>> = group_col.map(|g| ok.iter().map(|r| r[g].trim()).collect());
    for &p in lay.params.iter().filter(|&&p| Some(p) != group_col) {
        if !numeric(&p) {
            let name = &sw.header[p];
            notes.push(format!(
                "sweep: parameter {name} is not numeric; no scatter"
            ));
            continue;
        }
        let xs = numbers(&ok, p);
        for &m in &key {
            let (param, metric) = (&sw.header[p], &sw.header[m]);
            let pts = Scatter {
                xs: &xs,
                ys: &numbers(&ok, m),
                groups: groups.as_deref(),
            };
            figs.push(scatter(&ctx, param, metric, &pts));
        }
    }
    figs
}

/// What every sweep figure needs besides its data.
struct SweepCtx<'a> {
    scenario: &'a str,
    /// Runs not ok (not drawn, counted in captions).
    failed: usize,
    choice: AxisChoice,
}

impl SweepCtx<'_> {
    /// " 1 failed run is not shown." or empty.
    fn failed_text(&self) -> String {
        match self.failed {
            0 => String::new(),
            1 => " 1 failed run is not shown.".to_owned(),
            n => format!(" {n} failed runs are not shown."),
        }
    }
}

/// A categorical parameter column by which scatter points are coloured.
const GROUP_COLUMN: &str = "controller";

/// The rows with status `ok` (all rows without a status column); notes the others.
fn ok_rows<'a>(sw: &'a Sweep, lay: &Layout, notes: &mut Vec<String>) -> Vec<&'a Vec<String>> {
    let ok: Vec<&Vec<String>> = sw
        .rows
        .iter()
        .filter(|r| {
            lay.status
                .is_none_or(|s| r[s].trim().eq_ignore_ascii_case("ok"))
        })
        .collect();
    if ok.len() < sw.rows.len() {
        notes.push(format!(
            "sweep: {} of {} runs not ok; excluded from figures",
            sw.rows.len() - ok.len(),
            sw.rows.len()
        ));
    }
    ok
}

/// The [`KEY_METRICS`] present, or every numeric metric column if none is.
fn key_metrics(sw: &Sweep, lay: &Layout, numeric: &dyn Fn(&usize) -> bool) -> Vec<usize> {
    let metrics: Vec<usize> = lay.metrics.iter().copied().filter(numeric).collect();
    let key: Vec<usize> = KEY_METRICS
        .iter()
        .filter_map(|k| metrics.iter().copied().find(|&c| sw.header[c] == *k))
        .collect();
    if key.is_empty() {
        metrics
    } else {
        key
    }
}

/// Bin centres, counts and the bin width of the finite values (√n rule, 1 to 30 bins).
pub(crate) fn bins(values: &[f64]) -> (Vec<(f64, f64)>, f64) {
    let v: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, &x| {
        (a.0.min(x), a.1.max(x))
    });
    if v.is_empty() {
        return (Vec::new(), 1.0);
    }
    // Halves keep the span finite for values near ±f64::MAX.
    let half_span = hi / 2.0 - lo / 2.0;
    if half_span <= 0.5e-12 * lo.abs().max(hi.abs()).max(1e-300) {
        let w = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        return (vec![(lo, v.len() as f64)], w);
    }
    let k = ((v.len() as f64).sqrt().ceil() as usize).clamp(1, 30);
    let half_w = half_span / k as f64;
    let mut counts = vec![0usize; k];
    for x in &v {
        let i = (x / 2.0 - lo / 2.0) / half_w;
        counts[(i as usize).min(k - 1)] += 1;
    }
    let centres = counts
        .iter()
        .enumerate()
        .map(|(i, &c)| (lo + (i as f64 + 0.5) * half_w * 2.0, c as f64))
        .collect();
    (centres, 2.0 * half_w)
}

/// Histogram of one metric on the axis [`axis_for`] picks: log bins on a log axis; on a
/// clipped axis the bins cover the robust range and the outliers are counted in a triangle
/// at each edge.
fn histogram(ctx: &SweepCtx, metric: &str, values: &[f64]) -> Figure {
    let axis = axis_for(values, ctx.choice);
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    let n = finite.len();
    let shown: Vec<f64> = finite
        .iter()
        .copied()
        .filter(|v| !is_outlier(axis, *v))
        .collect();
    let (bars, w) = match axis {
        Axis::Log => {
            let logs: Vec<f64> = shown.iter().map(|v| v.log10()).collect();
            let (b, w) = bins(&logs);
            (b.into_iter().map(|(c, k)| (10f64.powf(c), k)).collect(), w)
        }
        _ => bins(&shown),
    };
    let mut p = single_panel(
        format!("{metric} over {n} runs"),
        axis_label(metric, axis),
        "runs (count)".to_owned(),
        vec![Series {
            label: Some(format!("{metric} (N = {n})")),
            color: palette(0),
            width: 1,
            style: Style::Bars(w),
            points: bars,
            layer: 0,
        }],
    );
    if axis == Axis::Log {
        p.x_scale = Scale::Log;
    }
    // Bars too short to see (a lone outlier among hundreds) get their count written above.
    let tallest = p.series[0].points.iter().map(|b| b.1).fold(0.0, f64::max);
    for &(x, k) in &p.series[0].points {
        if k > 0.0 && k < 0.03 * tallest {
            p.notes.push(Note {
                at: (x, k),
                text: format!("{k}"),
                color: palette(0),
                row: 0,
            });
        }
    }
    if let Axis::Clipped(lo, hi) = axis {
        let above = finite.iter().filter(|v| **v > hi).count();
        let below = finite.iter().filter(|v| **v < lo).count();
        let pad = 0.5 * w;
        let mut marks = Vec::new();
        for (count, x, side) in [(above, hi + pad, "above"), (below, lo - pad, "below")] {
            if count > 0 {
                marks.push((x, count as f64));
                p.notes.push(Note {
                    at: (x, count as f64),
                    text: format!("{count} {side}"),
                    color: OUTLIER,
                    row: 0,
                });
            }
        }
        p.series.push(Series {
            label: Some("outliers beyond the axis (count)".to_owned()),
            color: OUTLIER,
            width: 1,
            style: Style::Markers(7),
            points: marks,
            layer: 1,
        });
    }
    let (_, about) = axis_text(axis);
    Figure {
        stem: format!("hist_{}", sanitize(metric)),
        title: format!("{} — sweep: distribution of {metric}", ctx.scenario),
        caption: format!(
            "Histogram of {metric} over the {n} successful runs.{about}{}{}",
            outlier_text(axis, &finite),
            ctx.failed_text()
        ),
        footer: footer(axis, &finite, ctx),
        panels: vec![p],
    }
}

/// The line under a sweep figure: the axis choice, outliers and failed runs, or empty.
fn footer(axis: Axis, values: &[f64], ctx: &SweepCtx) -> String {
    let mut parts = Vec::new();
    match axis {
        Axis::Log => parts.push("log axis (values span > 2 decades)".to_owned()),
        Axis::Clipped(lo, hi) => parts.push(format!(
            "axis clipped to {}…{}",
            format_value(lo),
            format_value(hi)
        )),
        Axis::Linear => {}
    }
    let out = values.iter().filter(|v| is_outlier(axis, **v)).count();
    if out > 0 {
        parts.push(format!("{out} outlier(s) drawn as triangles at the edge"));
    }
    if ctx.failed > 0 {
        parts.push(format!("{} failed run(s) not shown", ctx.failed));
    }
    parts.join("; ")
}

/// Colour of outlier markers.
const OUTLIER: plotters::style::RGBColor = plotters::style::RGBColor(200, 30, 30);

/// The data of one scatter plot: x and y per run, and optionally a group label per run.
struct Scatter<'a> {
    xs: &'a [f64],
    ys: &'a [f64],
    groups: Option<&'a [&'a str]>,
}

/// Scatter of a metric against a parameter, one colour per group (e.g. controller); the
/// metric's axis as [`axis_for`] picks it, outliers as triangles at the edge.
fn scatter(ctx: &SweepCtx, param: &str, metric: &str, data: &Scatter) -> Figure {
    let axis = axis_for(data.ys, ctx.choice);
    let label = |i: usize| data.groups.map_or("runs", |g| g[i]);
    let mut names: Vec<&str> = Vec::new();
    for i in 0..data.xs.len() {
        if !names.contains(&label(i)) {
            names.push(label(i));
        }
    }
    let finite: Vec<(usize, f64, f64)> = (0..data.xs.len())
        .map(|i| (i, data.xs[i], data.ys[i]))
        .filter(|(_, x, y)| x.is_finite() && y.is_finite())
        .collect();
    let edge = |y: f64| match axis {
        Axis::Clipped(_, hi) if y > hi => Some(hi),
        Axis::Clipped(lo, _) if y < lo => Some(lo),
        _ => None,
    };
    let mut series: Vec<Series> = Vec::new();
    let mut beyond: Vec<Series> = Vec::new();
    for (gi, name) in names.iter().enumerate() {
        let mine = finite.iter().filter(|p| label(p.0) == *name);
        let points: Vec<(f64, f64)> = mine
            .clone()
            .filter(|p| !is_outlier(axis, p.2))
            .map(|p| (p.1, p.2))
            .collect();
        let out: Vec<(f64, f64)> = mine.filter_map(|p| Some((p.1, edge(p.2)?))).collect();
        let n = finite.iter().filter(|p| label(p.0) == *name).count();
        series.push(Series {
            label: Some(format!("{name} (N = {n})")),
            color: palette(gi),
            width: 1,
            style: Style::Markers(5),
            points,
            layer: 0,
        });
        if !out.is_empty() {
            beyond.push(Series {
                label: Some(format!("{name}: {} outlier(s) beyond the axis", out.len())),
                color: palette(gi),
                width: 1,
                style: Style::Beyond(7),
                points: out,
                layer: 1,
            });
        }
    }
    series.extend(beyond);
    let mut panel = single_panel(
        format!("{metric} vs {param}"),
        axis_label(param, Axis::Linear),
        axis_label(metric, axis),
        series,
    );
    match axis {
        Axis::Log => panel.y_scale = Scale::Log,
        Axis::Clipped(lo, hi) => {
            let pad = 0.05 * (hi - lo).max(1e-12 * hi.abs().max(lo.abs()));
            panel.y_range = Some((lo - pad, hi + pad));
        }
        Axis::Linear => {}
    }
    let ys: Vec<f64> = finite.iter().map(|p| p.2).collect();
    let (_, about) = axis_text(axis);
    Figure {
        stem: format!("scatter_{}_vs_{}", sanitize(metric), sanitize(param)),
        title: format!("{} — sweep: {metric} vs {param}", ctx.scenario),
        caption: format!(
            "{metric} of each successful run against the varied parameter {param}.{about}{}{}",
            outlier_text(axis, &ys),
            ctx.failed_text()
        ),
        footer: footer(axis, &ys, ctx),
        panels: vec![panel],
    }
}

/// A panel with padded axes.
fn single_panel(caption: String, x_label: String, y_label: String, series: Vec<Series>) -> Panel {
    Panel {
        caption,
        x_label,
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bins_cover_all_values() {
        let v: Vec<f64> = (0..100).map(f64::from).collect();
        let (b, w) = bins(&v);
        assert_eq!(b.len(), 10);
        assert!((w - 9.9).abs() < 1e-12);
        assert_eq!(b.iter().map(|p| p.1).sum::<f64>(), 100.0);
        assert_eq!(bins(&[3.0, 3.0]).0, vec![(3.0, 2.0)]);
    }

    #[test]
    fn axis_is_chosen_per_metric() {
        let auto = AxisChoice::Auto;
        // The README's sweep: 999 values near 2e-3 and one at 4.35 → log (3 decades).
        let mut v: Vec<f64> = (0..999).map(|i| 1.3e-3 + 4e-6 * f64::from(i)).collect();
        v.push(4.347);
        assert_eq!(axis_for(&v, auto), Axis::Log);
        // Less than two decades, no outlier: linear.
        let w: Vec<f64> = (1..=100).map(f64::from).collect();
        assert_eq!(axis_for(&w, auto), Axis::Linear);
        // Zeros rule out a log axis: the outlier is clipped instead, the zeros stay.
        let mut z: Vec<f64> = w
            .iter()
            .map(|v| if *v <= 20.0 { 0.0 } else { *v })
            .collect();
        z.push(1e6);
        match axis_for(&z, auto) {
            Axis::Clipped(lo, hi) => assert!(lo == 0.0 && hi == 100.0, "{lo} {hi}"),
            other => panic!("{other:?}"),
        }
        // Normal-looking data of 1000 values has no outlier beyond 3 bulk widths.
        let normal: Vec<f64> = (1..1000)
            .map(|i| {
                let p = f64::from(i) / 1000.0;
                (p / (1.0 - p)).ln() // logistic quantiles: heavier tails than normal
            })
            .collect();
        assert_eq!(axis_for(&normal, auto), Axis::Linear);
        // Forced choices.
        assert_eq!(axis_for(&v, AxisChoice::Linear), Axis::Linear);
        assert_eq!(axis_for(&w, AxisChoice::Log), Axis::Log);
        assert_eq!(axis_for(&[-1.0, 0.0], AxisChoice::Log), Axis::Linear);
        assert_eq!(axis_for(&[], auto), Axis::Linear);
        // Extreme values do not overflow the decision.
        assert_eq!(axis_for(&[1e-300, 1e300], auto), Axis::Log);
        // Six values: the percentiles reach the extremes, nothing is an outlier.
        let few = [-1e308, 0.0, 0.0, 0.0, 0.0, 1e308];
        assert_eq!(axis_for(&few, auto), Axis::Linear);
        let mut many: Vec<f64> = (0..300).map(|i| f64::from(i) / 300.0).collect();
        many.extend([-1e308, 1e308]);
        assert!(matches!(axis_for(&many, auto), Axis::Clipped(lo, hi) if lo == 0.0 && hi < 1.0));
    }

    #[test]
    fn bins_of_extreme_values_stay_finite() {
        let (b, w) = bins(&[-1e308, 1e308, 0.0]);
        assert!(
            w.is_finite() && b.iter().all(|p| p.0.is_finite()),
            "{b:?} {w}"
        );
        assert_eq!(b.iter().map(|p| p.1).sum::<f64>(), 3.0);
    }

    #[test]
    fn units_of_known_metrics() {
        let lin = Axis::Linear;
        assert_eq!(axis_label("z_e.rms", lin), "z_e.rms (m)");
        assert_eq!(axis_label("z_e.iae", lin), "z_e.iae (m·s)");
        assert_eq!(
            axis_label("plant.scale.m33", lin),
            "plant.scale.m33 (factor)"
        );
        assert_eq!(axis_label("tv_F_q", lin), "tv_F_q (N·m)");
        assert_eq!(axis_label("controller.k1", lin), "controller.k1");
        assert_eq!(axis_label("z_e.rms", Axis::Log), "z_e.rms (m, log scale)");
    }
}
