//! The 3-D FMUs (SPEC §17, issue 25 item 6): the controller and plant instances of a
//! 6-DOF scenario closed into a loop reproduce `three_d::simulate` (what `auvpf run`
//! runs) to the bit, every shared column at every sample; a tunable key set between
//! steps acts as `three_d::retune` does in process; bad values are refused by name.

use auvpf_core::controller3d::{Fins, FrameSignals};
use auvpf_core::signal::Signals;
use auvpf_core::state3d::State3d;
use auvpf_fmi::instance::Instance;
use auvpf_fmi::model::{Model, Role, Slot};
use auvpf_fmi::reference;
use auvpf_sim::recorder::MemorySink;
use auvpf_sim::{builtin, three_d, Scenario};

fn scenario(name: &str, sets: &[&str]) -> Scenario {
    let source = builtin::resolve(name).unwrap();
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Scenario::load(&source, &sets).unwrap().0
}

fn vr(m: &Model, name: &str) -> u32 {
    m.variables
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

fn names(m: &Model, input: bool) -> Vec<String> {
    m.variables
        .iter()
        .filter(|v| match v.slot {
            Slot::Input(_) => input,
            Slot::Output(_) => !input,
            Slot::Parameter(_) => false,
        })
        .map(|v| v.name.clone())
        .collect()
}

/// One co-simulated run: the column names and, per sample, their values.
struct Table {
    columns: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Table {
    fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[j]).collect())
    }
}

/// A parameter set into the controller FMU before sample `k`: (k, key, value).
type Tune<'a> = Option<(u64, &'a str, f64)>;

/// The two instances under a master as scripts/fmu_check.py's: per sample the plant's
/// outputs at t_k, then the controller's after its step at t_k.
fn co_simulate(s: &Scenario, tune: Tune) -> Table {
    let text = s.to_toml();
    let mut c = Instance::new(Model::new(Role::Controller, &text).unwrap());
    let mut p = Instance::new(Model::new(Role::Plant, &text).unwrap());
    for i in [&mut c, &mut p] {
        i.setup_experiment(0.0).unwrap();
        i.enter_initialization().unwrap();
        i.exit_initialization().unwrap();
    }
    let (cm, pm) = (c.model().clone(), p.model().clone());
    let (state, commands) = (names(&cm, true), names(&pm, true));
    let (plant_out, ctrl_out) = (names(&pm, false), names(&cm, false));
    // The plant's outputs are the controller's inputs and more; its inputs are among the
    // controller's outputs.
    assert!(state.iter().all(|n| plant_out.contains(n)));
    assert!(commands.iter().all(|n| ctrl_out.contains(n)));
    let mut columns = plant_out.clone();
    columns.extend(ctrl_out.iter().cloned());
    let (dt, n) = (s.sample_time, s.steps());
    let mut rows = Vec::new();
    for k in 0..=n {
        let t = k as f64 * dt;
        if let Some((at, key, value)) = tune {
            if k == at {
                c.set_real(vr(&cm, key), value).unwrap();
            }
        }
        for name in &state {
            c.set_real(vr(&cm, name), p.get_real(vr(&pm, name)).unwrap())
                .unwrap();
        }
        c.do_step(t, dt).unwrap();
        for name in &commands {
            p.set_real(vr(&pm, name), c.get_real(vr(&cm, name)).unwrap())
                .unwrap();
        }
        let mut row: Vec<f64> = plant_out
            .iter()
            .map(|n| p.get_real(vr(&pm, n)).unwrap())
            .collect();
        row.extend(ctrl_out.iter().map(|n| c.get_real(vr(&cm, n)).unwrap()));
        rows.push(row);
        if k < n {
            p.do_step(t, dt).unwrap();
        }
    }
    Table { columns, rows }
}

/// Every column of the co-simulation that the run records equals it at every sample,
/// bit for bit; returns how many columns were compared.
fn assert_equals_run(fmu: &Table, s: &Scenario, what: &str) -> usize {
    let mut sink = MemorySink::default();
    three_d::simulate(s, 1, &mut sink).unwrap();
    assert_eq!(sink.len(), fmu.rows.len(), "{what}");
    let mut compared = 0;
    for name in &fmu.columns {
        let Some(run) = sink.column(name) else {
            continue;
        };
        let ours = fmu.column(name).unwrap();
        for (k, (a, b)) in ours.iter().zip(&run).enumerate() {
            assert_eq!(a.to_bits(), b.to_bits(), "{what}: {name} at sample {k}");
        }
        compared += 1;
    }
    compared
}

