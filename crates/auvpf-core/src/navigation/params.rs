//! The estimator's parameters: the `[navigation]` keys of a scenario (SPEC §15), each
//! validated here and named by its key.

use super::channel::{Channel, StateIndex, N_KEYED};
use crate::error::{non_negative, positive, ParamError, Violation};
use crate::key::{checks, key};
use crate::model::VehicleParams;

/// The χ² 99.9 % point of one degree of freedom, the default gate of a scalar channel:
/// P(χ²₁ > 10.828) = 0.001.
pub const CHI2_1_999: f64 = 10.827_566_170_662_733;

/// One standard deviation per state of [`StateIndex`] order, in the state's own unit
/// (m, rad, m/s, rad/s; m/s² and rad/s² for the disturbances) for an initial
/// uncertainty (`navigation.initial.<state>`), or in that unit per √s for a process
/// noise (`navigation.process.<state>`: the state's random-walk intensity, so its
/// variance grows by sd²·T each sample).
///
/// Deserialized, a table states every state: the defaults of a process noise and of an
/// initial uncertainty differ, so a missing one has no default of its own (a scenario
/// file is completed from [`FilterParams::typical`]'s tables before it is read).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct StateSd {
    /// Position x, m (per √s).
    pub x: f64,
    /// Depth z, m (per √s).
    pub z: f64,
    /// Pitch θ, rad (per √s).
    pub theta: f64,
    /// Surge velocity u, m/s (per √s: a white acceleration the model misses).
    pub u: f64,
    /// Heave velocity w, m/s (per √s).
    pub w: f64,
    /// Pitch rate q, rad/s (per √s).
    pub q: f64,
    /// Lumped surge acceleration d_u the nominal model misses, m/s² (per √s).
    pub d_u: f64,
    /// Lumped heave acceleration d_w, m/s² (per √s).
    pub d_w: f64,
    /// Lumped pitch acceleration d_q, rad/s² (per √s).
    pub d_q: f64,
    /// Bias of the position channel b_x, m (per √s).
    pub b_x: f64,
    /// Bias of the depth channel b_z, m (per √s).
    pub b_z: f64,
    /// Bias of the pitch channel b_θ, rad (per √s).
    pub b_theta: f64,
    /// Bias of the gyro b_q, rad/s (per √s).
    pub b_q: f64,
    /// Current V_x (earth frame), m/s (per √s).
    #[cfg_attr(feature = "serde", serde(rename = "V_x"))]
    pub v_x: f64,
    /// Current V_z (earth frame, positive down), m/s (per √s).
    #[cfg_attr(feature = "serde", serde(rename = "V_z"))]
    pub v_z: f64,
}

impl StateSd {
    /// Every state at `sd`.
    pub const fn all(sd: f64) -> Self {
        Self {
            x: sd,
            z: sd,
            theta: sd,
            u: sd,
            w: sd,
            q: sd,
            d_u: sd,
            d_w: sd,
            d_q: sd,
            b_x: sd,
            b_z: sd,
            b_theta: sd,
            b_q: sd,
            v_x: sd,
            v_z: sd,
        }
    }

    /// Values in [`StateIndex`] order.
    pub const fn values(&self) -> [f64; N_KEYED] {
        [
            self.x,
            self.z,
            self.theta,
            self.u,
            self.w,
            self.q,
            self.d_u,
            self.d_w,
            self.d_q,
            self.b_x,
            self.b_z,
            self.b_theta,
            self.b_q,
            self.v_x,
            self.v_z,
        ]
    }

    /// The value of state `i`, to change it.
    pub fn get_mut(&mut self, i: StateIndex) -> &mut f64 {
        match i {
            StateIndex::X => &mut self.x,
            StateIndex::Z => &mut self.z,
            StateIndex::Theta => &mut self.theta,
            StateIndex::U => &mut self.u,
            StateIndex::W => &mut self.w,
            StateIndex::Q => &mut self.q,
            StateIndex::DU => &mut self.d_u,
            StateIndex::DW => &mut self.d_w,
            StateIndex::DQ => &mut self.d_q,
            StateIndex::BX => &mut self.b_x,
            StateIndex::BZ => &mut self.b_z,
            StateIndex::BTheta => &mut self.b_theta,
            StateIndex::BQ => &mut self.b_q,
            StateIndex::VX => &mut self.v_x,
            StateIndex::VZ => &mut self.v_z,
            // The wave states have no keys of this table: `navigation.waves.*`.
            #[cfg(feature = "waves")]
            StateIndex::H | StateIndex::HDot => &mut self.v_z,
        }
    }

