//! The interface every controller offers, whatever its law: one sample in, the held
//! inputs out, then read-only telemetry.

use super::telemetry::Telemetry;
use crate::signal::Signal;
use crate::state::{Command, Measurement};

/// A discrete-time path-following controller.
pub trait Controller {
    /// One sample: read `m` at t_k, return the saturated inputs held until t_{k+1}.
    /// A non-finite measurement yields zero inputs and leaves the internal state as it was.
    fn step(&mut self, m: &Measurement) -> Command;

    /// The frame's telemetry of the last [`Controller::step`].
    fn telemetry(&self) -> &Telemetry;

    /// The signals this controller reports beyond [`Telemetry`], in the order
    /// [`Controller::write_signals`] writes them: the guidance law's state (ILOS `z_int`,
    /// ALOS `alpha_hat`), then the control law's own (Controller 1's `d_u_hat` … `q_c_dot`).
    fn signals(&self) -> Signals;

    /// Writes the values of [`Controller::signals`] at the last step into the start of
    /// `out` (at least [`Signals::len`] long) and returns how many.
    fn write_signals(&self, out: &mut [f64]) -> usize;

    /// Forgets all internal state; the next step initialises again at ω = `omega0`.
    fn reset(&mut self, omega0: f64);

    /// Short machine name (`eso-ntd-backstepping`, …).
    fn name(&self) -> &'static str;
}

/// The declared signals of a controller: its guidance law's, then its control law's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Signals {
    /// The guidance law's state signals (empty for plain LOS).
    pub guidance: &'static [Signal],
    /// The control law's own signals.
    pub law: &'static [Signal],
}

impl Signals {
    /// Every signal, guidance first.
    pub fn iter(&self) -> impl Iterator<Item = &'static Signal> + Clone {
        self.guidance.iter().chain(self.law.iter())
    }

    /// How many there are.
    pub fn len(&self) -> usize {
        self.guidance.len() + self.law.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The position of the signal called `name` in [`Signals::iter`] order.
    pub fn position(&self, name: &str) -> Option<usize> {
        self.iter().position(|s| s.name == name)
    }
}
