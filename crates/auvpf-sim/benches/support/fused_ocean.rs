//! The `ocean` scenario (SPEC §11, §14) written as one flat loop, the at-sea kind's floor
//! as `fused.rs` is the paper vehicle's: `uncertain`'s perturbed plant with the Eq. (35)
//! forces, a head current whose speed wanders as a Gauss–Markov process, JONSWAP waves
//! (their Froude–Krylov loads, orbital velocity, diffraction force and pressure head),
//! the `typical` sensors, Controller 1 on what they read, and the force-level actuators'
//! lags and rate limits; the 8-state plant (η, ν, the two lagged forces) integrated by
//! RK4, and every metric of `summary.json` on the **true** errors (the controller's own
//! are the sensors'), as `run.rs`'s `true_errors` measures them.
//!
//! Per sample, in the simulator's order: the waves at the hull centre (the phasor
//! recurrence of `ocean/waves.rs`: an exact evaluation every 1000 samples or after a
//! large move, in between P_j ← P_j·Q_j with Q_j rebuilt, corrected or kept, then the
//! vertical plane's eight kinematic sums); the six sensor channels (sample-and-hold at
//! each one's rate, the bias drift, then the white noise, each from its own stream, the
//! quantum, the DVL's latency ring; the depth cell reads z plus the pressure head);
//! Controller 1 (`fused.rs`'s [`Law`]) on the reading, the force clip; the current's
//! speed and its Gauss–Markov step; the plant's rates at t_k (RK4's first stage and the
//! true uncertainties), the metrics, the rest of the RK4 step.
//!
//! No enums, traits, dispatch or contract: no `Stepper`, `Plant`, `Sensors`, `Current`
//! or `WaveField` object is stepped. The per-run constants are worked out once before
//! the loop, as any hand-written loop would: the current's direction and Gauss–Markov
//! coefficients, each wave component's load, kinematic and Taylor coefficients and its
//! e^{iω_jT} (the same expressions as `WaveField::from_components`, from the components'
//! ω, k, a, ε, β that `WaveField::new` draws: the spectrum's realisation is set-up, not
//! the loop), the sensors' schedules. What the loop calls are pure functions defined
//! once in the core or the simulator: `sin_cos` and `attack_angle` of the core,
//! `elementary`'s functions, `ocean::kinematics::diffraction`. The random streams are
//! only reachable through the simulator's smallest concrete type, [`Rng`]
//! (`Rng::stream`, `standard_normal`: its xoshiro256++ and Box–Muller); the
//! Gauss–Markov updates around it (the current's speed, the channels' bias drift: x and
//! q in `typical`) are written out. The loop keeps its state in plain structs of its
//! own (`Waves`, the sensor `Channel`s, the plant's `Held` sample). The wave
//! recurrence's thresholds are restated here (they are private to `waves.rs`): a change
//! there fails `tests/fused_loop.rs`.
//!
//! What it leaves out is what the frame adds on top: the controller's trait and registry
//! dispatch and its measurement contract (the finite checks), the stepper's switches
//! (sensors, faults, supervisor, navigator, recording), the plant's at-sea generality
//! (the sea's `Option`s, the vehicle and disturbance matches, `SeaSample`, state
//! conversions), the wave field's cache of the sample (the pressure cell and the plant
//! both ask for it), the sensors' bookkeeping for a navigator (arrivals, ages), the
//! divergence and surfacing checks (the test checks that `ocean` has neither), and the
//! metrics' overflow-safe generality; so the ratio of `simulate` to this loop
//! (`examples/floor.rs`, `scripts/perf-vs.sh`) measures the frame at sea. It is checked
//! against `simulate` bit for bit (`tests/fused_loop.rs`).

use super::fused::{model_terms, uncertainties, FloorMetrics, FloorSample, FusedOutcome, Law};
use auvpf_core::guidance::GuidanceKind;
use auvpf_core::math::{sin_cos, wrap_angle};
use auvpf_core::model::{attack_angle, VehicleParams};
use auvpf_sim::controllers::ControllerKind;
use auvpf_sim::elementary;
use auvpf_sim::navigation::NavigationKind;
use auvpf_sim::ocean::kinematics::diffraction;
use auvpf_sim::ocean::spheroid::shape_factors;
use auvpf_sim::ocean::waves::WaveComponent;
use auvpf_sim::ocean::{
    CurrentProfile, SurfaceMode, WaveField, WaveKinematics, GRAVITY, SEA_WATER_DENSITY,
};
use auvpf_sim::rng::{streams, Rng};
use auvpf_sim::scenario::DisturbanceKind;
use auvpf_sim::sensors::{ChannelParams, DepthKind};
use auvpf_sim::vehicles::registry::VehicleConfig;
use auvpf_sim::Scenario;