    /// Checks every value is finite and ≥ 0; errors name `<prefix>.<state>`, where
    /// `keys` gives the full key of each state in [`StateIndex`] order.
    fn validate(&self, keys: &[&'static str; N_KEYED]) -> Result<(), ParamError> {
        for (key, v) in keys.iter().zip(self.values()) {
            non_negative(key, v)?;
        }
        Ok(())
    }
}

/// One measurement noise standard deviation per channel (`navigation.noise.<ch>`), in
/// the channel's unit (m, m, rad, m/s, m/s, rad/s): the white noise of one reading,
/// including the quantisation (σ² + quantum²/12 for a channel with a quantum).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct ChannelSd {
    /// Position x, m.
    pub x: f64,
    /// Depth z, m.
    pub z: f64,
    /// Pitch θ, rad.
    pub theta: f64,
    /// Surge velocity u, m/s.
    pub u: f64,
    /// Heave velocity w, m/s.
    pub w: f64,
    /// Pitch rate q, rad/s.
    pub q: f64,
}

impl ChannelSd {
    /// Values in [`Channel`] order.
    pub const fn values(&self) -> [f64; 6] {
        [self.x, self.z, self.theta, self.u, self.w, self.q]
    }

    /// The value of channel `c`, to change it.
    pub fn get_mut(&mut self, c: Channel) -> &mut f64 {
        match c {
            Channel::X => &mut self.x,
            Channel::Z => &mut self.z,
            Channel::Theta => &mut self.theta,
            Channel::U => &mut self.u,
            Channel::W => &mut self.w,
            Channel::Q => &mut self.q,
        }
    }

    /// The `typical` sensor preset's figures (auvpf-sim `sensors.rs` cites them):
    /// depth cell σ 1 cm with a 1 mm quantum, AHRS pitch 0.2°, DVL 0.0075 m/s with a
    /// 1 mm/s quantum, gyro 0.05 °/s; the dead-reckoned position has no white noise in
    /// that preset, only drift (the bias b_x), so its noise is [`NOISE_FLOOR`].
    pub fn typical() -> Self {
        let deg = core::f64::consts::PI / 180.0;
        let with_quantum = |sd: f64, quantum: f64| libm::sqrt(sd * sd + quantum * quantum / 12.0);
        Self {
            x: NOISE_FLOOR,
            z: with_quantum(0.01, 0.001),
            theta: 0.2 * deg,
            u: with_quantum(0.0075, 0.001),
            w: with_quantum(0.0075, 0.001),
            q: 0.05 * deg,
        }
    }
}

impl Default for ChannelSd {
    fn default() -> Self {
        Self::typical()
    }
}

/// The smallest measurement noise standard deviation worth giving a channel whose
/// readings carry none (an ideal or purely drifting channel), in the channel's unit: a
/// zero variance would make the innovation variance zero once the state is known.
pub const NOISE_FLOOR: f64 = 1e-4;

