use super::{load::load, plot::plot_after_run};
use crate::cli::{CompareArgs, ScenarioArgs};
use crate::report::{Report, EXIT_FAILED};
use auvpf_campaign::compare::compare_variants;
use auvpf_campaign::integrity::{self, DirState};
use auvpf_campaign::tune::{self, TuneDef};
use auvpf_sim::controllers::unread_keys;
use auvpf_sim::scenario::ControllerKind;
use auvpf_sim::Scenario;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Labelled runs: controllers of one scenario, or scenarios (× controllers).
fn variants(
    scenarios: &[Scenario],
    kinds: &[ControllerKind],
) -> Result<Vec<(String, Scenario)>, Report> {
    let mut out = Vec::new();
    for s in scenarios {
        if scenarios.iter().filter(|o| o.name == s.name).count() > 1 {
            return Err(Report::input(format!(
                "scenario name `{}` appears twice; give the files distinct `name`s",
                s.name
            )));
        }
        if kinds.is_empty() {
            out.push((s.name.clone(), s.clone()));
        }
        for &k in kinds {
            let mut v = s.clone();
            v.controller.kind = k;
            let label = if scenarios.len() == 1 {
                k.name().to_string()
            } else {
                format!("{}-{}", s.name, k.name())
            };
            out.push((label, v));
        }
    }
    Ok(out)
}

pub fn compare(a: CompareArgs) -> Result<ExitCode, Report> {
    if !a.tuned.is_empty() {
        return compare_tuned(&a);
    }
    let mut kinds = ControllerKind::parse_list(&a.controllers)
        .map_err(|reason| Report::input(format!("--controllers: {reason}")))?;
    let scenarios = a
        .scenarios
        .iter()
        .map(|name| {
            load(
                &ScenarioArgs {
                    scenario: name.clone(),
                    set: a.set.clone(),
                },
                None,
            )
        })
        .collect::<Result<Vec<_>, _>>()?;
    if kinds.is_empty() && scenarios.len() == 1 {
        kinds = ControllerKind::compared_on(&scenarios[0].vehicle).to_vec();
    }
    let judged: Vec<ControllerKind> = if kinds.is_empty() {
        scenarios.iter().map(|s| s.controller.kind).collect()
    } else {
        kinds.clone()
    };
    for w in unread_keys("--set", &a.set, &judged) {
        eprintln!("warning: {w}");
    }
    let runs = variants(&scenarios, &kinds)?;
    let title = scenarios
        .iter()
        .map(|s| s.name.as_str())
        .collect::<Vec<_>>()
        .join(" vs ");
    let default_dir = format!(
        "{}-compare",
        scenarios
            .iter()
            .map(|s| s.name.as_str())
            .collect::<Vec<_>>()
            .join("-vs-")
    );
    finish(&a, &title, &default_dir, &runs)
}

/// Runs the labelled scenarios, writes the comparison, prints it and draws it if asked.
fn finish(
    a: &CompareArgs,
    title: &str,
    default_dir: &str,
    runs: &[(String, Scenario)],
) -> Result<ExitCode, Report> {
    let dir = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs").join(default_dir));
    let cmp = compare_variants(title, runs, &dir, a.every).map_err(Report::failed)?;
    out!("{}", cmp.to_markdown());
    outln!("\nwrote {}/{{comparison.json, comparison.csv, comparison.md}} and one run directory per entry", dir.display());
    if a.plot {
        let done: Vec<(String, &Scenario, &auvpf_sim::metrics::Metrics)> = runs
            .iter()
            .zip(&cmp.controllers)
            .map(|((label, s), e)| (label.clone(), s, &e.metrics))
            .collect();
        plot_after_run(&dir, &done)?;
    }
    let failed: Vec<&str> = cmp
        .controllers
        .iter()
        .filter(|e| e.status != "ok")
        .map(|e| e.name.as_str())
        .collect();
    if failed.is_empty() {
        Ok(ExitCode::SUCCESS)
    } else {
        eprintln!("error: failed runs: {}", failed.join(", "));
        Ok(ExitCode::from(EXIT_FAILED))
    }
}

