//! The multi-rate EKF with latency compensation (module doc of [`super`]).

use super::channel::{Channel, Reading, StateIndex, N, N_KEYED};
use super::covariance::Covariance;
use super::history::{Checkpoint, History, Slot, Status, INPUTS};
use super::params::Prediction;
use super::params::{empty_history, NavigatorParams};
use super::prediction::{NominalModel, Options, Sparse, Waves};
use crate::error::ParamError;
use crate::math::wrap_angle;
use crate::state::State;

/// Why the navigator refused a call; it is left as it was.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum NavError {
    /// `update` or `step` before the first [`Navigator::reset`].
    #[error("the navigator has no initial state yet: call reset first")]
    NotStarted,
    /// A reading's value or an input is NaN or infinite.
    #[error("`{0}` is not a finite number")]
    NonFinite(&'static str),
    /// A reading older than the history holds.
    #[error("a reading {age} samples old is older than the history's {available} samples")]
    TooOld {
        /// The reading's age, samples.
        age: u32,
        /// The oldest age the history holds now, samples.
        available: u32,
    },
    /// A second reading of the same channel for the same sample.
    #[error("channel `{0}` already has a reading for that sample")]
    Duplicate(&'static str),
    /// The prediction would leave finite numbers (inputs or a state far outside any
    /// vehicle's range).
    #[error("the prediction is not finite")]
    Diverged,
}

/// What one channel did, as of the last call.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChannelTelemetry {
    /// The normalised innovation squared ν²/S of the channel's latest gated reading
    /// (NaN before the first), dimensionless: χ²₁ for a consistent filter.
    pub nis: f64,
    /// True when a reading of this channel was gated in the current sample (so `nis`
    /// is new).
    pub gated_now: bool,
    /// Readings accepted since the reset.
    pub accepted: u64,
    /// Readings rejected by the gate since the reset.
    pub rejected: u64,
    /// Readings fused by re-acquisition (after `reacquire` rejections in a row).
    pub reacquired: u64,
    /// Rejections in a row (0 after an accepted reading).
    pub rejected_in_a_row: u32,
    /// Readings refused as older than the history since the reset.
    pub dropped: u64,
    /// Time since the channel's last accepted reading arrived (or since the reset), s.
    pub silent: f64,
    /// `silent` > `timeout`.
    pub stale: bool,
}

impl ChannelTelemetry {
    const START: Self = Self {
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
}

/// The navigator's read-only telemetry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NavTelemetry {
    /// Samples since the reset.
    pub sample: u64,
    /// The filter's estimate of every state, [`StateIndex`] order, in the states' units
    /// (what `variance` describes).
    pub state: [f64; N],
    /// What the controller gets: the output stage's estimate of (x, z, θ, u, w, q)
    /// (`output_tau`), the value [`Navigator::estimate`] returned when it was the last
    /// call (m, m, rad, m/s, m/s, rad/s).
    pub output: [f64; 6],
    /// The diagonal of its covariance (variances, squared units).
    pub variance: [f64; N],
    /// Per channel, [`Channel`] order.
    pub channels: [ChannelTelemetry; 6],
}

