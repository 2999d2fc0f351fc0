//! Errors of the simulation layer.

/// A scenario that cannot be run. Every variant names where the problem is.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// Malformed TOML (the message carries line and column).
    #[error("{origin}: {message}")]
    Syntax {
        /// File or built-in name.
        origin: String,
        /// Parser message with line and column.
        message: String,
    },
    /// A key with a wrong type, an unknown key, or an impossible value.
    #[error("{}{reason}", if key.is_empty() { String::new() } else { format!("`{key}`: ") })]
    Invalid {
        /// Dotted key (`controller.eso.omega1`), empty for the top level.
        key: String,
        /// Why it is refused.
        reason: String,
    },
    /// A `--set` argument that is not `KEY=VALUE`.
    #[error("--set {assignment}: {reason}")]
    Override {
        /// The argument as given.
        assignment: String,
        /// Why it is refused.
        reason: String,
    },
    /// No built-in scenario of that name.
    #[error("unknown scenario `{name}`{suggestion}; built-in scenarios are: {known} (or give a path to a .toml file)")]
    UnknownScenario {
        /// The name asked for.
        name: String,
        /// `"; did you mean `x`?"` or empty.
        suggestion: String,
        /// Comma-separated valid names.
        known: String,
    },
    /// A scenario file that cannot be read.
    #[error("cannot read {path}: {reason}")]
    Io {
        /// Path.
        path: String,
        /// OS error.
        reason: String,
    },
}

/// The first line of a message, trimmed (serde and toml append context lines that
/// repeat the key already named).
pub fn first_line(message: &str) -> String {
    message
        .lines()
        .next()
        .unwrap_or_default()
        .trim()
        .to_string()
}

impl ScenarioError {
    /// An invalid value at the dotted `key`, for `reason`.
    pub fn invalid(key: impl Into<String>, reason: impl Into<String>) -> Self {
        ScenarioError::Invalid {
            key: key.into(),
            reason: reason.into(),
        }
    }
}
