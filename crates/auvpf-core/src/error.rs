//! Typed parameter errors.

/// A parameter that cannot be used, with its name, value and the reason.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("{name} = {value}: {reason}")]
pub struct ParamError {
    /// Parameter name as in the paper (e.g. `"omega1"`, `"delta"`).
    pub name: &'static str,
    /// The offending value (in the parameter's own unit).
    pub value: f64,
    /// Why it is refused.
    pub reason: &'static str,
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<(), ParamError> {
    finite(name, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(ParamError {
            name,
            value,
            reason: "must be > 0",
        })
    }
}

/// Checks that `value` is finite and not negative.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<(), ParamError> {
    finite(name, value)?;
    if value >= 0.0 {
        Ok(())
    } else {
        Err(ParamError {
            name,
            value,
            reason: "must be >= 0",
        })
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<(), ParamError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ParamError {
            name,
            value,
            reason: "must be a finite number",
        })
    }
}
