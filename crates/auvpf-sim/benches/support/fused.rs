//! The `uncertain` scenario (§5.2) written as one flat loop: Controller 1 (Eq. 20, with
//! the tanh path of Eq. 36, LOS, ESOs and NTD), the true plant integrated by RK4 with
//! the Eq. (35) disturbance, the true uncertainties and every metric of `summary.json`
//! (plain sums, [`FloorMetrics`]: a floor that skipped metrics would be cheaper than
//! the work it stands for).
//!
//! No enums, traits, dispatch, telemetry or contract (its few plain structs, `Law` and
//! its sample, are inlined into the loop's locals): only the arithmetic that
//! `auvpf_sim::run::simulate` does for this scenario, in the same order, so that both
//! give the same bits. It is the yardstick for the cost of the abstraction layers
//! (`benches/closed_loop.rs`) and is checked against `simulate` (`tests/fused_loop.rs`).
//!
//! Every transcendental that `simulate` evaluates several times on the same argument
//! (sin θ, cos θ, sin 2t) is evaluated once here: that is the point of fusing. The
//! functions are the ones `simulate` uses: `libm` (auvpf-core's, without its `std`
//! feature) for the laws and the plant's sin θ, cos θ, and `f64::sin` for Eq. (35)'s
//! f(t) = 1 + 0.1 sin 2t.

use auvpf_core::math::wrap_angle;
use auvpf_core::model::VehicleParams;
use auvpf_sim::metrics::{EsoRms, Metrics, SignalMetrics};
use auvpf_sim::Scenario;

