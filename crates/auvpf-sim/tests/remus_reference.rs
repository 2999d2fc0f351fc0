//! Cross-check of the REMUS 100 plant, allocation, open-loop driver and Controller 1 on
//! REMUS against the independent Python reference `reference/remus_reference.py`
//! (written from SPEC §10 only, never from the Rust sources).
//!
//! Both scenarios run in full (remus-zigzag 60 s, remus-tanh 100 s), every 100th sample
//! recorded; every column the reference writes must exist in the Rust trajectory and
//! agree to 1e-9 of its own magnitude over the run: |a − b| / max(1e-3, max |a|, |b|).
//! The zig-zag is open-loop unstable (a 1e-12 change in θ(0) grows about 550× over the
//! run, measured on the reference), so 1e-9 still leaves rounding room while any
//! modelling difference (a sign, a missing term, a wrong clip) shows up at 1e-3 or more.

use std::path::{Path, PathBuf};
use std::process::Command;

const EVERY: u64 = 100;
const TOL: f64 = 1e-9;
const SCALE_FLOOR: f64 = 1e-3;

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join("..")
}

fn python3() -> Option<&'static str> {
    let ok = Command::new("python3")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    ok.then_some("python3")
}

fn parse_csv(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header = lines
        .next()
        .expect("empty CSV")
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|c| c.trim().parse::<f64>().unwrap())
                .collect()
        })
        .collect();
    (header, rows)
}

/// The worst normalised error over the columns the reference writes, with where it is.
fn compare(name: &str, python: &str, tmp: &Path) -> (f64, String) {
    let source = auvpf_sim::builtin::resolve(name).unwrap();
    let (scenario, _) = auvpf_sim::Scenario::load(&source, &[]).unwrap();
    let toml_path = tmp.join(format!("{name}.toml"));
    let csv_path = tmp.join(format!("{name}.csv"));
    std::fs::write(&toml_path, scenario.to_toml()).unwrap();
    let mut sink = auvpf_sim::recorder::MemorySink::default();
    let outcome = auvpf_sim::run::simulate(&scenario, EVERY, &mut sink).unwrap();
    assert!(outcome.failure.is_none(), "{name}: {:?}", outcome.failure);
    let out = Command::new(python)
        .arg(repo_root().join("reference").join("remus_reference.py"))
        .arg(&toml_path)
        .args(["--duration", &scenario.duration.to_string()])
        .args(["--every", &EVERY.to_string()])
        .arg("--out")
        .arg(&csv_path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "reference failed for {name}:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (header, rows) = parse_csv(&std::fs::read_to_string(&csv_path).unwrap());
    assert_eq!(sink.len(), rows.len(), "{name}: row counts differ");
    assert!(
        header.len() >= 11,
        "{name}: the reference wrote only {header:?}"
    );
    let mut worst = (0.0f64, String::new());
    for (j, col) in header.iter().enumerate() {
        let a = sink
            .column(col)
            .unwrap_or_else(|| panic!("{name}: the Rust trajectory has no column {col}"));
        let b: Vec<f64> = rows.iter().map(|r| r[j]).collect();
        let scale = a.iter().chain(&b).fold(SCALE_FLOOR, |m, v| m.max(v.abs()));
        for (i, (x, y)) in a.iter().zip(&b).enumerate() {
            let err = if x == y { 0.0 } else { (x - y).abs() / scale };
            let err = if err.is_nan() { f64::INFINITY } else { err };
            if err > worst.0 {
                worst = (err, format!("{col} at row {i}: rust {x:e}, python {y:e}"));
            }
        }
    }
    (worst.0, worst.1)
}

#[test]
fn remus_matches_the_independent_reference() {
    let python = python3();
    auvpf_testkit::require_tool!(
        "remus_matches_the_independent_reference",
        "python3 (apt-get install -y python3)",
        python.is_some()
    );
    let python = python.unwrap();
    let tmp = std::env::temp_dir().join(format!("auvpf-remus-reference-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let mut failures = Vec::new();
    for name in ["remus-zigzag", "remus-tanh"] {
        let (err, at) = compare(name, python, &tmp);
        println!("[{name}] worst normalised error {err:.3e} ({at})");
        if err > TOL {
            failures.push(format!("{name}: {err:.3e} > {TOL:e} ({at})"));
        }
    }
    let _ = std::fs::remove_dir_all(&tmp);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
