//! The controller and plant instances closed into a loop reproduce `run::simulate` to
//! the bit (the master steps the controller, then the plant, with h = T); and FMI's
//! error behaviour: bad parameters and non-finite inputs are refused naming the key.

use auvpf_fmi::instance::{Instance, Phase};
use auvpf_fmi::model::{Model, Role, Slot};
use auvpf_fmi::reference;
use auvpf_sim::recorder::MemorySink;
use auvpf_sim::{builtin, run, Scenario};

fn scenario(name: &str, sets: &[&str]) -> Scenario {
    let source = builtin::resolve(name).unwrap();
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Scenario::load(&source, &sets).unwrap().0
}

fn vr(m: &Model, name: &str) -> u32 {
    m.variables.iter().find(|v| v.name == name).unwrap().vr
}

/// Runs the two instances as the scripts' masters do; returns per sample the state at
/// t_k and the command computed from it.
fn co_simulate(s: &Scenario) -> Vec<[f64; 8]> {
    co_simulate_tuned(s, None)
}

/// A parameter set into the controller FMU before sample `k`: (k, key, value).
type Tune<'a> = Option<(u64, &'a str, f64)>;

/// [`co_simulate`], with `tune`'s `fmi2SetReal` between the steps of samples k − 1 and k.
fn co_simulate_tuned(s: &Scenario, tune: Tune) -> Vec<[f64; 8]> {
    let text = s.to_toml();
    let mut c = Instance::new(Model::new(Role::Controller, &text).unwrap());
    let mut p = Instance::new(Model::new(Role::Plant, &text).unwrap());
    for i in [&mut c, &mut p] {
        i.setup_experiment(0.0).unwrap();
        i.enter_initialization().unwrap();
        i.exit_initialization().unwrap();
    }
    let (cm, pm) = (c.model().clone(), p.model().clone());
    let state: Vec<u32> = ["x", "z", "theta", "u", "w", "q"]
        .iter()
        .map(|n| vr(&pm, n))
        .collect();
    let inputs: Vec<u32> = ["x", "z", "theta", "u", "w", "q"]
        .iter()
        .map(|n| vr(&cm, n))
        .collect();
    let commands: Vec<&str> = pm
        .variables
        .iter()
        .filter(|v| matches!(v.slot, Slot::Input(_)))
        .map(|v| v.name.as_str())
        .collect();
    let (dt, n) = (s.sample_time, s.steps());
    let mut rows = Vec::new();
    for k in 0..=n {
        let t = k as f64 * dt;
        if let Some((at, key, value)) = tune {
            if k == at {
                c.set_real(vr(&cm, key), value).unwrap();
            }
        }
        let mut row = [0.0; 8];
        for (j, (&from, &to)) in state.iter().zip(&inputs).enumerate() {
            let v = p.get_real(from).unwrap();
            row[j] = v;
            c.set_real(to, v).unwrap();
        }
        c.do_step(t, dt).unwrap();
        for (j, name) in commands.iter().enumerate() {
            let v = c.get_real(vr(&cm, name)).unwrap();
            if j < 2 {
                row[6 + j] = v;
            }
            p.set_real(vr(&pm, name), v).unwrap();
        }
        rows.push(row);
        if k < n {
            p.do_step(t, dt).unwrap();
        }
    }
    rows
}

fn reference(s: &Scenario) -> Vec<[f64; 8]> {
    let mut sink = MemorySink::default();
    run::simulate(s, 1, &mut sink).unwrap();
    let cols: Vec<Vec<f64>> = ["x", "z", "theta", "u", "w", "q", "F_u", "F_q"]
        .iter()
        .map(|c| sink.column(c).unwrap())
        .collect();
    (0..sink.len())
        .map(|i| core::array::from_fn(|j| cols[j][i]))
        .collect()
}

/// The in-process reference (`auvpf_fmi::reference`), `tune` as `co_simulate_tuned`'s.
fn in_process(s: &Scenario, tune: Tune) -> Vec<[f64; 8]> {
    let tune = tune.map(|(sample, key, value)| reference::Tune {
        sample,
        key: key.into(),
        value,
    });
    reference::co_simulation(s, tune.as_ref()).unwrap()
}

fn assert_same_bits(a: &[[f64; 8]], b: &[[f64; 8]], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}");
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        for j in 0..8 {
            assert_eq!(
                x[j].to_bits(),
                y[j].to_bits(),
                "{what}: sample {k} column {j}"
            );
        }
    }
}

