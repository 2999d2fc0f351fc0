//! Command-line definition.

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// Robust path-following control of underactuated AUVs in the vertical plane.
#[derive(Debug, Parser)]
#[command(name = "auvpf", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run one scenario and write trajectory.csv, summary.json and scenario.toml.
    Run(RunArgs),
    /// Run one scenario once per controller (same seed and disturbances) and tabulate the metrics.
    Compare(CompareArgs),
    /// List the built-in scenarios, or print one (`scenarios show NAME`).
    Scenarios(ScenariosArgs),
    /// Monte Carlo / grid campaign over perturbed parameters, seeds and gains.
    Sweep(crate::commands::sweep::SweepArgs),
    /// Merge shard directories of one sweep into the unsharded result.
    Merge(crate::commands::sweep::MergeArgs),
}

/// Options shared by everything that loads a scenario.
#[derive(Debug, Args, Clone)]
pub struct ScenarioArgs {
    /// A built-in scenario name (see `auvpf scenarios`) or a path to a .toml file.
    pub scenario: String,
    /// Override a scenario key, dotted as in the file: `--set controller.k1=2` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

#[derive(Debug, Args)]
pub struct RunArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Output directory [default: runs/<scenario name>].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Record every N-th sample (10 = 100 Hz at T = 1 ms). Metrics always use every sample.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..))]
    pub every: u64,
    /// Controller to use: eso-ntd-backstepping, backstepping or fuzzy-smc (same as --set controller.kind=NAME).
    #[arg(long)]
    pub controller: Option<String>,
    /// Do not print the metrics table.
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct CompareArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Comma-separated controllers [default: all three: eso-ntd-backstepping,backstepping,fuzzy-smc].
    #[arg(long, value_delimiter = ',')]
    pub controllers: Vec<String>,
    /// Output directory [default: runs/<scenario name>-compare].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Record every N-th sample in each controller's trajectory.csv.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..))]
    pub every: u64,
}

#[derive(Debug, Args)]
pub struct ScenariosArgs {
    #[command(subcommand)]
    pub action: Option<ScenariosAction>,
}

#[derive(Debug, Subcommand)]
pub enum ScenariosAction {
    /// Print a built-in scenario's TOML file.
    Show {
        /// Built-in scenario name.
        name: String,
    },
}
