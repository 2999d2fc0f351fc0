//! Closed-loop benchmarks of the `uncertain` scenario (§5.2: Controller 1, tanh path,
//! perturbed plant, Eq. 35 disturbance, T = 1 ms, 150 000 samples).
//!
//! - `closed_loop_step`: one sample as `run::simulate_with` does it (controller step,
//!   plant rates and true uncertainties at t_k, one RK4 step), without metrics/recording;
//!   `closed_loop_step_remus100` the same for `remus-tanh` on the REMUS 100;
//!   `closed_loop_step_ocean` for `ocean` (every sea model on, SPEC §11 and §14) and
//!   `closed_loop_step_ocean_loads_only` for it with §11's loads-only waves.
//! - `uncertain_null_sink`: the whole scenario through `run::simulate`, nothing recorded.
//! - `uncertain_csv_every_1000`: the same, CSV (every 1000th sample) into `io::sink()`:
//!   `auvpf run uncertain --every 1000` without the file system.
//! - `uncertain_fused`: the same arithmetic as one flat loop (`support/fused.rs`), the
//!   yardstick for the abstraction overhead.
//!
//! `cargo bench -p auvpf-sim --bench closed_loop`

// The floors' shared parts that only the 3-D and REMUS floors use are unused here.
#[allow(dead_code)]
#[path = "support/fused.rs"]
mod fused;

use auvpf_core::controller::Controller;
use auvpf_core::model::Dynamics;
use auvpf_sim::build::{self, AnyController};
use auvpf_sim::plant::{Plant, PlantState};
use auvpf_sim::recorder::{CsvSink, NullSink};
use auvpf_sim::sensors::Sensors;
use auvpf_sim::{builtin, run, Scenario};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::Duration;

fn builtin_scenario(name: &str) -> Scenario {
    let source = builtin::resolve(name).unwrap();
    Scenario::load(&source, &[]).unwrap().0
}

fn uncertain() -> Scenario {
    builtin_scenario("uncertain")
}

/// The per-sample work of `run::simulate_with`, restarted after the last sample.
struct ClosedLoop {
    scenario: Scenario,
    nominal: Dynamics,
    fresh: (AnyController, Plant, PlantState),
    ctrl: AnyController,
    plant: Plant,
    state: PlantState,
    /// `None` for ideal sensors: the controller then reads the true state, as `simulate` does.
    sensors: Option<Sensors>,
    k: u64,
}

impl ClosedLoop {
    fn new(s: &Scenario) -> Self {
        let fresh = (
            build::controller(s).unwrap(),
            build::plant(s).unwrap(),
            build::initial_state(s),
        );
        Self {
            scenario: s.clone(),
            nominal: s.vehicle.model().dynamics(),
            ctrl: fresh.0.clone(),
            plant: fresh.1.clone(),
            state: fresh.2,
            sensors: Some(build::sensors(s).unwrap()).filter(|m| !m.is_ideal()),
            fresh,
            k: 0,
        }
    }

    fn step(&mut self) -> f64 {
        let s = &self.scenario;
        let cmd = match &mut self.sensors {
            Some(m) if m.reads_pressure() => {
                let head = self.plant.pressure_head(self.k, &self.state.vehicle);
                self.ctrl
                    .step(&m.measure_with_head(self.k, &self.state.vehicle, head))
            }
            Some(m) => self.ctrl.step(&m.measure(self.k, &self.state.vehicle)),
            None => self.ctrl.step(&self.state.vehicle),
        }
        .unwrap_or_default();
        let tel = *self.ctrl.telemetry();
        let step = self.plant.step(self.k, &self.state, &cmd, &self.nominal);
        let d = step.uncertainty;
        self.state = step.next;
        self.k += 1;
        if self.k == s.steps() {
            self.k = 0;
            self.ctrl = self.fresh.0.clone();
            self.plant = self.fresh.1.clone();
            self.state = self.fresh.2;
        }
        tel.z_e + d.d_u
    }
}

fn closed_loop(c: &mut Criterion) {
    let s = uncertain();
    let mut cl = ClosedLoop::new(&s);
    c.bench_function("closed_loop_step", |b| b.iter(|| cl.step()));
    // The same on the REMUS 100 (8 plant states, the allocation, M⁻¹τ).
    let mut remus = ClosedLoop::new(&builtin_scenario("remus-tanh"));
    c.bench_function("closed_loop_step_remus100", |b| b.iter(|| remus.step()));
    // Everything of SPEC §11 and §14 on (`ocean`: current with gusts, 20-component waves
    // with their orbital motion and diffraction force, typical sensors with a pressure
    // depth cell, force lags): the same loop, the controller fed by the sensors.
    let mut sea = ClosedLoop::new(&builtin_scenario("ocean"));
    c.bench_function("closed_loop_step_ocean", |b| b.iter(|| sea.step()));
    // `ocean` with SPEC §11's loads-only waves and a geometric depth cell (before §14).
    let loads_only = [
        "ocean.waves.kinematics=false".to_string(),
        "sensors.z.kind=ideal".to_string(),
    ];
    let ocean11 = Scenario::load(&builtin::resolve("ocean").unwrap(), &loads_only)
        .unwrap()
        .0;
    let mut sea11 = ClosedLoop::new(&ocean11);
    c.bench_function("closed_loop_step_ocean_loads_only", |b| {
        b.iter(|| sea11.step())
    });

    let mut g = c.benchmark_group("uncertain_150k_steps");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(4));
    g.bench_function("simulate_null_sink", |b| {
        b.iter(|| run::simulate(black_box(&s), 1000, &mut NullSink).unwrap())
    });
    g.bench_function("simulate_csv_every_1000", |b| {
        b.iter(|| {
            let mut sink = CsvSink::new(std::io::sink());
            run::simulate(black_box(&s), 1000, &mut sink).unwrap()
        })
    });
    // Same arithmetic, checked here (and in tests/fused_loop.rs) against `simulate`.
    let reference = run::simulate(&s, 1000, &mut NullSink).unwrap().metrics;
    assert_eq!(
        fused::run(&s).metrics,
        reference,
        "the fused loop disagrees with simulate"
    );
    g.bench_function("fused_loop", |b| b.iter(|| fused::run(black_box(&s))));
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    targets = closed_loop
}
criterion_main!(benches);
