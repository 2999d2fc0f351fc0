//! Drawing [`Figure`]s with plotters on a bitmap (encoded as PNG with the `png` crate) or an
//! SVG string. All text uses the embedded font (see `font`).

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::{DynElement, IntoDynElement};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::font::{self, FAMILY};
use crate::model::{Figure, Note, Panel, Scale, Series, Style, REFERENCE_LAYER};
use crate::ticks;

/// A chart with f64 axes.
type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<Axis, Axis>>;

/// An f64 axis whose grid lines and labels are at the positions of [`ticks`] (plotters'
/// own `with_key_points` keeps f64's formatting option, which its mesh does not take).
struct Axis {
    range: RangedCoordf64,
    bold: Vec<f64>,
    light: Vec<f64>,
}

impl Ranged for Axis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.range.map(value, limit)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.bold.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.range.range()
    }
}

/// Width of the y tick-label area, px (scaled).
const Y_AREA: f64 = 90.0;
/// Height of the x tick-label area, px (scaled).
const X_AREA: f64 = 48.0;
/// Margin around each chart, px (scaled).
const MARGIN: f64 = 10.0;
/// Gap between the plot area and a legend placed outside it, px (scaled).
const LEGEND_GAP: f64 = 12.0;
/// Width of the legend's symbol column, px.
const LEGEND_SYMBOL: f64 = 32.0;
/// Padding inside the legend box, px.
const LEGEND_PAD: f64 = 8.0;
/// Legend line height, in units of the legend font size.
const LEGEND_LINE: f64 = 1.3;
/// Distance of a legend box in a plot corner from the plot's edges, px.
const LEGEND_INSET: f64 = 5.0;
/// The most of the image width a legend column outside the plots may take.
const MAX_LEGEND_COLUMN: f64 = 0.3;

/// Renders `fig` into an RGB bitmap of `w`×`h` px and encodes it as PNG.
pub(crate) fn png_bytes(fig: &Figure, w: u32, h: u32) -> Result<Vec<u8>, String> {
    let mut buf = vec![255u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        draw_figure(&root, fig, true)?;
        root.present().map_err(|e| e.to_string())?;
    }
    encode_png(&buf, w, h)
}

/// Renders `fig` as an SVG document of `w`×`h` px (text as `<text>` elements).
pub(crate) fn svg_string(fig: &Figure, w: u32, h: u32) -> Result<String, String> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (w, h)).into_drawing_area();
        draw_figure(&root, fig, false)?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(out)
}

/// Encodes 8-bit RGB pixels as PNG.
fn encode_png(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::Fast);
    let mut writer = enc.write_header().map_err(|e| e.to_string())?;
    writer.write_image_data(rgb).map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())?;
    Ok(out)
}

/// Font sizes, px, for an image of the given height.
struct Fonts {
    title: f64,
    caption: f64,
    desc: f64,
    tick: f64,
    legend: f64,
    scale: f64,
}

impl Fonts {
    /// Sizes for an image `h` px high with `n` stacked panels.
    fn new(h: u32, n: usize) -> Self {
        let s = (f64::from(h) / 800.0).max(0.5);
        let dense = if n > 2 { 0.9 } else { 1.0 };
        Self {
            title: 30.0 * s,
            caption: 21.0 * s * dense,
            desc: 19.0 * s * dense,
            tick: 16.0 * s * dense,
            legend: 16.0 * s * dense,
            scale: s,
        }
    }
}

/// Text style of the embedded font at `size` px.
fn text(size: f64) -> TextStyle<'static> {
    (FAMILY, size).into_font().into()
}

/// Draws the title and the stacked panels; `raster` selects the bitmap line workaround.
fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    raster: bool,
) -> Result<(), String> {
    font::ensure().map_err(|e| e.to_string())?;
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let fonts = Fonts::new(root.dim_in_pixel().1, fig.panels.len());
    let title = title_font(&fig.title, fonts.title, root.dim_in_pixel().0);
    let mut body = root.titled(&fig.title, title).map_err(err)?;
    if !fig.footer.is_empty() {
        let h = body.dim_in_pixel().1;
        let foot_h = (1.6 * fonts.desc).round() as u32;
        let (top, foot) = body.split_vertically(h.saturating_sub(foot_h));
        let style = text(0.85 * fonts.desc).pos(Pos::new(HPos::Left, VPos::Center));
        let at = ((MARGIN * fonts.scale) as i32, (foot_h / 2) as i32);
        foot.draw(&Text::new(fig.footer.clone(), at, style))
            .map_err(err)?;
        body = top;
    }
    let panels: Vec<Panel> = fig.panels.iter().map(axis_view).collect();
    let areas = body.split_evenly((panels.len().max(1), 1));
    let last = panels.len().saturating_sub(1);
    let dims: Vec<(u32, u32)> = areas.iter().map(DrawingArea::dim_in_pixel).collect();
    // A second y axis in one panel takes the same room on the right of every panel, so
    // that stacked time axes stay aligned.
    let right = if panels.iter().any(|p| p.y2.is_some()) {
        Y_AREA * fonts.scale
    } else {
        0.0
    };
    let column = legend_column(&panels, &dims, &fonts, (root.dim_in_pixel().0, right));
    for (i, (area, panel)) in areas.iter().zip(&panels).enumerate() {
        draw_panel(area, panel, &fonts, (i == last, raster), (column, right))?;
    }
    Ok(())
}

/// The panel in axis coordinates: on a log axis every coordinate (points, fixed range,
/// notes) is replaced by its log10, and points with a coordinate ≤ 0 are dropped. The
/// scales stay set, so that the tick labels show 10^v.
fn axis_view(p: &Panel) -> Panel {
    let mut q = p.clone();
    let (lx, ly) = (p.x_scale == Scale::Log, p.y_scale == Scale::Log);
    if !lx && !ly {
        return q;
    }
    let map = |(x, y): (f64, f64)| -> Option<(f64, f64)> {
        let x = if lx { (x > 0.0).then(|| x.log10())? } else { x };
        let y = if ly { (y > 0.0).then(|| y.log10())? } else { y };
        Some((x, y))
    };
    for s in &mut q.series {
        s.points = s.points.iter().filter_map(|&pt| map(pt)).collect();
    }
    q.notes
        .retain_mut(|n| map(n.at).map(|at| n.at = at).is_some());
    if ly {
        q.y_range = p
            .y_range
            .filter(|r| r.0 > 0.0 && r.1 > 0.0)
            .map(|r| (r.0.log10(), r.1.log10()));
    }
    q
}

/// Width, px, of a legend column right of the plots, or 0 to keep legends inside.
///
/// A legend goes into the plot corner where it covers the fewest data points. When in some
/// panel every corner covers data, all the figure's legends move into one column right of
/// the plots (the same width for every panel, so that stacked time axes stay aligned),
/// unless that column would take more than [`MAX_LEGEND_COLUMN`] of the image width.
fn legend_column(
    panels: &[Panel],
    dims: &[(u32, u32)],
    f: &Fonts,
    (width, right): (u32, f64),
) -> f64 {
    let last = panels.len().saturating_sub(1);
    let crowded = panels.iter().zip(dims).enumerate().any(|(i, (p, &d))| {
        if !has_legend(p) {
            return false;
        }
        let frame = Frame::new(p, d, f, i == last, right);
        let r = ranges(p, frame.plot_px, f);
        legend_corner(p, &r, frame.plot_px, f.legend).1 > 0
    });
    if !crowded {
        return 0.0;
    }
    let widest = panels
        .iter()
        .filter(|p| has_legend(p))
        .map(|p| legend_box(p, f.legend).0)
        .fold(0.0, f64::max);
    let column = widest + LEGEND_GAP * f.scale;
    if column > MAX_LEGEND_COLUMN * f64::from(width) {
        0.0
    } else {
        column
    }
}

/// Whether a panel has legend entries.
fn has_legend(p: &Panel) -> bool {
    p.series.iter().any(|s| s.label.is_some())
}

/// A panel's layout: the x-axis description, the height of the x label area and the size of
/// the plot area, px.
struct Frame<'p> {
    x_desc: &'p str,
    x_area: f64,
    plot_px: (f64, f64),
}

