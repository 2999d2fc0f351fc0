//! How one varied key gets its value in a run: the compiled form of a `--vary`
//! distribution ([`Sampler`]), typed by the key's value in the base scenario.

use super::dist::VarySpec;
use super::error::vary_err;
use super::error::SweepError;
use auvpf_sim::rng::Rng;

/// The type of a scenario key, as its resolved value shows it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum KeyType {
    Float,
    Integer,
    Other(&'static str),
}

pub(crate) fn key_type(v: &toml::Value) -> KeyType {
    match v {
        toml::Value::Float(_) => KeyType::Float,
        toml::Value::Integer(_) => KeyType::Integer,
        other => KeyType::Other(other.type_str()),
    }
}

/// A number as a value of the key's type (integer keys round to nearest).
pub(crate) fn typed(x: f64, ty: KeyType) -> toml::Value {
    match ty {
        KeyType::Integer => toml::Value::Integer(x.round() as i64),
        _ => toml::Value::Float(x),
    }
}

/// How one key gets its value in a run.
#[derive(Debug, Clone)]
pub(crate) enum Sampler {
    Uniform {
        lo: f64,
        hi: f64,
        ty: KeyType,
    },
    UniformInt {
        lo: i64,
        hi: i64,
    },
    Normal {
        mean: f64,
        sd: f64,
        ty: KeyType,
    },
    ScaleUniform {
        base: f64,
        lo: f64,
        hi: f64,
        ty: KeyType,
    },
    Choice(Vec<toml::Value>),
    Grid {
        lo: f64,
        hi: f64,
        steps: u64,
        ty: KeyType,
    },
    List(Vec<toml::Value>),
    SeqInt {
        start: i64,
        step: i64,
    },
    SeqFloat {
        start: f64,
        step: f64,
    },
}

/// Largest |z| of a standard normal draw of [`Rng::standard_normal`]: Box–Muller with
/// u1 ≥ 2⁻⁵³ gives r = √(−2 ln u1) ≤ √(106 ln 2) ≈ 8.572.
pub(crate) const NORMAL_Z_MAX: f64 = 8.6;

/// 2⁶³ as a float: integer values must lie in [−2⁶³, 2⁶³).
const TWO_63: f64 = 9_223_372_036_854_775_808.0;

/// The type of a varied key's column (`runs.csv` cells, `runs.parquet` columns).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnType {
    /// 64-bit float.
    Float,
    /// 64-bit signed integer.
    Integer,
    /// `true` / `false`.
    Boolean,
    /// Text (strings, and values of mixed or other types).
    Text,
}

fn value_type(v: &toml::Value) -> ColumnType {
    match v {
        toml::Value::Float(_) => ColumnType::Float,
        toml::Value::Integer(_) => ColumnType::Integer,
        toml::Value::Boolean(_) => ColumnType::Boolean,
        _ => ColumnType::Text,
    }
}

impl Sampler {
    /// The type every value of this sampler has.
    pub(crate) fn column_type(&self) -> ColumnType {
        let one_type = |v: &[toml::Value]| {
            let t = v.first().map_or(ColumnType::Text, value_type);
            if v.iter().all(|x| value_type(x) == t) {
                t
            } else {
                ColumnType::Text
            }
        };
        match self {
            Sampler::Choice(v) | Sampler::List(v) => one_type(v),
            Sampler::UniformInt { .. } | Sampler::SeqInt { .. } => ColumnType::Integer,
            Sampler::SeqFloat { .. } => ColumnType::Float,
            Sampler::Uniform { ty, .. }
            | Sampler::Normal { ty, .. }
            | Sampler::ScaleUniform { ty, .. }
            | Sampler::Grid { ty, .. } => match ty {
                KeyType::Integer => ColumnType::Integer,
                _ => ColumnType::Float,
            },
        }
    }

