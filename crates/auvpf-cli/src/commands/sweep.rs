//! `auvpf sweep` and `auvpf merge` (robustness campaigns).

use crate::cli::ScenarioArgs;
use crate::report::Report;
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
}

#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Shard directories.
    pub dirs: Vec<PathBuf>,
}

pub fn sweep(_a: SweepArgs) -> Result<ExitCode, Report> {
    Err(Report::input("sweep is not implemented yet"))
}

pub fn merge(_a: MergeArgs) -> Result<ExitCode, Report> {
    Err(Report::input("merge is not implemented yet"))
}
