//! Every controller in the registry, including any added later, runs the paper's calm
//! scenario and the REMUS 100's to the end and holds the path: a new law that diverges,
//! refuses its own start or leaves a non-finite value in a column fails here without
//! this file being edited.
//!
//! Bounds: a guided law (one that reads `controller.guidance`) must end within 0.01 m
//! of the paper's path (measured: 0.80–0.92 mm for the four guided laws) and 0.5 m of
//! remus-tanh's (5.8e-7 m for Controller 1, 0.40 m for the reconstructed
//! back-stepping); `pid-depth` tracks a reference-filtered depth and lags it by a
//! constant 1.9–2.2 m on both (SPEC §13), so an unguided law gets 2.5 m.

use auvpf_sim::controllers::ControllerKind;
use auvpf_sim::recorder::MemorySink;
use auvpf_sim::{builtin, run, Scenario};

fn run_kind(scenario: &str, kind: ControllerKind) -> (run::RunOutcome, MemorySink) {
    let sets = vec![format!("controller.kind={}", kind.name())];
    let (s, _) = Scenario::load(&builtin::resolve(scenario).unwrap(), &sets).unwrap();
    let mut sink = MemorySink::default();
    let outcome = run::simulate(&s, 100, &mut sink).unwrap();
    (outcome, sink)
}

/// Whether `kind` follows the LOS guidance (and so gets the tight bound).
fn guided(kind: ControllerKind) -> bool {
    kind.reads().contains("guidance.kappa")
}

fn holds(scenario: &str, guided_bound: f64) {
    assert!(guided(ControllerKind::EsoNtdBackstepping) && !guided(ControllerKind::PidDepth));
    for kind in ControllerKind::all_closed_loop() {
        let (outcome, sink) = run_kind(scenario, kind);
        let who = format!("{} on {scenario}", kind.name());
        assert!(outcome.failure.is_none(), "{who}: {:?}", outcome.failure);
        for &name in &sink.columns {
            let column = sink.column(name).unwrap();
            // q_d is NaN by contract for a law without one (pid-depth).
            let allowed_nan = name == "q_d" && column.iter().all(|v| v.is_nan());
            assert!(
                allowed_nan || column.iter().all(|v| v.is_finite()),
                "{who}: column {name} has a non-finite value"
            );
        }
        let bound = if guided(kind) { guided_bound } else { 2.5 };
        let steady = outcome.metrics.z_e.steady_max_abs.unwrap();
        assert!(
            steady < bound,
            "{who}: steady max |z_e| {steady} m ≥ {bound} m"
        );
    }
}

#[test]
fn every_registered_controller_holds_the_paper_path() {
    holds("nominal", 0.01);
}

#[test]
fn every_registered_controller_holds_the_remus_path() {
    holds("remus-tanh", 0.5);
}
