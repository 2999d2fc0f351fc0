//! Figures and a self-contained HTML report from the output directories of the `auvpf`
//! simulator.
//!
//! The crate reads only files on disk, never the simulator itself, so any directory written by
//! `auvpf run`, `auvpf compare` or `auvpf sweep` can be plotted later:
//!
//! | directory | recognised by | figures |
//! |---|---|---|
//! | compare | `comparison.json` (+ `DIR/<controller>/trajectory.csv`) | as a run, controllers overlaid |
//! | run | `trajectory.csv` (+ `summary.json`, `scenario.toml`) | `path`, `errors`, `velocities`, `inputs`, `uncertainties`, `estimation_errors`, `ntd`, `attack` |
//! | sweep | `runs.csv` (+ `stats.json`) | `hist_<metric>`, `scatter_<metric>_vs_<parameter>` |
//! | tune | `tune.csv` (+ `tune.toml`, `best.toml`) | `objective` (vs evaluation, best so far, zoomed on it when the bulk would flatten it), `parameters` |
//!
//! Columns are looked up by name. A figure or panel whose columns are missing (e.g. the ESO
//! estimates `*_hat` of a baseline controller) is left out and reported as a one-line notice
//! in [`PlotReport::skipped`], not as an error.
//!
//! Conventions: depth z is positive **down**, so the path figure's vertical axis increases
//! downward; angle differences (v_e − v_LOS) are wrapped into (−π, π]; α = atan2(w, u).
//! Long series are thinned with [`decimate`] (deterministic min/max envelope, at most
//! [`DEFAULT_MAX_POINTS`] points per series). [`plot_dir_full_rate`] draws runs from
//! [`Envelope`]s of every simulated sample instead of the (usually decimated)
//! `trajectory.csv`; each figure's footer says which it is.
//!
//! What the figures guarantee: references (reference path, true uncertainties, q_d,
//! commands, u_d) are dashed, darker and drawn after the signal that follows them (a noisy
//! one translucent, under smooth signals; one common to every run of a comparison once);
//! the inputs axis spans the applied inputs and the limits they reach, with commands beyond
//! it marked at the edge and their peaks labelled in a row, with units, in one notation;
//! time axes end on a tick at the data's end, a map's depth axis has a tick beyond each end
//! of the data; `errors` shows |z_e| on a log axis beside the linear errors; every axis
//! range is finite and bounded before it reaches plotters (data beyond ±1e300 is clipped
//! and noted), so any finite, NaN or infinite cell plots; sweep metric axes (and a tune's
//! objective axis) are logarithmic or clipped per metric ([`AxisChoice`]).
//!
//! Text is rendered with DejaVu Sans embedded in the binary (crate `dejavu`) through plotters'
//! `ab_glyph` renderer, so PNGs look the same on a machine without any system fonts: plotters
//! is built without its `ttf`/font-kit feature, so no code path looks for system fonts. SVG
//! text is written as `<text font-family="sans-serif">` elements that any viewer resolves.
//! (DejaVu fonts: Bitstream Vera Fonts licence, DejaVu changes in the public domain; the
//! licence text ships with the `dejavu` crate.)
//!
//! ```no_run
//! use auvpf_plot::{plot_dir, write_report, PlotOptions};
//! let dir = std::path::Path::new("out/nominal");
//! let report = plot_dir(dir, &PlotOptions::default())?;
//! for note in &report.skipped {
//!     eprintln!("note: {note}");
//! }
//! let html = write_report(dir)?;
//! # Ok::<(), auvpf_plot::PlotError>(())
//! ```

mod catalogue;
mod data;
mod decimate;
mod error;
mod figures;
mod font;
mod fullrate;
mod metric;
mod model;
mod render;
mod report;
mod sweep;
mod ticks;
mod tune;

use std::fs;
use std::path::{Path, PathBuf};
use std::str::FromStr;

pub use decimate::{decimate, DEFAULT_MAX_POINTS};
pub use error::PlotError;
pub use fullrate::{Envelope, FullRate, ENVELOPE_BUCKETS};
pub use report::write_report;

use data::Dataset;
use figures::Ctx;
use model::Figure;

/// Image file format of [`plot_dir`]'s figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Format {
    /// 8-bit RGB PNG (`.png`).
    #[default]
    Png,
    /// SVG with text as `<text>` elements (`.svg`).
    Svg,
}

impl Format {
    /// The file extension without dot: `"png"` or `"svg"`.
    pub fn extension(self) -> &'static str {
        match self {
            Self::Png => "png",
            Self::Svg => "svg",
        }
    }
}

impl FromStr for Format {
    type Err = PlotError;

    /// Parses `png` or `svg` (case-insensitive).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "png" => Ok(Self::Png),
            "svg" => Ok(Self::Svg),
            _ => Err(PlotError::Options {
                reason: format!("format {s:?}: expected png or svg"),
            }),
        }
    }
}

