//! Cross-check of the Rust simulator against the independent Python reference
//! implementation `reference/spec_reference.py` (written from SPEC.md and the paper only).
//!
//! For each built-in scenario below, the resolved scenario (duration 15 s) is written to a
//! temporary TOML file, simulated by both implementations with every 100th sample recorded,
//! and the two tables are compared column by column.
//!
//! Error norm: for column j with scale S_j = max(1e-3, max_i max(|a_ij|, |b_ij|)) the
//! normalised error is e_ij = |a_ij − b_ij| / S_j and the test requires e_ij ≤ 1e-6.
//! A point-wise relative error is meaningless where a signal crosses zero (z_e, v_e, q,
//! the estimates …), so each column is measured against its own magnitude over the run;
//! the 1e-3 floor keeps columns that are identically ~0 (e.g. d_w under no disturbance,
//! where both sides are rounding noise) from demanding agreement below 1e-9 in absolute
//! terms. 1e-6 is SPEC §5's reproducibility target.
//!
//! Without `python3` the test **fails** when `CI` is set (`.ci/run` installs it), with a
//! message saying how to install it; elsewhere it is skipped with a notice that plain
//! `cargo test` shows (`auvpf_testkit::require_tool!`). `AUVPF_PYTHON=PATH` names the interpreter.

use std::collections::BTreeMap;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

const DURATION: f64 = 15.0;
const EVERY: u64 = 100;
const TOL: f64 = 1e-6;
const SCALE_FLOOR: f64 = 1e-3;

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join("..")
}

/// How to get the interpreter on Debian (what `.ci/run` does).
const INSTALL: &str = "apt-get install -y python3";

/// The interpreter: `AUVPF_PYTHON`, else `python3` on PATH.
fn python() -> std::ffi::OsString {
    std::env::var_os("AUVPF_PYTHON").unwrap_or_else(|| "python3".into())
}

