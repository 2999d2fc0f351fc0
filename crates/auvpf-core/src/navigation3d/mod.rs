//! Navigation in 3-D (SPEC §15 for the 6-DOF vehicle of §17): a multi-rate extended
//! Kalman filter between the twelve sensor channels of a 3-D vehicle and its controller,
//! so that the controller gets an estimate of η = (x, y, z, φ, θ, ψ) and
//! ν = (u, v, w, p, q, r) every sample instead of raw readings held at each sensor's
//! rate and delayed by its latency.
//!
//! **Why a module of its own** rather than the vertical [`crate::navigation`] made
//! generic over its state layout: that filter's arithmetic must stay bit for bit what it
//! is (every vertical scenario's outputs are hashed), its prediction is Eq. (1)–(2) with
//! (F_u, F_q) and sparse, wave- and disturbance-state-specific covariance code, and its
//! history packs a 15-state covariance. This one shares its error and per-channel
//! telemetry types ([`NavError`], [`ChannelTelemetry`]), the gate's default
//! ([`crate::navigation::CHI2_1_999`]) and the NEES's Cholesky, and keeps the same call
//! sequence (`update` … `estimate` … `step`), so a caller drives both alike.
//!
//! **Against the vertical filter**: in the vertical plane (v = p = r = φ = ψ = 0,
//! K_Q = 0) this filter's (x, z, θ, u, w, q) cannot equal [`crate::navigation`]'s to
//! round-off, because the two predict with different nominal models (that one Eq. (1)–(2)
//! in the paper's form with (F_u, F_q) held, this one Prestero's coefficients with the
//! fins) and that one has an output stage and wave states. What is tested instead is the
//! decoupling: there the lateral estimate and its covariance with the vertical states
//! stay exactly 0 whatever the vertical readings.
//!
//! **Memory**: an [`Entry3d`] holds a full 30 × 30 covariance (about 7.5 kB), so the
//! 0.1 s DVL latency at T = 1 ms needs about 0.75 MB of history: fine in a simulator,
//! too much for the 48 KiB probe (the vertical filter's strided history is not carried
//! over).
//!
//! **State** (30, [`STATE_NAMES`]): η and ν over ground (m, rad, m/s, rad/s), the
//! biases b_x, b_y, b_z, b_φ, b_θ, b_ψ, b_p, b_q, b_r of the channels that read a state
//! plus a bias (random walks; the DVL's u, v, w have none, as in the vertical filter), and
//! the current (V_x, V_y, V_z) in earth axes (random walks, m/s;
//! [`Navigator3dParams::with_current`]). A state whose process and initial sd are 0 stays
//! 0 and changes nothing (a current of exact zeros leaves ν_r = ν bit for bit); and the
//! lumped accelerations d = (d_u, d_v, d_w, d_p, d_q, d_r) the nominal model misses, added
//! to ν̇ (random walks, the vertical filter's d_u, d_w, d_q in six axes;
//! [`Navigator3dParams::with_disturbance`]). Not estimated (not done): the vertical
//! filter's wave states.
//!
//! **Prediction**, every sample T: the nominal 6-DOF model (SPEC §17, the controller's
//! own [`Remus100SixDof`] coefficients) with the applied propeller speed and fin angles
//! (n, δ_s, δ_r) held over the sample, the hydrodynamics at the velocity relative to the
//! estimated current as the simulator's plant (module `model`), forward Euler:
//!
//!   x_{k+1} = x_k + T f(x_k, a_k),    P_{k+1} = F_k P_k F_kᵀ + T·diag(σ_process²),
//!
//! F_k = I + T ∂f/∂x, the exact Jacobian of that discrete update (∂f/∂x analytic, tested
//! against central differences; the biases' block is the identity). ψ is not wrapped
//! (the sensors read it unwrapped); its innovation is.
//!
//! **Updates** per channel whenever a reading arrives, each scalar: y = s + b_s + v,
//! R = σ² of `noise` (the ψ, φ, θ innovations wrapped into (−π, π]). **Latency**: a
//! reading `age` samples old is fused at the state it describes through a caller-provided
//! ring of [`Entry3d`] (each sample's prior state and covariance, inputs and readings:
//! a static array on a vehicle, a `Vec` made once in a simulator), then re-propagated to
//! now, re-fusing every reading accepted since. **Gating**: ν²/S > `gate` (χ²₁ 99.9 % by
//! default) is rejected and counted, and after `reacquire` rejections in a row the next
//! one is fused with ν² added to its state's variance (re-acquisition, as the vertical
//! filter); **staleness**: a channel without an accepted
//! reading for `timeout` s is stale. A step or fusion whose result would not be finite
//! is refused and leaves the filter as it was. No allocation, no panic on finite input.
//!
//! ## Example
//! ```
//! use auvpf_core::navigation3d::{Channel3d, Entry3d, Navigator3d, Navigator3dParams, Reading3d};
//! use auvpf_core::remus100_6dof::{Fins, Remus100SixDof};
//! use auvpf_core::state3d::State3d;
//!
//! let params = Navigator3dParams::typical(0.01, Remus100SixDof::PRESTERO);
//! let mut history = vec![Entry3d::EMPTY; 16]; // ≥ the largest latency in samples, plus one
//! let mut nav = Navigator3d::new(params, &mut history[..]).unwrap();
//! nav.reset(&State3d { z: 10.0, u: 1.5, ..State3d::default() }).unwrap();
//! let fins = Fins { n: 120.0, delta_s: 0.0, delta_r: 0.0 };
//! for k in 0..200 {
//!     if k % 10 == 0 {
//!         nav.update(Reading3d { channel: Channel3d::Z, value: 10.0, age: 0 }).unwrap();
//!     }
//!     let estimate = nav.estimate(); // what the controller gets at this sample
//!     assert!(estimate.is_finite());
//!     nav.step(&fins).unwrap(); // the inputs held until the next sample
//! }
//! assert!(nav.telemetry().channels[Channel3d::R as usize].stale, "no gyro readings");
//! ```

