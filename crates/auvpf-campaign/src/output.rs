//! Run directories: `trajectory.csv`, `summary.json`, `scenario.toml` and the
//! `manifest.json` that makes them one unit ([`crate::integrity`]).

use crate::integrity::{io_err, DirWriter};
pub use crate::integrity::{write_atomic, OutputError};
use auvpf_sim::faults::FaultEvent;
use auvpf_sim::metrics::Metrics;
use auvpf_sim::recorder::CsvSink;
use auvpf_sim::run::{self, RunError, RunOutcome, SupervisorOutcome};
use auvpf_sim::scenario::Scenario;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Controller machine name.
    pub controller: String,
    /// `"ok"`, `"surfaced"` (the hull broke the sea surface) or `"failed"`.
    pub status: String,
    /// Failure reason, null when ok.
    pub error: Option<String>,
    /// Metrics over every simulated sample.
    pub metrics: Metrics,
    /// The injected `[[faults]]` events (absent without faults; SPEC §16).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub faults: Vec<FaultEvent>,
    /// What the supervisor did (absent without `[supervisor]`; SPEC §16).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub supervisor: Option<SupervisorOutcome>,
}

impl Summary {
    /// From a run outcome.
    pub fn from_outcome(o: &RunOutcome) -> Self {
        Self {
            scenario: o.scenario.clone(),
            controller: o.controller.to_string(),
            status: o.status().to_string(),
            error: o.failure.as_ref().map(|f| f.to_string()),
            metrics: o.metrics.clone(),
            faults: o.faults.clone(),
            supervisor: o.supervisor.clone(),
        }
    }
}

/// Errors of [`run_to_dir`].
#[derive(Debug, thiserror::Error)]
pub enum RunDirError {
    /// The run itself.
    #[error(transparent)]
    Run(#[from] RunError),
    /// Writing the outputs.
    #[error(transparent)]
    Output(#[from] OutputError),
}

/// Runs `s` and writes its run directory as one unit (see [`crate::integrity`]); returns
/// the outcome (also when the run failed). An I/O error of the recorder (a full disk) is an
/// [`RunDirError::Output`], not a failed run, and leaves the directory marked incomplete.
pub fn run_to_dir(s: &Scenario, dir: &Path, every: u64) -> Result<RunOutcome, RunDirError> {
    run_to_dir_observed(s, dir, every, |_| {})
}

/// [`run_to_dir`], telling `on_row` the time of every recorded row (for a progress bar).
pub fn run_to_dir_observed(
    s: &Scenario,
    dir: &Path,
    every: u64,
    on_row: impl FnMut(f64),
) -> Result<RunOutcome, RunDirError> {
    // A scenario that cannot be built is refused before the directory is touched.
    let three_d = auvpf_sim::three_d::is_3d(s);
    let mut ctrl = if three_d {
        auvpf_sim::three_d::controller(s).map_err(RunError::from)?;
        None
    } else {
        Some(auvpf_sim::build::controller(s).map_err(RunError::from)?)
    };
    let mut w = DirWriter::begin(dir, "run")?;
    let mut traj = w.create("trajectory.csv")?;
    let mut sink = auvpf_sim::recorder::Observed {
        inner: CsvSink::new(&mut traj),
        on_row,
    };
    let result = match ctrl.as_mut() {
        Some(ctrl) => run::simulate_with(s, ctrl, every, &mut sink),
        None => auvpf_sim::three_d::simulate(s, every, &mut sink),
    };
    let outcome = match result {
        Ok(o) => o,
        Err(RunError::Io(e)) => return Err(io_err(traj.path())(e).into()),
        Err(e) => return Err(e.into()),
    };
    w.persist(traj)?;
    w.write(
        "summary.json",
        &summary_json(&Summary::from_outcome(&outcome)),
    )?;
    w.write("scenario.toml", s.to_toml().as_bytes())?;
    w.commit()?;
    Ok(outcome)
}

/// The text of `summary.json`.
pub fn summary_json(summary: &Summary) -> Vec<u8> {
    let mut json = serde_json::to_string_pretty(summary).expect("summary serializes");
    json.push('\n');
    json.into_bytes()
}
