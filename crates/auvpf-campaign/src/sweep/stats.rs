//! `stats.json` and `stats.md`: per metric and controller count, mean, sd, min, p5, p50,
//! p95, max over the runs with status `ok`, the failed-run count and the worst run.
//!
//! Both the sweep and `merge` compute them from `runs.csv` (whose floats round-trip
//! exactly), in index order, so the sharded and unsharded results are byte-identical.
//!
//! Memory does not grow with the number of runs: [`Stats::from_file`] keeps the metric
//! values in memory only up to [`IN_MEMORY_VALUES`]; beyond that it reads the file again,
//! once for the standard deviations and a few times to find the exact order statistics
//! the percentiles need by radix selection on the values' bits (8 bits per pass, or one
//! pass collecting the few candidates left). Both ways give the same bits: the sums run
//! in file order either way and the order statistics are exact.

use super::csv::Layout;
use super::plan::Plan;
use serde::de::{MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::collections::BTreeMap;
use std::io::{BufRead, BufReader};
use std::path::Path;

/// Metric values (all groups together) that [`Stats::from_file`] keeps in memory; past
/// this it switches to reading the file again (2 MiB of values).
pub const IN_MEMORY_VALUES: usize = 1 << 18;

/// A JSON object that keeps its keys in the given order (metric columns, varied keys).
#[derive(Debug, Clone, PartialEq)]
pub struct Ordered<V>(pub Vec<(String, V)>);

impl<V> Ordered<V> {
    /// The value of `key`.
    pub fn get(&self, key: &str) -> Option<&V> {
        self.0.iter().find(|(k, _)| k == key).map(|(_, v)| v)
    }
}

impl<V: Serialize> Serialize for Ordered<V> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

impl<'de, V: Deserialize<'de>> Deserialize<'de> for Ordered<V> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V2<V>(std::marker::PhantomData<V>);
        impl<'de, V: Deserialize<'de>> Visitor<'de> for V2<V> {
            type Value = Ordered<V>;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("an object")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut a: A) -> Result<Self::Value, A::Error> {
                let mut out = Vec::new();
                while let Some(entry) = a.next_entry()? {
                    out.push(entry);
                }
                Ok(Ordered(out))
            }
        }
        d.deserialize_map(V2(std::marker::PhantomData))
    }
}

/// The metric that ranks runs for "worst run".
pub const WORST_BY: &str = "z_e.steady_max_abs";
/// Used instead when the steady-state window is empty (duration ≤ `steady_after`).
pub const WORST_FALLBACK: &str = "z_e.max_abs";
/// The percentile definition, as written into the outputs.
pub const PERCENTILES: &str = "linear interpolation between order statistics (Hyndman & Fan \
type 7, the default of R and NumPy): for n sorted values x[0..n-1] and p in [0, 1], h = (n-1)p, \
P = x[floor h] + (h - floor h)(x[floor h + 1] - x[floor h])";
/// The standard deviation definition.
pub const SD: &str = "sample standard deviation (divisor n-1); null for n < 2";

/// Statistics of one metric over the ok runs of a group (finite values only).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MetricStats {
    /// Number of finite values.
    pub count: u64,
    /// Arithmetic mean.
    pub mean: f64,
    /// Sample standard deviation (n − 1); None for n < 2.
    pub sd: Option<f64>,
    /// Smallest value.
    pub min: f64,
    /// 5th percentile (type 7).
    pub p5: f64,
    /// Median (type 7).
    pub p50: f64,
    /// 95th percentile (type 7).
    pub p95: f64,
    /// Largest value.
    pub max: f64,
}

/// Percentile `p` ∈ [0, 1] of ascending `sorted` (non-empty) by linear interpolation (type 7).
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    let n = sorted.len();
    if n == 0 {
        return f64::NAN;
    }
    let h = (n - 1) as f64 * p.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    match sorted.get(lo + 1) {
        Some(next) => sorted[lo] + (h - lo as f64) * (next - sorted[lo]),
        None => sorted[n - 1],
    }
}