/// The filter's tuning: the `[navigation]` keys of a scenario other than `kind`,
/// `history` and `compensate_latency` (which belong to the simulator).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default)
)]
pub struct FilterParams {
    /// Estimate the current (V_x, V_z) as random walks, the dynamics then acting on the
    /// velocity relative to the water (`navigation.estimate_current`).
    pub estimate_current: bool,
    /// Estimate the lumped accelerations d_u, d_w, d_q the nominal model misses, as
    /// random walks (`navigation.estimate_disturbance`; the ESOs' extended states).
    pub estimate_disturbance: bool,
    /// NIS above which a reading is rejected (`navigation.gate`; χ²₁ 99.9 %).
    pub gate: f64,
    /// After this many consecutive rejections of a channel the filter takes its own
    /// estimate of the measured state to be lost rather than the readings to be wrong:
    /// the next reading that the gate would reject adds its innovation squared to the
    /// state's variance and is fused (`navigation.reacquire`; 0 = never). An isolated
    /// spike is still rejected; a filter thrown off by a manoeuvre its model does not
    /// know recovers instead of coasting away from readings it keeps refusing.
    pub reacquire: u32,
    /// Time constants of the output stage per channel, s (`navigation.output_tau.<ch>`;
    /// 0 = none): the estimate given to the controller follows the filter's prediction
    /// between readings and takes up each reading's correction gradually, as a
    /// first-order lag of this time constant, instead of as a step (the output
    /// predictor of ArduPilot's EKF, Riseborough). A controller whose observers have a
    /// direct term (the paper's ESOs: m·ω·Δy) or that differentiates its reference (the
    /// NTD) turns each step of a 7 Hz DVL's correction into a force step; the lag keeps
    /// them out. The filter's own estimate ([`super::NavTelemetry::state`]) is unlagged.
    pub output_tau: ChannelSd,
    /// Seconds without an accepted reading after which a channel is stale
    /// (`navigation.timeout`, s).
    pub timeout: f64,
    /// Measurement noise per channel (`navigation.noise.<ch>`).
    pub noise: ChannelSd,
    /// Process noise per state (`navigation.process.<state>`, unit per √s).
    pub process: StateSd,
    /// Initial uncertainty per state (`navigation.initial.<state>`).
    pub initial: StateSd,
    /// The wave model (`navigation.waves.*`): the pressure head on the depth reading and
    /// the orbital velocity it implies in the prediction. Off by default.
    pub waves: WaveModel,
    /// What drives the prediction of u and w (`navigation.prediction`): the nominal
    /// model (default) or the accelerometers ([`Prediction::Inertial`]).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Prediction::is_model"))]
    pub prediction: Prediction,
    /// The inertial prediction's figures (`navigation.inertial.*`), read with
    /// `prediction = "inertial"` only.
    #[cfg_attr(
        feature = "serde",
        serde(skip_serializing_if = "InertialParams::is_default")
    )]
    pub inertial: InertialParams,
}

/// `navigation.prediction`: what drives the prediction of the body velocities u, w.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "lowercase")
)]
pub enum Prediction {
    /// The nominal model of Eq. (1)–(2) with the applied inputs (F_u, F_q).
    #[default]
    Model,
    /// Strapdown mechanisation of the 3-DOF body velocities from the latest
    /// accelerometer sample ([`super::Navigator::specific_force`]), Fossen 2021 §14.1:
    ///
    ///   u̇ = f_u − b_fu − q w − g sin θ,   ẇ = f_w − b_fw + q u + g cos θ,
    ///
    /// f = (f_u, f_w) the specific force the accelerometers read in body axes (x
    /// forward, z down: f = ν̇ + ω × ν − Rᵀ(θ)(0, g), so a vehicle at rest and level
    /// reads (0, −g)); b_fu, b_fw their biases, random walks held in the states `d_u`,
    /// `d_w` (the model's lumped accelerations have no role here). θ, q and the pitch
    /// rate's prediction stay the nominal model's. The accelerometer's white noise
    /// enters u̇, ẇ as process noise (`navigation.inertial.walk_u`, `walk_w`, the
    /// velocity random walk σ_f √T_f of a sample of sd σ_f held over its period T_f),
    /// replacing `navigation.process.u`, `w`.
    Inertial,
}

impl Prediction {
    /// The default, the nominal model.
    pub fn is_model(&self) -> bool {
        *self == Prediction::Model
    }
}

/// `navigation.inertial.*`: the accelerometers' figures for the inertial prediction.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct InertialParams {
    /// Velocity random walk of the surge accelerometer, m/s per √s
    /// (`navigation.inertial.walk_u`): the process noise of u.
    pub walk_u: f64,
    /// Velocity random walk of the heave accelerometer, m/s per √s
    /// (`navigation.inertial.walk_w`).
    pub walk_w: f64,
    /// Random walk of each accelerometer bias b_fu, b_fw, m/s² per √s
    /// (`navigation.inertial.bias_walk`).
    pub bias_walk: f64,
    /// Initial sd of each accelerometer bias, m/s² (`navigation.inertial.bias_initial`).
    pub bias_initial: f64,
    /// The gravity g the mechanisation subtracts, m/s² (`navigation.inertial.gravity`;
    /// 9.81, the simulator's).
    pub gravity: f64,
}

