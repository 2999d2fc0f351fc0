//! The plan of a sweep: which parameter values and controller each run index gets.
//!
//! Run indices are laid out as `index = (point·N + replicate)·C + c`, where `point`
//! enumerates the Cartesian product of the axes (`grid`, `list`; the first `--vary` axis
//! varies slowest), `replicate` = 0 … N−1 (`--runs N`) and `c` the controller (`C` = number
//! of `--controllers`, 1 without). Random keys are drawn from
//! `Rng::seed(splitmix64_r(seed))`, the `r`-th SplitMix64 output from the sweep seed, so a
//! replicate sees the same random draws at every grid point and with every controller
//! (common random numbers: differences between controllers or grid points are not masked by
//! different disturbances). Every value depends only on the definition and the index.
//!
//! This module holds the definition and its validation; the parts live beside it: the
//! samplers in `sweep::sampler`, the index arithmetic in [`super::layout`] and the
//! re-run command in [`super::command`].

use super::dist::{Distribution, VarySpec};
use super::error::{vary_err, SweepError};
use super::layout;
pub use super::layout::replicate_seed;
pub use super::sampler::ColumnType;
use super::sampler::{coerce, key_type, uniform, KeyType, Sampler};
use super::shard::Shard;
use crate::output::{run_to_dir, OutputError, RunDirError};
use auvpf_sim::metrics::Metrics;
use auvpf_sim::recorder::NullSink;
use auvpf_sim::rng::Rng;
use auvpf_sim::run::RunOutcome;
use auvpf_sim::scenario::{first_line, ControllerKind, Scenario};
use auvpf_sim::three_d::simulate_scenario as simulate;
use auvpf_sim::ScenarioError;
use auvpf_sim::{batch, keys};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Largest number of runs (all shards together) a sweep may have.
pub const MAX_RUNS: u64 = 100_000_000;

/// The resolved definition of a sweep, as written to `sweep.toml`. Two shards belong to the
/// same sweep exactly when their definitions are equal apart from `shard`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepDef {
    /// The scenario argument as given (built-in name or path).
    pub scenario: String,
    /// Where the scenario text came from (`builtin:case2` or the path).
    pub origin: String,
    /// Scenario name.
    pub name: String,
    /// Base `--set KEY=VALUE` overrides, applied before any variation.
    pub set: Vec<String>,
    /// `--runs N`: replicates per grid point.
    pub runs: u64,
    /// `--seed S` of the per-replicate RNGs.
    pub seed: u64,
    /// `--vary KEY=DIST` arguments as given.
    pub vary: Vec<String>,
    /// `--controllers` (machine names); empty = the scenario's own controller.
    pub controllers: Vec<String>,
    /// Total runs of the whole (unsharded) sweep: N × grid points × controllers.
    pub total_runs: u64,
    /// This directory's shard, if sharded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<Shard>,
    /// The base scenario: the file with `set` applied, every default written out.
    pub base: Scenario,
}

/// The parameters of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunParams {
    /// Run index, 0-based, over the whole sweep.
    pub index: u64,
    /// Grid point (index into the Cartesian product of the axes).
    pub point: u64,
    /// Replicate r = 0 … N−1 at this grid point.
    pub replicate: u64,
    /// The controller of this run, when `--controllers` was given.
    pub controller: Option<ControllerKind>,
    /// One value per varied key, in [`Plan::keys`] order.
    pub values: Vec<toml::Value>,
}

/// What happened in one run.
#[derive(Debug, Clone)]
pub struct RunRecord {
    /// Its parameters.
    pub params: RunParams,
    /// Why it failed (invalid drawn scenario, divergence); None when ok.
    pub error: Option<String>,
    /// Metrics of a successful run; None when failed.
    pub metrics: Option<Metrics>,
}

impl RunRecord {
    /// Whether the run succeeded.
    pub fn ok(&self) -> bool {
        self.error.is_none()
    }
}

/// The compiled sweep: validated keys and distributions, ready to produce any run.
#[derive(Debug, Clone)]
pub struct Plan {
    def: SweepDef,
    keys: Vec<String>,
    samplers: Vec<Sampler>,
    points: u64,
    controllers: Vec<ControllerKind>,
    base: toml::Table,
}

impl Plan {
    /// Compiles a definition: checks every key, distribution and controller, computes the
    /// run count (and stores it in the definition's `total_runs`).
    pub fn new(def: SweepDef) -> Result<Self, SweepError> {
        def.base.validate()?;
        let base = match toml::Value::try_from(&def.base) {
            Ok(toml::Value::Table(t)) => t,
            _ => return Err(ScenarioError::invalid("", "scenario does not serialize").into()),
        };
        if def.runs == 0 {
            return Err(SweepError::option("--runs", "must be >= 1"));
        }
        let controllers = ControllerKind::parse_list(&def.controllers)
            .map_err(|reason| SweepError::option("--controllers", reason))?;
        let mut plan = Plan {
            def,
            keys: Vec::new(),
            samplers: Vec::new(),
            points: 1,
            controllers,
            base,
        };
        for arg in plan.def.vary.clone() {
            plan.add(&arg)?;
        }
        plan.def.total_runs = plan.count_runs()?;
        if let Some(s) = plan.def.shard {
            s.check()?;
        }
        Ok(plan)
    }

