//! Batched runs (issue 31, item 3): up to `L` runs of the paper's vertical-plane closed
//! loop stepped in lock-step, one run per lane of a structure of arrays ([`lanes`]), each
//! run's outcome bit for bit what [`crate::run::simulate`] gives it.
//!
//! # What the lanes run
//! A scenario is in scope ([`scope`]) when it is the paper's vertical-plane closed loop up
//! to numbers: the paper vehicle, Controller 1 (`eso-ntd-backstepping`, SPEC §5: Eq. 3–20
//! with the LOS law of Eq. 8, the ESOs of Eq. 6, the NTD of Eq. 15), the tanh path of
//! Eq. (36) or the sine path of §5.3, any disturbance (none, Eq. 35, §5.3's Case 1 and
//! Case 2), one RK4 step per sample, ideal sensors, no faults, supervisor, navigator,
//! actuators or sea: `uncertain`, `case1`, `case2`, `high-bandwidth` and their sweeps.
//! Its initial state, plant scales, gains, ESO bandwidths, NTD parameters, path numbers,
//! disturbance seed, duration, sample time and steady window may be anything. Anything
//! else (the step path of `nominal`, another controller or vehicle, the sea) runs the
//! scalar [`crate::run::simulate`], per run.
//!
//! Lanes of one batch share the sample time T (s) and the number of samples, so every
//! function of t alone (Eq. 35's f(t) = 1 + 0.1 sin 2t) is evaluated once per instant for
//! all lanes, exactly as the scalar run evaluates it.
//!
//! # Exactness
//! The step is the scalar loop's arithmetic written once over [`lanes::Lanes`], each
//! expression in the scalar code's order (`benches/support/fused.rs` is the map; the
//! scalar sources are `auvpf_core::controller::eso_ntd`, `frame`, `observers`,
//! `differentiator`, `guidance::los`, `path::{TanhPath, SinePath}`, `plant::calm` and
//! `disturbance::{eq35, case1, case2}`, Case 2 with each lane's own seeded noise drawn as
//! `Plant::step` draws it). sin/cos (with `libm`'s argument reduction up to 2²⁰·π/2),
//! atan and atan2 are `libm`'s algorithms ported to lanes (`transcendental`, tested bit
//! for bit against `libm`); tanh and the rare arguments are the scalar functions lane by
//! lane; the disturbances' glibc [`crate::elementary::sin`] and `cos` of t alone are
//! evaluated once per instant for all lanes. Case 2's noisy phases (at t, t + h/2 and
//! t + h; from the switch on its cos 0.1t, sin 0.1t, sin 0.2t at those instants) and
//! its Box–Muller sines and cosines go through `glibc`, a lane port of glibc's own sin
//! and cos (its FMA build, where that is what the scalar calls get; else the scalar
//! calls), each sample's in two calls; the Box–Muller logarithms stay scalar
//! ([`crate::rng::Rng::box_muller_inputs`]). The metrics are the scalar
//! [`crate::metrics::MetricsAccumulator`], one per lane, fed the same [`MetricSample`].
//! A lane that meets anything the batched loop does not model (a non-finite command or
//! state, a hull within reach of the surface) is re-run by the scalar loop, so its
//! failure (or surfacing) is reported exactly as the scalar run reports it.
//! `tests/batch.rs` checks every metric's bits against the scalar run.

mod glibc;
pub mod lanes;
mod sincostab;
mod transcendental;

use crate::disturbance::{Disturbance, SampleNoise};
use crate::metrics::{MetricSample, MetricsAccumulator};
use crate::recorder::NullSink;
use crate::run::{RunError, RunOutcome};
use crate::scenario::{PathConfig, Scenario};
use auvpf_core::math::{atan2, tanh, wrap_angle, ELEMENTARY_IS_LIBM};
use auvpf_core::model::VehicleParams;
use lanes::Lanes;
use transcendental::{atan, attack_angle, sin_cos};

/// The lane counts a batch may have (`--lanes`).
pub const LANE_CHOICES: [usize; 4] = [1, 2, 4, 8];

/// Checks a lane count given as `key` (the option's name, for the message).
pub fn check_lanes(key: &str, lanes: u64) -> Result<usize, String> {
    LANE_CHOICES
        .iter()
        .copied()
        .find(|&l| l as u64 == lanes)
        .ok_or_else(|| format!("{key}: must be one of 1, 2, 4, 8 (runs per batch), got {lanes}"))
}

/// The keys of a scenario the lanes take from each run, with the path and the disturbance
/// (everything else must be the
/// `uncertain` scenario's).
const LANE_KEYS: [&str; 29] = [
    "name",
    "description",
    "duration",
    "sample_time",
    "steady_after",
    "initial.x",
    "initial.z",
    "initial.theta",
    "initial.u",
    "initial.w",
    "initial.q",
    "initial.omega",
    "plant.scale",
    "path.z0",
    "path.amplitude",
    "path.center",
    "path.width",
    "controller.u_d",
    "controller.delta",
    "controller.k1",
    "controller.k2",
    "controller.k3",
    "controller.k4",
    "controller.eso.omega1",
    "controller.eso.omega2",
    "controller.eso.omega3",
    "controller.eso.omega4",
    "controller.ntd.r",
    "controller.ntd.h",
];

/// The `uncertain` scenario, [`blanked`]: what every in-scope scenario blanks to.
fn reference() -> &'static toml::Table {
    static REF: std::sync::OnceLock<toml::Table> = std::sync::OnceLock::new();
    REF.get_or_init(|| {
        let source = crate::builtin::resolve("uncertain").expect("built-in uncertain");
        let (s, _) = Scenario::load(&source, &[]).expect("built-in uncertain loads");
        blanked(&s).expect("uncertain blanks")
    })
}

