//! Backend-independent description of a figure: panels stacked vertically, each with series.
//! Figure builders produce these; `render` draws them on PNG or SVG backends.

use plotters::style::RGBColor;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Style {
    /// A solid polyline.
    Line,
    /// A dashed polyline (references: reference path, set-points, true values, commands).
    Dashed,
    /// A dotted polyline (actuator limits).
    Dotted,
    /// Filled circles of the given radius in pixels.
    Markers(u32),
    /// Filled triangles of the given size in pixels pointing up (y > 0) or down (y ≤ 0):
    /// values beyond the axis, drawn at its edge. A point with y = ±∞ is drawn at the top
    /// (bottom) edge of the axis, in a band the renderer reserves there (see [`Note`]).
    Beyond(u32),
    /// Vertical bars from 0 to y, centred on x, of the given width in axis units (decades
    /// on a log axis).
    Bars(f64),
}

/// How an axis maps values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) enum Scale {
    /// Linear.
    #[default]
    Linear,
    /// Base-10 logarithmic; values ≤ 0 are not drawn.
    Log,
}

/// A text label at a data point (e.g. the best evaluation of a tune), or in the row along
/// an edge of the axis (the peaks of commands beyond it).
#[derive(Debug, Clone)]
pub(crate) struct Note {
    /// Position in data coordinates; the label is kept inside the plot area. With y = +∞
    /// (−∞) the label goes into a band the renderer reserves along the top (bottom) edge,
    /// beside the `Beyond` triangles there: in one row, left to right from x, each label
    /// after the one before it, so that none covers another or a signal.
    pub at: (f64, f64),
    /// The text.
    pub text: String,
    /// Text colour.
    pub color: RGBColor,
    /// Line offset away from the point (0 = next to it), so that nearby notes stack.
    pub row: u32,
}

/// One drawn series.
#[derive(Debug, Clone)]
pub(crate) struct Series {
    /// Legend text; `None` keeps the series out of the legend.
    pub label: Option<String>,
    /// Stroke (and fill) colour.
    pub color: RGBColor,
    /// Stroke width in pixels.
    pub width: u32,
    /// Line, dashes, markers or bars.
    pub style: Style,
    /// Data points (already decimated).
    pub points: Vec<(f64, f64)>,
    /// Drawing layer: lower layers are drawn first (underneath). Within a layer, rougher
    /// (noisier) lines are drawn first, so that smooth curves stay visible on top of noise
    /// bands. The legend lists the series in their order in [`Panel::series`], whatever the
    /// layer.
    pub layer: u8,
}

/// One chart (axes, series, legend).
#[derive(Debug, Clone)]
pub(crate) struct Panel {
    /// Text above the chart.
    pub caption: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// The series, drawn in order.
    pub series: Vec<Series>,
    /// Draw y increasing downward (depth).
    pub y_down: bool,
    /// x range exactly spans the data (time axes) instead of being padded.
    pub tight_x: bool,
    /// For maps: aim at equal scales, with a vertical exaggeration of at most this factor.
    pub max_exaggeration: Option<f64>,
    /// Fixed y range (data units, before any flip) instead of one fitted to the data.
    pub y_range: Option<(f64, f64)>,
    /// x-axis scale.
    pub x_scale: Scale,
    /// y-axis scale.
    pub y_scale: Scale,
    /// Text labels drawn on top of the series.
    pub notes: Vec<Note>,
    /// A second y axis on the right showing the same values in another unit: its
    /// description and the factor from the left axis's unit to it (δ in degrees beside rad).
    pub y2: Option<(String, f64)>,
}

impl Panel {
    /// An empty time-series panel (x = t in s).
    pub(crate) fn time(caption: impl Into<String>, y_label: impl Into<String>) -> Self {
        Self {
            caption: caption.into(),
            x_label: "t (s)".to_owned(),
            y_label: y_label.into(),
            series: Vec::new(),
            y_down: false,
            tight_x: true,
            max_exaggeration: None,
            y_range: None,
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
            notes: Vec::new(),
            y2: None,
        }
    }
}

/// A whole image: a title and panels stacked top to bottom.
#[derive(Debug, Clone)]
pub(crate) struct Figure {
    /// File name without extension (`path`, `errors`, `hist_z_e_rms`, …).
    pub stem: String,
    /// Title drawn at the top of the image.
    pub title: String,
    /// One-sentence caption for the HTML report.
    pub caption: String,
    /// A line printed under the panels (how the data were sampled), also appended to the
    /// report caption; empty for none.
    pub footer: String,
    /// The panels.
    pub panels: Vec<Panel>,
}

/// Colour-blind-friendly palette (Okabe–Ito, black last).
const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(240, 228, 66),
    RGBColor(0, 0, 0),
];

/// Grey used for actuator limit lines.
pub(crate) const GREY: RGBColor = RGBColor(90, 90, 90);
/// Near-black of the references of a single run and of those common to every run (the
/// reference path, u_d). Slightly blue, so that no anti-aliased black text has this colour
/// and a test can find the references' pixels.
pub(crate) const REFERENCE: RGBColor = RGBColor(25, 25, 45);
/// How far a comparison's references (commands, true values) are darkened from their
/// controller's colour: enough to tell them from the signal, little enough that four
/// controllers' references keep four hues (at 0.55 they were all near-black).
pub(crate) const REFERENCE_SHADE: f64 = 0.35;
/// Drawing layer of references: above every measured or estimated signal.
pub(crate) const REFERENCE_LAYER: u8 = 200;

/// The i-th palette colour (cycling).
pub(crate) fn palette(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// `c` blended toward black by `amount` in [0, 1].
pub(crate) fn darken(c: RGBColor, amount: f64) -> RGBColor {
    let mix = |v: u8| (f64::from(v) * (1.0 - amount)).round() as u8;
    RGBColor(mix(c.0), mix(c.1), mix(c.2))
}

/// `c` blended toward white by `amount` in [0, 1].
pub(crate) fn lighten(c: RGBColor, amount: f64) -> RGBColor {
    let mix = |v: u8| (f64::from(v) + (255.0 - f64::from(v)) * amount).round() as u8;
    RGBColor(mix(c.0), mix(c.1), mix(c.2))
}

/// How prominently a signal is drawn (see [`run_style`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Tone {
    /// The main signal (measured value, estimate): full colour, 2 px.
    Primary,
    /// A secondary signal (command, filtered value): its own full palette colour in a single
    /// run; in a comparison the controller's colour, lighter and 1 px.
    Secondary,
    /// A reference the main signal should follow (true uncertainty under its estimate, q_d
    /// under q_c, the command under the applied input): dashed, darker, 1 px and drawn on
    /// top, so that it never vanishes under the signal.
    Reference,
}

/// Colour and width of variant `variant` of a signal for controller `ctrl`: in a single run
/// each variant gets its own palette colour (references are near-black); in a comparison
/// the controller fixes the hue (references a darker shade of it).
/// [`Tone::Secondary`] variants are lighter and thinner in comparisons.
pub(crate) fn run_style(ctrl: usize, n_ctrl: usize, variant: usize, tone: Tone) -> (RGBColor, u32) {
    let base = if n_ctrl == 1 {
        palette(variant)
    } else {
        palette(ctrl)
    };
    match (tone, n_ctrl) {
        (Tone::Primary, _) | (Tone::Secondary, 1) => (base, 2),
        (Tone::Secondary, _) => (lighten(base, 0.5), 1),
        (Tone::Reference, 1) => (REFERENCE, 1),
        (Tone::Reference, _) => (darken(base, REFERENCE_SHADE), 1),
    }
}