impl<'p> Frame<'p> {
    /// The layout of panel `p` in an area of `(w, h)` px with `column` px reserved at the
    /// right (a second y axis, the legend). Stacked time panels share the time axis, so only
    /// the bottom one (`last`) carries its description.
    fn new(p: &'p Panel, (w, h): (u32, u32), f: &Fonts, last: bool, column: f64) -> Self {
        let x_desc = if p.tight_x && !last {
            ""
        } else {
            p.x_label.as_str()
        };
        let x_area = if x_desc.is_empty() {
            0.6 * X_AREA
        } else {
            X_AREA
        } * f.scale;
        let plot_px = (
            f64::from(w) - (Y_AREA + 2.0 * MARGIN) * f.scale - column,
            f64::from(h) - x_area - 2.0 * MARGIN * f.scale - 1.6 * f.caption,
        );
        Self {
            x_desc,
            x_area,
            plot_px,
        }
    }
}

/// The bold title font at `size` px, shrunk (down to half) so that `title` fits in 96 % of
/// the image width.
fn title_font(title: &str, size: f64, width: u32) -> FontDesc<'static> {
    let font = (FAMILY, size, FontStyle::Bold).into_font();
    let measured = font.box_size(title).map_or(0, |b| b.0);
    let room = 0.96 * f64::from(width);
    if f64::from(measured) <= room {
        return font;
    }
    font.resize((size * room / f64::from(measured)).max(0.5 * size))
}

/// Draws one panel: axes, mesh, series and legend (in the least-covered corner, or in the
/// `column` px reserved right of the plot when that is not 0), with `right` px for a second
/// y axis.
fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
    f: &Fonts,
    (last, raster): (bool, bool),
    (column, right): (f64, f64),
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let frame = Frame::new(p, area.dim_in_pixel(), f, last, column + right);
    let plot_px = frame.plot_px;
    let r = ranges(p, plot_px, f);
    let mut caption = p.caption.clone();
    if let Some(e) = r.exaggeration {
        caption.push_str(&exaggeration_note(e));
    }
    if beyond_axis_max(p) {
        caption.push_str(" — values beyond ±1e300 clipped at the edge");
    }
    let axis = |range: (f64, f64), (bold, light): &(Vec<f64>, Vec<f64>)| Axis {
        range: (range.0..range.1).into(),
        bold: bold.clone(),
        light: light.clone(),
    };
    // Without a second axis of its own, a panel keeps the room of the others' as margin
    // (plotters would repeat the y labels in a right label area).
    let own_right = if p.y2.is_some() { right } else { 0.0 };
    let chart = ChartBuilder::on(area)
        .caption(caption, text(f.caption))
        .margin((MARGIN * f.scale) as i32)
        .margin_right((MARGIN * f.scale + column + right - own_right) as i32)
        .x_label_area_size(frame.x_area as i32)
        .y_label_area_size((Y_AREA * f.scale) as i32)
        .right_y_label_area_size(own_right as i32)
        .build_cartesian_2d(axis(r.x, &r.x_ticks), axis(r.y, &r.y_ticks))
        .map_err(err)?;
    let scales = (p.x_scale, p.y_scale);
    let Some((desc, factor)) = p.y2.as_ref().filter(|_| right > 0.0) else {
        let mut chart = chart;
        draw_mesh(
            &mut chart,
            (frame.x_desc, &p.y_label),
            (r.flip, scales),
            (&r, f),
        )?;
        return draw_contents(
            area,
            &mut chart,
            p,
            (&r, &frame, f),
            (raster, column, right),
        );
    };
    // The same y range in the second unit, with nice ticks of its own.
    let y2 = (r.y.0 * factor, r.y.1 * factor);
    let y2_ticks = ticks::linear(y2.0.min(y2.1), y2.0.max(y2.1), 8);
    let mut dual = chart.set_secondary_coord(
        axis(r.x, &(Vec::new(), Vec::new())),
        axis((y2.0.min(y2.1), y2.0.max(y2.1)), &(y2_ticks.0, Vec::new())),
    );
    draw_mesh(
        &mut dual,
        (frame.x_desc, &p.y_label),
        (r.flip, scales),
        (&r, f),
    )?;
    dual.configure_secondary_axes()
        .y_desc(desc.as_str())
        .y_label_formatter(&|v| tick(*v))
        .label_style(text(f.tick))
        .axis_desc_style(text(f.desc))
        .draw()
        .map_err(|e| e.to_string())?;
    draw_contents(area, &mut dual, p, (&r, &frame, f), (raster, column, right))
}

/// Draws what is inside a panel's axes: the series, the notes, the edge rows and the
/// legend.
fn draw_contents<'a, DB: DrawingBackend + 'a>(
    area: &DrawingArea<DB, Shift>,
    chart: &mut Chart<'a, DB>,
    p: &Panel,
    (r, frame, f): (&Ranges, &Frame<'_>, &Fonts),
    (raster, column, right): (bool, f64, f64),
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let flip = r.flip;
    let (pw, ph) = chart.plotting_area().dim_in_pixel();
    let per = |span: f64, n: u32| span / f64::from(n.max(1));
    let unit = (per(r.x.1 - r.x.0, pw), per(r.y.1 - r.y.0, ph));
    let px = raster.then_some(unit);
    for i in draw_order(&p.series) {
        draw_series(chart, &p.series[i], (flip, r.x, r.y), (unit, px))?;
    }
    let (points, edges): (Vec<Note>, Vec<Note>) = p
        .notes
        .iter()
        .map(|n| Note {
            at: (n.at.0, flip * n.at.1),
            ..n.clone()
        })
        .partition(|n| n.at.1.is_finite());
    draw_notes(chart, &points, r, f)?;
    // Edge rows and the legend are drawn on the panel's area, in pixels relative to it.
    let (ax, ay) = area.get_base_pixel();
    let (cx, cy) = chart.plotting_area().get_base_pixel();
    let (ox, oy) = (cx - ax, cy - ay);
    let (pw, ph) = (f64::from(pw), f64::from(ph));
    for (n, (x, y)) in edge_rows(&edges, r, (pw, ph), f.legend) {
        let at = (ox + x.round() as i32, oy + y.round() as i32);
        draw_edge_label(area, n, at, f.legend).map_err(err)?;
    }
    if !has_legend(p) {
        return Ok(());
    }
    let (size, at) = if column > 0.0 {
        // Right of the plot (beyond a second y axis), from its top; the box may reach down
        // alongside the x tick labels, and the font shrinks (to 70 % at most) if even that
        // is not enough room.
        let room = ph + frame.x_area;
        let fit = (room / legend_box(p, f.legend).1).clamp(0.7, 1.0);
        (f.legend * fit, (pw + right + LEGEND_GAP * f.scale, 0.0))
    } else {
        let (bw, bh) = legend_box(p, f.legend);
        let (left, top) = (LEGEND_INSET, LEGEND_INSET);
        let (right, bottom) = (pw - bw - LEGEND_INSET, ph - bh - LEGEND_INSET);
        let at = match legend_corner(p, r, frame.plot_px, f.legend).0 {
            Corner::UpperRight => (right, top),
            Corner::UpperLeft => (left, top),
            Corner::LowerRight => (right, bottom),
            Corner::LowerLeft => (left, bottom),
        };
        (f.legend, at)
    };
    let at = (ox + at.0.round() as i32, oy + at.1.round() as i32);
    draw_legend(area, p, at, size).map_err(err)
}

/// Height, px, of the band reserved along an axis edge for the triangles of values beyond
/// it and their labels (label font `0.9 × legend` px).
fn edge_band(legend: f64) -> f64 {
    (2.0 * f64::from(BEYOND_HALF)).max(0.9 * legend) + 8.0
}

/// Half-width, px, of the triangles of `Style::Beyond` in an edge band.
const BEYOND_HALF: u32 = 7;
/// Gap, px, between two labels of an edge row, and between a triangle and its label.
const EDGE_GAP: f64 = 10.0;

/// Bands (bottom, top), px, a panel needs along its edges: one where some `Beyond` point
/// or note has y = −∞ (bottom, after the flip of a depth axis) or +∞ (top).
fn edge_bands(p: &Panel, legend: f64) -> (f64, f64) {
    let flip = if p.y_down { -1.0 } else { 1.0 };
    let ys = p
        .series
        .iter()
        .filter(|s| matches!(s.style, Style::Beyond(_)))
        .flat_map(|s| s.points.iter().map(|q| q.1))
        .chain(p.notes.iter().map(|n| n.at.1))
        .map(|y| flip * y);
    let (mut lo, mut hi) = (false, false);
    for y in ys {
        lo |= y == f64::NEG_INFINITY;
        hi |= y == f64::INFINITY;
    }
    let band = edge_band(legend);
    (if lo { band } else { 0.0 }, if hi { band } else { 0.0 })
}

/// Where the labels of the edge rows go: each note with y = ±∞ (in axis coordinates) with
/// the px position, relative to the plot area's top left, of its label's left end and
/// vertical centre. A label starts right of its triangle, and after the label before it
/// in its row ([`row_layout`]).
fn edge_rows<'n>(
    notes: &'n [Note],
    r: &Ranges,
    (pw, ph): (f64, f64),
    legend: f64,
) -> Vec<(&'n Note, (f64, f64))> {
    let band = edge_band(legend);
    let font = (FAMILY, 0.9 * legend).into_font();
    let mut out = Vec::new();
    for top in [true, false] {
        let mut row: Vec<&Note> = notes
            .iter()
            .filter(|n| (n.at.1 == f64::INFINITY) == top && n.at.1.is_infinite())
            .collect();
        if row.is_empty() {
            continue;
        }
        row.sort_by(|a, b| a.at.0.total_cmp(&b.at.0));
        let anchors: Vec<f64> = row
            .iter()
            .map(|n| {
                let x = (n.at.0 - r.x.0) / (r.x.1 - r.x.0) * pw;
                x.clamp(0.0, pw) + f64::from(BEYOND_HALF) + 0.5 * EDGE_GAP
            })
            .collect();
        let widths: Vec<f64> = row
            .iter()
            .map(|n| font.box_size(&n.text).map_or(0.0, |b| f64::from(b.0)))
            .collect();
        let xs = row_layout(&anchors, &widths, EDGE_GAP, pw);
        let y = if top { 0.5 * band } else { ph - 0.5 * band };
        out.extend(row.into_iter().zip(xs.into_iter().map(|x| (x, y))));
    }
    out
}

