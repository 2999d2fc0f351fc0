//! sim-serve free-running: a command later than half a tick is not applied at its sample;
//! the newest earlier command is held and the sample counted late. Driven by a controller
//! stand-in on the bus whose thrust is the sample index it answers and which answers some
//! samples only after their budget.

use auvpf_core::controller::Controller;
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

#[test]
fn a_late_command_is_not_applied_and_the_newest_earlier_one_is_held() {
    let source = builtin::resolve("uncertain").unwrap();
    let (s, _) = Scenario::load(&source, &["duration=0.03".into()]).unwrap();
    let signals = auvpf_sim::build::controller(&s).unwrap().signals().len();
    let ns = format!("/real_time_{}", std::process::id());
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
                let mut telemetry = vec![0.0; 12];
                telemetry[8] = k; // F_u, as recorded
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
    let run = sim_serve(&s, &o, &mut sink).expect("sim-serve");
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
