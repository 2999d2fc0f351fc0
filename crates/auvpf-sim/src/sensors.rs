//! Sensors (SPEC §11, `[sensors]`): what the controller sees instead of the true state.
//!
//! Each of the six channels x, z, θ, u, w, q is, at its own update instants,
//!
//!   y = Q( s + b₀ + b(t) + σ n ),
//!
//! s the true value at the sample, b₀ the constant bias `bias`, b a first-order
//! Gauss–Markov drift (σ_b = `bias_sd`, τ_b = `bias_tau`, **starting from 0** at t = 0:
//! the drift since a calibration at the start of the run; its variance grows as
//! σ_b²(1 − e^{−2t/τ_b}), like a random walk for t ≪ τ_b), n unit white noise drawn once
//! per update, and Q rounding to the nearest multiple of `quantum` (none when 0). Between
//! updates the output is held (zero-order hold), and the controller receives it
//! `latency` seconds later (a whole number of samples, validated).
//!
//! **Update instants.** A channel at `rate` f samples the truth at the first controller
//! sample at or after each of its ticks n/f (n = 0, 1, …): k_n = ⌈n/(f T)⌉, computed with
//! a 1e-6-sample tolerance so that, e.g., 7 Hz at T = 1 ms updates at samples 0, 143,
//! 286, …, 858, 1000 (exactly 7 per second, never drifting) and 10 Hz every 100th
//! sample. A rate at or above 1/T updates every sample; the default rate, 10⁶ Hz, does so
//! for any T ≥ 1 µs. The truth is only known at controller samples, so a tick between
//! samples reads the state at the next sample.
//!
//! **Latency.** The output at sample k is the one produced at sample k − L (L =
//! latency/T); for k < L it is the one produced at sample 0 (the sensor had been
//! reading the initial state before the run). A ring buffer of L + 1 values per
//! channel, allocated at construction.
//!
//! **Depth by pressure** (SPEC §14, `sensors.z.kind`). A depth cell measures pressure, not
//! z: under waves it reads z_meas = z + η_p/(ρg), the linear dynamic pressure head at the
//! vehicle (Σ a_j e^{−k_j z} cos φ_j, [`crate::ocean::WaveKinematics::pressure_head`]),
//! before its noise and quantisation. `pressure` is the default (in a calm sea there is
//! no dynamic pressure and it reads z exactly, so nothing changes there); `ideal` reads
//! the geometric depth whatever the sea.
//!
//! **Randomness.** Channel i draws its white noise from stream [`streams::SENSOR_NOISE`]`[i]`
//! and its bias from [`streams::SENSOR_BIAS`]`[i]` of `sensors.seed`: changing one channel
//! (or adding a bias) never changes another channel's or the noise's draws.
//!
//! ## `typical` preset (figures and sources)
//! | channel | sensor | rate | noise σ | bias drift | quantum | latency |
//! |---|---|---|---|---|---|---|
//! | x | DVL-aided INS, dead reckoning | 50 Hz | 0 | σ_b 1 m, τ_b 3600 s | 0 | 0 |
//! | z | quartz pressure depth sensor | 10 Hz (SPEC) | 0.01 m | – | 1 mm | 0 |
//! | θ | AHRS (Xsens MTi-300) | 50 Hz (SPEC) | 0.2° | – | 0 | 0 |
//! | u, w | DVL, bottom lock | 7 Hz (SPEC) | 0.0075 m/s (SPEC) | – | 1 mm/s | 0.1 s |
//! | q | AHRS gyro (MTi-300) | 50 Hz | 0.05 °/s | σ_b 10 °/h, τ_b 100 s | 0 | 0 |
//!
//! - x: dead-reckoned position drifts with distance; DVL-aided INS reach about 0.1–0.2 %
//!   of the distance travelled (Tang, Wang, Li, Wu 2013, *Sensors* 13(11): INS/DVL
//!   integration reaches 1‰ (river) and 2‰ (sea trial) of distance travelled, CEP). The
//!   drift from 0 has σ_b√(1 − e^{−2t/τ_b}) = 0.28 m after 150 s, 0.09 % of the 300 m
//!   run at 2 m/s. (A Gauss–Markov drift grows as √t, not linearly: for runs of minutes
//!   this is the 0.1 % figure; for hours it underestimates.)
//! - z: quartz (Paroscientific Digiquartz) depth transmitters: accuracy 0.01 % of full
//!   scale (1 cm for a 100 m range) and resolution 1 mm of water (Pizzi Instruments'
//!   Digiquartz level-meter specification; Sea-Bird application note 20: long-term drift
//!   of Digiquartz sensors within 0.01 % of full scale); taken as white noise 1 cm and a
//!   1 mm quantum.
//! - θ, q: Movella Xsens MTi-300 datasheet (2023): roll/pitch 0.2° RMS; gyro noise density
//!   0.01 °/s/√Hz, so 0.05 °/s RMS in the 25 Hz band of a 50 Hz output; in-run bias
//!   stability 10 °/h, with a correlation time of 100 s (our assumption: the datasheet
//!   gives no Allan-minimum time; MEMS gyros reach it at 10²–10³ s).
//! - u, w: SPEC's ≈ 7 Hz and σ ≈ 0.0075 m/s. Nortek DVL1000: internal ping rate 1–8 Hz
//!   (DVL1000 manual, 2017, §6.3); 0.0075 m/s is 0.5 % of 1.5 m/s, the accuracy class
//!   0.5 %V of Tang et al. 2013. Quantum 1 mm/s: Teledyne RDI Pathfinder DVL Guide (2018),
//!   PD4/PD5 output, velocity LSB 1 mm/s. Latency 0.1 s is our choice (a ping's velocity
//!   is output after the ping and its processing, a fraction of the 0.14 s ping interval).

use crate::error::ScenarioError;
use crate::gauss_markov::{GaussMarkov, Start};
use crate::named::{self, Named};
use crate::rng::{streams, Rng};
use auvpf_core::state::{Measurement, State};
use auvpf_core::state3d::{Measurement3d, State3d};
use serde::{Deserialize, Serialize};

/// The longest accepted latency, samples (8 MB of ring buffer per channel).
pub const MAX_LATENCY_SAMPLES: f64 = 1e6;

/// The default ("ideal") rate, Hz: every sample for any T ≥ 1 µs.
pub const IDEAL_RATE: f64 = 1e6;

/// The channel names, in [`State::NAMES`] order (x, z, theta, u, w, q).
pub const CHANNELS: [&str; 6] = State::NAMES;

/// The channels a 3-D vehicle adds (SPEC §17): y, φ, ψ, v, p, r.
pub const CHANNELS_3D: [&str; 6] = ["y", "phi", "psi", "v", "p", "r"];

/// Every channel of a 3-D vehicle, in [`State3d::NAMES`] order (x y z phi theta psi u v w
/// p q r).
pub const CHANNELS_6DOF: [&str; 12] = State3d::NAMES;

/// For each channel of [`CHANNELS_6DOF`], its index among the sensor channels:
/// 0–5 [`CHANNELS`], 6–11 [`CHANNELS_3D`].
pub(crate) const INDEX_6DOF: [usize; 12] = [0, 6, 1, 7, 2, 8, 3, 9, 4, 10, 5, 11];

/// The accelerometer channels (`sensors.acc_u`, `sensors.acc_w`, [`Accelerometers`]): the
/// specific force along the body's x and z axes, m/s². Named by the instrument, not by a
/// state as the six channels are: what they read is no state's rate (f_u = u̇ + q w +
/// g sin θ), and `f_u` would read as the surge force F_u of the trajectory columns.
pub const CHANNELS_ACC: [&str; 2] = ["acc_u", "acc_w"];

/// The name of sensor channel `index` (0–5 [`CHANNELS`], 6–11 [`CHANNELS_3D`], 12–13
/// [`CHANNELS_ACC`]).
fn channel_name(index: usize) -> &'static str {
    match index {
        0..=5 => CHANNELS[index],
        6..=11 => CHANNELS_3D[index - 6],
        _ => CHANNELS_ACC[index - 12],
    }
}

/// The noise and bias streams of sensor channel `index`.
fn channel_streams(index: usize) -> (u64, u64) {
    match index {
        0..=5 => (streams::SENSOR_NOISE[index], streams::SENSOR_BIAS[index]),
        6..=11 => (
            streams::SENSOR_NOISE_3D[index - 6],
            streams::SENSOR_BIAS_3D[index - 6],
        ),
        _ => (
            streams::SENSOR_NOISE_ACC[index - 12],
            streams::SENSOR_BIAS_ACC[index - 12],
        ),
    }
}

/// A preset (`sensors.preset`): the defaults of every channel key.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SensorPreset {
    /// The paper's world: every channel returns the true state.
    #[default]
    Ideal,
    /// The sensor suite of the module doc (DVL, depth cell, AHRS, INS), with cited figures.
    Typical,
}

impl Named for SensorPreset {
    const WHAT: &'static str = "sensor preset";
    const ALL: &'static [Self] = &[SensorPreset::Ideal, SensorPreset::Typical];

    fn name(&self) -> &'static str {
        match self {
            SensorPreset::Ideal => "ideal",
            SensorPreset::Typical => "typical",
        }
    }
}

named::serde_by_name!(SensorPreset);