mod model;
mod signals;
#[cfg(test)]
mod tests;

use crate::error::{non_negative, positive, ParamError, Violation};
use crate::math::wrap_angle;
use crate::navigation::{ChannelTelemetry, NavError, CHI2_1_999, NOISE_FLOOR};
use crate::remus100_6dof::{Fins, Remus100SixDof};
use crate::state3d::State3d;
use model::{Model, NJ, NV};
pub use signals::Nav3dSignals;

/// Number of estimated states: η, ν, nine channel biases, the current and the six
/// lumped accelerations.
pub const N3: usize = NV + 18;

/// The index of the current's first state V_x (then V_y, V_z).
const CURRENT: usize = NV + 9;

/// The index of the first lumped acceleration d_u (then d_v, d_w, d_p, d_q, d_r).
const DISTURBANCE: usize = NV + 12;

/// The states' names, in their order in the state vector and the covariance (the
/// `navigation.process.<name>` and `navigation.initial.<name>` keys).
pub const STATE_NAMES: [&str; N3] = [
    "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r", "b_x", "b_y", "b_z",
    "b_phi", "b_theta", "b_psi", "b_p", "b_q", "b_r", "V_x", "V_y", "V_z", "d_u", "d_v", "d_w",
    "d_p", "d_q", "d_r",
];

/// `navigation.process.<state>`, in [`STATE_NAMES`] order.
pub const PROCESS_KEYS_3D: [&str; N3] = keys!("navigation.process.");
/// `navigation.initial.<state>`, in [`STATE_NAMES`] order.
pub const INITIAL_KEYS_3D: [&str; N3] = keys!("navigation.initial.");
/// `navigation.noise.<channel>`, in [`Channel3d`] order.
pub const NOISE_KEYS_3D: [&str; 12] = [
    "navigation.noise.x",
    "navigation.noise.y",
    "navigation.noise.z",
    "navigation.noise.phi",
    "navigation.noise.theta",
    "navigation.noise.psi",
    "navigation.noise.u",
    "navigation.noise.v",
    "navigation.noise.w",
    "navigation.noise.p",
    "navigation.noise.q",
    "navigation.noise.r",
];

