//! `[navigation]` (SPEC §15): the core's estimator between the sensors and the
//! controller in the closed loop, its trajectory columns and its metrics.
//!
//! `kind = "none"` (default) gives the controller the sensors' readings, as before;
//! `"ekf"` gives it [`auvpf_core::navigation::Navigator`]'s estimate every sample. Each
//! channel's new reading is fused at the sample it was taken (its latency in samples is
//! its age), unless `compensate_latency = false`, which fuses it as if it were current
//! (to measure what the compensation is worth).
//!
//! `"truth"` is the floor an estimator is measured against (issue 23 item 4): the
//! controller gets the simulator's true state every sample, whatever `[sensors]` say,
//! and under waves whose orbital flow reaches the plant (`ocean.waves.kinematics`),
//! with `waves.low_frequency = true` and `waves.mode` not `"off"`, the true
//! **low-frequency** motion, the quantity the EKF's wave filtering estimates
//! ([`Navigator`]'s output): depth z + h with h the pressure head of the sea's wave
//! field at the hull centre (SPEC §14, [`crate::ocean::WaveKinematics::pressure_head`])
//! and (u, w) − Rᵀ(θ)(v_x, v_z) with (v_x, v_z) that field's orbital velocity there. The
//! field is the plant's own realisation ([`WaveField::new`] from the same `[ocean.waves]`
//! and hull, sampled at the same samples and points), so h is what a pressure cell
//! without noise reads and the velocity is the one the plant's hydrodynamics subtract.
//! Its columns are the `*_nav` of what the controller gets, `P_*` 0 (known exactly),
//! `nis_*` NaN and `rejected_*` 0 (no reading is fused); it has no `navigation`
//! metrics (no estimator runs). It reads `waves.mode` and `waves.low_frequency` only:
//! any other `[navigation]` key set to other than its default is refused, naming the
//! key ([`unused_by_truth`]), as a key no kind reads would be, rather than silently
//! ignored.
//!
//! **Keys that describe a sensor default to 0, meaning "from `[sensors]`"**: the
//! measurement noise `noise.<ch>` (√(σ² + quantum²/12) of the channel, noise_scale
//! included, at least [`NOISE_FLOOR`]), the bias random walks `process.b_<ch>` (the
//! channel's Gauss–Markov drift σ_b √(2/τ_b)), the initial uncertainty of the measured
//! states `initial.<x … q>` (the channel's noise: the filter starts from the first
//! readings) and of the biases `initial.b_<ch>` (|bias|, the constant offset the filter
//! does not know). `history = 0` sizes the history to the largest latency.
//!
//! **The wave model** `navigation.waves.*` (core [`WaveModel`]): `mode = "auto"` (the
//! default) turns the wave states on when the sea has waves and the depth cell reads
//! their pressure head (`sensors.z.kind = "pressure"`, SPEC §14), so a calm sea or
//! SPEC §11's geometric depth cell keeps the 15-state filter bit for bit; every figure
//! left 0 then comes from the sea's spectrum at `depth` (0: the initial depth) and
//! `speed` (0: the initial u) by [`SeaFigures`], and with `ocean.waves.kinematics =
//! false` (no orbital flow in the plant) `along` and `heave` are 0.

use crate::elementary;
use crate::error::ScenarioError;
use crate::named::{self, Named};
use crate::ocean::{earth_to_body, HullGeometry, WaveField, WaveParams, WaveSpectrum, GRAVITY};
use crate::plant::TrueUncertainty;
use crate::sensors::{specific_force, Accelerometers, ChannelParams, Sensors};
use auvpf_core::controller::Command;
use auvpf_core::math::wrap_angle;
use auvpf_core::model::{Dynamics, VehicleParams};
use auvpf_core::navigation::{
    Channel, Entry, FilterParams, NavSignals, Navigator, NavigatorParams, Prediction, Reading,
    StateIndex, WaveMode, WaveModel, NOISE_FLOOR,
};
use auvpf_core::signal::Signals;
use auvpf_core::state::State;
use serde::{Deserialize, Serialize};

/// The longest history accepted, samples (about 120 MB).
pub const MAX_HISTORY: u32 = 100_000;

/// χ²₆ 2.5 % and 97.5 % points: the 95 % band of the NEES of the six vehicle states.
pub const CHI2_6_BAND: (f64, f64) = (1.237_344_245_791_203, 14.449_375_335_447_92);

/// NEES statistics start this long after t = 0 (SPEC §15), s.
pub const NEES_AFTER: f64 = 10.0;

/// `navigation.kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum NavigationKind {
    /// The controller gets the sensors' readings (held, delayed).
    #[default]
    None,
    /// The multi-rate EKF's estimate every sample.
    Ekf,
    /// The true state (under waves with `waves.low_frequency`, the true low-frequency
    /// motion): the floor an estimator is measured against (module doc).
    Truth,
}

