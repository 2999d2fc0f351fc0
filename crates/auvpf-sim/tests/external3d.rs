//! The 3-D external run (`auvpf_sim::external3d`) against the simulator's own 3-D loop
//! (`three_d::simulate`, what `auvpf run` runs): with a zero offset the residual mode is
//! Controller 1's run bit for bit (states, measurements, true errors, forces, actuator
//! commands, every sample) on an ideal helix, on the lawnmower at sea (waves with
//! orbital motion, a current, a seed) and on a supervised helix with noisy sensors whose
//! heading channel drops out (the supervisor's degraded hold); the direct mode fed the
//! reference run's demands reproduces its plant trajectory; what `observe` shows is what
//! the frame then computes; the saturation, the pitch-limit failure and an abort end or
//! bound the run as the CLI's.

use auvpf_core::controller3d::Controller3d;
use auvpf_core::state3d::State3d;
use auvpf_sim::external::{self, Mode, Status};
use auvpf_sim::external3d::ExternalRun3d;
use auvpf_sim::recorder::MemorySink;
use auvpf_sim::run::RunOutcome;
use auvpf_sim::three_d::{self, MEASURED_COLUMNS_3D};
use auvpf_sim::{builtin, Scenario};

fn scenario(name: &str, set: &[&str]) -> Scenario {
    let source = builtin::resolve(name).unwrap();
    let mut overrides: Vec<String> = vec!["controller.kind=eso-ntd-backstepping".into()];
    overrides.extend(set.iter().map(|s| s.to_string()));
    Scenario::load(&source, &overrides).unwrap().0
}

/// Every sample of the reference run (`every` = 1).
fn reference(s: &Scenario) -> (MemorySink, RunOutcome) {
    let mut sink = MemorySink::default();
    let out = three_d::simulate(s, 1, &mut sink).unwrap();
    (sink, out)
}