macro_rules! keys {
    ($prefix:literal) => {
        [
            concat!($prefix, "x"),
            concat!($prefix, "y"),
            concat!($prefix, "z"),
            concat!($prefix, "phi"),
            concat!($prefix, "theta"),
            concat!($prefix, "psi"),
            concat!($prefix, "u"),
            concat!($prefix, "v"),
            concat!($prefix, "w"),
            concat!($prefix, "p"),
            concat!($prefix, "q"),
            concat!($prefix, "r"),
            concat!($prefix, "b_x"),
            concat!($prefix, "b_y"),
            concat!($prefix, "b_z"),
            concat!($prefix, "b_phi"),
            concat!($prefix, "b_theta"),
            concat!($prefix, "b_psi"),
            concat!($prefix, "b_p"),
            concat!($prefix, "b_q"),
            concat!($prefix, "b_r"),
            concat!($prefix, "V_x"),
            concat!($prefix, "V_y"),
            concat!($prefix, "V_z"),
            concat!($prefix, "d_u"),
            concat!($prefix, "d_v"),
            concat!($prefix, "d_w"),
            concat!($prefix, "d_p"),
            concat!($prefix, "d_q"),
            concat!($prefix, "d_r"),
        ]
    };
}
use keys;

/// A sensor channel of a 3-D vehicle: one scalar reading of a state of [`State3d`]
/// (its order), plus that state's bias for all but u, v, w.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)] // the names are the doc: State3d's fields.
pub enum Channel3d {
    X = 0,
    Y,
    Z,
    Phi,
    Theta,
    Psi,
    U,
    V,
    W,
    P,
    Q,
    R,
}

impl Channel3d {
    /// Every channel, in order.
    pub const ALL: [Channel3d; 12] = [
        Channel3d::X,
        Channel3d::Y,
        Channel3d::Z,
        Channel3d::Phi,
        Channel3d::Theta,
        Channel3d::Psi,
        Channel3d::U,
        Channel3d::V,
        Channel3d::W,
        Channel3d::P,
        Channel3d::Q,
        Channel3d::R,
    ];

    /// The channel's name ([`State3d::NAMES`]).
    pub const fn name(self) -> &'static str {
        State3d::NAMES[self as usize]
    }

    /// The index of the state the channel reads.
    const fn state(self) -> usize {
        self as usize
    }

    /// The index of its bias state, if it has one.
    const fn bias(self) -> Option<usize> {
        match self as usize {
            i @ 0..=5 => Some(NV + i),
            6..=8 => None,
            i => Some(NV + i - 3),
        }
    }

    /// Whether its innovation is an angle to wrap.
    const fn is_angle(self) -> bool {
        matches!(self, Channel3d::Phi | Channel3d::Theta | Channel3d::Psi)
    }
}

/// One reading: its channel, its value (the channel's unit) and how many samples ago it
/// was taken (its latency).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reading3d {
    /// The channel.
    pub channel: Channel3d,
    /// The value read, in the channel's unit (m, rad, m/s, rad/s).
    pub value: f64,
    /// Samples between the reading's instant and now (0: taken this sample).
    pub age: u32,
}

/// The 3-D navigator's tuning (every `navigation.*` key of a 3-D scenario the filter
/// reads).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Navigator3dParams {
    /// Sample time T, s.
    pub sample_time: f64,
    /// The nominal model's coefficients (the controller's).
    pub vehicle: Remus100SixDof,
    /// NIS above which a reading is rejected (`navigation.gate`), dimensionless.
    pub gate: f64,
    /// Seconds without an accepted reading after which a channel is stale
    /// (`navigation.timeout`, s).
    pub timeout: f64,
    /// After this many rejections in a row of a channel, its next reading the gate
    /// would reject is fused with its innovation squared added to its state's variance
    /// first (`navigation.reacquire`; 0: never), as the vertical filter: a filter thrown
    /// off by a manoeuvre its model misses recovers instead of coasting.
    pub reacquire: u32,
    /// Measurement noise sd per channel ([`NOISE_KEYS_3D`]), the channel's unit.
    pub noise: [f64; 12],
    /// Process noise sd per √s per state ([`PROCESS_KEYS_3D`]), the state's unit per √s.
    pub process: [f64; N3],
    /// Initial sd per state ([`INITIAL_KEYS_3D`]), the state's unit.
    pub initial: [f64; N3],
}

