//! A sample the controller refused: [`Rejected`], the error of
//! [`Controller::step`](super::Controller::step).
//!
//! The contract: a step either uses its measurement and returns finite commands with
//! every internal signal finite, or returns [`Rejected`] and leaves the controller
//! exactly as it was before the call (law state, guidance state, virtual target,
//! telemetry), so the next usable measurement continues as if the refused one never
//! came. A measurement is refused when a field is NaN or ±∞, or when it is finite but
//! would make a command or a state non-finite (u = 1e308 overflows u|u| in the surge
//! damping). A finite outlier that keeps every signal finite is used: gating outliers
//! is the navigation filter's job.

use crate::key::key;
pub use crate::signal::all_finite;
use crate::state::Measurement;

/// Why [`Controller::step`](super::Controller::step) refused a sample. The controller's
/// state is as it was before the call; the command to hold is the caller's choice (the
/// C ABI and the simulator write zero).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum Rejected {
    /// A measurement field is NaN or ±∞.
    #[error("`{key}` = {value} is not a finite number")]
    NonFinite {
        /// The field's key, `measurement.x` … `measurement.q`.
        key: &'static str,
        /// Its value.
        value: f64,
    },
    /// A finite measurement would have made an internal signal non-finite.
    #[error("the measurement would make `{signal}` = {value}")]
    Unusable {
        /// The signal that would have become non-finite: a command (`F_u_cmd`,
        /// `F_q_cmd`), a guidance output (`z_e`, `omega`, `z_int`, …), an observer or
        /// filter state (`d_u_hat`, `q_c`, `i_z`, …).
        signal: &'static str,
        /// The non-finite value it would have taken.
        value: f64,
    },
}

impl Rejected {
    /// The measurement field (`measurement.u`) or the internal signal (`F_q_cmd`).
    pub fn key(&self) -> &'static str {
        match *self {
            Rejected::NonFinite { key, .. } => key,
            Rejected::Unusable { signal, .. } => signal,
        }
    }

    /// The offending value.
    pub fn value(&self) -> f64 {
        match *self {
            Rejected::NonFinite { value, .. } | Rejected::Unusable { value, .. } => value,
        }
    }

    /// The first field of `m` that is not finite, as a rejection: the sum of the six
    /// fields on the way of every usable sample (finite only if each is, see
    /// [`all_finite`]), the fields one by one only when it is not.
    #[inline(always)]
    pub fn non_finite(m: &Measurement) -> Option<Self> {
        if (m.x + m.z + m.theta + m.u + m.w + m.q).is_finite() {
            return None;
        }
        Self::name_non_finite(m)
    }

    #[cold]
    #[inline(never)]
    fn name_non_finite(m: &Measurement) -> Option<Self> {
        MEASUREMENT_KEYS
            .into_iter()
            .zip(m.values())
            .find(|(_, v)| !v.is_finite())
            .map(|(key, value)| Rejected::NonFinite { key, value })
    }

    /// The first of `values` that is not finite, named by `names`, as a rejection;
    /// `None` when all are. Fast when all are (one add per value and one branch, see
    /// [`all_finite`]), which is every usable sample: the names are looked up only then.
    #[inline(always)]
    pub fn first_unusable<const N: usize>(
        names: &'static [&'static str; N],
        values: &[f64; N],
    ) -> Option<Self> {
        if all_finite(values) {
            None
        } else {
            Self::name_first(names, values)
        }
    }

    #[cold]
    #[inline(never)]
    fn name_first(names: &'static [&'static str], values: &[f64]) -> Option<Self> {
        names
            .iter()
            .zip(values)
            .find(|(_, v)| !v.is_finite())
            .map(|(&signal, &value)| Rejected::Unusable { signal, value })
    }
}

/// The keys of the measurement's fields, in [`Measurement::values`] order.
pub const MEASUREMENT_KEYS: [&str; 6] = [
    key!("measurement", for Measurement => x),
    key!("measurement", for Measurement => z),
    key!("measurement", for Measurement => theta),
    key!("measurement", for Measurement => u),
    key!("measurement", for Measurement => w),
    key!("measurement", for Measurement => q),
];
