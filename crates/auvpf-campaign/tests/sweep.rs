//! Robustness campaigns (issue 5): determinism across thread counts, shard + merge equality,
//! distribution parsing, statistics consistent with runs.csv, failed runs recorded.

use auvpf_campaign::sweep::{
    self, merge, run_sweep, Plan, Shard, Stats, SweepError, SweepOptions, SweepSpec,
};
use std::fs;
use std::path::{Path, PathBuf};

const FILES: [&str; 4] = ["runs.csv", "stats.json", "stats.md", "sweep.toml"];

fn spec(scenario: &str, set: &[&str], runs: u64, vary: &[&str]) -> SweepSpec {
    SweepSpec {
        scenario: scenario.into(),
        set: set.iter().map(|s| s.to_string()).collect(),
        runs,
        seed: 7,
        vary: vary.iter().map(|s| s.to_string()).collect(),
        controllers: vec![],
        shard: None,
    }
}

fn plan(s: &SweepSpec) -> Plan {
    s.resolve().unwrap().0
}

/// A scratch directory under the target dir (kept small, removed at the start).
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("sweep-tests")
        .join(name);
    let _ = fs::remove_dir_all(&dir);
    dir
}

fn run_in_pool(plan: &Plan, out: &Path, threads: usize, chunk: usize) -> Stats {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let mut opts = SweepOptions::new(out);
    opts.chunk = chunk;
    pool.install(|| run_sweep(plan, &opts, &|_| {}))
        .unwrap()
        .stats
}

