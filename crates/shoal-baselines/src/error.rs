//! Why a baseline's configuration was refused.

use shoal_behavior::BehaviorError;
use shoal_planner::PlannerError;

/// A baseline configuration error: which field, its value, and what was expected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BaselineError {
    /// A parameter is out of its range.
    #[error("{field} must be {expected}, got {value}")]
    Parameter {
        /// The offending field.
        field: &'static str,
        /// Its value.
        value: f64,
        /// The admissible range, in words.
        expected: &'static str,
    },
    /// The behaviour parameters (used by formation-split) are invalid.
    #[error("behaviour parameters: {0}")]
    Behavior(#[from] BehaviorError),
    /// The sector planner configuration is invalid.
    #[error("planner: {0}")]
    Planner(#[from] PlannerError),
}

/// `Ok` if `value` is finite and > 0, else the error naming `field`.
pub(crate) fn positive(field: &'static str, value: f64) -> Result<(), BaselineError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(BaselineError::Parameter {
            field,
            value,
            expected: "finite and > 0",
        })
    }
}

/// `Ok` if `value` is finite and >= 0, else the error naming `field`.
pub(crate) fn non_negative(field: &'static str, value: f64) -> Result<(), BaselineError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(BaselineError::Parameter {
            field,
            value,
            expected: "finite and >= 0",
        })
    }
}

/// `Ok` if both coordinates of a point are finite, else the error naming `field`.
pub(crate) fn finite_point(field: &'static str, p: shoal_geom::DVec2) -> Result<(), BaselineError> {
    if p.is_finite() {
        Ok(())
    } else {
        Err(BaselineError::Parameter {
            field,
            value: if p.x.is_finite() { p.y } else { p.x },
            expected: "finite coordinates",
        })
    }
}