impl Navigator3dParams {
    /// Tuned for the `typical` sensors (SPEC §11 and `sensors.rs`'s table; y as x, φ as
    /// θ, ψ 1°, v as u, p and r as q) at sample time `sample_time` s for `vehicle`.
    pub fn typical(sample_time: f64, vehicle: Remus100SixDof) -> Self {
        let deg = core::f64::consts::PI / 180.0;
        let dvl = libm::sqrt(0.0075 * 0.0075 + 0.001 * 0.001 / 12.0);
        let gyro = 0.05 * deg;
        // σ_b √(2/τ_b): the diffusion of a Gauss–Markov drift, its random walk for t ≪ τ_b.
        let drift = |sd: f64, tau: f64| sd * libm::sqrt(2.0 / tau);
        let (ins, gyro_drift) = (drift(1.0, 3600.0), drift(10.0 / 3600.0 * deg, 100.0));
        Self {
            sample_time,
            vehicle,
            gate: CHI2_1_999,
            timeout: 1.0,
            reacquire: 5,
            noise: [
                NOISE_FLOOR,
                NOISE_FLOOR,
                libm::sqrt(0.01 * 0.01 + 0.001 * 0.001 / 12.0),
                0.2 * deg,
                0.2 * deg,
                deg,
                dvl,
                dvl,
                dvl,
                gyro,
                gyro,
                gyro,
            ],
            process: [
                1e-3, 1e-3, 1e-3, 1e-4, 1e-4, 1e-4, 0.05, 0.05, 0.05, 0.01, 0.01, 0.01, ins, ins,
                0.0, 0.0, 0.0, 0.0, gyro_drift, gyro_drift, gyro_drift,
                // The current and the disturbances: off (`with_current`, `with_disturbance`).
                0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
            ],
            initial: [
                0.01,
                0.01,
                0.01,
                0.2 * deg,
                0.2 * deg,
                deg,
                0.01,
                0.01,
                0.01,
                gyro,
                gyro,
                gyro,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
        }
    }

    /// These parameters with the current estimated: a random walk of `process` m/s/√s
    /// per earth axis from 0 with sd `initial` m/s (the vertical filter's defaults are
    /// 0.013 and 0.5).
    pub fn with_current(mut self, process: f64, initial: f64) -> Self {
        self.process[CURRENT..].fill(process);
        self.initial[CURRENT..].fill(initial);
        self
    }

    /// These parameters with the lumped accelerations (d_u, d_v, d_w, d_p, d_q, d_r)
    /// estimated: random walks of `process` (m/s², rad/s² per √s) from 0 with sd
    /// `initial` (the vertical filter's defaults are 0.2, 0.2, 0.1 and 0.05, 0.05, 0.05
    /// for d_u, d_w, d_q).
    pub fn with_disturbance(mut self, process: [f64; 6], initial: [f64; 6]) -> Self {
        self.process[DISTURBANCE..].copy_from_slice(&process);
        self.initial[DISTURBANCE..].copy_from_slice(&initial);
        self
    }

    /// Refuses what the filter cannot run, naming the key.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("sample_time", self.sample_time)?;
        positive("navigation.gate", self.gate)?;
        positive("navigation.timeout", self.timeout)?;
        for (key, v) in NOISE_KEYS_3D.iter().zip(self.noise) {
            positive(key, v)?;
        }
        for (key, v) in PROCESS_KEYS_3D.iter().zip(self.process) {
            non_negative(key, v)?;
        }
        for (key, v) in INITIAL_KEYS_3D.iter().zip(self.initial) {
            non_negative(key, v)?;
        }
        Ok(())
    }
}

/// A reading's place in the history.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Status {
    Empty,
    Pending,
    Accepted,
    Rejected,
}

/// One history slot: a channel's reading of one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Slot {
    value: f64,
    /// The variance a re-acquired reading adds to its state's first (0: none).
    inflation: f64,
    status: Status,
    /// The fusion that gated it.
    fusion: u32,
}

impl Slot {
    const EMPTY: Slot = Slot {
        value: 0.0,
        inflation: 0.0,
        status: Status::Empty,
        fusion: 0,
    };
}

/// One sample of the history: the prior state and covariance (before that sample's
/// readings), the inputs applied after it and the readings that describe it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Entry3d {
    prior: [f64; N3],
    covariance: [[f64; N3]; N3],
    input: Fins,
    readings: [Slot; 12],
}

impl Entry3d {
    /// An unused entry (to fill a history with).
    pub const EMPTY: Entry3d = Entry3d {
        prior: [0.0; N3],
        covariance: [[0.0; N3]; N3],
        input: Fins {
            n: 0.0,
            delta_s: 0.0,
            delta_r: 0.0,
        },
        readings: [Slot::EMPTY; 12],
    };
}

impl Default for Entry3d {
    fn default() -> Self {
        Self::EMPTY
    }
}

