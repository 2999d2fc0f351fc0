//! Navigation (SPEC §15): a multi-rate extended Kalman filter between the sensors and
//! the controller, so that the controller gets an estimate of (x, z, θ, u, w, q) every
//! sample instead of raw readings held at each sensor's own rate and delayed by its
//! latency.
//!
//! **State** (15, [`StateIndex`]): the vehicle's x, z, θ, u, w, q; the lumped
//! accelerations d_u, d_w, d_q the nominal model misses (the ESOs' extended states, as
//! random walks; `estimate_disturbance`); the biases b_x, b_z, b_θ, b_q of the position,
//! depth, pitch and gyro channels (random walks); optionally the current (V_x, V_z)
//! (random walks; `estimate_current`); with the feature `waves` and
//! `navigation.waves.mode = "on"`, the pressure head h of the waves and its rate ḣ, a
//! second-order linear wave model ([`WaveModel`], Fossen 2021 §10.2.1) that the depth
//! cell reads (y_z = z + b_z + h) and whose orbital velocity the prediction adds to the
//! current. A state that is switched off keeps the value 0 and zero variance, so it
//! changes nothing.
//!
//! **Prediction**, every sample T: the nominal model of Eq. (1)–(2) (the controller's
//! [`crate::model::VehicleParams`], the same [`crate::model::Dynamics`]) with the
//! applied inputs (F_u, F_q) held over the sample, the dynamics evaluated at the
//! velocity relative to the water ν_r = ν − Rᵀ(θ)(V_x, V_z) and the velocity over ground
//! advanced by ν̇_r + q(−w_c, u_c) (Fossen 2021, Property 8.1, as the simulator's plant):
//!
//!   x_{k+1} = x_k + T f(x_k, F_k),    P_{k+1} = F_k P_k F_kᵀ + T·diag(σ_process²),
//!
//! with F_k = I + T ∂f/∂x (forward Euler: the covariance uses the exact Jacobian of the
//! state's own update; at T = 1 ms Euler's error is far below the process noise).
//!
//! **Updates** per channel whenever a reading arrives, each scalar (u and w of one DVL
//! ping are two sequential updates, the same as one joint update for a diagonal R):
//! y = x_ch + b_ch + v (u and w have no bias state), R = σ² of `noise`. The update is
//! the Kalman update of a linear measurement, so the EKF is exact there.
//!
//! **Latency**: a reading taken `age` samples ago is fused at the state it describes. The
//! [`Navigator`] keeps a ring buffer of the last samples' prior states, covariances,
//! inputs and readings (a caller-provided `AsMut<[Entry]>`: a static array on a
//! vehicle, a `Vec` made once in a simulator), goes back to the reading's sample, fuses
//! it with every other reading of that sample, and re-propagates to now, re-fusing the
//! readings that arrived since. Readings arriving in the same sample are fused
//! together in one re-propagation.
//!
//! On a small target the history can keep the prior and covariance only every
//! `stride` samples ([`Strided`]: the same estimate bit for bit, under a quarter
//! of the memory for a stride of 10; see [`History`]).
//!
//! **Gating**: a reading whose normalised innovation squared ν²/S exceeds `gate` (χ²₁
//! 99.9 % by default) is rejected and counted; **staleness**: a channel without an
//! accepted reading for `timeout` s is reported stale (SPEC §16 acts on it).
//!
//! The crate's rules hold: no allocation, no panic on finite input; a step whose result
//! would not be finite is refused and leaves the filter as it was.
//!
//! ## Example
//! ```
//! use auvpf_core::navigation::{Channel, Entry, Navigator, NavigatorParams, Reading};
//! use auvpf_core::state::State;
//!
//! let mut history = [Entry::EMPTY; 128]; // ≥ the largest latency in samples, plus one
//! let mut nav = Navigator::new(NavigatorParams::typical(), &mut history[..]).unwrap();
//! nav.reset(&State { x: 2.0, z: 11.0, theta: 0.0, u: 1.5, w: 0.0, q: 0.0 });
//! for k in 0..1500 {
//!     if k % 100 == 0 {
//!         nav.update(Reading { channel: Channel::Z, value: 11.0, age: 0 }).unwrap();
//!     }
//!     if k % 143 == 100 {
//!         // A DVL ping taken 0.1 s (100 samples) before it arrived.
//!         nav.update(Reading { channel: Channel::U, value: 1.5, age: 100 }).unwrap();
//!     }
//!     let estimate = nav.estimate(); // what the controller gets at this sample
//!     assert!(estimate.is_finite());
//!     nav.step(0.0, 0.0).unwrap(); // the inputs held until the next sample
//! }
//! assert!(nav.telemetry().channels[Channel::Q as usize].stale, "no gyro readings");
//! ```

mod channel;
mod covariance;
mod filter;
mod history;
mod params;
mod prediction;
mod signals;

pub use filter::{ChannelTelemetry, NavError, NavTelemetry, Navigator};
pub use history::{Checkpoint, Entry, History, Sample, Strided};
pub use params::{
    ChannelSd, FilterParams, InertialParams, NavigatorParams, Prediction, StateSd, WaveMode,
    WaveModel, CHI2_1_999, INITIAL_KEYS, NOISE_FLOOR, NOISE_KEYS, OUTPUT_TAU_KEYS, PROCESS_KEYS,
};
pub use signals::NavSignals;

/// The NEES's Cholesky, shared with [`crate::navigation3d`].
pub(crate) use covariance::mahalanobis;

pub use channel::{Channel, Reading, StateIndex, N, N_KEYED, N_WAVES};
