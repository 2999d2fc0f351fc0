//! The CLI's top-level error report: a message and an exit code.

use auvpf_sim::ScenarioError;

/// Exit code for bad input (config, flags): nothing was run, nothing written.
pub const EXIT_INPUT: u8 = 2;
/// Exit code for a run that failed or an I/O error while writing.
pub const EXIT_FAILED: u8 = 1;

/// What `main` prints and returns.
#[derive(Debug)]
pub struct Report {
    pub code: u8,
    pub message: String,
}

impl Report {
    pub fn input(message: impl std::fmt::Display) -> Self {
        Self {
            code: EXIT_INPUT,
            message: message.to_string(),
        }
    }

    pub fn failed(message: impl std::fmt::Display) -> Self {
        Self {
            code: EXIT_FAILED,
            message: message.to_string(),
        }
    }
}

impl From<ScenarioError> for Report {
    fn from(e: ScenarioError) -> Self {
        Report::input(e)
    }
}
