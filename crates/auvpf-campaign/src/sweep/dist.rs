//! The distributions of `--vary KEY=DIST` and their parsing.
//!
//! | syntax | meaning |
//! |---|---|
//! | `uniform:LO:HI` | uniform on [LO, HI] (on an integer key: each integer in [⌈LO⌉, ⌊HI⌋] equally likely) |
//! | `normal:MEAN:SD` | normal with standard deviation SD ≥ 0 (rounded on an integer key) |
//! | `scale-uniform:LO:HI` | the scenario's own value × uniform on [LO, HI] |
//! | `choice:A,B,…` | one of the values, equally likely (TOML literals, as `--set`) |
//! | `grid:LO:HI:STEPS` | STEPS ≥ 2 evenly spaced points including both ends (an axis) |
//! | `list:A,B,…` | exactly these values, each once (an axis) |
//! | `seq:START[:STEP]` | START + STEP·r for replicate r = 0, 1, … (STEP defaults to 1) |
//!
//! `uniform`, `normal`, `scale-uniform` and `choice` are *random*: drawn afresh for every
//! replicate. `grid` and `list` are *axes*: the sweep visits every point of their Cartesian
//! product. `seq` is deterministic per replicate (`disturbance.seed=seq:1` gives seeds
//! 1, 2, …, N).

use std::fmt;

/// Every syntax, for error messages.
pub const SYNTAX: &str = "uniform:LO:HI, normal:MEAN:SD, scale-uniform:LO:HI, choice:A,B,..., \
                          grid:LO:HI:STEPS, list:A,B,... or seq:START[:STEP]";

/// A distribution of values for one scenario key.
#[derive(Debug, Clone, PartialEq)]
pub enum Distribution {
    /// Uniform on [lo, hi].
    Uniform {
        /// Lower bound (in the key's unit).
        lo: f64,
        /// Upper bound (in the key's unit).
        hi: f64,
    },
    /// Normal with mean `mean` and standard deviation `sd` (key's unit).
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation, ≥ 0.
        sd: f64,
    },
    /// The scenario's resolved value times a factor uniform on [lo, hi].
    ScaleUniform {
        /// Lower factor.
        lo: f64,
        /// Upper factor.
        hi: f64,
    },
    /// One of these values, equally likely.
    Choice(Vec<toml::Value>),
    /// `steps` evenly spaced points from `lo` to `hi` inclusive.
    Grid {
        /// First point.
        lo: f64,
        /// Last point.
        hi: f64,
        /// Number of points, ≥ 2.
        steps: u64,
    },
    /// Exactly these values, in order.
    List(Vec<toml::Value>),
    /// START + STEP·r for replicate r.
    Seq {
        /// Value of replicate 0 (TOML integer or float).
        start: toml::Value,
        /// Increment per replicate (TOML integer or float).
        step: toml::Value,
    },
}

/// Why a distribution string was refused (the caller adds the key).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct DistError(pub String);

fn err<T>(msg: impl Into<String>) -> Result<T, DistError> {
    Err(DistError(msg.into()))
}

/// A finite number, or an error naming what it was meant to be.
fn number(what: &str, text: &str, syntax: &str) -> Result<f64, DistError> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => err(format!(
            "{what} `{text}` is not a finite number; expected {syntax}"
        )),
    }
}

/// Splits `args` into exactly `n` `:`-separated fields.
fn fields<'a>(args: &'a str, n: usize, syntax: &str) -> Result<Vec<&'a str>, DistError> {
    let parts: Vec<&str> = args.split(':').collect();
    if parts.len() != n {
        return err(format!(
            "expected {syntax} ({n} field{} after the name), got `{args}`",
            if n == 1 { "" } else { "s" }
        ));
    }
    Ok(parts)
}

fn bounds(args: &str, syntax: &str) -> Result<(f64, f64), DistError> {
    let f = fields(args, 2, syntax)?;
    let (lo, hi) = (number("LO", f[0], syntax)?, number("HI", f[1], syntax)?);
    if lo > hi {
        return err(format!(
            "LO > HI ({lo} > {hi}); expected {syntax} with LO <= HI"
        ));
    }
    Ok((lo, hi))
}

/// A TOML literal if it parses as one (`1.5`, `true`, `"x"`), else a bare string,
/// exactly as `--set` reads values.
pub fn parse_literal(raw: &str) -> toml::Value {
    format!("v = {raw}")
        .parse::<toml::Table>()
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(raw.to_string()))
}

