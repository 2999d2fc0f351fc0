//! Reading the simulator's output files: `trajectory.csv`, `summary.json`, `scenario.toml`,
//! `comparison.json`, `runs.csv`, `stats.json`, `tune.csv` and `tune.toml`. Columns are always
//! looked up by name.

use std::fs;
use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::PlotError;

/// Default actuator limit for both F_u (N) and F_q (N·m), SPEC §2.
const DEFAULT_LIMIT: f64 = auvpf_core::saturation::Limits::DEFAULT.f_u;
/// Default desired surge speed u_d, m/s (Table 3/4).
const DEFAULT_U_D: f64 = auvpf_core::controller::Gains::table4().u_d;

/// A numeric table read from a CSV file, stored column by column.
#[derive(Debug, Clone)]
pub(crate) struct Trajectory {
    names: Vec<String>,
    cols: Vec<Vec<f64>>,
}

impl Trajectory {
    /// The column called `name`, if present.
    pub(crate) fn col(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.cols[i].as_slice())
    }

    /// Whether a column called `name` exists.
    pub(crate) fn has(&self, name: &str) -> bool {
        self.names.iter().any(|n| n == name)
    }
}

/// What the plots need from a resolved `scenario.toml`.
#[derive(Debug, Clone)]
pub(crate) struct Scenario {
    /// Top-level `name` (or the directory name when absent).
    pub name: String,
    /// Top-level `description` (empty when absent).
    pub description: String,
    /// `[vehicle.limits] F_u`, N.
    pub limit_f_u: f64,
    /// `[vehicle.limits] F_q`, N·m.
    pub limit_f_q: f64,
    /// `[controller] u_d`, m/s.
    pub u_d: f64,
    /// `[vehicle.actuators] n_max`, rad/s (a vehicle with a propeller).
    pub n_max: Option<f64>,
    /// `[vehicle.actuators] delta_max`, rad (a vehicle with stern planes).
    pub delta_max: Option<f64>,
    /// Top-level `sample_time` (the simulation's T), s, when the file gives it.
    pub sample_time: Option<f64>,
    /// The file's text, for the report (None when the file is absent).
    pub text: Option<String>,
}

/// One simulation run: a run directory's files.
#[derive(Debug, Clone)]
pub(crate) struct Run {
    /// Controller name (from `summary.json`, else `controller.kind`, else the directory name).
    pub controller: String,
    /// The sampled signals.
    pub traj: Trajectory,
    /// `summary.json`, when present.
    pub summary: Option<Value>,
    /// The resolved scenario.
    pub scenario: Scenario,
}

/// A sweep directory: `runs.csv` as text cells plus `stats.json`.
#[derive(Debug, Clone)]
pub(crate) struct Sweep {
    /// Header of `runs.csv`.
    pub header: Vec<String>,
    /// Data rows of `runs.csv`, one cell per header column.
    pub rows: Vec<Vec<String>>,
    /// `stats.json`, when present.
    pub stats: Option<Value>,
    /// The sweep's base scenario (`scenario.toml` or `sweep.toml` `[base]`), when present.
    pub scenario: Option<Scenario>,
}

/// A tune directory: `tune.csv` as text cells, `tune.toml` and `best.toml`.
#[derive(Debug, Clone)]
pub(crate) struct Tune {
    /// Header of `tune.csv`.
    pub header: Vec<String>,
    /// Data rows of `tune.csv`, one cell per header column.
    pub rows: Vec<Vec<String>>,
    /// `tune.toml` (definition and result), when present.
    pub def: Option<toml::Table>,
    /// `best.toml`, the tuned scenario, when present.
    pub best: Option<Scenario>,
}

/// One entry of `comparison.json`'s `controllers`.
#[derive(Debug, Clone)]
pub(crate) struct Entry {
    /// Controller name (also the run sub-directory's name).
    pub name: String,
    /// `"ok"` or `"failed"`.
    pub status: String,
    /// The metrics object (may be null).
    pub metrics: Value,
}