/// What the fused loop reports: the final state and every metric, comparable with
/// `simulate`'s bit for bit.
#[derive(Debug, Clone, PartialEq)]
pub struct FusedOutcome {
    /// Final plant state (x, z, θ, u, w, q) at t = duration.
    pub state: [f64; 6],
    /// The run's metrics, as `summary.json` reports them.
    pub metrics: Metrics,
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
fn fhan(x1: f64, x2: f64, r: f64, h: f64) -> f64 {
    let d = r * h * h;
    let a0 = h * x2;
    let y = x1 + a0;
    let a1 = (d * (d + 8.0 * y.abs())).sqrt();
    let a2 = a0 + sign(y) * (a1 - d) / 2.0;
    let a = (a0 + y - a2) * fsg(y, d) + a2;
    -r * (a / d - sign(a)) * fsg(a, d) - r * sign(a)
}

/// Eq. (2)'s model terms of `p` without inputs and restoring moment, as the core's
/// `Dynamics` evaluates them (each coefficient over its mass first).
#[inline(always)]
pub fn model_terms(p: &VehicleParams, u: f64, w: f64, q: f64) -> (f64, f64, f64) {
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

/// Controller 1 (SPEC §5) as the floors step it: its gains, the tanh path, the nominal
/// model, and its state (ω, the ESO auxiliaries p, the NTD's q_c, q̇_c), in locals the
/// compiler keeps in registers once [`Law::command`] and [`Law::advance`] are inlined.
#[derive(Debug, Clone, Copy)]
pub struct Law {
    nom: VehicleParams,
    /// The surge speed reference u_d, m/s.
    pub u_d: f64,
    delta: f64,
    k: [f64; 4],
    w: [f64; 4],
    ntd: (f64, f64),
    /// The tanh path: z0, amplitude, centre, width.
    path: [f64; 4],
    dt: f64,
    omega: f64,
    p: [f64; 4],
    q_c: f64,
    q_c_dot: f64,
}

/// What a sample's commands leave for the advance, the true uncertainties and the
/// metrics.
#[derive(Debug, Clone, Copy)]
pub struct Commanded {
    /// z_e and x_e, m.
    pub z_e: f64,
    pub x_e: f64,
    /// v_e − v_LOS (wrapped), rad.
    pub v_e_tilde: f64,
    /// The commands before saturation, N and N·m.
    pub f_u: f64,
    pub f_q: f64,
    /// The ESOs' estimates (d̂_u, d̂_w, d̂_q, d̂_v).
    pub d_hat: [f64; 4],
    /// The virtual target (x_F, z_F) at the ω of this sample, m, the path's angle v_F
    /// and its (sin, cos), rad, and v_LOS, rad: what the at-sea floor measures the true
    /// state's errors against (the controller sees the sensors' reading).
    pub target: (f64, f64),
    pub v_f: f64,
    pub sin_cos_v_f: (f64, f64),
    pub v_los: f64,
    /// The nominal model's terms and its restoring moment.
    nf: (f64, f64, f64),
    restoring: f64,
    v_e: f64,
    c_c_s_dot: f64,
    q_d: f64,
    s_dot: f64,
    domega_ds: f64,
}

impl Law {
    /// Controller 1 of `s` (the tanh path) at its initial ω.
    pub fn new(s: &Scenario) -> Self {
        let c = &s.controller;
        let g = &c.gains;
        let auvpf_sim::scenario::PathConfig::Tanh(path) = &s.path else {
            panic!("the fused loop follows the tanh path");
        };
        Self {
            nom: *s.vehicle.model(),
            u_d: g.u_d,
            delta: g.delta,
            k: [g.k1, g.k2, g.k3, g.k4],
            w: [c.eso.omega1, c.eso.omega2, c.eso.omega3, c.eso.omega4],
            ntd: (c.ntd.r, c.ntd.h),
            path: [path.z0, path.amplitude, path.center, path.width],
            dt: s.sample_time,
            omega: s.initial.omega,
            p: [0.0; 4],
            q_c: 0.0,
            q_c_dot: 0.0,
        }
    }

    /// The commands at sample `k` of the state y = (x, z, θ, u, w, q) with sin θ `st`
    /// (the ESOs and the NTD start on the first sample).
    #[inline(always)]
    pub fn command(&mut self, k: u64, [x, z, th, u, w, q]: [f64; 6], st: f64) -> Commanded {
        let (nom, delta) = (&self.nom, self.delta);
        let [k1, k2, k3, k4] = self.k;
        let [w1, w2, w3, w4] = self.w;
        let [pz0, pa, pc, pw] = self.path;
        let omega = self.omega;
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
            self.p = [-w1 * u, -w2 * w, -w3 * q, -w4 * v_e];
        }
        // ESO estimates (Eq. 6), q_d (Eq. 12), NTD (Eq. 15).
        let [p_u, p_w, p_q, p_v] = self.p;
        let d_u_hat = w1 * u + p_u;
        let d_w_hat = w2 * w + p_w;
        let d_q_hat = w3 * q + p_q;
        let d_v_hat = -(w4 * v_e + p_v);
        let c_c_s_dot = c_c * s_dot;
        let q_d = c_c_s_dot + v_los_dot + d_v_hat - k1 * v_e_tilde;
        if k == 0 {
            (self.q_c, self.q_c_dot) = (q_d, 0.0);
        }
        // Inputs (Eq. 17, 19) before saturation.
        let nf = model_terms(nom, u, w, q);
        let restoring = nom.b * nom.l * st;
        let f_u = nom.m11 * (-k3 * (u - self.u_d) - d_u_hat - nf.0);
        let a_q = -k4 * (q - self.q_c) + self.q_c_dot - d_q_hat;
        let f_q = nom.m33 * (a_q - nf.2) + restoring;
        Commanded {
            z_e,
            x_e,
            v_e_tilde,
            f_u,
            f_q,
            d_hat: [d_u_hat, d_w_hat, d_q_hat, d_v_hat],
            target: (x_f, z_f),
            v_f,
            sin_cos_v_f: (sf, cf),
            v_los,
            nf,
            restoring,
            v_e,
            c_c_s_dot,
            q_d,
            s_dot,
            domega_ds,
        }
    }

    /// Advances the ESOs, the NTD and ω with the applied inputs (`f_u`, `f_q`) at the
    /// body state (u, w, q); returns the nominal model's accelerations with them, which
    /// drive the ESOs (the true uncertainties are measured against them).
    #[inline(always)]
    pub fn advance(
        &mut self,
        c: &Commanded,
        (f_u, f_q): (f64, f64),
        [u, w, q]: [f64; 3],
    ) -> [f64; 3] {
        let (nom, dt) = (&self.nom, self.dt);
        let [w1, w2, w3, w4] = self.w;
        let nom_au = c.nf.0 + f_u / nom.m11;
        let nom_aw = c.nf.1;
        let nom_aq = c.nf.2 + (f_q - c.restoring) / nom.m33;
        let [p_u, p_w, p_q, p_v] = &mut self.p;
        *p_u += dt * (-w1 * *p_u - w1 * w1 * u - w1 * nom_au);
        *p_w += dt * (-w2 * *p_w - w2 * w2 * w - w2 * nom_aw);
        *p_q += dt * (-w3 * *p_q - w3 * w3 * q - w3 * nom_aq);
        *p_v += dt * (-w4 * *p_v - w4 * w4 * c.v_e - w4 * (q - c.c_c_s_dot));
        let fh = fhan(self.q_c - c.q_d, self.q_c_dot, self.ntd.0, self.ntd.1);
        self.q_c += dt * self.q_c_dot;
        self.q_c_dot += dt * fh;
        self.omega += dt * c.s_dot * c.domega_ds;
        [nom_au, nom_aw, nom_aq]
    }
}

/// One signal's sums as `summary.json` reports them (`metrics::SignalMetrics`): Σ|e|,
/// Σe², max |e|, and over the steady window Σe² and max |e|.
#[derive(Debug, Clone, Copy, Default)]
pub struct Signal {
    abs: f64,
    sq: f64,
    max: f64,
    steady_sq: f64,
    steady_max: f64,
}

impl Signal {
    /// One sample of the signal, `steady` if it lies in the steady window.
    #[inline(always)]
    pub fn push(&mut self, e: f64, steady: bool) {
        let (a, e2) = (e.abs(), e * e);
        self.abs += a;
        self.sq += e2;
        // A running maximum from 0 of |e| (never −0): `f64::max`'s bits in one select.
        self.max = if a > self.max { a } else { self.max };
        if steady {
            self.steady_sq += e2;
            self.steady_max = if a > self.steady_max {
                a
            } else {
                self.steady_max
            };
        }
    }