    fn count_runs(&self) -> Result<u64, SweepError> {
        let c = self.controllers.len().max(1) as u64;
        self.points
            .checked_mul(self.def.runs)
            .and_then(|n| n.checked_mul(c))
            .filter(|n| *n <= MAX_RUNS)
            .ok_or_else(|| {
                SweepError::option(
                    "--runs",
                    format!(
                        "{} runs x {} grid points x {c} controllers exceeds the limit of {MAX_RUNS} runs",
                        self.def.runs, self.points
                    ),
                )
            })
    }

    fn add(&mut self, arg: &str) -> Result<(), SweepError> {
        let spec = VarySpec::parse(arg).map_err(|e| SweepError::Vary {
            arg: arg.to_string(),
            reason: e.0,
        })?;
        if self.keys.contains(&spec.key) {
            return Err(vary_err(&spec, "this key is varied twice"));
        }
        if spec.key == "controller.kind" && !self.controllers.is_empty() {
            return Err(vary_err(
                &spec,
                "cannot vary controller.kind together with --controllers",
            ));
        }
        // Name the argument as the user wrote it.
        let sampler = self.compile(&spec).map_err(|e| match e {
            SweepError::Vary { reason, .. } => SweepError::Vary {
                arg: arg.to_string(),
                reason,
            },
            other => other,
        })?;
        if let Some(n) = sampler.axis_len() {
            self.points = self
                .points
                .checked_mul(n)
                .filter(|p| *p <= MAX_RUNS)
                .ok_or_else(|| vary_err(&spec, "too many grid points"))?;
        }
        self.keys.push(spec.key);
        self.samplers.push(sampler);
        Ok(())
    }

    /// Whether the base scenario is 3-D (SPEC §17): its runs.csv then leads with the
    /// 3-D metric columns.
    pub fn is_3d(&self) -> bool {
        auvpf_sim::three_d::is_3d(&self.def.base)
    }

    /// Whether a run may be on a vehicle with stern planes (the base's, or a varied
    /// preset): its runs.csv then has the stern-plane metric columns.
    pub fn may_have_fins(&self) -> bool {
        self.def.base.vehicle.actuators().is_some()
            || self.keys.iter().any(|k| k == "vehicle.preset")
    }

    /// The base value of the key, or an error that names the key (serde's own message,
    /// listing the valid fields, when the key does not exist).
    fn base_value(&self, spec: &VarySpec) -> Result<&toml::Value, SweepError> {
        match keys::get(&self.base, &spec.key) {
            Some(toml::Value::Table(_)) => Err(vary_err(
                spec,
                format!("`{}` is a table, not a scalar key", spec.key),
            )),
            Some(v) => Ok(v),
            None => {
                let mut t = self.base.clone();
                let reason = match keys::set(&mut t, &spec.key, toml::Value::Float(0.0))
                    .and_then(|_| Scenario::from_table(t))
                {
                    Err(ScenarioError::Invalid { reason, .. }) => first_line(&reason),
                    _ => "not a key of this scenario".into(),
                };
                Err(vary_err(
                    spec,
                    format!("unknown key `{}`: {reason}", spec.key),
                ))
            }
        }
    }

    /// Applies one value to the base scenario and deserializes (and, if `full`, validates).
    fn check_value(&self, key: &str, value: toml::Value, full: bool) -> Result<(), String> {
        let mut t = self.base.clone();
        keys::set(&mut t, key, value).map_err(|e| first_line(&e.to_string()))?;
        let s = Scenario::from_table(t).map_err(|e| first_line(&e.to_string()))?;
        if full {
            s.validate().map_err(|e| first_line(&e.to_string()))?;
        }
        Ok(())
    }

    fn check_values(
        &self,
        spec: &VarySpec,
        vals: &[toml::Value],
        full: bool,
    ) -> Result<(), SweepError> {
        for v in vals {
            self.check_value(&spec.key, v.clone(), full)
                .map_err(|r| vary_err(spec, format!("value {v}: {r}")))?;
        }
        Ok(())
    }

