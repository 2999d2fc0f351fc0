//! The 6-DOF closed-loop step against the paper's 3-DOF step, side by side in one run
//! (SPEC §17 target: ≤ 3×).
//!
//! - `paper_3dof_step`: one sample of the `uncertain` scenario (§5.2: Controller 1, tanh
//!   path, perturbed plant, Eq. 35), controller step + plant rates, true uncertainties and
//!   one RK4 step, built here by hand with the same arithmetic as the scenario;
//! - `remus_6dof_step`: one sample of Controller 1 in 3-D on the helix of SPEC §17 with
//!   the 6-DOF REMUS 100 plant (15 states, propeller, stern plane, rudder), one RK4 step;
//! - `controller_3d_step`: Controller 1 in 3-D alone.
//!
//! After criterion, the two closed loops are also timed in alternation (A B A B …, 15
//! rounds of 100 000 samples each) and the median ratio printed: the figure the README
//! quotes, since it holds when the machine's speed drifts.
//!
//! `cargo bench -p auvpf-sim --bench six_dof`

use auvpf_core::allocation3d::SixDofActuatorParams;
use auvpf_core::controller::{Controller, EsoNtdBackstepping, EsoNtdParams};
use auvpf_core::controller3d::{Controller3d, EsoNtd3d, EsoNtd3dParams};
use auvpf_core::model::{Dynamics, VehicleParams};
use auvpf_core::path::TanhPath;
use auvpf_core::path3::Helix;
use auvpf_core::remus100_6dof::Remus100SixDof;
use auvpf_sim::disturbance::Disturbance;
use auvpf_sim::plant::{Plant, PlantState, SixDofPlant, SixDofPlantState, State};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::{Duration, Instant};

/// `uncertain`: Table 4, tanh path, the true plant perturbed as §5.2, Eq. (35) forces.
struct Paper {
    fresh: (EsoNtdBackstepping<TanhPath>, Plant, PlantState),
    ctrl: EsoNtdBackstepping<TanhPath>,
    plant: Plant,
    state: PlantState,
    nominal: Dynamics,
    k: u64,
}

impl Paper {
    fn new() -> Self {
        let nominal = VehicleParams::table2();
        let mut truth = nominal;
        (truth.m11, truth.m22, truth.m33) =
            (0.8 * nominal.m11, 0.8 * nominal.m22, 0.9 * nominal.m33);
        (truth.d11, truth.d33, truth.l) = (0.9 * nominal.d11, 0.7 * nominal.d33, 0.7 * nominal.l);
        let disturbance = Disturbance::Eq35 {
            nominal,
            plant: truth,
        };
        let ctrl = EsoNtdBackstepping::new(EsoNtdParams::table4(), TanhPath::paper(), 0.0).unwrap();
        let plant = Plant::new(truth, disturbance, 0.001, 1);
        let state = PlantState {
            vehicle: State {
                x: 2.0,
                z: 11.0,
                u: 1.5,
                ..State::default()
            },
            ..PlantState::default()
        };
        Self {
            fresh: (ctrl.clone(), plant.clone(), state),
            ctrl,
            plant,
            state,
            nominal: nominal.dynamics(),
            k: 0,
        }
    }

    #[inline]
    fn step(&mut self) -> f64 {
        let cmd = self.ctrl.step(&self.state.vehicle);
        let tel = *self.ctrl.telemetry();
        let step = self.plant.step(self.k, &self.state, &cmd, &self.nominal);
        self.state = step.next;
        self.k += 1;
        if self.k == 150_000 {
            (self.ctrl, self.plant, self.state) = self.fresh.clone();
            self.k = 0;
        }
        tel.z_e + step.uncertainty.d_u
    }
}

/// Controller 1 in 3-D on the helix with the 6-DOF REMUS 100, from the level trim.
struct SixDof {
    fresh: (EsoNtd3d<Helix>, SixDofPlantState),
    ctrl: EsoNtd3d<Helix>,
    plant: SixDofPlant,
    state: SixDofPlantState,
    k: u64,
}

impl SixDof {
    fn new() -> Self {
        let d = Remus100SixDof::PRESTERO.dynamics().unwrap();
        let trim = d.level_trim(1.5).unwrap();
        let ctrl = EsoNtd3d::new(EsoNtd3dParams::remus100(), Helix::remus(), 0.0).unwrap();
        let state = SixDofPlantState::at_trim(&trim, 10.0);
        Self {
            fresh: (ctrl.clone(), state),
            ctrl,
            plant: SixDofPlant::new(d, SixDofActuatorParams::REMUS100, 0.001, 1).unwrap(),
            state,
            k: 0,
        }
    }

    #[inline]
    fn step(&mut self) -> f64 {
        let cmd = self.ctrl.step(&self.state.vehicle);
        let tel = *self.ctrl.frame_signals();
        let step = self.plant.step(self.k, &self.state, &cmd.fins).unwrap();
        self.state = step.next;
        self.k += 1;
        if self.k == 377_000 {
            (self.ctrl, self.state) = self.fresh.clone();
            self.k = 0;
        }
        tel.y_e + tel.z_e + step.accel[0]
    }
}

/// Seconds per step of `n` steps of `f`.
fn time_steps(n: u32, mut f: impl FnMut() -> f64) -> f64 {
    let start = Instant::now();
    let mut acc = 0.0;
    for _ in 0..n {
        acc += f();
    }
    black_box(acc);
    start.elapsed().as_secs_f64() / f64::from(n)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn six_dof(c: &mut Criterion) {
    let (mut paper, mut six) = (Paper::new(), SixDof::new());
    c.bench_function("paper_3dof_step", |b| b.iter(|| paper.step()));
    c.bench_function("remus_6dof_step", |b| b.iter(|| six.step()));
    let mut ctrl = EsoNtd3d::new(EsoNtd3dParams::remus100(), Helix::remus(), 0.0).unwrap();
    let m = six.state.vehicle;
    c.bench_function("controller_3d_step", |b| {
        b.iter(|| ctrl.step(black_box(&m)))
    });

    let (mut a, mut b, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..15 {
        let t6 = time_steps(100_000, || six.step());
        let t3 = time_steps(100_000, || paper.step());
        a.push(t6);
        b.push(t3);
        ratios.push(t6 / t3);
    }
    println!(
        "alternating, 15 rounds of 100 000 samples: 6-DOF step {:.0} ns, 3-DOF step {:.0} ns, \
         median ratio {:.2} (min {:.2}, max {:.2}); target <= 3",
        1e9 * median(a),
        1e9 * median(b),
        median(ratios.clone()),
        ratios.iter().cloned().fold(f64::INFINITY, f64::min),
        ratios.iter().cloned().fold(0.0, f64::max),
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    targets = six_dof
}
criterion_main!(benches);
