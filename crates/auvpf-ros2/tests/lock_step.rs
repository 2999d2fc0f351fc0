//! The node and sim-serve over the real DDS stack (two participants on the loopback in
//! this process, as two processes would be): lock-stepped on the exact VehicleState,
//! the loop through the bus is `auvpf run`'s bit for bit: every recorded value, the
//! metrics, the status, the supervisor's and the faults' outcome, in the vertical plane
//! and in 3-D (SPEC §17: the 6-DOF REMUS 100 on its helix). On Odometry alone the
//! quaternion costs an ulp now and then: measured here, and bounded.

use auvpf_ros2::node::{run_node, Input, NodeOptions, NodeReport};
use auvpf_ros2::plant::{sim_serve, BusRun, ServeOptions};
use auvpf_sim::recorder::MemorySink;
use auvpf_sim::run::RunOutcome;
use auvpf_sim::three_d::simulate_scenario;
use auvpf_sim::{builtin, Scenario};
use std::time::Duration;

fn scenario(name: &str, duration: f64) -> Scenario {
    scenario_with(name, duration, &[])
}

fn scenario_with(name: &str, duration: f64, set: &[&str]) -> Scenario {
    let source = builtin::resolve(name).unwrap();
    let mut sets = vec![format!("duration={duration}")];
    sets.extend(set.iter().map(|s| s.to_string()));
    let (s, _) = Scenario::load(&source, &sets).unwrap();
    s
}

/// A namespace no other test (or process) of this run shares.
fn namespace(test: &str) -> String {
    format!(
        "/auvpf_test_{}_{}",
        std::process::id(),
        test.replace('-', "_")
    )
}

/// Node and sim-serve, each on its own thread and participant.
fn through_the_bus(
    s: &Scenario,
    input: Input,
    test: &str,
    real_time: Option<f64>,
) -> (BusRun, MemorySink, NodeReport) {
    let ns = namespace(test);
    let node = {
        let (s, o) = (
            s.clone(),
            NodeOptions {
                namespace: ns.clone(),
                domain: 0,
                input,
                idle_timeout: Duration::from_secs(30),
            },
        );
        std::thread::spawn(move || run_node(&s, &o).expect("node"))
    };
    let o = ServeOptions {
        namespace: ns,
        domain: 0,
        real_time,
        timeout: Duration::from_secs(30),
        every: 1,
    };
    let mut sink = MemorySink::default();
    let run = sim_serve(s, &o, &mut sink).expect("sim-serve");
    let report = node.join().expect("node thread");
    (run, sink, report)
}

fn reference(s: &Scenario) -> (RunOutcome, MemorySink) {
    let mut sink = MemorySink::default();
    // `auvpf run`'s loop: the vertical plane's or the 3-D one.
    let outcome = simulate_scenario(s, 1, &mut sink).unwrap();
    (outcome, sink)
}

fn bits(m: &MemorySink) -> Vec<u64> {
    m.data.iter().map(|v| v.to_bits()).collect()
}

fn assert_bit_for_bit(name: &str, duration: f64) -> RunOutcome {
    assert_scenario_bit_for_bit(name, &scenario(name, duration))
}

fn assert_scenario_bit_for_bit(name: &str, s: &Scenario) -> RunOutcome {
    let s = s.clone();
    let (run, sink, report) = through_the_bus(&s, Input::State, name, None);
    let (outcome, expected) = reference(&s);
    assert!(!expected.data.is_empty());
    assert_eq!(sink.columns, expected.columns, "{name}: columns");
    assert_eq!(bits(&sink), bits(&expected), "{name}: trajectory");
    assert_eq!(run.outcome.metrics, outcome.metrics, "{name}: metrics");
    assert_eq!(run.outcome.samples, outcome.samples);
    assert_eq!(run.outcome.status(), outcome.status());
    assert_eq!(run.outcome.failure, outcome.failure);
    assert_eq!(
        run.outcome.supervisor, outcome.supervisor,
        "{name}: supervisor"
    );
    assert_eq!(run.outcome.faults, outcome.faults);
    assert_eq!(run.outcome.controller, outcome.controller);
    // One controller step per sample: a resend is never stepped twice.
    assert_eq!(report.steps, outcome.samples, "{name}: {report:?}");
    // Every sample timed but the resent ones (discovery: sample 0).
    let t = &run.timing;
    assert!(
        t.round_trip.count <= outcome.samples && t.round_trip.count + t.resends >= outcome.samples
    );
    outcome
}

#[test]
fn lock_stepped_the_paper_scenario_is_auvpf_run_bit_for_bit() {
    assert_bit_for_bit("uncertain", 3.0);
}

#[test]
fn lock_stepped_a_vehicle_with_propeller_and_fins_is_too() {
    assert_bit_for_bit("remus-tanh", 3.0);
}

#[test]
fn lock_stepped_sensors_navigation_and_waves_are_too() {
    // Sensors, the navigation filter, current and waves on the plant's side.
    assert_bit_for_bit("ocean-nav", 3.0);
}

#[test]
fn lock_stepped_a_fault_and_the_supervisor_are_too() {
    // The spike starts at 30 s; the supervisor watches every sample.
    assert_bit_for_bit("fault-remus-sensor-spike", 31.0);
}

#[test]
fn lock_stepped_a_degraded_depth_hold_crosses_the_bus() {
    // The DVL outage at 30 s degrades the supervisor (in sim-serve) at 30.8 s; its depth
    // hold reaches the node with the next state, so the node's controller holds too.
    assert_bit_for_bit("fault-paper-dvl-bottom-lock-lost", 34.0);
}

