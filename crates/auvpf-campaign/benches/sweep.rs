//! Sweep throughput on 1 and 2 threads: 8 full `uncertain` runs (150 001 samples each)
//! with `plant.scale.m33` drawn uniformly in [0.7, 1.3], metrics only, as `auvpf sweep`
//! runs them (`Plan::run` on a rayon pool). Criterion reports runs/s; multiply by 150 001
//! for closed-loop steps/s.
//!
//! `cargo bench -p auvpf-campaign --bench sweep`

use auvpf_campaign::sweep::SweepSpec;
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rayon::prelude::*;
use std::hint::black_box;
use std::time::Duration;

const RUNS: u64 = 8;

fn sweep_throughput(c: &mut Criterion) {
    let spec = SweepSpec {
        scenario: "uncertain".into(),
        set: vec![],
        runs: RUNS,
        seed: 1,
        vary: vec!["plant.scale.m33=uniform:0.7:1.3".into()],
        controllers: vec![],
        shard: None,
    };
    let (plan, _) = spec.resolve().expect("valid sweep");
    let mut group = c.benchmark_group("sweep_uncertain_8_runs");
    group.throughput(Throughput::Elements(RUNS));
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(8));
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        group.bench_function(format!("{threads}_thread"), |b| {
            b.iter(|| {
                pool.install(|| {
                    let ok = (0..RUNS)
                        .into_par_iter()
                        .map(|i| plan.run(i, None).expect("no I/O").ok())
                        .filter(|ok| *ok)
                        .count();
                    assert_eq!(ok as u64, RUNS);
                    black_box(ok)
                })
            })
        });
    }
    group.finish();
}

criterion_group!(benches, sweep_throughput);
criterion_main!(benches);