fn values(args: &str, syntax: &str) -> Result<Vec<toml::Value>, DistError> {
    let mut out = Vec::new();
    for item in args.split(',') {
        let item = item.trim();
        if item.is_empty() {
            return err(format!("empty value in `{args}`; expected {syntax}"));
        }
        let v = parse_literal(item);
        if item.starts_with(['[', '{'])
            || matches!(
                v,
                toml::Value::Array(_) | toml::Value::Table(_) | toml::Value::Datetime(_)
            )
        {
            return err(format!("`{item}` is not a scalar value; expected {syntax}"));
        }
        out.push(v);
    }
    Ok(out)
}

fn numeric_literal(what: &str, text: &str, syntax: &str) -> Result<toml::Value, DistError> {
    match parse_literal(text.trim()) {
        v @ toml::Value::Integer(_) => Ok(v),
        toml::Value::Float(f) if f.is_finite() => Ok(toml::Value::Float(f)),
        _ => err(format!(
            "{what} `{text}` is not a finite number; expected {syntax}"
        )),
    }
}

impl Distribution {
    /// Parses `uniform:0.7:1.3`, `choice:a,b`, … (see the module doc).
    pub fn parse(spec: &str) -> Result<Self, DistError> {
        let (name, args) = spec.split_once(':').unwrap_or((spec, ""));
        match name.trim() {
            "uniform" => {
                let (lo, hi) = bounds(args, "uniform:LO:HI")?;
                Ok(Self::Uniform { lo, hi })
            }
            "scale-uniform" => {
                let (lo, hi) = bounds(args, "scale-uniform:LO:HI")?;
                Ok(Self::ScaleUniform { lo, hi })
            }
            "normal" => Self::parse_normal(args),
            "grid" => Self::parse_grid(args),
            "choice" => Ok(Self::Choice(values(args, "choice:A,B,...")?)),
            "list" => Ok(Self::List(values(args, "list:A,B,...")?)),
            "seq" => Self::parse_seq(args),
            other => err(format!(
                "unknown distribution `{other}`; expected one of {SYNTAX}"
            )),
        }
    }

    fn parse_normal(args: &str) -> Result<Self, DistError> {
        const S: &str = "normal:MEAN:SD";
        let f = fields(args, 2, S)?;
        let (mean, sd) = (number("MEAN", f[0], S)?, number("SD", f[1], S)?);
        if sd < 0.0 {
            return err(format!("SD < 0 ({sd}); expected {S} with SD >= 0"));
        }
        Ok(Self::Normal { mean, sd })
    }

    fn parse_grid(args: &str) -> Result<Self, DistError> {
        const S: &str = "grid:LO:HI:STEPS";
        let f = fields(args, 3, S)?;
        let (lo, hi) = (number("LO", f[0], S)?, number("HI", f[1], S)?);
        let steps: u64 = f[2].trim().parse().map_err(|_| {
            DistError(format!(
                "STEPS `{}` is not a whole number; expected {S}",
                f[2]
            ))
        })?;
        if steps < 2 {
            return err(format!("STEPS = {steps} < 2; expected {S} with STEPS >= 2"));
        }
        if lo >= hi {
            return err(format!(
                "LO >= HI ({lo} >= {hi}); expected {S} with LO < HI"
            ));
        }
        Ok(Self::Grid { lo, hi, steps })
    }

    fn parse_seq(args: &str) -> Result<Self, DistError> {
        const S: &str = "seq:START[:STEP]";
        let parts: Vec<&str> = args.split(':').collect();
        if args.is_empty() || parts.len() > 2 {
            return err(format!("expected {S}, got `{args}`"));
        }
        let start = numeric_literal("START", parts[0], S)?;
        let step = match parts.get(1) {
            Some(s) => numeric_literal("STEP", s, S)?,
            None => toml::Value::Integer(1),
        };
        Ok(Self::Seq { start, step })
    }

    /// Whether the sweep enumerates every value (`grid`, `list`) rather than drawing.
    pub fn is_axis(&self) -> bool {
        matches!(self, Self::Grid { .. } | Self::List(_))
    }

    /// Whether each replicate draws a fresh value from the run's RNG.
    pub fn is_random(&self) -> bool {
        matches!(
            self,
            Self::Uniform { .. }
                | Self::Normal { .. }
                | Self::ScaleUniform { .. }
                | Self::Choice(_)
        )
    }
}

fn fmt_values(f: &mut fmt::Formatter<'_>, vals: &[toml::Value]) -> fmt::Result {
    let text: Vec<String> = vals
        .iter()
        .map(|v| match v {
            toml::Value::String(s) => s.clone(),
            other => other.to_string(),
        })
        .collect();
    f.write_str(&text.join(","))
}