/// [`percentile`] of `n` sorted values given by their order statistics `at(rank)`.
fn percentile_by(n: u64, p: f64, at: &dyn Fn(u64) -> f64) -> f64 {
    let h = (n - 1) as f64 * p.clamp(0.0, 1.0);
    let lo = h.floor() as u64;
    if lo + 1 < n {
        let x = at(lo);
        x + (h - lo as f64) * (at(lo + 1) - x)
    } else {
        at(n - 1)
    }
}

/// The ranks [`percentile_by`] reads for `n` values.
fn percentile_ranks(n: u64) -> Vec<u64> {
    let mut r: Vec<u64> = [0.05, 0.5, 0.95]
        .iter()
        .flat_map(|p| {
            let lo = ((n - 1) as f64 * p).floor() as u64;
            [lo, (lo + 1).min(n - 1)]
        })
        .collect();
    r.sort_unstable();
    r.dedup();
    r
}

/// Statistics of the finite values of `values`; None if there are none.
pub fn summarize(values: &[f64]) -> Option<MetricStats> {
    let mut x: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    if x.is_empty() {
        return None;
    }
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let sd = (x.len() > 1)
        .then(|| (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt());
    x.sort_by(f64::total_cmp);
    Some(MetricStats {
        count: x.len() as u64,
        mean,
        sd,
        min: x[0],
        p5: percentile(&x, 0.05),
        p50: percentile(&x, 0.5),
        p95: percentile(&x, 0.95),
        max: x[x.len() - 1],
    })
}

/// The worst run of a group: the first failed run if any failed, else the largest
/// `z_e.steady_max_abs` (`z_e.max_abs` when the steady window is empty; first index on ties).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorstRun {
    /// Run index.
    pub index: u64,
    /// `ok` or `failed`.
    pub status: String,
    /// Failure reason.
    pub error: Option<String>,
    /// The metric it was ranked by (absent for a failed run).
    pub by: Option<String>,
    /// Its value of that metric.
    pub value: Option<f64>,
    /// Controller, with `--controllers`.
    pub controller: Option<String>,
    /// Varied key → value of this run, in `--vary` order.
    pub parameters: Ordered<serde_json::Value>,
    /// A shell command that re-runs it alone.
    pub command: String,
}

/// Statistics of one controller (or of all runs without `--controllers`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GroupStats {
    /// Controller machine name; None = all runs.
    pub controller: Option<String>,
    /// Runs in the group.
    pub runs: u64,
    /// Runs with status ok.
    pub ok: u64,
    /// Failed runs.
    pub failed: u64,
    /// Per metric, in `runs.csv` column order (metrics no ok run has are left out).
    pub metrics: Ordered<MetricStats>,
    /// The worst run.
    pub worst: Option<WorstRun>,
}

/// Contents of `stats.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Stats {
    /// Scenario name.
    pub scenario: String,
    /// `K/M` for a shard directory.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<String>,
    /// Runs in this directory.
    pub runs: u64,
    /// Runs with status ok.
    pub ok: u64,
    /// Failed runs.
    pub failed: u64,
    /// How percentiles are defined.
    pub percentiles: String,
    /// How sd is defined.
    pub sd: String,
    /// The ranking metric of the worst run.
    pub worst_by: String,
    /// One entry per controller (in `--controllers` order), or one for all runs.
    pub groups: Vec<GroupStats>,
}

#[derive(Debug, Clone, Copy)]
struct Candidate {
    index: u64,
    failed: bool,
    score: f64,
    by: Option<&'static str>,
}

impl Candidate {
    fn worse_than(&self, other: &Candidate) -> bool {
        match (self.failed, other.failed) {
            (true, false) => true,
            (false, false) => {
                self.score > other.score || other.score.is_nan() && !self.score.is_nan()
            }
            _ => false,
        }
    }
}