impl InertialParams {
    /// Unset: every figure 0 (the simulator takes 0 from `[sensors.acc_u]`,
    /// `[sensors.acc_w]`; the navigator refuses a walk of 0 with the inertial
    /// prediction), g 9.81 m/s². The default.
    pub const UNSET: InertialParams = InertialParams {
        walk_u: 0.0,
        walk_w: 0.0,
        bias_walk: 0.0,
        bias_initial: 0.0,
        gravity: 9.81,
    };

    /// Figures for an accelerometer of the `ocean-nav` scenario's class (Movella Xsens
    /// MTi-300, 60 µg/√Hz, in-run bias stability 15 µg: see auvpf-sim `sensors.rs`) at
    /// 50 Hz: σ_f = 60 µg·√25 Hz held 20 ms gives 4.2e-4 m/s per √s; the bias drift
    /// σ_b √(2/τ_b) with σ_b 15 µg and τ_b 100 s; initial bias sd 15 µg.
    pub const TYPICAL: InertialParams = InertialParams {
        walk_u: 4.2e-4,
        walk_w: 4.2e-4,
        bias_walk: 2.1e-5,
        bias_initial: 1.5e-4,
        gravity: 9.81,
    };

    /// Whether every figure is the default (so a scenario's output need not show it).
    pub fn is_default(&self) -> bool {
        *self == Self::UNSET
    }

    /// Checks every figure for `prediction`; errors name the key (the walks must be
    /// > 0 with the inertial prediction: a perfect accelerometer is no model of one).
    pub fn validate(&self, prediction: Prediction) -> Result<(), ParamError> {
        if prediction == Prediction::Inertial {
            checks!("navigation.inertial", self => {
                positive(walk_u),
                positive(walk_w),
            });
        }
        checks!("navigation.inertial", self => {
            non_negative(walk_u),
            non_negative(walk_w),
            non_negative(bias_walk),
            non_negative(bias_initial),
            positive(gravity),
        });
        Ok(())
    }
}

impl Default for InertialParams {
    fn default() -> Self {
        Self::UNSET
    }
}

/// `navigation.waves.mode`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "lowercase")
)]
pub enum WaveMode {
    /// No wave states (the filter of a calm sea).
    #[default]
    Off,
    /// The wave states with the numbers of [`WaveModel`].
    On,
    /// On when the scenario's sea has waves that reach the readings or the
    /// hydrodynamics, with every 0 key of [`WaveModel`] taken from the sea: the
    /// simulator resolves it to `off` or `on` before the navigator is made (the core
    /// refuses it: it does not know the sea).
    Auto,
}