/// The 3-D navigator's read-only telemetry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nav3dTelemetry {
    /// Samples since the reset.
    pub sample: u64,
    /// The estimate of every state, [`STATE_NAMES`] order, in the states' units.
    pub state: [f64; N3],
    /// The diagonal of its covariance (variances, squared units).
    pub variance: [f64; N3],
    /// Per channel, [`Channel3d`] order.
    pub channels: [ChannelTelemetry; 12],
}

const CHANNEL_START: ChannelTelemetry = ChannelTelemetry {
    nis: f64::NAN,
    gated_now: false,
    accepted: 0,
    rejected: 0,
    reacquired: 0,
    rejected_in_a_row: 0,
    dropped: 0,
    silent: 0.0,
    stale: false,
};

/// The multi-rate 3-D EKF with latency compensation through a history ring held in `H`
/// (see the [module doc](self)).
///
/// Each sample: [`Navigator3d::update`] with every reading that arrived (any order, each
/// with its age), [`Navigator3d::estimate`] for what the controller gets now, then
/// [`Navigator3d::step`] with the propeller and fins applied until the next sample.
#[derive(Debug, Clone)]
pub struct Navigator3d<H> {
    model: Model,
    sample_time: f64,
    gate: f64,
    timeout: f64,
    reacquire: u32,
    /// Measurement variances R per channel.
    noise_var: [f64; 12],
    /// Process noise variance per s per state, σ².
    process_var: [f64; N3],
    /// Initial variance per state.
    initial_var: [f64; N3],
    history: H,
    capacity: usize,
    /// The entry of the current sample.
    head: usize,
    /// Entries holding samples (the current one included).
    filled: usize,
    started: bool,
    /// The oldest age with a reading not yet fused.
    pending_from: Option<usize>,
    /// Fusions so far (wrapping): the one a gated reading belongs to.
    fusion: u32,
    x: [f64; N3],
    p: [[f64; N3]; N3],
    /// The sample of each channel's last accepted reading.
    last_accepted: [u64; 12],
    telemetry: Nav3dTelemetry,
}

impl<H: AsMut<[Entry3d]>> Navigator3d<H> {
    /// A navigator for `params` keeping its history in `history` (its length: the
    /// oldest reading it can fuse, in samples, plus one). Validates; errors name the key.
    /// Call [`Navigator3d::reset`] before anything else.
    pub fn new(params: Navigator3dParams, mut history: H) -> Result<Self, ParamError> {
        params.validate()?;
        let capacity = history.as_mut().len();
        if capacity == 0 {
            return Err(ParamError::new(
                "navigation.history",
                0.0,
                Violation::Other("needs at least one entry (the current sample)"),
            ));
        }
        Ok(Self {
            model: Model::new(&params.vehicle)?,
            sample_time: params.sample_time,
            gate: params.gate,
            timeout: params.timeout,
            reacquire: params.reacquire,
            noise_var: params.noise.map(|s| s * s),
            process_var: params.process.map(|s| s * s),
            initial_var: params.initial.map(|s| s * s),
            history,
            capacity,
            head: 0,
            filled: 0,
            started: false,
            pending_from: None,
            fusion: 0,
            x: [0.0; N3],
            p: [[0.0; N3]; N3],
            last_accepted: [0; 12],
            telemetry: Nav3dTelemetry {
                sample: 0,
                state: [0.0; N3],
                variance: [0.0; N3],
                channels: [CHANNEL_START; 12],
            },
        })
    }

    /// Starts again from `x0` at sample 0 (the biases at 0), with the initial
    /// covariance, an empty history and zero counts.
    pub fn reset(&mut self, x0: &State3d) -> Result<(), NavError> {
        if let Some(i) = x0.values().iter().position(|v| !v.is_finite()) {
            return Err(NavError::NonFinite(State3d::NAMES[i]));
        }
        self.x = [0.0; N3];
        self.x[..NV].copy_from_slice(&x0.values());
        self.p = [[0.0; N3]; N3];
        for i in 0..N3 {
            self.p[i][i] = self.initial_var[i];
        }
        self.head = 0;
        self.filled = 1;
        self.started = true;
        self.pending_from = None;
        self.last_accepted = [0; 12];
        let (x, p) = (self.x, self.p);
        let e = &mut self.history.as_mut()[0];
        e.prior = x;
        e.covariance = p;
        e.readings = [Slot::EMPTY; 12];
        self.telemetry.sample = 0;
        self.telemetry.channels = [CHANNEL_START; 12];
        self.refresh_telemetry();
        Ok(())
    }