/// `waves.rs`'s thresholds: an exact evaluation at least every `RESYNC` samples, the
/// recurrence while k_max|ζ| ≤ `TAYLOR_LIMIT`, Q_j corrected while k_max|δ| ≤
/// `DELTA_LIMIT` (to first order below `LINEAR_LIMIT`), rebuilt every `REBUILD`
/// samples; components with k z > `DEAD` dropped at an exact evaluation.
const RESYNC: u32 = 1000;
const TAYLOR_LIMIT: f64 = 0.05;
const DELTA_LIMIT: f64 = 1e-3;
const LINEAR_LIMIT: f64 = 1e-7;
const REBUILD: u32 = 50;
const DEAD: f64 = 600.0;

/// Four wave components' per-sample data (lane l = component 4b + l; the last block
/// padded with zeros), as `waves.rs` lays them out, so that the lane sums add in its
/// order.
#[derive(Debug, Clone, Copy, Default)]
struct Block {
    /// The phasors P_j and their step multipliers Q_j.
    re: [f64; 4],
    im: [f64; 4],
    q_re: [f64; 4],
    q_im: [f64; 4],
    /// e^{iω_j T}.
    rot_re: [f64; 4],
    rot_im: [f64; 4],
    /// (−k_j)^n/n!, n = 1 … 6.
    taylor: [[f64; 4]; 6],
    /// The loads' coefficients (× Im P, Re P, Im P).
    gx: [f64; 4],
    gz: [f64; 4],
    gm: [f64; 4],
    /// cos β_j, sin β_j.
    cb: [f64; 4],
    sb: [f64; 4],
    /// The vertical plane's kinematic coefficients: v_x (× Re P), v_z (× Im), a_x
    /// (× Im), a_z (× Re), the pressure head (× Re), ∂_x a_x (× Re), ∂_x a_z (× Im),
    /// ∂_z a_z (× Re).
    kin: [[f64; 4]; 8],
}

/// The waves at the hull centre: the components, their blocks and the recurrence's state
/// (the last position, the samples since the exact evaluation, the last step ζ).
struct Waves {
    components: Vec<WaveComponent>,
    blocks: Vec<Block>,
    cos_beta: f64,
    k_max: f64,
    dt: f64,
    last: Option<(f64, f64)>,
    since_exact: u32,
    last_zeta: Option<(f64, f64)>,
}

/// The lane sums of a [f64; 4], pairwise as `waves.rs` adds them.
#[inline(always)]
fn lanes(a: [f64; 4]) -> f64 {
    (a[0] + a[1]) + (a[2] + a[3])
}

impl Waves {
    /// The per-run coefficients of `field`'s components for a hull of volume `v` and
    /// focal half-distance `c` (m³, m), sampled every `dt` s, heading `heading` rad.
    fn new(field: &WaveField, (v, c): (f64, f64), heading: f64, dt: f64) -> Self {
        let components = field.components().to_vec();
        let rg = SEA_WATER_DENSITY * GRAVITY;
        let mut blocks = vec![Block::default(); components.len().div_ceil(4)];
        for (j, w) in components.iter().enumerate() {
            let (b, l) = (&mut blocks[j / 4], j % 4);
            let (cb, sb) = (elementary::cos(w.direction), elementary::sin(w.direction));
            let (g, dg) = shape_factors(-c * w.k * cb);
            (b.rot_im[l], b.rot_re[l]) = elementary::sin_cos(w.omega * dt);
            let mut term = 1.0;
            for (n, t) in b.taylor.iter_mut().enumerate() {
                term *= -w.k / (n as f64 + 1.0);
                t[l] = term;
            }
            b.gx[l] = -v * w.k * cb * g * rg * w.amplitude;
            b.gz[l] = v * w.k * g * rg * w.amplitude;
            b.gm[l] = -v * c * w.k * dg * rg * w.amplitude;
            (b.cb[l], b.sb[l]) = (cb, sb);
            let (aw, aw2) = (w.amplitude * w.omega, w.amplitude * w.omega * w.omega);
            let awk = aw2 * w.k;
            let coefficients = [
                aw * cb,
                aw,
                -aw2 * cb,
                aw2,
                w.amplitude,
                awk * cb * cb,
                awk * cb,
                -awk,
            ];
            for (kin, value) in b.kin.iter_mut().zip(coefficients) {
                kin[l] = value;
            }
        }
        Self {
            blocks,
            cos_beta: elementary::cos(heading),
            k_max: components.iter().map(|w| w.k).fold(0.0, f64::max),
            components,
            dt,
            last: None,
            since_exact: 0,
            last_zeta: None,
        }
    }

