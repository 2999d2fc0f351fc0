//! Gains for your vehicle: a seeded, bounded, parallel optimiser over any scenario keys
//! (`auvpf tune`), nominal or robust.
//!
//! A tune is a base scenario (file + `--set`, optionally `--controller`), tuned keys
//! (`--param KEY=LO:HI[:log]`, see [`param`]), an objective (a weighted sum of
//! `summary.json` metrics, see [`objective`]; default [`default_objective`]), a budget of N
//! evaluations and a seed. Each *evaluation* is one candidate set of values. In robust mode
//! (`--robust KEY=DIST… --runs M`) a candidate is run on every run of the sweep
//! `auvpf sweep SCENARIO --runs M --vary KEY=DIST… --seed S` (the same distributions, the
//! same draws for every candidate: common random numbers) and its objective is the mean,
//! 95th percentile or maximum of the runs' objectives. A run that cannot be built (e.g.
//! ω·T ≥ 2) or diverges scores +∞, is recorded with its error, and the tune goes on.
//!
//! The optimiser is CMA-ES ([`cma`]) in the unit cube of the tuned coordinates (linear or
//! logarithmic per key), started at the scenario's own values clamped into the bounds. The
//! first candidate (evaluation 0) is that start itself, so the best is never worse than it.
//! The candidates of a generation run in parallel on the current rayon pool and are
//! recorded in their sampling order; every random number comes from the seed. The same
//! tune therefore writes byte-identical files on any number of threads.
//!
//! Outputs ([`run_tune`]), written as one unit ([`crate::integrity`]):
//! - `tune.csv`: one row per run (in robust mode M rows per evaluation): `evaluation`,
//!   `generation`, `replicate`, one column per tuned key, one per robust key, `objective`
//!   (the candidate's, after aggregation), `run_objective` (this run's), `status`, `error`,
//!   then every metric of `runs.csv`.
//! - `best.toml`: the resolved scenario with the best values (`auvpf run DIR/best.toml`
//!   re-runs the best candidate; in robust mode on the nominal plant).
//! - `tune.md`: start against best, the command, the optimiser's settings.
//! - `tune.toml`: the definition and the result ([`TuneDef`]), which
//!   `auvpf compare --tuned` reads.

pub mod cma;
mod error;
mod files;
pub mod objective;
pub mod param;
mod plan;
mod run;

pub use error::TuneError;
pub use files::{read_def, tuned_values, TUNE_FILES};
pub use objective::{default_objective, Aggregate, Objective};
pub use param::ParamSpec;
pub use plan::{
    Candidate, Event, RunResult, TuneDef, TunePlan, TuneReport, TuneResult, TuneSpec, MAX_RUNS,
};
pub use run::run_tune;