/// A multi-rate extended Kalman filter over (x, z, θ, u, w, q), the disturbances, the
/// channel biases and optionally the current, with latency compensation through a
/// history ring held in `H` (see the [module doc](super)).
///
/// Each sample: [`Navigator::update`] with every reading that arrived (any order, each
/// with its age), [`Navigator::estimate`] for what the controller gets now, then
/// [`Navigator::step`] with the inputs the controller applies until the next sample.
#[derive(Debug, Clone)]
pub struct Navigator<H> {
    model: NominalModel,
    options: Options,
    sample_time: f64,
    gate: f64,
    reacquire: u32,
    /// The output stage's share of the correction taken up per sample, T/τ (1: none),
    /// per channel.
    output_gain: [f64; 6],
    timeout: f64,
    /// Measurement variances R per channel.
    noise_var: [f64; 6],
    /// Process noise sd per √s per state (0 for states switched off).
    process: [f64; N],
    /// Initial sd per state (0 for states switched off).
    initial: [f64; N],
    history: H,
    /// The history's length.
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
    /// The estimate at the current sample and its covariance (every reading fused).
    x: [f64; N],
    p: Covariance,
    /// What the controller gets: the output stage's estimate of the vehicle's states.
    output: [f64; 6],
    /// Whether the output stage has taken up this sample's correction.
    output_current: bool,
    /// The controller sees the low-frequency motion (`navigation.waves.low_frequency`).
    #[cfg(feature = "waves")]
    low_frequency: bool,
    /// The sample of each channel's last accepted reading.
    last_accepted: [u64; 6],
    /// The latest accelerometer sample (f_u, f_w), m/s² (NaN before the first after a
    /// reset), the inertial prediction's input.
    #[cfg(feature = "inertial")]
    specific_force: [f64; 2],
    telemetry: NavTelemetry,
}

impl<H: History> Navigator<H> {
    /// A navigator for `params` keeping its history in `history` (a plain one's length:
    /// the oldest reading it can fuse, in samples, plus one; a
    /// [`Strided`](super::Strided) one's: that age plus its stride). Validates; errors
    /// name the key.
    /// Call [`Navigator::reset`] before anything else.
    pub fn new(params: NavigatorParams, mut history: H) -> Result<Self, ParamError> {
        params.validate()?;
        let capacity = history.samples();
        if capacity == 0 || !capacity.is_multiple_of(history.stride()) {
            return Err(empty_history());
        }
        let f = &params.filter;
        let options = Options::new(
            f.estimate_current,
            f.estimate_disturbance,
            Waves::of(&f.waves),
        );
        // Without the feature `inertial` validate() has refused it.
        let inertial = cfg!(feature = "inertial") && f.prediction == Prediction::Inertial;
        #[cfg(feature = "inertial")]
        let options = match inertial {
            true => options.with_inertial(f.inertial.gravity),
            false => options,
        };
        // With the inertial prediction d_u, d_w hold the accelerometer biases: always on.
        let accel_bias =
            |i: usize| inertial && (i == StateIndex::DU as usize || i == StateIndex::DW as usize);
        let off = |i: usize| {
            let current = i == StateIndex::VX as usize || i == StateIndex::VZ as usize;
            let disturbance = (StateIndex::DU as usize..=StateIndex::DQ as usize).contains(&i);
            (current && !options.current) || (disturbance && !options.disturbance && !accel_bias(i))
        };
        let (process, initial) = (f.process.values(), f.initial.values());
        let mut process: [f64; N] = core::array::from_fn(|i| {
            if i >= N_KEYED || off(i) {
                0.0
            } else {
                process[i]
            }
        });
        let mut initial: [f64; N] = core::array::from_fn(|i| {
            if i >= N_KEYED || off(i) {
                0.0
            } else {
                initial[i]
            }
        });
        // The wave states: h from its stationary sd with no noise of its own, ḣ driven by
        // the oscillator's forcing (see `WaveModel`).
        #[cfg(feature = "waves")]
        if options.waves().is_some() {
            let (h, d) = (StateIndex::H as usize, StateIndex::HDot as usize);
            process[d] = f.waves.forcing_sd();
            initial[h] = f.waves.head_sd;
            initial[d] = f.waves.omega * f.waves.head_sd;
        }
        #[cfg(not(feature = "waves"))]
        let _ = (&mut process, &mut initial);
        if inertial {
            // The accelerometers' white noise drives u and w; their biases walk.
            let a = &f.inertial;
            process[StateIndex::U as usize] = a.walk_u;
            process[StateIndex::W as usize] = a.walk_w;
            for i in [StateIndex::DU as usize, StateIndex::DW as usize] {
                process[i] = a.bias_walk;
                initial[i] = a.bias_initial;
            }
        }
        Ok(Self {
            model: NominalModel::new(&params.vehicle),
            options,
            sample_time: params.sample_time,
            gate: f.gate,
            reacquire: f.reacquire,
            output_gain: f.output_tau.values().map(|tau| {
                if tau > params.sample_time {
                    params.sample_time / tau
                } else {
                    1.0
                }
            }),
            timeout: f.timeout,
            noise_var: f.noise.values().map(|s| s * s),
            process,
            initial,
            history,
            capacity,
            head: 0,
            filled: 0,
            started: false,
            pending_from: None,
            fusion: 0,
            x: [0.0; N],
            p: Covariance::diagonal(&[0.0; N]),
            output: [0.0; 6],
            output_current: false,
            #[cfg(feature = "waves")]
            low_frequency: f.waves.low_frequency,
            last_accepted: [0; 6],
            #[cfg(feature = "inertial")]
            specific_force: [f64::NAN; 2],
            telemetry: NavTelemetry {
                sample: 0,
                state: [0.0; N],
                output: [0.0; 6],
                variance: [0.0; N],
                channels: [ChannelTelemetry::START; 6],
            },
        })
    }