/// The tune definition in `dir`, refusing a directory that is not a finished, intact tune.
fn tuned_def(dir: &Path) -> Result<TuneDef, Report> {
    let what = |reason: String| Report::input(format!("--tuned {}: {reason}", dir.display()));
    match integrity::verify_dir(dir) {
        Ok(DirState::Complete(m)) if m.kind != "tune" => {
            return Err(what(format!(
                "not a tune directory (its manifest.json says kind `{}`)",
                m.kind
            )))
        }
        Ok(_) => {}
        Err(e) => return Err(Report::input(format!("--tuned: {e}"))),
    }
    let def = tune::read_def(dir).map_err(what)?;
    if def.result.is_none() {
        return Err(what(
            "tune.toml has no result: the tune did not finish".into(),
        ));
    }
    Ok(def)
}

/// The `--set` overrides of a tune that are not the controller (which differs on purpose).
fn base_sets(def: &TuneDef) -> Vec<&str> {
    def.set
        .iter()
        .filter(|s| {
            s.split_once('=')
                .is_none_or(|(k, _)| k.trim() != "controller.kind")
        })
        .map(String::as_str)
        .collect()
}

/// What must be equal across the tunes of a fair comparison, as (name, value) pairs.
fn fairness(def: &TuneDef) -> Vec<(&'static str, String)> {
    vec![
        ("scenario", def.name.clone()),
        ("set", format!("{:?}", base_sets(def))),
        ("objective", def.objective.clone()),
        ("budget", def.budget.to_string()),
        ("robust", format!("{:?}", def.robust)),
        ("runs", def.runs.to_string()),
        ("aggregate", def.aggregate.name().to_string()),
    ]
}

/// `auvpf compare SCENARIO --tuned DIR…`: each directory's controller with its best values.
fn compare_tuned(a: &CompareArgs) -> Result<ExitCode, Report> {
    let [scenario] = a.scenarios.as_slice() else {
        return Err(Report::input(
            "--tuned compares controllers on one scenario: give exactly one SCENARIO",
        ));
    };
    let defs = a
        .tuned
        .iter()
        .map(|d| tuned_def(d))
        .collect::<Result<Vec<_>, _>>()?;
    let reference = fairness(&defs[0]);
    for (dir, def) in a.tuned.iter().zip(&defs).skip(1) {
        for ((key, want), (_, got)) in reference.iter().zip(fairness(def)) {
            if *want != got {
                return Err(Report::input(format!(
                    "--tuned: {} was tuned with another {key} ({got} vs {want} in {}); a fair \
                     comparison needs the same scenario, objective, budget and robust set",
                    dir.display(),
                    a.tuned[0].display()
                )));
            }
        }
    }
    let mut runs: Vec<(String, Scenario)> = Vec::new();
    for (dir, def) in a.tuned.iter().zip(&defs) {
        if runs.iter().any(|(l, _)| *l == def.controller) {
            return Err(Report::input(format!(
                "--tuned {}: a second tune of {}; compare one tune per controller",
                dir.display(),
                def.controller
            )));
        }
        let values = tune::tuned_values(def);
        let mut set = a.set.clone();
        for s in &a.set {
            let key = s.split_once('=').map_or(s.as_str(), |(k, _)| k).trim();
            if key == "controller.kind" || values.iter().any(|(k, _)| k == key) {
                return Err(Report::input(format!(
                    "--set {s}: `{key}` is set by the tune in {}",
                    dir.display()
                )));
            }
        }
        set.push(format!("controller.kind=\"{}\"", def.controller));
        set.extend(values.iter().map(|(k, v)| format!("{k}={v:?}")));
        let s = load(
            &ScenarioArgs {
                scenario: scenario.clone(),
                set,
            },
            None,
        )?;
        runs.push((def.controller.clone(), s));
    }
    let name = runs[0].1.name.clone();
    outln!(
        "tuned values (objective `{}`, budget {}):",
        defs[0].objective,
        defs[0].budget
    );
    for ((label, _), def) in runs.iter().zip(&defs) {
        let values: Vec<String> = tune::tuned_values(def)
            .iter()
            .map(|(k, v)| format!("{k} = {}", auvpf_campaign::compare::format_value(*v)))
            .collect();
        outln!("  {label}: {}", values.join(", "));
    }
    outln!("");
    finish(a, &name, &format!("{name}-tuned-compare"), &runs)
}