    /// The loads (X, Z, M: earth axes at θ = 0) and the flow at sample `k` for the hull
    /// centre at (`x`, 0, `z`): by the recurrence from the last sample's, or exactly.
    /// Out of line: inlined, the loop around it executed 13 M more instructions per
    /// 150-s run (callgrind), its state spilled around the blocks' passes.
    #[inline(never)]
    fn sample(&mut self, k: u64, x: f64, z: f64) -> ([f64; 3], WaveKinematics) {
        let z = z.max(0.0);
        let k2 = self.k_max * self.k_max;
        let step = match self.last {
            Some((lx, lz)) if self.since_exact < RESYNC => {
                let zeta = (z - lz, self.cos_beta * (x - lx));
                (k2 * (zeta.0 * zeta.0 + zeta.1 * zeta.1) <= TAYLOR_LIMIT * TAYLOR_LIMIT)
                    .then_some(zeta)
            }
            _ => None,
        };
        let loads = match step {
            Some(zeta) => {
                let loads = self.advance(zeta);
                self.since_exact += 1;
                loads
            }
            None => {
                let loads = self.anchor(k, x, z);
                self.since_exact = 0;
                self.last_zeta = None;
                loads
            }
        };
        self.last = Some((x, z));
        (loads, self.kinematics())
    }

    /// Every phasor recomputed at (t_k, x, 0, z) with trigonometry; the loads.
    fn anchor(&mut self, k: u64, x: f64, z: f64) -> [f64; 3] {
        let (t, y) = (k as f64 * self.dt, 0.0);
        for (j, w) in self.components.iter().enumerate() {
            let (b, l) = (&mut self.blocks[j / 4], j % 4);
            let decay = w.k * z;
            let (s, c) =
                elementary::sin_cos(w.omega * t + w.phase - w.k * b.cb[l] * x - w.k * b.sb[l] * y);
            let mag = if decay > DEAD {
                0.0
            } else {
                elementary::exp(-decay)
            };
            b.re[l] = mag * c;
            b.im[l] = mag * s;
        }
        let (mut ax, mut az, mut am) = ([0.0; 4], [0.0; 4], [0.0; 4]);
        for b in &self.blocks {
            for l in 0..4 {
                ax[l] += b.gx[l] * b.im[l];
                az[l] += b.gz[l] * b.re[l];
                am[l] += b.gm[l] * b.im[l];
            }
        }
        [lanes(ax), lanes(az), lanes(am)]
    }

    /// One step of the recurrence for the move ζ = (Δz, cos β Δx): Q_j kept (the step
    /// repeats), corrected by e^{−k_j δ} (δ the step's change; to first order when tiny)
    /// or rebuilt from e^{iω_jT} and the order-6 series in ζ; then P_j ← P_j·Q_j.
    #[inline(always)]
    fn advance(&mut self, zeta: (f64, f64)) -> [f64; 3] {
        let last = if self.since_exact.is_multiple_of(REBUILD) {
            None
        } else {
            self.last_zeta
        };
        let k2 = self.k_max * self.k_max;
        let loads = match last {
            Some(prev) if prev == zeta => self.step::<0>(&[(0.0, 0.0); 6]),
            Some(prev) => {
                let d = (zeta.0 - prev.0, zeta.1 - prev.1);
                let size2 = k2 * (d.0 * d.0 + d.1 * d.1);
                if size2 <= LINEAR_LIMIT * LINEAR_LIMIT {
                    self.step::<3>(&[d; 6])
                } else if size2 <= DELTA_LIMIT * DELTA_LIMIT {
                    self.step::<1>(&powers(d))
                } else {
                    self.step::<2>(&powers(zeta))
                }
            }
            None => self.step::<2>(&powers(zeta)),
        };
        self.last_zeta = Some(zeta);
        loads
    }

