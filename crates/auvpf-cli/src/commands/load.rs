//! The scenario of a subcommand: `SCENARIO`, `--set` and `--controller`, resolved.

use crate::cli::ScenarioArgs;
use crate::report::Report;
use auvpf_sim::scenario::ControllerKind;
use auvpf_sim::{builtin, Scenario};

/// Warns of a key set twice (issue 20, item 8: the later `--set` silently won; it still
/// does, as scripts that append an override rely on), and refuses a key both set and
/// varied (`--set` and `--vary` on one key: the draw silently won).
pub fn check_keys(sets: &[String], varied: &[String]) -> Result<(), Report> {
    let key = |a: &String| {
        a.split_once('=')
            .map_or(a.trim(), |(k, _)| k.trim())
            .to_string()
    };
    let mut seen = std::collections::BTreeSet::new();
    for k in sets.iter().map(key) {
        if !seen.insert(k.clone()) {
            errln!("warning: --set {k} is given more than once: the last one is used");
        }
    }
    if let Some(k) = varied.iter().map(key).find(|k| seen.contains(k)) {
        return Err(Report::input(format!(
            "--vary {k}: also given by --set; a key is either set or varied"
        )));
    }
    Ok(())
}

/// Loads, overrides and validates a scenario; prints warnings to stderr (a key set
/// twice among them, [`check_keys`]).
pub fn load(args: &ScenarioArgs, controller: Option<&str>) -> Result<Scenario, Report> {
    check_keys(&args.set, &[])?;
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
        errln!("warning: {w}");
    }
    Ok(scenario)
}
