//! A tune's definition and plan: what the user asked for ([`TuneSpec`]), resolved and
//! checked ([`TunePlan`]), and what each evaluation gave.

use super::cma;
use super::error::TuneError;
use super::objective::{default_objective, Aggregate, Objective};
use super::param::ParamSpec;
use crate::sweep::{SweepError, SweepSpec};
use auvpf_sim::controllers::{unread_keys, unread_reason};
use auvpf_sim::keys;
use auvpf_sim::metrics::Metrics;
use auvpf_sim::recorder::NullSink;
use auvpf_sim::scenario::{first_line, ControllerKind, PathConfig, Scenario};
use auvpf_sim::three_d::simulate_scenario as simulate;
use auvpf_sim::{builtin, ScenarioError};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Largest number of runs (evaluations × runs per evaluation) one tune may make.
pub const MAX_RUNS: u64 = crate::sweep::plan::MAX_RUNS;

/// What the user asked for (the command line of `auvpf tune`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TuneSpec {
    /// Built-in scenario name or path to a `.toml` file.
    pub scenario: String,
    /// Base `KEY=VALUE` overrides.
    pub set: Vec<String>,
    /// The controller to tune (`controller.kind`), if not the scenario's own.
    pub controller: Option<String>,
    /// `KEY=LO:HI[:log]` specs, at least one.
    pub params: Vec<String>,
    /// The objective; None: [`default_objective`] of the base scenario.
    pub objective: Option<String>,
    /// Evaluations, ≥ 1.
    pub budget: u64,
    /// Seed of the optimiser and of the robust draws, ≤ 2⁶³ − 1.
    pub seed: u64,
    /// CMA-ES population λ; None: [`cma::default_population`].
    pub population: Option<u64>,
    /// `KEY=DIST` specs of robust mode (the syntax of `--vary`).
    pub robust: Vec<String>,
    /// `--runs M` of robust mode.
    pub runs: Option<u64>,
    /// `--aggregate` of robust mode (`mean`, `p95`, `max`); None: mean.
    pub aggregate: Option<String>,
}

/// The resolved definition and the result of a tune, as written to `tune.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TuneDef {
    /// The scenario argument as given (built-in name or path).
    pub scenario: String,
    /// Where the scenario text came from (`builtin:remus-tanh` or the path).
    pub origin: String,
    /// Scenario name.
    pub name: String,
    /// The tuned controller (machine name).
    pub controller: String,
    /// `--set` overrides, as given.
    pub set: Vec<String>,
    /// `--param` specs, canonical (`controller.k1=0.5:10:log`).
    pub params: Vec<String>,
    /// The objective as used (the default written out).
    pub objective: String,
    /// `--budget`: evaluations.
    pub budget: u64,
    /// `--seed`.
    pub seed: u64,
    /// CMA-ES population λ of the first run (restarts double it).
    pub population: u64,
    /// `--robust` specs as given (empty: nominal).
    pub robust: Vec<String>,
    /// `--runs M` of robust mode (1 in nominal mode).
    pub runs: u64,
    /// Runs per evaluation: 1, or every run of the robust sweep (M × its grid points).
    pub runs_per_evaluation: u64,
    /// How the runs of an evaluation are combined (robust mode).
    pub aggregate: Aggregate,
    /// The optimiser.
    pub optimiser: String,
    /// A command that repeats this tune (without `--out`, `-j`, `-q`).
    pub command: String,
    /// Filled in when the tune has finished.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub result: Option<TuneResult>,
}

/// The result part of `tune.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TuneResult {
    /// Evaluations made.
    pub evaluations: u64,
    /// Generations evaluated (over all restarts).
    pub generations: u64,
    /// Evaluations that scored +∞.
    pub failed: u64,
    /// Index of the best evaluation (the lowest objective; the first of ties).
    pub best_evaluation: u64,
    /// Its objective (`inf` if every evaluation failed).
    pub best_objective: f64,
    /// The objective of evaluation 0, the start.
    pub start_objective: f64,
    /// Best value per tuned key, in `params` order.
    pub best: toml::Table,
    /// Start value per tuned key (the scenario's, clamped into the bounds).
    pub start: toml::Table,
}

