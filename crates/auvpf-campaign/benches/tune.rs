//! A tune of N evaluations against a sweep of the same N runs (issue 17: the tune must cost
//! at most 1.1× the sweep). Both on `uncertain` shortened to 20 s (20 001 samples a run),
//! the same four gains (the tune's bounds are the sweep's uniform ranges), files written as
//! `auvpf tune` and `auvpf sweep` write them, on 1 and 2 threads. The tune's extra cost is
//! CMA-ES itself (replayed per generation) and the wait at the end of each generation of 8
//! candidates, which a sweep's batches of 256 runs do not have.
//!
//! On a shared machine the two absolute times drift apart between benchmarks, so the group
//! `tune_over_sweep` measures the ratio itself: each iteration runs the sweep and the tune
//! back to back (alternating which goes first) and adds tune time / sweep time; criterion's
//! "time" is then that ratio in seconds (1.04 s = the tune costs 1.04 × the sweep).
//!
//! `cargo bench -p auvpf-campaign --bench tune`

use auvpf_campaign::sweep::{run_sweep, SweepOptions, SweepSpec};
use auvpf_campaign::tune::{run_tune, TuneSpec};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;
use std::path::PathBuf;
use std::time::{Duration, Instant};

const N: u64 = 64;
const SET: [&str; 1] = ["duration=20"];
const RANGES: [(&str, &str); 4] = [
    ("controller.delta", "5:30"),
    ("controller.k1", "1:10"),
    ("controller.k4", "0.6:3"),
    ("controller.eso.omega4", "0.2:5"),
];

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("tune-bench")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn tune_vs_sweep(c: &mut Criterion) {
    let sweep = SweepSpec {
        scenario: "uncertain".into(),
        set: SET.iter().map(|s| s.to_string()).collect(),
        runs: N,
        seed: 1,
        vary: RANGES
            .iter()
            .map(|(k, r)| format!("{k}=uniform:{r}"))
            .collect(),
        controllers: vec![],
        shard: None,
    };
    let (sweep_plan, _) = sweep.resolve().expect("valid sweep");
    let tune = TuneSpec {
        scenario: "uncertain".into(),
        set: SET.iter().map(|s| s.to_string()).collect(),
        params: RANGES.iter().map(|(k, r)| format!("{k}={r}")).collect(),
        objective: None,
        budget: N,
        seed: 1,
        ..TuneSpec::default()
    };
    let (tune_plan, _) = tune.resolve().expect("valid tune");
    let mut group = c.benchmark_group("tune_vs_sweep_64_runs");
    group.throughput(Throughput::Elements(N));
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(8));
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let sweep_dir = scratch(&format!("sweep-{threads}"));
        group.bench_function(format!("sweep_{threads}_thread"), |b| {
            b.iter(|| {
                pool.install(|| {
                    let r = run_sweep(&sweep_plan, &SweepOptions::new(&sweep_dir), &|_| {})
                        .expect("sweep");
                    black_box(r.stats.ok)
                })
            })
        });
        let tune_dir = scratch(&format!("tune-{threads}"));
        group.bench_function(format!("tune_{threads}_thread"), |b| {
            b.iter(|| {
                pool.install(|| {
                    let r = run_tune(&tune_plan, &tune_dir, &|_| {}).expect("tune");
                    black_box(r.best.objective)
                })
            })
        });
    }
    group.finish();

    let mut ratio = c.benchmark_group("tune_over_sweep");
    ratio.sample_size(10);
    ratio.measurement_time(Duration::from_secs(20));
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let (sweep_dir, tune_dir) = (scratch("ratio-sweep"), scratch("ratio-tune"));
        ratio.bench_function(format!("{threads}_thread"), |b| {
            b.iter_custom(|iters| {
                let mut total = 0.0;
                for i in 0..iters {
                    let sweep = || {
                        let t = Instant::now();
                        pool.install(|| {
                            run_sweep(&sweep_plan, &SweepOptions::new(&sweep_dir), &|_| {})
                        })
                        .expect("sweep");
                        t.elapsed().as_secs_f64()
                    };
                    let tune = || {
                        let t = Instant::now();
                        pool.install(|| run_tune(&tune_plan, &tune_dir, &|_| {}))
                            .expect("tune");
                        t.elapsed().as_secs_f64()
                    };
                    let (ts, tt) = if i % 2 == 0 {
                        let ts = sweep();
                        (ts, tune())
                    } else {
                        let tt = tune();
                        (sweep(), tt)
                    };
                    total += tt / ts;
                }
                Duration::from_secs_f64(total)
            })
        });
    }
    ratio.finish();
}

criterion_group!(benches, tune_vs_sweep);
criterion_main!(benches);