impl Named for NavigationKind {
    const WHAT: &'static str = "navigation kind";
    const ALL: &'static [Self] = &[
        NavigationKind::None,
        NavigationKind::Ekf,
        NavigationKind::Truth,
    ];

    fn name(&self) -> &'static str {
        match self {
            NavigationKind::None => "none",
            NavigationKind::Ekf => "ekf",
            NavigationKind::Truth => "truth",
        }
    }
}

named::serde_by_name!(NavigationKind);

/// `[navigation]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NavigationConfig {
    /// `none`, `ekf` or `truth`.
    pub kind: NavigationKind,
    /// History length, samples (`navigation.history`; 0: the largest latency + 1).
    pub history: u32,
    /// Fuse each reading at the sample it was taken (true) or as if current (false).
    pub compensate_latency: bool,
    /// The filter's keys (the core's [`FilterParams`]); the sensor keys 0 = from `[sensors]`.
    #[serde(flatten)]
    pub filter: FilterParams,
    /// The 3-D channels' and states' keys (`[navigation.lateral]`, a 6-DOF vehicle
    /// only; [`Lateral`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lateral: Option<Lateral>,
}

impl Default for NavigationConfig {
    fn default() -> Self {
        let mut filter = FilterParams::typical();
        filter.noise = auvpf_core::navigation::ChannelSd {
            x: 0.0,
            z: 0.0,
            theta: 0.0,
            u: 0.0,
            w: 0.0,
            q: 0.0,
        };
        for c in Channel::ALL {
            *filter.initial.get_mut(c.state()) = 0.0;
            if let Some(b) = c.bias() {
                *filter.initial.get_mut(b) = 0.0;
                *filter.process.get_mut(b) = 0.0;
            }
        }
        filter.waves.mode = WaveMode::Auto;
        Self {
            kind: NavigationKind::None,
            history: 0,
            compensate_latency: true,
            filter,
            lateral: None,
        }
    }
}

/// What the navigator is told of the sea (`[ocean.waves]`, the depth cell, the start).
#[derive(Debug, Clone, Copy)]
pub struct Sea<'a> {
    /// `[ocean.waves]`.
    pub waves: &'a WaveParams,
    /// The depth cell reads the waves' pressure head (`sensors.z.kind = "pressure"`
    /// under waves).
    pub pressure_depth: bool,
    /// The initial depth, m (`initial.z`: `navigation.waves.depth = 0`).
    pub depth: f64,
    /// The initial surge speed, m/s (`initial.u`: `navigation.waves.speed = 0`).
    pub speed: f64,
    /// The vehicle's hull (`kind = "truth"` realises the plant's wave field on it).
    pub hull: &'a HullGeometry,
}

/// The sea's figures for the wave model at one depth and speed (see [`WaveModel`]):
/// spectral moments of the pressure head h = Σ aᵢe^{−kᵢz} cos φᵢ as the simulator's
/// components realise it in expectation (equal-energy frequencies up to the cutoff of
/// [`crate::ocean::waves::CUTOFF_OVER_PEAK`]), by a midpoint rule over the spectrum's
/// energy quantiles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeaFigures {
    /// σ_h = √(Σ aᵢ²e^{−2kᵢz}/2), m.
    pub head_sd: f64,
    /// √(m₂/m₀) of the head in encounter frequency, rad/s.
    pub omega: f64,
    /// cos β Σ aᵢ²ωᵢe^{−2kᵢz} / Σ aᵢ²e^{−2kᵢz}, 1/s.
    pub along: f64,
    /// Σ aᵢ²ωᵢω_eᵢe^{−2kᵢz} / Σ aᵢ²ω_eᵢ²e^{−2kᵢz}.
    pub heave: f64,
}

/// Quantiles of the midpoint rule of [`SeaFigures::of`].
const QUANTILES: usize = 4000;

impl SeaFigures {
    /// The figures of `waves` at depth `depth` m for a vehicle moving at `speed` m/s
    /// along +x (the waves travel toward `heading`; ω_e = ω − kU cos β).
    pub fn of(waves: &WaveParams, depth: f64, speed: f64) -> Self {
        let spectrum = WaveSpectrum::new(waves.spectrum, waves.hs, waves.tp);
        let cutoff = crate::ocean::waves::CUTOFF_OVER_PEAK * spectrum.peak_frequency();
        let cos_beta = elementary::cos(waves.heading);
        let (mut m0, mut m1, mut m2e, mut m_ww) = (0.0, 0.0, 0.0, 0.0);
        for j in 0..QUANTILES {
            let omega = spectrum
                .frequency_at((j as f64 + 0.5) / QUANTILES as f64)
                .min(cutoff);
            let k = omega * omega / GRAVITY;
            let weight = elementary::exp(-2.0 * k * depth);
            let omega_e = omega - k * speed * cos_beta;
            m0 += weight;
            m1 += weight * omega;
            m2e += weight * omega_e * omega_e;
            m_ww += weight * omega * omega_e;
        }
        let energy = spectrum.m0() / QUANTILES as f64;
        Self {
            head_sd: (m0 * energy).sqrt(),
            omega: (m2e / m0).sqrt(),
            along: cos_beta * m1 / m0,
            heave: m_ww / m2e,
        }
    }
}

