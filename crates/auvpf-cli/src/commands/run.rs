use super::{load::load, plot::plot_after_run, table::metrics_table};
use crate::cli::RunArgs;
use crate::report::{Report, EXIT_FAILED};
use auvpf_campaign::integrity;
use auvpf_campaign::output::run_to_dir_observed;
use auvpf_sim::controllers::unread_keys;
use auvpf_sim::run::FailureKind;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// `auvpf run DIR/scenario.toml` re-runs a run directory: refuse it if that directory is
/// incomplete or mixed (its scenario.toml may not be the one its results came from).
fn check_source_dir(arg: &str) -> Result<(), Report> {
    let path = Path::new(arg);
    let (Some(dir), Some(name)) = (path.parent(), path.file_name()) else {
        return Ok(());
    };
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    if !path.is_file() || !dir.join(integrity::MANIFEST).exists() {
        return Ok(());
    }
    integrity::verify_file(dir, &name.to_string_lossy())
        .map(|_| ())
        .map_err(Report::input)
}

/// Runs at least this long (simulated seconds) show a progress bar.
const LONG_RUN: f64 = 1e4;

/// A bar over simulated time on stderr, for a long run when stderr is a terminal and
/// not `-q`.
fn progress_bar(duration: f64, quiet: bool) -> Option<ProgressBar> {
    if quiet || duration < LONG_RUN || !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = ProgressBar::new(duration as u64);
    let style = ProgressStyle::with_template("{bar:40} {pos}/{len} s simulated, {eta} left")
        .unwrap_or_else(|_| ProgressStyle::default_bar());
    bar.set_style(style);
    Some(bar)
}

pub fn run(a: RunArgs) -> Result<ExitCode, Report> {
    check_source_dir(&a.scenario.scenario)?;
    let scenario = load(&a.scenario, a.controller.as_deref())?;
    for w in unread_keys("--set", &a.scenario.set, &[scenario.controller.kind]) {
        errln!("warning: {w}");
    }
    let dir = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs").join(&scenario.name));
    let _lock = crate::report::lock_out(&dir)?;
    let start = Instant::now();
    let bar = progress_bar(scenario.duration, a.quiet);
    let outcome = run_to_dir_observed(&scenario, &dir, a.every, |t| {
        if let Some(b) = &bar {
            b.set_position(t as u64);
        }
    })
    .map_err(Report::failed)?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let elapsed = start.elapsed();
    if !a.quiet {
        outln!(
            "{} with {}: {} ({} samples in {:.3} s)",
            scenario.name,
            outcome.controller,
            outcome.status(),
            outcome.samples,
            elapsed.as_secs_f64()
        );
        out!("{}", metrics_table(&outcome.metrics));
        outln!(
            "wrote {}/{{trajectory.csv, summary.json, scenario.toml, manifest.json}}",
            dir.display()
        );
    }
    if a.plot {
        let run = [(outcome.controller.to_string(), &scenario, &outcome.metrics)];
        plot_after_run(&dir, &run)?;
    }
    match &outcome.failure {
        Some(f) => {
            // A surfacing after the supervisor's abort is its emergency ascent arriving:
            // the run still failed (the path was given up), but not by surprise.
            let abort = outcome
                .supervisor
                .as_ref()
                .and_then(|s| Some((s.abort_t?, s.abort_reason.as_deref()?)));
            match abort {
                Some((t, why)) if f.kind == FailureKind::Surfaced => errln!(
                    "aborted: the supervisor aborted at t = {t} s ({why}) and its emergency \
                     ascent reached the surface ({f}); wrote the samples up to then with \
                     \"status\": \"{}\"",
                    outcome.status()
                ),
                _ => errln!(
                    "error: {f}; wrote the samples up to then with \"status\": \"{}\"",
                    outcome.status()
                ),
            }
            Ok(ExitCode::from(EXIT_FAILED))
        }
        None => Ok(ExitCode::SUCCESS),
    }
}