/// Left ends of labels of `widths` in one row of `width` px, label i starting at its anchor
/// (anchors ascending) or after label i − 1 and a `gap`, whichever is further right; a row
/// that would run past the right end is pushed back left, labels keeping their order and
/// gaps, down to the left end of the row.
pub(crate) fn row_layout(anchors: &[f64], widths: &[f64], gap: f64, width: f64) -> Vec<f64> {
    let mut xs: Vec<f64> = Vec::with_capacity(anchors.len());
    for (i, (&a, _)) in anchors.iter().zip(widths).enumerate() {
        let after = i
            .checked_sub(1)
            .map_or(f64::NEG_INFINITY, |j| xs[j] + widths[j] + gap);
        xs.push(a.max(after));
    }
    let mut limit = width;
    for i in (0..xs.len()).rev() {
        xs[i] = xs[i].min(limit - widths[i]).max(0.0);
        limit = xs[i] - gap;
    }
    xs
}

/// Draws one edge label with its left end and vertical centre at `at` (px in `area`), on a
/// white box.
fn draw_edge_label<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    n: &Note,
    at: (i32, i32),
    legend: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let size = 0.9 * legend;
    let w = (FAMILY, size)
        .into_font()
        .box_size(&n.text)
        .map_or(0, |b| b.0 as i32);
    let h = (0.6 * size).round() as i32;
    let corners = [(at.0 - 3, at.1 - h - 1), (at.0 + w + 3, at.1 + h + 1)];
    area.draw(&Rectangle::new(corners, WHITE.mix(0.85).filled()))?;
    let style = text(size)
        .color(&n.color)
        .pos(Pos::new(HPos::Left, VPos::Center));
    area.draw(&Text::new(n.text.clone(), at, style))
}

/// Series indices in drawing order: first every noisy line ([`NOISY`]: signals, then the
/// translucent noisy references over them), then the rest; each part by layer (see
/// [`Series::layer`]); within a layer, noisy lines with the widest band (standard deviation)
/// first, so that a narrower band stays visible on a wider one, other lines rougher first (so that smooth
/// curves stay on top); otherwise in their order. A noisy reference (Case 2's true d, at
/// sample-rate noise) is a band: drawn above the smooth signals it would hide a smooth
/// estimate (Fig. 22's narrow observer) that a 2 px line on top of the band cannot hide.
fn draw_order(series: &[Series]) -> Vec<usize> {
    let rough: Vec<f64> = series.iter().map(roughness).collect();
    let noisy: Vec<bool> = series
        .iter()
        .map(|s| {
            matches!(s.style, Style::Line | Style::Dashed | Style::Dotted)
                && travel_ratio(s) > NOISY
        })
        .collect();
    let band: Vec<f64> = series.iter().map(spread).collect();
    let mut order: Vec<usize> = (0..series.len()).collect();
    order.sort_by(|&a, &b| {
        let within = if noisy[a] && noisy[b] {
            band[b].total_cmp(&band[a])
        } else {
            rough[b].total_cmp(&rough[a])
        };
        noisy[b]
            .cmp(&noisy[a])
            .then(series[a].layer.cmp(&series[b].layer))
            .then(within)
    });
    order
}

/// The standard deviation of a series' finite y values (0 for none): the width of a noise
/// band, which a single spike (the estimation error at a switch) does not set.
fn spread(s: &Series) -> f64 {
    let ys: Vec<f64> = s
        .points
        .iter()
        .map(|p| p.1)
        .filter(|y| y.is_finite())
        .collect();
    if ys.len() < 2 {
        return 0.0;
    }
    let n = ys.len() as f64;
    let mean = ys.iter().sum::<f64>() / n;
    (ys.iter().map(|y| (y - mean).powi(2)).sum::<f64>() / n).sqrt()
}

/// How many times a line's y goes through its range: Σ|Δy| / (max y − min y); 0 for other
/// styles and for flat or short lines. Noise bands score high, smooth curves low.
fn roughness(s: &Series) -> f64 {
    if s.style != Style::Line {
        return 0.0;
    }
    travel_ratio(s)
}

/// Σ|Δy| / (max y − min y) of a series' points whatever its style; 0 for flat or short ones.
fn travel_ratio(s: &Series) -> f64 {
    if s.points.len() < 3 {
        return 0.0;
    }
    let (lo, hi) = s
        .points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
            (a.0.min(p.1), a.1.max(p.1))
        });
    let travel: f64 = s.points.windows(2).map(|w| (w[1].1 - w[0].1).abs()).sum();
    if hi > lo {
        travel / (hi - lo)
    } else {
        0.0
    }
}

/// Draws a panel's legend box with its top-left corner at `at` (px in `area`), the labels in
/// the embedded font at `size` px.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
    at: (i32, i32),
    size: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (bw, bh) = legend_box(p, size);
    let corners = [at, (at.0 + bw.round() as i32, at.1 + bh.round() as i32)];
    area.draw(&Rectangle::new(corners, WHITE.mix(0.85).filled()))?;
    area.draw(&Rectangle::new(corners, BLACK.mix(0.4).stroke_width(1)))?;
    let style = text(size).pos(Pos::new(HPos::Left, VPos::Center));
    let labelled = p
        .series
        .iter()
        .filter_map(|s| Some((s, s.label.as_deref()?)));
    for (i, (s, label)) in labelled.enumerate() {
        let y = at.1 + (LEGEND_PAD + (i as f64 + 0.5) * LEGEND_LINE * size).round() as i32;
        area.draw(&symbol(s, (at.0 + LEGEND_PAD as i32, y)))?;
        let x = at.0 + (LEGEND_PAD + LEGEND_SYMBOL) as i32;
        area.draw(&Text::new(label.to_owned(), (x, y), style.clone()))?;
    }
    Ok(())
}

/// The small symbol in front of a legend entry, 24 px wide, left end at `(x, y)`.
fn symbol<'a, DB: DrawingBackend + 'a>(
    s: &Series,
    (x, y): (i32, i32),
) -> DynElement<'a, DB, (i32, i32)> {
    let color = s.color;
    let line = ShapeStyle {
        color: color.to_rgba(),
        filled: false,
        stroke_width: s.width.max(2),
    };
    match s.style {
        Style::Line => PathElement::new(vec![(x, y), (x + 24, y)], line).into_dyn(),
        Style::Dashed => (EmptyElement::at((x, y))
            + PathElement::new(vec![(0, 0), (9, 0)], line)
            + PathElement::new(vec![(15, 0), (24, 0)], line))
        .into_dyn(),
        Style::Dotted => (EmptyElement::at((x, y))
            + PathElement::new(vec![(0, 0), (3, 0)], line)
            + PathElement::new(vec![(8, 0), (11, 0)], line)
            + PathElement::new(vec![(16, 0), (19, 0)], line)
            + PathElement::new(vec![(24, 0), (24, 0)], line))
        .into_dyn(),
        Style::Markers(_) => Circle::new((x + 12, y), 6, color.filled()).into_dyn(),
        Style::Beyond(_) => {
            (EmptyElement::at((x + 12, y)) + triangle(6, true, color, 0)).into_dyn()
        }
        Style::Bars(_) => {
            Rectangle::new([(x + 4, y - 6), (x + 20, y + 6)], color.mix(0.75).filled()).into_dyn()
        }
    }
}

