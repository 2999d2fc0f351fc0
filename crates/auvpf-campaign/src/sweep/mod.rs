//! Robustness campaigns: Monte Carlo and grid sweeps over scenario keys, run in parallel
//! (rayon), sharded for clusters, merged back byte-for-byte.
//!
//! A sweep is a base scenario (file + `--set` overrides), `--vary KEY=DIST` specs (see
//! [`dist`] for the syntax), `--runs N` replicates, a seed and optional controllers. Runs are
//! numbered `index = (point·N + replicate)·C + c` (see [`plan`]); the total is
//! N × (product of the axis sizes) × C. Every run's parameters depend only on the definition
//! and its index, and results are written in index order, so a sweep gives byte-identical
//! files on any number of threads, and the [`merge()`] of its shards equals the unsharded run.
//!
//! ```no_run
//! use auvpf_campaign::sweep::{run_sweep, SweepOptions, SweepSpec};
//!
//! let spec = SweepSpec {
//!     scenario: "uncertain".into(),
//!     set: vec!["duration=5".into()],
//!     runs: 20,
//!     seed: 7,
//!     vary: vec!["plant.scale.m33=uniform:0.7:1.3".into()],
//!     controllers: vec![],
//!     shard: None,
//! };
//! let (plan, _warnings) = spec.resolve().unwrap();
//! let opts = SweepOptions::new("runs/uncertain-sweep");
//! let report = run_sweep(&plan, &opts, &|_| {}).unwrap();
//! println!("{} runs, {} failed", report.stats.runs, report.stats.failed);
//! ```
//!
//! For benchmarks without disk output, call [`Plan::run`] directly (e.g. in a `par_iter`
//! over [`Plan::indices`]).

mod columnar;
pub mod command;
pub mod csv;
mod dir;
pub mod dist;
pub mod error;
pub mod layout;
pub mod merge;
pub mod plan;
pub(crate) mod sampler;
pub mod shard;
pub mod stats;

pub use dir::{check_sweep_dir, read_def, sweep_toml, SweepReport, PARTIAL_CSV, PARTIAL_DEF};
pub use dist::{DistError, Distribution, VarySpec};
pub use error::SweepError;
pub use merge::{merge, merge_with};

/// Whether this build writes `runs.parquet` (the `parquet` feature).
pub const PARQUET: bool = cfg!(feature = "parquet");
pub use plan::{Plan, RunParams, RunRecord, SweepDef};
pub use shard::Shard;
pub use stats::Stats;

use crate::integrity::{io_err, kill_point, verify_dir, DirState, DirWriter};
use crate::output::{write_atomic, OutputError};
use auvpf_sim::controllers::unread_keys;
use auvpf_sim::{builtin, Scenario};
use dir::{corrupt, def_difference, finalize};
use rayon::prelude::*;
use std::fs;
use std::io::{BufRead, BufReader, Seek, Write};
use std::path::{Path, PathBuf};

/// What the user asked for (the command line of `auvpf sweep`).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    /// Built-in scenario name or path to a `.toml` file.
    pub scenario: String,
    /// Base `KEY=VALUE` overrides.
    pub set: Vec<String>,
    /// Replicates per grid point, ≥ 1.
    pub runs: u64,
    /// Seed of the per-replicate RNGs, ≤ 2⁶³ − 1.
    pub seed: u64,
    /// `KEY=DIST` specs.
    pub vary: Vec<String>,
    /// Controller machine names (empty: the scenario's own).
    pub controllers: Vec<String>,
    /// Only this shard's runs.
    pub shard: Option<Shard>,
}

impl SweepSpec {
    /// Loads the scenario and compiles the plan, refusing anything invalid before any run.
    /// Returns the plan and the warnings of the base scenario and of the plan.
    pub fn resolve(&self) -> Result<(Plan, Vec<String>), SweepError> {
        let source = builtin::resolve(&self.scenario)?;
        let (base, mut warnings) = Scenario::load(&source, &self.set)?;
        if self.seed > i64::MAX as u64 {
            return Err(SweepError::option(
                "--seed",
                format!("must be <= {}", i64::MAX),
            ));
        }
        let def = SweepDef {
            scenario: self.scenario.clone(),
            origin: source.origin,
            name: base.name.clone(),
            set: self.set.clone(),
            runs: self.runs,
            seed: self.seed,
            vary: self.vary.clone(),
            controllers: self.controllers.clone(),
            total_runs: 0,
            shard: self.shard,
            base,
        };
        let plan = Plan::new(def)?;
        let kinds = match plan.controllers() {
            [] => vec![plan.def().base.controller.kind],
            some => some.to_vec(),
        };
        warnings.extend(unread_keys("--set", &self.set, &kinds));
        warnings.extend(unread_keys("--vary", &self.vary, &kinds));
        if self.runs > 1 && !plan.has_replicate_variation() {
            warnings.push(format!(
                "no random or seq key: the {} replicates of each grid point are identical",
                self.runs
            ));
        }
        Ok((plan, warnings))
    }
}

