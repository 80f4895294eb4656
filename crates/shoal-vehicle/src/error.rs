//! Parameter errors: every one names the field, the offending value and the reason.

/// A rejected parameter. Constructors and `new`/`validate` functions return this instead of
/// panicking; `field` is the parameter's name as written in the struct that holds it.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// The value is NaN or infinite.
    #[error("{field} = {value}: must be finite")]
    NonFinite {
        /// The parameter's name.
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// The value must be strictly positive.
    #[error("{field} = {value}: must be > 0")]
    NotPositive {
        /// The parameter's name.
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// The value must be zero or positive (a damping, a gain, a noise intensity).
    #[error("{field} = {value}: must be >= 0")]
    Negative {
        /// The parameter's name.
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// The value is finite and of the right sign but outside the range the model supports.
    #[error("{field} = {value}: {reason}")]
    OutOfRange {
        /// The parameter's name.
        field: &'static str,
        /// The value given.
        value: f64,
        /// Why it is out of range.
        reason: &'static str,
    },
}

pub(crate) fn finite(field: &'static str, value: f64) -> Result<f64, ParamError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ParamError::NonFinite { field, value })
    }
}

pub(crate) fn positive(field: &'static str, value: f64) -> Result<f64, ParamError> {
    finite(field, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(ParamError::NotPositive { field, value })
    }
}

pub(crate) fn non_negative(field: &'static str, value: f64) -> Result<f64, ParamError> {
    finite(field, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(ParamError::Negative { field, value })
    }
}

pub(crate) fn in_range(
    field: &'static str,
    value: f64,
    min: f64,
    max: f64,
    reason: &'static str,
) -> Result<f64, ParamError> {
    finite(field, value)?;
    if (min..=max).contains(&value) {
        Ok(value)
    } else {
        Err(ParamError::OutOfRange {
            field,
            value,
            reason,
        })
    }
}
