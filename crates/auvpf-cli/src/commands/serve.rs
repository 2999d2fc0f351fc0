//! `auvpf serve`: a scenario's closed loop paced in real time (`auvpf_rt`), its jitter
//! report on stdout and, with `--out`, the run directory plus `timing.json`.

use super::load::load;
use crate::cli::ServeArgs;
use crate::report::{Report, EXIT_FAILED};
use auvpf_campaign::integrity::DirWriter;
use auvpf_campaign::output::{summary_json, OutputError, Summary};
use auvpf_rt::stats::Stats;
use auvpf_rt::{Options, Served, Timing};
use auvpf_sim::controllers::unread_keys;
use auvpf_sim::recorder::{CsvSink, Sink};
use std::path::Path;
use std::process::ExitCode;

pub fn serve(a: ServeArgs) -> Result<ExitCode, Report> {
    let scenario = load(&a.scenario, a.controller.as_deref())?;
    for w in unread_keys("--set", &a.scenario.set, &[scenario.controller.kind]) {
        errln!("warning: {w}");
    }
    let options = Options {
        rate_hz: a.rate,
        duration: a.duration,
        fifo: a.fifo,
        mlock: a.mlock,
        every: a.every,
    };
    let served = auvpf_rt::serve(&scenario, &options)
        .map_err(Report::input)?
        .map_err(Report::failed)?;
    for w in &served.timing.warnings {
        errln!("warning: {w}");
    }
    out!("{}", jitter_report(&served));
    if let Some(dir) = &a.out {
        write_dir(dir, &served).map_err(Report::failed)?;
        outln!(
            "wrote {}/{{trajectory.csv, summary.json, scenario.toml, timing.json, manifest.json}}",
            dir.display()
        );
    }
    match &served.outcome.failure {
        Some(f) => {
            errln!("error: {f}");
            Ok(ExitCode::from(EXIT_FAILED))
        }
        None => Ok(ExitCode::SUCCESS),
    }
}

/// µs with two decimals.
fn us(ns: i64) -> String {
    format!("{:.2}", ns as f64 / 1e3)
}

fn stats_row(name: &str, s: &Stats) -> String {
    format!(
        "{name:<14} {:>10} {:>10} {:>10} {:>10}\n",
        us(s.p50_ns),
        us(s.p99_ns),
        us(s.max_ns),
        format!("{:.2}", s.mean_ns / 1e3)
    )
}

/// The report on stdout.
fn jitter_report(s: &Served) -> String {
    let t: &Timing = &s.timing;
    let sched = match t.fifo {
        Some(p) => format!("SCHED_FIFO {p}"),
        None => "normal scheduler".into(),
    };
    let memory = if t.mlock {
        "memory locked"
    } else {
        "memory not locked"
    };
    let mut r = format!(
        "{} with {}: {}, {} ticks at {} Hz (period {} µs), {sched}, {memory}\n",
        s.scenario.name,
        s.outcome.controller,
        s.outcome.status(),
        t.ticks,
        t.rate_hz,
        us(t.period_ns),
    );
    r += &format!(
        "{:<14} {:>10} {:>10} {:>10} {:>10}\n",
        "µs", "p50", "p99", "max", "mean"
    );
    r += &stats_row("wake latency", &t.latency);
    r += &stats_row("compute", &t.compute);
    r += &format!(
        "deadline misses: {} of {} ticks ({} periods skipped: a late tick waits for the next \
         deadline of the grid; every tick is one sample)\n",
        t.misses, t.ticks, t.skipped_periods
    );
    r
}

/// The run directory of `auvpf run` and `timing.json`, written as one unit.
fn write_dir(dir: &Path, s: &Served) -> Result<(), OutputError> {
    let mut w = DirWriter::begin(dir, "run")?;
    let mut traj = w.create("trajectory.csv")?;
    let io = |e: std::io::Error| OutputError {
        path: dir.join("trajectory.csv"),
        source: e,
    };
    {
        let mut csv = CsvSink::new(&mut traj);
        let m = &s.trajectory;
        csv.begin(&m.columns).map_err(io)?;
        if !m.columns.is_empty() {
            for row in m.data.chunks(m.columns.len()) {
                csv.row(row).map_err(io)?;
            }
        }
        csv.finish().map_err(io)?;
    }
    w.persist(traj)?;
    w.write(
        "summary.json",
        &summary_json(&Summary::from_outcome(&s.outcome)),
    )?;
    w.write("scenario.toml", s.scenario.to_toml().as_bytes())?;
    let timing = serde_json::json!({
        "scenario": s.scenario.name,
        "controller": s.outcome.controller,
        "status": s.outcome.status(),
        "timing": s.timing,
    });
    let mut json = serde_json::to_string_pretty(&timing).expect("timing serializes");
    json.push('\n');
    w.write("timing.json", json.as_bytes())?;
    w.commit()
}
