//! The crate's error type.

use std::path::PathBuf;

/// Everything that can stop [`plot_dir`](crate::plot_dir) or
/// [`write_report`](crate::write_report). Every variant names the file (or directory) involved
/// and the reason. Missing optional columns or files are *not* errors: they become one-line
/// notices in [`PlotReport::skipped`](crate::PlotReport::skipped).
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// A file or directory could not be read, written or created.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The underlying I/O error.
        source: std::io::Error,
    },
    /// The directory holds none of `trajectory.csv`, `comparison.json` or `runs.csv`.
    #[error(
        "{}: not an auvpf output directory (no trajectory.csv, comparison.json or runs.csv)",
        path.display()
    )]
    UnknownDir {
        /// The directory.
        path: PathBuf,
    },
    /// A CSV file is malformed (ragged row, unparsable number, missing header, …).
    #[error("{}:{line}: {reason}", path.display())]
    Csv {
        /// The CSV file.
        path: PathBuf,
        /// 1-based line number (1 is the header).
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// A JSON file does not parse.
    #[error("{}: invalid JSON: {source}", path.display())]
    Json {
        /// The JSON file.
        path: PathBuf,
        /// The parser's error.
        source: serde_json::Error,
    },
    /// A TOML file does not parse.
    #[error("{}: invalid TOML: {reason}", path.display())]
    Toml {
        /// The TOML file.
        path: PathBuf,
        /// The parser's message.
        reason: String,
    },
    /// A file parses but does not have the expected content (e.g. no `t` column).
    #[error("{}: {reason}", path.display())]
    Content {
        /// The file.
        path: PathBuf,
        /// What is missing or wrong.
        reason: String,
    },
    /// Drawing or encoding a figure failed.
    #[error("{}: cannot render figure: {reason}", path.display())]
    Render {
        /// The figure's output file (or its name, for figures rendered in memory).
        path: PathBuf,
        /// The backend's message.
        reason: String,
    },
    /// The embedded font could not be registered with the text renderer.
    #[error("embedded font DejaVu Sans could not be registered")]
    Font,
    /// A [`PlotOptions`](crate::PlotOptions) field is out of range.
    #[error("invalid plot option: {reason}")]
    Options {
        /// Which option and why.
        reason: String,
    },
}

impl PlotError {
    /// Wraps an I/O error with the path it concerns.
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            source,
        }
    }

    /// A content error for `path`.
    pub(crate) fn content(path: impl Into<PathBuf>, reason: impl Into<String>) -> Self {
        Self::Content {
            path: path.into(),
            reason: reason.into(),
        }
    }
}