fn col(sink: &MemorySink, name: &str) -> Vec<f64> {
    sink.column(name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits()
}

/// The three cases of the module's doc, 2 s each (the sea one reseeded as the gym does),
/// the paper's Case 2 disturbance on the 6-DOF plant (seeded noise drawn per step), and
/// the 3-D navigator between typical sensors and the controller.
fn cases() -> Vec<(&'static str, Scenario)> {
    let mut sea = scenario("remus-lawnmower-sea", &["duration=2"]);
    external::reseed(&mut sea, 987_654_321);
    vec![
        ("remus-helix", scenario("remus-helix", &["duration=2"])),
        ("remus-lawnmower-sea", sea),
        (
            "fault-remus3d-heading-dropout",
            scenario(
                "fault-remus3d-heading-dropout",
                &["duration=2", "faults.0.at=0.5"],
            ),
        ),
        (
            "remus-helix case2",
            scenario(
                "remus-helix",
                &[
                    "duration=2",
                    "disturbance.kind=\"case2\"",
                    "disturbance.seed=5",
                ],
            ),
        ),
    ]
}

#[test]
fn a_zero_residual_is_controller_1s_3d_run_bit_for_bit() {
    for (name, s) in cases() {
        let (sink, out) = reference(&s);
        assert!(
            out.failure.is_none(),
            "{name}: the reference runs to the end"
        );
        let truth: Vec<Vec<f64>> = State3d::NAMES.iter().map(|n| col(&sink, n)).collect();
        let measured: Option<Vec<Vec<f64>>> = sink
            .column("x_meas")
            .map(|_| MEASURED_COLUMNS_3D.iter().map(|n| col(&sink, n)).collect());
        let forces = [
            "F_u", "F_q", "F_r", "F_u_cmd", "F_q_cmd", "F_r_cmd", "omega",
        ]
        .map(|n| col(&sink, n));
        let errors = ["x_e", "y_e", "z_e"].map(|n| col(&sink, n));
        let fins = ["n_cmd", "delta_cmd", "delta_r_cmd"].map(|n| col(&sink, n));
        let mut ext = ExternalRun3d::new(&s, Mode::Residual).unwrap();
        assert_eq!(ext.transitions() + 1, out.samples, "{name}");
        let (mut k, mut differs) = (0, 0);
        loop {
            let obs = ext.observe().unwrap();
            let v = ext.state().vehicle.values();
            for (i, n) in State3d::NAMES.iter().enumerate() {
                assert!(same(v[i], truth[i][k]), "{name}: {n} at sample {k}");
            }
            let mv = obs.measured.values();
            match &measured {
                Some(m) => {
                    for i in 0..12 {
                        assert!(same(mv[i], m[i][k]), "{name}: measured {i} at {k}");
                    }
                    differs += usize::from(mv != v);
                }
                None => assert_eq!(mv, v, "{name}: ideal sensors read the state"),
            }
            let e = ext.true_errors();
            for (j, got) in [e.x_e, e.y_e, e.z_e].into_iter().enumerate() {
                assert!(same(got, errors[j][k]), "{name}: true error {j} at {k}");
            }
            let status = ext.step([0.0; 3]);
            let t = *ext.telemetry();
            let got = [
                t.f_u, t.f_q, t.f_r, t.f_u_cmd, t.f_q_cmd, t.f_r_cmd, t.omega,
            ];
            for (j, g) in got.into_iter().enumerate() {
                assert!(same(g, forces[j][k]), "{name}: force/omega {j} at {k}");
            }
            let c = ext.command().fins;
            for (j, g) in [c.n, c.delta_s, c.delta_r].into_iter().enumerate() {
                assert!(same(g, fins[j][k]), "{name}: actuator command {j} at {k}");
            }
            // What observe showed is what the frame computed from its measurement.
            let f = ext.controller().frame_signals();
            let g = obs.guidance;
            assert!(
                same(g.errors.x_e, f.x_e) && same(g.errors.y_e, f.y_e) && same(g.errors.z_e, f.z_e),
                "{name}: observed errors at {k}"
            );
            assert!(
                same(g.v_e, f.v_e) && same(g.chi_e, f.chi_e) && same(g.chi_los, f.chi_los),
                "{name}: observed angles at {k}"
            );
            k += 1;
            if status != Status::Running {
                assert_eq!(status, Status::Truncated, "{name}");
                break;
            }
        }
        assert_eq!(k as u64, out.samples - 1, "{name}: one step per transition");
        assert_eq!(ext.step([0.0; 3]), Status::Truncated, "ended stays ended");
        // The last sample is observed (its state is the run's last row), never stepped.
        ext.observe().unwrap();
        let v = ext.state().vehicle.values();
        for (i, n) in State3d::NAMES.iter().enumerate() {
            assert!(same(v[i], truth[i][k]), "{name}: last {n}");
        }
        if measured.is_some() {
            assert!(
                differs > k / 2,
                "{name}: the sensors are not ideal ({differs} of {k})"
            );
        }
    }
}

#[test]
fn the_dropout_case_reaches_the_supervisors_degraded_hold() {
    // Otherwise the case above would not test the hold's true errors.
    let (_, s) = cases()
        .into_iter()
        .find(|(name, _)| *name == "fault-remus3d-heading-dropout")
        .unwrap();
    let (sink, out) = reference(&s);
    let mode = col(&sink, "mode");
    assert!(mode.contains(&1.0), "degraded at some sample");
    assert!(out.supervisor.is_some_and(|o| o.abort_t.is_none()));
}

#[test]
fn direct_commands_reproduce_the_plant_trajectory_of_their_run() {
    for (name, s) in cases().into_iter().take(2) {
        let (sink, _) = reference(&s);
        let cmd = ["F_u_cmd", "F_q_cmd", "F_r_cmd"].map(|n| col(&sink, n));
        let (x, y, r) = (col(&sink, "x"), col(&sink, "y"), col(&sink, "r"));
        let mut ext = ExternalRun3d::new(&s, Mode::Direct).unwrap();
        for k in 0..ext.transitions() as usize {
            let v = ext.state().vehicle;
            assert!(
                same(v.x, x[k]) && same(v.y, y[k]) && same(v.r, r[k]),
                "{name} at {k}"
            );
            ext.observe().unwrap();
            let status = ext.step([cmd[0][k], cmd[1][k], cmd[2][k]]);
            assert!(same(ext.telemetry().f_r_cmd, cmd[2][k]));
            assert!(status == Status::Running || k + 1 == ext.transitions() as usize);
        }
        let last = x.len() - 1;
        assert!(same(ext.state().vehicle.y, y[last]), "{name}");
        assert_eq!(ext.status(), Status::Truncated);
        assert_eq!(ext.controller().name(), "external");
    }
}

#[test]
fn the_direct_command_is_limited_and_allocated_by_the_frame() {
    let s = scenario("remus-helix", &["duration=0.01"]);
    let mut ext = ExternalRun3d::new(&s, Mode::Direct).unwrap();
    let (l, rudder) = (ext.limits(), ext.rudder_limit());
    // |N_uuδr| u_d² δ_r,max of Prestero's REMUS (SPEC §17) at 1.5 m/s.
    let d_max = s.vehicle.six_dof().unwrap().actuators.rudder().delta_max;
    assert_eq!(rudder, 6.15 * 1.5 * 1.5 * d_max);
    ext.step([1e9, -1e9, 1e9]);
    let t = *ext.telemetry();
    assert_eq!((t.f_u_cmd, t.f_q_cmd, t.f_r_cmd), (1e9, -1e9, 1e9));
    assert!(t.f_u <= l.f_u && t.f_q.abs() <= l.f_q, "{t:?}");
    // N_uuδr < 0: a positive F_r needs δ_r < 0, clipped at the limit.
    assert_eq!(ext.command().fins.delta_r, -d_max);
    let u = s.initial.u;
    assert!((t.f_r - 6.15 * u * u * d_max).abs() < 1e-12, "{}", t.f_r);
    // The residual adds before the limits: Controller 1's F_r plus 0.1 N·m is applied as
    // is while the rudder is inside its limit.
    let mut a = ExternalRun3d::new(&s, Mode::Residual).unwrap();
    let mut b = ExternalRun3d::new(&s, Mode::Residual).unwrap();
    a.step([0.0; 3]);
    b.step([0.0, 0.0, 0.1]);
    let (ta, tb) = (a.telemetry(), b.telemetry());
    assert_eq!(tb.f_r_cmd, ta.f_r_cmd + 0.1);
    assert!(ta.f_r_cmd.abs() + 0.1 < rudder);
    assert!(
        (tb.f_r - tb.f_r_cmd).abs() < 1e-12,
        "{} vs {}",
        tb.f_r,
        tb.f_r_cmd
    );
    assert_eq!((tb.f_u, tb.f_q), (ta.f_u, ta.f_q));
}

#[test]
fn the_pitch_limit_and_an_abort_end_the_run_as_the_clis() {
    // Full thrust and pitch torque 100 m deep: |θ| passes 80° (SPEC §17) long before the
    // surface, the run's `failed`.
    let s = scenario("remus-helix", &["duration=60", "initial.z=100"]);
    let mut ext = ExternalRun3d::new(&s, Mode::Direct).unwrap();
    let l = ext.limits();
    while ext.step([l.f_u, -l.f_q, 0.0]) == Status::Running {}
    assert_eq!(ext.status(), Status::Diverged);
    assert!(ext.state().vehicle.theta.abs() <= 80f64.to_radians());
    assert!(ext.observe().is_none() && ext.sample() < ext.transitions());
    // The heading channel silent for 5 s (0.5 … 33 s): the supervisor aborts, and the
    // external run ends at the sample that decided it.
    let s = scenario(
        "fault-remus3d-heading-dropout",
        &["faults.0.at=0.5", "duration=8"],
    );
    let (_, out) = reference(&s);
    let abort_t = out
        .supervisor
        .as_ref()
        .and_then(|o| o.abort_t)
        .expect("the reference aborts");
    let mut ext = ExternalRun3d::new(&s, Mode::Residual).unwrap();
    while ext.step([0.0; 3]) == Status::Running {}
    assert_eq!(ext.status(), Status::Aborted);
    assert_eq!(
        ((ext.sample() - 1) as f64 * s.sample_time).to_bits(),
        abort_t.to_bits()
    );
}

#[test]
fn a_vertical_plane_scenario_is_refused_by_key() {
    let s = scenario("uncertain", &["duration=1"]);
    let e = ExternalRun3d::new(&s, Mode::Residual).err().unwrap();
    assert!(e.to_string().contains("vehicle.preset"), "{e}");
}

#[test]
fn the_residual_offsets_controller_1_whatever_the_scenarios_kind() {
    let c1 = scenario("remus-helix", &["duration=0.5"]);
    let mut pid = c1.clone();
    pid.controller.kind = auvpf_sim::controllers::ControllerKind::PidDepthHeading;
    let (mut a, mut b) = (
        ExternalRun3d::new(&c1, Mode::Residual).unwrap(),
        ExternalRun3d::new(&pid, Mode::Residual).unwrap(),
    );
    loop {
        let status = a.step([0.0; 3]);
        assert_eq!(b.step([0.0; 3]), status);
        assert_eq!(a.telemetry(), b.telemetry());
        if status != Status::Running {
            break;
        }
    }
    assert_eq!(a.state(), b.state());
    assert_eq!(b.controller().name(), "eso-ntd-backstepping");
}