/// The scenario's table with every [`LANE_KEYS`] key and the whole path set to 0 and the
/// disturbance kind and seed to `none`, 0 ([`scope`] checks the path's kind).
fn blanked(s: &Scenario) -> Option<toml::Table> {
    let toml::Value::Table(mut t) = toml::Value::try_from(s).ok()? else {
        return None;
    };
    for key in LANE_KEYS {
        crate::keys::set(&mut t, key, toml::Value::Integer(0)).ok()?;
    }
    crate::keys::set(&mut t, "disturbance.seed", toml::Value::Integer(0)).ok()?;
    crate::keys::set(&mut t, "path", toml::Value::Integer(0)).ok()?;
    crate::keys::set(
        &mut t,
        "disturbance.kind",
        toml::Value::String("none".into()),
    )
    .ok()?;
    Some(t)
}

/// Whether the batched loop runs `s` (`Ok`), or why the scalar loop must (see the module
/// documentation for the scope).
pub fn scope(s: &Scenario) -> Result<(), &'static str> {
    use crate::scenario::DisturbanceKind;
    if !matches!(s.path, PathConfig::Tanh(_) | PathConfig::Sine(_)) {
        return Err("the lanes follow the tanh and sine paths only");
    }
    // Every disturbance kind: a new one must be added to the lanes (`Kind`) or refused.
    match s.disturbance.kind {
        DisturbanceKind::None
        | DisturbanceKind::Eq35
        | DisturbanceKind::Case1
        | DisturbanceKind::Case2 => {}
    }
    if s.rk4_substeps != 1 || s.sample_time <= 0.0 {
        return Err("the lanes do one RK4 step per sample");
    }
    match blanked(s) {
        Some(t) if &t == reference() => Ok(()),
        _ => Err("not the paper vehicle with Controller 1 in a calm sea (vehicle, controller, guidance, sea, sensors, faults, supervisor or navigation differ from uncertain's)"),
    }
}

/// Runs every scenario (validated) and returns its outcome, in order: in-scope runs of
/// equal sample time and length `lanes` at a time in lock-step, the others with
/// [`crate::three_d::simulate_scenario`] (metrics only: nothing is recorded). Each outcome
/// equals the scalar run's. `lanes` is one of [`LANE_CHOICES`] (1: all scalar).
pub fn simulate_batch(scenarios: &[&Scenario], lanes: usize) -> Vec<Result<RunOutcome, RunError>> {
    let scalar = |s: &Scenario| crate::three_d::simulate_scenario(s, u64::MAX, &mut NullSink);
    let mut out: Vec<Option<Result<RunOutcome, RunError>>> =
        scenarios.iter().map(|_| None).collect();
    let mut pending: Vec<usize> = Vec::new();
    for (i, s) in scenarios.iter().enumerate() {
        if lanes > 1 && scope(s).is_ok() {
            pending.push(i);
        } else {
            out[i] = Some(scalar(s));
        }
    }
    // Groups of equal (T, samples), in order of first appearance.
    while let Some(&first) = pending.first() {
        let key = (
            scenarios[first].sample_time.to_bits(),
            scenarios[first].steps(),
        );
        let (group, rest): (Vec<usize>, Vec<usize>) = pending
            .iter()
            .partition(|&&i| (scenarios[i].sample_time.to_bits(), scenarios[i].steps()) == key);
        pending = rest;
        for chunk in group.chunks(lanes) {
            let runs: Vec<&Scenario> = chunk.iter().map(|&i| scenarios[i]).collect();
            let results = lock_step(&runs, lanes);
            for (&i, r) in chunk.iter().zip(results) {
                out[i] = Some(match r {
                    Some(o) => Ok(o),
                    None => scalar(scenarios[i]),
                });
            }
        }
    }
    out.into_iter()
        .map(|o| o.expect("every run has an outcome"))
        .collect()
}

/// The lock-step loop alone: the outcomes of `runs` (at most `lanes` ≤ 8, each in
/// [`scope`], all of the first one's sample time and length) stepped together, None
/// for a run it does not take (out of scope, another T or length) or that the scalar
/// loop must re-run (a non-finite value, a hull near the surface). [`simulate_batch`]
/// runs those with the scalar loop.
pub fn lock_step(runs: &[&Scenario], lanes: usize) -> Vec<Option<RunOutcome>> {
    lock_step_on(runs, lanes, Isa::Detected)
}

/// [`lock_step`] compiled for the target's baseline instruction set (SSE2 on x86-64)
/// whatever this CPU has: the loop a CPU without AVX2 runs, so that a test on an AVX2
/// machine covers it too.
pub fn lock_step_baseline(runs: &[&Scenario], lanes: usize) -> Vec<Option<RunOutcome>> {
    lock_step_on(runs, lanes, Isa::Baseline)
}

/// Which compilation of the lock-step loop runs.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Isa {
    /// AVX2 when the CPU has it (x86-64), else the baseline.
    Detected,
    /// The target's baseline (SSE2 on x86-64).
    Baseline,
}

fn lock_step_on(runs: &[&Scenario], lanes: usize, isa: Isa) -> Vec<Option<RunOutcome>> {
    let Some(first) = runs.first() else {
        return Vec::new();
    };
    let fits = |s: &&Scenario| {
        scope(s).is_ok()
            && s.sample_time.to_bits() == first.sample_time.to_bits()
            && s.steps() == first.steps()
            && s.disturbance.kind == first.disturbance.kind
            && core::mem::discriminant(&s.path) == core::mem::discriminant(&first.path)
    };
    if runs.len() > lanes || lanes > 8 || !runs.iter().all(fits) {
        return runs.iter().map(|_| None).collect();
    }
    match lanes {
        1 => run_lanes::<1>(runs, isa),
        2 => run_lanes::<2>(runs, isa),
        3 | 4 => run_lanes::<4>(runs, isa),
        _ => run_lanes::<8>(runs, isa),
    }
}

