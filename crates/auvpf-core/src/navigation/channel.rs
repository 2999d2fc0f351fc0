//! The estimator's state vector and its sensor channels (SPEC §15): the indices of the
//! 15 states (17 with the feature `waves`: the pressure head h and its rate ḣ of the
//! wave model, [`super::params::WaveModel`]), the six channels with the state and bias each
//! reads, and one reading.

/// Number of estimated states: the 15 keyed ones ([`N_KEYED`]), plus the two wave
/// states with the feature `waves` (a compile-time choice: the probe's navigator on a
/// 48 KiB Cortex-M4F builds without them).
pub const N: usize = N_KEYED + N_WAVES;

/// The states with `navigation.process.<state>` and `navigation.initial.<state>` keys
/// ([`super::params::StateSd`]): x … V_z.
pub const N_KEYED: usize = 15;

/// The wave model's states (h, ḣ): 2 with the feature `waves`, else 0.
pub const N_WAVES: usize = if cfg!(feature = "waves") { 2 } else { 0 };

/// The estimated states, in their order in the state vector and the covariance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)] // the names are the doc: see `StateIndex::name` and `StateSd`.
pub enum StateIndex {
    X = 0,
    Z,
    Theta,
    U,
    W,
    Q,
    DU,
    DW,
    DQ,
    BX,
    BZ,
    BTheta,
    BQ,
    VX,
    VZ,
    /// The pressure head of the waves at the vehicle, h = η_p/(ρg), m (feature `waves`).
    #[cfg(feature = "waves")]
    H,
    /// Its rate along the vehicle's track ḣ, m/s (feature `waves`).
    #[cfg(feature = "waves")]
    HDot,
}

impl StateIndex {
    /// Every state, in order.
    pub const ALL: [StateIndex; N] = [
        StateIndex::X,
        StateIndex::Z,
        StateIndex::Theta,
        StateIndex::U,
        StateIndex::W,
        StateIndex::Q,
        StateIndex::DU,
        StateIndex::DW,
        StateIndex::DQ,
        StateIndex::BX,
        StateIndex::BZ,
        StateIndex::BTheta,
        StateIndex::BQ,
        StateIndex::VX,
        StateIndex::VZ,
        #[cfg(feature = "waves")]
        StateIndex::H,
        #[cfg(feature = "waves")]
        StateIndex::HDot,
    ];

    /// Names (the `navigation.process.<name>` keys of the first [`N_KEYED`]), in order.
    pub const NAMES: [&'static str; N] = [
        "x",
        "z",
        "theta",
        "u",
        "w",
        "q",
        "d_u",
        "d_w",
        "d_q",
        "b_x",
        "b_z",
        "b_theta",
        "b_q",
        "V_x",
        "V_z",
        #[cfg(feature = "waves")]
        "h",
        #[cfg(feature = "waves")]
        "h_dot",
    ];

    /// The state's name.
    pub const fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }
}

/// A sensor channel: one scalar reading of a state (plus, for x, z, θ and q, its bias).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Channel {
    /// Position x (a dead-reckoned or acoustic fix), m: y = x + b_x.
    X = 0,
    /// Depth z (pressure cell), m: y = z + b_z (+ h, the waves' pressure head, when the
    /// wave model is on).
    Z,
    /// Pitch θ (AHRS), rad: y = θ + b_θ, the innovation wrapped into (−π, π].
    Theta,
    /// Surge velocity u (DVL), m/s: y = u.
    U,
    /// Heave velocity w (DVL), m/s: y = w.
    W,
    /// Pitch rate q (gyro), rad/s: y = q + b_q.
    Q,
}

impl Channel {
    /// Every channel, in order (that of [`crate::state::State::NAMES`]).
    pub const ALL: [Channel; 6] = [
        Channel::X,
        Channel::Z,
        Channel::Theta,
        Channel::U,
        Channel::W,
        Channel::Q,
    ];

    /// The channel's name (`x`, `z`, `theta`, `u`, `w`, `q`).
    pub const fn name(self) -> &'static str {
        crate::state::State::NAMES[self as usize]
    }

    /// The channel of index `i` in [`Channel::ALL`], if there is one.
    pub const fn from_index(i: usize) -> Option<Channel> {
        if i < 6 {
            Some(Self::ALL[i])
        } else {
            None
        }
    }

    /// The state it measures.
    pub const fn state(self) -> StateIndex {
        StateIndex::ALL[self as usize]
    }

    /// The bias state added to its reading, if it has one.
    pub const fn bias(self) -> Option<StateIndex> {
        match self {
            Channel::X => Some(StateIndex::BX),
            Channel::Z => Some(StateIndex::BZ),
            Channel::Theta => Some(StateIndex::BTheta),
            Channel::Q => Some(StateIndex::BQ),
            Channel::U | Channel::W => None,
        }
    }
}

/// One sensor reading for [`Navigator::update`](super::Navigator::update).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reading {
    /// Which channel.
    pub channel: Channel,
    /// The value, in the channel's unit (m, rad, m/s, rad/s).
    pub value: f64,
    /// Samples between the instant the reading describes and now (0: this sample): a
    /// sensor's latency divided by T.
    pub age: u32,
}
