//! `auvpf tune` (issue 17) through the library: the optimiser finds a known optimum, robust
//! mode's objective is the aggregate of its runs and those runs are the sweep's, candidates
//! that cannot run score +∞ without stopping the tune.

use auvpf_campaign::sweep::csv::value_cell;
use auvpf_campaign::sweep::SweepSpec;
use auvpf_campaign::tune::{run_tune, Objective, TuneReport, TuneSpec};
use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

/// A scratch directory under the target dir (removed at the start).
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("tune-tests")
        .join(name);
    let _ = fs::remove_dir_all(&dir);
    dir
}

fn strings(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

fn tune_into(spec: &TuneSpec, dir: &Path) -> TuneReport {
    let (plan, _) = spec.resolve().unwrap();
    run_tune(&plan, dir, &|_| {}).unwrap()
}

/// `tune.csv` as a header and rows of cells.
fn read_csv(dir: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = fs::read_to_string(dir.join("tune.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    assert!(rows.iter().all(|r| r.len() == header.len()));
    (header, rows)
}

fn col(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

fn num(cell: &str) -> f64 {
    cell.parse()
        .unwrap_or_else(|_| panic!("not a number: {cell:?}"))
}

/// A scenario built so that the optimum is known exactly: the paper vehicle starts level
/// at z = 11 m with u = u_d, so a line path with z0 = 11 m and elevation 0 passes through
/// it along its course and z_e stays 0 (z_e.iae = 0); any other line leaves an error to
/// correct. CMA-ES must find it from z0 = 10 m, γ = 0.05 rad within 2 mm and 1 mrad (a
/// random search of the same budget would be ~5 cm away; the start scores 4.4 m·s).
#[test]
fn tune_finds_the_line_through_the_start() {
    for seed in [1, 2] {
        let spec = TuneSpec {
            scenario: "nominal".into(),
            set: strings(&[
                "path.kind=line",
                "path.z0=10",
                "path.gamma=0.05",
                "duration=5",
                "initial.z=11",
                "initial.theta=0",
                "initial.u=1.5",
                "controller.u_d=1.5",
            ]),
            params: strings(&["path.z0=9:13", "path.gamma=-0.2:0.2"]),
            objective: Some("z_e.iae".into()),
            budget: 300,
            seed,
            ..TuneSpec::default()
        };
        let dir = scratch(&format!("known-optimum-{seed}"));
        let r = tune_into(&spec, &dir);
        let res = r.def.result.as_ref().unwrap();
        let (z0, gamma) = (r.best.values[0], r.best.values[1]);
        assert!((z0 - 11.0).abs() < 2e-3, "seed {seed}: z0 = {z0}");
        assert!(gamma.abs() < 1e-3, "seed {seed}: gamma = {gamma}");
        assert!(res.best_objective < 1e-3, "{}", res.best_objective);
        assert!(res.start_objective > 4.0, "{}", res.start_objective);
        assert_eq!(
            r.start.values,
            vec![10.0, 0.05],
            "evaluation 0 is the start"
        );
        assert_eq!(res.evaluations, 300);
        // best.toml is the scenario with the best values.
        let best = fs::read_to_string(dir.join("best.toml")).unwrap();
        let table: toml::Table = best.parse().unwrap();
        assert_eq!(table["path"]["z0"].as_float(), Some(z0));
        assert_eq!(table["path"]["gamma"].as_float(), Some(gamma));
    }
}

/// Type 7 95th percentile, written independently of the library's.
fn p95(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let h = 0.95 * (v.len() - 1) as f64;
    let (lo, frac) = (h.floor() as usize, h - h.floor());
    if frac == 0.0 || lo + 1 == v.len() {
        v[lo]
    } else {
        v[lo] + frac * (v[lo + 1] - v[lo])
    }
}

/// Robust mode: each evaluation's `objective` is the p95 of its rows' `run_objective`, bit
/// for bit; every evaluation sees the same perturbations (common random numbers), which
/// are the draws of `auvpf sweep` with the same seed and distributions, and the start's runs
/// are that sweep's runs.
#[test]
fn robust_objective_is_the_aggregate_of_the_runs_in_tune_csv() {
    let set = strings(&["duration=3"]);
    let robust = strings(&["plant.scale.m33=uniform:0.7:1.3", "disturbance.seed=seq:1"]);
    let spec = TuneSpec {
        scenario: "case2".into(),
        set: set.clone(),
        params: strings(&["controller.k1=0.5:5:log", "controller.k4=0.5:5:log"]),
        objective: Some("z_e.iae + 1e-4*tv_F_q".into()),
        budget: 10,
        seed: 11,
        population: Some(4),
        robust: robust.clone(),
        runs: Some(5),
        aggregate: Some("p95".into()),
        ..TuneSpec::default()
    };
    let dir = scratch("robust-p95");
    let r = tune_into(&spec, &dir);
    let (h, rows) = read_csv(&dir);
    let (ev, rep, obj, run_obj) = (
        col(&h, "evaluation"),
        col(&h, "replicate"),
        col(&h, "objective"),
        col(&h, "run_objective"),
    );
    let keys = [col(&h, "plant.scale.m33"), col(&h, "disturbance.seed")];
    assert_eq!(rows.len(), 10 * 5);
    let mut by_eval: BTreeMap<u64, Vec<&Vec<String>>> = BTreeMap::new();
    for row in &rows {
        by_eval.entry(num(&row[ev]) as u64).or_default().push(row);
    }
    assert_eq!(
        by_eval.keys().copied().collect::<Vec<_>>(),
        (0..10).collect::<Vec<_>>()
    );
    let mut best = (f64::INFINITY, 0);
    for (e, runs) in &by_eval {
        let objs: Vec<f64> = runs.iter().map(|r| num(&r[run_obj])).collect();
        let agg = num(&runs[0][obj]);
        assert!(runs.iter().all(|r| r[obj] == runs[0][obj]));
        assert_eq!(
            agg.to_bits(),
            p95(&objs).to_bits(),
            "evaluation {e}: {objs:?}"
        );
        assert_eq!(
            runs.iter().map(|r| num(&r[rep]) as u64).collect::<Vec<_>>(),
            (0..5).collect::<Vec<_>>()
        );
        if agg < best.0 {
            best = (agg, *e);
        }
    }
    let res = r.def.result.as_ref().unwrap();
    assert_eq!((res.best_objective, res.best_evaluation), best);
    assert!(res.best_objective <= res.start_objective);
    // The perturbations are the sweep's draws, the same for every evaluation.
    let sweep = SweepSpec {
        scenario: "case2".into(),
        set,
        runs: 5,
        seed: 11,
        vary: robust,
        controllers: vec![],
        shard: None,
    };
    let (plan, _) = sweep.resolve().unwrap();
    let objective = Objective::parse("z_e.iae + 1e-4*tv_F_q").unwrap();
    for runs in by_eval.values() {
        for (i, row) in runs.iter().enumerate() {
            let drawn: Vec<String> = plan
                .params(i as u64)
                .values
                .iter()
                .map(value_cell)
                .collect();
            assert_eq!(keys.map(|k| row[k].clone()).to_vec(), drawn);
        }
    }
    // The start (k1 = 5, k4 = 1, Table 4, inside the bounds) runs exactly the sweep's runs.
    assert_eq!(r.start.values, vec![5.0, 1.0]);
    for (i, row) in by_eval[&0].iter().enumerate() {
        let rec = plan.run(i as u64, None).unwrap();
        let j = objective.evaluate(rec.metrics.as_ref().unwrap()).unwrap();
        assert_eq!(num(&row[run_obj]).to_bits(), j.to_bits(), "run {i}");
    }
}

/// A candidate whose scenario is invalid (ω1·T ≥ 2; the start, 1900 rad/s, is close to it)
/// scores +∞ and is recorded with its error; the tune goes on and its best is a valid
/// candidate. In robust mode with the mean,
/// one invalid run (a negative mass drawn) makes the evaluation +∞.
#[test]
fn candidates_that_cannot_run_score_inf_and_the_tune_goes_on() {
    let spec = TuneSpec {
        scenario: "uncertain".into(),
        set: strings(&["duration=2", "controller.eso.omega1=1900"]),
        params: strings(&["controller.eso.omega1=1000:4000:log"]),
        objective: Some("z_e.iae".into()),
        budget: 24,
        seed: 3,
        ..TuneSpec::default()
    };
    let dir = scratch("invalid-candidates");
    let r = tune_into(&spec, &dir);
    let (h, rows) = read_csv(&dir);
    let (w, obj, status, err) = (
        col(&h, "controller.eso.omega1"),
        col(&h, "objective"),
        col(&h, "status"),
        col(&h, "error"),
    );
    let invalid: Vec<_> = rows.iter().filter(|r| num(&r[w]) >= 2000.0).collect();
    let valid: Vec<_> = rows.iter().filter(|r| num(&r[w]) < 2000.0).collect();
    assert!(!invalid.is_empty() && !valid.is_empty(), "{rows:?}");
    for row in &invalid {
        assert_eq!((row[obj].as_str(), row[status].as_str()), ("inf", "failed"));
        assert!(row[err].contains("controller.eso.omega1"), "{}", row[err]);
    }
    assert!(valid
        .iter()
        .all(|r| num(&r[obj]).is_finite() && r[status] == "ok"));
    let res = r.def.result.as_ref().unwrap();
    assert_eq!(res.evaluations, 24);
    assert_eq!(res.failed, invalid.len() as u64);
    assert!(res.best_objective.is_finite() && r.best.values[0] < 2000.0);

    let robust = TuneSpec {
        scenario: "uncertain".into(),
        set: strings(&["duration=1"]),
        params: strings(&["controller.k1=0.5:5"]),
        objective: Some("z_e.iae".into()),
        budget: 3,
        robust: strings(&["plant.scale.m33=uniform:-1:1.3"]),
        runs: Some(8),
        ..TuneSpec::default()
    };
    let dir = scratch("invalid-draws");
    tune_into(&robust, &dir);
    let (h, rows) = read_csv(&dir);
    let (obj, status, err) = (col(&h, "objective"), col(&h, "status"), col(&h, "error"));
    assert!(rows
        .iter()
        .any(|r| r[status] == "failed" && r[err].contains("m33")));
    for row in &rows {
        assert_eq!(row[obj], "inf", "every evaluation has a failed run");
    }
}