    /// Starts again from `x0` at sample 0 (the disturbances, biases and current at 0),
    /// with the initial covariance, an empty history and zero counts. With the wave
    /// states, `x0.z` is taken to be a depth reading (z + h, h = 0 at first): z's
    /// variance gains σ_h² and is correlated −σ_h² with h.
    pub fn reset(&mut self, x0: &State) -> Result<(), NavError> {
        if let Some(i) = x0.values().iter().position(|v| !v.is_finite()) {
            return Err(NavError::NonFinite(State::NAMES[i]));
        }
        let mut x = [0.0; N];
        x[..6].copy_from_slice(&x0.values());
        self.x = x;
        self.output = self.seen(&x);
        self.output_current = true;
        self.p = Covariance::diagonal(&self.initial);
        if self.options.waves().is_some() {
            // The first depth reading is z + h: z is known only as well as the head.
            let head = self.initial[HEAD];
            self.p
                .read_through(StateIndex::Z as usize, HEAD, head * head);
        }
        self.head = 0;
        self.filled = 1;
        self.started = true;
        self.pending_from = None;
        self.last_accepted = [0; 6];
        #[cfg(feature = "inertial")]
        {
            self.specific_force = [f64::NAN; 2];
        }
        if let Some(first) = self.history.checkpoint(0) {
            store_prior(first, &x, &self.p);
        }
        self.history.sample(0).readings = [Slot::EMPTY; 6];
        self.telemetry = NavTelemetry {
            sample: 0,
            state: x,
            output: self.output,
            variance: self.p.variances(),
            channels: [ChannelTelemetry::START; 6],
        };
        Ok(())
    }