/// Per-lane constants of one run: the nominal and true models, the gains, the path.
struct Params<const L: usize> {
    /// Nominal Eq. (2) coefficients over the masses: F11 (m22/m11, d11/m11, du2/m11,
    /// du3/m11), F12 (m11/m22, …), F13 ((m22 − m11)/m33, …); masses kg, kg·m²; B·L N·m.
    nom: Model<L>,
    /// The true plant's, likewise.
    tru: Model<L>,
    /// Eq. (35) force coefficients with nominal masses: −0.2 m11, 0.1 m22, −0.1 m33 (kg,
    /// kg·m²).
    eq35: [Lanes<L>; 3],
    /// u_d m/s, Δ m, k1…k4 (1/s).
    u_d: Lanes<L>,
    delta: Lanes<L>,
    k: [Lanes<L>; 4],
    /// ESO bandwidths ω1…ω4, rad/s.
    w: [Lanes<L>; 4],
    /// NTD r (rad/s³) and h (s).
    ntd: (Lanes<L>, Lanes<L>),
    /// Force limits F_u (N), F_q (N·m).
    lim: (Lanes<L>, Lanes<L>),
    /// Tanh path z0 (m), A (–), centre (m), width (m); or (`sine`) the sine path's z0
    /// (m), A (m), wavenumber k (rad/m) and an unused 1.
    path: [Lanes<L>; 4],
    /// The path is the sine path z = z0 + A sin kx (else tanh, Eq. 36).
    sine: bool,
    /// Which disturbance (all lanes one kind).
    kind: Kind,
}

/// The disturbance of a batch (all lanes one kind): none, Eq. (35), §5.3's Case 1 or
/// Case 2 (`disturbance::case1`, `case2`, restated over lanes in [`CaseAt`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    None,
    Eq35,
    Case1,
    Case2,
}

/// §5.3's Case 1 / Case 2 at one instant t for every lane: what `disturbance::case1` and
/// `case2` compute of t and the sample's noise, each term by the same expression, so the
/// functions of t alone (sin 0.1t, cos 0.1t, sin 0.2t; Case 1's early terms) are evaluated
/// once for all lanes, and Case 2's early terms (noisy phases) once per lane and instant.
struct CaseAt<const L: usize> {
    /// Before the switch (t < 75 s): the accelerations (u̇, ẇ, q̇), which do not depend
    /// on the state, m/s², rad/s².
    early: Option<[Lanes<L>; 3]>,
    /// After it: cos 0.1t, sin 0.1t, sin 0.2t.
    late: (f64, f64, f64),
    /// After it, the last terms: Case 1's 0.03, 0.03, 0.03; Case 2's noise n0, n2, n4
    /// (subtracted, subtracted, added).
    tail: [Lanes<L>; 3],
}

/// Case 2's trigonometry at one instant evaluated ahead for every lane ([`case2_trig`]):
/// before the switch the noisy phases sin(0.1t − 0.1 + n1), sin(0.1t − 0.2 + n3),
/// cos(0.1t + 0.1 + n5); from it on (cos 0.1t, sin 0.1t, sin 0.2t). None: not evaluated
/// ahead ([`CaseAt::new`] calls the scalar functions).
#[derive(Clone, Copy, Default)]
struct CaseTrig<const L: usize> {
    phases: Option<[Lanes<L>; 3]>,
    late: Option<(f64, f64, f64)>,
}

impl<const L: usize> CaseAt<L> {
    /// `trig`: Case 2's sines and cosines at t already evaluated ([`case2_trig`]): the
    /// noisy phases for every lane before the switch, (cos 0.1t, sin 0.1t, sin 0.2t)
    /// from it on; else (`CaseTrig::default()`) the scalar calls here.
    #[inline(always)]
    fn new(kind: Kind, t: f64, noise: &[SampleNoise; L], trig: CaseTrig<L>) -> Self {
        use crate::disturbance::CASE_SWITCH_TIME;
        use crate::elementary::{cos, sin};
        let n = |j: usize| Lanes::from_fn(|i| noise[i][j]);
        let case2 = kind == Kind::Case2;
        if t < CASE_SWITCH_TIME {
            let early = if let (true, Some([s1, s3, c5])) = (case2, trig.phases) {
                [(0.03 + n(0)) * s1, (0.03 + n(2)) * s3, (0.03 + n(4)) * c5]
            } else if case2 {
                [
                    Lanes::from_fn(|i| (0.03 + noise[i][0]) * sin(0.1 * t - 0.1 + noise[i][1])),
                    Lanes::from_fn(|i| (0.03 + noise[i][2]) * sin(0.1 * t - 0.2 + noise[i][3])),
                    Lanes::from_fn(|i| (0.03 + noise[i][4]) * cos(0.1 * t + 0.1 + noise[i][5])),
                ]
            } else {
                [
                    Lanes::splat(0.03 * sin(0.1 * t - 0.1)),
                    Lanes::splat(0.03 * sin(0.1 * t - 0.2)),
                    Lanes::splat(0.03 * cos(0.1 * t + 0.1)),
                ]
            };
            return Self {
                early: Some(early),
                late: (0.0, 0.0, 0.0),
                tail: [Lanes::splat(0.0); 3],
            };
        }
        Self {
            early: None,
            late: match trig.late {
                Some(late) => late,
                None => (cos(0.1 * t), sin(0.1 * t), sin(0.2 * t)),
            },
            tail: if case2 {
                [n(0), n(2), n(4)]
            } else {
                [Lanes::splat(0.03); 3]
            },
        }
    }