#[test]
fn a_tunable_gain_set_between_steps_acts_from_the_next_sample_as_retune_does() {
    // Controller 1's k4 and ω3 on the paper vehicle, pid-depth's K_pz on the REMUS 100.
    let cases = [
        ("uncertain", &[][..], "controller.k4", 3.0),
        ("uncertain", &[][..], "controller.eso.omega3", 40.0),
        (
            "remus-tanh",
            &["controller.kind=pid-depth"][..],
            "controller.pid.k_pz",
            0.3,
        ),
    ];
    for (name, sets, key, value) in cases {
        let mut sets = sets.to_vec();
        sets.push("duration=2");
        let s = scenario(name, &sets);
        let at = 1000; // t = 1 s
        let untuned = co_simulate(&s);
        // The in-process loop is the run loop (so the reference is one), as the FMUs are.
        assert_same_bits(&in_process(&s, None), &reference(&s), name);
        assert_same_bits(&untuned, &reference(&s), name);
        let fmu = co_simulate_tuned(&s, Some((at, key, value)));
        assert_same_bits(&fmu, &in_process(&s, Some((at, key, value))), key);
        // Identical up to sample `at`'s state; its command already differs.
        let at = at as usize;
        assert_same_bits(&fmu[..at], &untuned[..at], key);
        assert_eq!(fmu[at][..6], untuned[at][..6], "{key}");
        assert_ne!(
            fmu[at][6..],
            untuned[at][6..],
            "{key}: the new value acts at once"
        );
    }
}

#[test]
fn the_reference_refuses_a_key_that_is_not_tunable() {
    let s = scenario("uncertain", &["duration=0.01"]);
    for key in [
        "controller.guidance.z_int0",
        "controller.kind",
        "sample_time",
        "k1",
    ] {
        let tune = reference::Tune {
            sample: 3,
            key: key.into(),
            value: 1.0,
        };
        let e = reference::co_simulation(&s, Some(&tune)).unwrap_err();
        assert_eq!(e, format!("{key} is not a tunable controller key"));
    }
}

#[test]
fn a_fixed_parameter_or_a_bad_value_while_stepping_is_refused_naming_its_key() {
    let s = scenario("uncertain", &["controller.guidance.kind=ilos"]);
    let m = Model::new(Role::Controller, &s.to_toml()).unwrap();
    let find = |n: &str| m.variables.iter().find(|v| v.name == n).unwrap().clone();
    let (z_int0, k1) = (find("controller.guidance.z_int0"), find("controller.k1"));
    assert!(!z_int0.tunable && k1.tunable);
    let mut c = Instance::new(m);
    c.enter_initialization().unwrap();
    c.exit_initialization().unwrap();
    c.do_step(0.0, 0.001).unwrap();
    let e = c.set_real(z_int0.vr, 1.0).unwrap_err();
    assert!(
        e.message.contains("controller.guidance.z_int0") && e.message.contains("fixed"),
        "{}",
        e.message
    );
    assert_eq!(c.get_real(z_int0.vr).unwrap(), 0.0);
    // |k1|·T must stay below 2: refused by the controller, naming the key; unchanged.
    let e = c.set_real(k1.vr, 5000.0).unwrap_err();
    assert!(e.message.contains("controller.k1"), "{}", e.message);
    assert_eq!(c.get_real(k1.vr).unwrap(), 5.0);
    c.set_real(k1.vr, 2.0).unwrap();
    assert_eq!(c.get_real(k1.vr).unwrap(), 2.0);
    c.do_step(0.001, 0.001).unwrap();
    c.terminate().unwrap();
    assert!(c
        .set_real(k1.vr, 3.0)
        .unwrap_err()
        .message
        .contains("terminated"));
}

#[test]
fn the_two_fmus_reproduce_the_run_loop_bit_for_bit() {
    // The paper's plant, the REMUS 100 with its fins, the random Case 2 forces, a current
    // with gusts, force-level actuator lags: each the plant's own draws, in the same order.
    let scenarios = [
        "uncertain",
        "remus-tanh",
        "case2",
        "ocean-current",
        "ocean-actuators",
    ];
    for (name, duration) in scenarios.map(|n| (n, "duration=3")) {
        let s = scenario(name, &[duration]);
        let (a, b) = (co_simulate(&s), reference(&s));
        assert_eq!(a.len(), b.len(), "{name}");
        assert_eq!(a.len(), 3001);
        for (k, (x, y)) in a.iter().zip(&b).enumerate() {
            for j in 0..8 {
                assert_eq!(
                    x[j].to_bits(),
                    y[j].to_bits(),
                    "{name}: sample {k} column {j}"
                );
            }
        }
        // The loop moved: the vehicle is not where it started.
        assert!(a[3000][0] > a[0][0] + 3.0, "{name}");
    }
}