/// A second-order linear wave model of the pressure head (Fossen 2021 §10.2.1, the
/// wave-frequency model of wave filtering), `navigation.waves.*`, with the feature
/// `waves` (else only `mode = "off"` is accepted).
///
/// States h (m), the linear dynamic pressure head η_p/(ρg) at the vehicle (SPEC §14),
/// and ḣ (m/s), its rate along the vehicle's track:
///
///   ḧ = −ω₀² h − 2ζω₀ ḣ + σ_w w,   σ_w = √(4 ζ ω₀³) · σ_h,
///
/// w white of unit intensity, so the stationary variance of h is σ_h² (and of ḣ
/// ω₀² σ_h²). The depth cell reads y_z = z + b_z + h. The orbital velocity the head
/// implies (deep water, one direction, as in SPEC §14: with u_w = Σ aᵢωᵢe^{−kᵢz} cos φᵢ,
/// w_w = −Σ aᵢωᵢe^{−kᵢz} sin φᵢ and h = Σ aᵢe^{−kᵢz} cos φᵢ; along a track at speed U,
/// ḣ = Σ aᵢ ω_eᵢ e^{−kᵢz} sin φᵢ with the encounter frequency ω_e = ω − kU cos β) is the
/// least-squares linear predictor from (h, ḣ), exact for one component:
///
///   V_wx = `along` · h,   V_wz = −`heave` · ḣ   (earth axes, z down),
///
/// with `along` = cos β Σ aᵢ²ωᵢe^{−2kᵢz} / Σ aᵢ²e^{−2kᵢz} (1/s) and `heave` =
/// Σ aᵢ²ωᵢω_eᵢe^{−2kᵢz} / Σ aᵢ²ω_eᵢ²e^{−2kᵢz} (dimensionless). It is added to the current
/// in the prediction's ν_r, and its acceleration (along · ḣ, −heave · ḧ) to the velocity
/// over ground (the relative-velocity equations of a body carried by the flow: its
/// Froude–Krylov and added-mass forces (ρ∇ + A)·a_w are (m + A)·a_w for a neutrally
/// buoyant hull).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct WaveModel {
    /// `off`, `on` or (in a scenario) `auto` (`navigation.waves.mode`).
    pub mode: WaveMode,
    /// ω₀, the head's frequency as the vehicle meets it, rad/s (`navigation.waves.omega`;
    /// 0 with `auto`: √(m₂/m₀) of the head's encounter spectrum at `depth`, so h and ḣ
    /// have the sea's variances).
    pub omega: f64,
    /// ζ, its relative damping (`navigation.waves.damping`, > 0 … 1; 0.1, Fossen's
    /// typical fit of a JONSWAP sea): the correlation time of the head is 1/(ζω₀).
    pub damping: f64,
    /// σ_h, the head's standard deviation at the vehicle, m (`navigation.waves.head_sd`;
    /// 0 with `auto`: √(Σ aᵢ² e^{−2kᵢz}/2) at `depth`).
    pub head_sd: f64,
    /// The earth-x orbital velocity per metre of head, 1/s (`navigation.waves.along`;
    /// from the sea with `auto`).
    pub along: f64,
    /// The earth-z orbital velocity per m/s of head rate, with a minus sign, 1
    /// (`navigation.waves.heave`; from the sea with `auto`).
    pub heave: f64,
    /// The depth the sea's figures are taken at with `auto`, m (`navigation.waves.depth`;
    /// 0: the initial depth).
    pub depth: f64,
    /// The speed through the water the encounter frequency is taken at with `auto`, m/s
    /// (`navigation.waves.speed`; 0: the initial u).
    pub speed: f64,
    /// Give the controller the low-frequency motion (`navigation.waves.low_frequency`):
    /// the estimate without the excursion the orbital flow carries the vehicle through
    /// (depth z + h, velocities relative to the orbital flow), as wave filtering does
    /// (Fossen 2021 §10.2: a controller should not spend its actuators on first-order
    /// wave motion it cannot counter; default true). `false`: the total motion.
    pub low_frequency: bool,
}

impl WaveModel {
    /// Off, with Fossen's damping, every sea figure 0 (from the sea with `auto`) and the
    /// low-frequency output.
    pub const OFF: WaveModel = WaveModel {
        mode: WaveMode::Off,
        omega: 0.0,
        damping: 0.1,
        head_sd: 0.0,
        along: 0.0,
        heave: 0.0,
        depth: 0.0,
        speed: 0.0,
        low_frequency: true,
    };

    /// Whether the wave states are estimated.
    pub fn is_on(&self) -> bool {
        self.mode == WaveMode::On
    }

    /// The process noise of ḣ, σ_w = √(4ζω₀³)·σ_h, m/s per √s: the stationary variance
    /// of h is then σ_h².
    pub fn forcing_sd(&self) -> f64 {
        libm::sqrt(4.0 * self.damping * self.omega * self.omega * self.omega) * self.head_sd
    }

    /// Checks the keys; errors name them. Without the feature `waves` only `off` is
    /// accepted and the figures are not read (so that build carries no code for them).
    pub fn validate(&self) -> Result<(), ParamError> {
        if !cfg!(feature = "waves") {
            return match self.mode {
                WaveMode::Off => Ok(()),
                _ => Err(ParamError::new(
                    "navigation.waves.mode",
                    1.0,
                    Violation::Structure("needs auvpf-core's feature `waves`"),
                )),
            };
        }
        if self.mode == WaveMode::Auto {
            return Err(ParamError::new(
                "navigation.waves.mode",
                0.0,
                Violation::Structure("`auto` is resolved from the sea by the simulator"),
            ));
        }
        checks!("navigation.waves", self => {
            non_negative(depth),
            non_negative(speed),
        });
        for (key, v) in [
            ("navigation.waves.along", self.along),
            ("navigation.waves.heave", self.heave),
        ] {
            if !v.is_finite() {
                return Err(ParamError::new(key, v, Violation::NotFinite));
            }
        }
        if self.is_on() {
            checks!("navigation.waves", self => {
                positive(omega),
                positive(head_sd),
            });
            if !(self.damping > 0.0 && self.damping <= 1.0) {
                return Err(ParamError::new(
                    "navigation.waves.damping",
                    self.damping,
                    Violation::Other("must be > 0 and <= 1"),
                ));
            }
        }
        Ok(())
    }
}

