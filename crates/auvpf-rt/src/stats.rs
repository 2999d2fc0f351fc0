//! Statistics of the loop's per-tick times: nearest-rank percentiles, maximum, mean.

use serde::Serialize;

/// Statistics of a list of durations, ns.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stats {
    /// How many values.
    pub count: u64,
    /// Median (nearest rank), ns.
    pub p50_ns: i64,
    /// 99th percentile (nearest rank), ns.
    pub p99_ns: i64,
    /// Largest, ns.
    pub max_ns: i64,
    /// Smallest, ns.
    pub min_ns: i64,
    /// Mean, ns.
    pub mean_ns: f64,
}

/// The p-th percentile of sorted values by nearest rank: the value of rank ⌈p/100 · n⌉
/// (1-based, at least 1), so that at least p % of the values are at or below it and it is
/// one of them (no interpolation).
pub fn percentile(sorted: &[i64], p: f64) -> i64 {
    if sorted.is_empty() {
        return 0;
    }
    let n = sorted.len();
    let rank = ((p / 100.0) * n as f64).ceil() as usize;
    sorted[rank.clamp(1, n) - 1]
}

impl Stats {
    /// Of `values` (any order; all zero for none).
    pub fn of(values: &[i64]) -> Self {
        let mut v = values.to_vec();
        v.sort_unstable();
        let sum: f64 = v.iter().map(|&x| x as f64).sum();
        Self {
            count: v.len() as u64,
            p50_ns: percentile(&v, 50.0),
            p99_ns: percentile(&v, 99.0),
            max_ns: v.last().copied().unwrap_or(0),
            min_ns: v.first().copied().unwrap_or(0),
            mean_ns: if v.is_empty() {
                0.0
            } else {
                sum / v.len() as f64
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_by_hand() {
        // 1..=200 shuffled: rank ⌈0.5·200⌉ = 100 → 100; ⌈0.99·200⌉ = 198 → 198.
        let mut v: Vec<i64> = (1..=200).collect();
        v.reverse();
        v.swap(3, 150);
        let s = Stats::of(&v);
        assert_eq!(
            (s.count, s.p50_ns, s.p99_ns, s.max_ns, s.min_ns),
            (200, 100, 198, 200, 1)
        );
        assert_eq!(s.mean_ns, 100.5);
        // Ten values: p50 rank 5, p99 rank ⌈9.9⌉ = 10 (the maximum).
        let s = Stats::of(&[7, -3, 40, 12, 5, 9, 1000, 8, 6, 11]);
        // sorted: -3 5 6 7 8 9 11 12 40 1000
        assert_eq!(
            (s.p50_ns, s.p99_ns, s.max_ns, s.min_ns),
            (8, 1000, 1000, -3)
        );
        assert_eq!(s.mean_ns, 109.5);
        // One value is every percentile; none gives zeros.
        let s = Stats::of(&[42]);
        assert_eq!((s.p50_ns, s.p99_ns, s.max_ns), (42, 42, 42));
        assert_eq!(Stats::of(&[]).count, 0);
        assert_eq!(percentile(&[1, 2, 3, 4], 0.0), 1);
        assert_eq!(percentile(&[1, 2, 3, 4], 25.0), 1);
        assert_eq!(percentile(&[1, 2, 3, 4], 25.1), 2);
    }
}