impl SeaFigures {
    /// [`SeaFigures::of`], remembered for the last [`REMEMBERED`] seas asked:
    /// `Scenario::load` builds the navigator to check it, so a key sweep or a campaign
    /// resolves one sea thousands of times, and each `of` inverts the spectrum at 4 000
    /// quantiles (about 20 ms). More than one sea, because a key sweep alternates between
    /// a scenario's sea and the sea one key changes (and tests running in parallel each
    /// ask for their own). The figures are a pure function of the inputs' bits, which are
    /// the memo's key, so the result is the same bits either way.
    fn remembered(waves: &WaveParams, depth: f64, speed: f64) -> Self {
        use std::sync::Mutex;
        type Key = (crate::ocean::SpectrumKind, [u64; 5]);
        // Most recently asked first.
        static LAST: Mutex<[Option<(Key, SeaFigures)>; REMEMBERED]> =
            Mutex::new([None; REMEMBERED]);
        let key = (
            waves.spectrum,
            [waves.hs, waves.tp, waves.heading, depth, speed].map(f64::to_bits),
        );
        let remember = |last: &mut [Option<(Key, SeaFigures)>; REMEMBERED], at: usize, f| {
            last[..=at].rotate_right(1);
            last[0] = Some((key, f));
            f
        };
        {
            // A poisoned memo only lost its entries: the figures are recomputed.
            let mut last = LAST.lock().unwrap_or_else(|p| p.into_inner());
            let hit = last
                .iter()
                .position(|e| matches!(e, Some((k, _)) if *k == key));
            if let Some(at) = hit {
                let f = last[at].unwrap().1;
                return remember(&mut last, at, f);
            }
        }
        // Computed outside the lock, so loads of other seas in parallel do not wait.
        let f = Self::of(waves, depth, speed);
        let mut last = LAST.lock().unwrap_or_else(|p| p.into_inner());
        remember(&mut last, REMEMBERED - 1, f)
    }
}

/// How many seas [`SeaFigures::remembered`] keeps.
const REMEMBERED: usize = 8;

/// `navigation.waves` resolved against the sea: `auto` to `off` or `on`, and every
/// figure left 0 of a model that is on taken from the sea.
fn resolve_waves(mut m: WaveModel, sea: &Sea) -> Result<WaveModel, ScenarioError> {
    let waves = sea.waves;
    let on = match m.mode {
        WaveMode::Off => false,
        WaveMode::On => true,
        WaveMode::Auto => !waves.is_calm() && sea.pressure_depth,
    };
    if !on {
        m.mode = WaveMode::Off;
        return Ok(m);
    }
    let needs_sea = m.omega == 0.0 || m.head_sd == 0.0;
    if needs_sea && waves.is_calm() {
        return Err(ScenarioError::invalid(
            "navigation.waves.mode",
            "`on` in a calm sea needs `navigation.waves.omega` and `head_sd` (> 0): there is \
             no sea to take them from",
        ));
    }
    if !waves.is_calm() {
        let depth = if m.depth == 0.0 { sea.depth } else { m.depth };
        let speed = if m.speed == 0.0 { sea.speed } else { m.speed };
        let f = SeaFigures::remembered(waves, depth.max(0.0), speed.max(0.0));
        let auto = m.mode == WaveMode::Auto;
        if m.omega == 0.0 {
            m.omega = f.omega;
        }
        if m.head_sd == 0.0 {
            m.head_sd = f.head_sd;
        }
        // Without orbital flow in the plant (SPEC §11 loads) the head implies none.
        let flow = waves.kinematics;
        if auto || m.along == 0.0 {
            m.along = if flow { f.along } else { 0.0 };
        }
        if auto || m.heave == 0.0 {
            m.heave = if flow { f.heave } else { 0.0 };
        }
    }
    m.mode = WaveMode::On;
    Ok(m)
}

