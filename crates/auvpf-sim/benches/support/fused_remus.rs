//! The `remus-tanh` scenario (SPEC §10) written as one flat loop, the REMUS 100's floor
//! as `fused.rs` is the paper vehicle's: Controller 1 (Eq. 20, tanh path, LOS, ESOs,
//! NTD) through the propeller and stern-plane allocation, and the 8-state REMUS plant
//! (Prestero's coupled model, the propeller's and the fin's lags) integrated by RK4.
//!
//! No enums, traits, dispatch, telemetry or contract (its few plain structs, `Law` and
//! its sample, are inlined into the loop's locals): only the arithmetic that
//! `auvpf_sim::run::simulate` does for this scenario, in the same order, so that both
//! give the same bits (`tests/fused_loop.rs`). Controller 1 is `fused.rs`'s [`Law`],
//! with the REMUS nominal model; the vehicle's own physics are called where the core
//! defines them once (`Remus100Dynamics::accel`, `FinPropeller::allocate`, the actuator
//! rates): pure functions the compiler inlines, the same arithmetic without the frame.
//! What the frame adds on top (the controller's trait and registry dispatch, the
//! measurement contract, the stepper's switches, the metrics' overflow-safe generality;
//! the floor computes every metric too, as plain sums) is what the ratio of
//! `simulate` to this loop measures (`examples/floor.rs`, `scripts/perf-vs.sh`).

use super::fused::{FloorMetrics, FloorSample, FusedOutcome, Law};
use auvpf_core::remus100::Remus100;
use auvpf_core::saturation::clip;
use auvpf_core::state::BodyState;
use auvpf_sim::vehicles::registry::VehicleConfig;
use auvpf_sim::Scenario;

/// Runs the scenario `s`, which must be `remus-tanh` with `--set` changes of numbers only
/// (REMUS 100 with its actuators, Controller 1, tanh path, no disturbance, calm sea,
/// ideal sensors, one RK4 step per sample). The outcome's `eso_rms` are Controller 1's
/// estimation errors for t ≥ 5 s, as `simulate` reports them.
pub fn run(s: &Scenario) -> FusedOutcome {
    assert_eq!(
        s.rk4_substeps, 1,
        "the fused loop does one RK4 step per sample"
    );
    assert!(
        matches!(s.vehicle, VehicleConfig::Remus100(_)),
        "the REMUS floor runs the REMUS 100 in the vertical plane"
    );
    let allocation = s
        .vehicle
        .allocation()
        .expect("a valid REMUS 100")
        .expect("the REMUS 100 has an allocation");
    let act = *s.vehicle.actuators().expect("the REMUS 100 has actuators");
    let coefficients: Remus100 = s
        .plant
        .scale
        .apply_checked(&Remus100::PRESTERO, |_| Ok(()))
        .expect("valid plant scales");
    let plant = coefficients.dynamics().expect("an invertible mass matrix");
    let (lim_u, lim_q) = (s.vehicle.limits().f_u, s.vehicle.limits().f_q);
    let dt = s.sample_time;
    let n = s.steps();
    // RK4's step and its fractions, worked out once as the plant does (`rk4::StepSize`).
    let (h, half, sixth) = (dt, dt / 2.0, dt / 6.0);
    let mut law = Law::new(s);
    let mut metrics = FloorMetrics::new(dt, s.steady_after);

    // Plant state: (x, z, θ, u, w, q, n, δ).
    let i = &s.initial;
    let mut y = [
        i.x,
        i.z,
        i.theta,
        i.u,
        i.w,
        i.q,
        i.n.unwrap_or(0.0),
        i.delta.unwrap_or(0.0),
    ];

    for k in 0..=n {
        let t = k as f64 * dt;
        let [x, z, th, u, w, q, _, _] = y;
        let (st, ct) = libm::sincos(th);

        // --- Controller 1, the force clip, then the allocation: actuator commands and
        // the forces they give, which drive the ESOs ---
        let c = law.command(k, [x, z, th, u, w, q], st);
        let applied = allocation.allocate(clip(c.f_u, lim_u), clip(c.f_q, lim_q), u);
        let a = applied
            .actuators
            .expect("the allocation commands the actuators");
        let nominal = law.advance(&c, (applied.f_u, applied.f_q), [u, w, q]);

        // --- The REMUS plant's rates (no disturbance: its zero loads are still added) ---
        let deriv = |y: &[f64; 8], (st, ct): (f64, f64)| -> [f64; 8] {
            let [_, _, theta, u, w, q, prop, fin] = *y;
            let acc = plant.accel(&BodyState { theta, u, w, q }, (st, ct), prop, fin);
            [
                u * ct + w * st,
                -u * st + w * ct,
                q,
                acc.u + 0.0,
                acc.w + 0.0,
                acc.q + 0.0,
                act.n_rate(prop, a.n),
                act.delta_rate(fin, a.delta),
            ]
        };
        let k1s = deriv(&y, (st, ct));

        // --- True uncertainties at t_k and metrics ---
        let d = super::fused::uncertainties([u, w], [k1s[3], k1s[4], k1s[5]], nominal);
        let (n_clipped, delta_clipped) = (a.n.abs() >= act.n_max, a.delta.abs() >= act.delta_max);
        metrics.push(&FloorSample {
            t,
            z_e: c.z_e,
            x_e: c.x_e,
            v_e_los: c.v_e_tilde,
            u_err: u - law.u_d,
            applied: (applied.f_u, applied.f_q),
            saturated: (n_clipped, delta_clipped),
            eso_error: Some(core::array::from_fn(|j| d[j] - c.d_hat[j])),
        });
        metrics.push_fin(delta_clipped, y[7]);
        if k == n {
            break;
        }

        // --- RK4 step of the plant, actuator commands held (SPEC §10) ---
        let stage =
            |kk: &[f64; 8], c: f64| -> [f64; 8] { core::array::from_fn(|j| y[j] + c * kk[j]) };
        let y2 = stage(&k1s, half);
        let k2s = deriv(&y2, libm::sincos(y2[2]));
        let y3 = stage(&k2s, half);
        let k3s = deriv(&y3, libm::sincos(y3[2]));
        let y4 = stage(&k3s, h);
        let k4s = deriv(&y4, libm::sincos(y4[2]));
        y = core::array::from_fn(|j| {
            y[j] + sixth * (k1s[j] + 2.0 * k2s[j] + 2.0 * k3s[j] + k4s[j])
        });
    }
    metrics.finish([y[0], y[1], y[2], y[3], y[4], y[5]])
}
