//! `auvpf-fmu SCENARIO [--plant] [--set KEY=VALUE]... --dir DIR`: writes the FMU's
//! `modelDescription.xml` and `resources/` (`scenario.toml`, `auvpf-fmu.toml`) into DIR,
//! for `scripts/build-fmu.sh` to add the shared library and zip.

use auvpf_fmi::model::{Model, Role};
use auvpf_sim::{builtin, Scenario};
use std::path::PathBuf;
use std::process::ExitCode;

fn run() -> Result<(), String> {
    let usage = "usage: auvpf-fmu SCENARIO [--plant] [--set KEY=VALUE]... --dir DIR";
    let mut args = std::env::args().skip(1);
    let (mut scenario, mut dir, mut role, mut sets) = (None, None, Role::Controller, Vec::new());
    while let Some(a) = args.next() {
        match a.as_str() {
            "--plant" => role = Role::Plant,
            "--dir" => dir = Some(PathBuf::from(args.next().ok_or(usage)?)),
            "--set" => sets.push(args.next().ok_or(usage)?),
            "-h" | "--help" => {
                println!("{usage}");
                return Ok(());
            }
            _ if scenario.is_none() && !a.starts_with('-') => scenario = Some(a),
            _ => return Err(format!("unexpected argument `{a}`\n{usage}")),
        }
    }
    let (scenario, dir) = (scenario.ok_or(usage)?, dir.ok_or(usage)?);
    let source = builtin::resolve(&scenario).map_err(|e| e.to_string())?;
    let (s, warnings) = Scenario::load(&source, &sets).map_err(|e| e.to_string())?;
    for w in warnings {
        eprintln!("warning: {w}");
    }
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

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