/// How the metric axes of sweep figures are scaled (`auvpf plot --log` / `--linear`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AxisChoice {
    /// Per metric: logarithmic when the values are all positive and span more than two
    /// decades; else linear, clipped to a robust range (Tukey's far-out fences) when a few
    /// outliers would squash the rest, which are then drawn at the edge and counted.
    #[default]
    Auto,
    /// Logarithmic wherever some value is positive (values ≤ 0 are counted, not drawn).
    Log,
    /// Linear over every value.
    Linear,
}

/// Options of [`plot_dir`].
#[derive(Debug, Clone, PartialEq)]
pub struct PlotOptions {
    /// Image format.
    pub format: Format,
    /// Where the figures go; `None` means `DIR/plots` (created if needed).
    pub out_dir: Option<PathBuf>,
    /// Image width, px (default 1200; 200 to 10000).
    pub width: u32,
    /// Image height, px (default 800; 150 to 10000).
    pub height: u32,
    /// Time window `(t0, t1)` in seconds, t0 < t1 (default `None`: the whole run). The
    /// time-series figures then show only samples with t0 ≤ t ≤ t1 (y ranges fitted to them),
    /// `path` only the track and reference path within that time, and every title says
    /// `(t = t0–t1 s)`. File names do not change. Sweep directories have no time axis: there
    /// the window is ignored with a notice. [`plot_dir`] refuses non-finite bounds, t0 ≥ t1 and
    /// a window without any sample.
    pub window: Option<(f64, f64)>,
    /// Metric axes of sweep figures (ignored for runs and comparisons).
    pub scale: AxisChoice,
}

impl Default for PlotOptions {
    fn default() -> Self {
        Self {
            format: Format::Png,
            out_dir: None,
            width: 1200,
            height: 800,
            window: None,
            scale: AxisChoice::Auto,
        }
    }
}

/// What [`plot_dir`] did.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct PlotReport {
    /// The image files written, in figure order.
    pub written: Vec<PathBuf>,
    /// One-line notices: figures, panels or series left out for lack of data, missing
    /// optional files, failed runs of a sweep.
    pub skipped: Vec<String>,
}

/// Draws every figure of a run, compare or sweep directory (see the crate docs) as
/// `<out_dir>/<name>.<png|svg>`.
///
/// The directory kind is detected from its files: `comparison.json` → compare,
/// `trajectory.csv` → run, `tune.csv` → tune, `runs.csv` → sweep.
pub fn plot_dir(dir: &Path, opts: &PlotOptions) -> Result<PlotReport, PlotError> {
    plot_dir_inner(dir, opts, None)
}

/// [`plot_dir`] drawing every sample: the time-series and path figures of the runs that
/// have an [`Envelope`] in `full` (keyed by controller, i.e. sub-directory, name; any name
/// for a run directory) are drawn from it instead of the decimated `trajectory.csv`, and
/// their footers say so. `auvpf run --plot` and `auvpf compare --plot` build the envelopes
/// while they simulate. With a time window, `trajectory.csv` is drawn as usual.
pub fn plot_dir_full_rate(
    dir: &Path,
    opts: &PlotOptions,
    full: &FullRate,
) -> Result<PlotReport, PlotError> {
    plot_dir_inner(dir, opts, Some(full))
}

fn plot_dir_inner(
    dir: &Path,
    opts: &PlotOptions,
    full: Option<&FullRate>,
) -> Result<PlotReport, PlotError> {
    check_size(opts)?;
    check_window(opts.window)?;
    let mut skipped = Vec::new();
    let ds = data::load(dir, &mut skipped)?;
    let window = window_for(&ds, opts.window, &mut skipped)?;
    let (_, figs) = build_figures(dir, &ds, (window, opts.scale), full, &mut skipped);
    let out = opts.out_dir.clone().unwrap_or_else(|| dir.join("plots"));
    fs::create_dir_all(&out).map_err(|e| PlotError::io(&out, e))?;
    let mut written = Vec::with_capacity(figs.len());
    for fig in &figs {
        let path = out.join(format!("{}.{}", fig.stem, opts.format.extension()));
        let bytes = match opts.format {
            Format::Png => render::png_bytes(fig, opts.width, opts.height),
            Format::Svg => render::svg_string(fig, opts.width, opts.height).map(String::into_bytes),
        }
        .map_err(|reason| PlotError::Render {
            path: path.clone(),
            reason,
        })?;
        fs::write(&path, bytes).map_err(|e| PlotError::io(&path, e))?;
        written.push(path);
    }
    Ok(PlotReport { written, skipped })
}

