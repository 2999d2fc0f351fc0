//! Cross-check of the 6-DOF REMUS 100 plant against the independent Python reference
//! `reference/remus6dof_reference.py` (written from SPEC §17 only, never from the Rust
//! sources: a general 6×6 Gauss–Jordan inverse instead of the two blocks, J(η) as a
//! matrix product, its own trim solver).
//!
//! Two open-loop manoeuvres from the straight level trim at 1.5 m/s, every 100th sample
//! compared: a turning circle (1500 rpm, δ_r = 10°, 100 s) and a heading-triggered
//! horizontal 10°/10° zig-zag of the rudder about its trim (60 s), the propeller and stern
//! plane held. Every column must agree to 1e-9 of its own magnitude over the run,
//! |a − b| / max(1e-3, max |a|, |b|), as `remus_reference.rs` does for §10.

use auvpf_core::allocation3d::SixDofActuatorParams;
use auvpf_core::remus100_6dof::{Remus100SixDof, Trim};
use auvpf_core::state3d::{Fins, State3d};
use auvpf_sim::plant::{SixDofPlant, SixDofPlantState};
use std::path::{Path, PathBuf};

use crate::support;
use std::process::Command;

const T: f64 = 0.001;
const EVERY: u64 = 100;
const TOL: f64 = 1e-9;
const SCALE_FLOOR: f64 = 1e-3;

fn script() -> PathBuf {
    support::repo_root()
        .join("reference")
        .join("remus6dof_reference.py")
}

/// How the actuators are commanded.
enum Driver {
    /// Held from t = 0.
    Hold(Fins),
    /// The heading-triggered zig-zag of the reference's docstring.
    ZigZag {
        held: Fins,
        amplitude: f64,
        switch: f64,
    },
}

/// The Rust run: every `EVERY`-th row and the last, in the reference's columns.
fn simulate(trim: &Trim, driver: &Driver, duration: f64) -> Vec<Vec<f64>> {
    let d = Remus100SixDof::PRESTERO.dynamics().unwrap();
    let plant = SixDofPlant::new(d, SixDofActuatorParams::REMUS100, T, 1).unwrap();
    let limits = SixDofActuatorParams::REMUS100;
    let mut s = SixDofPlantState::at_trim(trim, 10.0);
    let psi0 = s.vehicle.psi;
    let steps = (duration / T).round() as u64;
    let mut rudder = match driver {
        Driver::ZigZag {
            held, amplitude, ..
        } => held.delta_r + amplitude,
        Driver::Hold(f) => f.delta_r,
    };
    let mut rows = Vec::new();
    for k in 0..=steps {
        let cmd = match driver {
            Driver::Hold(f) => *f,
            Driver::ZigZag {
                held,
                amplitude,
                switch,
            } => {
                let dpsi = s.vehicle.psi - psi0;
                if dpsi <= -switch {
                    rudder = held.delta_r - amplitude;
                } else if dpsi >= *switch {
                    rudder = held.delta_r + amplitude;
                }
                Fins {
                    delta_r: rudder,
                    ..*held
                }
            }
        };
        let cmd = Fins {
            n: cmd.n.clamp(-limits.n_max, limits.n_max),
            delta_s: cmd.delta_s.clamp(-limits.delta_max, limits.delta_max),
            delta_r: cmd.delta_r.clamp(-limits.delta_max, limits.delta_max),
        };
        if k % EVERY == 0 || k == steps {
            let mut row = vec![k as f64 * T];
            row.extend(s.vehicle.values());
            row.extend(s.fins.values());
            row.extend(cmd.values());
            rows.push(row);
        }
        if k == steps {
            break;
        }
        s = plant.step(k, &s, &cmd).unwrap().next;
    }
    rows
}

fn columns() -> Vec<&'static str> {
    let mut c = vec!["t"];
    c.extend(State3d::NAMES);
    c.extend(Fins::NAMES);
    c.extend(Fins::COMMAND_NAMES);
    c
}

fn trim_json(t: &Trim) -> serde_json::Value {
    serde_json::json!({
        "x": 0.0, "y": 0.0, "z": 10.0, "phi": t.phi, "theta": t.theta, "psi": 0.0,
        "u": t.u, "v": t.v, "w": t.w, "p": 0.0, "q": 0.0, "r": 0.0,
        "n": t.fins.n, "delta_s": t.fins.delta_s, "delta_r": t.fins.delta_r,
    })
}

/// Starts the reference on `spec`, writing `tmp/name.csv`.
fn start(name: &str, python: &str, tmp: &Path, spec: &serde_json::Value) -> std::process::Child {
    let json = tmp.join(format!("{name}.json"));
    std::fs::write(&json, spec.to_string()).unwrap();
    Command::new(python)
        .arg(script())
        .arg(&json)
        .arg("--out")
        .arg(tmp.join(format!("{name}.csv")))
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap()
}

