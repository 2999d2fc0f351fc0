//! A running controller given new parameters (issue 26: an FMU's tunable parameters),
//! for every closed-loop kind on both vehicles: retuning to the same parameters changes
//! nothing, bit for bit, so no state is reset or re-initialised (the baselines, whose
//! whole law is their state, included); a changed tunable key changes the next command;
//! a refused value changes nothing; and `AnyController::retune` allocates nothing.

use auvpf_core::controller::{Controller, Measurement};
use auvpf_core::signal::Signals;
use auvpf_sim::build::{self, AnyController};
use auvpf_sim::controllers::{ControllerConfig, ControllerKind};
use auvpf_sim::load::Source;
use auvpf_sim::Scenario;
use auvpf_testkit::alloc::thread_allocations;

#[global_allocator]
static GLOBAL: auvpf_testkit::alloc::Counting = auvpf_testkit::alloc::Counting;

fn scenario(preset: &str, kind: ControllerKind, sets: &[String]) -> Scenario {
    let source = Source {
        origin: "test".into(),
        text: format!(
            "[vehicle]\npreset = \"{preset}\"\n[controller]\nkind = \"{}\"\n",
            kind.name()
        ),
    };
    Scenario::load(&source, sets).unwrap().0
}

fn measurement(k: usize) -> Measurement {
    let t = k as f64 * 0.001;
    Measurement {
        x: 2.0 + 1.5 * t,
        z: 11.0 + 0.5 * libm::sin(2.0 * t),
        theta: 0.03 * libm::cos(5.0 * t),
        u: 1.5 + 0.2 * t,
        w: 0.02,
        q: -0.01,
    }
}

/// Commands and every signal of samples `from..to`, as bits.
fn run(c: &mut AnyController, from: usize, to: usize) -> Vec<Vec<u64>> {
    (from..to)
        .map(|k| {
            let cmd = c.step(&measurement(k)).unwrap();
            let mut v = vec![cmd.f_u, cmd.f_q];
            let mut s = [0.0; 32];
            let n = c.write_signals(&mut s);
            v.extend_from_slice(&s[..n]);
            let mut tel = [0.0; 16];
            let n = c.telemetry().write(&mut tel);
            v.extend_from_slice(&tel[..n]);
            v.into_iter().map(f64::to_bits).collect()
        })
        .collect()
}

/// A tunable key the kind reads, and a new legal value for it.
fn a_tunable_key(kind: ControllerKind) -> (&'static str, f64) {
    match kind {
        ControllerKind::PidDepth => ("controller.pid.k_pz", 0.3),
        ControllerKind::FuzzySmc => ("controller.smc.eta_q", 1.5),
        _ => ("controller.k4", 3.0),
    }
}

#[test]
fn every_kind_keeps_its_state_and_takes_the_new_gain_from_the_next_sample() {
    for preset in ["paper", "remus100"] {
        for kind in ControllerKind::all_closed_loop() {
            let what = format!("{preset} {}", kind.name());
            let s = scenario(preset, kind, &[]);
            let mut a = build::controller(&s).unwrap();
            run(&mut a, 0, 300);
            let mut same = a.clone();
            let mut tuned = a.clone();
            // The same parameters: nothing changes, not even a bit, and nothing allocates.
            let common = build::common_params(&s).unwrap();
            let before = thread_allocations();
            same.retune(common, &s.controller).unwrap();
            assert_eq!(thread_allocations(), before, "{what}: retune allocated");
            let (key, value) = a_tunable_key(kind);
            let relative = key.strip_prefix("controller.").unwrap();
            assert!(kind.reads().contains(relative), "{what} reads {key}");
            assert!(ControllerConfig::key(relative).unwrap().tunable, "{key}");
            let t = scenario(preset, kind, &[format!("{key}={value:?}")]);
            build::retune(&mut tuned, &t).unwrap();
            let (ra, rs, rt) = (
                run(&mut a, 300, 600),
                run(&mut same, 300, 600),
                run(&mut tuned, 300, 600),
            );
            assert_eq!(ra, rs, "{what}: retuned to the same parameters");
            // The next sample already differs (saturated commands may not: F_u_cmd, F_q_cmd).
            assert_eq!(ra[0].len(), rt[0].len());
            assert_ne!(ra[0], rt[0], "{what}: {key} acts on the next sample");
        }
    }
}

#[test]
fn a_refused_value_changes_nothing() {
    let s = scenario("paper", ControllerKind::EsoNtdBackstepping, &[]);
    let mut a = build::controller(&s).unwrap();
    run(&mut a, 0, 100);
    let mut b = a.clone();
    let mut common = build::common_params(&s).unwrap();
    common.gains.k1 = 5000.0; // |k1|·T = 5 >= 2
    let e = b.retune(common, &s.controller).unwrap_err();
    assert_eq!(e.key, "controller.k1");
    let mut config = s.controller.clone();
    config.eso.omega3 = -1.0;
    let e = b
        .retune(build::common_params(&s).unwrap(), &config)
        .unwrap_err();
    assert_eq!(e.key, "controller.eso.omega3");
    // A scenario with another sample time is refused by the core.
    let other = scenario(
        "paper",
        ControllerKind::EsoNtdBackstepping,
        &["sample_time=0.002".into()],
    );
    let e = build::retune(&mut b, &other).unwrap_err();
    assert!(e.to_string().contains("sample_time"), "{e}");
    assert_eq!(run(&mut a, 100, 200), run(&mut b, 100, 200));
}
