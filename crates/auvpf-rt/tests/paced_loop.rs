//! The paced loop is `auvpf run`'s loop in real time: same samples to the bit whatever
//! the pace; refused privileges are warnings; bad options are refused by name.

use auvpf_rt::{serve, Options, Served};
use auvpf_sim::load::Source;
use auvpf_sim::recorder::MemorySink;
use auvpf_sim::three_d::simulate_scenario as simulate;
use auvpf_sim::{builtin, Scenario};

fn scenario(name: &str, duration: f64) -> Scenario {
    let source = builtin::resolve(name).unwrap();
    let (s, _) = Scenario::load(&source, &[format!("duration={duration}")]).unwrap();
    s
}

fn options(rate_hz: Option<f64>) -> Options {
    Options {
        rate_hz,
        duration: None,
        fifo: None,
        mlock: false,
        every: 1,
    }
}

fn served(s: &Scenario, o: &Options) -> Served {
    serve(s, o).expect("options accepted").expect("run")
}

/// Bits of every recorded value, and the column names.
fn bits(m: &MemorySink) -> (Vec<&'static str>, Vec<u64>) {
    (
        m.columns.clone(),
        m.data.iter().map(|v| v.to_bits()).collect(),
    )
}

fn assert_same_as_run(s: &Scenario, got: &Served) {
    // `auvpf run`'s loop: the vertical plane's or the 3-D one.
    let mut reference = MemorySink::default();
    let outcome = simulate(s, 1, &mut reference).unwrap();
    assert!(!reference.is_empty());
    assert_eq!(bits(&got.trajectory), bits(&reference));
    assert_eq!(got.outcome.metrics, outcome.metrics);
    assert_eq!(got.outcome.samples, outcome.samples);
    assert_eq!(got.outcome.status(), outcome.status());
    assert_eq!(got.timing.ticks, outcome.samples);
}

#[test]
fn paced_at_a_high_rate_the_trajectory_is_auvpf_runs_bit_for_bit() {
    // 0.3 s at T = 1 ms = 301 samples, paced at 20 kHz (15 ms of wall clock).
    let s = scenario("uncertain", 0.3);
    let got = served(&s, &options(Some(20_000.0)));
    assert_same_as_run(&s, &got);
    assert_eq!(got.timing.period_ns, 50_000);
    assert_eq!(got.timing.latency.count, 301);
    // Seeded sensor noise and gusts too: the measurements are drawn in the same order.
    let s = scenario("ocean", 0.3);
    assert_same_as_run(&s, &served(&s, &options(Some(20_000.0))));
}

#[test]
fn a_3d_scenario_paced_is_auvpf_runs_bit_for_bit_too() {
    // The 6-DOF REMUS 100 on its helix, 0.3 s = 301 samples at 20 kHz; the paced 3-D
    // controller waits for each tick, measured as the vertical loop's.
    let s = scenario("remus-helix", 0.3);
    let got = served(&s, &options(Some(20_000.0)));
    assert_same_as_run(&s, &got);
    assert!(got.trajectory.columns.contains(&"delta_r_cmd"));
    assert_eq!(got.timing.period_ns, 50_000);
    assert_eq!(got.timing.latency.count, 301);
    assert_eq!(got.timing.compute.count, 301);
    assert!(got.timing.latency.min_ns >= 0 && got.timing.compute.min_ns > 0);
    // At its own 1 kHz: 51 ticks take at least 50 ms.
    let s = scenario("remus-helix", 0.05);
    let start = std::time::Instant::now();
    let got = served(&s, &options(None));
    assert!(start.elapsed().as_secs_f64() >= 0.050);
    assert_same_as_run(&s, &got);
}

#[test]
fn at_the_controllers_own_rate_too() {
    // 0.05 s at the controller's 1 kHz: 51 ticks of 1 ms, so at least 50 ms of wall clock.
    let s = scenario("case2", 0.05);
    let start = std::time::Instant::now();
    let got = served(&s, &options(None));
    assert!(start.elapsed().as_secs_f64() >= 0.050);
    assert_eq!(got.timing.period_ns, 1_000_000);
    assert_eq!(got.timing.rate_hz, 1000.0);
    assert_same_as_run(&s, &got);
}

