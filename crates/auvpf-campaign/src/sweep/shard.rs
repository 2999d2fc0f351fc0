//! `--shard K/M`: the slice of a sweep's runs one cluster job computes.

use super::error::SweepError;
use serde::{Deserialize, Serialize};

/// Shard `index` of `count` (1-based): the runs with index ≡ `index` − 1 (mod `count`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shard {
    /// K, 1 ≤ K ≤ M.
    pub index: u64,
    /// M ≥ 1.
    pub count: u64,
}

impl Shard {
    /// Parses `K/M`.
    pub fn parse(s: &str) -> Result<Self, SweepError> {
        let bad = || {
            SweepError::option(
                "--shard",
                format!("expected K/M with 1 <= K <= M, got `{s}`"),
            )
        };
        let (k, m) = s.split_once('/').ok_or_else(bad)?;
        let shard = Shard {
            index: k.trim().parse().map_err(|_| bad())?,
            count: m.trim().parse().map_err(|_| bad())?,
        };
        shard.check()?;
        Ok(shard)
    }

    pub(crate) fn check(&self) -> Result<(), SweepError> {
        if self.index < 1 || self.index > self.count || self.count > i64::MAX as u64 {
            return Err(SweepError::option(
                "--shard",
                format!("expected K/M with 1 <= K <= M, got {self}"),
            ));
        }
        Ok(())
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}
