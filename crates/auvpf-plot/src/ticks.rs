//! Tick positions of the figures' axes, chosen here rather than by plotters, so that an
//! axis can end on a labelled tick: a time axis shows where the data end (150 s, not a
//! last label at 140 s), and a map's depth axis has a labelled tick beyond each end of the
//! data (the reference path's 7.5 m start between the ticks 7 and 8, not above the first).
//!
//! Steps are "nice": 1, 2, 2.5 or 5 × 10^k. Ticks are the multiples of the step within the
//! axis; light (minor) grid lines divide each step in five.

/// The mantissas of nice steps, ascending.
const MANTISSAS: [f64; 4] = [1.0, 2.0, 2.5, 5.0];

/// Relative tolerance of "lies on a tick" (the data end 150 with a step of 25).
const ON_TICK: f64 = 1e-9;

/// Nice steps for a span, finest first: every step that gives at most `max` ticks and at
/// least 3 (or the coarsest one under 3 when no step gives 3).
fn candidate_steps(span: f64, max: usize) -> Vec<f64> {
    if !(span.is_finite() && span > 0.0) {
        return Vec::new();
    }
    let count = |s: f64| (span / s * (1.0 + ON_TICK)).floor() as usize + 1;
    let e = (span / max.max(2) as f64).log10().floor() as i32 - 1;
    let mut out = Vec::new();
    for k in e..e + 4 {
        for m in MANTISSAS {
            let s = m * 10f64.powi(k);
            if count(s) <= max.max(2) {
                out.push(s);
            }
        }
    }
    let enough: Vec<f64> = out.iter().copied().filter(|&s| count(s) >= 3).collect();
    if enough.is_empty() {
        out.truncate(1);
        out
    } else {
        enough
    }
}

/// The finest nice step giving at most `max` ticks over `span`.
pub(crate) fn step(span: f64, max: usize) -> Option<f64> {
    candidate_steps(span, max).first().copied()
}

/// Whether `v` is a multiple of `step` (to the tolerance of the span).
fn on_tick(v: f64, step: f64, span: f64) -> bool {
    let r = v / step;
    (r - r.round()).abs() * step <= ON_TICK * span.max(v.abs())
}

/// The multiples of `step` in [lo, hi] (ends included to rounding).
pub(crate) fn multiples(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    if !(step > 0.0 && lo.is_finite() && hi.is_finite() && lo <= hi) {
        return Vec::new();
    }
    let slack = ON_TICK * (hi - lo).max(lo.abs().max(hi.abs()) * 1e-300);
    let first = ((lo - slack) / step).ceil();
    let last = ((hi + slack) / step).floor();
    if last - first > 1e4 {
        return Vec::new();
    }
    let mut out = Vec::new();
    let mut k = first;
    while k <= last {
        // k·step, with −0 written as 0 (the labels round the rest).
        let v = k * step;
        out.push(if v == 0.0 { 0.0 } else { v });
        k += 1.0;
    }
    out
}

/// An axis range that ends on ticks: `(lo, hi)` widened to the enclosing multiples of a
/// nice step with at most `max` ticks. When some step has both ends of the data on ticks
/// already (0–150 s with 25 s), that step is taken and the range is unchanged; otherwise
/// the step widening the range least. Returns the range and its step.
pub(crate) fn end_on_ticks(lo: f64, hi: f64, max: usize) -> Option<((f64, f64), f64)> {
    let span = hi - lo;
    let steps = candidate_steps(span, max);
    let exact = steps
        .iter()
        .copied()
        .find(|&s| on_tick(lo, s, span) && on_tick(hi, s, span));
    if let Some(s) = exact {
        return Some(((lo, hi), s));
    }
    steps
        .iter()
        .map(|&s| {
            let a = (lo / s).floor() * s;
            let b = (hi / s).ceil() * s;
            (((a, b), s), b - a)
        })
        // Widening the range can add a tick beyond `max`; such a step is skipped.
        .filter(|(((a, b), s), _)| ((b - a) / s).round() as usize <= max.max(2))
        .min_by(|x, y| x.1.total_cmp(&y.1))
        .map(|(r, _)| r)
}

/// Share of an axis's span by which a bracketing tick ([`bracket`]) stays inside its end,
/// so that its grid line and label show clear of the edge.
const BRACKET_MARGIN: f64 = 0.02;

/// An axis range `r` holding the data extent `d`, widened where needed so that ticks of a
/// nice step (at most `max` of them) bracket the data: a tick at or below its minimum and
/// one at or above its maximum, each at least [`BRACKET_MARGIN`] of the span inside the
/// axis. The finest step that needs no widening is taken, else the finest step, widening
/// `r` to its ticks next to the data (and the margin). Returns the range and step.
pub(crate) fn bracket(r: (f64, f64), d: (f64, f64), max: usize) -> Option<((f64, f64), f64)> {
    let span = r.1 - r.0;
    if !(d.0 <= d.1 && d.0.is_finite() && d.1.is_finite()) {
        return None;
    }
    let steps = candidate_steps(span, max);
    let outer = |s: f64| {
        let (a, b) = ((d.0 / s).floor() * s, (d.1 / s).ceil() * s);
        // A data end on a tick (to rounding) is its own bracket.
        let a = if on_tick(d.0, s, span) { d.0 } else { a };
        let b = if on_tick(d.1, s, span) { d.1 } else { b };
        (a, b)
    };
    let m = BRACKET_MARGIN * span;
    if let Some(s) = steps.iter().copied().find(|&s| {
        let (a, b) = outer(s);
        a >= r.0 + m && b <= r.1 - m
    }) {
        return Some((r, s));
    }
    let s = *steps.first()?;
    let (a, b) = outer(s);
    Some(((r.0.min(a - m), r.1.max(b + m)), s))
}

