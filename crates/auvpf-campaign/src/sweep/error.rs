//! What can go wrong in a sweep or a merge: bad input (exit 2) or a failed write.

use super::dist::VarySpec;
use crate::output::OutputError;
use auvpf_sim::ScenarioError;
use std::path::PathBuf;
/// Errors of sweeps and merges. Everything but [`SweepError::Output`] is bad input.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A `--vary` argument that is malformed or names an unusable key.
    #[error("--vary {arg}: {reason}")]
    Vary {
        /// The argument (`KEY=DIST`).
        arg: String,
        /// Why it is refused.
        reason: String,
    },
    /// Another option with a bad value.
    #[error("{option}: {reason}")]
    Option {
        /// The option (`--shard`).
        option: &'static str,
        /// Why it is refused.
        reason: String,
    },
    /// The base scenario.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// Directories that cannot be merged (different sweeps, missing or duplicate shards).
    #[error("merge: {0}")]
    Merge(String),
    /// A sweep directory file that cannot be read or is malformed.
    #[error("{path}: {reason}")]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// `--resume` of a directory whose interrupted sweep has another definition.
    #[error("--resume: {0}")]
    Resume(String),
    /// Writing the outputs failed (a full disk, an I/O error): the sweep stopped; what it
    /// had finished is kept for `--resume`.
    #[error(transparent)]
    Output(#[from] OutputError),
}

impl SweepError {
    pub(crate) fn option(option: &'static str, reason: impl Into<String>) -> Self {
        SweepError::Option {
            option,
            reason: reason.into(),
        }
    }

    /// Whether this is bad input (exit code 2) rather than an I/O failure.
    pub fn is_input(&self) -> bool {
        !matches!(self, SweepError::Output(_))
    }
}

/// `--vary` error for `spec`.
pub(crate) fn vary_err(spec: &VarySpec, reason: impl Into<String>) -> SweepError {
    SweepError::Vary {
        arg: spec.to_string(),
        reason: reason.into(),
    }
}