fn assert_same_files(a: &Path, b: &Path) {
    for f in FILES {
        let (x, y) = (fs::read(a.join(f)).unwrap(), fs::read(b.join(f)).unwrap());
        assert!(
            x == y,
            "{f} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

/// Rows of runs.csv as (header, rows of cells).
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    (header, rows)
}

fn column(header: &[String], name: &str) -> usize {
    header.iter().position(|h| h == name).unwrap()
}

fn mixed_spec() -> SweepSpec {
    let mut s = spec(
        "case2",
        &["duration=3"],
        5,
        &[
            "plant.scale.m33=uniform:0.7:1.3",
            "controller.k1=normal:5:0.5",
            "disturbance.seed=seq:1",
            "controller.ntd.r=grid:50:150:2",
        ],
    );
    s.controllers = vec!["eso-ntd-backstepping".into(), "backstepping".into()];
    s
}

#[test]
fn byte_identical_on_one_and_two_threads() {
    let p = plan(&mixed_spec());
    assert_eq!(p.total(), 5 * 2 * 2);
    let (a, b) = (scratch("det-1"), scratch("det-2"));
    let sa = run_in_pool(&p, &a, 1, 256);
    let sb = run_in_pool(&p, &b, 2, 3); // small batches: rows cross batch boundaries
    assert_eq!(sa, sb);
    assert_same_files(&a, &b);
    assert_eq!(sa.failed, 0);
    assert_eq!(sa.groups.len(), 2);
}

#[test]
fn three_shards_merge_to_the_unsharded_result() {
    let s = mixed_spec();
    let whole = scratch("shard-whole");
    run_in_pool(&plan(&s), &whole, 2, 256);
    let mut dirs = Vec::new();
    for k in 1..=3 {
        let mut sk = s.clone();
        sk.shard = Some(Shard { index: k, count: 3 });
        let p = plan(&sk);
        assert_eq!(p.shard_len(), p.indices().count() as u64);
        let d = scratch(&format!("shard-{k}"));
        let stats = run_in_pool(&p, &d, 2, 256);
        assert_eq!(stats.shard.as_deref(), Some(format!("{k}/3").as_str()));
        dirs.push(d);
    }
    // 20 runs over 3 shards: 7 + 7 + 6.
    let (_, rows) = read_csv(&dirs[2].join("runs.csv"));
    assert_eq!(rows.len(), 6);
    assert!(rows.iter().all(|r| r[0].parse::<u64>().unwrap() % 3 == 2));
    // Any order of the directories.
    dirs.reverse();
    let merged = scratch("shard-merged");
    merge(&dirs, &merged).unwrap();
    assert_same_files(&whole, &merged);
}

#[test]
fn merge_refuses_incomplete_duplicate_and_foreign_shards() {
    let mut s = spec(
        "nominal",
        &["duration=0.5"],
        4,
        &["controller.k1=uniform:1:2"],
    );
    let mut dirs = Vec::new();
    for k in 1..=3 {
        s.shard = Some(Shard { index: k, count: 3 });
        let d = scratch(&format!("refuse-{k}"));
        run_in_pool(&plan(&s), &d, 1, 256);
        dirs.push(d);
    }
    let out = scratch("refuse-out");
    let msg = |dirs: &[PathBuf]| merge(dirs, &out).unwrap_err().to_string();
    let missing = msg(&dirs[..2]);
    assert!(missing.contains("missing 1 of 3 shards: 3/3"), "{missing}");
    let twice = msg(&[dirs[0].clone(), dirs[1].clone(), dirs[0].clone()]);
    assert!(twice.contains("shard 1/3 given twice"), "{twice}");

    // A shard of a sweep with another seed.
    s.seed = 8;
    s.shard = Some(Shard { index: 3, count: 3 });
    let other = scratch("refuse-other-seed");
    run_in_pool(&plan(&s), &other, 1, 256);
    let foreign = msg(&[dirs[0].clone(), dirs[1].clone(), other]);
    assert!(
        foreign.contains("not shards of the same sweep: `seed` differs (7 vs 8)"),
        "{foreign}"
    );

    // An unsharded directory is not a shard.
    s.shard = None;
    let whole = scratch("refuse-whole");
    run_in_pool(&plan(&s), &whole, 1, 256);
    assert!(msg(&[whole]).contains("is not a shard"));
    assert!(!out.exists(), "nothing written on refusal");
}

fn resolve_err(vary: &[&str]) -> String {
    let e = spec("uncertain", &["duration=1"], 3, vary)
        .resolve()
        .unwrap_err();
    assert!(e.is_input(), "{e}");
    e.to_string()
}

#[test]
fn distribution_specs_are_checked_before_any_run() {
    for (vary, needles) in [
        (
            "plant.scale.m33=uniform:1.3:0.7",
            &["plant.scale.m33", "LO > HI"][..],
        ),
        (
            "plant.scale.m99=uniform:0.7:1.3",
            &["unknown key `plant.scale.m99`", "expected one of"],
        ),
        ("vehicle.m11=normal:1000:-1", &["vehicle.m11", "SD < 0"]),
        ("controller.k1=grid:1:2:1", &["controller.k1", "STEPS >= 2"]),
        ("controller.k1=grid:1:2", &["grid:LO:HI:STEPS"]),
        ("controller.k1=uniform:1", &["uniform:LO:HI"]),
        (
            "controller.k1=beta:1:2",
            &["unknown distribution `beta`", "normal:MEAN:SD"],
        ),
        ("controller.k1", &["expected KEY=DIST"]),
        (
            "controller.kind=uniform:0:1",
            &["controller.kind", "string key"],
        ),
        (
            "controller.kind=choice:backstepping,pid",
            &["controller.kind", "pid"],
        ),
        ("vehicle.m11=list:1000,-1", &["vehicle.m11", "must be > 0"]),
        ("disturbance.seed=seq:0.5", &["integer key"]),
        ("vehicle=uniform:0:1", &["table, not a scalar"]),
    ] {
        let e = resolve_err(&[vary]);
        for n in needles {
            assert!(e.contains(n), "{vary}: `{e}` lacks `{n}`");
        }
    }
    let twice = resolve_err(&["controller.k1=uniform:1:2", "controller.k1=uniform:2:3"]);
    assert!(twice.contains("varied twice"), "{twice}");
    let e = spec("uncertain", &["vehicle.m11=-1"], 1, &[])
        .resolve()
        .unwrap_err();
    assert!(e.to_string().contains("vehicle.m11"), "{e}");
    let mut s = spec("uncertain", &[], 1, &[]);
    s.controllers = vec!["pid".into()];
    assert!(s
        .resolve()
        .unwrap_err()
        .to_string()
        .contains("--controllers"));
    assert!(matches!(
        Shard::parse("4/3"),
        Err(SweepError::Option { .. })
    ));
    assert!(Shard::parse("0/3").is_err() && Shard::parse("x").is_err());
    assert_eq!(
        Shard::parse("2/16").unwrap(),
        Shard {
            index: 2,
            count: 16
        }
    );
}

/// Issue 8 item 13: an integer key's draws must fit a 64-bit integer; before, they were
/// silently clamped (`disturbance.seed=uniform:0:1e30` gave seeds up to 2⁶³ − 1).
#[test]
fn out_of_range_integer_draws_are_refused() {
    for vary in [
        "disturbance.seed=uniform:0:1e30",
        "disturbance.seed=uniform:-1e19:5",
        "disturbance.seed=normal:0:2e18",
        "disturbance.seed=grid:0:1e19:3",
        "rk4_substeps=scale-uniform:1:1e20",
    ] {
        let e = resolve_err(&[vary]);
        let key = vary.split('=').next().unwrap();
        assert!(
            e.contains(key) && e.contains("do not fit a 64-bit integer"),
            "{vary}: {e}"
        );
    }
    // The widest representable ranges still resolve.
    for vary in [
        "disturbance.seed=uniform:0:9e18",
        "disturbance.seed=normal:1e18:1e17",
    ] {
        assert!(
            spec("uncertain", &["duration=1"], 3, &[vary])
                .resolve()
                .is_ok(),
            "{vary}"
        );
    }
}

#[test]
fn run_layout_grids_seq_and_integer_keys() {
    let mut s = spec(
        "case2",
        &["duration=1"],
        3,
        &[
            "controller.k1=grid:1:3:3",
            "disturbance.seed=seq:10",
            "rk4_substeps=uniform:1:4",
            "controller.k2=list:4,6",
            "controller.k3=scale-uniform:0.5:2",
        ],
    );
    s.controllers = vec!["backstepping".into(), "fuzzy-smc".into()];
    let p = plan(&s);
    assert_eq!(p.points(), 6);
    assert_eq!(p.total(), 3 * 6 * 2);
    let int = |v: &toml::Value| v.as_integer().unwrap();
    let float = |v: &toml::Value| v.as_float().unwrap();
    for i in 0..p.total() {
        let r = p.params(i);
        let (c, rest) = (i % 2, i / 2);
        assert_eq!(r.replicate, rest % 3);
        assert_eq!(r.point, rest / 3);
        assert_eq!(
            r.controller.unwrap().name(),
            ["backstepping", "fuzzy-smc"][c as usize]
        );
        // First axis slowest: point = k1_index · 2 + k2_index.
        assert_eq!(float(&r.values[0]), [1.0, 2.0, 3.0][(r.point / 2) as usize]);
        assert_eq!(float(&r.values[3]), [4.0, 6.0][(r.point % 2) as usize]);
        assert_eq!(int(&r.values[1]), 10 + r.replicate as i64);
        assert!((1..=4).contains(&int(&r.values[2])));
        let k3 = float(&r.values[4]);
        assert!((0.5..2.0).contains(&k3), "{k3}"); // base k3 = 1
                                                   // Common random numbers: same replicate → same draws at every point and controller.
        let r0 = p.params(r.replicate * 2);
        assert_eq!((&r.values[2], &r.values[4]), (&r0.values[2], &r0.values[4]));
        p.scenario(&r).unwrap();
    }
    // Integer uniform covers its range.
    let mut seen = [false; 4];
    let wide = plan(&spec("nominal", &[], 200, &["rk4_substeps=uniform:1:4"]));
    for i in 0..200 {
        seen[(int(&wide.params(i).values[0]) - 1) as usize] = true;
    }
    assert_eq!(seen, [true; 4]);
}

#[test]
fn uniform_draws_have_the_right_moments() {
    let p = plan(&spec(
        "nominal",
        &[],
        4000,
        &["controller.k1=uniform:-1:1", "controller.k2=normal:3:0.5"],
    ));
    let (mut s1, mut s2, mut q2) = (0.0, 0.0, 0.0);
    for i in 0..4000 {
        let v = p.params(i).values;
        let (a, b) = (v[0].as_float().unwrap(), v[1].as_float().unwrap());
        assert!((-1.0..1.0).contains(&a));
        s1 += a;
        s2 += b;
        q2 += (b - 3.0) * (b - 3.0);
    }
    // Standard errors: 0.577/√4000 ≈ 0.009 and 0.5/√4000 ≈ 0.008; 5σ bounds.
    assert!((s1 / 4000.0).abs() < 0.046, "{}", s1 / 4000.0);
    assert!((s2 / 4000.0 - 3.0).abs() < 0.04);
    assert!(((q2 / 4000.0).sqrt() - 0.5).abs() < 0.03);
}

/// Mean/min/max recomputed from runs.csv.
fn recompute(path: &Path, metric: &str) -> (usize, f64, f64, f64) {
    let (h, rows) = read_csv(path);
    let c = column(&h, metric);
    let v: Vec<f64> = rows.iter().map(|r| r[c].parse().unwrap()).collect();
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    let min = v.iter().copied().fold(f64::INFINITY, f64::min);
    let max = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (v.len(), mean, min, max)
}

#[test]
fn twenty_run_m33_sweep_of_uncertain_has_no_failure_and_consistent_stats() {
    let p = plan(&spec(
        "uncertain",
        &[],
        20,
        &["plant.scale.m33=uniform:0.7:1.3"],
    ));
    let out = scratch("uncertain-m33");
    let stats = run_sweep(&p, &SweepOptions::new(&out), &|_| {})
        .unwrap()
        .stats;
    assert_eq!((stats.runs, stats.ok, stats.failed), (20, 20, 0));
    let (h, rows) = read_csv(&out.join("runs.csv"));
    let m33 = column(&h, "plant.scale.m33");
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r[0], i.to_string());
        assert_eq!(r[column(&h, "status")], "ok");
        let v: f64 = r[m33].parse().unwrap();
        assert!((0.7..1.3).contains(&v), "{v}");
    }
    let json = fs::read_to_string(out.join("stats.json")).unwrap();
    assert_eq!(json, stats.to_json());
    let parsed: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(parsed["groups"][0]["metrics"]["z_e.rms"]["count"], 20);
    let g = &stats.groups[0];
    for metric in ["z_e.steady_max_abs", "z_e.rms", "effort_F_q", "eso_rms.d_q"] {
        let (n, mean, min, max) = recompute(&out.join("runs.csv"), metric);
        let m = g.metrics.get(metric).unwrap();
        assert_eq!(m.count as usize, n);
        assert!((m.mean - mean).abs() <= 1e-12 * mean.abs(), "{metric}");
        assert_eq!((m.min, m.max), (min, max), "{metric}");
        assert!(m.min <= m.p5 && m.p5 <= m.p50 && m.p50 <= m.p95 && m.p95 <= m.max);
    }
    // The paper's controller keeps the cross-track error small for every m33 in ±30 %.
    let worst = g.worst.as_ref().unwrap();
    assert_eq!(worst.by.as_deref(), Some("z_e.steady_max_abs"));
    assert_eq!(
        worst.value,
        Some(g.metrics.get("z_e.steady_max_abs").unwrap().max)
    );
    assert!(worst
        .command
        .starts_with("auvpf run uncertain --set plant.scale.m33="));
    assert!(fs::read_to_string(out.join("stats.md"))
        .unwrap()
        .contains(&worst.command));
}