/// Running count, sum (in file order, as `Iterator::sum` adds), min and max of the finite
/// values of one metric.
#[derive(Debug, Clone, Copy)]
struct Moments {
    count: u64,
    sum: f64,
    min: f64,
    max: f64,
}

impl Default for Moments {
    fn default() -> Self {
        Self {
            count: 0,
            sum: -0.0,
            min: f64::NAN,
            max: f64::NAN,
        }
    }
}

impl Moments {
    fn push(&mut self, v: f64) {
        if !v.is_finite() {
            return;
        }
        if self.count == 0 {
            (self.min, self.max) = (v, v);
        } else {
            if v.total_cmp(&self.min).is_lt() {
                self.min = v;
            }
            if v.total_cmp(&self.max).is_gt() {
                self.max = v;
            }
        }
        self.count += 1;
        self.sum += v;
    }
}

#[derive(Debug, Default)]
struct GroupAcc {
    runs: u64,
    failed: u64,
    /// Every value (while the collector keeps values in memory).
    values: Vec<Vec<f64>>,
    moments: Vec<Moments>,
    errors: BTreeMap<u64, String>,
    worst: Option<Candidate>,
}

/// Reads `runs.csv` and accumulates per group.
struct Collector<'p> {
    plan: &'p Plan,
    layout: Layout,
    groups: Vec<GroupAcc>,
    rank: (Option<usize>, Option<usize>),
    /// Values kept in memory, or None once past the limit.
    kept: Option<usize>,
    limit: usize,
}

impl<'p> Collector<'p> {
    fn new(plan: &'p Plan) -> Self {
        let layout = Layout::of(plan);
        let n = plan.controllers().len().max(1);
        let pos = |name: &str| layout.metrics.iter().position(|m| m == name);
        let rank = (pos(WORST_BY), pos(WORST_FALLBACK));
        let groups = (0..n)
            .map(|_| GroupAcc {
                values: vec![Vec::new(); layout.metrics.len()],
                moments: vec![Moments::default(); layout.metrics.len()],
                ..GroupAcc::default()
            })
            .collect();
        Self {
            plan,
            layout,
            groups,
            rank,
            kept: Some(0),
            limit: usize::MAX,
        }
    }

    /// The group of a row.
    fn group_of(&self, controller: Option<&str>) -> Result<usize, String> {
        match controller {
            None => Ok(0),
            Some(name) => self
                .plan
                .controllers()
                .iter()
                .position(|c| c.name() == name)
                .ok_or_else(|| format!("unknown controller `{name}`")),
        }
    }

    fn push(&mut self, line: &str) -> Result<(), String> {
        let row = self.layout.parse(line)?;
        let g = self.group_of(row.controller)?;
        let (pick, fallback) = self.rank;
        let at = |i: Option<usize>| i.map_or(f64::NAN, |i| row.metrics[i]);
        let (score, by) = if at(pick).is_nan() {
            (at(fallback), Some(WORST_FALLBACK))
        } else {
            (at(pick), Some(WORST_BY))
        };
        let acc = &mut self.groups[g];
        acc.runs += 1;
        let cand = Candidate {
            index: row.index,
            failed: !row.ok,
            score,
            by: if row.ok { by } else { None },
        };
        if row.ok {
            for (m, v) in acc.moments.iter_mut().zip(&row.metrics) {
                m.push(*v);
            }
        } else {
            acc.failed += 1;
            if acc.errors.is_empty() {
                acc.errors.insert(row.index, row.error.to_string());
            }
        }
        if acc.worst.is_none_or(|w| cand.worse_than(&w)) {
            acc.worst = Some(cand);
        }
        if let (true, Some(kept)) = (row.ok, self.kept) {
            if kept + row.metrics.len() > self.limit {
                // Past the limit: drop the values, finish from the file.
                self.kept = None;
                for acc in &mut self.groups {
                    acc.values = Vec::new();
                }
            } else {
                self.kept = Some(kept + row.metrics.len());
                for (dst, v) in self.groups[g].values.iter_mut().zip(&row.metrics) {
                    dst.push(*v);
                }
            }
        }
        Ok(())
    }