#[test]
fn a_bad_parameter_is_refused_naming_its_key_and_changes_nothing() {
    let s = scenario("uncertain", &[]);
    let m = Model::new(Role::Controller, &s.to_toml()).unwrap();
    let omega1 = vr(&m, "controller.eso.omega1");
    let mut c = Instance::new(m);
    let e = c.set_real(omega1, -1.0).unwrap_err();
    assert!(e.message.contains("controller.eso.omega1"), "{}", e.message);
    assert_eq!(c.get_real(omega1).unwrap(), 20.0);
    let e = c.set_real(omega1, f64::INFINITY).unwrap_err();
    assert!(e.message.contains("controller.eso.omega1"), "{}", e.message);
    c.set_real(omega1, 25.0).unwrap();
    assert_eq!(c.get_real(omega1).unwrap(), 25.0);
    c.enter_initialization().unwrap();
    c.exit_initialization().unwrap();
    assert_eq!(c.phase(), Phase::Step);
    // Tunable after initialization (issue 26), still checked: refused, unchanged.
    let e = c.set_real(omega1, -1.0).unwrap_err();
    assert!(e.message.contains("controller.eso.omega1"), "{}", e.message);
    assert_eq!(c.get_real(omega1).unwrap(), 25.0);
    c.set_real(omega1, 30.0).unwrap();
    assert_eq!(c.get_real(omega1).unwrap(), 30.0);
    // Reset brings back the scenario's value.
    c.reset();
    assert_eq!(c.get_real(omega1).unwrap(), 20.0);
}

#[test]
fn a_non_finite_input_is_refused_naming_it() {
    let s = scenario("uncertain", &[]);
    let m = Model::new(Role::Controller, &s.to_toml()).unwrap();
    let w = vr(&m, "w");
    let mut c = Instance::new(m);
    c.enter_initialization().unwrap();
    c.exit_initialization().unwrap();
    let e = c.set_real(w, f64::NAN).unwrap_err();
    assert_eq!(e.message, "input w must be finite, got NaN");
    assert_eq!(c.get_real(w).unwrap(), 0.0);
    let f_u = vr(c.model(), "F_u");
    let e = c.set_real(f_u, 1.0).unwrap_err();
    assert!(e.message.contains("output F_u"));
    assert!(c.get_real(9999).is_err() && c.get_integer(0).is_err());
}

#[test]
fn steps_must_fit_the_sampling() {
    let s = scenario("uncertain", &[]);
    let text = s.to_toml();
    let mut p = Instance::new(Model::new(Role::Plant, &text).unwrap());
    assert!(p.do_step(0.0, 0.001).is_err(), "before initialization");
    p.enter_initialization().unwrap();
    p.exit_initialization().unwrap();
    let e = p.do_step(0.0, 0.0015).unwrap_err();
    assert!(e.message.contains("sample_time"), "{}", e.message);
    // A refused step size changes nothing: the right one is taken from t = 0.
    p.do_step(0.0, 0.001).unwrap();
    p.reset();
    p.enter_initialization().unwrap();
    p.exit_initialization().unwrap();
    // Several samples in one step: the same state as one at a time.
    p.do_step(0.0, 0.005).unwrap();
    let mut q = Instance::new(Model::new(Role::Plant, &text).unwrap());
    q.enter_initialization().unwrap();
    q.exit_initialization().unwrap();
    for k in 0..5 {
        q.do_step(k as f64 * 0.001, 0.001).unwrap();
    }
    for v in 0..6 {
        assert_eq!(p.get_real(v).unwrap(), q.get_real(v).unwrap());
    }
    let e = q.do_step(0.1, 0.001).unwrap_err();
    assert!(e.message.contains("currentCommunicationPoint"));
}

#[test]
fn the_controller_samples_once_per_sample_time() {
    let s = scenario("uncertain", &[]);
    let m = Model::new(Role::Controller, &s.to_toml()).unwrap();
    let f_u = vr(&m, "F_u");
    let mut half = Instance::new(m.clone());
    let mut whole = Instance::new(m);
    for i in [&mut half, &mut whole] {
        i.enter_initialization().unwrap();
        i.exit_initialization().unwrap();
    }
    // Two half steps take one sample, at t = 0, as one whole step does.
    half.do_step(0.0, 0.0005).unwrap();
    let after_first = half.get_real(f_u).unwrap();
    half.do_step(0.0005, 0.0005).unwrap();
    assert_eq!(half.get_real(f_u).unwrap(), after_first);
    whole.do_step(0.0, 0.001).unwrap();
    assert_eq!(whole.get_real(f_u).unwrap(), after_first);
    assert!(after_first != 0.0);
}

#[test]
fn boolean_parameters_are_the_keys_booleans() {
    let s = scenario("remus-tanh", &["controller.kind=pid-depth"]);
    let m = Model::new(Role::Controller, &s.to_toml()).unwrap();
    let v = m
        .variables
        .iter()
        .find(|v| v.name == "controller.pid.reference_filter")
        .unwrap();
    assert_eq!(v.ty, auvpf_fmi::model::Type::Boolean);
    let vr = v.vr;
    // pid-depth reads neither the ESO nor k1.
    assert!(!m
        .variables
        .iter()
        .any(|v| v.name == "controller.eso.omega1"));
    let mut c = Instance::new(m);
    assert!(c.get_boolean(vr).unwrap());
    c.set_boolean(vr, false).unwrap();
    assert!(!c.get_boolean(vr).unwrap());
    c.enter_initialization().unwrap();
    c.exit_initialization().unwrap();
    c.do_step(0.0, s.sample_time).unwrap();
    assert!(c.set_boolean(vr, true).is_err());
}