impl NavigationConfig {
    /// The core's parameters for sample time `sample_time` s, the nominal model
    /// `vehicle`, `sensors` and the `sea`, every "from `[sensors]`" key and the wave
    /// model resolved, and the history length.
    pub fn resolve(
        &self,
        sample_time: f64,
        vehicle: &VehicleParams,
        sensors: &Sensors,
        sea: &Sea,
    ) -> Result<(NavigatorParams, usize), ScenarioError> {
        let channels = sensors.channel_params();
        let mut f = self.filter;
        f.waves = resolve_waves(f.waves, sea)?;
        if f.prediction == Prediction::Inertial {
            let acc = sensors.accelerometers().ok_or_else(|| {
                ScenarioError::invalid(
                    "navigation.prediction",
                    "\"inertial\" needs accelerometer channels: state [sensors.acc_u] and \
                     [sensors.acc_w]",
                )
            })?;
            let [pu, pw] = acc.channel_params();
            let a = &mut f.inertial;
            // A reading of sd σ held over its period T_f: a velocity random walk σ √T_f.
            let walk = |p: &ChannelParams| reading_sd(p) * (1.0 / p.rate).max(sample_time).sqrt();
            for (key, p) in [(&mut a.walk_u, &pu), (&mut a.walk_w, &pw)] {
                if *key == 0.0 {
                    *key = walk(p);
                }
            }
            if a.bias_walk == 0.0 {
                let drift = |p: &ChannelParams| {
                    if p.bias_sd > 0.0 {
                        p.bias_sd * (2.0 / p.bias_tau).sqrt()
                    } else {
                        0.0
                    }
                };
                a.bias_walk = drift(&pu).max(drift(&pw));
            }
            if a.bias_initial == 0.0 {
                a.bias_initial = pu.bias.abs().max(pw.bias.abs());
            }
        }
        for c in Channel::ALL {
            let p = &channels[c as usize];
            let noise = f.noise.get_mut(c);
            if *noise == 0.0 {
                *noise = reading_sd(p);
            }
            let sd = *noise;
            let initial = f.initial.get_mut(c.state());
            if *initial == 0.0 {
                *initial = sd;
            }
            if let Some(b) = c.bias() {
                let walk = f.process.get_mut(b);
                if *walk == 0.0 && p.bias_sd > 0.0 {
                    *walk = p.bias_sd * (2.0 / p.bias_tau).sqrt();
                }
                let b0 = f.initial.get_mut(b);
                if *b0 == 0.0 {
                    *b0 = p.bias.abs();
                }
            }
        }
        let params = NavigatorParams {
            sample_time,
            vehicle: *vehicle,
            filter: f,
        };
        params.validate()?;
        let latency = |p: &ChannelParams| (p.latency / sample_time).round() as u32;
        let (worst, channel) = Channel::ALL
            .iter()
            .map(|c| (latency(&channels[*c as usize]), c.name()))
            .max()
            .unwrap_or((0, "x"));
        let history = self.history_length(worst, channel)?;
        Ok((params, history))
    }

    /// The history length for readings at most `worst` samples late (`channel`'s, the
    /// latest): `navigation.history`, or with 0 what they need; refused, naming the key,
    /// when too short or too long. The vertical and the 3-D navigators' rule.
    pub(crate) fn history_length(&self, worst: u32, channel: &str) -> Result<usize, ScenarioError> {
        let needed = if self.compensate_latency {
            worst + 1
        } else {
            1
        };
        let history = if self.history == 0 {
            needed
        } else {
            self.history
        };
        if history < needed {
            return Err(ScenarioError::invalid(
                "navigation.history",
                format!(
                    "{history} samples cannot hold the `sensors.{channel}` readings, which arrive \
                     {worst} samples late: use at least {needed} (or 0 for that)"
                ),
            ));
        }
        if history > MAX_HISTORY {
            return Err(ScenarioError::invalid(
                "navigation.history",
                format!("{history} samples exceed the limit of {MAX_HISTORY}"),
            ));
        }
        Ok(history as usize)
    }
}

/// The white noise of one reading of channel `p`: √(σ² + quantum²/12), at least
/// [`NOISE_FLOOR`].
fn reading_sd(p: &ChannelParams) -> f64 {
    (p.noise_sd * p.noise_sd + p.quantum * p.quantum / 12.0)
        .sqrt()
        .max(NOISE_FLOOR)
}

/// The navigator in the loop: what the controller sees, and the statistics.
#[derive(Debug)]
pub struct InTheLoop {
    nav: Option<Navigator<Vec<Entry>>>,
    /// `kind = "truth"`.
    truth: Option<Truth>,
    compensate: bool,
    sample_time: f64,
    stats: Stats,
    /// The signals at the last `see` (the telemetry moves on with `applied`).
    row: NavSignals,
    /// The accelerometers the inertial prediction reads (`navigation.prediction`).
    accelerometers: Option<Accelerometers>,
}

/// Trajectory columns when navigation is on (after every other group): the names of
/// the core's [`NavSignals`].
pub fn columns() -> impl Iterator<Item = &'static &'static str> {
    NavSignals::SIGNALS.iter().map(|s| &s.name)
}

impl InTheLoop {
    /// `config` for sample time `sample_time` s, the nominal model `vehicle`, `sensors`
    /// and the `sea` (validates; allocates the history once).
    pub fn new(
        config: &NavigationConfig,
        sample_time: f64,
        vehicle: &VehicleParams,
        sensors: &Sensors,
        sea: &Sea,
    ) -> Result<Self, ScenarioError> {
        if config.lateral.is_some() {
            return Err(ScenarioError::invalid(
                "navigation.lateral",
                "the 3-D channels' navigation keys: the vertical-plane vehicle has none (it \
                 needs vehicle.preset = \"remus100-6dof\")",
            ));
        }
        let inertial =
            config.kind == NavigationKind::Ekf && config.filter.prediction == Prediction::Inertial;
        let (nav, truth) = match config.kind {
            NavigationKind::None => (None, None),
            NavigationKind::Ekf => {
                let (params, history) = config.resolve(sample_time, vehicle, sensors, sea)?;
                (
                    Some(Navigator::new(params, vec![Entry::EMPTY; history])?),
                    None,
                )
            }
            NavigationKind::Truth => (None, Some(Truth::new(config, sample_time, sea)?)),
        };
        Ok(Self {
            nav,
            truth,
            compensate: config.compensate_latency,
            sample_time,
            stats: Stats::default(),
            row: NavSignals::default(),
            accelerometers: if inertial {
                sensors.accelerometers().cloned()
            } else {
                None
            },
        })
    }

