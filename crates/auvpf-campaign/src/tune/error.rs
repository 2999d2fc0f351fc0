//! What can go wrong in a tune: bad input (exit 2), a failed write, the optimiser.

use crate::integrity::OutputError;
use auvpf_sim::ScenarioError;

/// Errors of a tune. Everything but [`TuneError::Output`] and [`TuneError::Optimiser`] is bad
/// input, found before anything runs or is written.
#[derive(Debug, thiserror::Error)]
pub enum TuneError {
    /// A `--param` argument that is malformed or names an unusable key.
    #[error("--param {arg}: {reason}")]
    Param {
        /// The argument (`KEY=LO:HI[:log]`).
        arg: String,
        /// Why it is refused.
        reason: String,
    },
    /// The objective.
    #[error("--objective: {0}")]
    Objective(String),
    /// A `--robust` argument.
    #[error("--robust {arg}: {reason}")]
    Robust {
        /// The argument (`KEY=DIST`).
        arg: String,
        /// Why it is refused.
        reason: String,
    },
    /// Another option with a bad value.
    #[error("{option}: {reason}")]
    Option {
        /// The option (`--budget`).
        option: &'static str,
        /// Why it is refused.
        reason: String,
    },
    /// The base scenario.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// Writing the outputs failed.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// The optimiser itself failed (a bug, not bad input).
    #[error("optimiser: {0}")]
    Optimiser(String),
}

impl TuneError {
    /// Whether this is bad input (exit code 2) rather than a failure while running.
    pub fn is_input(&self) -> bool {
        !matches!(self, TuneError::Output(_) | TuneError::Optimiser(_))
    }

    pub(crate) fn option(option: &'static str, reason: impl Into<String>) -> Self {
        TuneError::Option {
            option,
            reason: reason.into(),
        }
    }
}
