//! The hand-fused loop of `benches/closed_loop.rs` does the same arithmetic as
//! `run::simulate` for the `uncertain` scenario: same final state and metrics (to 1e-9
//! relative here; with auvpf-core's default `libm` math they are in fact bit-identical).

#[path = "../benches/support/fused.rs"]
mod fused;

use auvpf_sim::recorder::MemorySink;
use auvpf_sim::{builtin, run, Scenario};

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1e-12)
}

#[test]
fn fused_loop_matches_simulate() {
    let (s, _) = Scenario::load(&builtin::resolve("uncertain").unwrap(), &[]).unwrap();
    let n = s.steps();
    let mut sink = MemorySink::default();
    let out = run::simulate(&s, n, &mut sink).unwrap();
    let f = fused::run(&s);
    assert_eq!(out.samples, f.samples);
    assert_eq!(sink.len(), 2, "rows at t = 0 and t = duration");
    let last: Vec<f64> = ["x", "z", "theta", "u", "w", "q"]
        .iter()
        .map(|c| sink.column(c).unwrap()[1])
        .collect();
    for (a, b) in last.iter().zip(f.state) {
        assert!(close(*a, b), "final state {a} vs {b}");
    }
    let m = &out.metrics;
    let eso = m.eso_rms.unwrap();
    let pairs = [
        (m.z_e.iae, f.z_e_iae),
        (m.z_e.rms, f.z_e_rms),
        (m.z_e.max_abs, f.z_e_max_abs),
        (eso.d_u, f.eso_rms[0]),
        (eso.d_w, f.eso_rms[1]),
        (eso.d_q, f.eso_rms[2]),
        (eso.d_v, f.eso_rms[3]),
    ];
    for (a, b) in pairs {
        assert!(close(a, b), "metric {a} vs {b}");
    }
}

#[path = "../benches/support/fused_remus.rs"]
mod fused_remus;

/// The REMUS 100's floor (`remus-tanh`) against `simulate`: the same bits, not only
/// close (its controller lines are the paper floor's, its physics the core's functions).
#[test]
fn fused_remus_loop_is_simulate_bit_for_bit() {
    let (s, _) = Scenario::load(&builtin::resolve("remus-tanh").unwrap(), &[]).unwrap();
    let n = s.steps();
    let mut sink = MemorySink::default();
    let out = run::simulate(&s, n, &mut sink).unwrap();
    let f = fused_remus::run(&s);
    assert_eq!(out.samples, f.samples);
    assert_eq!(sink.len(), 2, "rows at t = 0 and t = duration");
    for (c, b) in ["x", "z", "theta", "u", "w", "q"].iter().zip(f.state) {
        let a = sink.column(c).unwrap()[1];
        assert_eq!(a.to_bits(), b.to_bits(), "final {c}: {a} vs {b}");
    }
    let m = &out.metrics;
    let eso = m.eso_rms.unwrap();
    let pairs = [
        ("z_e.iae", m.z_e.iae, f.z_e_iae),
        ("z_e.rms", m.z_e.rms, f.z_e_rms),
        ("z_e.max_abs", m.z_e.max_abs, f.z_e_max_abs),
        ("eso d_u", eso.d_u, f.eso_rms[0]),
        ("eso d_w", eso.d_w, f.eso_rms[1]),
        ("eso d_q", eso.d_q, f.eso_rms[2]),
        ("eso d_v", eso.d_v, f.eso_rms[3]),
    ];
    for (name, a, b) in pairs {
        assert_eq!(a.to_bits(), b.to_bits(), "{name}: {a} vs {b}");
    }
}
