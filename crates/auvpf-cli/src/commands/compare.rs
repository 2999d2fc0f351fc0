use super::load;
use crate::cli::CompareArgs;
use crate::report::{Report, EXIT_FAILED};
use auvpf_sim::compare::compare as run_compare;
use auvpf_sim::scenario::ControllerKind;
use std::path::PathBuf;
use std::process::ExitCode;

pub fn compare(a: CompareArgs) -> Result<ExitCode, Report> {
    let kinds = if a.controllers.is_empty() {
        ControllerKind::ALL.to_vec()
    } else {
        let mut kinds = Vec::new();
        for name in &a.controllers {
            let k = ControllerKind::parse(name.trim()).map_err(|e| Report::input(format!("--controllers: {e}")))?;
            if kinds.contains(&k) {
                return Err(Report::input(format!("--controllers: `{name}` is listed twice")));
            }
            kinds.push(k);
        }
        kinds
    };
    let scenario = load(&a.scenario, None)?;
    let dir = a.out.clone().unwrap_or_else(|| PathBuf::from("runs").join(format!("{}-compare", scenario.name)));
    let cmp = run_compare(&scenario, &kinds, &dir, a.every).map_err(Report::failed)?;
    print!("{}", cmp.to_markdown());
    println!(
        "\nwrote {}/{{comparison.json, comparison.csv, comparison.md}} and one run directory per controller",
        dir.display()
    );
    let failed: Vec<&str> = cmp.controllers.iter().filter(|e| e.status != "ok").map(|e| e.name.as_str()).collect();
    if failed.is_empty() {
        Ok(ExitCode::SUCCESS)
    } else {
        eprintln!("error: failed runs: {}", failed.join(", "));
        Ok(ExitCode::from(EXIT_FAILED))
    }
}