fn python_available() -> bool {
    Command::new(python())
        .arg("--version")
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

/// Parse a CSV written by the reference: header + rows of floats.
fn parse_csv(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<String> = lines
        .next()
        .expect("empty CSV")
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    let rows = lines
        .enumerate()
        .map(|(i, line)| {
            line.split(',')
                .map(|s| {
                    s.trim()
                        .parse::<f64>()
                        .unwrap_or_else(|e| panic!("row {i}: cannot parse {s:?}: {e}"))
                })
                .collect::<Vec<f64>>()
        })
        .collect();
    (header, rows)
}

struct Worst {
    column: String,
    row: usize,
    t: f64,
    rust: f64,
    python: f64,
    err: f64,
}

/// Runs both implementations for one scenario; returns the per-column maximum normalised
/// error and the single worst entry.
fn compare(name: &str, tmp: &Path) -> (BTreeMap<String, f64>, Worst) {
    let source = auvpf_sim::builtin::resolve(name).expect("built-in scenario");
    // `load` returns the scenario and its list of notes/warnings (unused here).
    let (scenario, _notes) = auvpf_sim::Scenario::load(&source, &[format!("duration={DURATION}")])
        .expect("scenario loads");
    let toml_path = tmp.join(format!("{name}.toml"));
    let csv_path = tmp.join(format!("{name}.csv"));
    std::fs::write(&toml_path, scenario.to_toml()).expect("write scenario");

    let t0 = Instant::now();
    let mut sink = auvpf_sim::recorder::MemorySink::default();
    auvpf_sim::run::simulate(&scenario, EVERY, &mut sink).expect("rust simulation");
    let rust_time = t0.elapsed();

    let t0 = Instant::now();
    let script = repo_root().join("reference").join("spec_reference.py");
    let out = Command::new(python())
        .arg(&script)
        .arg(&toml_path)
        .args([
            "--duration",
            &DURATION.to_string(),
            "--every",
            &EVERY.to_string(),
        ])
        .arg("--out")
        .arg(&csv_path)
        .output()
        .expect("run python3");
    assert!(
        out.status.success(),
        "reference failed for {name}:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let py_time = t0.elapsed();
    println!("[{name}] rust {rust_time:.2?}, python reference {py_time:.2?}");

    let text = std::fs::read_to_string(&csv_path).expect("read reference CSV");
    let (header, rows) = parse_csv(&text);
    let rust_header: Vec<String> = sink.columns.iter().map(|s| s.to_string()).collect();
    assert_eq!(rust_header, header, "[{name}] column headers differ");
    assert_eq!(
        sink.len(),
        rows.len(),
        "[{name}] number of recorded rows differs"
    );

    let t_col = sink.column("t").expect("t column");
    let mut per_column = BTreeMap::new();
    let mut worst = Worst {
        column: String::new(),
        row: 0,
        t: 0.0,
        rust: 0.0,
        python: 0.0,
        err: -1.0,
    };
    for (j, col) in header.iter().enumerate() {
        let a = sink.column(col).expect("rust column");
        let b: Vec<f64> = rows.iter().map(|r| r[j]).collect();
        assert_eq!(b.len(), a.len());
        let scale = a
            .iter()
            .chain(b.iter())
            .fold(SCALE_FLOOR, |m, v| m.max(v.abs()));
        let mut col_max = 0.0f64;
        for (i, (&x, &y)) in a.iter().zip(&b).enumerate() {
            let err = if x == y { 0.0 } else { (x - y).abs() / scale };
            let err = if err.is_nan() { f64::INFINITY } else { err };
            col_max = col_max.max(err);
            if err > worst.err {
                worst = Worst {
                    column: col.clone(),
                    row: i,
                    t: t_col[i],
                    rust: x,
                    python: y,
                    err,
                };
            }
        }
        per_column.insert(col.clone(), col_max);
    }
    (per_column, worst)
}

#[test]
fn rust_simulator_matches_python_reference() {
    auvpf_testkit::require_tool!(
        "rust_simulator_matches_python_reference",
        &format!("python3 ({INSTALL})"),
        python_available()
    );
    let tmp = std::env::temp_dir().join(format!("auvpf-spec-reference-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).expect("temp dir");

    let mut failures = Vec::new();
    for name in ["uncertain", "nominal", "case1"] {
        let (per_column, worst) = compare(name, &tmp);
        let summary: Vec<String> = per_column
            .iter()
            .filter(|(_, &e)| e > 0.0)
            .map(|(c, e)| format!("{c}={e:.1e}"))
            .collect();
        println!(
            "[{name}] max normalised error {:.3e} (column {}, row {}, t = {}): rust {:e}, python {:e}",
            worst.err, worst.column, worst.row, worst.t, worst.rust, worst.python
        );
        println!("[{name}] per column (non-zero): {}", summary.join(" "));
        if worst.err > TOL {
            // First row/column where the tolerance is exceeded, for diagnosis.
            failures.push(format!(
                "{name}: worst column {} at row {} (t = {}): rust {:e} vs python {:e}, normalised error {:.3e} > {TOL:e}",
                worst.column, worst.row, worst.t, worst.rust, worst.python, worst.err
            ));
        }
    }
    let _ = std::fs::remove_dir_all(&tmp);
    assert!(
        failures.is_empty(),
        "reference mismatch:\n{}",
        failures.join("\n")
    );
}

/// Runs this test binary's reference test alone with a Python that does not exist.
fn run_without_python(ci: Option<&str>) -> std::process::Output {
    let mut cmd = Command::new(std::env::current_exe().unwrap());
    let name = auvpf_testkit::test_name!("rust_simulator_matches_python_reference");
    cmd.args(["--exact", &name])
        .env("AUVPF_PYTHON", "/nonexistent/auvpf-test/python3")
        .env_remove("CI");
    if let Some(v) = ci {
        cmd.env("CI", v);
    }
    cmd.output().unwrap()
}

/// Issue 8, item 2 (the same defect as the Chromium test): without python3 this test
/// passed, under CI too. It must fail under `CI=true` with an install hint, and skip
/// visibly elsewhere (the notice on stderr of a run without `--nocapture`).
#[test]
fn missing_python_fails_under_ci_and_skips_visibly_elsewhere() {
    let ci = run_without_python(Some("true"));
    let text = String::from_utf8_lossy(&ci.stdout);
    assert!(
        !ci.status.success(),
        "CI=true without python3 passed:\n{text}"
    );
    assert!(text.contains(INSTALL), "no install hint:\n{text}");
    // One meaning of CI: only CI=true fails.
    assert!(run_without_python(Some("1")).status.success());
    let dev = run_without_python(None);
    let err = String::from_utf8_lossy(&dev.stderr);
    assert!(
        dev.status.success(),
        "{}",
        String::from_utf8_lossy(&dev.stdout)
    );
    assert!(
        err.contains("SKIPPED: rust_simulator_matches_python_reference (needs python3")
            && err.contains(INSTALL),
        "skip notice not visible without --nocapture:\n{err}"
    );
}
