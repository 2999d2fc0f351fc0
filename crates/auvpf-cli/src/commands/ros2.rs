//! `auvpf ros2` and `auvpf sim-serve`: the two ends of the closed loop on a ROS 2 bus
//! (`auvpf_ros2`), the scenario loaded as every command loads it.

use super::load::load;
use crate::cli::{BusArgs, Ros2Args, SimServeArgs};
use crate::report::{Report, EXIT_FAILED};
use auvpf_campaign::integrity::DirWriter;
use auvpf_campaign::output::{summary_json, OutputError, Summary};
use auvpf_ros2::node::{run_node, Input, NodeOptions};
use auvpf_ros2::plant::{sim_serve as serve, BusRun, ServeError, ServeOptions};
use auvpf_rt::os;
use auvpf_rt::stats::Stats;
use auvpf_sim::controllers::unread_keys;
use auvpf_sim::recorder::{CsvSink, NullSink};
use auvpf_sim::Scenario;
use std::path::Path;
use std::process::ExitCode;
use std::time::Duration;

/// The largest DDS domain id (the RTPS port mapping, 7400 + 250·d + …, must stay a port).
const MAX_DOMAIN: u16 = 232;

/// The DDS domain: --domain, else $ROS_DOMAIN_ID, else 0.
fn domain(b: &BusArgs) -> Result<u16, Report> {
    let refuse = |what: String| {
        Report::input(format!(
            "{what}: not a DDS domain id (0-{MAX_DOMAIN}); or give --domain"
        ))
    };
    if let Some(d) = b.domain {
        return match d {
            0..=MAX_DOMAIN => Ok(d),
            _ => Err(refuse(format!("--domain {d}"))),
        };
    }
    match std::env::var("ROS_DOMAIN_ID") {
        Ok(v) if !v.trim().is_empty() => match v.trim().parse::<u16>() {
            Ok(d @ 0..=MAX_DOMAIN) => Ok(d),
            _ => Err(refuse(format!("ROS_DOMAIN_ID = {v:?}"))),
        },
        _ => Ok(0),
    }
}

/// SCHED_FIFO for this thread, asked for before the bus exists: the threads RustDDS starts
/// inherit it (Linux threads take their creator's policy). Refused: a warning.
fn fifo(b: &BusArgs) -> Option<os::Scheduling> {
    let p = b.fifo?;
    os::set_fifo(p)
        .map_err(|e| errln!("warning: {e}; running under the normal scheduler"))
        .ok()
}

fn scheduler(s: &Option<os::Scheduling>, b: &BusArgs) -> String {
    match (s, b.fifo) {
        (Some(_), Some(p)) => format!("SCHED_FIFO {p}"),
        _ => "normal scheduler".into(),
    }
}

fn seconds(key: &str, s: f64) -> Result<Duration, Report> {
    if s.is_finite() && s > 0.0 && s < 1e9 {
        Ok(Duration::from_secs_f64(s))
    } else {
        Err(Report::input(format!(
            "{key}: {s} s is not a positive duration"
        )))
    }
}

fn scenario(a: &crate::cli::ScenarioArgs, controller: Option<&str>) -> Result<Scenario, Report> {
    let s = load(a, controller)?;
    for w in unread_keys("--set", &a.set, &[s.controller.kind]) {
        errln!("warning: {w}");
    }
    Ok(s)
}

pub fn node(a: Ros2Args) -> Result<ExitCode, Report> {
    let s = scenario(&a.scenario, a.controller.as_deref())?;
    let o = NodeOptions {
        namespace: a.bus.namespace.clone(),
        domain: domain(&a.bus)?,
        input: Input::parse(&a.input).map_err(Report::input)?,
        idle_timeout: seconds("--idle-timeout", a.idle_timeout)?,
    };
    let sched = fifo(&a.bus);
    let r = run_node(&s, &o);
    let how = scheduler(&sched, &a.bus);
    if let Some(old) = sched {
        os::restore(old);
    }
    let r = r.map_err(Report::failed)?;
    outln!(
        "{} with {} ({how}): answered {} states on {}/{} ({} refused, {} resends answered \
         again, {} older ignored)",
        s.name,
        s.controller.kind.name(),
        r.steps,
        o.namespace,
        match o.input {
            Input::State => "state",
            Input::Odometry => "odom",
        },
        r.refused,
        r.resends,
        r.ignored
    );
    Ok(ExitCode::SUCCESS)
}