    fn compile(&self, spec: &VarySpec) -> Result<Sampler, SweepError> {
        let base = self.base_value(spec)?;
        let ty = key_type(base);
        let numeric = || match ty {
            KeyType::Other(t) => Err(vary_err(
                spec,
                format!(
                    "`{}` is a {t} key; only choice and list apply to it",
                    spec.key
                ),
            )),
            _ => Ok(()),
        };
        let sampler = match &spec.dist {
            Distribution::Uniform { lo, hi } => {
                numeric()?;
                uniform(spec, *lo, *hi, ty)?
            }
            Distribution::Normal { mean, sd } => {
                numeric()?;
                Sampler::Normal {
                    mean: *mean,
                    sd: *sd,
                    ty,
                }
            }
            Distribution::ScaleUniform { lo, hi } => {
                numeric()?;
                let b = base
                    .as_float()
                    .or(base.as_integer().map(|i| i as f64))
                    .unwrap_or(0.0);
                Sampler::ScaleUniform {
                    base: b,
                    lo: *lo,
                    hi: *hi,
                    ty,
                }
            }
            Distribution::Grid { lo, hi, steps } => {
                numeric()?;
                if *steps > MAX_RUNS {
                    return Err(vary_err(spec, format!("more than {MAX_RUNS} grid points")));
                }
                Sampler::Grid {
                    lo: *lo,
                    hi: *hi,
                    steps: *steps,
                    ty,
                }
            }
            Distribution::Choice(v) => Sampler::Choice(coerce(v, ty)),
            Distribution::List(v) => Sampler::List(coerce(v, ty)),
            Distribution::Seq { start, step } => {
                numeric()?;
                self.seq(spec, start, step, ty)?
            }
        };
        sampler
            .check_integer_range()
            .map_err(|r| vary_err(spec, format!("`{}`: {r}", spec.key)))?;
        self.precheck(spec, &sampler)?;
        Ok(sampler)
    }

    fn seq(
        &self,
        spec: &VarySpec,
        start: &toml::Value,
        step: &toml::Value,
        ty: KeyType,
    ) -> Result<Sampler, SweepError> {
        let as_f = |v: &toml::Value| {
            v.as_float()
                .or(v.as_integer().map(|i| i as f64))
                .unwrap_or(0.0)
        };
        if ty != KeyType::Integer {
            return Ok(Sampler::SeqFloat {
                start: as_f(start),
                step: as_f(step),
            });
        }
        let (Some(a), Some(b)) = (start.as_integer(), step.as_integer()) else {
            return Err(vary_err(
                spec,
                format!(
                    "`{}` is an integer key; START and STEP must be integers",
                    spec.key
                ),
            ));
        };
        let last = (self.def.runs - 1)
            .try_into()
            .ok()
            .and_then(|n: i64| b.checked_mul(n))
            .and_then(|d| a.checked_add(d));
        if last.is_none() {
            return Err(vary_err(spec, "the sequence overflows a 64-bit integer"));
        }
        Ok(Sampler::SeqInt { start: a, step: b })
    }

    /// Refuses up front what can be known to be wrong: every value of a finite set must
    /// give a valid scenario; random and sequence values must at least have the right type.
    fn precheck(&self, spec: &VarySpec, s: &Sampler) -> Result<(), SweepError> {
        let mut rng = Rng::seed(0);
        match s {
            Sampler::Choice(v) => self.check_values(spec, v, true),
            Sampler::List(v) => self.check_values(spec, v, true),
            Sampler::Grid { steps, .. } => {
                let ends = [s.value(&mut rng, 0, 0), s.value(&mut rng, steps - 1, 0)];
                self.check_values(spec, &ends, true)
            }
            Sampler::SeqInt { .. } | Sampler::SeqFloat { .. } => {
                let first = s.value(&mut rng, 0, 0);
                let last = s.value(&mut rng, 0, self.def.runs - 1);
                self.check_values(spec, &[first, last], false)
            }
            _ => {
                let sample = s.value(&mut rng, 0, 0);
                self.check_values(spec, &[sample], false)
            }
        }
    }

    /// The definition (with `total_runs` filled in).
    pub fn def(&self) -> &SweepDef {
        &self.def
    }

    /// The varied keys, in `--vary` order.
    pub fn keys(&self) -> &[String] {
        &self.keys
    }

    /// The type of each varied key's column, in [`Plan::keys`] order.
    pub fn key_types(&self) -> Vec<ColumnType> {
        self.samplers.iter().map(Sampler::column_type).collect()
    }

    /// The `--controllers`, in order (empty: the scenario's own).
    pub fn controllers(&self) -> &[ControllerKind] {
        &self.controllers
    }

    /// Whether replicates differ (some key is random or a `seq`).
    pub fn has_replicate_variation(&self) -> bool {
        self.samplers.iter().any(|s| s.axis_len().is_none())
    }

    /// Number of grid points (1 without axes).
    pub fn points(&self) -> u64 {
        self.points
    }

