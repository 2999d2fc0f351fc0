//! `run` and `compare`: the simulator's `run::simulate` recording into one growable array
//! per column (moved into numpy without a copy), with the GIL released while it runs.

use crate::args::{self, Whole};
use crate::convert;
use crate::errors::{from_scenario, scenario_error};
use crate::scenario::PyScenario;
use auvpf_campaign::compare::{Comparison, Entry};
use auvpf_campaign::output::Summary;
use auvpf_sim::recorder::{MemorySink, Sink};
use auvpf_sim::run::{simulate, RunError, RunOutcome};
use auvpf_sim::scenario::ControllerKind;
use auvpf_sim::Scenario;
use numpy::PyArray1;
use pyo3::exceptions::{PyMemoryError, PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};
use std::time::Instant;

/// The most memory the arrays of one call may take, bytes: past this a run (or sweep) is
/// refused before it starts, rather than letting an allocation fail mid-run (which would
/// abort the interpreter).
pub const MAX_TABLE_BYTES: f64 = 8.0 * 1024.0 * 1024.0 * 1024.0;

/// Most columns a vertical-plane trajectory has (`run::simulate`'s row buffer).
const MAX_COLUMNS: f64 = 40.0;

/// Most columns a 3-D trajectory has: t, 12 states, up to 64 signals, 6 actuator
/// columns, 3 of the current (`three_d::simulate`).
const MAX_COLUMNS_3D: f64 = 86.0;

/// Refuses a run of `s` recording every `every`-th sample whose arrays would exceed
/// [`MAX_TABLE_BYTES`].
pub fn check_memory(s: &Scenario, every: u64) -> PyResult<()> {
    let rows = (s.steps() / every.max(1) + 2) as f64;
    let columns = if auvpf_sim::three_d::is_3d(s) {
        MAX_COLUMNS_3D
    } else {
        MAX_COLUMNS
    };
    let bytes = rows * columns * 8.0;
    if bytes > MAX_TABLE_BYTES {
        let every_needed = (s.steps() as f64 * columns * 8.0 / MAX_TABLE_BYTES).ceil();
        return Err(PyMemoryError::new_err(format!(
            "recording {rows:.0} samples would take up to {:.1} GiB; record fewer with every >= \
             {every_needed:.0}, or write the run to disk with the `auvpf run` command",
            bytes / 1024f64.powi(3)
        )));
    }
    Ok(())
}

/// Records every sample it is given into one `Vec<f64>` per column.
#[derive(Debug, Default)]
pub struct ColumnSink {
    /// Rows expected (capacity reserved per column).
    pub rows_hint: usize,
    /// Column names.
    pub names: Vec<&'static str>,
    /// One vector per column.
    pub columns: Vec<Vec<f64>>,
}

impl ColumnSink {
    /// A sink for a run of `s` recording every `every`-th sample.
    pub fn for_run(s: &Scenario, every: u64) -> Self {
        let rows = s.steps() / every.max(1) + 2;
        Self {
            rows_hint: usize::try_from(rows).unwrap_or(usize::MAX).min(1 << 24),
            ..Self::default()
        }
    }
}

impl Sink for ColumnSink {
    fn begin(&mut self, columns: &[&'static str]) -> std::io::Result<()> {
        self.names = columns.to_vec();
        self.columns = columns
            .iter()
            .map(|_| Vec::with_capacity(self.rows_hint))
            .collect();
        Ok(())
    }

    fn row(&mut self, values: &[f64]) -> std::io::Result<()> {
        // Issue 20, item 1: a short row shifted every later array (q_c held x_meas).
        if values.len() != self.columns.len() {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!(
                    "a row of {} cells under {} columns (a bug: nothing of it was kept)",
                    values.len(),
                    self.columns.len()
                ),
            ));
        }
        for (c, v) in self.columns.iter_mut().zip(values) {
            c.push(*v);
        }
        Ok(())
    }
}

/// One finished run, before it is handed to Python.
pub struct RunData {
    /// Its scenario.
    pub scenario: PyScenario,
    /// Trajectory columns.
    pub sink: ColumnSink,
    /// Outcome (metrics, failure).
    pub outcome: RunOutcome,
}