#[test]
fn the_3d_fmus_reproduce_the_run_bit_for_bit() {
    // Controller 1 on the helix; pid-depth-heading on the lawnmower, in its 0.3 m/s
    // cross current (which the plant FMU samples as the run does); the plant in waves
    // (the lawnmower at sea: its sensors are ideal, as the FMUs exchange the true state) and under
    // the paper's Case 2 disturbance, which it steps as the run does.
    for (name, sets) in [
        ("remus-helix", &["duration=3"][..]),
        (
            "remus-lawnmower",
            &["duration=3", "controller.kind=pid-depth-heading"][..],
        ),
        ("remus-lawnmower-sea", &["duration=3"][..]),
        (
            "remus-helix",
            &[
                "duration=3",
                "disturbance.kind=\"case2\"",
                "disturbance.seed=3",
            ][..],
        ),
    ] {
        let s = scenario(name, sets);
        let fmu = co_simulate(&s, None);
        assert_eq!(fmu.rows.len(), 3001);
        let compared = assert_equals_run(&fmu, &s, name);
        // 12 states, 3 fin states, 3 commands, the frame's 17 signals and the law's.
        let law = fmu.columns.len() - 12 - 3 - 3 - FrameSignals::SIGNALS.len();
        assert!(law >= 6, "{name}: {law} law signals");
        assert_eq!(
            compared,
            fmu.columns.len(),
            "{name}: every column is the run's"
        );
        // The loop moved.
        let x = fmu.column("x").unwrap();
        assert!(x[3000] > x[0] + 4.0, "{name}");
        // And the in-process reference is the same loop.
        let rows = reference::co_simulation_3d(&s, None).unwrap();
        for (j, col) in reference::COLUMNS_3D.iter().enumerate() {
            let ours = fmu.column(col).unwrap();
            for (k, row) in rows.iter().enumerate() {
                assert_eq!(row[j].to_bits(), ours[k].to_bits(), "{name}: {col} {k}");
            }
        }
    }
}

#[test]
fn a_tunable_gain_set_between_steps_acts_as_the_in_process_retune() {
    let cases = [
        ("remus-helix", &[][..], "controller.k4", 1.0),
        ("remus-helix", &[][..], "controller.horizontal.k6", 1.5),
        ("remus-helix", &[][..], "controller.eso.omega3", 30.0),
        (
            "remus-lawnmower",
            &["controller.kind=pid-depth-heading"][..],
            "controller.pid.k_pz",
            0.3,
        ),
    ];
    for (name, sets, key, value) in cases {
        let mut sets = sets.to_vec();
        sets.push("duration=2");
        let s = scenario(name, &sets);
        let at = 1000u64; // t = 1 s
        let untuned = co_simulate(&s, None);
        let tuned = co_simulate(&s, Some((at, key, value)));
        let tune = reference::Tune {
            sample: at,
            key: key.into(),
            value,
        };
        let rows = reference::co_simulation_3d(&s, Some(&tune)).unwrap();
        for (j, col) in reference::COLUMNS_3D.iter().enumerate() {
            let ours = tuned.column(col).unwrap();
            for (k, row) in rows.iter().enumerate() {
                assert_eq!(row[j].to_bits(), ours[k].to_bits(), "{key}: {col} {k}");
            }
        }
        // Identical before sample `at`; its state too; its command already differs.
        let at = at as usize;
        assert_eq!(tuned.rows[..at], untuned.rows[..at], "{key}");
        for name in State3d::NAMES {
            let j = tuned.columns.iter().position(|c| c == name).unwrap();
            assert_eq!(tuned.rows[at][j], untuned.rows[at][j], "{key}: {name}");
        }
        let f = |t: &Table| ["F_u_cmd", "F_q_cmd", "F_r_cmd"].map(|c| t.column(c).unwrap()[at]);
        assert_ne!(f(&tuned), f(&untuned), "{key}: the new value acts at once");
    }
}

