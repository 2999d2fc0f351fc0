//! `auvpf sweep` and `auvpf merge` (robustness campaigns; library: `auvpf_campaign::sweep`).

use crate::cli::{MergeArgs, SweepArgs};
use crate::report::Report;
use auvpf_campaign::sweep::{self, Plan, RunRecord, Shard, SweepError, SweepOptions, SweepSpec};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// `--format`: whether to write runs.parquet too.
fn parquet(format: &str) -> Result<bool, Report> {
    match format {
        "csv" => Ok(false),
        "parquet" if sweep::PARQUET => Ok(true),
        "parquet" => Err(Report::input(
            "--format parquet: this auvpf was built without the `parquet` feature",
        )),
        other => Err(Report::input(format!(
            "--format: expected csv or parquet, got `{other}`"
        ))),
    }
}

fn report(e: SweepError) -> Report {
    if e.is_input() {
        Report::input(e)
    } else {
        Report::failed(e)
    }
}

/// An I/O error during a sweep: it stopped, and `--resume` continues it.
fn stopped(e: SweepError, a: &SweepArgs) -> Report {
    if e.is_input() {
        return Report::input(e);
    }
    Report::failed(format!(
        "{e}\nthe sweep stopped; the runs finished so far are kept: once the cause is fixed \
         (e.g. space freed), run the same command with --resume to finish it{}",
        if a.resume { "" } else { " (add --resume)" }
    ))
}

fn spec(a: &SweepArgs) -> Result<SweepSpec, Report> {
    super::load::check_keys(&a.scenario.set, &a.vary)?;
    let shard = a
        .shard
        .as_deref()
        .map(Shard::parse)
        .transpose()
        .map_err(report)?;
    Ok(SweepSpec {
        scenario: a.scenario.scenario.clone(),
        set: a.scenario.set.clone(),
        runs: a.runs,
        seed: a.seed,
        vary: a.vary.clone(),
        controllers: a.controllers.clone(),
        shard,
    })
}

fn default_out(plan: &Plan) -> PathBuf {
    let def = plan.def();
    let name = match def.shard {
        None => format!("{}-sweep", def.name),
        Some(s) => format!("{}-sweep-shard-{}-of-{}", def.name, s.index, s.count),
    };
    PathBuf::from("runs").join(name)
}

fn progress_bar(len: u64, quiet: bool) -> ProgressBar {
    // `stderr()` draws nothing when stderr is not a terminal (or TERM is dumb).
    let target = if quiet {
        ProgressDrawTarget::hidden()
    } else {
        ProgressDrawTarget::stderr()
    };
    let bar = ProgressBar::with_draw_target(Some(len), target);
    let style =
        ProgressStyle::with_template("{bar:30} {pos}/{len} runs, {msg}{per_sec:.dim}, ETA {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar());
    bar.set_style(style);
    bar
}

fn execute(plan: &Plan, opts: &SweepOptions, a: &SweepArgs) -> Result<sweep::SweepReport, Report> {
    let quiet = a.quiet;
    let bar = progress_bar(plan.shard_len(), quiet);
    let failed = AtomicU64::new(0);
    let on_done = |rec: &RunRecord| {
        if !rec.ok() {
            let n = failed.fetch_add(1, Ordering::Relaxed) + 1;
            bar.set_message(format!("{n} failed, "));
        }
        bar.inc(1);
    };
    let result = sweep::run_sweep(plan, opts, &on_done);
    bar.finish_and_clear();
    result.map_err(|e| stopped(e, a))
}

pub fn sweep(a: SweepArgs) -> Result<ExitCode, Report> {
    let parquet = parquet(&a.format)?;
    let lanes = auvpf_sim::batch::check_lanes("--lanes", a.lanes).map_err(Report::input)?;
    if lanes > 1 && a.keep_trajectories {
        return Err(Report::input(
            "--lanes: the lanes record no trajectories; use --lanes 1 with --keep-trajectories",
        ));
    }
    let (plan, warnings) = spec(&a)?.resolve().map_err(report)?;
    for w in warnings {
        errln!("warning: {w}");
    }
    let out = a.out.clone().unwrap_or_else(|| default_out(&plan));
    let _lock = crate::report::lock_out(&out)?;
    let mut opts = SweepOptions::new(&out);
    opts.trajectories = a.keep_trajectories.then_some(a.every);
    opts.resume = a.resume;
    opts.parquet = parquet;
    opts.lanes = lanes;
    let threads = a.threads.map_or(0, |t| t as usize);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Report::failed(format!("cannot start worker threads: {e}")))?;
    if !a.quiet {
        let shard = plan
            .def()
            .shard
            .map_or(String::new(), |s| format!(" (shard {s})"));
        errln!(
            "sweep of {}: {} of {} runs{shard} on {} threads",
            plan.def().name,
            plan.shard_len(),
            plan.total(),
            pool.current_num_threads()
        );
    }
    let start = Instant::now();
    let done = pool.install(|| {
        let from_env = std::env::var("AUVPF_SWEEP_BATCH")
            .ok()
            .and_then(|b| b.parse::<u64>().ok())
            .filter(|b| *b > 0);
        opts.chunk = a
            .batch
            .or(from_env)
            .map_or((32 * rayon::current_num_threads()).max(256), |b| b as usize);
        execute(&plan, &opts, &a)
    })?;
    if !a.quiet {
        if done.resumed > 0 {
            errln!(
                "resumed: {} of {} runs were already done",
                done.resumed,
                plan.shard_len()
            );
        }
        print_done(&done, start, &out, parquet);
    } else if done.stats.failed > 0 {
        errln!(
            "warning: {} of {} runs failed (see {}/runs.csv)",
            done.stats.failed,
            done.stats.runs,
            out.display()
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// The file list of a sweep directory, for the "wrote" line.
fn files(parquet: bool) -> &'static str {
    if parquet {
        "{runs.csv, runs.parquet, stats.json, stats.md, sweep.toml, manifest.json}"
    } else {
        "{runs.csv, stats.json, stats.md, sweep.toml, manifest.json}"
    }
}

fn print_done(done: &sweep::SweepReport, start: Instant, out: &Path, parquet: bool) {
    let s = &done.stats;
    outln!(
        "{} runs: {} ok, {} failed in {:.1} s",
        s.runs,
        s.ok,
        s.failed,
        start.elapsed().as_secs_f64()
    );
    for g in &s.groups {
        if let Some(w) = &g.worst {
            let who = g
                .controller
                .as_deref()
                .map_or(String::new(), |c| format!(" ({c})"));
            outln!("worst run{who}: index {}; re-run: {}", w.index, w.command);
        }
    }
    outln!("wrote {}/{}", out.display(), files(parquet));
}

pub fn merge(a: MergeArgs) -> Result<ExitCode, Report> {
    let parquet = parquet(&a.format)?;
    let out = match &a.out {
        Some(o) => o.clone(),
        None => {
            let def = sweep::read_def(&a.dirs[0]).map_err(report)?;
            PathBuf::from("runs").join(format!("{}-sweep", def.name))
        }
    };
    // The lock is taken by the merge's writer once the shards are checked (a refused
    // merge must leave no directory behind); merging does no simulation to wait for.
    let done = sweep::merge_with(&a.dirs, &out, parquet).map_err(report)?;
    if !a.quiet {
        let s = &done.stats;
        outln!(
            "merged {} shards: {} runs, {} ok, {} failed",
            a.dirs.len(),
            s.runs,
            s.ok,
            s.failed
        );
        outln!("wrote {}/{}", out.display(), files(parquet));
    }
    Ok(ExitCode::SUCCESS)
}