/// A filled triangle of half-width `r` px centred `dy` px below the origin, pointing up or
/// down.
fn triangle(r: i32, up: bool, color: RGBColor, dy: i32) -> Polygon<(i32, i32)> {
    let tip = if up { -r } else { r };
    Polygon::new(
        vec![(0, tip + dy), (-r, -tip + dy), (r, -tip + dy)],
        color.filled(),
    )
}

/// Draws a panel's text notes (already in axis coordinates): inside the plot, below a
/// point in the upper half and above one in the lower half, shifted left at the right edge.
fn draw_notes<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    notes: &[Note],
    r: &Ranges,
    f: &Fonts,
) -> Result<(), String> {
    let mid = 0.5 * (r.y.0 + r.y.1);
    let right = r.x.0 + 0.85 * (r.x.1 - r.x.0);
    for n in notes {
        let (x, y) = (n.at.0.clamp(r.x.0, r.x.1), n.at.1.clamp(r.y.0, r.y.1));
        let v = if y > mid { VPos::Top } else { VPos::Bottom };
        let h = if x > right { HPos::Right } else { HPos::Left };
        let step = (1.15 * f.legend * 0.9).round() as i32;
        let off = 12 + step * n.row as i32;
        let dy = if y > mid { off } else { -off };
        let dx = if x > right { -4 } else { 8 };
        let style = text(f.legend * 0.9).color(&n.color).pos(Pos::new(h, v));
        let label = EmptyElement::at((x, y)) + Text::new(n.text.clone(), (dx, dy), style);
        chart
            .draw_series(std::iter::once(label))
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// Grid, ticks and axis descriptions; y tick labels are negated back for depth axes. The
/// tick positions are the axes' own ([`Ranges`]); a log axis (coordinates already log10) is
/// labelled 10^v, every decade of it as `1e-5` when some decade needs that notation (so
/// that one axis does not mix `0.001` and `1.0e-5`).
fn draw_mesh<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    (x_desc, y_desc): (&str, &str),
    (flip, (xs, ys)): (f64, (Scale, Scale)),
    (r, f): (&Ranges, &Fonts),
) -> Result<(), String> {
    // Whether a decade of the axis is one that `tick` writes in scientific notation.
    let scientific = |(lo, hi): (f64, f64)| lo.ceil() < -3.0 || hi.floor() >= 5.0;
    let (sx, sy) = (scientific(r.x), scientific(r.y));
    let label = |scale: Scale, v: f64, sci: bool| match scale {
        Scale::Linear => tick(v),
        Scale::Log if sci && v == 0.0 => "1".to_owned(),
        Scale::Log if sci && v == v.round() => format!("1e{}", v.round() as i64),
        Scale::Log => tick(10f64.powf(v)),
    };
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_label_formatter(&|v| label(xs, *v, sx))
        .y_label_formatter(&|v| label(ys, flip * *v, sy))
        .label_style(text(f.tick))
        .axis_desc_style(text(f.desc))
        .light_line_style(RGBColor(238, 238, 238))
        .bold_line_style(RGBColor(215, 215, 215))
        .draw()
        .map_err(|e| e.to_string())
}

/// Width and height, px, of a panel's legend box with labels at `size` px: the widest label
/// as measured in the embedded font, the symbol column and padding.
fn legend_box(p: &Panel, size: f64) -> (f64, f64) {
    let font = (FAMILY, size).into_font();
    let labels: Vec<&str> = p.series.iter().filter_map(|s| s.label.as_deref()).collect();
    let text_w = labels
        .iter()
        .map(|l| {
            font.box_size(l).map_or_else(
                |_| 0.6 * size * l.chars().count() as f64,
                |b| f64::from(b.0),
            )
        })
        .fold(0.0, f64::max);
    let text_h = labels.len() as f64 * LEGEND_LINE * size;
    (
        text_w + LEGEND_SYMBOL + 2.0 * LEGEND_PAD,
        text_h + 2.0 * LEGEND_PAD,
    )
}

/// A corner of the plot area.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Corner {
    UpperRight,
    UpperLeft,
    LowerRight,
    LowerLeft,
}

/// The plot corner where the legend box (labels at `size` px) covers the fewest data points
/// (ties: upper right, upper left, lower right, lower left), and that number of points.
fn legend_corner(p: &Panel, r: &Ranges, plot_px: (f64, f64), size: f64) -> (Corner, usize) {
    let (bw, bh) = legend_box(p, size);
    let bw = ((bw + LEGEND_INSET) / plot_px.0.max(1.0)).min(1.0);
    let bh = ((bh + LEGEND_INSET) / plot_px.1.max(1.0)).min(1.0);
    let flip = if p.y_down { -1.0 } else { 1.0 };
    let norm = |(x, y): (f64, f64)| {
        (
            (x - r.x.0) / (r.x.1 - r.x.0),
            (flip * y - r.y.0) / (r.y.1 - r.y.0),
        )
    };
    let mut pts: Vec<(f64, f64)> = p
        .series
        .iter()
        .flat_map(|s| densify(&s.points))
        .map(norm)
        .collect();
    // What the edge rows hold covers the plot too: triangles and labels in the bands.
    let (pw, ph) = (plot_px.0.max(1.0), plot_px.1.max(1.0));
    let band = edge_band(size) / ph;
    let edge_y = |y: f64| {
        if y > 0.0 {
            1.0 - 0.5 * band
        } else {
            0.5 * band
        }
    };
    for s in p
        .series
        .iter()
        .filter(|s| matches!(s.style, Style::Beyond(_)))
    {
        for &(x, y) in &s.points {
            if (flip * y).is_infinite() {
                pts.push((norm((x, 0.0)).0, edge_y(flip * y)));
            }
        }
    }
    let edge_notes: Vec<Note> = p
        .notes
        .iter()
        .filter(|n| n.at.1.is_infinite())
        .map(|n| Note {
            at: (n.at.0, flip * n.at.1),
            ..n.clone()
        })
        .collect();
    let font = (FAMILY, 0.9 * size).into_font();
    for (n, (x, _)) in edge_rows(&edge_notes, r, (pw, ph), size) {
        let w = font.box_size(&n.text).map_or(0.0, |b| f64::from(b.0));
        let y = edge_y(n.at.1);
        pts.extend((0..=20).map(|k| ((x + w * f64::from(k) / 20.0) / pw, y)));
    }
    let corners = [
        (Corner::UpperRight, 1.0 - bw, 1.0 - bh),
        (Corner::UpperLeft, 0.0, 1.0 - bh),
        (Corner::LowerRight, 1.0 - bw, 0.0),
        (Corner::LowerLeft, 0.0, 0.0),
    ];
    let covered = |x0: f64, y0: f64| {
        pts.iter()
            .filter(|(x, y)| (x0..=x0 + bw).contains(x) && (y0..=y0 + bh).contains(y))
            .count()
    };
    let mut best = (Corner::UpperRight, usize::MAX);
    for (pos, x0, y0) in corners {
        let n = covered(x0, y0);
        if n < best.1 {
            best = (pos, n);
        }
    }
    best
}

/// The points of a short series with 20 interpolated points per segment (so that a 2-point
/// reference line counts along its length); long series as they are.
fn densify(pts: &[(f64, f64)]) -> Vec<(f64, f64)> {
    if pts.len() >= 200 {
        return pts.to_vec();
    }
    let mut out: Vec<(f64, f64)> = pts.first().copied().into_iter().collect();
    for w in pts.windows(2) {
        let ((x0, y0), (x1, y1)) = (w[0], w[1]);
        out.extend((1..=20).map(|i| {
            let a = f64::from(i) / 20.0;
            (x0 + a * (x1 - x0), y0 + a * (y1 - y0))
        }));
    }
    out
}

/// Caption suffix stating the vertical exaggeration of a map.
fn exaggeration_note(e: f64) -> String {
    if e > 1.05 {
        format!(" (vertical exaggeration ×{e:.1})")
    } else {
        " (equal scales)".to_owned()
    }
}

