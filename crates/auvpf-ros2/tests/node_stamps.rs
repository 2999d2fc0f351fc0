//! The node as a vehicle that is not sim-serve would drive it: states stamped with
//! wall-clock times (not on the T grid, not from 0), some sent twice. The node steps once
//! per new stamp, answers a repeated stamp with the same command, numbers its answers
//! from 0, stops after the scenario's number of samples, and its commands are the
//! in-process controller's bit for bit (`auvpf run`'s recorded F_u, F_q).

use auvpf_ros2::bus::{publish, Bus};
use auvpf_ros2::msg::{Header, Time, VehicleState};
use auvpf_ros2::node::{decode_command, run_node, Input, NodeOptions};
use auvpf_sim::recorder::MemorySink;
use auvpf_sim::run::simulate;
use auvpf_sim::{builtin, Scenario};
use std::time::{Duration, Instant};

#[test]
fn wall_clock_stamps_and_repeats_are_answered_once_per_state() {
    let source = builtin::resolve("uncertain").unwrap();
    let (s, _) = Scenario::load(&source, &["duration=0.2".into()]).unwrap();
    let mut rec = MemorySink::default();
    simulate(&s, 1, &mut rec).unwrap();
    let col = |n: &str| rec.columns.iter().position(|c| *c == n).unwrap();
    let width = rec.columns.len();
    let rows: Vec<&[f64]> = rec.data.chunks(width).collect();
    assert_eq!(rows.len(), 201);

    let ns = format!("/node_stamps_{}", std::process::id());
    let node = {
        let (s, o) = (
            s.clone(),
            NodeOptions {
                namespace: ns.clone(),
                domain: 0,
                input: Input::State,
                idle_timeout: Duration::from_secs(30),
            },
        );
        std::thread::spawn(move || run_node(&s, &o))
    };
    let mut bus = Bus::new(&ns, "a_vehicle", 0).unwrap();
    let mut end = bus.vehicle().unwrap();
    // 1.7e9 s, then every 20 ms plus 3 µs: no relation to T = 1 ms.
    let stamp = |k: usize| Time::from_ns(1_700_000_000_000_000_000 + k as u64 * 20_003_000);
    let state = |k: usize, r: &[f64]| VehicleState {
        header: Header {
            stamp: stamp(k),
            frame_id: "odom_ned".into(),
        },
        sample: 1000 + k as u64,
        x: r[col("x")],
        z: r[col("z")],
        theta: r[col("theta")],
        u: r[col("u")],
        w: r[col("w")],
        q: r[col("q")],
        hold_depth: f64::NAN,
        // A vertical-plane vehicle leaves the 6-DOF fields at 0 and the heading hold NaN.
        hold_heading: f64::NAN,
        ..VehicleState::default()
    };
    let mut answered = Vec::new();
    for (k, r) in rows.iter().enumerate() {
        // Every 7th state is sent twice; an answer to the first copy may come before the
        // second is sent, or after: both answers carry the same stamp and values.
        let copies = if k % 7 == 3 { 2 } else { 1 };
        for _ in 0..copies {
            publish(&end.state, state(k, r), "state").unwrap();
        }
        let give_up = Instant::now() + Duration::from_secs(30);
        let c = loop {
            let until = (Instant::now() + Duration::from_millis(200)).min(give_up);
            match end.commands.take_until(until).unwrap() {
                Some(c) if c.header.stamp == stamp(k) => break c,
                Some(_) => continue, // the second answer to an earlier repeat
                None if Instant::now() < give_up => {
                    publish(&end.state, state(k, r), "state").unwrap()
                }
                None => panic!("no answer to state {k}"),
            }
        };
        assert_eq!(c.sample, k as u64, "the node numbers its states from 0");
        let cmd = decode_command(&c).unwrap();
        assert_eq!(cmd.f_u.to_bits(), r[col("F_u")].to_bits(), "F_u at {k}");
        assert_eq!(cmd.f_q.to_bits(), r[col("F_q")].to_bits(), "F_q at {k}");
        answered.push(k);
    }
    let report = node.join().unwrap().expect("the node ends by itself");
    assert_eq!(report.steps, 201, "{report:?}");
    assert!(report.resends >= 201 / 7, "{report:?}");
    assert_eq!(answered.len(), 201);
}