    /// Whether the controller gets something other than the readings (the estimator
    /// runs, or `kind = "truth"`).
    pub fn is_on(&self) -> bool {
        self.nav.is_some() || self.truth.is_some()
    }

    /// What the controller gets at sample `k`: the sensors' `measured` state, or the
    /// estimate after fusing the readings that arrived (`sensors.arrivals()`), where
    /// `truth` only feeds the statistics; with `kind = "truth"`, `truth` itself (under
    /// waves its low-frequency motion).
    pub fn see(&mut self, k: u64, truth: &State, measured: &State, sensors: &Sensors) -> State {
        if let Some(t) = &mut self.truth {
            let seen = t.see(k, truth);
            self.row = Truth::row(&seen);
            return seen;
        }
        let Some(nav) = &mut self.nav else {
            return *measured;
        };
        if k == 0 {
            // The readings of sample 0 start the filter; they are not fused again.
            nav.reset(measured).expect("sensor readings are finite");
        } else {
            let values = measured.values();
            // Ideal sensors are not asked for readings (the loop passes the truth on).
            let arrivals = if sensors.is_ideal() {
                [Some(k); 6]
            } else {
                sensors.arrivals()
            };
            for (c, stamp) in Channel::ALL.iter().zip(arrivals) {
                let Some(stamp) = stamp.filter(|&s| s > 0) else {
                    continue;
                };
                let age = if self.compensate { k - stamp } else { 0 };
                // A reading older than the history is counted (`dropped`) and left out.
                let _ = nav.update(Reading {
                    channel: *c,
                    value: values[*c as usize],
                    age: age as u32,
                });
            }
        }
        let estimate = nav.estimate();
        let t = k as f64 * self.sample_time;
        self.stats.push(t, nav, truth, &estimate, measured);
        self.row = nav.telemetry().signals();
        estimate
    }

    /// The inputs the controller applies until the next sample, after the plant's step
    /// from sample `k`: with the inertial prediction the accelerometers read the
    /// [`specific_force`] of the `truth` at t_k and its true accelerations (the plant's
    /// derivative there, RK4's first stage, from its `uncertainty` against the `nominal`
    /// model), and their delivered reading drives the prediction from this sample on
    /// (a reading with latency is used as it arrives).
    pub fn applied(
        &mut self,
        k: u64,
        cmd: &Command,
        measured: &State,
        truth: &State,
        (uncertainty, nominal): (&TrueUncertainty, &Dynamics),
    ) {
        if let Some(nav) = &mut self.nav {
            if let Some(acc) = &mut self.accelerometers {
                let a = uncertainty.accel(nominal, truth, (cmd.f_u, cmd.f_q));
                let ((f_u, f_w), _) = acc.measure(k, specific_force(truth, a.u, a.w, GRAVITY));
                // Finite for any finite plant state; a refusal leaves the last sample.
                let _ = nav.specific_force(f_u, f_w);
            }
            if nav.step(cmd.f_u, cmd.f_q).is_err() {
                // Only inputs or states far outside any vehicle's range get here: start
                // again from the readings rather than stop.
                self.stats.resets += 1;
                let _ = nav.reset(measured);
            }
        }
    }

    /// The signals ([`columns`]) at the last [`InTheLoop::see`], navigation on.
    pub fn row(&self) -> Option<&NavSignals> {
        self.is_on().then_some(&self.row)
    }

    /// The navigation metrics of the run, when the estimator ran.
    pub fn finish(&self) -> Option<NavigationMetrics> {
        let t = self.nav.as_ref()?.telemetry();
        Some(self.stats.finish(t))
    }
}

/// `kind = "truth"`: the true state, or under waves the true low-frequency motion
/// (module doc).
#[derive(Debug)]
struct Truth {
    /// The plant's wave field, when the controller gets the low-frequency motion.
    waves: Option<WaveField>,
}

/// The keys `kind = "truth"` reads besides `kind` (the low-frequency motion's switch).
const TRUTH_KEYS: [&str; 3] = ["kind", "waves.mode", "waves.low_frequency"];

/// Whether `key` chooses what drives the prediction (`prediction`, `inertial.*`): like the
/// accelerometer tables of `[sensors]` it describes the vehicle's sensor suite, which
/// the truth kind ignores as a whole, so a scenario with accelerometers (`ocean-nav`)
/// still switches to its floor with one key.
fn of_the_prediction(key: &str) -> bool {
    key == "prediction" || key.starts_with("inertial.")
}