/// The contents of an output directory.
#[derive(Debug, Clone)]
pub(crate) enum Dataset {
    /// A run directory.
    Run(Run),
    /// A compare directory: its table and the runs that could be read.
    Compare {
        /// `comparison.json`'s `scenario`.
        scenario: String,
        /// `comparison.json`'s `controllers`.
        entries: Vec<Entry>,
        /// The per-controller runs found on disk, in `entries` order.
        runs: Vec<Run>,
    },
    /// A sweep directory.
    Sweep(Sweep),
    /// A tune directory.
    Tune(Tune),
}

/// Detects the directory kind by the files it holds and loads it. Notices about missing
/// optional files are appended to `notes`.
pub(crate) fn load(dir: &Path, notes: &mut Vec<String>) -> Result<Dataset, PlotError> {
    if !dir.is_dir() {
        let (kind, what) = if dir.exists() {
            (std::io::ErrorKind::NotADirectory, "not a directory")
        } else {
            (std::io::ErrorKind::NotFound, "no such directory")
        };
        return Err(PlotError::io(dir, std::io::Error::new(kind, what)));
    }
    // An incomplete or mixed directory is refused (auvpf_campaign::integrity).
    auvpf_campaign::integrity::verify_dir(dir).map_err(|e| PlotError::Content {
        path: dir.to_path_buf(),
        reason: e.to_string(),
    })?;
    if dir.join("comparison.json").is_file() {
        load_compare(dir, notes)
    } else if dir.join("trajectory.csv").is_file() {
        load_run(dir, notes).map(Dataset::Run)
    } else if dir.join("tune.csv").is_file() {
        load_tune(dir, notes).map(Dataset::Tune)
    } else if dir.join("runs.csv").is_file() {
        load_sweep(dir, notes).map(Dataset::Sweep)
    } else {
        Err(PlotError::UnknownDir {
            path: dir.to_path_buf(),
        })
    }
}

/// Reads a whole file as UTF-8 text.
pub(crate) fn read_text(path: &Path) -> Result<String, PlotError> {
    fs::read_to_string(path).map_err(|e| PlotError::io(path, e))
}

/// Reads and parses a JSON file.
fn read_json(path: &Path) -> Result<Value, PlotError> {
    serde_json::from_str(&read_text(path)?).map_err(|source| PlotError::Json {
        path: path.to_path_buf(),
        source,
    })
}

/// Loads one run directory (`trajectory.csv` required, the rest optional).
pub(crate) fn load_run(dir: &Path, notes: &mut Vec<String>) -> Result<Run, PlotError> {
    let csv = dir.join("trajectory.csv");
    let traj = parse_trajectory(&csv, &read_text(&csv)?)?;
    if !traj.has("t") {
        return Err(PlotError::content(&csv, "no column named t"));
    }
    let summary_path = dir.join("summary.json");
    let summary = if summary_path.is_file() {
        Some(read_json(&summary_path)?)
    } else {
        notes.push(format!("{}: no summary.json", dir.display()));
        None
    };
    let scenario = load_scenario(dir, notes)?;
    let controller = summary
        .as_ref()
        .and_then(|s| s.get("controller"))
        .and_then(Value::as_str)
        .map(str::to_owned)
        .unwrap_or_else(|| dir_name(dir));
    Ok(Run {
        controller,
        traj,
        summary,
        scenario,
    })
}

/// The last component of `dir`, or `"run"`.
fn dir_name(dir: &Path) -> String {
    dir.file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "run".to_owned())
}

/// Reads `dir/scenario.toml`, falling back to defaults (with a notice) when absent.
fn load_scenario(dir: &Path, notes: &mut Vec<String>) -> Result<Scenario, PlotError> {
    let path = dir.join("scenario.toml");
    if !path.is_file() {
        notes.push(format!(
            "{}: no scenario.toml; using default limits (F_u = F_q = 2000) and u_d = 2 m/s",
            dir.display()
        ));
        return Ok(default_scenario(dir_name(dir)));
    }
    let text = read_text(&path)?;
    parse_scenario(&path, text)
}

/// A scenario with the SPEC's defaults.
fn default_scenario(name: String) -> Scenario {
    Scenario {
        name,
        description: String::new(),
        limit_f_u: DEFAULT_LIMIT,
        limit_f_q: DEFAULT_LIMIT,
        u_d: DEFAULT_U_D,
        n_max: None,
        delta_max: None,
        sample_time: None,
        text: None,
    }
}

