//! The ready-to-paste `auvpf run SCENARIO --set k=v …` that re-runs one run of a sweep.

use super::plan::{Plan, RunParams, SweepDef};

impl Plan {
    /// A shell command that re-runs `p` alone with `auvpf run`.
    pub fn command(&self, p: &RunParams) -> String {
        rerun_command(self.def(), self.keys(), p)
    }
}

/// A shell command that re-runs `p` (of the sweep `def` varying `keys`) alone.
pub fn rerun_command(def: &SweepDef, keys: &[String], p: &RunParams) -> String {
    let mut args = vec!["auvpf".to_string(), "run".into(), def.scenario.clone()];
    for s in &def.set {
        args.extend(["--set".into(), s.clone()]);
    }
    for (k, v) in keys.iter().zip(&p.values) {
        args.extend(["--set".into(), format!("{k}={}", literal(v))]);
    }
    if let Some(c) = p.controller {
        args.extend(["--controller".into(), c.name().into()]);
    }
    args.iter()
        .map(|a| shell_quote(a))
        .collect::<Vec<_>>()
        .join(" ")
}

/// A value as `--set` reads it back exactly (floats in shortest round-trip form).
pub fn literal(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(f) => ryu::Buffer::new().format(*f).to_string(),
        toml::Value::String(s) if super::dist::parse_literal(s) == *v => s.clone(),
        other => other.to_string(),
    }
}

/// Quotes a shell word unless it is made of safe characters only.
pub fn shell_quote(word: &str) -> String {
    let safe = |c: char| c.is_ascii_alphanumeric() || "_-./:=+,@%".contains(c);
    if !word.is_empty() && word.chars().all(safe) {
        word.to_string()
    } else {
        format!("'{}'", word.replace('\'', r"'\''"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn literals_and_quoting() {
        assert_eq!(
            literal(&toml::Value::Float(0.1 + 0.2)),
            "0.30000000000000004"
        );
        assert_eq!(
            literal(&toml::Value::String("backstepping".into())),
            "backstepping"
        );
        assert_eq!(literal(&toml::Value::String("true".into())), "\"true\"");
        assert_eq!(shell_quote("a=b"), "a=b");
        assert_eq!(shell_quote("a b"), "'a b'");
        assert_eq!(shell_quote("it's"), r"'it'\''s'");
    }
}