/// How [`run_sweep`] writes its outputs.
#[derive(Debug, Clone)]
pub struct SweepOptions {
    /// Output directory.
    pub out: PathBuf,
    /// `Some(every)`: write `out/runs/<index>/` run directories recording every `every`-th
    /// sample; None: keep nothing per run (metrics only).
    pub trajectories: Option<u64>,
    /// Runs simulated per batch; results of a batch are appended to `runs.csv` in index order.
    pub chunk: usize,
    /// Continue the interrupted sweep in `out` (same definition) instead of starting over.
    pub resume: bool,
    /// Also write `runs.parquet` (needs the `parquet` feature).
    pub parquet: bool,
    /// Runs stepped together in SIMD lanes (`--lanes`, one of
    /// [`auvpf_sim::batch::LANE_CHOICES`]; 1: every run alone). Results do not depend on
    /// it; runs the lanes do not model run alone. Ignored with `trajectories` (the
    /// lanes record nothing).
    pub lanes: usize,
}

impl SweepOptions {
    /// Metrics only, batches of 256 runs (or 32 per thread, if more), no resume, CSV only.
    pub fn new(out: impl Into<PathBuf>) -> Self {
        Self {
            out: out.into(),
            trajectories: None,
            chunk: (32 * rayon::current_num_threads()).max(256),
            resume: false,
            parquet: false,
            lanes: 1,
        }
    }
}

/// Where a sweep starts.
enum Start {
    /// From the first run (writing a new partial file).
    Fresh,
    /// After `rows` rows already in the partial file, whose first `bytes` bytes are valid.
    Continue { rows: u64, bytes: u64 },
    /// Nothing left to do: the directory holds this sweep, complete.
    Done,
}

/// Decides where `--resume` starts in `dir`, refusing another sweep's directory.
fn resume_point(plan: &Plan, dir: &Path) -> Result<Start, SweepError> {
    let def_path = dir.join(PARTIAL_DEF);
    let refuse = |what: &str, other: &SweepDef| -> SweepError {
        let why =
            def_difference(other, plan.def()).unwrap_or_else(|| "the definitions differ".into());
        SweepError::Resume(format!(
            "{} holds {what} with another definition: {why} (the directory's value first); \
             run without --resume to start over",
            dir.display()
        ))
    };
    if def_path.is_file() {
        let text = fs::read_to_string(&def_path).map_err(|e| corrupt(&def_path, e.to_string()))?;
        let old: SweepDef = toml::from_str(&text).map_err(|e| corrupt(&def_path, e.to_string()))?;
        if old != *plan.def() {
            return Err(refuse("an interrupted sweep", &old));
        }
        let partial = dir.join(PARTIAL_CSV);
        let done = dir.join("runs.csv");
        if !partial.is_file() {
            // Killed between moving the finished rows into place and committing.
            if done.is_file() {
                fs::rename(&done, &partial).map_err(io_err(&partial))?;
            } else {
                return Ok(Start::Fresh);
            }
        }
        return valid_prefix(plan, &partial);
    }
    match verify_dir(dir) {
        Ok(DirState::Complete(m)) if m.kind == "sweep" => {
            let old = read_def(dir)?;
            if old != *plan.def() {
                return Err(refuse("a finished sweep", &old));
            }
            Ok(Start::Done)
        }
        _ => Ok(Start::Fresh),
    }
}

