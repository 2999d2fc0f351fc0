//! The paper's scenarios, embedded from the repository's `scenarios/` folder.

use crate::error::ScenarioError;
use crate::scenario::Source;

/// (name, TOML text) of every built-in scenario.
pub const BUILTIN: [(&str, &str); 5] = [
    ("nominal", include_str!("../../../scenarios/nominal.toml")),
    (
        "uncertain",
        include_str!("../../../scenarios/uncertain.toml"),
    ),
    ("case1", include_str!("../../../scenarios/case1.toml")),
    ("case2", include_str!("../../../scenarios/case2.toml")),
    (
        "high-bandwidth",
        include_str!("../../../scenarios/high-bandwidth.toml"),
    ),
];

/// The TOML text of a built-in scenario.
pub fn builtin(name: &str) -> Option<&'static str> {
    BUILTIN.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// Comma-separated built-in names.
pub fn names() -> String {
    BUILTIN.map(|(n, _)| n).join(", ")
}

/// A built-in name, or a path to a `.toml` file.
pub fn resolve(arg: &str) -> Result<Source, ScenarioError> {
    if let Some(text) = builtin(arg) {
        return Ok(Source {
            origin: format!("builtin:{arg}"),
            text: text.to_string(),
        });
    }
    let path = std::path::Path::new(arg);
    let looks_like_path =
        arg.ends_with(".toml") || arg.contains(std::path::MAIN_SEPARATOR) || path.is_file();
    if !looks_like_path {
        return Err(ScenarioError::UnknownScenario {
            name: arg.into(),
            known: names(),
        });
    }
    let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Io {
        path: arg.into(),
        reason: e.to_string(),
    })?;
    Ok(Source {
        origin: arg.into(),
        text,
    })
}
