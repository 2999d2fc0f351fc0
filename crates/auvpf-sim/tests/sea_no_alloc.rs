//! The per-sample calls of the Part II and §14 models (current and its profile, wave
//! loads and kinematics, long- and short-crested, the diffraction force, the emerged
//! volume, sensors with a pressure cell, actuators) perform zero heap allocations: checked with a counting allocator, as the core's
//! `tests/no_alloc.rs` does for a controller step.
#![allow(unsafe_code)] // GlobalAlloc is an unsafe trait; this file only forwards to System.

use auvpf_core::state::{Command, State};
use auvpf_sim::actuators::{ActuatorLag, Actuators, ActuatorsConfig};
use auvpf_sim::ocean::kinematics::diffraction;
use auvpf_sim::ocean::surface::emergence;
use auvpf_sim::ocean::{
    Current, CurrentParams, CurrentProfile, HullGeometry, WaveField, WaveParams,
};
use auvpf_sim::sensors::{SensorPreset, Sensors, SensorsConfig};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// Counts the allocations of the current thread only (the harness's own threads
/// allocate too).
struct Counting;

thread_local! {
    static THREAD_ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count_one() {
    let _ = THREAD_ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

fn thread_allocations() -> usize {
    THREAD_ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count_one();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count_one();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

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
    // SPEC §14: a spread sea's kinematics, a power-profile current, a pressure cell.
    let spread = WaveParams {
        spreading: 2.0,
        ..waves
    };
    let mut spread_field = WaveField::new(&spread, &HullGeometry::remus100(), t).unwrap();
    let mut profiled = Current::new(
        &CurrentParams {
            speed: 0.5,
            gm_sd: 0.05,
            profile: CurrentProfile::Power,
            direction: 0.3,
            ..Default::default()
        },
        t,
    )
    .unwrap();
    let mut pressure = Sensors::new(&SensorsConfig::preset(SensorPreset::Typical), t)
        .unwrap()
        .in_waves(true);
    let added_mass = [[0.93, 0.0, 0.0], [0.0, 35.5, 1.93], [0.0, 1.93, 4.88]];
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
        let full = field.sample(k, [s.x, 0.0, s.z]);
        let oblique = spread_field.sample(k, [s.x, 0.1 * s.x, s.z]);
        let (dx, dz, dm) = diffraction(&added_mass, &oblique.kinematics, trig);
        let flow = profiled.sample_at(s.z).velocity();
        let reading = pressure.measure_with_head(k, &s, full.kinematics.pressure_head);
        let (bx, bz, bm) = emergence((0.8, 0.095), s.z - 9.95, trig).lost_buoyancy(308.0, trig);
        acc += full.kinematics.velocity[2] + dx + dz + dm + flow[0] + reading.z + bx + bz + bm;
    }
    assert!(acc.is_finite());
    assert_eq!(
        thread_allocations() - before,
        0,
        "the per-sample calls allocated"
    );
}