#[test]
fn duration_serves_ceil_duration_times_rate_ticks_of_the_scenario_shortened_to_them() {
    let s = scenario("ocean", 0.3);
    let o = Options {
        duration: Some(0.0021),
        ..options(Some(10_000.0))
    };
    let got = served(&s, &o);
    // ⌈0.0021 · 10 000⌉ = 21 ticks: the scenario of 20 samples' duration, run in full.
    assert_eq!(got.timing.ticks, 21);
    assert_eq!(got.scenario.duration, 20.0 * s.sample_time);
    assert_same_as_run(&got.scenario, &got);
    // Through its TOML too (the scenario.toml `auvpf serve --out` writes).
    let (again, _) = Scenario::load(
        &Source {
            origin: "scenario.toml".into(),
            text: got.scenario.to_toml(),
        },
        &[],
    )
    .unwrap();
    assert_same_as_run(&again, &got);
    // Longer than the scenario: the scenario as it is.
    let o = Options {
        duration: Some(1e3),
        ..options(Some(50_000.0))
    };
    let got = served(&s, &o);
    assert_eq!((got.timing.ticks, got.scenario.duration), (301, 0.3));
}

#[test]
fn a_refused_priority_is_a_warning_and_the_loop_runs_unchanged() {
    // 100 is above SCHED_FIFO's maximum (99): the kernel refuses it (EINVAL) even to root,
    // which is the path of an unprivileged user's EPERM (tests/serve_cli.rs runs that one).
    let s = scenario("uncertain", 0.1);
    let o = Options {
        fifo: Some(100),
        ..options(Some(20_000.0))
    };
    let got = served(&s, &o);
    assert_eq!(got.timing.fifo, None);
    assert_eq!(got.timing.warnings.len(), 1, "{:?}", got.timing.warnings);
    let w = &got.timing.warnings[0];
    assert!(
        w.starts_with("sched_setscheduler(SCHED_FIFO, 100) refused: Invalid argument")
            && w.contains("1..99")
            && w.ends_with("running under the normal scheduler"),
        "{w}"
    );
    assert_same_as_run(&s, &got);
}

#[test]
fn the_scheduler_is_given_back_after_the_loop() {
    // Whether or not SCHED_FIFO 10 is permitted here, the thread leaves the loop with the
    // policy it entered with, and the timing says which happened.
    let before = current_policy();
    let s = scenario("uncertain", 0.02);
    let o = Options {
        fifo: Some(10),
        mlock: true,
        ..options(Some(20_000.0))
    };
    let got = served(&s, &o);
    assert_eq!(current_policy(), before);
    assert_eq!(
        got.timing.fifo.is_some() && got.timing.mlock,
        got.timing.warnings.is_empty(),
        "{:?}",
        got.timing
    );
    assert_same_as_run(&s, &got);
}

/// The calling thread's policy, from /proc (field 41 of stat: 0 = SCHED_OTHER, 1 = FIFO).
fn current_policy() -> String {
    let tid = std::fs::read_link("/proc/thread-self").unwrap();
    let stat =
        std::fs::read_to_string(std::path::Path::new("/proc").join(tid).join("stat")).unwrap();
    let after_name = &stat[stat.rfind(')').unwrap() + 2..];
    // Fields after the name start at field 3.
    after_name.split(' ').nth(41 - 3).unwrap().to_string()
}

#[test]
fn bad_options_are_refused_naming_the_option() {
    let s = scenario("uncertain", 0.01);
    for (o, needle) in [
        (options(Some(0.0)), "--rate: 0 Hz"),
        (options(Some(f64::NAN)), "--rate: NaN Hz"),
        (options(Some(1e6)), "--rate: 1000000 Hz"),
        (
            Options {
                duration: Some(-1.0),
                ..options(None)
            },
            "--duration: -1 s",
        ),
    ] {
        let e = serve(&s, &o).expect_err("refused");
        assert!(e.starts_with(needle), "{e}");
    }
}