    /// The statistics of `n` samples, `steady_n` of them steady, period `dt` s.
    pub fn finish(&self, dt: f64, n: u64, steady_n: u64) -> SignalMetrics {
        let steady = steady_n > 0;
        SignalMetrics {
            iae: self.abs * dt,
            rms: (self.sq / n.max(1) as f64).sqrt(),
            max_abs: self.max,
            steady_rms: steady.then(|| (self.steady_sq / steady_n as f64).sqrt()),
            steady_max_abs: steady.then_some(self.steady_max),
        }
    }
}

/// A sample as the floors' metrics see it: the errors (m, rad, m/s), the applied
/// inputs (N, N·m), whether each command was saturated, and true − estimated
/// uncertainty (None: the controller estimates none, as `simulate` reports for 3-D).
#[derive(Debug, Clone, Copy)]
pub struct FloorSample {
    pub t: f64,
    pub z_e: f64,
    pub x_e: f64,
    pub v_e_los: f64,
    pub u_err: f64,
    pub applied: (f64, f64),
    pub saturated: (bool, bool),
    pub eso_error: Option<[f64; 4]>,
}

/// Every metric `simulate` reports for a calm-sea run of these scenarios
/// (`metrics::Metrics`: z_e, x_e, v_e − v_LOS and u − u_d with their steady window,
/// z_e's settling time, the inputs' effort, saturation and total variation, the ESOs'
/// RMS for t ≥ 5 s, and on a vehicle with stern planes the fin's), as plain sums: the
/// adds `simulate`'s accumulator makes while its samples stay small (< 1e100, where no
/// sum can overflow and it skips its overflow checks), so the same bits.
#[derive(Debug, Clone, Copy)]
pub struct FloorMetrics {
    dt: f64,
    steady_after: f64,
    signals: [Signal; 4],
    n: u64,
    steady_n: u64,
    /// The settling band's last sample outside (None: none yet), and whether the last
    /// sample was inside.
    last_outside: Option<f64>,
    last_inside: bool,
    effort: (f64, f64),
    saturated: (u64, u64),
    tv: (f64, f64),
    last_applied: Option<(f64, f64)>,
    eso_sq: [f64; 4],
    eso_n: u64,
    /// Samples with the fin command at its limit, Σ|δ| dt, Σ|Δδ| and the last δ.
    fin: Option<(u64, f64, f64, Option<f64>)>,
}

impl FloorMetrics {
    /// For sample period `dt` s and the steady window from `steady_after` s.
    pub fn new(dt: f64, steady_after: f64) -> Self {
        Self {
            dt,
            steady_after,
            signals: [Signal::default(); 4],
            n: 0,
            steady_n: 0,
            last_outside: None,
            last_inside: false,
            effort: (0.0, 0.0),
            saturated: (0, 0),
            tv: (0.0, 0.0),
            last_applied: None,
            eso_sq: [0.0; 4],
            eso_n: 0,
            fin: None,
        }
    }