    /// The blocks' update (`MODE` 0 keep, 1 correct, 2 rebuild, 3 correct to first order
    /// Q_j, `zp` the powers of δ or ζ), P_j ← P_j·Q_j and the loads.
    #[inline(always)]
    // The lane index l addresses a dozen arrays of the block in step.
    #[allow(clippy::needless_range_loop)]
    fn step<const MODE: u8>(&mut self, zp: &[(f64, f64); 6]) -> [f64; 3] {
        let (mut sx, mut sz, mut sm) = ([0.0; 4], [0.0; 4], [0.0; 4]);
        for b in &mut self.blocks {
            let t = &b.taylor;
            for l in 0..4 {
                if MODE == 3 {
                    let er = 1.0 + t[0][l] * zp[0].0;
                    let ei = t[0][l] * zp[0].1;
                    let (qr, qi) = (b.q_re[l], b.q_im[l]);
                    b.q_re[l] = qr * er - qi * ei;
                    b.q_im[l] = qr * ei + qi * er;
                } else if MODE == 1 {
                    let er = 1.0 + t[0][l] * zp[0].0 + t[1][l] * zp[1].0 + t[2][l] * zp[2].0;
                    let ei = t[0][l] * zp[0].1 + t[1][l] * zp[1].1 + t[2][l] * zp[2].1;
                    let (qr, qi) = (b.q_re[l], b.q_im[l]);
                    b.q_re[l] = qr * er - qi * ei;
                    b.q_im[l] = qr * ei + qi * er;
                } else if MODE == 2 {
                    let er = 1.0
                        + t[0][l] * zp[0].0
                        + t[1][l] * zp[1].0
                        + t[2][l] * zp[2].0
                        + t[3][l] * zp[3].0
                        + t[4][l] * zp[4].0
                        + t[5][l] * zp[5].0;
                    let ei = t[0][l] * zp[0].1
                        + t[1][l] * zp[1].1
                        + t[2][l] * zp[2].1
                        + t[3][l] * zp[3].1
                        + t[4][l] * zp[4].1
                        + t[5][l] * zp[5].1;
                    let (rr, ri) = (b.rot_re[l], b.rot_im[l]);
                    b.q_re[l] = rr * er - ri * ei;
                    b.q_im[l] = rr * ei + ri * er;
                }
                let (qr, qi) = (b.q_re[l], b.q_im[l]);
                let (pr, pi) = (b.re[l], b.im[l]);
                let (nr, ni) = (pr * qr - pi * qi, pr * qi + pi * qr);
                b.re[l] = nr;
                b.im[l] = ni;
                sx[l] += b.gx[l] * ni;
                sz[l] += b.gz[l] * nr;
                sm[l] += b.gm[l] * ni;
            }
        }
        [lanes(sx), lanes(sz), lanes(sm)]
    }

    /// The vertical plane's flow at the hull centre from the current phasors: eight sums,
    /// in two passes of four so that the lane sums stay in registers.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)]
    fn kinematics(&self) -> WaveKinematics {
        let mut acc = [[0.0f64; 4]; 8];
        for b in &self.blocks {
            let (re, im, c) = (&b.re, &b.im, &b.kin);
            for l in 0..4 {
                acc[0][l] += c[0][l] * re[l];
                acc[1][l] += c[1][l] * im[l];
                acc[2][l] += c[2][l] * im[l];
                acc[3][l] += c[3][l] * re[l];
            }
        }
        for b in &self.blocks {
            let (re, im, c) = (&b.re, &b.im, &b.kin);
            for l in 0..4 {
                acc[4][l] += c[4][l] * re[l];
                acc[5][l] += c[5][l] * re[l];
                acc[6][l] += c[6][l] * im[l];
                acc[7][l] += c[7][l] * re[l];
            }
        }
        let [vx, vz, ax, az, head, gxx, gxz, gzz] = acc.map(lanes);
        WaveKinematics {
            velocity: [vx, 0.0, vz],
            acceleration: [ax, 0.0, az],
            acceleration_gradient: [[gxx, 0.0, gxz], [0.0; 3], [gxz, 0.0, gzz]],
            pressure_head: head,
        }
    }
}