impl Default for WaveModel {
    fn default() -> Self {
        Self::OFF
    }
}

impl FilterParams {
    /// Defaults for the paper's vehicle at sea with `typical` sensors: the random walks
    /// of the disturbances are sized to the `ocean` scenario's wave loads (their rates
    /// have a standard deviation of 0.1–0.2 m/s³); the biases drift as the preset's
    /// sensors do (σ_b √(2/τ_b) of each Gauss–Markov drift).
    pub fn typical() -> Self {
        let deg = core::f64::consts::PI / 180.0;
        // σ_b √(2/τ_b): the diffusion of a Gauss–Markov drift, its random walk for t ≪ τ_b.
        let drift = |sd: f64, tau: f64| sd * libm::sqrt(2.0 / tau);
        Self {
            estimate_current: false,
            estimate_disturbance: true,
            gate: CHI2_1_999,
            reacquire: 5,
            // Found on `ocean` (README, "Navigation"): corrections of pitch, rate and the
            // DVL's velocities taken up over 2 s keep Controller 1 off its limits.
            output_tau: ChannelSd {
                x: 0.0,
                z: 0.0,
                theta: 2.0,
                u: 2.0,
                w: 2.0,
                q: 2.0,
            },
            timeout: 1.0,
            noise: ChannelSd::typical(),
            process: StateSd {
                x: 1e-3,
                z: 1e-3,
                theta: 1e-4,
                u: 0.01,
                w: 0.01,
                q: 0.02,
                d_u: 0.2,
                d_w: 0.2,
                d_q: 0.1,
                // σ_b 1 m, τ_b 3600 s; σ_b 10 °/h, τ_b 100 s (the preset's drifts).
                b_x: drift(1.0, 3600.0),
                b_z: 0.0,
                b_theta: 0.0,
                b_q: drift(10.0 / 3600.0 * deg, 100.0),
                v_x: 0.013,
                v_z: 0.013,
            },
            initial: StateSd {
                x: 0.01,
                z: 0.01,
                theta: 0.2 * deg,
                u: 0.01,
                w: 0.01,
                q: 0.05 * deg,
                // Narrow on purpose (README, "The disturbance states' initial
                // uncertainty"): at the start both inputs saturate and the actuators'
                // lag is not in the model; a wide prior lets the first readings throw
                // that error into d_* as a force step, and Controller 1 then surfaces on
                // 8 of 40 `ocean-nav` seas (0.5, 0.5, 0.2 before); with 0.05 none does.
                d_u: 0.05,
                d_w: 0.05,
                d_q: 0.05,
                b_x: 0.0,
                b_z: 0.0,
                b_theta: 0.0,
                b_q: 0.0,
                v_x: 0.5,
                v_z: 0.5,
            },
            waves: WaveModel::OFF,
            prediction: Prediction::Model,
            inertial: InertialParams::UNSET,
        }
    }

    /// Checks every key; errors name it (`navigation.noise.u`, `navigation.gate`, …).
    pub fn validate(&self) -> Result<(), ParamError> {
        checks!("navigation", self => {
            positive(gate),
            positive(timeout),
        });
        for (key, v) in OUTPUT_TAU_KEYS.iter().zip(self.output_tau.values()) {
            non_negative(key, v)?;
        }
        for (key, v) in NOISE_KEYS.iter().zip(self.noise.values()) {
            positive(key, v)?;
        }
        self.process.validate(&PROCESS_KEYS)?;
        self.initial.validate(&INITIAL_KEYS)?;
        #[cfg(feature = "inertial")]
        self.inertial.validate(self.prediction)?;
        #[cfg(not(feature = "inertial"))]
        if self.prediction == Prediction::Inertial {
            return Err(ParamError::new(
                "navigation.prediction",
                1.0,
                Violation::Structure("`inertial` needs auvpf-core's feature `inertial`"),
            ));
        }
        self.waves.validate()
    }
}