fn run_error(py: Python<'_>, e: RunError) -> PyErr {
    match e {
        RunError::Scenario(s) => from_scenario(py, &s),
        RunError::Io(e) => PyOSError::new_err(e.to_string()),
    }
}

/// Simulates `s` into columns (no Python involved: call it with the GIL released): a
/// 3-D scenario on the 6-DOF plant, as `auvpf run` does.
fn simulate_columns(s: &Scenario, every: u64) -> Result<(ColumnSink, RunOutcome), RunError> {
    let mut sink = ColumnSink::for_run(s, every);
    let outcome = auvpf_sim::three_d::simulate_scenario(s, every, &mut sink)?;
    Ok((sink, outcome))
}

impl RunData {
    /// `(scenario, columns, arrays, summary_json, scalars, samples)` for the Python layer.
    fn into_python<'py>(self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let arrays = PyList::empty(py);
        for c in self.sink.columns {
            arrays.append(PyArray1::from_vec(py, c))?;
        }
        let summary = Summary::from_outcome(&self.outcome);
        let json =
            serde_json::to_string(&summary).map_err(|e| PyValueError::new_err(e.to_string()))?;
        let scalars = self.outcome.metrics.scalars();
        (
            Bound::new(py, self.scenario)?,
            self.sink.names,
            arrays,
            json,
            scalars,
            self.outcome.samples,
        )
            .into_pyobject(py)
    }
}

/// Runs one scenario; see `auvpf.run`.
#[pyfunction]
#[pyo3(signature = (scenario, *, every=Whole::of(10), set=None),
       text_signature = "(scenario, *, every=10, set=None)")]
pub fn run<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    every: Whole,
    set: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyTuple>> {
    let every = args::every(py, &every)?;
    let scenario = PyScenario::from_arg(py, scenario, set, 2)?;
    let s = &scenario.inner;
    check_memory(s, every)?;
    let (sink, outcome) = py
        .detach(|| simulate_columns(s, every))
        .map_err(|e| run_error(py, e))?;
    RunData {
        scenario,
        sink,
        outcome,
    }
    .into_python(py)
}

/// The scenarios of a `compare` call: one (name, path or Scenario) or a list of them.
fn scenario_list<'py>(
    py: Python<'py>,
    scenarios: &Bound<'py, PyAny>,
    set: Option<&Bound<'py, PyAny>>,
) -> PyResult<Vec<PyScenario>> {
    if scenarios.is_instance_of::<PyList>() || scenarios.is_instance_of::<PyTuple>() {
        let list: Vec<Bound<'py, PyAny>> = scenarios.extract()?;
        if list.is_empty() {
            let reason = "give at least one scenario".to_owned();
            return Err(scenario_error(
                py,
                format!("scenarios: {reason}"),
                Some("scenarios".into()),
                reason,
            ));
        }
        list.iter()
            .map(|s| PyScenario::from_arg(py, s, set, 2))
            .collect()
    } else {
        Ok(vec![PyScenario::from_arg(py, scenarios, set, 2)?])
    }
}

/// Labelled variants as `auvpf compare` makes them (crates/auvpf-cli/src/commands/compare.rs):
/// one scenario × controllers is labelled by controller; several scenarios by scenario name,
/// or `<name>-<controller>` with controllers; a scenario name given twice is refused.
fn variants(
    py: Python<'_>,
    scenarios: &[PyScenario],
    kinds: &[ControllerKind],
) -> PyResult<Vec<(String, PyScenario)>> {
    let mut out = Vec::new();
    for s in scenarios {
        let name = &s.inner.name;
        if scenarios.iter().filter(|o| &o.inner.name == name).count() > 1 {
            let reason =
                format!("scenario name `{name}` appears twice; give the files distinct `name`s");
            return Err(scenario_error(
                py,
                reason.clone(),
                Some("name".into()),
                reason,
            ));
        }
        if kinds.is_empty() {
            out.push((name.clone(), s.clone()));
        }
        for &k in kinds {
            let mut v = s.clone();
            v.inner.controller.kind = k;
            let label = if scenarios.len() == 1 {
                k.name().to_string()
            } else {
                format!("{name}-{}", k.name())
            };
            out.push((label, v));
        }
    }
    Ok(out)
}

