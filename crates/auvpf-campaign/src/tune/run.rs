//! [`run_tune`]: the optimiser's loop, its runs in parallel, its files written as one unit.

use super::cma;
use super::error::TuneError;
use super::files;
use super::plan::*;
use crate::integrity::{io_err, DirWriter};
use std::io::Write;
use std::path::Path;

/// Runs the tune on the current rayon pool and writes `tune.csv`, `best.toml`, `tune.md`
/// and `tune.toml` into `dir` as one unit. `on_event` is told about every run and every
/// finished generation. Candidates that fail are recorded, not errors; an I/O error stops
/// the tune (`Err`), leaving the directory marked incomplete.
///
/// Evaluation 0 is the start; it is part of generation 0 with CMA-ES's first generation.
pub fn run_tune(
    plan: &TunePlan,
    dir: &Path,
    on_event: &(dyn Fn(Event) + Sync),
) -> Result<TuneReport, TuneError> {
    let mut unit = DirWriter::begin(dir, "tune")?;
    let layout = files::Layout::of(plan);
    let mut file = unit.create("tune.csv")?;
    writeln!(file, "{}", layout.header()).map_err(io_err(file.path()))?;
    let budget = plan.def.budget;
    let mut done = 0u64;
    let mut generation = 0u64;
    let mut failed = 0u64;
    let mut start: Option<Candidate> = None;
    let mut best: Option<Candidate> = None;
    // Evaluates and records one generation of candidates (values of the tuned keys).
    let mut record = |values: &[Vec<f64>]| -> Result<Vec<f64>, TuneError> {
        let evaluated = plan.evaluate(done, generation, values, on_event);
        let mut text = String::new();
        for c in &evaluated {
            layout.rows(plan, c, &mut text);
        }
        let path = file.path().to_path_buf();
        file.write_all(text.as_bytes()).map_err(io_err(&path))?;
        let mut costs = Vec::with_capacity(values.len());
        for c in evaluated {
            costs.push(c.objective);
            if c.objective == f64::INFINITY {
                failed += 1;
            }
            if c.index == 0 {
                start = Some(c.clone());
            }
            if best.as_ref().is_none_or(|b| c.objective < b.objective) {
                best = Some(c);
            }
        }
        done += values.len() as u64;
        generation += 1;
        if let Some(b) = &best {
            on_event(Event::Generation {
                evaluations: done,
                best: b.objective,
                best_index: b.index,
            });
        }
        Ok(costs)
    };
    // Evaluation 0 is the start itself (exactly the scenario's values, clamped); it runs
    // together with CMA-ES's first generation (which does not depend on it), so that no
    // thread waits for it alone.
    if budget == 1 {
        record(std::slice::from_ref(&plan.start))?;
    } else {
        let start_u: Vec<f64> = plan
            .params
            .iter()
            .zip(&plan.start)
            .map(|(p, v)| p.coordinate(*v))
            .collect();
        let mut first = true;
        let mut generation_of = |positions: &[Vec<f64>]| -> Result<Vec<f64>, TuneError> {
            let mut values: Vec<Vec<f64>> = Vec::with_capacity(positions.len() + 1);
            if first {
                values.push(plan.start.clone());
            }
            values.extend(positions.iter().map(|u| {
                plan.params
                    .iter()
                    .zip(u)
                    .map(|(p, x)| p.value(*x))
                    .collect()
            }));
            let mut costs = record(&values)?;
            if std::mem::take(&mut first) {
                costs.remove(0);
            }
            Ok(costs)
        };
        cma::run(
            plan.def.population as usize,
            budget - 1,
            plan.def.seed,
            &start_u,
            &mut generation_of,
        )?;
    }
    let (Some(start), Some(best)) = (start, best) else {
        return Err(TuneError::Optimiser("no evaluation was made".into()));
    };
    unit.persist(file)?;
    let mut def = plan.def.clone();
    def.result = Some(TuneResult {
        evaluations: done,
        generations: generation,
        failed,
        best_evaluation: best.index,
        best_objective: best.objective,
        start_objective: start.objective,
        best: files::value_table(plan, &best.values),
        start: files::value_table(plan, &start.values),
    });
    let report = TuneReport { def, start, best };
    files::write_results(plan, &report, &mut unit)?;
    unit.commit()?;
    Ok(report)
}