/// µs with one decimal.
fn us(ns: i64) -> String {
    format!("{:.1}", ns as f64 / 1e3)
}

fn round_trip_line(s: &Stats) -> String {
    format!(
        "round trip state -> command, µs: p50 {} p99 {} max {} (n = {})",
        us(s.p50_ns),
        us(s.p99_ns),
        us(s.max_ns),
        s.count
    )
}

pub fn sim_serve(a: SimServeArgs) -> Result<ExitCode, Report> {
    let s = scenario(&a.scenario, a.controller.as_deref())?;
    let o = ServeOptions {
        namespace: a.bus.namespace.clone(),
        domain: domain(&a.bus)?,
        real_time: a.real_time.then(|| a.rate.unwrap_or(1.0 / s.sample_time)),
        timeout: seconds("--timeout", a.timeout)?,
        every: a.every,
    };
    let _lock = a.out.as_deref().map(crate::report::lock_out).transpose()?;
    let sched = fifo(&a.bus);
    let how = scheduler(&sched, &a.bus);
    let run = match &a.out {
        Some(dir) => write_dir(dir, &s, &o, &how),
        None => serve(&s, &o, &mut NullSink).map_err(serve_report),
    };
    if let Some(old) = sched {
        os::restore(old);
    }
    let run = run?;
    let t = &run.timing;
    outln!(
        "{} with {} over the bus ({}{}, {how}): {}, {} samples",
        s.name,
        run.outcome.controller,
        t.mode,
        t.rate_hz.map_or(String::new(), |r| format!(" at {r} Hz")),
        run.outcome.status(),
        run.outcome.samples
    );
    outln!("{}", round_trip_line(&t.round_trip));
    outln!(
        "resends {}, late commands {} (the newest earlier one held), deadline misses {} \
         ({} periods skipped)",
        t.resends,
        t.stale,
        t.misses,
        t.skipped_periods
    );
    if let Some(dir) = &a.out {
        outln!(
            "wrote {}/{{trajectory.csv, summary.json, scenario.toml, bus.json, manifest.json}}",
            dir.display()
        );
    }
    match &run.outcome.failure {
        Some(f) => {
            errln!("error: {f}");
            Ok(ExitCode::from(EXIT_FAILED))
        }
        None => Ok(ExitCode::SUCCESS),
    }
}

fn serve_report(e: ServeError) -> Report {
    match e {
        ServeError::Scenario(e) => Report::input(e),
        ServeError::Options(m) => Report::input(m),
        e => Report::failed(e),
    }
}

/// `auvpf run`'s run directory, streamed as the samples come, plus bus.json.
fn write_dir(dir: &Path, s: &Scenario, o: &ServeOptions, how: &str) -> Result<BusRun, Report> {
    let out = |e: OutputError| Report::failed(e);
    let mut w = DirWriter::begin(dir, "run").map_err(out)?;
    let mut traj = w.create("trajectory.csv").map_err(out)?;
    let run = serve(s, o, &mut CsvSink::new(&mut traj)).map_err(serve_report)?;
    w.persist(traj).map_err(out)?;
    w.write(
        "summary.json",
        &summary_json(&Summary::from_outcome(&run.outcome)),
    )
    .map_err(out)?;
    w.write("scenario.toml", s.to_toml().as_bytes())
        .map_err(out)?;
    let bus = serde_json::json!({
        "scenario": s.name,
        "controller": run.outcome.controller,
        "status": run.outcome.status(),
        "namespace": o.namespace,
        "domain": o.domain,
        "scheduler": how,
        "bus": run.timing,
    });
    let mut json = serde_json::to_string_pretty(&bus).expect("bus timing serializes");
    json.push('\n');
    w.write("bus.json", json.as_bytes()).map_err(out)?;
    w.commit().map_err(out)?;
    Ok(run)
}
