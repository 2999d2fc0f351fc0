//! Typed parameter errors: which key, which value, which condition.

/// A parameter that cannot be used.
///
/// `key` is the parameter's dotted configuration key, the same one a scenario file, a
/// `--set` override, the Python package and the C API use (`controller.eso.omega1`,
/// `vehicle.m33`, `sample_time`), so every layer can report it without translating.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("{}", Shown(self))]
pub struct ParamError {
    /// Dotted configuration key, e.g. `"controller.eso.omega1"`.
    pub key: &'static str,
    /// The offending value, in the parameter's own unit.
    pub value: f64,
    /// The condition it violates.
    pub violation: Violation,
}

/// The condition a refused parameter violates; its `Display` is the reason in words.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum Violation {
    /// NaN or ±∞.
    #[error("must be a finite number")]
    NotFinite,
    /// Zero or negative where only positive values make sense.
    #[error("must be > 0")]
    NotPositive,
    /// Negative where zero is the least meaningful value.
    #[error("must be >= 0")]
    Negative,
    /// A reduced-order ESO whose forward-Euler discretisation diverges: ω·T ≥ 2.
    #[error(
        "omega * sample_time = {product} >= 2: the forward-Euler ESO would diverge; \
         use a bandwidth below {limit} rad/s or a shorter sample time"
    )]
    EsoDiverges {
        /// ω·T, dimensionless.
        product: f64,
        /// The largest usable bandwidth 2/T, rad/s.
        limit: f64,
    },
    /// Any other condition, stated in words.
    #[error("{0}")]
    Other(&'static str),
    /// A key that is missing, doubled or contradicts another; no single value is at fault
    /// (the message shows no value).
    #[error("{0}")]
    Structure(&'static str),
}

/// `` `key` = value: violation ``, or `` `key`: violation `` when no value is at fault.
struct Shown<'a>(&'a ParamError);

impl core::fmt::Display for Shown<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let e = self.0;
        match e.violation {
            Violation::Structure(_) => write!(f, "`{}`: {}", e.key, e.violation),
            _ => write!(f, "`{}` = {}: {}", e.key, e.value, e.violation),
        }
    }
}

impl ParamError {
    /// A refusal of `value` under `key`.
    pub const fn new(key: &'static str, value: f64, violation: Violation) -> Self {
        Self {
            key,
            value,
            violation,
        }
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(key: &'static str, value: f64) -> Result<(), ParamError> {
    finite(key, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(ParamError::new(key, value, Violation::NotPositive))
    }
}

/// Checks that `value` is finite and not negative.
pub(crate) fn non_negative(key: &'static str, value: f64) -> Result<(), ParamError> {
    finite(key, value)?;
    if value >= 0.0 {
        Ok(())
    } else {
        Err(ParamError::new(key, value, Violation::Negative))
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite(key: &'static str, value: f64) -> Result<(), ParamError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ParamError::new(key, value, Violation::NotFinite))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_key_value_and_reason() {
        use std::string::ToString;
        let e = positive("vehicle.m33", -1.0).unwrap_err();
        assert_eq!(e.to_string(), "`vehicle.m33` = -1: must be > 0");
        let e = ParamError::new(
            "controller.eso.omega1",
            2000.0,
            Violation::EsoDiverges {
                product: 2.0,
                limit: 2000.0,
            },
        );
        assert!(e.to_string().contains("below 2000 rad/s"), "{e}");
        assert_eq!(
            finite("k", f64::NAN).unwrap_err().violation,
            Violation::NotFinite
        );
        assert_eq!(non_negative("k", -0.0), Ok(()));
    }
}