impl Default for FilterParams {
    fn default() -> Self {
        Self::typical()
    }
}

/// The keys of a [`ChannelSd`] table (`$table.<ch>`) in [`Channel`] order.
macro_rules! channel_keys {
    ($table:literal) => {
        [
            key!($table, for ChannelSd => x),
            key!($table, for ChannelSd => z),
            key!($table, for ChannelSd => theta),
            key!($table, for ChannelSd => u),
            key!($table, for ChannelSd => w),
            key!($table, for ChannelSd => q),
        ]
    };
}

/// The keys of a [`StateSd`] table (`$table.<state>`) in [`StateIndex`] order.
macro_rules! state_keys {
    ($table:literal) => {
        [
            key!($table, for StateSd => x),
            key!($table, for StateSd => z),
            key!($table, for StateSd => theta),
            key!($table, for StateSd => u),
            key!($table, for StateSd => w),
            key!($table, for StateSd => q),
            key!($table, for StateSd => d_u),
            key!($table, for StateSd => d_w),
            key!($table, for StateSd => d_q),
            key!($table, for StateSd => b_x),
            key!($table, for StateSd => b_z),
            key!($table, for StateSd => b_theta),
            key!($table, for StateSd => b_q),
            key!($table, for StateSd => v_x as V_x),
            key!($table, for StateSd => v_z as V_z),
        ]
    };
}

/// `navigation.noise.<ch>` in [`Channel`] order.
pub const NOISE_KEYS: [&str; 6] = channel_keys!("navigation.noise");

/// `navigation.output_tau.<ch>` in [`Channel`] order.
pub const OUTPUT_TAU_KEYS: [&str; 6] = channel_keys!("navigation.output_tau");

/// `navigation.process.<state>` in [`StateIndex`] order.
pub const PROCESS_KEYS: [&str; N_KEYED] = state_keys!("navigation.process");

/// `navigation.initial.<state>` in [`StateIndex`] order.
pub const INITIAL_KEYS: [&str; N_KEYED] = state_keys!("navigation.initial");

/// Everything a [`super::Navigator`] needs: the sample period, the controller's nominal
/// model (the prediction uses it, SPEC §15) and the filter's tuning.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NavigatorParams {
    /// Sample period T, s (`sample_time`): one prediction per sample.
    pub sample_time: f64,
    /// The nominal model (Eq. 2 form; `vehicle.*`).
    pub vehicle: VehicleParams,
    /// The filter's tuning (`navigation.*`).
    pub filter: FilterParams,
}

impl NavigatorParams {
    /// Table 2's vehicle at T = 1 ms with [`FilterParams::typical`].
    pub fn typical() -> Self {
        Self {
            sample_time: 0.001,
            vehicle: VehicleParams::table2(),
            filter: FilterParams::typical(),
        }
    }

    /// Checks everything; errors name the key.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive(key!(self.sample_time), self.sample_time)?;
        self.vehicle.validate()?;
        self.filter.validate()
    }
}

impl Default for NavigatorParams {
    fn default() -> Self {
        Self::typical()
    }
}

/// The simulator's key for the history's length (`navigation.history`): the one key the
/// core checks that no core type holds, so it is spelled once, here.
pub(crate) const HISTORY_KEY: &str = "navigation.history";

