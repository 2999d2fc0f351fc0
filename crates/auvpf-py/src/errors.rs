//! Errors and warnings as Python sees them.
//!
//! Bad input of any kind (a scenario, a `set` key, a `vary` spec, an option of a sweep)
//! is a [`ScenarioError`], a subclass of `ValueError`, whose message is exactly the one
//! the CLI prints after `error: ` and whose `key` attribute names the dotted scenario key
//! (`controller.eso.omega1`), the argument (`shard`), or is `None` when the problem is not
//! tied to one key (malformed TOML, an unknown scenario name). Warnings of a legal but
//! doubtful scenario (k1 ≤ 1/2, …) are `ScenarioWarning`s through Python's `warnings`.

use auvpf_campaign::sweep::SweepError;
use pyo3::exceptions::{PyOSError, PyUserWarning, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    auvpf,
    ScenarioError,
    PyValueError,
    "A scenario, an override or an argument that cannot be used.\n\n\
     ``str(e)`` is the message the ``auvpf`` command line prints; ``e.key`` is the dotted\n\
     scenario key it concerns (``\"controller.eso.omega1\"``), the name of the argument\n\
     (``\"shard\"``), or ``None``; ``e.reason`` is the message without the key."
);

pyo3::create_exception!(
    auvpf,
    ScenarioWarning,
    PyUserWarning,
    "A legal but doubtful scenario value (e.g. a gain outside the paper's stability conditions)."
);

pyo3::create_exception!(
    auvpf,
    MeasurementError,
    PyValueError,
    "A measurement the controller cannot use; the controller's state is as before the call.\n\n\
     ``e.key`` is the measurement field (``\"measurement.u\"``) when a field is NaN or\n\
     infinite, or the signal a finite measurement would have made non-finite (``\"F_u_cmd\"``,\n\
     ``\"d_u_hat\"``); ``e.value`` the offending value."
);

/// The `MeasurementError` of a refused step.
pub fn measurement_error(py: Python<'_>, r: &auvpf_core::controller::Rejected) -> PyErr {
    let err = MeasurementError::new_err(format!("{r}; the controller's state is unchanged"));
    let value = err.value(py);
    // Setting attributes on a fresh exception instance cannot fail.
    let _ = value.setattr("key", r.key());
    let _ = value.setattr("value", r.value());
    err
}

/// A `ScenarioError` with the given message, `key` and `reason` attributes.
pub fn scenario_error(
    py: Python<'_>,
    message: String,
    key: Option<String>,
    reason: String,
) -> PyErr {
    let err = ScenarioError::new_err(message);
    let value = err.value(py);
    // Setting attributes on a fresh exception instance cannot fail.
    let _ = value.setattr("key", key);
    let _ = value.setattr("reason", reason);
    err
}

/// A `ScenarioError` about `key` (an argument: `"t"`, `"ages"`, `"supervisor"`): the
/// message is `key: reason`.
pub fn keyed_error(py: Python<'_>, key: &str, reason: String) -> PyErr {
    scenario_error(py, format!("{key}: {reason}"), Some(key.into()), reason)
}

/// The Python exception of a simulation-layer scenario error.
pub fn from_scenario(py: Python<'_>, e: &auvpf_sim::ScenarioError) -> PyErr {
    use auvpf_sim::ScenarioError as E;
    let (key, reason) = match e {
        E::Invalid { key, reason } => ((!key.is_empty()).then(|| key.clone()), reason.clone()),
        E::Override { assignment, reason } => {
            let key = assignment
                .split_once('=')
                .map_or(assignment.as_str(), |(k, _)| k)
                .trim();
            (Some(key.to_string()), reason.clone())
        }
        E::Syntax { message, .. } => (None, message.clone()),
        E::UnknownScenario { .. } => (None, e.to_string()),
        E::Io { reason, .. } => (None, reason.clone()),
    };
    scenario_error(py, e.to_string(), key, reason)
}

/// The Python exception of a sweep error: bad input is a `ScenarioError` (keyed by the
/// varied key or the argument's name), an I/O failure an `OSError`.
pub fn from_sweep(py: Python<'_>, e: &SweepError) -> PyErr {
    match e {
        SweepError::Scenario(s) => from_scenario(py, s),
        SweepError::Vary { arg, reason } => {
            let key = arg.split_once('=').map_or(arg.as_str(), |(k, _)| k).trim();
            scenario_error(py, e.to_string(), Some(key.to_string()), reason.clone())
        }
        SweepError::Option { option, reason } => {
            let name = option.trim_start_matches('-').replace('-', "_");
            scenario_error(py, e.to_string(), Some(name), reason.clone())
        }
        SweepError::Output(o) => PyOSError::new_err(o.to_string()),
        other => scenario_error(py, other.to_string(), None, other.to_string()),
    }
}

/// Issues each warning as a `ScenarioWarning` (shown once per location by default, as
/// Python does). `stacklevel` 1 attributes it to the Python line calling the native
/// function, 2 to the caller of the package's Python wrapper around it.
pub fn warn_all(py: Python<'_>, warnings: &[String], stacklevel: i32) -> PyResult<()> {
    let category = py.get_type::<ScenarioWarning>();
    for w in warnings {
        let message = std::ffi::CString::new(w.replace('\0', " ")).unwrap_or_default();
        PyErr::warn(py, &category, &message, stacklevel)?;
    }
    Ok(())
}