#[test]
fn lock_stepped_the_3d_helix_is_auvpf_run_bit_for_bit() {
    // 12 states, the frame's 17 signals and the law's, rudder and yaw torque.
    let outcome = assert_bit_for_bit("remus-helix", 3.0);
    assert_eq!(outcome.controller, "eso-ntd-backstepping");
    assert!(outcome.metrics.three_d.is_some());
}

#[test]
fn lock_stepped_the_3d_baseline_is_too() {
    let s = scenario_with("remus-helix", 2.0, &["controller.kind=pid-depth-heading"]);
    let outcome = assert_scenario_bit_for_bit("remus-helix-pid", &s);
    assert_eq!(outcome.controller, "pid-depth-heading");
}

#[test]
fn lock_stepped_a_3d_fault_and_its_depth_and_heading_hold_cross_the_bus() {
    // Sensors, the DVL outage moved to 0.5 s, and the supervisor in sim-serve: its
    // degraded mode's depth-and-heading hold reaches the node with the next state.
    let s = scenario_with(
        "fault-remus3d-dvl-bottom-lock-lost",
        3.0,
        &["faults.0.at=0.5", "faults.0.until=2.5"],
    );
    let outcome = assert_scenario_bit_for_bit("fault3d", &s);
    let sup = outcome.supervisor.expect("supervised");
    assert!(sup.degraded_t.is_some(), "never degraded: {sup:?}");
}

/// `name` (`duration` s) with the node on Odometry alone: not identical to `auvpf run`
/// (else the exact path would be pointless), but every recorded value within 1e-9
/// relative (or absolute near 0) of its.
fn assert_odometry_close(name: &str, duration: f64, test: &str) {
    let s = scenario(name, duration);
    let (run, sink, _) = through_the_bus(&s, Input::Odometry, test, None);
    let (outcome, expected) = reference(&s);
    assert_eq!(run.outcome.samples, outcome.samples);
    assert_eq!(run.outcome.status(), "ok");
    assert_eq!(sink.columns, expected.columns);
    let differing = bits(&sink)
        .iter()
        .zip(bits(&expected))
        .filter(|(a, b)| **a != *b)
        .count();
    let worst = sink
        .data
        .iter()
        .zip(&expected.data)
        .filter(|(a, b)| !(a.is_nan() && b.is_nan()))
        .map(|(a, b)| (a - b).abs() / b.abs().max(1.0))
        .fold(0.0, f64::max);
    eprintln!(
        "{name}, Odometry only: {differing} of {} recorded values differ, worst relative \
         {worst:e}",
        expected.data.len()
    );
    assert!(differing > 0, "Odometry alone was exact");
    assert!(worst < 1e-9, "worst relative difference {worst:e}");
}

#[test]
fn on_odometry_alone_the_3d_quaternion_costs_bits_but_little() {
    // The full 6-DOF pose: roll, pitch and a heading over its turns.
    assert_odometry_close("remus-helix", 3.0, "odometry3d");
}

#[test]
fn on_odometry_alone_the_pitch_quaternion_costs_bits_but_little() {
    assert_odometry_close("uncertain", 3.0, "odometry");
}

#[test]
fn free_running_at_real_time_reports_the_round_trip_and_stays_close() {
    let s = scenario("uncertain", 2.0);
    let (run, sink, _) = through_the_bus(&s, Input::State, "realtime", Some(200.0));
    let (outcome, expected) = reference(&s);
    let t = &run.timing;
    assert_eq!(t.mode, "real-time");
    assert_eq!(run.outcome.samples, outcome.samples);
    assert_eq!(sink.data.len(), expected.data.len());
    // Every command but the late ones is timed; a round trip is positive and far under
    // the 5 ms period budget on loopback at the median.
    assert!(t.round_trip.count >= outcome.samples - t.stale);
    assert!(
        t.round_trip.min_ns > 0 && t.round_trip.p50_ns < 2_500_000,
        "{t:?}"
    );
    // With every command in time the run is the lock-stepped one exactly; with some
    // late, it differs: either way the stale count says which.
    if t.stale == 0 {
        assert_eq!(bits(&sink), bits(&expected));
    }
    eprintln!("real time at 200 Hz: {t:?}");
}

#[test]
fn a_node_of_the_other_dimension_is_named_not_followed() {
    // sim-serve runs the vertical plane, the node the 3-D helix: the first command has
    // the 3-D frame's 17 telemetry values, which the vertical plane refuses by count.
    let ns = namespace("mismatch");
    let node = {
        let (s, o) = (
            scenario("remus-helix", 0.01),
            NodeOptions {
                namespace: ns.clone(),
                domain: 0,
                input: Input::State,
                idle_timeout: Duration::from_secs(2),
            },
        );
        std::thread::spawn(move || run_node(&s, &o))
    };
    let o = ServeOptions {
        namespace: ns,
        domain: 0,
        real_time: None,
        timeout: Duration::from_secs(30),
        every: 1,
    };
    let e = sim_serve(&scenario("uncertain", 0.01), &o, &mut MemorySink::default())
        .expect_err("a 3-D node's command in a vertical-plane run");
    let e = e.to_string();
    assert!(
        e.contains("command of sample 0: 17 telemetry values") && e.contains("expected 12"),
        "{e}"
    );
    // The node waited for a next state that never came.
    let idle = node.join().unwrap().expect_err("the node ends idle");
    assert!(
        idle.to_string().contains("no vehicle state arrived"),
        "{idle}"
    );
}