    fn group(
        &self,
        g: usize,
        acc: &GroupAcc,
        streamed: Option<&[Option<MetricStats>]>,
    ) -> GroupStats {
        let metrics = Ordered(
            self.layout
                .metrics
                .iter()
                .enumerate()
                .filter_map(|(i, name)| {
                    let s = match streamed {
                        Some(st) => st[i].clone(),
                        None => summarize(&acc.values[i]),
                    };
                    s.map(|s| (name.clone(), s))
                })
                .collect(),
        );
        GroupStats {
            controller: self.plan.controllers().get(g).map(|c| c.name().to_string()),
            runs: acc.runs,
            ok: acc.runs - acc.failed,
            failed: acc.failed,
            metrics,
            worst: acc.worst.map(|w| self.worst(w, acc)),
        }
    }

    fn worst(&self, w: Candidate, acc: &GroupAcc) -> WorstRun {
        let p = self.plan.params(w.index);
        let parameters = Ordered(
            self.plan
                .keys()
                .iter()
                .zip(&p.values)
                .map(|(k, v)| (k.clone(), json_value(v)))
                .collect(),
        );
        WorstRun {
            index: w.index,
            status: if w.failed { "failed" } else { "ok" }.into(),
            error: acc.errors.get(&w.index).cloned(),
            by: w.by.map(str::to_string),
            value: w.by.map(|_| w.score).filter(|v| !v.is_nan()),
            controller: p.controller.map(|c| c.name().to_string()),
            parameters,
            command: self.plan.command(&p),
        }
    }

    fn finish(self, streamed: Option<Vec<Vec<Option<MetricStats>>>>) -> Stats {
        let groups: Vec<GroupStats> = self
            .groups
            .iter()
            .enumerate()
            .map(|(g, acc)| self.group(g, acc, streamed.as_ref().map(|s| s[g].as_slice())))
            .collect();
        let (runs, failed) = groups
            .iter()
            .fold((0, 0), |(r, f), g| (r + g.runs, f + g.failed));
        Stats {
            scenario: self.plan.def().name.clone(),
            shard: self.plan.def().shard.map(|s| s.to_string()),
            runs,
            ok: runs - failed,
            failed,
            percentiles: PERCENTILES.into(),
            sd: SD.into(),
            worst_by: format!("{WORST_BY} (or {WORST_FALLBACK} if the steady window is empty); failed runs are worst"),
            groups,
        }
    }
}

/// Calls `f` on every row of the CSV file at `path` after checking its header; errors name
/// the line.
fn for_each_row(
    path: &Path,
    header: &str,
    f: &mut dyn FnMut(&str) -> Result<(), String>,
) -> Result<(), String> {
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let mut lines = BufReader::with_capacity(1 << 16, file).lines();
    match lines.next() {
        Some(Ok(h)) if h == header => {}
        Some(Ok(h)) => return Err(format!("header `{h}` differs from the expected `{header}`")),
        Some(Err(e)) => return Err(e.to_string()),
        None => return Err("empty file".into()),
    }
    for (n, line) in lines.enumerate() {
        let line = line.map_err(|e| e.to_string())?;
        f(&line).map_err(|e| format!("line {}: {e}", n + 2))?;
    }
    Ok(())
}

/// The bits of `v` as an unsigned key whose order is `f64::total_cmp`'s.
fn order_key(v: f64) -> u64 {
    let b = v.to_bits();
    if b >> 63 == 1 {
        !b
    } else {
        b | (1 << 63)
    }
}

/// The float of an [`order_key`].
fn from_order_key(k: u64) -> f64 {
    f64::from_bits(if k >> 63 == 1 { k & !(1 << 63) } else { !k })
}

/// Buckets left at or below this many values are collected and sorted in one pass.
const COLLECT: u64 = 4096;