/// Runs scenarios against each other; see `auvpf.compare`.
#[pyfunction]
#[pyo3(signature = (scenarios, *, controllers=None, every=Whole::of(10), set=None),
       text_signature = "(scenarios, *, controllers=None, every=10, set=None)")]
pub fn compare<'py>(
    py: Python<'py>,
    scenarios: &Bound<'py, PyAny>,
    controllers: Option<&Bound<'py, PyAny>>,
    every: Whole,
    set: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyTuple>> {
    let every = args::every(py, &every)?;
    let names = convert::names("controllers", controllers)?;
    let mut kinds = ControllerKind::parse_list(&names).map_err(|reason| {
        scenario_error(
            py,
            format!("--controllers: {reason}"),
            Some("controllers".into()),
            reason,
        )
    })?;
    let list = scenario_list(py, scenarios, set)?;
    if kinds.is_empty() && list.len() == 1 {
        kinds = ControllerKind::compared_on(&list[0].inner.vehicle).to_vec();
    }
    let runs = variants(py, &list, &kinds)?;
    for (_, s) in &runs {
        check_memory(&s.inner, every)?;
    }
    let title = list
        .iter()
        .map(|s| s.inner.name.as_str())
        .collect::<Vec<_>>()
        .join(" vs ");
    // One thread per variant, as `auvpf compare` runs them.
    let results: Vec<Result<(ColumnSink, RunOutcome), RunError>> = py.detach(|| {
        std::thread::scope(|scope| {
            let handles: Vec<_> = runs
                .iter()
                .map(|(_, s)| scope.spawn(move || simulate_columns(&s.inner, every)))
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().expect("a run thread panicked"))
                .collect()
        })
    });
    let mut data = Vec::with_capacity(runs.len());
    let mut entries = Vec::with_capacity(runs.len());
    for ((label, s), r) in runs.into_iter().zip(results) {
        let (sink, outcome) = r.map_err(|e| run_error(py, e))?;
        let summary = Summary::from_outcome(&outcome);
        entries.push(Entry {
            name: label.clone(),
            status: summary.status,
            error: summary.error,
            metrics: summary.metrics,
        });
        data.push((
            label,
            RunData {
                scenario: s,
                sink,
                outcome,
            },
        ));
    }
    let cmp = Comparison {
        scenario: title.clone(),
        controllers: entries,
    };
    let json = serde_json::to_string(&cmp).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let runs = PyList::empty(py);
    for (label, d) in data {
        runs.append((label, d.into_python(py)?))?;
    }
    (title, runs, cmp.to_markdown(), cmp.to_csv(), json).into_pyobject(py)
}

/// The same work as `auvpf.run` in Rust alone, for the benchmark: load the scenario, then
/// `run::simulate` into the simulator's `MemorySink`, `repeats` times with the GIL
/// released; returns each repeat's wall time in seconds.
#[pyfunction]
#[pyo3(signature = (scenario, *, every=Whole::of(10), repeats=5, set=None),
       text_signature = "(scenario, *, every=10, repeats=5, set=None)")]
pub fn _rust_reference_seconds<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    every: Whole,
    repeats: usize,
    set: Option<&Bound<'py, PyAny>>,
) -> PyResult<Vec<f64>> {
    let every = args::every(py, &every)?;
    let s = PyScenario::from_arg(py, scenario, set, 1)?;
    let (source, overrides) = (s.source, s.overrides);
    py.detach(|| {
        (0..repeats)
            .map(|_| {
                let start = Instant::now();
                let (s, _) = Scenario::load(&source, &overrides)?;
                let mut sink = MemorySink::default();
                let o = simulate(&s, every, &mut sink)?;
                std::hint::black_box((o, sink));
                Ok(start.elapsed().as_secs_f64())
            })
            .collect::<Result<Vec<f64>, RunError>>()
    })
    .map_err(|e| run_error(py, e))
}

/// Formats a metric value as `comparison.md` does: four significant digits, scientific
/// outside [1e-3, 1e4) (``0.002372``, ``28.32``, ``4.547e4``).
#[pyfunction]
pub fn format_value(x: f64) -> String {
    auvpf_campaign::compare::format_value(x)
}
