//! sim-serve free-running: a command later than half a tick is not applied at its sample;
//! the newest earlier command is held and the sample counted late. Driven by a controller
//! stand-in on the bus whose thrust is the sample index it answers and which answers some
//! samples only after their budget. In the vertical plane and in 3-D (the 6-DOF loop
//! keeps its clock in sim-serve's remote 3-D controller).

use auvpf_core::controller::{Controller, Telemetry};
use auvpf_core::controller3d::{Controller3d, FrameSignals};
use auvpf_core::signal::{Signal, Signals};
use auvpf_ros2::bus::{publish, Bus};
use auvpf_ros2::msg::{self, Command, Header};
use auvpf_ros2::plant::{sim_serve, ServeOptions};
use auvpf_sim::recorder::MemorySink;
use auvpf_sim::{builtin, Scenario};
use std::time::{Duration, Instant};

/// Samples answered only after 35 ms (the budget at 20 Hz is 25 ms).
fn delayed(k: u64) -> bool {
    k % 10 == 5
}

/// Where F_u is among a frame's telemetry `signals`.
fn f_u_at(signals: &[Signal]) -> usize {
    signals.iter().position(|s| s.name == "F_u").unwrap()
}

#[test]
fn a_late_command_is_not_applied_and_the_newest_earlier_one_is_held() {
    let source = builtin::resolve("uncertain").unwrap();
    let (s, _) = Scenario::load(&source, &["duration=0.03".into()]).unwrap();
    let signals = auvpf_sim::build::controller(&s).unwrap().signals().len();
    let telemetry = Telemetry::SIGNALS;
    late_commands(&s, "plane", telemetry.len(), f_u_at(telemetry), signals);
}

#[test]
fn in_3d_too() {
    let source = builtin::resolve("remus-helix").unwrap();
    let (s, _) = Scenario::load(&source, &["duration=0.03".into()]).unwrap();
    let signals = auvpf_sim::three_d::controller(&s).unwrap().signal_list()[1].len();
    let telemetry = FrameSignals::SIGNALS;
    late_commands(&s, "spatial", telemetry.len(), f_u_at(telemetry), signals);
}

/// 31 samples at 20 Hz against the stand-in, whose telemetry has `n_telemetry` values
/// (F_u at `f_u`) and `signals` signals.
fn late_commands(s: &Scenario, name: &str, n_telemetry: usize, f_u: usize, signals: usize) {
    let ns = format!("/real_time_{}_{name}", std::process::id());
    let stand_in = {
        let ns = ns.clone();
        std::thread::spawn(move || {
            let mut bus = Bus::new(&ns, "stand_in", 0).unwrap();
            let mut end = bus.controller(auvpf_ros2::node::Input::State).unwrap();
            let states = end.state.as_mut().unwrap();
            let mut last = None;
            let mut answered = 0;
            let give_up = Instant::now() + Duration::from_secs(30);
            while answered < 31 && Instant::now() < give_up {
                let Some(st) = states
                    .take_until(Instant::now() + Duration::from_millis(100))
                    .unwrap()
                else {
                    continue;
                };
                if last == Some(st.sample) {
                    continue; // a resend of sample 0 (discovery)
                }
                last = Some(st.sample);
                if delayed(st.sample) {
                    std::thread::sleep(Duration::from_millis(35));
                }
                let k = st.sample as f64;
                let mut telemetry = vec![0.0; n_telemetry];
                telemetry[f_u] = k; // F_u, as recorded
                let c = Command {
                    header: Header {
                        stamp: st.header.stamp,
                        frame_id: "base_link".into(),
                    },
                    sample: st.sample,
                    thrust: k,
                    mode: msg::MODE_NONE,
                    status: msg::STATUS_OK,
                    telemetry,
                    signals: vec![0.0; signals],
                    ..Command::default()
                };
                publish(&end.command, c, "command").unwrap();
                answered += 1;
            }
            answered
        })
    };
    let o = ServeOptions {
        namespace: ns,
        domain: 0,
        real_time: Some(20.0),
        timeout: Duration::from_secs(30),
        every: 1,
    };
    let mut sink = MemorySink::default();
    let run = sim_serve(s, &o, &mut sink).expect("sim-serve");
    assert_eq!(stand_in.join().unwrap(), 31);
    let f_u = sink.columns.iter().position(|c| *c == "F_u").unwrap();
    let recorded: Vec<f64> = sink
        .data
        .chunks(sink.columns.len())
        .map(|r| r[f_u])
        .collect();
    assert_eq!(recorded.len(), 31);
    // Sample 0 is lock-stepped; a delayed sample holds the one before; an undelayed one
    // its own (or, if the loaded machine made it late too, the one before: counted).
    let mut late_undelayed = 0;
    for (k, &v) in recorded.iter().enumerate() {
        let k = k as u64;
        if delayed(k) {
            assert_eq!(v, (k - 1) as f64, "sample {k} applied its late command");
        } else if v != k as f64 {
            assert_eq!(v, (k - 1) as f64, "sample {k}");
            late_undelayed += 1;
        }
    }
    assert_eq!(run.timing.stale, 3 + late_undelayed, "{:?}", run.timing);
    assert!(
        late_undelayed <= 3,
        "{late_undelayed} undelayed commands late"
    );
    assert_eq!(run.timing.mode, "real-time");
    // Every command's first answer is timed, the late ones too (at the next read), but
    // for the answer to a state sent again during discovery (sample 0) and a late answer
    // to the last sample, which arrives after the run has ended.
    let untimed = (run.timing.resends > 0) as u64 + (recorded[30] != 30.0) as u64;
    assert!(
        run.timing.round_trip.count >= 31 - untimed,
        "{untimed} untimed: {:?}",
        run.timing
    );
    assert!(
        run.timing.round_trip.max_ns >= 35_000_000,
        "{:?}",
        run.timing
    );
}