#[test]
fn the_3d_variables_come_from_the_declarations() {
    let s = scenario("remus-helix", &[]);
    let c = Model::new(Role::Controller, &s.to_toml()).unwrap();
    let p = Model::new(Role::Plant, &s.to_toml()).unwrap();
    assert_eq!(names(&c, true), State3d::NAMES);
    assert_eq!(names(&p, true), Fins::COMMAND_NAMES);
    let outputs = names(&c, false);
    assert_eq!(outputs[..3], Fins::COMMAND_NAMES);
    for sig in FrameSignals::SIGNALS {
        assert_eq!(outputs.iter().filter(|n| **n == sig.name).count(), 1);
    }
    for n in [
        "F_r",
        "F_r_cmd",
        "chi_e",
        "y_e",
        "d_r_hat",
        "d_beta_hat",
        "r_c",
    ] {
        assert!(outputs.iter().any(|o| o == n), "{n}");
    }
    let mut plant_out = State3d::NAMES.to_vec();
    plant_out.extend(Fins::NAMES);
    assert_eq!(names(&p, false), plant_out);
    // The initial state is the start value of the plant's outputs.
    let start = |m: &Model, n: &str| m.variables.iter().find(|v| v.name == n).unwrap().start;
    assert_eq!(start(&p, "phi"), auvpf_fmi::model::Start::Real(-0.0998));
    assert_eq!(
        start(&p, "delta_r"),
        auvpf_fmi::model::Start::Real(-0.02119)
    );
    // Controller 1's keys, tunable; no pid keys.
    let param = |n: &str| c.variables.iter().find(|v| v.name == n);
    assert!(param("controller.eso.omega1").unwrap().tunable);
    assert!(param("controller.k4").unwrap().tunable);
    // The horizontal plane's own keys, resolved by the loader, are parameters too.
    let k6 = param("controller.horizontal.k6").unwrap();
    assert!(k6.tunable && k6.start == auvpf_fmi::model::Start::Real(0.5));
    assert!(!c
        .variables
        .iter()
        .any(|v| v.name.starts_with("controller.pid.")));
    let xml = auvpf_fmi::xml::model_description(&c);
    assert!(xml.contains(r#"name="delta_r_cmd""#) && xml.contains(r#"name="psi""#));
}

#[test]
fn bad_values_are_refused_naming_them_and_change_nothing() {
    let s = scenario("remus-helix", &[]);
    let m = Model::new(Role::Controller, &s.to_toml()).unwrap();
    let (psi, omega_r) = (vr(&m, "psi"), vr(&m, "controller.eso.omega3"));
    let mut c = Instance::new(m);
    c.enter_initialization().unwrap();
    c.exit_initialization().unwrap();
    let e = c.set_real(psi, f64::NAN).unwrap_err();
    assert_eq!(e.message, "input psi must be finite, got NaN");
    c.do_step(0.0, 0.001).unwrap();
    // ω3·T must stay below 2: the running 3-D controller refuses it by name.
    let e = c.set_real(omega_r, 5000.0).unwrap_err();
    assert!(e.message.contains("controller.eso.omega3"), "{}", e.message);
    assert_eq!(c.get_real(omega_r).unwrap(), 20.0);
    // A plant step that is not a whole number of samples is refused.
    let mut p = Instance::new(Model::new(Role::Plant, &s.to_toml()).unwrap());
    p.enter_initialization().unwrap();
    p.exit_initialization().unwrap();
    let e = p.do_step(0.0, 0.0015).unwrap_err();
    assert!(e.message.contains("sample_time"), "{}", e.message);
}

#[test]
fn the_embedded_3d_probe_runs_remus_helix_s_controller() {
    // crates/auvpf-probe's 3-D workload (no_std, without the simulator) builds
    // `EsoNtd3dParams::remus100()` on `Helix::remus()` from remus-helix's initial state.
    // Fed the states of `auvpf run remus-helix`, that controller gives the run's
    // commands bit for bit (its unused keys may differ: the fixed look-ahead ignores
    // guidance.delta_min/max), and the path and the start are the scenario's.
    use auvpf_core::controller3d::{Controller3d, EsoNtd3d, EsoNtd3dParams};
    use auvpf_core::path3::Helix;
    let s = scenario("remus-helix", &["duration=2"]);
    let mut sink = MemorySink::default();
    three_d::simulate(&s, 1, &mut sink).unwrap();
    let mut probe = EsoNtd3d::new(EsoNtd3dParams::remus100(), Helix::remus(), 0.0).unwrap();
    let states: Vec<Vec<f64>> = State3d::NAMES
        .iter()
        .map(|n| sink.column(n).unwrap())
        .collect();
    let commands: Vec<Vec<f64>> = Fins::COMMAND_NAMES
        .iter()
        .chain(&["F_u_cmd", "F_q_cmd", "F_r_cmd"])
        .map(|n| sink.column(n).unwrap())
        .collect();
    assert_eq!(sink.len(), 2001);
    for k in 0..sink.len() {
        let m = State3d::from_values(core::array::from_fn(|j| states[j][k]));
        let cmd = probe.step(&m);
        let f = probe.frame_signals();
        let ours = [
            cmd.fins.n,
            cmd.fins.delta_s,
            cmd.fins.delta_r,
            f.f_u_cmd,
            f.f_q_cmd,
            f.f_r_cmd,
        ];
        for (j, v) in ours.iter().enumerate() {
            assert_eq!(
                v.to_bits(),
                commands[j][k].to_bits(),
                "sample {k}, command {j}"
            );
        }
    }
    match three_d::path(&s).unwrap() {
        auvpf_sim::paths::AnyPath3::Helix(h) => assert_eq!(h, Helix::remus()),
        other => panic!("remus-helix's path is {other:?}"),
    }
    let start = three_d::initial_state(&s).vehicle;
    let probe = [
        0.0, 0.0, 10.0, -0.09980, -0.05707, 0.0, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0,
    ];
    assert_eq!(
        start.values(),
        probe,
        "crates/auvpf-probe/src/workload3d.rs INITIAL"
    );
}
