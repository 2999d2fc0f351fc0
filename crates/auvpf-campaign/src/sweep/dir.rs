//! The sweep directory: its file names, its definition (`sweep.toml`), and its
//! finalisation into `runs.csv` and the statistics; shared by [`super::run_sweep`] and
//! [`super::merge()`].

use super::columnar;
use super::error::SweepError;
use super::plan::{Plan, SweepDef};
use super::stats::Stats;
use crate::integrity::{verify_dir, DirState, DirWriter};
use auvpf_sim::ScenarioError;
use std::fs;
use std::path::{Path, PathBuf};

/// What a finished sweep (or merge) wrote.
#[derive(Debug, Clone)]
pub struct SweepReport {
    /// The output directory.
    pub dir: PathBuf,
    /// The statistics written to `stats.json`.
    pub stats: Stats,
    /// Runs taken over from an interrupted sweep (`--resume`) rather than computed.
    pub resumed: u64,
}

/// The rows of an unfinished sweep, appended batch by batch; kept on interruption and on
/// I/O errors so that `--resume` continues from them.
pub const PARTIAL_CSV: &str = ".partial.runs.csv";
/// The definition of the unfinished sweep, written before its first row.
pub const PARTIAL_DEF: &str = ".partial.sweep.toml";

/// The first dotted key at which two definitions differ, as `` `key` differs (a vs b) ``.
pub(crate) fn def_difference(a: &SweepDef, b: &SweepDef) -> Option<String> {
    let a = toml::Value::try_from(a).ok()?;
    let b = toml::Value::try_from(b).ok()?;
    first_difference(&a, &b, "")
}

/// The first dotted key (in sorted key order, so the answer does not depend on how the
/// tables were built) at which two TOML values differ, with both values.
pub(crate) fn first_difference(a: &toml::Value, b: &toml::Value, prefix: &str) -> Option<String> {
    let join = |k: &str| {
        if prefix.is_empty() {
            k.to_string()
        } else {
            format!("{prefix}.{k}")
        }
    };
    match (a, b) {
        (toml::Value::Table(x), toml::Value::Table(y)) => {
            let keys: std::collections::BTreeSet<&String> = x.keys().chain(y.keys()).collect();
            for k in keys {
                match (x.get(k), y.get(k)) {
                    (Some(p), Some(q)) => {
                        if let Some(d) = first_difference(p, q, &join(k)) {
                            return Some(d);
                        }
                    }
                    (p, q) => return Some(describe(&join(k), p, q)),
                }
            }
            None
        }
        _ if a == b => None,
        _ => Some(describe(prefix, Some(a), Some(b))),
    }
}

fn describe(key: &str, a: Option<&toml::Value>, b: Option<&toml::Value>) -> String {
    let show = |v: Option<&toml::Value>| v.map_or("(absent)".to_string(), |v| v.to_string());
    format!("`{key}` differs ({} vs {})", show(a), show(b))
}

pub(crate) fn corrupt(path: &Path, reason: impl Into<String>) -> SweepError {
    SweepError::Corrupt {
        path: path.to_path_buf(),
        reason: reason.into(),
    }
}

/// Computes the stats from the finished rows at `rows` (inside the directory), writes
/// `stats.json`, `stats.md`, `sweep.toml` (and `runs.parquet`), then moves the rows into
/// place as `runs.csv`; the caller commits.
pub(crate) fn finalize(
    plan: &Plan,
    unit: &mut DirWriter,
    rows: &Path,
    parquet: bool,
) -> Result<Stats, SweepError> {
    let stats = Stats::from_file(plan, rows).map_err(|reason| corrupt(rows, reason))?;
    unit.write("stats.json", stats.to_json().as_bytes())?;
    unit.write("stats.md", stats.to_markdown().as_bytes())?;
    unit.write("sweep.toml", sweep_toml(plan.def())?.as_bytes())?;
    if parquet {
        columnar::write_parquet(plan, rows, unit)?;
    }
    unit.rename_into_place(rows, "runs.csv")?;
    Ok(stats)
}

/// Refuses a shard or sweep directory that is incomplete or mixed (see
/// [`crate::integrity`]); an unmanaged directory (no manifest) is taken as it is.
pub fn check_sweep_dir(dir: &Path) -> Result<(), SweepError> {
    let state = verify_dir(dir).map_err(|e| SweepError::Merge(e.to_string()))?;
    if let DirState::Complete(m) = state {
        for file in ["runs.csv", "sweep.toml"] {
            if !m.files.iter().any(|f| f.path == file) {
                return Err(SweepError::Merge(format!(
                    "{}: not a sweep directory: its manifest.json does not list {file}",
                    dir.display()
                )));
            }
        }
    }
    Ok(())
}

/// The text of `sweep.toml`.
pub fn sweep_toml(def: &SweepDef) -> Result<String, SweepError> {
    let body = toml::to_string(def).map_err(|e| ScenarioError::invalid("", e.to_string()))?;
    Ok(format!(
        "# auvpf sweep definition; `auvpf merge` requires it to be equal across shards (but `shard`).\n{body}"
    ))
}

/// Reads a directory's `sweep.toml`.
pub fn read_def(dir: &Path) -> Result<SweepDef, SweepError> {
    let path = dir.join("sweep.toml");
    let corrupt = |reason: String| SweepError::Corrupt {
        path: path.clone(),
        reason,
    };
    let text = fs::read_to_string(&path).map_err(|e| corrupt(e.to_string()))?;
    toml::from_str(&text).map_err(|e| corrupt(e.to_string()))
}
