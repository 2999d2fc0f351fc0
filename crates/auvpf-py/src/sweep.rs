//! `sweep`: the simulator's `run_sweep`, exactly as `auvpf sweep` calls it, with the GIL
//! released; then its `runs.csv` read back into one array per column.
//!
//! The sweep always writes its directory (into a temporary one unless `out` is given),
//! because `runs.csv` is what the statistics are computed from: reading that same file
//! back (floats in shortest round-trip form, parsed exactly) gives the CLI's numbers bit
//! for bit, and `stats` is the very `stats.json`.

use crate::args::{self, Whole};
use crate::convert;
use crate::errors::{from_sweep, scenario_error, warn_all};
use crate::scenario::{fspath, PyScenario};
use auvpf_campaign::sweep::csv::Layout;
use auvpf_campaign::sweep::plan::ColumnType;
use auvpf_campaign::sweep::{run_sweep, Plan, Shard, SweepError, SweepOptions, SweepSpec};
use numpy::PyArray1;
use pyo3::exceptions::{PyMemoryError, PyOSError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};

/// One column of `runs.csv`.
enum Column {
    /// `index` and integer keys.
    Int(Vec<i64>),
    /// Float keys and every metric (NaN for empty cells).
    Float(Vec<f64>),
    /// Boolean keys.
    Bool(Vec<bool>),
    /// `controller`, `status` and text keys.
    Text(Vec<String>),
    /// `error`: None when empty.
    OptText(Vec<Option<String>>),
}

impl Column {
    fn of(t: ColumnType) -> Self {
        match t {
            ColumnType::Float => Column::Float(Vec::new()),
            ColumnType::Integer => Column::Int(Vec::new()),
            ColumnType::Boolean => Column::Bool(Vec::new()),
            ColumnType::Text => Column::Text(Vec::new()),
        }
    }

    fn push(&mut self, cell: &str) -> Result<(), String> {
        match self {
            Column::Int(v) => v.push(
                cell.parse()
                    .map_err(|_| format!("`{cell}` is not an integer"))?,
            ),
            Column::Float(v) => v.push(if cell.is_empty() {
                f64::NAN
            } else {
                cell.parse()
                    .map_err(|_| format!("`{cell}` is not a number"))?
            }),
            Column::Bool(v) => v.push(
                cell.parse()
                    .map_err(|_| format!("`{cell}` is not true or false"))?,
            ),
            Column::Text(v) => v.push(cell.to_string()),
            Column::OptText(v) => v.push((!cell.is_empty()).then(|| cell.to_string())),
        }
        Ok(())
    }

    fn into_python<'py>(self, py: Python<'py>) -> PyResult<(&'static str, Bound<'py, PyAny>)> {
        Ok(match self {
            Column::Int(v) => ("int", PyArray1::from_vec(py, v).into_any()),
            Column::Float(v) => ("float", PyArray1::from_vec(py, v).into_any()),
            Column::Bool(v) => ("bool", PyArray1::from_vec(py, v).into_any()),
            Column::Text(v) => ("str", PyList::new(py, v)?.into_any()),
            Column::OptText(v) => ("str", PyList::new(py, v)?.into_any()),
        })
    }
}

/// Reads a plan's `runs.csv` into typed columns (header checked against the plan's).
fn read_runs(plan: &Plan, path: &Path) -> Result<(Vec<String>, Vec<Column>), String> {
    let layout = Layout::of(plan);
    let header = layout.header(plan);
    let file = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = BufReader::with_capacity(1 << 16, file).lines();
    match lines.next() {
        Some(Ok(h)) if h == header => {}
        _ => return Err(format!("{}: unexpected header", path.display())),
    }
    let names: Vec<String> = header.split(',').map(str::to_string).collect();
    let mut cols = vec![Column::Int(Vec::new())];
    if layout.controller {
        cols.push(Column::Text(Vec::new()));
    }
    cols.extend(plan.key_types().into_iter().map(Column::of));
    cols.push(Column::Text(Vec::new()));
    cols.push(Column::OptText(Vec::new()));
    cols.extend(layout.metrics.iter().map(|_| Column::Float(Vec::new())));
    for (n, line) in lines.enumerate() {
        let line = line.map_err(|e| e.to_string())?;
        // The simulator's own row parser checks the row's shape, index and status.
        layout
            .parse(&line)
            .map_err(|e| format!("{} line {}: {e}", path.display(), n + 2))?;
        for (col, cell) in cols.iter_mut().zip(line.split(',')) {
            col.push(cell)
                .map_err(|e| format!("{} line {}: {e}", path.display(), n + 2))?;
        }
    }
    Ok((names, cols))
}

/// What the Python arguments name: the scenario argument and base overrides of the spec.
fn scenario_spec(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    set: Option<&Bound<'_, PyAny>>,
) -> PyResult<(String, Vec<String>)> {
    let more = convert::overrides(py, set)?;
    if let Ok(s) = scenario.cast::<PyScenario>() {
        let s = s.get();
        let Some(arg) = s.arg.clone() else {
            let reason = "must come from a built-in name or a file (a sweep records where its \
                          scenario came from in sweep.toml); write it with \
                          Scenario.write(path) and sweep that path"
                .to_owned();
            return Err(scenario_error(
                py,
                format!("scenario: {reason}"),
                Some("scenario".into()),
                reason,
            ));
        };
        let mut all = s.overrides.clone();
        all.extend(more);
        return Ok((arg, all));
    }
    Ok((fspath(scenario)?, more))
}