/// Rejects image sizes outside the supported range.
fn check_size(opts: &PlotOptions) -> Result<(), PlotError> {
    if !(200..=10_000).contains(&opts.width) || !(150..=10_000).contains(&opts.height) {
        return Err(PlotError::Options {
            reason: format!(
                "image size {}×{} px: width must be 200–10000 and height 150–10000",
                opts.width, opts.height
            ),
        });
    }
    Ok(())
}

/// Rejects a window with a non-finite bound or t0 ≥ t1.
fn check_window(window: Option<(f64, f64)>) -> Result<(), PlotError> {
    match window {
        Some((t0, t1)) if !t0.is_finite() || !t1.is_finite() => Err(PlotError::Options {
            reason: format!("window t = {t0}–{t1} s: both bounds must be finite numbers"),
        }),
        Some((t0, t1)) if t0 >= t1 => Err(PlotError::Options {
            reason: format!("window t = {t0}–{t1} s: the start must be before the end (t0 < t1)"),
        }),
        _ => Ok(()),
    }
}

/// The window to apply to a loaded directory: refused if no run has a sample in it; ignored
/// (with a notice) for sweeps, which have no time axis.
fn window_for(
    ds: &Dataset,
    window: Option<(f64, f64)>,
    notes: &mut Vec<String>,
) -> Result<Option<(f64, f64)>, PlotError> {
    let Some(w) = window else {
        return Ok(None);
    };
    let runs = match ds {
        Dataset::Run(run) => std::slice::from_ref(run),
        Dataset::Compare { runs, .. } => runs.as_slice(),
        Dataset::Sweep(_) | Dataset::Tune(_) => {
            notes.push(format!(
                "window {} ignored: sweep and tune figures have no time axis",
                figures::window_text(w)
            ));
            return Ok(None);
        }
    };
    let times = || runs.iter().filter_map(|r| r.traj.col("t"));
    if runs.is_empty() || times().any(|t| figures::has_sample_in(t, w)) {
        return Ok(Some(w));
    }
    let (lo, hi) = times()
        .flatten()
        .filter(|t| t.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, &t| {
            (a.0.min(t), a.1.max(t))
        });
    let span = if lo <= hi {
        format!("the data span {}", figures::window_text((lo, hi)))
    } else {
        "there are no finite sample times".to_owned()
    };
    Err(PlotError::Options {
        reason: format!(
            "window {}: contains no sample ({span})",
            figures::window_text(w)
        ),
    })
}

/// The scenario name and all figures of a loaded directory; time-series and path figures are
/// restricted to `window` when given.
pub(crate) fn build_figures(
    dir: &Path,
    ds: &Dataset,
    (window, scale): (Option<(f64, f64)>, AxisChoice),
    full: Option<&FullRate>,
    notes: &mut Vec<String>,
) -> (String, Vec<Figure>) {
    let ctx = |scenario, who| Ctx {
        scenario,
        who,
        max_points: DEFAULT_MAX_POINTS,
        window,
        full,
    };
    match ds {
        Dataset::Run(run) => {
            let name = run.scenario.name.clone();
            let c = ctx(&name, &run.controller);
            let figs = figures::run_figures(&c, std::slice::from_ref(run), notes);
            (name, figs)
        }
        Dataset::Compare { scenario, runs, .. } => {
            let figs = figures::run_figures(&ctx(scenario, "comparison"), runs, notes);
            (scenario.clone(), figs)
        }
        Dataset::Sweep(sw) => {
            let name = sweep_name(dir, sw);
            let figs = sweep::sweep_figures(sw, &name, scale, notes);
            (name, figs)
        }
        Dataset::Tune(t) => {
            let name = tune_name(dir, t);
            let figs = tune::tune_figures(t, &name, notes);
            (name, figs)
        }
    }
}

/// A tune's title: `tune.toml` `name` and `controller`, else the directory name.
pub(crate) fn tune_name(dir: &Path, t: &data::Tune) -> String {
    let get = |k: &str| {
        t.def
            .as_ref()
            .and_then(|d| d.get(k))
            .and_then(toml::Value::as_str)
            .map(str::to_owned)
    };
    match (get("name"), get("controller")) {
        (Some(n), Some(c)) => format!("{n} ({c})"),
        (Some(n), None) => n,
        _ => dir
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "tune".to_owned()),
    }
}

/// A sweep's scenario name: `stats.json` `scenario`, else `scenario.toml` `name`, else the
/// directory name.
fn sweep_name(dir: &Path, sw: &data::Sweep) -> String {
    let from_stats = sw
        .stats
        .as_ref()
        .and_then(|s| s.get("scenario"))
        .and_then(serde_json::Value::as_str)
        .map(str::to_owned);
    from_stats
        .or_else(|| sw.scenario.as_ref().map(|s| s.name.clone()))
        .or_else(|| dir.file_name().map(|n| n.to_string_lossy().into_owned()))
        .unwrap_or_else(|| "sweep".to_owned())
}