/// The first `[navigation]` key (dotted, below `navigation.`) that `config` sets to
/// other than its default and that `kind = "truth"` does not read, in key order: the
/// EKF's tuning, `history`, `compensate_latency`. Compared on the keys' serialized
/// values, so a key stated at its default value is accepted (as it changes nothing).
pub fn unused_by_truth(config: &NavigationConfig) -> Option<String> {
    fn flatten(prefix: &str, v: &toml::Value, out: &mut Vec<(String, toml::Value)>) {
        match v {
            toml::Value::Table(t) => {
                for (k, v) in t {
                    let key = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    flatten(&key, v, out);
                }
            }
            _ => out.push((prefix.to_string(), v.clone())),
        }
    }
    let keys = |c: &NavigationConfig| {
        let mut out = Vec::new();
        if let Ok(v) = toml::Value::try_from(c) {
            flatten("", &v, &mut out);
        }
        out
    };
    let default = keys(&NavigationConfig::default());
    keys(config)
        .into_iter()
        .filter(|(k, _)| {
            !TRUTH_KEYS.contains(&k.as_str()) && k != "lateral" && !of_the_prediction(k)
        })
        .find(|(k, v)| default.iter().find(|(d, _)| d == k).map(|(_, d)| d) != Some(v))
        .map(|(k, _)| k)
}

impl Truth {
    fn new(config: &NavigationConfig, sample_time: f64, sea: &Sea) -> Result<Self, ScenarioError> {
        if let Some(key) = unused_by_truth(config) {
            return Err(ScenarioError::invalid(
                format!("navigation.{key}"),
                "not used with navigation.kind = \"truth\" (the controller gets the true \
                 state; no estimator runs): remove it, or use kind = \"ekf\"",
            ));
        }
        let m = &config.filter.waves;
        let low_frequency = m.low_frequency
            && m.mode != WaveMode::Off
            && !sea.waves.is_calm()
            && sea.waves.kinematics;
        let waves = if low_frequency {
            Some(WaveField::new(sea.waves, sea.hull, sample_time)?)
        } else {
            None
        };
        Ok(Self { waves })
    }

    /// What the controller gets at sample `k` for the true state `truth`.
    #[inline]
    fn see(&mut self, k: u64, truth: &State) -> State {
        let Some(field) = &mut self.waves else {
            return *truth;
        };
        // The plant's own call for this sample and point (`Plant::step`): the same bits.
        let flow = field.sample_vertical_plane(k, truth.x, truth.z).kinematics;
        let (vx, vz) = flow.velocity_xz();
        let (ub, wb) = earth_to_body(elementary::sin_cos(truth.theta), (vx, vz));
        State {
            z: truth.z + flow.pressure_head,
            u: truth.u - ub,
            w: truth.w - wb,
            ..*truth
        }
    }

    /// The columns: what the controller gets, known exactly, no reading fused.
    fn row(seen: &State) -> NavSignals {
        NavSignals {
            x_nav: seen.x,
            z_nav: seen.z,
            theta_nav: seen.theta,
            u_nav: seen.u,
            w_nav: seen.w,
            q_nav: seen.q,
            nis_x: f64::NAN,
            nis_z: f64::NAN,
            nis_theta: f64::NAN,
            nis_u: f64::NAN,
            nis_w: f64::NAN,
            nis_q: f64::NAN,
            ..NavSignals::default()
        }
    }
}

/// One value per channel (in the channel's unit where it has one).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[allow(missing_docs)]
pub struct PerChannel<T = f64> {
    pub x: T,
    pub z: T,
    pub theta: T,
    pub u: T,
    pub w: T,
    pub q: T,
}

impl<T: Copy> PerChannel<T> {
    pub(crate) fn from_values(v: [T; 6]) -> Self {
        Self {
            x: v[0],
            z: v[1],
            theta: v[2],
            u: v[3],
            w: v[4],
            q: v[5],
        }
    }

    /// Values in channel order.
    pub fn values(&self) -> [T; 6] {
        [self.x, self.z, self.theta, self.u, self.w, self.q]
    }
}

/// `summary.json`'s `navigation` section: how well the estimator did against the truth,
/// over every sample (not only the recorded ones).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NavigationMetrics {
    /// RMS of estimate − truth per state (θ wrapped): the estimate the controller got,
    /// through the output stage (`output_tau`).
    pub rms: PerChannel,
    /// The same of the filter's own estimate (no output lag).
    pub filter_rms: PerChannel,
    /// RMS of reading − truth per channel: what the controller would have seen without
    /// the estimator (held, delayed, biased).
    pub raw_rms: PerChannel,
    /// Share of the samples from 10 s on whose NEES of the six vehicle states lies in
    /// its χ²₆ 95 % band (null without such samples).
    pub nees_in_band: Option<f64>,
    /// Mean NEES over those samples (6 for a consistent filter).
    pub nees_mean: Option<f64>,
    /// Mean NIS of each channel's gated readings (1 for a consistent filter; null
    /// without readings).
    pub nis_mean: PerChannel<Option<f64>>,
    /// Readings accepted per channel.
    pub accepted: PerChannel<u64>,
    /// Readings rejected by the gate per channel.
    pub rejected: PerChannel<u64>,
    /// Readings fused by re-acquisition per channel (`navigation.reacquire`).
    pub reacquired: PerChannel<u64>,
    /// Readings older than the history per channel.
    pub dropped: PerChannel<u64>,
    /// Times the filter was restarted from the readings after a non-finite prediction.
    pub resets: u64,
    /// A 3-D run's lateral channels (y, φ, ψ, v, p, r); the fields above are then its
    /// vertical six, and the NEES that of the twelve vehicle states.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lateral: Option<LateralMetrics>,
}

