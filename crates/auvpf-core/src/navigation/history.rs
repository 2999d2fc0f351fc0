//! The estimator's history: what re-propagation from a past sample needs, in storage the
//! caller provides.
//!
//! Every sample needs its inputs and its readings ([`Sample`], 176 B); re-propagation
//! starts from a prior estimate and covariance ([`Checkpoint`], 1 080 B). A plain
//! history ([`Entry`], both) keeps a checkpoint at every sample; a [`Strided`] history
//! keeps one every `stride` samples and re-propagates from the checkpoint at or before
//! the reading's sample, re-fusing the accepted readings on the way. The prior of a
//! sample is a deterministic function of the checkpoint before it, the inputs and the
//! accepted readings between (the filter stores exactly that chain), so both give the
//! same estimate bit for bit (test `strided_history_is_bit_identical`); the strided one
//! needs under a quarter of the memory for a stride of 10 (284 B per sample against
//! 1 256 B) at the price of up to `stride − 1` extra predictions per delayed reading.

use super::channel::N;
use super::covariance::PACKED;
use crate::error::{ParamError, Violation};

/// One past sample of a [`super::Navigator`] with its checkpoint: a plain history is a
/// slice of these (`[Entry::EMPTY; 128]`, `vec![Entry::EMPTY; n]`); its length is the
/// oldest reading it can fuse, in samples, plus one. 1 256 B each (15 states).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Entry {
    pub(crate) checkpoint: Checkpoint,
    pub(crate) sample: Sample,
}

impl Entry {
    /// An unused entry, for initialising storage.
    pub const EMPTY: Entry = Entry {
        checkpoint: Checkpoint::EMPTY,
        sample: Sample::EMPTY,
    };
}

impl Default for Entry {
    fn default() -> Self {
        Self::EMPTY
    }
}

/// The prior estimate and covariance (upper triangle) of one past sample, before its
/// readings: where a re-propagation starts. 1 080 B.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Checkpoint {
    pub(crate) prior: [f64; N],
    pub(crate) covariance: [f64; PACKED],
}

impl Checkpoint {
    /// An unused checkpoint, for initialising storage.
    pub const EMPTY: Checkpoint = Checkpoint {
        prior: [0.0; N],
        covariance: [0.0; PACKED],
    };
}

impl Default for Checkpoint {
    fn default() -> Self {
        Self::EMPTY
    }
}

/// How many inputs a sample holds: (F_u N, F_q N·m), and with auvpf-core's feature
/// `inertial` the accelerometers' specific force (f_u, f_w) m/s² (the inertial
/// prediction's input).
pub(crate) const INPUTS: usize = if cfg!(feature = "inertial") { 4 } else { 2 };

/// The inputs held from one past sample to the next and its readings. 176 B (160 B
/// without the feature `inertial`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// The [`INPUTS`] held from this sample to the next.
    pub(crate) input: [f64; INPUTS],
    pub(crate) readings: [Slot; 6],
}

impl Sample {
    /// An unused sample, for initialising storage.
    pub const EMPTY: Sample = Sample {
        input: [0.0; INPUTS],
        readings: [Slot::EMPTY; 6],
    };
}

impl Default for Sample {
    fn default() -> Self {
        Self::EMPTY
    }
}

/// A history that keeps a [`Checkpoint`] every `stride` samples: `samples` (its
/// length L) and `checkpoints` (L / stride of them) in storage you provide. The oldest
/// reading it always fuses is L − stride samples old; for the DVL's 100 samples at
/// T = 1 ms with a stride of 10: 110 samples and 11 checkpoints, 31.2 kB instead of the
/// plain history's 127 kB.
#[derive(Debug, Clone)]
pub struct Strided<S, C> {
    samples: S,
    checkpoints: C,
    stride: usize,
}

impl<S: AsMut<[Sample]>, C: AsMut<[Checkpoint]>> Strided<S, C> {
    /// A strided history over `samples` and `checkpoints`: the stride is their ratio,
    /// which must be a whole number (errors name `navigation.history`).
    pub fn new(mut samples: S, mut checkpoints: C) -> Result<Self, ParamError> {
        let (l, c) = (samples.as_mut().len(), checkpoints.as_mut().len());
        if l == 0 || c == 0 {
            return Err(super::params::empty_history());
        }
        if !l.is_multiple_of(c) {
            return Err(ParamError::new(
                super::params::HISTORY_KEY,
                l as f64,
                Violation::Other("samples must be a whole multiple of the checkpoints"),
            ));
        }
        Ok(Self {
            samples,
            checkpoints,
            stride: l / c,
        })
    }

    /// Samples between two checkpoints.
    pub fn stride(&self) -> usize {
        self.stride
    }
}

mod sealed {
    pub trait Sealed {}
}

impl<T: AsMut<[Entry]>> sealed::Sealed for T {}
impl<S, C> sealed::Sealed for Strided<S, C> {}

/// Storage for a [`super::Navigator`]'s history: a plain one (anything that is
/// `AsMut<[Entry]>`: an array, a slice, a `Vec`) or a [`Strided`] one. Sealed.
pub trait History: sealed::Sealed {
    /// Samples held (≥ 1).
    fn samples(&mut self) -> usize;
    /// Samples between checkpoints (≥ 1; [`History::samples`] is a multiple of it).
    fn stride(&self) -> usize;
    /// Ring entry `i` < `samples()`.
    #[doc(hidden)]
    fn sample(&mut self, i: usize) -> &mut Sample;
    /// The checkpoint of ring entry `i`, if it has one (every `stride`-th from 0).
    #[doc(hidden)]
    fn checkpoint(&mut self, i: usize) -> Option<&mut Checkpoint>;
}

impl<T: AsMut<[Entry]>> History for T {
    fn samples(&mut self) -> usize {
        self.as_mut().len()
    }
    fn stride(&self) -> usize {
        1
    }
    #[inline]
    fn sample(&mut self, i: usize) -> &mut Sample {
        &mut self.as_mut()[i].sample
    }
    #[inline]
    fn checkpoint(&mut self, i: usize) -> Option<&mut Checkpoint> {
        Some(&mut self.as_mut()[i].checkpoint)
    }
}

impl<S: AsMut<[Sample]>, C: AsMut<[Checkpoint]>> History for Strided<S, C> {
    fn samples(&mut self) -> usize {
        self.samples.as_mut().len()
    }
    fn stride(&self) -> usize {
        self.stride
    }
    #[inline]
    fn sample(&mut self, i: usize) -> &mut Sample {
        &mut self.samples.as_mut()[i]
    }
    #[inline]
    fn checkpoint(&mut self, i: usize) -> Option<&mut Checkpoint> {
        if i.is_multiple_of(self.stride) {
            Some(&mut self.checkpoints.as_mut()[i / self.stride])
        } else {
            None
        }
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