/// `shard=`: None, `"K/M"` or `(K, M)`.
fn shard_arg(py: Python<'_>, shard: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Shard>> {
    let Some(shard) = shard.filter(|s| !s.is_none()) else {
        return Ok(None);
    };
    let text = if let Ok(s) = shard.extract::<String>() {
        s
    } else if let Ok((k, m)) = shard.extract::<(i64, i64)>() {
        format!("{k}/{m}")
    } else {
        return Err(PyTypeError::new_err(
            "shard: expected \"K/M\" or a (K, M) tuple",
        ));
    };
    Shard::parse(&text)
        .map(Some)
        .map_err(|e| from_sweep(py, &e))
}

/// Runs a sweep; see `auvpf.sweep`.
#[pyfunction]
#[pyo3(signature = (scenario, *, runs=Whole::of(1), vary=None, seed=Whole::of(1),
                    controllers=None, set=None, shard=None, out=None, threads=None,
                    resume=false, keep_trajectories=false, every=Whole::of(10)),
       text_signature = "(scenario, *, runs=1, vary=None, seed=1, controllers=None, set=None, \
                         shard=None, out=None, threads=None, resume=False, \
                         keep_trajectories=False, every=10)")]
#[allow(clippy::too_many_arguments)]
pub fn sweep<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    runs: Whole,
    vary: Option<&Bound<'py, PyAny>>,
    seed: Whole,
    controllers: Option<&Bound<'py, PyAny>>,
    set: Option<&Bound<'py, PyAny>>,
    shard: Option<&Bound<'py, PyAny>>,
    out: Option<&Bound<'py, PyAny>>,
    threads: Option<Whole>,
    resume: bool,
    keep_trajectories: bool,
    every: Whole,
) -> PyResult<Bound<'py, PyTuple>> {
    let every = args::every(py, &every)?;
    let (scenario, set) = scenario_spec(py, scenario, set)?;
    // A count below 1 is refused by the plan with the CLI's message; one beyond 64 bits
    // here.
    let runs = runs.within(py, "runs", i128::MIN, i128::from(u64::MAX))?;
    // Seeds at or above 2^63 are refused by the plan with the CLI's message.
    let seed = seed.within(py, "seed", 0, i128::from(u64::MAX))? as u64;
    let spec = SweepSpec {
        scenario,
        set,
        runs: u64::try_from(runs).unwrap_or(0),
        seed,
        vary: convert::vary_specs(vary)?,
        controllers: convert::names("controllers", controllers)?,
        shard: shard_arg(py, shard)?,
    };
    let threads = match threads {
        None => 0,
        Some(t) => t.within(py, "threads", 1, 1024)? as usize,
    };
    let out: Option<PathBuf> = out
        .filter(|o| !o.is_none())
        .map(|o| fspath(o).map(PathBuf::from))
        .transpose()?;
    if out.is_none() && (keep_trajectories || resume) {
        let flag = if resume {
            "resume"
        } else {
            "keep_trajectories"
        };
        let reason = format!("{flag} needs an output directory: give out=");
        return Err(scenario_error(
            py,
            format!("out: {reason}"),
            Some("out".into()),
            reason,
        ));
    }
    let (plan, warnings) = spec.resolve().map_err(|e| from_sweep(py, &e))?;
    warn_all(py, &warnings, 2)?;
    // The table is read into memory: refuse one that cannot fit before running anything.
    let columns = (Layout::of(&plan).metrics.len() + plan.keys().len() + 4) as f64;
    let bytes = plan.shard_len() as f64 * columns * 8.0;
    if bytes > crate::run::MAX_TABLE_BYTES {
        return Err(PyMemoryError::new_err(format!(
            "the runs table of {} runs would take {:.1} GiB in memory; split the sweep with \
             shard=, or run it with the `auvpf sweep` command, which streams it to disk",
            plan.shard_len(),
            bytes / 1024f64.powi(3)
        )));
    }
    let scratch = match &out {
        Some(_) => None,
        None => Some(tempfile::tempdir().map_err(|e| PyOSError::new_err(e.to_string()))?),
    };
    let dir = out.clone().unwrap_or_else(|| {
        scratch
            .as_ref()
            .map(|t| t.path().join("sweep"))
            .unwrap_or_default()
    });
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| PyOSError::new_err(format!("cannot start worker threads: {e}")))?;
    let mut opts = SweepOptions::new(&dir);
    opts.trajectories = keep_trajectories.then_some(every);
    opts.resume = resume;
    let result = py.detach(|| {
        pool.install(|| {
            // As `auvpf sweep` sizes its batches (results do not depend on it).
            opts.chunk = (32 * rayon::current_num_threads()).max(256);
            let report = run_sweep(&plan, &opts, &|_| {})?;
            let table = read_runs(&plan, &report.dir.join("runs.csv")).map_err(|reason| {
                SweepError::Corrupt {
                    path: report.dir.join("runs.csv"),
                    reason,
                }
            })?;
            Ok::<_, SweepError>((report, table))
        })
    });
    let (report, (names, cols)) = result.map_err(|e| from_sweep(py, &e))?;
    drop(scratch);
    let columns = PyList::empty(py);
    for (name, col) in names.into_iter().zip(cols) {
        let (kind, data) = col.into_python(py)?;
        columns.append((name, kind, data))?;
    }
    let dir = out.map(|o| o.to_string_lossy().into_owned());
    (
        columns,
        report.stats.to_json(),
        dir,
        plan.total(),
        report.resumed,
    )
        .into_pyobject(py)
}
