//! SPEC §16 in closed loop: every mode transition of the supervisor forced by a built-in
//! fault scenario, the abort command within the limits, fault-free runs that never leave
//! nominal, and a scenario without `[supervisor]`/`[[faults]]` that runs as before.

use auvpf_core::supervisor::Reason;
use auvpf_sim::builtin;
use auvpf_sim::recorder::MemorySink;
use auvpf_sim::run::{simulate, RunOutcome, SupervisorOutcome};
use auvpf_sim::scenario::Scenario;

fn run(name: &str, sets: &[&str]) -> (Scenario, RunOutcome, MemorySink) {
    let source = builtin::resolve(name).unwrap();
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let (s, _) = Scenario::load(&source, &sets).unwrap();
    let mut sink = MemorySink::default();
    let o = simulate(&s, 100, &mut sink).unwrap();
    (s, o, sink)
}

fn sup(o: &RunOutcome) -> &SupervisorOutcome {
    o.supervisor.as_ref().expect("a supervised scenario")
}

/// The recorded (t, mode, reason) rows.
fn modes(sink: &MemorySink) -> Vec<(f64, f64, f64)> {
    let t = sink.column("t").unwrap();
    let m = sink.column("mode").unwrap();
    let r = sink.column("mode_reason").unwrap();
    t.into_iter()
        .zip(m)
        .zip(r)
        .map(|((t, m), r)| (t, m, r))
        .collect()
}

#[test]
fn a_short_dvl_outage_degrades_and_recovers() {
    let (_, o, sink) = run("fault-remus-dvl-bottom-lock-lost", &[]);
    let s = sup(&o);
    // Outage 30–33 s; stale once the newest DVL sample is stale_timeout = 1 s old: that
    // sample is up to 1/7 s (7 Hz) plus its 0.1 s latency old at 30 s, so in
    // (30 + 1 − 0.1 − 1/7, 30 + 1 − 0.1]; fresh again at the first DVL update after 33 s.
    let degraded = s.degraded_t.unwrap();
    assert!((30.75..=30.9).contains(&degraded), "{degraded}");
    assert_eq!((s.mode.as_str(), s.abort_t), ("nominal", None));
    let rows = modes(&sink);
    let at = |t0: f64| rows.iter().find(|r| r.0 >= t0).unwrap();
    assert_eq!(at(32.0).1, 1.0);
    assert_eq!(at(32.0).2, Reason::Stale(3).code() as f64);
    assert_eq!(at(34.0).1, 0.0);
    assert_eq!(
        sink.column("fault_sensors").unwrap()[(32.0 / 0.1) as usize],
        24.0,
        "bits 3 and 4: u, w"
    );
}

#[test]
fn a_silent_depth_cell_degrades_then_aborts_into_an_emergency_ascent() {
    let (s, o, sink) = run("fault-remus-sensor-dropout", &[]);
    let out = sup(&o);
    let (degraded, abort) = (out.degraded_t.unwrap(), out.abort_t.unwrap());
    // Stale after 1 s, abort after 5 s (stale_abort): 4 s apart, in samples of 1 ms.
    assert!((30.8..31.2).contains(&degraded), "{degraded}");
    assert!((abort - degraded - 4.0).abs() < 2e-3, "{degraded} {abort}");
    assert_eq!(out.abort_reason.as_deref(), Some("stale_z"));
    // The abort command: propeller off, planes at -0.5 δ_max (nose up), within limits.
    let delta_max = s.vehicle.actuators().unwrap().delta_max;
    let t = sink.column("t").unwrap();
    let n_cmd = sink.column("n_cmd").unwrap();
    let d_cmd = sink.column("delta_cmd").unwrap();
    for i in (0..t.len()).filter(|&i| t[i] > abort + 0.05) {
        assert_eq!(n_cmd[i], 0.0);
        assert_eq!(d_cmd[i], -0.5 * delta_max);
    }
    // Positively buoyant, the vehicle comes up and breaks the surface.
    assert_eq!(o.status(), "surfaced");
}

#[test]
fn an_envelope_limit_aborts_with_its_reason() {
    let (_, o, _) = run("fault-remus-fin-loss", &[]);
    let out = sup(&o);
    assert_eq!(out.abort_reason.as_deref(), Some("depth_max"));
    // It aborted as the true depth reached 25 m (10 Hz depth cell, 0.02 m noise).
    assert!((out.max_depth - 25.0).abs() < 0.1, "{}", out.max_depth);
    let (_, o, _) = run("fault-paper-fin-jam", &[]);
    assert_eq!(sup(&o).abort_reason.as_deref(), Some("pitch_max"));
}

#[test]
fn a_stuck_pitch_reading_aborts_on_its_disagreement_with_the_pitch_rate() {
    for name in ["fault-remus-sensor-freeze", "fault-paper-sensor-freeze"] {
        let (s, o, _) = run(name, &[]);
        let out = sup(&o);
        assert_eq!(out.abort_reason.as_deref(), Some("frozen_theta"), "{name}");
        // Its timestamps stay fresh: no degraded spell, an abort within seconds, before
        // the true pitch left the envelope.
        let abort = out.abort_t.unwrap();
        assert!(
            out.degraded_t.is_none() && (30.0..40.0).contains(&abort),
            "{abort}"
        );
        assert!(out.max_abs_pitch < s.supervisor.unwrap().pitch_max);
    }
}

