//! `auvpf.Scenario`: a loaded, validated scenario (SPEC §9), by name, path, TOML text or
//! dict, with dotted-key overrides. Loading is the simulator's `Scenario::load`, the one
//! the CLI uses, so keys, defaults, validation and messages are the CLI's.

use crate::convert;
use crate::errors::{from_scenario, warn_all};
use auvpf_sim::load::Source;
use auvpf_sim::{builtin, Scenario};
use pyo3::exceptions::{PyKeyError, PyOSError};
use pyo3::prelude::*;
use pyo3::types::PyString;

/// A scenario: the file (built-in or yours) with its overrides applied, every default
/// filled in, validated.
#[pyclass(module = "auvpf", name = "Scenario", frozen)]
#[derive(Debug, Clone)]
pub struct PyScenario {
    /// The resolved scenario.
    pub inner: Scenario,
    /// The name or path it was loaded from (None for text or a dict).
    pub arg: Option<String>,
    /// The text it was loaded from.
    pub source: Source,
    /// The `KEY=VALUE` overrides applied to the text, in order.
    pub overrides: Vec<String>,
    /// Warnings of the resolved scenario.
    pub warnings: Vec<String>,
}

impl PyScenario {
    /// Loads `source` with `overrides`; warnings are issued as `ScenarioWarning`s at
    /// `stacklevel` (see [`warn_all`]).
    pub fn load(
        py: Python<'_>,
        arg: Option<String>,
        source: Source,
        overrides: Vec<String>,
        stacklevel: i32,
    ) -> PyResult<Self> {
        let (inner, warnings) =
            Scenario::load(&source, &overrides).map_err(|e| from_scenario(py, &e))?;
        warn_all(py, &warnings, stacklevel)?;
        Ok(Self {
            inner,
            arg,
            source,
            overrides,
            warnings,
        })
    }

    /// This scenario with more overrides, applied after its own (as more `--set`s).
    pub fn with_overrides(
        &self,
        py: Python<'_>,
        more: Vec<String>,
        stacklevel: i32,
    ) -> PyResult<Self> {
        if more.is_empty() {
            return Ok(self.clone());
        }
        let mut all = self.overrides.clone();
        all.extend(more);
        Self::load(py, self.arg.clone(), self.source.clone(), all, stacklevel)
    }

    /// A scenario from what the Python functions accept: a `Scenario` (with `set` applied
    /// after its own overrides), or a built-in name or path (`str` or `os.PathLike`).
    pub fn from_arg(
        py: Python<'_>,
        scenario: &Bound<'_, PyAny>,
        set: Option<&Bound<'_, PyAny>>,
        stacklevel: i32,
    ) -> PyResult<Self> {
        let more = convert::overrides(py, set)?;
        if let Ok(s) = scenario.cast::<PyScenario>() {
            return s.get().with_overrides(py, more, stacklevel);
        }
        let arg = fspath(scenario)?;
        let source = builtin::resolve(&arg).map_err(|e| from_scenario(py, &e))?;
        Self::load(py, Some(arg), source, more, stacklevel)
    }

    /// The scenario of a dict of scenario tables (every key not given at its default),
    /// loaded and validated as a file is.
    pub fn from_tables(py: Python<'_>, table: &Bound<'_, PyAny>) -> PyResult<Self> {
        Self::load(py, None, Self::dict_source(py, table)?, Vec::new(), 1)
    }

    /// The source of a dict of scenario tables: the dict written as TOML text.
    pub fn dict_source(py: Python<'_>, table: &Bound<'_, PyAny>) -> PyResult<Source> {
        let toml::Value::Table(t) = convert::to_toml(py, "", table)? else {
            return Err(pyo3::exceptions::PyTypeError::new_err(
                "expected a dict of scenario tables and keys",
            ));
        };
        let text = toml::to_string(&t)
            .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
        Ok(Source {
            origin: "<dict>".into(),
            text,
        })
    }

    fn table(&self) -> toml::Table {
        match toml::Value::try_from(&self.inner) {
            Ok(toml::Value::Table(t)) => t,
            _ => toml::Table::new(),
        }
    }
}

/// `os.fspath(obj)` for a `str` or path-like object.
pub fn fspath(obj: &Bound<'_, PyAny>) -> PyResult<String> {
    if obj.is_instance_of::<PyString>() {
        return obj.extract();
    }
    let os = obj.py().import("os")?;
    os.call_method1("fspath", (obj,))?.extract().map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err(
            "expected a scenario name, a path, or an auvpf.Scenario",
        )
    })
}

#[pymethods]
impl PyScenario {
    /// Loads a built-in scenario by name (``"uncertain"``) or a TOML file by path, applies
    /// ``set`` (dotted keys, as the CLI's ``--set``) and validates it.
    #[new]
    #[pyo3(signature = (source, *, set=None))]
    fn new(
        py: Python<'_>,
        source: &Bound<'_, PyAny>,
        set: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        Self::from_arg(py, source, set, 1)
    }

