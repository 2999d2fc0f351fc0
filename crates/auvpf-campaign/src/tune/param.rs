//! `--param KEY=LO:HI[:log]`: a tuned scenario key, its bounds and its scale, and the map
//! between the key's value and the optimiser's coordinate in [0, 1].

use std::fmt;

/// The syntax, for messages.
pub const SYNTAX: &str = "KEY=LO:HI or KEY=LO:HI:log";

/// A tuned key: the optimiser searches `lo ≤ value ≤ hi`, uniformly in the value or, with
/// `log`, in its logarithm (for gains and bandwidths whose useful values span decades).
#[derive(Debug, Clone, PartialEq)]
pub struct ParamSpec {
    /// Dotted scenario key, as for `--set`.
    pub key: String,
    /// Lower bound, in the key's unit.
    pub lo: f64,
    /// Upper bound, in the key's unit (> `lo`).
    pub hi: f64,
    /// Logarithmic scale (needs `lo` > 0).
    pub log: bool,
}

/// Why a `--param` argument was refused (the caller adds the argument).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParamError(pub String);

fn bound(what: &str, text: &str) -> Result<f64, ParamError> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(ParamError(format!(
            "{what} `{text}` is not a finite number; expected {SYNTAX}"
        ))),
    }
}

impl ParamSpec {
    /// Parses `KEY=LO:HI[:log]`, refusing LO ≥ HI and a log scale with LO ≤ 0. Whether the
    /// key exists is checked against the scenario elsewhere.
    pub fn parse(arg: &str) -> Result<Self, ParamError> {
        let Some((key, range)) = arg.split_once('=') else {
            return Err(ParamError(format!(
                "expected {SYNTAX}, e.g. controller.k1=0.5:10:log"
            )));
        };
        let key = key.trim();
        if key.is_empty() || key.split('.').any(|p| p.trim().is_empty()) {
            return Err(ParamError(format!("`{key}` is not a dotted scenario key")));
        }
        let fields: Vec<&str> = range.split(':').collect();
        let log = match fields.as_slice() {
            [_, _] => false,
            [_, _, scale] if scale.trim() == "log" => true,
            [_, _, scale] => {
                return Err(ParamError(format!(
                    "unknown scale `{scale}`; expected {SYNTAX}"
                )))
            }
            _ => {
                return Err(ParamError(format!(
                    "expected {SYNTAX}, got `{}`",
                    range.trim()
                )))
            }
        };
        let (lo, hi) = (bound("LO", fields[0])?, bound("HI", fields[1])?);
        if lo >= hi {
            return Err(ParamError(format!(
                "LO >= HI ({lo} >= {hi}); expected {SYNTAX} with LO < HI"
            )));
        }
        if log && lo <= 0.0 {
            return Err(ParamError(format!(
                "a log scale needs LO > 0, got LO = {lo}"
            )));
        }
        Ok(Self {
            key: key.to_string(),
            lo,
            hi,
            log,
        })
    }

    /// The value at coordinate `u` ∈ [0, 1] (clamped): `lo` at 0, `hi` at 1 exactly.
    pub fn value(&self, u: f64) -> f64 {
        let u = if u.is_nan() { 0.0 } else { u.clamp(0.0, 1.0) };
        if u == 0.0 {
            return self.lo;
        }
        if u == 1.0 {
            return self.hi;
        }
        let v = if self.log {
            (self.lo.ln() + (self.hi.ln() - self.lo.ln()) * u).exp()
        } else {
            self.lo + (self.hi - self.lo) * u
        };
        v.clamp(self.lo, self.hi)
    }

    /// The coordinate of `value`, clamped into [0, 1] (a value outside the bounds maps to
    /// the nearer bound).
    pub fn coordinate(&self, value: f64) -> f64 {
        if value <= self.lo {
            return 0.0;
        }
        if value >= self.hi {
            return 1.0;
        }
        let u = if self.log {
            (value.ln() - self.lo.ln()) / (self.hi.ln() - self.lo.ln())
        } else {
            (value - self.lo) / (self.hi - self.lo)
        };
        u.clamp(0.0, 1.0)
    }
}

impl fmt::Display for ParamSpec {
    /// The canonical spelling, which [`ParamSpec::parse`] reads back.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}={}:{}", self.key, self.lo, self.hi)?;
        if self.log {
            f.write_str(":log")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_round_trips() {
        let p = ParamSpec::parse("controller.k1=0.5:10:log").unwrap();
        assert_eq!(
            (p.key.as_str(), p.lo, p.hi, p.log),
            ("controller.k1", 0.5, 10.0, true)
        );
        assert_eq!(ParamSpec::parse(&p.to_string()).unwrap(), p);
        let q = ParamSpec::parse(" controller.delta = 1 : 8 ").unwrap();
        assert_eq!((q.lo, q.hi, q.log), (1.0, 8.0, false));
    }

    #[test]
    fn refuses_bad_specs() {
        for (arg, needle) in [
            ("controller.k1=5:1", "LO >= HI"),
            ("controller.k1=1:1", "LO >= HI"),
            ("controller.k1=0:1:log", "LO > 0"),
            ("controller.k1=-1:1:log", "LO > 0"),
            ("controller.k1=1:2:ln", "unknown scale"),
            ("controller.k1=1", "KEY=LO:HI"),
            ("controller.k1=a:2", "not a finite number"),
            ("controller.k1=1:inf", "not a finite number"),
            ("controller.k1", "KEY=LO:HI"),
            ("a..b=1:2", "not a dotted"),
        ] {
            let e = ParamSpec::parse(arg).unwrap_err().0;
            assert!(e.contains(needle), "{arg}: {e}");
        }
    }

    #[test]
    fn coordinates_map_the_bounds_exactly_and_invert() {
        let lin = ParamSpec::parse("k=0.7:1.3").unwrap();
        let log = ParamSpec::parse("k=0.01:100:log").unwrap();
        for p in [&lin, &log] {
            assert_eq!(p.value(0.0), p.lo);
            assert_eq!(p.value(1.0), p.hi);
            assert_eq!(p.value(-3.0), p.lo);
            assert_eq!(p.value(7.0), p.hi);
            for u in [0.1, 0.25, 0.5, 0.9] {
                let back = p.coordinate(p.value(u));
                assert!((back - u).abs() < 1e-12, "{p}: {u} -> {back}");
            }
        }
        // A log scale puts the geometric mean in the middle.
        assert!((log.value(0.5) - 1.0).abs() < 1e-12);
        assert_eq!(lin.coordinate(5.0), 1.0);
        assert_eq!(log.coordinate(-1.0), 0.0);
    }
}