/// The compiled tune: validated keys, objective and robust set, ready to run.
#[derive(Debug, Clone)]
pub struct TunePlan {
    pub(super) def: TuneDef,
    pub(super) base: Scenario,
    pub(super) base_table: toml::Table,
    pub(super) params: Vec<ParamSpec>,
    pub(super) objective: Objective,
    pub(super) robust_keys: Vec<String>,
    /// One list of values (in `robust_keys` order) per run of a candidate; one empty list
    /// in nominal mode.
    pub(super) robust_values: Vec<Vec<toml::Value>>,
    pub(super) start: Vec<f64>,
    pub(super) clamped: Vec<bool>,
}

fn param_err(arg: &str, reason: impl Into<String>) -> TuneError {
    TuneError::Param {
        arg: arg.to_string(),
        reason: reason.into(),
    }
}

/// The value of a tuned key in `table` (the resolved base), or why it cannot be tuned.
fn tunable_value(table: &toml::Table, key: &str) -> Result<f64, String> {
    match keys::get(table, key) {
        Some(toml::Value::Float(v)) => Ok(*v),
        Some(toml::Value::Integer(_)) => Err(format!(
            "`{key}` is an integer key; tune takes real-valued keys only"
        )),
        Some(toml::Value::Table(_)) => Err(format!("`{key}` is a table, not a scalar key")),
        Some(other) => Err(format!(
            "`{key}` is a {} key, not a number",
            other.type_str()
        )),
        None => {
            let mut t = table.clone();
            let reason = match keys::set(&mut t, key, toml::Value::Float(0.0)) {
                Err(e) => first_line(&e.to_string()),
                Ok(()) => match Scenario::from_table(t) {
                    Err(ScenarioError::Invalid { reason, .. }) => first_line(&reason),
                    _ => "not a key of this scenario".into(),
                },
            };
            Err(format!("unknown key `{key}`: {reason}"))
        }
    }
}