    /// Takes a reading to fuse at the sample it describes (fused at the next
    /// [`Navigator3d::estimate`] or [`Navigator3d::step`]). Refuses a non-finite value,
    /// one older than the history (counted as `dropped`) and a second reading of a
    /// channel for the same sample.
    pub fn update(&mut self, r: Reading3d) -> Result<(), NavError> {
        if !self.started {
            return Err(NavError::NotStarted);
        }
        let name = r.channel.name();
        if !r.value.is_finite() {
            return Err(NavError::NonFinite(name));
        }
        let age = r.age as usize;
        if age >= self.filled {
            self.telemetry.channels[r.channel as usize].dropped += 1;
            return Err(NavError::TooOld {
                age: r.age,
                available: (self.filled - 1) as u32,
            });
        }
        let i = self.slot(age);
        let slot = &mut self.history.as_mut()[i].readings[r.channel as usize];
        if slot.status != Status::Empty {
            return Err(NavError::Duplicate(name));
        }
        *slot = Slot {
            value: r.value,
            inflation: 0.0,
            status: Status::Pending,
            fusion: 0,
        };
        self.pending_from = Some(self.pending_from.map_or(age, |a| a.max(age)));
        Ok(())
    }

    /// The estimate at the current sample, every reading given so far fused: what the
    /// controller should be given now. Before the first reset, all zeros.
    pub fn estimate(&mut self) -> State3d {
        self.fuse_pending();
        self.filter_estimate()
    }

    /// The estimate of η and ν as it stands (readings given but not yet fused left out).
    pub fn filter_estimate(&self) -> State3d {
        let mut v = [0.0; NV];
        v.copy_from_slice(&self.x[..NV]);
        State3d::from_values(v)
    }

    /// Advances to the next sample with propeller speed and fins `a` (n rad/s, δ_s, δ_r
    /// rad) applied until then (fusing first any reading not yet fused).
    pub fn step(&mut self, a: &Fins) -> Result<(), NavError> {
        if !self.started {
            return Err(NavError::NotStarted);
        }
        for (name, v) in ["n", "delta_s", "delta_r"].iter().zip(a.values()) {
            if !v.is_finite() {
                return Err(NavError::NonFinite(name));
            }
        }
        self.fuse_pending();
        let (mut x, mut p) = (self.x, self.p);
        if !self.predict(&mut x, &mut p, a) {
            return Err(NavError::Diverged);
        }
        let head = self.head;
        self.history.as_mut()[head].input = *a;
        self.head = (self.head + 1) % self.capacity;
        self.filled = (self.filled + 1).min(self.capacity);
        let e = &mut self.history.as_mut()[self.head];
        e.prior = x;
        e.covariance = p;
        e.readings = [Slot::EMPTY; 12];
        (self.x, self.p) = (x, p);
        self.telemetry.sample += 1;
        for c in &mut self.telemetry.channels {
            c.gated_now = false;
        }
        self.refresh_telemetry();
        Ok(())
    }

    /// What the navigator did, as of the last call.
    pub fn telemetry(&self) -> &Nav3dTelemetry {
        &self.telemetry
    }

    /// The full covariance of the estimate (squared units, [`STATE_NAMES`] order).
    pub fn covariance(&self) -> &[[f64; N3]; N3] {
        &self.p
    }

    /// The normalised estimation error squared e P⁻¹ eᵀ of η and ν, e = estimate −
    /// `reference` (angles wrapped): χ²₁₂ for a consistent filter when `reference` is
    /// the truth. `None` while that block of P is not positive definite.
    pub fn nees(&self, reference: &State3d) -> Option<f64> {
        let r = reference.values();
        let mut e: [f64; NV] = core::array::from_fn(|i| self.x[i] - r[i]);
        for a in [3, 4, 5] {
            e[a] = wrap_angle(e[a]);
        }
        let block: [[f64; NV]; NV] =
            core::array::from_fn(|i| core::array::from_fn(|j| self.p[i][j]));
        crate::navigation::mahalanobis(&block, &e)
    }

    /// The oldest reading it can fuse, samples (the history's length minus one).
    pub fn max_age(&self) -> u32 {
        (self.capacity - 1) as u32
    }