    /// The accelerations at body velocities (u, w, q).
    #[inline(always)]
    fn accel(&self, u: Lanes<L>, w: Lanes<L>, q: Lanes<L>) -> [Lanes<L>; 3] {
        if let Some(e) = self.early {
            return e;
        }
        let (c1, s1, s2) = self.late;
        let [tu, tw, tq] = self.tail;
        [
            0.03 * u * c1 + 0.04 * s2 + 0.03 * u * u - tu,
            0.04 * w * s1 + 0.03 * c1 - 0.03 * w * w - tw,
            0.03 * q * c1 + 0.04 * s2 - 0.03 * q * q + tq,
        ]
    }
}

/// Eq. (2) of one parameter set per lane, as `auvpf_core::model::Dynamics` holds it.
struct Model<const L: usize> {
    f11: [Lanes<L>; 4],
    f12: [Lanes<L>; 4],
    f13: [Lanes<L>; 4],
    m11: Lanes<L>,
    m22: Lanes<L>,
    m33: Lanes<L>,
    bl: Lanes<L>,
}

impl<const L: usize> Model<L> {
    fn of(p: &[VehicleParams; L]) -> Self {
        let c = |f: &dyn Fn(&VehicleParams) -> f64| Lanes::from_fn(|i| f(&p[i]));
        Self {
            f11: [
                c(&|p| p.m22 / p.m11),
                c(&|p| p.d11 / p.m11),
                c(&|p| p.du2 / p.m11),
                c(&|p| p.du3 / p.m11),
            ],
            f12: [
                c(&|p| p.m11 / p.m22),
                c(&|p| p.d22 / p.m22),
                c(&|p| p.dw2 / p.m22),
                c(&|p| p.dw3 / p.m22),
            ],
            f13: [
                c(&|p| (p.m22 - p.m11) / p.m33),
                c(&|p| p.d33 / p.m33),
                c(&|p| p.dq2 / p.m33),
                c(&|p| p.dq3 / p.m33),
            ],
            m11: c(&|p| p.m11),
            m22: c(&|p| p.m22),
            m33: c(&|p| p.m33),
            bl: c(&|p| p.b * p.l),
        }
    }

    /// F11, F12, F13 (Eq. 2, `Dynamics::f11` …) at (u, w, q).
    #[inline(always)]
    fn f(&self, u: Lanes<L>, w: Lanes<L>, q: Lanes<L>) -> [Lanes<L>; 3] {
        let [a, b, c, d] = self.f11;
        let f11 = -a * w * q - b * u - c * u * u.abs() - d * u * u * u;
        let [a, b, c, d] = self.f12;
        let f12 = a * u * q - b * w - c * w * w.abs() - d * w * w * w;
        let [a, b, c, d] = self.f13;
        let f13 = a * u * w - b * q - c * q * q.abs() - d * q * q * q;
        [f11, f12, f13]
    }
}

/// Han's fhan (SPEC §4), as `auvpf_core::differentiator::fhan`, lane by lane.
#[inline(always)]
fn fhan<const L: usize>(x1: Lanes<L>, x2: Lanes<L>, r: Lanes<L>, h: Lanes<L>) -> Lanes<L> {
    let fsg = |x: Lanes<L>, d: Lanes<L>| ((x + d).sign() - (x - d).sign()) / 2.0;
    let d = r * h * h;
    let a0 = h * x2;
    let y = x1 + a0;
    let a1 = (d * (d + 8.0 * y.abs())).sqrt();
    let a2 = a0 + y.sign() * (a1 - d) / 2.0;
    let a = (a0 + y - a2) * fsg(y, d) + a2;
    -r * (a / d - a.sign()) * fsg(a, d) - r * a.sign()
}

