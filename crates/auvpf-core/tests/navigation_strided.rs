//! A strided history (a checkpoint every `stride` samples) gives the plain history's
//! estimate bit for bit: the prior of a sample is a deterministic function of the last
//! checkpoint before it, the inputs and the accepted readings between, so going back
//! further and re-propagating changes nothing. Also its age limit.

use auvpf_core::navigation::{
    Channel, Checkpoint, Entry, NavError, Navigator, NavigatorParams, Reading, Sample, Strided,
};
use auvpf_core::state::State;

const START: State = State {
    x: 2.0,
    z: 11.0,
    theta: 0.0,
    u: 1.5,
    w: 0.0,
    q: 0.0,
};

/// xorshift64*: uniform in (−1, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
        2.0 * u - 1.0
    }
}

/// The readings arriving at sample `k`: the typical rates, a DVL 100 samples late, a
/// position fix 37 samples late, noise, and now and then a depth spike the gate
/// rejects (and, repeated, re-acquires).
fn readings(k: u64, rng: &mut Rng, out: &mut Vec<Reading>) {
    out.clear();
    let t = k as f64 * 1e-3;
    let truth = [
        2.0 + 1.5 * t,
        11.0 + 0.2 * (0.3 * t).sin(),
        0.01,
        1.5,
        0.02,
        0.0,
    ];
    let mut push = |channel: Channel, age: u32, sd: f64| {
        let spike = if channel == Channel::Z && (k / 1000) % 7 == 3 {
            2.0
        } else {
            0.0
        };
        out.push(Reading {
            channel,
            value: truth[channel as usize] + sd * rng.next() + spike,
            age,
        });
    };
    if k.is_multiple_of(20) {
        push(Channel::Theta, 0, 0.0035);
        push(Channel::Q, 0, 0.0009);
    }
    if k % 100 == 7 {
        push(Channel::Z, 0, 0.01);
    }
    if k % 143 == 100 && k > 200 {
        push(Channel::U, 100, 0.0075);
        push(Channel::W, 100, 0.0075);
    }
    if k % 250 == 60 {
        push(Channel::X, 37, 0.5);
    }
}

fn run<H: auvpf_core::navigation::History>(nav: &mut Navigator<H>) -> Vec<[u64; 7]> {
    nav.reset(&START).unwrap();
    let mut rng = Rng(0x1234_5678_9abc_def1);
    let mut batch = Vec::new();
    let mut trace = Vec::new();
    for k in 1..12_000u64 {
        readings(k, &mut rng, &mut batch);
        for r in &batch {
            nav.update(*r).unwrap();
        }
        let e = nav.estimate().values();
        let rejected: u64 = nav.telemetry().channels.iter().map(|c| c.rejected).sum();
        let mut row = [rejected; 7];
        for (r, v) in row.iter_mut().zip(e) {
            *r = v.to_bits();
        }
        trace.push(row);
        // A simple feedback, so the inputs depend on the estimate.
        nav.step(100.0 * (1.5 - e[3]), -20.0 * e[2]).unwrap();
    }
    trace
}

#[test]
fn strided_history_is_bit_identical() {
    let mut plain = Navigator::new(NavigatorParams::typical(), vec![Entry::EMPTY; 101]).unwrap();
    let reference = run(&mut plain);
    let rejected = reference.last().unwrap()[6];
    assert!(rejected > 0, "the run exercises the gate");
    for (samples, checkpoints) in [(110, 11), (120, 6), (101, 101), (200, 4)] {
        let h = Strided::new(
            vec![Sample::EMPTY; samples],
            vec![Checkpoint::EMPTY; checkpoints],
        )
        .unwrap();
        let mut nav = Navigator::new(NavigatorParams::typical(), h).unwrap();
        assert!(nav.max_age() >= 100);
        let trace = run(&mut nav);
        for (k, (a, b)) in reference.iter().zip(&trace).enumerate() {
            assert_eq!(a, b, "{samples}/{checkpoints}: sample {k} differs");
        }
        assert_eq!(plain.telemetry(), nav.telemetry());
        assert_eq!(plain.covariance(), nav.covariance());
    }
}

/// The oldest reading a strided history fuses is that of its oldest checkpoint: after
/// the ring is full, exactly `max_age` = samples − stride at worst; an older one is
/// refused as `TooOld` with the age it could take.
#[test]
fn strided_history_refuses_what_it_cannot_reach() {
    let h = Strided::new(vec![Sample::EMPTY; 30], vec![Checkpoint::EMPTY; 3]).unwrap();
    let mut nav = Navigator::new(NavigatorParams::typical(), h).unwrap();
    assert_eq!(nav.max_age(), 20);
    nav.reset(&START).unwrap();
    for _ in 0..45 {
        nav.step(0.0, 0.0).unwrap();
    }
    // Sample 45: ring entry 15; the oldest held sample is 16 (age 29, entry 16), the
    // oldest held checkpoint sample 20 (age 25).
    let r = |age| Reading {
        channel: Channel::Z,
        value: 11.0,
        age,
    };
    assert_eq!(
        nav.update(r(26)),
        Err(NavError::TooOld {
            age: 26,
            available: 25
        })
    );
    assert_eq!(nav.update(r(25)), Ok(()));
    assert_eq!(nav.telemetry().channels[Channel::Z as usize].dropped, 1);
    for _ in 0..5 {
        nav.step(0.0, 0.0).unwrap();
    }
    // Sample 50, entry 20 is a checkpoint: the oldest held checkpoint is sample 30.
    assert_eq!(
        nav.update(r(21)),
        Err(NavError::TooOld {
            age: 21,
            available: 20
        })
    );
}

#[test]
fn strided_shapes_are_checked() {
    for (s, c) in [(0, 1), (10, 0), (10, 3)] {
        let e = Strided::new(vec![Sample::EMPTY; s], vec![Checkpoint::EMPTY; c]).unwrap_err();
        assert_eq!(e.key, "navigation.history");
    }
}