#[test]
fn invalid_draws_and_divergence_fail_their_runs_only() {
    let p = plan(&spec(
        "uncertain",
        &["duration=0.5", "vehicle.limits.F_q=1e308"],
        8,
        &[
            "plant.scale.m33=uniform:-0.5:1.5",
            "controller.k4=list:1,1e305",
        ],
    ));
    let out = scratch("failing");
    let stats = run_sweep(&p, &SweepOptions::new(&out), &|_| {})
        .unwrap()
        .stats;
    let (h, rows) = read_csv(&out.join("runs.csv"));
    let (st, er, m33) = (
        column(&h, "status"),
        column(&h, "error"),
        column(&h, "plant.scale.m33"),
    );
    let mut kinds = (0, 0, 0);
    for r in &rows {
        let negative = r[m33].parse::<f64>().unwrap() <= 0.0;
        let huge_gain = r[column(&h, "controller.k4")] != "1.0";
        match (negative, huge_gain) {
            (true, _) => {
                assert_eq!(r[st], "failed");
                assert!(
                    r[er].contains("plant.scale.m33") && r[er].contains("must be > 0"),
                    "{}",
                    r[er]
                );
                kinds.0 += 1;
            }
            (false, true) => {
                assert_eq!(r[st], "failed");
                assert!(r[er].contains("diverged"), "{}", r[er]);
                assert!(r[er + 1].is_empty(), "no metrics for a failed run");
                kinds.1 += 1;
            }
            (false, false) => {
                assert_eq!((r[st].as_str(), r[er].as_str()), ("ok", ""));
                kinds.2 += 1;
            }
        }
    }
    assert!(kinds.0 > 0 && kinds.1 > 0 && kinds.2 > 0, "{kinds:?}");
    assert_eq!(stats.failed as usize, kinds.0 + kinds.1);
    // Failed runs count as worst: the first failed index.
    let first_failed = rows.iter().position(|r| r[st] == "failed").unwrap();
    assert_eq!(
        stats.groups[0].worst.as_ref().unwrap().index,
        first_failed as u64
    );
}

