//! The `uncertain` scenario (§5.2) written as one flat loop: Controller 1 (Eq. 20, with
//! the tanh path of Eq. 36, LOS, ESOs and NTD), the true plant integrated by RK4 with
//! the Eq. (35) disturbance, the true uncertainties and a few running metrics.
//!
//! No enums, traits, telemetry or sample structs: only the arithmetic that
//! `auvpf_sim::run::simulate` does for this scenario, in the same order, so that both
//! give the same numbers. It is the yardstick for the cost of the abstraction layers
//! (`benches/closed_loop.rs`) and is checked against `simulate` (`tests/fused_loop.rs`).
//!
//! Every transcendental that `simulate` evaluates several times on the same argument
//! (sin θ, cos θ, sin 2t) is evaluated once here: that is the point of fusing. The
//! functions are the ones `simulate` uses: `libm` (auvpf-core's, without its `std`
//! feature) for the laws and the plant's sin θ, cos θ, and `f64::sin` for Eq. (35)'s
//! f(t) = 1 + 0.1 sin 2t.

use auvpf_core::math::wrap_angle;
use auvpf_core::model::VehicleParams;
use auvpf_sim::Scenario;

/// What the fused loop reports: final state and metrics comparable with `simulate`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FusedOutcome {
    /// Final plant state (x, z, θ, u, w, q) at t = duration.
    pub state: [f64; 6],
    /// ∫|z_e| dt, m·s.
    pub z_e_iae: f64,
    /// RMS of z_e, m.
    pub z_e_rms: f64,
    /// max |z_e|, m.
    pub z_e_max_abs: f64,
    /// RMS of d − d̂ for t ≥ 5 s, (d_u, d_w, d_q, d_v).
    pub eso_rms: [f64; 4],
    /// Samples simulated.
    pub samples: u64,
}

fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

fn fsg(x: f64, d: f64) -> f64 {
    (sign(x + d) - sign(x - d)) / 2.0
}

/// Han's fhan (SPEC §4), as in `auvpf_core::differentiator::fhan`.
pub fn fhan(x1: f64, x2: f64, r: f64, h: f64) -> f64 {
    let d = r * h * h;
    let a0 = h * x2;
    let y = x1 + a0;
    let a1 = (d * (d + 8.0 * y.abs())).sqrt();
    let a2 = a0 + sign(y) * (a1 - d) / 2.0;
    let a = (a0 + y - a2) * fsg(y, d) + a2;
    -r * (a / d - sign(a)) * fsg(a, d) - r * sign(a)
}