    /// One sample.
    #[inline(always)]
    pub fn push(&mut self, s: &FloorSample) {
        let steady = s.t >= self.steady_after;
        for (acc, e) in self
            .signals
            .iter_mut()
            .zip([s.z_e, s.x_e, s.v_e_los, s.u_err])
        {
            acc.push(e, steady);
        }
        self.n += 1;
        self.steady_n += u64::from(steady);
        let inside = s.z_e.abs() <= auvpf_sim::metrics::SETTLING_BAND;
        if !inside {
            self.last_outside = Some(s.t);
        }
        self.last_inside = inside;
        self.effort.0 += s.applied.0.abs() * self.dt;
        self.effort.1 += s.applied.1.abs() * self.dt;
        self.saturated.0 += u64::from(s.saturated.0);
        self.saturated.1 += u64::from(s.saturated.1);
        if let Some(prev) = self.last_applied {
            self.tv.0 += (s.applied.0 - prev.0).abs();
            self.tv.1 += (s.applied.1 - prev.1).abs();
        }
        self.last_applied = Some(s.applied);
        if let (Some(e), true) = (s.eso_error, s.t >= auvpf_sim::metrics::ESO_WINDOW_START) {
            self.eso_n += 1;
            for (acc, v) in self.eso_sq.iter_mut().zip(e) {
                *acc += v * v;
            }
        }
    }

    /// The stern plane at the sample just pushed: whether its command is at ±δ_max and
    /// its angle δ (rad).
    #[inline(always)]
    pub fn push_fin(&mut self, at_limit: bool, delta: f64) {
        let (at, effort, tv, last) = self.fin.get_or_insert((0, 0.0, 0.0, None));
        *at += u64::from(at_limit);
        *effort += delta.abs() * self.dt;
        if let Some(prev) = *last {
            *tv += (delta - prev).abs();
        }
        *last = Some(delta);
    }

    /// Samples pushed in the steady window.
    pub fn steady_samples(&self) -> u64 {
        self.steady_n
    }