/// Extracts name, description, limits and u_d from a scenario file's text.
pub(crate) fn parse_scenario(path: &Path, text: String) -> Result<Scenario, PlotError> {
    let table = parse_toml(path, &text)?;
    Ok(scenario_from(path, &table, text))
}

/// Parses TOML text into a table.
fn parse_toml(path: &Path, text: &str) -> Result<toml::Table, PlotError> {
    text.parse().map_err(|e: toml::de::Error| PlotError::Toml {
        path: path.to_path_buf(),
        reason: e.to_string(),
    })
}

/// The plot-relevant fields of a resolved scenario table; `text` is kept for the report.
fn scenario_from(path: &Path, table: &toml::Table, text: String) -> Scenario {
    let get = |keys: &[&str]| lookup(table, keys);
    let num = |keys: &[&str], default: f64| get(keys).and_then(as_f64).unwrap_or(default);
    let string = |key: &str| get(&[key]).and_then(|v| v.as_str().map(str::to_owned));
    let name = string("name").unwrap_or_else(|| dir_name(path.parent().unwrap_or(path)));
    Scenario {
        name,
        description: string("description").unwrap_or_default(),
        limit_f_u: num(&["vehicle", "limits", "F_u"], DEFAULT_LIMIT),
        limit_f_q: num(&["vehicle", "limits", "F_q"], DEFAULT_LIMIT),
        u_d: num(&["controller", "u_d"], DEFAULT_U_D),
        n_max: get(&["vehicle", "actuators", "n_max"]).and_then(as_f64),
        delta_max: get(&["vehicle", "actuators", "delta_max"]).and_then(as_f64),
        sample_time: get(&["sample_time"])
            .and_then(as_f64)
            .filter(|t| t.is_finite() && *t > 0.0),
        text: Some(text),
    }
}

/// A sweep's base scenario: `scenario.toml`, else the `[base]` table of `sweep.toml` (the
/// whole `sweep.toml` text is then what the report shows).
fn sweep_scenario(dir: &Path) -> Result<Option<Scenario>, PlotError> {
    let scen_path = dir.join("scenario.toml");
    if scen_path.is_file() {
        return parse_scenario(&scen_path, read_text(&scen_path)?).map(Some);
    }
    let sweep_path = dir.join("sweep.toml");
    if !sweep_path.is_file() {
        return Ok(None);
    }
    let text = read_text(&sweep_path)?;
    let table = parse_toml(&sweep_path, &text)?;
    let base = table
        .get("base")
        .and_then(toml::Value::as_table)
        .unwrap_or(&table);
    Ok(Some(scenario_from(&sweep_path, base, text)))
}

/// Follows a dotted key path through nested TOML tables.
fn lookup<'a>(table: &'a toml::Table, keys: &[&str]) -> Option<&'a toml::Value> {
    let (last, head) = keys.split_last()?;
    let mut t = table;
    for k in head {
        t = t.get(*k)?.as_table()?;
    }
    t.get(*last)
}