    /// Total runs of the whole sweep.
    pub fn total(&self) -> u64 {
        self.def.total_runs
    }

    /// The run indices of this plan's shard (all of them when unsharded), ascending.
    pub fn indices(&self) -> impl Iterator<Item = u64> + '_ {
        layout::shard_indices(self.def.shard, self.total())
    }

    /// Number of runs in this plan's shard.
    pub fn shard_len(&self) -> u64 {
        layout::shard_len(self.def.shard, self.total())
    }

    /// The parameters of run `index` (any index below [`Plan::total`]).
    pub fn params(&self, index: u64) -> RunParams {
        let c = self.controllers.len().max(1) as u64;
        let pos = layout::position(index, self.def.runs, c);
        let coords = layout::coordinates(pos.point, self.samplers.iter().map(Sampler::axis_len));
        let mut rng = Rng::seed(replicate_seed(self.def.seed, pos.replicate));
        let values = self
            .samplers
            .iter()
            .zip(coords)
            .map(|(s, coord)| s.value(&mut rng, coord, pos.replicate))
            .collect();
        RunParams {
            index,
            point: pos.point,
            replicate: pos.replicate,
            controller: self.controllers.get(pos.controller as usize).copied(),
            values,
        }
    }

    /// The scenario of a run: the base with the run's values (and controller) applied,
    /// deserialized and validated.
    pub fn scenario(&self, p: &RunParams) -> Result<Scenario, ScenarioError> {
        let mut t = self.base.clone();
        for (k, v) in self.keys.iter().zip(&p.values) {
            keys::set(&mut t, k, v.clone())?;
        }
        if let Some(c) = p.controller {
            keys::set(
                &mut t,
                "controller.kind",
                toml::Value::String(c.name().into()),
            )?;
        }
        let s = Scenario::from_table(t)?;
        s.validate()?;
        Ok(s)
    }

    /// Runs one index. With `trajectories = Some((dir, every))` the run directory
    /// `dir/<index>/` is written; otherwise nothing is recorded. A run that cannot be built
    /// or diverges is a failed record; only an I/O error is an `Err`.
    pub fn run(
        &self,
        index: u64,
        trajectories: Option<(&Path, u64)>,
    ) -> Result<RunRecord, OutputError> {
        let params = self.params(index);
        let outcome = match self.scenario(&params) {
            Err(e) => Err(format!("invalid parameters: {e}")),
            Ok(s) => match trajectories {
                None => simulate(&s, u64::MAX, &mut NullSink).map_err(|e| e.to_string()),
                Some((dir, every)) => match run_to_dir(&s, &dir.join(index.to_string()), every) {
                    Err(RunDirError::Output(e)) => return Err(e),
                    other => other.map_err(|e| e.to_string()),
                },
            },
        };
        Ok(record(params, outcome))
    }

    /// Runs the `indices` (metrics only) with [`auvpf_sim::batch::simulate_batch`]:
    /// `lanes` in-scope runs at a time in lock-step, the others one by one; each record
    /// equals [`Plan::run`]'s (`tests/sweep_lanes.rs`). `lanes` is one of
    /// [`auvpf_sim::batch::LANE_CHOICES`].
    pub fn run_lanes(&self, indices: &[u64], lanes: usize) -> Vec<RunRecord> {
        let params: Vec<RunParams> = indices.iter().map(|&i| self.params(i)).collect();
        let scenarios: Vec<Result<Scenario, String>> = params
            .iter()
            .map(|p| {
                self.scenario(p)
                    .map_err(|e| format!("invalid parameters: {e}"))
            })
            .collect();
        let valid: Vec<&Scenario> = scenarios.iter().filter_map(|s| s.as_ref().ok()).collect();
        let mut outcomes = batch::simulate_batch(&valid, lanes).into_iter();
        params
            .into_iter()
            .zip(scenarios)
            .map(|(p, s)| {
                let outcome = match s {
                    Err(e) => Err(e),
                    Ok(_) => outcomes
                        .next()
                        .expect("one outcome per valid scenario")
                        .map_err(|e| e.to_string()),
                };
                record(p, outcome)
            })
            .collect()
    }

    /// Where the run directories of `--keep-trajectories` go.
    pub fn trajectories_dir(out: &Path) -> PathBuf {
        out.join("runs")
    }
}

/// The record of a run from its outcome: a failed run (invalid, diverged, surfaced) has
/// its reason and no metrics.
fn record(params: RunParams, outcome: Result<RunOutcome, String>) -> RunRecord {
    let (error, metrics) = match outcome {
        Err(e) => (Some(e), None),
        Ok(o) => match o.failure {
            Some(f) => (Some(f.to_string()), None),
            None => (None, Some(o.metrics)),
        },
    };
    RunRecord {
        params,
        error,
        metrics,
    }
}
