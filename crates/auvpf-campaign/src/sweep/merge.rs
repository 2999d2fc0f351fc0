//! `auvpf merge`: shard directories of one sweep → the unsharded result, byte for byte.

use super::csv::{row_index, Layout};
use super::dir::{
    check_sweep_dir, finalize, first_difference, read_def, sweep_toml, SweepReport, PARTIAL_CSV,
};
use super::error::SweepError;
use super::plan::{Plan, SweepDef};
use crate::integrity::{self, DirWriter};
use crate::output::OutputError;
use std::collections::BTreeMap;
use std::fs;
use std::io::{BufRead, BufReader, BufWriter, Lines, Write};
use std::path::{Path, PathBuf};

type Reader = Lines<BufReader<fs::File>>;

fn without_shard(def: &SweepDef) -> SweepDef {
    SweepDef {
        shard: None,
        ..def.clone()
    }
}

/// Checks that `defs` are shards of one sweep covering every shard exactly once; returns
/// the shard directories ordered by shard index.
fn check_shards<'a>(dirs: &'a [PathBuf], defs: &[SweepDef]) -> Result<Vec<&'a Path>, SweepError> {
    let first = without_shard(&defs[0]);
    let first_text = sweep_toml(&first)?;
    for (dir, def) in dirs.iter().zip(defs).skip(1) {
        if sweep_toml(&without_shard(def))? != first_text {
            let a = toml::Value::try_from(&first).ok();
            let b = toml::Value::try_from(without_shard(def)).ok();
            let what = a
                .zip(b)
                .and_then(|(a, b)| first_difference(&a, &b, ""))
                .unwrap_or_else(|| "the definitions differ".into());
            return Err(SweepError::Merge(format!(
                "{} and {} are not shards of the same sweep: {what}",
                dirs[0].display(),
                dir.display()
            )));
        }
    }
    let mut count = None;
    let mut by_index: BTreeMap<u64, &Path> = BTreeMap::new();
    for (dir, def) in dirs.iter().zip(defs) {
        let Some(s) = def.shard else {
            return Err(SweepError::Merge(format!(
                "{} is not a shard (its sweep.toml has no `shard`)",
                dir.display()
            )));
        };
        s.check().map_err(|e| SweepError::Corrupt {
            path: dir.join("sweep.toml"),
            reason: e.to_string(),
        })?;
        let m = *count.get_or_insert(s.count);
        if m != s.count {
            return Err(SweepError::Merge(format!(
                "{} is shard {s}, but {} is a shard of {m}",
                dir.display(),
                dirs[0].display()
            )));
        }
        if let Some(other) = by_index.insert(s.index, dir) {
            return Err(SweepError::Merge(format!(
                "shard {s} given twice: {} and {}",
                other.display(),
                dir.display()
            )));
        }
    }
    let m = count.unwrap_or(1);
    let present = by_index.len() as u64;
    if present != m {
        let missing: Vec<String> = (1..=m)
            .filter(|k| !by_index.contains_key(k))
            .take(20)
            .map(|k| format!("{k}/{m}"))
            .collect();
        let more = if m - present > 20 { ", ..." } else { "" };
        return Err(SweepError::Merge(format!(
            "missing {} of {m} shards: {}{more}",
            m - present,
            missing.join(", ")
        )));
    }
    Ok(by_index.into_values().collect())
}

fn open_rows(dir: &Path, header: &str) -> Result<Reader, SweepError> {
    let path = dir.join("runs.csv");
    let corrupt = |reason: String| SweepError::Corrupt {
        path: path.clone(),
        reason,
    };
    let file = fs::File::open(&path).map_err(|e| corrupt(e.to_string()))?;
    let mut lines = BufReader::new(file).lines();
    match lines.next() {
        Some(Ok(h)) if h == header => Ok(lines),
        Some(Ok(h)) => Err(corrupt(format!("header `{h}` differs from `{header}`"))),
        Some(Err(e)) => Err(corrupt(e.to_string())),
        None => Err(corrupt("empty file".into())),
    }
}