/// A TOML integer or float as f64.
fn as_f64(v: &toml::Value) -> Option<f64> {
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

/// Parses a numeric CSV: a header row, then rows of numbers (empty cells read as NaN).
pub(crate) fn parse_trajectory(path: &Path, text: &str) -> Result<Trajectory, PlotError> {
    let csv_err = |line: usize, reason: String| PlotError::Csv {
        path: path.to_path_buf(),
        line,
        reason,
    };
    let mut lines = text.lines().enumerate();
    let header = lines
        .next()
        .map(|(_, h)| h)
        .filter(|h| !h.trim().is_empty())
        .ok_or_else(|| csv_err(1, "empty file, no header row".to_owned()))?;
    let names: Vec<String> = header.split(',').map(|s| s.trim().to_owned()).collect();
    let mut cols = vec![Vec::new(); names.len()];
    for (i, line) in lines.filter(|(_, l)| !l.trim().is_empty()) {
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() != names.len() {
            let reason = format!("{} cells, header has {}", cells.len(), names.len());
            return Err(csv_err(i + 1, reason));
        }
        for (c, (cell, col)) in cells.iter().zip(cols.iter_mut()).enumerate() {
            col.push(parse_cell(cell).ok_or_else(|| {
                csv_err(
                    i + 1,
                    format!("column {}: {cell:?} is not a number", names[c]),
                )
            })?);
        }
    }
    Ok(Trajectory { names, cols })
}

/// A numeric cell; empty means NaN.
fn parse_cell(cell: &str) -> Option<f64> {
    let cell = cell.trim();
    if cell.is_empty() {
        Some(f64::NAN)
    } else {
        cell.parse().ok()
    }
}

/// Loads a compare directory: `comparison.json` plus each controller's run sub-directory.
fn load_compare(dir: &Path, notes: &mut Vec<String>) -> Result<Dataset, PlotError> {
    let path = dir.join("comparison.json");
    let json = read_json(&path)?;
    let list = json
        .get("controllers")
        .and_then(Value::as_array)
        .ok_or_else(|| PlotError::content(&path, "no \"controllers\" array"))?;
    let entries: Vec<Entry> = list
        .iter()
        .map(entry)
        .collect::<Result<_, _>>()
        .map_err(|reason| PlotError::content(&path, reason))?;
    let mut runs = Vec::new();
    for e in &entries {
        let sub: PathBuf = dir.join(&e.name);
        if sub.join("trajectory.csv").is_file() {
            let mut run = load_run(&sub, notes)?;
            run.controller.clone_from(&e.name);
            runs.push(run);
        } else {
            notes.push(format!(
                "controller {}: no {}; not plotted",
                e.name,
                sub.join("trajectory.csv").display()
            ));
        }
    }
    let scenario = json
        .get("scenario")
        .and_then(Value::as_str)
        .map(str::to_owned)
        .or_else(|| runs.first().map(|r| r.scenario.name.clone()))
        .unwrap_or_else(|| dir_name(dir));
    Ok(Dataset::Compare {
        scenario,
        entries,
        runs,
    })
}

/// One element of `comparison.json`'s `controllers`.
fn entry(v: &Value) -> Result<Entry, String> {
    let name = v
        .get("name")
        .and_then(Value::as_str)
        .ok_or("a controllers entry has no \"name\" string")?;
    if name.is_empty() || name.contains(['/', '\\']) || name == "." || name == ".." {
        return Err(format!("controller name {name:?} is not a directory name"));
    }
    Ok(Entry {
        name: name.to_owned(),
        status: v
            .get("status")
            .and_then(Value::as_str)
            .unwrap_or("unknown")
            .to_owned(),
        metrics: v.get("metrics").cloned().unwrap_or(Value::Null),
    })
}

/// A CSV file's header and rows, every row as long as the header (the file, line and
/// reason named otherwise).
fn read_table(path: &Path) -> Result<(Vec<String>, Vec<Vec<String>>), PlotError> {
    let mut records = parse_records(path, &read_text(path)?)?;
    if records.is_empty() {
        return Err(PlotError::Csv {
            path: path.to_path_buf(),
            line: 1,
            reason: "empty file, no header row".to_owned(),
        });
    }
    let header = records.remove(0);
    if let Some((i, r)) = records
        .iter()
        .enumerate()
        .find(|(_, r)| r.len() != header.len())
    {
        return Err(PlotError::Csv {
            path: path.to_path_buf(),
            line: i + 2,
            reason: format!("{} cells, header has {}", r.len(), header.len()),
        });
    }
    Ok((header, records))
}

/// Loads a sweep directory: `runs.csv`, optional `stats.json` and `scenario.toml` or
/// `sweep.toml`.
fn load_sweep(dir: &Path, notes: &mut Vec<String>) -> Result<Sweep, PlotError> {
    let path = dir.join("runs.csv");
    let (header, records) = read_table(&path)?;
    let stats_path = dir.join("stats.json");
    let stats = if stats_path.is_file() {
        Some(read_json(&stats_path)?)
    } else {
        notes.push(format!("{}: no stats.json", dir.display()));
        None
    };
    let scenario = sweep_scenario(dir)?;
    Ok(Sweep {
        header,
        rows: records,
        stats,
        scenario,
    })
}

/// Loads a tune directory: `tune.csv`, optional `tune.toml` and `best.toml`.
fn load_tune(dir: &Path, notes: &mut Vec<String>) -> Result<Tune, PlotError> {
    let path = dir.join("tune.csv");
    let (header, records) = read_table(&path)?;
    for col in ["evaluation", "objective"] {
        if !header.iter().any(|h| h == col) {
            return Err(PlotError::content(&path, format!("no column named {col}")));
        }
    }
    let def_path = dir.join("tune.toml");
    let def = if def_path.is_file() {
        Some(parse_toml(&def_path, &read_text(&def_path)?)?)
    } else {
        notes.push(format!("{}: no tune.toml", dir.display()));
        None
    };
    let best_path = dir.join("best.toml");
    let best = if best_path.is_file() {
        Some(parse_scenario(&best_path, read_text(&best_path)?)?)
    } else {
        None
    };
    Ok(Tune {
        header,
        rows: records,
        def,
        best,
    })
}

/// Splits CSV text into records of cells, honouring RFC 4180 double-quoted fields (which
/// may contain commas, doubled quotes and line breaks). Blank lines are skipped.
pub(crate) fn parse_records(path: &Path, text: &str) -> Result<Vec<Vec<String>>, PlotError> {
    let mut records = Vec::new();
    let (mut record, mut cell) = (Vec::new(), String::new());
    let (mut quoted, mut line) = (false, 1usize);
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        match (quoted, c) {
            (true, '"') if chars.peek() == Some(&'"') => {
                chars.next();
                cell.push('"');
            }
            (true, '"') => quoted = false,
            (true, c) => {
                line += usize::from(c == '\n');
                cell.push(c);
            }
            (false, '"') => quoted = true,
            (false, ',') => record.push(std::mem::take(&mut cell)),
            (false, '\r') => {}
            (false, '\n') => {
                line += 1;
                end_record(&mut records, &mut record, &mut cell);
            }
            (false, c) => cell.push(c),
        }
    }
    if quoted {
        return Err(PlotError::Csv {
            path: path.to_path_buf(),
            line,
            reason: "unterminated quoted field".to_owned(),
        });
    }
    end_record(&mut records, &mut record, &mut cell);
    Ok(records)
}

