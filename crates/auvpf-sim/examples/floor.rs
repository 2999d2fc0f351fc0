//! A scenario run N times in one process, either through `run::simulate` (nothing
//! recorded) or as its hand-fused loop (the same arithmetic as one flat loop,
//! bit-identical: `tests/fused_loop.rs`): the two whole processes that
//! `scripts/perf-vs.sh` times against each other for the ratio to the floor (issue 31).
//!
//!   cargo run --release -p auvpf-sim --example floor -- MODE N [KEY=VALUE ...]
//!
//! MODE `simulate` or `fused` runs `uncertain` (the paper vehicle,
//! `benches/support/fused.rs`); `simulate-remus` or `fused-remus` runs `remus-tanh` (the
//! REMUS 100, `benches/support/fused_remus.rs`); `simulate-helix` or `fused-helix` runs
//! `remus-helix` (the 6-DOF REMUS 100 in 3-D through `three_d::simulate`,
//! `benches/support/fused_3d.rs`: a flat loop around the core's controller step, so its
//! ratio is the simulator's frame only); `simulate-ocean` or `fused-ocean` runs `ocean`
//! (the paper vehicle at sea: current, waves, typical sensors, force lags,
//! `benches/support/fused_ocean.rs`). Prints the sum of the runs' ∫|z_e| dt
//! (m·s) so that no run can be optimised away and both modes can be seen to agree.

#[path = "../benches/support/fused.rs"]
mod fused;
#[path = "../benches/support/fused_3d.rs"]
mod fused_3d;
#[path = "../benches/support/fused_ocean.rs"]
mod fused_ocean;
#[path = "../benches/support/fused_remus.rs"]
mod fused_remus;

use auvpf_sim::recorder::NullSink;
use auvpf_sim::{builtin, run, three_d, Scenario};
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: floor simulate|fused|simulate-remus|fused-remus|simulate-helix|fused-helix|simulate-ocean|fused-ocean N [KEY=VALUE ...]";
    let (Some(mode), Some(n)) = (args.first(), args.get(1)) else {
        eprintln!("{usage}");
        return ExitCode::from(2);
    };
    let Ok(n) = n.parse::<u32>() else {
        eprintln!("{usage}: N must be a whole number, not `{n}`");
        return ExitCode::from(2);
    };
    let (scenario, fused_run): (&str, fn(&Scenario) -> fused::FusedOutcome) = match mode.as_str() {
        "simulate" | "fused" => ("uncertain", fused::run),
        "simulate-remus" | "fused-remus" => ("remus-tanh", fused_remus::run),
        "simulate-helix" | "fused-helix" => ("remus-helix", |s| fused_3d::run(s).0),
        "simulate-ocean" | "fused-ocean" => ("ocean", fused_ocean::run),
        _ => {
            eprintln!("{usage}: no mode `{mode}`");
            return ExitCode::from(2);
        }
    };
    let source = builtin::resolve(scenario).expect("built in");
    let s = match Scenario::load(&source, &args[2..]) {
        Ok((s, _)) => s,
        Err(e) => {
            eprintln!("floor: {e}");
            return ExitCode::from(2);
        }
    };
    let simulate = mode.starts_with("simulate");
    let mut iae = 0.0;
    for _ in 0..n {
        iae += if simulate {
            let through = if mode == "simulate-helix" {
                three_d::simulate
            } else {
                run::simulate
            };
            match through(&s, u64::MAX, &mut NullSink) {
                Ok(out) => out.metrics.z_e.iae,
                Err(e) => {
                    eprintln!("floor: {e}");
                    return ExitCode::from(1);
                }
            }
        } else {
            fused_run(&s).metrics.z_e.iae
        };
    }
    println!("{iae:e}");
    ExitCode::SUCCESS
}
