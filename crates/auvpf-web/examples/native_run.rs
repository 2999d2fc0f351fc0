//! Runs a scenario natively through the page's own code (`Lane`, portable math): prints
//! the trajectory hash, the rows and the median time of `--repeat N` runs. The native
//! side of `scripts/web-numbers.sh`.
//!
//! `cargo run --release --example native_run -- uncertain [--set K=V]… [--repeat N]`

use auvpf_web::lane::Lane;
use std::time::Instant;

fn main() {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "uncertain".into());
    let (mut sets, mut repeat) = (Vec::new(), 1usize);
    while let Some(a) = args.next() {
        match (a.as_str(), args.next()) {
            ("--set", Some(v)) => sets.push(v),
            ("--repeat", Some(v)) => repeat = v.parse().expect("--repeat N"),
            _ => {
                eprintln!("usage: native_run SCENARIO [--set K=V]… [--repeat N]");
                std::process::exit(2);
            }
        }
    }
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..repeat.max(1) {
        let t0 = Instant::now();
        let mut lane = Lane::load(&name, &sets, 10).unwrap_or_else(|e| {
            eprintln!("error: {e}");
            std::process::exit(2);
        });
        while lane.outcome().is_none() {
            lane.step(u64::MAX);
        }
        times.push(t0.elapsed().as_secs_f64() * 1e3);
        last = Some(lane);
    }
    times.sort_by(f64::total_cmp);
    let lane = last.expect("at least one run");
    println!(
        "{{\"scenario\": \"{name}\", \"hash\": \"{}\", \"rows\": {}, \"median_ms\": {:.2}, \"runs\": {}}}",
        lane.hash().hex(),
        lane.rows_recorded(),
        times[times.len() / 2],
        times.len()
    );
}