/// v, v², …, v⁶ of the complex number v = (Re, Im), for the Taylor series of e^{−k ζ}
/// (a function, not a closure: the closure stayed out of line).
#[inline(always)]
fn powers(v: (f64, f64)) -> [(f64, f64); 6] {
    let mut p = [(0.0, 0.0); 6];
    p[0] = v;
    for n in 1..6 {
        let (a, b) = p[n - 1];
        p[n] = (a * v.0 - b * v.1, a * v.1 + b * v.0);
    }
    p
}

/// (φ, σ√(1 − φ²)) of a Gauss–Markov process (σ = `sd`, τ = `tau`) over `dt` s, as
/// `gauss_markov.rs` works them out; (1, 0) when σ = 0.
fn gauss_markov(sd: f64, tau: f64, dt: f64) -> (f64, f64) {
    if sd == 0.0 {
        return (1.0, 0.0);
    }
    let phi = elementary::exp(-dt / tau);
    (phi, sd * (-elementary::exp_m1(-2.0 * dt / tau)).sqrt())
}

/// A sensor bias drift: a Gauss–Markov process from 0, advanced over the time since the
/// channel's last update (its (φ, gain) worked out again only when that time changes).
struct Drift {
    sd: f64,
    tau: f64,
    /// The last step, s, and its (φ, gain).
    cached: (f64, f64, f64),
    value: f64,
    rng: Rng,
}

/// One sensor channel: its schedule, held reading, noise and bias and latency ring.
struct Channel {
    every_sample: bool,
    /// Samples per tick, 1/(f T); the next tick and the sample it falls on.
    period: f64,
    tick: u64,
    next_update: u64,
    last_update: u64,
    held: f64,
    has_bias: bool,
    bias: f64,
    noise_sd: f64,
    quantum: f64,
    noise: Rng,
    drift: Option<Drift>,
    dt: f64,
    ring: Vec<f64>,
    head: usize,
}

impl Channel {
    /// Channel `i` (x, z, θ, u, w, q) of `p` with its noise scaled by `noise_scale`,
    /// streams of `seed`, sampled every `dt` s.
    fn new(p: &ChannelParams, i: usize, seed: u64, noise_scale: f64, dt: f64) -> Self {
        let latency = (p.latency / dt).round() as usize;
        Self {
            every_sample: p.rate * dt >= 1.0,
            period: 1.0 / (p.rate * dt),
            tick: 0,
            next_update: 0,
            last_update: 0,
            held: 0.0,
            has_bias: p.bias != 0.0 || p.bias_sd > 0.0,
            bias: p.bias,
            noise_sd: p.noise_sd * noise_scale,
            quantum: p.quantum,
            noise: Rng::stream(seed, streams::SENSOR_NOISE[i]),
            drift: (p.bias_sd > 0.0).then(|| {
                let (phi, gain) = gauss_markov(p.bias_sd, p.bias_tau, dt);
                Drift {
                    sd: p.bias_sd,
                    tau: p.bias_tau,
                    cached: (dt, phi, gain),
                    value: 0.0,
                    rng: Rng::stream(seed, streams::SENSOR_BIAS[i]),
                }
            }),
            dt,
            ring: vec![0.0; if latency > 0 { latency + 1 } else { 0 }],
            head: 0,
        }
    }

    /// What the channel delivers at sample `k` of the value `truth`: a new reading at
    /// its update instants (truth + bias + drift + noise, quantised), held in between,
    /// delayed by its latency.
    #[inline(always)]
    fn measure(&mut self, k: u64, truth: f64) -> f64 {
        let updated = self.every_sample
            || (k >= self.next_update && {
                while self.next_update <= k {
                    self.tick += 1;
                    self.next_update = (self.tick as f64 * self.period - 1e-6).ceil() as u64;
                }
                true
            });
        if updated {
            let mut y = truth;
            if self.has_bias {
                let drift = match &mut self.drift {
                    Some(d) => {
                        let dt = k.saturating_sub(self.last_update) as f64 * self.dt;
                        if d.sd == 0.0 || !(dt.is_finite() && dt > 0.0) {
                            d.value
                        } else {
                            if dt != d.cached.0 {
                                let (phi, gain) = gauss_markov(d.sd, d.tau, dt);
                                d.cached = (dt, phi, gain);
                            }
                            let (_, phi, gain) = d.cached;
                            d.value = phi * d.value + gain * d.rng.standard_normal();
                            d.value
                        }
                    }
                    None => 0.0,
                };
                y += self.bias + drift;
            }
            if self.noise_sd > 0.0 {
                y += self.noise_sd * self.noise.standard_normal();
            }
            if self.quantum > 0.0 {
                let q = self.quantum * (y / self.quantum).round();
                y = if q.is_finite() { q } else { y };
            }
            self.last_update = k;
            self.held = y;
        }
        if self.ring.is_empty() {
            return self.held;
        }
        if k == 0 {
            self.ring.fill(self.held);
        }
        self.ring[self.head] = self.held;
        self.head += 1;
        if self.head == self.ring.len() {
            self.head = 0;
        }
        self.ring[self.head]
    }
}

