//! The `uncertain` scenario run N times in one process, either through
//! `run::simulate` (nothing recorded) or as the hand-fused loop of
//! `benches/support/fused.rs` (the same arithmetic as one flat loop, bit-identical:
//! `tests/fused_loop.rs`): the two whole processes that `scripts/perf-vs.sh` times
//! against each other for the ratio to the floor (issue 31).
//!
//!   cargo run --release -p auvpf-sim --example floor -- simulate|fused N [KEY=VALUE ...]
//!
//! Prints the sum of the runs' ∫|z_e| dt (m·s) so that no run can be optimised away and
//! both modes can be seen to agree.

#[path = "../benches/support/fused.rs"]
mod fused;

use auvpf_sim::recorder::NullSink;
use auvpf_sim::{builtin, run, Scenario};
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: floor simulate|fused N [KEY=VALUE ...]";
    let (Some(mode), Some(n)) = (args.first(), args.get(1)) else {
        eprintln!("{usage}");
        return ExitCode::from(2);
    };
    let Ok(n) = n.parse::<u32>() else {
        eprintln!("{usage}: N must be a whole number, not `{n}`");
        return ExitCode::from(2);
    };
    let source = builtin::resolve("uncertain").expect("uncertain is built in");
    let s = match Scenario::load(&source, &args[2..]) {
        Ok((s, _)) => s,
        Err(e) => {
            eprintln!("floor: {e}");
            return ExitCode::from(2);
        }
    };
    let mut iae = 0.0;
    for _ in 0..n {
        iae += match mode.as_str() {
            "simulate" => match run::simulate(&s, u64::MAX, &mut NullSink) {
                Ok(out) => out.metrics.z_e.iae,
                Err(e) => {
                    eprintln!("floor: {e}");
                    return ExitCode::from(1);
                }
            },
            "fused" => fused::run(&s).z_e_iae,
            _ => {
                eprintln!("{usage}: no mode `{mode}`");
                return ExitCode::from(2);
            }
        };
    }
    println!("{iae:e}");
    ExitCode::SUCCESS
}