/// The search for the value of one rank among one metric's finite values.
#[derive(Debug, Clone)]
struct Select {
    group: usize,
    metric: usize,
    /// The rank (0-based, ascending) whose value is sought.
    rank_sought: u64,
    /// The rank still sought among the values with this key prefix.
    rank: u64,
    /// The key bits fixed so far (the high `bits` bits).
    prefix: u64,
    bits: u32,
    /// Values with the prefix (for deciding when to collect).
    candidates: u64,
    /// Next pass: histogram of the next 8 bits, or collect the candidates.
    hist: Vec<u64>,
    collected: Option<Vec<f64>>,
    found: Option<f64>,
}

impl Select {
    fn matches(&self, key: u64) -> bool {
        self.bits == 0 || key >> (64 - self.bits) == self.prefix
    }

    fn see(&mut self, v: f64) {
        let key = order_key(v);
        if !self.matches(key) {
            return;
        }
        match &mut self.collected {
            Some(c) => c.push(v),
            None => self.hist[((key >> (56 - self.bits)) & 0xff) as usize] += 1,
        }
    }

    /// After a pass: narrow down (or finish).
    fn settle(&mut self) {
        if let Some(mut c) = self.collected.take() {
            c.sort_by(f64::total_cmp);
            self.found = Some(c[self.rank as usize]);
            return;
        }
        let mut below = 0;
        for (digit, &n) in self.hist.iter().enumerate() {
            if self.rank < below + n {
                self.prefix = (self.prefix << 8) | digit as u64;
                self.bits += 8;
                self.rank -= below;
                self.candidates = n;
                break;
            }
            below += n;
        }
        self.hist.iter_mut().for_each(|h| *h = 0);
        if self.bits == 64 {
            self.found = Some(from_order_key(self.prefix));
        } else if self.candidates <= COLLECT {
            self.collected = Some(Vec::new());
        }
    }
}

/// Means, standard deviations and exact percentiles from further passes over the file,
/// given the counts, sums, minima and maxima of the first pass.
fn stream_stats(
    c: &Collector<'_>,
    path: &Path,
    header: &str,
) -> Result<Vec<Vec<Option<MetricStats>>>, String> {
    let metrics = c.layout.metrics.len();
    let means: Vec<Vec<f64>> = c
        .groups
        .iter()
        .map(|g| g.moments.iter().map(|m| m.sum / m.count as f64).collect())
        .collect();
    let mut squares: Vec<Vec<f64>> = vec![vec![-0.0; metrics]; c.groups.len()];
    let mut selects: Vec<Select> = Vec::new();
    for (g, acc) in c.groups.iter().enumerate() {
        for (m, mo) in acc.moments.iter().enumerate() {
            if mo.count == 0 {
                continue;
            }
            for rank in percentile_ranks(mo.count) {
                selects.push(Select {
                    group: g,
                    metric: m,
                    rank_sought: rank,
                    rank,
                    prefix: 0,
                    bits: 0,
                    candidates: mo.count,
                    hist: vec![0; 256],
                    collected: (mo.count <= COLLECT).then(Vec::new),
                    found: None,
                });
            }
        }
    }
    let mut first_pass = true;
    loop {
        let open: Vec<usize> = (0..selects.len())
            .filter(|&i| selects[i].found.is_none())
            .collect();
        if open.is_empty() && !first_pass {
            break;
        }
        let mut by_metric: Vec<Vec<Vec<usize>>> = vec![vec![Vec::new(); metrics]; c.groups.len()];
        for &i in &open {
            by_metric[selects[i].group][selects[i].metric].push(i);
        }
        for_each_row(path, header, &mut |line| {
            let row = c.layout.parse(line)?;
            if !row.ok {
                return Ok(());
            }
            let g = c.group_of(row.controller)?;
            for (m, &v) in row.metrics.iter().enumerate() {
                if !v.is_finite() {
                    continue;
                }
                if first_pass {
                    squares[g][m] += (v - means[g][m]).powi(2);
                }
                for &i in &by_metric[g][m] {
                    selects[i].see(v);
                }
            }
            Ok(())
        })?;
        first_pass = false;
        for &i in &open {
            selects[i].settle();
        }
    }
    let mut out = vec![vec![None; metrics]; c.groups.len()];
    for (g, acc) in c.groups.iter().enumerate() {
        for (m, mo) in acc.moments.iter().enumerate() {
            if mo.count == 0 {
                continue;
            }
            let at = |rank: u64| {
                selects
                    .iter()
                    .find(|s| s.group == g && s.metric == m && s.rank_sought == rank)
                    .and_then(|s| s.found)
                    .unwrap_or(f64::NAN)
            };
            let n = mo.count as f64;
            out[g][m] = Some(MetricStats {
                count: mo.count,
                mean: means[g][m],
                sd: (mo.count > 1).then(|| (squares[g][m] / (n - 1.0)).sqrt()),
                min: mo.min,
                p5: percentile_by(mo.count, 0.05, &at),
                p50: percentile_by(mo.count, 0.5, &at),
                p95: percentile_by(mo.count, 0.95, &at),
                max: mo.max,
            });
        }
    }
    Ok(out)
}

