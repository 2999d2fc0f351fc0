//! `auvpf tune` (library: `auvpf_campaign::tune`).

use crate::cli::TuneArgs;
use crate::report::{Report, EXIT_FAILED};
use auvpf_campaign::compare::format_value;
use auvpf_campaign::tune::{self, Event, TuneError, TuneSpec};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

fn report(e: TuneError) -> Report {
    if e.is_input() {
        Report::input(e)
    } else {
        Report::failed(e)
    }
}

fn progress_bar(len: u64, quiet: bool) -> ProgressBar {
    // `stderr()` draws nothing when stderr is not a terminal (or TERM is dumb).
    let target = if quiet {
        ProgressDrawTarget::hidden()
    } else {
        ProgressDrawTarget::stderr()
    };
    let bar = ProgressBar::with_draw_target(Some(len), target);
    let style = ProgressStyle::with_template("{bar:30} {pos}/{len} runs, {msg}ETA {eta}")
        .unwrap_or_else(|_| ProgressStyle::default_bar());
    bar.set_style(style);
    bar
}

fn objective_text(j: f64) -> String {
    if j == f64::INFINITY {
        "+inf".into()
    } else {
        format_value(j)
    }
}

pub fn tune(a: TuneArgs) -> Result<ExitCode, Report> {
    let spec = TuneSpec {
        scenario: a.scenario.scenario.clone(),
        set: a.scenario.set.clone(),
        controller: a.controller.clone(),
        params: a.params.clone(),
        objective: a.objective.clone(),
        budget: a.budget,
        seed: a.seed,
        population: a.population,
        robust: a.robust.clone(),
        runs: a.runs,
        aggregate: a.aggregate.clone(),
    };
    let (plan, warnings) = spec.resolve().map_err(report)?;
    for w in warnings {
        eprintln!("warning: {w}");
    }
    let def = plan.def();
    let out = a.out.clone().unwrap_or_else(|| {
        PathBuf::from("runs").join(format!("{}-{}-tune", def.name, def.controller))
    });
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(a.threads.map_or(0, |t| t as usize))
        .build()
        .map_err(|e| Report::failed(format!("cannot start worker threads: {e}")))?;
    if !a.quiet {
        eprintln!(
            "tune of {} with {}: {} evaluations x {} run(s), population {}, on {} threads; objective {}",
            def.name,
            def.controller,
            def.budget,
            def.runs_per_evaluation,
            def.population,
            pool.current_num_threads(),
            def.objective
        );
    }
    let bar = progress_bar(def.budget * def.runs_per_evaluation, a.quiet);
    let on_event = |e: Event| match e {
        Event::Run => bar.inc(1),
        Event::Generation {
            evaluations,
            best,
            best_index,
        } => bar.set_message(format!(
            "{evaluations} evaluations, best {} (evaluation {best_index}), ",
            objective_text(best)
        )),
    };
    let start = Instant::now();
    let result = pool.install(|| tune::run_tune(&plan, &out, &on_event));
    bar.finish_and_clear();
    let done = result.map_err(report)?;
    let r = done
        .def
        .result
        .as_ref()
        .expect("a finished tune has a result");
    if !a.quiet {
        outln!(
            "{} evaluations ({} scored +inf) in {:.1} s; objective {} at the start, {} at evaluation {}",
            r.evaluations,
            r.failed,
            start.elapsed().as_secs_f64(),
            objective_text(r.start_objective),
            objective_text(r.best_objective),
            r.best_evaluation
        );
        for (p, v) in plan.params().iter().zip(&done.best.values) {
            outln!("  {} = {v}", p.key);
        }
        outln!(
            "wrote {}/{{tune.csv, best.toml, tune.md, tune.toml, manifest.json}}; re-run the best: auvpf run {}",
            out.display(),
            out.join("best.toml").display()
        );
    }
    if r.best_objective == f64::INFINITY {
        eprintln!(
            "error: every evaluation scored +inf (see {}/tune.csv for the errors)",
            out.display()
        );
        return Ok(ExitCode::from(EXIT_FAILED));
    }
    Ok(ExitCode::SUCCESS)
}