/// What the plant's rates hold over a sample (the water's earth velocity, current plus
/// orbital, m/s; the waves' loads, N and N·m, and flow; the commands, N and N·m) and the
/// run's constants they need.
struct Held<'a> {
    tru: &'a VehicleParams,
    /// 1/m11, 1/m22, 1/m33 of the true plant.
    inv_m: [f64; 3],
    /// Eq. (35)'s −0.2 m11, 0.1 m22, −0.1 m33 of the nominal model.
    eq35: (f64, f64, f64),
    added_mass: &'a [[f64; 3]; 3],
    /// (1/τ, rate limit) of the F_u and F_q lags.
    lags: ((f64, f64), (f64, f64)),
    water: (f64, f64),
    loads: [f64; 3],
    flow: &'a WaveKinematics,
    command: (f64, f64),
}

impl Held<'_> {
    /// ẏ at y = (x, z, θ, u, w, q, F_u, F_q) with (sin θ, cos θ) and Eq. (35)'s f(t) = `f`.
    #[inline(always)]
    fn rates(&self, y: &[f64; 8], (st, ct): (f64, f64), f: f64) -> [f64; 8] {
        let [_, _, _, u, w, q, fu, fq] = *y;
        let (tru, inv_m, (surge, heave, pitch)) = (self.tru, self.inv_m, self.eq35);
        let ((vx, vz), loads) = (self.water, self.loads);
        // The water's velocity at the hull in body axes, and its rate.
        let (uf, wf) = (vx * ct - vz * st, vx * st + vz * ct);
        let (ucd, wcd) = (-q * wf, q * uf);
        // The waves' loads in body axes and the diffraction force.
        let (dx, dz, dm) = diffraction(self.added_mass, self.flow, (st, ct));
        let wx = loads[0] * ct - loads[1] * st + dx;
        let wz = loads[0] * st + loads[1] * ct + dz;
        let wm = loads[2] + dm;
        // The true model on the relative velocity with the lagged forces, Eq. (35).
        let (t11, t12, t13) = model_terms(tru, u - uf, w - wf, q);
        let (mu, mw, mq) = (
            t11 + fu / tru.m11,
            t12,
            t13 + (fq - tru.b * tru.l * st) / tru.m33,
        );
        let (du, dw, dq) = (
            (surge * ct - heave * st) * f / tru.m11,
            (surge * st + heave * ct) * f / tru.m22,
            pitch * f / tru.m33,
        );
        let ((inv_tau_u, limit_u), (inv_tau_q, limit_q)) = self.lags;
        [
            u * ct + w * st,
            -u * st + w * ct,
            q,
            mu + du + wx * inv_m[0] + ucd,
            mw + dw + wz * inv_m[1] + wcd,
            mq + dq + wm * inv_m[2],
            ((self.command.0 - fu) * inv_tau_u).clamp(-limit_u, limit_u),
            ((self.command.1 - fq) * inv_tau_q).clamp(-limit_q, limit_q),
        ]
    }
}

