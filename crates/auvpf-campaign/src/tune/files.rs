//! The files of a tune directory: `tune.csv` rows, `best.toml`, `tune.md`, `tune.toml`.

use super::error::TuneError;
use super::plan::{Candidate, TuneDef, TunePlan, TuneReport};
use crate::compare::{format_value, md_escape};
use crate::integrity::{DirWriter, OutputError};
use crate::sweep::csv::{metric_names, sanitize, value_cell};
use std::path::Path;

/// The files [`super::run_tune`] writes (besides `manifest.json`).
pub const TUNE_FILES: [&str; 4] = ["tune.csv", "best.toml", "tune.md", "tune.toml"];

/// Metrics shown in `tune.md` besides the objective's own.
const KEY_METRICS: [&str; 7] = [
    "z_e.iae",
    "z_e.steady_max_abs",
    "settling_time_z_e",
    "u_err.iae",
    "effort_F_q",
    "tv_F_q",
    "saturation_F_q",
];

/// A float as a CSV cell: shortest round-trip form, `inf` for +∞, empty for NaN.
fn float_cell(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else {
        ryu::Buffer::new().format(v).to_string()
    }
}

/// The column layout of `tune.csv`.
#[derive(Debug, Clone)]
pub struct Layout {
    header: String,
    metrics: Vec<String>,
}

