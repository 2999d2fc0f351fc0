//! `auvpf-fmu SCENARIO [--plant] [--set KEY=VALUE]... --dir DIR`: writes the FMU's
//! `modelDescription.xml` and `resources/` (`scenario.toml`, `auvpf-fmu.toml`) into DIR,
//! for `scripts/build-fmu.sh` to add the shared library and zip.
//!
//! `auvpf-fmu SCENARIO [--set KEY=VALUE]... --reference OUT.csv [--tune KEY=VALUE@T]
//! [--every N]`: writes instead the in-process reference of the two FMUs' loop
//! (`auvpf_fmi::reference`), with the tunable KEY given VALUE from the sample at t = T s
//! on, every N-th sample (t, x … q, F_u, F_q; shortest round-trip decimals), for
//! `scripts/fmu-check.sh` to hold FMPy's retuned run to, bit for bit.

use auvpf_fmi::model::{Model, Role};
use auvpf_fmi::reference::Tune;
use auvpf_sim::{builtin, Scenario};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

fn run() -> Result<(), String> {
    let usage = "usage: auvpf-fmu SCENARIO [--plant] [--set KEY=VALUE]... --dir DIR\n       \
                 auvpf-fmu SCENARIO [--set KEY=VALUE]... --reference OUT.csv \
                 [--tune KEY=VALUE@T] [--every N]";
    let mut args = std::env::args().skip(1);
    let (mut scenario, mut dir, mut role, mut sets) = (None, None, Role::Controller, Vec::new());
    let (mut reference, mut tune, mut every) = (None, None, 1u64);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--plant" => role = Role::Plant,
            "--dir" => dir = Some(PathBuf::from(args.next().ok_or(usage)?)),
            "--reference" => reference = Some(PathBuf::from(args.next().ok_or(usage)?)),
            "--tune" => tune = Some(args.next().ok_or(usage)?),
            "--every" => {
                let n = args.next().ok_or(usage)?;
                every = n
                    .parse()
                    .ok()
                    .filter(|&n| n > 0)
                    .ok_or_else(|| format!("--every must be a positive integer, got `{n}`"))?;
            }
            "--set" => sets.push(args.next().ok_or(usage)?),
            "-h" | "--help" => {
                println!("{usage}");
                return Ok(());
            }
            _ if scenario.is_none() && !a.starts_with('-') => scenario = Some(a),
            _ => return Err(format!("unexpected argument `{a}`\n{usage}")),
        }
    }
    let scenario = scenario.ok_or(usage)?;
    let source = builtin::resolve(&scenario).map_err(|e| e.to_string())?;
    let (s, warnings) = Scenario::load(&source, &sets).map_err(|e| e.to_string())?;
    for w in warnings {
        eprintln!("warning: {w}");
    }
    if let Some(out) = reference {
        return write_reference(&s, tune.as_deref(), every, &out);
    }
    let dir = dir.ok_or(usage)?;
    let model = Model::new(role, &s.to_toml()).map_err(|e| e.to_string())?;
    let resources = dir.join("resources");
    std::fs::create_dir_all(&resources).map_err(|e| format!("{}: {e}", resources.display()))?;
    let write = |path: PathBuf, text: &str| {
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))
    };
    write(
        dir.join("modelDescription.xml"),
        &auvpf_fmi::xml::model_description(&model),
    )?;
    write(resources.join("scenario.toml"), &model.scenario_text)?;
    write(
        resources.join("auvpf-fmu.toml"),
        &format!(
            "# Which model this FMU is (read by fmi2Instantiate).\nrole = \"{}\"\n",
            role.name()
        ),
    )?;
    println!("{}", role.model_identifier());
    Ok(())
}

/// `--reference OUT.csv [--tune KEY=VALUE@T] [--every N]` (see the crate doc).
fn write_reference(s: &Scenario, tune: Option<&str>, every: u64, out: &Path) -> Result<(), String> {
    let tune = match tune {
        None => None,
        Some(t) => {
            let bad = || format!("--tune must be KEY=VALUE@T (T in s), got `{t}`");
            let (key, rest) = t.split_once('=').ok_or_else(bad)?;
            let (value, at) = rest.split_once('@').ok_or_else(bad)?;
            let (value, at): (f64, f64) = (
                value.trim().parse().map_err(|_| bad())?,
                at.trim().parse().map_err(|_| bad())?,
            );
            let k = at / s.sample_time;
            if !(value.is_finite() && k >= 0.0 && (k - k.round()).abs() < 1e-6) {
                return Err(format!(
                    "--tune {t}: T must be a sample time, a whole number of sample_time = {} s",
                    s.sample_time
                ));
            }
            Some(Tune {
                sample: k.round() as u64,
                key: key.trim().into(),
                value,
            })
        }
    };
    use auvpf_fmi::reference::{co_simulation, co_simulation_3d, COLUMNS, COLUMNS_3D};
    let (columns, rows): (&[&str], Vec<Vec<f64>>) = if auvpf_sim::three_d::is_3d(s) {
        let rows = co_simulation_3d(s, tune.as_ref())?;
        (&COLUMNS_3D, rows.iter().map(|r| r.to_vec()).collect())
    } else {
        let rows = co_simulation(s, tune.as_ref())?;
        (&COLUMNS, rows.iter().map(|r| r.to_vec()).collect())
    };
    let mut text = format!("t,{}\n", columns.join(","));
    for (k, row) in rows.iter().enumerate().step_by(every as usize) {
        let t = k as f64 * s.sample_time;
        text.push_str(&format!("{t:?}"));
        for v in row {
            text.push_str(&format!(",{v:?}"));
        }
        text.push('\n');
    }
    std::fs::write(out, text).map_err(|e| format!("{}: {e}", out.display()))?;
    println!(
        "reference: {} samples{} -> {}",
        rows.len(),
        tune.map(|t| format!(", {} = {:?} from sample {}", t.key, t.value, t.sample))
            .unwrap_or_default(),
        out.display()
    );
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