/// The worst normalised difference over every column, with where it is.
fn compare(name: &str, tmp: &Path, child: std::process::Child, rust: &[Vec<f64>]) -> (f64, String) {
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "reference failed for {name}:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = tmp.join(format!("{name}.csv"));
    let (header, rows) = support::parse_csv(&std::fs::read_to_string(&csv).unwrap());
    assert_eq!(header, columns(), "{name}: columns differ");
    assert_eq!(rows.len(), rust.len(), "{name}: row counts differ");
    let mut worst = (0.0f64, String::new());
    for (j, col) in header.iter().enumerate() {
        let a: Vec<f64> = rust.iter().map(|r| r[j]).collect();
        let b: Vec<f64> = rows.iter().map(|r| r[j]).collect();
        let (err, i) = support::worst_normalised(&a, &b, SCALE_FLOOR);
        if err > worst.0 {
            worst = (
                err,
                format!("{col} at row {i}: rust {:e}, python {:e}", a[i], b[i]),
            );
        }
    }
    (worst.0, worst.1)
}

#[test]
fn six_dof_plant_matches_the_independent_reference() {
    let Some(python) = support::python3() else {
        if std::env::var_os("CI").is_some() {
            panic!("python3 is missing: install it (apt-get install -y python3) to run the 6-DOF reference check");
        }
        eprintln!(
            "SKIPPED six_dof_plant_matches_the_independent_reference: python3 is not installed"
        );
        return;
    };
    let tmp =
        std::env::temp_dir().join(format!("auvpf-remus6dof-reference-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let d = Remus100SixDof::PRESTERO.dynamics().unwrap();
    let trim = d.level_trim(1.5).unwrap();

    // The trims of the two implementations (each its own Newton solver).
    let out = Command::new(python)
        .arg(script())
        .args(["--trim", "1.5"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let py: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for (key, rust) in [
        ("theta", trim.theta),
        ("phi", trim.phi),
        ("v", trim.v),
        ("w", trim.w),
        ("n", trim.fins.n),
        ("delta_s", trim.fins.delta_s),
        ("delta_r", trim.fins.delta_r),
    ] {
        let p = py[key].as_f64().unwrap();
        assert!(
            (p - rust).abs() <= 1e-12 * rust.abs().max(1.0),
            "trim {key}: rust {rust:e}, python {p:e}"
        );
    }

    let n1500 = 1500.0 * std::f64::consts::PI / 30.0;
    let turn = Fins {
        n: n1500,
        delta_s: trim.fins.delta_s,
        delta_r: 10f64.to_radians(),
    };
    let (amplitude, switch) = (10f64.to_radians(), 10f64.to_radians());
    let cases = [
        (
            "turning-circle",
            100.0,
            Driver::Hold(turn),
            serde_json::json!({"schedule": [[0.0, turn.n, turn.delta_s, turn.delta_r]]}),
        ),
        (
            "zigzag",
            60.0,
            Driver::ZigZag {
                held: trim.fins,
                amplitude,
                switch,
            },
            serde_json::json!({"zigzag": {"n": trim.fins.n, "delta_s": trim.fins.delta_s,
                "rudder_trim": trim.fins.delta_r, "amplitude": amplitude, "switch": switch}}),
        ),
    ];
    // Both references run at once (each is single-threaded) while Rust simulates.
    let started: Vec<_> = cases
        .into_iter()
        .map(|(name, duration, driver, drive)| {
            let mut spec = serde_json::json!({
                "sample_time": T, "duration": duration, "every": EVERY,
                "initial": trim_json(&trim),
            });
            spec.as_object_mut()
                .unwrap()
                .extend(drive.as_object().unwrap().clone());
            (name, duration, driver, start(name, python, &tmp, &spec))
        })
        .collect();
    let mut failures = Vec::new();
    for (name, duration, driver, child) in started {
        let rust = simulate(&trim, &driver, duration);
        let (err, at) = compare(name, &tmp, child, &rust);
        println!("[{name}] worst normalised difference {err:.3e} ({at})");
        if err > TOL {
            failures.push(format!("{name}: {err:.3e} > {TOL:e} ({at})"));
        }
        // The manoeuvre did what it says: a turn to port; the zig-zag switched.
        let psi = rust.last().unwrap()[6];
        if name == "turning-circle" {
            assert!(psi < -10.0, "ψ = {psi}");
        } else {
            let rudders: Vec<f64> = rust.iter().map(|r| r[18]).collect();
            let switches = rudders.windows(2).filter(|w| w[0] != w[1]).count();
            assert!(switches >= 3, "the zig-zag switched {switches} times");
            assert!(psi.abs() < 1.0, "the zig-zag wandered off: ψ = {psi}");
        }
    }
    let _ = std::fs::remove_dir_all(&tmp);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