/// The rows of a partial file that can be kept: complete lines, in the shard's index order,
/// that parse. A torn last line (a kill or a full disk mid-write) is dropped.
fn valid_prefix(plan: &Plan, partial: &Path) -> Result<Start, SweepError> {
    let layout = csv::Layout::of(plan);
    let header = layout.header(plan);
    let file = fs::File::open(partial).map_err(io_err(partial))?;
    let mut reader = BufReader::with_capacity(1 << 16, file);
    let mut line = String::new();
    let mut bytes = 0u64;
    let n = reader.read_line(&mut line).map_err(io_err(partial))?;
    if line.trim_end_matches('\n') != header || !line.ends_with('\n') {
        return Ok(Start::Fresh);
    }
    bytes += n as u64;
    let mut rows = 0u64;
    let mut expected = plan.indices();
    loop {
        line.clear();
        let n = reader.read_line(&mut line).map_err(io_err(partial))?;
        if n == 0 || !line.ends_with('\n') {
            break;
        }
        let ok = layout
            .parse(line.trim_end_matches('\n'))
            .is_ok_and(|r| Some(r.index) == expected.next());
        if !ok {
            break;
        }
        rows += 1;
        bytes += n as u64;
    }
    Ok(Start::Continue { rows, bytes })
}

/// Runs every run of the plan's shard in parallel (on the current rayon pool) and writes
/// `runs.csv`, `stats.json`, `stats.md` and `sweep.toml` into `opts.out` as one unit (see
/// [`crate::integrity`]). `on_done` is called (from worker threads) after each run. Failed
/// runs are recorded, not errors; an I/O error stops the sweep (`Err`) and keeps the
/// finished rows for `opts.resume`.
pub fn run_sweep(
    plan: &Plan,
    opts: &SweepOptions,
    on_done: &(dyn Fn(&RunRecord) + Sync),
) -> Result<SweepReport, SweepError> {
    let dir = &opts.out;
    let start = if opts.resume && dir.is_dir() {
        resume_point(plan, dir)?
    } else {
        Start::Fresh
    };
    if let Start::Done = start {
        let stats = Stats::from_file(plan, &dir.join("runs.csv"))
            .map_err(|r| corrupt(&dir.join("runs.csv"), r))?;
        return Ok(SweepReport {
            dir: dir.clone(),
            resumed: plan.shard_len(),
            stats,
        });
    }
    let mut unit = DirWriter::begin(dir, "sweep")?;
    let partial = dir.join(PARTIAL_CSV);
    let layout = csv::Layout::of(plan);
    let (mut file, done) = match start {
        Start::Continue { rows, bytes } => {
            let mut f = fs::OpenOptions::new()
                .write(true)
                .open(&partial)
                .map_err(io_err(&partial))?;
            f.set_len(bytes).map_err(io_err(&partial))?;
            f.seek(std::io::SeekFrom::End(0))
                .map_err(io_err(&partial))?;
            (f, rows)
        }
        _ => {
            write_atomic(&dir.join(PARTIAL_DEF), sweep_toml(plan.def())?.as_bytes())?;
            let mut f = fs::File::create(&partial).map_err(io_err(&partial))?;
            writeln!(f, "{}", layout.header(plan)).map_err(io_err(&partial))?;
            (f, 0)
        }
    };
    let traj_dir = Plan::trajectories_dir(dir);
    let traj = opts.trajectories.map(|every| (traj_dir.as_path(), every));
    let mut indices = plan.indices().skip(done as usize).peekable();
    let chunk = opts.chunk.max(1);
    let mut text = String::new();
    while indices.peek().is_some() {
        let batch: Vec<u64> = indices.by_ref().take(chunk).collect();
        let rows = if opts.lanes > 1 && traj.is_none() {
            batch
                .par_chunks(opts.lanes)
                .flat_map_iter(|group| {
                    let records = plan.run_lanes(group, opts.lanes);
                    records.iter().for_each(on_done);
                    records.into_iter().map(|rec| layout.row(&rec))
                })
                .collect::<Vec<String>>()
        } else {
            batch
                .par_iter()
                .map(|&i| {
                    let rec = plan.run(i, traj)?;
                    on_done(&rec);
                    Ok(layout.row(&rec))
                })
                .collect::<Result<Vec<String>, OutputError>>()?
        };
        text.clear();
        for row in rows {
            text.push_str(&row);
            text.push('\n');
        }
        // One write per batch: a kill leaves whole batches and at most one torn line.
        file.write_all(text.as_bytes()).map_err(io_err(&partial))?;
        kill_point("batch");
    }
    file.sync_all().map_err(io_err(&partial))?;
    drop(file);
    let stats = finalize(plan, &mut unit, &partial, opts.parquet)?;
    unit.commit()?;
    let _ = fs::remove_file(dir.join(PARTIAL_DEF));
    Ok(SweepReport {
        dir: dir.clone(),
        stats,
        resumed: done,
    })
}
