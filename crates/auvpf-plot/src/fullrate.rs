//! Full-rate min/max envelopes: every sample of a run, reduced while it runs to the points
//! the figures draw, so that sample-rate behaviour (the 1 kHz chatter of Case 2) is not
//! aliased away by the 100 Hz `trajectory.csv`.

use std::collections::BTreeMap;

use crate::catalogue::{plotted_signals, Signal};

/// Number of time buckets of an [`Envelope`]: about two per pixel column of a 1200 px
/// figure's plot area (≈ 1000 px), so every pixel column holds the extremes of its samples.
pub const ENVELOPE_BUCKETS: usize = 2000;

/// One plotted quantity of a row: a column index or a function of two.
#[derive(Debug, Clone, Copy)]
enum RowSignal {
    Col(usize),
    Alpha(usize, usize),
    Wrap(usize, usize),
    Diff(usize, usize),
    TwoSigma(usize, usize, bool),
    Abs(usize),
}

impl RowSignal {
    fn of(signal: Signal, index: &dyn Fn(&str) -> Option<usize>) -> Option<Self> {
        Some(match signal {
            Signal::Col(c) => Self::Col(index(c)?),
            Signal::Alpha => Self::Alpha(index("w")?, index("u")?),
            Signal::WrapDiff(a, b) => Self::Wrap(index(a)?, index(b)?),
            Signal::Diff(a, b) => Self::Diff(index(a)?, index(b)?),
            Signal::TwoSigma(a, v, up) => Self::TwoSigma(index(a)?, index(v)?, up),
            Signal::Abs(a) => Self::Abs(index(a)?),
        })
    }

    fn eval(self, row: &[f64]) -> f64 {
        match self {
            Self::Col(i) => row[i],
            Self::Alpha(w, u) => row[w].atan2(row[u]),
            Self::Wrap(a, b) => crate::catalogue::wrap_pi(row[a] - row[b]),
            Self::Diff(a, b) => row[a] - row[b],
            Self::TwoSigma(a, v, up) => crate::catalogue::two_sigma(row[a], row[v], up),
            Self::Abs(a) => row[a].abs(),
        }
    }
}

/// The first minimum-y and first maximum-y sample of a bucket: (sample index, x, y).
#[derive(Debug, Clone, Copy)]
struct Bucket {
    min: (u64, f64, f64),
    max: (u64, f64, f64),
}

/// One (x, y) pair of signals and its buckets.
#[derive(Debug, Clone)]
struct Pair {
    x: RowSignal,
    y: RowSignal,
    buckets: Vec<Option<Bucket>>,
}

/// The min/max envelope of every plotted signal of one run, built from every sample.
///
/// Samples are assigned to [`ENVELOPE_BUCKETS`] equal time buckets over [0, `t_end`]; each
/// bucket keeps, per signal, its first minimum and first maximum sample (in sample order).
/// That is [`decimate`](crate::decimate) with time buckets, so a figure drawn from an
/// envelope shows every peak of the full-rate signal. Rows with a non-finite time and
/// points with a non-finite coordinate are skipped.
#[derive(Debug, Clone)]
pub struct Envelope {
    t: usize,
    t_end: f64,
    pairs: BTreeMap<String, Pair>,
    rows: u64,
    /// Sample period (the first time step seen), s.
    period: Option<f64>,
    first_t: Option<f64>,
}

impl Envelope {
    /// An envelope for rows with these `columns` (must include `t`) over 0 ≤ t ≤ `t_end`
    /// s; None without a `t` column or with `t_end` not finite and positive.
    pub fn new(columns: &[&str], t_end: f64) -> Option<Self> {
        let index = |name: &str| columns.iter().position(|c| *c == name);
        let t = index("t")?;
        if !(t_end.is_finite() && t_end > 0.0) {
            return None;
        }
        let pairs = plotted_signals()
            .into_iter()
            .filter_map(|(x, y)| {
                let key = pair_key(x, y);
                let pair = Pair {
                    x: RowSignal::of(x, &index)?,
                    y: RowSignal::of(y, &index)?,
                    buckets: vec![None; ENVELOPE_BUCKETS],
                };
                Some((key, pair))
            })
            .collect();
        Some(Self {
            t,
            t_end,
            pairs,
            rows: 0,
            period: None,
            first_t: None,
        })
    }