/// Draws one series, clipped to the axis box `bx` × `by` (axis coordinates, y flipped):
/// lines are cut where they leave the box, markers and bars outside it are dropped or cut.
/// plotters gets only coordinates inside the box, so a point at ±1e308 never reaches its
/// rasteriser (which walks a far-off line pixel by pixel).
///
/// `unit` is the data units per pixel in x and y. On bitmaps (`px` = `unit`), a line wider
/// than 1 px is drawn as width × width one-pixel polylines shifted by whole pixels: plotters
/// fills wide bitmap paths as one polygon, which leaves long miter spikes on noisy,
/// zig-zagging signals.
fn draw_series<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    s: &Series,
    (flip, bx, by): (f64, (f64, f64), (f64, f64)),
    (unit, px): ((f64, f64), Option<(f64, f64)>),
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let at_edge = |y: f64| match y {
        f64::INFINITY => by.1,
        f64::NEG_INFINITY => by.0,
        y => y,
    };
    let edges = matches!(s.style, Style::Beyond(_));
    let pts: Vec<(f64, f64)> = s
        .points
        .iter()
        .map(|&(x, y)| (x, flip * y))
        .map(|(x, y)| (x, if edges { at_edge(y) } else { y }))
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect();
    let inside = |&(x, y): &(f64, f64)| (bx.0..=bx.1).contains(&x) && (by.0..=by.1).contains(&y);
    // A noisy reference drawn on top (a true uncertainty under sample-rate noise) would
    // hide the signal under it: it is drawn translucent, so that both stay visible.
    let color = if s.layer == REFERENCE_LAYER && travel_ratio(s) > NOISY {
        s.color.mix(REFERENCE_NOISY_ALPHA)
    } else {
        s.color.to_rgba()
    };
    let line = ShapeStyle {
        color,
        filled: false,
        stroke_width: s.width,
    };
    match s.style {
        Style::Line | Style::Dashed | Style::Dotted => {
            for piece in clip_polyline(&pts, bx, by) {
                draw_line(chart, &piece, s, line, px).map_err(err)?;
            }
        }
        Style::Markers(r) => {
            let shown = pts.into_iter().filter(inside);
            chart
                .draw_series(shown.map(|p| Circle::new(p, r, s.color.filled())))
                .map_err(err)?;
        }
        Style::Beyond(r) => {
            // Drawn just inside the edge, pointing out of the plot, and whole: a triangle
            // at the left or right end is moved in by up to its half-width.
            let mid = 0.5 * (by.0 + by.1);
            // Half-width plus a pixel of rounding.
            let half = f64::from(r + 1) * unit.0;
            let shown = pts.into_iter().filter(inside);
            let marks = shown.map(|(x, y)| {
                let up = y > mid;
                let r = r as i32;
                let x = if bx.1 - bx.0 > 2.0 * half {
                    x.clamp(bx.0 + half, bx.1 - half)
                } else {
                    x
                };
                EmptyElement::at((x, y)) + triangle(r, up, s.color, if up { r } else { -r })
            });
            chart.draw_series(marks).map_err(err)?;
        }
        Style::Bars(bw) => {
            let bars = pts.into_iter().filter_map(|(x, y)| {
                let (x0, x1) = ((x - 0.46 * bw).max(bx.0), (x + 0.46 * bw).min(bx.1));
                let (y0, y1) = (0.0f64.clamp(by.0, by.1), y.clamp(by.0, by.1));
                (x0 < x1).then(|| Rectangle::new([(x0, y0), (x1, y1)], s.color.mix(0.75).filled()))
            });
            chart.draw_series(bars).map_err(err)?;
        }
    }
    Ok(())
}

/// Draws one clipped piece of a line series in its style.
fn draw_line<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    pts: &[(f64, f64)],
    s: &Series,
    line: ShapeStyle,
    px: Option<(f64, f64)>,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let pts = pts.to_vec();
    match (s.style, px) {
        (Style::Line, Some(unit)) if s.width > 1 => {
            let thin = ShapeStyle {
                stroke_width: 1,
                ..line
            };
            for (i, j) in (0..s.width * s.width)
                .skip(1)
                .map(|k| (k % s.width, k / s.width))
            {
                let (dx, dy) = (f64::from(i) * unit.0, f64::from(j) * unit.1);
                let shifted = pts.iter().map(|&(x, y)| (x + dx, y - dy));
                chart.draw_series(LineSeries::new(shifted, thin))?;
            }
            chart.draw_series(LineSeries::new(pts, thin))?;
        }
        (Style::Dashed, _) => {
            chart.draw_series(DashedLineSeries::new(pts, 12, 7, line))?;
        }
        (Style::Dotted, _) => {
            chart.draw_series(DashedLineSeries::new(pts, 3, 5, line))?;
        }
        _ => {
            chart.draw_series(LineSeries::new(pts, line))?;
        }
    }
    Ok(())
}

/// Roughness ([`travel_ratio`]) above which a line counts as noise: it crosses its own range
/// more than 40 times.
const NOISY: f64 = 40.0;
/// Opacity of a noisy reference line drawn on top of its signal.
const REFERENCE_NOISY_ALPHA: f64 = 0.45;

/// Largest magnitude of an axis end: data beyond ±1e300 is clipped at the edge (plotters'
/// tick search loops forever on an infinite span, and ±1e308 ends give one).
pub(crate) const AXIS_MAX: f64 = 1e300;
/// Smallest axis span, absolute; a span below it (all values equal, or subnormal) is
/// widened to it around its centre.
const MIN_SPAN: f64 = 1e-290;
/// Smallest axis span relative to the larger |end|: below it, f64 cannot tell the ticks
/// apart.
const MIN_REL_SPAN: f64 = 1e-12;

/// An axis range plotters can handle: finite ends within ±[`AXIS_MAX`] and a span of at
/// least max([`MIN_SPAN`], [`MIN_REL_SPAN`] × max |end|). Anything else (NaN, infinite,
/// reversed) becomes 0–1.
pub(crate) fn bound_range(r: (f64, f64)) -> (f64, f64) {
    if r.0.is_nan() || r.1.is_nan() || r.0 > r.1 {
        return (0.0, 1.0);
    }
    let (lo, hi) = (
        r.0.clamp(-AXIS_MAX, AXIS_MAX),
        r.1.clamp(-AXIS_MAX, AXIS_MAX),
    );
    let min_span = MIN_SPAN.max(MIN_REL_SPAN * lo.abs().max(hi.abs()));
    if hi - lo >= min_span {
        return (lo, hi);
    }
    let c = 0.5 * lo + 0.5 * hi;
    let c = c.clamp(-AXIS_MAX + min_span, AXIS_MAX - min_span);
    (c - 0.5 * min_span, c + 0.5 * min_span)
}

/// Cuts a polyline to the box `bx` × `by`: the pieces inside it, each with at least two
/// points (a lone point inside the box is kept as a piece of one point). Coordinates are
/// first limited to ±1e306 so that differences stay finite.
pub(crate) fn clip_polyline(
    pts: &[(f64, f64)],
    bx: (f64, f64),
    by: (f64, f64),
) -> Vec<Vec<(f64, f64)>> {
    const LIM: f64 = 1e306;
    let pts: Vec<(f64, f64)> = pts
        .iter()
        .map(|&(x, y)| (x.clamp(-LIM, LIM), y.clamp(-LIM, LIM)))
        .collect();
    let inside = |(x, y): (f64, f64)| (bx.0..=bx.1).contains(&x) && (by.0..=by.1).contains(&y);
    if pts.len() == 1 {
        return if inside(pts[0]) {
            vec![pts]
        } else {
            Vec::new()
        };
    }
    let mut out = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    for w in pts.windows(2) {
        match clip_segment(w[0], w[1], bx, by) {
            Some((a, b)) => {
                if cur.last() != Some(&a) {
                    if cur.len() > 1 {
                        out.push(std::mem::take(&mut cur));
                    }
                    cur.clear();
                    cur.push(a);
                }
                cur.push(b);
            }
            None => {
                if cur.len() > 1 {
                    out.push(std::mem::take(&mut cur));
                }
                cur.clear();
            }
        }
    }
    if cur.len() > 1 {
        out.push(cur);
    }
    out
}

/// The part of segment a–b inside the box (Liang–Barsky), if any.
fn clip_segment(
    a: (f64, f64),
    b: (f64, f64),
    bx: (f64, f64),
    by: (f64, f64),
) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - bx.0),
        (dx, bx.1 - a.0),
        (-dy, a.1 - by.0),
        (dy, by.1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let at = |t: f64| {
        if t == 0.0 {
            a
        } else if t == 1.0 {
            b
        } else {
            (a.0 + t * dx, a.1 + t * dy)
        }
    };
    Some((at(t0), at(t1)))
}

