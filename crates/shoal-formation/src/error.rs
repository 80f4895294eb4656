//! The crate's one error type.

/// Why a formation, a parameter or a measurement was rejected.
///
/// Every variant names the offending field, its value and the reason, so the caller can turn it
/// into a message without knowing this crate's internals.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FormationError {
    /// One field of one slot is out of range.
    #[error("slots[{index}].{field} = {value}: {reason}")]
    InvalidSlot {
        /// The slot's index in the formation (follower order).
        index: usize,
        /// `"distance"` or `"angle"`.
        field: &'static str,
        /// The rejected value (m for a distance, rad for an angle).
        value: f64,
        /// Why it was rejected.
        reason: &'static str,
    },
    /// Two slots put two followers (almost) on the same spot.
    #[error(
        "slots[{first}] and slots[{second}] are {separation} m apart: two followers cannot share a place (minimum {minimum} m)"
    )]
    SlotsCoincide {
        /// The first slot's index.
        first: usize,
        /// The second slot's index.
        second: usize,
        /// Their separation in the shape, m.
        separation: f64,
        /// The smallest separation accepted, m.
        minimum: f64,
    },
    /// A scalar parameter is out of range.
    #[error("{field} = {value}: {reason}")]
    InvalidParameter {
        /// The parameter's name.
        field: &'static str,
        /// The rejected value.
        value: f64,
        /// Why it was rejected.
        reason: &'static str,
    },
    /// A list of vehicle positions does not have one entry per vehicle of the formation.
    #[error(
        "positions has {got} entries but the formation has {expected} vehicles (leader + followers)"
    )]
    PositionCount {
        /// Vehicles in the formation (followers + 1).
        expected: usize,
        /// Positions given.
        got: usize,
    },
    /// A vehicle position is NaN or infinite.
    #[error("positions[{index}] = ({x}, {y}): must be finite")]
    NonFinitePosition {
        /// The vehicle's index (0 = leader).
        index: usize,
        /// Its x, m.
        x: f64,
        /// Its y, m.
        y: f64,
    },
    /// The recovery tracker was fed a time earlier than the previous one.
    #[error(
        "t = {t} s is earlier than the previous tick's {previous} s: time must not go backwards"
    )]
    TimeWentBackwards {
        /// The rejected time, s.
        t: f64,
        /// The previous tick's time, s.
        previous: f64,
    },
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(field: &'static str, value: f64) -> Result<f64, FormationError> {
    if !value.is_finite() {
        return Err(FormationError::InvalidParameter {
            field,
            value,
            reason: "must be finite",
        });
    }
    if value <= 0.0 {
        return Err(FormationError::InvalidParameter {
            field,
            value,
            reason: "must be > 0",
        });
    }
    Ok(value)
}

/// Checks that `value` is finite.
pub(crate) fn finite(field: &'static str, value: f64) -> Result<f64, FormationError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(FormationError::InvalidParameter {
            field,
            value,
            reason: "must be finite",
        })
    }
}