/// Runs `runs` (1 ≤ len ≤ L, in scope, equal T and length) in lock-step; None for a lane
/// the scalar loop must re-run. Missing lanes repeat the first run and are dropped.
fn run_lanes<const L: usize>(runs: &[&Scenario], isa: Isa) -> Vec<Option<RunOutcome>> {
    let s: [&Scenario; L] = core::array::from_fn(|i| *runs.get(i).unwrap_or(&runs[0]));
    let Some(tru) = s
        .iter()
        .map(|s| s.vehicle.true_model(&s.plant.scale).ok().flatten())
        .collect::<Option<Vec<VehicleParams>>>()
    else {
        return runs.iter().map(|_| None).collect();
    };
    let tru: [VehicleParams; L] = core::array::from_fn(|i| tru[i]);
    let nom: [VehicleParams; L] = core::array::from_fn(|i| *s[i].vehicle.model());
    let lane = |f: &dyn Fn(&Scenario) -> f64| Lanes::<L>::from_fn(|i| f(s[i]));
    use crate::scenario::DisturbanceKind as D;
    let kind = match s[0].disturbance.kind {
        D::None => Kind::None,
        D::Eq35 => Kind::Eq35,
        D::Case1 => Kind::Case1,
        D::Case2 => Kind::Case2,
    };
    // As `build::calm_plant` makes them (Case 2's generator seeded per run).
    let mut ds: [Disturbance; L] = core::array::from_fn(|i| match s[i].disturbance.kind {
        D::Case1 => Disturbance::Case1,
        D::Case2 => Disturbance::Case2 {
            rng: crate::rng::Rng::seed(s[i].disturbance.seed),
        },
        D::None | D::Eq35 => Disturbance::None,
    });
    let path_of = |s: &Scenario| match &s.path {
        PathConfig::Tanh(p) => [p.z0, p.amplitude, p.center, p.width],
        PathConfig::Sine(p) => [p.z0, p.amplitude, p.wavenumber, 1.0],
        _ => [f64::NAN; 4],
    };
    let p = Params::<L> {
        nom: Model::of(&nom),
        tru: Model::of(&tru),
        eq35: [
            Lanes::from_fn(|i| -0.2 * nom[i].m11),
            Lanes::from_fn(|i| 0.1 * nom[i].m22),
            Lanes::from_fn(|i| -0.1 * nom[i].m33),
        ],
        u_d: lane(&|s| s.controller.gains.u_d),
        delta: lane(&|s| s.controller.gains.delta),
        k: [
            lane(&|s| s.controller.gains.k1),
            lane(&|s| s.controller.gains.k2),
            lane(&|s| s.controller.gains.k3),
            lane(&|s| s.controller.gains.k4),
        ],
        w: [
            lane(&|s| s.controller.eso.omega1),
            lane(&|s| s.controller.eso.omega2),
            lane(&|s| s.controller.eso.omega3),
            lane(&|s| s.controller.eso.omega4),
        ],
        ntd: (lane(&|s| s.controller.ntd.r), lane(&|s| s.controller.ntd.h)),
        lim: (
            lane(&|s| s.vehicle.limits().f_u),
            lane(&|s| s.vehicle.limits().f_q),
        ),
        path: core::array::from_fn(|j| lane(&|s| path_of(s)[j])),
        sine: matches!(s[0].path, PathConfig::Sine(_)),
        kind,
    };
    let mut metrics: [MetricsAccumulator; L] = core::array::from_fn(|i| {
        let limits = (s[i].vehicle.limits().f_u, s[i].vehicle.limits().f_q);
        MetricsAccumulator::new(s[i].sample_time, s[i].steady_after, limits, true)
    });
    // The hull's reach: above this depth the surface check could fire (SPEC §14), and the
    // scalar loop re-runs the lane.
    let reach = Lanes::<L>::from_fn(|i| {
        let (a, b) = s[i].vehicle.geometry().semi_axes();
        if s[i].ocean.surface == crate::ocean::surface::SurfaceMode::Stop {
            a.max(b)
        } else {
            f64::NEG_INFINITY
        }
    });
    let mut scalar = [false; L];
    let (dt, n) = (s[0].sample_time, s[0].steps());
    #[cfg(target_arch = "x86_64")]
    if isa == Isa::Detected && std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2, checked on the line above. (Calling a
        // `target_feature` function needs `unsafe`; the brief of issue 31 item 3 asks
        // for runtime-detected AVX2.)
        #[allow(unsafe_code)]
        unsafe {
            step_all_avx2(&p, dt, n, &mut ds, &s, &mut metrics, reach, &mut scalar)
        };
    } else {
        step_all(&p, dt, n, &mut ds, &s, &mut metrics, reach, &mut scalar);
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = isa; // one compilation only
        step_all(&p, dt, n, &mut ds, &s, &mut metrics, reach, &mut scalar);
    }
    (0..runs.len())
        .map(|i| {
            (!scalar[i]).then(|| RunOutcome {
                scenario: s[i].name.clone(),
                controller: s[i].controller.kind.name(),
                metrics: metrics[i].finish(),
                samples: s[i].steps() + 1,
                failure: None,
                supervisor: None,
                faults: Vec::new(),
            })
        })
        .collect()
}

/// True accelerations (`plant::calm::Paper::accel_at`: Eq. 2 with the true parameters
/// plus the disturbance, m/s², rad/s²) at body velocities (u, w, q), (sin θ, cos θ),
/// Eq. (35)'s f(t), the inputs (F_u N, F_q N·m), and for Case 1 / 2 the lanes'
/// the Case 1 / 2 disturbance at the instant.
#[inline(always)]
fn true_accel<const L: usize>(
    p: &Params<L>,
    case: Option<&CaseAt<L>>,
    [u, w, q]: [Lanes<L>; 3],
    (st, ct): (Lanes<L>, Lanes<L>),
    f: f64,
    (fu, fq): (Lanes<L>, Lanes<L>),
) -> (Lanes<L>, Lanes<L>, Lanes<L>) {
    let tru = &p.tru;
    let [f11, f12, f13] = tru.f(u, w, q);
    let au = f11 + fu / tru.m11;
    let aw = f12;
    let aq = f13 + (fq - tru.bl * st) / tru.m33;
    if let Some(case) = case {
        let [e_u, e_w, e_q] = case.accel(u, w, q);
        (au + e_u, aw + e_w, aq + e_q)
    } else if p.kind == Kind::Eq35 {
        let [c_u, c_w, c_q] = p.eq35;
        let df_u = (c_u * ct - c_w * st) * f;
        let df_w = (c_u * st + c_w * ct) * f;
        let df_q = c_q * f;
        (
            au + df_u / tru.m11,
            aw + df_w / tru.m22,
            aq + df_q / tru.m33,
        )
    } else {
        (au + 0.0, aw + 0.0, aq + 0.0)
    }
}

/// [`step_all`] compiled for AVX2 (4 f64 per instruction instead of SSE2's 2, and twice
/// the register room). The same IEEE operations: AVX2 brings no fused multiply-add (that
/// is the separate `fma` feature, not enabled), and Rust does not contract `a·b + c`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
fn step_all_avx2<const L: usize>(
    p: &Params<L>,
    dt: f64,
    n: u64,
    ds: &mut [Disturbance; L],
    s: &[&Scenario; L],
    metrics: &mut [MetricsAccumulator; L],
    reach: Lanes<L>,
    scalar: &mut [bool; L],
) {
    step_all(p, dt, n, ds, s, metrics, reach, scalar);
}