/// Axis ranges of a panel (y already flipped for depth axes), their ticks and, for maps,
/// the vertical exaggeration finally used.
struct Ranges {
    x: (f64, f64),
    y: (f64, f64),
    exaggeration: Option<f64>,
    /// Bold and light tick positions of x and y (axis coordinates).
    x_ticks: (Vec<f64>, Vec<f64>),
    y_ticks: (Vec<f64>, Vec<f64>),
    /// −1 for a depth axis (y increasing downward), else 1.
    flip: f64,
}

/// Most tick labels on an x axis and on a y axis.
const X_TICKS: usize = 10;
const Y_TICKS: usize = 8;

/// Data extents padded (5 % in y, 3 % in x, none on a time axis, which ends on ticks);
/// maps are then fitted to the plot's aspect ratio by [`fit_aspect`] and their depth axis
/// widened where needed to have a tick beyond each end of the data ([`ticks::bracket`]);
/// bands for the edge rows ([`edge_bands`]) are added last.
fn ranges(p: &Panel, plot_px: (f64, f64), f: &Fonts) -> Ranges {
    let flip = if p.y_down { -1.0 } else { 1.0 };
    let (x_data, y_data) = extents(p, flip);
    let (x_data, y_data) = (clamp_extent(x_data), clamp_extent(y_data));
    let linear_x = p.x_scale == Scale::Linear;
    // The steps of axes that end on ticks (time axes, maps), for their ticks.
    let (mut x_step, mut y_step) = (None, None);
    let mut x = if p.tight_x && linear_x {
        let (r, step) = on_ticks(bound_range(pad(x_data, 0.0)), X_TICKS);
        x_step = step;
        r
    } else {
        pad(x_data, 0.03)
    };
    let mut y = match p.y_range {
        Some((a, b)) => ((flip * a).min(flip * b), (flip * a).max(flip * b)),
        None => pad(y_data, 0.05),
    };
    let mut exaggeration = None;
    if let Some(e_max) = p.max_exaggeration {
        let (_, nx, ny) = fit_aspect(bound_range(x), (bound_range(y), y_data), plot_px, e_max);
        // The depth axis has a labelled tick beyond each end of the data.
        x = nx;
        (y, y_step) = match ticks::bracket(bound_range(ny), y_data, Y_TICKS) {
            Some((r, s)) => (r, Some(s)),
            None => (ny, None),
        };
        let (pw, ph) = (plot_px.0.max(1.0), plot_px.1.max(1.0));
        let e = ((x.1 - x.0) / pw) / ((y.1 - y.0) / ph);
        exaggeration = Some(e).filter(|e| e.is_finite());
    }
    let (x, y) = (bound_range(x), bound_range(y));
    let axis_ticks =
        |scale: Scale, (lo, hi): (f64, f64), max: usize, step: Option<f64>| match (scale, step) {
            (Scale::Linear, Some(s)) => (
                ticks::multiples(lo, hi, s),
                ticks::multiples(lo, hi, s / 5.0),
            ),
            (Scale::Linear, None) => ticks::linear(lo, hi, max),
            (Scale::Log, _) => ticks::log(lo, hi, max),
        };
    let x_ticks = axis_ticks(p.x_scale, x, X_TICKS, x_step);
    let y_ticks = axis_ticks(p.y_scale, y, Y_TICKS, y_step);
    // The edge bands hold no ticks: they are added outside the ticked range.
    let (below, above) = edge_bands(p, f.legend);
    let ph = plot_px.1.max(1.0);
    let y = if below + above > 0.0 && ph > 2.0 * (below + above) {
        let per_px = (y.1 - y.0) / (ph - below - above);
        bound_range((y.0 - below * per_px, y.1 + above * per_px))
    } else {
        y
    };
    Ranges {
        x,
        y,
        exaggeration,
        x_ticks,
        y_ticks,
        flip,
    }
}

/// `r` widened to end on nice ticks ([`ticks::end_on_ticks`]), with a margin of 10⁻⁹ of
/// its span so that rounding does not drop the end ticks, and the step of those ticks.
fn on_ticks(r: (f64, f64), max: usize) -> ((f64, f64), Option<f64>) {
    match ticks::end_on_ticks(r.0, r.1, max) {
        Some(((a, b), step)) => {
            let m = 1e-9 * (b - a);
            ((a - m, b + m), Some(step))
        }
        None => (r, None),
    }
}

/// A data extent limited to ±[`AXIS_MAX`] (empty extents stay empty).
fn clamp_extent(r: (f64, f64)) -> (f64, f64) {
    if r.0 > r.1 {
        return r;
    }
    (
        r.0.clamp(-AXIS_MAX, AXIS_MAX),
        r.1.clamp(-AXIS_MAX, AXIS_MAX),
    )
}

/// Whether a panel has data beyond ±[`AXIS_MAX`], which its axes cannot show.
pub(crate) fn beyond_axis_max(p: &Panel) -> bool {
    p.series.iter().flat_map(|s| &s.points).any(|&(x, y)| {
        (x.is_finite() && x.abs() > AXIS_MAX) || (y.is_finite() && y.abs() > AXIS_MAX)
    })
}

/// Min/max of all finite series coordinates (bars include y = 0 and their widths).
fn extents(p: &Panel, flip: f64) -> ((f64, f64), (f64, f64)) {
    let mut x = (f64::INFINITY, f64::NEG_INFINITY);
    let mut y = x;
    let grow = |r: &mut (f64, f64), v: f64| {
        if v.is_finite() {
            *r = (r.0.min(v), r.1.max(v));
        }
    };
    for s in &p.series {
        let half = if let Style::Bars(w) = s.style {
            w / 2.0
        } else {
            0.0
        };
        for &(px, py) in &s.points {
            grow(&mut x, px - half);
            grow(&mut x, px + half);
            grow(&mut y, flip * py);
            if half > 0.0 {
                grow(&mut y, 0.0);
            }
        }
    }
    (x, y)
}

/// Widens a range by `frac` of its span each side; empty or zero-width ranges become usable.
fn pad(r: (f64, f64), frac: f64) -> (f64, f64) {
    if r.0 > r.1 {
        return (0.0, 1.0);
    }
    let span = r.1 - r.0;
    if !span.is_finite() {
        return (r.0, r.1);
    }
    if span <= f64::EPSILON * r.0.abs().max(r.1.abs()).max(1e-300) {
        let half = if r.0 == 0.0 { 1.0 } else { 0.1 * r.0.abs() };
        return (r.0 - half, r.1 + half);
    }
    (r.0 - frac * span, r.1 + frac * span)
}

/// Fits a map's padded ranges `x` and `y` (`y_data`: the unpadded y extent) to the plot so
/// that the vertical exaggeration e = (m per px in x) / (m per px in y) is equal-ish, and
/// returns e with the new ranges:
///
/// * e < 1 (a tall, narrow map): x is widened to equal scales (e = 1);
/// * e > e_max (a long, flat map): y is widened toward e = e_max, but never beyond the data
///   padded by 10 % of its span (at least 0.5 m) on each side, so that a flat track is not
///   lost in empty depth range; e is then the exaggeration actually used (above e_max);
/// * otherwise the ranges stay as they are.
fn fit_aspect(
    x: (f64, f64),
    (y, y_data): ((f64, f64), (f64, f64)),
    plot_px: (f64, f64),
    e_max: f64,
) -> (f64, (f64, f64), (f64, f64)) {
    let (pw, ph) = (plot_px.0.max(1.0), plot_px.1.max(1.0));
    let (sx, sy) = ((x.1 - x.0) / pw, (y.1 - y.0) / ph);
    let widen = |r: (f64, f64), span: f64| {
        let c = 0.5 * (r.0 + r.1);
        (c - 0.5 * span, c + 0.5 * span)
    };
    let e = sx / sy;
    if e > e_max {
        let capped = sx / e_max * ph;
        let data_span = (y_data.1 - y_data.0).max(0.0);
        let padded = data_span + 2.0 * (0.1 * data_span).max(0.5);
        let span = capped.min(padded).max(y.1 - y.0);
        (sx / (span / ph), x, widen(y, span))
    } else if e < 1.0 {
        (1.0, widen(x, sy * pw), y)
    } else {
        (e, x, y)
    }
}

