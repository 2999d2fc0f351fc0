//! The `remus-tanh` scenario (SPEC §10) written as one flat loop, the REMUS 100's floor
//! as `fused.rs` is the paper vehicle's: Controller 1 (Eq. 20, tanh path, LOS, ESOs,
//! NTD) through the propeller and stern-plane allocation, and the 8-state REMUS plant
//! (Prestero's coupled model, the propeller's and the fin's lags) integrated by RK4.
//!
//! No enums, traits, telemetry or sample structs: only the arithmetic that
//! `auvpf_sim::run::simulate` does for this scenario, in the same order, so that both
//! give the same bits (`tests/fused_loop.rs`). The controller's lines are `fused.rs`'s,
//! with the REMUS nominal model; the vehicle's own physics are called where the core
//! defines them once (`Remus100Dynamics::accel`, `FinPropeller::allocate`, the actuator
//! rates): pure functions the compiler inlines, the same arithmetic without the frame.
//! What the frame adds on top (the controller's trait and registry dispatch, the
//! measurement contract, the stepper's switches, every metric) is what the ratio of
//! `simulate` to this loop measures (`examples/floor.rs`, `scripts/perf-vs.sh`).

use super::fused::{fhan, FusedOutcome};
use auvpf_core::model::VehicleParams;
use auvpf_core::remus100::Remus100;
use auvpf_core::state::BodyState;
use auvpf_sim::vehicles::registry::VehicleConfig;
use auvpf_sim::Scenario;