    /// For an integer key: the range every draw lies in must fit a 64-bit integer (a TOML
    /// integer); `Err` says which bound does not. Float keys always pass.
    pub(crate) fn check_integer_range(&self) -> Result<(), String> {
        let (lo, hi, what) = match self {
            Sampler::Uniform {
                lo,
                hi,
                ty: KeyType::Integer,
            } => (*lo, *hi, "[LO, HI]"),
            Sampler::Normal {
                mean,
                sd,
                ty: KeyType::Integer,
            } => (
                mean - NORMAL_Z_MAX * sd,
                mean + NORMAL_Z_MAX * sd,
                "MEAN ± 8.6·SD (the widest draw)",
            ),
            Sampler::ScaleUniform {
                base,
                lo,
                hi,
                ty: KeyType::Integer,
            } => (
                (base * lo).min(base * hi),
                (base * lo).max(base * hi),
                "the scenario's value × [LO, HI]",
            ),
            Sampler::Grid {
                lo,
                hi,
                ty: KeyType::Integer,
                ..
            } => (*lo, *hi, "[LO, HI]"),
            _ => return Ok(()),
        };
        let fits = |x: f64| (-TWO_63..TWO_63).contains(&x.round());
        if fits(lo) && fits(hi) {
            Ok(())
        } else {
            Err(format!(
                "draws in {what} = [{lo:e}, {hi:e}] do not fit a 64-bit integer key \
                 ([-9223372036854775808, 9223372036854775807]); refusing rather than clamping"
            ))
        }
    }

    pub(crate) fn value(&self, rng: &mut Rng, coord: u64, replicate: u64) -> toml::Value {
        match self {
            Sampler::Uniform { lo, hi, ty } => typed(lo + (hi - lo) * rng.uniform(), *ty),
            Sampler::UniformInt { lo, hi } => {
                let width = (*hi as f64 - *lo as f64) + 1.0;
                let k = (rng.uniform() * width).floor() as i64;
                toml::Value::Integer(lo.saturating_add(k).min(*hi))
            }
            Sampler::Normal { mean, sd, ty } => typed(rng.normal(*mean, *sd), *ty),
            Sampler::ScaleUniform { base, lo, hi, ty } => {
                typed(base * (lo + (hi - lo) * rng.uniform()), *ty)
            }
            Sampler::Choice(v) => {
                let k = ((rng.uniform() * v.len() as f64) as usize).min(v.len() - 1);
                v[k].clone()
            }
            Sampler::Grid { lo, hi, steps, ty } => typed(grid_point(*lo, *hi, *steps, coord), *ty),
            Sampler::List(v) => v[coord as usize].clone(),
            Sampler::SeqInt { start, step } => {
                toml::Value::Integer(start.wrapping_add(step.wrapping_mul(replicate as i64)))
            }
            Sampler::SeqFloat { start, step } => {
                toml::Value::Float(start + step * replicate as f64)
            }
        }
    }

    pub(crate) fn axis_len(&self) -> Option<u64> {
        match self {
            Sampler::Grid { steps, .. } => Some(*steps),
            Sampler::List(v) => Some(v.len() as u64),
            _ => None,
        }
    }
}

pub(crate) fn uniform(
    spec: &VarySpec,
    lo: f64,
    hi: f64,
    ty: KeyType,
) -> Result<Sampler, SweepError> {
    if ty != KeyType::Integer {
        return Ok(Sampler::Uniform { lo, hi, ty });
    }
    let (a, b) = (lo.ceil(), hi.floor());
    if a > b {
        return Err(vary_err(
            spec,
            format!(
                "`{}` is an integer key and [{lo}, {hi}] holds no integer",
                spec.key
            ),
        ));
    }
    Sampler::Uniform { lo, hi, ty }
        .check_integer_range()
        .map_err(|r| vary_err(spec, format!("`{}`: {r}", spec.key)))?;
    Ok(Sampler::UniformInt {
        lo: a as i64,
        hi: b as i64,
    })
}

/// Point `j` of `steps` evenly spaced points from `lo` to `hi` (both ends exact).
pub(crate) fn grid_point(lo: f64, hi: f64, steps: u64, j: u64) -> f64 {
    if j + 1 >= steps {
        hi
    } else {
        lo + (hi - lo) * (j as f64 / (steps - 1) as f64)
    }
}

/// Integers given for a float key become floats (so the CSV shows one type per column).
pub(crate) fn coerce(vals: &[toml::Value], ty: KeyType) -> Vec<toml::Value> {
    vals.iter()
        .map(|v| match (v, ty) {
            (toml::Value::Integer(i), KeyType::Float) => toml::Value::Float(*i as f64),
            _ => v.clone(),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_has_exact_ends() {
        assert_eq!(grid_point(0.7, 1.3, 4, 0), 0.7);
        assert_eq!(grid_point(0.7, 1.3, 4, 3), 1.3);
        assert_eq!(grid_point(1.0, 3.0, 3, 1), 2.0);
        assert_eq!(typed(2.5, KeyType::Integer), toml::Value::Integer(3));
    }
}