/// Case 2's noise of one sample for every lane, as `Disturbance::draw_noise` draws it
/// (three Box–Muller pairs of each lane's own generator, `0 + σ·z`), with the pairs' sines
/// and cosines through [`glibc::sin_cos`] (in lanes where it may); the logarithms
/// stay the scalar calls (in [`crate::rng::Rng::box_muller_inputs`]). A lane whose
/// generator has a spare normal pending (never, for Case 2's fresh generator and six
/// draws a sample) draws alone.
#[inline(always)]
fn draw_noise_lanes<const L: usize>(ds: &mut [Disturbance; L]) -> [SampleNoise; L] {
    use crate::disturbance::CASE2_SIGMA;
    let mut inputs = [[(0.0, 0.0); 3]; L];
    let mut alone = [false; L];
    for ((d, inp), alone) in ds.iter_mut().zip(inputs.iter_mut()).zip(alone.iter_mut()) {
        let Disturbance::Case2 { rng } = d else {
            *alone = true;
            continue;
        };
        // Left to right; with a spare pending all three are None and nothing is drawn.
        match (
            rng.box_muller_inputs(),
            rng.box_muller_inputs(),
            rng.box_muller_inputs(),
        ) {
            (Some(a), Some(b), Some(c)) => *inp = [a, b, c],
            _ => *alone = true,
        }
    }
    // The three pairs' angles, lane-major: [φ_00, φ_01, φ_02, φ_10, …].
    let mut phi = [0.0; 24];
    for i in 0..L {
        for j in 0..3 {
            phi[3 * i + j] = inputs[i][j].1;
        }
    }
    // Padded with zeros to a multiple of four (no scalar tail in `glibc::sin_cos`).
    let m4 = (3 * L).next_multiple_of(4);
    let (mut sin, mut cos) = ([0.0; 24], [0.0; 24]);
    glibc::sin_cos(&phi[..m4], &mut sin[..m4], &mut cos[..m4]);
    let mut noise = [[0.0; 6]; L];
    for i in 0..L {
        for j in 0..3 {
            let r = inputs[i][j].0;
            // `normal(0, σ)` = 0 + σ·z for z = r cos φ, then the spare r sin φ.
            noise[i][2 * j] = 0.0 + CASE2_SIGMA * (r * cos[3 * i + j]);
            noise[i][2 * j + 1] = 0.0 + CASE2_SIGMA * (r * sin[3 * i + j]);
        }
    }
    for i in 0..L {
        if alone[i] {
            noise[i] = ds[i].draw_noise();
        }
    }
    noise
}

/// Case 2's trigonometry at each instant τ of `at` (t, t + h/2, t + h) for every lane,
/// all through one [`glibc::sin_cos`]: before the switch the noisy phases sin(0.1τ −
/// 0.1 + n1), sin(0.1τ − 0.2 + n3), cos(0.1τ + 0.1 + n5) of each lane, from it on
/// (cos 0.1τ, sin 0.1τ, sin 0.2τ), once for all lanes; every argument by
/// `disturbance::case2`'s expression. The arguments are padded with zeros to a multiple
/// of four, so no result goes through the scalar tail of [`glibc::sin_cos`].
#[inline(always)]
fn case2_trig<const L: usize>(at: [f64; 3], noise: &[SampleNoise; L]) -> [CaseTrig<L>; 3] {
    use crate::disturbance::CASE_SWITCH_TIME;
    // At most three instants of 3·L ≤ 24 phases each.
    let mut x = [0.0; 72];
    let mut m = 0;
    for &t in &at {
        if t < CASE_SWITCH_TIME {
            for n in noise {
                x[m] = 0.1 * t - 0.1 + n[1];
                x[m + 1] = 0.1 * t - 0.2 + n[3];
                x[m + 2] = 0.1 * t + 0.1 + n[5];
                m += 3;
            }
        } else {
            x[m] = 0.1 * t;
            x[m + 1] = 0.2 * t;
            m += 2;
        }
    }
    let m4 = m.next_multiple_of(4);
    let (mut sin, mut cos) = ([0.0; 72], [0.0; 72]);
    glibc::sin_cos(&x[..m4], &mut sin[..m4], &mut cos[..m4]);
    let mut m = 0;
    let mut trig = [CaseTrig::default(); 3];
    for (trig, &t) in trig.iter_mut().zip(&at) {
        *trig = if t < CASE_SWITCH_TIME {
            // The third phase is a cosine.
            let v: [Lanes<L>; 3] = core::array::from_fn(|j| {
                Lanes::from_fn(|i| {
                    let k = m + 3 * i + j;
                    if j == 2 {
                        cos[k]
                    } else {
                        sin[k]
                    }
                })
            });
            m += 3 * L;
            CaseTrig {
                phases: Some(v),
                late: None,
            }
        } else {
            let late = (cos[m], sin[m], sin[m + 1]);
            m += 2;
            CaseTrig {
                phases: None,
                late: Some(late),
            }
        };
    }
    trig
}

/// Eq. (35)'s f(t) = 1 + 0.1 sin 2t (the glibc sine, once for all lanes), 0 for the
/// other kinds (unused there).
#[inline(always)]
fn eq35_f(kind: Kind, t: f64) -> f64 {
    if kind == Kind::Eq35 {
        1.0 + 0.1 * crate::elementary::sin(2.0 * t)
    } else {
        0.0
    }
}