/// Eq. (2)'s model terms of the nominal `p` without inputs and restoring moment, as the
/// core's `Dynamics` evaluates them (each coefficient over its mass first).
#[inline(always)]
fn model_terms(p: &VehicleParams, u: f64, w: f64, q: f64) -> (f64, f64, f64) {
    (
        -(p.m22 / p.m11) * w * q
            - (p.d11 / p.m11) * u
            - (p.du2 / p.m11) * u * u.abs()
            - (p.du3 / p.m11) * u * u * u,
        (p.m11 / p.m22) * u * q
            - (p.d22 / p.m22) * w
            - (p.dw2 / p.m22) * w * w.abs()
            - (p.dw3 / p.m22) * w * w * w,
        ((p.m22 - p.m11) / p.m33) * u * w
            - (p.d33 / p.m33) * q
            - (p.dq2 / p.m33) * q * q.abs()
            - (p.dq3 / p.m33) * q * q * q,
    )
}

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
    let nom: VehicleParams = *s.vehicle.model();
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
    let c = &s.controller;
    let g = &c.gains;
    let (u_d, delta, k1, k2, k3, k4) = (g.u_d, g.delta, g.k1, g.k2, g.k3, g.k4);
    let (w1, w2, w3, w4) = (c.eso.omega1, c.eso.omega2, c.eso.omega3, c.eso.omega4);
    let (ntd_r, ntd_h) = (c.ntd.r, c.ntd.h);
    let (lim_u, lim_q) = (s.vehicle.limits().f_u, s.vehicle.limits().f_q);
    let auvpf_sim::scenario::PathConfig::Tanh(path) = &s.path else {
        panic!("the fused loop follows the tanh path");
    };
    let (pz0, pa, pc, pw) = (path.z0, path.amplitude, path.center, path.width);
    let dt = s.sample_time;
    let n = s.steps();
    // RK4's step and its fractions, worked out once as the plant does (`rk4::StepSize`).
    let (h, half, sixth) = (dt, dt / 2.0, dt / 6.0);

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
    // Controller state: ω, ESO auxiliaries p, NTD (q_c, q̇_c).
    let mut omega = i.omega;
    let (mut p_u, mut p_w, mut p_q, mut p_v) = (0.0, 0.0, 0.0, 0.0);
    let (mut q_c, mut q_c_dot) = (0.0, 0.0);
    // Metrics.
    let (mut ze_abs, mut ze_sq, mut ze_max) = (0.0, 0.0, 0.0f64);
    let mut eso_sq = [0.0; 4];
    let mut eso_n = 0u64;
    let mut samples = 0;

    for k in 0..=n {
        let t = k as f64 * dt;
        let [x, z, th, u, w, q, _, _] = y;
        let (st, ct) = libm::sincos(th);

        // --- Controller 1 (SPEC §5), `fused.rs`'s lines ---
        let tanh = libm::tanh((omega - pc) / pw);
        let sech2 = 1.0 - tanh * tanh;
        let kp = pz0 * pa / pw;
        let (x_f, z_f, dx, dz, ddx, ddz) = (
            omega,
            pz0 * (1.0 + pa * tanh),
            1.0,
            kp * sech2,
            0.0,
            -2.0 * kp * sech2 * tanh / pw,
        );
        let n2 = dx * dx + dz * dz;
        let domega_ds = 1.0 / n2.sqrt();
        let c_c = -(dx * ddz - dz * ddx) / n2 * domega_ds;
        let v_f = -libm::atan2(dz, dx);
        let alpha = if u == 0.0 && w == 0.0 {
            0.0
        } else {
            libm::atan2(w, u)
        };
        let speed = (u * u + w * w).sqrt();
        let (sf, cf) = libm::sincos(v_f);
        let (ex, ez) = (x - x_f, z - z_f);
        let x_e = ex * cf - ez * sf;
        let z_e = ex * sf + ez * cf;
        let v_e = auvpf_core::math::wrap_angle(th - alpha - v_f);
        let (sve, cve) = libm::sincos(v_e);
        let s_dot = speed * cve + k2 * x_e;
        let z_e_dot = c_c * s_dot * x_e - speed * sve;
        let v_los = libm::atan(z_e / delta);
        let v_los_dot = delta * z_e_dot / (delta * delta + z_e * z_e);
        let v_e_tilde = auvpf_core::math::wrap_angle(v_e - v_los);
        if k == 0 {
            (p_u, p_w, p_q, p_v) = (-w1 * u, -w2 * w, -w3 * q, -w4 * v_e);
        }
        let d_u_hat = w1 * u + p_u;
        let d_w_hat = w2 * w + p_w;
        let d_q_hat = w3 * q + p_q;
        let d_v_hat = -(w4 * v_e + p_v);
        let c_c_s_dot = c_c * s_dot;
        let q_d = c_c_s_dot + v_los_dot + d_v_hat - k1 * v_e_tilde;
        if k == 0 {
            (q_c, q_c_dot) = (q_d, 0.0);
        }
        let (nf11, nf12, nf13) = model_terms(&nom, u, w, q);
        let restoring = nom.b * nom.l * st;
        let f_u_cmd = nom.m11 * (-k3 * (u - u_d) - d_u_hat - nf11);
        let a_q = -k4 * (q - q_c) + q_c_dot - d_q_hat;
        let f_q_cmd = nom.m33 * (a_q - nf13) + restoring;
        // The force clip, then the allocation: actuator commands and the forces they give.
        let clip = auvpf_core::saturation::clip;
        let applied = allocation.allocate(clip(f_u_cmd, lim_u), clip(f_q_cmd, lim_q), u);
        let a = applied
            .actuators
            .expect("the allocation commands the actuators");
        let (f_u, f_q) = (applied.f_u, applied.f_q);
        let nom_au = nf11 + f_u / nom.m11;
        let nom_aw = nf12;
        let nom_aq = nf13 + (f_q - restoring) / nom.m33;
        p_u += dt * (-w1 * p_u - w1 * w1 * u - w1 * nom_au);
        p_w += dt * (-w2 * p_w - w2 * w2 * w - w2 * nom_aw);
        p_q += dt * (-w3 * p_q - w3 * w3 * q - w3 * nom_aq);
        p_v += dt * (-w4 * p_v - w4 * w4 * v_e - w4 * (q - c_c_s_dot));
        let fh = fhan(q_c - q_d, q_c_dot, ntd_r, ntd_h);
        q_c += dt * q_c_dot;
        q_c_dot += dt * fh;
        omega += dt * s_dot * domega_ds;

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
        let (tu, tw, tq) = (k1s[3], k1s[4], k1s[5]);
        let d_u = tu - nom_au;
        let d_w = tw - nom_aw;
        let d_q = tq - nom_aq;
        let d_v = (u * tw - w * tu) / (u * u + w * w).max(1e-9);
        samples += 1;
        let abs = z_e.abs();
        ze_abs += abs;
        ze_sq += z_e * z_e;
        ze_max = ze_max.max(abs);
        if t >= 5.0 {
            eso_n += 1;
            let e = [d_u - d_u_hat, d_w - d_w_hat, d_q - d_q_hat, d_v - d_v_hat];
            for (acc, v) in eso_sq.iter_mut().zip(e) {
                *acc += v * v;
            }
        }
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
    let eso = |i: usize| (eso_sq[i] / eso_n.max(1) as f64).sqrt();
    FusedOutcome {
        state: [y[0], y[1], y[2], y[3], y[4], y[5]],
        z_e_iae: ze_abs * dt,
        z_e_rms: (ze_sq / samples as f64).sqrt(),
        z_e_max_abs: ze_max,
        eso_rms: [eso(0), eso(1), eso(2), eso(3)],
        samples,
    }
}
