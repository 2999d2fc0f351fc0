//! One sample of the estimator's history: what re-propagation from that sample needs.

use super::channel::N;
use super::covariance::PACKED;

/// One past sample of a [`super::Navigator`]: the prior estimate and covariance at that
/// sample (before its readings), the inputs applied from it to the next, and its
/// readings. The navigator keeps a ring of these in storage you provide
/// (`[Entry::EMPTY; 128]`, `vec![Entry::EMPTY; n]`); its length is the oldest reading
/// it can fuse, in samples, plus one. About 1.2 KB each.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Entry {
    pub(crate) prior: [f64; N],
    pub(crate) covariance: [f64; PACKED],
    /// (F_u N, F_q N·m) held from this sample to the next.
    pub(crate) input: [f64; 2],
    pub(crate) readings: [Slot; 6],
}

impl Entry {
    /// An unused entry, for initialising storage.
    pub const EMPTY: Entry = Entry {
        prior: [0.0; N],
        covariance: [0.0; PACKED],
        input: [0.0; 2],
        readings: [Slot::EMPTY; 6],
    };
}

impl Default for Entry {
    fn default() -> Self {
        Self::EMPTY
    }
}

/// A channel's reading at one sample, and what became of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Slot {
    pub(crate) value: f64,
    /// Variance added to the measured state before fusing (re-acquisition), or 0.
    pub(crate) inflation: f64,
    pub(crate) status: Status,
    /// The fusion that gated it (the navigator's count), so that a fusion refused
    /// afterwards can take back what it accepted.
    pub(crate) fusion: u32,
}

impl Slot {
    pub(crate) const EMPTY: Slot = Slot {
        value: 0.0,
        inflation: 0.0,
        status: Status::Empty,
        fusion: 0,
    };
}

/// The life of a reading: it arrives (pending), is gated once (accepted or rejected),
/// and an accepted one is fused again whenever its sample is re-propagated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Status {
    Empty,
    Pending,
    Accepted,
    Rejected,
}