/// [`CaseAt::new`] when the batch's disturbance is Case 1 or 2 (`cases`), else None.
/// (A plain function, not a closure: the compiler inlines it into the AVX2 loop, where a
/// closure was left an out-of-line SSE2 call.)
#[inline(always)]
fn case_at<const L: usize>(
    cases: bool,
    kind: Kind,
    t: f64,
    noise: &[SampleNoise; L],
    trig: CaseTrig<L>,
) -> Option<CaseAt<L>> {
    if cases {
        Some(CaseAt::new(kind, t, noise, trig))
    } else {
        None
    }
}

/// ẏ = (ẋ, ż, θ̇, u̇, ẇ, q̇) of an RK4 stage (Eq. 1; m/s, rad/s, m/s², rad/s²) from the
/// body velocities (u, w, q), (sin θ, cos θ) and the accelerations.
#[inline(always)]
fn deriv<const L: usize>(
    [u, w, q]: [Lanes<L>; 3],
    (st, ct): (Lanes<L>, Lanes<L>),
    a: (Lanes<L>, Lanes<L>, Lanes<L>),
) -> [Lanes<L>; 6] {
    [u * ct + w * st, -u * st + w * ct, q, a.0, a.1, a.2]
}

/// y + c·k, component by component (an RK4 stage's state; c in s).
#[inline(always)]
fn stage<const L: usize>(y: &[Lanes<L>; 6], k: &[Lanes<L>; 6], c: f64) -> [Lanes<L>; 6] {
    let mut r = *y;
    for (r, k) in r.iter_mut().zip(k) {
        *r += c * *k;
    }
    r
}

/// ẏ at RK4 stage state `y` = (x, z, θ, u, w, q): Eq. (1), and Eq. (2) with the true
/// parameters plus the disturbance ([`true_accel`]) at the stage's instant (`case`,
/// Eq. 35's `f`), the inputs (F_u N, F_q N·m) held.
#[inline(always)]
fn rk4_stage<const L: usize>(
    p: &Params<L>,
    y: &[Lanes<L>; 6],
    case: Option<&CaseAt<L>>,
    f: f64,
    inputs: (Lanes<L>, Lanes<L>),
) -> [Lanes<L>; 6] {
    let trig = sin_cos(y[2]);
    let v = [y[3], y[4], y[5]];
    deriv(v, trig, true_accel(p, case, v, trig, f, inputs))
}