impl TuneSpec {
    /// Loads the scenario and compiles the tune, refusing anything invalid before any run.
    /// Returns the plan and the warnings of the base scenario and of the robust sweep.
    pub fn resolve(&self) -> Result<(TunePlan, Vec<String>), TuneError> {
        let source = builtin::resolve(&self.scenario)?;
        let mut overrides = self.set.clone();
        if let Some(name) = &self.controller {
            let kind = ControllerKind::parse(name.trim())
                .map_err(|e| TuneError::option("--controller", first_line(&e.to_string())))?;
            let conflict = self.set.iter().find(|a| {
                a.split_once('=').is_some_and(|(k, v)| {
                    k.trim() == "controller.kind" && v.trim().trim_matches('"') != kind.name()
                })
            });
            if let Some(set) = conflict {
                return Err(TuneError::option(
                    "--controller",
                    format!("conflicts with --set {set}: give the controller once"),
                ));
            }
            overrides.push(format!("controller.kind=\"{}\"", kind.name()));
        }
        let (base, mut warnings) = Scenario::load(&source, &overrides)?;
        if self.seed > i64::MAX as u64 {
            return Err(TuneError::option(
                "--seed",
                format!("must be <= {}", i64::MAX),
            ));
        }
        if self.budget == 0 {
            return Err(TuneError::option(
                "--budget",
                "must be at least 1 evaluation",
            ));
        }
        warnings.extend(unread_keys("--set", &self.set, &[base.controller.kind]));
        warnings.extend(unread_keys(
            "--robust",
            &self.robust,
            &[base.controller.kind],
        ));
        let base_table = match toml::Value::try_from(&base) {
            Ok(toml::Value::Table(t)) => t,
            _ => return Err(ScenarioError::invalid("", "scenario does not serialize").into()),
        };
        // Tuned keys.
        if self.params.is_empty() {
            return Err(TuneError::option(
                "--param",
                "give at least one KEY=LO:HI[:log] to tune",
            ));
        }
        let mut params: Vec<ParamSpec> = Vec::new();
        let mut start = Vec::new();
        let mut clamped = Vec::new();
        for arg in &self.params {
            let p = ParamSpec::parse(arg).map_err(|e| param_err(arg, e.0))?;
            if params.iter().any(|q| q.key == p.key) {
                return Err(param_err(arg, format!("`{}` is tuned twice", p.key)));
            }
            let v = tunable_value(&base_table, &p.key).map_err(|r| param_err(arg, r))?;
            if let Some(reason) = unread_reason(&p.key, &[base.controller.kind]) {
                return Err(param_err(arg, reason));
            }
            let inside = v.clamp(p.lo, p.hi);
            clamped.push(inside != v);
            start.push(inside);
            params.push(p);
        }
        // Objective.
        let text = match &self.objective {
            Some(t) => t.clone(),
            None => default_objective(&base),
        };
        let objective = Objective::parse(&text).map_err(|e| TuneError::Objective(e.0))?;
        // A 3-D run has no `eso_rms` metrics (SPEC §17 reports no true uncertainties).
        let has_observer = !auvpf_sim::three_d::is_3d(&base)
            && auvpf_sim::run::estimates_uncertainties(&auvpf_sim::build::controller(&base)?);
        let step_path = matches!(base.path, PathConfig::Step(_));
        objective
            .check_defined(has_observer, step_path)
            .map_err(|e| TuneError::Objective(e.0))?;
        // Robust set: the runs of the equivalent sweep.
        let aggregate = match &self.aggregate {
            Some(a) => Aggregate::parse(a).map_err(|r| TuneError::option("--aggregate", r))?,
            None => Aggregate::Mean,
        };
        let (robust_keys, robust_values, runs, per_evaluation) = if self.robust.is_empty() {
            if self.runs.is_some() || self.aggregate.is_some() {
                return Err(TuneError::option(
                    if self.runs.is_some() {
                        "--runs"
                    } else {
                        "--aggregate"
                    },
                    "only applies to robust mode: add --robust KEY=DIST",
                ));
            }
            (Vec::new(), vec![Vec::new()], 1, 1)
        } else {
            let m = self.runs.ok_or_else(|| {
                TuneError::option(
                    "--runs",
                    "robust mode needs the number of runs per evaluation (--runs M)",
                )
            })?;
            if m == 0 {
                return Err(TuneError::option("--runs", "must be >= 1"));
            }
            let sweep = SweepSpec {
                scenario: self.scenario.clone(),
                set: overrides.clone(),
                runs: m,
                seed: self.seed,
                vary: self.robust.clone(),
                controllers: Vec::new(),
                shard: None,
            };
            let (plan, w) = sweep.resolve().map_err(|e| match e {
                SweepError::Vary { arg, reason } => TuneError::Robust { arg, reason },
                SweepError::Scenario(s) => TuneError::Scenario(s),
                SweepError::Option {
                    option: "--runs",
                    reason,
                } => TuneError::option("--runs", reason),
                other => TuneError::option("--robust", other.to_string()),
            })?;
            for (arg, key) in self.robust.iter().zip(plan.keys()) {
                if params.iter().any(|p| &p.key == key) {
                    return Err(TuneError::Robust {
                        arg: arg.clone(),
                        reason: format!(
                            "`{key}` is also tuned (--param); a key is either tuned or perturbed"
                        ),
                    });
                }
            }
            // The base scenario's own warnings are already in `warnings`.
            warnings.extend(
                w.into_iter()
                    .filter(|x| !warnings.contains(x))
                    .collect::<Vec<_>>(),
            );
            let values: Vec<Vec<toml::Value>> =
                plan.indices().map(|i| plan.params(i).values).collect();
            (plan.keys().to_vec(), values, m, plan.total())
        };
        let total = self
            .budget
            .checked_mul(per_evaluation)
            .filter(|n| *n <= MAX_RUNS);
        if total.is_none() {
            return Err(TuneError::option(
                "--budget",
                format!(
                    "{} evaluations x {per_evaluation} runs each exceeds the limit of {MAX_RUNS} runs",
                    self.budget
                ),
            ));
        }
        let population = match self.population {
            Some(p) if p < 2 => {
                return Err(TuneError::option("--population", "must be >= 2"));
            }
            Some(p) => p,
            None => cma::default_population(params.len()),
        };
        if population > self.budget {
            // Issue 20, item 8: capped without a word, and the repeat command said the
            // capped number.
            warnings.push(format!(
                "--population {population} exceeds --budget {}: one generation of {} evaluations is all the budget allows",
                self.budget, self.budget
            ));
        }
        let population = population.min(self.budget);
        let def = TuneDef {
            scenario: self.scenario.clone(),
            origin: source.origin,
            name: base.name.clone(),
            controller: base.controller.kind.name().to_string(),
            set: self.set.clone(),
            params: params.iter().map(ParamSpec::to_string).collect(),
            objective: objective.text.clone(),
            budget: self.budget,
            seed: self.seed,
            population,
            robust: self.robust.clone(),
            runs,
            runs_per_evaluation: per_evaluation,
            aggregate,
            optimiser: OPTIMISER.to_string(),
            command: String::new(),
            result: None,
        };
        let mut plan = TunePlan {
            def,
            base,
            base_table,
            params,
            objective,
            robust_keys,
            robust_values,
            start,
            clamped,
        };
        plan.def.command = plan.command(self);
        Ok((plan, warnings))
    }
}