    /// A scenario from TOML text (as in a scenario file).
    #[staticmethod]
    #[pyo3(signature = (text, *, set=None, origin="<string>"))]
    fn from_toml(
        py: Python<'_>,
        text: String,
        set: Option<&Bound<'_, PyAny>>,
        origin: &str,
    ) -> PyResult<Self> {
        let overrides = convert::overrides(py, set)?;
        let source = Source {
            origin: origin.to_string(),
            text,
        };
        Self::load(py, None, source, overrides, 1)
    }

    /// A scenario from a dict shaped like a scenario file
    /// (``{"path": {"kind": "sine"}, "controller": {"k1": 2.0}}``); every key it does not
    /// state has its default.
    #[staticmethod]
    #[pyo3(signature = (table, *, set=None))]
    fn from_dict(
        py: Python<'_>,
        table: &Bound<'_, PyAny>,
        set: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let source = Self::dict_source(py, table)?;
        let overrides = convert::overrides(py, set)?;
        Self::load(py, None, source, overrides, 1)
    }

    /// This scenario with more overrides applied after its own.
    #[pyo3(signature = (set))]
    fn with_set(&self, py: Python<'_>, set: &Bound<'_, PyAny>) -> PyResult<Self> {
        let more = convert::overrides(py, Some(set))?;
        self.with_overrides(py, more, 1)
    }

    /// Scenario name (the CLI's default output directory is ``runs/<name>``).
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// One-line description.
    #[getter]
    fn description(&self) -> &str {
        &self.inner.description
    }

    /// Where the text came from: ``builtin:NAME``, the file path, ``<string>`` or ``<dict>``.
    #[getter]
    fn origin(&self) -> &str {
        &self.source.origin
    }

    /// The TOML text it was loaded from, before overrides (``auvpf scenarios show NAME``).
    #[getter]
    fn source(&self) -> &str {
        &self.source.text
    }

    /// The ``KEY=VALUE`` overrides applied, in order (as the CLI's ``--set`` arguments).
    #[getter]
    fn overrides(&self) -> Vec<String> {
        self.overrides.clone()
    }

    /// Warnings about legal but doubtful values.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    /// Simulated time, s.
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration
    }

    /// Controller sample period T, s.
    #[getter]
    fn sample_time(&self) -> f64 {
        self.inner.sample_time
    }

    /// Number of samples of a run: round(duration / T) + 1.
    #[getter]
    fn samples(&self) -> u64 {
        self.inner.steps() + 1
    }

    /// The controller's machine name (``controller.kind``).
    #[getter]
    fn controller(&self) -> &'static str {
        self.inner.controller.kind.name()
    }

    /// The fully resolved scenario as TOML, every default written out (``scenario.toml``
    /// of a run directory); loading it gives the same scenario.
    fn to_toml(&self) -> String {
        self.inner.to_toml()
    }

    /// Writes :meth:`to_toml` to ``path`` (atomically: a temporary file renamed into place).
    fn write(&self, path: &Bound<'_, PyAny>) -> PyResult<()> {
        let p = fspath(path)?;
        auvpf_campaign::output::write_atomic(
            std::path::Path::new(&p),
            self.inner.to_toml().as_bytes(),
        )
        .map_err(|e| PyOSError::new_err(e.to_string()))
    }

    /// The resolved scenario as nested dicts (the tables of :meth:`to_toml`).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::to_python(py, &toml::Value::Table(self.table()))
    }

    /// The resolved value at a dotted key (``s["controller.eso.omega1"]``); ``KeyError``
    /// if there is no such key.
    fn __getitem__<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        let t = self.table();
        match auvpf_sim::keys::get(&t, key) {
            Some(v) => convert::to_python(py, v),
            None => Err(PyKeyError::new_err(key.to_string())),
        }
    }

    /// The resolved value at a dotted key, or ``default``.
    #[pyo3(signature = (key, default=None))]
    fn get<'py>(
        &self,
        py: Python<'py>,
        key: &str,
        default: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let t = self.table();
        match auvpf_sim::keys::get(&t, key) {
            Some(v) => convert::to_python(py, v),
            None => Ok(default.unwrap_or_else(|| py.None().into_bound(py))),
        }
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyScenario>()
            .is_ok_and(|o| o.get().inner == self.inner)
    }

    fn __repr__(&self) -> String {
        let set = if self.overrides.is_empty() {
            String::new()
        } else {
            format!(", set={:?}", self.overrides)
        };
        format!(
            "Scenario({:?}, origin={:?}{set})",
            self.inner.name, self.source.origin
        )
    }
}