impl fmt::Display for Distribution {
    /// The canonical spelling, which [`Distribution::parse`] reads back.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Uniform { lo, hi } => write!(f, "uniform:{lo}:{hi}"),
            Self::Normal { mean, sd } => write!(f, "normal:{mean}:{sd}"),
            Self::ScaleUniform { lo, hi } => write!(f, "scale-uniform:{lo}:{hi}"),
            Self::Grid { lo, hi, steps } => write!(f, "grid:{lo}:{hi}:{steps}"),
            Self::Choice(v) => {
                f.write_str("choice:")?;
                fmt_values(f, v)
            }
            Self::List(v) => {
                f.write_str("list:")?;
                fmt_values(f, v)
            }
            Self::Seq { start, step } => write!(f, "seq:{start}:{step}"),
        }
    }
}

/// One `--vary KEY=DIST` argument.
#[derive(Debug, Clone, PartialEq)]
pub struct VarySpec {
    /// Dotted scenario key, as for `--set`.
    pub key: String,
    /// Its distribution.
    pub dist: Distribution,
}

impl VarySpec {
    /// Parses `KEY=DIST`; the error names the argument.
    pub fn parse(arg: &str) -> Result<Self, DistError> {
        let Some((key, dist)) = arg.split_once('=') else {
            return err(
                "expected KEY=DIST, e.g. plant.scale.m33=uniform:0.7:1.3; DIST is one of "
                    .to_string()
                    + SYNTAX,
            );
        };
        let key = key.trim();
        if key.is_empty() || key.split('.').any(|p| p.trim().is_empty()) {
            return err(format!("`{key}` is not a dotted scenario key"));
        }
        Ok(Self {
            key: key.to_string(),
            dist: Distribution::parse(dist.trim())?,
        })
    }
}

impl fmt::Display for VarySpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}={}", self.key, self.dist)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_every_kind() {
        assert_eq!(
            Distribution::parse("uniform:0.7:1.3").unwrap(),
            Distribution::Uniform { lo: 0.7, hi: 1.3 }
        );
        assert_eq!(
            Distribution::parse("normal:-5:1").unwrap(),
            Distribution::Normal {
                mean: -5.0,
                sd: 1.0
            }
        );
        assert_eq!(
            Distribution::parse("grid:1:2:3").unwrap(),
            Distribution::Grid {
                lo: 1.0,
                hi: 2.0,
                steps: 3
            }
        );
        assert_eq!(
            Distribution::parse("choice:backstepping,2,1.5").unwrap(),
            Distribution::Choice(vec![
                toml::Value::String("backstepping".into()),
                toml::Value::Integer(2),
                toml::Value::Float(1.5)
            ])
        );
        assert_eq!(
            Distribution::parse("seq:1").unwrap(),
            Distribution::Seq {
                start: toml::Value::Integer(1),
                step: toml::Value::Integer(1)
            }
        );
    }

    #[test]
    fn display_round_trips() {
        for s in [
            "uniform:0.7:1.3",
            "normal:-5:1",
            "scale-uniform:0.9:1.1",
            "choice:a,2,1.5",
            "grid:1:2:3",
            "list:1,2",
            "seq:1:1",
        ] {
            let d = Distribution::parse(s).unwrap();
            assert_eq!(Distribution::parse(&d.to_string()).unwrap(), d, "{s}");
        }
    }

    #[test]
    fn refuses_bad_specs_with_the_syntax() {
        for (spec, needle) in [
            ("uniform:2:1", "LO > HI"),
            ("uniform:1", "uniform:LO:HI"),
            ("uniform:a:1", "not a finite number"),
            ("uniform:nan:1", "not a finite number"),
            ("normal:0:-1", "SD < 0"),
            ("grid:0:1:1", "STEPS >= 2"),
            ("grid:0:1:x", "whole number"),
            ("grid:1:1:3", "LO < HI"),
            ("choice:", "empty value"),
            ("choice:a,,b", "empty value"),
            ("choice:[1,2]", "not a scalar"),
            ("seq:", "seq:START"),
            ("seq:x", "not a finite number"),
            ("gauss:0:1", "unknown distribution"),
        ] {
            let e = Distribution::parse(spec).unwrap_err().0;
            assert!(e.contains(needle), "{spec}: {e}");
        }
        assert!(VarySpec::parse("plant.scale.m33")
            .unwrap_err()
            .0
            .contains("KEY=DIST"));
        assert!(VarySpec::parse("a..b=uniform:0:1").is_err());
    }
}
