//! The interface every controller offers, whatever its law: one sample in, the held
//! inputs out, then read-only telemetry.

use super::rejected::Rejected;
use super::telemetry::Telemetry;
use crate::signal::Signal;
use crate::state::{Command, Measurement};

/// A discrete-time path-following controller.
pub trait Controller {
    /// One sample: read `m` at t_k, return the saturated inputs held until t_{k+1}.
    ///
    /// A measurement the controller cannot use is refused: a field that is NaN or ±∞
    /// ([`Rejected::NonFinite`], naming `measurement.u` …), or a finite one that would
    /// make a command or an internal state non-finite ([`Rejected::Unusable`], naming
    /// the signal). Then the controller's whole state (law, guidance, virtual target,
    /// telemetry, signals) is exactly as before the call, so the next usable measurement
    /// continues as if the refused one never came; what to apply meanwhile is the
    /// caller's decision (holding the last command, or zero).
    fn step(&mut self, m: &Measurement) -> Result<Command, Rejected>;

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

    /// From the next sample, holds depth `depth` m on a level line from the virtual
    /// target's x_F instead of following the path, or (`None`) follows the path again:
    /// what a supervisor's degraded mode asks for (SPEC §16; see
    /// [`hold`](super::hold)). Asking again while a hold is in force keeps its line.
    fn hold_depth(&mut self, depth: Option<f64>);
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
