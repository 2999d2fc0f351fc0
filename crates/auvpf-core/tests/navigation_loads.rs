//! The navigator's load states (feature `waves`, `LoadModel`): the wave-frequency
//! accelerations a_u, a_w, a_q as narrow-band states, learned between DVL pings.

use auvpf_core::model::VehicleParams;
use auvpf_core::navigation::{
    Channel, Entry, LoadModel, Navigator, NavigatorParams, Reading, StateIndex, WaveMode,
};
use auvpf_core::state::{BodyState, State};

/// A deterministic draw of N(0, 1) (xorshift, Box–Muller).
struct Normal(u64);

impl Normal {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    fn draw(&mut self) -> f64 {
        let (a, b) = (self.uniform(), self.uniform());
        (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
    }
}

const OMEGA: f64 = 0.9;
/// The injected accelerations' amplitudes (m/s², m/s², rad/s²) and phases (rad).
const AMPLITUDE: [f64; 3] = [0.15, 0.2, 0.1];
const PHASE: [f64; 3] = [0.0, 1.0, 2.0];

/// What one run measured over 20 s ≤ t < 60 s: RMS errors of the filter's (u, w, q)
/// and of its total acceleration estimate d_i + a_i against the injected one, and the
/// injected one's RMS.
struct Errors {
    velocity: [f64; 3],
    accel: [f64; 3],
    injected: [f64; 3],
}

/// Table 2's vehicle (the filter's own nominal model, so that the only model error is
/// the injected one) at 1.5 m/s with its steady surge force, under injected wave
/// accelerations A_i sin(ω t + φ_i) at ω = 0.9 rad/s, read by a DVL at 7 Hz 0.1 s late
/// (u, w: 7.5 mm/s), an AHRS at 50 Hz (θ 0.2°, q 0.05°/s) and a depth cell at 10 Hz
/// (1 cm), every reading with its noise; the filter with the load model `loads`.
fn run(loads: LoadModel, seed: u64) -> Errors {
    let mut p = NavigatorParams::typical();
    p.filter.loads = loads;
    let noise = p.filter.noise;
    let vehicle: VehicleParams = p.vehicle;
    let dynamics = vehicle.dynamics();
    let mut history = vec![Entry::EMPTY; 128];
    let mut nav = Navigator::new(p, &mut history[..]).unwrap();
    let mut rng = Normal(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
    let t = 0.001;
    let mut s = State {
        x: 0.0,
        z: 10.0,
        theta: 0.0,
        u: 1.5,
        w: 0.0,
        q: 0.0,
    };
    let body = |s: &State| BodyState {
        theta: s.theta,
        u: s.u,
        w: s.w,
        q: s.q,
    };
    // The surge force that holds 1.5 m/s level.
    let f_u = -dynamics.accel(&body(&s), 0.0, 0.0).u * vehicle.m11;
    nav.reset(&s).unwrap();
    let mut past: Vec<State> = Vec::new();
    let (mut se_v, mut se_a, mut ss_a, mut n) = ([0.0; 3], [0.0; 3], [0.0; 3], 0.0);
    for k in 0..60_000u64 {
        past.push(s);
        let time = k as f64 * t;
        if k % 143 == 142 && k >= 100 {
            let then = past[(k - 100) as usize];
            for (c, v, sd) in [(Channel::U, then.u, noise.u), (Channel::W, then.w, noise.w)] {
                let value = v + sd * rng.draw();
                nav.update(Reading {
                    channel: c,
                    value,
                    age: 100,
                })
                .unwrap();
            }
        }
        if k % 20 == 0 {
            let theta = s.theta + noise.theta * rng.draw();
            let q = s.q + noise.q * rng.draw();
            nav.update(Reading {
                channel: Channel::Theta,
                value: theta,
                age: 0,
            })
            .unwrap();
            nav.update(Reading {
                channel: Channel::Q,
                value: q,
                age: 0,
            })
            .unwrap();
        }
        if k % 100 == 0 {
            let z = s.z + noise.z * rng.draw();
            nav.update(Reading {
                channel: Channel::Z,
                value: z,
                age: 0,
            })
            .unwrap();
        }
        let injected: [f64; 3] =
            core::array::from_fn(|i| AMPLITUDE[i] * (OMEGA * time + PHASE[i]).sin());
        nav.estimate();
        if time >= 20.0 {
            let x = nav.telemetry().state;
            let (truth, filter) = (s.values(), nav.filter_estimate().values());
            let disturbance = [StateIndex::DU, StateIndex::DW, StateIndex::DQ];
            let loads_at = [StateIndex::AU, StateIndex::AW, StateIndex::AQ];
            for i in 0..3 {
                se_v[i] += (filter[3 + i] - truth[3 + i]).powi(2);
                let accel = x[disturbance[i] as usize] + x[loads_at[i] as usize];
                se_a[i] += (accel - injected[i]).powi(2);
                ss_a[i] += injected[i] * injected[i];
            }
            n += 1.0;
        }
        nav.step(f_u, 0.0).unwrap();
        let a = dynamics.accel(&body(&s), f_u, 0.0);
        let (xd, zd) = auvpf_core::model::kinematics(s.theta, s.u, s.w);
        s = State {
            x: s.x + t * xd,
            z: s.z + t * zd,
            theta: s.theta + t * s.q,
            u: s.u + t * (a.u + injected[0]),
            w: s.w + t * (a.w + injected[1]),
            q: s.q + t * (a.q + injected[2]),
        };
    }
    Errors {
        velocity: se_v.map(|v| (v / n).sqrt()),
        accel: se_a.map(|v| (v / n).sqrt()),
        injected: ss_a.map(|v| (v / n).sqrt()),
    }
}

fn on() -> LoadModel {
    LoadModel {
        mode: WaveMode::On,
        omega: OMEGA,
        u: AMPLITUDE[0] / 2f64.sqrt(),
        w: AMPLITUDE[1] / 2f64.sqrt(),
        q: AMPLITUDE[2] / 2f64.sqrt(),
        ..LoadModel::OFF
    }
}

/// With the load states the filter learns the injected wave accelerations better: its
/// total acceleration estimate d_i + a_i errs at least 5 % less than without them (random-walk
/// disturbances only; measured 0.87–0.90 on u over seeds 1–3) on u, w and q, and within 45 % RMS of the injected one (measured,
/// seed 1: 0.040 against 0.046 without on u, 0.043 against 0.053 on w, 0.0070 against
/// 0.0136 on q; injected 0.105, 0.142, 0.072). Its velocity estimates barely change
/// (u 0.0118 against 0.0120 m/s, w 0.0123 against 0.0130): they are limited by the
/// DVL's noise and the velocities' process noise, not by the acceleration model.
#[test]
fn load_states_learn_an_injected_wave_acceleration() {
    for seed in 1..=3 {
        let with = run(on(), seed);
        let without = run(LoadModel::OFF, seed);
        let msg = format!(
            "seed {seed}: velocity RMS {:?} with, {:?} without; acceleration RMS {:?} \
             with, {:?} without, injected {:?}",
            with.velocity, without.velocity, with.accel, without.accel, with.injected
        );
        println!("{msg}");
        for i in 0..3 {
            assert!(with.accel[i] < 0.45 * with.injected[i], "{msg}");
            assert!(with.accel[i] < 0.95 * without.accel[i], "{msg}");
            assert!(with.velocity[i] < 1.05 * without.velocity[i], "{msg}");
        }
    }
}

/// The load states' own statistics are the model's: with no readings their covariance
/// stays at the stationary diag(σ², ω₀²σ²) within 0.5 % over 300 s (forward Euler at
/// T = 1 ms is off by O(ω₀T)).
#[test]
fn predicted_load_states_have_their_stationary_variance() {
    let model = on();
    let mut p = NavigatorParams::typical();
    p.filter.loads = model;
    let mut history = vec![Entry::EMPTY; 4];
    let mut nav = Navigator::new(p, &mut history[..]).unwrap();
    nav.reset(&State {
        z: 10.0,
        ..State::default()
    })
    .unwrap();
    let sd = model.sd();
    for k in 0..300_000 {
        nav.step(0.0, 0.0).unwrap();
        if k % 10_000 == 0 {
            let c = nav.covariance();
            for (i, (a, d)) in [
                (StateIndex::AU, StateIndex::AUDot),
                (StateIndex::AW, StateIndex::AWDot),
                (StateIndex::AQ, StateIndex::AQDot),
            ]
            .into_iter()
            .enumerate()
            {
                let (a, d) = (a as usize, d as usize);
                let (va, vd) = (sd[i] * sd[i], OMEGA * OMEGA * sd[i] * sd[i]);
                assert!((c[a][a] / va - 1.0).abs() < 5e-3, "{k}: {}", c[a][a]);
                assert!((c[d][d] / vd - 1.0).abs() < 5e-3, "{k}: {}", c[d][d]);
            }
        }
    }
}

/// Bad keys are refused naming the key.
#[test]
fn load_keys_are_checked() {
    let bad = |m: LoadModel| {
        let mut p = NavigatorParams::typical();
        p.filter.loads = m;
        p.validate().unwrap_err().key
    };
    assert_eq!(
        bad(LoadModel { omega: 0.0, ..on() }),
        "navigation.loads.omega"
    );
    assert_eq!(
        bad(LoadModel {
            damping: 0.0,
            ..on()
        }),
        "navigation.loads.damping"
    );
    assert_eq!(
        bad(LoadModel {
            damping: 1.5,
            ..on()
        }),
        "navigation.loads.damping"
    );
    assert_eq!(bad(LoadModel { w: -1.0, ..on() }), "navigation.loads.w");
    assert_eq!(
        bad(LoadModel {
            q: f64::NAN,
            ..on()
        }),
        "navigation.loads.q"
    );
    assert_eq!(
        bad(LoadModel {
            mode: WaveMode::Auto,
            ..on()
        }),
        "navigation.loads.mode"
    );
}