    /// A reading that arrived now, describing the sample `r.age` samples ago. It is
    /// fused (gated, counted) by the next [`Navigator::estimate`] or
    /// [`Navigator::step`], together with every other reading of this sample.
    pub fn update(&mut self, r: Reading) -> Result<(), NavError> {
        if !self.started {
            return Err(NavError::NotStarted);
        }
        let name = r.channel.name();
        if !r.value.is_finite() {
            return Err(NavError::NonFinite(name));
        }
        let age = r.age as usize;
        let available = self.oldest_fusable();
        if age > available {
            self.telemetry.channels[r.channel as usize].dropped += 1;
            return Err(NavError::TooOld {
                age: r.age,
                available: available as u32,
            });
        }
        let entry = self.slot(age);
        let slot = &mut self.history.sample(entry).readings[r.channel as usize];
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

    /// The accelerometers' latest sample, the specific force (f_u, f_w) in body axes,
    /// m/s² (x forward, z down: (0, −g) at rest and level; see
    /// [`Prediction::Inertial`]): the inertial prediction holds it from this sample on,
    /// until the next (a step before the first after a reset is refused). The history
    /// keeps it with each sample's inputs, so a re-propagation uses each past sample's
    /// own. Ignored with the model's prediction.
    pub fn specific_force(&mut self, f_u: f64, f_w: f64) -> Result<(), NavError> {
        if !self.started {
            return Err(NavError::NotStarted);
        }
        if !f_u.is_finite() {
            return Err(NavError::NonFinite("f_u"));
        }
        if !f_w.is_finite() {
            return Err(NavError::NonFinite("f_w"));
        }
        #[cfg(feature = "inertial")]
        {
            self.specific_force = [f_u, f_w];
        }
        Ok(())
    }

    /// The estimate at the current sample, every reading given so far fused, through
    /// the output stage (`output_tau`): what the controller should be given now. Before
    /// the first reset, all zeros.
    pub fn estimate(&mut self) -> State {
        self.fuse_pending();
        self.take_up_correction();
        self.telemetry.output = self.output;
        State::from_values(self.output)
    }

    /// The output stage's step towards the filter's estimate, once per sample.
    fn take_up_correction(&mut self) {
        if !self.output_current {
            let seen = self.seen(&self.x);
            for ((o, x), g) in self.output.iter_mut().zip(&seen).zip(self.output_gain) {
                *o += g * (x - *o);
            }
            self.output_current = true;
        }
    }

    /// The refusal [`Navigator::step`] makes whatever its inputs: not reset yet
    /// ([`NavError::NotStarted`]), or the inertial prediction with no
    /// [`Navigator::specific_force`] since the reset (`NonFinite("specific force")`). A
    /// caller that steps something else first (a controller) asks here before it does.
    pub fn ready(&self) -> Result<(), NavError> {
        if !self.started {
            return Err(NavError::NotStarted);
        }
        #[cfg(feature = "inertial")]
        {
            let [a_u, a_w] = self.specific_force;
            if self.options.inertial.is_some() && !(a_u.is_finite() && a_w.is_finite()) {
                return Err(NavError::NonFinite("specific force"));
            }
        }
        Ok(())
    }

    /// Advances to the next sample with the inputs (F_u N, F_q N·m) applied until then
    /// (fusing first any reading not yet fused).
    pub fn step(&mut self, f_u: f64, f_q: f64) -> Result<(), NavError> {
        if !self.started {
            return Err(NavError::NotStarted);
        }
        if !f_u.is_finite() {
            return Err(NavError::NonFinite("F_u"));
        }
        if !f_q.is_finite() {
            return Err(NavError::NonFinite("F_q"));
        }
        self.ready()?;
        #[cfg(feature = "inertial")]
        let input = {
            let [a_u, a_w] = self.specific_force;
            [f_u, f_q, a_u, a_w]
        };
        #[cfg(not(feature = "inertial"))]
        let input = [f_u, f_q];
        self.fuse_pending();
        let mut x = self.x;
        if !predict(
            &self.model,
            self.options,
            self.sample_time,
            &self.process,
            &mut x,
            &mut self.p,
            input,
        ) {
            return Err(NavError::Diverged);
        }
        self.take_up_correction();
        // The output follows the prediction's own increment between readings.
        let (next, last) = (self.seen(&x), self.seen(&self.x));
        for (i, o) in self.output.iter_mut().enumerate() {
            *o += next[i] - last[i];
        }
        self.output_current = false;
        self.history.sample(self.head).input = input;
        self.head = (self.head + 1) % self.capacity;
        self.filled = (self.filled + 1).min(self.capacity);
        let head = self.head;
        if let Some(c) = self.history.checkpoint(head) {
            store_prior(c, &x, &self.p);
        }
        self.history.sample(head).readings = [Slot::EMPTY; 6];
        self.x = x;
        self.telemetry.sample += 1;
        self.telemetry.output = self.output;
        for c in &mut self.telemetry.channels {
            c.gated_now = false;
        }
        self.refresh_telemetry();
        Ok(())
    }

    /// The vehicle's states of `x` as the controller is to see them: the states
    /// themselves, or with the wave model's `low_frequency` output, without the motion
    /// the waves' orbital flow carries the vehicle through: z + h (the depth of the
    /// water particle's mean path, what the pressure cell reads; its vertical excursion
    /// is −h in deep water) and (u, w) relative to the orbital flow (V_w in body axes).
    #[inline]
    fn seen(&self, x: &[f64; N]) -> [f64; 6] {
        #[cfg(not(feature = "waves"))]
        let v = [x[0], x[1], x[2], x[3], x[4], x[5]];
        #[cfg(feature = "waves")]
        let mut v = [x[0], x[1], x[2], x[3], x[4], x[5]];
        #[cfg(feature = "waves")]
        if let (Some(wv), true) = (self.options.waves(), self.low_frequency) {
            let (s, c) = crate::elementary::sin_cos(x[StateIndex::Theta as usize]);
            let (vx, vz) = (wv.along * x[HEAD], -wv.heave * x[HEAD + 1]);
            v[StateIndex::Z as usize] += x[HEAD];
            v[StateIndex::U as usize] -= vx * c - vz * s;
            v[StateIndex::W as usize] -= vx * s + vz * c;
        }
        v
    }

    /// What the navigator did, as of the last call.
    pub fn telemetry(&self) -> &NavTelemetry {
        &self.telemetry
    }

    /// The filter's own estimate of the vehicle's states (no output lag): the state
    /// [`NavTelemetry::state`] and the covariance describe.
    pub fn filter_estimate(&self) -> State {
        let v = &self.x;
        State::from_values([v[0], v[1], v[2], v[3], v[4], v[5]])
    }

    /// The full covariance of the estimate (squared units, [`StateIndex`] order).
    pub fn covariance(&self) -> [[f64; N]; N] {
        self.p.matrix()
    }

    /// The normalised estimation error squared e P⁻¹ eᵀ of the vehicle states
    /// (x, z, θ, u, w, q), e = estimate − `reference` (θ wrapped): χ²₆ for a consistent
    /// filter when `reference` is the truth (a simulation's, or a survey fix).
    /// `None` while that block of P is not positive definite (a state known exactly).
    pub fn nees(&self, reference: &State) -> Option<f64> {
        let r = reference.values();
        let mut e: [f64; 6] = core::array::from_fn(|i| self.x[i] - r[i]);
        e[StateIndex::Theta as usize] = wrap_angle(e[StateIndex::Theta as usize]);
        let m = self.p.matrix();
        let block: [[f64; 6]; 6] = core::array::from_fn(|i| core::array::from_fn(|j| m[i][j]));
        super::covariance::mahalanobis(&block, &e)
    }

    /// The oldest reading it can always fuse, samples (the history's length minus its
    /// stride: minus one for a plain history).
    pub fn max_age(&self) -> u32 {
        (self.capacity - self.history.stride()) as u32
    }

    /// The oldest age a reading can have now: that of the oldest sample held whose
    /// entry has a checkpoint (the oldest sample itself for a plain history).
    fn oldest_fusable(&mut self) -> usize {
        let oldest = self.filled - 1;
        let stride = self.history.stride();
        oldest - (stride - self.slot(oldest) % stride) % stride
    }

    /// The age of the checkpoint at or before the sample `age` samples ago.
    #[inline]
    fn checkpoint_age(&self, age: usize) -> usize {
        age + self.slot(age) % self.history.stride()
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

    /// Fuses the readings given since the last fusion: back to the oldest one's sample,
    /// then forward to now, fusing every accepted or new reading on the way and storing
    /// the re-propagated priors.
    fn fuse_pending(&mut self) {
        let Some(oldest) = self.pending_from.take() else {
            return;
        };
        self.fusion = self.fusion.wrapping_add(1);
        let (saved_x, saved_p) = (self.x, self.p);
        // From the checkpoint at or before the oldest reading's sample (that sample for
        // a plain history); `update` refused readings without one.
        let start = self.checkpoint_age(oldest);
        let Some(&mut Checkpoint { prior, covariance }) = self.history.checkpoint(self.slot(start))
        else {
            // Unreachable: `update` checked it. Refuse rather than fuse from nowhere.
            self.refuse_fusion(oldest);
            return;
        };
        let mut x = prior;
        let mut p = Covariance::unpack(&covariance);
        for age in (0..=start).rev() {
            let i = self.slot(age);
            self.fuse_sample(i, &mut x, &mut p);
            if age > 0 {
                let input = self.history.sample(i).input;
                if !predict(
                    &self.model,
                    self.options,
                    self.sample_time,
                    &self.process,
                    &mut x,
                    &mut p,
                    input,
                ) {
                    // Unreachable for a vehicle's numbers; never keep a non-finite state:
                    // back to the estimate before this fusion, the new readings refused.
                    self.refuse_fusion(oldest);
                    (self.x, self.p) = (saved_x, saved_p);
                    return;
                }
                let next = self.slot(age - 1);
                if let Some(c) = self.history.checkpoint(next) {
                    store_prior(c, &x, &p);
                }
            }
        }
        // A reading fused at the current sample has no prediction after it to check it:
        // never keep a non-finite state (readings far outside any vehicle's range).
        if !(x.iter().all(|v| v.is_finite())
            && p.variances().iter().all(|v| v.is_finite() && *v >= 0.0))
        {
            self.refuse_fusion(oldest);
            (self.x, self.p) = (saved_x, saved_p);
            return;
        }
        self.x = x;
        self.p = p;
        self.refresh_telemetry();
    }

    /// Fuses the readings of history entry `i` into (x, P), in channel order: a new one
    /// is gated first, an accepted one again (with its re-acquisition inflation), a
    /// rejected one never.
    fn fuse_sample(&mut self, i: usize, x: &mut [f64; N], p: &mut Covariance) {
        for c in Channel::ALL {
            let mut slot = self.history.sample(i).readings[c as usize];
            if !matches!(slot.status, Status::Pending | Status::Accepted) {
                continue;
            }
            let (s, b) = (c.state() as usize, c.bias().map(|b| b as usize));
            // The depth cell also reads the waves' pressure head when it is a state.
            let head = (c == Channel::Z && self.options.waves().is_some()).then_some(HEAD);
            let mut predicted = x[s] + b.map_or(0.0, |b| x[b]);
            if let Some(h) = head {
                predicted += x[h];
            }
            let mut innovation = slot.value - predicted;
            if c == Channel::Theta {
                innovation = wrap_angle(innovation);
            }
            let r = self.noise_var[c as usize];
            if slot.status == Status::Pending {
                let variance = match head {
                    Some(h) => p.innovation_variance_with(s, b, h),
                    None => p.innovation_variance(s, b),
                } + r;
                let nis = innovation * innovation / variance;
                let t = &mut self.telemetry.channels[c as usize];
                t.nis = nis;
                t.gated_now = true;
                if variance > 0.0 && nis <= self.gate {
                    t.accepted += 1;
                    t.rejected_in_a_row = 0;
                    slot.status = Status::Accepted;
                } else if self.reacquire > 0
                    && t.rejected_in_a_row >= self.reacquire
                    && nis.is_finite()
                {
                    t.accepted += 1;
                    t.reacquired += 1;
                    t.rejected_in_a_row = 0;
                    slot.status = Status::Accepted;
                    slot.inflation = innovation * innovation;
                } else {
                    t.rejected += 1;
                    t.rejected_in_a_row += 1;
                    slot.status = Status::Rejected;
                }
                slot.fusion = self.fusion;
                if slot.status == Status::Accepted {
                    self.last_accepted[c as usize] = self.telemetry.sample;
                }
                self.history.sample(i).readings[c as usize] = slot;
                if slot.status == Status::Rejected {
                    continue;
                }
            }
            p.inflate(s, slot.inflation);
            let mut ph = p.gain_numerator(s, b);
            let mut variance = ph[s] + b.map_or(0.0, |b| ph[b]);
            if let Some(h) = head {
                p.add_column(&mut ph, h);
                variance = ph[s] + b.map_or(0.0, |b| ph[b]) + ph[h];
            }
            let variance = variance + r;
            p.update(x, &ph, variance, innovation);
        }
    }

    /// Takes back the current fusion, which would leave non-finite numbers: every
    /// reading it gated (accepted or rejected) and every one still pending in the last
    /// `oldest` + 1 samples is rejected and counted so (the readings of earlier fusions
    /// keep their status).
    fn refuse_fusion(&mut self, oldest: usize) {
        let fusion = self.fusion;
        for age in 0..=oldest {
            let i = self.slot(age);
            for c in Channel::ALL {
                let slot = &mut self.history.sample(i).readings[c as usize];
                let t = &mut self.telemetry.channels[c as usize];
                let gated_now = slot.fusion == fusion;
                match slot.status {
                    Status::Pending => t.rejected += 1,
                    Status::Accepted if gated_now => {
                        t.accepted -= 1;
                        t.rejected += 1;
                        if slot.inflation != 0.0 {
                            t.reacquired -= 1;
                        }
                    }
                    _ => continue,
                }
                slot.status = Status::Rejected;
                slot.inflation = 0.0;
            }
        }
    }

    fn refresh_telemetry(&mut self) {
        let t = &mut self.telemetry;
        t.state = self.x;
        t.variance = self.p.variances();
        for (c, last) in t.channels.iter_mut().zip(self.last_accepted) {
            c.silent = (t.sample - last) as f64 * self.sample_time;
            c.stale = c.silent > self.timeout;
        }
    }
}

/// The index of the pressure-head state (only read when the wave states are on).
#[cfg(feature = "waves")]
const HEAD: usize = StateIndex::H as usize;
#[cfg(not(feature = "waves"))]
const HEAD: usize = 0;

/// x ← x + T f(x, F), P ← (I + T A) P (I + T A)ᵀ + Q T for the model and its options,
/// sample time `t` s, process noise `process` and `input` (F_u N, F_q N·m, and the
/// specific force f_u, f_w m/s² the inertial prediction reads); whether both are finite (a variance
/// also ≥ 0). When not, P is as it was and x is not to be used.
#[inline]
fn predict(
    model: &NominalModel,
    options: Options,
    t: f64,
    process: &[f64; N],
    x: &mut [f64; N],
    p: &mut Covariance,
    input: [f64; INPUTS],
) -> bool {
    let mut jacobian = Sparse::new();
    #[cfg_attr(not(feature = "inertial"), allow(unused_mut))] // the inertial rows change it
    let mut rate = model.rate(x, input[0], input[1], options, Some(&mut jacobian));
    #[cfg(feature = "inertial")]
    if let Some(g) = options.inertial {
        super::prediction::inertial_rows(x, (input[2], input[3]), g, &mut rate, &mut jacobian);
    }
    for (xi, ri) in x.iter_mut().zip(rate) {
        *xi += t * ri;
    }
    x.iter().all(|v| v.is_finite()) && p.propagate(&jacobian, t, process)
}

/// Writes the prior (x, P) of a sample into its entry.
#[inline]
fn store_prior(e: &mut Checkpoint, x: &[f64; N], p: &Covariance) {
    e.prior = *x;
    p.pack_into(&mut e.covariance);
}