/// Declares the channel model's keys once, each with its doc: from the one list come
/// [`ChannelParams`], the channel table as written (every key optional, filled from the
/// preset), the depth cell's table (the same keys and `kind`), how a table lays over the
/// preset's channel, and the keys' names for the checks (`channel_key::rate`, …).
macro_rules! channel_keys {
    ($( $(#[doc = $doc:literal])* $key:ident ),* $(,)?) => {
        /// `[sensors.<channel>]`: one channel's model. Units are the channel's own (m, rad,
        /// m/s, rad/s for x/z, θ, u/w, q).
        #[derive(Debug, Clone, Copy, PartialEq, Serialize)]
        pub struct ChannelParams {
            $( $(#[doc = $doc])* pub $key: f64, )*
        }

        /// The channel keys' names, as the scenario file spells them.
        #[allow(non_upper_case_globals)]
        mod channel_key {
            $( pub(super) const $key: &str = stringify!($key); )*
        }

        impl ChannelParams {
            /// Every key with its value, in declaration order.
            fn keyed(&self) -> [(&'static str, f64); [$(channel_key::$key),*].len()] {
                [$( (channel_key::$key, self.$key), )*]
            }
        }

        /// A channel table as written, every key optional (filled from the preset).
        #[derive(Debug, Clone, Copy, Default, Deserialize)]
        #[serde(deny_unknown_fields)]
        struct RawChannel {
            $( $key: Option<f64>, )*
        }

        impl RawChannel {
            fn over(self, d: ChannelParams) -> ChannelParams {
                ChannelParams {
                    $( $key: self.$key.unwrap_or(d.$key), )*
                }
            }
        }

        /// `[sensors.z]` as written: the channel's keys and the depth cell's kind.
        #[derive(Debug, Clone, Copy, Default, Deserialize)]
        #[serde(deny_unknown_fields)]
        struct RawDepthChannel {
            kind: Option<DepthKind>,
            $( $key: Option<f64>, )*
        }

        impl RawDepthChannel {
            fn over(self, d: DepthChannel) -> DepthChannel {
                let channel = RawChannel {
                    $( $key: self.$key, )*
                };
                DepthChannel {
                    kind: self.kind.unwrap_or(d.kind),
                    channel: channel.over(d.channel),
                }
            }
        }
    };
}

channel_keys! {
    /// Update rate f > 0, Hz (`sensors.<ch>.rate`); ≥ 1/T updates every sample.
    rate,
    /// Latency ≥ 0, s, a whole number of sample times (`sensors.<ch>.latency`).
    latency,
    /// White-noise standard deviation σ ≥ 0 per update (`sensors.<ch>.noise_sd`).
    noise_sd,
    /// Constant bias b₀ (`sensors.<ch>.bias`).
    bias,
    /// Stationary standard deviation σ_b ≥ 0 of the Gauss–Markov bias drift
    /// (`sensors.<ch>.bias_sd`).
    bias_sd,
    /// Correlation time τ_b > 0 of the bias drift, s (`sensors.<ch>.bias_tau`); used when
    /// `bias_sd` > 0.
    bias_tau,
    /// Quantisation step ≥ 0 (`sensors.<ch>.quantum`); 0 = none.
    quantum,
}

impl ChannelParams {
    /// The ideal channel: updates every sample, no latency, noise, bias or quantisation.
    pub const IDEAL: Self = Self {
        rate: IDEAL_RATE,
        latency: 0.0,
        noise_sd: 0.0,
        bias: 0.0,
        bias_sd: 0.0,
        bias_tau: 100.0,
        quantum: 0.0,
    };

    /// Checks the channel called `name` (x, z, theta, u, w, q) for sample time `t` s;
    /// errors name `sensors.<name>.<key>`.
    pub fn validate(&self, name: &str, t: f64) -> Result<(), ScenarioError> {
        use channel_key as k;
        let key = |k: &str| format!("sensors.{name}.{k}");
        for (k, v) in self.keyed() {
            if !v.is_finite() {
                return Err(ScenarioError::invalid(
                    key(k),
                    format!("must be a finite number (got {v})"),
                ));
            }
        }
        if self.rate <= 0.0 {
            return Err(ScenarioError::invalid(
                key(k::rate),
                format!("must be > 0 Hz (got {})", self.rate),
            ));
        }
        for (k, v) in [
            (k::latency, self.latency),
            (k::noise_sd, self.noise_sd),
            (k::bias_sd, self.bias_sd),
            (k::quantum, self.quantum),
        ] {
            if v < 0.0 {
                return Err(ScenarioError::invalid(
                    key(k),
                    format!("must be >= 0 (got {v})"),
                ));
            }
        }
        if self.bias_sd > 0.0 && self.bias_tau <= 0.0 {
            return Err(ScenarioError::invalid(
                key(k::bias_tau),
                format!("must be > 0 when bias_sd > 0 (got {})", self.bias_tau),
            ));
        }
        latency_samples(self.latency, t)
            .map_err(|reason| ScenarioError::invalid(key(k::latency), reason))?;
        Ok(())
    }

    /// True when the channel returns the true value bit for bit.
    pub fn is_ideal(&self, t: f64) -> bool {
        self.rate * t >= 1.0
            && self.latency == 0.0
            && self.noise_sd == 0.0
            && self.bias == 0.0
            && self.bias_sd == 0.0
            && self.quantum == 0.0
    }
}

/// `sensors.z.kind`: what the depth cell measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DepthKind {
    /// Pressure: z plus the waves' dynamic pressure head (SPEC §14; the default).
    #[default]
    Pressure,
    /// The geometric depth z, whatever the sea (SPEC §11's depth channel).
    Ideal,
}

impl Named for DepthKind {
    const WHAT: &'static str = "depth sensor kind";
    const ALL: &'static [Self] = &[DepthKind::Pressure, DepthKind::Ideal];

    fn name(&self) -> &'static str {
        match self {
            DepthKind::Pressure => "pressure",
            DepthKind::Ideal => "ideal",
        }
    }
}

named::serde_by_name!(DepthKind);

/// `[sensors.z]`: the depth channel, its kind and its channel model (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DepthChannel {
    /// What the cell measures (`sensors.z.kind`): `pressure` (default) or `ideal`.
    pub kind: DepthKind,
    /// Rate, latency, noise, bias and quantum (`sensors.z.*`), m.
    #[serde(flatten)]
    pub channel: ChannelParams,
}

impl DepthChannel {
    /// A pressure cell with the channel model `channel`.
    pub const fn pressure(channel: ChannelParams) -> Self {
        Self {
            kind: DepthKind::Pressure,
            channel,
        }
    }
}

/// The latency in whole samples of `t` s, or why it is not one.
fn latency_samples(latency: f64, t: f64) -> Result<usize, String> {
    if !(t.is_finite() && t > 0.0) {
        return Err(format!("needs a sample time > 0 (got {t})"));
    }
    let n = latency / t;
    let whole = n.round();
    if (n - whole).abs() > 1e-6 * whole.max(1.0) {
        return Err(format!(
            "{latency} s is {n} sample times of {t} s, not a whole number: use {} or {} s",
            n.floor() * t,
            n.ceil() * t
        ));
    }
    if whole > MAX_LATENCY_SAMPLES {
        return Err(format!(
            "{whole} samples exceed the limit of {MAX_LATENCY_SAMPLES} samples"
        ));
    }
    Ok(whole as usize)
}

/// `[sensors]`: the preset, the seed and the six channels. Keys a file does not state
/// come from the preset (also when deserialized directly; a scenario loader that fills
/// defaults itself must take them from [`SensorsConfig::preset`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(from = "RawSensors")]
pub struct SensorsConfig {
    /// The preset the channel defaults come from (`sensors.preset`): `ideal` or `typical`.
    pub preset: SensorPreset,
    /// Seed of every channel's streams (`sensors.seed`).
    pub seed: u64,
    /// A multiplier on every channel's white noise σ (`sensors.noise_scale`, default 1):
    /// one key to sweep a noise level.
    pub noise_scale: f64,
    /// Position x, m.
    pub x: ChannelParams,
    /// Depth z, m, and what the cell measures.
    pub z: DepthChannel,
    /// Pitch θ, rad.
    pub theta: ChannelParams,
    /// Surge velocity u, m/s.
    pub u: ChannelParams,
    /// Heave velocity w, m/s.
    pub w: ChannelParams,
    /// Pitch rate q, rad/s.
    pub q: ChannelParams,
    /// The 3-D channels (SPEC §17, a 6-DOF vehicle only), each the preset's when not
    /// stated: position y, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub y: Option<ChannelParams>,
    /// Roll φ, rad.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phi: Option<ChannelParams>,
    /// Heading ψ, rad.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub psi: Option<ChannelParams>,
    /// Sway velocity v, m/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub v: Option<ChannelParams>,
    /// Roll rate p, rad/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub p: Option<ChannelParams>,
    /// Yaw rate r, rad/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub r: Option<ChannelParams>,
    /// The surge accelerometer (specific force f_u, m/s², [`Accelerometers`]); none
    /// when not stated (the default: no scenario reads one unless it says so). A stated
    /// table lays over [`SensorsConfig::preset_accelerometer`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub acc_u: Option<ChannelParams>,
    /// The heave accelerometer (specific force f_w, m/s²).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub acc_w: Option<ChannelParams>,
}

impl Default for SensorsConfig {
    fn default() -> Self {
        Self::preset(SensorPreset::Ideal)
    }
}

impl SensorsConfig {
    /// Every channel as `preset` defines it, seed 1.
    pub fn preset(preset: SensorPreset) -> Self {
        let ideal = ChannelParams::IDEAL;
        match preset {
            SensorPreset::Ideal => Self {
                preset,
                seed: 1,
                noise_scale: 1.0,
                x: ideal,
                z: DepthChannel::pressure(ideal),
                theta: ideal,
                u: ideal,
                w: ideal,
                q: ideal,
                y: None,
                phi: None,
                psi: None,
                v: None,
                p: None,
                r: None,
                acc_u: None,
                acc_w: None,
            },
            SensorPreset::Typical => {
                let deg = std::f64::consts::PI / 180.0;
                let dvl = ChannelParams {
                    rate: 7.0,
                    latency: 0.1,
                    noise_sd: 0.0075,
                    quantum: 0.001,
                    ..ideal
                };
                Self {
                    preset,
                    seed: 1,
                    noise_scale: 1.0,
                    x: ChannelParams {
                        rate: 50.0,
                        bias_sd: 1.0,
                        bias_tau: 3600.0,
                        ..ideal
                    },
                    z: DepthChannel::pressure(ChannelParams {
                        rate: 10.0,
                        noise_sd: 0.01,
                        quantum: 0.001,
                        ..ideal
                    }),
                    theta: ChannelParams {
                        rate: 50.0,
                        noise_sd: 0.2 * deg,
                        ..ideal
                    },
                    u: dvl,
                    w: dvl,
                    q: ChannelParams {
                        rate: 50.0,
                        noise_sd: 0.01 * 25f64.sqrt() * deg,
                        bias_sd: 10.0 / 3600.0 * deg,
                        bias_tau: 100.0,
                        ..ideal
                    },
                    // The 3-D channels come from preset_3d when not stated.
                    ..Self::preset(SensorPreset::Ideal)
                }
            }
        }
    }

    /// The 3-D channels y, φ, ψ, v, p, r ([`CHANNELS_3D`] order) as `preset` defines them:
    /// ideal, or for `typical` y as x (the DVL-aided INS), φ as θ and ψ at 1° RMS (Xsens
    /// MTi-300: roll 0.2°, heading 1° RMS), v as u and w (the DVL), p and r as q (the
    /// AHRS gyro).
    pub fn preset_3d(preset: SensorPreset) -> [ChannelParams; 6] {
        let c = Self::preset(preset);
        let heading = match preset {
            SensorPreset::Ideal => c.theta,
            SensorPreset::Typical => ChannelParams {
                noise_sd: std::f64::consts::PI / 180.0,
                ..c.theta
            },
        };
        [c.x, c.theta, heading, c.u, c.q, c.q]
    }

    /// The accelerometer a stated `[sensors.acc_u]` or `[sensors.acc_w]` lays over:
    /// ideal, or for `typical` a Movella Xsens MTi-300's (datasheet 2023: noise
    /// density 60 µg/√Hz, in-run bias stability 15 µg) at the AHRS's 50 Hz: σ = 60 µg ·
    /// √(25 Hz) = 2.9e-3 m/s² per sample, a drift σ_b 15 µg = 1.5e-4 m/s² with τ_b 100 s
    /// (our assumption, as for the gyro), no latency. The preset's own channels never
    /// include one (it adds no channel no scenario reads).
    pub fn preset_accelerometer(preset: SensorPreset) -> ChannelParams {
        const G: f64 = 9.81;
        match preset {
            SensorPreset::Ideal => ChannelParams::IDEAL,
            SensorPreset::Typical => ChannelParams {
                rate: 50.0,
                noise_sd: 60e-6 * G * 25f64.sqrt(),
                bias_sd: 15e-6 * G,
                bias_tau: 100.0,
                ..ChannelParams::IDEAL
            },
        }
    }

    /// The 3-D channels in [`CHANNELS_3D`] order: each as stated, else the preset's.
    pub fn channels_3d(&self) -> [ChannelParams; 6] {
        let d = Self::preset_3d(self.preset);
        let given = self.given_3d();
        core::array::from_fn(|i| given[i].unwrap_or(d[i]))
    }

    /// The 3-D channels a file stated, in [`CHANNELS_3D`] order.
    fn given_3d(&self) -> [Option<ChannelParams>; 6] {
        [self.y, self.phi, self.psi, self.v, self.p, self.r]
    }

    /// Refuses 3-D channels on a vertical-plane vehicle, naming the first
    /// (`sensors.psi`).
    pub fn refuse_3d_channels(&self) -> Result<(), ScenarioError> {
        match CHANNELS_3D
            .iter()
            .zip(self.given_3d())
            .find(|(_, c)| c.is_some())
        {
            Some((name, _)) => Err(ScenarioError::invalid(
                format!("sensors.{name}"),
                "a 3-D channel: the vertical-plane vehicle has none (it needs \
                 vehicle.preset = \"remus100-6dof\")",
            )),
            None => Ok(()),
        }
    }

    /// The channels in [`CHANNELS`] order.
    pub fn channels(&self) -> [&ChannelParams; 6] {
        [
            &self.x,
            &self.z.channel,
            &self.theta,
            &self.u,
            &self.w,
            &self.q,
        ]
    }

    /// Validates every channel for sample time `t` s.
    pub fn validate(&self, t: f64) -> Result<(), ScenarioError> {
        if !(self.noise_scale.is_finite() && self.noise_scale >= 0.0) {
            return Err(ScenarioError::invalid(
                "sensors.noise_scale",
                format!("must be a finite number >= 0 (got {})", self.noise_scale),
            ));
        }
        let acc = [self.acc_u.as_ref(), self.acc_w.as_ref()];
        let stated_acc = CHANNELS_ACC
            .iter()
            .zip(acc)
            .filter_map(|(n, c)| Some((n, c?)));
        for (name, c) in CHANNELS.iter().zip(self.channels()).chain(stated_acc) {
            c.validate(name, t)?;
            let sd = c.noise_sd * self.noise_scale;
            if !sd.is_finite() {
                return Err(ScenarioError::invalid(
                    "sensors.noise_scale",
                    format!(
                        "{} x sensors.{name}.noise_sd = {} gives a noise standard deviation of {sd}",
                        self.noise_scale, c.noise_sd
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// `[sensors]` as written.
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSensors {
    preset: Option<SensorPreset>,
    seed: Option<u64>,
    noise_scale: Option<f64>,
    x: Option<RawChannel>,
    z: Option<RawDepthChannel>,
    theta: Option<RawChannel>,
    u: Option<RawChannel>,
    w: Option<RawChannel>,
    q: Option<RawChannel>,
    y: Option<RawChannel>,
    phi: Option<RawChannel>,
    psi: Option<RawChannel>,
    v: Option<RawChannel>,
    p: Option<RawChannel>,
    r: Option<RawChannel>,
    acc_u: Option<RawChannel>,
    acc_w: Option<RawChannel>,
}

impl From<RawSensors> for SensorsConfig {
    fn from(r: RawSensors) -> Self {
        let d = SensorsConfig::preset(r.preset.unwrap_or_default());
        let pick = |c: Option<RawChannel>, d: ChannelParams| c.unwrap_or_default().over(d);
        let d3 = SensorsConfig::preset_3d(d.preset);
        let stated = |c: Option<RawChannel>, d: ChannelParams| c.map(|c| c.over(d));
        SensorsConfig {
            preset: d.preset,
            seed: r.seed.unwrap_or(d.seed),
            noise_scale: r.noise_scale.unwrap_or(d.noise_scale),
            x: pick(r.x, d.x),
            z: r.z.unwrap_or_default().over(d.z),
            theta: pick(r.theta, d.theta),
            u: pick(r.u, d.u),
            w: pick(r.w, d.w),
            q: pick(r.q, d.q),
            y: stated(r.y, d3[0]),
            phi: stated(r.phi, d3[1]),
            psi: stated(r.psi, d3[2]),
            v: stated(r.v, d3[3]),
            p: stated(r.p, d3[4]),
            r: stated(r.r, d3[5]),
            acc_u: stated(r.acc_u, SensorsConfig::preset_accelerometer(d.preset)),
            acc_w: stated(r.acc_w, SensorsConfig::preset_accelerometer(d.preset)),
        }
    }
}

impl<'de> Deserialize<'de> for ChannelParams {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Ok(RawChannel::deserialize(d)?.over(ChannelParams::IDEAL))
    }
}

/// `y` rounded to the nearest multiple of `quantum` (> 0). A grid finer than the
/// doubles near `y` (|y/quantum| overflows, as with quantum = 1e-320 in issue 20)
/// leaves `y` as it is, which is what rounding to that grid means; before, it gave ±∞
/// and a measurement the controller could not use.
#[inline]
fn quantise(y: f64, quantum: f64) -> f64 {
    let q = quantum * (y / quantum).round();
    if q.is_finite() {
        q
    } else {
        y
    }
}

/// One channel's state.
#[derive(Debug, Clone)]
struct Channel {
    p: ChannelParams,
    index: usize,
    seed: u64,
    /// Returns the truth unchanged.
    ideal: bool,
    /// rate ≥ 1/T: an update every sample.
    every_sample: bool,
    /// Samples per tick, 1/(f T).
    period: f64,
    /// The next tick n and the sample k_n it falls on.
    tick: u64,
    next_update: u64,
    last_update: u64,
    held: f64,
    has_bias: bool,
    noise: Rng,
    drift: Option<GaussMarkov>,
    t: f64,
    /// Latency ring (empty without latency) and its write position.
    ring: Vec<f64>,
    head: usize,
    /// Beside `ring`: the sample each entry was read at, or [`NOT_NEW`] for a held one.
    stamps: Vec<u64>,
    /// The sample the reading delivered by the last `measure` was taken at, when that
    /// reading is new (a navigation filter fuses it once, at that sample).
    arrived: Option<u64>,
}

/// A latency-ring entry that holds an earlier reading, not a new one.
const NOT_NEW: u64 = u64::MAX;

impl Channel {
    fn new(p: ChannelParams, index: usize, seed: u64, t: f64) -> Result<Self, ScenarioError> {
        p.validate(channel_name(index), t)?;
        let lat = latency_samples(p.latency, t).unwrap_or(0);
        let mut c = Channel {
            p,
            index,
            seed,
            ideal: p.is_ideal(t),
            every_sample: p.rate * t >= 1.0,
            period: 1.0 / (p.rate * t),
            tick: 0,
            next_update: 0,
            last_update: 0,
            held: 0.0,
            has_bias: p.bias != 0.0 || p.bias_sd > 0.0,
            noise: Rng::stream(seed, channel_streams(index).0),
            drift: None,
            t,
            ring: if lat > 0 {
                vec![0.0; lat + 1]
            } else {
                Vec::new()
            },
            head: 0,
            stamps: if lat > 0 {
                vec![NOT_NEW; lat + 1]
            } else {
                Vec::new()
            },
            arrived: None,
        };
        c.reset();
        Ok(c)
    }

    /// Back to the state at construction (schedule, streams, bias), without allocating.
    fn reset(&mut self) {
        self.tick = 0;
        self.next_update = 0;
        self.last_update = 0;
        self.head = 0;
        let (noise, bias) = channel_streams(self.index);
        self.noise = Rng::stream(self.seed, noise);
        self.drift = (self.p.bias_sd > 0.0).then(|| {
            let rng = Rng::stream(self.seed, bias);
            GaussMarkov::new(self.p.bias_sd, self.p.bias_tau, self.t, Start::Zero, rng)
                .expect("validated by ChannelParams::validate")
        });
    }

    /// Whether sample k reads the truth, advancing the tick schedule past k.
    #[inline]
    fn updates_at(&mut self, k: u64) -> bool {
        if self.every_sample {
            return true;
        }
        if k < self.next_update {
            return false;
        }
        while self.next_update <= k {
            self.tick += 1;
            self.next_update = (self.tick as f64 * self.period - 1e-6).ceil() as u64;
        }
        true
    }

    /// A new reading of `truth` at sample k.
    #[inline]
    fn read(&mut self, k: u64, truth: f64) -> f64 {
        let mut y = truth;
        if self.has_bias {
            let drift = match &mut self.drift {
                Some(gm) => gm.advance(k.saturating_sub(self.last_update) as f64 * self.t),
                None => 0.0,
            };
            y += self.p.bias + drift;
        }
        if self.p.noise_sd > 0.0 {
            y += self.p.noise_sd * self.noise.standard_normal();
        }
        if self.p.quantum > 0.0 {
            y = quantise(y, self.p.quantum);
        }
        self.last_update = k;
        y
    }

    #[inline]
    fn measure(&mut self, k: u64, truth: f64) -> f64 {
        if self.ideal {
            self.arrived = Some(k);
            return truth;
        }
        if k == 0 {
            self.reset();
        }
        let updated = self.updates_at(k);
        if updated {
            self.held = self.read(k, truth);
        }
        if self.ring.is_empty() {
            self.arrived = updated.then_some(k);
            return self.held;
        }
        if k == 0 {
            self.ring.fill(self.held);
            self.stamps.fill(NOT_NEW);
        }
        self.ring[self.head] = self.held;
        self.stamps[self.head] = if updated { k } else { NOT_NEW };
        self.head += 1;
        if self.head == self.ring.len() {
            self.head = 0;
        }
        let stamp = self.stamps[self.head];
        self.arrived = (stamp != NOT_NEW).then_some(stamp);
        self.ring[self.head]
    }
}

impl Channel {
    /// The age of what the channel delivers at sample `k`: the time since its newest
    /// update plus its latency, s; 0 when ideal.
    fn age(&self, k: u64) -> f64 {
        if self.ideal {
            0.0
        } else {
            k.saturating_sub(self.last_update) as f64 * self.t + self.p.latency
        }
    }
}

/// The six channels of a run: call [`Sensors::measure`] once per sample.
#[derive(Debug, Clone)]
pub struct Sensors {
    channels: [Channel; 6],
    ideal: bool,
    /// The sample of the last `measure`.
    last: u64,
    /// The depth cell adds the waves' pressure head (pressure kind, waves on).
    pressure: bool,
    /// The depth cell is a pressure cell (`sensors.z.kind`).
    pressure_kind: bool,
    /// The accelerometers, when `[sensors.acc_u]` and `[sensors.acc_w]` are stated.
    accelerometers: Option<Accelerometers>,
}

impl Sensors {
    /// The sensors of `config` for sample time `sample_time` s (validates; allocates the
    /// latency buffers once). The streams are seeded by `config.seed`.
    pub fn new(config: &SensorsConfig, sample_time: f64) -> Result<Self, ScenarioError> {
        if !(sample_time.is_finite() && sample_time > 0.0) {
            return Err(ScenarioError::invalid(
                "sample_time",
                format!("must be a finite number > 0 (got {sample_time})"),
            ));
        }
        config.validate(sample_time)?;
        let c = config.channels();
        let make = |i: usize| {
            let scaled = ChannelParams {
                noise_sd: c[i].noise_sd * config.noise_scale,
                ..*c[i]
            };
            Channel::new(scaled, i, config.seed, sample_time)
        };
        let channels = [make(0)?, make(1)?, make(2)?, make(3)?, make(4)?, make(5)?];
        let ideal = channels.iter().all(|c| c.ideal);
        Ok(Self {
            channels,
            ideal,
            last: 0,
            pressure: false,
            pressure_kind: config.z.kind == DepthKind::Pressure,
            accelerometers: Accelerometers::new(config, sample_time)?,
        })
    }

    /// These sensors under waves (`waves` true): a pressure depth cell then reads the
    /// dynamic pressure head as well ([`Sensors::measure_with_head`]), so the sensors
    /// are no longer ideal even if every channel is.
    pub fn in_waves(mut self, waves: bool) -> Self {
        self.pressure = waves && self.pressure_kind;
        self.ideal = self.ideal && !self.pressure;
        self
    }

    /// Whether the depth cell needs the pressure head of the waves at each sample.
    pub fn reads_pressure(&self) -> bool {
        self.pressure
    }

    /// True when every channel returns the true state bit for bit.
    pub fn is_ideal(&self) -> bool {
        self.ideal
    }

    /// What the controller sees at sample `k` (t_k = k T) of the true state `truth`.
    /// Call with k = 0, 1, 2, … in order, once per sample; k = 0 restarts the sensors
    /// (schedule, bias and streams as at construction, so a rerun repeats its numbers).
    /// No allocation. Ideal sensors return `truth` itself.
    #[inline]
    pub fn measure(&mut self, k: u64, truth: &State) -> Measurement {
        self.last = k;
        if self.ideal {
            return *truth;
        }
        self.read_channels(k, truth.values())
    }

    /// [`Sensors::measure`] under waves: a pressure depth cell reads z + `head` (the
    /// dynamic pressure head η_p/(ρg) at the vehicle, m) before its noise and
    /// quantisation; any other cell ignores `head`.
    #[inline]
    pub fn measure_with_head(&mut self, k: u64, truth: &State, head: f64) -> Measurement {
        self.last = k;
        if self.ideal {
            return *truth;
        }
        let mut v = truth.values();
        if self.pressure {
            v[1] += head;
        }
        self.read_channels(k, v)
    }

    /// At sample `k` (after [`Sensors::measure`]), the age of what each channel (x, z,
    /// θ, u, w, q) delivers: the time since its newest update plus its latency, s; 0 for
    /// ideal channels. The raw sensor timestamps the supervisor watches (SPEC §16).
    pub fn ages(&self, k: u64) -> [f64; 6] {
        if self.ideal {
            return [0.0; 6];
        }
        core::array::from_fn(|i| self.channels[i].age(k))
    }

    #[inline]
    fn read_channels(&mut self, k: u64, v: [f64; 6]) -> Measurement {
        let [c0, c1, c2, c3, c4, c5] = &mut self.channels;
        State::from_values([
            c0.measure(k, v[0]),
            c1.measure(k, v[1]),
            c2.measure(k, v[2]),
            c3.measure(k, v[3]),
            c4.measure(k, v[4]),
            c5.measure(k, v[5]),
        ])
    }
}

impl Sensors {
    /// Per channel ([`CHANNELS`] order), the sample at which the reading the last
    /// [`Sensors::measure`] delivered was taken, when that reading is new at this
    /// sample (it then arrived `k − stamp` samples, the channel's latency, after it was
    /// taken); `None` when the channel holds an earlier reading. An ideal channel has a
    /// new reading every sample. Readings taken at sample 0 arrive at their latency
    /// (those delivered before are the same sample-0 reading, held).
    pub fn arrivals(&self) -> [Option<u64>; 6] {
        if self.ideal {
            return [Some(self.last); 6];
        }
        core::array::from_fn(|i| self.channels[i].arrived)
    }

    /// Each channel's parameters, noise scaled by `noise_scale` ([`CHANNELS`] order).
    pub fn channel_params(&self) -> [ChannelParams; 6] {
        core::array::from_fn(|i| self.channels[i].p)
    }

    /// The accelerometers, when the scenario states both (not read by
    /// [`Sensors::measure`]: the navigator samples them after the plant's step).
    pub fn accelerometers(&self) -> Option<&Accelerometers> {
        self.accelerometers.as_ref()
    }
}

/// The specific force (f_u, f_w) an accelerometer pair at the origin of the body axes
/// reads, m/s² (SPEC §1 axes: x forward, z down, θ nose up; Fossen 2021 §14.1): the
/// acceleration of the body relative to inertial space minus gravity, in body axes,
///
///   f = ν̇ + ω × ν − Rᵀ(θ) (0, g):  f_u = u̇ + q w + g sin θ,  f_w = ẇ − q u − g cos θ,
///
/// with ν̇ = (u̇, ẇ) the rates of the velocity over ground in body axes (the plant's) and
/// ω × ν = (q w, −q u) in the vertical plane. At rest and level it is (0, −g).
#[inline]
pub fn specific_force(s: &State, u_dot: f64, w_dot: f64, g: f64) -> (f64, f64) {
    let (sin, cos) = crate::elementary::sin_cos(s.theta);
    (u_dot + s.q * s.w + g * sin, w_dot - s.q * s.u - g * cos)
}

/// The accelerometers (`[sensors.acc_u]`, `[sensors.acc_w]`): two channels with the
/// model of the others (rate, latency, noise, bias constant + Gauss–Markov, quantum),
/// reading the [`specific_force`] of each sample. A channel slower than the samples
/// reads, at its update, the **mean** specific force of the samples since its last one
/// (the first included on its first update): the velocity increment over its period,
/// what a strapdown IMU's Δv output gives (Groves 2013, §4.1), so that no part of the
/// motion between updates is lost or aliased. No allocation per sample.
#[derive(Debug, Clone)]
pub struct Accelerometers {
    channels: [Channel; 2],
    /// Per channel, Σ f since its last update and the samples summed.
    sum: [f64; 2],
    count: [u32; 2],
}

impl Accelerometers {
    /// The accelerometers of `config`, when it states both; one without the other is
    /// refused, naming the missing one.
    pub fn new(config: &SensorsConfig, sample_time: f64) -> Result<Option<Self>, ScenarioError> {
        let (u, w) = match (config.acc_u, config.acc_w) {
            (None, None) => return Ok(None),
            (Some(u), Some(w)) => (u, w),
            (u, _) => {
                let missing = CHANNELS_ACC[usize::from(u.is_some())];
                return Err(ScenarioError::invalid(
                    format!("sensors.{missing}"),
                    "the accelerometers come as a pair: state [sensors.acc_u] and \
                     [sensors.acc_w]",
                ));
            }
        };
        let make = |p: ChannelParams, i: usize| {
            let scaled = ChannelParams {
                noise_sd: p.noise_sd * config.noise_scale,
                ..p
            };
            Channel::new(scaled, 12 + i, config.seed, sample_time)
        };
        Ok(Some(Self {
            channels: [make(u, 0)?, make(w, 1)?],
            sum: [0.0; 2],
            count: [0; 2],
        }))
    }

    /// The reading (f_u, f_w) delivered at sample `k` of the true specific force `f`
    /// (call with k = 0, 1, 2, … once per sample; k = 0 restarts them), and whether
    /// either is new at this sample (it then describes the sample its latency before).
    #[inline]
    pub fn measure(&mut self, k: u64, f: (f64, f64)) -> ((f64, f64), bool) {
        let truth = [f.0, f.1];
        let mut y = [0.0; 2];
        let mut new = false;
        for (i, c) in self.channels.iter_mut().enumerate() {
            if k == 0 {
                (self.sum[i], self.count[i]) = (0.0, 0);
            }
            self.sum[i] += truth[i];
            self.count[i] += 1;
            y[i] = c.measure(k, self.sum[i] / f64::from(self.count[i]));
            // A channel updated at k (`read` stamps it) starts a new sum.
            if c.ideal || c.last_update == k {
                (self.sum[i], self.count[i]) = (0.0, 0);
            }
            new |= c.arrived.is_some();
        }
        ((y[0], y[1]), new)
    }

    /// The two channels' parameters, noise scaled ([`CHANNELS_ACC`] order).
    pub fn channel_params(&self) -> [ChannelParams; 2] {
        [self.channels[0].p, self.channels[1].p]
    }
}

/// The twelve channels of a 3-D run (SPEC §17): the six of [`Sensors`] (their streams
/// and numbers as in the vertical plane) and y, φ, ψ, v, p, r on streams of their own. In
/// waves ([`Sensors3d::in_waves`]) a pressure cell reads z plus the waves' head
/// ([`Sensors3d::measure_with_head`]), as in the vertical plane. Call
/// [`Sensors3d::measure`] (or `measure_with_head`) once per sample.
#[derive(Debug, Clone)]
pub struct Sensors3d {
    vertical: Sensors,
    extra: [Channel; 6],
    ideal: bool,
}

impl Sensors3d {
    /// The sensors of `config` for sample time `sample_time` s (validates, naming
    /// `sensors.<channel>.<key>`).
    pub fn new(config: &SensorsConfig, sample_time: f64) -> Result<Self, ScenarioError> {
        let vertical = Sensors::new(config, sample_time)?;
        let c = config.channels_3d();
        let make = |i: usize| {
            let scaled = ChannelParams {
                noise_sd: c[i].noise_sd * config.noise_scale,
                ..c[i]
            };
            if !scaled.noise_sd.is_finite() {
                return Err(ScenarioError::invalid(
                    "sensors.noise_scale",
                    format!(
                        "{} x sensors.{}.noise_sd = {} gives a noise standard deviation of {}",
                        config.noise_scale, CHANNELS_3D[i], c[i].noise_sd, scaled.noise_sd
                    ),
                ));
            }
            Channel::new(scaled, 6 + i, config.seed, sample_time)
        };
        let extra = [make(0)?, make(1)?, make(2)?, make(3)?, make(4)?, make(5)?];
        let ideal = vertical.is_ideal() && extra.iter().all(|c| c.ideal);
        Ok(Self {
            vertical,
            extra,
            ideal,
        })
    }

    /// These sensors under waves (`waves` true): a pressure depth cell then reads the
    /// waves' head as well ([`Sensors::in_waves`]), so they are not ideal.
    pub fn in_waves(mut self, waves: bool) -> Self {
        self.vertical = self.vertical.in_waves(waves);
        self.ideal = self.ideal && !self.vertical.reads_pressure();
        self
    }

    /// Whether the depth cell needs the waves' pressure head at each sample.
    pub fn reads_pressure(&self) -> bool {
        self.vertical.reads_pressure()
    }

    /// True when every channel returns the true state bit for bit.
    pub fn is_ideal(&self) -> bool {
        self.ideal
    }

    /// What the controller sees at sample `k` of the true state `truth` (call with k = 0,
    /// 1, 2, … once per sample; k = 0 restarts the channels). No allocation.
    #[inline]
    pub fn measure(&mut self, k: u64, truth: &State3d) -> Measurement3d {
        if self.ideal {
            return *truth;
        }
        let m = self.vertical.measure(k, &truth.vertical());
        self.with_lateral(k, truth, &m)
    }

    /// [`Sensors3d::measure`] under waves: a pressure depth cell reads z + `head` (the
    /// waves' dynamic pressure head at the hull, m; SPEC §14), as
    /// [`Sensors::measure_with_head`] in the vertical plane; another depth cell ignores it.
    #[inline]
    pub fn measure_with_head(&mut self, k: u64, truth: &State3d, head: f64) -> Measurement3d {
        if self.ideal {
            return *truth;
        }
        let m = self.vertical.measure_with_head(k, &truth.vertical(), head);
        self.with_lateral(k, truth, &m)
    }

    /// The vertical channels' reading `m` with the six lateral channels' of sample `k`.
    #[inline]
    fn with_lateral(&mut self, k: u64, truth: &State3d, m: &Measurement) -> Measurement3d {
        let [y, phi, psi, v, p, r] = &mut self.extra;
        Measurement3d {
            x: m.x,
            y: y.measure(k, truth.y),
            z: m.z,
            phi: phi.measure(k, truth.phi),
            theta: m.theta,
            psi: psi.measure(k, truth.psi),
            u: m.u,
            v: v.measure(k, truth.v),
            w: m.w,
            p: p.measure(k, truth.p),
            q: m.q,
            r: r.measure(k, truth.r),
        }
    }

    /// At sample `k` (after [`Sensors3d::measure`]), the age of each channel's reading in
    /// [`CHANNELS_6DOF`] order, s (the raw sensor timestamps the supervisor watches).
    pub fn ages(&self, k: u64) -> [f64; 12] {
        if self.ideal {
            return [0.0; 12];
        }
        core::array::from_fn(|i| match INDEX_6DOF[i] {
            j @ 0..=5 => self.vertical.channels[j].age(k),
            j => self.extra[j - 6].age(k),
        })
    }

    /// At sample `k` (after [`Sensors3d::measure`]), per channel ([`CHANNELS_6DOF`]
    /// order) the sample the newest reading was taken at when it is new at this sample
    /// ([`Sensors::arrivals`]), `None` when the channel holds an earlier reading; ideal
    /// sensors have a new reading of every channel every sample.
    pub fn arrivals(&self, k: u64) -> [Option<u64>; 12] {
        if self.ideal {
            return [Some(k); 12];
        }
        let vertical = self.vertical.arrivals();
        core::array::from_fn(|i| match INDEX_6DOF[i] {
            j @ 0..=5 => vertical[j],
            j => self.extra[j - 6].arrived,
        })
    }

    /// Each channel's parameters, noise scaled, in [`CHANNELS_6DOF`] order.
    pub fn channel_params(&self) -> [ChannelParams; 12] {
        core::array::from_fn(|i| match INDEX_6DOF[i] {
            j @ 0..=5 => self.vertical.channels[j].p,
            j => self.extra[j - 6].p,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Arrivals: a new reading arrives at its update sample plus the latency, stamped
    /// with its update sample; between, nothing new.
    #[test]
    fn arrivals_are_the_updates_delayed_by_the_latency() {
        let p = ChannelParams {
            rate: 10.0,
            latency: 0.05,
            ..ChannelParams::IDEAL
        };
        let mut s = Sensors::new(&with_u(p), 0.001).unwrap();
        let mut seen = Vec::new();
        for k in 0..1000u64 {
            s.measure(k, &state(k as f64));
            let a = s.arrivals();
            assert_eq!(a[0], Some(k), "an ideal channel is new every sample");
            if let Some(stamp) = a[3] {
                seen.push((k, stamp));
            }
        }
        let expected: Vec<(u64, u64)> = (0..10).map(|n| (100 * n + 50, 100 * n)).collect();
        assert_eq!(seen[..10], expected[..]);
        assert_eq!(seen.len(), 10);
        let mut plain = Sensors::new(
            &with_u(ChannelParams {
                rate: 7.0,
                ..ChannelParams::IDEAL
            }),
            0.001,
        )
        .unwrap();
        let news: Vec<u64> = (0..1001u64)
            .filter(|&k| {
                plain.measure(k, &state(1.0));
                plain.arrivals()[3] == Some(k)
            })
            .collect();
        assert_eq!(
            news,
            (0..=7)
                .map(|n: u64| (n * 1000).div_ceil(7))
                .collect::<Vec<_>>()
        );
        let mut ideal = Sensors::new(&SensorsConfig::default(), 0.001).unwrap();
        ideal.measure(5, &state(1.0));
        assert_eq!(ideal.arrivals(), [Some(5); 6]);
    }

    fn key_of(e: ScenarioError) -> String {
        match e {
            ScenarioError::Invalid { key, .. } => key,
            other => panic!("{other:?}"),
        }
    }

    fn with_u(p: ChannelParams) -> SensorsConfig {
        SensorsConfig {
            u: p,
            ..Default::default()
        }
    }

    fn state(v: f64) -> State {
        State::from_values([v, -v, 0.5 * v, 2.0 * v, -0.0, v])
    }

    #[test]
    fn noise_scale_multiplies_every_noise_draw() {
        let noisy = ChannelParams {
            noise_sd: 0.01,
            ..ChannelParams::IDEAL
        };
        let error = |scale: f64| {
            let c = SensorsConfig {
                noise_scale: scale,
                ..with_u(noisy)
            };
            let mut s = Sensors::new(&c, 0.001).unwrap();
            (0..100u64)
                .map(|k| s.measure(k, &state(1.0)).u - 2.0)
                .collect::<Vec<_>>()
        };
        let (one, two, zero) = (error(1.0), error(2.0), error(0.0));
        assert!(one.iter().any(|e| e.abs() > 1e-3));
        for (a, b) in one.iter().zip(&two) {
            assert!((2.0 * a - b).abs() < 1e-15, "{a} {b}");
        }
        assert!(zero.iter().all(|e| *e == 0.0));
        let bad = SensorsConfig {
            noise_scale: -1.0,
            ..SensorsConfig::default()
        };
        let e = Sensors::new(&bad, 0.001).unwrap_err().to_string();
        assert!(e.starts_with("`sensors.noise_scale`"), "{e}");
    }

    #[test]
    fn ideal_sensors_return_the_truth_bit_for_bit() {
        let mut s = Sensors::new(&SensorsConfig::default(), 0.001).unwrap();
        assert!(s.is_ideal());
        for k in 0..1000u64 {
            let t = State::from_values([
                1e-300 * k as f64,
                -0.0,
                f64::MIN_POSITIVE,
                3.7,
                -2.2e9,
                1.0 / 3.0,
            ]);
            let m = s.measure(k, &t);
            for (a, b) in m.values().iter().zip(t.values()) {
                assert_eq!(a.to_bits(), b.to_bits());
            }
        }
        // An ideal channel beside a noisy one is still bit for bit.
        let mut s = Sensors::new(
            &with_u(ChannelParams {
                noise_sd: 0.1,
                ..ChannelParams::IDEAL
            }),
            0.001,
        )
        .unwrap();
        assert!(!s.is_ideal());
        let t = state(1.25);
        let m = s.measure(0, &t);
        assert_eq!(m.w.to_bits(), (-0.0f64).to_bits());
        assert_eq!((m.x, m.z, m.theta, m.q), (t.x, t.z, t.theta, t.q));
        assert_ne!(m.u, t.u);
        // The default rate updates every sample down to T = 1 µs.
        assert!(ChannelParams::IDEAL.is_ideal(1e-6));
    }

    /// Update instants and the zero-order hold, exact to the sample: 7 Hz at T = 1 ms
    /// updates at ⌈1000 n/7⌉ (0, 143, 286, 429, 572, 715, 858, 1000, …), 10 Hz every 100
    /// samples; the output changes only there.
    #[test]
    fn update_instants_are_exact_and_hold_between() {
        for (rate, t, expect) in [
            (
                7.0,
                0.001,
                (0..=70)
                    .map(|n: u64| (n * 1000).div_ceil(7))
                    .collect::<Vec<u64>>(),
            ),
            (10.0, 0.001, (0..=100).map(|n| 100 * n).collect()),
            (50.0, 0.001, (0..=500).map(|n| 20 * n).collect()),
            (
                3.0,
                0.01,
                (0..=30).map(|n: u64| (n * 100).div_ceil(3)).collect(),
            ),
        ] {
            let mut s = Sensors::new(
                &with_u(ChannelParams {
                    rate,
                    ..ChannelParams::IDEAL
                }),
                t,
            )
            .unwrap();
            let n = (10.0 / t).round() as u64;
            let mut changes = vec![0u64];
            let mut last = s.measure(0, &state(0.0)).u;
            assert_eq!(last, 0.0);
            for k in 1..=n {
                let m = s.measure(k, &state(k as f64)).u;
                if m != last {
                    assert_eq!(
                        m,
                        2.0 * k as f64,
                        "rate {rate}: the reading is the truth at the update"
                    );
                    changes.push(k);
                }
                last = m;
            }
            assert_eq!(changes, expect, "rate {rate} at T = {t}");
        }
    }

    /// Latency: the output is the reading L samples earlier; before that, the first reading.
    #[test]
    fn latency_delays_by_whole_samples() {
        let p = ChannelParams {
            rate: 10.0,
            latency: 0.05,
            ..ChannelParams::IDEAL
        };
        let mut s = Sensors::new(&with_u(p), 0.001).unwrap();
        let mut plain = Sensors::new(
            &with_u(ChannelParams {
                rate: 10.0,
                ..ChannelParams::IDEAL
            }),
            0.001,
        )
        .unwrap();
        let produced: Vec<f64> = (0..2000u64)
            .map(|k| plain.measure(k, &state(k as f64 + 1.0)).u)
            .collect();
        for k in 0..2000u64 {
            let m = s.measure(k, &state(k as f64 + 1.0)).u;
            let expected = if k < 50 {
                produced[0]
            } else {
                produced[k as usize - 50]
            };
            assert_eq!(m, expected, "k {k}");
        }
        // The first change after the start is at 100 + 50 samples.
        let mut s = Sensors::new(&with_u(p), 0.001).unwrap();
        let first = (0..400u64).find(|&k| s.measure(k, &state(k as f64 + 1.0)).u != 2.0);
        assert_eq!(first, Some(150));
        // Latency 0.1 s at T = 0.003 s is not whole: refused with the nearest choices.
        let e = SensorsConfig::preset(SensorPreset::Typical)
            .validate(0.003)
            .unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.starts_with("`sensors.u.latency`") && msg.contains("0.099"),
            "{msg}"
        );
    }

    /// White noise: 100 000 updates, sample mean within 5σ/√n, sample sd within 5 standard
    /// errors (σ/√(2n) = 0.22 %), lag-1 correlation within 5/√n.
    #[test]
    fn noise_has_the_stated_sd_and_is_white() {
        let sd = 0.0075;
        let mut s = Sensors::new(
            &with_u(ChannelParams {
                noise_sd: sd,
                ..ChannelParams::IDEAL
            }),
            0.001,
        )
        .unwrap();
        let n = 100_000;
        let e: Vec<f64> = (0..n as u64)
            .map(|k| s.measure(k, &state(1.0)).u - 2.0)
            .collect();
        let mean = e.iter().sum::<f64>() / n as f64;
        let var = e.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        let r1 = e
            .windows(2)
            .map(|w| (w[0] - mean) * (w[1] - mean))
            .sum::<f64>()
            / (n as f64 * var);
        let nf = n as f64;
        eprintln!(
            "noise: mean/σ {:.4} (±{:.4}), sd/σ {:.4} (1 ± {:.4}), r1 {r1:.4} (±{:.4})",
            mean / sd,
            5.0 / nf.sqrt(),
            var.sqrt() / sd,
            5.0 / (2.0 * nf).sqrt(),
            5.0 / nf.sqrt()
        );
        assert!((mean / sd).abs() < 5.0 / nf.sqrt());
        assert!((var.sqrt() / sd - 1.0).abs() < 5.0 / (2.0 * nf).sqrt());
        assert!(r1.abs() < 5.0 / nf.sqrt());
    }

    /// A 6-DOF state whose every variable differs.
    fn state_3d(k: u64) -> State3d {
        let t = k as f64 * 1e-3;
        State3d::from_values(core::array::from_fn(|i| (i as f64 + 1.0) * (1.0 + 0.1 * t)))
    }

    #[test]
    fn the_3d_sensors_keep_the_vertical_channels_numbers_bit_for_bit() {
        // The typical preset and a noisy heading: the six vertical channels read exactly
        // what the vertical-plane sensors read (the new channels draw from streams of
        // their own), and the new ones differ from the truth.
        let mut config = SensorsConfig::preset(SensorPreset::Typical);
        config.psi = Some(ChannelParams {
            noise_sd: 0.05,
            ..ChannelParams::IDEAL
        });
        let mut vertical = Sensors::new(&config, 0.001).unwrap();
        let mut three = Sensors3d::new(&config, 0.001).unwrap();
        assert!(!three.is_ideal());
        let mut moved = [false; 12];
        for k in 0..5000 {
            let truth = state_3d(k);
            let m = three.measure(k, &truth);
            let v = vertical.measure(k, &truth.vertical());
            assert_eq!(
                m.vertical().values().map(f64::to_bits),
                v.values().map(f64::to_bits)
            );
            assert_eq!(three.ages(k)[2], vertical.ages(k)[1], "z's age");
            for (i, (a, b)) in m.values().iter().zip(truth.values()).enumerate() {
                moved[i] |= a != &b;
            }
        }
        assert!(
            moved.iter().all(|&m| m),
            "every typical channel is a sensor: {moved:?}"
        );
        // Ideal sensors are the truth, bit for bit.
        let mut ideal = Sensors3d::new(&SensorsConfig::default(), 0.001).unwrap();
        assert!(ideal.is_ideal());
        assert_eq!(ideal.measure(3, &state_3d(3)), state_3d(3));
        assert_eq!(ideal.ages(3), [0.0; 12]);
    }

    #[test]
    fn a_3d_channel_updates_at_its_rate_arrives_after_its_latency_with_its_noise() {
        // ψ at 50 Hz, 0.1 s latency, σ = 1° (the typical heading), T = 1 ms.
        let sd = std::f64::consts::PI / 180.0;
        let config = SensorsConfig {
            psi: Some(ChannelParams {
                rate: 50.0,
                latency: 0.1,
                noise_sd: sd,
                ..ChannelParams::IDEAL
            }),
            ..SensorsConfig::default()
        };
        let mut s = Sensors3d::new(&config, 0.001).unwrap();
        let n = 400_000u64;
        let mut reads = Vec::new();
        let mut last = f64::NAN;
        for k in 0..n {
            // The truth ψ = 10 k (rad): which sample a reading was taken at shows.
            let truth = State3d {
                psi: 10.0 * k as f64,
                ..State3d::default()
            };
            let m = s.measure(k, &truth);
            assert_eq!(m.x, 0.0, "other channels ideal");
            if m.psi != last {
                reads.push((k, m.psi));
                last = m.psi;
            }
            // The age: time since the newest update (every 20 samples) plus 0.1 s.
            let age = s.ages(k)[5];
            let expected = (k % 20) as f64 * 0.001 + 0.1;
            assert!((age - expected).abs() < 1e-12, "k = {k}: {age}");
        }
        // Rate and latency exact: a new value every 20 samples, taken 100 samples before
        // it arrives (the reading of sample j is 10 j + noise; |noise| ≪ 10 rad).
        let mut residuals = Vec::new();
        for w in reads.windows(2).skip(1) {
            assert_eq!(w[1].0 - w[0].0, 20, "{w:?}");
        }
        for &(k, y) in reads.iter().skip(1) {
            let taken = k - 100;
            assert_eq!(taken % 20, 0);
            residuals.push(y - 10.0 * taken as f64);
        }
        // Noise sd: (N − 1) s²/σ² is χ²(N − 1); its 99.9 % interval is N − 1 ± 3.29
        // √(2(N − 1)) (normal approximation, N ≈ 20 000).
        let m = residuals.len() as f64;
        let mean = residuals.iter().sum::<f64>() / m;
        let ss = residuals.iter().map(|r| (r - mean).powi(2)).sum::<f64>();
        let chi2 = ss / (sd * sd);
        let half = 3.29 * (2.0 * (m - 1.0)).sqrt();
        eprintln!(
            "psi: N = {m}, chi2 = {chi2:.1}, interval {:.1} ± {half:.1}",
            m - 1.0
        );
        assert!((chi2 - (m - 1.0)).abs() < half, "{chi2} vs {}", m - 1.0);
        assert!(mean.abs() < 3.29 * sd / m.sqrt(), "{mean}");
    }

    #[test]
    fn a_3d_channel_on_a_vertical_plane_vehicle_is_refused_by_name() {
        let config: SensorsConfig =
            toml::from_str("preset = \"typical\"\n[psi]\nnoise_sd = 0.1\n").unwrap();
        assert_eq!(config.psi.unwrap().noise_sd, 0.1);
        assert_eq!(config.psi.unwrap().rate, 50.0, "the rest from the preset");
        let e = config.refuse_3d_channels().unwrap_err();
        assert!(e.to_string().contains("sensors.psi"), "{e}");
        assert!(SensorsConfig::preset(SensorPreset::Typical)
            .refuse_3d_channels()
            .is_ok());
        // A bad 3-D key names itself.
        let bad = SensorsConfig {
            r: Some(ChannelParams {
                rate: -1.0,
                ..ChannelParams::IDEAL
            }),
            ..SensorsConfig::default()
        };
        assert_eq!(
            key_of(Sensors3d::new(&bad, 0.001).unwrap_err()),
            "sensors.r.rate"
        );
    }

    #[test]
    fn quantisation_is_exact() {
        let q = 0.001;
        let mut s = Sensors::new(
            &with_u(ChannelParams {
                quantum: q,
                ..ChannelParams::IDEAL
            }),
            0.001,
        )
        .unwrap();
        for k in 0..10_000u64 {
            let truth = 1.234_567 + 1e-5 * k as f64;
            let y = s
                .measure(
                    k,
                    &State {
                        u: truth,
                        ..State::default()
                    },
                )
                .u;
            assert_eq!(y, q * (truth / q).round(), "k {k}");
            assert!((y - truth).abs() <= 0.5 * q + 1e-15);
        }
        // With noise, still on the grid.
        let mut s = Sensors::new(
            &with_u(ChannelParams {
                quantum: 0.01,
                noise_sd: 0.05,
                ..ChannelParams::IDEAL
            }),
            0.001,
        )
        .unwrap();
        for k in 0..1000u64 {
            let y = s.measure(k, &state(0.3)).u;
            assert_eq!(y, 0.01 * (y / 0.01).round());
        }
    }

    /// Bias: the constant is exact; the drift starts at 0 and reaches the stationary
    /// variance σ_b² with correlation e^{−1} at lag τ_b. 2 000 000 updates at 100 Hz over
    /// 20 000 τ_b: bounds 5 standard errors (variance ratio √(2τ/D) = 1 %, r(τ) 0.0055).
    #[test]
    fn bias_is_constant_plus_gauss_markov_from_zero() {
        let mut s = Sensors::new(
            &with_u(ChannelParams {
                bias: 0.25,
                ..ChannelParams::IDEAL
            }),
            0.001,
        )
        .unwrap();
        assert_eq!(s.measure(0, &state(1.0)).u, 2.25);
        let (sd, tau, t) = (0.1, 1.0, 0.01);
        let p = ChannelParams {
            rate: 100.0,
            bias_sd: sd,
            bias_tau: tau,
            ..ChannelParams::IDEAL
        };
        let mut s = Sensors::new(&with_u(p), t).unwrap();
        let n = 2_000_000usize;
        let b: Vec<f64> = (0..n as u64).map(|k| s.measure(k, &state(0.0)).u).collect();
        assert_eq!(b[0], 0.0, "the drift starts at 0");
        let tail = &b[1000..];
        let m = tail.len() as f64;
        let mean = tail.iter().sum::<f64>() / m;
        let var = tail.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / m;
        let lag = (tau / t) as usize;
        let r = tail
            .windows(lag + 1)
            .map(|w| (w[0] - mean) * (w[lag] - mean))
            .sum::<f64>()
            / ((m - lag as f64) * var);
        let d_over_tau = m * t / tau;
        let (se_v, se_r) = (
            (2.0 / d_over_tau).sqrt(),
            ((1.0 - 3.0 * (-2.0f64).exp()) / d_over_tau).sqrt(),
        );
        eprintln!(
            "bias drift: var/σ² {:.4} (1 ± {:.4}), r(τ) {r:.4} (0.3679 ± {:.4})",
            var / (sd * sd),
            5.0 * se_v,
            5.0 * se_r
        );
        assert!((var / (sd * sd) - 1.0).abs() < 5.0 * se_v);
        assert!((r - (-1.0f64).exp()).abs() < 5.0 * se_r);
        // Slower updates advance the same process by the elapsed time: at 7 Hz the
        // drift variance is still σ_b² (the discretisation is exact for any interval).
        let mut slow = Sensors::new(&with_u(ChannelParams { rate: 7.0, ..p }), t).unwrap();
        let mut last = f64::NAN;
        let mut readings = Vec::new();
        for k in 0..n as u64 {
            let y = slow.measure(k, &state(0.0)).u;
            if y != last && k > 1000 {
                readings.push(y);
            }
            last = y;
        }
        let mv = readings.iter().map(|x| x * x).sum::<f64>() / readings.len() as f64;
        assert!((mv / (sd * sd) - 1.0).abs() < 5.0 * se_v, "{mv}");
    }

    /// SPEC §14: a pressure cell under waves reads z + head before its noise and its
    /// quantum (so the reading is on the 1 mm grid and its error is the noise alone);
    /// `ideal` ignores the head; in a calm sea (`in_waves(false)`) the pressure cell is
    /// ideal and returns the truth bit for bit.
    #[test]
    fn a_pressure_cell_reads_the_pressure_head_before_noise_and_quantum() {
        let cell = ChannelParams {
            noise_sd: 0.01,
            quantum: 0.001,
            ..ChannelParams::IDEAL
        };
        let config = |kind| SensorsConfig {
            z: DepthChannel {
                kind,
                channel: cell,
            },
            ..Default::default()
        };
        let head = 0.337;
        let truth = state(1.0);
        let mut pressure = Sensors::new(&config(DepthKind::Pressure), 0.001)
            .unwrap()
            .in_waves(true);
        let mut geometric = Sensors::new(&config(DepthKind::Ideal), 0.001)
            .unwrap()
            .in_waves(true);
        assert!(pressure.reads_pressure() && !geometric.reads_pressure());
        for k in 0..2000u64 {
            let (p, g) = (
                pressure.measure_with_head(k, &truth, head),
                geometric.measure_with_head(k, &truth, head),
            );
            // Same noise draws (same stream): the readings differ by the head, to the
            // quantum either side.
            assert!((p.z - g.z - head).abs() <= 0.001 + 1e-12, "{} {}", p.z, g.z);
            assert!(((p.z / 0.001).round() * 0.001 - p.z).abs() < 1e-12);
        }
        // Without noise and quantum: exactly z + head.
        let exact = SensorsConfig {
            z: DepthChannel::pressure(ChannelParams::IDEAL),
            ..Default::default()
        };
        let mut s = Sensors::new(&exact, 0.001).unwrap().in_waves(true);
        assert!(!s.is_ideal());
        assert_eq!(s.measure_with_head(0, &truth, head).z, truth.z + head);
        assert_eq!(s.measure_with_head(0, &truth, head).u, truth.u);
        let mut calm = Sensors::new(&exact, 0.001).unwrap().in_waves(false);
        assert!(calm.is_ideal());
        assert_eq!(calm.measure_with_head(0, &truth, head), truth);
        // The key: `sensors.z.kind`, pressure by default, refused by name when misspelt.
        let c: SensorsConfig = toml::from_str("[z]\nkind = \"ideal\"\nrate = 10.0\n").unwrap();
        assert_eq!((c.z.kind, c.z.channel.rate), (DepthKind::Ideal, 10.0));
        assert_eq!(SensorsConfig::default().z.kind, DepthKind::Pressure);
        assert!(toml::from_str::<SensorsConfig>("[z]\nkind = \"presure\"\n")
            .unwrap_err()
            .to_string()
            .contains("pressure"));
        assert!(toml::from_str::<SensorsConfig>("[u]\nkind = \"ideal\"\n").is_err());
        let back: SensorsConfig = toml::from_str(&toml::to_string(&c).unwrap()).unwrap();
        assert_eq!(back, c);
    }

    #[test]
    fn channels_draw_from_their_own_streams_and_reruns_repeat() {
        let base = SensorsConfig {
            u: ChannelParams {
                noise_sd: 0.01,
                rate: 7.0,
                ..ChannelParams::IDEAL
            },
            ..Default::default()
        };
        let more = SensorsConfig {
            z: DepthChannel::pressure(ChannelParams {
                noise_sd: 0.02,
                ..ChannelParams::IDEAL
            }),
            q: ChannelParams {
                bias_sd: 0.001,
                noise_sd: 0.001,
                ..ChannelParams::IDEAL
            },
            ..base
        };
        let (mut a, mut b) = (
            Sensors::new(&base, 0.001).unwrap(),
            Sensors::new(&more, 0.001).unwrap(),
        );
        let run_a: Vec<f64> = (0..3000u64).map(|k| a.measure(k, &state(1.0)).u).collect();
        let run_b: Vec<f64> = (0..3000u64).map(|k| b.measure(k, &state(1.0)).u).collect();
        assert_eq!(run_a, run_b, "adding sources on z and q changed u's draws");
        // k = 0 restarts: the same numbers again.
        let again: Vec<f64> = (0..3000u64).map(|k| a.measure(k, &state(1.0)).u).collect();
        assert_eq!(again, run_a);
        let mut c = Sensors::new(&SensorsConfig { seed: 2, ..base }, 0.001).unwrap();
        assert_ne!(c.measure(0, &state(1.0)).u, run_a[0]);
    }

    #[test]
    fn typical_preset_validates_and_keys_are_named() {
        let typical = SensorsConfig::preset(SensorPreset::Typical);
        typical.validate(0.001).unwrap();
        typical.validate(0.05).unwrap();
        let mut s = Sensors::new(&typical, 0.001).unwrap();
        let m = s.measure(0, &state(1.0));
        assert!(m.is_finite());
        assert!((typical.q.noise_sd - 8.726_646e-4).abs() < 1e-9);
        assert!((typical.q.bias_sd - 4.848_137e-5).abs() < 1e-11);
        let bad = |f: fn(&mut ChannelParams)| {
            let mut c = SensorsConfig::default();
            f(&mut c.theta);
            key_of(c.validate(0.001).unwrap_err())
        };
        assert_eq!(bad(|c| c.rate = 0.0), "sensors.theta.rate");
        assert_eq!(bad(|c| c.rate = -5.0), "sensors.theta.rate");
        assert_eq!(bad(|c| c.latency = -0.001), "sensors.theta.latency");
        assert_eq!(bad(|c| c.latency = 0.0015), "sensors.theta.latency");
        assert_eq!(bad(|c| c.latency = 1e4), "sensors.theta.latency");
        assert_eq!(bad(|c| c.noise_sd = -1.0), "sensors.theta.noise_sd");
        assert_eq!(bad(|c| c.bias = f64::NAN), "sensors.theta.bias");
        assert_eq!(bad(|c| c.bias_sd = -1.0), "sensors.theta.bias_sd");
        assert_eq!(
            bad(|c| {
                c.bias_sd = 0.1;
                c.bias_tau = 0.0
            }),
            "sensors.theta.bias_tau"
        );
        assert_eq!(bad(|c| c.quantum = -0.1), "sensors.theta.quantum");
        assert_eq!(bad(|c| c.rate = f64::INFINITY), "sensors.theta.rate");
        assert_eq!(
            key_of(Sensors::new(&SensorsConfig::default(), 0.0).unwrap_err()),
            "sample_time"
        );
    }

    #[test]
    fn files_fill_unstated_keys_from_the_preset() {
        let c: SensorsConfig =
            toml::from_str("preset = \"typical\"\nseed = 4\n[u]\nnoise_sd = 0.02\n").unwrap();
        let t = SensorsConfig::preset(SensorPreset::Typical);
        assert_eq!(c.seed, 4);
        assert_eq!(
            c.u,
            ChannelParams {
                noise_sd: 0.02,
                ..t.u
            }
        );
        assert_eq!((c.x, c.z, c.theta, c.w, c.q), (t.x, t.z, t.theta, t.w, t.q));
        let d: SensorsConfig = toml::from_str("[q]\nrate = 20.0\n").unwrap();
        assert_eq!(d.q.rate, 20.0);
        assert_eq!(d.preset, SensorPreset::Ideal);
        // Round trip of a resolved table.
        let back: SensorsConfig = toml::from_str(&toml::to_string(&c).unwrap()).unwrap();
        assert_eq!(back, c);
        assert!(toml::from_str::<SensorsConfig>("[u]\nnoise = 0.1\n").is_err());
        assert!(toml::from_str::<SensorsConfig>("preset = \"typcal\"\n")
            .unwrap_err()
            .to_string()
            .contains("typical"));
    }
}