    /// The outcome with the final plant state.
    pub fn finish(&self, state: [f64; 6]) -> FusedOutcome {
        let (dt, n) = (self.dt, self.n.max(1) as f64);
        let signal = |i: usize| self.signals[i].finish(dt, self.n, self.steady_n);
        let eso = |i: usize| (self.eso_sq[i] / self.eso_n.max(1) as f64).sqrt();
        let metrics = Metrics {
            z_e: signal(0),
            x_e: signal(1),
            v_e_los: signal(2),
            u_err: signal(3),
            // Settled at the end: from the sample after the last one outside the band,
            // or from the first sample (t = 0) if none was.
            settling_time_z_e: self
                .last_inside
                .then(|| self.last_outside.map_or(0.0, |t| t + dt)),
            settling_time_z_e_pre_step: None,
            settling_time_z_e_post_step: None,
            effort_f_u: self.effort.0,
            effort_f_q: self.effort.1,
            saturation_f_u: self.saturated.0 as f64 / n,
            saturation_f_q: self.saturated.1 as f64 / n,
            tv_f_u: self.tv.0,
            tv_f_q: self.tv.1,
            eso_rms: (self.eso_n > 0).then(|| EsoRms {
                d_u: eso(0),
                d_w: eso(1),
                d_q: eso(2),
                d_v: eso(3),
            }),
            saturation_delta: self.fin.map(|f| f.0 as f64 / n),
            effort_delta: self.fin.map(|f| f.1),
            tv_delta: self.fin.map(|f| f.2),
            navigation: None,
            three_d: None,
        };
        FusedOutcome {
            state,
            metrics,
            samples: self.n,
        }
    }
}

/// The true uncertainties d = (d_u, d_w, d_q, d_v) from the true accelerations
/// (`tu`, `tw`, `tq`) and the nominal ones at body velocities (u, w): what the
/// metrics compare the ESOs' estimates with.
#[inline(always)]
pub fn uncertainties([u, w]: [f64; 2], [tu, tw, tq]: [f64; 3], nominal: [f64; 3]) -> [f64; 4] {
    let d_v = (u * tw - w * tu) / (u * u + w * w).max(1e-9);
    [tu - nominal[0], tw - nominal[1], tq - nominal[2], d_v]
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
    let (lim_u, lim_q) = (s.vehicle.limits().f_u, s.vehicle.limits().f_q);
    let dt = s.sample_time;
    let n = s.steps();
    let mut law = Law::new(s);

    // Eq. (35) forces (nominal masses) as accelerations of the true plant.
    let (fu_c, fu_s) = (-0.2 * nom.m11, 0.1 * nom.m22);
    let (fw_s, fw_c) = (-0.2 * nom.m11, 0.1 * nom.m22);
    let fq = -0.1 * nom.m33;

    // Plant state.
    let i = &s.initial;
    let (mut x, mut z, mut th, mut u, mut w, mut q) = (i.x, i.z, i.theta, i.u, i.w, i.q);
    let mut metrics = FloorMetrics::new(dt, s.steady_after);

    // True accelerations (plant model + Eq. 35) for sin θ, cos θ and f(t).
    let true_accel = |u: f64, w: f64, q: f64, st: f64, ct: f64, f: f64, fu: f64, fqq: f64| {
        let (t11, t12, t13) = model_terms(&tru, u, w, q);
        let au = t11 + fu / tru.m11;
        let aw = t12;
        let aq = t13 + (fqq - tru.b * tru.l * st) / tru.m33;
        (
            au + (fu_c * ct - fu_s * st) * f / tru.m11,
            aw + (fw_s * st + fw_c * ct) * f / tru.m22,
            aq + fq * f / tru.m33,
        )
    };

    for k in 0..=n {
        let t = k as f64 * dt;
        let (st, ct) = libm::sincos(th);

        // --- Controller 1 (SPEC §5) and saturation ---
        let c = law.command(k, [x, z, th, u, w, q], st);
        let clip = |v: f64, bound: f64| {
            if v.is_nan() {
                0.0
            } else {
                v.clamp(-bound, bound)
            }
        };
        let (f_u, f_q) = (clip(c.f_u, lim_u), clip(c.f_q, lim_q));
        // The model's prediction drives the ESOs.
        let nominal = law.advance(&c, (f_u, f_q), [u, w, q]);

        // --- True uncertainties at t_k and metrics ---
        let f0 = 1.0 + 0.1 * (2.0 * t).sin();
        let (tu, tw, tq) = true_accel(u, w, q, st, ct, f0, f_u, f_q);
        let d = uncertainties([u, w], [tu, tw, tq], nominal);
        metrics.push(&FloorSample {
            t,
            z_e: c.z_e,
            x_e: c.x_e,
            v_e_los: c.v_e_tilde,
            u_err: u - law.u_d,
            applied: (f_u, f_q),
            saturated: (c.f_u.abs() > lim_u, c.f_q.abs() > lim_q),
            eso_error: Some(core::array::from_fn(|j| d[j] - c.d_hat[j])),
        });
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
    metrics.finish([x, z, th, u, w, q])
}
