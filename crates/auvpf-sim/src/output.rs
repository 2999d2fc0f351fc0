//! Run directories: `trajectory.csv`, `summary.json`, `scenario.toml`, each written
//! under a temporary name and renamed into place, so a file that exists is complete.

use crate::metrics::Metrics;
use crate::recorder::CsvSink;
use crate::run::{self, RunError, RunOutcome};
use crate::scenario::Scenario;
use serde::{Deserialize, Serialize};
use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Controller machine name.
    pub controller: String,
    /// `"ok"` or `"failed"`.
    pub status: String,
    /// Failure reason, null when ok.
    pub error: Option<String>,
    /// Metrics over every simulated sample.
    pub metrics: Metrics,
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
        }
    }
}

/// I/O failure naming the file.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {source}")]
pub struct OutputError {
    /// The file or directory.
    pub path: PathBuf,
    /// The OS error.
    #[source]
    pub source: std::io::Error,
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

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError {
        path: path.to_path_buf(),
        source,
    }
}

fn temp_name(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

/// Writes `bytes` to `path` atomically (temporary file in the same directory, then rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let tmp = temp_name(path);
    let result = fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(bytes).and_then(|_| f.sync_all()))
        .and_then(|_| fs::rename(&tmp, path));
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result.map_err(io_err(path))
}

/// Runs `s` and writes its run directory; returns the outcome (also when it failed).
pub fn run_to_dir(s: &Scenario, dir: &Path, every: u64) -> Result<RunOutcome, RunDirError> {
    fs::create_dir_all(dir).map_err(io_err(dir))?;
    let traj = dir.join("trajectory.csv");
    let tmp = temp_name(&traj);
    let outcome = (|| {
        let file = fs::File::create(&tmp).map_err(io_err(&tmp))?;
        let mut sink = CsvSink::new(BufWriter::with_capacity(1 << 20, file));
        let outcome = run::simulate(s, every, &mut sink)?;
        let file = sink
            .into_inner()
            .into_inner()
            .map_err(|e| io_err(&tmp)(e.into_error()))?;
        file.sync_all().map_err(io_err(&tmp))?;
        fs::rename(&tmp, &traj).map_err(io_err(&traj))?;
        Ok::<_, RunDirError>(outcome)
    })();
    let outcome = match outcome {
        Ok(o) => o,
        Err(e) => {
            let _ = fs::remove_file(&tmp);
            return Err(e);
        }
    };
    write_summary(dir, &Summary::from_outcome(&outcome))?;
    write_atomic(&dir.join("scenario.toml"), s.to_toml().as_bytes())?;
    Ok(outcome)
}

/// Writes `DIR/summary.json`.
pub fn write_summary(dir: &Path, summary: &Summary) -> Result<(), OutputError> {
    let mut json = serde_json::to_string_pretty(summary).expect("summary serializes");
    json.push('\n');
    write_atomic(&dir.join("summary.json"), json.as_bytes())
}
