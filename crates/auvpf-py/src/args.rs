//! Whole-number arguments of the Python functions (`every`, `runs`, `seed`, `threads`):
//! any Python `int` is taken as given, however large, and a value out of range is an
//! [`ScenarioError`](crate::errors::ScenarioError) whose `key` names the argument, as the
//! CLI refuses `--every 0` naming the option. (Extracted as a fixed-width integer, `every=0`
//! was a plain `ValueError` and `every=2**70` or `seed=-1` an `OverflowError`.) A value
//! of another type (`every=1.5`, `"10"`) stays a `TypeError`, as Python's own functions
//! raise it.

use crate::errors::scenario_error;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyFloat;

/// A whole-number argument as Python gave it: its value, or its decimal text when it does
/// not fit 128 bits. Check it with [`Whole::within`].
#[derive(Debug, Clone)]
pub struct Whole(Result<i128, String>);

impl Whole {
    /// A default value.
    pub const fn of(v: i128) -> Self {
        Self(Ok(v))
    }

    /// The value if it lies in `lo..=hi`; else a `ScenarioError` keyed `name`:
    /// `"every: must be >= 1 (got 0)"`.
    pub fn within(&self, py: Python<'_>, name: &str, lo: i128, hi: i128) -> PyResult<i128> {
        let reason = match &self.0 {
            Ok(v) if (lo..=hi).contains(v) => return Ok(*v),
            Ok(v) if *v < lo => format!("must be >= {lo} (got {v})"),
            Ok(v) => format!("must be <= {hi} (got {v})"),
            Err(text) if text.starts_with('-') => format!("must be >= {lo} (got {text})"),
            Err(text) => format!("must be <= {hi} (got {text})"),
        };
        Err(scenario_error(
            py,
            format!("{name}: {reason}"),
            Some(name.to_owned()),
            reason,
        ))
    }
}

impl<'a, 'py> FromPyObject<'a, 'py> for Whole {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        // Floats have no `__index__`: 10.0 is refused as Python's range(10.0) refuses it.
        if obj.is_instance_of::<PyFloat>() || !obj.hasattr("__index__")? {
            return Err(PyTypeError::new_err(format!(
                "expected an int, got {}",
                obj.get_type().name()?
            )));
        }
        let index = obj.call_method0("__index__")?;
        Ok(Self(index.extract::<i128>().map_err(|_| {
            index.str().map_or_else(|_| "?".into(), |s| s.to_string())
        })))
    }
}

/// The `every=` argument: a whole number ≥ 1.
pub fn every(py: Python<'_>, every: &Whole) -> PyResult<u64> {
    let v = every.within(py, "every", 1, i128::from(u64::MAX))?;
    Ok(v as u64)
}
