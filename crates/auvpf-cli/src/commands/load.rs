//! The scenario of a subcommand: `SCENARIO`, `--set` and `--controller`, resolved.

use crate::cli::ScenarioArgs;
use crate::report::Report;
use auvpf_sim::scenario::ControllerKind;
use auvpf_sim::{builtin, Scenario};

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