/// Bold and light tick positions for a linear axis over `(lo, hi)` with at most `max`
/// labels: the multiples of the finest nice step, and five light lines per step.
pub(crate) fn linear(lo: f64, hi: f64, max: usize) -> (Vec<f64>, Vec<f64>) {
    let Some(s) = step(hi - lo, max) else {
        return (Vec::new(), Vec::new());
    };
    (multiples(lo, hi, s), multiples(lo, hi, s / 5.0))
}

/// Ticks of a log axis whose coordinates are already log10 values over `(lo, hi)`: whole
/// decades (every k-th when more than `max`), light lines at 2…9 × 10^d; an axis spanning
/// less than two whole decades gets linear ticks of the log coordinate instead, so that it
/// still has labels.
pub(crate) fn log(lo: f64, hi: f64, max: usize) -> (Vec<f64>, Vec<f64>) {
    let decades = multiples(lo, hi, 1.0);
    if decades.len() < 2 {
        return linear(lo, hi, max.min(4));
    }
    let every = decades.len().div_ceil(max.max(1));
    let bold: Vec<f64> = decades.iter().copied().step_by(every).collect();
    let mut light = Vec::new();
    if every == 1 {
        let (d0, d1) = (lo.floor() as i32, hi.ceil() as i32);
        for d in d0..d1 {
            for m in 2..10 {
                let v = f64::from(d) + f64::from(m).log10();
                if (lo..=hi).contains(&v) {
                    light.push(v);
                }
            }
        }
    }
    (bold, light)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_time_axis_ends_on_a_tick_at_the_data_end() {
        // 150 s: 25 s steps end at 150 (20 s steps would end at 140).
        let ((a, b), s) = end_on_ticks(0.0, 150.0, 10).unwrap();
        assert_eq!((a, b, s), (0.0, 150.0, 25.0));
        assert_eq!(multiples(a, b, s).last(), Some(&150.0));
        let ((a, b), s) = end_on_ticks(0.0, 100.0, 10).unwrap();
        assert_eq!((a, b), (0.0, 100.0));
        assert_eq!(s, 20.0);
        let ((a, b), s) = end_on_ticks(70.0, 85.0, 10).unwrap();
        assert_eq!((a, b), (70.0, 85.0));
        assert_eq!(s, 2.5);
        // No nice step divides 137 s: the axis is widened to the next tick (140 s).
        let ((a, b), s) = end_on_ticks(0.0, 137.0, 10).unwrap();
        assert_eq!((a, b, s), (0.0, 140.0, 20.0));
    }

    #[test]
    fn a_depth_axis_has_a_labelled_tick_beyond_each_end_of_the_data() {
        let near = |x: f64, y: f64| (x - y).abs() < 1e-9;
        // Depth 7.5–12.9 m (the uncertain path) on 6.8–13.4 m: 7 and 13 bracket it.
        let ((a, b), s) = bracket((6.8, 13.4), (7.5, 12.9), 8).unwrap();
        assert_eq!((a, b, s), (6.8, 13.4, 1.0));
        // On 6.97–13.4 m the tick 7 would sit at the edge, on 7.02 m beyond it: the axis
        // is widened to 2 % of its span above 7.
        for top in [6.97, 7.02] {
            let ((a, b), s) = bracket((top, 13.4), (7.5, 12.9), 8).unwrap();
            assert!(
                near(a, 7.0 - 0.02 * (13.4 - top)) && b == 13.4 && s == 1.0,
                "{a} {b}"
            );
            let t = multiples(a, b, s);
            assert!(t[0] == 7.0 && *t.last().unwrap() == 13.0, "{t:?}");
        }
        // Flipped (y = −depth), as the renderer holds a depth axis.
        let ((a, b), _) = bracket((-13.4, -7.02), (-12.9, -7.5), 8).unwrap();
        assert!(near(a, -13.4) && near(b, -7.0 + 0.02 * 6.38), "{a} {b}");
        // A data end on a tick needs nothing beyond it.
        let ((a, b), _) = bracket((4.8, 10.3), (5.0, 10.0), 8).unwrap();
        assert_eq!((a, b), (4.8, 10.3));
    }

    #[test]
    fn steps_are_nice_and_ticks_clean() {
        assert_eq!(step(1.0, 11), Some(0.1));
        assert_eq!(step(1.0, 10), Some(0.2));
        assert_eq!(step(4000.0, 8), Some(1000.0));
        assert_eq!(multiples(0.0, 0.3, 0.1).len(), 4);
        assert_eq!(multiples(-0.2, 0.2, 0.1).len(), 5);
        assert!(multiples(0.0, f64::NAN, 0.1).is_empty());
        let (bold, light) = linear(-0.27, 0.28, 8);
        assert_eq!(bold, vec![-0.2, -0.1, 0.0, 0.1, 0.2]);
        assert!(light.len() > 20);
        let (bold, light) = log(-3.2, 0.7, 8);
        assert_eq!(bold, vec![-3.0, -2.0, -1.0, 0.0]);
        assert!(light.contains(&(2f64.log10())));
        // Less than two decades: labels all the same.
        assert!(log(-2.9, -2.1, 8).0.len() >= 2);
    }
}