/// Closes the current record unless it is a blank line.
fn end_record(records: &mut Vec<Vec<String>>, record: &mut Vec<String>, cell: &mut String) {
    if record.is_empty() && cell.trim().is_empty() {
        cell.clear();
        return;
    }
    record.push(std::mem::take(cell));
    records.push(std::mem::take(record));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trajectory_by_name_with_nan() {
        let t = parse_trajectory(Path::new("t.csv"), "t,x\n0,1\n0.5,NaN\n1,\n").unwrap();
        assert_eq!(t.col("t").unwrap(), &[0.0, 0.5, 1.0]);
        assert!(t.col("x").unwrap()[1].is_nan() && t.col("x").unwrap()[2].is_nan());
        assert!(t.col("y").is_none());
    }

    #[test]
    fn ragged_row_names_the_line() {
        let e = parse_trajectory(Path::new("t.csv"), "t,x\n0,1\n1\n").unwrap_err();
        assert!(e.to_string().contains("t.csv:3"), "{e}");
    }

    #[test]
    fn quoted_csv_fields() {
        let r = parse_records(Path::new("r.csv"), "a,b\n1,\"x, \"\"y\"\"\"\n\n2,z\n").unwrap();
        assert_eq!(
            r,
            vec![vec!["a", "b"], vec!["1", "x, \"y\""], vec!["2", "z"]]
        );
    }

    #[test]
    fn scenario_limits_and_defaults() {
        let text = "name = \"n\"\n[vehicle.limits]\nF_u = 1500\n[controller]\nu_d = 1.5\n";
        let s = parse_scenario(Path::new("s.toml"), text.to_owned()).unwrap();
        assert_eq!((s.limit_f_u, s.limit_f_q, s.u_d), (1500.0, 2000.0, 1.5));
        assert_eq!(s.name, "n");
    }
}