impl NavigationMetrics {
    /// Flat `(name, value)` pairs, `navigation.rms.z` style, for sweeps and tables.
    pub fn scalars(&self) -> Vec<(String, f64)> {
        let mut out = Vec::new();
        for (i, name) in State::NAMES.iter().enumerate() {
            out.push((format!("navigation.rms.{name}"), self.rms.values()[i]));
        }
        for (i, name) in State::NAMES.iter().enumerate() {
            out.push((
                format!("navigation.filter_rms.{name}"),
                self.filter_rms.values()[i],
            ));
        }
        for (i, name) in State::NAMES.iter().enumerate() {
            out.push((
                format!("navigation.raw_rms.{name}"),
                self.raw_rms.values()[i],
            ));
        }
        let opt = |v: Option<f64>| v.unwrap_or(f64::NAN);
        out.push(("navigation.nees_in_band".into(), opt(self.nees_in_band)));
        out.push(("navigation.nees_mean".into(), opt(self.nees_mean)));
        for (i, name) in State::NAMES.iter().enumerate() {
            out.push((
                format!("navigation.rejected.{name}"),
                self.rejected.values()[i] as f64,
            ));
        }
        out
    }
}

#[derive(Debug, Default)]
struct Stats {
    samples: u64,
    se: [f64; 6],
    filter_se: [f64; 6],
    raw_se: [f64; 6],
    nees_samples: u64,
    nees_in_band: u64,
    nees_sum: f64,
    nis_sum: [f64; 6],
    nis_count: [u64; 6],
    resets: u64,
}

impl Stats {
    fn push(
        &mut self,
        t: f64,
        nav: &Navigator<Vec<Entry>>,
        truth: &State,
        estimate: &State,
        measured: &State,
    ) {
        let (tv, ev, mv) = (truth.values(), estimate.values(), measured.values());
        let fv = nav.filter_estimate().values();
        let theta = StateIndex::Theta as usize;
        for i in 0..6 {
            let (mut e, mut f, mut r) = (ev[i] - tv[i], fv[i] - tv[i], mv[i] - tv[i]);
            if i == theta {
                (e, f, r) = (wrap_angle(e), wrap_angle(f), wrap_angle(r));
            }
            self.se[i] += e * e;
            self.filter_se[i] += f * f;
            self.raw_se[i] += r * r;
        }
        self.samples += 1;
        if t >= NEES_AFTER {
            if let Some(nees) = nav.nees(truth) {
                self.nees_samples += 1;
                self.nees_sum += nees;
                if (CHI2_6_BAND.0..=CHI2_6_BAND.1).contains(&nees) {
                    self.nees_in_band += 1;
                }
            }
        }
        for (i, c) in nav.telemetry().channels.iter().enumerate() {
            if c.gated_now {
                self.nis_sum[i] += c.nis;
                self.nis_count[i] += 1;
            }
        }
    }

    fn finish(&self, t: &auvpf_core::navigation::NavTelemetry) -> NavigationMetrics {
        let n = self.samples.max(1) as f64;
        let rms = |se: [f64; 6]| PerChannel::from_values(se.map(|s| (s / n).sqrt()));
        let per = |f: fn(&auvpf_core::navigation::ChannelTelemetry) -> u64| {
            PerChannel::from_values(core::array::from_fn(|i| f(&t.channels[i])))
        };
        let nees = self.nees_samples as f64;
        NavigationMetrics {
            rms: rms(self.se),
            filter_rms: rms(self.filter_se),
            raw_rms: rms(self.raw_se),
            nees_in_band: (self.nees_samples > 0).then(|| self.nees_in_band as f64 / nees),
            nees_mean: (self.nees_samples > 0).then(|| self.nees_sum / nees),
            nis_mean: PerChannel::from_values(core::array::from_fn(|i| {
                (self.nis_count[i] > 0).then(|| self.nis_sum[i] / self.nis_count[i] as f64)
            })),
            accepted: per(|c| c.accepted),
            rejected: per(|c| c.rejected),
            reacquired: per(|c| c.reacquired),
            dropped: per(|c| c.dropped),
            resets: self.resets,
            lateral: None,
        }
    }
}

// The 3-D navigator's keys and metrics (used by `crate::navigation3d`).

/// One value per lateral channel (y, φ, ψ, v, p, r), in the channel's unit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
#[allow(missing_docs)]
pub struct LateralChannels<T = f64> {
    pub y: T,
    pub phi: T,
    pub psi: T,
    pub v: T,
    pub p: T,
    pub r: T,
}

