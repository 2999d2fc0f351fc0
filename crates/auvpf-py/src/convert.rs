//! Python values ↔ TOML values, and the `set=` / `vary=` arguments as the CLI's
//! `KEY=VALUE` strings.
//!
//! A `set={"controller.k1": 2.5}` entry becomes the CLI argument `controller.k1=2.5` (the
//! value written as [`literal`] writes it), and goes through the simulator's own
//! `Scenario::load`: the keys, their order of application, the validation and the
//! messages are the CLI's. A Python `str` is always a string (`fuzzy-smc`, or `"true"`), a
//! `float` keeps every bit (TOML floats are written in shortest round-trip form), `int`,
//! `bool`, lists and dicts map to their TOML counterparts. A list of `"KEY=VALUE"`
//! strings is passed on verbatim, exactly as `--set` would.

use crate::errors::scenario_error;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyList, PyMapping, PyString, PyTuple};

/// A Python value as a TOML value; `key` names it in errors.
pub fn to_toml(py: Python<'_>, key: &str, v: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    // numpy scalars and arrays: their Python equivalents (float32 → float, arrays → lists).
    if v.hasattr("tolist")? {
        let plain = v.call_method0("tolist")?;
        if !plain.hasattr("tolist")? {
            return to_toml(py, key, &plain);
        }
    }
    if v.hasattr("__index__")? {
        return match v.extract::<i64>() {
            Ok(i) => Ok(toml::Value::Integer(i)),
            Err(_) => Err(scenario_error(
                py,
                format!("`{key}`: {v} does not fit a 64-bit integer"),
                Some(key.to_string()),
                format!("{v} does not fit a 64-bit integer"),
            )),
        };
    }
    if let Ok(m) = v.cast::<PyMapping>() {
        let mut t = toml::Table::new();
        for item in m.items()?.iter() {
            let (k, val): (Bound<'_, PyAny>, Bound<'_, PyAny>) = item.extract()?;
            let k: String = k.extract().map_err(|_| {
                PyTypeError::new_err(format!("`{key}`: table keys must be strings, got {k:?}"))
            })?;
            let sub = auvpf_sim::keys::join(key, &k);
            t.insert(k, to_toml(py, &sub, &val)?);
        }
        return Ok(toml::Value::Table(t));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut out = Vec::new();
        for (i, e) in v.try_iter()?.enumerate() {
            out.push(to_toml(py, &format!("{key}[{i}]"), &e?)?);
        }
        return Ok(toml::Value::Array(out));
    }
    Err(PyTypeError::new_err(format!(
        "`{key}`: cannot use a value of type {} in a scenario (give a bool, int, float, str, \
         list or dict)",
        v.get_type().name()?
    )))
}

/// A TOML value as a Python object (tables become dicts, arrays lists).
pub fn to_python<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::String(s) => s.into_pyobject(py)?.into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(f) => f.into_pyobject(py)?.into_any(),
        toml::Value::Boolean(b) => b.into_pyobject(py)?.to_owned().into_any(),
        toml::Value::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
        toml::Value::Array(a) => {
            let list = PyList::empty(py);
            for e in a {
                list.append(to_python(py, e)?)?;
            }
            list.into_any()
        }
        toml::Value::Table(t) => {
            let d = PyDict::new(py);
            for (k, e) in t {
                d.set_item(k, to_python(py, e)?)?;
            }
            d.into_any()
        }
    })
}

/// A value as the CLI's `--set` would be written to mean it: the simulator's own
/// `literal` (floats in shortest round-trip form, strings bare where that reads back as the
/// same string, as in a sweep's re-run command), with TOML's `nan` and `inf` spellings.
pub fn literal(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(f) if !f.is_finite() => v.to_string(),
        // `--set` trims the value: keep surrounding blanks inside quotes.
        toml::Value::String(s) if s.trim() != s => v.to_string(),
        _ => auvpf_campaign::sweep::command::literal(v),
    }
}

/// `KEY=VALUE` strings from a `set=` argument: `None`, a mapping of dotted keys to Python
/// values, or a sequence of `"KEY=VALUE"` strings (as given to the CLI's `--set`).
pub fn overrides(py: Python<'_>, set: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<String>> {
    let Some(set) = set.filter(|s| !s.is_none()) else {
        return Ok(Vec::new());
    };
    if set.is_instance_of::<PyString>() {
        return Err(PyTypeError::new_err(
            "set: give a dict {\"controller.k1\": 2.0, ...} or a list of \"KEY=VALUE\" strings, \
             not one string",
        ));
    }
    let mut out = Vec::new();
    if let Ok(m) = set.cast::<PyMapping>() {
        for item in m.items()?.iter() {
            let (k, v): (Bound<'_, PyAny>, Bound<'_, PyAny>) = item.extract()?;
            let key: String = k.extract().map_err(|_| {
                PyTypeError::new_err(format!("set: keys must be strings, got {k:?}"))
            })?;
            if key.contains('=') {
                return Err(scenario_error(
                    py,
                    format!("`{key}`: a key cannot contain `=`"),
                    Some(key.clone()),
                    "a key cannot contain `=`".into(),
                ));
            }
            let value = to_toml(py, key.trim(), &v)?;
            out.push(format!("{key}={}", literal(&value)));
        }
        return Ok(out);
    }
    for item in set.try_iter()? {
        let item = item?;
        let s: String = item.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "set: a list must hold \"KEY=VALUE\" strings, got {item:?}"
            ))
        })?;
        out.push(s);
    }
    Ok(out)
}

/// `KEY=DIST` strings from a `vary=` argument: `None`, a mapping of dotted keys to
/// distribution strings (`"uniform:0.7:1.3"`), or a sequence of `"KEY=DIST"` strings.
pub fn vary_specs(vary: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<String>> {
    let Some(vary) = vary.filter(|s| !s.is_none()) else {
        return Ok(Vec::new());
    };
    if vary.is_instance_of::<PyString>() {
        return Err(PyTypeError::new_err(
            "vary: give a dict {\"plant.scale.m11\": \"uniform:0.7:1.3\", ...} or a list of \
             \"KEY=DIST\" strings, not one string",
        ));
    }
    let mut out = Vec::new();
    if let Ok(m) = vary.cast::<PyMapping>() {
        for item in m.items()?.iter() {
            let (k, v): (String, Bound<'_, PyAny>) = item.extract().map_err(|_| {
                PyTypeError::new_err("vary: keys must be strings (dotted scenario keys)")
            })?;
            let dist: String = v.extract().map_err(|_| {
                PyTypeError::new_err(format!(
                    "vary: the distribution of `{k}` must be a string such as \
                     \"uniform:0.7:1.3\" or \"list:1,2,3\", got {v:?}"
                ))
            })?;
            out.push(format!("{k}={dist}"));
        }
        return Ok(out);
    }
    for item in vary.try_iter()? {
        let item = item?;
        out.push(item.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "vary: a list must hold \"KEY=DIST\" strings, got {item:?}"
            ))
        })?);
    }
    Ok(out)
}

/// Controller names from `None`, one comma-separated string, or a sequence of strings.
pub fn names(arg: &str, v: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<String>> {
    let Some(v) = v.filter(|s| !s.is_none()) else {
        return Ok(Vec::new());
    };
    if let Ok(s) = v.extract::<String>() {
        return Ok(s.split(',').map(str::to_string).collect());
    }
    let mut out = Vec::new();
    for item in v.try_iter()? {
        let item = item?;
        out.push(item.extract().map_err(|_| {
            PyTypeError::new_err(format!("{arg}: expected controller names, got {item:?}"))
        })?);
    }
    Ok(out)
}