#[test]
fn a_current_step_adds_to_the_current_from_its_onset() {
    let (_, o, sink) = run("fault-remus-current-step", &[]);
    let t = sink.column("t").unwrap();
    let vx = sink.column("V_cx").unwrap();
    let bit = sink.column("fault_actuators").unwrap();
    for i in 0..t.len() {
        // The 0.1 m/s head current (V_x = -0.1), stepped by -0.5 m/s from 30 s.
        let expect = if t[i] >= 30.0 { -0.6 } else { -0.1 };
        assert!((vx[i] - expect).abs() < 1e-12, "t = {}: {}", t[i], vx[i]);
        assert_eq!(bit[i], if t[i] >= 30.0 { 8.0 } else { 0.0 });
    }
    assert_eq!(sup(&o).abort_t, None, "REMUS rides it out");
    // Without a current there is nothing to step.
    let source = builtin::resolve("fault-remus-current-step").unwrap();
    let e = Scenario::load(&source, &["ocean.current.speed=0".into()]).unwrap_err();
    assert!(e.to_string().contains("faults[0].kind"), "{e}");
}

#[test]
fn sustained_saturation_degrades_then_aborts_after_degraded_timeout() {
    let (_, o, _) = run("fault-remus-thrust-loss", &[]);
    let out = sup(&o);
    let (degraded, abort) = (out.degraded_t.unwrap(), out.abort_t.unwrap());
    assert!(
        degraded >= 30.0 + 20.0,
        "not before 20 s at the limit: {degraded}"
    );
    assert!((abort - degraded - 30.0).abs() < 2e-3, "{degraded} {abort}");
    assert_eq!(out.abort_reason.as_deref(), Some("saturation"));
}

#[test]
fn fault_free_supervised_runs_stay_nominal() {
    for name in ["fault-remus-fin-jam", "fault-paper-sensor-dropout"] {
        for c in ["eso-ntd-backstepping", "pid-depth"] {
            let kind = format!("controller.kind={c}");
            let (_, o, sink) = run(name, &["faults.0.at=1000", &kind]);
            let out = sup(&o);
            assert_eq!(
                (out.mode.as_str(), out.degraded_t, out.abort_t),
                ("nominal", None, None),
                "{name} {c}"
            );
            assert!(sink.column("mode").unwrap().iter().all(|&m| m == 0.0));
            assert!(sink
                .column("fault_actuators")
                .unwrap()
                .iter()
                .all(|&m| m == 0.0));
        }
    }
}

#[test]
fn without_the_tables_there_are_no_columns_and_no_sections() {
    let (s, o, sink) = run("remus-tanh", &[]);
    assert!(s.supervisor.is_none() && s.faults.is_empty());
    assert!(o.supervisor.is_none() && o.faults.is_empty());
    for c in ["mode", "mode_reason", "fault_sensors", "fault_actuators"] {
        assert!(!sink.columns.contains(&c), "{c}");
    }
    assert!(!s.to_toml().contains("supervisor") && !s.to_toml().contains("faults"));
}

#[test]
fn bad_fault_and_supervisor_keys_are_named() {
    let source = builtin::resolve("fault-remus-fin-loss").unwrap();
    let err = |set: &str| {
        Scenario::load(&source, &[set.to_string()])
            .unwrap_err()
            .to_string()
    };
    assert!(err("faults.0.magnitude=2").contains("faults[0].magnitude"));
    assert!(err("faults.0.kind=fin_jamm").contains("fin_jam"));
    assert!(err("faults.0.at=-1").contains("faults[0].at"));
    assert!(err("faults.1.at=3").contains("faults.1"));
    assert!(err("supervisor.depth_max=1").contains("supervisor.depth_max"));
    assert!(err("supervisor.typo=1").contains("supervisor.typo"));
}

#[test]
fn degraded_holds_the_depth_it_began_at_then_returns_to_the_path() {
    // SPEC §16: degraded holds the last safe depth. The DVL outage of 30–33 s degrades
    // the paper vehicle on its sine path; every sample is recorded.
    let source = builtin::resolve("fault-paper-dvl-bottom-lock-lost").unwrap();
    let (s, _) = Scenario::load(&source, &[]).unwrap();
    let mut sink = MemorySink::default();
    simulate(&s, 1, &mut sink).unwrap();
    let col = |c: &str| sink.column(c).unwrap();
    let (mode, z_f, z, z_meas, omega) = (
        col("mode"),
        col("z_F"),
        col("z"),
        col("z_meas"),
        col("omega"),
    );
    let first = mode.iter().position(|&m| m == 1.0).expect("degraded");
    let back = first
        + mode[first..]
            .iter()
            .position(|&m| m == 0.0)
            .expect("recovers");
    // The decision of sample k acts from sample k + 1: the line is the depth the
    // supervisor saw when it degraded.
    let held = z_meas[first];
    for k in first + 1..=back {
        assert_eq!(
            z_f[k], held,
            "sample {k}: the virtual target's depth is the hold"
        );
        assert!((z[k] - held).abs() < 0.15, "sample {k}: z = {} m", z[k]);
    }
    let path = auvpf_sim::build::path(&s).unwrap();
    use auvpf_core::path::Path;
    let mission = path.point(omega[back]).z;
    assert!(
        (mission - held).abs() > 0.1,
        "the path moved away from the held depth ({mission} m against {held} m)"
    );
    // Nominal again: the path, at the virtual target's ω, from the next sample on.
    for k in back + 1..back + 100 {
        assert_eq!(z_f[k], path.point(omega[k]).z, "sample {k}");
    }
}