/// Runs the scenario `s`, which must be `uncertain` with `--set` changes of numbers
/// only (Controller 1, tanh path, Eq. 35 disturbance, one RK4 step per sample).
pub fn run(s: &Scenario) -> FusedOutcome {
    assert_eq!(
        s.rk4_substeps, 1,
        "the fused loop does one RK4 step per sample"
    );
    let nom: VehicleParams = *s.vehicle.model();
    let tru: VehicleParams = s.plant.scale.apply(&nom).unwrap();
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

    // Eq. (35) forces (nominal masses) as accelerations of the true plant.
    let (fu_c, fu_s) = (-0.2 * nom.m11, 0.1 * nom.m22);
    let (fw_s, fw_c) = (-0.2 * nom.m11, 0.1 * nom.m22);
    let fq = -0.1 * nom.m33;

    // Plant state.
    let i = &s.initial;
    let (mut x, mut z, mut th, mut u, mut w, mut q) = (i.x, i.z, i.theta, i.u, i.w, i.q);
    // Controller state: ω, ESO auxiliaries p, NTD (q_c, q̇_c).
    let mut omega = i.omega;
    let (mut p_u, mut p_w, mut p_q, mut p_v) = (0.0, 0.0, 0.0, 0.0);
    let (mut q_c, mut q_c_dot) = (0.0, 0.0);
    // Metrics.
    let (mut ze_abs, mut ze_sq, mut ze_max) = (0.0, 0.0, 0.0f64);
    let mut eso_sq = [0.0; 4];
    let mut eso_n = 0u64;
    let mut samples = 0;

    // Model terms of Eq. (2) for parameters `p` without inputs and restoring moment.
    let f11 = |p: &VehicleParams, u: f64, w: f64, q: f64| {
        -(p.m22 / p.m11) * w * q
            - (p.d11 / p.m11) * u
            - (p.du2 / p.m11) * u * u.abs()
            - (p.du3 / p.m11) * u * u * u
    };
    let f12 = |p: &VehicleParams, u: f64, w: f64, q: f64| {
        (p.m11 / p.m22) * u * q
            - (p.d22 / p.m22) * w
            - (p.dw2 / p.m22) * w * w.abs()
            - (p.dw3 / p.m22) * w * w * w
    };
    let f13 = |p: &VehicleParams, u: f64, w: f64, q: f64| {
        ((p.m22 - p.m11) / p.m33) * u * w
            - (p.d33 / p.m33) * q
            - (p.dq2 / p.m33) * q * q.abs()
            - (p.dq3 / p.m33) * q * q * q
    };
    // True accelerations (plant model + Eq. 35) for sin θ, cos θ and f(t).
    let true_accel = |u: f64, w: f64, q: f64, st: f64, ct: f64, f: f64, fu: f64, fqq: f64| {
        let au = f11(&tru, u, w, q) + fu / tru.m11;
        let aw = f12(&tru, u, w, q);
        let aq = f13(&tru, u, w, q) + (fqq - tru.b * tru.l * st) / tru.m33;
        (
            au + (fu_c * ct - fu_s * st) * f / tru.m11,
            aw + (fw_s * st + fw_c * ct) * f / tru.m22,
            aq + fq * f / tru.m33,
        )
    };

    for k in 0..=n {
        let t = k as f64 * dt;
        let (st, ct) = libm::sincos(th);

        // --- Controller 1 (SPEC §5) ---
        // Virtual target on the tanh path and its geometry (Remark 9).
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
        // Errors (Eq. 3), ṡ (Eq. 9), ż_e (Eq. 4), LOS (Eq. 8).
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
        let v_e = wrap_angle(th - alpha - v_f);
        let (sve, cve) = libm::sincos(v_e);
        let s_dot = speed * cve + k2 * x_e;
        let z_e_dot = c_c * s_dot * x_e - speed * sve;
        let v_los = libm::atan(z_e / delta);
        let v_los_dot = delta * z_e_dot / (delta * delta + z_e * z_e);
        let v_e_tilde = wrap_angle(v_e - v_los);
        if k == 0 {
            (p_u, p_w, p_q, p_v) = (-w1 * u, -w2 * w, -w3 * q, -w4 * v_e);
        }
        // ESO estimates (Eq. 6), q_d (Eq. 12), NTD (Eq. 15).
        let d_u_hat = w1 * u + p_u;
        let d_w_hat = w2 * w + p_w;
        let d_q_hat = w3 * q + p_q;
        let d_v_hat = -(w4 * v_e + p_v);
        let c_c_s_dot = c_c * s_dot;
        let q_d = c_c_s_dot + v_los_dot + d_v_hat - k1 * v_e_tilde;
        if k == 0 {
            (q_c, q_c_dot) = (q_d, 0.0);
        }
        // Inputs (Eq. 17, 19) and saturation.
        let nf11 = f11(&nom, u, w, q);
        let nf12 = f12(&nom, u, w, q);
        let nf13 = f13(&nom, u, w, q);
        let restoring = nom.b * nom.l * st;
        let f_u_cmd = nom.m11 * (-k3 * (u - u_d) - d_u_hat - nf11);
        let a_q = -k4 * (q - q_c) + q_c_dot - d_q_hat;
        let f_q_cmd = nom.m33 * (a_q - nf13) + restoring;
        let clip = |v: f64, bound: f64| {
            if v.is_nan() {
                0.0
            } else {
                v.clamp(-bound, bound)
            }
        };
        let (f_u, f_q) = (clip(f_u_cmd, lim_u), clip(f_q_cmd, lim_q));
        // The model's prediction drives the ESOs.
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

        // --- True uncertainties at t_k and metrics ---
        let f0 = 1.0 + 0.1 * (2.0 * t).sin();
        let (tu, tw, tq) = true_accel(u, w, q, st, ct, f0, f_u, f_q);
        let d_u = tu - nom_au;
        let d_w = tw - nom_aw;
        let d_q = tq - nom_aq;
        let d_v = (u * tw - w * tu) / (u * u + w * w).max(1e-9);
        samples += 1;
        let a = z_e.abs();
        ze_abs += a;
        ze_sq += z_e * z_e;
        ze_max = ze_max.max(a);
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

        // --- RK4 step of the true plant, inputs held (SPEC §5) ---
        let h = dt;
        let deriv = |u: f64, w: f64, q: f64, st: f64, ct: f64, f: f64| {
            let (au, aw, aq) = true_accel(u, w, q, st, ct, f, f_u, f_q);
            [u * ct + w * st, -u * st + w * ct, q, au, aw, aq]
        };
        let y = [x, z, th, u, w, q];
        let stage = |y: &[f64; 6], kk: &[f64; 6], c: f64| -> [f64; 6] {
            core::array::from_fn(|j| y[j] + c * kk[j])
        };
        let f_half = 1.0 + 0.1 * (2.0 * (t + h / 2.0)).sin();
        let f_end = 1.0 + 0.1 * (2.0 * (t + h)).sin();
        let k1s = deriv(u, w, q, st, ct, f0);
        let y2 = stage(&y, &k1s, h / 2.0);
        let (s2, c2) = libm::sincos(y2[2]);
        let k2s = deriv(y2[3], y2[4], y2[5], s2, c2, f_half);
        let y3 = stage(&y, &k2s, h / 2.0);
        let (s3, c3) = libm::sincos(y3[2]);
        let k3s = deriv(y3[3], y3[4], y3[5], s3, c3, f_half);
        let y4 = stage(&y, &k3s, h);
        let (s4, c4) = libm::sincos(y4[2]);
        let k4s = deriv(y4[3], y4[4], y4[5], s4, c4, f_end);
        let next: [f64; 6] = core::array::from_fn(|j| {
            y[j] + h / 6.0 * (k1s[j] + 2.0 * k2s[j] + 2.0 * k3s[j] + k4s[j])
        });
        [x, z, th, u, w, q] = next;
    }
    let eso = |i: usize| (eso_sq[i] / eso_n.max(1) as f64).sqrt();
    FusedOutcome {
        state: [x, z, th, u, w, q],
        z_e_iae: ze_abs * dt,
        z_e_rms: (ze_sq / samples as f64).sqrt(),
        z_e_max_abs: ze_max,
        eso_rms: [eso(0), eso(1), eso(2), eso(3)],
        samples,
    }
}
