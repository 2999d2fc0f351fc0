//! Deterministic decimation of long series for drawing.

/// Default upper bound on the number of points drawn per series.
pub const DEFAULT_MAX_POINTS: usize = 2000;

/// Reduces the series `(xs[i], ys[i])` to at most `max_points` points for drawing.
///
/// Points whose x or y is not finite are dropped first (the line then joins across them).
/// If at most `max_points` finite points remain they are returned unchanged. Otherwise the
/// points are split into `max_points / 2` contiguous buckets of (almost) equal size — bucket
/// `b` holds indices `b·n/B .. (b+1)·n/B` — and each bucket contributes its minimum-y and its
/// maximum-y point (the first occurrence of each), in their original order; a bucket whose
/// minimum and maximum are the same point contributes it once. This min/max envelope keeps
/// peaks and spikes visible, is deterministic, and keeps the input order (so x stays monotone
/// when it was). With `max_points < 2` the result is the first finite point (or nothing for 0).
///
/// Only the shorter of the two slices is read if their lengths differ.
pub fn decimate(xs: &[f64], ys: &[f64], max_points: usize) -> Vec<(f64, f64)> {
    let pts: Vec<(f64, f64)> = xs
        .iter()
        .zip(ys)
        .map(|(&x, &y)| (x, y))
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect();
    if pts.len() <= max_points {
        return pts;
    }
    if max_points < 2 {
        return pts.into_iter().take(max_points).collect();
    }
    let n = pts.len();
    let buckets = max_points / 2;
    let mut out = Vec::with_capacity(2 * buckets);
    for b in 0..buckets {
        let (lo, hi) = (b * n / buckets, (b + 1) * n / buckets);
        let (i_min, i_max) = extremes(&pts[lo..hi]);
        let (first, second) = (i_min.min(i_max), i_min.max(i_max));
        out.push(pts[lo + first]);
        if second != first {
            out.push(pts[lo + second]);
        }
    }
    out
}

/// Indices of the first minimum-y and first maximum-y point of a non-empty slice.
fn extremes(pts: &[(f64, f64)]) -> (usize, usize) {
    let (mut i_min, mut i_max) = (0, 0);
    for (i, p) in pts.iter().enumerate() {
        if p.1 < pts[i_min].1 {
            i_min = i;
        }
        if p.1 > pts[i_max].1 {
            i_max = i;
        }
    }
    (i_min, i_max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_series_is_unchanged() {
        let xs = [0.0, 1.0, 2.0];
        let ys = [1.0, f64::NAN, 3.0];
        assert_eq!(decimate(&xs, &ys, 10), vec![(0.0, 1.0), (2.0, 3.0)]);
    }

    #[test]
    fn long_series_keeps_envelope_and_order() {
        let n = 10_001;
        let xs: Vec<f64> = (0..n).map(|i| i as f64 * 0.01).collect();
        let mut ys: Vec<f64> = xs.iter().map(|t| t.sin()).collect();
        ys[5000] = 50.0; // a spike must survive
        let d = decimate(&xs, &ys, 2000);
        assert_eq!(d.len(), 2000);
        assert!(d.windows(2).all(|w| w[0].0 < w[1].0));
        assert!(d.iter().any(|p| p.1 == 50.0));
        assert_eq!(d, decimate(&xs, &ys, 2000));
    }

    #[test]
    fn constant_series_gives_one_point_per_bucket() {
        let xs: Vec<f64> = (0..100).map(f64::from).collect();
        let ys = vec![1.0; 100];
        assert_eq!(decimate(&xs, &ys, 10).len(), 5);
        assert_eq!(decimate(&xs, &ys, 1), vec![(0.0, 1.0)]);
        assert!(decimate(&xs, &ys, 0).is_empty());
    }
}