/// Tick label: up to 4 decimals without trailing zeros, scientific outside [1e-3, 1e5).
pub(crate) fn tick(v: f64) -> String {
    let a = v.abs();
    if a < 1e-12 {
        return "0".to_owned();
    }
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.1e}");
    }
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Decodes an RGB PNG into (width, height, pixels).
    fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
        let mut reader = png::Decoder::new(std::io::Cursor::new(bytes))
            .read_info()
            .unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        buf.truncate(info.buffer_size());
        (info.width, info.height, buf)
    }

    #[test]
    fn title_text_produces_glyph_pixels() {
        let fig = Figure {
            stem: "font".to_owned(),
            title: "Font check: depth z (m), α = atan2(w, u)".to_owned(),
            caption: String::new(),
            footer: String::new(),
            panels: Vec::new(),
        };
        let (w, h, px) = decode(&png_bytes(&fig, 800, 200).unwrap());
        assert_eq!((w, h), (800, 200));
        let dark_in_rows = |rows: std::ops::Range<usize>| {
            rows.flat_map(|y| (0..w as usize).map(move |x| (y * w as usize + x) * 3))
                .filter(|&i| px[i..i + 3].iter().all(|&c| c < 128))
                .count()
        };
        assert!(dark_in_rows(0..60) > 300, "title glyphs missing");
        assert_eq!(dark_in_rows(80..200), 0, "nothing but the title is drawn");
    }

    #[test]
    fn tick_labels() {
        assert_eq!(tick(0.30000000000000004), "0.3");
        assert_eq!(tick(-0.0), "0");
        assert_eq!(tick(150.0), "150");
        assert_eq!(tick(2e5), "2.0e5");
    }

    /// `(lo, hi)` and its 5 % padding, as `ranges` passes them.
    fn padded(lo: f64, hi: f64) -> ((f64, f64), (f64, f64)) {
        (pad((lo, hi), 0.05), (lo, hi))
    }

    #[test]
    fn aspect_is_capped_without_padding_depth_far_beyond_the_data() {
        let near = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).abs() + (a.1 - b.1).abs() < 1e-9;
        // Long flat track: capping at ×10 would need an 18 m depth range for 8 m of data;
        // the range is the data ± 10 % of its span instead (×18.75).
        let (e, x, y) = fit_aspect((0.0, 300.0), padded(-54.0, -46.0), (1000.0, 600.0), 10.0);
        assert!((e - 18.75).abs() < 1e-9, "{e}");
        assert_eq!(x, (0.0, 300.0));
        assert!(near(y, (-54.8, -45.2)), "{y:?}");
        // A 1 m span gets at least 0.5 m each side, but no more than the cap needs.
        let (e, _, y) = fit_aspect((0.0, 60.0), padded(-50.5, -49.5), (1000.0, 600.0), 10.0);
        assert!(near(y, (-51.0, -49.0)), "{y:?}");
        assert!((e - 0.06 / (2.0 / 600.0)).abs() < 1e-9, "{e}");
        let (e, _, y) = fit_aspect((0.0, 20.0), padded(-50.5, -49.5), (1000.0, 600.0), 10.0);
        assert!(
            (e - 10.0).abs() < 1e-9 && near(y, (-50.6, -49.4)),
            "{e} {y:?}"
        );
        // Tall narrow map: x widened to equal scales.
        let (e, x, _) = fit_aspect(
            (0.0, 10.0),
            ((0.0, 100.0), (0.0, 100.0)),
            (1000.0, 500.0),
            10.0,
        );
        assert_eq!(e, 1.0);
        assert!((x.1 - x.0 - 200.0).abs() < 1e-9);
    }

    use crate::data::{parse_scenario, parse_trajectory, Run};
    use crate::figures::{run_figures, Ctx};
    use crate::model::{Series, GREY};
    use std::fmt::Write as _;
    use std::path::Path;

    /// A run of 10 s at 100 Hz: x = 30 t, z = z_F = 10 + sin(2πt/10), z_e = 10 − t.
    fn run() -> Run {
        let mut csv = String::from("t,x,z,x_F,z_F,x_e,z_e,v_e,v_los,u,w,q\n");
        for i in 0..=1000 {
            let t = f64::from(i) * 0.01;
            let z = 10.0 + (std::f64::consts::TAU * t / 10.0).sin();
            let _ = writeln!(
                csv,
                "{t},{},{z},{},{z},0.1,{},0,0,2,0,0",
                30.0 * t,
                30.0 * t,
                10.0 - t
            );
        }
        Run {
            controller: "c".to_owned(),
            traj: parse_trajectory(Path::new("t.csv"), &csv).unwrap(),
            summary: None,
            scenario: parse_scenario(Path::new("s.toml"), "name = \"s\"".to_owned()).unwrap(),
        }
    }

    /// The figures of [`run`] with an optional window.
    fn figures(window: Option<(f64, f64)>) -> Vec<Figure> {
        let ctx = Ctx {
            scenario: "s",
            who: "c",
            max_points: 2000,
            window,
            full: None,
        };
        run_figures(&ctx, &[run()], &mut Vec::new())
    }

    #[test]
    fn windowed_ranges_fit_the_visible_data() {
        let figs = figures(Some((6.0, 8.0)));
        let errors = figs.iter().find(|f| f.stem == "errors").unwrap();
        assert!(errors.title.ends_with("(t = 6–8 s)"), "{}", errors.title);
        let z_e = &errors.panels[1];
        let pts = &z_e.series[0].points;
        assert_eq!(pts.len(), 201);
        assert!(pts.iter().all(|p| (6.0..=8.0).contains(&p.0)));
        let r = ranges(z_e, (1000.0, 500.0), &Fonts::new(800, 3));
        // z_e = 10 − t is 2…4 in the window (0…10 over the run): y fits it with 5 % padding.
        assert!(
            r.y.0 >= 1.89 && r.y.0 < 2.0 && r.y.1 > 4.0 && r.y.1 <= 4.11,
            "{:?}",
            r.y
        );
        assert!(r.x.0 > 5.99 && r.x.1 < 8.01, "{:?}", r.x);
        // The path shows the track and the reference within the window only.
        let path = figs.iter().find(|f| f.stem == "path").unwrap();
        let p = &path.panels[0];
        for s in p
            .series
            .iter()
            .filter(|s| matches!(s.style, Style::Line | Style::Dashed))
        {
            assert!(s.points.iter().all(|q| (180.0..=240.0).contains(&q.0)));
        }
        let start = p
            .series
            .iter()
            .find(|s| matches!(s.style, Style::Markers(_)))
            .unwrap();
        assert!((start.points[0].0 - 180.0).abs() < 1e-9);
        assert_eq!(start.label.as_deref(), Some("window start"));
    }

    #[test]
    fn path_depth_range_is_the_data_plus_half_a_metre() {
        let figs = figures(None);
        let path = figs.iter().find(|f| f.stem == "path").unwrap();
        let p = &path.panels[0];
        assert!(p.y_down);
        let z = p.series.iter().flat_map(|s| s.points.iter().map(|q| q.1));
        let (lo, hi) = z.fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| {
            (a.0.min(v), a.1.max(v))
        });
        assert!(lo < 9.01 && hi > 10.99);
        // 300 m by 2 m: the ×10 cap would show ~19 m of depth; 10 % of 2 m < 0.5 m.
        let r = ranges(p, (1090.0, 660.0), &Fonts::new(800, 1));
        let want = (-(hi + 0.5), -(lo - 0.5));
        assert!(
            (r.y.0 - want.0).abs() < 1e-9 && (r.y.1 - want.1).abs() < 1e-9,
            "{:?}",
            r.y
        );
        assert!(r.exaggeration.unwrap() > 10.0);
    }

    /// A one-panel figure with one labelled line through `pts`.
    fn line_figure(label: &str, pts: Vec<(f64, f64)>) -> Figure {
        let mut p = Panel::time("caption", "y");
        p.series.push(Series {
            label: Some(label.to_owned()),
            color: GREY,
            width: 2,
            style: Style::Line,
            points: pts,
            layer: 0,
        });
        Figure {
            stem: "f".to_owned(),
            title: "t".to_owned(),
            caption: String::new(),
            footer: String::new(),
            panels: vec![p],
        }
    }

    #[test]
    fn legend_moves_right_of_the_plot_when_every_corner_has_data() {
        let (w, h) = (1200, 800);
        let fonts = Fonts::new(h, 1);
        let dims = [(w, h - 40)];
        let decay = line_figure(
            "decay",
            (0..2000)
                .map(|i| (f64::from(i), (-f64::from(i) / 50.0).exp()))
                .collect(),
        );
        assert_eq!(
            legend_column(&decay.panels, &dims, &fonts, (w, 0.0)),
            0.0,
            "upper right is free"
        );
        let noise = line_figure(
            "noise",
            (0..2000)
                .map(|i| (f64::from(i), f64::from(i % 2)))
                .collect(),
        );
        let column = legend_column(&noise.panels, &dims, &fonts, (w, 0.0));
        assert!(column > 50.0 && column < 0.3 * f64::from(w), "{column}");
        // SVG: the label sits right of the plot area.
        let svg = svg_string(&noise, w, h).unwrap();
        let tag = svg
            .split("<text")
            .find(|t| t.contains(">\nnoise\n") || t.contains(">noise<"));
        let tag = tag.expect("legend label");
        let x: f64 = tag
            .split("x=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert!(
            x > f64::from(w) - column,
            "label at x = {x}, column {column}"
        );
        // PNG: the box and label are drawn in the column, not clipped.
        let (_, _, px) = decode(&png_bytes(&noise, w, h).unwrap());
        let x0 = (f64::from(w) - column + LEGEND_GAP) as usize;
        let ink = (60..200usize)
            .flat_map(|y| (x0..w as usize).map(move |x| (y * w as usize + x) * 3))
            .filter(|&i| px[i..i + 3].iter().any(|&c| c < 200))
            .count();
        assert!(ink > 100, "legend ink in the column: {ink}");
    }

    #[test]
    fn noisy_references_on_top_are_translucent_smooth_ones_opaque() {
        let mut fig = line_figure("signal", (0..500).map(|i| (f64::from(i), 0.0)).collect());
        let reference = |label: &str, pts: Vec<(f64, f64)>| Series {
            label: Some(label.to_owned()),
            color: crate::model::REFERENCE,
            width: 1,
            style: Style::Dashed,
            points: pts,
            layer: REFERENCE_LAYER,
        };
        let noisy = (0..500).map(|i| (f64::from(i), f64::from(i % 2))).collect();
        let smooth = (0..500)
            .map(|i| (f64::from(i), f64::from(i) / 500.0))
            .collect();
        fig.panels[0].series.push(reference("noisy", noisy));
        fig.panels[0].series.push(reference("smooth", smooth));
        let svg = svg_string(&fig, 800, 400).unwrap();
        let dashes: Vec<&str> = svg
            .split("<polyline")
            .skip(1)
            .filter(|t| t.contains("stroke=\"#19192D\""))
            .collect();
        let translucent = dashes
            .iter()
            .filter(|t| t.contains("opacity=\"0.45\""))
            .count();
        assert!(translucent > 10, "noisy reference dashes: {translucent}");
        assert!(
            dashes.len() > translucent + 10,
            "smooth reference dashes opaque"
        );
    }

    #[test]
    fn layers_first_then_rougher_lines_first() {
        let line = |layer, pts: Vec<(f64, f64)>, style| Series {
            label: None,
            color: GREY,
            width: 1,
            style,
            points: pts,
            layer,
        };
        let smooth: Vec<(f64, f64)> = (0..100).map(|i| (f64::from(i), f64::from(i))).collect();
        let noisy: Vec<(f64, f64)> = (0..100).map(|i| (f64::from(i), f64::from(i % 2))).collect();
        let series = [
            line(1, smooth.clone(), Style::Line),
            line(1, noisy.clone(), Style::Line),
            line(0, smooth.clone(), Style::Dashed),
            line(2, smooth.clone(), Style::Markers(3)),
        ];
        // The noisy line first, then by layer.
        assert_eq!(draw_order(&series), [1, 2, 0, 3]);
        // A noisy reference goes over the noisy signal and under the smooth one.
        let series = [
            line(1, smooth.clone(), Style::Line),
            line(1, noisy.clone(), Style::Line),
            line(REFERENCE_LAYER, noisy.clone(), Style::Dashed),
            line(REFERENCE_LAYER, smooth, Style::Dashed),
        ];
        assert_eq!(draw_order(&series), [1, 2, 0, 3]);
        // Two noise bands in one layer: the wider first, the narrower visible on it.
        let narrow: Vec<(f64, f64)> = noisy.iter().map(|p| (p.0, 0.5 * p.1)).collect();
        let series = [line(1, narrow, Style::Line), line(1, noisy, Style::Line)];
        assert_eq!(draw_order(&series), [1, 0]);
    }

    #[test]
    fn axis_ranges_are_bounded_for_plotters() {
        assert_eq!(bound_range((-1e308, 1e308)), (-AXIS_MAX, AXIS_MAX));
        assert_eq!(bound_range((f64::NAN, 1.0)), (0.0, 1.0));
        assert_eq!(bound_range((3.0, 1.0)), (0.0, 1.0));
        let (lo, hi) = bound_range((5e-324, 5e-324));
        assert!((hi - lo - MIN_SPAN).abs() < 1e-300 && lo < 5e-324 && hi > 5e-324);
        // 1e15 ± 0.5: below f64's tick resolution, widened to 1e-12 relative.
        let (lo, hi) = bound_range((1e15 - 0.5, 1e15 + 0.5));
        assert!((hi - lo - 1e3).abs() < 1.0, "{lo} {hi}");
        assert_eq!(bound_range((0.0, 2.0)), (0.0, 2.0));
        // Every bounded range gives plotters' tick search a finite, resolvable span.
        for r in [(-1e308, 1e308), (1e300, 1e300), (0.0, 0.0), (-5e-324, 0.0)] {
            let (lo, hi) = bound_range(r);
            assert!(
                lo.is_finite() && hi.is_finite() && hi - lo >= MIN_SPAN,
                "{r:?}"
            );
        }
    }

    #[test]
    fn polylines_are_clipped_to_the_box() {
        let bx = (0.0, 10.0);
        let by = (-1.0, 1.0);
        // In, far out (1e308), back in: two pieces ending/starting on the edge.
        let pts = [(1.0, 0.0), (2.0, 1e308), (3.0, 0.0), (4.0, 0.5)];
        let pieces = clip_polyline(&pts, bx, by);
        assert_eq!(pieces.len(), 2, "{pieces:?}");
        assert_eq!(pieces[0][0], (1.0, 0.0));
        assert_eq!(pieces[0][1].1, 1.0);
        assert!((pieces[0][1].0 - 1.0).abs() < 1e-9);
        assert_eq!(pieces[1].last(), Some(&(4.0, 0.5)));
        // The re-entry from 1e306 is within 1e-306 of the next sample: x ≈ 3.
        assert!((pieces[1][0].0 - 3.0).abs() < 1e-9, "{pieces:?}");
        // Entirely outside: nothing; a segment crossing the box: the chord.
        assert!(clip_polyline(&[(-5.0, 5.0), (-1.0, 5.0)], bx, by).is_empty());
        let chord = clip_polyline(&[(-10.0, 0.0), (20.0, 0.0)], bx, by);
        assert_eq!(chord, vec![vec![(0.0, 0.0), (10.0, 0.0)]]);
        // Every point handed to plotters lies in the box.
        let wild = [
            (0.5, -1e308),
            (9.0, 1e308),
            (5.0, f64::MAX),
            (6.0, -f64::MAX),
        ];
        for piece in clip_polyline(&wild, bx, by) {
            for (x, y) in piece {
                assert!(
                    (0.0..=10.0).contains(&x) && (-1.0..=1.0).contains(&y),
                    "{x} {y}"
                );
            }
        }
    }

    #[test]
    fn edge_labels_lie_in_one_row_without_overlap_inside_the_plot() {
        // Three labels at the same triangle: one after the other.
        let xs = row_layout(&[10.0, 10.0, 10.0], &[100.0, 80.0, 100.0], 10.0, 1000.0);
        assert_eq!(xs, [10.0, 120.0, 210.0]);
        // Near the right end: pushed back left, in order, with their gaps.
        let xs = row_layout(&[850.0, 900.0], &[100.0, 100.0], 10.0, 1000.0);
        assert_eq!(xs, [790.0, 900.0]);
        // Spread out: each at its anchor.
        assert_eq!(
            row_layout(&[0.0, 500.0], &[50.0, 50.0], 10.0, 1000.0),
            [0.0, 500.0]
        );
    }

    #[test]
    fn degenerate_ranges_are_widened() {
        assert_eq!(pad((2.0, 2.0), 0.05), (1.8, 2.2));
        assert_eq!(pad((0.0, 0.0), 0.05), (-1.0, 1.0));
        assert_eq!(pad((f64::INFINITY, f64::NEG_INFINITY), 0.05), (0.0, 1.0));
    }
}