/// The optimiser, as `tune.toml` and `tune.md` name it.
pub const OPTIMISER: &str = "CMA-ES (cmaes 0.2, active CMA-ES with its default parameters) in the unit cube of the tuned coordinates, mirrored at the bounds, sigma0 = 0.25, IPOP restarts";

/// What happened in one run of a candidate.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// Why the run failed (invalid scenario, divergence); None when ok.
    pub error: Option<String>,
    /// Why an ok run scores +∞ (an undefined metric), if it does.
    pub note: Option<String>,
    /// Metrics of an ok run.
    pub metrics: Option<Metrics>,
    /// The run's objective (+∞ when failed or undefined).
    pub objective: f64,
}

/// One evaluation: a candidate and its runs.
#[derive(Debug, Clone)]
pub struct Candidate {
    /// Evaluation index, 0-based (0 is the start).
    pub index: u64,
    /// Generation (0: the start and CMA-ES's first generation).
    pub generation: u64,
    /// The tuned keys' values, in [`TunePlan::params`] order.
    pub values: Vec<f64>,
    /// One result per run (one in nominal mode).
    pub runs: Vec<RunResult>,
    /// The aggregate objective.
    pub objective: f64,
}

/// What [`run_tune`](super::run_tune) reports while it runs (from worker threads for `Run`).
#[derive(Debug, Clone, Copy)]
pub enum Event {
    /// One run finished.
    Run,
    /// A generation finished: evaluations so far, best objective so far and its index.
    Generation {
        /// Evaluations done.
        evaluations: u64,
        /// Best objective so far.
        best: f64,
        /// Its evaluation index.
        best_index: u64,
    },
}

/// What a finished tune wrote.
#[derive(Debug, Clone)]
pub struct TuneReport {
    /// The definition with its result.
    pub def: TuneDef,
    /// Evaluation 0.
    pub start: Candidate,
    /// The best evaluation.
    pub best: Candidate,
}

impl TunePlan {
    /// The definition (without result).
    pub fn def(&self) -> &TuneDef {
        &self.def
    }

    /// The base scenario (file, `--set`, `--controller`).
    pub fn base(&self) -> &Scenario {
        &self.base
    }

    /// The tuned keys.
    pub fn params(&self) -> &[ParamSpec] {
        &self.params
    }

    /// The objective.
    pub fn objective(&self) -> &Objective {
        &self.objective
    }

    /// The robust keys (empty in nominal mode).
    pub fn robust_keys(&self) -> &[String] {
        &self.robust_keys
    }

    /// Runs per evaluation.
    pub fn runs_per_evaluation(&self) -> usize {
        self.robust_values.len()
    }

    /// The start values (the scenario's, clamped into the bounds) and, per key, whether it
    /// had to be clamped.
    pub fn start(&self) -> (&[f64], &[bool]) {
        (&self.start, &self.clamped)
    }

