//! One module per subcommand.

mod compare;
mod plot;
mod run;
mod scenarios;
mod serve_web;
pub mod sweep;
mod table;
mod tune;

use crate::cli::{Cli, Command, ScenarioArgs};
use crate::report::Report;
use auvpf_sim::scenario::ControllerKind;
use auvpf_sim::{builtin, Scenario};
use std::process::ExitCode;

pub fn dispatch(cli: Cli) -> Result<ExitCode, Report> {
    match cli.command {
        Command::Run(a) => run::run(a),
        Command::Compare(a) => compare::compare(a),
        Command::Plot(a) => plot::plot(a),
        Command::Report(a) => plot::report(a),
        Command::Scenarios(a) => scenarios::scenarios(a),
        Command::Sweep(a) => sweep::sweep(a),
        Command::Merge(a) => sweep::merge(a),
        Command::Tune(a) => tune::tune(a),
        Command::ServeWeb(a) => serve_web::serve_web(a),
    }
}

/// Loads, overrides and validates a scenario; prints warnings to stderr.
pub fn load(args: &ScenarioArgs, controller: Option<&str>) -> Result<Scenario, Report> {
    let source = builtin::resolve(&args.scenario)?;
    let mut overrides = args.set.clone();
    if let Some(name) = controller {
        ControllerKind::parse(name).map_err(|e| Report::input(format!("--controller: {e}")))?;
        let conflict = args.set.iter().find(|a| {
            a.split_once('=').is_some_and(|(k, v)| {
                k.trim() == "controller.kind" && v.trim().trim_matches('"') != name
            })
        });
        if let Some(set) = conflict {
            return Err(Report::input(format!(
                "--controller {name} conflicts with --set {set}: give the controller once"
            )));
        }
        overrides.push(format!("controller.kind=\"{name}\""));
    }
    let (scenario, warnings) = Scenario::load(&source, &overrides)?;
    for w in warnings {
        eprintln!("warning: {w}");
    }
    Ok(scenario)
}
