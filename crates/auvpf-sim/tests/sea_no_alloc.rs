//! The per-sample calls of the Part II models (current, waves, sensors, actuators)
//! perform zero heap allocations: checked with a counting allocator, as the core's
//! `tests/no_alloc.rs` does for a controller step.

use auvpf_core::state::{Command, State};
use auvpf_sim::actuators::{ActuatorLag, Actuators, ActuatorsConfig};
use auvpf_sim::ocean::{Current, CurrentParams, HullGeometry, WaveField, WaveParams};
use auvpf_sim::sensors::{SensorPreset, Sensors, SensorsConfig};
#[global_allocator]
static GLOBAL: auvpf_testkit::alloc::Counting = auvpf_testkit::alloc::Counting;

use auvpf_testkit::alloc::thread_allocations;

#[test]
fn per_sample_calls_do_not_allocate() {
    let t = 0.001;
    let mut current = Current::new(
        &CurrentParams {
            speed: 0.5,
            gm_sd: 0.05,
            ..Default::default()
        },
        t,
    )
    .unwrap();
    let waves = WaveParams {
        hs: 2.0,
        tp: 8.0,
        components: 50,
        ..Default::default()
    };
    let mut field = WaveField::new(&waves, &HullGeometry::paper(), t).unwrap();
    let mut sensors = Sensors::new(&SensorsConfig::preset(SensorPreset::Typical), t).unwrap();
    let lag = ActuatorLag {
        tau: 0.1,
        rate_limit: 500.0,
    };
    let actuators = Actuators::new(&ActuatorsConfig { f_u: lag, f_q: lag }, t).unwrap();
    let before = thread_allocations();
    let mut acc = 0.0;
    for k in 0..20_000u64 {
        let s = State {
            x: 2.0 + 0.002 * k as f64,
            z: 10.0 + 0.1 * (k as f64 * 1e-3).sin(),
            theta: 0.01,
            u: 2.0,
            w: 0.0,
            q: 0.0,
        };
        let trig = s.theta.sin_cos();
        let flow = current.sample();
        let (uc, wc) = flow.body(trig);
        let loads = field.loads(k, s.x, s.z).to_body(trig);
        let m = sensors.measure(k, &s);
        let cmd = Command::forces(100.0, -20.0);
        let (a, b) = actuators.rates((0.0, 0.0), &cmd);
        let applied = actuators.applied((1.0, 2.0), &cmd);
        acc += uc + wc + loads.x + loads.z + loads.m + m.u + a + b + applied.f_u;
    }
    assert!(acc.is_finite());
    assert_eq!(
        thread_allocations() - before,
        0,
        "the per-sample calls allocated"
    );
}