/// Refusal of a history of no entries.
pub(crate) const fn empty_history() -> ParamError {
    ParamError::new(
        HISTORY_KEY,
        0.0,
        Violation::Other("needs at least one entry (the current sample)"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typical_noise_is_the_preset_with_its_quanta() {
        let t = ChannelSd::typical();
        assert_eq!(FilterParams::typical().noise, t);
        assert!((t.z - libm::sqrt(1e-4 + 1e-6 / 12.0)).abs() < 1e-17);
        assert!((t.u - libm::sqrt(0.0075 * 0.0075 + 1e-6 / 12.0)).abs() < 1e-17);
        let b_q = FilterParams::typical().process.b_q;
        let expected = 10.0 / 3600.0 * core::f64::consts::PI / 180.0 * libm::sqrt(2.0 / 100.0);
        assert!((b_q / expected - 1.0).abs() < 1e-14, "{b_q} {expected}");
        let b_x = FilterParams::typical().process.b_x;
        assert!((b_x / libm::sqrt(2.0 / 3600.0) - 1.0).abs() < 1e-14);
    }

    #[test]
    fn chi2_point_is_the_999_quantile() {
        // P(χ²₁ > g) = erfc(√(g/2)); erfc(2.3267537655) = 0.001.
        let p = libm::erfc(libm::sqrt(CHI2_1_999 / 2.0));
        assert!((p - 0.001).abs() < 1e-12, "{p}");
    }

    #[test]
    fn validation_names_the_key() {
        let mut p = NavigatorParams::typical();
        p.validate().unwrap();
        p.filter.noise.w = 0.0;
        assert_eq!(p.validate().unwrap_err().key, "navigation.noise.w");
        p = NavigatorParams::typical();
        p.filter.process.v_z = -1.0;
        assert_eq!(p.validate().unwrap_err().key, "navigation.process.V_z");
        p = NavigatorParams::typical();
        p.filter.initial.d_q = f64::NAN;
        assert_eq!(p.validate().unwrap_err().key, "navigation.initial.d_q");
        p = NavigatorParams::typical();
        p.filter.gate = 0.0;
        assert_eq!(p.validate().unwrap_err().key, "navigation.gate");
        p = NavigatorParams::typical();
        p.filter.timeout = -1.0;
        assert_eq!(p.validate().unwrap_err().key, "navigation.timeout");
        p = NavigatorParams::typical();
        p.sample_time = 0.0;
        assert_eq!(p.validate().unwrap_err().key, "sample_time");
        p = NavigatorParams::typical();
        p.vehicle.m22 = -1.0;
        assert_eq!(p.validate().unwrap_err().key, "vehicle.m22");
    }

    #[test]
    fn keys_follow_the_index_order() {
        for (i, s) in StateIndex::ALL.iter().enumerate() {
            assert_eq!(*s as usize, i);
            if i >= N_KEYED {
                // The wave states' keys are `navigation.waves.*`.
                continue;
            }
            assert_eq!(PROCESS_KEYS[i], ["navigation.process.", s.name()].concat());
            assert_eq!(INITIAL_KEYS[i], ["navigation.initial.", s.name()].concat());
            let mut sd = StateSd::all(0.0);
            *sd.get_mut(*s) = 1.0;
            assert_eq!(sd.values()[i], 1.0);
            assert_eq!(sd.values().iter().sum::<f64>(), 1.0);
        }
        for (i, c) in Channel::ALL.iter().enumerate() {
            assert_eq!(NOISE_KEYS[i], ["navigation.noise.", c.name()].concat());
            let mut sd = ChannelSd::typical();
            *sd.get_mut(*c) = 7.0;
            assert_eq!(sd.values()[i], 7.0);
        }
    }

    #[cfg(feature = "serde")]
    #[test]
    fn serde_keys_are_the_scenario_keys() {
        let v = serde_json::to_value(FilterParams::typical()).unwrap();
        assert_eq!(v["process"]["V_x"], 0.013);
        assert_eq!(v["noise"]["theta"], 0.2 * core::f64::consts::PI / 180.0);
        let back: FilterParams =
            serde_json::from_str(r#"{"gate": 9.0, "noise": {"u": 0.02}}"#).unwrap();
        assert_eq!(back.gate, 9.0);
        assert_eq!(back.noise.u, 0.02);
        assert_eq!(
            back.noise.w,
            ChannelSd::typical().w,
            "missing keys take the defaults"
        );
        assert_eq!(back.process, FilterParams::typical().process);
        let full = serde_json::to_string(&StateSd::all(1.0)).unwrap();
        assert_eq!(
            serde_json::from_str::<StateSd>(&full).unwrap(),
            StateSd::all(1.0)
        );
        assert!(serde_json::from_str::<StateSd>(r#"{"x": 1.0}"#).is_err());
        assert!(serde_json::from_str::<StateSd>(&full.replace("V_x", "v_x")).is_err());
    }
}