/// Runs the scenario `s`, which must be `ocean` with `--set` changes of numbers only
/// (the paper vehicle, Controller 1 with LOS guidance on the tanh path, the Eq. 35
/// disturbance, a uniform current with Gauss–Markov gusts, long-crested waves with their
/// kinematics, non-ideal sensors with a pressure depth cell, both force lags on, no
/// accelerometers, navigator, supervisor or faults, one RK4 step per sample).
pub fn run(s: &Scenario) -> FusedOutcome {
    assert_eq!(
        s.rk4_substeps, 1,
        "the ocean floor does one RK4 step per sample"
    );
    assert!(
        matches!(s.vehicle, VehicleConfig::Paper(_)),
        "the ocean floor runs the paper vehicle"
    );
    let g = &s.controller.guidance;
    assert!(
        s.controller.kind == ControllerKind::EsoNtdBackstepping
            && g.kind == GuidanceKind::Los
            && g.gamma_delta == 0.0,
        "the ocean floor runs Controller 1 with LOS guidance and a fixed look-ahead"
    );
    assert_eq!(
        s.disturbance.kind,
        DisturbanceKind::Eq35,
        "the ocean floor has the Eq. (35) disturbance"
    );
    let (current, waves) = (&s.ocean.current, &s.ocean.waves);
    assert!(
        current.gm_sd > 0.0
            && current.profile == CurrentProfile::Uniform
            && s.ocean.current_schedule.is_empty(),
        "the ocean floor's current is uniform with Gauss–Markov gusts (gm_sd > 0)"
    );
    assert!(
        !waves.is_calm() && waves.kinematics && waves.spreading == 0.0,
        "the ocean floor's waves are long-crested (spreading = 0) with their kinematics"
    );
    assert_ne!(
        s.ocean.surface,
        SurfaceMode::Float,
        "the ocean floor's hull does not float"
    );
    assert!(
        s.sensors.z.kind == DepthKind::Pressure
            && s.sensors.acc_u.is_none()
            && s.sensors.acc_w.is_none(),
        "the ocean floor reads depth by pressure and has no accelerometers"
    );
    assert!(
        s.navigation.kind == NavigationKind::None && s.supervisor.is_none() && s.faults.is_empty(),
        "the ocean floor has no navigator, supervisor or faults"
    );
    let lags = s.actuators.expect("the ocean floor's force lags");
    assert!(
        lags.f_u.tau > 0.0 && lags.f_q.tau > 0.0,
        "the ocean floor lags both forces (tau > 0)"
    );

    let nom: VehicleParams = *s.vehicle.model();
    let tru: VehicleParams = s.plant.scale.apply(&nom).unwrap();
    let (lim_u, lim_q) = (s.vehicle.limits().f_u, s.vehicle.limits().f_q);
    let dt = s.sample_time;
    let n = s.steps();
    // RK4's step and its fractions, as `rk4::StepSize` works them out.
    let (h, half, sixth) = (dt, dt / 2.0, dt / 6.0);
    let mut law = Law::new(s);
    let mut metrics = FloorMetrics::new(dt, s.steady_after);

    // Eq. (35)'s force factors (nominal masses) and the true plant's inverse masses.
    let (surge, heave, pitch) = (-0.2 * nom.m11, 0.1 * nom.m22, -0.1 * nom.m33);
    let inv_m = [1.0 / tru.m11, 1.0 / tru.m22, 1.0 / tru.m33];
    // The force lags: 1/τ and the rate limits (none: +∞).
    let lag = |l: &auvpf_sim::actuators::ActuatorLag| {
        let limit = if l.rate_limit > 0.0 {
            l.rate_limit
        } else {
            f64::INFINITY
        };
        (1.0 / l.tau, limit)
    };
    let (lag_u, lag_q) = (lag(&lags.f_u), lag(&lags.f_q));

    // The current: its direction, the Gauss–Markov part's stationary start and step.
    let (se, ce) = elementary::sin_cos(current.elevation);
    let (_, cd) = elementary::sin_cos(current.direction);
    let (dir_x, dir_z) = (ce * cd, -se);
    let mut gusts = Rng::stream(current.seed, streams::CURRENT);
    let mut gust = current.gm_sd * gusts.standard_normal();
    let (gust_phi, gust_gain) = gauss_markov(current.gm_sd, current.gm_tau, dt);

    // The waves and the hull's added mass (the diffraction force's M_A).
    let hull = s.vehicle.geometry();
    let field = WaveField::new(waves, hull, dt).expect("valid waves");
    let mut sea = Waves::new(&field, (hull.volume(), hull.focal()), waves.heading, dt);
    let a = hull.added_mass();
    let added_mass = [
        [a.surge, 0.0, 0.0],
        [0.0, a.heave, 0.0],
        [0.0, 0.0, a.pitch],
    ];

    // The sensors.
    let cfg = &s.sensors;
    let mut channels: [Channel; 6] = {
        let c = cfg.channels();
        core::array::from_fn(|i| Channel::new(c[i], i, cfg.seed, cfg.noise_scale, dt))
    };

    // Plant state: (x, z, θ, u, w, q, F_u, F_q), the forces lagged from rest.
    let i = &s.initial;
    let mut y = [i.x, i.z, i.theta, i.u, i.w, i.q, 0.0, 0.0];

    for k in 0..=n {
        let t = k as f64 * dt;
        let [x, z, th, u, w, q, _, _] = y;

        // --- The waves at the hull centre, then the sensors' reading ---
        let (loads, flow) = sea.sample(k, x, z);
        let [c0, c1, c2, c3, c4, c5] = &mut channels;
        let m = [
            c0.measure(k, x),
            c1.measure(k, z + flow.pressure_head),
            c2.measure(k, th),
            c3.measure(k, u),
            c4.measure(k, w),
            c5.measure(k, q),
        ];

        // --- Controller 1 on the reading, the force clip; the ESOs and NTD advance ---
        let c = law.command(k, m, libm::sin(m[2]));
        let clip = |v: f64, bound: f64| {
            if v.is_nan() {
                0.0
            } else {
                v.clamp(-bound, bound)
            }
        };
        let (f_u, f_q) = (clip(c.f_u, lim_u), clip(c.f_q, lim_q));
        law.advance(&c, (f_u, f_q), [m[3], m[4], m[5]]);

        // --- The true errors against the controller's virtual target ---
        let (sf, cf) = c.sin_cos_v_f;
        let (ex, ez) = (x - c.target.0, z - c.target.1);
        let (x_e, z_e) = (ex * cf - ez * sf, ex * sf + ez * cf);
        let v_e = wrap_angle(th - attack_angle(u, w) - c.v_f);

        // --- The current of the sample, its Gauss–Markov step ---
        let speed = (current.speed + gust).clamp(current.min, current.max);
        gust = gust_phi * gust + gust_gain * gusts.standard_normal();
        let (vx, vz) = (
            speed * dir_x + flow.velocity[0],
            speed * dir_z + flow.velocity[2],
        );

        // --- The plant's rates (loads and flow held over the sample) ---
        let at = |t: f64| 1.0 + 0.1 * elementary::sin(2.0 * t);
        let held = Held {
            tru: &tru,
            inv_m,
            eq35: (surge, heave, pitch),
            added_mass: &added_mass,
            lags: (lag_u, lag_q),
            water: (vx, vz),
            loads,
            flow: &flow,
            command: (f_u, f_q),
        };
        let deriv = |y: &[f64; 8], trig: (f64, f64), f: f64| held.rates(y, trig, f);
        let (st, ct) = sin_cos(th);
        let k1s = deriv(&y, (st, ct), at(t));

        // --- True uncertainties at t_k (the nominal model at the true state) and metrics ---
        let (n11, n12, n13) = model_terms(&nom, u, w, q);
        let nominal = [
            n11 + f_u / nom.m11,
            n12,
            n13 + (f_q - nom.b * nom.l * st) / nom.m33,
        ];
        let d = uncertainties([u, w], [k1s[3], k1s[4], k1s[5]], nominal);
        metrics.push(&FloorSample {
            t,
            z_e,
            x_e,
            v_e_los: wrap_angle(v_e - c.v_los),
            u_err: u - law.u_d,
            applied: (f_u, f_q),
            saturated: (c.f_u.abs() > lim_u, c.f_q.abs() > lim_q),
            eso_error: Some(core::array::from_fn(|j| d[j] - c.d_hat[j])),
        });
        if k == n {
            break;
        }

        // --- The rest of the RK4 step, inputs held (SPEC §5) ---
        let stage =
            |kk: &[f64; 8], c: f64| -> [f64; 8] { core::array::from_fn(|j| y[j] + c * kk[j]) };
        let mid = at(t + half);
        let y2 = stage(&k1s, half);
        let k2s = deriv(&y2, sin_cos(y2[2]), mid);
        let y3 = stage(&k2s, half);
        let k3s = deriv(&y3, sin_cos(y3[2]), mid);
        let y4 = stage(&k3s, h);
        let k4s = deriv(&y4, sin_cos(y4[2]), at(t + h));
        y = core::array::from_fn(|j| {
            y[j] + sixth * (k1s[j] + 2.0 * k2s[j] + 2.0 * k3s[j] + k4s[j])
        });
    }
    metrics.finish([y[0], y[1], y[2], y[3], y[4], y[5]])
}