/// Interleaves the shards' rows into `tmp` in index order, checking every index.
fn interleave(plan: &Plan, shards: &[&Path], tmp: &Path) -> Result<(), SweepError> {
    let header = Layout::of(plan).header(plan);
    let mut readers = shards
        .iter()
        .map(|d| open_rows(d, &header))
        .collect::<Result<Vec<Reader>, _>>()?;
    let io = |e: std::io::Error| OutputError {
        path: tmp.to_path_buf(),
        source: e,
    };
    let mut out = BufWriter::new(fs::File::create(tmp).map_err(io)?);
    writeln!(out, "{header}").map_err(io)?;
    let m = readers.len() as u64;
    for i in 0..plan.total() {
        let k = (i % m) as usize;
        let path = shards[k].join("runs.csv");
        let line = match readers[k].next() {
            Some(Ok(l)) => l,
            Some(Err(e)) => {
                return Err(SweepError::Corrupt {
                    path,
                    reason: e.to_string(),
                })
            }
            None => {
                return Err(SweepError::Corrupt {
                    path,
                    reason: format!("ends before run {i}: the shard is incomplete"),
                })
            }
        };
        if row_index(&line) != Some(i) {
            return Err(SweepError::Corrupt {
                path,
                reason: format!("expected the row of run {i}, found `{line}`"),
            });
        }
        writeln!(out, "{line}").map_err(io)?;
    }
    for (k, r) in readers.iter_mut().enumerate() {
        if r.next().is_some() {
            return Err(SweepError::Corrupt {
                path: shards[k].join("runs.csv"),
                reason: "has more rows than its shard of the sweep".into(),
            });
        }
    }
    let file = out.into_inner().map_err(|e| io(e.into_error()))?;
    file.sync_all().map_err(io)?;
    Ok(())
}

fn same_dir(a: &Path, b: &Path) -> bool {
    match (fs::canonicalize(a), fs::canonicalize(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}

/// Merges shard directories of one sweep into `out`: checks that they belong to the same
/// sweep (equal definitions but `shard`) and cover every shard exactly once, then writes
/// `runs.csv`, `stats.json`, `stats.md` and `sweep.toml` identical to the unsharded sweep's.
/// Run directories of `--keep-trajectories` stay in the shard directories.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<SweepReport, SweepError> {
    merge_with(dirs, out, false)
}

/// [`merge()`], optionally also writing `runs.parquet`. Every shard directory must be
/// complete and unaltered ([`check_sweep_dir`]).
pub fn merge_with(dirs: &[PathBuf], out: &Path, parquet: bool) -> Result<SweepReport, SweepError> {
    if dirs.is_empty() {
        return Err(SweepError::Merge("no shard directories given".into()));
    }
    if let Some(d) = dirs.iter().find(|d| same_dir(d, out)) {
        return Err(SweepError::Merge(format!(
            "the output directory {} is one of the shards",
            d.display()
        )));
    }
    for d in dirs {
        check_sweep_dir(d)?;
    }
    let defs = dirs
        .iter()
        .map(|d| read_def(d))
        .collect::<Result<Vec<_>, _>>()?;
    let shards = check_shards(dirs, &defs)?;
    let plan = Plan::new(without_shard(&defs[0]))?;
    if plan.total() != defs[0].total_runs {
        return Err(SweepError::Corrupt {
            path: dirs[0].join("sweep.toml"),
            reason: format!(
                "total_runs = {} but the definition gives {} runs",
                defs[0].total_runs,
                plan.total()
            ),
        });
    }
    let mut unit = DirWriter::begin(out, "sweep")?;
    let tmp = out.join(PARTIAL_CSV);
    let _ = fs::remove_file(out.join(super::dir::PARTIAL_DEF));
    integrity::register_temporary(&tmp).map_err(|e| OutputError {
        path: tmp.clone(),
        source: e,
    })?;
    let result = interleave(&plan, &shards, &tmp)
        .and_then(|_| finalize(&plan, &mut unit, &tmp, parquet))
        .and_then(|stats| Ok((stats, unit.commit()?)));
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    integrity::unregister_temporary(&tmp);
    let (stats, ()) = result?;
    Ok(SweepReport {
        dir: out.to_path_buf(),
        stats,
        resumed: 0,
    })
}