/// The lock-step loop: samples 0 … n of every lane (Controller 1, the metrics, RK4 of
/// the true plant), marking in `scalar` the lanes the scalar loop must re-run.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn step_all<const L: usize>(
    p: &Params<L>,
    dt: f64,
    n: u64,
    ds: &mut [Disturbance; L],
    s: &[&Scenario; L],
    metrics: &mut [MetricsAccumulator; L],
    reach: Lanes<L>,
    scalar: &mut [bool; L],
) {
    type V<const L: usize> = Lanes<L>;
    let ini =
        |f: &dyn Fn(&crate::scenario::InitialConfig) -> f64| V::<L>::from_fn(|i| f(&s[i].initial));
    let (mut x, mut z, mut th) = (ini(&|i| i.x), ini(&|i| i.z), ini(&|i| i.theta));
    let (mut u, mut w, mut q) = (ini(&|i| i.u), ini(&|i| i.w), ini(&|i| i.q));
    let mut omega = ini(&|i| i.omega);
    let zero = V::<L>::splat(0.0);
    let (mut p_u, mut p_w, mut p_q, mut p_v) = (zero, zero, zero, zero);
    let (mut q_c, mut q_c_dot) = (zero, zero);
    let [k1, k2, k3, k4] = p.k;
    let [w1, w2, w3, w4] = p.w;
    let [pz0, pa, pc, pw] = p.path;
    let nom = &p.nom;
    let g = p.kind == Kind::Case2 && glibc::available();
    let clip =
        |v: V<L>, bound: V<L>| v.zip(bound, |v, b| if v.is_nan() { 0.0 } else { v.clamp(-b, b) });
    for k in 0..=n {
        let t = k as f64 * dt;
        // Plant::step draws the sample's noise (Case 2) once per sample.
        let mut noise = [[0.0; 6]; L];
        // Case 2's trigonometry at t, t + h/2 and t + h for every lane at once, through
        // the lane port of glibc's functions.
        let mut trig = [CaseTrig::default(); 3];
        if p.kind == Kind::Case2 && g {
            noise = draw_noise_lanes(ds);
            trig = case2_trig([t, t + dt / 2.0, t + dt], &noise);
        } else if p.kind == Kind::Case2 {
            for (n, d) in noise.iter_mut().zip(ds.iter_mut()) {
                *n = d.draw_noise();
            }
        }
        let (st, ct) = sin_cos(th);
        for ((flag, z), r) in scalar.iter_mut().zip(z.0).zip(reach.0) {
            *flag |= z < r;
        }

        // --- Controller 1 ---
        let (x_f, z_f, dz, ddz) = if p.sine {
            // SinePath::point, with k = `pc`.
            let (sk, ck) = sin_cos(pc * omega);
            (omega, pz0 + pa * sk, pa * pc * ck, -pa * pc * pc * sk)
        } else {
            let tanh_ = ((omega - pc) / pw).map(tanh);
            let sech2 = 1.0 - tanh_ * tanh_;
            let kp = pz0 * pa / pw;
            (
                omega,
                pz0 * (1.0 + pa * tanh_),
                kp * sech2,
                -2.0 * kp * sech2 * tanh_ / pw,
            )
        };
        let (dx, ddx) = (V::<L>::splat(1.0), zero);
        let n2 = dx * dx + dz * dz;
        let domega_ds = 1.0 / n2.sqrt();
        let c_c = -(dx * ddz - dz * ddx) / n2 * domega_ds;
        // atan2(dz, 1) is atan(dz) in `libm` (its first test).
        let v_f = if ELEMENTARY_IS_LIBM {
            -atan(dz)
        } else {
            -dz.zip(dx, atan2)
        };
        let alpha = attack_angle(u, w);
        let speed = (u * u + w * w).sqrt();
        let (sf, cf) = sin_cos(v_f);
        let (ex, ez) = (x - x_f, z - z_f);
        let x_e = ex * cf - ez * sf;
        let z_e = ex * sf + ez * cf;
        let v_e = (th - alpha - v_f).map(wrap_angle);
        let (sve, cve) = sin_cos(v_e);
        let s_dot = speed * cve + k2 * x_e;
        let z_e_dot = c_c * s_dot * x_e - speed * sve;
        let v_los = atan(z_e / p.delta);
        let v_los_dot = p.delta * z_e_dot / (p.delta * p.delta + z_e * z_e);
        let v_e_tilde = (v_e - v_los).map(wrap_angle);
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
            (q_c, q_c_dot) = (q_d, zero);
        }
        let [nf11, nf12, nf13] = nom.f(u, w, q);
        let restoring = nom.bl * st;
        let f_u_cmd = nom.m11 * (-k3 * (u - p.u_d) - d_u_hat - nf11);
        let a_q = -k4 * (q - q_c) + q_c_dot - d_q_hat;
        let f_q_cmd = nom.m33 * (a_q - nf13) + restoring;
        let (f_u, f_q) = (clip(f_u_cmd, p.lim.0), clip(f_q_cmd, p.lim.1));
        let nom_au = nf11 + f_u / nom.m11;
        let nom_aw = nf12;
        let nom_aq = nf13 + (f_q - restoring) / nom.m33;
        p_u += dt * (-w1 * p_u - w1 * w1 * u - w1 * nom_au);
        p_w += dt * (-w2 * p_w - w2 * w2 * w - w2 * nom_aw);
        p_q += dt * (-w3 * p_q - w3 * w3 * q - w3 * nom_aq);
        p_v += dt * (-w4 * p_v - w4 * w4 * v_e - w4 * (q - c_c_s_dot));
        let fh = fhan(q_c - q_d, q_c_dot, p.ntd.0, p.ntd.1);
        q_c += dt * q_c_dot;
        q_c_dot += dt * fh;
        omega += dt * s_dot * domega_ds;

        // --- True uncertainties at t_k and metrics ---
        let f0 = eq35_f(p.kind, t);
        let cases = matches!(p.kind, Kind::Case1 | Kind::Case2);
        let case0 = case_at(cases, p.kind, t, &noise, trig[0]);
        let (tu, tw, tq) = true_accel(p, case0.as_ref(), [u, w, q], (st, ct), f0, (f_u, f_q));
        let d_u = tu - nom_au;
        let d_w = tw - nom_aw;
        let d_q = tq - nom_aq;
        let d_v = (u * tw - w * tu) / (u * u + w * w).max(V::splat(1e-9));
        for i in 0..L {
            if !(f_u_cmd.0[i].is_finite() && f_q_cmd.0[i].is_finite()) {
                scalar[i] = true;
            }
            if scalar[i] {
                continue;
            }
            metrics[i].push(&MetricSample {
                t,
                z_e: z_e.0[i],
                x_e: x_e.0[i],
                v_e_los: v_e_tilde.0[i],
                u_err: u.0[i] - p.u_d.0[i],
                cmd: (f_u_cmd.0[i], f_q_cmd.0[i]),
                applied: (f_u.0[i], f_q.0[i]),
                eso_error: Some([
                    d_u.0[i] - d_u_hat.0[i],
                    d_w.0[i] - d_w_hat.0[i],
                    d_q.0[i] - d_q_hat.0[i],
                    d_v.0[i] - d_v_hat.0[i],
                ]),
                past_step: None,
                actuators: None,
            });
        }
        if k == n {
            break;
        }

        // --- RK4 step of the true plant, inputs held ---
        let h = dt;
        // The first stage's accelerations are the ones the uncertainties used.
        let case_mid = case_at(cases, p.kind, t + h / 2.0, &noise, trig[1]);
        let case_end = case_at(cases, p.kind, t + h, &noise, trig[2]);
        let y = [x, z, th, u, w, q];
        let f_half = eq35_f(p.kind, t + h / 2.0);
        let f_end = eq35_f(p.kind, t + h);
        let inputs = (f_u, f_q);
        let k1s = deriv([u, w, q], (st, ct), (tu, tw, tq));
        // Stages 2 to 4 as one loop around one call, so that the inlined stage is
        // compiled once per lane width and instruction set, not three times: written
        // out, auvpf-sim's release build took 2.1× as long (390 s against 175 s at -j1),
        // for the same sweep speed (0.995× the CPU time, case2, 8 lanes).
        let mut ks = [k1s; 4];
        for j in 1..4 {
            let (c, case, f) = if j == 3 {
                (h, case_end.as_ref(), f_end)
            } else {
                (h / 2.0, case_mid.as_ref(), f_half)
            };
            ks[j] = rk4_stage(p, &stage(&y, &ks[j - 1], c), case, f, inputs);
        }
        let [k1s, k2s, k3s, k4s] = ks;
        let mut next = y;
        for j in 0..6 {
            next[j] = y[j] + h / 6.0 * (k1s[j] + 2.0 * k2s[j] + 2.0 * k3s[j] + k4s[j]);
        }
        for (i, flag) in scalar.iter_mut().enumerate() {
            if next.iter().any(|v| !v.0[i].is_finite()) {
                *flag = true;
            }
        }
        [x, z, th, u, w, q] = next;
    }
}