    /// The sample period T, s.
    pub fn sample_time(&self) -> f64 {
        self.sample_time
    }

    /// The history entry of the sample `age` samples ago.
    #[inline]
    fn slot(&self, age: usize) -> usize {
        (self.head + self.capacity - age) % self.capacity
    }

    /// x ← x + T f(x, a), P ← F P Fᵀ + T diag(σ²), F = I + T ∂f/∂x (only the vehicle
    /// block of F differs from I); whether both are finite (the variances also ≥ 0).
    #[allow(clippy::needless_range_loop)] // index loops read like the matrix algebra
    fn predict(&self, x: &mut [f64; N3], p: &mut [[f64; N3]; N3], a: &Fins) -> bool {
        let t = self.sample_time;
        let mut jac = [[0.0; NJ]; NV];
        let mut v = [0.0; NV];
        v.copy_from_slice(&x[..NV]);
        let current = [x[CURRENT], x[CURRENT + 1], x[CURRENT + 2]];
        let mut d = [0.0; 6];
        d.copy_from_slice(&x[DISTURBANCE..]);
        let rate = self.model.rate(&v, &current, &d, a, Some(&mut jac));
        for (xi, ri) in x.iter_mut().zip(rate) {
            *xi += t * ri;
        }
        // F's vehicle rows, I + T A, over the columns η, ν, V_c, d (state `COLUMN[k]`).
        const COLUMN: [usize; NJ] = [
            0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 21, 22, 23, 24, 25, 26, 27, 28, 29,
        ];
        let f: [[f64; NJ]; NV] = core::array::from_fn(|i| {
            core::array::from_fn(|k| t * jac[i][k] + if i == k { 1.0 } else { 0.0 })
        });
        // G = F P (rows 0..NV change; the others are P's), then G Fᵀ (columns 0..NV).
        let mut g = *p;
        for i in 0..NV {
            for j in 0..N3 {
                g[i][j] = (0..NJ).map(|k| f[i][k] * p[COLUMN[k]][j]).sum();
            }
        }
        let mut out = g;
        for i in 0..N3 {
            for j in 0..NV {
                out[i][j] = (0..NJ).map(|k| g[i][COLUMN[k]] * f[j][k]).sum();
            }
        }
        // Exactly symmetric, plus the process noise.
        for i in 0..N3 {
            for j in 0..i {
                let s = 0.5 * (out[i][j] + out[j][i]);
                out[i][j] = s;
                out[j][i] = s;
            }
            out[i][i] += t * self.process_var[i];
        }
        let ok = x.iter().all(|v| v.is_finite())
            && out.iter().flatten().all(|v| v.is_finite())
            && (0..N3).all(|i| out[i][i] >= 0.0);
        if ok {
            *p = out;
        }
        ok
    }

    /// Fuses the readings given since the last fusion: back to the oldest one's sample,
    /// then forward to now, fusing every accepted or new reading on the way and storing
    /// the re-propagated priors. A fusion that would leave non-finite numbers is taken
    /// back: its new readings are rejected (and counted so) and the chain is re-run
    /// without them, which gives back, bit for bit, the priors and the estimate from
    /// before (each prior is the prediction of the one before it with the same readings).
    fn fuse_pending(&mut self) {
        let Some(oldest) = self.pending_from.take() else {
            return;
        };
        self.fusion = self.fusion.wrapping_add(1);
        let saved = (self.telemetry.channels, self.last_accepted);
        if !self.fuse_from(oldest) {
            (self.telemetry.channels, self.last_accepted) = saved;
            let fusion = self.fusion;
            for age in 0..=oldest {
                let i = self.slot(age);
                for c in Channel3d::ALL {
                    let slot = &mut self.history.as_mut()[i].readings[c as usize];
                    let new = slot.status == Status::Pending
                        || (slot.status != Status::Empty && slot.fusion == fusion);
                    if new {
                        slot.status = Status::Rejected;
                        let t = &mut self.telemetry.channels[c as usize];
                        t.rejected += 1;
                        t.rejected_in_a_row += 1;
                    }
                }
            }
            // Finite before this fusion, so finite again (the same arithmetic).
            let _ = self.fuse_from(oldest);
        }
        self.refresh_telemetry();
    }