#[test]
fn keep_trajectories_writes_run_directories() {
    let p = plan(&spec(
        "nominal",
        &["duration=0.2"],
        3,
        &["controller.k1=uniform:1:2"],
    ));
    let out = scratch("traj");
    let mut opts = SweepOptions::new(&out);
    opts.trajectories = Some(50);
    run_sweep(&p, &opts, &|_| {}).unwrap();
    for i in 0..3 {
        let d = out.join("runs").join(i.to_string());
        let traj = fs::read_to_string(d.join("trajectory.csv")).unwrap();
        assert_eq!(traj.lines().count(), 1 + 5); // header + t = 0, 0.05, …, 0.2
        assert!(d.join("summary.json").is_file() && d.join("scenario.toml").is_file());
    }
    let toml = sweep::sweep_toml(p.def()).unwrap();
    assert_eq!(fs::read_to_string(out.join("sweep.toml")).unwrap(), toml);
}

/// Issue 16 item 3: the bounded-memory statistics (values not kept, further passes over
/// the file, exact order statistics by radix selection) equal the in-memory ones bit for
/// bit, on a real sweep (two controllers, failed runs, empty cells) and on 30 000
/// synthetic rows with ties, signs, zeros of both signs, subnormals and wide ranges.
#[test]
fn streamed_stats_equal_in_memory_stats_bit_for_bit() {
    use auvpf_campaign::sweep::csv::Layout;
    let compare = |plan: &Plan, path: &Path| {
        let text = fs::read(path).unwrap();
        let in_memory = Stats::from_csv(plan, &text[..]).unwrap();
        let streamed = Stats::from_file_with_limit(plan, path, 0).unwrap();
        assert_eq!(streamed.to_json(), in_memory.to_json());
        assert_eq!(
            Stats::from_file(plan, path).unwrap().to_json(),
            in_memory.to_json()
        );
    };
    let mut s = mixed_spec();
    s.vary.push("vehicle.m11=normal:300:400".into());
    let p = plan(&s);
    let dir = scratch("streamed-stats");
    let stats = run_in_pool(&p, &dir, 2, 7);
    assert!(stats.failed > 0 && stats.ok > 0, "{} failed", stats.failed);
    compare(&p, &dir.join("runs.csv"));

    let p = plan(&spec(
        "nominal",
        &["duration=0.1"],
        30_000,
        &["controller.k1=uniform:1:2"],
    ));
    let layout = Layout::of(&p);
    let mut text = layout.header(&p);
    text.push('\n');
    let mut x = 0x1234_5678_9abc_def1u64;
    let mut next = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    };
    let specials = [0.0, -0.0, 5e-324, -5e-324, 1e300, -1e300, 3.5, 3.5, 3.5];
    for i in 0..30_000u64 {
        let failed = next() % 50 == 0;
        text += &format!(
            "{i},1.5,{},{}",
            if failed { "failed" } else { "ok" },
            if failed { "boom" } else { "" }
        );
        for m in 0..layout.metrics.len() {
            let r = next();
            let cell = if failed || r % 97 == 0 {
                String::new()
            } else {
                let v = match m % 4 {
                    0 => (r % 7) as f64 - 3.0, // few distinct values: ties
                    1 => specials[(r % specials.len() as u64) as usize],
                    2 => ((r >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 1e6,
                    _ => f64::from_bits(r >> 2) * if r & 1 == 0 { 1.0 } else { -1.0 },
                };
                if v.is_finite() {
                    ryu::Buffer::new().format(v).to_string()
                } else {
                    String::new()
                }
            };
            text.push(',');
            text += &cell;
        }
        text.push('\n');
    }
    let path = dir.join("synthetic.csv");
    fs::write(&path, text).unwrap();
    compare(&p, &path);
}