fn json_value(v: &toml::Value) -> serde_json::Value {
    match v {
        toml::Value::Float(f) => serde_json::Number::from_f64(*f)
            .map_or(serde_json::Value::Null, serde_json::Value::Number),
        toml::Value::Integer(i) => (*i).into(),
        toml::Value::Boolean(b) => (*b).into(),
        toml::Value::String(s) => s.clone().into(),
        other => other.to_string().into(),
    }
}

impl Stats {
    /// Reads a plan's `runs.csv` (header and rows; any row order) and computes the stats.
    /// `Err` names the line that cannot be read.
    pub fn from_csv<R: BufRead>(plan: &Plan, reader: R) -> Result<Stats, String> {
        let mut c = Collector::new(plan);
        let header = c.layout.header(plan);
        let mut lines = reader.lines();
        match lines.next() {
            Some(Ok(h)) if h == header => {}
            Some(Ok(h)) => {
                return Err(format!("header `{h}` differs from the expected `{header}`"))
            }
            Some(Err(e)) => return Err(e.to_string()),
            None => return Err("empty file".into()),
        }
        for (n, line) in lines.enumerate() {
            let line = line.map_err(|e| e.to_string())?;
            c.push(&line).map_err(|e| format!("line {}: {e}", n + 2))?;
        }
        Ok(c.finish(None))
    }

    /// Reads a plan's `runs.csv` at `path` and computes the stats in memory that does not
    /// grow with the number of rows (see the module documentation). The result is the
    /// same as [`Stats::from_csv`]'s, bit for bit.
    pub fn from_file(plan: &Plan, path: &Path) -> Result<Stats, String> {
        Self::from_file_with_limit(plan, path, IN_MEMORY_VALUES)
    }

    /// [`Stats::from_file`] keeping at most `limit` values in memory (tests use 0 to force
    /// the streaming path).
    pub fn from_file_with_limit(plan: &Plan, path: &Path, limit: usize) -> Result<Stats, String> {
        let mut c = Collector::new(plan);
        c.limit = limit;
        let header = c.layout.header(plan);
        for_each_row(path, &header, &mut |line| c.push(line))?;
        if c.kept.is_some() {
            return Ok(c.finish(None));
        }
        let streamed = stream_stats(&c, path, &header)?;
        Ok(c.finish(Some(streamed)))
    }

    /// `stats.json` text.
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).unwrap_or_default();
        s.push('\n');
        s
    }

    /// `stats.md` text.
    pub fn to_markdown(&self) -> String {
        let shard = self
            .shard
            .as_ref()
            .map_or(String::new(), |s| format!(" (shard {s})"));
        let mut md = format!(
            "# Sweep of `{}`{shard}\n\n{} runs: {} ok, {} failed.\n\n\
             Statistics over the runs with status `ok`. Percentiles: {PERCENTILES}. sd: {SD}.\n",
            self.scenario, self.runs, self.ok, self.failed
        );
        for g in &self.groups {
            md += &group_markdown(g);
        }
        md
    }
}

