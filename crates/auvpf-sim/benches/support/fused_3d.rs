//! The `remus-helix` scenario (SPEC §17) as one flat loop, the 3-D kind's floor:
//! Controller 1 in 3-D on the helix, the 15-state 6-DOF REMUS 100 (η, ν, the propeller,
//! stern planes and rudder) integrated by RK4 in calm water, and every metric.
//!
//! Unlike `fused.rs` and `fused_remus.rs` it does not write Controller 1 out by hand:
//! the 3-D law is already the core's pure functions in one `PathFollower3d::step` (no
//! measurement contract; the guidance, the law and the allocation inlined), so the
//! floor steps that type itself, on the concrete `Helix` rather than through the
//! registries' `AnyController3d` and `AnyPath3`. What the ratio of `simulate` to this
//! loop measures is the simulator's frame around the controller: the registries'
//! dispatch, `World3d` (the sea, sensor, fault, supervisor and navigator switches, the
//! free surface), the plant's checks and state conversions, and the metrics'
//! generality; not the layout of the controller's own code, which both run.
//!
//! The plant's rates are the core's functions (`euler::kinematics`,
//! `Remus100SixDofDynamics::accel`, `SixDofActuatorParams::rates`) in the order the
//! simulator's calm-water plant calls them, so both give the same bits
//! (`tests/fused_loop.rs`).

use super::fused::{FloorMetrics, FloorSample, FusedOutcome, Signal};
use auvpf_core::controller3d::{Controller3d, EsoNtd3d, Fins};
use auvpf_core::euler::{kinematics, EulerTrig};
use auvpf_core::math::wrap_angle;
use auvpf_core::path3::Helix;
use auvpf_sim::controllers::AnyController3d;
use auvpf_sim::metrics::Metrics3d;
use auvpf_sim::paths::AnyPath3;
use auvpf_sim::{three_d, Scenario};

/// The 3-D metrics beyond the vertical plane's (`metrics::Metrics3d`): the 3-D
/// cross-track distance, y_e, χ_e − χ_LOS and roll, and the rudder's share at its limit.
#[derive(Debug, Clone, Copy, Default)]
struct Floor3dMetrics {
    signals: [Signal; 4],
    rudder_at_limit: u64,
}

/// Runs the scenario `s`, which must be `remus-helix` with `--set` changes of numbers
/// only (the 6-DOF REMUS 100, Controller 1, a helix, calm water, no disturbance, ideal
/// sensors, no faults, supervisor or navigator). The outcome's state is the vertical
/// plane's (x, z, θ, u, w, q); the 15 final states (η, ν, n, δ_s, δ_r) come beside it.
pub fn run(s: &Scenario) -> (FusedOutcome, [f64; 15]) {
    let AnyPath3::Helix(helix) = three_d::path(s).expect("a valid path") else {
        panic!("the 3-D floor follows the helix");
    };
    let built = s
        .controller
        .kind
        .build3d(
            three_d::common_params(s).expect("a valid 3-D scenario"),
            &s.controller,
            helix,
            s.initial.omega,
        )
        .expect("valid controller parameters");
    let mut ctrl: EsoNtd3d<Helix> = match built {
        AnyController3d::EsoNtdBackstepping(c) => c,
        _ => panic!("the 3-D floor runs Controller 1 (eso-ntd-backstepping)"),
    };
    let plant = three_d::plant(s).expect("a valid 6-DOF plant");
    let (dynamics, act) = (plant.dynamics(), plant.actuators());
    let (n_max, delta_max) = (act.stern().n_max, act.stern().delta_max);
    let rudder_max = act.rudder().delta_max;
    let u_d = s.controller.gains.u_d;
    let dt = s.sample_time;
    let n = s.steps();
    assert_eq!(
        s.rk4_substeps, 1,
        "the 3-D floor does one RK4 step per sample"
    );
    // RK4's step and its fractions as the plant works them out (`rk4::StepSize`).
    let h = dt / f64::from(s.rk4_substeps);
    let (half, sixth) = (h / 2.0, h / 6.0);
    let mut metrics = FloorMetrics::new(dt, s.steady_after);
    let mut three = Floor3dMetrics::default();

    let start = three_d::initial_state(s);
    let (v, a) = (start.vehicle.values(), start.fins.values());
    let mut y: [f64; 15] = core::array::from_fn(|i| if i < 12 { v[i] } else { a[i - 12] });

    for k in 0..=n {
        let t = k as f64 * dt;
        let m = auvpf_core::state3d::State3d::from_values(core::array::from_fn(|i| y[i]));
        let cmd = ctrl.step(&m);
        let f = ctrl.frame_signals();
        let steady = t >= s.steady_after;
        let fin_at_limit = cmd.fins.delta_s.abs() >= delta_max;
        metrics.push(&FloorSample {
            t,
            z_e: f.z_e,
            x_e: f.x_e,
            v_e_los: wrap_angle(f.v_e - f.v_los),
            u_err: m.u - u_d,
            applied: (f.f_u, f.f_q),
            saturated: (cmd.fins.n.abs() >= n_max, fin_at_limit),
            eso_error: None,
        });
        metrics.push_fin(fin_at_limit, y[13]);
        let chi_e_los = wrap_angle(f.chi_e - f.chi_los);
        let cross_track = auvpf_sim::elementary::hypot(f.y_e, f.z_e);
        for (acc, e) in three
            .signals
            .iter_mut()
            .zip([cross_track, f.y_e, chi_e_los, m.phi])
        {
            acc.push(e, steady);
        }
        three.rudder_at_limit += u64::from(cmd.fins.delta_r.abs() >= rudder_max);
        if k == n {
            break;
        }

        // --- RK4 step of the 6-DOF plant, actuator commands held (SPEC §17) ---
        let held = cmd.fins;
        let deriv = |y: &[f64; 15]| -> [f64; 15] {
            let trig = EulerTrig::new(y[3], y[4], y[5]);
            let nu: [f64; 6] = core::array::from_fn(|i| y[6 + i]);
            let fins = Fins {
                n: y[12],
                delta_s: y[13],
                delta_r: y[14],
            };
            let eta_dot = kinematics(&trig, &nu);
            let nu_dot = dynamics.accel(&nu, &trig, &fins);
            let a_dot = act.rates(&fins, &held);
            core::array::from_fn(|i| match i {
                0..6 => eta_dot[i],
                6..12 => nu_dot[i - 6],
                _ => a_dot[i - 12],
            })
        };
        let stage =
            |kk: &[f64; 15], c: f64| -> [f64; 15] { core::array::from_fn(|j| y[j] + c * kk[j]) };
        let k1s = deriv(&y);
        let k2s = deriv(&stage(&k1s, half));
        let k3s = deriv(&stage(&k2s, half));
        let k4s = deriv(&stage(&k3s, h));
        y = core::array::from_fn(|j| {
            y[j] + sixth * (k1s[j] + 2.0 * k2s[j] + 2.0 * k3s[j] + k4s[j])
        });
    }
    let mut out = metrics.finish([y[0], y[2], y[4], y[6], y[8], y[10]]);
    let (n, steady_n) = (out.samples, metrics.steady_samples());
    let signal = |i: usize| three.signals[i].finish(dt, n, steady_n);
    out.metrics.three_d = Some(Metrics3d {
        cross_track: signal(0),
        y_e: signal(1),
        chi_e_los: signal(2),
        roll: signal(3),
        saturation_delta_r: three.rudder_at_limit as f64 / n.max(1) as f64,
    });
    (out, y)
}