impl<T: Copy> LateralChannels<T> {
    pub(crate) fn from_values(v: [T; 6]) -> Self {
        let [y, phi, psi, v, p, r] = v;
        Self {
            y,
            phi,
            psi,
            v,
            p,
            r,
        }
    }

    /// Values in the order y, φ, ψ, v, p, r.
    pub fn values(&self) -> [T; 6] {
        [self.y, self.phi, self.psi, self.v, self.p, self.r]
    }
}

/// One value per lateral state and bias (`navigation.lateral.process.*`, `initial.*`),
/// in the state's unit (per √s for the process noise).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
#[allow(missing_docs)]
pub struct LateralStates {
    pub y: f64,
    pub phi: f64,
    pub psi: f64,
    pub v: f64,
    pub p: f64,
    pub r: f64,
    pub b_y: f64,
    pub b_phi: f64,
    pub b_psi: f64,
    pub b_p: f64,
    pub b_r: f64,
    /// The current's y component (earth frame, with `navigation.estimate_current`).
    #[serde(rename = "V_y")]
    pub v_y: f64,
    /// The lumped sway, roll and yaw accelerations (with `navigation.estimate_disturbance`).
    pub d_v: f64,
    pub d_p: f64,
    pub d_r: f64,
}

/// `[navigation.lateral]`: the channels and states a 3-D vehicle adds (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Lateral {
    /// Measurement noise sd per channel (0: from `[sensors]`).
    pub noise: LateralChannels,
    /// Process noise sd per √s per state (the biases' 0: from `[sensors]`).
    pub process: LateralStates,
    /// Initial sd per state (0: from `[sensors]`).
    pub initial: LateralStates,
}

impl Default for Lateral {
    fn default() -> Self {
        let p = FilterParams::typical().process;
        Self {
            noise: LateralChannels::default(),
            process: LateralStates {
                y: p.x,
                phi: p.theta,
                psi: p.theta,
                v: p.u,
                p: p.q,
                r: p.q,
                v_y: p.v_x,
                d_v: p.d_w,
                d_p: p.d_q,
                d_r: p.d_q,
                ..LateralStates::default()
            },
            initial: {
                let i = FilterParams::typical().initial;
                LateralStates {
                    v_y: i.v_x,
                    d_v: i.d_w,
                    d_p: i.d_q,
                    d_r: i.d_q,
                    ..LateralStates::default()
                }
            },
        }
    }
}

/// The lateral channels' part of `summary.json`'s `navigation` section in a 3-D run
/// (the vertical six are in its own fields; there `nees_in_band` and `nees_mean` are
/// of the twelve vehicle states, χ²₁₂, mean 12 for a consistent filter).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LateralMetrics {
    /// RMS of estimate − truth per state (angles wrapped).
    pub rms: LateralChannels,
    /// RMS of reading − truth per channel (held, delayed, biased).
    pub raw_rms: LateralChannels,
    /// Mean NIS of each channel's gated readings (null without readings).
    pub nis_mean: LateralChannels<Option<f64>>,
    /// Readings accepted per channel.
    pub accepted: LateralChannels<u64>,
    /// Readings rejected by the gate per channel.
    pub rejected: LateralChannels<u64>,
    /// Readings older than the history per channel.
    pub dropped: LateralChannels<u64>,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The memo answers each sea with that sea's figures, bit for bit, when seas and
    /// depths alternate (every input is in its key: a stale entry would show here).
    #[test]
    fn remembered_figures_are_the_figures_of_the_sea_asked() {
        let a = WaveParams {
            hs: 2.0,
            tp: 8.0,
            ..WaveParams::default()
        };
        let b = WaveParams { tp: 9.0, ..a };
        let c = WaveParams {
            spectrum: crate::ocean::SpectrumKind::Pm,
            ..a
        };
        // More seas than the memo keeps, then the first again (evicted by then).
        let many: Vec<WaveParams> = (0..=REMEMBERED)
            .map(|i| WaveParams {
                tp: 10.0 + i as f64,
                ..a
            })
            .collect();
        let asked = [
            (&a, 10.0, 1.5),
            (&b, 10.0, 1.5),
            (&a, 10.0, 1.5),
            (&a, 11.0, 1.5),
            (&a, 11.0, 1.0),
            (&c, 11.0, 1.0),
        ]
        .into_iter()
        .chain(many.iter().map(|w| (w, 10.0, 1.5)))
        .chain([(&a, 10.0, 1.5), (&many[REMEMBERED], 10.0, 1.5)]);
        for (w, depth, speed) in asked {
            let got = SeaFigures::remembered(w, depth, speed);
            let want = SeaFigures::of(w, depth, speed);
            let bits = |f: SeaFigures| [f.head_sd, f.omega, f.along, f.heave].map(f64::to_bits);
            assert_eq!(bits(got), bits(want), "{w:?} at {depth} m, {speed} m/s");
        }
    }
}