    /// Adds one sample (a row in the column order given to [`Envelope::new`]).
    pub fn push(&mut self, row: &[f64]) {
        let t = row[self.t];
        if !t.is_finite() {
            return;
        }
        match self.first_t {
            None => self.first_t = Some(t),
            Some(t0) if self.period.is_none() => self.period = Some(t - t0),
            _ => {}
        }
        let n = ENVELOPE_BUCKETS;
        let b = ((t / self.t_end * n as f64).max(0.0) as usize).min(n - 1);
        let k = self.rows;
        self.rows += 1;
        for pair in self.pairs.values_mut() {
            let (x, y) = (pair.x.eval(row), pair.y.eval(row));
            if !(x.is_finite() && y.is_finite()) {
                continue;
            }
            let p = (k, x, y);
            match &mut pair.buckets[b] {
                Some(bk) => {
                    if y < bk.min.2 {
                        bk.min = p;
                    }
                    if y > bk.max.2 {
                        bk.max = p;
                    }
                }
                slot @ None => *slot = Some(Bucket { min: p, max: p }),
            }
        }
    }

    /// Number of samples pushed.
    pub fn samples(&self) -> u64 {
        self.rows
    }

    /// The sample period seen (the first time step), s.
    pub(crate) fn period(&self) -> Option<f64> {
        self.period
    }

    /// The envelope points of the pair (x, y) in sample order, if the run has its columns.
    pub(crate) fn points(&self, x: Signal, y: Signal) -> Option<Vec<(f64, f64)>> {
        let pair = self.pairs.get(&pair_key(x, y))?;
        let mut out = Vec::new();
        for bk in pair.buckets.iter().flatten() {
            let (a, b) = if bk.min.0 <= bk.max.0 {
                (bk.min, bk.max)
            } else {
                (bk.max, bk.min)
            };
            out.push((a.1, a.2));
            if b.0 != a.0 {
                out.push((b.1, b.2));
            }
        }
        Some(out)
    }
}

/// The key of a signal pair.
fn pair_key(x: Signal, y: Signal) -> String {
    format!("{}|{}", x.key(), y.key())
}

/// Full-rate envelopes of the runs of a run or compare directory, by run: the controller
/// (sub-directory) name of a comparison, or any name for a run directory's only run.
#[derive(Debug, Clone, Default)]
pub struct FullRate {
    runs: BTreeMap<String, Envelope>,
}

impl FullRate {
    /// No envelopes.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds the envelope of run `name`.
    pub fn insert(&mut self, name: impl Into<String>, envelope: Envelope) {
        self.runs.insert(name.into(), envelope);
    }

    /// The envelope for run `name`; a single envelope also serves a run directory whatever
    /// its name.
    pub(crate) fn get(&self, name: &str, single_run: bool) -> Option<&Envelope> {
        self.runs.get(name).or_else(|| {
            (single_run && self.runs.len() == 1)
                .then(|| self.runs.values().next())
                .flatten()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn envelope_keeps_every_peak_of_full_rate_data() {
        let cols = ["t", "z_e", "F_q", "F_q_cmd"];
        let mut env = Envelope::new(&cols, 10.0).unwrap();
        // 10 001 samples at 1 kHz: a ±1 square wave switching every sample (chatter) on
        // z_e; every 10th sample (what trajectory.csv keeps) sees only +1.
        for k in 0..=10_000u32 {
            let t = f64::from(k) * 1e-3;
            let z = if k % 2 == 0 { 1.0 } else { -1.0 };
            env.push(&[t, z, 0.0, f64::NAN]);
        }
        assert_eq!(env.samples(), 10_001);
        assert!((env.period().unwrap() - 1e-3).abs() < 1e-15);
        let pts = env.points(Signal::Col("t"), Signal::Col("z_e")).unwrap();
        assert!(pts.len() <= 2 * ENVELOPE_BUCKETS && pts.len() > ENVELOPE_BUCKETS);
        assert!(pts.iter().any(|p| p.1 == -1.0) && pts.iter().any(|p| p.1 == 1.0));
        assert!(pts.windows(2).all(|w| w[0].0 < w[1].0), "time order");
        // A column that is NaN everywhere gives no points; a missing column no pair.
        assert!(env
            .points(Signal::Col("t"), Signal::Col("F_q_cmd"))
            .unwrap()
            .is_empty());
        assert!(env.points(Signal::Col("t"), Signal::Col("d_u")).is_none());
        assert!(Envelope::new(&["x"], 10.0).is_none());
        assert!(Envelope::new(&cols, 0.0).is_none());
    }
}