impl Layout {
    /// The layout for `plan`.
    pub fn of(plan: &TunePlan) -> Self {
        let with_fins = plan.base().vehicle.actuators().is_some()
            || plan.robust_keys().iter().any(|k| k == "vehicle.preset");
        let metrics = metric_names(with_fins);
        let mut cols: Vec<String> = ["evaluation", "generation", "replicate"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        cols.extend(plan.params().iter().map(|p| p.key.clone()));
        cols.extend(plan.robust_keys().iter().cloned());
        cols.extend(
            ["objective", "run_objective", "status", "error"]
                .iter()
                .map(|s| s.to_string()),
        );
        cols.extend(metrics.iter().cloned());
        Self {
            header: cols.join(","),
            metrics,
        }
    }

    /// The header line (without newline).
    pub fn header(&self) -> String {
        self.header.clone()
    }

    /// Appends the candidate's rows (one per run, each ending in a newline) to `out`.
    pub fn rows(&self, plan: &TunePlan, c: &Candidate, out: &mut String) {
        let mut buf = ryu::Buffer::new();
        for (r, run) in c.runs.iter().enumerate() {
            let mut cells = vec![c.index.to_string(), c.generation.to_string(), r.to_string()];
            cells.extend(c.values.iter().map(|v| float_cell(*v)));
            if let Some(vals) = plan.robust_values.get(r) {
                cells.extend(vals.iter().map(value_cell));
            }
            cells.push(float_cell(c.objective));
            cells.push(float_cell(run.objective));
            cells.push(if run.error.is_none() { "ok" } else { "failed" }.into());
            cells.push(sanitize(
                run.error.as_deref().or(run.note.as_deref()).unwrap_or(""),
            ));
            match &run.metrics {
                Some(m) => {
                    let vals = m.scalars();
                    for name in &self.metrics {
                        let v = vals.iter().find(|(n, _)| n == name).map(|(_, v)| *v);
                        cells.push(match v {
                            Some(v) if !v.is_nan() => buf.format(v).to_string(),
                            _ => String::new(),
                        });
                    }
                }
                None => cells.extend(self.metrics.iter().map(|_| String::new())),
            }
            out.push_str(&cells.join(","));
            out.push('\n');
        }
    }
}

/// `{key = value}` for the tuned keys, in order.
pub(super) fn value_table(plan: &TunePlan, values: &[f64]) -> toml::Table {
    plan.params()
        .iter()
        .zip(values)
        .map(|(p, v)| (p.key.clone(), toml::Value::Float(*v)))
        .collect()
}

/// The values of a finished tune's best candidate as `(key, value)`, in `params` order.
pub fn tuned_values(def: &TuneDef) -> Vec<(String, f64)> {
    let Some(r) = &def.result else {
        return Vec::new();
    };
    r.best
        .iter()
        .filter_map(|(k, v)| Some((k.clone(), v.as_float()?)))
        .collect()
}

/// Reads `dir/tune.toml` (the directory's integrity is the caller's to check).
pub fn read_def(dir: &Path) -> Result<TuneDef, String> {
    let path = dir.join("tune.toml");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    toml::from_str(&text).map_err(|e| format!("{}: {}", path.display(), e.message()))
}

/// The candidate's aggregate of metric `name` over its runs (undefined or failed runs count
/// as +∞, as in the objective).
fn aggregate_metric(plan: &TunePlan, c: &Candidate, name: &str) -> f64 {
    let vals: Vec<f64> = c
        .runs
        .iter()
        .map(|r| {
            r.metrics
                .as_ref()
                .and_then(|m| m.scalars().into_iter().find(|(n, _)| n == name))
                .map_or(
                    f64::INFINITY,
                    |(_, v)| if v.is_nan() { f64::INFINITY } else { v },
                )
        })
        .collect();
    plan.def().aggregate.apply(&vals)
}

fn md_value(v: f64) -> String {
    if v == f64::INFINITY {
        "+inf".into()
    } else {
        format_value(v)
    }
}

/// The text of `tune.md`.
fn markdown(plan: &TunePlan, report: &TuneReport) -> String {
    let def = &report.def;
    let result = def.result.as_ref().expect("a finished tune has a result");
    let mut s = format!(
        "# Tune of `{}` with `{}`\n\n```sh\n{}\n```\n\n",
        def.name, def.controller, def.command
    );
    s += &format!("Objective (minimised): `{}`", def.objective);
    let m = plan.runs_per_evaluation();
    if def.robust.is_empty() {
        s += ", one run per evaluation.\n\n";
    } else {
        use crate::sweep::command::shell_quote;
        let mut sweep = vec![
            "auvpf".to_string(),
            "sweep".into(),
            def.scenario.clone(),
            "--set".into(),
            format!("controller.kind={}", def.controller),
        ];
        for set in &def.set {
            sweep.extend(["--set".into(), set.clone()]);
        }
        sweep.extend([
            "--runs".into(),
            def.runs.to_string(),
            "--seed".into(),
            def.seed.to_string(),
        ]);
        for r in &def.robust {
            sweep.extend(["--vary".into(), r.clone()]);
        }
        let sweep: Vec<String> = sweep.iter().map(|w| shell_quote(w)).collect();
        s += &format!(
            ", the **{}** over {m} runs per evaluation: the runs of `{}` \
             (the same draws for every candidate).\n\n",
            def.aggregate.name(),
            sweep.join(" ")
        );
    }
    s += &format!(
        "Optimiser: {}; population {}, {} generations, {} evaluations ({} scored +inf), seed {}.\n\n",
        def.optimiser, def.population, result.generations, result.evaluations, result.failed, def.seed
    );
    s += &format!(
        "Best: evaluation {} (generation {}). `auvpf run best.toml` in this directory re-runs it{}.\n\n",
        report.best.index,
        report.best.generation,
        if def.robust.is_empty() {
            ""
        } else {
            " on the nominal plant"
        }
    );
    s += "| parameter | range | start | best |\n|---|---|---:|---:|\n";
    let (_, clamped) = plan.start();
    for (i, p) in plan.params().iter().enumerate() {
        let note = if clamped[i] {
            " (clamped into the range)"
        } else {
            ""
        };
        s += &format!(
            "| {} | {} … {}{} | {}{note} | {} |\n",
            md_escape(&p.key),
            format_value(p.lo),
            format_value(p.hi),
            if p.log { " (log)" } else { "" },
            format_value(report.start.values[i]),
            format_value(report.best.values[i]),
        );
    }
    let agg = if def.robust.is_empty() {
        String::new()
    } else {
        format!(" ({} over {m} runs)", def.aggregate.name())
    };
    s += &format!(
        "\n| metric{agg} | start | best |\n|---|---:|---:|\n| objective | {} | {} |\n",
        md_value(report.start.objective),
        md_value(report.best.objective)
    );
    let mut names: Vec<&str> = plan.objective().metrics();
    for k in KEY_METRICS {
        if !names.contains(&k) {
            names.push(k);
        }
    }
    for n in names {
        s += &format!(
            "| {} | {} | {} |\n",
            md_escape(n),
            md_value(aggregate_metric(plan, &report.start, n)),
            md_value(aggregate_metric(plan, &report.best, n))
        );
    }
    let failed = report
        .best
        .runs
        .iter()
        .filter(|r| r.objective == f64::INFINITY)
        .count();
    if failed > 0 {
        s += &format!(
            "\n{failed} of the best evaluation's {m} runs scored +inf (failed, or an undefined metric); see tune.csv.\n"
        );
    }
    s
}

/// Writes `best.toml`, `tune.md` and `tune.toml` (`tune.csv` is streamed by the caller).
pub(super) fn write_results(
    plan: &TunePlan,
    report: &TuneReport,
    unit: &mut DirWriter,
) -> Result<(), TuneError> {
    let best = plan.tuned_scenario(&report.best.values)?;
    let r = report.def.result.as_ref().expect("finished");
    let header = format!(
        "# auvpf tune: the best of {} evaluations (evaluation {}, objective {} = {}).\n\
         # `auvpf run best.toml` re-runs it{}.\n",
        r.evaluations,
        r.best_evaluation,
        report.def.objective,
        md_value(r.best_objective),
        if report.def.robust.is_empty() {
            ""
        } else {
            " on the nominal plant (robust mode)"
        }
    );
    unit.write(
        "best.toml",
        format!("{header}{}", best.to_toml()).as_bytes(),
    )?;
    unit.write("tune.md", markdown(plan, report).as_bytes())?;
    let body = toml::to_string(&report.def).map_err(|e| {
        TuneError::Output(OutputError {
            path: unit.dir().join("tune.toml"),
            source: std::io::Error::other(e.to_string()),
        })
    })?;
    unit.write(
        "tune.toml",
        format!("# auvpf tune definition and result; `auvpf compare --tuned` reads it.\n{body}")
            .as_bytes(),
    )?;
    Ok(())
}