fn sci(v: f64) -> String {
    format!("{v:.4e}")
}

fn group_markdown(g: &GroupStats) -> String {
    let title = g
        .controller
        .as_ref()
        .map_or("All runs".to_string(), |c| format!("Controller `{c}`"));
    let mut md = format!(
        "\n## {title}\n\n{} runs: {} ok, {} failed.\n\n\
         | metric | count | mean | sd | min | p5 | p50 | p95 | max |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|---:|\n",
        g.runs, g.ok, g.failed
    );
    for (name, m) in &g.metrics.0 {
        md += &format!(
            "| {name} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            m.count,
            sci(m.mean),
            m.sd.map_or("-".into(), sci),
            sci(m.min),
            sci(m.p5),
            sci(m.p50),
            sci(m.p95),
            sci(m.max)
        );
    }
    if let Some(w) = &g.worst {
        md += &worst_markdown(w);
    }
    md
}

fn worst_markdown(w: &WorstRun) -> String {
    let how = match (&w.by, w.value, &w.error) {
        (Some(by), Some(v), _) => format!("largest {by} = {}", sci(v)),
        (_, _, Some(e)) => format!("failed: {e}"),
        _ => "failed".into(),
    };
    let mut md = format!("\nWorst run: index {} ({how}).\n", w.index);
    for (k, v) in &w.parameters.0 {
        md += &format!("- `{k}` = {v}\n");
    }
    md += &format!("\nRe-run it alone:\n\n```sh\n{}\n```\n", w.command);
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn type7_percentiles() {
        let x = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(percentile(&x, 0.5), 3.0);
        assert_eq!(percentile(&x, 0.0), 1.0);
        assert_eq!(percentile(&x, 1.0), 5.0);
        // h = 4·0.05 = 0.2 → 1 + 0.2·1
        assert!((percentile(&x, 0.05) - 1.2).abs() < 1e-15);
        assert!((percentile(&x, 0.95) - 4.8).abs() < 1e-15);
        assert_eq!(percentile(&[7.0], 0.95), 7.0);
    }

    #[test]
    fn order_keys_sort_as_total_cmp() {
        let mut v = vec![
            3.5,
            -0.0,
            0.0,
            -1e300,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            1e-320,
            -7.25,
            f64::MAX,
        ];
        for x in &v {
            assert_eq!(from_order_key(order_key(*x)).to_bits(), x.to_bits());
        }
        let mut by_key = v.clone();
        by_key.sort_by_key(|x| order_key(*x));
        v.sort_by(f64::total_cmp);
        assert_eq!(
            by_key.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            v.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
        );
    }

    #[test]
    fn percentile_ranks_cover_what_percentile_reads() {
        for n in 1..200u64 {
            let sorted: Vec<f64> = (0..n).map(|i| (i * i) as f64).collect();
            let ranks = percentile_ranks(n);
            let at = |r: u64| {
                assert!(ranks.contains(&r), "n = {n}: rank {r} not selected");
                sorted[r as usize]
            };
            for p in [0.05, 0.5, 0.95] {
                assert_eq!(percentile_by(n, p, &at), percentile(&sorted, p));
            }
        }
    }

    #[test]
    fn summary_skips_nan_and_uses_n_minus_1() {
        let s = summarize(&[2.0, f64::NAN, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]).unwrap();
        assert_eq!(s.count, 8);
        assert_eq!(s.mean, 5.0);
        assert!((s.sd.unwrap() - (32.0f64 / 7.0).sqrt()).abs() < 1e-12);
        assert_eq!((s.min, s.max), (2.0, 9.0));
        assert!(summarize(&[f64::NAN]).is_none());
        assert_eq!(summarize(&[1.0]).unwrap().sd, None);
    }
}