    /// The chain from the prior `oldest` samples ago to now; on success the estimate
    /// becomes its end. Whether every number stayed finite.
    fn fuse_from(&mut self, oldest: usize) -> bool {
        let start = self.slot(oldest);
        let e = &self.history.as_mut()[start];
        let (mut x, mut p) = (e.prior, e.covariance);
        for age in (0..=oldest).rev() {
            let i = self.slot(age);
            self.fuse_sample(i, &mut x, &mut p);
            if age > 0 {
                let input = self.history.as_mut()[i].input;
                if !self.predict(&mut x, &mut p, &input) {
                    return false;
                }
                let next = self.slot(age - 1);
                let e = &mut self.history.as_mut()[next];
                e.prior = x;
                e.covariance = p;
            }
        }
        let finite = x.iter().all(|v| v.is_finite())
            && p.iter().flatten().all(|v| v.is_finite())
            && (0..N3).all(|i| p[i][i] >= 0.0);
        if finite {
            (self.x, self.p) = (x, p);
        }
        finite
    }

    /// Fuses the readings of history entry `i` into (x, P), in channel order: a new one
    /// gated first, an accepted one again, a rejected one never.
    fn fuse_sample(&mut self, i: usize, x: &mut [f64; N3], p: &mut [[f64; N3]; N3]) {
        for c in Channel3d::ALL {
            let mut slot = self.history.as_mut()[i].readings[c as usize];
            if !matches!(slot.status, Status::Pending | Status::Accepted) {
                continue;
            }
            let (s, b) = (c.state(), c.bias());
            // H = e_s (+ e_b): P Hᵀ and S = H P Hᵀ + R.
            let gain_numerator = |p: &[[f64; N3]; N3]| -> [f64; N3] {
                core::array::from_fn(|k| p[k][s] + b.map_or(0.0, |b| p[k][b]))
            };
            let mut ph = gain_numerator(p);
            let r = self.noise_var[c as usize];
            let mut variance = ph[s] + b.map_or(0.0, |b| ph[b]) + r;
            let mut innovation = slot.value - x[s] - b.map_or(0.0, |b| x[b]);
            if c.is_angle() {
                innovation = wrap_angle(innovation);
            }
            if slot.status == Status::Pending {
                let nis = innovation * innovation / variance;
                let t = &mut self.telemetry.channels[c as usize];
                t.nis = nis;
                t.gated_now = true;
                if variance > 0.0 && nis <= self.gate {
                    t.accepted += 1;
                    t.rejected_in_a_row = 0;
                    slot.status = Status::Accepted;
                    self.last_accepted[c as usize] = self.telemetry.sample;
                } else if self.reacquire > 0
                    && t.rejected_in_a_row >= self.reacquire
                    && nis.is_finite()
                {
                    // Re-acquisition: the estimate, not the readings, is taken to be lost.
                    t.accepted += 1;
                    t.reacquired += 1;
                    t.rejected_in_a_row = 0;
                    slot.status = Status::Accepted;
                    slot.inflation = innovation * innovation;
                    self.last_accepted[c as usize] = self.telemetry.sample;
                } else {
                    t.rejected += 1;
                    t.rejected_in_a_row += 1;
                    slot.status = Status::Rejected;
                }
                slot.fusion = self.fusion;
                self.history.as_mut()[i].readings[c as usize] = slot;
                if slot.status == Status::Rejected {
                    continue;
                }
            }
            if slot.inflation != 0.0 {
                // A re-acquired reading: the state's variance grows by ν² first.
                p[s][s] += slot.inflation;
                ph = gain_numerator(p);
                variance = ph[s] + b.map_or(0.0, |b| ph[b]) + r;
            }
            // x += K ν, P −= K (P Hᵀ)ᵀ with K = P Hᵀ / S.
            for k in 0..N3 {
                x[k] += ph[k] / variance * innovation;
            }
            for (k, row) in p.iter_mut().enumerate() {
                for (l, v) in row.iter_mut().enumerate() {
                    *v -= ph[k] * ph[l] / variance;
                }
            }
        }
    }
}

impl<H> Navigator3d<H> {
    fn refresh_telemetry(&mut self) {
        let t = &mut self.telemetry;
        t.state = self.x;
        t.variance = core::array::from_fn(|i| self.p[i][i]);
        for (c, last) in t.channels.iter_mut().zip(self.last_accepted) {
            c.silent = (t.sample - last) as f64 * self.sample_time;
            c.stale = c.silent > self.timeout;
        }
    }
}
