//! The external run (`auvpf_sim::external`) against the simulator's own run loop: with a
//! zero offset the residual mode is `run::simulate` with Controller 1 bit for bit; the
//! direct mode fed a reference run's demands reproduces its plant trajectory bit for bit;
//! what `observe` shows before a step is what the controller then reads and computes;
//! failures end the run with the run's status.

use auvpf_core::controller::Controller;
use auvpf_sim::external::{ExternalRun, Mode, Status};
use auvpf_sim::recorder::MemorySink;
use auvpf_sim::{builtin, run, Scenario};

fn scenario(name: &str, set: &[&str]) -> Scenario {
    let source = builtin::resolve(name).unwrap();
    let mut overrides: Vec<String> = vec!["controller.kind=eso-ntd-backstepping".into()];
    overrides.extend(set.iter().map(|s| s.to_string()));
    Scenario::load(&source, &overrides).unwrap().0
}

/// Every sample of the reference run (`every` = 1).
fn reference(s: &Scenario) -> (MemorySink, run::RunOutcome) {
    let mut sink = MemorySink::default();
    let out = run::simulate(s, 1, &mut sink).unwrap();
    (sink, out)
}

fn col(sink: &MemorySink, name: &str) -> Vec<f64> {
    sink.column(name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits()
}

/// The scenarios: ideal sensors; Case 2's seeded noise; the whole sea (noisy sensors with
/// a pressure cell, current, waves with orbital motion, actuator lags); the REMUS 100's
/// allocation to propeller and stern planes.
const SCENARIOS: [&str; 5] = ["uncertain", "case2", "ocean", "remus-tanh", "ocean-nav"];

#[test]
fn a_zero_residual_is_controller_1s_run_bit_for_bit() {
    for name in SCENARIOS {
        let s = scenario(name, &["duration=2"]);
        let (sink, out) = reference(&s);
        let mut ext = ExternalRun::new(&s, Mode::Residual).unwrap();
        let names = ["x", "z", "theta", "u", "w", "q"];
        let truth: Vec<Vec<f64>> = names.iter().map(|n| col(&sink, n)).collect();
        let (f_u, f_q, z_e) = (col(&sink, "F_u"), col(&sink, "F_q"), col(&sink, "z_e"));
        // With a navigation filter the controller reads its estimate, not the readings
        // (checked against the controller's own errors below and in the next test).
        let navigated = sink.column("x_nav").is_some();
        let measured: Option<Vec<Vec<f64>>> =
            sink.column("x_meas").filter(|_| !navigated).map(|_| {
                run::MEASURED_COLUMNS
                    .iter()
                    .map(|n| col(&sink, n))
                    .collect()
            });
        assert_eq!(ext.transitions() + 1, out.samples, "{name}");
        let mut k = 0;
        loop {
            let obs = ext.observe().unwrap();
            let v = ext.state().vehicle.values();
            for (i, n) in names.iter().enumerate() {
                assert!(same(v[i], truth[i][k]), "{name}: {n} at sample {k}");
            }
            if let Some(m) = &measured {
                let mv = obs.measured.values();
                for i in 0..6 {
                    assert!(same(mv[i], m[i][k]), "{name}: measured {i} at {k}");
                }
            }
            assert!(same(ext.true_errors().z_e, z_e[k]), "{name}: z_e at {k}");
            let status = ext.step((0.0, 0.0));
            let t = ext.telemetry();
            assert!(
                same(t.f_u, f_u[k]) && same(t.f_q, f_q[k]),
                "{name}: F at {k}"
            );
            // What observe showed is what the controller computed from its measurement.
            let e = obs.guidance.errors;
            assert!(same(e.x_e, t.x_e) && same(e.z_e, t.z_e) && same(e.v_e, t.v_e));
            assert!(same(obs.guidance.v_los, t.v_los), "{name}: v_LOS at {k}");
            k += 1;
            if status != Status::Running {
                assert_eq!(status, Status::Truncated, "{name}");
                break;
            }
        }
        assert_eq!(k as u64, out.samples - 1, "{name}: one step per transition");
        assert_eq!(ext.step((0.0, 0.0)), Status::Truncated, "ended stays ended");
        // The last sample is observed (its state is the run's last row), never stepped.
        ext.observe().unwrap();
        let v = ext.state().vehicle.values();
        for (i, n) in names.iter().enumerate() {
            assert!(same(v[i], truth[i][k]), "{name}: last {n}");
        }
        assert_eq!(ext.sample() as usize, k);
    }
}

#[test]
fn direct_commands_reproduce_the_plant_trajectory_of_their_run() {
    for name in SCENARIOS {
        let s = scenario(name, &["duration=2"]);
        let (sink, _) = reference(&s);
        let (f_u_cmd, f_q_cmd) = (col(&sink, "F_u_cmd"), col(&sink, "F_q_cmd"));
        let (x, q) = (col(&sink, "x"), col(&sink, "q"));
        let mut ext = ExternalRun::new(&s, Mode::Direct).unwrap();
        for k in 0..ext.transitions() as usize {
            assert!(same(ext.state().vehicle.x, x[k]) && same(ext.state().vehicle.q, q[k]));
            ext.observe().unwrap();
            let status = ext.step((f_u_cmd[k], f_q_cmd[k]));
            assert_eq!(ext.telemetry().f_u_cmd, f_u_cmd[k]);
            assert!(status == Status::Running || k + 1 == ext.transitions() as usize);
        }
        let last = x.len() - 1;
        assert!(same(ext.state().vehicle.x, x[last]), "{name}");
        assert_eq!(ext.status(), Status::Truncated);
        assert!(ext.telemetry().f_u.abs() <= ext.limits().f_u);
    }
}

#[test]
fn the_direct_command_is_saturated_by_the_frame() {
    let s = scenario("uncertain", &["duration=0.01"]);
    let mut ext = ExternalRun::new(&s, Mode::Direct).unwrap();
    let l = ext.limits();
    ext.step((1e9, -1e9));
    let t = *ext.telemetry();
    assert_eq!((t.f_u, t.f_q), (l.f_u, -l.f_q));
    assert_eq!((t.f_u_cmd, t.f_q_cmd), (1e9, -1e9));
    // The residual adds before the saturation: Controller 1's demand plus 10 N is applied
    // as is when it stays inside the limits.
    let s = scenario("uncertain", &["duration=0.01"]);
    let mut a = ExternalRun::new(&s, Mode::Residual).unwrap();
    let mut b = ExternalRun::new(&s, Mode::Residual).unwrap();
    a.step((0.0, 0.0));
    b.step((10.0, 0.0));
    let (ta, tb) = (a.telemetry(), b.telemetry());
    assert_eq!(tb.f_u_cmd, ta.f_u_cmd + 10.0);
    assert!(ta.f_u_cmd.abs() + 10.0 < l.f_u);
    assert_eq!(tb.f_u, tb.f_u_cmd);
}

#[test]
fn divergence_and_surfacing_end_the_run_with_their_status() {
    // The paper's tiny-mass plant blows up at t = 0.002 s (as the CLI's divergence test).
    let s = scenario("uncertain", &["plant.scale.m11=1e-12", "duration=5"]);
    let mut ext = ExternalRun::new(&s, Mode::Residual).unwrap();
    let mut steps = 0;
    while ext.step((0.0, 0.0)) == Status::Running {
        steps += 1;
    }
    assert_eq!(ext.status(), Status::Diverged);
    assert!(ext.status().terminated() && steps < 10, "{steps}");
    assert!(ext.observe().is_none());
    // ocean-waves surfaces on purpose; the external run ends where the CLI's does.
    let s = scenario("ocean-waves", &[]);
    let (_, out) = reference(&s);
    assert_eq!(out.status(), "surfaced");
    let mut ext = ExternalRun::new(&s, Mode::Residual).unwrap();
    while ext.step((0.0, 0.0)) == Status::Running {}
    assert_eq!(ext.status(), Status::Surfaced);
    assert_eq!(ext.sample(), out.samples);
    let f = auvpf_sim::external::Follower::new(&s, Mode::Direct).unwrap();
    assert_eq!(f.name(), "external");
}

#[test]
fn a_supervisor_abort_ends_the_run_at_the_sample_it_aborts() {
    // The depth cell falls silent; the supervisor aborts once the reading is stale.
    let s = scenario("fault-remus-sensor-dropout", &[]);
    let (_, out) = reference(&s);
    let abort_t = out
        .supervisor
        .as_ref()
        .and_then(|o| o.abort_t)
        .expect("the reference run aborts");
    let mut ext = ExternalRun::new(&s, Mode::Residual).unwrap();
    while ext.step((0.0, 0.0)) == Status::Running {}
    assert_eq!(ext.status(), Status::Aborted);
    assert!(ext.status().terminated() && ext.observe().is_none());
    // Sample k (at t = k·T) decided the abort; the run stops after it, before the ascent.
    assert_eq!(
        ((ext.sample() - 1) as f64 * s.sample_time).to_bits(),
        abort_t.to_bits()
    );
    assert!(
        ext.sample() < out.samples,
        "the reference goes on to its ascent"
    );
    // Without [supervisor] the same fault runs on to the end.
    let mut plain = s.clone();
    plain.supervisor = None;
    let mut ext = ExternalRun::new(&plain, Mode::Residual).unwrap();
    while ext.step((0.0, 0.0)) == Status::Running {}
    assert_ne!(ext.status(), Status::Aborted);
}

#[test]
fn with_a_navigation_filter_the_observation_is_its_estimate() {
    // ocean-nav: what observe shows is what the controller then reads (its errors are the
    // controller's own), and it is not the raw reading once the filter has fused one.
    let s = scenario("ocean-nav", &["duration=3"]);
    let (sink, _) = reference(&s);
    let raw_z = col(&sink, "z_meas");
    let mut ext = ExternalRun::new(&s, Mode::Residual).unwrap();
    let (mut k, mut differs) = (0, 0);
    while let Some(o) = ext.observe() {
        if !same(o.measured.z, raw_z[k]) {
            differs += 1;
        }
        let status = ext.step((0.0, 0.0));
        let t = ext.telemetry();
        let e = o.guidance.errors;
        assert!(
            same(e.x_e, t.x_e) && same(e.z_e, t.z_e) && same(e.v_e, t.v_e),
            "{k}"
        );
        if status != Status::Running {
            break;
        }
        k += 1;
    }
    assert!(
        k > 2000 && differs > k / 2,
        "{k} samples, {differs} not the raw reading"
    );
}

#[test]
fn reseed_is_the_four_seed_keys_set() {
    let set: Vec<String> = auvpf_sim::external::SEED_KEYS
        .iter()
        .map(|k| format!("{k}=123456789"))
        .collect();
    let set: Vec<&str> = set.iter().map(String::as_str).collect();
    let by_keys = scenario("ocean", &set);
    let mut by_fn = scenario("ocean", &[]);
    assert_ne!(by_fn, by_keys);
    auvpf_sim::external::reseed(&mut by_fn, 123_456_789);
    assert_eq!(by_fn, by_keys);
}