    fn command(&self, spec: &TuneSpec) -> String {
        use crate::sweep::command::shell_quote;
        let mut a: Vec<String> = vec!["auvpf".into(), "tune".into(), spec.scenario.clone()];
        if let Some(c) = &spec.controller {
            a.extend(["--controller".into(), c.trim().to_string()]);
        }
        for s in &spec.set {
            a.extend(["--set".into(), s.clone()]);
        }
        for p in &self.def.params {
            a.extend(["--param".into(), p.clone()]);
        }
        a.extend(["--objective".into(), self.def.objective.clone()]);
        a.extend(["--budget".into(), self.def.budget.to_string()]);
        a.extend(["--seed".into(), self.def.seed.to_string()]);
        if spec.population.is_some() {
            a.extend(["--population".into(), self.def.population.to_string()]);
        }
        if !spec.robust.is_empty() {
            for r in &spec.robust {
                a.extend(["--robust".into(), r.clone()]);
            }
            a.extend(["--runs".into(), spec.runs.unwrap_or(1).to_string()]);
            a.extend(["--aggregate".into(), self.def.aggregate.name().into()]);
        }
        a.iter()
            .map(|w| shell_quote(w))
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// The scenario of a candidate's run: the base with the tuned values and the run's robust
    /// values, deserialized and validated.
    pub fn scenario(&self, values: &[f64], run: usize) -> Result<Scenario, ScenarioError> {
        let mut t = self.base_table.clone();
        for (p, v) in self.params.iter().zip(values) {
            keys::set(&mut t, &p.key, toml::Value::Float(*v))?;
        }
        if let Some(r) = self.robust_values.get(run) {
            for (k, v) in self.robust_keys.iter().zip(r) {
                keys::set(&mut t, k, v.clone())?;
            }
        }
        let s = Scenario::from_table(t)?;
        s.validate()?;
        Ok(s)
    }

    /// The best candidate's scenario on the nominal plant (the base with the values), for
    /// `best.toml`; not validated (a start that is invalid is still written).
    pub fn tuned_scenario(&self, values: &[f64]) -> Result<Scenario, ScenarioError> {
        let mut t = self.base_table.clone();
        for (p, v) in self.params.iter().zip(values) {
            keys::set(&mut t, &p.key, toml::Value::Float(*v))?;
        }
        Scenario::from_table(t)
    }

    /// Runs one run of a candidate (metrics only).
    pub fn run_one(&self, values: &[f64], run: usize) -> RunResult {
        let failed = |e: String| RunResult {
            error: Some(e),
            note: None,
            metrics: None,
            objective: f64::INFINITY,
        };
        let s = match self.scenario(values, run) {
            Ok(s) => s,
            Err(e) => return failed(format!("invalid parameters: {e}")),
        };
        let outcome = match simulate(&s, u64::MAX, &mut NullSink) {
            Ok(o) => o,
            Err(e) => return failed(e.to_string()),
        };
        if let Some(f) = outcome.failure {
            return failed(f.to_string());
        }
        let (objective, note) = match self.objective.evaluate(&outcome.metrics) {
            Ok(j) => (j, None),
            Err(why) => (f64::INFINITY, Some(format!("objective is +inf: {why}"))),
        };
        RunResult {
            error: None,
            note,
            metrics: Some(outcome.metrics),
            objective,
        }
    }

    /// Evaluates candidates in parallel on the current rayon pool (every run of every
    /// candidate is one task), returned in the order given.
    pub fn evaluate(
        &self,
        first_index: u64,
        generation: u64,
        candidates: &[Vec<f64>],
        on_event: &(dyn Fn(Event) + Sync),
    ) -> Vec<Candidate> {
        let m = self.runs_per_evaluation();
        let results: Vec<RunResult> = (0..candidates.len() * m)
            .into_par_iter()
            .map(|task| {
                let r = self.run_one(&candidates[task / m], task % m);
                on_event(Event::Run);
                r
            })
            .collect();
        let mut results = results.into_iter();
        candidates
            .iter()
            .enumerate()
            .map(|(i, values)| {
                let runs: Vec<RunResult> = results.by_ref().take(m).collect();
                let objs: Vec<f64> = runs.iter().map(|r| r.objective).collect();
                Candidate {
                    index: first_index + i as u64,
                    generation,
                    values: values.clone(),
                    objective: self.def.aggregate.apply(&objs),
                    runs,
                }
            })
            .collect()
    }
}
